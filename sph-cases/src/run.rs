//! `CaseRun`: everything a run produced — summary, outcome, profiles, checks — as plain data.

use std::time::Instant;

use sph_core::StepError;
use sph_core::simulation::Stepper;
use sph_verify::norms::ErrorNorms;

use crate::scheme::Scheme;
use crate::summary::PreRunSummary;

/// How a run ended.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
#[serde(tag = "status", rename_all = "kebab-case")]
pub enum Outcome {
    /// Reached its end time.
    Completed,
    /// Stopped by a step failure.
    Failed(StepError),
}

impl Outcome {
    /// True when the run reached its end time.
    pub fn is_completed(&self) -> bool {
        matches!(self, Outcome::Completed)
    }
}

/// One line of `profiles.csv`: `observable,time,coordinate,value,reference`.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct ProfileRow {
    /// What is measured, e.g. `velocity_x`, `density`, `head`.
    pub observable: String,
    /// Time, s.
    pub time: f64,
    /// Position along the profile axis, m (none for scalar series).
    pub coordinate: Option<f64>,
    /// The SPH value.
    pub value: f64,
    /// The reference value, where there is one.
    pub reference: Option<f64>,
}

/// One check's error against its reference.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct CheckError {
    /// Relative L2 error ‖e‖₂/‖ref‖₂.
    pub relative_l2: f64,
    /// Relative L∞ error max|e| / max|ref|.
    pub relative_linf: f64,
    /// RMS error (absolute).
    pub l2: f64,
    /// Largest absolute error.
    pub linf: f64,
    /// Mean absolute error.
    pub l1: f64,
}

impl From<ErrorNorms> for CheckError {
    fn from(norms: ErrorNorms) -> Self {
        Self {
            relative_l2: norms.relative_l2,
            relative_linf: norms.relative_linf,
            l2: norms.l2,
            linf: norms.linf,
            l1: norms.l1,
        }
    }
}

/// A named check at one time.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CheckResult {
    /// Check name, e.g. `velocity_x`.
    pub name: String,
    /// Time, s.
    pub time: f64,
    /// Its errors.
    pub error: CheckError,
}

/// Everything a run produced.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct CaseRun {
    /// Case name.
    pub case: String,
    /// Spatial dimension.
    pub dimension: usize,
    /// The scheme it ran.
    pub scheme: Scheme,
    /// Particles across the characteristic length.
    pub resolution: usize,
    /// Particle spacing Δx, m.
    pub spacing: f64,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// The pre-run summary.
    pub summary: PreRunSummary,
    /// Steps taken.
    pub steps: u64,
    /// Simulated time reached, s.
    pub simulated_time: f64,
    /// Wall-clock seconds of the time loop.
    pub wall_seconds: f64,
    /// Particle-steps (fluid + wall, mean count) per wall-clock second.
    pub particle_steps_per_second: f64,
    /// How it ended.
    pub outcome: Outcome,
    /// Profiles and series against their references.
    pub profiles: Vec<ProfileRow>,
    /// Each check's errors.
    pub checks: Vec<CheckResult>,
    /// Named scalar results (e.g. a fitted discharge coefficient).
    pub scalars: Vec<(String, f64)>,
}

impl CaseRun {
    /// The check named `name` at the time closest to `time`.
    pub fn check(&self, name: &str, time: f64) -> Option<&CheckResult> {
        self.checks
            .iter()
            .filter(|check| check.name == name)
            .min_by(|a, b| (a.time - time).abs().total_cmp(&(b.time - time).abs()))
    }

    /// The named scalar result.
    pub fn scalar(&self, name: &str) -> Option<f64> {
        self.scalars
            .iter()
            .find(|(key, _)| key == name)
            .map(|(_, value)| *value)
    }
}

/// Steps, wall time and outcome of a time loop.
#[derive(Debug, Clone, PartialEq)]
pub struct LoopResult {
    /// Steps taken.
    pub steps: u64,
    /// Wall-clock seconds.
    pub wall_seconds: f64,
    /// Sum over steps of the particle count (for particle-steps per second).
    pub particle_steps: f64,
    /// How it ended.
    pub outcome: Outcome,
}

/// Advances `simulation` through `sample_times`, calling `on_sample(simulation, k)` at each
/// and `on_step(simulation)` after every step; stops at the first step failure.
pub fn run_through_samples<const D: usize, S: Stepper<D> + ?Sized>(
    simulation: &mut S,
    sample_times: &[f64],
    mut on_step: impl FnMut(&S),
    on_sample: impl FnMut(&S, usize),
) -> LoopResult {
    run_through_samples_guarded(
        simulation,
        sample_times,
        |simulation| {
            on_step(simulation);
            None
        },
        on_sample,
    )
}

/// [`run_through_samples`] with a check after every step: `guard` returns the [`StepError`]
/// of a state the solver's own checks accept but the case cannot (a negative internal energy,
/// a speed far beyond the flow's), and the run ends there.
pub fn run_through_samples_guarded<const D: usize, S: Stepper<D> + ?Sized>(
    simulation: &mut S,
    sample_times: &[f64],
    mut guard: impl FnMut(&S) -> Option<StepError>,
    mut on_sample: impl FnMut(&S, usize),
) -> LoopResult {
    let start = Instant::now();
    let first_step = simulation.steps();
    let mut particle_steps = 0.0;
    let mut outcome = Outcome::Completed;
    'samples: for (k, &time) in sample_times.iter().enumerate() {
        while time - simulation.time() > 1e-12 * time.abs().max(1e-300) {
            particle_steps += simulation.particles().len() as f64;
            if let Err(error) = simulation.step_until(time) {
                outcome = Outcome::Failed(error);
                break 'samples;
            }
            if let Some(error) = guard(simulation) {
                outcome = Outcome::Failed(error);
                break 'samples;
            }
        }
        on_sample(simulation, k);
    }
    LoopResult {
        steps: simulation.steps() - first_step,
        wall_seconds: start.elapsed().as_secs_f64(),
        particle_steps,
        outcome,
    }
}
