//! Poiseuille flow at Re ≥ 100 run for many diffusion times (SPH is known to go
//! unstable on long Poiseuille runs, Song et al. 2018): the profile against the start-up series
//! of Morris, Fox & Zhu (1997) and its steady parabola u = F y (L − y)/(2ν).
//!
//! Walls at y = 0 and y = L are Adami (or fixed) particle layers, periodic along x.
//!
//! Why the profile wanders (measured, quintic h = Δx, N = 10, Ma 0.1): while the particles
//! stay on their square lattice (to t ≈ 0.3 L²/ν) the profile follows the start-up series
//! within 2 %. Then the sheared lattice breaks up: rows mix across the whole channel, the
//! continuity density drifts up 2 %. From then on the disordered, sheared arrangement carries
//! a share of the shear stress through the *pressure* pair forces (none on the lattice; 8–21 %
//! averaged over every 100th step after 2 L²/ν, 30–130 % in single snapshots when the error
//! is above 20 %), which fluctuates with the pressure noise; the viscous term carries the rest, so the velocity gradient and the flow rate are too low by a varying 5–25 %. It
//! is the mean profile that is off (the error of Δx-bin means equals the per-particle error),
//! and the kinetic momentum flux of the particle noise, −ρ⟨u′v⟩, is negligible (≈ −1 %).
//! The remedies are case parameters, recorded in the summary and scalars: δ-SPH density
//! diffusion, particle shifting, background pressure and Shepard density re-initialisation;
//! none holds 2 % at Re = 100 (see tests/hard_long_poiseuille.rs for the numbers).
//!
//! **Not the lattice instability of the still-water column.** There the square lattice is
//! unstable at h = Δx because a rows-sliding mode's only stiffness is the pressure times a
//! lattice sum of the kernel Hessian, negative at h = Δx and ≥ 0 for the quintic spline in
//! h/Δx ∈ [1.20, 1.31] (`sph_verify::lattice_stability`). The
//! channel starts at p = 0 (ρ = ρ0, no gravity), where that mode has no stiffness of either
//! sign at any h/Δx: the lattice here is broken up by the shear itself, and moving h/Δx into
//! the stable band does not help. Measured with `Scheme { smoothing_ratio:
//! SmoothingRatio::Fixed(r), ..Scheme::adami() }`, 3 L²/ν unless said (worst relative L2
//! against the parabola over the samples after 2 L²/ν; mean share of the shear stress carried
//! by the pressure pair forces over every 100th step after 2 L²/ν; start-up series error at
//! the first sample, L²/(4ν), still on the lattice; worst row spread after 2 L²/ν):
//!
//! | h/Δx | N | worst after 2 L²/ν | pressure share | start-up error at L²/(4ν) | row spread / Δx |
//! |---|---|---|---|---|---|
//! | 1.0 (`Scheme::adami()`) | 10 | 22.0 % | 23.7 % | 1.71 % | 2.6 |
//! | 1.2 | 10 | 25.1 % | 38.3 % | 2.18 % | 3.5 |
//! | 1.25 | 10 | 22.6 % | 34.9 % | 2.28 % | 3.1 |
//! | 1.3 | 10 | 20.3 % | 32.4 % | 2.39 % | 3.2 |
//! | 1.0 (`Scheme::adami()`) | 20 | 22.0 % | 28.9 % | 0.46 % | 4.3 |
//! | 1.25 | 20 | 17.9 % | 26.2 % | 0.54 % | 3.4 |
//! | 1.0, to 5 L²/ν | 10 | 22.0 % | 9.4 % | 1.71 % | – |
//! | 1.25, to 5 L²/ν | 10 | 25.3 % | 38.1 % | 2.28 % | – |
//!
//! The rows mix by t = 0.5 L²/ν at every ratio (spread 0.7–1.9 Δx there, 0 at L²/(4ν)), the
//! pressure pair forces carry more of the stress than at h = Δx, and at N = 10 the wider kernel
//! even costs the start-up agreement on the lattice its 2 %. The pressure share is a mean over
//! a fluctuating quantity: the same run averaged over 2–3 or 2–5 L²/ν gives 23.7 or 9.4 %.

use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::kernel::Kernel;
use sph_core::lattice::cubic_lattice;
use sph_core::model::ModelSettings;
use sph_core::neighbor_grid::{Domain, NeighborGrid};
use sph_core::simulation::Stepper;
use sph_core::terms::MorrisViscosity;
use sph_core::{ConfigError, ParticleKind, Particles, Vector};
use sph_verify::ProfileReference;
use sph_verify::analytic::PoiseuilleStartup;
use sph_verify::norms::ErrorNorms;

