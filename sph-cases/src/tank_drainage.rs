//! Tank drainage (paper §3.3): a 2D tank of water draining through a hole strip at the bottom
//! of its right wall, compared with Torricelli's law with a fitted discharge coefficient.
//!
//! Measured (single thread, a probe copying this set-up with diagnostics; not
//! shipped): the square-lattice mode that makes still water's energy grow at h = Δx
//! ([`crate::hard::still_water`]) is alive here — with the hole closed (N = 21) ln KE grows at
//! 13.7 /s at h = Δx and −1.3 /s at 1.25 Δx — but it saturates at rms |δv| ≈ 4e-5 m/s after
//! ≈ 0.3 s, 5–20 × under the draining flow's own particle noise (1.5–7e-4 m/s) and after the
//! head has fallen below 0.2 y0. Draining, h = Δx against 1.25 Δx changes neither the noise
//! nor the layering (< 0.6 % of ρ0 g y0 at N ≤ 42); the fitted Cd moves (0.552 → 0.636 at
//! N = 21, 0.463 → 0.498 at N = 42: the hole is 2–8 particles tall) and at N = 21 one particle
//! ends inside a wall at 1.25 Δx, so the case keeps h = Δx. At N = 84 both stop at
//! t ≈ 0.176 s: water films left on the side walls thin until a particle's continuity density
//! reaches the check's 0.5 ρ0 — the same kernel-deficit mechanism as the dam break's run-up jet
//! ([`crate::hard::dam_break`]), whose remedy `ModelSettings::density_floor` (ρ ≥ ρ0 under the
//! clipped Tait equation) is not yet measured here.

use sph_core::boundary::{Sink, WallTreatment};
use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::lattice::cubic_lattice;
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::terms::{DensityDiffusion, MorrisViscosity};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};
use sph_verify::analytic::Torricelli;

use crate::run::{CaseRun, ProfileRow, run_through_samples};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;
use crate::term_sets::FlowTermChoice;
use crate::term_sets::FlowTerms;

/// The drainage set-up. `Default` is the paper's tank with the LAMMPS peer's water column.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TankDrainage {
    /// Inner tank width W, m.
    pub tank_width: f64,
    /// Inner tank (wall) height, m.
    pub tank_height: f64,
    /// Initial water column height, m.
    pub water_height: f64,
    /// Height of the hole strip at the bottom of the right wall, m.
    pub hole_height: f64,
    /// Gravitational acceleration, m/s².
    pub gravity: f64,
    /// Kinematic viscosity ν, m²/s.
    pub kinematic_viscosity: f64,
    /// Reference density ρ0, kg/m³.
    pub density: f64,
    /// Tait sound speed c0, m/s (7 × the initial jet speed √(2 g y0)).
    pub sound_speed: f64,
    /// End time, s.
    pub end_time: f64,
    /// Interval between recorded heads, s.
    pub sample_interval: f64,
    /// δ of the density diffusion for the Adami scheme (0: none). 0.02, not the usual 0.1: the
    /// Molteni–Colagrossi term lowers the density of the thin films left on the floor, which
    /// then sink into it (measured: with 0.1 the drained film went through the floor at 0.53 s).
    pub density_diffusion: f64,
    /// True: the bottom wall ends at the tank's inner face, so the hole is a sharp-edged
    /// orifice at the corner; false: it runs under the hole to the right wall's outer face, a
    /// short slot as in the LAMMPS peer deck.
    pub sharp_edged_hole: bool,
}

impl Default for TankDrainage {
    /// Paper §3.3: tank 1.05e-3 × 1.05e-3 m, hole 1e-4 m, g = 9.81 m/s², 0.6 s; water column
    /// 1e-3 m and c0 = 1 m/s as the LAMMPS peer run.
    fn default() -> Self {
        Self {
            tank_width: 1.05e-3,
            tank_height: 1.05e-3,
            water_height: 1.0e-3,
            hole_height: 1.0e-4,
            gravity: 9.81,
            kinematic_viscosity: 1e-6,
            density: 1000.0,
            sound_speed: 1.0,
            end_time: 0.6,
            sample_interval: 0.005,
            density_diffusion: 0.02,
            sharp_edged_hole: true,
        }
    }
}

