//! `Model<D, K, T>`: a scene's physics — kernel `K`, pair terms `T`, equation of state, density
//! method, wall treatment and body force — and the one function that evaluates its rates.
//!
//! The pair passes (density, walls, forces) run over the model's own neighbour list with a
//! skin ([`neighbor_list`]), rebuilt only when some particle moved more than half the skin:
//! a kick-drift-kick step evaluates its density and force passes at the same positions, and
//! channel flows barely move between steps, so the search is paid rarely instead of per pass.

mod half_pairs;
mod half_pass;
mod neighbor_list;
mod per_thread;
mod wall_rows;

use rayon::prelude::*;

use crate::boundary::WallTreatment;
use crate::dimension::Vector;
use crate::equation_of_state::{EquationOfState, StateFields};
use crate::error::ConfigError;
use crate::integrator::{RateModel, StateView};
use crate::kernel::Kernel;
use crate::neighbor_grid::{Domain, NeighborGrid};
use crate::particles::ParticleKind;
use crate::terms::{Lanes, Pair, PairLanes, PairTerm, ParticleFields, ParticleRate, RateLanes};
use half_pairs::HalfPairs;
use half_pass::{Hits, PassInputs, RecordedHits, Shared, SharedRates, half_pass};
use neighbor_list::{HitBuffer, NeighborList};
use per_thread::PerThread;
use wall_rows::WallRows;

/// How density is obtained.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum DensityMethod {
    /// Paper eq. 13: ρᵢ = Σⱼ mⱼ Wᵢⱼ (self included), recomputed at every evaluation.
    Summation,
    /// Paper eq. 16: ρ integrated in time; the pair terms must include [`crate::terms::Continuity`].
    Continuity,
}

/// Scalar and vector settings of a model besides its kernel and pair terms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ModelSettings<const D: usize> {
    /// Pressure from density.
    pub equation_of_state: EquationOfState,
    /// Summation or continuity density.
    pub density_method: DensityMethod,
    /// How wall particles get their pressure and the velocity viscosity sees.
    pub wall_treatment: WallTreatment,
    /// Body force per unit mass on the fluid (gravity, a driving force), m/s².
    pub body_force: Vector<D>,
    /// Prescribed wall acceleration (Adami pressure extrapolation uses g − a_wall), m/s².
    pub wall_acceleration: Vector<D>,
    /// Specific heat capacity c_v for T = e/c_v, J/(kg K).
    pub heat_capacity: f64,
    /// A lower bound on the fluid density, kg/m^D, applied by the integrators after every
    /// density update (`None`: none). Meant for free surfaces with the clipped Tait equation
    /// (p = 0 below ρ0), where it changes no pressure: continuity density keeps the kernel's
    /// missing neighbours of a particle carried into a thin sheet or film as a deficit
    /// (ρᵢ(t) − ρᵢ(0) = Σⱼ mⱼ (Wᵢⱼ(t) − Wᵢⱼ(0))), which a floor at ρ0 removes; SPHinXsys's
    /// free-surface density ρ = max(Σⱼ mⱼ Wᵢⱼ, ρ0) is the same bound. With an equation that
    /// has tension it would remove the tension: do not use it there.
    pub density_floor: Option<f64>,
}

