//! What a run does to the particles between solver steps, outside the pair loops (particle
//! shifting): a hook the time loop calls after every successful step. The hooks are built
//! here, for the dimension of the run, so that their loops are compiled (and optimised) in
//! this crate whoever drives them.

use std::any::Any;

use sph_core::ConfigError;
use sph_core::kernel::KernelChoice;
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Stepper;

use crate::hard::particle_shifting::ParticleShifting;
use crate::kernel_dispatch::AnyKernel;

/// An action after every step.
pub trait StepHook<const D: usize> {
    /// Acts on `simulation` after a step of `dt`; a hook that changes the particles forgets
    /// the integrator's cached rates.
    fn after_step(&mut self, simulation: &mut dyn Stepper<D>, dt: f64);
}

/// Particle shifting with its kernel.
struct Shifting<const D: usize> {
    shifting: ParticleShifting<D>,
    kernel: AnyKernel<D>,
}

impl<const D: usize> StepHook<D> for Shifting<D> {
    fn after_step(&mut self, simulation: &mut dyn Stepper<D>, dt: f64) {
        self.shifting
            .apply(simulation.particles_mut(), &self.kernel, dt);
        simulation.invalidate_rates();
    }
}

/// The shifting set-up of one dimension.
struct ShiftingSetup<const D: usize> {
    coefficient: f64,
    domain: Domain<D>,
    kernel: KernelChoice,
    smoothing_length: f64,
}

/// Particle shifting (Skillen et al. 2013, [`ParticleShifting`]) with coefficient
/// `coefficient` over `domain`, with the run's kernel at `smoothing_length`.
pub fn particle_shifting<const D: usize>(
    coefficient: f64,
    domain: Domain<D>,
    kernel: KernelChoice,
    smoothing_length: f64,
) -> Result<Box<dyn StepHook<D>>, ConfigError> {
    let setup: Box<dyn Any> = Box::new(ShiftingSetup {
        coefficient,
        domain,
        kernel,
        smoothing_length,
    });
    // Built by the function of its dimension, compiled here (see `FlowSetup::build`).
    let built: Box<dyn Any> = match setup.downcast::<ShiftingSetup<2>>() {
        Ok(setup) => Box::new(shifting_2d(*setup)?),
        Err(setup) => match setup.downcast::<ShiftingSetup<3>>() {
            Ok(setup) => Box::new(shifting_3d(*setup)?),
            Err(_) => unreachable!("a dimension other than 2 or 3 does not compile"),
        },
    };
    Ok(*built
        .downcast::<Box<dyn StepHook<D>>>()
        .expect("the hook of the set-up's dimension"))
}

fn shifting_2d(setup: ShiftingSetup<2>) -> Result<Box<dyn StepHook<2>>, ConfigError> {
    shifting(setup)
}

fn shifting_3d(setup: ShiftingSetup<3>) -> Result<Box<dyn StepHook<3>>, ConfigError> {
    shifting(setup)
}

fn shifting<const D: usize>(setup: ShiftingSetup<D>) -> Result<Box<dyn StepHook<D>>, ConfigError> {
    let kernel = AnyKernel::<D>::new(setup.kernel, setup.smoothing_length);
    let support = sph_core::kernel::Kernel::support_radius(&kernel);
    Ok(Box::new(Shifting {
        shifting: ParticleShifting::new(setup.coefficient, setup.domain, support)?,
        kernel,
    }))
}
