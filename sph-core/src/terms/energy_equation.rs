//! Energy equation: pressure work and artificial-viscous heating (paper eq. 10 and 17).

use super::lanes::dot;
use super::{ArtificialViscosity, Lanes, Pair, PairLanes, PairTerm, ParticleRate, RateLanes};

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
    /// Each half as [`PairTerm::accumulate`] computes it: the swapped pair has the same Πᵢⱼ
    /// and vᵢⱼ·rᵢⱼ, bit for bit ((−vᵢⱼ)·(−rᵢⱼ)), and the sum of p/ρ² in the other order.
    #[inline(always)]
    fn accumulate_pair_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        let over_squared = pairs.fields.pressure_over_density_squared;
        let approach = dot(&pairs.velocity_difference(), &pairs.offset);
        let pi = self
            .artificial_viscosity
            .map_or(Lanes::splat(0.0), |viscosity| {
                viscosity.pi_lanes(pairs, approach)
            });
        let (own, other) = (over_squared[pairs.i], pairs.of_j(over_squared));
        let sum_i = own + other + pi;
        let sum_j = other + own + pi;
        rate_i.energy_rate += 0.5 * pairs.mass_j * sum_i * pairs.gradient_factor * approach;
        rate_j.energy_rate += 0.5 * pairs.mass_i * sum_j * pairs.gradient_factor * approach;
    }
    forces_only_lanes!();
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("energy-equation");
    }
}
