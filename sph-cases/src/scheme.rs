//! `Scheme`: the numerical choices of a run — kernel, h/Δx, walls, integrator, density method,
//! viscosity regularisation and time-step factor.

use sph_core::ConfigError;
use sph_core::Particles;
use sph_core::boundary::WallTreatment;
use sph_core::integrator::IntegratorChoice;
use sph_core::kernel::KernelChoice;
use sph_core::model::{DensityMethod, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::time_step::{TimeStepControl, TimeStepFactors};

use crate::stepper::SimulationSetup;

/// How h/Δx changes with resolution in a study.
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum SmoothingRatio {
    /// The same h/Δx at every resolution (the neighbour count stays fixed: an error floor).
    Fixed(f64),
    /// h/Δx = base · (N / reference_resolution)^exponent: the neighbour count grows, so the
    /// SPH operator's floor falls with resolution.
    Growing {
        /// h/Δx at the reference resolution.
        base: f64,
        /// Resolution at which h/Δx = base.
        reference_resolution: usize,
        /// Growth exponent (h itself falls as N^(exponent − 1)).
        exponent: f64,
    },
}

impl SmoothingRatio {
    /// h/Δx at `resolution`.
    pub fn at(self, resolution: usize) -> f64 {
        match self {
            SmoothingRatio::Fixed(ratio) => ratio,
            SmoothingRatio::Growing {
                base,
                reference_resolution,
                exponent,
            } => base * (resolution as f64 / reference_resolution as f64).powf(exponent),
        }
    }
}

/// The numerical scheme of a run.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Scheme {
    /// Short label for tables.
    pub name: String,
    /// Smoothing kernel.
    pub kernel: KernelChoice,
    /// h/Δx, fixed or growing with resolution.
    pub smoothing_ratio: SmoothingRatio,
    /// Wall treatment.
    pub wall_treatment: WallTreatment,
    /// Time integrator.
    pub integrator: IntegratorChoice,
    /// Summation or continuity density.
    pub density_method: DensityMethod,
    /// Morris viscosity regularisation η²/h² (LAMMPS: 0; Morris 1997: 0.01).
    pub viscosity_regularisation: f64,
    /// Multiplies the default time-step factors (1 = default; stability sweeps vary it).
    pub time_step_scale: f64,
}

impl Scheme {
    /// The simulation of `terms` with this scheme's kernel (at `smoothing_length`) and
    /// integrator, ready to [`SimulationSetup::build`].
    pub fn setup<const D: usize, T>(
        &self,
        smoothing_length: f64,
        terms: T,
        settings: ModelSettings<D>,
        domain: Domain<D>,
        particles: Particles<D>,
        time_step: TimeStepControl,
    ) -> SimulationSetup<D, T> {
        SimulationSetup {
            kernel: self.kernel,
            smoothing_length,
            terms,
            settings,
            domain,
            particles,
            integrator: self.integrator,
            time_step,
        }
    }

    /// [`Scheme::setup`] with [`Scheme::adaptive_time_step`].
    pub fn adaptive_setup<const D: usize, T>(
        &self,
        smoothing_length: f64,
        terms: T,
        settings: ModelSettings<D>,
        domain: Domain<D>,
        particles: Particles<D>,
    ) -> SimulationSetup<D, T> {
        let time_step = self.adaptive_time_step();
        self.setup(
            smoothing_length,
            terms,
            settings,
            domain,
            particles,
            time_step,
        )
    }

    /// The adaptive step with the default factors scaled by [`Scheme::time_step_scale`].
    pub fn adaptive_time_step(&self) -> TimeStepControl {
        TimeStepControl::Adaptive(TimeStepFactors::default().scaled(self.time_step_scale))
    }

    /// LAMMPS `pair_style sph/taitwater/morris` with `fix sph` and `fix sph/stationary` walls:
    /// Lucy kernel with support 2.6 Δx, continuity density, η = 0, fixed wall particles.
    pub fn lammps() -> Self {
        Self {
            name: "lammps-walls".into(),
            kernel: KernelChoice::Lucy,
            smoothing_ratio: SmoothingRatio::Fixed(1.3),
            wall_treatment: WallTreatment::FixedParticles,
            integrator: IntegratorChoice::LammpsVerlet,
            density_method: DensityMethod::Continuity,
            viscosity_regularisation: 0.0,
            time_step_scale: 1.0,
        }
    }

