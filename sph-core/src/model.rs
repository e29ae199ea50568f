//! `Model<D, K, T>`: a scene's physics — kernel `K`, pair terms `T`, equation of state, density
//! method, wall treatment and body force — and the one function that evaluates its rates.

use rayon::prelude::*;

use crate::boundary::{WallTreatment, adami};
use crate::dimension::Vector;
use crate::equation_of_state::EquationOfState;
use crate::error::ConfigError;
use crate::integrator::{RateModel, StateView};
use crate::kernel::Kernel;
use crate::neighbor_grid::{Domain, NeighborBuffer, NeighborGrid};
use crate::particles::ParticleKind;
use crate::terms::{Pair, PairTerm, ParticleFields, ParticleRate};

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
        Ok(Self {
            kernel,
            terms,
            settings,
            grid,
            fields: ParticleFields::default(),
            wall_scratch: Vec::new(),
        })
    }

    /// The fields of the last evaluation (density, pressure, … per particle).
    pub fn fields(&self) -> &ParticleFields<D> {
        &self.fields
    }

    /// The neighbour grid (rebuilt at every evaluation).
    pub fn grid(&self) -> &NeighborGrid<D> {
        &self.grid
    }

    /// Mutable grid access, for reordering particles by cell.
    pub fn grid_mut(&mut self) -> &mut NeighborGrid<D> {
        &mut self.grid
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
        fields.sound_speed.resize(n, 0.0);
        fields.viscous_velocity.clear();
        fields.viscous_velocity.extend_from_slice(state.velocity);

        // Density: summation or the integrated value.
        match self.settings.density_method {
            DensityMethod::Continuity => fields.density.copy_from_slice(state.density),
            DensityMethod::Summation => {
                let grid = &self.grid;
                let kernel = &self.kernel;
                let positions = state.position;
                let mass = &state.mass[..positions.len()];
                fields
                    .density
                    .par_iter_mut()
                    .enumerate()
                    .with_min_len(256)
                    .for_each_init(PairBuffer::<D>::new, |buffer, (i, density)| {
                        let mut sum = 0.0;
                        grid.for_each_neighbor_buffered(
                            i,
                            positions,
                            buffer,
                            |indices, _, squared| {
                                for k in 0..indices.len() {
                                    sum +=
                                        mass[indices[k] as usize] * kernel.value(squared[k].sqrt());
                                }
                            },
                        );
                        *density = sum;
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
            .zip(fields.density.par_iter().zip(state.energy.par_iter()))
            .with_min_len(4096)
            .for_each(
                |(
                    ((pressure, pressure_over_density_squared), sound_speed),
                    (&density, &energy),
                )| {
                    let p = eos.pressure(density, energy);
                    *pressure = p;
                    *pressure_over_density_squared = p / (density * density);
                    *sound_speed = eos.sound_speed(density, energy);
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
            adami::extrapolate_wall_values(
                &self.grid,
                &self.kernel,
                state,
                &self.settings,
                fields,
                &mut self.wall_scratch,
            );
        }
    }
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>> Model<D, K, T> {
    /// One evaluation, in stage order: neighbour search → density → pressure → wall values →
    /// pair terms → body force.
    fn evaluate(
        &mut self,
        state: StateView<'_, D>,
        rates: &mut Vec<ParticleRate<D>>,
        rebuild_neighbours: bool,
    ) {
        let n = state.position.len();
        // 1. Neighbour search.
        if rebuild_neighbours {
            self.grid.rebuild(state.position);
        }
        // 2–4. Density, pressure, wall values.
        self.compute_fields(&state);
        // 5. Pair terms (gather: each particle writes only its own rates).
        rates.resize(n, ParticleRate::default());
        let grid = &self.grid;
        let kernel = &self.kernel;
        let terms = &self.terms;
        let fields = &self.fields;
        let settings = &self.settings;
        let smoothing_length = kernel.smoothing_length();
        let adami = settings.wall_treatment == WallTreatment::Adami;
        rates
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each_init(PairBuffer::<D>::new, |buffer, (i, rate)| {
                let mut sum = ParticleRate::default();
                let is_fluid = state.kind[i] == ParticleKind::Fluid;
                if is_fluid || !adami {
                    let visit = |pair: &Pair<D>| terms.accumulate(pair, &mut sum);
                    for_each_pair(
                        grid,
                        kernel,
                        &state,
                        fields,
                        smoothing_length,
                        i,
                        buffer,
                        visit,
                    );
                }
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

/// Neighbours buffered per particle in the pair passes (more are handed over in batches).
const PAIR_BUFFER: usize = 256;

/// Per-task scratch of the pair passes.
type PairBuffer<const D: usize> = NeighborBuffer<D, PAIR_BUFFER>;

/// Calls `visit` with the [`Pair`] of particle `i` and each neighbour `j ≠ i`.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn for_each_pair<const D: usize, K: Kernel<D>, F: FnMut(&Pair<D>)>(
    grid: &NeighborGrid<D>,
    kernel: &K,
    state: &StateView<'_, D>,
    fields: &ParticleFields<D>,
    smoothing_length: f64,
    i: usize,
    buffer: &mut PairBuffer<D>,
    mut visit: F,
) {
    // Slices of one length, so one bounds check on j covers every array.
    let n = state.position.len();
    let velocity = &state.velocity[..n];
    let mass = &state.mass[..n];
    let kind = &state.kind[..n];
    let velocity_i = velocity[i];
    grid.for_each_neighbor_buffered(i, state.position, buffer, |indices, offsets, squared| {
        for k in 0..indices.len() {
            let j = indices[k] as usize;
            if j == i {
                continue;
            }
            let distance_squared = squared[k];
            let pair = Pair {
                i,
                j,
                offset: offsets[k],
                distance_squared,
                gradient_factor: kernel.gradient_factor(distance_squared.sqrt()),
                velocity_difference: velocity_i - velocity[j],
                mass_j: mass[j],
                j_is_fluid: kind[j] == ParticleKind::Fluid,
                smoothing_length,
                fields,
            };
            visit(&pair);
        }
    });
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>> RateModel<D> for Model<D, K, T> {
    fn rates(&mut self, state: StateView<'_, D>, rates: &mut Vec<ParticleRate<D>>) {
        self.evaluate(state, rates, true);
    }

    fn rates_at_same_positions(
        &mut self,
        state: StateView<'_, D>,
        rates: &mut Vec<ParticleRate<D>>,
    ) {
        self.evaluate(state, rates, false);
    }

    /// The density pass alone: neighbour search, then the density terms (continuity, δ-SPH).
    fn density_rates(&mut self, state: StateView<'_, D>, density_rates: &mut Vec<f64>) {
        let n = state.position.len();
        self.grid.rebuild(state.position);
        density_rates.resize(n, 0.0);
        if self.settings.density_method == DensityMethod::Summation {
            density_rates.iter_mut().for_each(|rate| *rate = 0.0);
            return;
        }
        self.fields.density.clear();
        self.fields.density.extend_from_slice(state.density);
        let grid = &self.grid;
        let kernel = &self.kernel;
        let terms = &self.terms;
        let fields = &self.fields;
        let smoothing_length = kernel.smoothing_length();
        let adami = self.settings.wall_treatment == WallTreatment::Adami;
        density_rates
            .par_iter_mut()
            .enumerate()
            .with_min_len(256)
            .for_each_init(PairBuffer::<D>::new, |buffer, (i, rate)| {
                let mut sum = 0.0;
                if state.kind[i] == ParticleKind::Fluid || !adami {
                    let visit = |pair: &Pair<D>| terms.accumulate_density(pair, &mut sum);
                    for_each_pair(
                        grid,
                        kernel,
                        &state,
                        fields,
                        smoothing_length,
                        i,
                        buffer,
                        visit,
                    );
                }
                *rate = sum;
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
