//! Dam break (issue 7): a water column a wide and 2a high collapses in a tank; the surge front
//! against the experiments of Martin & Moyce (1952) and Koshizuka & Oka (1996), in their
//! variables Z/a against T = t √(2g/a) (= n t √(g/a) with n² = 2).
//!
//! The data ship in `sph-cases/data/dam_break_surge_front.csv` with their sources. The front is
//! the rightmost fluid particle plus half a spacing; points are compared while the experimental
//! front is short of the far wall (Z < tank length − 0.2 a).

use sph_core::boundary::WallTreatment;
use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::kernel::Kernel;
use sph_core::lattice::cubic_lattice;
use sph_core::model::{DensityMethod, Model, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Simulation;
use sph_core::terms::{
    ArtificialViscosity, Continuity, HydrostaticDensityDiffusion, PairTerm, PressureGradient,
};
use sph_core::time_step::{TimeStepControl, TimeStepFactors};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};

use super::{RunParts, push_tank_walls, wall_layers};
use crate::kernel_dispatch::{KernelVisitor, with_kernel};
use crate::run::{CaseRun, ProfileRow, run_through_samples};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;

/// The experimental surge-front data (CSV with its sources in the header comments).
pub const SURGE_FRONT_DATA: &str = include_str!("../../data/dam_break_surge_front.csv");

/// One experimental point.
#[derive(Debug, Clone, PartialEq)]
pub struct SurgeFrontPoint {
    /// Which experiment.
    pub dataset: String,
    /// T = t √(2g/a).
    pub time: f64,
    /// Z/a.
    pub front: f64,
}

/// The points of [`SURGE_FRONT_DATA`] (comment lines and the header skipped).
pub fn surge_front_data() -> Vec<SurgeFrontPoint> {
    SURGE_FRONT_DATA
        .lines()
        .filter(|line| !line.starts_with('#') && !line.starts_with("dataset"))
        .filter_map(|line| {
            let mut fields = line.split(',');
            let dataset = fields.next()?.trim().to_string();
            let time = fields.next()?.trim().parse().ok()?;
            let front = fields.next()?.trim().parse().ok()?;
            Some(SurgeFrontPoint {
                dataset,
                time,
                front,
            })
        })
        .collect()
}

/// The dam break. `Default`: Koshizuka & Oka's a = 0.146 m column in a 4a long tank, water,
/// c0 = 10 √(2 g · 2a), α = 0.05, hydrostatic density diffusion δ = 0.1, to T = 6.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DamBreak {
    /// Column width a, m (its height is 2a).
    pub column_width: f64,
    /// Tank length in units of a.
    pub tank_length_units: f64,
    /// Side-wall height in units of a.
    pub wall_height_units: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
    /// Reference density ρ0, kg/m³.
    pub density: f64,
    /// Sound speed c0 as a multiple of √(2 g · 2a) (the free-fall speed of the column top).
    pub sound_speed_factor: f64,
    /// Monaghan artificial viscosity α (ε = 0.01).
    pub artificial_viscosity: f64,
    /// δ of the hydrostatic density diffusion (Fourtakas et al. 2019; 0: none).
    pub density_diffusion: f64,
    /// End time in T = t √(2g/a).
    pub end_time_units: f64,
    /// Interval of the front samples in T.
    pub sample_interval_units: f64,
}

impl Default for DamBreak {
    fn default() -> Self {
        Self {
            column_width: 0.146,
            tank_length_units: 4.0,
            wall_height_units: 3.0,
            gravity: 9.81,
            density: 1000.0,
            sound_speed_factor: 10.0,
            artificial_viscosity: 0.05,
            density_diffusion: 0.1,
            end_time_units: 6.0,
            sample_interval_units: 0.05,
        }
    }
}

impl DamBreak {
    /// The time unit √(a/(2g)), s.
    pub fn time_unit(&self) -> f64 {
        (self.column_width / (2.0 * self.gravity)).sqrt()
    }

    /// c0, m/s.
    pub fn sound_speed(&self) -> f64 {
        self.sound_speed_factor * (4.0 * self.gravity * self.column_width).sqrt()
    }

