//! The background-pressure acceleration of the transport-velocity formulation.

use super::{Pair, PairLanes, PairTerm, ParticleRate, RateLanes};

/// The name of the rates' extra vector when it is the transport acceleration â
/// ([`TransportVelocity`]); an integrator that reads it drifts with ṽ = v + ½dt·â.
pub const TRANSPORT_ACCELERATION: &str = "transport-acceleration";

/// Adami, Hu & Adams (2013, JCP 241) eq. 13: the acceleration a uniform background pressure
/// p_b would give, âᵢ = −(1/mᵢ) Σⱼ (Vᵢ² + Vⱼ²) p_b ∇ᵢWᵢⱼ with V = m/ρ, written into the
/// rates' extra vector ([`ParticleRate::auxiliary`], named [`TRANSPORT_ACCELERATION`]),
/// not into the acceleration: the particles are advected with the transport velocity
/// ṽ = v + ½dt·â ([`crate::integrator::KickDriftKick`] drifts with it, and a continuity
/// density follows the divergence of ṽ, the velocity the particles move with), their
/// momentum is not changed. â is zero on a uniform arrangement and points away from where particles
/// crowd, so the transport velocity keeps the arrangement uniform while the flow shears it.
///
/// The artificial stress of Adami et al. (the momentum carried by ṽ − v, of order ½dt·â) is
/// left out. Use it only without free surfaces: at a surface it draws particles outward.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TransportVelocity {
    /// p_b, Pa (Adami et al.: ρ0 c0²).
    pub background_pressure: f64,
}

impl<const D: usize> PairTerm<D> for TransportVelocity {
    const CHANGES_ENERGY: bool = false;
    const WRITES_AUXILIARY: bool = true;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        let fields = pair.fields;
        let volume_i = pair.mass_i * fields.inverse_density[pair.i];
        let volume_j = pair.mass_j * fields.inverse_density[pair.j];
        let sum =
            self.background_pressure * (volume_i * volume_i + volume_j * volume_j) / pair.mass_i;
        rate.auxiliary -= pair.offset * (sum * pair.gradient_factor);
    }
    /// âⱼ gets the opposite of âᵢ times mᵢ/mⱼ.
    #[inline(always)]
    fn accumulate_pair(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        let fields = pair.fields;
        let volume_i = pair.mass_i * fields.inverse_density[pair.i];
        let volume_j = pair.mass_j * fields.inverse_density[pair.j];
        let common = self.background_pressure
            * (volume_i * volume_i + volume_j * volume_j)
            * pair.gradient_factor;
        rate_i.auxiliary -= pair.offset * (common / pair.mass_i);
        rate_j.auxiliary += pair.offset * (common / pair.mass_j);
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
        let volume_i = pairs.mass_i * fields.inverse_density[pairs.i];
        let volume_j = pairs.mass_j * pairs.of_j(fields.inverse_density);
        let common = self.background_pressure
            * (volume_i * volume_i + volume_j * volume_j)
            * pairs.gradient_factor;
        let (factor_i, factor_j) = (common / pairs.mass_i, common / pairs.mass_j);
        for axis in 0..D {
            rate_i.auxiliary[axis] -= pairs.offset[axis] * factor_i;
            rate_j.auxiliary[axis] += pairs.offset[axis] * factor_j;
        }
    }
    forces_only_lanes!();
    fn auxiliary_name(&self, out: &mut Vec<&'static str>) {
        out.push(TRANSPORT_ACCELERATION);
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("transport-velocity");
    }
}
