//! Dam break: a water column a wide and 2a high collapses in a tank; the surge front
//! against the experiments of Martin & Moyce (1952) and Koshizuka & Oka (1996), in their
//! variables Z/a against T = t √(2g/a) (= n t √(g/a) with n² = 2).
//!
//! The data ship in `scenes/data/dam-break-surge-front.csv` with their sources. The front is
//! read as the experiments read it, the leading edge of the water tongue on the floor
//! ([`FrontDefinition::FloorTongue`]); points are compared while the experimental front is
//! short of the far wall (Z < tank length − 0.2 a), i.e. up to T ≈ 3.
//!
//! Measured before the density floor below became the default (`Scheme::adami()`, otherwise
//! defaults, `RAYON_NUM_THREADS=1`; the floor adds about one point), worst relative error of Z
//! over the data range, Martin & Moyce 1.125 in / 2.25 in / Koshizuka & Oka:
//!
//! - N = 20: +16.5 % / +14.5 % / +15.2 % (worst at T = 1.21, 1.22, 2.72); N = 40: +19.1 % /
//!   +17.1 % / +17.2 %. The simulation leads at every point but the first of Koshizuka & Oka
//!   (T = 0.38, −2.8 %), and refining makes the lead larger, not smaller.
//! - The front definition is not the cause: the floor-tongue and the rightmost-particle fronts
//!   are the same to the last digit until the tongue reaches the far wall (N = 20 and 40).
//! - Mach: at fixed artificial viscosity (α c0 fixed) c0 = 10, 20, 40 √(4ga) give +16.5, +16.0,
//!   +15.8 % (Martin & Moyce 1.125 in); at fixed α = 0.05 the lead falls to +13.7 % (c0 = 20)
//!   and +11.1 % (c0 = 40) only because Monaghan's viscosity grows with c0. α = 0.02, 0.05,
//!   0.1, 0.2 give +18.1, +16.5, +14.3, +11.7 %: the lead shrinks only with numerical
//!   viscosity (α = 0.05 is already ≈ 10³ times water's ν), which is not a physical fix.
//!   δ = 0 instead of 0.1: +16.2 %. Fixed wall particles: +9.5 / +10.3 / +16.0 % at N = 20,
//!   +14.4 / +12.8 / +18.7 % at N = 40.
//! - h/Δx, quintic, inside the band where the still-water analysis finds the square lattice
//!   stable ([`super::still_water::square_lattice_transverse_stiffness`], 1.20–1.31; chosen
//!   by that analysis, not by this case): N = 20 at h = 1.2 / 1.25 / 1.3 Δx +14.2 / +12.2 /
//!   +13.4 %, +13.8 / +11.9 / +13.5 %, +13.5 / +11.6 / +12.9 %; N = 40 at 1.25 Δx +17.5 /
//!   +15.5 / +14.2 %. Two to three points below h = Δx, the same growth with refinement, not
//!   the 10 %. None of these runs reaches T = 6: a fluid particle's density falls to the check's
//!   0.5 ρ0 at T = 3.8 (1.2), 5.1 (1.25, N = 20 and 40), 3.9 (1.3), 3.3 (1.25 with δ = 0),
//!   after the data range (the same points are compared), so the case keeps h = Δx.
//! - Why the density falls (`examples/dam_break_density_probe.rs`, which traces the particle
//!   that fails): not the density diffusion and not a blow-up. At N = 20, h = 1.25 Δx it is
//!   particle 299, from the column's face, riding the tongue tip (ρ = 1.000 ρ0, 22–25 fluid
//!   neighbours up to T = 3.2); at the far wall it is thrown up the run-up jet (y = 0.37 a →
//!   2.6 a, 18 → 2 fluid neighbours) and its density falls from 1.00 to 0.50 ρ0 between
//!   T = 3.3 and 5.1. Integrated over the run, continuity gives −0.520 of that, the diffusion
//!   +0.014 (its hydrostatic correction −0.024). With δ = 0 it is particle 79 (the column's
//!   foot), 0.98 → 0.50 ρ0 in ΔT ≈ 0.3 up the wall jet at 4 √(ga), 2 fluid neighbours.
//!   Continuity is exactly ρᵢ(t) = ρᵢ(0) + Σⱼ mⱼ (Wᵢⱼ(t) − Wᵢⱼ(0)) in continuous time: the
//!   traced density stays the kernel sum Σⱼ mⱼ Wᵢⱼ plus a constant (0.65 → 0.21 ρ0 for the
//!   sum, 1.00 → 0.50 ρ0 for ρ), so a particle carried into a one-particle-thick sheet keeps
//!   the kernel's missing neighbours as a density deficit. The clipped Tait equation gives
//!   p = 0 there either way, so nothing resists and nothing breaks; only the check sees it. A
//!   larger h/Δx puts less of the kernel sum on the particle itself (m W(0)/ρ0 = 0.31, 0.20
//!   at h = 1, 1.25 Δx), so the thin sheet's deficit is larger. At h = Δx it is close too:
//!   N = 20 ends with ρ_min = 0.5225 ρ0 (T = 6, particle 219), and N = 40 stops at T = 5.77
//!   (particle 879 at 0.5 ρ0; reached 5.75 of the samples, +19.1 / +17.1 / +17.2 % as
//!   above): the default set-up does not run to T = 6 at N = 40.
//!   (`RAYON_NUM_THREADS=1 cargo run --release -p sph-cases --example
//!   dam_break_density_probe -- N h/Δx δ floor`, here `20 1.25 0.1 0`, `20 1.25 0 0`,
//!   `20 1 0.1 0`, `40 1 0.1 0`.)
//! - The floor ρ ≥ ρ0 ([`DamBreak::free_surface_density_floor`], on by default since these
//!   measurements; `ModelSettings::density_floor`, applied by the integrator after every
//!   density update so that the rates and the checks see it; the same floor as SPHinXsys's
//!   free-surface density summation, ρ = max(Σ mⱼ Wᵢⱼ, ρ0)): every run reaches T = 6 with no
//!   particle through a wall, N = 40 at h = Δx included, but the lead stays. N = 20, h = Δx:
//!   +17.5 / +15.5 / +15.8 %; h = 1.2, 1.25, 1.3 Δx: +15.0 / +13.0 / +14.0 %, +14.6 / +12.6 /
//!   +14.6 %, +14.3 / +12.3 / +13.7 % (+14.6 / +12.6 / +14.3 % with δ = 0 at 1.25); N = 40,
//!   h = Δx: +19.4 / +17.4 / +18.8 %; 1.25 Δx: +18.0 / +16.0 / +17.3 %. About one point more
//!   than without the floor, the same growth with refinement; best-fit delay ΔT = 0.16–0.23.
//!   (The same example with `floor` = 1; the sph-core floor reproduces these: N = 20 +17.46 /
//!   +15.46 / +15.81 %, N = 40 +19.41 / +17.36 / +18.75 %, both to T = 6.)
//! - Over T: Martin & Moyce's front is slow at first (dZ/dT = 0.55 between T = 0.85 and 1.21
//!   against the simulation's 0.9) and catches up later (1.1–1.6 against 1.1–1.3), the
//!   pattern of a gate that takes time to lift. From T = 2 on ([`DamBreak::late_start_units`]) Martin & Moyce
//!   are within +8.1 % (N = 20). Koshizuka & Oka's lead is worst late (+15.2 % at T = 2.72),
//!   where their front is itself 11 % behind Martin & Moyce's (3.00 against 3.37 at T = 2.72):
//!   the two experiments disagree by about the bound there.
//! - A single delay ΔT ≈ 0.2 of the simulation (7.6 ms for a = 1.125 in, 17 ms for
//!   a = 0.146 m) brings all three series within 10 % at N = 20 and 40: reported as
//!   `best_fit_delay_units`, never used by a gate.
//!
//! - A lifted gate needs the experiments' gate speed, and none is published that we found for
//!   Martin & Moyce or Koshizuka & Oka (searched: Lauber & Hager's opening criterion is cited
//!   for other flumes, Lobovsky et al. 2014 measured their own gate). Solvers that compare
//!   with Martin & Moyce shift time instead: Lethe's `dam-break-2d.py` adds 0.175 to the
//!   simulated T (no source given), a VOF interFoam validation (vamseeachanta/digitalmodel
//!   #1260) reports a mean 9.8 % raw lead, 3.0 % mean / 8.1 % max after that shift. So the
//!   scene has no gate, and the delay stays a diagnostic.
//!
//! So the bound (10 % over the data range) is not met; the gates state what holds.

