//! The scene file format (TOML, every table `deny_unknown_fields`): domain, lattice, fluid and
//! wall blocks, sinks, physics, scheme, checks and outputs. Lengths are [`Length`]s, so a
//! scene holds at every resolution.

use serde::{Deserialize, Serialize};
use sph_cases::scheme::SmoothingRatio;
use sph_core::boundary::WallTreatment;
use sph_core::integrator::IntegratorChoice;
use sph_core::kernel::KernelChoice;
use sph_core::model::DensityMethod;

pub use super::front::FrontDefinition;
use super::length::Length;

/// A whole scene file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SceneFile {
    /// Scene name (used as the case name).
    pub name: String,
    /// One line on what it is.
    #[serde(default)]
    pub description: String,
    /// Spatial dimension: 2 or 3.
    pub dimension: usize,
    /// Characteristic length L, m: the spacing is Δx = L / resolution.
    pub characteristic_length: f64,
    /// Particles across L when `--resolution` is not given.
    pub resolution: usize,
    /// End time, s.
    pub end_time: f64,
    /// The computational box and its periodic axes.
    pub domain: DomainSpec,
    /// Initial lattice: `square` (square/cubic) or `hexagonal` (2D).
    #[serde(default)]
    pub lattice: LatticeKind,
    /// Fluid blocks, filled in order.
    pub fluid: Vec<FluidBlock>,
    /// Wall blocks, filled after the fluid, in order.
    #[serde(default)]
    pub wall: Vec<WallBlock>,
    /// Outlets that remove fluid.
    #[serde(default)]
    pub sink: Vec<Region>,
    /// Material and forces.
    pub physics: Physics,
    /// Numerical choices.
    pub scheme: SchemeSpec,
    /// Failure checks made after every step.
    #[serde(default)]
    pub checks: ChecksSpec,
    /// What to record.
    #[serde(default)]
    pub output: OutputSpec,
}

/// The computational box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DomainSpec {
    /// Lower corner.
    pub lower: Vec<Length>,
    /// Upper corner.
    pub upper: Vec<Length>,
    /// Periodic axes (a periodic length is rounded to a whole number of spacings).
    pub periodic: Vec<bool>,
}

/// Initial particle arrangement.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum LatticeKind {
    /// Square (2D) or cubic (3D).
    #[default]
    Square,
    /// Hexagonal rows (2D only), same area per particle.
    Hexagonal,
    /// Face-centred cubic (3D only), same volume per particle (the LAMMPS paper's Couette
    /// start).
    Fcc,
}

/// An axis-aligned box.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Region {
    /// Lower corner.
    pub lower: Vec<Length>,
    /// Upper corner.
    pub upper: Vec<Length>,
}

/// A block of fluid.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FluidBlock {
    /// Name for messages.
    #[serde(default)]
    pub name: String,
    /// Lower corner.
    pub lower: Vec<Length>,
    /// Upper corner.
    pub upper: Vec<Length>,
    /// Initial velocity, m/s (default at rest).
    #[serde(default)]
    pub velocity: Vec<f64>,
    /// Start in hydrostatic balance under the body force, free surface at the block's top.
    #[serde(default)]
    pub hydrostatic: bool,
    /// Start in the state of an analytic flow at t = 0: its velocity, and the density its
    /// pressure gives through the equation of state (each particle's mass is that density
    /// times its volume). Exclusive with `velocity` and `hydrostatic`.
    #[serde(default)]
    pub initial: Option<AnalyticFlow>,
    /// Start off the lattice: every particle moved by a uniform random offset (wrapped into
    /// a periodic domain), the same for the same seed.
    #[serde(default)]
    pub perturbation: Option<PerturbationSpec>,
    /// Initial temperature, K (with `physics.heat`: the particles' internal energy c_v T).
    #[serde(default)]
    pub temperature: Option<f64>,
    /// The block's density, kg/m³ (default `physics.density`); its particles' mass is this
    /// times their lattice cell.
    #[serde(default)]
    pub density: Option<f64>,
    /// Initial pressure, Pa: an ideal gas's internal energy p/((γ − 1)ρ).
    #[serde(default)]
    pub pressure: Option<f64>,
    /// The block's own lattice spacing per axis (default dx on every axis), fitted to the
    /// block: whole cells along each axis (round(extent/spacing)), each as wide as the extent
    /// over their count — equal-mass gases of different densities are lattices of different
    /// spacing. Square lattice only.
    #[serde(default)]
    pub spacing: Vec<Length>,
}

