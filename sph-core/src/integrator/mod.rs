//! Time integrators behind one trait, each tested for its order on an ODE with a known
//! solution (a harmonic oscillator), so the SPH model and the integrator are checked apart.

mod kick_drift_kick;
mod lammps_verlet;
mod predictor_corrector;

pub use kick_drift_kick::KickDriftKick;
pub use lammps_verlet::LammpsVerlet;
pub use predictor_corrector::PredictorCorrector;

use rayon::prelude::*;

use crate::PARTICLES_PER_TASK;
use crate::dimension::Vector;
use crate::neighbor_grid::Domain;
use crate::particles::{ParticleKind, Particles, gather_into};
use crate::terms::ParticleRate;

/// The state a rate evaluation sees. Integrators may pass intermediate values (a predicted
/// position, LAMMPS's extrapolated velocity) instead of the particles' own.
#[derive(Debug, Clone, Copy)]
pub struct StateView<'a, const D: usize> {
    /// Positions, m.
    pub position: &'a [Vector<D>],
    /// Velocities, m/s.
    pub velocity: &'a [Vector<D>],
    /// Densities, kg/m^D.
    pub density: &'a [f64],
    /// Specific internal energies, J/kg.
    pub energy: &'a [f64],
    /// Masses, kg.
    pub mass: &'a [f64],
    /// Fluid or wall.
    pub kind: &'a [ParticleKind],
}

/// Something that turns a state into time derivatives: the SPH model, or a test ODE.
pub trait RateModel<const D: usize> {
    /// Fills `rates` (one entry per particle) for `state`.
    fn rates(&mut self, state: StateView<'_, D>, rates: &mut Vec<ParticleRate<D>>);
    /// dρ/dt alone (the continuity rate), for schemes that advance density like a position.
    /// The default evaluates everything and keeps the density rates.
    fn density_rates(&mut self, state: StateView<'_, D>, density_rates: &mut Vec<f64>) {
        let mut rates = Vec::new();
        self.rates(state, &mut rates);
        density_rates.clear();
        density_rates.extend(rates.iter().map(|rate| rate.density_rate));
    }
    /// Like [`RateModel::rates`], for a state whose positions are those of the immediately
    /// preceding [`RateModel::density_rates`] call: the neighbour search and the interacting
    /// pairs that call found (with their kernel values) may be reused, and the density terms
    /// (which that call evaluated) may be skipped, leaving dρ/dt zero.
    fn rates_at_same_positions(
        &mut self,
        state: StateView<'_, D>,
        rates: &mut Vec<ParticleRate<D>>,
    ) {
        self.rates(state, rates);
    }
    /// Wraps positions into the periodic box after a drift (into [`RateModel::periodic_domain`]).
    fn wrap_positions(&self, positions: &mut [Vector<D>]) {
        if let Some(domain) = self.periodic_domain() {
            positions
                .par_iter_mut()
                .with_min_len(PARTICLES_PER_TASK)
                .for_each(|position| domain.wrap(position));
        }
    }
    /// The domain positions wrap in when it has a periodic axis (`None`: nothing wraps);
    /// [`RateModel::wrap_positions`] applies it.
    fn periodic_domain(&self) -> Option<Domain<D>> {
        None
    }
    /// Whether the rates' extra vector ([`ParticleRate::auxiliary`]) is the transport
    /// acceleration â of [`crate::terms::TransportVelocity`], so that an integrator that can
    /// drifts the particles with ṽ = v + ½dt·â (default: no).
    fn drifts_with_transport_velocity(&self) -> bool {
        false
    }
    /// Applies the model's bound on the density after an integrator changed it (the
    /// [`crate::model::ModelSettings::density_floor`]; default: no bound).
    fn constrain_density(&self, _density: &mut [f64], _kind: &[ParticleKind]) {}
}

/// A time integrator. It keeps the rates of its last evaluation so kick-drift-kick schemes
/// need one evaluation per step.
pub trait TimeIntegrator<const D: usize>: Send {
    /// Name as scene files spell it.
    fn name(&self) -> &'static str;
    /// Design order of accuracy.
    fn order(&self) -> u32;
    /// Rate evaluations per step (after the first).
    fn evaluations_per_step(&self) -> u32;
    /// Advances `particles` by `dt`.
    fn advance<M: RateModel<D>>(&mut self, particles: &mut Particles<D>, model: &mut M, dt: f64);
    /// The rates of the last evaluation (at the end of the last step where the scheme has them).
    fn last_rates(&self) -> &[ParticleRate<D>];
    /// Reorders or drops cached per-particle data with the particles (see [`Particles::gather`]).
    fn gather(&mut self, indices: &[u32]);
    /// Forgets cached rates (after the state was changed from outside).
    fn invalidate(&mut self);
}

/// The integrators as one value, for run-time choice from a scene file.
#[derive(Debug, Clone)]
pub enum AnyIntegrator<const D: usize> {
    /// Velocity Verlet.
    KickDriftKick(KickDriftKick<D>),
    /// LAMMPS `fix sph`.
    LammpsVerlet(LammpsVerlet<D>),
    /// Monaghan's predictor-corrector.
    PredictorCorrector(PredictorCorrector<D>),
}

/// Which integrator, as a value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum IntegratorChoice {
    /// Velocity Verlet (kick-drift-kick).
    KickDriftKick,
    /// LAMMPS `fix sph`.
    LammpsVerlet,
    /// Predictor-corrector (midpoint).
    PredictorCorrector,
}

