//! The two sets of pair terms that every case and every scene runs with.
//!
//! A term a run does not use is `None` and costs one predictable branch per pair, so the pair
//! loops are compiled for each set (in [`crate::stepper`]), not once per case: that is what
//! keeps the build in minutes. The order of the members is the order in which a pair's
//! contributions are added, the same for every case.
//!
//! - [`FlowTerms`]: isothermal flow (continuity, pressure gradient, Morris viscosity, Monaghan
//!   artificial viscosity, δ-SPH in its plain and hydrostatic forms, a background pressure,
//!   the transport velocity's background-pressure acceleration, the kernel gradient
//!   correction of the pressure gradient);
//! - [`ThermalTerms`]: flows that carry internal energy (the energy equation with its
//!   artificial-viscosity heating, heat conduction). The energy rate's scatter is only paid
//!   by runs of this set.

use sph_core::terms::{
    ArtificialViscosity, BackgroundPressure, Continuity, DensityDiffusion, EnergyEquation,
    HydrostaticDensityDiffusion, KernelGradientCorrection, MorrisViscosity, PressureGradient,
    RegularisedHeatConduction, TransportVelocity,
};

/// The pair terms of an isothermal flow, in the order their contributions are added.
pub type FlowTerms<const D: usize> = (
    Option<Continuity>,
    PressureGradient,
    Option<MorrisViscosity>,
    Option<ArtificialViscosity>,
    Option<DensityDiffusion>,
    Option<HydrostaticDensityDiffusion<D>>,
    Option<PressureVariants>,
);

/// The rarely used pressure-side terms of [`FlowTerms`] behind one switch: a run that uses
/// none of them pays one predictable branch per pair for the three, not three.
pub type PressureVariants = (
    Option<BackgroundPressure>,
    Option<TransportVelocity>,
    Option<KernelGradientCorrection>,
);

/// The pair terms of a flow that carries internal energy.
pub type ThermalTerms = (
    Option<Continuity>,
    Option<PressureGradient>,
    Option<ArtificialViscosity>,
    Option<EnergyEquation>,
    Option<RegularisedHeatConduction>,
);

/// Which [`FlowTerms`] a run uses; what it leaves `None` adds nothing.
#[derive(Debug, Clone, Default)]
pub struct FlowTermChoice<const D: usize> {
    /// Continuity density (dρ/dt from the velocity divergence); `false` for summation density.
    pub continuity: bool,
    /// Morris et al. (1997) laminar viscosity.
    pub viscosity: Option<MorrisViscosity>,
    /// Monaghan artificial viscosity.
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// δ-SPH density diffusion (Molteni & Colagrossi 2009).
    pub density_diffusion: Option<DensityDiffusion>,
    /// δ-SPH with the hydrostatic part removed (Antuono et al. 2012).
    pub hydrostatic_density_diffusion: Option<HydrostaticDensityDiffusion<D>>,
    /// A uniform background pressure.
    pub background_pressure: Option<BackgroundPressure>,
    /// The transport-velocity formulation (Adami, Hu & Adams 2013): a background pressure
    /// that moves the particles, not their momentum (kick-drift-kick only).
    pub transport_velocity: Option<TransportVelocity>,
    /// The pressure gradient with the kernel gradient corrected (Bonet & Lok 1999).
    pub kernel_gradient_correction: bool,
}

impl<const D: usize> FlowTermChoice<D> {
    /// The terms as the pair loops take them.
    pub fn terms(self) -> FlowTerms<D> {
        (
            self.continuity.then_some(Continuity),
            PressureGradient,
            self.viscosity,
            self.artificial_viscosity,
            self.density_diffusion,
            self.hydrostatic_density_diffusion,
            (self.background_pressure.is_some()
                || self.transport_velocity.is_some()
                || self.kernel_gradient_correction)
                .then_some((
                    self.background_pressure,
                    self.transport_velocity,
                    self.kernel_gradient_correction
                        .then_some(KernelGradientCorrection),
                )),
        )
    }
}

/// Which [`ThermalTerms`] a run uses.
#[derive(Debug, Clone, Default)]
pub struct ThermalTermChoice {
    /// Continuity density; `false` for summation density.
    pub continuity: bool,
    /// The pressure gradient (off for pure conduction in a body at rest).
    pub pressure_gradient: bool,
    /// Monaghan artificial viscosity.
    pub artificial_viscosity: Option<ArtificialViscosity>,
    /// The energy equation.
    pub energy: Option<EnergyEquation>,
    /// Heat conduction (Cleary & Monaghan 1999, regularised).
    pub heat_conduction: Option<RegularisedHeatConduction>,
}

impl ThermalTermChoice {
    /// The terms as the pair loops take them.
    pub fn terms(self) -> ThermalTerms {
        (
            self.continuity.then_some(Continuity),
            self.pressure_gradient.then_some(PressureGradient),
            self.artificial_viscosity,
            self.energy,
            self.heat_conduction,
        )
    }
}
