//! δ-SPH density diffusion (Molteni & Colagrossi 2009).

use super::lanes::Mask;
use super::{Lanes, Pair, PairLanes, PairTerm, ParticleRate};

/// Molteni & Colagrossi (2009): dρᵢ/dt += δ h c0 Σⱼ 2(ρⱼ − ρᵢ) (rⱼᵢ·∇ᵢWᵢⱼ)/(rᵢⱼ² + 0.01h²) mⱼ/ρⱼ,
/// fluid neighbours only (a wall's extrapolated density carries the hydrostatic jump).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DensityDiffusion {
    /// δ, dimensionless (0.1 is usual).
    pub delta: f64,
    /// Reference sound speed c0, m/s.
    pub sound_speed: f64,
}

impl<const D: usize> PairTerm<D> for DensityDiffusion {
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
        *density_rate += self.delta
            * h
            * self.sound_speed
            * 2.0
            * (density_j - density_i)
            * projection
            * pair.mass_j
            / density_j;
    }
    density_only_lanes!();
    #[inline(always)]
    fn accumulate_pair_density_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut Lanes,
        rate_j: &mut Lanes,
    ) {
        let fields = pairs.fields;
        let h = pairs.smoothing_length;
        let squared = pairs.distance_squared;
        let projection = -pairs.gradient_factor * squared / (squared + 0.01 * h * h);
        let density_i = fields.density[pairs.i];
        let density_j = pairs.of_j(fields.density);
        let scale = self.delta * h * self.sound_speed * 2.0;
        // A wall neighbour adds nothing to i (−0.0 is the additive identity); a wall i
        // takes nothing from its neighbours.
        let to_i = scale * (density_j - density_i) * projection * pairs.mass_j / density_j;
        *rate_i += Lanes::select(Mask::new(pairs.j_is_fluid()), to_i, Lanes::splat(-0.0));
        if pairs.i_is_fluid {
            *rate_j += scale * (density_i - density_j) * projection * pairs.mass_i / density_i;
        }
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("density-diffusion");
    }
}
