//! Still water in a 2D tank: a column at rest under gravity for 20 √(H/g). It must
//! stay at rest (spurious speed ≤ 1e-2 √(gH) after the first √(H/g)), carry the hydrostatic
//! pressure ρ0 g (H − y) (2 % relative L2 below the top three layers) and not gain kinetic
//! energy, with either wall treatment. All three hold with the gated scheme
//! [`StillWater::scheme`] (quintic spline at h = 1.25 Δx) and the case defaults (no density
//! diffusion); with `Scheme::adami()` (h = Δx) the energy grows, for the reason below.
//!
//! The column starts in hydrostatic equilibrium on the square lattice: ρ from the Tait inverse
//! of ρ0 g (H − y), and m = ρ Δx² so that each particle's volume is its lattice cell.
//!
//! **Why the energy grew: the square lattice is unstable under compression at h = Δx.** With
//! the symmetric pressure force −Σⱼ mⱼ (pᵢ/ρᵢ² + pⱼ/ρⱼ²) ∇ᵢWᵢⱼ, a lattice at pressure p perturbed
//! by a displacement u e^{ik·x} feels, per unit mass, −D(k) u with (a linear analysis like
//! that of Dehnen & Aly 2012, MNRAS 425, 1068, here for the 2D square lattice)
//! D(k) = (2p/ρ) Δx² Σⱼ H(rⱼ)(1 − cos k·rⱼ) + c² Δx⁴ g gᵀ, g = Σⱼ ∇W(rⱼ) sin k·rⱼ,
//! H the kernel's Hessian. The second (acoustic) part is rank one: a displacement
//! perpendicular to g — the rows of particles sliding past each other — changes no density at
//! first order, so neither c0 nor density diffusion sees it, and its only stiffness is the
//! pressure times a lattice sum of H that vanishes in the continuum and whose sign is set by
//! the kernel and h/Δx ([`square_lattice_transverse_stiffness`]). Where that sum is negative
//! the mode grows at σ = √(−λ p/ρ)/Δx, i.e. N √(−λ (H − y)/H) per √(H/g): fastest at the
//! bottom, ∝ N, independent of dt and the walls, damped by the artificial viscosity — every
//! property the measurements had shown. Least stiffness λ = ρ Δx² tᵀD t / p (t ⊥ g) over k:
//!
//! | kernel | h/Δx: λ (k Δx/π at the minimum) |
//! |---|---|
//! | quintic | 1.0: −9.8e-3 (0, 1) · 1.1: −1.8e-2 · 1.19: −5.4e-4 · **1.20–1.31: ≥ 0** · 1.32: −2.7e-4 · 1.5: −8.0e-3 |
//! | Wendland C2 | 1.3: −6.2e-2 · 1.7: −2.8e-2 · 2.0: ≥ 0 · 2.1: −8.2e-3 · 2.4: −5.6e-4 |
//! | Wendland C4 | < 0 at every ratio tried, 1.2–3.0 |
//!
//! At h = Δx the prediction is 1.5 per √(H/g) undamped at the bottom for N = 15 (1.1 for the
//! k Δx ≈ 0.4 π mode that appears); measured with α = 0.2 the energy decays to 1.7e-5 J by
//! t = 6 √(H/g), then grows +0.24 per √(H/g) (fixed particles +0.34; N = 30: ≈ 1.2, to 1e-2 J
//! by t = 13), and the growing mode is exactly this one: horizontal velocities in the bottom
//! five rows, changing sign every two to three rows, smooth in x (max |v| 5.6e-3 m/s at
//! t = 28). Quintic at h = 1.25 Δx is the middle of its stable band (Wendland C2's, of
//! 1.2–2.5 in steps of 0.1, is 2.0 alone), chosen from the analysis above, not from the runs.
//!
//! **Density diffusion is off.** With the bulk stable, the hydrostatic δ-SPH term (δ = 0.1,
//! the earlier default, added against the h = Δx rearrangement) holds the energy on a plateau
//! near 1.5e-4 J instead of letting it decay, and from t ≈ 15–25 √(H/g) a slower mode grows in
//! the second row below the free surface, starting next to the walls (vertical velocities
//! alternating particle by particle along x; the lattice sum above, cut at the free surface,
//! is negative for that row at every h/Δx tried, 1.0–1.3, but its pressure is a tenth of the
//! bottom's); with fixed wall particles at h = 1.25 Δx it fails the bound. Without diffusion,
//! as PySPH runs the hydrostatic tank of Adami, Hu & Adams (2012)
//! (`pysph/examples/hydrostatic_tank.py`: continuity density, artificial viscosity, no
//! density diffusion), the energy decays by three to four decades from its start-up peak over
//! 20 √(H/g), at the price of a noisier pressure (1.09 % instead of 0.72 % with fixed
//! particles, within the 2 %). That surface-row mode is still there: at h = 1.3 Δx with fixed
//! particles it grows again after t ≈ 24 √(H/g) (from 4.7e-7 J); at h = 1.25 Δx no growth was
//! seen to t = 40 √(H/g) with either wall. Measured with `StillWater::run_single` (second-half
//! ln E rate per √(H/g) ± its standard error; Adami walls / fixed wall particles; α = 0.2,
//! c0 = 10 √(gH), 20 √(H/g) unless said):
//!
//! | scheme | N | Adami rate | fixed rate | max speed / √(gH) | worst pressure L2 |
//! |---|---|---|---|---|---|
//! | quintic h = Δx, δ = 0.1 (before) | 15 | +0.238 ± 0.010 | +0.337 ± 0.018 | 8.4e-4 / 8.4e-4 | 0.51 / 0.75 % |
//! | quintic h = Δx, δ = 0.1 | 30 | +0.14 ± 0.05 (already grown to 1e-2 J) | not run | 4.1e-3 / – | 0.56 % / – |
//! | quintic h = Δx, δ = 0 | 15 | +0.259 ± 0.023 | +0.148 ± 0.107 | 1.1e-3 / 9.9e-4 | 0.54 / 1.03 % |
//! | quintic 1.2 Δx, δ = 0.1, 30 √(H/g) | 15 | +0.119 ± 0.005 | +0.074 ± 0.002 | 2.9e-3 / 1.3e-3 | 0.71 / 0.87 % |
//! | quintic 1.25 Δx, δ = 0.1 | 15 | −0.036 ± 0.006 | **+0.0061 ± 0.0015** | 3.5e-3 / 1.4e-3 | 0.62 / 0.72 % |
//! | quintic 1.25 Δx, δ = 0.1 | 30 | −0.057 ± 0.014 | +0.0039 ± 0.0024 | 1.2e-3 / 7.8e-4 | 0.68 / 0.61 % |
//! | quintic 1.3 Δx, δ = 0.1 | 15 | −0.053 ± 0.002 | −0.0105 ± 0.0005 | 4.1e-3 / 1.5e-3 | 0.54 / 0.58 % |
//! | quintic 1.3 Δx, δ = 0.1, fit over 20–40 | 15 | +0.069 ± 0.005 | +0.055 ± 0.003 | 4.1e-3 / 1.8e-3 | 0.54 / 0.58 % |
//! | quintic 1.2 Δx, δ = 0 | 15 | −0.24 ± 0.06 | −0.44 ± 0.09 | 3.1e-3 / 1.4e-3 | 0.76 / 1.28 % |
//! | **quintic 1.25 Δx, δ = 0 (gated)** | 15 | **−0.235 ± 0.057** | **−0.397 ± 0.085** | 3.7e-3 / 1.4e-3 | 0.75 / 1.09 % |
//! | quintic 1.25 Δx, δ = 0 | 20 | −0.22 ± 0.07 | −0.34 ± 0.15 | 2.5e-3 / 1.0e-3 | 0.69 / 1.00 % |
//! | **quintic 1.25 Δx, δ = 0** | 30 | **−0.066 ± 0.124** | **−0.267 ± 0.244** | 1.3e-3 / 7.3e-4 | 0.71 / 0.77 % |
//! | quintic 1.25 Δx, δ = 0, 30 √(H/g), fit over 15–30 | 30 | −0.231 ± 0.041 | −0.178 ± 0.107 | 1.3e-3 / 7.3e-4 | 0.71 / 0.77 % |
//! | quintic 1.25 Δx, δ = 0, fit over 20–40 | 15 | −0.125 ± 0.005 | −0.109 ± 0.006 | 3.7e-3 / 1.4e-3 | 0.75 / 1.09 % |
//! | quintic 1.3 Δx, δ = 0 | 15 | −0.22 ± 0.04 | −0.26 ± 0.04 | 4.4e-3 / 1.5e-3 | 0.70 / 0.90 % |
//! | quintic 1.3 Δx, δ = 0, fit over 20–40 | 15 | −0.092 ± 0.003 | +0.070 ± 0.006 (4.7e-7 J at t = 24 → 1.8e-6 J) | 4.4e-3 / 1.5e-3 | 0.70 / 0.90 % |
//!
//! Rejected on the way (N = 15): density by summation (h = Δx) loses density at the free
//! surface, 13 J at t = 1 and 47 % pressure error; the pressure force relative to the own
//! pressure, −Σⱼ mⱼ (pⱼ − pᵢ)/(ρᵢρⱼ) ∇ᵢWᵢⱼ (Abel 2011), which has no pressure-times-lattice
//! term at all, blows up at the free surface within 0.15 s (ρ/ρ0 < 0.5 in the top row) at
//! h = Δx and 1.3 Δx, both walls; Tait clipped at p ≥ 0 (h = 1.3 Δx, δ = 0.1) makes fixed walls
//! grow +0.131 ± 0.004. Adami's pressure form (V_i² + V_j²) p̃ᵢⱼ equals ours in a uniform
//! pressure field, so it has the same lattice term. A damped relaxation pre-run
//! (`relaxation_time_units`, `relaxation_damping_rate`) met the bound at h = Δx only for some
//! damping rates (measured before this change: ζ = 0.05 fails, 0.2 passes); it stays a
//! parameter, off by default.

