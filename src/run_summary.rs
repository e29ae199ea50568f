//! `RunSummary`: what `summary.json` holds for one run — enough to rebuild every table of a
//! study from the run folders alone (`sph report --collect`).

use serde::{Deserialize, Deserializer, Serialize};
use sph_cases::Scheme;
use sph_core::StepError;
use sph_core::time_step::TimeStepLimit;

use crate::named_scalars::NamedScalars;

/// The format tag written into every summary.json.
pub const SUMMARY_FORMAT: &str = "sph-run-summary/1";

/// Particle counts at the start.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct ParticleCounts {
    /// Fluid particles.
    pub fluid: usize,
    /// Wall particles.
    pub wall: usize,
}

/// The first time step and the limit that set it.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct TimeStepInfo {
    /// First step, s.
    pub first: f64,
    /// Which limit set it.
    pub limit: TimeStepLimit,
}

/// How the run ended.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum RunOutcome {
    /// Reached its end time.
    Completed,
    /// Stopped by a step failure (step, time, particle, field, failure, detail).
    Failed {
        /// The failure.
        #[serde(flatten)]
        error: StepError,
        /// The failure as one sentence.
        message: String,
    },
    /// Stopped by the user (Ctrl-C) at `time`; what was measured up to then is kept.
    Interrupted {
        /// Simulated time reached, s.
        time: f64,
        /// Steps taken.
        step: u64,
    },
}

impl RunOutcome {
    /// Why the run did not complete, or `None` when it did.
    pub fn failure(&self) -> Option<String> {
        match self {
            RunOutcome::Completed => None,
            RunOutcome::Failed { message, .. } => Some(message.clone()),
            RunOutcome::Interrupted { time, step } => {
                Some(format!("interrupted at step {step} (t = {time:.6e} s)"))
            }
        }
    }
}

/// One check's errors at one time.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CheckSummary {
    /// Check name, e.g. `velocity_x`.
    pub name: String,
    /// Time, s.
    pub time: f64,
    /// Relative L2 error ‖e‖₂/‖ref‖₂.
    #[serde(deserialize_with = "null_as_nan")]
    pub relative_l2: f64,
    /// Relative L∞ error.
    #[serde(deserialize_with = "null_as_nan")]
    pub relative_linf: f64,
    /// RMS error (absolute).
    #[serde(deserialize_with = "null_as_nan")]
    pub l2: f64,
    /// Largest absolute error.
    #[serde(deserialize_with = "null_as_nan")]
    pub linf: f64,
    /// Mean absolute error (NaN in a summary written before it was recorded).
    #[serde(default = "not_recorded", deserialize_with = "null_as_nan")]
    pub l1: f64,
    /// The scene's bound on one of these norms, when it sets one.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub gate: Option<GateResult>,
}

/// A check's bound and whether the error kept within it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct GateResult {
    /// The norm bounded (`relative-l2`, `relative-linf`, `l2`, `linf`, `l1`).
    pub norm: String,
    /// The largest value that passes.
    pub at_most: f64,
    /// The norm's value.
    pub value: f64,
    /// `value <= at_most` (a NaN error fails).
    pub passed: bool,
}

impl CheckSummary {
    /// Whether a gate failed (a check without a gate never fails).
    pub fn failed(&self) -> bool {
        self.gate.as_ref().is_some_and(|gate| !gate.passed)
    }
}

