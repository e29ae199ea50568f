//! A simulation with its kernel chosen at run time, boxed as a [`Stepper`]: the pair loops
//! are compiled here and nowhere else — for isothermal flow ([`FlowTerms`]) once per shipped
//! kernel and dimension, for flows with internal energy ([`ThermalTerms`]) once — and every
//! case and the scene runner drive them through the box.

use std::any::Any;

use sph_core::ConfigError;
use sph_core::Particles;
use sph_core::integrator::IntegratorChoice;
use sph_core::kernel::{Kernel, KernelChoice, Lucy, QuinticSpline, WendlandC2};
use sph_core::model::{Model, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::{Simulation, Stepper};
use sph_core::terms::PairTerm;
use sph_core::time_step::TimeStepControl;

use crate::kernel_dispatch::AnyKernel;
use crate::term_sets::{FlowTerms, ThermalTerms};

/// An isothermal flow's simulation.
pub type FlowSetup<const D: usize> = SimulationSetup<D, FlowTerms<D>>;

/// The simulation of a flow that carries internal energy.
pub type ThermalSetup<const D: usize> = SimulationSetup<D, ThermalTerms>;

/// Everything a simulation is made of but its kernel type.
#[derive(Debug, Clone)]
pub struct SimulationSetup<const D: usize, T> {
    /// The kernel.
    pub kernel: KernelChoice,
    /// Its smoothing length h, m.
    pub smoothing_length: f64,
    /// The pair terms.
    pub terms: T,
    /// Equation of state, density method, walls, body force, …
    pub settings: ModelSettings<D>,
    /// The box and its periodic axes.
    pub domain: Domain<D>,
    /// The particles at t = 0.
    pub particles: Particles<D>,
    /// The integrator.
    pub integrator: IntegratorChoice,
    /// How the step is chosen.
    pub time_step: TimeStepControl,
}

impl<const D: usize> FlowSetup<D> {
    /// The simulation, boxed. The kernels of the shipped scenes and presets (Lucy, Wendland
    /// C2, quintic spline) have pair loops compiled for them; the cubic spline and Wendland
    /// C4 run through [`AnyKernel`] (the same values, a match per kernel evaluation).
    pub fn build(self) -> Result<Box<dyn Stepper<D>>, ConfigError> {
        // A generic caller in another crate would compile (and optimise) the pair loops again:
        // hand the set-up to the function of its dimension, compiled here once.
        let setup: Box<dyn Any> = Box::new(self);
        let built: Box<dyn Any> = match setup.downcast::<FlowSetup<2>>() {
            Ok(setup) => Box::new(build_flow_2d(*setup)?),
            Err(setup) => match setup.downcast::<FlowSetup<3>>() {
                Ok(setup) => Box::new(build_flow_3d(*setup)?),
                Err(_) => unreachable!("a dimension other than 2 or 3 does not compile"),
            },
        };
        Ok(*built
            .downcast::<Box<dyn Stepper<D>>>()
            .expect("the simulation of the set-up's dimension"))
    }
}

impl ThermalSetup<2> {
    /// The simulation, boxed; every kernel runs through [`AnyKernel`] (the flows with internal
    /// energy are small: one set of pair loops serves them all).
    pub fn build(self) -> Result<Box<dyn Stepper<2>>, ConfigError> {
        let kernel = AnyKernel::<2>::new(self.kernel, self.smoothing_length);
        boxed(self, kernel)
    }
}

fn build_flow_2d(setup: FlowSetup<2>) -> Result<Box<dyn Stepper<2>>, ConfigError> {
    build_flow(setup)
}

fn build_flow_3d(setup: FlowSetup<3>) -> Result<Box<dyn Stepper<3>>, ConfigError> {
    build_flow(setup)
}

fn build_flow<const D: usize>(setup: FlowSetup<D>) -> Result<Box<dyn Stepper<D>>, ConfigError> {
    let h = setup.smoothing_length;
    match setup.kernel {
        KernelChoice::Lucy => boxed(setup, Lucy::<D>::new(h)),
        KernelChoice::WendlandC2 => boxed(setup, WendlandC2::<D>::new(h)),
        KernelChoice::QuinticSpline => boxed(setup, QuinticSpline::<D>::new(h)),
        KernelChoice::CubicSpline | KernelChoice::WendlandC4 => {
            let kernel = AnyKernel::<D>::new(setup.kernel, h);
            boxed(setup, kernel)
        }
    }
}

fn boxed<const D: usize, K: Kernel<D> + 'static, T: PairTerm<D> + 'static>(
    setup: SimulationSetup<D, T>,
    kernel: K,
) -> Result<Box<dyn Stepper<D>>, ConfigError> {
    let model = Model::new(kernel, setup.terms, setup.settings, setup.domain)?;
    if sph_core::integrator::RateModel::drifts_with_transport_velocity(&model)
        && setup.integrator != IntegratorChoice::KickDriftKick
    {
        return Err(ConfigError::new(
            "integrator",
            setup.integrator.name(),
            "kick-drift-kick with the transport velocity (the only integrator that drifts \
             with it)",
            "use kick-drift-kick, or switch the transport velocity off",
        ));
    }
    Ok(Box::new(Simulation::new(
        setup.particles,
        model,
        setup.integrator.build::<D>(),
        setup.time_step,
    )))
}
