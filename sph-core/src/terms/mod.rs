//! Physics terms: small pure functions of a precomputed pair context, composed per scene.
//!
//! A scene's pair terms are a tuple, e.g. `(Continuity, PressureGradient, MorrisViscosity)`;
//! the tuple's [`PairTerm`] impl calls each member in turn. A member may be an `Option`, off at
//! run time: the cases and scene files run with two fixed tuples of such terms (isothermal
//! flow, and flow with internal energy), so the pair loops are compiled once per kernel and
//! dimension for each, whatever terms a run switches on.
//!
//! The pair passes call the terms on four pairs at once ([`lanes`]: the `…_lanes` methods),
//! so an `Option` costs one predictable branch per four pairs. Every term has lane forms of its
//! own but the kernel gradient correction, which runs its scalar methods lane by lane (the
//! default, with the same results).

/// The lane forms of a term that changes dρ/dt alone: `accumulate_pair_lanes` is its
/// `accumulate_pair_density_lanes` (which the term writes), the force pass adds nothing.
macro_rules! density_only_lanes {
    () => {
        #[inline(always)]
        fn accumulate_pair_lanes(
            &self,
            pairs: &$crate::terms::PairLanes<D>,
            rate_i: &mut $crate::terms::RateLanes<D>,
            rate_j: &mut $crate::terms::RateLanes<D>,
        ) {
            self.accumulate_pair_density_lanes(
                pairs,
                &mut rate_i.density_rate,
                &mut rate_j.density_rate,
            );
        }
        #[inline(always)]
        fn accumulate_pair_forces_lanes(
            &self,
            _pairs: &$crate::terms::PairLanes<D>,
            _rate_i: &mut $crate::terms::RateLanes<D>,
            _rate_j: &mut $crate::terms::RateLanes<D>,
        ) {
        }
    };
}

/// The lane forms of a term that leaves dρ/dt alone: `accumulate_pair_forces_lanes` is its
/// `accumulate_pair_lanes` (which the term writes), the density pass adds nothing.
macro_rules! forces_only_lanes {
    () => {
        #[inline(always)]
        fn accumulate_pair_forces_lanes(
            &self,
            pairs: &$crate::terms::PairLanes<D>,
            rate_i: &mut $crate::terms::RateLanes<D>,
            rate_j: &mut $crate::terms::RateLanes<D>,
        ) {
            self.accumulate_pair_lanes(pairs, rate_i, rate_j);
        }
        #[inline(always)]
        fn accumulate_pair_density_lanes(
            &self,
            _: &$crate::terms::PairLanes<D>,
            _: &mut $crate::terms::Lanes,
            _: &mut $crate::terms::Lanes,
        ) {
        }
    };
}

mod artificial_viscosity;
mod background_pressure;
mod continuity;
mod density_diffusion;
mod energy_equation;
mod heat_conduction;
mod hydrostatic_density_diffusion;
mod kernel_gradient_correction;
pub mod lanes;
mod morris_viscosity;
mod pressure_gradient;
mod regularised_heat_conduction;
mod transport_velocity;

pub use artificial_viscosity::ArtificialViscosity;
pub use background_pressure::BackgroundPressure;
pub use continuity::Continuity;
pub use density_diffusion::DensityDiffusion;
pub use energy_equation::EnergyEquation;
pub use heat_conduction::HeatConduction;
pub use hydrostatic_density_diffusion::HydrostaticDensityDiffusion;
pub use kernel_gradient_correction::{KernelGradientCorrection, correction_matrix};
pub use lanes::{Lanes, PAIR_LANES, PairLanes, RateLanes, VectorLanes};
pub use morris_viscosity::MorrisViscosity;
pub use pressure_gradient::PressureGradient;
pub use regularised_heat_conduction::RegularisedHeatConduction;
pub use transport_velocity::{TRANSPORT_ACCELERATION, TransportVelocity};

use crate::dimension::{Matrix, Vector};

/// The default lane forms of [`PairTerm`]: the scalar `method` on each lane of `pairs` in turn,
/// with lane l of both rates (a macro, not a function taking a closure: the closure would not
/// be inlined, see [`PairTerm::accumulate_pair_lanes`]).
macro_rules! lane_by_lane {
    ($term:ident . $method:ident, $pairs:expr, $rate_i:expr, $rate_j:expr) => {
        for l in 0..PAIR_LANES {
            let pair = $pairs.lane(l);
            let (mut lane_i, mut lane_j) = ($rate_i.lane(l), $rate_j.lane(l));
            $term.$method(&pair, &mut lane_i, &mut lane_j);
            $rate_i.set_lane(l, lane_i);
            $rate_j.set_lane(l, lane_j);
        }
    };
}

