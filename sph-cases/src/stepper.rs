//! A simulation with its kernel chosen at run time, boxed as a [`Stepper`]: the pair loops
//! are compiled here, once per kernel and dimension for each term set ([`FlowTerms`],
//! [`ThermalTerms`]), and every case and the scene runner drive them through the box.

use sph_core::ConfigError;
use sph_core::Particles;
use sph_core::integrator::IntegratorChoice;
use sph_core::kernel::{Kernel, KernelChoice};
use sph_core::model::{Model, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::{Simulation, Stepper};
use sph_core::terms::PairTerm;
use sph_core::time_step::TimeStepControl;

use crate::kernel_dispatch::{KernelVisitor, with_kernel};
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

impl<const D: usize, T: PairTerm<D> + 'static> SimulationSetup<D, T> {
    /// The simulation, boxed.
    pub fn build(self) -> Result<Box<dyn Stepper<D>>, ConfigError> {
        with_kernel::<D, _>(self.kernel, self.smoothing_length, Build { setup: self })
    }
}

struct Build<const D: usize, T> {
    setup: SimulationSetup<D, T>,
}

impl<const D: usize, T: PairTerm<D> + 'static> KernelVisitor<D> for Build<D, T> {
    type Output = Result<Box<dyn Stepper<D>>, ConfigError>;
    fn visit<K: Kernel<D> + 'static>(self, kernel: K) -> Self::Output {
        let setup = self.setup;
        let model = Model::new(kernel, setup.terms, setup.settings, setup.domain)?;
        Ok(Box::new(Simulation::new(
            setup.particles,
            model,
            setup.integrator.build::<D>(),
            setup.time_step,
        )))
    }
}
