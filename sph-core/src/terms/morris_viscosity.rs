//! Morris, Fox & Zhu (1997) laminar viscosity.

use super::{Pair, PairLanes, PairTerm, ParticleRate, RateLanes};

/// Morris et al. (1997) eq. 8: dvᵢ/dt = Σⱼ mⱼ (μᵢ+μⱼ) rᵢⱼ·∇ᵢWᵢⱼ vᵢⱼ / (ρᵢρⱼ(rᵢⱼ² + η²)),
/// η² = `regularisation` · h². LAMMPS uses η = 0; Morris chose η² = 0.01 h². The velocity of j
/// is the one viscosity sees (Adami walls: the mirrored no-slip velocity).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MorrisViscosity {
    /// Dynamic viscosity μ, Pa·s (per unit depth in 2D: ρ0 ν).
    pub dynamic_viscosity: f64,
    /// η²/h², dimensionless.
    pub regularisation: f64,
}

impl<const D: usize> PairTerm<D> for MorrisViscosity {
    const CHANGES_ENERGY: bool = false;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let fields = pair.fields;
        let eta_squared = self.regularisation * pair.smoothing_length * pair.smoothing_length;
        // rᵢⱼ·∇ᵢWᵢⱼ = F r².
        let weight =
            pair.gradient_factor * pair.distance_squared / (pair.distance_squared + eta_squared);
        let velocity_difference = fields.viscous_velocity[pair.i] - fields.viscous_velocity[pair.j];
        let coefficient = pair.mass_j
            * 2.0
            * self.dynamic_viscosity
            * weight
            * (fields.inverse_density[pair.i] * fields.inverse_density[pair.j]);
        rate.acceleration += velocity_difference * coefficient;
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
        let eta_squared = self.regularisation * pair.smoothing_length * pair.smoothing_length;
        let weight =
            pair.gradient_factor * pair.distance_squared / (pair.distance_squared + eta_squared);
        let velocity_difference = fields.viscous_velocity[pair.i] - fields.viscous_velocity[pair.j];
        let common = 2.0
            * self.dynamic_viscosity
            * weight
            * (fields.inverse_density[pair.i] * fields.inverse_density[pair.j]);
        rate_i.acceleration += velocity_difference * (pair.mass_j * common);
        rate_j.acceleration -= velocity_difference * (pair.mass_i * common);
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
        let fields = pairs.fields;
        let eta_squared = self.regularisation * pairs.smoothing_length * pairs.smoothing_length;
        let squared = pairs.distance_squared;
        let weight = pairs.gradient_factor * squared / (squared + eta_squared);
        let velocity_j = pairs.vector_of_j(fields.viscous_velocity);
        let velocity_i = fields.viscous_velocity[pairs.i];
        let inverse_density = fields.inverse_density[pairs.i] * pairs.of_j(fields.inverse_density);
        let common = 2.0 * self.dynamic_viscosity * weight * inverse_density;
        let (factor_i, factor_j) = (pairs.mass_j * common, pairs.mass_i * common);
        for axis in 0..D {
            let velocity_difference = velocity_i[axis] - velocity_j[axis];
            rate_i.acceleration[axis] += velocity_difference * factor_i;
            rate_j.acceleration[axis] -= velocity_difference * factor_j;
        }
    }
    forces_only_lanes!();
    fn diffusivity(&self, reference_density: f64) -> f64 {
        self.dynamic_viscosity / reference_density
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("morris-viscosity");
    }
}