/// An analytic flow, for an initial state and a reference field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
pub enum AnalyticFlow {
    /// The decaying Taylor–Green vortex of a doubly periodic square box (Taylor & Green 1937),
    /// 2D: u = U sin kx cos ky e^(−2νk²t), v = −U cos kx sin ky e^(−2νk²t),
    /// p = ρ0 U²/4 (cos 2kx + cos 2ky) e^(−4νk²t), k = 2π/L, ν the scene's viscosity.
    TaylorGreen {
        /// U, m/s.
        velocity_scale: f64,
        /// The box side L, m.
        length: f64,
    },
    /// The Riemann problem of an ideal gas along x (Toro 2009 ch. 4): two uniform states
    /// meeting at `interface` at t = 0; the exact self-similar solution after.
    ShockTube {
        /// The initial discontinuity's x, m.
        interface: f64,
        /// γ.
        adiabatic_index: f64,
        /// The state at x < interface.
        left: GasStateSpec,
        /// The state at x > interface.
        right: GasStateSpec,
    },
    /// Water at rest under the scene's body force along −y (axis 1): velocity zero, gauge
    /// pressure p = ρ0 g (surface − y) below the free surface, 0 above it.
    Hydrostatic {
        /// The free surface's height, m.
        surface: f64,
        /// Below this height the pressure stays the one at it (a tank's floor: the wall rows
        /// under it start at the floor's pressure); omit to continue the linear law.
        #[serde(default)]
        floor: Option<f64>,
    },
}

/// A uniform gas state.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GasStateSpec {
    /// ρ, kg/m³.
    pub density: f64,
    /// u along x, m/s.
    #[serde(default)]
    pub velocity: f64,
    /// p, Pa.
    pub pressure: f64,
}

/// A random start off the lattice.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PerturbationSpec {
    /// The largest offset per axis, as a fraction of Δx (below 0.5).
    pub amplitude: f64,
    /// The generator's seed.
    pub seed: u64,
}

/// A block of wall particles.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallBlock {
    /// Name for messages.
    #[serde(default)]
    pub name: String,
    /// Lower corner.
    pub lower: Vec<Length>,
    /// Upper corner.
    pub upper: Vec<Length>,
    /// Prescribed velocity, m/s: the wall moves with it (a sliding lid along a periodic
    /// axis).
    #[serde(default)]
    pub velocity: Vec<f64>,
    /// Velocity of the wall's surface, m/s: the boundary condition sees it, the wall stays
    /// where it is (a cavity lid, a conveyor belt). Exclusive with `velocity`.
    #[serde(default)]
    pub surface_velocity: Vec<f64>,
    /// Boxes left empty: the first is the space the wall encloses (its thickness is measured
    /// from it), later ones are holes.
    #[serde(default)]
    pub cutouts: Vec<Region>,
    /// Start the wall particles at the density of this flow's pressure (mass: that density
    /// times the lattice cell), as fixed wall particles under a hydrostatic column should
    /// (Adami walls take their density from the fluid at every step); omit for ρ0.
    #[serde(default)]
    pub initial: Option<AnalyticFlow>,
}

/// Material and forces.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Physics {
    /// Reference density ρ0, kg/m³.
    pub density: f64,
    /// Kinematic viscosity ν, m²/s (omit for no viscosity term).
    pub kinematic_viscosity: Option<f64>,
    /// Body force per unit mass (gravity, a driving force), m/s².
    #[serde(default)]
    pub body_force: Vec<f64>,
    /// Equation of state.
    pub equation_of_state: EquationOfStateSpec,
    /// Heat: the particles carry a temperature that conducts (2D; omit for none).
    #[serde(default)]
    pub heat: Option<HeatSpec>,
}