impl TankDrainage {
    /// Head of the hole centre at t = 0, m.
    pub fn initial_head(&self) -> f64 {
        self.water_height - 0.5 * self.hole_height
    }

    /// Torricelli's law for this tank with discharge coefficient `discharge_coefficient`.
    pub fn torricelli(&self, discharge_coefficient: f64) -> Torricelli {
        Torricelli {
            initial_head: self.initial_head(),
            area_ratio: self.hole_height / self.tank_width,
            gravity: self.gravity,
            discharge_coefficient,
        }
    }

    /// Rejects set-ups that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        for (name, value) in [
            ("tank_width", self.tank_width),
            ("tank_height", self.tank_height),
            ("water_height", self.water_height),
            ("hole_height", self.hole_height),
            ("gravity", self.gravity),
            ("kinematic_viscosity", self.kinematic_viscosity),
            ("density", self.density),
            ("sound_speed", self.sound_speed),
            ("end_time", self.end_time),
            ("sample_interval", self.sample_interval),
        ] {
            ConfigError::require_positive(name, value, "give a positive value in SI units")?;
        }
        if self.water_height > self.tank_height {
            return Err(ConfigError::new(
                "water_height",
                self.water_height,
                format!("≤ tank_height = {}", self.tank_height),
                "lower the water column or raise the tank",
            ));
        }
        if self.hole_height >= self.water_height {
            return Err(ConfigError::new(
                "hole_height",
                self.hole_height,
                format!("< water_height = {}", self.water_height),
                "make the hole lower than the water column",
            ));
        }
        let spacing = self.tank_width / resolution as f64;
        if self.hole_height < 2.0 * spacing {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                format!(
                    "≥ {} (at least 2 particles across the hole)",
                    (2.0 * self.tank_width / self.hole_height).ceil()
                ),
                "raise the resolution",
            ));
        }
        Ok(())
    }

    /// Runs the drainage in 2D with `resolution` particles across the tank width.
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        scheme.validate(resolution)?;
        let spacing = self.tank_width / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * spacing;
        TankRunner {
            case: self,
            resolution,
            scheme,
        }
        .run(smoothing_length)
    }
}

struct TankRunner<'a> {
    case: &'a TankDrainage,
    resolution: usize,
    scheme: &'a Scheme,
}

