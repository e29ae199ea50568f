//! The built-in case that is not yet a scene file — [`long_poiseuille::LongPoiseuille`],
//! Poiseuille flow at Re = 100 for many diffusion times, with its stress and lattice
//! diagnostics — and the helpers the scene runs share with it (particle shifting, the fluid's
//! kinetic energy and largest speed).
//!
//! A run that blows up is a result: it ends as [`crate::Outcome::Failed`] with the step, time,
//! particle and field, and its measures cover the time it reached.

pub mod long_poiseuille;

pub use long_poiseuille::LongPoiseuille;

use sph_core::{ParticleKind, Particles};

use crate::run::{CaseRun, CheckResult, LoopResult, ProfileRow};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;

/// Kinetic energy of the fluid, Σ ½ m |v|², J (per unit depth in 2D).
pub fn fluid_kinetic_energy<const D: usize>(particles: &Particles<D>) -> f64 {
    (0..particles.len())
        .filter(|&k| particles.kind[k] == ParticleKind::Fluid)
        .map(|k| 0.5 * particles.mass[k] * particles.velocity[k].norm_squared())
        .sum()
}

/// Largest fluid speed max |v|, m/s.
pub fn fluid_max_speed<const D: usize>(particles: &Particles<D>) -> f64 {
    (0..particles.len())
        .filter(|&k| particles.kind[k] == ParticleKind::Fluid)
        .map(|k| particles.velocity[k].norm())
        .fold(0.0, f64::max)
}

/// The parts of a [`CaseRun`] a hard case measures; [`RunParts::into_case_run`] adds the
/// bookkeeping every case shares.
#[derive(Debug, Clone)]
pub(crate) struct RunParts {
    pub(crate) case: String,
    pub(crate) dimension: usize,
    pub(crate) resolution: usize,
    pub(crate) spacing: f64,
    pub(crate) smoothing_length: f64,
    pub(crate) summary: PreRunSummary,
    pub(crate) simulated_time: f64,
    pub(crate) profiles: Vec<ProfileRow>,
    pub(crate) checks: Vec<CheckResult>,
    pub(crate) scalars: Vec<(String, f64)>,
}

impl RunParts {
    /// The case run of `scheme` whose time loop gave `result`.
    pub(crate) fn into_case_run(self, scheme: &Scheme, result: LoopResult) -> CaseRun {
        let wall_seconds = result.wall_seconds;
        CaseRun {
            case: self.case,
            dimension: self.dimension,
            scheme: scheme.clone(),
            resolution: self.resolution,
            spacing: self.spacing,
            smoothing_length: self.smoothing_length,
            summary: self.summary,
            steps: result.steps,
            simulated_time: self.simulated_time,
            wall_seconds,
            particle_steps_per_second: if wall_seconds > 0.0 {
                result.particle_steps / wall_seconds
            } else {
                0.0
            },
            outcome: result.outcome,
            profiles: self.profiles,
            checks: self.checks,
            scalars: self.scalars,
        }
    }
}

/// Wall layers that cover the kernel support: ⌈support/Δx⌉, at least 3.
pub(crate) fn wall_layers(support_radius: f64, spacing: f64) -> usize {
    ((support_radius / spacing - 1e-9).ceil() as usize).max(3)
}

/// The terms of a viscous flow with a case's optional stabilisers: Morris `viscosity`, δ-SPH
/// density diffusion when `delta` > 0 (at the sound speed `sound_speed`, with continuity
/// density only), a background pressure when `background_pressure` > 0 (Pa).
pub(crate) fn stabilised_viscous_terms(
    scheme: &Scheme,
    viscosity: sph_core::terms::MorrisViscosity,
    delta: f64,
    sound_speed: f64,
    background_pressure: f64,
) -> crate::term_sets::FlowTerms<2> {
    let continuity = scheme.density_method == sph_core::model::DensityMethod::Continuity;
    crate::term_sets::FlowTermChoice {
        continuity,
        viscosity: Some(viscosity),
        density_diffusion: (continuity && delta > 0.0)
            .then_some(sph_core::terms::DensityDiffusion { delta, sound_speed }),
        background_pressure: (background_pressure > 0.0).then_some(
            sph_core::terms::BackgroundPressure {
                pressure: background_pressure,
            },
        ),
        ..crate::term_sets::FlowTermChoice::default()
    }
    .terms()
}
