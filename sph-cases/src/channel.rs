//! Channel flows of Morris, Fox & Zhu (1997): transient Couette and body-force Poiseuille
//! between walls at y = 0 and y = width, periodic in x (and in z for the 3D slab).

use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::lattice::cubic_lattice;
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::terms::MorrisViscosity;
use sph_core::time_step::{TimeStepControl, TimeStepFactors};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};
use sph_verify::ProfileReference;
use sph_verify::analytic::{CouetteStartup, PoiseuilleStartup};
use sph_verify::binning::bin_profile;
use sph_verify::norms::ErrorNorms;

use crate::run::{CaseRun, CheckResult, ProfileRow, run_through_samples};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;
use crate::term_sets::FlowTermChoice;

/// What drives the channel.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ChannelDrive {
    /// The upper wall moves at `lid_speed` from t = 0; the lower wall is fixed.
    Couette,
    /// A body force `body_force` along x on the fluid; both walls fixed.
    Poiseuille,
}

/// A channel-flow case. `Default`-like constructors give the published set-ups.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ChannelFlow {
    /// What drives the flow.
    pub drive: ChannelDrive,
    /// Distance between the walls L, m.
    pub width: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Reference density ρ0, kg/m³.
    pub density: f64,
    /// Lid speed (Couette), m/s.
    pub lid_speed: f64,
    /// Body force per unit mass along x (Poiseuille), m/s².
    pub body_force: f64,
    /// Tait sound speed c0, m/s.
    pub sound_speed: f64,
    /// Times at which profiles are compared with the series, s.
    pub sample_times: Vec<f64>,
    /// Periodic length along x as a fraction of the width (LAMMPS deck: 0.5).
    pub periodic_length_fraction: f64,
}

/// The sample times of Morris et al. (1997) and the LAMMPS deck, s.
pub const MORRIS_SAMPLE_TIMES: [f64; 5] = [0.0225, 0.045, 0.1125, 0.225, 1.125];

impl ChannelFlow {
    /// Couette start-up (Morris et al. 1997): L = 1e-3 m, ν = 1e-6 m²/s, ρ0 = 1000 kg/m³,
    /// lid 2.5e-5 m/s, c0 = 5e-3 m/s (the LAMMPS deck's; Mach 0.005).
    pub fn couette() -> Self {
        Self {
            drive: ChannelDrive::Couette,
            width: 1e-3,
            kinematic_viscosity: 1e-6,
            density: 1000.0,
            lid_speed: 2.5e-5,
            body_force: 0.0,
            sound_speed: 5e-3,
            sample_times: MORRIS_SAMPLE_TIMES.to_vec(),
            periodic_length_fraction: 0.5,
        }
    }

    /// Poiseuille start-up: same channel, body force 2e-4 m/s² (steady centre speed 2.5e-5 m/s).
    pub fn poiseuille() -> Self {
        Self {
            drive: ChannelDrive::Poiseuille,
            lid_speed: 0.0,
            body_force: 2e-4,
            ..Self::couette()
        }
    }

    /// The paper's Couette set (its §3.1): lid 3.51e-2 m/s in a 0.34 m channel of water.
    pub fn paper_couette() -> Self {
        Self {
            width: 0.34,
            lid_speed: 3.51e-2,
            ..Self::couette()
        }
    }

    /// The paper's Poiseuille sets (its Table 1): per-particle force F_ext = 1, 2.5, 5, 10 nN
    /// with dp/dx = −3.4, −8.5, −17, −34 mPa/m, i.e. a force per unit mass −(dp/dx)/ρ0, in its
    /// 0.34 m channel.
    pub fn paper_poiseuille(pressure_gradient: f64) -> Self {
        Self {
            width: 0.34,
            body_force: -pressure_gradient / 1000.0,
            ..Self::poiseuille()
        }
    }