/// A scene's physics, ready to evaluate rates.
#[derive(Debug, Clone)]
pub struct Model<const D: usize, K: Kernel<D>, T: PairTerm<D>> {
    /// The smoothing kernel.
    pub kernel: K,
    /// The pair terms (a tuple: see [`crate::terms`]).
    pub terms: T,
    /// Everything else.
    pub settings: ModelSettings<D>,
    grid: NeighborGrid<D>,
    list: NeighborList<D>,
    fields: ParticleFields<D>,
    /// Each Adami wall particle's fluid candidates, for the wall pass.
    wall_rows: WallRows<D>,
    pairs: HalfPairs<D>,
    shared: SharedRates<D>,
    /// The interacting pairs the density pass found, which the force pass that follows at
    /// the same positions replays.
    recorded: RecordedHits<D>,
    /// Each thread's buffer for a row's hits (kept, so that a warm step allocates nothing).
    hit_buffers: PerThread<HitBuffer<D>>,
    /// Set by the density pass after its neighbour search, taken by the force pass that
    /// follows at the same positions (which then skips the search and replays the density
    /// pass's pairs); cleared by anything else that may move or reorder particles.
    searched: bool,
    /// The force the fluid exerts on each wall particle at the last evaluation, N (zero for
    /// fluid), while recorded ([`Model::record_wall_forces`]); empty otherwise.
    wall_forces: Option<Vec<Vector<D>>>,
    /// Whether the rates' extra vector is the transport acceleration (a switched-on
    /// [`crate::terms::TransportVelocity`]).
    transport_velocity: bool,
    /// Force passes that replayed the density pass's pairs (for the tests).
    #[cfg(test)]
    replays: u64,
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>> Model<D, K, T> {
    /// Builds a model over `domain`; rejects an inconsistent composition.
    pub fn new(
        kernel: K,
        terms: T,
        settings: ModelSettings<D>,
        domain: Domain<D>,
    ) -> Result<Self, ConfigError> {
        let mut names = Vec::new();
        terms.names(&mut names);
        let has_continuity = names.contains(&"continuity");
        match (settings.density_method, has_continuity) {
            (DensityMethod::Continuity, false) => {
                return Err(ConfigError::new(
                    "density_method",
                    "continuity",
                    "continuity together with the Continuity pair term",
                    "add the continuity term, or use density_method = summation",
                ));
            }
            (DensityMethod::Summation, true) => {
                return Err(ConfigError::new(
                    "density_method",
                    "summation",
                    "summation without the Continuity pair term",
                    "drop the continuity term, or use density_method = continuity",
                ));
            }
            _ => {}
        }
        ConfigError::require_positive(
            "heat_capacity",
            settings.heat_capacity,
            "give c_v in J/(kg K); 1 when there is no energy equation",
        )?;
        if let Some(floor) = settings.density_floor {
            ConfigError::require_positive(
                "density_floor",
                floor,
                "give the bound in kg/m^D (ρ0 for a free surface), or none",
            )?;
            if settings.density_method == DensityMethod::Summation {
                return Err(ConfigError::new(
                    "density_floor",
                    floor.to_string(),
                    "a floor on the integrated density (density_method = continuity)",
                    "drop the floor, or use density_method = continuity",
                ));
            }
        }
        let transport_velocity =
            crate::terms::auxiliary_name(&terms)? == Some(crate::terms::TRANSPORT_ACCELERATION);
        let grid = NeighborGrid::new(domain, kernel.support_radius())?;
        let list = NeighborList::new(domain, kernel.support_radius())?;
        Ok(Self {
            kernel,
            terms,
            settings,
            grid,
            list,
            fields: ParticleFields::default(),
            wall_rows: WallRows::default(),
            pairs: HalfPairs::default(),
            shared: SharedRates::default(),
            recorded: RecordedHits::default(),
            hit_buffers: PerThread::default(),
            searched: false,
            wall_forces: None,
            transport_velocity,
            #[cfg(test)]
            replays: 0,
        })
    }

    /// Records, from the next evaluation on, the force the fluid exerts on each wall
    /// particle ([`Model::wall_forces`]): the pair sums a wall particle gets, times its mass,
    /// which the rates drop. Reading them changes no result.
    pub fn record_wall_forces(&mut self) {
        self.wall_forces.get_or_insert_with(Vec::new);
    }

    /// The force on each particle from the fluid at the last evaluation, N (per unit depth in
    /// 2D): a wall particle's reaction, zero for the fluid; empty unless recorded.
    pub fn wall_forces(&self) -> &[Vector<D>] {
        self.wall_forces.as_deref().unwrap_or(&[])
    }

    /// What the rates' extra vector ([`crate::terms::ParticleRate::auxiliary`]) holds, if a
    /// switched-on term writes it.
    pub fn auxiliary_name(&self) -> Option<&'static str> {
        crate::terms::auxiliary_name(&self.terms).unwrap_or(None)
    }