    /// The accurate default: quintic spline at h = Δx (viscous floor −0.02 % with
    /// η² = 1e-4 h²), Adami walls, continuity density, kick-drift-kick.
    pub fn adami() -> Self {
        Self {
            name: "adami-quintic".into(),
            kernel: KernelChoice::QuinticSpline,
            smoothing_ratio: SmoothingRatio::Fixed(1.0),
            wall_treatment: WallTreatment::Adami,
            integrator: IntegratorChoice::KickDriftKick,
            density_method: DensityMethod::Continuity,
            viscosity_regularisation: 1e-4,
            time_step_scale: 1.0,
        }
    }

    /// The common choice that shows the fixed-ratio floor: Wendland C2 at h = 1.3 Δx with Adami
    /// walls. Its viscous operator on a sliding lattice is 2.6 % low with η² = 1e-4 h² (lattice
    /// sums), so its error stalls there however fine the particles.
    pub fn wendland_fixed() -> Self {
        Self {
            name: "adami-wendland-c2".into(),
            kernel: KernelChoice::WendlandC2,
            smoothing_ratio: SmoothingRatio::Fixed(1.3),
            ..Self::adami()
        }
    }

    /// How to get under the floor: the same Wendland C2 with h/Δx growing as (N/10)^(1/3) from
    /// 1.3 at N = 10 (1.64 at 20, 2.06 at 40), so the neighbour count grows with resolution.
    pub fn adami_growing() -> Self {
        Self {
            name: "adami-wendland-c2-growing".into(),
            smoothing_ratio: SmoothingRatio::Growing {
                base: 1.3,
                reference_resolution: 10,
                exponent: 1.0 / 3.0,
            },
            ..Self::wendland_fixed()
        }
    }

    /// The LAMMPS deck's step as a fraction of Δx²/ν (`timestep` 0.15 Δx²/ν, rounded so an
    /// output interval is a whole number of steps).
    pub const LAMMPS_STEP_FRACTION: f64 = 0.15;

    /// The LAMMPS deck's rule: dt = `interval` / round(`interval` / (`fraction` Δx²/ν)), so
    /// that `interval` is a whole number of steps (at least one).
    pub fn viscous_fraction_step(
        fraction: f64,
        interval: f64,
        spacing: f64,
        viscosity: f64,
    ) -> f64 {
        let per_output = (interval / (fraction * spacing * spacing / viscosity))
            .round()
            .max(1.0);
        interval / per_output
    }

    /// The presets by name: `lammps`, `adami`, `adami-wendland-c2`, `adami-growing`.
    pub fn preset(name: &str) -> Option<Self> {
        match name {
            "lammps" | "lammps-walls" => Some(Self::lammps()),
            "adami" | "adami-quintic" => Some(Self::adami()),
            "adami-wendland-c2" | "wendland-fixed" => Some(Self::wendland_fixed()),
            "adami-growing" | "adami-wendland-c2-growing" => Some(Self::adami_growing()),
            _ => None,
        }
    }

    /// Names accepted by [`Scheme::preset`].
    pub const PRESET_NAMES: [&'static str; 4] =
        ["lammps", "adami", "adami-wendland-c2", "adami-growing"];

    /// Rejects choices that cannot run at `resolution`: h/Δx outside [0.5, 4], a negative
    /// viscosity regularisation, a non-positive time-step scale.
    pub fn validate(&self, resolution: usize) -> Result<(), ConfigError> {
        let ratio = self.smoothing_ratio.at(resolution);
        ConfigError::require_in_range(
            "scheme.smoothing_ratio (h/Δx)",
            ratio,
            0.5,
            4.0,
            "use 1.0 for the quintic spline, 1.2–2.0 for Wendland kernels, 1.3 for Lucy",
        )?;
        ConfigError::require_non_negative(
            "scheme.viscosity_regularisation (η²/h²)",
            self.viscosity_regularisation,
            "use 1e-4 (accurate) or 0.01 (Morris 1997); 0 reproduces LAMMPS",
        )?;
        ConfigError::require_positive(
            "scheme.time_step_scale",
            self.time_step_scale,
            "use 1 for the default factors; smaller is safer",
        )
    }

    /// Whether this scheme reproduces the LAMMPS set-up (fixed step 0.15 Δx²/ν as the deck).
    pub fn is_lammps(&self) -> bool {
        self.integrator == IntegratorChoice::LammpsVerlet
    }

    /// One line describing the choices.
    pub fn describe(&self, resolution: usize) -> String {
        format!(
            "{}: {} kernel, h/Δx = {:.3}, {} walls, {} density, {}, η²/h² = {}",
            self.name,
            self.kernel.name(),
            self.smoothing_ratio.at(resolution),
            self.wall_treatment.name(),
            match self.density_method {
                DensityMethod::Summation => "summation",
                DensityMethod::Continuity => "continuity",
            },
            self.integrator.name(),
            self.viscosity_regularisation
        )
    }
}
