//! `Model<D, K, T>`: a scene's physics — kernel `K`, pair terms `T`, equation of state, density
//! method, wall treatment and body force — and the one function that evaluates its rates.
//!
//! The pair passes (density, walls, forces) run over the model's own neighbour list with a
//! skin ([`neighbor_list`]), rebuilt only when some particle moved more than half the skin:
//! a kick-drift-kick step evaluates its density and force passes at the same positions, and
//! channel flows barely move between steps, so the search is paid rarely instead of per pass.

mod neighbor_list;

use rayon::prelude::*;

use crate::boundary::{WallTreatment, adami};
use crate::dimension::Vector;
use crate::equation_of_state::EquationOfState;
use crate::error::ConfigError;
use crate::integrator::{RateModel, StateView};
use crate::kernel::Kernel;
use crate::neighbor_grid::{Domain, NeighborGrid};
use crate::particles::ParticleKind;
use crate::terms::{Pair, PairTerm, ParticleFields, ParticleRate};
use neighbor_list::{HitBuffer, NeighborList};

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
}

/// A scene's physics, ready to evaluate rates.
#[derive(Debug, Clone)]
pub struct Model<const D: usize, K: Kernel<D>, T: PairTerm<D>> {
    /// The smoothing kernel.
    pub kernel: K,
    /// The pair terms, composed at compile time.
    pub terms: T,
    /// Everything else.
    pub settings: ModelSettings<D>,
    grid: NeighborGrid<D>,
    list: NeighborList<D>,
    fields: ParticleFields<D>,
    wall_scratch: Vec<adami::WallValues<D>>,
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
        let grid = NeighborGrid::new(domain, kernel.support_radius())?;
        let list = NeighborList::new(domain, kernel.support_radius())?;
        Ok(Self {
            kernel,
            terms,
            settings,
            grid,
            list,
            fields: ParticleFields::default(),
            wall_scratch: Vec::new(),
        })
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
        self.list.gather(indices);
    }

    /// How often the neighbour list was built so far (it is reused while no particle has
    /// moved more than half its skin).
    pub fn neighbour_list_builds(&self) -> u64 {
        self.list.builds()
    }

    /// Rebuilds the neighbour list at `positions` now (benches; the passes rebuild it by
    /// themselves when a particle moved more than half the skin).
    pub fn rebuild_neighbour_list(&mut self, positions: &[Vector<D>]) {
        self.list.rebuild(positions);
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
        fields.density.resize(n, 0.0);
        fields.pressure.resize(n, 0.0);
        fields.pressure_over_density_squared.resize(n, 0.0);
        fields.inverse_density.resize(n, 0.0);
        fields.sound_speed.resize(n, 0.0);
        fields.viscous_velocity.clear();
        fields.viscous_velocity.extend_from_slice(state.velocity);

        // Density: summation or the integrated value.
        match self.settings.density_method {
            DensityMethod::Continuity => fields.density.copy_from_slice(state.density),
            DensityMethod::Summation => {
                let list = &self.list;
                let kernel = &self.kernel;
                let positions = state.position;
                let mass = &state.mass[..positions.len()];
                let self_weight = kernel.value(0.0);
                fields
                    .density
                    .par_iter_mut()
                    .enumerate()
                    .with_min_len(256)
                    .for_each_init(HitBuffer::default, |hits, (i, density)| {
                        // Self first, then the neighbours in ascending index.
                        let neighbours = list.with_neighbors(
                            i,
                            positions,
                            hits,
                            |squared| kernel.value(squared.sqrt()),
                            |indices, _, _, weights| {
                                let items = MassWeights {
                                    indices,
                                    weights,
                                    mass,
                                };
                                lane_sum(indices.len(), 0.0, &items)
                            },
                        );
                        *density = mass[i] * self_weight + neighbours;
                    });
            }
        }

        // Pressure from the equation of state.
        let eos = self.settings.equation_of_state;
        fields
            .pressure
            .par_iter_mut()
            .zip(fields.pressure_over_density_squared.par_iter_mut())
            .zip(fields.sound_speed.par_iter_mut())
            .zip(fields.inverse_density.par_iter_mut())
            .zip(fields.density.par_iter().zip(state.energy.par_iter()))
            .with_min_len(4096)
            .for_each(
                |(
                    (((pressure, pressure_over_density_squared), sound_speed), inverse_density),
                    (&density, &energy),
                )| {
                    let p = eos.pressure(density, energy);
                    *pressure = p;
                    *pressure_over_density_squared = p / (density * density);
                    *sound_speed = eos.sound_speed(density, energy);
                    *inverse_density = 1.0 / density;
                },
            );
        if self.terms.needs_temperature() {
            let heat_capacity = self.settings.heat_capacity;
            fields.temperature.clear();
            fields
                .temperature
                .extend(state.energy.iter().map(|e| e / heat_capacity));
        }

        // Wall values.
        if self.settings.wall_treatment == WallTreatment::Adami {
            adami::extrapolate_wall_values_with(
                &self.list,
                &self.kernel,
                state,
                &self.settings,
                fields,
                &mut self.wall_scratch,
            );
            for i in 0..n {
                if state.kind[i] == ParticleKind::Wall {
                    fields.inverse_density[i] = 1.0 / fields.density[i];
                }
            }
        }
    }
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>> Model<D, K, T> {
    /// One evaluation, in stage order: neighbour search → density → pressure → wall values →
    /// pair terms → body force.
    fn evaluate(&mut self, state: StateView<'_, D>, rates: &mut Vec<ParticleRate<D>>) {
        let n = state.position.len();
        // 1. Neighbour search: reuse the list unless a particle moved more than skin/2.
        self.list.update(state.position);
        // 2–4. Density, pressure, wall values.
        self.compute_fields(&state);
        // 5. Pair terms (gather: each particle writes only its own rates).
        rates.resize(n, ParticleRate::default());
        let list = &self.list;
        let kernel = &self.kernel;
        let terms = &self.terms;
        let fields = &self.fields;
        let settings = &self.settings;
        let adami = settings.wall_treatment == WallTreatment::Adami;
        rates
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each_init(HitBuffer::default, |hits, (i, rate)| {
                let is_fluid = state.kind[i] == ParticleKind::Fluid;
                let mut sum = if is_fluid || !adami {
                    sum_over_pairs::<D, K, T, ParticleRate<D>>(
                        list, kernel, terms, &state, fields, i, hits,
                    )
                } else {
                    ParticleRate::default()
                };
                // 6. Body force on the fluid; walls are never accelerated.
                if is_fluid {
                    sum.acceleration += settings.body_force;
                } else {
                    sum.acceleration = Vector::<D>::zeros();
                    sum.energy_rate = 0.0;
                }
                *rate = sum;
            });
    }
}