use sph_core::boundary::WallTreatment;
use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::kernel::Kernel;
use sph_core::lattice::{cubic_lattice, hexagonal_lattice};
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Stepper;
use sph_core::terms::{ArtificialViscosity, DensityDiffusion, HydrostaticDensityDiffusion};
use sph_core::{ConfigError, ParticleKind, Particles, StepError, Vector};
use sph_verify::analytic::Hydrostatic;
use sph_verify::norms::ErrorNorms;

use super::{RunParts, fluid_kinetic_energy, fluid_max_speed, push_tank_walls, wall_layers};
use crate::run::{CaseRun, CheckResult, LoopResult, Outcome, ProfileRow, run_through_samples};
use crate::scheme::{Scheme, SmoothingRatio};
use crate::summary::PreRunSummary;
use crate::term_sets::FlowTermChoice;
use crate::term_sets::FlowTerms;

/// The still-water tank. `Default`: a 1 m column in a 2 m wide tank of water, c0 = 10 √(gH),
/// artificial viscosity α = 0.2 and no density diffusion, started from the square lattice (the
/// module doc has the measurements; run it with [`StillWater::scheme`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct StillWater {
    /// Water column height H, m (the tank is 2H wide).
    pub water_height: f64,
    /// Gravitational acceleration g, m/s².
    pub gravity: f64,
    /// Reference density ρ0, kg/m³.
    pub density: f64,
    /// Tait sound speed c0 as a multiple of √(gH) (10: Mach ≈ 0.1 for the free-fall speed).
    pub sound_speed_factor: f64,
    /// End time in units of √(H/g).
    pub end_time_units: f64,
    /// Settling time excluded from the spurious-speed bound, in units of √(H/g).
    pub settling_time_units: f64,
    /// Monaghan artificial viscosity α (ε = 0.01).
    pub artificial_viscosity: f64,
    /// δ of the density diffusion (0, the default: none, continuity density only; at 0.1 the
    /// hydrostatic form holds the energy on a plateau and feeds a free-surface mode, see the
    /// module doc).
    pub density_diffusion: f64,
    /// True: the hydrostatically consistent form of Fourtakas et al. (2019); false: plain
    /// Molteni–Colagrossi, which drifts from the hydrostatic pressure (7 % at δ = 0.1).
    pub hydrostatic_density_diffusion: bool,
    /// Clip negative pressure to zero (Tait with a floor), as the tank-drainage case does.
    pub clip_negative_pressure: bool,
    /// Start the fluid on a hexagonal lattice (same area per particle) instead of a square one.
    pub hexagonal_start: bool,
    /// Rows below the free surface excluded from the pressure check.
    pub excluded_surface_layers: usize,
    /// Length of the damped relaxation pre-run, in units of √(H/g) (0: the measured run starts
    /// from the lattice). The pre-run is the same physics, with the fluid velocities damped
    /// after every step; the measured run then starts at t = 0 from its positions and
    /// densities, at rest, undamped.
    pub relaxation_time_units: f64,
    /// Damping rate ζ of the relaxation pre-run, per √(H/g): after every step of length dt the
    /// fluid velocities are multiplied by exp(−ζ dt) (the exact solution of dv/dt = −ζ v, so
    /// stable for any ζ dt).
    pub relaxation_damping_rate: f64,
}

