//! Predictor-corrector (Monaghan 1989), second order, two rate evaluations per step.

use rayon::prelude::*;

use super::{
    RateCache, RateModel, StateScratch, StateView, TimeIntegrator, kick_density_and_energy,
};
use crate::PARTICLES_PER_TASK;
use crate::dimension::Vector;
use crate::particles::Particles;
use crate::terms::ParticleRate;

/// Monaghan (1989): predict to the half step with the rates at n (x*, v*, ρ*, e* = · + ½dt·rate),
/// evaluate the rates there, then correct: v' = v + dt·a*, ρ' = ρ + dt·dρ*, e' likewise,
/// x' = x + ½dt·(v + v').
#[derive(Debug, Clone, Default)]
pub struct PredictorCorrector<const D: usize> {
    cache: RateCache<D>,
    predicted: StateScratch<D>,
}

impl<const D: usize> TimeIntegrator<D> for PredictorCorrector<D> {
    fn name(&self) -> &'static str {
        "predictor-corrector"
    }
    fn order(&self) -> u32 {
        2
    }
    fn evaluations_per_step(&self) -> u32 {
        2
    }
    fn advance<M: RateModel<D>>(&mut self, particles: &mut Particles<D>, model: &mut M, dt: f64) {
        self.cache.ensure(particles, model);
        let half = 0.5 * dt;
        let predicted = &mut self.predicted;
        let n = particles.len();
        predicted.position.resize(n, Vector::<D>::zeros());
        predicted.velocity.resize(n, Vector::<D>::zeros());
        predicted.density.resize(n, 0.0);
        predicted.energy.resize(n, 0.0);
        let rates = &self.cache.rates;
        predicted
            .position
            .par_iter_mut()
            .zip(predicted.velocity.par_iter_mut())
            .zip(particles.position.par_iter().zip(&particles.velocity))
            .zip(rates.par_iter().zip(&particles.kind))
            .with_min_len(PARTICLES_PER_TASK)
            .for_each(
                |(((position, velocity), (old_position, old_velocity)), (rate, kind))| {
                    *position = old_position + kind.drift_velocity(*old_velocity) * half;
                    *velocity = old_velocity + rate.acceleration * half;
                },
            );
        predicted
            .density
            .par_iter_mut()
            .zip(predicted.energy.par_iter_mut())
            .zip(particles.density.par_iter().zip(&particles.energy))
            .zip(rates)
            .with_min_len(PARTICLES_PER_TASK)
            .for_each(|(((density, energy), (old_density, old_energy)), rate)| {
                *density = old_density + rate.density_rate * half;
                *energy = old_energy + rate.energy_rate * half;
            });
        model.wrap_positions(&mut predicted.position);
        model.constrain_density(&mut predicted.density, &particles.kind);
        model.rates(
            StateView {
                position: &predicted.position,
                velocity: &predicted.velocity,
                density: &predicted.density,
                energy: &predicted.energy,
                mass: &particles.mass,
                kind: &particles.kind,
            },
            &mut self.cache.rates,
        );
        particles
            .position
            .par_iter_mut()
            .zip(particles.velocity.par_iter_mut())
            .zip(self.cache.rates.par_iter().zip(&particles.kind))
            .with_min_len(PARTICLES_PER_TASK)
            .for_each(|((position, velocity), (rate, kind))| {
                let old_velocity = *velocity;
                let new_velocity = old_velocity + rate.acceleration * dt;
                *velocity = new_velocity;
                *position += kind.drift_velocity(old_velocity + new_velocity) * half;
            });
        kick_density_and_energy(particles, &self.cache.rates, dt);
        model.constrain_density(&mut particles.density, &particles.kind);
        model.wrap_positions(&mut particles.position);
        // The cached rates belong to the midpoint, not to the new state.
        self.cache.valid = false;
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