    /// The fields of the last evaluation (density, pressure, … per particle).
    pub fn fields(&self) -> &ParticleFields<D> {
        &self.fields
    }

    /// The neighbour grid of support-sized reach, rebuilt by [`Model::mean_neighbour_count`]
    /// and by the simulation's reordering (the pair passes use the model's neighbour list).
    pub fn grid(&self) -> &NeighborGrid<D> {
        &self.grid
    }

    /// Mutable grid access, for reordering particles by cell.
    pub fn grid_mut(&mut self) -> &mut NeighborGrid<D> {
        &mut self.grid
    }

    /// Follows a reordering or removal of the particles ([`crate::Particles::gather`] with
    /// the same `indices`): the neighbour list is remapped instead of rebuilt. Not calling it
    /// is safe too (the list notices that particles moved and rebuilds).
    pub fn gather(&mut self, indices: &[u32]) {
        self.searched = false;
        self.list.gather(indices);
        if let Some(forces) = &mut self.wall_forces
            && !forces.is_empty()
        {
            let gathered: Vec<Vector<D>> = indices.iter().map(|&k| forces[k as usize]).collect();
            *forces = gathered;
        }
    }

    /// How often the neighbour list was built so far (it is reused while no particle has
    /// moved more than half its skin).
    pub fn neighbour_list_builds(&self) -> u64 {
        self.list.builds()
    }

    /// Rebuilds the neighbour list at `positions` now (the passes rebuild it by themselves
    /// when a particle moved more than half the skin). Given a stored
    /// [`Model::neighbour_list_reference`], the list, and so every later rate, is then bitwise
    /// the one of the run the reference came from; a reference for another particle count is
    /// harmless (the next evaluation rebuilds).
    pub fn rebuild_neighbour_list(&mut self, positions: &[Vector<D>]) {
        self.searched = false;
        self.list.rebuild(positions);
    }

    /// The positions the neighbour list was built at, in the current particle order; `None`
    /// before the first evaluation. The half-list passes' rounding depends on the list (see
    /// `model/half_pairs.rs`): a checkpoint stores these so that a resumed run can
    /// [`Model::rebuild_neighbour_list`] there and continue bitwise as the uninterrupted run.
    pub fn neighbour_list_reference(&self) -> Option<&[Vector<D>]> {
        self.list.reference()
    }

    /// The neighbour list's skin: it holds the pairs within support + skin at its build, m.
    pub fn neighbour_list_skin(&self) -> f64 {
        self.list.skin()
    }

    /// Directed pairs the neighbour list holds (candidates within support + skin).
    pub fn neighbour_list_len(&self) -> usize {
        self.list.candidate_count()
    }

    /// The domain.
    pub fn domain(&self) -> &Domain<D> {
        self.grid.domain()
    }