/// Independent partial sums per particle in the pair loops: neighbour k adds to lane k mod
/// `LANES`, and the lanes are added in a fixed tree at the end. This breaks the chain of
/// dependent additions (several terms add to the same acceleration per pair) and lets the
/// compiler run lanes side by side. The order depends only on the neighbours' ascending
/// indices, so it is the same for any thread count and any neighbour-list history.
const LANES: usize = 4;

/// A partial sum of the pair loops.
trait PartialSum: Copy {
    /// The empty sum.
    fn plus_identity() -> Self;
    /// The sum of two partial sums.
    fn plus(self, other: Self) -> Self;
}

impl PartialSum for f64 {
    #[inline(always)]
    fn plus_identity() -> Self {
        0.0
    }
    #[inline(always)]
    fn plus(self, other: Self) -> Self {
        self + other
    }
}

impl<const D: usize> PartialSum for ParticleRate<D> {
    #[inline(always)]
    fn plus_identity() -> Self {
        ParticleRate::default()
    }
    #[inline(always)]
    fn plus(self, other: Self) -> Self {
        ParticleRate {
            acceleration: self.acceleration + other.acceleration,
            density_rate: self.density_rate + other.density_rate,
            energy_rate: self.energy_rate + other.energy_rate,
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
/// pairwise: ((l0 + l1) + (l2 + l3)).
#[inline(always)]
fn lane_sum<R: PartialSum, A: LaneItem<R>>(count: usize, zero: R, items: &A) -> R {
    let mut lanes = [zero; LANES];
    let full = count - count % LANES;
    let mut base = 0;
    while base < full {
        for (lane, sum) in lanes.iter_mut().enumerate() {
            items.add(base + lane, sum);
        }
        base += LANES;
    }
    for (lane, sum) in lanes.iter_mut().enumerate().take(count - full) {
        items.add(full + lane, sum);
    }
    let mut width = 1;
    while width < LANES {
        let mut k = 0;
        while k < LANES {
            lanes[k] = lanes[k].plus(lanes[k + width]);
            k += 2 * width;
        }
        width *= 2;
    }
    lanes[0]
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

/// What a pass adds per pair: all terms ([`ParticleRate`]) or the density terms (f64).
trait PairSum<const D: usize, T: PairTerm<D>>: PartialSum {
    /// Adds the pair's contribution.
    fn accumulate(terms: &T, pair: &Pair<D>, sum: &mut Self);
}

impl<const D: usize, T: PairTerm<D>> PairSum<D, T> for ParticleRate<D> {
    #[inline(always)]
    fn accumulate(terms: &T, pair: &Pair<D>, sum: &mut Self) {
        terms.accumulate(pair, sum);
    }
}

impl<const D: usize, T: PairTerm<D>> PairSum<D, T> for f64 {
    #[inline(always)]
    fn accumulate(terms: &T, pair: &Pair<D>, sum: &mut Self) {
        terms.accumulate_density(pair, sum);
    }
}

/// The pairs of particle i with its neighbours, as a lane sum's items.
struct Pairs<'a, const D: usize, T> {
    terms: &'a T,
    i: usize,
    indices: &'a [u32],
    offsets: &'a [Vector<D>],
    squared: &'a [f64],
    gradient_factors: &'a [f64],
    velocity_i: Vector<D>,
    velocity: &'a [Vector<D>],
    mass: &'a [f64],
    kind: &'a [ParticleKind],
    smoothing_length: f64,
    fields: &'a ParticleFields<D>,
}

impl<const D: usize, T: PairTerm<D>, R: PairSum<D, T>> LaneItem<R> for Pairs<'_, D, T> {
    #[inline(always)]
    fn add(&self, k: usize, sum: &mut R) {
        let j = self.indices[k] as usize;
        let pair = Pair {
            i: self.i,
            j,
            offset: self.offsets[k],
            distance_squared: self.squared[k],
            gradient_factor: self.gradient_factors[k],
            velocity_difference: self.velocity_i - self.velocity[j],
            mass_j: self.mass[j],
            j_is_fluid: self.kind[j] == ParticleKind::Fluid,
            smoothing_length: self.smoothing_length,
            fields: self.fields,
        };
        R::accumulate(self.terms, &pair, sum);
    }
}

/// Σⱼ of the terms over the [`Pair`]s of particle `i` and each neighbour `j ≠ i` within the
/// support, in lanes (see [`LANES`]): all terms for `R` = [`ParticleRate`], the density
/// terms for `R` = f64.
#[inline(always)]
fn sum_over_pairs<const D: usize, K: Kernel<D>, T: PairTerm<D>, R: PairSum<D, T>>(
    list: &NeighborList<D>,
    kernel: &K,
    terms: &T,
    state: &StateView<'_, D>,
    fields: &ParticleFields<D>,
    i: usize,
    hits: &mut HitBuffer<D>,
) -> R {
    // Slices of one length, so one bounds check on j covers every array.
    let n = state.position.len();
    let velocity = &state.velocity[..n];
    list.with_neighbors(
        i,
        state.position,
        hits,
        |squared| kernel.gradient_factor(squared.sqrt()),
        |indices, offsets, squared, gradient_factors| {
            let pairs = Pairs {
                terms,
                i,
                indices,
                offsets,
                squared,
                gradient_factors,
                velocity_i: velocity[i],
                velocity,
                mass: &state.mass[..n],
                kind: &state.kind[..n],
                smoothing_length: kernel.smoothing_length(),
                fields,
            };
            lane_sum(indices.len(), R::plus_identity(), &pairs)
        },
    )
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>> RateModel<D> for Model<D, K, T> {
    fn rates(&mut self, state: StateView<'_, D>, rates: &mut Vec<ParticleRate<D>>) {
        self.evaluate(state, rates);
    }

    fn rates_at_same_positions(
        &mut self,
        state: StateView<'_, D>,
        rates: &mut Vec<ParticleRate<D>>,
    ) {
        self.evaluate(state, rates);
    }

    /// The density pass alone: neighbour search, then the density terms (continuity, δ-SPH).
    fn density_rates(&mut self, state: StateView<'_, D>, density_rates: &mut Vec<f64>) {
        let n = state.position.len();
        density_rates.resize(n, 0.0);
        if self.settings.density_method == DensityMethod::Summation {
            density_rates.iter_mut().for_each(|rate| *rate = 0.0);
            return;
        }
        self.list.update(state.position);
        self.fields.density.clear();
        self.fields.density.extend_from_slice(state.density);
        let list = &self.list;
        let kernel = &self.kernel;
        let terms = &self.terms;
        let fields = &self.fields;
        let adami = self.settings.wall_treatment == WallTreatment::Adami;
        density_rates
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each_init(HitBuffer::default, |hits, (i, rate)| {
                *rate = if state.kind[i] == ParticleKind::Fluid || !adami {
                    sum_over_pairs::<D, K, T, f64>(list, kernel, terms, &state, fields, i, hits)
                } else {
                    0.0
                };
            });
    }

    fn wrap_positions(&self, positions: &mut [Vector<D>]) {
        let domain = self.grid.domain();
        if domain.periodic.iter().any(|p| *p) {
            for position in positions {
                domain.wrap(position);
            }
        }
    }
}

#[cfg(test)]
mod tests;