/// Per-particle values derived once per rate evaluation and read by the pair terms.
#[derive(Debug, Clone, Default)]
pub struct ParticleFields<const D: usize> {
    /// Density ρ, kg/m^D (walls: their own, or extrapolated for Adami walls).
    pub density: Vec<f64>,
    /// Pressure p, Pa.
    pub pressure: Vec<f64>,
    /// p/ρ², precomputed so the pair loop does not divide.
    pub pressure_over_density_squared: Vec<f64>,
    /// 1/ρ, precomputed so the pair loop does not divide (filled by full rate evaluations;
    /// the density-only pass of kick-drift-kick fills `density` alone).
    pub inverse_density: Vec<f64>,
    /// Local sound speed, m/s.
    pub sound_speed: Vec<f64>,
    /// The velocity viscous terms see (Adami walls: 2 v_wall − ṽ; otherwise the velocity).
    pub viscous_velocity: Vec<Vector<D>>,
    /// Temperature T = e / c_v, K (only filled when a term needs it).
    pub temperature: Vec<f64>,
    /// The kernel gradient correction matrix Bᵢ of each fluid particle
    /// ([`correction_matrix`]; only filled when a term needs it, the identity on walls).
    pub correction: Vec<Matrix<D>>,
}

impl<const D: usize> ParticleFields<D> {
    /// Sizes every field for `n` particles (new entries zero, existing ones kept).
    pub fn resize(&mut self, n: usize) {
        self.density.resize(n, 0.0);
        self.pressure.resize(n, 0.0);
        self.pressure_over_density_squared.resize(n, 0.0);
        self.inverse_density.resize(n, 0.0);
        self.sound_speed.resize(n, 0.0);
        self.viscous_velocity.resize(n, Vector::<D>::zeros());
        self.temperature.resize(n, 0.0);
    }

    /// Sizes the correction matrices for `n` particles (only when a term reads them).
    pub fn resize_correction(&mut self, n: usize) {
        self.correction.resize(n, Matrix::<D>::identity());
    }

    /// The fields of the first `n` particles as slices of exactly `n` entries (every field
    /// must hold at least `n`; see [`ParticleFields::resize`]). Indexing all of them with one
    /// `j < n` check lets the compiler drop the other bounds checks of a pair loop. Always
    /// inlined: the pair pass is too large for the compiler to inline it on its own, and a
    /// length returned through memory is, to it, unrelated to n (a check per field per pair).
    #[inline(always)]
    pub fn view(&self, n: usize) -> FieldsView<'_, D> {
        FieldsView {
            density: &self.density[..n],
            pressure: &self.pressure[..n],
            pressure_over_density_squared: &self.pressure_over_density_squared[..n],
            inverse_density: &self.inverse_density[..n],
            sound_speed: &self.sound_speed[..n],
            viscous_velocity: &self.viscous_velocity[..n],
            temperature: &self.temperature[..n],
            correction: &self.correction[..self.correction.len().min(n)],
        }
    }
}

/// [`ParticleFields`] as slices of one length, as the pair terms read them.
#[derive(Debug, Clone, Copy)]
pub struct FieldsView<'a, const D: usize> {
    /// Density ρ, kg/m^D.
    pub density: &'a [f64],
    /// Pressure p, Pa.
    pub pressure: &'a [f64],
    /// p/ρ².
    pub pressure_over_density_squared: &'a [f64],
    /// 1/ρ.
    pub inverse_density: &'a [f64],
    /// Local sound speed, m/s.
    pub sound_speed: &'a [f64],
    /// The velocity viscous terms see, m/s.
    pub viscous_velocity: &'a [Vector<D>],
    /// Temperature, K (zero unless a term needs it).
    pub temperature: &'a [f64],
    /// Kernel gradient correction matrices (empty unless a term needs them).
    pub correction: &'a [Matrix<D>],
}

