//! Four pairs of one row at once: the pair passes hand the terms [`PAIR_LANES`] consecutive
//! hits of a row as one [`PairLanes`], each quantity a [`Lanes`] of four f64 (structure of
//! arrays), so that a term's arithmetic runs on all four in vector registers.
//!
//! Lane l of a pair pass's sums is the sum over hits l, l + 4, l + 8, … of the row (the order
//! of the scalar lane sums, see `model::lane_sum`), so a term evaluated on lanes gives, lane by
//! lane, the bits the scalar [`PairTerm::accumulate_pair`] gives: a lane implementation does
//! the scalar one's operations in the scalar one's order (IEEE arithmetic is exact per
//! operation; only the grouping of sums and products matters). The defaults run the scalar
//! terms lane by lane; `lanes_match_the_scalar_terms_bit_for_bit` in the terms' tests holds
//! every implementation to that.

use std::ops::{Add, AddAssign, Div, Mul, Neg, Sub, SubAssign};

use wide::{CmpGe, CmpGt, CmpLt, f64x4};

use super::{FieldsView, Pair, ParticleRate};
use crate::dimension::Vector;
use crate::particles::ParticleKind;

/// How many pairs a [`PairLanes`] holds.
pub const PAIR_LANES: usize = 4;

/// Four f64, one per pair of a [`PairLanes`]; arithmetic lane by lane, each operation the
/// IEEE one of the scalar code (`wide`'s vectors: AVX registers where the build targets them,
/// two SSE2 halves otherwise; negation flips the sign bit, as the scalar `-x` does).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lanes(f64x4);

impl Lanes {
    /// `value` in every lane.
    #[inline(always)]
    pub fn splat(value: f64) -> Self {
        Self(f64x4::splat(value))
    }

    /// Lane l is `f(l)`.
    #[inline(always)]
    pub fn from_fn(f: impl FnMut(usize) -> f64) -> Self {
        Self(f64x4::new(std::array::from_fn(f)))
    }

    /// Lane l.
    #[inline(always)]
    pub fn lane(&self, l: usize) -> f64 {
        self.0.as_array_ref()[l]
    }

    /// Lanes 0–3 are `values[0..4]` (one vector load).
    #[inline(always)]
    pub(crate) fn from_slice(values: &[f64]) -> Self {
        let values: [f64; PAIR_LANES] = std::array::from_fn(|l| values[l]);
        Self(f64x4::new(values))
    }

    /// The four lanes.
    #[inline(always)]
    pub(crate) fn to_array(self) -> [f64; PAIR_LANES] {
        self.0.to_array()
    }

    /// Sets lane l to `value`.
    #[inline(always)]
    pub fn set_lane(&mut self, l: usize, value: f64) {
        self.0.as_array_mut()[l] = value;
    }

    /// Lane l is `yes[l]` where `mask[l]`, `no[l]` elsewhere.
    #[inline(always)]
    pub fn select(mask: Mask, yes: Self, no: Self) -> Self {
        Self(mask.0.blend(yes.0, no.0))
    }

    /// Whether each lane is ≥ `bound` (false for NaN, as the scalar comparison).
    #[inline(always)]
    pub fn at_least(self, bound: f64) -> Mask {
        Mask(self.0.cmp_ge(f64x4::splat(bound)))
    }

    /// Whether each lane is > `bound` (false for NaN).
    #[inline(always)]
    pub fn greater_than(self, bound: f64) -> Mask {
        Mask(self.0.cmp_gt(f64x4::splat(bound)))
    }

    /// Whether each lane is < `bound` (false for NaN).
    #[inline(always)]
    pub fn less_than(self, bound: f64) -> Mask {
        Mask(self.0.cmp_lt(f64x4::splat(bound)))
    }
}

/// A yes or no per lane.
#[derive(Debug, Clone, Copy)]
pub struct Mask(f64x4);