    /// Rejects set-ups that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        for (name, value) in [
            ("column_width", self.column_width),
            ("gravity", self.gravity),
            ("density", self.density),
            ("sound_speed_factor", self.sound_speed_factor),
            ("end_time_units", self.end_time_units),
            ("sample_interval_units", self.sample_interval_units),
        ] {
            ConfigError::require_positive(name, value, "give a positive value in SI units")?;
        }
        ConfigError::require_in_range(
            "tank_length_units",
            self.tank_length_units,
            1.5,
            100.0,
            "4 as Koshizuka & Oka",
        )?;
        ConfigError::require_in_range(
            "wall_height_units",
            self.wall_height_units,
            2.0,
            100.0,
            "above the column (2a)",
        )?;
        if resolution < 6 {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                "≥ 6 particles across a",
                "use 20 or more",
            ));
        }
        Ok(())
    }

    /// Runs the dam break with `resolution` particles across the column width a.
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        let spacing = self.column_width / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * spacing;
        with_kernel::<2, _>(
            scheme.kernel,
            smoothing_length,
            DamBreakRunner {
                case: self,
                resolution,
                scheme,
            },
        )
    }
}

struct DamBreakRunner<'a> {
    case: &'a DamBreak,
    resolution: usize,
    scheme: &'a Scheme,
}

impl KernelVisitor<2> for DamBreakRunner<'_> {
    type Output = Result<CaseRun, ConfigError>;
    fn visit<K: Kernel<2> + 'static>(self, kernel: K) -> Self::Output {
        let viscosity = ArtificialViscosity {
            alpha: self.case.artificial_viscosity,
            epsilon: 0.01,
        };
        let diffusion =
            (self.case.density_diffusion > 0.0).then_some(HydrostaticDensityDiffusion {
                delta: self.case.density_diffusion,
                sound_speed: self.case.sound_speed(),
                gravity: Vector::<2>::new(0.0, -self.case.gravity),
            });
        match self.scheme.density_method {
            DensityMethod::Continuity => {
                self.run_with((Continuity, PressureGradient, viscosity, diffusion), kernel)
            }
            DensityMethod::Summation => self.run_with((PressureGradient, viscosity), kernel),
        }
    }
}