use super::{RunParts, fluid_max_speed, wall_layers};
use crate::hard::stabilised_viscous_terms;
use crate::kernel_dispatch::AnyKernel;
use crate::particle_shifting::minimum_separation;
use crate::run::{CaseRun, CheckResult, LoopResult, Outcome, ProfileRow};
use crate::scheme::Scheme;
use crate::step_hook::particle_shifting;
use crate::summary::PreRunSummary;
use crate::term_sets::FlowTerms;

/// The channel. `Default`: L = 1 mm of water, ν = 1e-6 m²/s, centre speed 0.1 m/s (Re = 100),
/// c0 = 1 m/s (Mach 0.1), for 5 diffusion times L²/ν.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct LongPoiseuille {
    /// Distance between the walls L, m.
    pub width: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Reference density ρ0, kg/m³.
    pub density: f64,
    /// Steady centre-line speed u_max = F L²/(8ν), m/s (sets the body force).
    pub centre_speed: f64,
    /// Tait sound speed c0, m/s.
    pub sound_speed: f64,
    /// End time in diffusion times L²/ν.
    pub end_time_units: f64,
    /// Interval between profile samples in diffusion times.
    pub sample_interval_units: f64,
    /// Periodic length along x as a fraction of the width.
    pub periodic_length_fraction: f64,
    /// δ of the Molteni–Colagrossi density diffusion (0: none, the plain scheme).
    #[serde(default)]
    pub density_diffusion: f64,
    /// Coefficient A of the particle shifting of Skillen et al. 2013 (0: none).
    #[serde(default)]
    pub shifting_coefficient: f64,
    /// Background pressure p_b as a multiple of ρ0 c0² (0: none).
    #[serde(default)]
    pub background_pressure_factor: f64,
    /// Steps between Shepard re-initialisations of the fluid density (Colagrossi & Landrini
    /// 2003; 0: never).
    #[serde(default)]
    pub density_reinitialisation_interval: u64,
}

impl Default for LongPoiseuille {
    fn default() -> Self {
        Self {
            width: 1e-3,
            kinematic_viscosity: 1e-6,
            density: 1000.0,
            centre_speed: 0.1,
            sound_speed: 1.0,
            end_time_units: 5.0,
            sample_interval_units: 0.25,
            periodic_length_fraction: 0.5,
            density_diffusion: 0.0,
            shifting_coefficient: 0.0,
            background_pressure_factor: 0.0,
            density_reinitialisation_interval: 0,
        }
    }
}

impl LongPoiseuille {
    /// Body force per unit mass F = 8 ν u_max / L², m/s².
    pub fn body_force(&self) -> f64 {
        8.0 * self.kinematic_viscosity * self.centre_speed / (self.width * self.width)
    }

    /// Reynolds number u_max L / ν.
    pub fn reynolds(&self) -> f64 {
        self.centre_speed * self.width / self.kinematic_viscosity
    }

    /// Diffusion time L²/ν, s.
    pub fn diffusion_time(&self) -> f64 {
        self.width * self.width / self.kinematic_viscosity
    }

    /// Steady profile u(y) = F y (L − y)/(2ν), m/s.
    pub fn steady_velocity(&self, y: f64) -> f64 {
        self.body_force() * y * (self.width - y) / (2.0 * self.kinematic_viscosity)
    }

    /// The start-up series.
    pub fn startup(&self) -> PoiseuilleStartup {
        PoiseuilleStartup {
            width: self.width,
            body_force: self.body_force(),
            kinematic_viscosity: self.kinematic_viscosity,
        }
    }

    /// Rejects set-ups that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        for (name, value) in [
            ("width", self.width),
            ("kinematic_viscosity", self.kinematic_viscosity),
            ("density", self.density),
            ("centre_speed", self.centre_speed),
            ("sound_speed", self.sound_speed),
            ("end_time_units", self.end_time_units),
            ("sample_interval_units", self.sample_interval_units),
            ("periodic_length_fraction", self.periodic_length_fraction),
        ] {
            ConfigError::require_positive(name, value, "give a positive value in SI units")?;
        }
        for (name, value) in [
            ("density_diffusion", self.density_diffusion),
            ("shifting_coefficient", self.shifting_coefficient),
            (
                "background_pressure_factor",
                self.background_pressure_factor,
            ),
        ] {
            ConfigError::require_non_negative(name, value, "0 switches the remedy off")?;
        }
        if resolution < 4 {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                "≥ 4 particles across",
                "use 10 or more",
            ));
        }
        Ok(())
    }

    /// Runs the channel with `resolution` particles across.
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        let spacing = self.width / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * spacing;
        ChannelRunner {
            case: self,
            resolution,
            scheme,
        }
        .run(smoothing_length)
    }
}