    /// Names of the pair terms in the model.
    pub fn term_names(&self) -> Vec<&'static str> {
        let mut names = Vec::new();
        self.terms.names(&mut names);
        names
    }

    /// Mean number of neighbours (j ≠ i within the support) per fluid particle.
    pub fn mean_neighbour_count(&mut self, positions: &[Vector<D>], kinds: &[ParticleKind]) -> f64 {
        self.grid.rebuild(positions);
        let mut total = 0usize;
        let mut fluid = 0usize;
        for i in 0..positions.len() {
            if kinds[i] == ParticleKind::Fluid {
                fluid += 1;
                self.grid
                    .for_each_neighbor(i, positions, |_, _, _| total += 1);
                total -= 1;
            }
        }
        total as f64 / fluid.max(1) as f64
    }

    fn compute_fields(&mut self, state: &StateView<'_, D>) {
        let n = state.position.len();
        let fields = &mut self.fields;
        fields.resize(n);

        // Density: summation here; the integrated value is copied in the equation-of-state
        // loop below.
        let continuity = self.settings.density_method == DensityMethod::Continuity;
        if !continuity {
            let list = &self.list;
            let kernel = &self.kernel;
            let positions = state.position;
            let mass = &state.mass[..positions.len()];
            let self_weight = kernel.value(0.0);
            let longest = list.longest_row();
            self.hit_buffers.prepare(|hits| hits.reserve(longest));
            let hit_buffers = &self.hit_buffers;
            const ROWS: usize = 256;
            fields.density[..n]
                .par_chunks_mut(ROWS)
                .enumerate()
                .for_each(|(chunk, densities)| {
                    let mut hits = hit_buffers.lock();
                    for (k, density) in densities.iter_mut().enumerate() {
                        let i = chunk * ROWS + k;
                        // Self first, then the neighbours in ascending index.
                        let neighbours = list.with_neighbors(
                            i,
                            positions,
                            &mut hits,
                            |squared, out| kernel.values_of_squared(squared, out),
                            |indices, _, _, weights| {
                                let items = MassWeights {
                                    indices,
                                    weights,
                                    mass,
                                };
                                lane_sum(indices.len(), f64::plus_identity(), &items)
                            },
                        );
                        *density = mass[i] * self_weight + neighbours;
                    }
                });
        }

        // Pressure from the equation of state, in one loop with the copies of the velocity
        // (the viscous velocity, changed below for Adami walls) and the integrated density.
        let eos = self.settings.equation_of_state;
        let chunk = crate::PARTICLES_PER_TASK;
        (
            fields.pressure.par_chunks_mut(chunk),
            fields.pressure_over_density_squared.par_chunks_mut(chunk),
            fields.sound_speed.par_chunks_mut(chunk),
            fields.inverse_density.par_chunks_mut(chunk),
            fields.density.par_chunks_mut(chunk),
            fields.viscous_velocity.par_chunks_mut(chunk),
            state.density[..n].par_chunks(chunk),
            state.velocity[..n].par_chunks(chunk),
            state.energy[..n].par_chunks(chunk),
        )
            .into_par_iter()
            .for_each(
                |(
                    pressure,
                    pressure_over_density_squared,
                    sound_speed,
                    inverse_density,
                    density,
                    viscous_velocity,
                    state_density,
                    state_velocity,
                    energy,
                )| {
                    if continuity {
                        density.copy_from_slice(state_density);
                    }
                    viscous_velocity.copy_from_slice(state_velocity);
                    let out = StateFields {
                        pressure,
                        pressure_over_density_squared,
                        sound_speed,
                        inverse_density,
                    };
                    eos.fill_fields(density, energy, out);
                },
            );
        if self.terms.needs_temperature() {
            let heat_capacity = self.settings.heat_capacity;
            for (temperature, energy) in fields.temperature.iter_mut().zip(state.energy) {
                *temperature = energy / heat_capacity;
            }
        }

        // Wall values.
        if self.settings.wall_treatment == WallTreatment::Adami {
            wall_rows::extrapolate_wall_values(
                &mut self.wall_rows,
                &self.list,
                &self.kernel,
                state,
                &self.settings,
                fields,
                &mut self.hit_buffers,
            );
            for &i in self.wall_rows.walls() {
                let i = i as usize;
                fields.inverse_density[i] = 1.0 / fields.density[i];
            }
        }

        // Kernel gradient correction matrices of the fluid, from the densities above (walls'
        // included): each particle's own neighbour sum, the same bits on any thread count.
        if self.terms.needs_correction() {
            fields.resize_correction(n);
            let (list, kernel) = (&self.list, &self.kernel);
            let (density, mass, positions) = (&fields.density, state.mass, state.position);
            fields.correction[..n]
                .par_iter_mut()
                .enumerate()
                .with_min_len(crate::PARTICLES_PER_TASK)
                .for_each(|(i, correction)| {
                    *correction = if state.kind[i] == ParticleKind::Fluid {
                        crate::terms::correction_matrix(|add| {
                            list.for_each_neighbor(i, positions, |j, offset, squared| {
                                add(
                                    offset,
                                    kernel.gradient_factor(squared.sqrt()),
                                    mass[j] / density[j],
                                );
                            });
                        })
                    } else {
                        crate::dimension::Matrix::<D>::identity()
                    };
                });
        }
    }
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>> Model<D, K, T> {
    /// One evaluation, in stage order: neighbour search → density → pressure → wall values →
    /// pair terms → body force. `R` picks the terms: [`ParticleRate`] all of them,
    /// [`ForceRate`] the forces alone (dρ/dt left zero).
    fn evaluate<R: PairSum<D, T> + Shared<D> + IntoRate<D>>(
        &mut self,
        state: StateView<'_, D>,
        rates: &mut Vec<ParticleRate<D>>,
    ) {
        let n = state.position.len();
        // 1. Neighbour search: reuse the list unless a particle moved more than skin/2 (not
        // even checked right after the density pass at these positions, whose interacting
        // pairs are then replayed).
        let replay = std::mem::take(&mut self.searched);
        if replay {
            debug_assert!(self.list.is_current(state.position));
        } else {
            self.list.update(state.position);
        }
        // 2–4. Density, pressure, wall values.
        self.compute_fields(&state);
        // 5. Pair terms over the half list.
        let hits = if replay { Hits::Replay } else { Hits::Search };
        self.half_pass::<R>(&state, hits);
        // The walls' pair sums, before they are dropped: by the symmetry of the pair terms
        // each is the reaction of the fluid on that wall particle (read, not changed).
        if let Some(forces) = &mut self.wall_forces {
            forces.clear();
            forces.extend((0..n).map(|i| {
                if state.kind[i].is_wall() {
                    self.shared.acceleration(i) * state.mass[i]
                } else {
                    Vector::<D>::zeros()
                }
            }));
        }
        // 6. Body force on the fluid; walls are never accelerated (Adami walls get no pair
        // sums at all: their values are extrapolated, not integrated).
        rates.resize(n, ParticleRate::default());
        let settings = &self.settings;
        let adami = settings.wall_treatment == WallTreatment::Adami;
        self.shared
            .take_into::<T, R, _>(rates, |i, sum: R, rate: &mut ParticleRate<D>| {
                let mut sum = sum.into_rate();
                if state.kind[i] == ParticleKind::Fluid {
                    sum.acceleration += settings.body_force;
                } else if adami {
                    sum = ParticleRate::default();
                } else {
                    sum.acceleration = Vector::<D>::zeros();
                    sum.energy_rate = 0.0;
                    sum.auxiliary = Vector::<D>::zeros();
                }
                *rate = sum;
            });
    }

    /// The pair terms of `R` over the half list at the state's positions (the list must be
    /// current): afterwards `R::load(&self.shared, p)` is particle p's sum.
    fn half_pass<R: PairSum<D, T> + Shared<D>>(&mut self, state: &StateView<'_, D>, hits: Hits) {
        // Adami walls take no pair sums: their wall–wall pairs are dropped.
        let adami = self.settings.wall_treatment == WallTreatment::Adami;
        let kind = state.kind;
        let remade = self.pairs.update(&self.list, kind, |i, j| {
            !adami || kind[i] == ParticleKind::Fluid || kind[j] == ParticleKind::Fluid
        });
        // A record is of the half list it was made with (remade only if the particles' kinds
        // changed since the density pass: then the pairs are searched again).
        let hits = match hits {
            Hits::Replay if remade => Hits::Search,
            hits => hits,
        };
        #[cfg(test)]
        {
            self.replays += u64::from(matches!(hits, Hits::Replay));
        }
        let inputs = PassInputs {
            list: &self.list,
            pairs: &self.pairs,
            kernel: &self.kernel,
            terms: &self.terms,
            state,
            fields: &self.fields,
        };
        half_pass::<D, K, T, R>(
            &inputs,
            &mut self.shared,
            &mut self.recorded,
            &mut self.hit_buffers,
            hits,
        );
    }
}

