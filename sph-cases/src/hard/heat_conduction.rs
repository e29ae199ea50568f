//! Heat conduction in a slab (the conduction term of the paper's eq. 17): a hot layer
//! between two temperature steps diffuses in a periodic slab, against the erf solution.
//!
//! The particles do not move (no pressure gradient in the model), so the case tests the SPH
//! Laplacian of Cleary & Monaghan (1999) and its time integration alone.

use sph_core::equation_of_state::{EquationOfState, Linear};
use sph_core::lattice::cubic_lattice;
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::terms::RegularisedHeatConduction;
use sph_core::time_step::{TimeStepControl, TimeStepLimit};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};
use sph_verify::analytic::PeriodicHotLayer;
use sph_verify::norms::ErrorNorms;

use super::RunParts;
use crate::run::{CaseRun, CheckResult, ProfileRow, run_through_samples};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;
use crate::term_sets::ThermalTermChoice;
use crate::term_sets::ThermalTerms;

/// The slab: periodic along x with length L, hot for L/4 < x < 3L/4, periodic along y.
/// `Default`: L = 1 m of water (ρ0 = 1000 kg/m³, c_v = 4186 J/(kg K)) with the diffusivity
/// raised to 1e-4 m²/s, 300 K / 400 K, run until the diffusion length √(αt) is L/20.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HeatConductionSlab {
    /// Periodic slab length L, m.
    pub length: f64,
    /// Density ρ0, kg/m³.
    pub density: f64,
    /// Specific heat capacity c_v, J/(kg K).
    pub heat_capacity: f64,
    /// Thermal diffusivity α = κ/(ρ c_v), m²/s.
    pub diffusivity: f64,
    /// Temperature outside the hot layer, K.
    pub cold_temperature: f64,
    /// Temperature of the hot layer at t = 0, K.
    pub hot_temperature: f64,
    /// End time, in units of L²/(400 α) (1: √(α t) = L/20 at the end).
    pub end_time_units: f64,
    /// Diffusive step factor C in dt = C h²/α (0.125 as Morris et al. 1997), before the
    /// scheme's time-step scale.
    pub step_factor: f64,
    /// η²/h² of the conduction term (Cleary & Monaghan 1999: 0.01, which leaves a 7e-4 floor;
    /// 1e-4 as the accurate viscosity preset).
    pub regularisation: f64,
}

impl Default for HeatConductionSlab {
    fn default() -> Self {
        Self {
            length: 1.0,
            density: 1000.0,
            heat_capacity: 4186.0,
            diffusivity: 1e-4,
            cold_temperature: 300.0,
            hot_temperature: 400.0,
            end_time_units: 1.0,
            step_factor: 0.125,
            regularisation: 1e-4,
        }
    }
}

impl HeatConductionSlab {
    /// End time, s.
    pub fn end_time(&self) -> f64 {
        self.end_time_units * self.length * self.length / (400.0 * self.diffusivity)
    }

    /// Thermal conductivity κ = α ρ c_v, W/(m K).
    pub fn conductivity(&self) -> f64 {
        self.diffusivity * self.density * self.heat_capacity
    }

    /// The exact temperature: T_c + ΔT Σₖ [Φ(x − L/4 − kL) − Φ(x − 3L/4 − kL)] over the
    /// images k = −1, 0, 1, with Φ the erf step of Carslaw & Jaeger (1959) §2.4.
    pub fn exact_temperature(&self, x: f64, time: f64) -> f64 {
        PeriodicHotLayer {
            length: self.length,
            lower: 0.25 * self.length,
            upper: 0.75 * self.length,
            cold_temperature: self.cold_temperature,
            hot_temperature: self.hot_temperature,
            diffusivity: self.diffusivity,
        }
        .temperature(x, time)
    }

    /// Rejects set-ups that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        for (name, value) in [
            ("length", self.length),
            ("density", self.density),
            ("heat_capacity", self.heat_capacity),
            ("diffusivity", self.diffusivity),
            ("end_time_units", self.end_time_units),
            ("step_factor", self.step_factor),
        ] {
            ConfigError::require_positive(name, value, "give a positive value in SI units")?;
        }
        if resolution < 8 || !resolution.is_multiple_of(4) {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                "a multiple of 4, ≥ 8 (the steps at L/4 and 3L/4 fall between particles)",
                "use e.g. 80, 160, 320",
            ));
        }
        Ok(())
    }

    /// Runs the slab with `resolution` particles along L.
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        let spacing = self.length / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * spacing;
        SlabRunner {
            case: self,
            resolution,
            scheme,
        }
        .run(smoothing_length)
    }
}

struct SlabRunner<'a> {
    case: &'a HeatConductionSlab,
    resolution: usize,
    scheme: &'a Scheme,
}