struct ChannelRunner<'a> {
    case: &'a LongPoiseuille,
    resolution: usize,
    scheme: &'a Scheme,
}

impl ChannelRunner<'_> {
    fn run(self, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let viscosity = MorrisViscosity {
            dynamic_viscosity: case.density * case.kinematic_viscosity,
            regularisation: self.scheme.viscosity_regularisation,
        };
        let terms = stabilised_viscous_terms(
            self.scheme,
            viscosity,
            case.density_diffusion,
            case.sound_speed,
            case.background_pressure_factor * case.density * case.sound_speed.powi(2),
        );
        self.run_with(terms, smoothing_length)
    }
}

/// Shepard re-initialisation of the fluid density (Colagrossi & Landrini 2003, eq. 10):
/// ρᵢ = Σⱼ mⱼ Wᵢⱼ / Σⱼ (mⱼ/ρⱼ) Wᵢⱼ over fluid and wall neighbours (walls with their
/// extrapolated density), which ties the continuity density back to the particle arrangement.
#[derive(Debug, Clone)]
struct DensityReinitialisation {
    grid: NeighborGrid<2>,
    filtered: Vec<f64>,
}

impl DensityReinitialisation {
    fn new(domain: Domain<2>, support_radius: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            grid: NeighborGrid::new(domain, support_radius)?,
            filtered: Vec::new(),
        })
    }

    fn apply<K: Kernel<2>>(&mut self, particles: &mut Particles<2>, kernel: &K) {
        self.grid.rebuild(&particles.position);
        self.filtered.clear();
        self.filtered.extend_from_slice(&particles.density);
        for i in 0..particles.len() {
            if particles.kind[i] != ParticleKind::Fluid {
                continue;
            }
            let (mut mass_sum, mut volume_sum) = (0.0, 0.0);
            self.grid
                .for_each_neighbor(i, &particles.position, |j, _, squared| {
                    let weight = kernel.value(squared.sqrt());
                    mass_sum += particles.mass[j] * weight;
                    volume_sum += particles.mass[j] / particles.density[j] * weight;
                });
            if volume_sum > 0.0 {
                self.filtered[i] = mass_sum / volume_sum;
            }
        }
        particles.density.copy_from_slice(&self.filtered);
    }
}

/// Shear stress carried across the planes y = L/4 and y = 3L/4 by the fluid–fluid pair
/// forces, split into the pressure pair term and the Morris viscous term, each over the exact
/// stress there, ρ F (L/2 − y) (sign taken so 1 is the steady value). A lattice carries it all
/// by viscosity; a disordered, sheared arrangement carries part of it by pressure forces (a
/// spurious viscosity of the pair configuration).
fn plane_stress_fractions<K: Kernel<2>>(
    case: &LongPoiseuille,
    particles: &Particles<2>,
    kernel: &K,
    grid: &mut NeighborGrid<2>,
    viscosity_regularisation: f64,
    length: f64,
) -> (f64, f64) {
    let tait = Tait {
        reference_density: case.density,
        sound_speed: case.sound_speed,
    };
    let pressure = |density: f64| EquationOfState::Tait(tait).pressure(density, 0.0);
    grid.rebuild(&particles.position);
    let h = kernel.smoothing_length();
    let eta_squared = viscosity_regularisation * h * h;
    let mu = case.density * case.kinematic_viscosity;
    let (mut pressure_stress, mut viscous_stress) = (0.0, 0.0);
    for plane in [0.25 * case.width, 0.75 * case.width] {
        // Force of the fluid below the plane on the fluid above it, along x; the exact
        // stress there is ρ F (L/2 − y) on the lower plane and −ρ F (y − L/2) on the upper.
        let exact = case.density * case.body_force() * (0.5 * case.width - plane) * length;
        for i in 0..particles.len() {
            if particles.kind[i] != ParticleKind::Fluid || particles.position[i][1] < plane {
                continue;
            }
            let density_i = particles.density[i];
            let over_i = pressure(density_i) / (density_i * density_i);
            grid.for_each_neighbor(i, &particles.position, |j, offset, squared| {
                if particles.kind[j] != ParticleKind::Fluid || particles.position[j][1] >= plane {
                    return;
                }
                let density_j = particles.density[j];
                let masses = particles.mass[i] * particles.mass[j];
                let factor = kernel.gradient_factor(squared.sqrt());
                let over_j = pressure(density_j) / (density_j * density_j);
                pressure_stress -= masses * (over_i + over_j) * factor * offset[0] / exact;
                let velocity_difference = particles.velocity[i][0] - particles.velocity[j][0];
                viscous_stress += masses * 2.0 * mu * factor * squared * velocity_difference
                    / (density_i * density_j * (squared + eta_squared))
                    / exact;
            });
        }
    }
    // The force on the fluid above is −(stress) · length; average the two planes.
    (-0.5 * pressure_stress, -0.5 * viscous_stress)
}

