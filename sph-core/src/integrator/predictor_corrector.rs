//! Predictor-corrector (Monaghan 1989), second order, two rate evaluations per step.

use super::{RateCache, RateModel, StateScratch, StateView, TimeIntegrator};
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
        predicted.position.clear();
        predicted.velocity.clear();
        predicted.density.clear();
        predicted.energy.clear();
        for (k, rate) in self.cache.rates.iter().enumerate() {
            predicted
                .position
                .push(particles.position[k] + particles.velocity[k] * half);
            predicted
                .velocity
                .push(particles.velocity[k] + rate.acceleration * half);
            predicted
                .density
                .push(particles.density[k] + rate.density_rate * half);
            predicted
                .energy
                .push(particles.energy[k] + rate.energy_rate * half);
        }
        model.wrap_positions(&mut predicted.position);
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
        for (k, rate) in self.cache.rates.iter().enumerate() {
            let old_velocity = particles.velocity[k];
            let new_velocity = old_velocity + rate.acceleration * dt;
            particles.velocity[k] = new_velocity;
            particles.position[k] += (old_velocity + new_velocity) * half;
            particles.density[k] += rate.density_rate * dt;
            particles.energy[k] += rate.energy_rate * dt;
        }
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