use sph_core::boundary::WallTreatment;
use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::lattice::cubic_lattice;
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::terms::{ArtificialViscosity, HydrostaticDensityDiffusion};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};

use super::{RunParts, push_tank_walls, wall_layers};
use crate::run::{CaseRun, ProfileRow, run_through_samples};
use crate::scheme::Scheme;
use crate::summary::PreRunSummary;
use crate::term_sets::FlowTermChoice;
use crate::term_sets::FlowTerms;

/// The experimental surge-front data (CSV with its sources in the header comments).
pub const SURGE_FRONT_DATA: &str = include_str!("../../../scenes/data/dam-break-surge-front.csv");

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
/// c0 = 10 √(2 g · 2a), α = 0.05, hydrostatic density diffusion δ = 0.1, fluid density floored
/// at ρ0, to T = 6.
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
    /// How the front is read from the particles (the gate uses this one; both are reported).
    pub front_definition: FrontDefinition,
    /// Start, in T, of the sub-range also reported (`late.` scalars): past the gate-release
    /// transient of the experiments.
    pub late_start_units: f64,
    /// Floor the fluid density at ρ0 (default on; off: plain continuity, with which N = 40
    /// stops at T = 5.77 and h > Δx earlier). Applied only with the clipped Tait equation of
    /// Adami walls and continuity density (`ModelSettings::density_floor`). With the clipped
    /// Tait equation (p = 0 for ρ < ρ0) the floor changes no pressure; it removes the memory
    /// of the kernel's missing neighbours: continuity gives ρᵢ(t) = ρᵢ(0) + Σⱼ mⱼ (Wᵢⱼ(t) −
    /// Wᵢⱼ(0)), so a particle carried from the tongue into the one-particle-thick run-up jet on
    /// the far wall loses half its density (measured, `examples/dam_break_density_probe.rs`).
    /// SPHinXsys's free-surface density, ρ = max(Σⱼ mⱼ Wᵢⱼ, ρ0), is the same floor.
    #[serde(default)]
    pub free_surface_density_floor: bool,
}