/// Steps between the samples of the time averages after two diffusion times.
const AVERAGING_STEPS: u64 = 100;

/// What one sample of the channel measures besides the per-particle error.
#[derive(Debug, Clone, Copy, Default)]
struct SampleMeasures {
    /// Relative L2 of the mean u per Δx-wide y bin against the mean steady u of the bin.
    binned_steady_relative_l2: f64,
    /// Mean fluid u over the mean of the steady parabola, minus 1 (flow-rate error).
    bulk_velocity_error: f64,
    /// max |ρ/ρ0 − 1| over the fluid.
    max_density_deviation: f64,
    /// RMS of ρ/ρ0 − 1 over the fluid.
    rms_density_deviation: f64,
    /// Mean of ρ/ρ0 − 1 over the fluid (a drift of the continuity density).
    mean_density_deviation: f64,
    /// RMS of v_y over u_max.
    rms_cross_velocity: f64,
    /// Largest standard deviation of y among the particles of one initial row, over Δx.
    row_spread: f64,
    /// Largest |y − y0| of a fluid particle, over Δx.
    max_cross_displacement: f64,
    /// Cross-stream momentum flux carried by the particles' own motion, Σ −u′v sgn(L/2 − y),
    /// over the steady viscous stress Σ ν |du/dy| (u′: u minus its bin mean): the share of
    /// the wall stress a spurious "eddy viscosity" of particle noise takes over.
    reynolds_stress_fraction: f64,
}

/// Per-bin sums of u and of the steady u, for the time-averaged profile.
#[derive(Debug, Clone, Default)]
struct BinSums {
    velocity: Vec<f64>,
    steady: Vec<f64>,
    count: Vec<f64>,
}

impl BinSums {
    fn new(bins: usize) -> Self {
        Self {
            velocity: vec![0.0; bins],
            steady: vec![0.0; bins],
            count: vec![0.0; bins],
        }
    }

    fn add(&mut self, other: &BinSums) {
        for k in 0..self.count.len() {
            self.velocity[k] += other.velocity[k];
            self.steady[k] += other.steady[k];
            self.count[k] += other.count[k];
        }
    }

    /// Relative L2 of the bin means; NaN when no bin is filled.
    fn relative_l2(&self) -> f64 {
        let (mut values, mut references) = (Vec::new(), Vec::new());
        for k in 0..self.count.len() {
            if self.count[k] > 0.0 {
                values.push(self.velocity[k] / self.count[k]);
                references.push(self.steady[k] / self.count[k]);
            }
        }
        ErrorNorms::compute(&values, &references).map_or(f64::NAN, |norms| norms.relative_l2)
    }
}