/// `destination.copy_from_slice(source)` in parallel chunks.
fn parallel_copy<V: Copy + Send + Sync>(destination: &mut [V], source: &[V]) {
    destination
        .par_chunks_mut(crate::PARTICLES_PER_TASK)
        .zip(source.par_chunks(crate::PARTICLES_PER_TASK))
        .for_each(|(destination, source)| destination.copy_from_slice(source));
}

/// A pass's partial sum as the rates it stands for.
trait IntoRate<const D: usize> {
    fn into_rate(self) -> ParticleRate<D>;
}

impl<const D: usize> IntoRate<D> for ParticleRate<D> {
    #[inline(always)]
    fn into_rate(self) -> ParticleRate<D> {
        self
    }
}

impl<const D: usize> IntoRate<D> for ForceRate<D> {
    #[inline(always)]
    fn into_rate(self) -> ParticleRate<D> {
        self.0
    }
}

/// Independent partial sums per particle in the pair loops: neighbour k adds to lane k mod
/// `LANES`, and the lanes are added in a fixed tree at the end. This breaks the chain of
/// dependent additions (several terms add to the same acceleration per pair) and lets the
/// compiler run lanes side by side. The order depends only on the neighbours' ascending
/// indices, so it is the same for any thread count and any neighbour-list history.
const LANES: usize = 4;
const _: () = assert!(LANES == 4, "lane_sum is written out for four lanes");
const _: () = assert!(
    LANES == crate::terms::PAIR_LANES,
    "the terms' lanes are the pair loops' lanes"
);

