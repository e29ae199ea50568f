//! Continuity density (paper eq. 16).

use super::{Pair, PairTerm, ParticleRate};

/// Paper eq. 16 (Monaghan 1992): dρᵢ/dt = Σⱼ mⱼ vᵢⱼ·∇ᵢWᵢⱼ, walls with their prescribed velocity.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Continuity;

impl<const D: usize> PairTerm<D> for Continuity {
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        self.accumulate_density(pair, &mut rate.density_rate);
    }
    #[inline(always)]
    fn accumulate_density(&self, pair: &Pair<D>, density_rate: &mut f64) {
        *density_rate +=
            pair.mass_j * pair.gradient_factor * pair.velocity_difference.dot(&pair.offset);
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("continuity");
    }
}
