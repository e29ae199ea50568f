//! Estimates made before the first step, so a run that cannot fit this machine's memory or
//! cannot finish is refused with the estimate in the message (exit 2) instead of aborting on
//! an allocation or grinding on for years.
//!
//! Memory: bytes per particle measured on this code, as a fixed part plus a part per
//! neighbour within the support (peak resident size of `sph run` on the Couette scene, quintic
//! h = Δx: 2D at 1000 across, 503 000 particles, 607 MB; 3D at 60 across, 59 400 particles,
//! 191 MB — 1236 and 3296 bytes per particle at 28.3 and 113 lattice neighbours).
//! Time: the steps needed are at least `end_time / dt₀` (the first step: the viscous limit
//! is constant and the acoustic and force limits only shrink as the flow speeds up), and the
//! speed is taken as an optimistic [`OPTIMISTIC_PARTICLE_STEPS_PER_SECOND`], so the time
//! estimate is a lower bound: a refused run would truly take longer.

use crate::usage_error::UsageError;

/// Resident bytes per particle that do not depend on the neighbour count (state, rates,
/// integrator copies, grid and sort arrays).
const BYTES_PER_PARTICLE: f64 = 550.0;
/// Resident bytes per particle per neighbour within the support (the candidate half list
/// and the recorded pairs of a pass).
const BYTES_PER_NEIGHBOUR: f64 = 25.0;
/// Faster than this solver runs anywhere measured (≈ 1e7 particle-steps/s on two threads).
pub const OPTIMISTIC_PARTICLE_STEPS_PER_SECOND: f64 = 2e7;
/// Runs estimated (at the optimistic speed) to need longer than this are refused, s.
pub const LONGEST_RUN_SECONDS: f64 = 30.0 * 24.0 * 3600.0;

/// Particles within the support of one particle on a lattice of spacing Δx.
pub fn neighbours_within(dimension: usize, support_over_spacing: f64) -> f64 {
    if dimension == 3 {
        4.0 / 3.0 * std::f64::consts::PI * support_over_spacing.powi(3)
    } else {
        std::f64::consts::PI * support_over_spacing.powi(2)
    }
}

/// Estimated resident bytes of a run with `particles` and `neighbours` per particle.
pub fn memory_bytes(particles: f64, neighbours: f64) -> f64 {
    particles * (BYTES_PER_PARTICLE + BYTES_PER_NEIGHBOUR * neighbours)
}

/// The memory this machine has available now (`MemAvailable` of /proc/meminfo), bytes.
pub fn available_memory() -> Option<f64> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    let line = text
        .lines()
        .find(|line| line.starts_with("MemAvailable:"))?;
    let kib: f64 = line.split_whitespace().nth(1)?.parse().ok()?;
    Some(kib * 1024.0)
}

fn gib(bytes: f64) -> String {
    let gib = bytes / (1024.0 * 1024.0 * 1024.0);
    if gib < 1000.0 {
        format!("{gib:.3} GiB")
    } else {
        format!("{gib:.3e} GiB")
    }
}

/// Refuses `particles` that cannot be stored (ids are 32-bit) or would not fit the memory
/// available; `key`/`value` name what set the size (e.g. `--resolution`).
pub fn check_memory(
    key: &str,
    value: impl std::fmt::Display,
    particles: f64,
    neighbours: f64,
) -> Result<(), UsageError> {
    let needed = memory_bytes(particles, neighbours);
    let too_many = !(particles.is_finite() && particles <= f64::from(u32::MAX));
    let available = available_memory();
    let too_big = available.is_some_and(|available| needed > available);
    if too_many || too_big {
        let fits = available.map_or(String::new(), |available| {
            format!(", {} available now", gib(available))
        });
        return Err(UsageError::new(
            key,
            value,
            format!(
                "a run that fits this machine (≤ {} particles{fits})",
                u32::MAX
            ),
            format!(
                "it would need ≈ {particles:.3e} particles × {:.0} bytes ≈ {}: lower the \
                 resolution or shrink the domain",
                needed / particles.max(1.0),
                gib(needed)
            ),
        ));
    }
    Ok(())
}

/// Refuses a run whose step count makes it unable to finish: at least `end_time / first_step`
/// steps of `particles`, timed at the optimistic speed.
pub fn check_steps(
    particles: f64,
    first_step: f64,
    limit: impl std::fmt::Debug,
    end_time: f64,
) -> Result<(), UsageError> {
    let steps = end_time / first_step;
    let seconds = steps * particles / OPTIMISTIC_PARTICLE_STEPS_PER_SECOND;
    if !(first_step.is_finite() && first_step > 0.0) || seconds > LONGEST_RUN_SECONDS {
        return Err(UsageError::new(
            "time step",
            format!("dt = {first_step:.3e} s (set by the {limit:?} limit)"),
            format!(
                "a run that can finish: ≤ {:.0} days at {OPTIMISTIC_PARTICLE_STEPS_PER_SECOND:.0e} \
                 particle-steps/s",
                LONGEST_RUN_SECONDS / 86400.0
            ),
            format!(
                "end_time {end_time} s needs ≥ {steps:.3e} steps of {particles:.0} particles, \
                 ≥ {:.3e} days: check the viscosity, sound speed and forces (their units), or \
                 shorten end_time",
                seconds / 86400.0
            ),
        ));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_billion_particles_across_is_refused_with_the_estimate() {
        // ≈ 2·N² particles of a 2D channel at N = 1e9 across.
        let particles = 2.0 * 1e9_f64.powi(2);
        let error = check_memory(
            "--resolution",
            1_000_000_000,
            particles,
            neighbours_within(2, 3.0),
        )
        .expect_err("too big");
        assert!(error.message.contains("--resolution"), "{error}");
        assert!(error.message.contains("GiB"), "{error}");
    }

    #[test]
    fn a_step_of_femtoseconds_is_refused_as_unable_to_finish() {
        let error = check_steps(500.0, 3e-16, "Viscous", 0.1).expect_err("never finishes");
        assert!(error.message.contains("steps"), "{error}");
        check_steps(3520.0, 9.375e-5, "Fixed", 1.125).expect("the LAMMPS deck finishes");
    }
}