impl Mask {
    /// Lane l is `values[l]`.
    #[inline(always)]
    pub fn new(values: [bool; PAIR_LANES]) -> Self {
        let all = f64::from_bits(u64::MAX);
        Self(f64x4::new(values.map(|yes| if yes { all } else { 0.0 })))
    }

    /// Bit l set where lane l is yes.
    #[inline(always)]
    pub(crate) fn bits(self) -> u32 {
        self.0.move_mask() as u32
    }
}

macro_rules! lane_operator {
    ($trait:ident, $method:ident, $op:tt) => {
        impl $trait for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, other: Lanes) -> Lanes {
                Lanes(self.0 $op other.0)
            }
        }
        impl $trait<f64> for Lanes {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, other: f64) -> Lanes {
                self $op Lanes::splat(other)
            }
        }
        impl $trait<Lanes> for f64 {
            type Output = Lanes;
            #[inline(always)]
            fn $method(self, other: Lanes) -> Lanes {
                Lanes::splat(self) $op other
            }
        }
    };
}

lane_operator!(Add, add, +);
lane_operator!(Sub, sub, -);
lane_operator!(Mul, mul, *);
lane_operator!(Div, div, /);

impl Neg for Lanes {
    type Output = Lanes;
    /// −x lane by lane: the sign bit flipped (so −(+0) = −0, as in scalar code; `wide`'s own
    /// negation is 0 − x, which gives +0).
    #[inline(always)]
    fn neg(self) -> Lanes {
        Lanes(self.0 ^ f64x4::splat(-0.0))
    }
}

impl AddAssign for Lanes {
    #[inline(always)]
    fn add_assign(&mut self, other: Lanes) {
        *self = *self + other;
    }
}

impl SubAssign for Lanes {
    #[inline(always)]
    fn sub_assign(&mut self, other: Lanes) {
        *self = *self - other;
    }
}

/// A vector per lane, component by component: `[x, y(, z)]`, each a [`Lanes`].
pub type VectorLanes<const D: usize> = [Lanes; D];

/// a · b lane by lane, summed over the axes in order (as nalgebra's `dot` of a 2- or
/// 3-vector: (a₀b₀ + a₁b₁) + a₂b₂).
#[inline(always)]
pub fn dot<const D: usize>(a: &VectorLanes<D>, b: &VectorLanes<D>) -> Lanes {
    let mut sum = a[0] * b[0];
    for axis in 1..D {
        sum += a[axis] * b[axis];
    }
    sum
}

/// Four consecutive hits of row i as the terms see them (lane l: the pair (i, `j[l]`)), the
/// lane form of [`Pair`].
#[derive(Debug, Clone, Copy)]
pub struct PairLanes<'a, const D: usize> {
    /// Index of the particle receiving the rates.
    pub i: usize,
    /// Index of each lane's neighbour.
    pub j: [usize; PAIR_LANES],
    /// xᵢ − xⱼ, m.
    pub offset: VectorLanes<D>,
    /// |xᵢ − xⱼ|², m².
    pub distance_squared: Lanes,
    /// (1/r)·dW/dr at each distance.
    pub gradient_factor: Lanes,
    /// vᵢ with the velocity the state carries, m/s.
    pub velocity_i: Vector<D>,
    /// The velocities the state carries, m/s (see [`PairLanes::velocity_difference`]).
    pub velocity: &'a [Vector<D>],
    /// Mass of each j, kg.
    pub mass_j: Lanes,
    /// Mass of i, kg.
    pub mass_i: f64,
    /// The kinds of the particles (see [`PairLanes::j_is_fluid`]).
    pub kind: &'a [ParticleKind],
    /// Whether i is a fluid particle.
    pub i_is_fluid: bool,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Per-particle derived values.
    pub fields: FieldsView<'a, D>,
}

