//! The integrator of LAMMPS `fix sph` (and `fix sph/stationary` for walls).

use rayon::prelude::*;

use super::{RateCache, RateModel, StateView, TimeIntegrator, kick_density_and_energy};
use crate::PARTICLES_PER_TASK;
use crate::dimension::Vector;
use crate::particles::Particles;
use crate::terms::ParticleRate;

/// LAMMPS `fix sph`: ρ, e += ½dt·rate; v_est = v + dt·a; v += ½dt·a; x += dt·v; rates at
/// (x, v_est); v += ½dt·a; ρ, e += ½dt·rate. The velocity-dependent terms (viscosity,
/// continuity) see the extrapolated v_est, as LAMMPS's pair styles read `atom->vest`.
#[derive(Debug, Clone, Default)]
pub struct LammpsVerlet<const D: usize> {
    cache: RateCache<D>,
    extrapolated_velocity: Vec<Vector<D>>,
}

impl<const D: usize> TimeIntegrator<D> for LammpsVerlet<D> {
    fn name(&self) -> &'static str {
        "lammps-verlet"
    }
    fn order(&self) -> u32 {
        2
    }
    fn evaluations_per_step(&self) -> u32 {
        1
    }
    fn advance<M: RateModel<D>>(&mut self, particles: &mut Particles<D>, model: &mut M, dt: f64) {
        self.cache.ensure(particles, model);
        let half = 0.5 * dt;
        let rates = &self.cache.rates;
        let n = rates.len();
        self.extrapolated_velocity.resize(n, Vector::<D>::zeros());
        kick_density_and_energy(particles, rates, half);
        model.constrain_density(&mut particles.density, &particles.kind);
        particles
            .position
            .par_iter_mut()
            .zip(particles.velocity.par_iter_mut())
            .zip(self.extrapolated_velocity.par_iter_mut())
            .zip(rates.par_iter().zip(&particles.kind))
            .with_min_len(PARTICLES_PER_TASK)
            .for_each(|(((position, velocity), extrapolated), (rate, kind))| {
                *extrapolated = *velocity + rate.acceleration * dt;
                *velocity += rate.acceleration * half;
                *position += kind.drift_velocity(*velocity) * dt;
            });
        model.wrap_positions(&mut particles.position);
        model.rates(
            StateView {
                position: &particles.position,
                velocity: &self.extrapolated_velocity,
                density: &particles.density,
                energy: &particles.energy,
                mass: &particles.mass,
                kind: &particles.kind,
            },
            &mut self.cache.rates,
        );
        particles
            .velocity
            .par_iter_mut()
            .zip(&self.cache.rates)
            .with_min_len(PARTICLES_PER_TASK)
            .for_each(|(velocity, rate)| *velocity += rate.acceleration * half);
        kick_density_and_energy(particles, &self.cache.rates, half);
        model.constrain_density(&mut particles.density, &particles.kind);
    }
    fn last_rates(&self) -> &[ParticleRate<D>] {
        &self.cache.rates
    }
    fn gather(&mut self, indices: &[u32]) {
        self.cache.gather(indices);
    }
    fn invalidate(&mut self) {
        self.cache.valid = false;
    }
}
