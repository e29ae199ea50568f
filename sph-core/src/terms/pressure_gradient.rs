//! Symmetric pressure gradient (paper eq. 14–15).

use super::{Pair, PairLanes, PairTerm, ParticleRate, RateLanes};

/// Monaghan (1992), paper eq. 14–15: dvᵢ/dt = −Σⱼ mⱼ (pᵢ/ρᵢ² + pⱼ/ρⱼ²) ∇ᵢWᵢⱼ.
/// Antisymmetric in (i, j), so it conserves linear momentum exactly.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct PressureGradient;

impl<const D: usize> PairTerm<D> for PressureGradient {
    const CHANGES_ENERGY: bool = false;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let fields = pair.fields;
        let pressure_sum = fields.pressure_over_density_squared[pair.i]
            + fields.pressure_over_density_squared[pair.j];
        rate.acceleration -= pair.offset * (pair.mass_j * pressure_sum * pair.gradient_factor);
    }
    /// aⱼ gets the opposite of aᵢ with mᵢ in place of mⱼ.
    #[inline(always)]
    fn accumulate_pair(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        let fields = pair.fields;
        let common = (fields.pressure_over_density_squared[pair.i]
            + fields.pressure_over_density_squared[pair.j])
            * pair.gradient_factor;
        rate_i.acceleration -= pair.offset * (pair.mass_j * common);
        rate_j.acceleration += pair.offset * (pair.mass_i * common);
    }
    #[inline(always)]
    fn accumulate_pair_forces(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        self.accumulate_pair(pair, rate_i, rate_j);
    }
    #[inline(always)]
    fn accumulate_pair_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        let over_squared = pairs.fields.pressure_over_density_squared;
        let common = (over_squared[pairs.i] + pairs.of_j(over_squared)) * pairs.gradient_factor;
        let (factor_i, factor_j) = (pairs.mass_j * common, pairs.mass_i * common);
        for axis in 0..D {
            rate_i.acceleration[axis] -= pairs.offset[axis] * factor_i;
            rate_j.acceleration[axis] += pairs.offset[axis] * factor_j;
        }
    }
    forces_only_lanes!();
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("pressure-gradient");
    }
}
