//! Heat conduction with a chosen regularisation η² (Cleary & Monaghan 1999).

use super::{Pair, PairLanes, PairTerm, ParticleRate, RateLanes};

/// Cleary & Monaghan (1999) with η² = `regularisation` · h²:
/// deᵢ/dt += Σⱼ mⱼ (κᵢ+κⱼ)(Tᵢ − Tⱼ) rᵢⱼ·∇ᵢWᵢⱼ / (ρᵢρⱼ(rᵢⱼ² + η²)), T = e/c_v.
/// [`super::HeatConduction`] fixes η² = 0.01 h², which makes the conductivity about 1 % low on
/// a lattice: a temperature step then stops converging at 7e-4 relative L2 (measured in the
/// heat-conduction slab, quintic kernel, h = Δx). η² = 1e-4 h² lowers that floor as it does
/// for the Morris viscosity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RegularisedHeatConduction {
    /// Thermal conductivity κ, W/(m K) (per unit depth in 2D).
    pub conductivity: f64,
    /// Specific heat capacity c_v, J/(kg K).
    pub heat_capacity: f64,
    /// η²/h², dimensionless (Cleary & Monaghan: 0.01).
    pub regularisation: f64,
}

impl<const D: usize> PairTerm<D> for RegularisedHeatConduction {
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let fields = pair.fields;
        let h = pair.smoothing_length;
        let eta_squared = self.regularisation * h * h;
        let weight =
            pair.gradient_factor * pair.distance_squared / (pair.distance_squared + eta_squared);
        rate.energy_rate += pair.mass_j
            * 2.0
            * self.conductivity
            * (fields.temperature[pair.i] - fields.temperature[pair.j])
            * weight
            / (fields.density[pair.i] * fields.density[pair.j]);
    }
    /// Each half as [`PairTerm::accumulate`] computes it, the j half from the swapped pair's
    /// operands (the temperatures and densities exchanged, mᵢ).
    #[inline(always)]
    fn accumulate_pair_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        let fields = pairs.fields;
        let h = pairs.smoothing_length;
        let eta_squared = self.regularisation * h * h;
        let squared = pairs.distance_squared;
        let weight = pairs.gradient_factor * squared / (squared + eta_squared);
        let (temperature_i, temperature_j) =
            (fields.temperature[pairs.i], pairs.of_j(fields.temperature));
        let (density_i, density_j) = (fields.density[pairs.i], pairs.of_j(fields.density));
        let scale_i = pairs.mass_j * 2.0 * self.conductivity;
        let scale_j = pairs.mass_i * 2.0 * self.conductivity;
        rate_i.energy_rate +=
            scale_i * (temperature_i - temperature_j) * weight / (density_i * density_j);
        rate_j.energy_rate +=
            scale_j * (temperature_j - temperature_i) * weight / (density_j * density_i);
    }
    forces_only_lanes!();
    fn diffusivity(&self, reference_density: f64) -> f64 {
        self.conductivity / (reference_density * self.heat_capacity)
    }
    fn needs_temperature(&self) -> bool {
        true
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("regularised-heat-conduction");
    }
}
