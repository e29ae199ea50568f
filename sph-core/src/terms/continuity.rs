//! Continuity density (paper eq. 16).

use super::lanes::dot;
use super::{Lanes, Pair, PairLanes, PairTerm, ParticleRate};

/// Paper eq. 16 (Monaghan 1992): dρᵢ/dt = Σⱼ mⱼ vᵢⱼ·∇ᵢWᵢⱼ, walls with their prescribed velocity.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct Continuity;

impl<const D: usize> PairTerm<D> for Continuity {
    const CHANGES_ENERGY: bool = false;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        self.accumulate_density(pair, &mut rate.density_rate);
    }
    /// Changes dρ/dt alone: nothing to add to the forces.
    #[inline(always)]
    fn accumulate_forces(&self, _pair: &Pair<D>, _rate: &mut ParticleRate<D>) {}
    #[inline(always)]
    fn accumulate_density(&self, pair: &Pair<D>, density_rate: &mut f64) {
        *density_rate +=
            pair.mass_j * pair.gradient_factor * pair.velocity_difference.dot(&pair.offset);
    }
    /// vⱼᵢ·∇ⱼWⱼᵢ = vᵢⱼ·∇ᵢWᵢⱼ: both particles get the same projection, each times the
    /// other's mass.
    #[inline(always)]
    fn accumulate_pair(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        self.accumulate_pair_density(pair, &mut rate_i.density_rate, &mut rate_j.density_rate);
    }
    #[inline(always)]
    fn accumulate_pair_forces(
        &self,
        _pair: &Pair<D>,
        _rate_i: &mut ParticleRate<D>,
        _rate_j: &mut ParticleRate<D>,
    ) {
    }
    #[inline(always)]
    fn accumulate_pair_density(&self, pair: &Pair<D>, rate_i: &mut f64, rate_j: &mut f64) {
        let projection = pair.gradient_factor * pair.velocity_difference.dot(&pair.offset);
        *rate_i += pair.mass_j * projection;
        *rate_j += pair.mass_i * projection;
    }
    density_only_lanes!();
    #[inline(always)]
    fn accumulate_pair_density_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut Lanes,
        rate_j: &mut Lanes,
    ) {
        let projection = pairs.gradient_factor * dot(&pairs.velocity_difference(), &pairs.offset);
        *rate_i += pairs.mass_j * projection;
        *rate_j += pairs.mass_i * projection;
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("continuity");
    }
}