/// A partial sum of the pair loops.
trait PartialSum: Copy {
    /// The empty sum: −0.0 in every component, the IEEE additive identity (−0.0 + x is x for
    /// every x, +0.0 + x is not for x = −0.0), so the compiler drops the first addition to
    /// a fresh sum: a pair's j half is its terms' values themselves.
    fn plus_identity() -> Self;
    /// The sum of two partial sums.
    fn plus(self, other: Self) -> Self;
}

impl PartialSum for f64 {
    #[inline(always)]
    fn plus_identity() -> Self {
        -0.0
    }
    #[inline(always)]
    fn plus(self, other: Self) -> Self {
        self + other
    }
}

impl<const D: usize> PartialSum for ParticleRate<D> {
    #[inline(always)]
    fn plus_identity() -> Self {
        ParticleRate {
            acceleration: Vector::<D>::repeat(-0.0),
            density_rate: -0.0,
            energy_rate: -0.0,
            auxiliary: Vector::<D>::repeat(-0.0),
        }
    }
    #[inline(always)]
    fn plus(self, other: Self) -> Self {
        ParticleRate {
            acceleration: self.acceleration + other.acceleration,
            density_rate: self.density_rate + other.density_rate,
            energy_rate: self.energy_rate + other.energy_rate,
            auxiliary: self.auxiliary + other.auxiliary,
        }
    }
}

/// Item k of a lane sum (a trait, not a closure, so that it is inlined at every unrolled
/// call site).
trait LaneItem<R> {
    /// Adds item k to `sum`.
    fn add(&self, k: usize, sum: &mut R);
}