impl Default for StillWater {
    fn default() -> Self {
        Self {
            water_height: 1.0,
            gravity: 9.81,
            density: 1000.0,
            sound_speed_factor: 10.0,
            end_time_units: 20.0,
            settling_time_units: 1.0,
            artificial_viscosity: 0.2,
            density_diffusion: 0.0,
            hydrostatic_density_diffusion: true,
            excluded_surface_layers: 3,
            clip_negative_pressure: false,
            hexagonal_start: false,
            relaxation_time_units: 0.0,
            relaxation_damping_rate: 0.2,
        }
    }
}

impl StillWater {
    /// The gated scheme: [`Scheme::adami`] with the quintic spline at h = 1.25 Δx, the middle of
    /// the band h/Δx ∈ [1.20, 1.31] where the square lattice is stable under compression
    /// ([`square_lattice_transverse_stiffness`] ≥ 0 for every k); at h = Δx it is not, and the
    /// column's energy grows (module doc).
    pub fn scheme() -> Scheme {
        Scheme {
            name: "adami-quintic-1.25".into(),
            smoothing_ratio: SmoothingRatio::Fixed(1.25),
            ..Scheme::adami()
        }
    }

    /// √(H/g), s.
    pub fn time_unit(&self) -> f64 {
        (self.water_height / self.gravity).sqrt()
    }