/// One interacting pair (i, j) as a term sees it. `offset = xᵢ − xⱼ` (minimum image) and
/// ∇ᵢWᵢⱼ = `gradient_factor · offset`.
#[derive(Debug, Clone, Copy)]
pub struct Pair<'a, const D: usize> {
    /// Index of the particle receiving the rates.
    pub i: usize,
    /// Index of its neighbour.
    pub j: usize,
    /// xᵢ − xⱼ, m.
    pub offset: Vector<D>,
    /// |xᵢ − xⱼ|², m².
    pub distance_squared: f64,
    /// (1/r)·dW/dr at this distance.
    pub gradient_factor: f64,
    /// vᵢ − vⱼ with the velocities the state carries (walls: prescribed), m/s.
    pub velocity_difference: Vector<D>,
    /// Mass of j, kg.
    pub mass_j: f64,
    /// Mass of i, kg (for the swapped pair).
    pub mass_i: f64,
    /// Whether j is a fluid particle.
    pub j_is_fluid: bool,
    /// Whether i is a fluid particle (for the swapped pair).
    pub i_is_fluid: bool,
    /// Smoothing length h, m.
    pub smoothing_length: f64,
    /// Per-particle derived values.
    pub fields: FieldsView<'a, D>,
}

impl<const D: usize> Pair<'_, D> {
    /// ∇ᵢWᵢⱼ.
    #[inline(always)]
    pub fn kernel_gradient(&self) -> Vector<D> {
        self.offset * self.gradient_factor
    }

    /// The same pair seen from j: (j, i), offset and velocity difference reversed.
    #[inline(always)]
    pub fn swapped(&self) -> Self {
        Self {
            i: self.j,
            j: self.i,
            offset: -self.offset,
            velocity_difference: -self.velocity_difference,
            mass_j: self.mass_i,
            mass_i: self.mass_j,
            j_is_fluid: self.i_is_fluid,
            i_is_fluid: self.j_is_fluid,
            ..*self
        }
    }
}

/// Time derivatives of one particle: acceleration, dρ/dt, de/dt, and one extra vector that a
/// term may declare.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParticleRate<const D: usize> {
    /// dv/dt, m/s².
    pub acceleration: Vector<D>,
    /// dρ/dt, kg/(m^D s).
    pub density_rate: f64,
    /// de/dt, W/kg.
    pub energy_rate: f64,
    /// The extra per-particle vector of a term that declares one
    /// ([`PairTerm::WRITES_AUXILIARY`], named by [`PairTerm::auxiliary_name`]): e.g. the
    /// background-pressure acceleration of the transport velocity ([`TransportVelocity`]),
    /// which moves the particles but not their momentum. Summed over pairs like the
    /// acceleration, zero on walls and when no term writes it; the integrators carry it with the
    /// rates, kick-drift-kick drifts with it when it is the transport acceleration
    /// ([`crate::integrator::RateModel::drifts_with_transport_velocity`]), and any other use is
    /// left to whoever reads [`crate::integrator::TimeIntegrator::last_rates`].
    pub auxiliary: Vector<D>,
}

impl<const D: usize> Default for ParticleRate<D> {
    fn default() -> Self {
        Self {
            acceleration: Vector::<D>::zeros(),
            density_rate: 0.0,
            energy_rate: 0.0,
            auxiliary: Vector::<D>::zeros(),
        }
    }
}