/// How the surge front Z is read from the particles.
#[derive(Debug, Clone, Copy, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum FrontDefinition {
    /// What the experiments measured: the leading edge of the water tongue on the floor. The
    /// fluid particles of the first two layers (centre below 2Δx) are walked in x from the back
    /// wall; the front is the last one reached without a gap wider than 2Δx, plus Δx/2. A
    /// droplet thrown ahead of the tongue, or a particle off the floor, does not count.
    FloorTongue,
    /// The rightmost fluid particle anywhere, plus Δx/2.
    RightmostParticle,
}

impl FrontDefinition {
    /// Name for the run output.
    pub fn name(self) -> &'static str {
        match self {
            FrontDefinition::FloorTongue => "floor-tongue",
            FrontDefinition::RightmostParticle => "rightmost-particle",
        }
    }

    /// Z (m) of `particles` on a lattice of `spacing`.
    pub fn front(self, particles: &Particles<2>, spacing: f64) -> f64 {
        let fluid = (0..particles.len()).filter(|&k| particles.kind[k] == ParticleKind::Fluid);
        match self {
            FrontDefinition::RightmostParticle => {
                fluid
                    .map(|k| particles.position[k][0])
                    .fold(f64::NEG_INFINITY, f64::max)
                    + 0.5 * spacing
            }
            FrontDefinition::FloorTongue => {
                let mut floor: Vec<f64> = fluid
                    .filter(|&k| particles.position[k][1] < 2.0 * spacing)
                    .map(|k| particles.position[k][0])
                    .collect();
                floor.sort_by(f64::total_cmp);
                let Some(&first) = floor.first() else {
                    return f64::NAN;
                };
                let mut edge = first;
                for &x in &floor[1..] {
                    if x - edge > 2.0 * spacing {
                        break;
                    }
                    edge = x;
                }
                edge + 0.5 * spacing
            }
        }
    }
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
            front_definition: FrontDefinition::FloorTongue,
            late_start_units: 2.0,
            free_surface_density_floor: true,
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
        self.run_observed(resolution, scheme, &mut |_, _| {})
    }

    /// [`DamBreak::run`], showing `observer` the time (s) and the particles after every step
    /// (diagnostics: a particle's density history, `examples/dam_break_density_probe.rs`).
    pub fn run_observed(
        &self,
        resolution: usize,
        scheme: &Scheme,
        observer: &mut dyn FnMut(f64, &Particles<2>),
    ) -> Result<CaseRun, ConfigError> {
        self.validate(resolution)?;
        let spacing = self.column_width / resolution as f64;
        let smoothing_length = scheme.smoothing_ratio.at(resolution) * spacing;
        DamBreakRunner {
            case: self,
            resolution,
            scheme,
            observer,
        }
        .run(smoothing_length)
    }
}