impl LongPoiseuille {
    /// The measures of one sample; `initial_y[id]` is where particle `id` started.
    fn measure(
        &self,
        particles: &Particles<2>,
        spacing: f64,
        initial_y: &[f64],
        bins: &mut BinSums,
    ) -> SampleMeasures {
        let rows = bins.count.len();
        let mut row_sums = vec![(0.0, 0.0, 0.0); rows];
        let (mut fluid, mut velocity_sum, mut steady_sum) = (0.0, 0.0, 0.0);
        let (mut density_sum, mut density_squares, mut cross_squares) = (0.0, 0.0, 0.0);
        let mut measures = SampleMeasures::default();
        for i in 0..particles.len() {
            if particles.kind[i] != ParticleKind::Fluid {
                continue;
            }
            let y = particles.position[i][1];
            let u = particles.velocity[i][0];
            let steady = self.steady_velocity(y);
            let bin = ((y / spacing).floor().max(0.0) as usize).min(rows - 1);
            bins.velocity[bin] += u;
            bins.steady[bin] += steady;
            bins.count[bin] += 1.0;
            fluid += 1.0;
            velocity_sum += u;
            steady_sum += steady;
            let deviation = particles.density[i] / self.density - 1.0;
            density_sum += deviation;
            density_squares += deviation * deviation;
            measures.max_density_deviation = measures.max_density_deviation.max(deviation.abs());
            cross_squares += particles.velocity[i][1].powi(2);
            let start = initial_y[particles.id[i] as usize];
            let row = ((start / spacing).floor().max(0.0) as usize).min(rows - 1);
            let sums = &mut row_sums[row];
            *sums = (sums.0 + 1.0, sums.1 + y, sums.2 + y * y);
            measures.max_cross_displacement = measures
                .max_cross_displacement
                .max((y - start).abs() / spacing);
        }
        measures.binned_steady_relative_l2 = bins.relative_l2();
        let (mut flux, mut viscous) = (0.0, 0.0);
        for i in 0..particles.len() {
            if particles.kind[i] != ParticleKind::Fluid {
                continue;
            }
            let y = particles.position[i][1];
            let bin = ((y / spacing).floor().max(0.0) as usize).min(rows - 1);
            let fluctuation = particles.velocity[i][0] - bins.velocity[bin] / bins.count[bin];
            let side = (0.5 * self.width - y).signum();
            flux -= fluctuation * particles.velocity[i][1] * side;
            // |du/dy| of the steady parabola: F |L − 2y| / (2ν).
            viscous += self.body_force() * (self.width - 2.0 * y).abs() / 2.0;
        }
        measures.reynolds_stress_fraction = flux / viscous;
        measures.bulk_velocity_error = velocity_sum / steady_sum - 1.0;
        measures.rms_density_deviation = (density_squares / fluid).sqrt();
        measures.mean_density_deviation = density_sum / fluid;
        measures.rms_cross_velocity = (cross_squares / fluid).sqrt() / self.centre_speed;
        for (count, sum, squares) in row_sums {
            if count > 1.0 {
                let mean = sum / count;
                let variance = (squares / count - mean * mean).max(0.0);
                measures.row_spread = measures.row_spread.max(variance.sqrt() / spacing);
            }
        }
        measures
    }
}

