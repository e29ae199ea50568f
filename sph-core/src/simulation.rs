//! `Simulation`: particles + model + integrator + time-step control, advanced step by step.
//!
//! [`Simulation::step`] reads top to bottom: reorder by cell → choose dt → integrate (the model
//! evaluates neighbour search → density → pressure → wall values → pair terms → body force) →
//! sinks → checks. A broken step is returned as a [`StepError`], never a panic.

use rayon::prelude::*;

use crate::boundary::Sink;
use crate::dimension::Vector;
use crate::error::{StepError, StepFailure};
use crate::integrator::{AnyIntegrator, RateModel, TimeIntegrator};
use crate::kernel::Kernel;
use crate::model::Model;
use crate::particles::{GatherScratch, ParticleKind, Particles};
use crate::terms::{PairTerm, ParticleRate};
use crate::time_step::{TimeStepControl, TimeStepInputs, TimeStepLimit, adaptive_step};

/// Checks made after every step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepChecks<const D: usize> {
    /// Allowed fluid density ratio ρ/ρ0 (liquids only), e.g. (0.5, 1.5).
    pub density_ratio_band: Option<(f64, f64)>,
    /// Box the fluid must stay inside (walls enclose it); leaving it is a wall crossing.
    pub containment: Option<(Vector<D>, Vector<D>)>,
}

impl<const D: usize> Default for StepChecks<D> {
    fn default() -> Self {
        Self {
            density_ratio_band: Some((0.5, 1.5)),
            containment: None,
        }
    }
}

/// What one step did.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StepReport {
    /// Step number after this step.
    pub step: u64,
    /// Time after this step, s.
    pub time: f64,
    /// The step taken, s.
    pub dt: f64,
    /// The criterion that set it.
    pub limit: TimeStepLimit,
}

/// Fluid removed by sinks so far.
#[derive(Debug, Clone, Copy, Default, PartialEq)]
pub struct RemovedFluid {
    /// Particles removed.
    pub count: usize,
    /// Mass removed, kg.
    pub mass: f64,
}