/// Σₖ over `count` items, item k added to lane k mod [`LANES`], the lanes then summed
/// pairwise: ((l0 + l1) + (l2 + l3)). The lanes are four locals (kept in registers).
#[inline(always)]
fn lane_sum<R: PartialSum, A: LaneItem<R>>(count: usize, zero: R, items: &A) -> R {
    let (mut l0, mut l1, mut l2, mut l3) = (zero, zero, zero, zero);
    let full = count - count % LANES;
    let mut base = 0;
    while base < full {
        items.add(base, &mut l0);
        items.add(base + 1, &mut l1);
        items.add(base + 2, &mut l2);
        items.add(base + 3, &mut l3);
        base += LANES;
    }
    let rest = count - full;
    if rest > 0 {
        items.add(full, &mut l0);
    }
    if rest > 1 {
        items.add(full + 1, &mut l1);
    }
    if rest > 2 {
        items.add(full + 2, &mut l2);
    }
    l0.plus(l1).plus(l2.plus(l3))
}

/// Summation density: item k is mⱼ W(rᵢⱼ) of neighbour k.
struct MassWeights<'a> {
    indices: &'a [u32],
    weights: &'a [f64],
    mass: &'a [f64],
}

impl LaneItem<f64> for MassWeights<'_> {
    #[inline(always)]
    fn add(&self, k: usize, sum: &mut f64) {
        *sum += self.mass[self.indices[k] as usize] * self.weights[k];
    }
}

/// The force pass's partial sum: acceleration and energy rate, no density terms.
#[derive(Debug, Clone, Copy)]
struct ForceRate<const D: usize>(ParticleRate<D>);

impl<const D: usize> PartialSum for ForceRate<D> {
    #[inline(always)]
    fn plus_identity() -> Self {
        ForceRate(ParticleRate::plus_identity())
    }
    #[inline(always)]
    fn plus(self, other: Self) -> Self {
        ForceRate(self.0.plus(other.0))
    }
}

impl<const D: usize, T: PairTerm<D>> PairSum<D, T> for ForceRate<D> {
    type Lanes = RateLanes<D>;
    #[inline(always)]
    fn accumulate_pair(terms: &T, pair: &Pair<D>, sum_i: &mut Self, sum_j: &mut Self) {
        terms.accumulate_pair_forces(pair, &mut sum_i.0, &mut sum_j.0);
    }
    #[inline(always)]
    fn lanes_identity() -> RateLanes<D> {
        RateLanes::splat(&ParticleRate::plus_identity())
    }
    #[inline(always)]
    fn accumulate_lanes(
        terms: &T,
        pairs: &PairLanes<D>,
        sum_i: &mut RateLanes<D>,
        sum_j: &mut RateLanes<D>,
    ) {
        terms.accumulate_pair_forces_lanes(pairs, sum_i, sum_j);
    }
    #[inline(always)]
    fn lane(lanes: &RateLanes<D>, l: usize) -> Self {
        ForceRate(lanes.lane(l))
    }
}

/// What a pass adds per pair: all terms ([`ParticleRate`]), the forces alone
/// ([`ForceRate`]) or the density terms (f64).
trait PairSum<const D: usize, T: PairTerm<D>>: PartialSum {
    /// Four partial sums, lane by lane ([`crate::terms::lanes`]).
    type Lanes: Copy;
    /// Adds the pair's contribution to i and its swapped contribution to j.
    fn accumulate_pair(terms: &T, pair: &Pair<D>, sum_i: &mut Self, sum_j: &mut Self);
    /// [`PartialSum::plus_identity`] in every lane.
    fn lanes_identity() -> Self::Lanes;
    /// [`PairSum::accumulate_pair`] for the four pairs of `pairs`, lane by lane.
    fn accumulate_lanes(
        terms: &T,
        pairs: &PairLanes<D>,
        sum_i: &mut Self::Lanes,
        sum_j: &mut Self::Lanes,
    );
    /// Lane l.
    fn lane(lanes: &Self::Lanes, l: usize) -> Self;
}

