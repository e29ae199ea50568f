//! Kick-drift-kick (velocity Verlet), second order, one rate evaluation per step.

use rayon::prelude::*;

use super::{RateCache, RateModel, StateView, TimeIntegrator};
use crate::PARTICLES_PER_TASK;
use crate::dimension::Vector;
use crate::particles::Particles;
use crate::terms::ParticleRate;

/// Velocity Verlet: v½ = v + ½dt·a(xⁿ); x' = x + dt·v½; ρ' = ρ + dt·(dρ/dt)(x', v½);
/// a' = a(x', v½, ρ'); v' = v½ + ½dt·a'; e is kicked like v. The rates at the end of a step
/// are reused at the start of the next.
///
/// With the transport-velocity formulation ([`crate::terms::TransportVelocity`], whose
/// background-pressure acceleration â is the rates' extra vector,
/// [`RateModel::drifts_with_transport_velocity`]) the particles drift with the transport
/// velocity ṽ½ = v½ + ½dt·â(xⁿ) (Adami, Hu & Adams 2013, §3.1), and the continuity density is
/// advanced with the divergence of ṽ½, the velocity the particles move with: with v½ it would
/// drift wherever ṽ and v differ in steady flow (next to walls, where â is balanced by a
/// steady v = −½dt·â; measured, the channel's density drifted 0.05 % per diffusion time and
/// its flow rate with it).
///
/// Density is advanced like a position (a drift with the half-step velocity), not kicked like
/// a velocity: kicking it in two half steps makes the acoustic (v, ρ) oscillation grow by
/// 1 + (ω dt)²/4 per step, which blew up a still-water tank in 150 steps at CFL 0.25.
#[derive(Debug, Clone, Default)]
pub struct KickDriftKick<const D: usize> {
    cache: RateCache<D>,
    density_rates: Vec<f64>,
    /// ṽ½ while the particles drift with the transport velocity.
    transport_velocity: Vec<Vector<D>>,
}

impl<const D: usize> TimeIntegrator<D> for KickDriftKick<D> {
    fn name(&self) -> &'static str {
        "kick-drift-kick"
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
        // Kick, drift and wrap in one loop.
        let domain = model.periodic_domain();
        let wrap = |position: &mut Vector<D>| {
            if let Some(domain) = &domain {
                domain.wrap(position);
            }
        };
        let transport = model.drifts_with_transport_velocity();
        if transport {
            self.transport_velocity
                .resize(particles.len(), Vector::<D>::zeros());
        }
        let kicked = particles
            .position
            .par_iter_mut()
            .zip(particles.velocity.par_iter_mut())
            .zip(particles.energy.par_iter_mut())
            .zip(self.cache.rates.par_iter().zip(&particles.kind))
            .with_min_len(PARTICLES_PER_TASK);
        if transport {
            kicked.zip(self.transport_velocity.par_iter_mut()).for_each(
                |((((position, velocity), energy), (rate, kind)), transport_velocity)| {
                    *velocity += rate.acceleration * half;
                    *energy += rate.energy_rate * half;
                    *transport_velocity = *velocity + rate.auxiliary * half;
                    *position += kind.drift_velocity(*transport_velocity) * dt;
                    wrap(position);
                },
            );
        } else {
            kicked.for_each(|(((position, velocity), energy), (rate, kind))| {
                *velocity += rate.acceleration * half;
                *energy += rate.energy_rate * half;
                *position += kind.drift_velocity(*velocity) * dt;
                wrap(position);
            });
        }
        model.density_rates(
            StateView {
                position: &particles.position,
                velocity: if transport {
                    &self.transport_velocity
                } else {
                    &particles.velocity
                },
                density: &particles.density,
                energy: &particles.energy,
                mass: &particles.mass,
                kind: &particles.kind,
            },
            &mut self.density_rates,
        );
        particles
            .density
            .par_iter_mut()
            .zip(&self.density_rates)
            .with_min_len(PARTICLES_PER_TASK)
            .for_each(|(density, rate)| *density += rate * dt);
        model.constrain_density(&mut particles.density, &particles.kind);
        model.rates_at_same_positions(
            StateView {
                position: &particles.position,
                velocity: &particles.velocity,
                density: &particles.density,
                energy: &particles.energy,
                mass: &particles.mass,
                kind: &particles.kind,
            },
            &mut self.cache.rates,
        );
        kick_velocity_and_energy(particles, &self.cache.rates, half);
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

/// v += dt·a, e += dt·de/dt.
fn kick_velocity_and_energy<const D: usize>(
    particles: &mut Particles<D>,
    rates: &[ParticleRate<D>],
    dt: f64,
) {
    particles
        .velocity
        .par_iter_mut()
        .zip(particles.energy.par_iter_mut())
        .zip(rates)
        .with_min_len(PARTICLES_PER_TASK)
        .for_each(|((velocity, energy), rate)| {
            *velocity += rate.acceleration * dt;
            *energy += rate.energy_rate * dt;
        });
}