impl<'a, const D: usize> PairLanes<'a, D> {
    /// Lane l as a scalar [`Pair`].
    #[inline(always)]
    pub fn lane(&self, l: usize) -> Pair<'a, D> {
        Pair {
            i: self.i,
            j: self.j[l],
            offset: Vector::<D>::from_fn(|axis, _| self.offset[axis].lane(l)),
            distance_squared: self.distance_squared.lane(l),
            gradient_factor: self.gradient_factor.lane(l),
            velocity_difference: self.velocity_i - self.velocity[self.j[l]],
            mass_j: self.mass_j.lane(l),
            mass_i: self.mass_i,
            j_is_fluid: self.kind[self.j[l]] == ParticleKind::Fluid,
            i_is_fluid: self.i_is_fluid,
            smoothing_length: self.smoothing_length,
            fields: self.fields,
        }
    }

    /// vᵢ − vⱼ of each lane (the velocities the state carries), m/s: read where a term asks,
    /// so a term set that does not pays nothing for it.
    #[inline(always)]
    pub fn velocity_difference(&self) -> VectorLanes<D> {
        let velocity_j = self.vector_of_j(self.velocity);
        std::array::from_fn(|axis| self.velocity_i[axis] - velocity_j[axis])
    }

    /// Whether each lane's j is a fluid particle (read where a term asks).
    #[inline(always)]
    pub fn j_is_fluid(&self) -> [bool; PAIR_LANES] {
        self.j.map(|j| self.kind[j] == ParticleKind::Fluid)
    }

    /// `values[j]` of each lane's j.
    #[inline(always)]
    pub fn of_j(&self, values: &[f64]) -> Lanes {
        Lanes::from_fn(|l| values[self.j[l]])
    }

    /// `values[j]` of each lane's j, component by component.
    #[inline(always)]
    pub fn vector_of_j(&self, values: &[Vector<D>]) -> VectorLanes<D> {
        let vectors: [Vector<D>; PAIR_LANES] = std::array::from_fn(|l| values[self.j[l]]);
        std::array::from_fn(|axis| Lanes::from_fn(|l| vectors[l][axis]))
    }
}

/// The rates of four pairs' particles, lane by lane: the lane form of [`ParticleRate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct RateLanes<const D: usize> {
    /// dv/dt, m/s².
    pub acceleration: VectorLanes<D>,
    /// dρ/dt, kg/(m^D s).
    pub density_rate: Lanes,
    /// de/dt, W/kg.
    pub energy_rate: Lanes,
    /// The extra vector ([`ParticleRate::auxiliary`]).
    pub auxiliary: VectorLanes<D>,
}

impl<const D: usize> RateLanes<D> {
    /// `rate` in every lane.
    #[inline(always)]
    pub fn splat(rate: &ParticleRate<D>) -> Self {
        Self {
            acceleration: std::array::from_fn(|axis| Lanes::splat(rate.acceleration[axis])),
            density_rate: Lanes::splat(rate.density_rate),
            energy_rate: Lanes::splat(rate.energy_rate),
            auxiliary: std::array::from_fn(|axis| Lanes::splat(rate.auxiliary[axis])),
        }
    }

    /// Lane l as a [`ParticleRate`].
    #[inline(always)]
    pub fn lane(&self, l: usize) -> ParticleRate<D> {
        ParticleRate {
            acceleration: Vector::<D>::from_fn(|axis, _| self.acceleration[axis].lane(l)),
            density_rate: self.density_rate.lane(l),
            energy_rate: self.energy_rate.lane(l),
            auxiliary: Vector::<D>::from_fn(|axis, _| self.auxiliary[axis].lane(l)),
        }
    }

    /// Sets lane l to `rate`.
    #[inline(always)]
    pub fn set_lane(&mut self, l: usize, rate: ParticleRate<D>) {
        for axis in 0..D {
            self.acceleration[axis].set_lane(l, rate.acceleration[axis]);
            self.auxiliary[axis].set_lane(l, rate.auxiliary[axis]);
        }
        self.density_rate.set_lane(l, rate.density_rate);
        self.energy_rate.set_lane(l, rate.energy_rate);
    }
}