/// A running scene.
#[derive(Debug, Clone)]
pub struct Simulation<const D: usize, K: Kernel<D>, T: PairTerm<D>, I = AnyIntegrator<D>> {
    /// The particles.
    pub particles: Particles<D>,
    /// The physics.
    pub model: Model<D, K, T>,
    /// The time integrator.
    pub integrator: I,
    /// How the step is chosen.
    pub time_step: TimeStepControl,
    /// Failure checks.
    pub checks: StepChecks<D>,
    /// Outlets.
    pub sinks: Vec<Sink<D>>,
    /// Reorder particles by cell every this many steps (0: never).
    pub reorder_interval: u64,
    time: f64,
    step: u64,
    removed: RemovedFluid,
    last_limit: TimeStepLimit,
    order_scratch: Vec<u32>,
    gather_scratch: GatherScratch<D>,
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>, I: TimeIntegrator<D>> Simulation<D, K, T, I> {
    /// A simulation at t = 0.
    pub fn new(
        particles: Particles<D>,
        model: Model<D, K, T>,
        integrator: I,
        time_step: TimeStepControl,
    ) -> Self {
        Self {
            particles,
            model,
            integrator,
            time_step,
            checks: StepChecks::default(),
            sinks: Vec::new(),
            reorder_interval: 25,
            time: 0.0,
            step: 0,
            removed: RemovedFluid::default(),
            last_limit: TimeStepLimit::Fixed,
            order_scratch: Vec::new(),
            gather_scratch: GatherScratch::default(),
        }
    }

    /// Simulated time, s.
    pub fn time(&self) -> f64 {
        self.time
    }

    /// Steps taken.
    pub fn steps(&self) -> u64 {
        self.step
    }

    /// Sets the clock and the step count of a run continued from a checkpoint, so that it
    /// reorders by cell at the same steps as the uninterrupted run.
    pub fn continue_from(&mut self, time: f64, steps: u64) {
        self.time = time;
        self.step = steps;
    }

    /// Fluid removed by sinks.
    pub fn removed(&self) -> RemovedFluid {
        self.removed
    }

    /// The limit that set the last step.
    pub fn last_limit(&self) -> TimeStepLimit {
        self.last_limit
    }

    /// The step the control would take now, and its limit (before output-time shortening).
    pub fn proposed_step(&self) -> (f64, TimeStepLimit) {
        match self.time_step {
            TimeStepControl::Fixed(dt) => (dt, TimeStepLimit::Fixed),
            TimeStepControl::Adaptive(factors) => {
                let settings = &self.model.settings;
                let reference_density = settings
                    .equation_of_state
                    .reference_density()
                    .unwrap_or(1.0);
                let fields = self.model.fields();
                // Maxima in parallel (exact in any order).
                let sound_speed = settings
                    .equation_of_state
                    .reference_sound_speed()
                    .unwrap_or_else(|| {
                        fields
                            .sound_speed
                            .par_iter()
                            .with_min_len(crate::PARTICLES_PER_TASK)
                            .copied()
                            .reduce(|| 0.0, f64::max)
                    });
                // |v|² of the fluid and |a|² of every particle, both maxima in one pass, and
                // one square root of each (√ is monotone: the bits of the largest norm). A
                // particle that drifts with the transport velocity also moves by ½dt²·â
                // (the extra vector), so â counts as an acceleration too.
                let rates = self.integrator.last_rates();
                let particles = &self.particles;
                let with_rates = rates.len() == particles.len();
                let transport = self.model.drifts_with_transport_velocity();
                let (speed_squared, acceleration_squared) = (0..particles.len())
                    .into_par_iter()
                    .with_min_len(crate::PARTICLES_PER_TASK)
                    .map(|k| {
                        let speed = if particles.kind[k] == ParticleKind::Fluid {
                            particles.velocity[k].norm_squared()
                        } else {
                            0.0
                        };
                        let acceleration = if !with_rates {
                            0.0
                        } else if transport {
                            let rate = &rates[k];
                            rate.acceleration
                                .norm_squared()
                                .max(rate.auxiliary.norm_squared())
                        } else {
                            rates[k].acceleration.norm_squared()
                        };
                        (speed, acceleration)
                    })
                    .reduce(|| (0.0, 0.0), |a, b| (a.0.max(b.0), a.1.max(b.1)));
                let max_speed = speed_squared.sqrt();
                let max_acceleration = if with_rates {
                    acceleration_squared.sqrt()
                } else {
                    settings.body_force.norm()
                };
                adaptive_step(
                    TimeStepInputs {
                        smoothing_length: self.model.kernel.smoothing_length(),
                        sound_speed,
                        max_speed,
                        diffusivity: self.model.terms.diffusivity(reference_density),
                        max_acceleration,
                    },
                    factors,
                )
            }
        }
    }

    /// Advances one step, at most to `limit_time`.
    ///
    /// The step runs on a thread of the rayon pool: called from another thread, it is
    /// handed to the global pool once, so that the step's parallel loops (a few dozen) split
    /// their work among the workers directly instead of each being handed over and waited
    /// for — a sleep and a wake-up each, which cost a small scene a quarter of its run time.
    pub fn step_until(&mut self, limit_time: f64) -> Result<StepReport, StepError> {
        if rayon::current_thread_index().is_some() {
            self.step_on_this_thread(limit_time)
        } else {
            rayon::scope(|_| self.step_on_this_thread(limit_time))
        }
    }

    fn step_on_this_thread(&mut self, limit_time: f64) -> Result<StepReport, StepError> {
        // Reorder by cell now and then, for memory locality in the pair loops.
        if self.reorder_interval > 0 && self.step.is_multiple_of(self.reorder_interval) {
            self.reorder_by_cell();
        }
        // Choose the step.
        let (mut dt, mut limit) = self.proposed_step();
        let remaining = limit_time - self.time;
        if remaining <= dt * (1.0 + 1e-9) {
            dt = remaining;
            if limit != TimeStepLimit::Fixed {
                limit = TimeStepLimit::OutputTime;
            }
        }
        // Integrate.
        self.integrator
            .advance(&mut self.particles, &mut self.model, dt);
        self.step += 1;
        self.time += dt;
        if (limit_time - self.time).abs() <= 1e-12 * dt.abs().max(f64::MIN_POSITIVE) {
            self.time = limit_time;
        }
        self.last_limit = limit;
        self.copy_derived_density();
        // Outlets, then failure checks.
        self.apply_sinks();
        self.check()?;
        Ok(StepReport {
            step: self.step,
            time: self.time,
            dt,
            limit,
        })
    }

    /// Advances to `end_time` exactly (the last step is shortened to land on it).
    pub fn advance_to(&mut self, end_time: f64) -> Result<(), StepError> {
        while end_time - self.time > 1e-12 * end_time.abs().max(1e-300) {
            self.step_until(end_time)?;
        }
        Ok(())
    }

    /// Sorts the particles by cell. An order that is already sorted is left alone (the gather
    /// would change nothing), and the model remaps its neighbour list rather than rebuilding it.
    fn reorder_by_cell(&mut self) {
        let grid = self.model.grid_mut();
        grid.rebuild(&self.particles.position);
        let order = grid.sorted_order();
        if order.iter().enumerate().all(|(k, &i)| i as usize == k) {
            return;
        }
        self.order_scratch.clear();
        self.order_scratch.extend_from_slice(order);
        self.particles
            .gather(&self.order_scratch, &mut self.gather_scratch);
        self.integrator.gather(&self.order_scratch);
        self.model.gather(&self.order_scratch);
    }

    /// Summation density and Adami wall density live in the model's fields; copy them into
    /// the particles so outputs and checks see them.
    fn copy_derived_density(&mut self) {
        use crate::boundary::WallTreatment;
        use crate::model::DensityMethod;
        let settings = self.model.settings;
        let fields = self.model.fields();
        if fields.density.len() != self.particles.len() {
            return;
        }
        let summation = settings.density_method == DensityMethod::Summation;
        let adami = settings.wall_treatment == WallTreatment::Adami;
        if !summation && !adami {
            return;
        }
        self.particles
            .density
            .par_iter_mut()
            .zip(&self.particles.kind)
            .zip(&fields.density)
            .with_min_len(crate::PARTICLES_PER_TASK)
            .for_each(|((density, kind), derived_density)| {
                let derived = match kind {
                    ParticleKind::Fluid => summation,
                    ParticleKind::Wall | ParticleKind::AnchoredWall => summation || adami,
                };
                if derived {
                    *density = *derived_density;
                }
            });
    }

    fn apply_sinks(&mut self) {
        if self.sinks.is_empty() {
            return;
        }
        self.order_scratch.clear();
        let mut removed = RemovedFluid::default();
        for k in 0..self.particles.len() {
            let fluid = self.particles.kind[k] == ParticleKind::Fluid;
            if fluid
                && self
                    .sinks
                    .iter()
                    .any(|sink| sink.contains(&self.particles.position[k]))
            {
                removed.count += 1;
                removed.mass += self.particles.mass[k];
            } else {
                self.order_scratch.push(k as u32);
            }
        }
        if removed.count > 0 {
            self.removed.count += removed.count;
            self.removed.mass += removed.mass;
            self.particles
                .gather(&self.order_scratch, &mut self.gather_scratch);
            self.integrator.gather(&self.order_scratch);
            self.model.gather(&self.order_scratch);
        }
    }

    /// The first failing particle in index order (the search runs in parallel; the answer
    /// does not depend on the thread count).
    fn check(&self) -> Result<(), StepError> {
        let context = CheckContext {
            particles: &self.particles,
            checks: &self.checks,
            reference_density: self.model.settings.equation_of_state.reference_density(),
            step: self.step,
            time: self.time,
        };
        // Chunks in parallel, each a branch-free scan (per-particle tasks cost more than the
        // checks); only a chunk with a failing particle runs the checks that name it.
        const CHUNK: usize = crate::PARTICLES_PER_TASK;
        let n = self.particles.len();
        match (0..n.div_ceil(CHUNK))
            .into_par_iter()
            .find_map_first(|chunk| {
                let range = chunk * CHUNK..((chunk + 1) * CHUNK).min(n);
                if context.passes(range.clone()) {
                    return None;
                }
                range
                    .into_iter()
                    .find_map(|k| context.check_particle(k).err())
            }) {
            Some(error) => Err(error),
            None => Ok(()),
        }
    }
}

/// A [`Simulation`] whose kernel, terms and integrator are chosen at run time, seen through
/// one vtable: what a driver needs to advance, observe, checkpoint and resume it. A call costs
/// one indirect jump per step, and the pair loops are compiled once, where the simulation is
/// boxed, not in every crate that drives one.
pub trait Stepper<const D: usize>: Send {
    /// The particles.
    fn particles(&self) -> &Particles<D>;
    /// The particles, to change from outside (a resumed state, a shifting step); call
    /// [`Stepper::invalidate_rates`] after changing them.
    fn particles_mut(&mut self) -> &mut Particles<D>;
    /// How the step is chosen.
    fn time_step(&self) -> TimeStepControl;
    /// Sets how the step is chosen.
    fn set_time_step(&mut self, control: TimeStepControl);
    /// The checks made after every step.
    fn checks_mut(&mut self) -> &mut StepChecks<D>;
    /// The outlets.
    fn sinks_mut(&mut self) -> &mut Vec<Sink<D>>;
    /// See [`Simulation::proposed_step`].
    fn proposed_step(&self) -> (f64, TimeStepLimit);
    /// See [`Simulation::step_until`].
    fn step_until(&mut self, limit_time: f64) -> Result<StepReport, StepError>;
    /// Simulated time, s.
    fn time(&self) -> f64;
    /// Steps taken.
    fn steps(&self) -> u64;
    /// See [`Simulation::continue_from`].
    fn continue_from(&mut self, time: f64, steps: u64);
    /// Fluid removed by sinks.
    fn removed(&self) -> RemovedFluid;
    /// The kernel's support radius, m.
    fn support_radius(&self) -> f64;
    /// The smoothing length h, m.
    fn smoothing_length(&self) -> f64;
    /// The integrator's cached rates (empty when it keeps none).
    fn last_rates(&self) -> &[ParticleRate<D>];
    /// Forgets the integrator's cached rates.
    fn invalidate_rates(&mut self);
    /// Evaluates and caches the rates at the current state with a step of zero length (it
    /// changes no particle).
    fn reevaluate_rates(&mut self);
    /// The rates at the current state, without advancing or caching them (the model's
    /// per-particle fields, such as an ideal gas's sound speed, are filled on the way).
    fn evaluate_rates(&mut self) -> Vec<ParticleRate<D>>;
    /// The positions the neighbour list was built at, if it is built.
    fn neighbour_list_reference(&self) -> Option<&[Vector<D>]>;
    /// Rebuilds the neighbour list at `positions`.
    fn rebuild_neighbour_list(&mut self, positions: &[Vector<D>]);
    /// Mean neighbours per fluid particle at the current positions.
    fn mean_neighbour_count(&mut self) -> f64;
    /// The pair terms' names.
    fn term_names(&self) -> Vec<&'static str>;
    /// Records from the next evaluation on the force the fluid exerts on each wall particle
    /// ([`Model::record_wall_forces`]); changes no result.
    fn record_wall_forces(&mut self);
    /// The force on each particle from the fluid at the last evaluation, N, in the particles'
    /// current order (zero for the fluid; empty unless recorded or before the first step).
    fn wall_forces(&self) -> &[Vector<D>];
    /// What the rates' extra vector holds, if a term writes it (see
    /// [`crate::terms::ParticleRate::auxiliary`]).
    fn auxiliary_name(&self) -> Option<&'static str>;
}

impl<const D: usize, K: Kernel<D>, T: PairTerm<D>, I: TimeIntegrator<D>> Stepper<D>
    for Simulation<D, K, T, I>
{
    fn particles(&self) -> &Particles<D> {
        &self.particles
    }
    fn particles_mut(&mut self) -> &mut Particles<D> {
        &mut self.particles
    }
    fn time_step(&self) -> TimeStepControl {
        self.time_step
    }
    fn set_time_step(&mut self, control: TimeStepControl) {
        self.time_step = control;
    }
    fn checks_mut(&mut self) -> &mut StepChecks<D> {
        &mut self.checks
    }
    fn sinks_mut(&mut self) -> &mut Vec<Sink<D>> {
        &mut self.sinks
    }
    fn proposed_step(&self) -> (f64, TimeStepLimit) {
        Simulation::proposed_step(self)
    }
    fn step_until(&mut self, limit_time: f64) -> Result<StepReport, StepError> {
        Simulation::step_until(self, limit_time)
    }
    fn time(&self) -> f64 {
        self.time
    }
    fn steps(&self) -> u64 {
        self.step
    }
    fn continue_from(&mut self, time: f64, steps: u64) {
        Simulation::continue_from(self, time, steps);
    }
    fn removed(&self) -> RemovedFluid {
        self.removed
    }
    fn support_radius(&self) -> f64 {
        self.model.kernel.support_radius()
    }
    fn smoothing_length(&self) -> f64 {
        self.model.kernel.smoothing_length()
    }
    fn last_rates(&self) -> &[ParticleRate<D>] {
        self.integrator.last_rates()
    }
    fn invalidate_rates(&mut self) {
        self.integrator.invalidate();
    }
    fn reevaluate_rates(&mut self) {
        self.integrator
            .advance(&mut self.particles, &mut self.model, 0.0);
    }
    fn evaluate_rates(&mut self) -> Vec<ParticleRate<D>> {
        evaluate_rates(&mut self.model, &self.particles)
    }
    fn neighbour_list_reference(&self) -> Option<&[Vector<D>]> {
        self.model.neighbour_list_reference()
    }
    fn rebuild_neighbour_list(&mut self, positions: &[Vector<D>]) {
        self.model.rebuild_neighbour_list(positions);
    }
    fn mean_neighbour_count(&mut self) -> f64 {
        self.model
            .mean_neighbour_count(&self.particles.position, &self.particles.kind)
    }
    fn term_names(&self) -> Vec<&'static str> {
        let mut names = Vec::new();
        self.model.terms.names(&mut names);
        names
    }
    fn auxiliary_name(&self) -> Option<&'static str> {
        self.model.auxiliary_name()
    }
    fn record_wall_forces(&mut self) {
        self.model.record_wall_forces();
    }
    fn wall_forces(&self) -> &[Vector<D>] {
        self.model.wall_forces()
    }
}

