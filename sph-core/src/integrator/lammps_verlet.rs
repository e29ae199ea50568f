//! The integrator of LAMMPS `fix sph` (and `fix sph/stationary` for walls).

use super::{RateCache, RateModel, StateView, TimeIntegrator};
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
        self.extrapolated_velocity.clear();
        for (k, rate) in rates.iter().enumerate() {
            particles.density[k] += rate.density_rate * half;
            particles.energy[k] += rate.energy_rate * half;
            self.extrapolated_velocity
                .push(particles.velocity[k] + rate.acceleration * dt);
            particles.velocity[k] += rate.acceleration * half;
            let velocity = particles.velocity[k];
            particles.position[k] += velocity * dt;
        }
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
        for (k, rate) in self.cache.rates.iter().enumerate() {
            particles.velocity[k] += rate.acceleration * half;
            particles.density[k] += rate.density_rate * half;
            particles.energy[k] += rate.energy_rate * half;
        }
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