impl DamBreakRunner<'_> {
    fn run_with<K: Kernel<2>, T: PairTerm<2>>(
        self,
        terms: T,
        kernel: K,
    ) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let a = case.column_width;
        let spacing = a / self.resolution as f64;
        let tank_length = case.tank_length_units * a;
        let wall_height = case.wall_height_units * a;
        let layers = wall_layers(kernel.support_radius(), spacing);
        let wall_depth = layers as f64 * spacing;
        let tait = Tait {
            reference_density: case.density,
            sound_speed: case.sound_speed(),
        };
        let column_height = 2.0 * a;
        let hydrostatic = |y: f64| {
            tait.density_from_pressure(case.density * case.gravity * (column_height - y).max(0.0))
        };
        let volume = spacing * spacing;
        let mut particles = Particles::<2>::new();
        for position in cubic_lattice(
            Vector::<2>::zeros(),
            Vector::<2>::new(a, column_height),
            spacing,
        ) {
            let density = hydrostatic(position[1]);
            particles.push(
                position,
                Vector::<2>::zeros(),
                density,
                density * volume,
                ParticleKind::Fluid,
            );
        }
        let wall_start = particles.len();
        // Fixed wall particles keep their own density: hydrostatic under and beside the column.
        let wall_density = |position: Vector<2>| {
            if position[0] < a {
                hydrostatic(position[1].max(0.0))
            } else {
                case.density
            }
        };
        push_tank_walls(
            &mut particles,
            tank_length,
            wall_height,
            spacing,
            layers,
            1.0,
            wall_density,
        );
        for k in wall_start..particles.len() {
            particles.mass[k] = particles.density[k] * volume;
        }
        let domain = Domain {
            lower: Vector::<2>::from_element(-wall_depth),
            upper: Vector::<2>::new(tank_length + wall_depth, 2.0 * wall_height),
            periodic: [false, false],
        };
        let settings = ModelSettings {
            equation_of_state: if scheme.wall_treatment == WallTreatment::Adami {
                // As the tank drainage: walls must not hold films by tension.
                EquationOfState::TaitNonNegative(tait)
            } else {
                EquationOfState::Tait(tait)
            },
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::new(0.0, -case.gravity),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: 1.0,
        };
        let mut model = Model::new(kernel, terms, settings, domain)?;
        let neighbours = model.mean_neighbour_count(&particles.position, &particles.kind);
        let fluid_particles = particles.fluid_count();
        let wall_particles = particles.wall_count();
        let mut simulation = Simulation::new(
            particles,
            model,
            scheme.integrator.build::<2>(),
            TimeStepControl::Adaptive(TimeStepFactors::default().scaled(scheme.time_step_scale)),
        );
        // Through a wall: past the first row of wall particles (the top is open).
        simulation.checks.containment = Some((
            Vector::<2>::from_element(-0.5 * spacing),
            Vector::<2>::new(tank_length + 0.5 * spacing, f64::INFINITY),
        ));
        let (time_step, time_step_limit) = simulation.proposed_step();
        let free_fall = (4.0 * case.gravity * a).sqrt();
        let summary = PreRunSummary {
            case: "dam-break".into(),
            reynolds: 0.0,
            mach: free_fall / case.sound_speed(),
            froude: Some(free_fall / (case.gravity * column_height).sqrt()),
            diffusion_time: None,
            fluid_particles,
            wall_particles,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit,
            remarks: vec![format!(
                "column {a} m × {} m in a {} m tank; T = t √(2g/a), unit {:.4} s",
                column_height,
                tank_length,
                case.time_unit()
            )],
        };

        let time_unit = case.time_unit();
        let samples = (case.end_time_units / case.sample_interval_units).round() as usize;
        let times: Vec<f64> = (1..=samples)
            .map(|k| k as f64 * case.sample_interval_units * time_unit)
            .collect();
        let front = |particles: &Particles<2>| {
            (0..particles.len())
                .filter(|&k| particles.kind[k] == ParticleKind::Fluid)
                .map(|k| particles.position[k][0])
                .fold(f64::NEG_INFINITY, f64::max)
                + 0.5 * spacing
        };
        let mut series = vec![(0.0, front(&simulation.particles) / a)];
        let result = run_through_samples(
            &mut simulation,
            &times,
            |_| {},
            |simulation, k| {
                series.push((times[k] / time_unit, front(&simulation.particles) / a));
            },
        );
        let mut profiles: Vec<ProfileRow> = series
            .iter()
            .map(|&(time, front)| ProfileRow {
                observable: "surge_front".into(),
                time,
                coordinate: None,
                value: front,
                reference: None,
            })
            .collect();
        // Compare at the experimental times inside the run and short of the far wall.
        let reached = series.last().map_or(0.0, |point| point.0);
        let mut scalars = Vec::new();
        let mut worst_overall: f64 = 0.0;
        let data = surge_front_data();
        let mut datasets: Vec<&str> = data.iter().map(|point| point.dataset.as_str()).collect();
        datasets.dedup();
        for dataset in datasets {
            let mut worst: f64 = 0.0;
            let mut compared = 0usize;
            for point in data.iter().filter(|point| point.dataset == dataset) {
                if point.time <= 0.0
                    || point.time > reached
                    || point.front > case.tank_length_units - 0.2
                {
                    continue;
                }
                let simulated = interpolate(&series, point.time);
                let relative = simulated / point.front - 1.0;
                worst = if relative.abs() > worst.abs() {
                    relative
                } else {
                    worst
                };
                compared += 1;
                profiles.push(ProfileRow {
                    observable: format!("surge_front_vs_{dataset}"),
                    time: point.time,
                    coordinate: None,
                    value: simulated,
                    reference: Some(point.front),
                });
            }
            scalars.push((format!("{dataset}.worst_relative_error"), worst));
            scalars.push((format!("{dataset}.points_compared"), compared as f64));
            if worst.abs() > worst_overall.abs() {
                worst_overall = worst;
            }
        }
        scalars.push(("worst_relative_error".into(), worst_overall));
        let particles = &simulation.particles;
        let inside_walls = (0..particles.len())
            .filter(|&k| {
                let position = particles.position[k];
                particles.kind[k] == ParticleKind::Fluid
                    && (position[0] < -0.25 * spacing
                        || position[0] > tank_length + 0.25 * spacing
                        || position[1] < -0.25 * spacing)
            })
            .count();
        scalars.push(("particles_inside_walls".into(), inside_walls as f64));
        scalars.push(("reached_time_units".into(), reached));
        let parts = RunParts {
            case: "dam-break".into(),
            dimension: 2,
            resolution: self.resolution,
            spacing,
            smoothing_length: simulation.model.kernel.smoothing_length(),
            summary,
            simulated_time: simulation.time(),
            profiles,
            checks: Vec::new(),
            scalars,
        };
        Ok(parts.into_case_run(scheme, result))
    }
}

/// Linear interpolation in a series of increasing (x, y) points (clamped at the ends).
fn interpolate(series: &[(f64, f64)], x: f64) -> f64 {
    match series.iter().position(|point| point.0 >= x) {
        Some(0) => series[0].1,
        Some(k) => {
            let (x0, y0) = series[k - 1];
            let (x1, y1) = series[k];
            y0 + (y1 - y0) * (x - x0) / (x1 - x0)
        }
        None => series.last().map_or(f64::NAN, |point| point.1),
    }
}