/// What the step checks read.
struct CheckContext<'a, const D: usize> {
    particles: &'a Particles<D>,
    checks: &'a StepChecks<D>,
    reference_density: Option<f64>,
    step: u64,
    time: f64,
}

impl<const D: usize> CheckContext<'_, D> {
    /// Whether every particle of `range` passes every check of
    /// [`CheckContext::check_particle`], without a branch (the two must agree: `passes(k..k + 1)
    /// == check_particle(k).is_ok()`). The fields are cut to the range first and zipped, so the
    /// scan indexes nothing and compiles to vector code.
    #[inline(always)]
    fn passes(&self, range: std::ops::Range<usize>) -> bool {
        let particles = self.particles;
        let fields = particles.position[range.clone()]
            .iter()
            .zip(&particles.velocity[range.clone()])
            .zip(&particles.density[range.clone()])
            .zip(&particles.energy[range.clone()])
            .zip(&particles.kind[range]);
        let band = match (self.checks.density_ratio_band, self.reference_density) {
            (Some(band), Some(rho0)) => Some((band, rho0)),
            _ => None,
        };
        let containment = self.checks.containment;
        fields.fold(
            true,
            |ok, ((((position, velocity), &density), &energy), &kind)| {
                let mut finite = density.is_finite() & energy.is_finite();
                for axis in 0..D {
                    finite &= position[axis].is_finite() & velocity[axis].is_finite();
                }
                let mut fluid_ok = true;
                if let Some(((low, high), rho0)) = band {
                    let ratio = density / rho0;
                    fluid_ok &= (ratio >= low) & (ratio <= high);
                }
                if let Some((lower, upper)) = containment {
                    for axis in 0..D {
                        fluid_ok &=
                            (position[axis] >= lower[axis]) & (position[axis] <= upper[axis]);
                    }
                }
                ok & finite & (fluid_ok | (kind != ParticleKind::Fluid))
            },
        )
    }

    /// The checks of particle k.
    fn check_particle(&self, k: usize) -> Result<(), StepError> {
        let particles = self.particles;
        let reference_density = self.reference_density;
        let fail = |k: usize, field: &str, failure: StepFailure, detail: String| StepError {
            step: self.step,
            time: self.time,
            particle: particles.id[k],
            field: field.to_string(),
            failure,
            detail,
        };
        let position = &particles.position[k];
        if !position.iter().all(|x| x.is_finite()) {
            return Err(fail(
                k,
                "position",
                StepFailure::NonFinite,
                format!("{:?}", position.as_slice()),
            ));
        }
        let velocity = &particles.velocity[k];
        if !velocity.iter().all(|x| x.is_finite()) {
            return Err(fail(
                k,
                "velocity",
                StepFailure::NonFinite,
                format!("{:?}", velocity.as_slice()),
            ));
        }
        let density = particles.density[k];
        if !density.is_finite() {
            return Err(fail(
                k,
                "density",
                StepFailure::NonFinite,
                density.to_string(),
            ));
        }
        if !particles.energy[k].is_finite() {
            return Err(fail(
                k,
                "energy",
                StepFailure::NonFinite,
                particles.energy[k].to_string(),
            ));
        }
        if particles.kind[k] != ParticleKind::Fluid {
            return Ok(());
        }
        if let (Some((low, high)), Some(rho0)) = (self.checks.density_ratio_band, reference_density)
        {
            let ratio = density / rho0;
            if !(low..=high).contains(&ratio) {
                return Err(fail(
                    k,
                    "density",
                    StepFailure::DensityOutOfBand,
                    format!("ρ/ρ0 = {ratio:.4} outside [{low}, {high}]"),
                ));
            }
        }
        if let Some((lower, upper)) = self.checks.containment {
            let inside =
                (0..D).all(|axis| position[axis] >= lower[axis] && position[axis] <= upper[axis]);
            if !inside {
                return Err(fail(
                    k,
                    "position",
                    StepFailure::ThroughWall,
                    format!(
                        "{:?} outside the walls' box {:?}–{:?}",
                        position.as_slice(),
                        lower.as_slice(),
                        upper.as_slice()
                    ),
                ));
            }
        }
        Ok(())
    }
}