/// One term of the SPH equations, summed over the neighbours of a particle.
pub trait PairTerm<const D: usize>: Send + Sync + std::fmt::Debug + Clone {
    /// Whether the term can change de/dt. A pass whose terms all leave it alone skips the
    /// energy rate's scatter (a load, an addition of −0.0 and a store per pair). The default
    /// is the safe one; a term that never writes `energy_rate` says `false` (held by
    /// `the_pair_halves_of_every_term_match_the_term_evaluated_from_each_side`).
    const CHANGES_ENERGY: bool = true;
    /// Whether the term writes [`ParticleRate::auxiliary`]. Only a term set with such a term
    /// pays for the extra vector's sums (per-particle accumulators, a scatter per pair); a term
    /// that writes it says `true` and names the vector in [`PairTerm::auxiliary_name`].
    const WRITES_AUXILIARY: bool = false;
    /// Adds this pair's contribution to particle i's rates.
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>);
    /// Adds this pair's contribution to dρᵢ/dt only (the density pass of schemes that advance
    /// density before the forces). Terms that do not change density leave this empty.
    #[inline(always)]
    fn accumulate_density(&self, _pair: &Pair<D>, _density_rate: &mut f64) {}
    /// Adds the pair's contribution to the acceleration and energy rate alone (the force
    /// pass of a scheme that advances density separately). The default is
    /// [`PairTerm::accumulate`]; terms that only change dρ/dt do nothing here.
    #[inline(always)]
    fn accumulate_forces(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        self.accumulate(pair, rate);
    }
    /// Both halves of a pair at once (half-list evaluation): adds to `rate_i` what
    /// [`PairTerm::accumulate`] adds for (i, j) and to `rate_j` what it adds for the swapped
    /// pair (j, i). The default evaluates the term twice; terms override it to share the work.
    #[inline(always)]
    fn accumulate_pair(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        self.accumulate(pair, rate_i);
        self.accumulate(&pair.swapped(), rate_j);
    }
    /// [`PairTerm::accumulate_pair`] for [`PairTerm::accumulate_forces`].
    #[inline(always)]
    fn accumulate_pair_forces(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        self.accumulate_forces(pair, rate_i);
        self.accumulate_forces(&pair.swapped(), rate_j);
    }
    /// [`PairTerm::accumulate_pair`] for [`PairTerm::accumulate_density`].
    #[inline(always)]
    fn accumulate_pair_density(&self, pair: &Pair<D>, rate_i: &mut f64, rate_j: &mut f64) {
        self.accumulate_density(pair, rate_i);
        self.accumulate_density(&pair.swapped(), rate_j);
    }
    /// [`PairTerm::accumulate_pair`] on four pairs of one row at once, lane l of each rate
    /// getting exactly what `accumulate_pair` gives pair `pairs.lane(l)` (see [`lanes`]). The
    /// default runs `accumulate_pair` lane by lane; a term overrides it with lane arithmetic.
    /// (The defaults call the scalar methods directly, not through a closure: a closure is not
    /// inlined, and a call that takes the lanes makes the pair loop build them in memory, one
    /// lane at a time, for every group, even while the term is off.)
    #[inline(always)]
    fn accumulate_pair_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        lane_by_lane!(self.accumulate_pair, pairs, rate_i, rate_j);
    }
    /// [`PairTerm::accumulate_pair_lanes`] for [`PairTerm::accumulate_pair_forces`].
    #[inline(always)]
    fn accumulate_pair_forces_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        lane_by_lane!(self.accumulate_pair_forces, pairs, rate_i, rate_j);
    }
    /// [`PairTerm::accumulate_pair_lanes`] for [`PairTerm::accumulate_pair_density`].
    #[inline(always)]
    fn accumulate_pair_density_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut Lanes,
        rate_j: &mut Lanes,
    ) {
        lane_by_lane!(self.accumulate_pair_density, pairs, rate_i, rate_j);
    }
    /// Largest diffusivity (kinematic viscosity, thermal diffusivity) the term applies, m²/s,
    /// for the viscous time-step limit; `reference_density` converts dynamic to kinematic.
    fn diffusivity(&self, _reference_density: f64) -> f64 {
        0.0
    }
    /// Whether the term reads temperature (so the fields fill it).
    fn needs_temperature(&self) -> bool {
        false
    }
    /// Whether the term reads the kernel gradient correction matrices (so the fields fill
    /// them, a neighbour sum per fluid particle).
    fn needs_correction(&self) -> bool {
        false
    }
    /// Pushes what [`ParticleRate::auxiliary`] holds if this term is on and writes it (for
    /// outputs: a snapshot's field name); nothing otherwise. A term set in which two terms
    /// name different vectors is refused by [`auxiliary_name`].
    fn auxiliary_name(&self, _out: &mut Vec<&'static str>) {}
    /// Whether the terms as switched on write [`ParticleRate::auxiliary`]: never when
    /// [`PairTerm::WRITES_AUXILIARY`] is `false`, and for a term set holding such a term only
    /// while it is on, so that a pass pays for the extra vector's scatter only when it is
    /// written.
    #[inline(always)]
    fn writes_auxiliary(&self) -> bool {
        Self::WRITES_AUXILIARY
    }
    /// Names of the terms, for summaries.
    fn names(&self, out: &mut Vec<&'static str>);
}

/// The one name of the extra vector that the switched-on terms of `terms` write, `None` if
/// none does; refused if two terms write different vectors into the one slot.
pub fn auxiliary_name<const D: usize, T: PairTerm<D>>(
    terms: &T,
) -> Result<Option<&'static str>, crate::ConfigError> {
    let mut names = Vec::new();
    terms.auxiliary_name(&mut names);
    names.sort_unstable();
    names.dedup();
    match names.as_slice() {
        [] => Ok(None),
        [name] => Ok(Some(name)),
        several => Err(crate::ConfigError::new(
            "terms",
            several.join(", "),
            "at most one term writing an extra per-particle vector (the rates have one slot)",
            "switch all but one of these terms off",
        )),
    }
}

