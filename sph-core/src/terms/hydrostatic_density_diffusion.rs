//! δ-SPH density diffusion with the hydrostatic part removed (Fourtakas et al. 2019).

use super::{Pair, PairTerm, ParticleRate};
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
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("hydrostatic-density-diffusion");
    }
}
