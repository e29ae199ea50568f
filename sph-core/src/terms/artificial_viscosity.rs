//! Monaghan artificial viscosity (paper eq. 18–19).

use super::{Pair, PairTerm, ParticleRate};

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

impl<const D: usize> PairTerm<D> for ArtificialViscosity {
    const CHANGES_ENERGY: bool = false;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let pi = self.pi(pair);
        rate.acceleration -= pair.offset * (pair.mass_j * pi * pair.gradient_factor);
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("artificial-viscosity");
    }
}
