//! Sod's shock tube in a quasi-1D strip: ideal gas, energy equation with Monaghan
//! artificial viscosity, against the exact Riemann solution at t = 0.2.
//!
//! The strip is periodic along x over [−0.5, 1.5) with the diaphragm at x = 0.5, so the second
//! Riemann problem at the periodic seam (x = 1.5 ≡ −0.5) sends its waves no closer to [0, 1]
//! than x = 1.15 and x = −0.26 by t = 0.2; the error is scored on [0, 1].
//!
//! The particles have equal masses (Monaghan & Gingold 1983), so the density ratio 8 is in the
//! spacing: Δ on the left, ≈ 2.83 Δ on the right (17 left rows to 6 right rows across the
//! strip, 48/17 Δ along x), and the smoothing length is set from the right (coarse) spacing.
//! Equal spacing with masses 8:1 was measured first and fails: at the contact the light
//! particles' summation density takes in their heavy neighbours and a pressure jump 0.50/0.25
//! persists across it (star velocity 0.75 instead of 0.93, density L1 5 % with no convergence).

use sph_core::equation_of_state::{EquationOfState, IdealGas};
use sph_core::error::StepFailure;
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Stepper;
use sph_core::terms::{ArtificialViscosity, EnergyEquation};
use sph_core::{ConfigError, ParticleKind, Particles, StepError, Vector};
use sph_verify::analytic::SodShockTube;
use sph_verify::norms::ErrorNorms;

use super::RunParts;
use crate::run::run_through_samples_guarded;
use crate::run::{CaseRun, CheckResult, ProfileRow};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;
use crate::term_sets::ThermalTermChoice;
use crate::term_sets::ThermalTerms;

/// The shock-tube set-up. `Default`: Sod (1978), γ = 1.4, t = 0.2, α = 1, ε = 0.01.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct SodShockTubeCase {
    /// End time (the comparison time).
    pub end_time: f64,
    /// Monaghan artificial viscosity α.
    pub artificial_viscosity: f64,
    /// ε of the artificial viscosity.
    pub artificial_viscosity_epsilon: f64,
    /// Density method used instead of the scheme's (`None`: the scheme's). Default summation:
    /// continuity density from the sharp initial jump drives an energy negative within 21–38
    /// steps at N = 100–400 (measured).
    pub density_method: Option<DensityMethod>,
}

impl Default for SodShockTubeCase {
    fn default() -> Self {
        Self {
            end_time: 0.2,
            artificial_viscosity: 1.0,
            artificial_viscosity_epsilon: 0.01,
            density_method: Some(DensityMethod::Summation),
        }
    }
}

impl SodShockTubeCase {
    /// The exact solution (Toro 2009 ch. 4) with the diaphragm at x = 0.5.
    pub fn exact(&self) -> SodShockTube {
        SodShockTube::sod(0.5)
    }

    /// Rejects set-ups that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        ConfigError::require_in_range(
            "end_time",
            self.end_time,
            1e-6,
            0.25,
            "0.2 (the waves stay inside [0, 1] up to 0.25)",
        )?;
        ConfigError::require_non_negative(
            "artificial_viscosity",
            self.artificial_viscosity,
            "α ≥ 0 (1 is usual at shocks)",
        )?;
        if resolution < 20 || !resolution.is_multiple_of(2) {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                "an even count ≥ 20 (particles per unit length)",
                "use e.g. 100, 200, 400",
            ));
        }
        Ok(())
    }

    /// Runs the tube with `resolution` particles per unit length.
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        let right_spacing = RIGHT_SPACING_RATIO / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * right_spacing;
        SodRunner {
            case: self,
            resolution,
            scheme,
        }
        .run(smoothing_length)
    }
}

struct SodRunner<'a> {
    case: &'a SodShockTubeCase,
    resolution: usize,
    scheme: &'a Scheme,
}

