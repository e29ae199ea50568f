//! The Taylor–Green vortex: a doubly periodic decaying vortex at Re = 100, against
//! the exact solution of Taylor & Green (1937).
//!
//! Measured: the kinetic-energy decay rate (least-squares slope of ln E over the run) against
//! 4νk², the velocity error at the end (relative L2, and PySPH's l1 = mean |v − v_exact| /
//! mean |v_exact|), and the smallest particle separation (clumping). Plain WCSPH is compared
//! with δ-SPH density diffusion and particle shifting; the initial arrangement (lattice or
//! randomly perturbed) is a parameter and is recorded in the scalars of every run.

use std::f64::consts::PI;
use std::time::Instant;

use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::kernel::{Kernel, KernelChoice};
use sph_core::lattice::{cubic_lattice, perturb};
use sph_core::model::ModelSettings;
use sph_core::neighbor_grid::Domain;
use sph_core::terms::MorrisViscosity;
use sph_core::time_step::{TimeStepControl, TimeStepFactors};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};
use sph_verify::analytic::TaylorGreen;
use sph_verify::norms::ErrorNorms;

use super::particle_shifting::minimum_separation;
use super::still_water::least_squares_slope;
use super::{RunParts, fluid_kinetic_energy};
use crate::hard::stabilised_viscous_terms;
use crate::kernel_dispatch::AnyKernel;
use crate::run::{CaseRun, CheckResult, LoopResult, Outcome, ProfileRow};
use crate::scheme::Scheme;
use crate::step_hook::particle_shifting;
use crate::stepper::FlowSetup;
use crate::summary::PreRunSummary;
use crate::term_sets::FlowTerms;

/// Where the particles start.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum InitialArrangement {
    /// A square lattice.
    Lattice,
    /// The lattice with each particle moved by a uniform random offset in
    /// [−amplitude, amplitude]·Δx per axis (deterministic for a seed).
    Perturbed {
        /// Largest offset per axis as a fraction of Δx.
        amplitude: f64,
        /// Seed of the generator.
        seed: u64,
    },
}

/// The vortex. `Default`: L = 1 m, U = 1 m/s, Re = 100, c0 = 10 U, ρ0 = 1, to t = 2 L/U, with
/// density diffusion δ = 0.1, no shifting, from a lattice perturbed by 0.2 Δx, Wendland C2 at
/// h = 2 Δx whatever the scheme says (measured at 50 × 50: the quintic spline at h = Δx clumps
/// to 0.58 Δx by t = 0.1 and decays 97 % too fast even with δ-SPH; Wendland C2 at h = 1.3 Δx
/// is 7.6 % off; at h = 2 Δx 1.8 %).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TaylorGreenVortex {
    /// Box side L, m.
    pub length: f64,
    /// Velocity amplitude U, m/s.
    pub velocity_scale: f64,
    /// Reynolds number U L / ν.
    pub reynolds: f64,
    /// Reference density ρ0, kg/m².
    pub density: f64,
    /// Sound speed c0 as a multiple of U.
    pub sound_speed_factor: f64,
    /// End time in units of L/U.
    pub end_time_units: f64,
    /// Interval of the kinetic-energy samples in units of L/U.
    pub sample_interval_units: f64,
    /// δ of the Molteni–Colagrossi density diffusion (0: none).
    pub density_diffusion: f64,
    /// Background pressure p_b as a multiple of ρ0 U² (0: none, plain WCSPH).
    pub background_pressure_factor: f64,
    /// Coefficient A of the particle shifting (0: none).
    pub shifting_coefficient: f64,
    /// Where the particles start.
    pub initial_arrangement: InitialArrangement,
    /// Kernel used instead of the scheme's (`None`: the scheme's).
    pub kernel: Option<KernelChoice>,
    /// h/Δx used instead of the scheme's (`None`: the scheme's).
    pub smoothing_ratio: Option<f64>,
}

impl Default for TaylorGreenVortex {
    fn default() -> Self {
        Self {
            length: 1.0,
            velocity_scale: 1.0,
            reynolds: 100.0,
            density: 1.0,
            sound_speed_factor: 10.0,
            end_time_units: 2.0,
            sample_interval_units: 0.05,
            density_diffusion: 0.1,
            shifting_coefficient: 0.0,
            background_pressure_factor: 0.0,
            initial_arrangement: InitialArrangement::Perturbed {
                amplitude: 0.2,
                seed: 7,
            },
            kernel: Some(KernelChoice::WendlandC2),
            smoothing_ratio: Some(2.0),
        }
    }
}

impl TaylorGreenVortex {
    /// Plain WCSPH: no density diffusion, no shifting (same kernel and start as the default).
    pub fn plain() -> Self {
        Self {
            density_diffusion: 0.0,
            shifting_coefficient: 0.0,
            background_pressure_factor: 0.0,
            ..Self::default()
        }
    }

    /// Kinematic viscosity ν = U L / Re, m²/s.
    pub fn kinematic_viscosity(&self) -> f64 {
        self.velocity_scale * self.length / self.reynolds
    }

