//! The built-in cases by name: what `sph list` shows and `sph run <case>` runs.

use sph_core::ConfigError;

use crate::hard::LongPoiseuille;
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
    /// given, and what the report runs it with ([`Scheme::adami`]).
    pub fn recommended_scheme(&self) -> Scheme {
        Scheme::adami()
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
    vec![CaseInfo {
        name: "long-poiseuille-diagnostics",
        description: "the Re = 100 channel with its stress and lattice diagnostics (the scene is long-poiseuille)",
        default_resolution: 20,
    }]
}

/// Runs the built-in case `name`.
pub fn run_case(name: &str, resolution: usize, scheme: &Scheme) -> Result<CaseRun, CaseError> {
    Ok(match name {
        "long-poiseuille-diagnostics" => LongPoiseuille::default().run(resolution, scheme)?,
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