impl<const D: usize, T: PairTerm<D>> PairSum<D, T> for ParticleRate<D> {
    type Lanes = RateLanes<D>;
    #[inline(always)]
    fn accumulate_pair(terms: &T, pair: &Pair<D>, sum_i: &mut Self, sum_j: &mut Self) {
        terms.accumulate_pair(pair, sum_i, sum_j);
    }
    #[inline(always)]
    fn lanes_identity() -> RateLanes<D> {
        RateLanes::splat(&ParticleRate::plus_identity())
    }
    #[inline(always)]
    fn accumulate_lanes(
        terms: &T,
        pairs: &PairLanes<D>,
        sum_i: &mut RateLanes<D>,
        sum_j: &mut RateLanes<D>,
    ) {
        terms.accumulate_pair_lanes(pairs, sum_i, sum_j);
    }
    #[inline(always)]
    fn lane(lanes: &RateLanes<D>, l: usize) -> Self {
        lanes.lane(l)
    }
}

impl<const D: usize, T: PairTerm<D>> PairSum<D, T> for f64 {
    type Lanes = Lanes;
    #[inline(always)]
    fn accumulate_pair(terms: &T, pair: &Pair<D>, sum_i: &mut Self, sum_j: &mut Self) {
        terms.accumulate_pair_density(pair, sum_i, sum_j);
    }
    #[inline(always)]
    fn lanes_identity() -> Lanes {
        Lanes::splat(-0.0)
    }
    #[inline(always)]
    fn accumulate_lanes(terms: &T, pairs: &PairLanes<D>, sum_i: &mut Lanes, sum_j: &mut Lanes) {
        terms.accumulate_pair_density_lanes(pairs, sum_i, sum_j);
    }
    #[inline(always)]
    fn lane(lanes: &Lanes, l: usize) -> Self {
        lanes.lane(l)
    }
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>> RateModel<D> for Model<D, K, T> {
    fn rates(&mut self, state: StateView<'_, D>, rates: &mut Vec<ParticleRate<D>>) {
        self.searched = false;
        self.evaluate::<ParticleRate<D>>(state, rates);
    }

    fn drifts_with_transport_velocity(&self) -> bool {
        self.transport_velocity
    }

    fn constrain_density(&self, density: &mut [f64], kind: &[ParticleKind]) {
        if let Some(floor) = self.settings.density_floor {
            density
                .par_iter_mut()
                .zip(kind)
                .with_min_len(crate::PARTICLES_PER_TASK)
                .for_each(|(density, kind)| {
                    if *kind == ParticleKind::Fluid && *density < floor {
                        *density = floor;
                    }
                });
        }
    }

    /// The forces alone: the density terms ran in the preceding density pass, so dρ/dt is
    /// left zero here (the pass skips continuity and δ-SPH), and that pass's neighbour
    /// search holds (the positions are the same: the trait's contract).
    fn rates_at_same_positions(
        &mut self,
        state: StateView<'_, D>,
        rates: &mut Vec<ParticleRate<D>>,
    ) {
        self.evaluate::<ForceRate<D>>(state, rates);
    }

    /// The density pass alone: neighbour search, then the density terms (continuity, δ-SPH).
    fn density_rates(&mut self, state: StateView<'_, D>, density_rates: &mut Vec<f64>) {
        let n = state.position.len();
        density_rates.resize(n, 0.0);
        self.searched = false;
        if self.settings.density_method == DensityMethod::Summation {
            density_rates.iter_mut().for_each(|rate| *rate = 0.0);
            return;
        }
        self.list.update(state.position);
        self.searched = true;
        self.fields.resize(n);
        parallel_copy(&mut self.fields.density, state.density);
        self.half_pass::<f64>(&state, Hits::Record);
        let adami = self.settings.wall_treatment == WallTreatment::Adami;
        self.shared
            .take_into::<T, f64, _>(density_rates, |i, sum: f64, rate: &mut f64| {
                *rate = if state.kind[i] == ParticleKind::Fluid || !adami {
                    sum
                } else {
                    0.0
                };
            });
    }

    fn periodic_domain(&self) -> Option<Domain<D>> {
        let domain = self.grid.domain();
        domain.periodic.iter().any(|p| *p).then_some(*domain)
    }
}

#[cfg(test)]
mod tests;