    /// The exact solution.
    pub fn exact(&self) -> TaylorGreen {
        TaylorGreen {
            velocity_scale: self.velocity_scale,
            length: self.length,
            kinematic_viscosity: self.kinematic_viscosity(),
        }
    }

    /// Decay rate of the kinetic energy, 4νk² = 16π²ν/L², 1/s.
    pub fn energy_decay_rate(&self) -> f64 {
        16.0 * PI * PI * self.kinematic_viscosity() / (self.length * self.length)
    }

    /// Rejects set-ups that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        for (name, value) in [
            ("length", self.length),
            ("velocity_scale", self.velocity_scale),
            ("reynolds", self.reynolds),
            ("density", self.density),
            ("sound_speed_factor", self.sound_speed_factor),
            ("end_time_units", self.end_time_units),
            ("sample_interval_units", self.sample_interval_units),
        ] {
            ConfigError::require_positive(name, value, "give a positive value")?;
        }
        ConfigError::require_non_negative("density_diffusion", self.density_diffusion, "δ ≥ 0")?;
        ConfigError::require_non_negative(
            "shifting_coefficient",
            self.shifting_coefficient,
            "A ≥ 0",
        )?;
        if let InitialArrangement::Perturbed { amplitude, .. } = self.initial_arrangement {
            ConfigError::require_in_range(
                "initial_arrangement.amplitude",
                amplitude,
                0.0,
                0.5,
                "a fraction of Δx, e.g. 0.2",
            )?;
        }
        if resolution < 10 {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                "≥ 10 particles across L",
                "use 50 (the issue's size) or more",
            ));
        }
        Ok(())
    }

    /// Runs the vortex with `resolution` × `resolution` particles.
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        let spacing = self.length / resolution as f64;
        let ratio = self
            .smoothing_ratio
            .unwrap_or_else(|| scheme.smoothing_ratio.at(resolution));
        let smoothing_length = ratio * spacing;
        VortexRunner {
            case: self,
            resolution,
            scheme,
        }
        .run(self.kernel.unwrap_or(scheme.kernel), smoothing_length)
    }
}

struct VortexRunner<'a> {
    case: &'a TaylorGreenVortex,
    resolution: usize,
    scheme: &'a Scheme,
}