    /// Case name.
    pub fn name(&self) -> &'static str {
        match self.drive {
            ChannelDrive::Couette => "couette",
            ChannelDrive::Poiseuille => "poiseuille",
        }
    }

    /// The steady peak speed: the lid speed, or F L²/(8ν).
    pub fn reference_speed(&self) -> f64 {
        match self.drive {
            ChannelDrive::Couette => self.lid_speed,
            ChannelDrive::Poiseuille => {
                self.body_force * self.width * self.width / (8.0 * self.kinematic_viscosity)
            }
        }
    }

    /// The analytic start-up series (Morris et al. 1997).
    pub fn reference(&self) -> Box<dyn ProfileReference + Send + Sync> {
        match self.drive {
            ChannelDrive::Couette => Box::new(CouetteStartup {
                width: self.width,
                lid_speed: self.lid_speed,
                kinematic_viscosity: self.kinematic_viscosity,
            }),
            ChannelDrive::Poiseuille => Box::new(PoiseuilleStartup {
                width: self.width,
                body_force: self.body_force,
                kinematic_viscosity: self.kinematic_viscosity,
            }),
        }
    }

    /// Rejects parameters that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        ConfigError::require_positive("width", self.width, "give the channel width in m")?;
        ConfigError::require_positive(
            "kinematic_viscosity",
            self.kinematic_viscosity,
            "give ν in m²/s (water: 1e-6)",
        )?;
        ConfigError::require_positive("density", self.density, "give ρ0 in kg/m³ (water: 1000)")?;
        ConfigError::require_positive(
            "sound_speed",
            self.sound_speed,
            "give c0 ≥ 10 × the flow speed",
        )?;
        ConfigError::require_positive(
            "periodic_length_fraction",
            self.periodic_length_fraction,
            "0.5 as the LAMMPS deck",
        )?;
        if resolution < 4 {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                "≥ 4 particles across",
                "use at least 4 (10 is the coarsest study level)",
            ));
        }
        match self.drive {
            ChannelDrive::Couette => ConfigError::require_positive(
                "lid_speed",
                self.lid_speed,
                "give the lid speed in m/s",
            )?,
            ChannelDrive::Poiseuille => ConfigError::require_positive(
                "body_force",
                self.body_force,
                "give the body force per unit mass in m/s²",
            )?,
        }
        if self.sample_times.is_empty()
            || self.sample_times.windows(2).any(|w| w[1] <= w[0])
            || self.sample_times[0] <= 0.0
        {
            return Err(ConfigError::new(
                "sample_times",
                format!("{:?}", self.sample_times),
                "a non-empty increasing list of positive times",
                "list the output times in seconds in increasing order",
            ));
        }
        Ok(())
    }

    /// Runs the case in `D` dimensions (2, or 3 for the slab periodic in z).
    pub fn run<const D: usize>(
        &self,
        resolution: usize,
        scheme: &Scheme,
    ) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        scheme.validate(resolution)?;
        let spacing = self.width / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * spacing;
        ChannelRunner {
            case: self,
            resolution,
            scheme,
        }
        .run::<D>(smoothing_length)
    }
}

struct ChannelRunner<'a> {
    case: &'a ChannelFlow,
    resolution: usize,
    scheme: &'a Scheme,
}