/// Heat conduction (Cleary & Monaghan 1999, the paper's eq. 17).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeatSpec {
    /// Specific heat capacity c_v, J/(kg K).
    pub heat_capacity: f64,
    /// Thermal conductivity κ, W/(m K) (diffusivity κ / (ρ0 c_v)).
    pub conductivity: f64,
}

/// Equation of state.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct EquationOfStateSpec {
    /// `tait`, `tait-non-negative`, `linear` or `ideal-gas`.
    pub kind: EquationOfStateKind,
    /// Sound speed c0, m/s (the liquids'; an ideal gas has none: its sound speed is
    /// √(γ p/ρ) of the state).
    #[serde(default)]
    pub sound_speed: Option<f64>,
    /// γ = c_p/c_v of an ideal gas (only with `kind = "ideal-gas"`).
    #[serde(default)]
    pub adiabatic_index: Option<f64>,
}

impl EquationOfStateSpec {
    /// The reference sound speed c0 of a liquid; NaN for an ideal gas (the check requires
    /// one for every other kind).
    pub fn reference_sound_speed(&self) -> f64 {
        self.sound_speed.unwrap_or(f64::NAN)
    }
}

/// Which equation of state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum EquationOfStateKind {
    /// p = B((ρ/ρ0)^7 − 1).
    Tait,
    /// Tait with negative pressure clipped to 0 (free surfaces).
    TaitNonNegative,
    /// p = c0²(ρ − ρ0).
    Linear,
    /// p = (γ − 1) ρ e: a gas, with the energy equation (the fluid blocks give each
    /// `pressure`).
    IdealGas,
}

/// Numerical choices.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SchemeSpec {
    /// Label for tables.
    #[serde(default = "default_scheme_name")]
    pub name: String,
    /// Smoothing kernel.
    pub kernel: KernelChoice,
    /// h/Δx: a number, or `{ growing = { base, reference_resolution, exponent } }`.
    pub smoothing_ratio: SmoothingRatioSpec,
    /// Summation or continuity density.
    pub density_method: DensityMethod,
    /// Wall treatment.
    pub wall_treatment: WallTreatment,
    /// Time integrator.
    pub integrator: IntegratorChoice,
    /// Morris viscosity regularisation η²/h².
    #[serde(default)]
    pub viscosity_regularisation: f64,
    /// Monaghan artificial viscosity (omit for none).
    pub artificial_viscosity: Option<ArtificialViscositySpec>,
    /// δ-SPH density diffusion (omit for none).
    pub density_diffusion: Option<DensityDiffusionSpec>,
    /// A constant background pressure p_b in the pressure gradient, Pa (Morris, Fox & Zhu
    /// 1997): keeps pressures positive against the tensile instability where the flow's own
    /// pressure is negative (a vortex core). Only without free surfaces; omit for none.
    pub background_pressure: Option<f64>,
    /// The transport-velocity formulation (Adami, Hu & Adams 2013): the particles are
    /// advected with ṽ = v + ½dt·â, where â is the acceleration a background pressure p_b
    /// would give; their momentum is not changed. Keeps the arrangement uniform under shear.
    /// Kick-drift-kick only, and only without free surfaces; omit for none.
    #[serde(default)]
    pub transport_velocity: Option<TransportVelocitySpec>,
    /// The pressure gradient with the kernel gradient corrected (Bonet & Lok 1999; SPHinXsys's
    /// channel flows): −Σⱼ mⱼ (pᵢ/ρᵢ² Bᵢ + pⱼ/ρⱼ² Bⱼ) ∇ᵢWᵢⱼ, Bᵢ the inverse of the kernel
    /// gradient's moment over i's neighbours. Default off.
    #[serde(default)]
    pub kernel_gradient_correction: bool,
    /// A floor on the fluid's density, kg/m^D, applied after every density update: ρ0 for a
    /// free surface with the clipped Tait equation (the free-surface density of SPHinXsys,
    /// ρ = max(Σ mⱼ Wᵢⱼ, ρ0)), so that a particle thrown into a thin sheet does not keep its
    /// missing neighbours as a density deficit. Continuity density only; omit for none.
    pub density_floor: Option<f64>,
    /// The pressure gradient (`false`: conduction in a body at rest, with `physics.heat`).
    #[serde(default = "default_true")]
    pub pressure_gradient: bool,
    /// η²/h² of the heat conduction term (Cleary & Monaghan 1999: 0.01).
    #[serde(default = "default_conduction_regularisation")]
    pub conduction_regularisation: f64,
    /// Particle shifting after every step (Skillen et al. 2013): particles move down the
    /// gradient of their kernel-sum concentration, by A h |v| dt (omit for none).
    #[serde(default)]
    pub shifting: Option<ShiftingSpec>,
    /// Shepard re-initialisation of the fluid density every so many steps (Colagrossi &
    /// Landrini 2003): ρᵢ = Σⱼ mⱼ Wᵢⱼ / Σⱼ (mⱼ/ρⱼ) Wᵢⱼ, tying the continuity density back to
    /// the arrangement. Continuity density only; omit for none.
    #[serde(default)]
    pub density_reinitialisation: Option<ReinitialisationSpec>,
    /// Time step.
    #[serde(default)]
    pub time_step: TimeStepSpec,
}

