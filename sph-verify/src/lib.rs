//! Verification toolkit for the SPH harness: analytic references, error norms at particle
//! positions, convergence studies (observed order, Richardson, GCI), speed-against-error
//! records, typed tables (markdown and CSV), SVG plots and readers for profiles written by
//! other solvers (CSV, LAMMPS `fix ave/chunk`).
//!
//! The crate is generic: it works on plain `f64` slices and knows nothing of the solver's
//! particle types, so it can score any solver's output.

pub mod analytic;
pub mod binning;
pub mod convergence;
pub mod error;
pub mod external;
pub mod lattice_stability;
pub mod norms;
pub mod plot;
pub mod profile_reference;
pub mod table;
pub mod wall_slip;
pub mod work_precision;

pub use error::VerifyError;
pub use profile_reference::ProfileReference;
