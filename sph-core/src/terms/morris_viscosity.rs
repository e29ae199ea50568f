//! Morris, Fox & Zhu (1997) laminar viscosity.

use super::{Pair, PairTerm, ParticleRate};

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
    fn diffusivity(&self, reference_density: f64) -> f64 {
        self.dynamic_viscosity / reference_density
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("morris-viscosity");
    }
}
