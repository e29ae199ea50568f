//! `sph-cases`: the schemes, the boxed simulation every run steps, and the built-in cases that
//! are not yet scene files (still water and the long Poiseuille channel, with their
//! diagnostics), each carrying its reference and its checks.
//!
//! A case is built at a resolution with a [`scheme::Scheme`] (kernel × h/Δx × walls ×
//! integrator), runs to its sample times and returns a [`run::CaseRun`]: the pre-run summary,
//! the outcome (completed, or the [`sph_core::StepError`] that stopped it), profiles against
//! the reference, and each check's error norms.
//!
//! Every case and every scene file runs on a simulation boxed by [`stepper`] over one of the
//! two [`term_sets`]: the pair loops are compiled there once, for every case.

pub mod density_reinitialisation;
pub mod hard;
pub mod kernel_dispatch;
pub mod particle_shifting;
pub mod registry;
pub mod run;
pub mod scheme;
pub mod step_hook;
pub mod stepper;
pub mod summary;
pub mod term_sets;

pub use run::{CaseRun, CheckResult, Outcome, ProfileRow};
pub use scheme::Scheme;
pub use stepper::{FlowSetup, SimulationSetup, ThermalSetup};
pub use summary::PreRunSummary;
pub use term_sets::{FlowTermChoice, FlowTerms, ThermalTermChoice, ThermalTerms};