impl ChannelRunner<'_> {
    fn run_with(self, terms: FlowTerms<2>, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let spacing = case.width / self.resolution as f64;
        // The kernel as shifting and the measurements evaluate it, outside the pair loops.
        let kernel = AnyKernel::<2>::new(scheme.kernel, smoothing_length);
        let support = kernel.support_radius();
        let layers = wall_layers(support, spacing);
        let support_cells = (support / spacing - 1e-9).ceil() as usize;
        let columns = ((case.periodic_length_fraction * self.resolution as f64).round() as usize)
            .max(2 * support_cells + 1);
        let length = columns as f64 * spacing;
        let wall_depth = layers as f64 * spacing;
        let domain = Domain {
            lower: Vector::<2>::new(0.0, -wall_depth),
            upper: Vector::<2>::new(length, case.width + wall_depth),
            periodic: [true, false],
        };
        let mass = case.density * spacing * spacing;
        let mut particles = Particles::<2>::new();
        for position in cubic_lattice(domain.lower, domain.upper, spacing) {
            let kind = if (0.0..case.width).contains(&position[1]) {
                ParticleKind::Fluid
            } else {
                ParticleKind::Wall
            };
            particles.push(position, Vector::<2>::zeros(), case.density, mass, kind);
        }
        let initial_y: Vec<f64> = particles.position.iter().map(|x| x[1]).collect();
        let settings = ModelSettings {
            equation_of_state: EquationOfState::Tait(Tait {
                reference_density: case.density,
                sound_speed: case.sound_speed,
            }),
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::new(case.body_force(), 0.0),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: 1.0,
            density_floor: None,
        };
        let fluid_particles = particles.fluid_count();
        let wall_particles = particles.wall_count();
        let mut simulation = scheme
            .adaptive_setup(smoothing_length, terms, settings, domain, particles)
            .build()?;
        let neighbours = simulation.mean_neighbour_count();
        simulation.checks_mut().containment = Some((
            Vector::<2>::new(f64::NEG_INFINITY, -spacing),
            Vector::<2>::new(f64::INFINITY, case.width + spacing),
        ));
        let mut reinitialisation = (case.density_reinitialisation_interval > 0)
            .then(|| DensityReinitialisation::new(domain, support))
            .transpose()?;
        let mut shifting = (case.shifting_coefficient > 0.0)
            .then(|| {
                particle_shifting(
                    case.shifting_coefficient,
                    domain,
                    scheme.kernel,
                    smoothing_length,
                )
            })
            .transpose()?;
        let (time_step, time_step_limit) = simulation.proposed_step();
        let diffusion_time = case.diffusion_time();
        let summary = PreRunSummary {
            case: "long-poiseuille-diagnostics".into(),
            reynolds: case.reynolds(),
            mach: case.centre_speed / case.sound_speed,
            froude: None,
            diffusion_time: Some(diffusion_time),
            fluid_particles,
            wall_particles,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit,
            remarks: vec![
                format!(
                    "{} diffusion times, about {:.0} steps",
                    case.end_time_units,
                    case.end_time_units * diffusion_time / time_step
                ),
                format!(
                    "density diffusion δ = {}, shifting A = {}, background pressure {} ρ0 c0², \
                     Shepard density re-initialisation every {} steps (0: never), \
                     time-step scale {}",
                    case.density_diffusion,
                    case.shifting_coefficient,
                    case.background_pressure_factor,
                    case.density_reinitialisation_interval,
                    scheme.time_step_scale
                ),
            ],
        };

        let samples = ((case.end_time_units / case.sample_interval_units).round() as usize).max(1);
        let times: Vec<f64> = (1..=samples)
            .map(|k| k as f64 * case.end_time_units * diffusion_time / samples as f64)
            .collect();
        let startup = case.startup();
        let mut profiles = Vec::new();
        let mut checks = Vec::new();
        let mut worst_steady_error_after_two: f64 = 0.0;
        let mut worst_binned_error_after_two: f64 = 0.0;
        let mut worst_after_two = SampleMeasures::default();
        let mut averaged_after_two = BinSums::new(self.resolution);
        let mut reynolds_fraction_after_two = Vec::new();
        let mut stress_grid = NeighborGrid::new(domain, support)?;
        let mut stress_fractions_after_two = Vec::new();
        let speed_limit = 10.0 * case.centre_speed;
        let start = std::time::Instant::now();
        let mut particle_steps = 0.0;
        let mut outcome = Outcome::Completed;
        'samples: for (k, &time) in times.iter().enumerate() {
            while time - simulation.time() > 1e-12 * time {
                particle_steps += simulation.particles().len() as f64;
                match simulation.step_until(time) {
                    Ok(report) => {
                        if let Some(shifting) = shifting.as_mut() {
                            shifting.after_step(simulation.as_mut(), report.dt);
                        }
                        if let Some(filter) = reinitialisation.as_mut()
                            && report
                                .step
                                .is_multiple_of(case.density_reinitialisation_interval)
                        {
                            filter.apply(simulation.particles_mut(), &kernel);
                            simulation.invalidate_rates();
                        }
                    }
                    Err(error) => {
                        outcome = Outcome::Failed(error);
                        break 'samples;
                    }
                }
                // A laminar channel never runs at 10 u_max: stop a blow-up early.
                if let Some(error) = blow_up(simulation.as_ref(), speed_limit) {
                    outcome = Outcome::Failed(error);
                    break 'samples;
                }
                // Time averages after 2 L²/ν, sampled every few steps (one sample is noisy).
                if simulation.time() >= 2.0 * diffusion_time
                    && simulation.steps().is_multiple_of(AVERAGING_STEPS)
                {
                    let particles = simulation.particles();
                    let mut bins = BinSums::new(self.resolution);
                    let measures = case.measure(particles, spacing, &initial_y, &mut bins);
                    averaged_after_two.add(&bins);
                    reynolds_fraction_after_two.push(measures.reynolds_stress_fraction);
                    stress_fractions_after_two.push(plane_stress_fractions(
                        case,
                        particles,
                        &kernel,
                        &mut stress_grid,
                        scheme.viscosity_regularisation,
                        length,
                    ));
                }
            }
            let particles = simulation.particles();
            let (mut values, mut steady, mut transient) = (Vec::new(), Vec::new(), Vec::new());
            for i in 0..particles.len() {
                if particles.kind[i] != ParticleKind::Fluid {
                    continue;
                }
                let y = particles.position[i][1];
                values.push(particles.velocity[i][0]);
                steady.push(case.steady_velocity(y));
                transient.push(startup.value(y, time));
                if k + 1 == times.len() {
                    profiles.push(ProfileRow {
                        observable: "velocity_x".into(),
                        time,
                        coordinate: Some(y),
                        value: particles.velocity[i][0],
                        reference: Some(case.steady_velocity(y)),
                    });
                }
            }
            let mut bins = BinSums::new(self.resolution);
            let measures = case.measure(particles, spacing, &initial_y, &mut bins);
            let (pressure_fraction, viscous_fraction) = plane_stress_fractions(
                case,
                particles,
                &kernel,
                &mut stress_grid,
                scheme.viscosity_regularisation,
                length,
            );
            let after_two = time >= 2.0 * diffusion_time * (1.0 - 1e-12);
            if after_two {
                worst_binned_error_after_two =
                    worst_binned_error_after_two.max(measures.binned_steady_relative_l2);
                let worst = &mut worst_after_two;
                worst.bulk_velocity_error =
                    if measures.bulk_velocity_error.abs() > worst.bulk_velocity_error.abs() {
                        measures.bulk_velocity_error
                    } else {
                        worst.bulk_velocity_error
                    };
                worst.max_density_deviation = worst
                    .max_density_deviation
                    .max(measures.max_density_deviation);
                worst.rms_density_deviation = worst
                    .rms_density_deviation
                    .max(measures.rms_density_deviation);
                worst.rms_cross_velocity =
                    worst.rms_cross_velocity.max(measures.rms_cross_velocity);
                worst.row_spread = worst.row_spread.max(measures.row_spread);
                worst.max_cross_displacement = worst
                    .max_cross_displacement
                    .max(measures.max_cross_displacement);
            }
            for (observable, value) in [
                ("bulk_velocity_error", measures.bulk_velocity_error),
                ("max_density_deviation", measures.max_density_deviation),
                ("rms_density_deviation", measures.rms_density_deviation),
                ("mean_density_deviation", measures.mean_density_deviation),
                (
                    "rms_cross_velocity_over_centre_speed",
                    measures.rms_cross_velocity,
                ),
                ("row_spread_over_spacing", measures.row_spread),
                (
                    "max_cross_displacement_over_spacing",
                    measures.max_cross_displacement,
                ),
                (
                    "reynolds_stress_fraction",
                    measures.reynolds_stress_fraction,
                ),
                ("pressure_stress_fraction", pressure_fraction),
                ("viscous_stress_fraction", viscous_fraction),
            ] {
                profiles.push(ProfileRow {
                    observable: observable.into(),
                    time,
                    coordinate: None,
                    value,
                    reference: None,
                });
            }
            for (name, reference) in [("velocity_x_steady", &steady), ("velocity_x", &transient)] {
                if let Ok(norms) = ErrorNorms::compute(&values, reference) {
                    if name == "velocity_x_steady" && after_two {
                        worst_steady_error_after_two =
                            worst_steady_error_after_two.max(norms.relative_l2);
                    }
                    checks.push(CheckResult {
                        name: name.into(),
                        time,
                        error: norms.into(),
                    });
                }
            }
            if let Ok(norms) = ErrorNorms::compute(
                &bin_means(&bins.velocity, &bins.count),
                &bin_means(&bins.steady, &bins.count),
            ) {
                checks.push(CheckResult {
                    name: "velocity_x_steady_binned".into(),
                    time,
                    error: norms.into(),
                });
            }
        }
        let result = LoopResult {
            steps: simulation.steps(),
            wall_seconds: start.elapsed().as_secs_f64(),
            particle_steps,
            outcome,
        };
        let last = |name: &str| {
            checks
                .iter()
                .rev()
                .find(|check| check.name == name)
                .map_or(f64::NAN, |check| check.error.relative_l2)
        };
        let scalars = vec![
            (
                "final_steady_relative_l2".to_string(),
                last("velocity_x_steady"),
            ),
            ("final_startup_relative_l2".to_string(), last("velocity_x")),
            (
                "final_binned_steady_relative_l2".to_string(),
                last("velocity_x_steady_binned"),
            ),
            (
                "worst_steady_relative_l2_after_two_diffusion_times".to_string(),
                worst_steady_error_after_two,
            ),
            (
                "worst_binned_steady_relative_l2_after_two_diffusion_times".to_string(),
                worst_binned_error_after_two,
            ),
            (
                "time_averaged_binned_steady_relative_l2_after_two_diffusion_times".to_string(),
                averaged_after_two.relative_l2(),
            ),
            (
                "mean_reynolds_stress_fraction_after_two_diffusion_times".to_string(),
                reynolds_fraction_after_two.iter().sum::<f64>()
                    / reynolds_fraction_after_two.len() as f64,
            ),
            (
                "mean_pressure_stress_fraction_after_two_diffusion_times".to_string(),
                stress_fractions_after_two.iter().map(|f| f.0).sum::<f64>()
                    / stress_fractions_after_two.len() as f64,
            ),
            (
                "mean_viscous_stress_fraction_after_two_diffusion_times".to_string(),
                stress_fractions_after_two.iter().map(|f| f.1).sum::<f64>()
                    / stress_fractions_after_two.len() as f64,
            ),
            (
                "worst_bulk_velocity_error_after_two_diffusion_times".to_string(),
                worst_after_two.bulk_velocity_error,
            ),
            (
                "worst_max_density_deviation_after_two_diffusion_times".to_string(),
                worst_after_two.max_density_deviation,
            ),
            (
                "worst_rms_density_deviation_after_two_diffusion_times".to_string(),
                worst_after_two.rms_density_deviation,
            ),
            (
                "worst_rms_cross_velocity_over_centre_speed_after_two_diffusion_times".to_string(),
                worst_after_two.rms_cross_velocity,
            ),
            (
                "worst_row_spread_over_spacing_after_two_diffusion_times".to_string(),
                worst_after_two.row_spread,
            ),
            (
                "worst_cross_displacement_over_spacing_after_two_diffusion_times".to_string(),
                worst_after_two.max_cross_displacement,
            ),
            (
                "final_minimum_separation_over_spacing".to_string(),
                minimum_separation(simulation.particles(), domain, support)? / spacing,
            ),
            (
                "reached_diffusion_times".to_string(),
                simulation.time() / diffusion_time,
            ),
            (
                "final_max_speed_over_centre_speed".to_string(),
                fluid_max_speed(simulation.particles()) / case.centre_speed,
            ),
            ("density_diffusion".to_string(), case.density_diffusion),
            (
                "shifting_coefficient".to_string(),
                case.shifting_coefficient,
            ),
            (
                "background_pressure_factor".to_string(),
                case.background_pressure_factor,
            ),
            (
                "density_reinitialisation_interval".to_string(),
                case.density_reinitialisation_interval as f64,
            ),
            ("time_step_scale".to_string(), scheme.time_step_scale),
            ("sound_speed".to_string(), case.sound_speed),
        ];
        let parts = RunParts {
            case: "long-poiseuille-diagnostics".into(),
            dimension: 2,
            resolution: self.resolution,
            spacing,
            smoothing_length: simulation.smoothing_length(),
            summary,
            simulated_time: simulation.time(),
            profiles,
            checks,
            scalars,
        };
        Ok(parts.into_case_run(scheme, result))
    }
}

/// Means of the filled bins.
fn bin_means(sums: &[f64], counts: &[f64]) -> Vec<f64> {
    sums.iter()
        .zip(counts)
        .filter(|(_, count)| **count > 0.0)
        .map(|(sum, count)| sum / count)
        .collect()
}

/// The error of a fluid speed above `speed_limit` (a blow-up the solver's checks accept).
fn blow_up(simulation: &dyn Stepper<2>, speed_limit: f64) -> Option<sph_core::StepError> {
    let speed = fluid_max_speed(simulation.particles());
    (speed > speed_limit).then(|| {
        let particles = simulation.particles();
        let k = (0..particles.len())
            .max_by(|&a, &b| {
                particles.velocity[a]
                    .norm()
                    .total_cmp(&particles.velocity[b].norm())
            })
            .unwrap_or(0);
        sph_core::StepError {
            step: simulation.steps(),
            time: simulation.time(),
            particle: particles.id[k],
            field: "velocity".into(),
            failure: sph_core::error::StepFailure::NonFinite,
            detail: format!("|v| = {speed:.3e} m/s > 10 u_max (blow-up)"),
        }
    })
}
