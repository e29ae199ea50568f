//! `BuiltInCase`: a case from the `sph-cases` registry by name, with its parameters open to
//! `--set case.<field>=…` where the case type exposes them (the long Poiseuille channel).

use sph_cases::hard::LongPoiseuille;
use sph_cases::registry::{self, CaseInfo};
use sph_cases::{CaseRun, Scheme};

use crate::overrides::{Override, apply_overrides};
use crate::usage_error::UsageError;

/// The case's set-up: a parameter struct where the case type has one, else the registry name.
#[derive(Debug, Clone, PartialEq)]
pub enum CaseSetup {
    /// The long Poiseuille channel.
    LongPoiseuille(LongPoiseuille),
    /// A registry case whose parameters are not exposed here (runs with its defaults).
    Registry,
}

/// A built-in case ready to run.
#[derive(Debug, Clone, PartialEq)]
pub struct BuiltInCase {
    /// Registry entry.
    pub info: CaseInfo,
    /// Its set-up.
    pub setup: CaseSetup,
}

impl BuiltInCase {
    /// The case called `name`, with its published parameters.
    pub fn named(name: &str) -> Result<Self, UsageError> {
        let catalogue = registry::catalogue();
        let Some(info) = catalogue.iter().find(|case| case.name == name).copied() else {
            let names: Vec<&str> = catalogue.iter().map(|case| case.name).collect();
            return Err(UsageError::new(
                "case",
                format!("`{name}`"),
                format!(
                    "a built-in case ({}) or a scene file ending in .toml",
                    names.join(", ")
                ),
                "run `sph list` for the cases",
            ));
        };
        let setup = match name {
            "long-poiseuille-diagnostics" => CaseSetup::LongPoiseuille(LongPoiseuille::default()),
            _ => CaseSetup::Registry,
        };
        Ok(Self { info, setup })
    }

    /// Applies the `case.*` overrides; a `case.*` key on a case without exposed parameters is
    /// an error.
    pub fn with_overrides(mut self, overrides: &[Override]) -> Result<Self, UsageError> {
        self.setup = match self.setup {
            CaseSetup::LongPoiseuille(case) => {
                CaseSetup::LongPoiseuille(apply_overrides(&case, "case", overrides)?)
            }
            CaseSetup::Registry => {
                if let Some(item) = overrides
                    .iter()
                    .find(|item| item.strip_prefix("case").is_some())
                {
                    return Err(UsageError::new(
                        &item.key,
                        &item.value,
                        "scheme.* keys only: this case does not expose its parameters",
                        "drop the case.* override, or describe the case in a scene file",
                    ));
                }
                CaseSetup::Registry
            }
        };
        Ok(self)
    }

    /// The parameters as JSON (for summary.json), `null` when not exposed.
    pub fn parameters(&self) -> serde_json::Value {
        match &self.setup {
            CaseSetup::LongPoiseuille(case) => serde_json::to_value(case),
            CaseSetup::Registry => Ok(serde_json::Value::Null),
        }
        .unwrap_or(serde_json::Value::Null)
    }

    /// The case's own parameter check at `resolution` (what its run would reject first).
    pub fn validate(&self, resolution: usize) -> Result<(), UsageError> {
        match &self.setup {
            CaseSetup::LongPoiseuille(case) => case.validate(resolution)?,
            CaseSetup::Registry => {}
        }
        Ok(())
    }

    /// Runs the case at `resolution` with `scheme`. Bad parameters are usage errors.
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, UsageError> {
        let run = match &self.setup {
            CaseSetup::LongPoiseuille(case) => case.run(resolution, scheme)?,
            CaseSetup::Registry => registry::run_case(self.info.name, resolution, scheme)?,
        };
        Ok(run)
    }
}
