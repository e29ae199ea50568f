//! What a run does to the particles between solver steps, outside the pair loops (particle
//! shifting, Shepard density re-initialisation): hooks the time loop calls after every
//! successful step. The hooks are built here, for the dimension of the run, so that their
//! loops are compiled (and optimised) in this crate whoever drives them.

use std::any::Any;

use sph_core::ConfigError;
use sph_core::kernel::{Kernel, KernelChoice};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Stepper;

use crate::density_reinitialisation::DensityReinitialisation;
use crate::kernel_dispatch::AnyKernel;
use crate::particle_shifting::ParticleShifting;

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

/// Shepard re-initialisation at every multiple of `every` steps.
struct Reinitialisation<const D: usize> {
    filter: DensityReinitialisation<D>,
    kernel: AnyKernel<D>,
    every: u64,
}

impl<const D: usize> StepHook<D> for Reinitialisation<D> {
    fn after_step(&mut self, simulation: &mut dyn Stepper<D>, _dt: f64) {
        if simulation.steps().is_multiple_of(self.every) {
            self.filter.apply(simulation.particles_mut(), &self.kernel);
            simulation.invalidate_rates();
        }
    }
}

/// Which hook.
#[derive(Debug, Clone, Copy)]
enum HookKind {
    Shifting { coefficient: f64 },
    Reinitialisation { every: u64 },
}

/// A hook's set-up in one dimension.
struct HookSetup<const D: usize> {
    kind: HookKind,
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
    build(HookSetup {
        kind: HookKind::Shifting { coefficient },
        domain,
        kernel,
        smoothing_length,
    })
}

/// Shepard density re-initialisation ([`DensityReinitialisation`]) every `every` steps over
/// `domain`, with the run's kernel at `smoothing_length`.
pub fn density_reinitialisation<const D: usize>(
    every: u64,
    domain: Domain<D>,
    kernel: KernelChoice,
    smoothing_length: f64,
) -> Result<Box<dyn StepHook<D>>, ConfigError> {
    if every == 0 {
        return Err(ConfigError::new(
            "every",
            every,
            "a whole number of steps ≥ 1",
            "e.g. 20; omit the re-initialisation for none",
        ));
    }
    build(HookSetup {
        kind: HookKind::Reinitialisation { every },
        domain,
        kernel,
        smoothing_length,
    })
}

fn build<const D: usize>(setup: HookSetup<D>) -> Result<Box<dyn StepHook<D>>, ConfigError> {
    let setup: Box<dyn Any> = Box::new(setup);
    // Built by the function of its dimension, compiled here (see `FlowSetup::build`).
    let built: Box<dyn Any> = match setup.downcast::<HookSetup<2>>() {
        Ok(setup) => Box::new(hook_2d(*setup)?),
        Err(setup) => match setup.downcast::<HookSetup<3>>() {
            Ok(setup) => Box::new(hook_3d(*setup)?),
            Err(_) => unreachable!("a dimension other than 2 or 3 does not compile"),
        },
    };
    Ok(*built
        .downcast::<Box<dyn StepHook<D>>>()
        .expect("the hook of the set-up's dimension"))
}

fn hook_2d(setup: HookSetup<2>) -> Result<Box<dyn StepHook<2>>, ConfigError> {
    hook(setup)
}

fn hook_3d(setup: HookSetup<3>) -> Result<Box<dyn StepHook<3>>, ConfigError> {
    hook(setup)
}

fn hook<const D: usize>(setup: HookSetup<D>) -> Result<Box<dyn StepHook<D>>, ConfigError> {
    let kernel = AnyKernel::<D>::new(setup.kernel, setup.smoothing_length);
    let support = kernel.support_radius();
    Ok(match setup.kind {
        HookKind::Shifting { coefficient } => Box::new(Shifting {
            shifting: ParticleShifting::new(coefficient, setup.domain, support)?,
            kernel,
        }),
        HookKind::Reinitialisation { every } => Box::new(Reinitialisation {
            filter: DensityReinitialisation::new(setup.domain, support)?,
            kernel,
            every,
        }),
    })
}