impl SodRunner<'_> {
    fn run(self, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let viscosity = ArtificialViscosity {
            alpha: self.case.artificial_viscosity,
            epsilon: self.case.artificial_viscosity_epsilon,
        };
        let energy = EnergyEquation {
            artificial_viscosity: Some(viscosity),
        };
        let density_method = self
            .case
            .density_method
            .unwrap_or(self.scheme.density_method);
        let terms = ThermalTermChoice {
            continuity: density_method == DensityMethod::Continuity,
            pressure_gradient: true,
            artificial_viscosity: Some(viscosity),
            energy: Some(energy),
            heat_conduction: None,
        };
        self.run_with(terms.terms(), smoothing_length)
    }

    fn run_with(self, terms: ThermalTerms, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let exact = case.exact();
        let gamma = exact.gamma;
        let spacing = 1.0 / self.resolution as f64;
        let layout = StripLayout::new(
            self.resolution,
            self.scheme.kernel.support_factor() * smoothing_length,
        );
        let rows = layout.left_rows;
        let domain = Domain {
            lower: Vector::<2>::new(-0.5, 0.0),
            upper: Vector::<2>::new(1.5, layout.height),
            periodic: [true, true],
        };
        let mut particles = Particles::<2>::new();
        for (state, lower, columns, column_spacing, row_count) in [
            (exact.left, -0.5, self.resolution, spacing, layout.left_rows),
            (
                exact.right,
                exact.interface,
                layout.right_columns,
                1.0 / layout.right_columns as f64,
                layout.right_rows,
            ),
        ] {
            let row_spacing = layout.height / row_count as f64;
            let mass = state.density * column_spacing * row_spacing;
            for column in 0..columns {
                for row in 0..row_count {
                    particles.push(
                        Vector::<2>::new(
                            lower + (column as f64 + 0.5) * column_spacing,
                            (row as f64 + 0.5) * row_spacing,
                        ),
                        Vector::<2>::zeros(),
                        state.density,
                        mass,
                        ParticleKind::Fluid,
                    );
                    *particles.energy.last_mut().expect("just pushed") =
                        state.pressure / ((gamma - 1.0) * state.density);
                }
            }
        }
        let settings = ModelSettings {
            equation_of_state: EquationOfState::IdealGas(IdealGas {
                adiabatic_index: gamma,
            }),
            density_method: case.density_method.unwrap_or(scheme.density_method),
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::zeros(),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: 1.0,
            density_floor: None,
        };
        let fluid_particles = particles.len();
        let mut simulation = scheme
            .adaptive_setup(smoothing_length, terms, settings, domain, particles)
            .build()?;
        let neighbours = simulation.mean_neighbour_count();
        // A gas has no reference sound speed: fill the fields once so the first step sees c.
        simulation.evaluate_rates();
        simulation.checks_mut().density_ratio_band = None;
        let (time_step, time_step_limit) = simulation.proposed_step();
        let summary = PreRunSummary {
            case: "sod-shock-tube".into(),
            reynolds: 0.0,
            mach: exact.star_state().map_or(f64::NAN, |star| {
                star.velocity / exact.left.sound_speed(gamma)
            }),
            froude: None,
            diffusion_time: None,
            fluid_particles,
            wall_particles: 0,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit,
            remarks: vec![
                format!(
                    "density by {:?} (the case's choice over the scheme's)",
                    case.density_method.unwrap_or(scheme.density_method)
                ),
                format!(
                    "{rows} + {} rows; equal masses, spacing ratio 2.83; scored on x ∈ [0, 1]",
                    layout.right_rows
                ),
            ],
        };

        let times = [case.end_time];
        let profile_band = layout.height / layout.right_rows as f64;
        let mut profiles = Vec::new();
        let mut checks = Vec::new();
        let mut scalars = Vec::new();
        let result = run_through_samples_guarded(
            simulation.as_mut(),
            &times,
            negative_energy,
            |simulation, _| {
                let time = case.end_time;
                let particles = simulation.particles();
                let mut fields: [(Vec<f64>, Vec<f64>); 3] = Default::default();
                for i in 0..particles.len() {
                    let x = particles.position[i][0];
                    if !(0.0..=1.0).contains(&x) {
                        continue;
                    }
                    let density = particles.density[i];
                    let velocity = particles.velocity[i][0];
                    let pressure = (gamma - 1.0) * density * particles.energy[i];
                    let (exact_density, exact_velocity, exact_pressure) = exact.state(x, time);
                    for (k, (value, reference)) in [
                        (density, exact_density),
                        (velocity, exact_velocity),
                        (pressure, exact_pressure),
                    ]
                    .into_iter()
                    .enumerate()
                    {
                        fields[k].0.push(value);
                        fields[k].1.push(reference);
                    }
                    // The first row of the coarse side and the rows below it on the fine side.
                    if particles.position[i][1] < profile_band {
                        for (name, value, reference) in [
                            ("density", density, exact_density),
                            ("velocity_x", velocity, exact_velocity),
                            ("pressure", pressure, exact_pressure),
                        ] {
                            profiles.push(ProfileRow {
                                observable: name.into(),
                                time,
                                coordinate: Some(x),
                                value,
                                reference: Some(reference),
                            });
                        }
                    }
                }
                for (name, (values, references)) in
                    ["density", "velocity_x", "pressure"].iter().zip(&fields)
                {
                    if let Ok(norms) = ErrorNorms::compute(values, references) {
                        checks.push(CheckResult {
                            name: (*name).into(),
                            time,
                            error: norms.into(),
                        });
                        scalars.push((format!("{name}_l1"), norms.l1));
                    }
                }
            },
        );
        let parts = RunParts {
            case: "sod-shock-tube".into(),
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

/// Right (coarse) spacing over left spacing across the strip: 17 left rows to 6 right rows.
const RIGHT_SPACING_RATIO: f64 = 17.0 / 6.0;

/// Rows and columns of the two lattices of equal-mass particles.
#[derive(Debug, Clone, Copy, PartialEq)]
struct StripLayout {
    left_rows: usize,
    right_rows: usize,
    right_columns: usize,
    height: f64,
}

impl StripLayout {
    /// The narrowest strip of whole 17:6 row blocks that spans two supports (a periodic axis
    /// needs that), with `resolution` left columns per unit length and right columns so that
    /// the right cell area is 8 left cells.
    fn new(resolution: usize, support_radius: f64) -> Self {
        let spacing = 1.0 / resolution as f64;
        let block = 17.0 * spacing;
        let blocks = ((2.0 * support_radius / block).ceil() as usize).max(1);
        // Right cell area 8 Δ²: Δx_R = 8 Δ² / Δy_R = 48/17 Δ.
        let right_columns = (resolution as f64 * 17.0 / 48.0).round() as usize;
        Self {
            left_rows: 17 * blocks,
            right_rows: 6 * blocks,
            right_columns,
            height: blocks as f64 * block,
        }
    }
}

/// A negative internal energy has no sound speed (c = √(γ(γ−1)e)): the run has broken even
/// though every value is finite. Reported as a non-finite energy (the solver's failure kinds
/// have no "non-physical" entry).
fn negative_energy<S: Stepper<2> + ?Sized>(simulation: &S) -> Option<StepError> {
    let particles = simulation.particles();
    let k = (0..particles.len()).find(|&k| particles.energy[k] < 0.0)?;
    Some(StepError {
        step: simulation.steps(),
        time: simulation.time(),
        particle: particles.id[k],
        field: "energy".into(),
        failure: StepFailure::NonFinite,
        detail: format!("negative internal energy e = {:.3e}", particles.energy[k]),
    })
}
