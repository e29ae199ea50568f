//! `sph-cases`: what every scene run is built from — the schemes, the two sets of pair terms,
//! the simulation boxed over them ([`stepper`]: the pair loops are compiled there once, for
//! every scene), the hooks a run applies between steps (particle shifting, Shepard density
//! re-initialisation) and the kernel as one run-time value for code outside the pair loops.

pub mod density_reinitialisation;
pub mod kernel_dispatch;
pub mod particle_shifting;
pub mod profile_row;
pub mod scheme;
pub mod step_hook;
pub mod stepper;
pub mod summary;
pub mod term_sets;

pub use profile_row::ProfileRow;
pub use scheme::Scheme;
pub use stepper::{FlowSetup, SimulationSetup, ThermalSetup};
pub use summary::PreRunSummary;
pub use term_sets::{FlowTermChoice, FlowTerms, PressureVariants, ThermalTermChoice, ThermalTerms};