impl SlabRunner<'_> {
    fn run(self, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let conduction = RegularisedHeatConduction {
            conductivity: self.case.conductivity(),
            heat_capacity: self.case.heat_capacity,
            regularisation: self.case.regularisation,
        };
        let terms = ThermalTermChoice {
            continuity: self.scheme.density_method == DensityMethod::Continuity,
            heat_conduction: Some(conduction),
            ..ThermalTermChoice::default()
        };
        self.run_with(terms.terms(), smoothing_length)
    }

    fn run_with(self, terms: ThermalTerms, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let spacing = case.length / self.resolution as f64;
        let support = self.scheme.kernel.support_factor() * smoothing_length;
        let rows = ((2.0 * support / spacing).ceil() as usize + 1).max(4);
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::new(case.length, rows as f64 * spacing),
            periodic: [true, true],
        };
        let mass = case.density * spacing * spacing;
        let mut particles = Particles::<2>::new();
        for position in cubic_lattice(domain.lower, domain.upper, spacing) {
            particles.push(
                position,
                Vector::<2>::zeros(),
                case.density,
                mass,
                ParticleKind::Fluid,
            );
            let temperature = case.exact_temperature(position[0], 0.0);
            *particles.energy.last_mut().expect("just pushed") = case.heat_capacity * temperature;
        }
        let settings = ModelSettings {
            // No pressure term: the equation of state is never felt.
            equation_of_state: EquationOfState::Linear(Linear {
                reference_density: case.density,
                sound_speed: 1.0,
            }),
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::zeros(),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: case.heat_capacity,
            density_floor: None,
        };
        let end_time = case.end_time();
        let h = smoothing_length;
        let limit = case.step_factor * scheme.time_step_scale * h * h / case.diffusivity;
        let steps_per_quarter = (0.25 * end_time / limit).ceil().max(1.0);
        let time_step = 0.25 * end_time / steps_per_quarter;
        let fluid_particles = particles.len();
        let mut simulation = scheme
            .setup(
                smoothing_length,
                terms,
                settings,
                domain,
                particles,
                TimeStepControl::Fixed(time_step),
            )
            .build()?;
        let neighbours = simulation.mean_neighbour_count();
        simulation.checks_mut().density_ratio_band = None;
        let summary = PreRunSummary {
            case: "heat-conduction".into(),
            reynolds: 0.0,
            mach: 0.0,
            froude: None,
            diffusion_time: Some(case.length * case.length / case.diffusivity),
            fluid_particles,
            wall_particles: 0,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit: TimeStepLimit::Fixed,
            remarks: vec![format!(
                "dt = {:.3} h²/α; diffusion length √(α t_end) = {:.2} Δx",
                time_step * case.diffusivity / (h * h),
                (case.diffusivity * end_time).sqrt() / spacing
            )],
        };

        let times: Vec<f64> = (1..=4).map(|k| 0.25 * k as f64 * end_time).collect();
        let mut profiles = Vec::new();
        let mut checks = Vec::new();
        let mut scalars = Vec::new();
        let jump = case.hot_temperature - case.cold_temperature;
        let result = run_through_samples(
            simulation.as_mut(),
            &times,
            |_| {},
            |simulation, k| {
                let time = times[k];
                let particles = simulation.particles();
                let zone = 6.0 * (case.diffusivity * time).sqrt();
                let mut values = Vec::new();
                let mut references = Vec::new();
                let mut largest: f64 = 0.0;
                for i in 0..particles.len() {
                    let x = particles.position[i][0];
                    let temperature = particles.energy[i] / case.heat_capacity;
                    let exact = case.exact_temperature(x, time);
                    largest = largest.max((temperature - exact).abs());
                    let near_a_front = (x - 0.25 * case.length).abs() <= zone
                        || (x - 0.75 * case.length).abs() <= zone;
                    if near_a_front {
                        values.push(temperature - case.cold_temperature);
                        references.push(exact - case.cold_temperature);
                    }
                    // One row of the strip is the profile.
                    if particles.position[i][1] < spacing && k + 1 == times.len() {
                        profiles.push(ProfileRow {
                            observable: "temperature".into(),
                            time,
                            coordinate: Some(x),
                            value: temperature,
                            reference: Some(exact),
                        });
                    }
                }
                if let Ok(norms) = ErrorNorms::compute(&values, &references) {
                    checks.push(CheckResult {
                        name: "temperature_excess".into(),
                        time,
                        error: norms.into(),
                    });
                    if k + 1 == times.len() {
                        scalars.push(("relative_l2".to_string(), norms.relative_l2));
                        scalars.push(("max_error_over_jump".to_string(), largest / jump));
                    }
                }
            },
        );
        let parts = RunParts {
            case: "heat-conduction".into(),
            dimension: 2,
            resolution: self.resolution,
            spacing,
            smoothing_length: h,
            summary,
            simulated_time: simulation.time(),
            profiles,
            checks,
            scalars,
        };
        Ok(parts.into_case_run(scheme, result))
    }
}