/// Everything summary.json holds.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct RunSummary {
    /// Always [`SUMMARY_FORMAT`].
    pub format: String,
    /// What was run: a shipped scene's name (`couette`) or a scene file path.
    pub source: String,
    /// The scene's `name` (`couette-2d`).
    pub case: String,
    /// Spatial dimension.
    pub dimension: usize,
    /// The scene as run (every key, after overrides and the preset).
    pub parameters: serde_json::Value,
    /// The `--scheme` preset name; `scene` for the scene's own scheme.
    pub scheme_key: String,
    /// The scheme.
    pub scheme: Scheme,
    /// The scheme in one line.
    pub scheme_description: String,
    /// Refinement path of the scheme: `fixed-ratio` or `growing-ratio`.
    pub refinement: String,
    /// Particles across the characteristic length.
    pub resolution: usize,
    /// Particle spacing Δx, m.
    pub spacing: f64,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Particles at the start.
    pub particles: ParticleCounts,
    /// Mean neighbours per fluid particle.
    pub neighbours_per_particle: f64,
    /// Reynolds number.
    #[serde(deserialize_with = "null_as_nan")]
    pub reynolds: f64,
    /// Mach number.
    #[serde(deserialize_with = "null_as_nan")]
    pub mach: f64,
    /// Froude number, when gravity acts.
    pub froude: Option<f64>,
    /// Viscous diffusion time L²/ν, s.
    pub diffusion_time: Option<f64>,
    /// First step and its limiter.
    pub time_step: TimeStepInfo,
    /// The pre-run summary as printed.
    pub pre_run_summary: String,
    /// Remarks on the set-up.
    pub remarks: Vec<String>,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// Wall-clock seconds of the time loop.
    pub wall_seconds: f64,
    /// Particle-steps per wall second.
    pub particle_steps_per_second: f64,
    /// How it ended.
    pub outcome: RunOutcome,
    /// Each check's errors.
    pub checks: Vec<CheckSummary>,
    /// Named scalar results (e.g. `discharge_coefficient`), an object name → value.
    pub scalars: NamedScalars,
    /// A command that reproduces the run.
    pub command: String,
    /// Version of the tool that wrote it.
    pub tool_version: String,
    /// The run's token (empty for runs collected from older folders): its checkpoints carry
    /// the same one, so `sph resume` can tell they belong together.
    #[serde(default)]
    pub run_id: String,
    /// What the tool changed from what the scene wrote (a periodic length rounded to whole
    /// spacings, …), one sentence each.
    #[serde(default)]
    pub adjustments: Vec<String>,
    /// The values a study's `--vary` gave this run, as (key, value) in the study's order
    /// (empty for a run outside a varied study).
    #[serde(default)]
    pub variant: Vec<(String, String)>,
}

impl RunSummary {
    /// The named scalar result.
    pub fn scalar(&self, name: &str) -> Option<f64> {
        self.scalars.get(name)
    }

    /// Total particles at the start.
    pub fn particle_count(&self) -> usize {
        self.particles.fluid + self.particles.wall
    }

    /// The headline error a study compares: the relative L2 of the first check at its last
    /// time (channels: the velocity profile at the last sample time), else the drainage fit's
    /// RMS residual over the initial head. `None` for a run that did not complete.
    pub fn headline_error(&self) -> Option<f64> {
        if self.outcome != RunOutcome::Completed {
            return None;
        }
        if let Some(first) = self.checks.first() {
            return self
                .checks
                .iter()
                .filter(|check| check.name == first.name)
                .max_by(|a, b| a.time.total_cmp(&b.time))
                .map(|check| check.relative_l2);
        }
        self.scalar("fit_rms_residual_over_initial_head")
    }

    /// What the headline error measures, in words.
    pub fn headline_description(&self) -> String {
        match self.checks.first() {
            Some(first) => {
                let last = self
                    .checks
                    .iter()
                    .filter(|check| check.name == first.name)
                    .map(|check| check.time)
                    .fold(f64::NEG_INFINITY, f64::max);
                format!(
                    "relative L2 error of `{}` at t = {} s",
                    first.name,
                    sph_verify::table::format_significant(last)
                )
            }
            None => "RMS residual of the Torricelli fit / initial head".to_string(),
        }
    }
}

/// JSON has no NaN: serde_json writes one as `null` (a Reynolds number of a flow with no
/// viscosity, an error against a reference that is zero); read back, `null` is NaN again, so
/// a run folder with such a value resumes and reports like any other.
fn not_recorded() -> f64 {
    f64::NAN
}

fn null_as_nan<'de, D: Deserializer<'de>>(deserializer: D) -> Result<f64, D::Error> {
    Ok(Option::<f64>::deserialize(deserializer)?.unwrap_or(f64::NAN))
}