/// Evaluates the model's rates at the particles' current state (for diagnostics and tests).
pub fn evaluate_rates<const D: usize, K: Kernel<D>, T: PairTerm<D>>(
    model: &mut Model<D, K, T>,
    particles: &Particles<D>,
) -> Vec<crate::terms::ParticleRate<D>> {
    let mut rates = Vec::new();
    model.rates(crate::integrator::view(particles), &mut rates);
    rates
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Particles that each fail (or pass) one check: every finite field, the density band,
    /// the containment box, for fluid and wall particles.
    fn probe_particles() -> Particles<2> {
        let mut particles = Particles::new();
        let good = (
            Vector::<2>::new(0.5, 0.5),
            Vector::<2>::new(0.1, -0.1),
            1000.0,
            1.0,
        );
        let mut cases = vec![good];
        for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
            cases.push((Vector::<2>::new(bad, 0.5), good.1, good.2, good.3));
            cases.push((Vector::<2>::new(0.5, bad), good.1, good.2, good.3));
            cases.push((good.0, Vector::<2>::new(bad, 0.0), good.2, good.3));
            cases.push((good.0, Vector::<2>::new(0.0, bad), good.2, good.3));
            cases.push((good.0, good.1, bad, good.3));
            cases.push((good.0, good.1, good.2, bad));
        }
        // The band's edges are inside; just beyond them is not.
        for density in [500.0, 1500.0, 499.999, 1500.001, 0.0, -1.0] {
            cases.push((good.0, good.1, density, good.3));
        }
        // The box's faces are inside; just beyond them is not.
        for position in [
            [0.0, 0.5],
            [1.0, 0.5],
            [0.5, 0.0],
            [0.5, 1.0],
            [-1e-12, 0.5],
            [0.5, 1.0 + 1e-12],
        ] {
            cases.push((Vector::<2>::from(position), good.1, good.2, good.3));
        }
        for kind in [ParticleKind::Fluid, ParticleKind::Wall] {
            for &(position, velocity, density, energy) in &cases {
                particles.push(position, velocity, density, 1.0, kind);
                *particles.energy.last_mut().expect("just pushed") = energy;
            }
        }
        particles
    }

    #[test]
    fn the_branch_free_scan_agrees_with_the_named_checks_on_every_failure() {
        let particles = probe_particles();
        for checks in [
            StepChecks::default(),
            StepChecks {
                density_ratio_band: None,
                containment: None,
            },
            StepChecks {
                density_ratio_band: Some((0.5, 1.5)),
                containment: Some((Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0))),
            },
        ] {
            for reference_density in [Some(1000.0), None] {
                let context = CheckContext {
                    particles: &particles,
                    checks: &checks,
                    reference_density,
                    step: 0,
                    time: 0.0,
                };
                let mut failures = 0;
                for k in 0..particles.len() {
                    let named = context.check_particle(k);
                    failures += usize::from(named.is_err());
                    assert_eq!(
                        context.passes(k..k + 1),
                        named.is_ok(),
                        "particle {k} ({:?}, {:?}, ρ {}, e {}, {:?}), checks {checks:?}, ρ0 {reference_density:?}",
                        particles.position[k],
                        particles.velocity[k],
                        particles.density[k],
                        particles.energy[k],
                        particles.kind[k],
                    );
                }
                assert!(failures > 0, "the probes must fail some check");
                assert!(
                    !context.passes(0..particles.len()),
                    "a failing chunk passed"
                );
                assert!(context.passes(0..0), "an empty chunk failed");
            }
        }
    }
}
