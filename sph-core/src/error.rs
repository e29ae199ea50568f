//! Errors: [`ConfigError`] for a scene that must not run, [`StepError`] for a run that broke.

use thiserror::Error;

/// A bad scene parameter, found at construction: names the parameter, its value, what is
/// accepted and how to fix it.
#[derive(Debug, Clone, PartialEq, Error)]
#[error("invalid parameter `{parameter}` = {value}: accepted {accepted}; fix: {fix}")]
pub struct ConfigError {
    /// Parameter name, as the scene or case spells it.
    pub parameter: String,
    /// The rejected value, rendered.
    pub value: String,
    /// The accepted range or set.
    pub accepted: String,
    /// How to fix it.
    pub fix: String,
}

impl ConfigError {
    /// Builds an error from its four parts.
    pub fn new(
        parameter: impl Into<String>,
        value: impl ToString,
        accepted: impl Into<String>,
        fix: impl Into<String>,
    ) -> Self {
        Self {
            parameter: parameter.into(),
            value: value.to_string(),
            accepted: accepted.into(),
            fix: fix.into(),
        }
    }

    /// Rejects `value` unless it is finite and strictly positive.
    pub fn require_positive(parameter: &str, value: f64, fix: &str) -> Result<(), ConfigError> {
        if value.is_finite() && value > 0.0 {
            Ok(())
        } else {
            Err(Self::new(parameter, value, "a finite value > 0", fix))
        }
    }

    /// Rejects `value` unless it is finite and `>= 0`.
    pub fn require_non_negative(parameter: &str, value: f64, fix: &str) -> Result<(), ConfigError> {
        if value.is_finite() && value >= 0.0 {
            Ok(())
        } else {
            Err(Self::new(parameter, value, "a finite value >= 0", fix))
        }
    }

    /// Rejects `value` unless `low <= value <= high`.
    pub fn require_in_range(
        parameter: &str,
        value: f64,
        low: f64,
        high: f64,
        fix: &str,
    ) -> Result<(), ConfigError> {
        if value.is_finite() && value >= low && value <= high {
            Ok(())
        } else {
            Err(Self::new(parameter, value, format!("[{low}, {high}]"), fix))
        }
    }
}

/// What went wrong in a step.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum StepFailure {
    /// A field became NaN or infinite.
    NonFinite,
    /// Density left the sane band around the reference density.
    DensityOutOfBand,
    /// A fluid particle left the region the walls enclose.
    ThroughWall,
}

/// A run that broke: the step, time, particle and field where it was detected.
#[derive(Debug, Clone, PartialEq, Error, serde::Serialize, serde::Deserialize)]
#[error(
    "step {step} (t = {time:.6e} s): particle {particle} field `{field}`: {failure:?} ({detail})"
)]
pub struct StepError {
    /// Step number (1-based: the step that produced the bad value).
    pub step: u64,
    /// Simulated time at the end of that step, s.
    pub time: f64,
    /// The particle's stable id (its index at construction).
    pub particle: u32,
    /// Field name: `position`, `velocity`, `density`, `energy`.
    pub field: String,
    /// What kind of failure.
    pub failure: StepFailure,
    /// The offending value and the bound, rendered.
    pub detail: String,
}
