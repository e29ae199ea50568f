//! Energy equation: pressure work and artificial-viscous heating (paper eq. 10 and 17).

use super::{ArtificialViscosity, Pair, PairTerm, ParticleRate};

/// Paper eq. 17 (Monaghan 1992): deᵢ/dt = ½ Σⱼ mⱼ (pᵢ/ρᵢ² + pⱼ/ρⱼ² + Πᵢⱼ) vᵢⱼ·∇ᵢWᵢⱼ, with Πᵢⱼ
/// from the scene's artificial viscosity (none: Π = 0).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct EnergyEquation {
    /// The artificial viscosity whose heating enters the energy equation.
    pub artificial_viscosity: Option<ArtificialViscosity>,
}

impl<const D: usize> PairTerm<D> for EnergyEquation {
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let fields = pair.fields;
        let pi = self
            .artificial_viscosity
            .map_or(0.0, |viscosity| viscosity.pi(pair));
        let pressure_sum = fields.pressure_over_density_squared[pair.i]
            + fields.pressure_over_density_squared[pair.j]
            + pi;
        rate.energy_rate += 0.5
            * pair.mass_j
            * pressure_sum
            * pair.gradient_factor
            * pair.velocity_difference.dot(&pair.offset);
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("energy-equation");
    }
}