impl VortexRunner<'_> {
    fn run(self, kernel: KernelChoice, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let viscosity = MorrisViscosity {
            dynamic_viscosity: self.case.density * self.case.kinematic_viscosity(),
            regularisation: self.scheme.viscosity_regularisation,
        };
        let case = self.case;
        let terms = stabilised_viscous_terms(
            self.scheme,
            viscosity,
            case.density_diffusion,
            case.sound_speed_factor * case.velocity_scale,
            case.background_pressure_factor * case.density * case.velocity_scale.powi(2),
        );
        self.run_with(terms, kernel, smoothing_length)
    }

    fn run_with(
        self,
        terms: FlowTerms<2>,
        kernel_choice: KernelChoice,
        smoothing_length: f64,
    ) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let exact = case.exact();
        let spacing = case.length / self.resolution as f64;
        let sound_speed = case.sound_speed_factor * case.velocity_scale;
        let tait = Tait {
            reference_density: case.density,
            sound_speed,
        };
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::from_element(case.length),
            periodic: [true, true],
        };
        let mut particles = Particles::<2>::new();
        let mut positions = cubic_lattice(domain.lower, domain.upper, spacing);
        if let InitialArrangement::Perturbed { amplitude, seed } = case.initial_arrangement {
            perturb(&mut positions, amplitude, spacing, seed);
            positions
                .iter_mut()
                .for_each(|position| domain.wrap(position));
        }
        for position in positions {
            let [u, v] = exact.velocity(position[0], position[1], 0.0);
            // Density from the exact pressure, volume m/ρ = Δx².
            let density = tait.density_from_pressure(exact.pressure(
                case.density,
                position[0],
                position[1],
                0.0,
            ));
            particles.push(
                position,
                Vector::<2>::new(u, v),
                density,
                density * (spacing * spacing),
                ParticleKind::Fluid,
            );
        }
        let settings = ModelSettings {
            equation_of_state: EquationOfState::Tait(tait),
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::zeros(),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: 1.0,
            density_floor: None,
        };
        // The kernel as shifting evaluates it, outside the pair loops.
        let kernel = AnyKernel::<2>::new(kernel_choice, smoothing_length);
        let support = kernel.support_radius();
        let fluid_particles = particles.len();
        let mut simulation = FlowSetup {
            kernel: kernel_choice,
            smoothing_length,
            terms,
            settings,
            domain,
            particles,
            integrator: scheme.integrator,
            time_step: TimeStepControl::Adaptive(
                TimeStepFactors::default().scaled(scheme.time_step_scale),
            ),
        }
        .build()?;
        let neighbours = simulation.mean_neighbour_count();
        let mut shifting = (case.shifting_coefficient > 0.0)
            .then(|| {
                particle_shifting(
                    case.shifting_coefficient,
                    domain,
                    kernel_choice,
                    smoothing_length,
                )
            })
            .transpose()?;
        let (time_step, time_step_limit) = simulation.proposed_step();
        let time_unit = case.length / case.velocity_scale;
        let summary = PreRunSummary {
            case: "taylor-green".into(),
            reynolds: case.reynolds,
            mach: 1.0 / case.sound_speed_factor,
            froude: None,
            diffusion_time: Some(case.length * case.length / case.kinematic_viscosity()),
            fluid_particles,
            wall_particles: 0,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit,
            remarks: vec![format!(
                "{} kernel at h/Δx = {:.2}; start: {:?}; δ = {}, shifting A = {}, p_b = {} ρ0 U²",
                kernel.name(),
                simulation.smoothing_length() / spacing,
                case.initial_arrangement,
                case.density_diffusion,
                case.shifting_coefficient,
                case.background_pressure_factor
            )],
        };

        let samples = (case.end_time_units / case.sample_interval_units).round() as usize;
        let times: Vec<f64> = (1..=samples)
            .map(|k| k as f64 * case.sample_interval_units * time_unit)
            .collect();
        let initial_energy = fluid_kinetic_energy(simulation.particles());
        let mut energies = vec![(0.0, initial_energy)];
        let mut profiles = Vec::new();
        let mut checks = Vec::new();
        let mut l1_at_unit_time = f64::NAN;
        let start = Instant::now();
        let mut particle_steps = 0.0;
        let mut outcome = Outcome::Completed;
        'samples: for &time in &times {
            while time - simulation.time() > 1e-12 * time {
                particle_steps += simulation.particles().len() as f64;
                match simulation.step_until(time) {
                    Ok(report) => {
                        if let Some(shifting) = shifting.as_mut() {
                            shifting.after_step(simulation.as_mut(), report.dt);
                        }
                    }
                    Err(error) => {
                        outcome = Outcome::Failed(error);
                        break 'samples;
                    }
                }
            }
            let particles = simulation.particles();
            let energy = fluid_kinetic_energy(particles);
            energies.push((time, energy));
            profiles.push(ProfileRow {
                observable: "kinetic_energy_ratio".into(),
                time,
                coordinate: None,
                value: energy / initial_energy,
                reference: Some(exact.kinetic_energy_ratio(time)),
            });
            let mut values = Vec::new();
            let mut references = Vec::new();
            let (mut error_sum, mut exact_sum) = (0.0, 0.0);
            for i in 0..particles.len() {
                let position = particles.position[i];
                let [u, v] = exact.velocity(position[0], position[1], time);
                let velocity = particles.velocity[i];
                values.extend([velocity[0], velocity[1]]);
                references.extend([u, v]);
                error_sum += (velocity - Vector::<2>::new(u, v)).norm();
                exact_sum += u.hypot(v);
            }
            if (time / time_unit - 1.0).abs() < 1e-9 {
                l1_at_unit_time = error_sum / exact_sum;
            }
            if let Ok(norms) = ErrorNorms::compute(&values, &references) {
                checks.push(CheckResult {
                    name: "velocity".into(),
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
        let log_energy: Vec<(f64, f64)> = energies
            .iter()
            .map(|&(t, e)| (t, e.max(f64::MIN_POSITIVE).ln()))
            .collect();
        let decay_rate = -least_squares_slope(&log_energy);
        let (amplitude, seed) = match case.initial_arrangement {
            InitialArrangement::Lattice => (0.0, 0.0),
            InitialArrangement::Perturbed { amplitude, seed } => (amplitude, seed as f64),
        };
        let completed = result.outcome.is_completed();
        let final_check = checks.last();
        let scalars = vec![
            ("energy_decay_rate".to_string(), decay_rate),
            (
                "energy_decay_rate_exact".to_string(),
                case.energy_decay_rate(),
            ),
            (
                "energy_decay_rate_relative_error".to_string(),
                decay_rate / case.energy_decay_rate() - 1.0,
            ),
            (
                "final_velocity_relative_l2".to_string(),
                final_check.map_or(f64::NAN, |c| c.error.relative_l2),
            ),
            ("velocity_l1_at_unit_time".to_string(), l1_at_unit_time),
            (
                "final_energy_ratio".to_string(),
                energies.last().map_or(f64::NAN, |e| e.1) / initial_energy,
            ),
            (
                "minimum_separation_over_spacing".to_string(),
                minimum_separation(simulation.particles(), domain, support)? / spacing,
            ),
            ("initial_perturbation_amplitude".to_string(), amplitude),
            ("initial_perturbation_seed".to_string(), seed),
            ("density_diffusion".to_string(), case.density_diffusion),
            (
                "shifting_coefficient".to_string(),
                case.shifting_coefficient,
            ),
            (
                "background_pressure_factor".to_string(),
                case.background_pressure_factor,
            ),
            ("completed".to_string(), if completed { 1.0 } else { 0.0 }),
        ];
        let parts = RunParts {
            case: "taylor-green".into(),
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
