//! δ-SPH density diffusion with the hydrostatic part removed (Fourtakas et al. 2019).

use super::lanes::{Mask, dot};
use super::{Lanes, Pair, PairLanes, PairTerm, ParticleRate, VectorLanes};
use crate::dimension::Vector;

/// Fourtakas, Vacondio, Domínguez & Rogers (2019, Comput. Fluids 190, eq. 11–13), the
/// Molteni–Colagrossi term applied to the dynamic density only:
/// dρᵢ/dt += δ h c0 Σⱼ 2((ρⱼ − ρᵢ) − (ρⱼᴴ − ρᵢᴴ)) (rⱼᵢ·∇ᵢWᵢⱼ)/(rᵢⱼ² + 0.01h²) mⱼ/ρⱼ, with the
/// hydrostatic difference ρⱼᴴ − ρᵢᴴ = ρ̄ g·(xⱼ − xᵢ)/c̄², ρ̄ = (ρᵢ+ρⱼ)/2, c̄² = (cᵢ²+cⱼ²)/2 with
/// the local sound speeds (dp/dρ = c²; second order in the pair's density difference, where
/// Fourtakas's ρ0 and c0 leave a 5 % residual at the bottom of a Mach 0.1 column), fluid
/// neighbours only. Plain δ-SPH diffuses the hydrostatic density gradient itself and lets a
/// column at rest drift from ρ0 g (H − y) (measured: 7 % relative L2 in the still-water tank
/// at δ = 0.1); this form leaves a hydrostatic state untouched.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HydrostaticDensityDiffusion<const D: usize> {
    /// δ, dimensionless (0.1 is usual).
    pub delta: f64,
    /// Reference sound speed c0, m/s.
    pub sound_speed: f64,
    /// Gravity (the body force per unit mass), m/s².
    pub gravity: Vector<D>,
}

impl<const D: usize> PairTerm<D> for HydrostaticDensityDiffusion<D> {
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
        if !pair.j_is_fluid {
            return;
        }
        let fields = pair.fields;
        let h = pair.smoothing_length;
        // rⱼᵢ·∇ᵢWᵢⱼ = −F r².
        let projection =
            -pair.gradient_factor * pair.distance_squared / (pair.distance_squared + 0.01 * h * h);
        let density_i = fields.density[pair.i];
        let density_j = fields.density[pair.j];
        // pⱼᴴ − pᵢᴴ = ρ̄ g·(xⱼ − xᵢ) = −ρ̄ g·offset, and Δρ = Δp/c².
        let mean_density = 0.5 * (density_i + density_j);
        let sound_i = fields.sound_speed[pair.i];
        let sound_j = fields.sound_speed[pair.j];
        let mean_sound_squared = 0.5 * (sound_i * sound_i + sound_j * sound_j);
        let hydrostatic_difference =
            -mean_density * self.gravity.dot(&pair.offset) / mean_sound_squared;
        *density_rate += self.delta
            * h
            * self.sound_speed
            * 2.0
            * (density_j - density_i - hydrostatic_difference)
            * projection
            * pair.mass_j
            / density_j;
    }
    density_only_lanes!();
    /// Each half as [`PairTerm::accumulate_density`] computes it, the j half from the swapped
    /// pair's operands (−rᵢⱼ, the densities and sound speeds exchanged, mᵢ).
    #[inline(always)]
    fn accumulate_pair_density_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut Lanes,
        rate_j: &mut Lanes,
    ) {
        let fields = pairs.fields;
        let density_i = Lanes::splat(fields.density[pairs.i]);
        let density_j = pairs.of_j(fields.density);
        let sound_i = Lanes::splat(fields.sound_speed[pairs.i]);
        let sound_j = pairs.of_j(fields.sound_speed);
        let to_i = self.rate_lanes(
            pairs,
            &pairs.offset,
            [density_i, density_j],
            [sound_i, sound_j],
            pairs.mass_j,
        );
        // A wall neighbour adds nothing to i (−0.0 is the additive identity); a wall i
        // takes nothing from its neighbours.
        *rate_i += Lanes::select(Mask::new(pairs.j_is_fluid()), to_i, Lanes::splat(-0.0));
        if pairs.i_is_fluid {
            let reversed: VectorLanes<D> = pairs.offset.map(|component| -component);
            *rate_j += self.rate_lanes(
                pairs,
                &reversed,
                [density_j, density_i],
                [sound_j, sound_i],
                Lanes::splat(pairs.mass_i),
            );
        }
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("hydrostatic-density-diffusion");
    }
}

impl<const D: usize> HydrostaticDensityDiffusion<D> {
    /// [`PairTerm::accumulate_density`]'s contribution on lanes, operation for operation:
    /// `offset` = xᵢ − xⱼ, `densities` and `sound_speeds` = [i's, j's], `mass_j` the
    /// neighbour's mass (the pair's wall test left to the caller).
    #[inline(always)]
    fn rate_lanes(
        &self,
        pairs: &PairLanes<D>,
        offset: &VectorLanes<D>,
        [density_i, density_j]: [Lanes; 2],
        [sound_i, sound_j]: [Lanes; 2],
        mass_j: Lanes,
    ) -> Lanes {
        let h = pairs.smoothing_length;
        let squared = pairs.distance_squared;
        let projection = -pairs.gradient_factor * squared / (squared + 0.01 * h * h);
        let mean_density = 0.5 * (density_i + density_j);
        let mean_sound_squared = 0.5 * (sound_i * sound_i + sound_j * sound_j);
        let gravity: VectorLanes<D> = std::array::from_fn(|axis| Lanes::splat(self.gravity[axis]));
        let hydrostatic_difference = -mean_density * dot(&gravity, offset) / mean_sound_squared;
        self.delta
            * h
            * self.sound_speed
            * 2.0
            * (density_j - density_i - hydrostatic_difference)
            * projection
            * mass_j
            / density_j
    }
}
