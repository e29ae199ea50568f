//! The surge front of a dam break, read from the particles as the experiments read it (the
//! leading edge of the water tongue on the floor), or as the rightmost fluid particle.

use serde::{Deserialize, Serialize};
use sph_core::{ParticleKind, Particles};

/// How the surge front Z is read from the particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrontDefinition {
    /// What the experiments measured: the leading edge of the water tongue on the floor. The
    /// fluid particles of the first two layers (centre below 2Δx) are walked in x from the back
    /// wall; the front is the last one reached without a gap wider than 2Δx, plus Δx/2. A
    /// droplet thrown ahead of the tongue, or a particle off the floor, does not count.
    FloorTongue,
    /// The rightmost fluid particle anywhere, plus Δx/2.
    RightmostParticle,
}

impl FrontDefinition {
    /// Z (m) of `particles` on a lattice of `spacing`.
    pub fn front(self, particles: &Particles<2>, spacing: f64) -> f64 {
        let fluid = (0..particles.len()).filter(|&k| particles.kind[k] == ParticleKind::Fluid);
        match self {
            FrontDefinition::RightmostParticle => {
                fluid
                    .map(|k| particles.position[k][0])
                    .fold(f64::NEG_INFINITY, f64::max)
                    + 0.5 * spacing
            }
            FrontDefinition::FloorTongue => {
                let mut floor: Vec<f64> = fluid
                    .filter(|&k| particles.position[k][1] < 2.0 * spacing)
                    .map(|k| particles.position[k][0])
                    .collect();
                floor.sort_by(f64::total_cmp);
                let Some(&first) = floor.first() else {
                    return f64::NAN;
                };
                let mut edge = first;
                for &x in &floor[1..] {
                    if x - edge > 2.0 * spacing {
                        break;
                    }
                    edge = x;
                }
                edge + 0.5 * spacing
            }
        }
    }
}