impl TankRunner<'_> {
    fn run(self, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let viscosity = MorrisViscosity {
            dynamic_viscosity: self.case.density * self.case.kinematic_viscosity,
            regularisation: self.scheme.viscosity_regularisation.max(1e-4),
        };
        let adami = self.scheme.wall_treatment == WallTreatment::Adami;
        let diffusion = (adami && self.case.density_diffusion > 0.0).then_some(DensityDiffusion {
            delta: self.case.density_diffusion,
            sound_speed: self.case.sound_speed,
        });
        let continuity = self.scheme.density_method == DensityMethod::Continuity;
        let terms = FlowTermChoice {
            continuity,
            viscosity: Some(viscosity),
            density_diffusion: diffusion.filter(|_| continuity),
            ..FlowTermChoice::default()
        };
        self.run_with(terms.terms(), smoothing_length)
    }

    fn run_with(self, terms: FlowTerms<2>, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let spacing = case.tank_width / self.resolution as f64;
        let support = scheme.kernel.support_factor() * smoothing_length;
        let wall_layers = ((support / spacing) - 1e-9).ceil().max(3.0);
        let wall_depth = wall_layers * spacing;
        let width = case.tank_width;
        let outlet = width + wall_depth;
        let domain = Domain {
            lower: Vector::<2>::new(-wall_depth, -wall_depth),
            upper: Vector::<2>::new(outlet + 2.0 * support, case.tank_height + 2.0 * support),
            periodic: [false, false],
        };
        let adami = scheme.wall_treatment == WallTreatment::Adami;
        let tait = Tait {
            reference_density: case.density,
            sound_speed: case.sound_speed,
        };
        let mass = case.density * spacing * spacing;
        let mut particles = Particles::<2>::new();
        for position in cubic_lattice(
            Vector::<2>::zeros(),
            Vector::<2>::new(width, case.water_height),
            spacing,
        ) {
            // Hydrostatic start, so the column does not bounce.
            let density = tait.density_from_pressure(
                case.density * case.gravity * (case.water_height - position[1]),
            );
            particles.push(
                position,
                Vector::<2>::zeros(),
                density,
                mass,
                ParticleKind::Fluid,
            );
        }
        // Bottom wall (running under the hole to the outer face of the right wall), left wall,
        // and right wall above the hole.
        for position in cubic_lattice(
            Vector::<2>::new(-wall_depth, -wall_depth),
            Vector::<2>::new(outlet, case.tank_height),
            spacing,
        ) {
            let bottom = position[1] < 0.0 && (position[0] < width || !self.case.sharp_edged_hole);
            let left = position[0] < 0.0;
            let right = position[0] > width && position[1] >= case.hole_height;
            if bottom || left || right {
                particles.push(
                    position,
                    Vector::<2>::zeros(),
                    case.density,
                    mass,
                    ParticleKind::Wall,
                );
            }
        }
        let equation_of_state = if adami {
            // Free surface and Adami walls: clip negative pressure so walls cannot hold films.
            EquationOfState::TaitNonNegative(tait)
        } else {
            EquationOfState::Tait(tait)
        };
        let settings = ModelSettings {
            equation_of_state,
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::new(0.0, -case.gravity),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: 1.0,
            density_floor: None,
        };
        let initial_fluid = particles.fluid_count();
        let wall_particles = particles.wall_count();
        let mut simulation = scheme
            .adaptive_setup(smoothing_length, terms, settings, domain, particles)
            .build()?;
        let neighbours = simulation.mean_neighbour_count();
        // Outlets: past the outer face of the right wall, or fallen below the bottom wall's top
        // outside the tank (the jet leaving the end of the hole passage).
        simulation.sinks_mut().push(Sink {
            lower: Vector::<2>::new(outlet, f64::NEG_INFINITY),
            upper: Vector::<2>::from_element(f64::INFINITY),
        });
        simulation.sinks_mut().push(Sink {
            lower: Vector::<2>::new(width - spacing, f64::NEG_INFINITY),
            upper: Vector::<2>::new(f64::INFINITY, -0.5 * spacing),
        });
        // Through a wall = out past the walls' outer faces. A particle that only sinks into the
        // wall layers is counted at the end (`penetrated_particles`), not a stop: thin films in
        // the drained tank sink up to a spacing into the floor (a one-sided kernel supports
        // about half their weight when their own pressure is zero).
        simulation.checks_mut().containment = Some((
            Vector::<2>::from_element(-wall_depth),
            Vector::<2>::from_element(f64::INFINITY),
        ));
        let (time_step, time_step_limit) = simulation.proposed_step();
        let jet_speed = (2.0 * case.gravity * case.initial_head()).sqrt();
        let summary = PreRunSummary {
            case: "tank-drainage".into(),
            reynolds: jet_speed * case.hole_height / case.kinematic_viscosity,
            mach: jet_speed / case.sound_speed,
            froude: Some(jet_speed / (case.gravity * case.water_height).sqrt()),
            diffusion_time: None,
            fluid_particles: initial_fluid,
            wall_particles,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit,
            remarks: vec![format!(
                "Reynolds number of the jet √(2 g y0)·hole/ν; ideal (Cd = 1) drain time {:.3} s",
                case.torricelli(1.0).drain_time()
            )],
        };

        let samples = (case.end_time / case.sample_interval).round() as usize;
        let times: Vec<f64> = (1..=samples)
            .map(|k| k as f64 * case.sample_interval)
            .collect();
        let mut heads = Vec::with_capacity(times.len());
        let mut conserved = true;
        let in_tank = |particles: &Particles<2>| {
            (0..particles.len())
                .filter(|&k| {
                    particles.kind[k] == ParticleKind::Fluid && particles.position[k][0] < width
                })
                .count()
        };
        let result = run_through_samples(
            simulation.as_mut(),
            &times,
            |simulation| {
                // Particle count: fluid left plus fluid removed equals the start, every step.
                conserved &= simulation.particles().fluid_count() + simulation.removed().count
                    == initial_fluid;
            },
            |simulation, _| {
                let volume_height =
                    in_tank(simulation.particles()) as f64 * spacing * spacing / width;
                heads.push(volume_height - 0.5 * case.hole_height);
            },
        );
        let recorded_times = &times[..heads.len()];

        // Torricelli: fit Cd on the points until the head falls to two hole heights.
        let mut scalars = vec![
            (
                "particle_count_conserved".to_string(),
                if conserved { 1.0 } else { 0.0 },
            ),
            (
                "removed_particles".to_string(),
                simulation.removed().count as f64,
            ),
        ];
        let mut profiles = Vec::new();
        let initial_head = case.initial_head();
        let fit = case.torricelli(1.0).fit_discharge_coefficient(
            recorded_times,
            &heads,
            2.0 * case.hole_height,
        );
        if let Ok(fit) = fit {
            scalars.push(("discharge_coefficient".into(), fit.discharge_coefficient));
            scalars.push((
                "fit_rms_residual_over_initial_head".into(),
                fit.rms_residual / initial_head,
            ));
            scalars.push((
                "fit_max_residual_over_initial_head".into(),
                fit.max_residual / initial_head,
            ));
            let torricelli = case.torricelli(fit.discharge_coefficient);
            let dopri5 = torricelli.dopri5(recorded_times).unwrap_or_default();
            let rk4 = torricelli
                .rk4(recorded_times, case.sample_interval / 10.0)
                .unwrap_or_default();
            for (k, (&time, &head)) in recorded_times.iter().zip(&heads).enumerate() {
                let exact = torricelli.closed_form(time);
                profiles.push(ProfileRow {
                    observable: "head".into(),
                    time,
                    coordinate: None,
                    value: head,
                    reference: Some(exact),
                });
                if let (Some(d), Some(r)) = (dopri5.get(k), rk4.get(k)) {
                    profiles.push(ProfileRow {
                        observable: "head_dopri5".into(),
                        time,
                        coordinate: None,
                        value: *d,
                        reference: Some(exact),
                    });
                    profiles.push(ProfileRow {
                        observable: "head_rk4".into(),
                        time,
                        coordinate: None,
                        value: *r,
                        reference: Some(exact),
                    });
                }
            }
        }
        // Water left hanging: fluid in the tank above the pool surface (volume height) + 2Δx.
        let particles = simulation.particles();
        let pool_surface = in_tank(particles) as f64 * spacing * spacing / width;
        let stuck = (0..particles.len())
            .filter(|&k| {
                particles.kind[k] == ParticleKind::Fluid
                    && particles.position[k][0] < width
                    && particles.position[k][1] > pool_surface + 2.0 * spacing
            })
            .count();
        scalars.push(("stuck_particles".into(), stuck as f64));
        let penetrated = (0..particles.len())
            .filter(|&k| {
                let position = particles.position[k];
                particles.kind[k] == ParticleKind::Fluid
                    && position[0] < width - spacing
                    && (position[1] < -0.5 * spacing || position[0] < -0.5 * spacing)
            })
            .count();
        scalars.push(("penetrated_particles".into(), penetrated as f64));
        scalars.push(("remaining_in_tank".into(), in_tank(particles) as f64));

        let wall_seconds = result.wall_seconds;
        Ok(CaseRun {
            case: "tank-drainage".into(),
            dimension: 2,
            scheme: scheme.clone(),
            resolution: self.resolution,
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
            checks: Vec::new(),
            scalars,
        })
    }
}