impl SceneFile {
    /// The interval a LAMMPS-style step divides into whole steps: the first profile time, else
    /// the end time.
    pub fn output_interval(&self) -> f64 {
        self.output
            .profile
            .as_ref()
            .and_then(|profile| profile.times.first().copied())
            .unwrap_or(self.end_time)
    }
}

impl SchemeSpec {
    /// The δ-SPH term the scheme runs: none when omitted or δ = 0.
    pub fn density_diffusion_on(&self) -> Option<DensityDiffusionSpec> {
        self.density_diffusion.filter(|spec| spec.delta > 0.0)
    }
}

/// Particle shifting.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ShiftingSpec {
    /// A, dimensionless (Skillen et al.: 1–6).
    pub coefficient: f64,
}

/// The transport-velocity formulation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct TransportVelocitySpec {
    /// p_b, Pa (Adami et al.: ρ0 c0²).
    pub background_pressure: f64,
}

/// Shepard density re-initialisation.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ReinitialisationSpec {
    /// Steps between re-initialisations (≥ 1; Colagrossi & Landrini: 20–30).
    pub every: u64,
}

/// The marker of a reference's body force taken from the physics (resolved when the scene is
/// read).
fn body_force_of_physics() -> f64 {
    f64::NAN
}

impl SceneFile {
    /// Fills what the scene left to its physics: a Poiseuille reference's omitted body force
    /// is `physics.body_force` along the profile's component.
    pub fn resolve_defaults(&mut self) {
        let forces = self.physics.body_force.clone();
        if let Some(profile) = &mut self.output.profile
            && let Some(ReferenceSpec::PoiseuilleStartup { body_force, .. }) =
                &mut profile.reference
            && body_force.is_nan()
        {
            *body_force = forces.get(profile.component).copied().unwrap_or(0.0);
        }
    }
}

fn default_true() -> bool {
    true
}

fn default_conduction_regularisation() -> f64 {
    0.01
}

fn default_scheme_name() -> String {
    "scene".to_string()
}

/// h/Δx: a plain number (fixed), or the [`SmoothingRatio`] form.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(untagged)]
pub enum SmoothingRatioSpec {
    /// Fixed h/Δx.
    Fixed(f64),
    /// Either form of [`SmoothingRatio`].
    Ratio(SmoothingRatio),
}

impl SmoothingRatioSpec {
    /// As the case crate's type.
    pub fn ratio(self) -> SmoothingRatio {
        match self {
            SmoothingRatioSpec::Fixed(value) => SmoothingRatio::Fixed(value),
            SmoothingRatioSpec::Ratio(ratio) => ratio,
        }
    }
}

/// Monaghan artificial viscosity.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ArtificialViscositySpec {
    /// α.
    pub alpha: f64,
    /// ε.
    #[serde(default = "default_epsilon")]
    pub epsilon: f64,
}

fn default_epsilon() -> f64 {
    0.01
}

/// δ-SPH density diffusion.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DensityDiffusionSpec {
    /// δ (0: off, plain WCSPH — so that a study can `--vary` it from 0).
    pub delta: f64,
    /// Diffuse only the departure from the hydrostatic density under the body force
    /// (Antuono et al. 2012), so that a column at rest is not driven towards uniform density.
    #[serde(default)]
    pub hydrostatic: bool,
}

