//! The built-in cases by name: what `sph list` shows and `sph run <case>` runs.

use sph_core::ConfigError;

use crate::hard::{LongPoiseuille, StillWater};
use crate::run::CaseRun;
use crate::scheme::Scheme;

/// One built-in case.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CaseInfo {
    /// Name as the command line spells it.
    pub name: &'static str,
    /// One line on what it is.
    pub description: &'static str,
    /// Particles across the characteristic length when none is given.
    pub default_resolution: usize,
}

impl CaseInfo {
    /// The scheme the case's gates run with: what `sph run <case>` uses when no scheme is
    /// given, and what the report runs it with. [`Scheme::adami`] except still water, whose
    /// square lattice is unstable under compression at h = Δx ([`StillWater::scheme`],
    /// h = 1.25 Δx).
    pub fn recommended_scheme(&self) -> Scheme {
        match self.name {
            "still-water" => StillWater::scheme(),
            _ => Scheme::adami(),
        }
    }
}

/// Why a case could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum CaseError {
    /// No case by that name.
    #[error("unknown case `{name}`: accepted {accepted}; fix: run `sph list` for the names")]
    Unknown {
        /// The name asked for.
        name: String,
        /// The names there are.
        accepted: String,
    },
    /// The set-up was rejected.
    #[error(transparent)]
    Config(#[from] ConfigError),
}

/// Every built-in case.
pub fn catalogue() -> Vec<CaseInfo> {
    vec![
        CaseInfo {
            name: "still-water",
            description: "2D tank at rest for 20 √(H/g): spurious speed, hydrostatic pressure, both wall treatments",
            default_resolution: 30,
        },
        CaseInfo {
            name: "long-poiseuille",
            description: "Poiseuille flow at Re = 100 for 5 diffusion times vs the steady parabola",
            default_resolution: 20,
        },
    ]
}

/// Runs the built-in case `name`.
pub fn run_case(name: &str, resolution: usize, scheme: &Scheme) -> Result<CaseRun, CaseError> {
    Ok(match name {
        "still-water" => StillWater::default().run(resolution, scheme)?,
        "long-poiseuille" => LongPoiseuille::default().run(resolution, scheme)?,
        _ => {
            return Err(CaseError::Unknown {
                name: name.to_string(),
                accepted: catalogue()
                    .iter()
                    .map(|case| case.name)
                    .collect::<Vec<_>>()
                    .join(", "),
            });
        }
    })
}
