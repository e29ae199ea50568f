//! Symmetric pressure gradient (paper eq. 14–15).

use super::{Pair, PairTerm, ParticleRate};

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
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("pressure-gradient");
    }
}