/// How the step is chosen.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
pub enum TimeStepSpec {
    /// dt = min of the acoustic, viscous and force limits, with factors (Morris et al. 1997
    /// defaults 0.25, 0.125, 0.25) times `scale`.
    Adaptive {
        /// C_cfl.
        #[serde(default = "default_acoustic")]
        acoustic: f64,
        /// C_visc.
        #[serde(default = "default_viscous")]
        viscous: f64,
        /// C_f.
        #[serde(default = "default_force")]
        force: f64,
        /// Multiplies all three.
        #[serde(default = "default_scale")]
        scale: f64,
    },
    /// A fixed step, s.
    Fixed {
        /// The step, s.
        dt: f64,
    },
    /// The LAMMPS deck's rule: dt = `interval` / round(`interval` / (`fraction` Δx²/ν)), so
    /// `interval` is a whole number of steps.
    ViscousFraction {
        /// Fraction of Δx²/ν (0.15 in the deck).
        fraction: f64,
        /// Output interval the step divides, s (0.0225 in the deck).
        interval: f64,
        /// When that step is above the adaptive limit at the start (a flow the deck's rule
        /// does not fit: a free surface under gravity), take the adaptive step with the
        /// default factors instead and say so in the adjustments; `false`: refuse the scene.
        /// The `lammps` preset sets it.
        #[serde(default)]
        or_adaptive: bool,
    },
}

fn default_acoustic() -> f64 {
    0.25
}
fn default_viscous() -> f64 {
    0.125
}
fn default_force() -> f64 {
    0.25
}
fn default_scale() -> f64 {
    1.0
}

impl Default for TimeStepSpec {
    fn default() -> Self {
        TimeStepSpec::Adaptive {
            acoustic: default_acoustic(),
            viscous: default_viscous(),
            force: default_force(),
            scale: default_scale(),
        }
    }
}

/// Failure checks.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ChecksSpec {
    /// Allowed ρ/ρ0 band for the fluid (omit for the default 0.5–1.5; `[]` for none).
    #[serde(default = "default_band")]
    pub density_ratio_band: Vec<f64>,
    /// Box the fluid must stay inside (a particle leaving it went through a wall).
    pub containment: Option<Region>,
}

fn default_band() -> Vec<f64> {
    vec![0.5, 1.5]
}

impl Default for ChecksSpec {
    fn default() -> Self {
        Self {
            density_ratio_band: default_band(),
            containment: None,
        }
    }
}

/// What to record.
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct OutputSpec {
    /// A velocity profile across an axis at given times, against an analytic reference.
    pub profile: Option<ProfileOutput>,
    /// The drainage head of a tank against Torricelli.
    pub drainage: Option<DrainageOutput>,
    /// Times of particle snapshots (`.vtp` and LAMMPS dump), s.
    #[serde(default)]
    pub snapshots: Vec<f64>,
    /// The fluid's state over time (`timeseries.csv`).
    pub series: Option<SeriesOutput>,
    /// Every fluid particle's velocity against an analytic flow, and the kinetic energy
    /// against the flow's.
    #[serde(default)]
    pub field: Option<FieldOutput>,
    /// A surge front's position over time against tabulated experiments (2D).
    #[serde(default)]
    pub front: Option<FrontOutput>,
    /// The height of the fluid at the back wall over time against tabulated experiments (2D;
    /// `definition = "back-wall-column"`).
    #[serde(default)]
    pub column: Option<FrontOutput>,
    /// The pressure on walls, averaged over a time window, against an analytic field (2D).
    #[serde(default)]
    pub wall_pressure: Option<WallPressureOutput>,
}