impl<const D: usize> PairTerm<D> for () {
    const CHANGES_ENERGY: bool = false;
    const WRITES_AUXILIARY: bool = false;
    #[inline(always)]
    fn accumulate(&self, _pair: &Pair<D>, _rate: &mut ParticleRate<D>) {}
    #[inline(always)]
    fn accumulate_density(&self, _pair: &Pair<D>, _density_rate: &mut f64) {}
    #[inline(always)]
    fn accumulate_forces(&self, _pair: &Pair<D>, _rate: &mut ParticleRate<D>) {}
    #[inline(always)]
    fn accumulate_pair(&self, _: &Pair<D>, _: &mut ParticleRate<D>, _: &mut ParticleRate<D>) {}
    #[inline(always)]
    fn accumulate_pair_forces(
        &self,
        _: &Pair<D>,
        _: &mut ParticleRate<D>,
        _: &mut ParticleRate<D>,
    ) {
    }
    #[inline(always)]
    fn accumulate_pair_density(&self, _: &Pair<D>, _: &mut f64, _: &mut f64) {}
    #[inline(always)]
    fn accumulate_pair_lanes(&self, _: &PairLanes<D>, _: &mut RateLanes<D>, _: &mut RateLanes<D>) {}
    #[inline(always)]
    fn accumulate_pair_forces_lanes(
        &self,
        _: &PairLanes<D>,
        _: &mut RateLanes<D>,
        _: &mut RateLanes<D>,
    ) {
    }
    #[inline(always)]
    fn accumulate_pair_density_lanes(&self, _: &PairLanes<D>, _: &mut Lanes, _: &mut Lanes) {}
    fn names(&self, _out: &mut Vec<&'static str>) {}
}

/// A term switched at run time: `None` adds nothing. Costs one predictable branch per pair; a
/// tuple fixed at compile time uses the plain term instead.
impl<const D: usize, T: PairTerm<D>> PairTerm<D> for Option<T> {
    const CHANGES_ENERGY: bool = T::CHANGES_ENERGY;
    const WRITES_AUXILIARY: bool = T::WRITES_AUXILIARY;
    #[inline(always)]
    fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        if let Some(term) = self {
            term.accumulate(pair, rate);
        }
    }
    #[inline(always)]
    fn accumulate_density(&self, pair: &Pair<D>, density_rate: &mut f64) {
        if let Some(term) = self {
            term.accumulate_density(pair, density_rate);
        }
    }
    #[inline(always)]
    fn accumulate_forces(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
        if let Some(term) = self {
            term.accumulate_forces(pair, rate);
        }
    }
    #[inline(always)]
    fn accumulate_pair(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        if let Some(term) = self {
            term.accumulate_pair(pair, rate_i, rate_j);
        }
    }
    #[inline(always)]
    fn accumulate_pair_forces(
        &self,
        pair: &Pair<D>,
        rate_i: &mut ParticleRate<D>,
        rate_j: &mut ParticleRate<D>,
    ) {
        if let Some(term) = self {
            term.accumulate_pair_forces(pair, rate_i, rate_j);
        }
    }
    #[inline(always)]
    fn accumulate_pair_density(&self, pair: &Pair<D>, rate_i: &mut f64, rate_j: &mut f64) {
        if let Some(term) = self {
            term.accumulate_pair_density(pair, rate_i, rate_j);
        }
    }
    #[inline(always)]
    fn accumulate_pair_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        if let Some(term) = self {
            term.accumulate_pair_lanes(pairs, rate_i, rate_j);
        }
    }
    #[inline(always)]
    fn accumulate_pair_forces_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut RateLanes<D>,
        rate_j: &mut RateLanes<D>,
    ) {
        if let Some(term) = self {
            term.accumulate_pair_forces_lanes(pairs, rate_i, rate_j);
        }
    }
    #[inline(always)]
    fn accumulate_pair_density_lanes(
        &self,
        pairs: &PairLanes<D>,
        rate_i: &mut Lanes,
        rate_j: &mut Lanes,
    ) {
        if let Some(term) = self {
            term.accumulate_pair_density_lanes(pairs, rate_i, rate_j);
        }
    }
    fn diffusivity(&self, reference_density: f64) -> f64 {
        self.as_ref()
            .map_or(0.0, |term| term.diffusivity(reference_density))
    }
    fn needs_temperature(&self) -> bool {
        self.as_ref().is_some_and(|term| term.needs_temperature())
    }
    fn needs_correction(&self) -> bool {
        self.as_ref().is_some_and(|term| term.needs_correction())
    }
    fn auxiliary_name(&self, out: &mut Vec<&'static str>) {
        if let Some(term) = self {
            term.auxiliary_name(out);
        }
    }
    #[inline(always)]
    fn writes_auxiliary(&self) -> bool {
        T::WRITES_AUXILIARY && self.as_ref().is_some_and(|term| term.writes_auxiliary())
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        if let Some(term) = self {
            term.names(out);
        }
    }
}