impl ChannelRunner<'_> {
    fn run<const D: usize>(self, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let resolution = self.resolution;
        let spacing = case.width / resolution as f64;
        let support = scheme.kernel.support_factor() * smoothing_length;
        let support_cells = (support / spacing - 1e-9).ceil() as usize;
        let wall_layers = if scheme.is_lammps() {
            4.max(support_cells)
        } else {
            support_cells
        };
        let periodic_cells = ((case.periodic_length_fraction * resolution as f64).round() as usize)
            .max(2 * support_cells + 1);
        let periodic_length = periodic_cells as f64 * spacing;
        let wall_depth = wall_layers as f64 * spacing;

        let mut lower = Vector::<D>::zeros();
        let mut upper = Vector::<D>::from_element(periodic_length);
        lower[1] = -wall_depth;
        upper[1] = case.width + wall_depth;
        let mut periodic = [true; D];
        periodic[1] = false;
        let domain = Domain {
            lower,
            upper,
            periodic,
        };

        let mass = case.density * spacing.powi(D as i32);
        let mut particles = Particles::<D>::new();
        let mut fluid_upper = upper;
        fluid_upper[1] = case.width;
        for position in cubic_lattice(Vector::<D>::zeros(), fluid_upper, spacing) {
            particles.push(
                position,
                Vector::<D>::zeros(),
                case.density,
                mass,
                ParticleKind::Fluid,
            );
        }
        let mut lid_velocity = Vector::<D>::zeros();
        if case.drive == ChannelDrive::Couette {
            lid_velocity[0] = case.lid_speed;
        }
        let mut bottom_upper = upper;
        bottom_upper[1] = 0.0;
        for position in cubic_lattice(lower, bottom_upper, spacing) {
            particles.push(
                position,
                Vector::<D>::zeros(),
                case.density,
                mass,
                ParticleKind::Wall,
            );
        }
        let mut top_lower = lower;
        top_lower[1] = case.width;
        for position in cubic_lattice(top_lower, upper, spacing) {
            particles.push(
                position,
                lid_velocity,
                case.density,
                mass,
                ParticleKind::Wall,
            );
        }

        let mut body_force = Vector::<D>::zeros();
        if case.drive == ChannelDrive::Poiseuille {
            body_force[0] = case.body_force;
        }
        let settings = ModelSettings {
            equation_of_state: EquationOfState::Tait(Tait {
                reference_density: case.density,
                sound_speed: case.sound_speed,
            }),
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force,
            wall_acceleration: Vector::<D>::zeros(),
            heat_capacity: 1.0,
            density_floor: None,
        };
        let viscosity = MorrisViscosity {
            dynamic_viscosity: case.density * case.kinematic_viscosity,
            regularisation: scheme.viscosity_regularisation,
        };
        let terms = FlowTermChoice {
            continuity: scheme.density_method == DensityMethod::Continuity,
            viscosity: Some(viscosity),
            ..FlowTermChoice::default()
        };
        let time_step = if scheme.is_lammps() {
            // The LAMMPS deck: dt = 0.15 Δx²/ν, rounded so 0.0225 s is a whole number of steps.
            let per_output = (0.0225 / (0.15 * spacing * spacing / case.kinematic_viscosity))
                .round()
                .max(1.0);
            TimeStepControl::Fixed(0.0225 / per_output)
        } else {
            TimeStepControl::Adaptive(TimeStepFactors::default().scaled(scheme.time_step_scale))
        };
        let fluid_particles = particles.fluid_count();
        let wall_particles = particles.wall_count();
        let mut simulation = scheme
            .setup(
                smoothing_length,
                terms.terms(),
                settings,
                domain,
                particles,
                time_step,
            )
            .build()?;
        let neighbours = simulation.mean_neighbour_count();
        let mut containment_lower = Vector::<D>::from_element(f64::NEG_INFINITY);
        let mut containment_upper = Vector::<D>::from_element(f64::INFINITY);
        // Through a wall = half a spacing past the first row of wall particles.
        containment_lower[1] = -spacing;
        containment_upper[1] = case.width + spacing;
        simulation.checks_mut().containment = Some((containment_lower, containment_upper));
        let (time_step_value, time_step_limit) = simulation.proposed_step();

        let reference_speed = case.reference_speed();
        let diffusion_time = case.width * case.width / case.kinematic_viscosity;
        let reynolds = reference_speed * case.width / case.kinematic_viscosity;
        let mut remarks = Vec::new();
        if reynolds > 2000.0 {
            remarks.push(format!("Re = {reynolds:.3e} is above the laminar limit (~2000): the analytic series does not describe this flow"));
        }
        let last_time = *case.sample_times.last().unwrap_or(&0.0);
        let slowest_mode = (-std::f64::consts::PI.powi(2) * last_time / diffusion_time).exp();
        if slowest_mode > 0.01 {
            remarks.push(format!(
                "the last sample time {last_time} s is {:.3e} diffusion times L²/ν: the slowest mode is still at {:.0} % — not a steady state",
                last_time / diffusion_time,
                100.0 * slowest_mode
            ));
        }
        let summary = PreRunSummary {
            case: format!("{}-{}d", case.name(), D),
            reynolds,
            mach: reference_speed / case.sound_speed,
            froude: None,
            diffusion_time: Some(diffusion_time),
            fluid_particles,
            wall_particles,
            neighbours_per_particle: neighbours,
            time_step: time_step_value,
            time_step_limit,
            remarks,
        };

        let reference = case.reference();
        let mut profiles = Vec::new();
        let mut checks = Vec::new();
        let result = run_through_samples(
            simulation.as_mut(),
            &case.sample_times,
            |_| {},
            |simulation, k| {
                let time = case.sample_times[k];
                let particles = simulation.particles();
                let mut coordinates = Vec::new();
                let mut values = Vec::new();
                let mut references = Vec::new();
                for i in 0..particles.len() {
                    if particles.kind[i] != ParticleKind::Fluid {
                        continue;
                    }
                    let y = particles.position[i][1];
                    let u = particles.velocity[i][0];
                    let exact = reference.value(y, time);
                    coordinates.push(y);
                    values.push(u);
                    references.push(exact);
                    profiles.push(ProfileRow {
                        observable: "velocity_x".into(),
                        time,
                        coordinate: Some(y),
                        value: u,
                        reference: Some(exact),
                    });
                    profiles.push(ProfileRow {
                        observable: "density".into(),
                        time,
                        coordinate: Some(y),
                        value: particles.density[i],
                        reference: Some(case.density),
                    });
                }
                if let Ok(norms) = ErrorNorms::compute(&values, &references) {
                    checks.push(CheckResult {
                        name: "velocity_x".into(),
                        time,
                        error: norms.into(),
                    });
                }
                // Bins of width Δx from y = 0, as LAMMPS `compute chunk/atom bin/1d`.
                for bin in bin_profile(&coordinates, &values, 0.0, case.width, resolution) {
                    if bin.count > 0 {
                        profiles.push(ProfileRow {
                            observable: "velocity_x_binned".into(),
                            time,
                            coordinate: Some(bin.centre),
                            value: bin.mean,
                            reference: Some(reference.value(bin.centre, time)),
                        });
                    }
                }
            },
        );
        let wall_seconds = result.wall_seconds;
        Ok(CaseRun {
            case: format!("{}-{}d", case.name(), D),
            dimension: D,
            scheme: scheme.clone(),
            resolution,
            spacing,
            smoothing_length: simulation.smoothing_length(),
            summary,
            steps: result.steps,
            simulated_time: simulation.time(),
            wall_seconds,
            particle_steps_per_second: if wall_seconds > 0.0 {
                result.particle_steps / wall_seconds
            } else {
                0.0
            },
            outcome: result.outcome,
            profiles,
            checks,
            scalars: Vec::new(),
        })
    }
}