/// The fluid's pressure at points along wall lines, sampled at every multiple of `every`
/// inside `window` (rows `wall_pressure:<probe>` in profiles.csv) and averaged over the
/// window: at each point the Shepard average Σ Wⱼ pⱼ / Σ Wⱼ of the fluid particles' pressures
/// (the scene's kernel and equation of state), against the same average of the reference at
/// the same particles (so the filter's one-sidedness at a wall cancels). A check
/// `wall_pressure:<probe>` per line on p / (ρ0 g H), and the scalar
/// `wall_pressure.<probe>.worst_over_rho_g_h` (signed).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct WallPressureOutput {
    /// The interval between samples, s (each ends a step: the steps are shortened to it).
    pub every: f64,
    /// The samples averaged: from, to, s.
    pub window: [f64; 2],
    /// The analytic pressure.
    pub reference: PressureReference,
    /// The lines of points.
    pub probes: Vec<ProbeLine>,
    /// The largest error of the averaged p / (ρ0 g H) that passes, on every line.
    pub bound: Option<BoundSpec>,
}

/// An analytic pressure field.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum PressureReference {
    /// A rectangular column released at t = 0 (Penney & Thornhill 1952): at rest against a
    /// wall at x = 0 on a floor at y = 0, its face x = `width` and top y = `height` free; the
    /// density and gravity are the scene's. ρ0 g H scales the check.
    ReleasedColumn {
        /// a, m.
        width: f64,
        /// H, m.
        height: f64,
    },
}

/// Points evenly spaced on a segment, both ends included.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProbeLine {
    /// The name of the check.
    pub name: String,
    /// One end.
    pub from: Vec<Length>,
    /// The other end.
    pub to: Vec<Length>,
    /// How many points (at least 2).
    pub points: usize,
}

/// The front of the fluid moving along x over the floor (y = 0), sampled at every multiple of
/// `every` (rows `front` in profiles.csv), compared at the end with each data set at its
/// points (the simulated front interpolated linearly between samples): a check
/// `front:<name>` on Z / Z_data against 1 (its linf is the worst relative error at a point)
/// and the scalars `front.<name>.worst_relative_error` (the largest |Z/Z_data − 1|, signed)
/// and `front.<name>.points_compared`. The same for a column's height (`output.column`: rows,
/// checks and scalars `column`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontOutput {
    /// The interval between samples, s (each ends a step: the steps are shortened to it).
    pub every: f64,
    /// How the front is read: `floor-tongue` (the leading edge of the fluid on the floor,
    /// centres below 2 dx, no gap wider than 2 dx) or `rightmost-particle`; plus dx/2.
    pub definition: FrontDefinition,
    /// The data sets.
    #[serde(default)]
    pub data: Vec<FrontData>,
}

/// One data set of a front: a CSV file's time and position columns (of the rows a selection
/// picks), scaled to s and m.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FrontData {
    /// The name of the check.
    pub name: String,
    /// The CSV file, relative to the scene file.
    pub path: String,
    /// The column of times.
    pub time: String,
    /// The column of positions.
    pub value: String,
    /// Multiplies the times (a time unit for nondimensional data), s.
    #[serde(default = "default_scale")]
    pub time_scale: f64,
    /// Multiplies the positions (a length unit), m.
    #[serde(default = "default_scale")]
    pub value_scale: f64,
    /// Only the rows whose column `column` holds `value` (a file of several data sets).
    pub select: Option<SelectSpec>,
    /// Points whose position is beyond this are not compared (the front at the far wall), m.
    pub up_to: Option<f64>,
    /// Where the data come from (a citation).
    #[serde(default)]
    pub source: String,
    /// The largest error that passes (a gate on the end-of-run check).
    pub bound: Option<BoundSpec>,
    /// The data's own clock, for an experiment that normalised it: the simulated clock is
    /// shifted so that the simulated front passes `value` at `time` (the data's units, before
    /// the scales), the same rule for every run, never fitted. Omit to compare on the run's
    /// clock. The shift is the scalar `<observable>.<name>.clock_shift`, s.
    pub clock: Option<ClockSpec>,
    /// A clock-free comparison: the least-squares slope d(value)/d(time) of the data points
    /// whose value lies in this range (the data's units) against that of the run's samples in
    /// it: the check `<observable>_speed:<name>` and the scalars `….speed`,
    /// `….speed_reference` (the data's units).
    pub speed_over: Option<[f64; 2]>,
    /// The largest error of the speed that passes.
    pub speed_bound: Option<BoundSpec>,
}

/// Where an experiment's normalised clock puts its front.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ClockSpec {
    /// The time, in the data's units.
    pub time: f64,
    /// The front's position then, in the data's units.
    pub value: f64,
}