/// For each set of hits among four lanes (bit l: lane l), the lanes of the hits in ascending
/// order: where lane k of a compressed group is read from (lanes past the hits read lane 0).
const COMPRESSED_LANES: [[u32; PAIR_LANES]; 1 << PAIR_LANES] = {
    let mut table = [[0; PAIR_LANES]; 1 << PAIR_LANES];
    let mut hits = 0;
    while hits < table.len() {
        let (mut lane, mut kept) = (0, 0);
        while lane < PAIR_LANES {
            if hits & (1 << lane) != 0 {
                table[hits][kept] = lane as u32;
                kept += 1;
            }
            lane += 1;
        }
        hits += 1;
    }
    table
};

/// [`COMPRESSED_LANES`] with each f64 lane as its two f32 lanes, for an eight-lane permute.
const COMPRESSED_WORDS: [[i32; 2 * PAIR_LANES]; 1 << PAIR_LANES] = {
    let mut words = [[0; 2 * PAIR_LANES]; 1 << PAIR_LANES];
    let mut hits = 0;
    while hits < words.len() {
        let mut k = 0;
        while k < PAIR_LANES {
            words[hits][2 * k] = 2 * COMPRESSED_LANES[hits][k] as i32;
            words[hits][2 * k + 1] = 2 * COMPRESSED_LANES[hits][k] as i32 + 1;
            k += 1;
        }
        hits += 1;
    }
    words
};

/// Moves the lanes of a group's hits to its front, in ascending order (the lanes after them
/// are unspecified): with AVX2, a permute by a table; without, lane by lane.
#[derive(Clone, Copy)]
pub(crate) struct Compressed {
    hits: usize,
}

impl Compressed {
    /// For the hits `hits` (bit l: lane l).
    #[inline(always)]
    pub(crate) fn new(hits: u32) -> Self {
        Self {
            hits: hits as usize & ((1 << PAIR_LANES) - 1),
        }
    }

    /// The hits' indices, moved to the front.
    #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
    #[inline(always)]
    pub(crate) fn indices(self, index: [u32; PAIR_LANES]) -> [u32; PAIR_LANES] {
        use safe_arch::{m128, m128i, shuffle_av_f32_all_m128};
        let lanes = m128i::from(COMPRESSED_LANES[self.hits].map(|lane| lane as i32));
        shuffle_av_f32_all_m128(m128::from_bits(index), lanes).to_bits()
    }

    /// The hits' values, moved to the front.
    #[cfg(all(target_arch = "x86_64", target_feature = "avx2"))]
    #[inline(always)]
    pub(crate) fn values(self, values: [f64; PAIR_LANES]) -> [f64; PAIR_LANES] {
        use safe_arch::{
            cast_to_m256_from_m256d, cast_to_m256d_from_m256, m256d, m256i, shuffle_av_i32_all_m256,
        };
        let words = m256i::from(COMPRESSED_WORDS[self.hits]);
        let values = cast_to_m256_from_m256d(m256d::from_array(values));
        cast_to_m256d_from_m256(shuffle_av_i32_all_m256(values, words)).to_array()
    }

    /// The hits' indices, moved to the front.
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
    #[inline(always)]
    pub(crate) fn indices(self, index: [u32; PAIR_LANES]) -> [u32; PAIR_LANES] {
        COMPRESSED_LANES[self.hits].map(|lane| index[lane as usize])
    }

    /// The hits' values, moved to the front.
    #[cfg(not(all(target_arch = "x86_64", target_feature = "avx2")))]
    #[inline(always)]
    pub(crate) fn values(self, values: [f64; PAIR_LANES]) -> [f64; PAIR_LANES] {
        COMPRESSED_LANES[self.hits].map(|lane| values[lane as usize])
    }
}
