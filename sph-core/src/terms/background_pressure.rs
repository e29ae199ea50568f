//! A constant background pressure in the symmetric pressure gradient.

use super::{Pair, PairLanes, PairTerm, ParticleRate, RateLanes};

/// dvᵢ/dt += −Σⱼ mⱼ p_b (1/ρᵢ² + 1/ρⱼ²) ∇ᵢWᵢⱼ: the symmetric gradient of eq. 14–15 with every
/// pressure raised by p_b (Morris, Fox & Zhu 1997 §2.4). Zero for a uniform lattice and no
/// force on the flow, but it keeps pressures positive, so particles are not drawn into clumps
/// where the flow's own pressure is negative (the tensile instability: plain WCSPH clumps to
/// 0.58 Δx in the Taylor–Green vortex by t = 0.1 L/U without it, measured).
/// Use it only without free surfaces: at a surface it pushes particles out.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BackgroundPressure {
    /// p_b, Pa.
    pub pressure: f64,
}

impl<const D: usize> PairTerm<D> for BackgroundPressure {
    const CHANGES_ENERGY: bool = false;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let fields = pair.fields;
        let density_i = fields.density[pair.i];
        let density_j = fields.density[pair.j];
        let sum = self.pressure * (1.0 / (density_i * density_i) + 1.0 / (density_j * density_j));
        rate.acceleration -= pair.offset * (pair.mass_j * sum * pair.gradient_factor);
    }
    /// Each half as [`PairTerm::accumulate`] computes it, the j half from the swapped pair's
    /// operands (−rᵢⱼ, the densities exchanged, mᵢ).
    #[inline(always)]
    fn accumulate_pair_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        let fields = pairs.fields;
        let density_i = fields.density[pairs.i];
        let density_j = pairs.of_j(fields.density);
        let inverse_i = 1.0 / (density_i * density_i);
        let inverse_j = 1.0 / (density_j * density_j);
        let sum_i = self.pressure * (inverse_i + inverse_j);
        let sum_j = self.pressure * (inverse_j + inverse_i);
        let factor_i = pairs.mass_j * sum_i * pairs.gradient_factor;
        let factor_j = pairs.mass_i * sum_j * pairs.gradient_factor;
        for axis in 0..D {
            rate_i.acceleration[axis] -= pairs.offset[axis] * factor_i;
            rate_j.acceleration[axis] -= -pairs.offset[axis] * factor_j;
        }
    }
    forces_only_lanes!();
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("background-pressure");
    }
}