/// Rows of a CSV file by the value of one column.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SelectSpec {
    /// The column.
    pub column: String,
    /// The value the rows hold there.
    pub value: String,
}

/// The fluid's state against an analytic flow at given times, particle by particle at each
/// one's position. A vortex: a check `velocity` (every component) and `kinetic_energy_ratio`
/// (E(t)/E(0) of the fluid against the flow's). A shock tube: `density`, `velocity_x` and
/// `pressure` (rows binned along x at Δx for the plots; the norms over the particles). Each
/// check may have a bound.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct FieldOutput {
    /// Sample times, s (increasing).
    pub times: Vec<f64>,
    /// The analytic flow.
    pub reference: AnalyticFlow,
    /// Only the fluid particles inside this box are compared (default: all).
    #[serde(default)]
    pub region: Option<Region>,
    /// A bound per check, by the check's name (`velocity`, `kinetic_energy_ratio` of a vortex;
    /// `density`, `velocity_x`, `pressure` of a shock tube).
    #[serde(default)]
    pub bounds: std::collections::BTreeMap<String, BoundSpec>,
}

/// A time series of the fluid's kinetic energy, momentum, largest density deviation and
/// particle counts, with the step and what set it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SeriesOutput {
    /// A row at the first step on or after every multiple of this, s (steps are never
    /// shortened for it).
    pub every: f64,
    /// Add the force the fluid exerts on each wall block, N (per unit depth in 2D), one column
    /// per block and axis (`wall_force_<name>_x`, …): the reactions of the pair forces on
    /// the block's particles at the step's last evaluation (empty at t = 0, before the
    /// first).
    #[serde(default)]
    pub wall_forces: bool,
    /// Add the force the fluid on the upper side of each plane (coordinate ≥ the plane)
    /// receives from the fluid below it through the pair terms, N (per unit depth in 2D),
    /// split into the pressure gradient (with the background pressure) and the Morris
    /// viscosity: `plane_<k>_pressure_force_<axis>`, `plane_<k>_viscous_force_<axis>` for the
    /// k-th plane of `at`. A lattice carries a channel's shear stress by viscosity alone.
    #[serde(default)]
    pub planes: Option<PlanesOutput>,
    /// Add how far the fluid particles have left the rows they started in across this axis
    /// (1 = y): the largest standard deviation of the coordinate within one initial row and
    /// the largest displacement, over Δx (`row_spread_<axis>`, `max_displacement_<axis>`; a
    /// lattice: 0).
    #[serde(default)]
    pub row_spread: Option<usize>,
}

/// Planes across which a time series records the force the fluid carries.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PlanesOutput {
    /// The axis the planes are normal to (1 = y).
    pub normal: usize,
    /// Their coordinates along it.
    pub at: Vec<Length>,
}

/// A velocity profile across `axis`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ProfileOutput {
    /// Sample times, s (increasing).
    pub times: Vec<f64>,
    /// The axis across which the profile runs (1 = y).
    #[serde(default = "default_axis")]
    pub axis: usize,
    /// The velocity component (0 = x).
    #[serde(default)]
    pub component: usize,
    /// What the profile is of: `velocity` (the component) or `temperature` (with
    /// `physics.heat`).
    #[serde(default)]
    pub quantity: ProfileQuantity,
    /// Bins of width Δx between these coordinates (LAMMPS `chunk/atom bin/1d`).
    pub bins: Option<[Length; 2]>,
    /// Only the fluid inside this box (a cavity's centre line: a band one or two spacings
    /// wide); omit for all the fluid.
    pub region: Option<Region>,
    /// The reference profile.
    pub reference: Option<ReferenceSpec>,
    /// The largest error that passes (a gate): `sph run` reports pass or fail per sample
    /// time and exits with 4 when one fails.
    pub bound: Option<BoundSpec>,
    /// The coordinates of a channel's two walls (at rest) along `axis`: at each sample the
    /// profile also gives the least-squares parabola's slip length at each wall (in Δx), the
    /// particles' number density per bin over the bulk's and its largest departure in the
    /// three rows next to each wall (the layering), and the flow rate over the reference's;
    /// the last sample's values are the run's scalars. Needs `bins`.
    #[serde(default)]
    pub walls: Option<[Length; 2]>,
}

