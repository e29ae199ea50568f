//! The pre-run summary: what a set-up implies before it runs.

use sph_core::time_step::TimeStepLimit;

/// Dimensionless numbers, sizes and the time step of a run, printed before it starts.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct PreRunSummary {
    /// Case name.
    pub case: String,
    /// Reynolds number U L / ν.
    pub reynolds: f64,
    /// Mach number U / c0.
    pub mach: f64,
    /// Froude number U / √(g L), when gravity acts.
    pub froude: Option<f64>,
    /// Viscous diffusion time L²/ν, s (the time to reach a steady state is a few of these/π²).
    pub diffusion_time: Option<f64>,
    /// Fluid particles.
    pub fluid_particles: usize,
    /// Wall particles.
    pub wall_particles: usize,
    /// Mean neighbours per fluid particle.
    pub neighbours_per_particle: f64,
    /// First time step, s.
    pub time_step: f64,
    /// Which limit set it.
    pub time_step_limit: TimeStepLimit,
    /// Remarks on the set-up (e.g. a published parameter set that is not laminar).
    pub remarks: Vec<String>,
}

impl std::fmt::Display for PreRunSummary {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        // No viscosity (an inviscid scene, a gas) leaves no Reynolds number to tell.
        match self.reynolds.is_nan() {
            true => write!(f, "{}: inviscid, Ma = {:.3e}", self.case, self.mach)?,
            false => write!(
                f,
                "{}: Re = {:.3e}, Ma = {:.3e}",
                self.case, self.reynolds, self.mach
            )?,
        }
        if let Some(froude) = self.froude {
            write!(f, ", Fr = {froude:.3e}")?;
        }
        if let Some(time) = self.diffusion_time {
            write!(f, ", L²/ν = {time:.3e} s")?;
        }
        write!(
            f,
            "; {} fluid + {} wall particles, {:.1} neighbours/particle; dt = {:.3e} s ({:?} limit)",
            self.fluid_particles,
            self.wall_particles,
            self.neighbours_per_particle,
            self.time_step,
            self.time_step_limit
        )?;
        for remark in &self.remarks {
            write!(f, "\n  note: {remark}")?;
        }
        Ok(())
    }
}