    /// √(gH), m/s.
    pub fn speed_unit(&self) -> f64 {
        (self.gravity * self.water_height).sqrt()
    }

    /// Rejects set-ups that cannot run.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        for (name, value) in [
            ("water_height", self.water_height),
            ("gravity", self.gravity),
            ("density", self.density),
            ("sound_speed_factor", self.sound_speed_factor),
            ("end_time_units", self.end_time_units),
        ] {
            ConfigError::require_positive(name, value, "give a positive value in SI units")?;
        }
        ConfigError::require_in_range(
            "settling_time_units",
            self.settling_time_units,
            0.0,
            self.end_time_units,
            "settle for less than the whole run",
        )?;
        ConfigError::require_non_negative(
            "artificial_viscosity",
            self.artificial_viscosity,
            "α ≥ 0",
        )?;
        ConfigError::require_non_negative("density_diffusion", self.density_diffusion, "δ ≥ 0")?;
        ConfigError::require_non_negative(
            "relaxation_time_units",
            self.relaxation_time_units,
            "relax for ≥ 0 √(H/g) (0: no relaxation)",
        )?;
        ConfigError::require_non_negative(
            "relaxation_damping_rate",
            self.relaxation_damping_rate,
            "ζ ≥ 0 per √(H/g)",
        )?;
        if resolution < 2 * self.excluded_surface_layers + 2 {
            return Err(ConfigError::new(
                "resolution",
                resolution,
                format!("≥ {} rows", 2 * self.excluded_surface_layers + 2),
                "raise the resolution (particles across H)",
            ));
        }
        Ok(())
    }

    /// Runs the tank with the scheme's wall treatment (its outcome, profiles and checks) and
    /// again with the other treatment; the scalars of both are reported, prefixed by the
    /// treatment's name (`adami.max_spurious_speed`, `fixed-particles.…`).
    pub fn run(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        let mut primary = self.run_single(resolution, scheme)?;
        let other_treatment = match scheme.wall_treatment {
            WallTreatment::Adami => WallTreatment::FixedParticles,
            WallTreatment::FixedParticles => WallTreatment::Adami,
        };
        let other = self.run_single(
            resolution,
            &Scheme {
                wall_treatment: other_treatment,
                ..scheme.clone()
            },
        )?;
        let mut scalars = Vec::new();
        for (run, treatment) in [(&primary, scheme.wall_treatment), (&other, other_treatment)] {
            for (name, value) in &run.scalars {
                scalars.push((format!("{}.{name}", treatment.name()), *value));
            }
        }
        primary.scalars.extend(scalars);
        Ok(primary)
    }

    /// Runs the tank once with `scheme` as it is; `resolution` particles across H.
    pub fn run_single(&self, resolution: usize, scheme: &Scheme) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        let spacing = self.water_height / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * spacing;
        StillWaterRunner {
            case: self,
            resolution,
            scheme,
        }
        .run(smoothing_length)
    }
}

struct StillWaterRunner<'a> {
    case: &'a StillWater,
    resolution: usize,
    scheme: &'a Scheme,
}

