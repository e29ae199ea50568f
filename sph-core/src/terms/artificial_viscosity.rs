//! Monaghan artificial viscosity (paper eq. 18–19).

use super::lanes::dot;
use super::{Lanes, Pair, PairLanes, PairTerm, ParticleRate, RateLanes};

/// Monaghan (1992), paper eq. 18–19: dvᵢ/dt = −Σⱼ mⱼ Πᵢⱼ ∇ᵢWᵢⱼ with
/// Πᵢⱼ = −α h (cᵢ+cⱼ)/(ρᵢ+ρⱼ) · vᵢⱼ·rᵢⱼ/(rᵢⱼ² + εh²) for approaching pairs (vᵢⱼ·rᵢⱼ < 0), else 0.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ArtificialViscosity {
    /// α, dimensionless (0.01–1).
    pub alpha: f64,
    /// ε, dimensionless (≈ 0.01).
    pub epsilon: f64,
}

impl ArtificialViscosity {
    /// Πᵢⱼ for a pair.
    #[inline(always)]
    pub fn pi<const D: usize>(&self, pair: &Pair<D>) -> f64 {
        let approach = pair.velocity_difference.dot(&pair.offset);
        if approach >= 0.0 {
            return 0.0;
        }
        let fields = pair.fields;
        let h = pair.smoothing_length;
        -self.alpha * h * (fields.sound_speed[pair.i] + fields.sound_speed[pair.j])
            / (fields.density[pair.i] + fields.density[pair.j])
            * approach
            / (pair.distance_squared + self.epsilon * h * h)
    }
}

impl ArtificialViscosity {
    /// [`ArtificialViscosity::pi`] on lanes, given each pair's vᵢⱼ·rᵢⱼ (`approach`).
    #[inline(always)]
    pub(crate) fn pi_lanes<const D: usize>(&self, pairs: &PairLanes<D>, approach: Lanes) -> Lanes {
        let fields = pairs.fields;
        let h = pairs.smoothing_length;
        let sound_speed = fields.sound_speed[pairs.i] + pairs.of_j(fields.sound_speed);
        let density = fields.density[pairs.i] + pairs.of_j(fields.density);
        let pi = -self.alpha * h * sound_speed / density * approach
            / (pairs.distance_squared + self.epsilon * h * h);
        Lanes::select(approach.at_least(0.0), Lanes::splat(0.0), pi)
    }
}

impl<const D: usize> PairTerm<D> for ArtificialViscosity {
    const CHANGES_ENERGY: bool = false;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let pi = self.pi(pair);
        rate.acceleration -= pair.offset * (pair.mass_j * pi * pair.gradient_factor);
    }
    #[inline(always)]
    fn accumulate_pair_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        // Πᵢⱼ = Πⱼᵢ bit for bit: the swapped pair's vⱼᵢ·rⱼᵢ = (−vᵢⱼ)·(−rᵢⱼ) and its sums of
        // sound speeds and densities are the same numbers.
        let pi = self.pi_lanes(pairs, dot(&pairs.velocity_difference(), &pairs.offset));
        let factor_i = pairs.mass_j * pi * pairs.gradient_factor;
        let factor_j = pairs.mass_i * pi * pairs.gradient_factor;
        for axis in 0..D {
            rate_i.acceleration[axis] -= pairs.offset[axis] * factor_i;
            rate_j.acceleration[axis] -= -pairs.offset[axis] * factor_j;
        }
    }
    forces_only_lanes!();
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("artificial-viscosity");
    }
}
