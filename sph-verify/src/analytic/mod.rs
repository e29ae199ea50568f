//! Analytic reference solutions, each a plain struct with its formula and source: channel
//! start-up flows, Torricelli drainage and a wall's draining film, hydrostatics, a released
//! column's pressure, Taylor–Green decay, the Sod shock tube and 1D heat conduction.

mod couette_startup;
mod discharge_fit;
mod drainage_ode;
mod draining_film;
mod error_function;
mod gas_state;
mod heat_conduction;
mod hydrostatic;
mod poiseuille_startup;
mod released_column;
mod sod_shock_tube;
mod star_state;
mod taylor_green;
mod torricelli;

pub use couette_startup::CouetteStartup;
pub use discharge_fit::DischargeFit;
pub use draining_film::DrainingFilm;
pub use error_function::{error_function, error_function_complement};
pub use gas_state::GasState;
pub use heat_conduction::{HeatConduction, PeriodicHotLayer};
pub use hydrostatic::Hydrostatic;
pub use poiseuille_startup::PoiseuilleStartup;
pub use released_column::ReleasedColumn;
pub use sod_shock_tube::SodShockTube;
pub use star_state::StarState;
pub use taylor_green::TaylorGreen;
pub use torricelli::{LocalDischarge, Torricelli};

/// Relative tolerance at which the start-up series stop: a series stops at the first term
/// whose magnitude bound falls below this fraction of the flow's velocity scale.
pub const SERIES_TOLERANCE: f64 = 1e-12;