impl StillWaterRunner<'_> {
    fn run(self, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let viscosity = ArtificialViscosity {
            alpha: self.case.artificial_viscosity,
            epsilon: 0.01,
        };
        let sound_speed = self.case.sound_speed_factor * self.case.speed_unit();
        let diffusing = self.case.density_diffusion > 0.0;
        let plain =
            (diffusing && !self.case.hydrostatic_density_diffusion).then_some(DensityDiffusion {
                delta: self.case.density_diffusion,
                sound_speed,
            });
        let hydrostatic = (diffusing && self.case.hydrostatic_density_diffusion).then_some(
            HydrostaticDensityDiffusion {
                delta: self.case.density_diffusion,
                sound_speed,
                gravity: Vector::<2>::new(0.0, -self.case.gravity),
            },
        );
        let continuity = self.scheme.density_method == DensityMethod::Continuity;
        let terms = FlowTermChoice {
            continuity,
            artificial_viscosity: Some(viscosity),
            density_diffusion: plain.filter(|_| continuity),
            hydrostatic_density_diffusion: hydrostatic.filter(|_| continuity),
            ..FlowTermChoice::default()
        };
        self.run_with(terms.terms(), smoothing_length)
    }

    fn run_with(self, terms: FlowTerms<2>, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let height = case.water_height;
        let width = 2.0 * height;
        let spacing = height / self.resolution as f64;
        let layers = wall_layers(
            self.scheme.kernel.support_factor() * smoothing_length,
            spacing,
        );
        let wall_depth = layers as f64 * spacing;
        let wall_height = 1.25 * height;
        let sound_speed = case.sound_speed_factor * case.speed_unit();
        let tait = Tait {
            reference_density: case.density,
            sound_speed,
        };
        let hydrostatic = Hydrostatic {
            density: case.density,
            gravity: case.gravity,
            surface_height: height,
        };
        // Hydrostatic start with each particle's volume m/ρ equal to its lattice cell Δx²:
        // with m = ρ0 Δx² instead, the compressed lower rows claim less volume than their
        // spacing gives them.
        let mut particles = Particles::<2>::new();
        let (fluid_positions, volume) = if case.hexagonal_start {
            let lattice = hexagonal_lattice(
                Vector::<2>::zeros(),
                Vector::<2>::new(width, height),
                spacing,
                false,
            );
            (lattice.points, lattice.area_per_point)
        } else {
            (
                cubic_lattice(
                    Vector::<2>::zeros(),
                    Vector::<2>::new(width, height),
                    spacing,
                ),
                spacing * spacing,
            )
        };
        for position in fluid_positions {
            let density = tait.density_from_pressure(hydrostatic.pressure(position[1]));
            particles.push(
                position,
                Vector::<2>::zeros(),
                density,
                density * volume,
                ParticleKind::Fluid,
            );
        }
        // Fixed wall particles keep their own density: start them hydrostatic too.
        let wall_start = particles.len();
        let wall_density = |position: Vector<2>| {
            tait.density_from_pressure(hydrostatic.pressure(position[1].max(0.0)))
        };
        push_tank_walls(
            &mut particles,
            width,
            wall_height,
            spacing,
            layers,
            1.0,
            wall_density,
        );
        // The walls are on the square lattice, whatever the fluid's start.
        let wall_volume = spacing * spacing;
        for k in wall_start..particles.len() {
            particles.mass[k] = particles.density[k] * wall_volume;
        }
        let domain = Domain {
            lower: Vector::<2>::from_element(-wall_depth),
            upper: Vector::<2>::new(
                width + wall_depth,
                wall_height + 2.0 * (self.scheme.kernel.support_factor() * smoothing_length),
            ),
            periodic: [false, false],
        };
        let settings = ModelSettings {
            equation_of_state: if case.clip_negative_pressure {
                EquationOfState::TaitNonNegative(tait)
            } else {
                EquationOfState::Tait(tait)
            },
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::new(0.0, -case.gravity),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: 1.0,
            density_floor: None,
        };
        let time_unit = case.time_unit();
        let build_simulation = |particles: Particles<2>| -> Result<_, ConfigError> {
            let mut simulation = scheme
                .adaptive_setup(smoothing_length, terms, settings, domain, particles)
                .build()?;
            // Through a wall: past the first row of wall particles.
            simulation.checks_mut().containment = Some((
                Vector::<2>::from_element(-0.5 * spacing),
                Vector::<2>::new(width + 0.5 * spacing, f64::INFINITY),
            ));
            Ok(simulation)
        };
        // The relaxation pre-run: its own simulation (own clock and integrator state), so
        // nothing of the damping reaches the measured run but the positions and densities.
        let relaxation = if case.relaxation_time_units > 0.0 {
            let mut relaxing = build_simulation(particles)?;
            let outcome = relax(
                relaxing.as_mut(),
                case.relaxation_time_units * time_unit,
                case.relaxation_damping_rate / time_unit,
            );
            let relaxation_steps = relaxing.steps();
            let mut relaxed = relaxing.particles().clone();
            let residual_energy = fluid_kinetic_energy(&relaxed);
            for (velocity, kind) in relaxed.velocity.iter_mut().zip(&relaxed.kind) {
                if *kind == ParticleKind::Fluid {
                    *velocity = Vector::<2>::zeros();
                }
            }
            particles = relaxed;
            Some((outcome, relaxation_steps, residual_energy))
        } else {
            None
        };
        // Largest distance of a fluid particle from its nearest lattice site (cell centres at
        // (k + ½) Δx): how far the start is from the square lattice.
        let max_lattice_offset = particles
            .position
            .iter()
            .zip(&particles.kind)
            .filter(|(_, kind)| **kind == ParticleKind::Fluid)
            .map(|(position, _)| {
                position
                    .map(|x| {
                        let cells = x / spacing - 0.5;
                        (cells - cells.round()) * spacing
                    })
                    .norm()
            })
            .fold(0.0, f64::max);
        let fluid_particles = particles.fluid_count();
        let wall_particles = particles.wall_count();
        let mut simulation = build_simulation(particles)?;
        let neighbours = simulation.mean_neighbour_count();
        let (time_step, time_step_limit) = simulation.proposed_step();
        let summary = PreRunSummary {
            case: "still-water".into(),
            reynolds: 0.0,
            mach: case.speed_unit() / sound_speed,
            froude: Some(0.0),
            diffusion_time: None,
            fluid_particles,
            wall_particles,
            neighbours_per_particle: neighbours,
            time_step,
            time_step_limit,
            remarks: vec![
                format!(
                    "at rest for {} √(H/g) = {:.3} s; Mach of √(gH) = {:.3}",
                    case.end_time_units,
                    case.end_time_units * case.time_unit(),
                    case.speed_unit() / sound_speed
                ),
                if case.relaxation_time_units > 0.0 {
                    format!(
                        "started from a damped relaxation of {} √(H/g) (ζ = {} per √(H/g)), at rest",
                        case.relaxation_time_units, case.relaxation_damping_rate
                    )
                } else {
                    "started from the square lattice (no relaxation)".to_string()
                },
            ],
        };

        let settling_time = case.settling_time_units * time_unit;
        let half_time = 0.5 * case.end_time_units * time_unit;
        let samples = case.end_time_units.round().max(1.0) as usize;
        let times: Vec<f64> = (1..=samples)
            .map(|k| k as f64 * case.end_time_units * time_unit / samples as f64)
            .collect();
        let mut max_speed_after_settling: f64 = 0.0;
        let mut max_energy_first_half: f64 = 0.0;
        let mut max_energy_second_half: f64 = 0.0;
        let mut max_energy: f64 = 0.0;
        let mut profiles = Vec::new();
        let mut checks = Vec::new();
        let mut worst_pressure_error: f64 = 0.0;
        let surface_cut = height - case.excluded_surface_layers as f64 * spacing;
        let relaxation_failure = relaxation
            .as_ref()
            .and_then(|(outcome, _, _)| outcome.clone().err());
        let result = if let Some(error) = relaxation_failure {
            LoopResult {
                steps: 0,
                wall_seconds: 0.0,
                particle_steps: 0.0,
                outcome: Outcome::Failed(error),
            }
        } else {
            run_through_samples(
                simulation.as_mut(),
                &times,
                |simulation| {
                    let time = simulation.time();
                    let energy = fluid_kinetic_energy(simulation.particles());
                    max_energy = max_energy.max(energy);
                    if time >= settling_time {
                        max_speed_after_settling =
                            max_speed_after_settling.max(fluid_max_speed(simulation.particles()));
                        if time <= half_time {
                            max_energy_first_half = max_energy_first_half.max(energy);
                        } else {
                            max_energy_second_half = max_energy_second_half.max(energy);
                        }
                    }
                },
                |simulation, k| {
                    let time = times[k];
                    let particles = simulation.particles();
                    let eos = settings.equation_of_state;
                    let mut values = Vec::new();
                    let mut references = Vec::new();
                    for i in 0..particles.len() {
                        let y = particles.position[i][1];
                        if particles.kind[i] != ParticleKind::Fluid || y >= surface_cut {
                            continue;
                        }
                        let pressure = eos.pressure(particles.density[i], 0.0);
                        let exact = hydrostatic.pressure(y);
                        values.push(pressure);
                        references.push(exact);
                        if k + 1 == times.len() {
                            profiles.push(ProfileRow {
                                observable: "pressure".into(),
                                time,
                                coordinate: Some(y),
                                value: pressure,
                                reference: Some(exact),
                            });
                        }
                    }
                    if let Ok(norms) = ErrorNorms::compute(&values, &references) {
                        if time >= settling_time {
                            worst_pressure_error = worst_pressure_error.max(norms.relative_l2);
                        }
                        checks.push(CheckResult {
                            name: "pressure".into(),
                            time,
                            error: norms.into(),
                        });
                    }
                    profiles.push(ProfileRow {
                        observable: "kinetic_energy".into(),
                        time,
                        coordinate: None,
                        value: fluid_kinetic_energy(particles),
                        reference: Some(0.0),
                    });
                },
            )
        };
        // e-folding rate of the sampled kinetic energy over the second half, per √(H/g):
        // the least-squares slope of ln E against t/√(H/g).
        let series: Vec<(f64, f64)> = profiles
            .iter()
            .filter(|row| row.observable == "kinetic_energy" && row.time > half_time)
            .map(|row| (row.time / time_unit, row.value.max(f64::MIN_POSITIVE).ln()))
            .collect();
        let growth_rate_per_time_unit = least_squares_slope(&series);
        let growth_rate_standard_error = least_squares_slope_standard_error(&series);
        let final_energy = fluid_kinetic_energy(simulation.particles());
        let minimum_energy = profiles
            .iter()
            .filter(|row| row.observable == "kinetic_energy" && row.time >= settling_time)
            .map(|row| row.value)
            .fold(f64::INFINITY, f64::min);
        let potential_scale = case.density * case.gravity * height * height * width;
        let final_pressure_error = checks
            .last()
            .map_or(f64::NAN, |check| check.error.relative_l2);
        let scalars = vec![
            (
                "max_spurious_speed_over_sqrt_gh".to_string(),
                max_speed_after_settling / case.speed_unit(),
            ),
            (
                "final_spurious_speed_over_sqrt_gh".to_string(),
                fluid_max_speed(simulation.particles()) / case.speed_unit(),
            ),
            (
                "worst_pressure_relative_l2".to_string(),
                worst_pressure_error,
            ),
            (
                "final_pressure_relative_l2".to_string(),
                final_pressure_error,
            ),
            (
                "max_kinetic_energy_over_potential_scale".to_string(),
                max_energy / potential_scale,
            ),
            (
                "kinetic_energy_growth_second_half_over_first".to_string(),
                max_energy_second_half / max_energy_first_half.max(f64::MIN_POSITIVE),
            ),
            (
                "kinetic_energy_final_over_minimum_after_settling".to_string(),
                final_energy / minimum_energy.max(f64::MIN_POSITIVE),
            ),
            (
                "kinetic_energy_growth_rate_second_half".to_string(),
                growth_rate_per_time_unit,
            ),
            (
                "kinetic_energy_growth_rate_second_half_standard_error".to_string(),
                growth_rate_standard_error,
            ),
            (
                "relaxation_time_units".to_string(),
                case.relaxation_time_units,
            ),
            (
                "relaxation_damping_rate".to_string(),
                case.relaxation_damping_rate,
            ),
            (
                "relaxation_steps".to_string(),
                relaxation
                    .as_ref()
                    .map_or(0.0, |(_, steps, _)| *steps as f64),
            ),
            (
                "relaxation_residual_kinetic_energy_over_potential_scale".to_string(),
                relaxation
                    .as_ref()
                    .map_or(0.0, |(_, _, energy)| energy / potential_scale),
            ),
            (
                "start_max_lattice_offset_over_spacing".to_string(),
                max_lattice_offset / spacing,
            ),
            (
                "completed".to_string(),
                if result.outcome.is_completed() {
                    1.0
                } else {
                    0.0
                },
            ),
        ];
        let parts = RunParts {
            case: "still-water".into(),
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

/// The damped relaxation pre-run: advances `simulation` to `duration` s, multiplying the fluid
/// velocities by exp(−`damping_rate` dt) after every step of length dt.
fn relax(
    simulation: &mut dyn Stepper<2>,
    duration: f64,
    damping_rate: f64,
) -> Result<(), StepError> {
    while duration - simulation.time() > 1e-12 * duration {
        let report = simulation.step_until(duration)?;
        let factor = (-damping_rate * report.dt).exp();
        let particles = simulation.particles_mut();
        for (velocity, kind) in particles.velocity.iter_mut().zip(&particles.kind) {
            if *kind == ParticleKind::Fluid {
                *velocity *= factor;
            }
        }
    }
    Ok(())
}

/// Transverse stiffness λ of the square lattice of `spacing` Δx under a uniform pressure p,
/// for the displacement wave u e^{ik·x} of wavevector `wavevector` (a linear analysis like
/// Dehnen & Aly's 2012, here in 2D): λ = Δx⁴ tᵀ G t with G = Σⱼ 2 H(rⱼ)(1 − cos k·rⱼ), H the
/// kernel's Hessian, the sum over the lattice within the support, and t the unit vector
/// perpendicular to the acoustic direction g = Σⱼ ∇W(rⱼ) sin k·rⱼ (the only direction whose
/// density change c² restores; for g = 0, the lesser eigenvalue of G). The symmetric pressure
/// force gives that mode ü = −λ (p/ρ) u/Δx²: λ < 0 grows at √(−λ p/ρ)/Δx. The lattice sum
/// vanishes in the continuum, so its sign is set by the kernel and h/Δx alone.
pub fn square_lattice_transverse_stiffness<K: Kernel<2>>(
    kernel: &K,
    spacing: f64,
    wavevector: Vector<2>,
) -> f64 {
    let support = kernel.support_radius();
    let reach = (support / spacing).ceil() as i64;
    let step = 1e-6 * spacing;
    let mut stiffness = nalgebra::Matrix2::<f64>::zeros();
    let mut acoustic = Vector::<2>::zeros();
    for a in -reach..=reach {
        for b in -reach..=reach {
            let offset = Vector::<2>::new(a as f64, b as f64) * spacing;
            let distance = offset.norm();
            if (a, b) == (0, 0) || distance >= support {
                continue;
            }
            // ∂²W/∂xₐ∂x_b = F δₐ_b + xₐ x_b F'(r)/r with F = W'(r)/r.
            let factor = kernel.gradient_factor(distance);
            let factor_slope = (kernel.gradient_factor(distance + step)
                - kernel.gradient_factor(distance - step))
                / (2.0 * step);
            let hessian = nalgebra::Matrix2::<f64>::identity() * factor
                + offset * offset.transpose() * (factor_slope / distance);
            let phase = wavevector.dot(&offset);
            stiffness += hessian * (2.0 * (1.0 - phase.cos()));
            acoustic += offset * (factor * phase.sin());
        }
    }
    let scale = spacing.powi(4);
    if acoustic.norm() <= 1e-12 * (acoustic.norm() + stiffness.norm() * spacing) {
        return scale * stiffness.symmetric_eigenvalues().min();
    }
    let transverse = Vector::<2>::new(-acoustic[1], acoustic[0]).normalize();
    scale * transverse.dot(&(stiffness * transverse))
}

/// The least [`square_lattice_transverse_stiffness`] over the quarter Brillouin zone
/// k ∈ (0, π/Δx]², sampled `samples` × `samples`, and the k where it is least.
pub fn least_square_lattice_transverse_stiffness<K: Kernel<2>>(
    kernel: &K,
    spacing: f64,
    samples: usize,
) -> (f64, Vector<2>) {
    let mut least = (f64::INFINITY, Vector::<2>::zeros());
    for a in 0..=samples {
        for b in 0..=samples {
            if (a, b) == (0, 0) {
                continue;
            }
            let wavevector = Vector::<2>::new(a as f64, b as f64)
                * (std::f64::consts::PI / (samples as f64 * spacing));
            let stiffness = square_lattice_transverse_stiffness(kernel, spacing, wavevector);
            if stiffness < least.0 {
                least = (stiffness, wavevector);
            }
        }
    }
    least
}

/// Standard error of the least-squares slope through `points`, √(Σ residual² / ((n − 2) Σ
/// (x − x̄)²)) (NaN for fewer than three): the noise of the fitted growth rate.
pub(crate) fn least_squares_slope_standard_error(points: &[(f64, f64)]) -> f64 {
    if points.len() < 3 {
        return f64::NAN;
    }
    let count = points.len() as f64;
    let slope = least_squares_slope(points);
    let mean_x = points.iter().map(|p| p.0).sum::<f64>() / count;
    let mean_y = points.iter().map(|p| p.1).sum::<f64>() / count;
    let residual: f64 = points
        .iter()
        .map(|p| (p.1 - mean_y - slope * (p.0 - mean_x)).powi(2))
        .sum();
    let variance: f64 = points.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    (residual / ((count - 2.0) * variance)).sqrt()
}

/// Slope of the least-squares line through `points` (NaN for fewer than two).
pub(crate) fn least_squares_slope(points: &[(f64, f64)]) -> f64 {
    let count = points.len() as f64;
    if points.len() < 2 {
        return f64::NAN;
    }
    let mean_x = points.iter().map(|p| p.0).sum::<f64>() / count;
    let mean_y = points.iter().map(|p| p.1).sum::<f64>() / count;
    let covariance: f64 = points.iter().map(|p| (p.0 - mean_x) * (p.1 - mean_y)).sum();
    let variance: f64 = points.iter().map(|p| (p.0 - mean_x).powi(2)).sum();
    covariance / variance
}