struct DamBreakRunner<'a> {
    case: &'a DamBreak,
    resolution: usize,
    scheme: &'a Scheme,
    observer: &'a mut dyn FnMut(f64, &Particles<2>),
}

impl DamBreakRunner<'_> {
    fn run(self, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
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
        let continuity = self.scheme.density_method == DensityMethod::Continuity;
        let terms = FlowTermChoice {
            continuity,
            artificial_viscosity: Some(viscosity),
            hydrostatic_density_diffusion: diffusion.filter(|_| continuity),
            ..FlowTermChoice::default()
        };
        self.run_with(terms.terms(), smoothing_length)
    }

    fn run_with(self, terms: FlowTerms<2>, smoothing_length: f64) -> Result<CaseRun, ConfigError> {
        let case = self.case;
        let scheme = self.scheme;
        let a = case.column_width;
        let spacing = a / self.resolution as f64;
        let tank_length = case.tank_length_units * a;
        let wall_height = case.wall_height_units * a;
        let layers = wall_layers(
            self.scheme.kernel.support_factor() * smoothing_length,
            spacing,
        );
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
        // As the tank drainage: with Adami walls, walls must not hold films by tension.
        let clipped = scheme.wall_treatment == WallTreatment::Adami;
        let settings = ModelSettings {
            equation_of_state: if clipped {
                EquationOfState::TaitNonNegative(tait)
            } else {
                EquationOfState::Tait(tait)
            },
            density_method: scheme.density_method,
            wall_treatment: scheme.wall_treatment,
            body_force: Vector::<2>::new(0.0, -case.gravity),
            wall_acceleration: Vector::<2>::zeros(),
            heat_capacity: 1.0,
            // The floor changes no pressure only where the equation has no tension.
            density_floor: (case.free_surface_density_floor
                && clipped
                && scheme.density_method == DensityMethod::Continuity)
                .then_some(case.density),
        };
        let floored = settings.density_floor.is_some();
        let fluid_particles = particles.fluid_count();
        let wall_particles = particles.wall_count();
        let mut simulation = scheme
            .adaptive_setup(smoothing_length, terms, settings, domain, particles)
            .build()?;
        let neighbours = simulation.mean_neighbour_count();
        // Through a wall: past the first row of wall particles (the top is open).
        simulation.checks_mut().containment = Some((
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
            remarks: vec![
                format!(
                    "column {a} m × {} m in a {} m tank; T = t √(2g/a), unit {:.4} s",
                    column_height,
                    tank_length,
                    case.time_unit()
                ),
                format!(
                    "front: {}; α = {}, δ = {}, c0 = {} √(4ga); sub-range reported from T = {}",
                    case.front_definition.name(),
                    case.artificial_viscosity,
                    case.density_diffusion,
                    case.sound_speed_factor,
                    case.late_start_units
                ),
                format!(
                    "fluid density floored at ρ0 after every density update: {}",
                    if floored { "yes" } else { "no" }
                ),
            ],
        };

        let time_unit = case.time_unit();
        let samples = (case.end_time_units / case.sample_interval_units).round() as usize;
        let times: Vec<f64> = (1..=samples)
            .map(|k| k as f64 * case.sample_interval_units * time_unit)
            .collect();
        let fronts = |particles: &Particles<2>| {
            [
                FrontDefinition::FloorTongue,
                FrontDefinition::RightmostParticle,
            ]
            .map(|definition| definition.front(particles, spacing) / a)
        };
        let mut series = [Vec::new(), Vec::new()];
        let mut record = |time: f64, particles: &Particles<2>| {
            for (one, front) in series.iter_mut().zip(fronts(particles)) {
                one.push((time, front));
            }
        };
        record(0.0, simulation.particles());
        let observer = self.observer;
        let result = run_through_samples(
            simulation.as_mut(),
            &times,
            |simulation| observer(simulation.time(), simulation.particles()),
            |simulation, k| record(times[k] / time_unit, simulation.particles()),
        );
        let [tongue_series, rightmost_series] = series;
        let gated_series = match case.front_definition {
            FrontDefinition::FloorTongue => &tongue_series,
            FrontDefinition::RightmostParticle => &rightmost_series,
        };
        let mut profiles: Vec<ProfileRow> = Vec::new();
        for (name, one) in [
            ("surge_front", gated_series),
            ("surge_front_floor_tongue", &tongue_series),
            ("surge_front_rightmost_particle", &rightmost_series),
        ] {
            profiles.extend(one.iter().map(|&(time, front)| ProfileRow {
                observable: name.into(),
                time,
                coordinate: None,
                value: front,
                reference: None,
            }));
        }
        // Compare at the experimental times inside the run and short of the far wall.
        let reached = gated_series.last().map_or(0.0, |point| point.0);
        let mut scalars = Vec::new();
        let data = surge_front_data();
        let comparable = |point: &SurgeFrontPoint| {
            point.time > 0.0 && point.time <= reached && point.front <= case.tank_length_units - 0.2
        };
        for point in data.iter().filter(|point| comparable(point)) {
            profiles.push(ProfileRow {
                observable: format!("surge_front_vs_{}", point.dataset),
                time: point.time,
                coordinate: None,
                value: interpolate(gated_series, point.time),
                reference: Some(point.front),
            });
        }
        // The gate's numbers (whole range, then from T = late_start on), then the other front
        // definition over the whole range for the record.
        for (prefix, one, from) in [
            ("", gated_series, 0.0),
            ("late.", gated_series, case.late_start_units),
            ("floor_tongue.", &tongue_series, 0.0),
            ("rightmost_particle.", &rightmost_series, 0.0),
        ] {
            let mut worst_overall: f64 = 0.0;
            let mut datasets: Vec<&str> = data.iter().map(|point| point.dataset.as_str()).collect();
            datasets.dedup();
            for dataset in datasets {
                let mut worst: f64 = 0.0;
                let mut compared = 0usize;
                for point in data
                    .iter()
                    .filter(|point| point.dataset == dataset && comparable(point))
                    .filter(|point| point.time >= from)
                {
                    let relative = interpolate(one, point.time) / point.front - 1.0;
                    if relative.abs() > worst.abs() {
                        worst = relative;
                    }
                    compared += 1;
                }
                scalars.push((format!("{prefix}{dataset}.worst_relative_error"), worst));
                scalars.push((
                    format!("{prefix}{dataset}.points_compared"),
                    compared as f64,
                ));
                if worst.abs() > worst_overall.abs() {
                    worst_overall = worst;
                }
            }
            scalars.push((format!("{prefix}worst_relative_error"), worst_overall));
        }
        let particles = simulation.particles();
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
        // Diagnostic, not a gate: the delay ΔT of the simulation (Z_sim(T − ΔT), ΔT in steps of
        // 0.01 up to 0.5) that best fits all three series at once, and the worst error left.
        // A lead that a single delay removes is the signature of the experiments' gate, which
        // takes a finite time to lift while the simulated column is released at T = 0 (before
        // T = ΔT the delayed front is the column's, Z = a).
        let worst_at_delay = |delay: f64| {
            data.iter()
                .filter(|point| comparable(point))
                .map(|point| interpolate(gated_series, point.time - delay) / point.front - 1.0)
                .fold(0.0_f64, |worst, relative| {
                    if relative.abs() > worst.abs() {
                        relative
                    } else {
                        worst
                    }
                })
        };
        let (best_delay, best_worst) = (0..=50)
            .map(|k| 0.01 * k as f64)
            .map(|delay| (delay, worst_at_delay(delay)))
            .fold((0.0, f64::INFINITY), |best, candidate| {
                if candidate.1.abs() < best.1.abs() {
                    candidate
                } else {
                    best
                }
            });
        scalars.push(("best_fit_delay_units".into(), best_delay));
        scalars.push(("worst_relative_error_at_best_fit_delay".into(), best_worst));
        let parts = RunParts {
            case: "dam-break".into(),
            dimension: 2,
            resolution: self.resolution,
            spacing,
            smoothing_length: simulation.smoothing_length(),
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
