//! Poiseuille flow at Re ≥ 100 run for many diffusion times (issue 7; SPH is known to go
//! unstable on long Poiseuille runs, Song et al. 2018): the profile against the start-up series
//! of Morris, Fox & Zhu (1997) and its steady parabola u = F y (L − y)/(2ν).
//!
//! Walls at y = 0 and y = L are Adami (or fixed) particle layers, periodic along x. The same
//! set-up, run for a few hundred steps, is the Poiseuille half of the time-step sweep.

use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::kernel::Kernel;
use sph_core::lattice::cubic_lattice;
use sph_core::model::{DensityMethod, Model, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Simulation;
use sph_core::terms::{Continuity, MorrisViscosity, PairTerm, PressureGradient};
use sph_core::time_step::{TimeStepControl, TimeStepFactors};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};
use sph_verify::ProfileReference;
use sph_verify::analytic::PoiseuilleStartup;
use sph_verify::norms::ErrorNorms;

use super::{RunParts, fluid_max_speed, run_through_samples_guarded, wall_layers};
use crate::kernel_dispatch::{KernelVisitor, with_kernel};
use crate::run::{CaseRun, CheckResult, ProfileRow};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;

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
        }
    }
}

impl LongPoiseuille {
    /// The Morris et al. (1997) start-up channel (Re = 0.025, c0 = 5e-3 m/s): viscous-limited
    /// steps, for the time-step sweep.
    pub fn morris() -> Self {
        Self {
            centre_speed: 2.5e-5,
            sound_speed: 5e-3,
            ..Self::default()
        }
    }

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
        with_kernel::<2, _>(
            scheme.kernel,
            smoothing_length,
            ChannelRunner {
                case: self,
                resolution,
                scheme,
            },
        )
    }
}

struct ChannelRunner<'a> {
    case: &'a LongPoiseuille,
    resolution: usize,
    scheme: &'a Scheme,
}

impl KernelVisitor<2> for ChannelRunner<'_> {
    type Output = Result<CaseRun, ConfigError>;
    fn visit<K: Kernel<2> + 'static>(self, kernel: K) -> Self::Output {
        let viscosity = MorrisViscosity {
            dynamic_viscosity: self.case.density * self.case.kinematic_viscosity,
            regularisation: self.scheme.viscosity_regularisation,
        };
        match self.scheme.density_method {
            DensityMethod::Continuity => {
                self.run_with((Continuity, PressureGradient, viscosity), kernel)
            }
            DensityMethod::Summation => self.run_with((PressureGradient, viscosity), kernel),
        }
    }
}

impl ChannelRunner<'_> {
    fn run_with<K: Kernel<2>, T: PairTerm<2>>(
        self,
        terms: T,
        kernel: K,
    ) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let spacing = case.width / self.resolution as f64;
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
        simulation.checks.containment = Some((
            Vector::<2>::new(f64::NEG_INFINITY, -spacing),
            Vector::<2>::new(f64::INFINITY, case.width + spacing),
        ));
        let (time_step, time_step_limit) = simulation.proposed_step();
        let diffusion_time = case.diffusion_time();
        let summary = PreRunSummary {
            case: "long-poiseuille".into(),
            reynolds: case.reynolds(),
            mach: case.centre_speed / case.sound_speed,
            froude: None,
            diffusion_time: Some(diffusion_time),
            fluid_particles,
            wall_particles,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit,
            remarks: vec![format!(
                "{} diffusion times, about {:.0} steps",
                case.end_time_units,
                case.end_time_units * diffusion_time / time_step
            )],
        };

        let samples = ((case.end_time_units / case.sample_interval_units).round() as usize).max(1);
        let times: Vec<f64> = (1..=samples)
            .map(|k| k as f64 * case.end_time_units * diffusion_time / samples as f64)
            .collect();
        let startup = case.startup();
        let mut profiles = Vec::new();
        let mut checks = Vec::new();
        let mut worst_steady_error_after_two: f64 = 0.0;
        let speed_limit = 10.0 * case.centre_speed;
        let result = run_through_samples_guarded(
            &mut simulation,
            &times,
            |simulation| {
                // A laminar channel never runs at 10 u_max: stop a blow-up early.
                let speed = fluid_max_speed(&simulation.particles);
                (speed > speed_limit).then(|| {
                    let particles = &simulation.particles;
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
            },
            |simulation, k| {
                let time = times[k];
                let particles = &simulation.particles;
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
                for (name, reference) in
                    [("velocity_x_steady", &steady), ("velocity_x", &transient)]
                {
                    if let Ok(norms) = ErrorNorms::compute(&values, reference) {
                        if name == "velocity_x_steady" && time >= 2.0 * diffusion_time {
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
            },
        );
        let last_steady = checks
            .iter()
            .rev()
            .find(|check| check.name == "velocity_x_steady")
            .map_or(f64::NAN, |check| check.error.relative_l2);
        let last_transient = checks
            .iter()
            .rev()
            .find(|check| check.name == "velocity_x")
            .map_or(f64::NAN, |check| check.error.relative_l2);
        let scalars = vec![
            ("final_steady_relative_l2".to_string(), last_steady),
            ("final_startup_relative_l2".to_string(), last_transient),
            (
                "worst_steady_relative_l2_after_two_diffusion_times".to_string(),
                worst_steady_error_after_two,
            ),
            (
                "reached_diffusion_times".to_string(),
                simulation.time() / diffusion_time,
            ),
            (
                "final_max_speed_over_centre_speed".to_string(),
                fluid_max_speed(&simulation.particles) / case.centre_speed,
            ),
        ];
        let parts = RunParts {
            case: "long-poiseuille".into(),
            dimension: 2,
            resolution: self.resolution,
            spacing,
            smoothing_length: simulation.model.kernel.smoothing_length(),
            summary,
            simulated_time: simulation.time(),
            profiles,
            checks,
            scalars,
        };
        Ok(parts.into_case_run(scheme, result))
    }
}
