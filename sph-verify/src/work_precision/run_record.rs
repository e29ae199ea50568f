//! One run of one scheme at one resolution: its cost and its error, or why it failed.

/// Cost and accuracy of one run.
#[derive(Debug, Clone, PartialEq)]
pub struct RunRecord {
    /// Scheme name (kernel × walls × integrator, as the caller spells it).
    pub scheme: String,
    /// Resolution, e.g. particles across the channel.
    pub resolution: usize,
    /// Number of particles (fluid and wall).
    pub particles: usize,
    /// Time steps taken.
    pub steps: u64,
    /// Wall-clock time of the run, in s.
    pub wall_seconds: f64,
    /// Error against the reference; `None` when the run failed.
    pub error: Option<f64>,
    /// Why the run failed (for example the step error); `None` when it succeeded.
    pub failure: Option<String>,
}

impl RunRecord {
    /// The (wall seconds, error) point of a successful run: no failure, a finite positive
    /// time and a finite error. Other runs cannot be placed on a work-precision plot.
    pub fn point(&self) -> Option<(f64, f64)> {
        match (self.failure.as_ref(), self.error) {
            (None, Some(error))
                if error.is_finite()
                    && error >= 0.0
                    && self.wall_seconds.is_finite()
                    && self.wall_seconds > 0.0 =>
            {
                Some((self.wall_seconds, error))
            }
            _ => None,
        }
    }

    /// Particle-steps per wall second, a machine-speed figure comparable across runs.
    pub fn particle_steps_per_second(&self) -> f64 {
        self.particles as f64 * self.steps as f64 / self.wall_seconds
    }
}