impl IntegratorChoice {
    /// All choices.
    pub const ALL: [IntegratorChoice; 3] = [
        IntegratorChoice::KickDriftKick,
        IntegratorChoice::LammpsVerlet,
        IntegratorChoice::PredictorCorrector,
    ];
    /// Builds the integrator.
    pub fn build<const D: usize>(self) -> AnyIntegrator<D> {
        match self {
            IntegratorChoice::KickDriftKick => {
                AnyIntegrator::KickDriftKick(KickDriftKick::default())
            }
            IntegratorChoice::LammpsVerlet => AnyIntegrator::LammpsVerlet(LammpsVerlet::default()),
            IntegratorChoice::PredictorCorrector => {
                AnyIntegrator::PredictorCorrector(PredictorCorrector::default())
            }
        }
    }
    /// Name as scene files spell it.
    pub fn name(self) -> &'static str {
        match self {
            IntegratorChoice::KickDriftKick => "kick-drift-kick",
            IntegratorChoice::LammpsVerlet => "lammps-verlet",
            IntegratorChoice::PredictorCorrector => "predictor-corrector",
        }
    }
}

macro_rules! dispatch {
    ($self:ident, $inner:ident => $body:expr) => {
        match $self {
            AnyIntegrator::KickDriftKick($inner) => $body,
            AnyIntegrator::LammpsVerlet($inner) => $body,
            AnyIntegrator::PredictorCorrector($inner) => $body,
        }
    };
}

impl<const D: usize> TimeIntegrator<D> for AnyIntegrator<D> {
    fn name(&self) -> &'static str {
        dispatch!(self, inner => inner.name())
    }
    fn order(&self) -> u32 {
        dispatch!(self, inner => inner.order())
    }
    fn evaluations_per_step(&self) -> u32 {
        dispatch!(self, inner => inner.evaluations_per_step())
    }
    fn advance<M: RateModel<D>>(&mut self, particles: &mut Particles<D>, model: &mut M, dt: f64) {
        dispatch!(self, inner => inner.advance(particles, model, dt))
    }
    fn last_rates(&self) -> &[ParticleRate<D>] {
        dispatch!(self, inner => inner.last_rates())
    }
    fn gather(&mut self, indices: &[u32]) {
        dispatch!(self, inner => inner.gather(indices))
    }
    fn invalidate(&mut self) {
        dispatch!(self, inner => inner.invalidate())
    }
}

/// Rates cached between steps, with their validity.
#[derive(Debug, Clone, Default)]
pub(crate) struct RateCache<const D: usize> {
    pub(crate) rates: Vec<ParticleRate<D>>,
    pub(crate) valid: bool,
    scratch: Vec<ParticleRate<D>>,
}

impl<const D: usize> RateCache<D> {
    pub(crate) fn gather(&mut self, indices: &[u32]) {
        if self.valid && self.rates.len() >= indices.len() {
            gather_into(&mut self.rates, indices, &mut self.scratch);
        } else {
            self.valid = false;
        }
    }
    /// Evaluates the rates at the particles' own state unless the cache holds them.
    pub(crate) fn ensure<M: RateModel<D>>(&mut self, particles: &Particles<D>, model: &mut M) {
        if !self.valid || self.rates.len() != particles.len() {
            model.rates(view(particles), &mut self.rates);
            self.valid = true;
        }
    }
}

/// The particles' own state as a [`StateView`].
pub fn view<const D: usize>(particles: &Particles<D>) -> StateView<'_, D> {
    StateView {
        position: &particles.position,
        velocity: &particles.velocity,
        density: &particles.density,
        energy: &particles.energy,
        mass: &particles.mass,
        kind: &particles.kind,
    }
}

/// Scratch copies of the state for schemes that evaluate rates at intermediate states.
#[derive(Debug, Clone, Default)]
pub(crate) struct StateScratch<const D: usize> {
    pub(crate) position: Vec<Vector<D>>,
    pub(crate) velocity: Vec<Vector<D>>,
    pub(crate) density: Vec<f64>,
    pub(crate) energy: Vec<f64>,
}

/// ρ += dt·dρ/dt, e += dt·de/dt.
pub(super) fn kick_density_and_energy<const D: usize>(
    particles: &mut Particles<D>,
    rates: &[ParticleRate<D>],
    dt: f64,
) {
    particles
        .density
        .par_iter_mut()
        .zip(particles.energy.par_iter_mut())
        .zip(rates)
        .with_min_len(PARTICLES_PER_TASK)
        .for_each(|((density, energy), rate)| {
            *density += rate.density_rate * dt;
            *energy += rate.energy_rate * dt;
        });
}

#[cfg(test)]
mod tests;