/// What a profile samples per particle.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ProfileQuantity {
    /// A velocity component, m/s.
    #[default]
    Velocity,
    /// Temperature e / c_v, K.
    Temperature,
}

/// A norm of the error and the largest value that passes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BoundSpec {
    /// Which norm of the error.
    pub norm: ErrorNorm,
    /// The largest value that passes.
    pub at_most: f64,
    /// The sample times it applies to (e.g. the last, for a steady reference); omit for all.
    #[serde(default)]
    pub times: Vec<f64>,
    /// The coarsest resolution it applies at (omit: every one): a coarser run reports the
    /// error ungated, as a study's coarse end usually is.
    #[serde(default)]
    pub from_resolution: Option<usize>,
}

/// A norm of the difference between a profile and its reference.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum ErrorNorm {
    /// ‖e‖₂ / ‖ref‖₂.
    RelativeL2,
    /// max |e| / max |ref|.
    RelativeLinf,
    /// RMS of e, in the profile's units.
    L2,
    /// max |e|, in the profile's units.
    Linf,
    /// Mean |e|, in the profile's units.
    L1,
}

impl ErrorNorm {
    /// As scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            ErrorNorm::RelativeL2 => "relative-l2",
            ErrorNorm::RelativeLinf => "relative-linf",
            ErrorNorm::L2 => "l2",
            ErrorNorm::Linf => "linf",
            ErrorNorm::L1 => "l1",
        }
    }
}

fn default_axis() -> usize {
    1
}

/// An analytic reference profile.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, tag = "kind", rename_all = "kebab-case")]
pub enum ReferenceSpec {
    /// Couette start-up series (Morris et al. 1997).
    CouetteStartup {
        /// Channel width, m.
        width: f64,
        /// Lid speed, m/s.
        lid_speed: f64,
        /// ν, m²/s.
        kinematic_viscosity: f64,
    },
    /// Poiseuille start-up series (Morris et al. 1997).
    PoiseuilleStartup {
        /// Channel width, m.
        width: f64,
        /// Body force per unit mass, m/s² (omitted: the scene's `physics.body_force` along the
        /// profile's component, so that a study can vary the force alone).
        #[serde(default = "body_force_of_physics")]
        body_force: f64,
        /// ν, m²/s.
        kinematic_viscosity: f64,
    },
    /// A hot layer `lower < x < upper` diffusing in a slab periodic with `length`
    /// (erf steps with their periodic images, Carslaw & Jaeger 1959 §2.4).
    PeriodicHotLayer {
        /// The period L, m.
        length: f64,
        /// The layer's lower face, m.
        lower: f64,
        /// The layer's upper face, m.
        upper: f64,
        /// Temperature outside, K.
        cold_temperature: f64,
        /// Temperature inside at t = 0, K.
        hot_temperature: f64,
        /// Thermal diffusivity α, m²/s.
        diffusivity: f64,
    },
    /// A steady profile tabulated in a CSV file with a header row (published data): compared
    /// at the table's points, from the binned profile interpolated linearly (points outside
    /// the bins' centres are left out, and said).
    Table {
        /// The CSV file, relative to the scene file.
        path: String,
        /// The column of coordinates.
        coordinate: String,
        /// The column of values.
        value: String,
        /// Multiplies the coordinates (a length scale for nondimensional data), m.
        #[serde(default = "default_scale")]
        coordinate_scale: f64,
        /// Multiplies the values (a speed scale for nondimensional data).
        #[serde(default = "default_scale")]
        value_scale: f64,
        /// Where the data come from (a citation).
        #[serde(default)]
        source: String,
    },
}

/// A tank's head against Torricelli's law with a fitted discharge coefficient.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct DrainageOutput {
    /// Inner tank width, m (fluid with x below it counts as in the tank).
    pub tank_width: f64,
    /// Hole height, m.
    pub hole_height: f64,
    /// Initial water height, m.
    pub water_height: f64,
    /// Gravity, m/s².
    pub gravity: f64,
    /// Interval between recorded heads, s.
    pub sample_interval: f64,
}