macro_rules! tuple_pair_term {
    ($($name:ident $index:tt),+) => {
        impl<const D: usize, $($name: PairTerm<D>),+> PairTerm<D> for ($($name,)+) {
            const CHANGES_ENERGY: bool = false $(|| $name::CHANGES_ENERGY)+;
            const WRITES_AUXILIARY: bool = false $(|| $name::WRITES_AUXILIARY)+;
            #[inline(always)]
            fn accumulate(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
                $(self.$index.accumulate(pair, rate);)+
            }
            #[inline(always)]
            fn accumulate_density(&self, pair: &Pair<D>, density_rate: &mut f64) {
                $(self.$index.accumulate_density(pair, density_rate);)+
            }
            #[inline(always)]
            fn accumulate_forces(&self, pair: &Pair<D>, rate: &mut ParticleRate<D>) {
                $(self.$index.accumulate_forces(pair, rate);)+
            }
            #[inline(always)]
            fn accumulate_pair(
                &self,
                pair: &Pair<D>,
                rate_i: &mut ParticleRate<D>,
                rate_j: &mut ParticleRate<D>,
            ) {
                $(self.$index.accumulate_pair(pair, rate_i, rate_j);)+
            }
            #[inline(always)]
            fn accumulate_pair_forces(
                &self,
                pair: &Pair<D>,
                rate_i: &mut ParticleRate<D>,
                rate_j: &mut ParticleRate<D>,
            ) {
                $(self.$index.accumulate_pair_forces(pair, rate_i, rate_j);)+
            }
            #[inline(always)]
            fn accumulate_pair_density(&self, pair: &Pair<D>, rate_i: &mut f64, rate_j: &mut f64) {
                $(self.$index.accumulate_pair_density(pair, rate_i, rate_j);)+
            }
            #[inline(always)]
            fn accumulate_pair_lanes(
                &self,
                pairs: &PairLanes<D>,
                rate_i: &mut RateLanes<D>,
                rate_j: &mut RateLanes<D>,
            ) {
                $(self.$index.accumulate_pair_lanes(pairs, rate_i, rate_j);)+
            }
            #[inline(always)]
            fn accumulate_pair_forces_lanes(
                &self,
                pairs: &PairLanes<D>,
                rate_i: &mut RateLanes<D>,
                rate_j: &mut RateLanes<D>,
            ) {
                $(self.$index.accumulate_pair_forces_lanes(pairs, rate_i, rate_j);)+
            }
            #[inline(always)]
            fn accumulate_pair_density_lanes(
                &self,
                pairs: &PairLanes<D>,
                rate_i: &mut Lanes,
                rate_j: &mut Lanes,
            ) {
                $(self.$index.accumulate_pair_density_lanes(pairs, rate_i, rate_j);)+
            }
            fn diffusivity(&self, reference_density: f64) -> f64 {
                let mut largest: f64 = 0.0;
                $(largest = largest.max(self.$index.diffusivity(reference_density));)+
                largest
            }
            fn needs_temperature(&self) -> bool {
                false $(|| self.$index.needs_temperature())+
            }
            fn needs_correction(&self) -> bool {
                false $(|| self.$index.needs_correction())+
            }
            fn auxiliary_name(&self, out: &mut Vec<&'static str>) {
                $(self.$index.auxiliary_name(out);)+
            }
            #[inline(always)]
            fn writes_auxiliary(&self) -> bool {
                false $(|| self.$index.writes_auxiliary())+
            }
            fn names(&self, out: &mut Vec<&'static str>) {
                $(self.$index.names(out);)+
            }
        }
    };
}

tuple_pair_term!(A 0);
tuple_pair_term!(A 0, B 1);
tuple_pair_term!(A 0, B 1, C 2);
tuple_pair_term!(A 0, B 1, C 2, E 3);
tuple_pair_term!(A 0, B 1, C 2, E 3, F 4);
tuple_pair_term!(A 0, B 1, C 2, E 3, F 4, G 5);
tuple_pair_term!(A 0, B 1, C 2, E 3, F 4, G 5, H 6);

#[cfg(test)]
mod tests;
