//! Heat conduction (the conduction part of paper eq. 17; Cleary & Monaghan 1999).

use super::{Pair, PairTerm, ParticleRate};

/// Cleary & Monaghan (1999): deᵢ/dt += Σⱼ mⱼ (κᵢ+κⱼ)(Tᵢ − Tⱼ) rᵢⱼ·∇ᵢWᵢⱼ / (ρᵢρⱼ(rᵢⱼ² + 0.01h²)),
/// T = e/c_v; for uniform κ, ρ this is (κ/ρ)∇²T.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeatConduction {
    /// Thermal conductivity κ, W/(m K) (per unit depth in 2D).
    pub conductivity: f64,
    /// Specific heat capacity c_v, J/(kg K).
    pub heat_capacity: f64,
}

impl<const D: usize> PairTerm<D> for HeatConduction {
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let fields = pair.fields;
        let h = pair.smoothing_length;
        let weight =
            pair.gradient_factor * pair.distance_squared / (pair.distance_squared + 0.01 * h * h);
        rate.energy_rate += pair.mass_j
            * 2.0
            * self.conductivity
            * (fields.temperature[pair.i] - fields.temperature[pair.j])
            * weight
            * (fields.inverse_density[pair.i] * fields.inverse_density[pair.j]);
    }
    fn diffusivity(&self, reference_density: f64) -> f64 {
        self.conductivity / (reference_density * self.heat_capacity)
    }
    fn needs_temperature(&self) -> bool {
        true
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("heat-conduction");
    }
}
