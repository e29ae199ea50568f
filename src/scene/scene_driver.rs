//! The time loop of every run. It chooses each step exactly as `Simulation::step_until` does
//! but keeps time and step itself, which lets a checkpoint restore them; it records the outputs at
//! their times, writes snapshots and checkpoints, shows progress and stops cleanly on Ctrl-C.

use std::any::Any;
use std::collections::HashMap;
use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use sph_cases::ProfileRow;
use sph_cases::particle_shifting::minimum_separation;
use sph_cases::step_hook::{StepHook, density_reinitialisation, particle_shifting};
use sph_core::error::StepFailure;
use sph_core::integrator::IntegratorChoice;
use sph_core::terms::ParticleRate;
use sph_core::time_step::{TimeStepControl, TimeStepLimit};
use sph_core::{Particles, StepError, Vector};

use super::front::FrontObserver;
use super::length::LengthScale;
use super::observation::{
    DrainageObserver, FieldObserver, ProfileObserver, bounds_at, fluid_kinetic_energy,
};
use super::scene_build::BuiltScene;
use super::series_diagnostics::SeriesDiagnostics;
use super::time_series::{SeriesRecorder, limit_name};
use super::wall_pressure::WallPressureObserver;
use super::{RunControls, SceneRun};
use crate::atomic_write::write_atomic;
use crate::checkpoint::{
    CHECKPOINT_FILE, CHECKPOINT_FORMAT, Checkpoint, RateState, StoredParticles,
};
use crate::named_scalars::NamedScalars;
use crate::profiles_csv::{profiles_from_csv, profiles_to_csv};
use crate::run_folder::RunResult;
use crate::run_summary::{
    CheckSummary, ParticleCounts, RunOutcome, RunSummary, SUMMARY_FORMAT, TimeStepInfo,
};
use crate::scheme_preset::{refinement_key, refinement_of};
use crate::snapshot::{lammps_dump, vtk_collection, vtk_polydata};
use crate::usage_error::UsageError;

/// Checkpoints are taken at step counts that are multiples of this (a resumed run restores
/// the simulation's step count, so it reorders by cell at the same steps).
const CHECKPOINT_STEP_MULTIPLE: u64 = 10;

/// The state before a step that may end at a checkpoint: enough to rebuild the state the
/// integrator's cached rates will have been evaluated at.
struct PreStep<const D: usize> {
    index_of_id: HashMap<u32, usize>,
    velocity: Vec<Vector<D>>,
    density: Vec<f64>,
    energy: Vec<f64>,
    rates: Vec<ParticleRate<D>>,
    dt: f64,
}

fn rows<const D: usize>(vectors: &[Vector<D>]) -> Vec<Vec<f64>> {
    vectors.iter().map(|v| v.as_slice().to_vec()).collect()
}

fn vectors<const D: usize>(rows: &[Vec<f64>]) -> Vec<Vector<D>> {
    rows.iter()
        .map(|row| {
            let mut vector = Vector::<D>::zeros();
            for axis in 0..D.min(row.len()) {
                vector[axis] = row[axis];
            }
            vector
        })
        .collect()
}

/// The state the cached rates were evaluated at, after a step that started from `pre`.
fn rate_state<const D: usize>(
    integrator: IntegratorChoice,
    pre: &PreStep<D>,
    particles: &Particles<D>,
) -> Option<RateState> {
    let half = 0.5 * pre.dt;
    let mut state = RateState {
        velocity: Vec::with_capacity(particles.len()),
        density: Vec::with_capacity(particles.len()),
        energy: Vec::with_capacity(particles.len()),
    };
    for k in 0..particles.len() {
        let j = *pre.index_of_id.get(&particles.id[k])?;
        let rate = pre.rates.get(j)?;
        let (velocity, density) = match integrator {
            // Kick-drift-kick evaluates at x(n+1), v(n+½), ρ(n+1).
            IntegratorChoice::KickDriftKick => {
                let mut velocity = pre.velocity[j];
                velocity += rate.acceleration * half;
                (velocity, particles.density[k])
            }
            // LAMMPS fix sph evaluates at x(n+1), v(n) + a dt, ρ(n+½).
            IntegratorChoice::LammpsVerlet => {
                let mut density = pre.density[j];
                density += rate.density_rate * half;
                (pre.velocity[j] + rate.acceleration * pre.dt, density)
            }
            IntegratorChoice::PredictorCorrector => return None,
        };
        let mut energy = pre.energy[j];
        energy += rate.energy_rate * half;
        state.velocity.push(velocity.as_slice().to_vec());
        state.density.push(density);
        state.energy.push(energy);
    }
    Some(state)
}

/// A negative internal energy has no sound speed (c = √(γ(γ−1)e)): a gas's run has broken
/// even though every value is finite. Reported as a non-finite energy (the solver's failure
/// kinds have no "non-physical" entry); the step and time are the caller's.
fn negative_energy<const D: usize>(particles: &Particles<D>) -> Option<StepError> {
    let k = (0..particles.len()).find(|&k| particles.energy[k] < 0.0)?;
    Some(StepError {
        step: 0,
        time: f64::NAN,
        particle: particles.id[k],
        field: "energy".into(),
        failure: StepFailure::NonFinite,
        detail: format!("negative internal energy e = {:.3e}", particles.energy[k]),
    })
}

/// Runs `built` to the scene's end time (or from `checkpoint`).
pub fn drive<const D: usize>(
    run: &SceneRun,
    built: BuiltScene<D>,
    controls: &RunControls,
    checkpoint: Option<&Checkpoint>,
) -> Result<RunResult> {
    let scene = &run.scene;
    let BuiltScene {
        mut simulation,
        summary,
        initial_fluid,
        domain,
        adjustments,
        wall_block_of_id,
    } = built;
    let out = run.spec.out.clone();
    let reference_density = scene.physics.density;
    let real_control = simulation.time_step();
    let snapshot_times: Vec<f64> = {
        let mut times = scene.output.snapshots.clone();
        times.extend(controls.snapshots.iter().copied());
        times.sort_by(f64::total_cmp);
        times.dedup();
        times
    };
    // The bounds that apply at this resolution (a bound may start at a finer one).
    let (gated, ungated_remarks) = bounds_at(&scene.output, run.resolution);
    let profile = gated.profile.as_ref().map(|spec| {
        let support = simulation.support_radius();
        ProfileObserver::new(
            spec,
            LengthScale::new(run.spacing, support),
            run.reference_table.clone(),
            scene.physics.heat.map_or(1.0, |heat| heat.heat_capacity),
        )
    });
    // E(0) of the scene as built, before a checkpoint's state replaces it.
    let field = gated.field.as_ref().map(|spec| {
        FieldObserver::new(
            spec,
            scene,
            LengthScale::new(run.spacing, simulation.support_radius()),
            fluid_kinetic_energy(simulation.particles()),
        )
    });
    let front = gated.front.as_ref().map(|spec| {
        FrontObserver::new(
            spec,
            "front",
            &run.front_tables,
            run.spacing,
            scene.end_time,
        )
    });
    let column = gated.column.as_ref().map(|spec| {
        FrontObserver::new(
            spec,
            "column",
            &run.column_tables,
            run.spacing,
            scene.end_time,
        )
    });
    let wall_pressure = gated.wall_pressure.as_ref().map(|spec| {
        WallPressureObserver::new(
            spec,
            scene,
            LengthScale::new(run.spacing, simulation.support_radius()),
            simulation.smoothing_length(),
        )
    });
    // What the scene does after every step, outside the solver, in this order.
    let mut after_step: Vec<Box<dyn StepHook<D>>> = Vec::new();
    if let Some(shifting) = scene.scheme.shifting {
        after_step.push(particle_shifting(
            shifting.coefficient,
            domain,
            scene.scheme.kernel,
            simulation.smoothing_length(),
        )?);
    }
    if let Some(reinitialisation) = scene.scheme.density_reinitialisation {
        after_step.push(density_reinitialisation(
            reinitialisation.every,
            domain,
            scene.scheme.kernel,
            simulation.smoothing_length(),
        )?);
    }
    let mut observation_remarks: Vec<String> = ungated_remarks;
    // The rows the particles start in are those of the scene as built.
    let mut diagnostics = SeriesDiagnostics::new(
        scene,
        LengthScale::new(run.spacing, simulation.support_radius()),
        simulation.smoothing_length(),
        domain,
        simulation.particles(),
    )?;
    let mut series = scene.output.series.as_ref().map(|spec| {
        let walls = if spec.wall_forces {
            scene.wall.iter().map(|block| block.name.clone()).collect()
        } else {
            Vec::new()
        };
        SeriesRecorder::new(spec.every, walls, diagnostics.names())
    });
    let wall_blocks = series
        .as_ref()
        .map_or(0, |recorder| recorder.wall_names.len());
    let mut drainage = scene.output.drainage.as_ref().map(|spec| {
        DrainageObserver::new(
            spec,
            run.spacing,
            scene.end_time,
            initial_fluid,
            scene.physics.kinematic_viscosity.unwrap_or(0.0),
        )
    });
    let mut stops: Vec<f64> = vec![scene.end_time];
    if let Some(spec) = &scene.output.profile {
        stops.extend(spec.times.iter().copied());
    }
    if let Some(observer) = &drainage {
        stops.extend(observer.times.iter().copied());
    }
    if let Some(spec) = &scene.output.field {
        stops.extend(spec.times.iter().copied());
    }
    for observer in [&front, &column].into_iter().flatten() {
        stops.extend(observer.times.iter().copied());
    }
    if let Some(observer) = &wall_pressure {
        stops.extend(observer.times.iter().copied());
    }
    stops.extend(snapshot_times.iter().copied());
    stops.sort_by(f64::total_cmp);
    stops.dedup();

    let mut time = 0.0;
    let mut step: u64 = 0;
    let mut particle_steps = 0.0;
    let mut wall_before = 0.0;
    let mut removed_before = 0;
    let mut profile_rows: Vec<ProfileRow> = Vec::new();
    let mut checks: Vec<CheckSummary> = Vec::new();
    let mut next_checkpoint = controls.checkpoint_every;
    if let Some(checkpoint) = checkpoint {
        check_checkpoint(
            checkpoint,
            simulation.particles(),
            scene.end_time,
            &profile_times(scene),
            drainage
                .as_ref()
                .map_or(&[][..], |observer| &observer.times[..]),
        )?;
        let stored = &checkpoint.particles;
        *simulation.particles_mut() = Particles {
            position: vectors(&stored.position),
            velocity: vectors(&stored.velocity),
            density: stored.density.clone(),
            energy: stored.energy.clone(),
            mass: stored.mass.clone(),
            kind: stored.kind.clone(),
            id: stored.id.clone(),
        };
        if let Some(reference) = &checkpoint.neighbour_reference {
            simulation.rebuild_neighbour_list(&vectors::<D>(reference));
        }
        match &checkpoint.rate_state {
            Some(state) => {
                // Re-evaluate the cached rates at the state they were taken at, with a step of
                // zero length (it changes nothing), then put the final state back.
                let particles = simulation.particles_mut();
                let final_velocity =
                    std::mem::replace(&mut particles.velocity, vectors(&state.velocity));
                let final_density =
                    std::mem::replace(&mut particles.density, state.density.clone());
                let final_energy = std::mem::replace(&mut particles.energy, state.energy.clone());
                simulation.reevaluate_rates();
                let particles = simulation.particles_mut();
                particles.velocity = final_velocity;
                particles.density = final_density;
                particles.energy = final_energy;
            }
            None => simulation.invalidate_rates(),
        }
        time = checkpoint.time;
        step = checkpoint.step;
        simulation.continue_from(time, step);
        particle_steps = checkpoint.particle_steps;
        wall_before = checkpoint.wall_seconds;
        removed_before = checkpoint.removed;
        profile_rows = profiles_from_csv(&checkpoint.profiles_csv)?;
        checks = checkpoint.checks.clone();
        next_checkpoint = checkpoint.next_checkpoint;
        if let Some(observer) = &mut drainage {
            observer.heads = checkpoint.heads.clone();
            observer.conserved = checkpoint.conserved;
        }
        if let Some(spec) = &scene.output.series {
            series = Some(
                SeriesRecorder::from_csv(spec.every, &checkpoint.timeseries_csv).ok_or_else(
                    || {
                        UsageError::new(
                            "checkpoint.timeseries_csv",
                            "unreadable rows",
                            "the rows the run wrote",
                            "resume from an unedited checkpoint, or rerun with --force",
                        )
                    },
                )?,
            );
        }
    } else if let Some(recorder) = &mut series {
        recorder.record(
            simulation.particles(),
            reference_density,
            0.0,
            0,
            (0.0, limit_name(summary.time_step_limit)),
            0,
            Vec::new(),
            diagnostics.measure(simulation.particles()),
        );
    }
    if !controls.quiet {
        eprintln!("{summary}");
    }
    crate::interrupt::install();
    let mut progress = crate::progress::Progress::new(scene.end_time, time, step, controls.quiet);
    let started = Instant::now();
    let mut outcome = RunOutcome::Completed;
    let mut last_limit = summary.time_step_limit;
    let mut last_dt = 0.0;
    let integrator_choice = scene.scheme.integrator;
    let gas = super::scene_build::is_gas(scene);
    // A checkpoint taken on the step that reached a stop precedes that stop's outputs, so a
    // resumed run starts with the stop at its time (it takes no step there, only records).
    let first_stop = stops
        .iter()
        .position(|&stop| stop - time > -1e-12 * stop.abs().max(1e-300))
        .unwrap_or(stops.len());

    let write_checkpoint = |time: f64,
                            step: u64,
                            particle_steps: f64,
                            removed: usize,
                            next_checkpoint: Option<f64>,
                            particles: &Particles<D>,
                            neighbour_reference: Option<&[Vector<D>]>,
                            rate_state: Option<RateState>,
                            profile_rows: &[ProfileRow],
                            checks: &[CheckSummary],
                            drainage: &Option<DrainageObserver>,
                            series: &Option<SeriesRecorder>,
                            wall_seconds: f64|
     -> Result<()> {
        let checkpoint = Checkpoint {
            format: CHECKPOINT_FORMAT.to_string(),
            target: run.spec.target.clone(),
            resolution: run.resolution,
            scheme_key: run.spec.preset_key().map(str::to_string),
            overrides: run
                .spec
                .overrides
                .iter()
                .map(|item| (item.key.clone(), item.value.clone()))
                .collect(),
            variant: run.spec.variant.clone(),
            scene_text: run.text.clone(),
            snapshots: controls.snapshots.clone(),
            checkpoint_every: controls.checkpoint_every,
            time,
            step,
            particle_steps,
            wall_seconds,
            removed,
            next_checkpoint,
            particles: StoredParticles {
                position: rows(&particles.position),
                velocity: rows(&particles.velocity),
                density: particles.density.clone(),
                energy: particles.energy.clone(),
                mass: particles.mass.clone(),
                kind: particles.kind.clone(),
                id: particles.id.clone(),
            },
            rate_state,
            neighbour_reference: neighbour_reference.map(rows),
            profiles_csv: profiles_to_csv(profile_rows)?,
            timeseries_csv: series
                .as_ref()
                .map(|recorder| recorder.to_csv(D))
                .unwrap_or_default(),
            checks: checks.to_vec(),
            heads: drainage
                .as_ref()
                .map(|d| d.heads.clone())
                .unwrap_or_default(),
            conserved: drainage.as_ref().is_none_or(|d| d.conserved),
            run_id: controls.run_id.clone(),
            digest: String::new(),
        };
        write_atomic(&out.join(CHECKPOINT_FILE), checkpoint.to_json()?)
    };

    'stops: for &stop in &stops[first_stop..] {
        while stop - time > 1e-12 * stop.abs().max(1e-300) {
            let stopping = crate::interrupt::interrupted()
                || controls.stop_after.is_some_and(|limit| time >= limit);
            // Choose the step as Simulation::step_until does.
            simulation.set_time_step(real_control);
            let (mut dt, mut limit) = simulation.proposed_step();
            let remaining = stop - time;
            if remaining <= dt * (1.0 + 1e-9) {
                dt = remaining;
                if limit != TimeStepLimit::Fixed {
                    limit = TimeStepLimit::OutputTime;
                }
            }
            let checkpoint_due = next_checkpoint.is_some_and(|next| time + dt >= next);
            // After a hook the cached rates are forgotten: a checkpoint then needs no rate
            // state (the resumed run evaluates them at the state, as this run does).
            let pre = ((step + 1).is_multiple_of(CHECKPOINT_STEP_MULTIPLE)
                && after_step.is_empty()
                && (checkpoint_due || stopping)
                && simulation.last_rates().len() == simulation.particles().len())
            .then(|| PreStep {
                index_of_id: simulation
                    .particles()
                    .id
                    .iter()
                    .enumerate()
                    .map(|(index, &id)| (id, index))
                    .collect(),
                velocity: simulation.particles().velocity.clone(),
                density: simulation.particles().density.clone(),
                energy: simulation.particles().energy.clone(),
                rates: simulation.last_rates().to_vec(),
                dt,
            });
            let removed_at_start = simulation.removed().count;
            particle_steps += simulation.particles().len() as f64;
            simulation.set_time_step(TimeStepControl::Fixed(dt));
            let mut result = simulation.step_until(f64::INFINITY);
            if result.is_ok()
                && gas
                && let Some(error) = negative_energy(simulation.particles())
            {
                result = Err(error);
            }
            simulation.set_time_step(real_control);
            if result.is_ok() {
                for hook in &mut after_step {
                    hook.after_step(simulation.as_mut(), dt);
                }
            }
            step += 1;
            time += dt;
            if (stop - time).abs() <= 1e-12 * dt.abs().max(f64::MIN_POSITIVE) {
                time = stop;
            }
            last_limit = limit;
            last_dt = dt;
            let removed = removed_before + simulation.removed().count;
            if let Some(recorder) = &mut series
                && (result.is_err() || recorder.due(time))
            {
                // A failed step's state is recorded too: what the run reached when it stopped.
                recorder.record(
                    simulation.particles(),
                    reference_density,
                    time,
                    step,
                    (dt, limit_name(limit)),
                    removed,
                    block_forces(simulation.as_ref(), &wall_block_of_id, wall_blocks),
                    diagnostics.measure(simulation.particles()),
                );
            }
            if let Err(mut error) = result {
                error.step = step;
                error.time = time;
                outcome = RunOutcome::Failed {
                    message: error.to_string(),
                    error,
                };
                break 'stops;
            }
            if let Some(observer) = &mut drainage {
                observer.after_step(simulation.particles(), removed);
            }
            progress.update(time, step);
            // A checkpoint needs the rate state and a step with no particle removed.
            let mut pending_state = match pre {
                Some(pre) if simulation.removed().count == removed_at_start => {
                    rate_state(integrator_choice, &pre, simulation.particles())
                }
                _ => None,
            };
            let at_multiple = step.is_multiple_of(CHECKPOINT_STEP_MULTIPLE);
            let can_checkpoint = at_multiple
                && (pending_state.is_some()
                    || !after_step.is_empty()
                    || integrator_choice == IntegratorChoice::PredictorCorrector);
            if can_checkpoint && (next_checkpoint.is_some_and(|next| time >= next) || stopping) {
                if let (Some(every), Some(next)) =
                    (controls.checkpoint_every, next_checkpoint.as_mut())
                {
                    *next = next_checkpoint_after(*next, every, time);
                }
                write_checkpoint(
                    time,
                    step,
                    particle_steps,
                    removed,
                    next_checkpoint,
                    simulation.particles(),
                    simulation.neighbour_list_reference(),
                    pending_state.take(),
                    &profile_rows,
                    &checks,
                    &drainage,
                    &series,
                    wall_before + started.elapsed().as_secs_f64(),
                )?;
                if stopping {
                    outcome = RunOutcome::Interrupted { time, step };
                    break 'stops;
                }
            }
        }
        // Outputs at this stop.
        if let Some(observer) = &profile
            && observer.samples_at(stop)
        {
            observer.record(
                simulation.particles(),
                stop,
                reference_density,
                &mut profile_rows,
                &mut checks,
                &mut observation_remarks,
            );
        }
        if let Some(observer) = &mut drainage
            && observer.samples_at(stop)
        {
            observer.record(simulation.particles());
        }
        // A front, a column and a wall pressure are 2D (the scene's check): the particles are
        // of the second dimension.
        if let Some(particles) = (simulation.particles() as &dyn Any).downcast_ref::<Particles<2>>()
        {
            for observer in [&front, &column].into_iter().flatten() {
                if observer.samples_at(stop) {
                    observer.record(particles, stop, &mut profile_rows);
                }
            }
            if let Some(observer) = &wall_pressure
                && observer.samples_at(stop)
            {
                observer.record(particles, stop, &mut profile_rows);
            }
        }
        if let Some(observer) = &field
            && observer.samples_at(stop)
        {
            observer.record(simulation.particles(), stop, &mut profile_rows, &mut checks);
        }
        if snapshot_times.contains(&stop) {
            write_snapshot(&out, scene, simulation.particles(), &domain, stop, step)?;
        }
    }
    progress.finish();
    // The state the run ends in closes the series (a row of its own unless one was taken at
    // the last step; after the last checkpoint, so a resumed run adds it the same way).
    if let Some(recorder) = &mut series
        && recorder.rows.last().is_none_or(|row| row.step != step)
    {
        recorder.record(
            simulation.particles(),
            reference_density,
            time,
            step,
            (last_dt, limit_name(last_limit)),
            removed_before + simulation.removed().count,
            block_forces(simulation.as_ref(), &wall_block_of_id, wall_blocks),
            diagnostics.measure(simulation.particles()),
        );
    }
    let wall_seconds = wall_before + started.elapsed().as_secs_f64();
    let removed = removed_before + simulation.removed().count;
    let mut scalars = NamedScalars::default();
    if let Some(observer) = &profile {
        observer.finish(&profile_rows, &mut scalars);
    }
    if let Some(observer) = &drainage {
        observer.finish(
            simulation.particles(),
            removed,
            &mut profile_rows,
            &mut scalars,
        );
    }
    for observer in [&front, &column].into_iter().flatten() {
        observer.finish(time, &profile_rows, &mut checks, &mut scalars);
    }
    if let Some(observer) = &wall_pressure {
        observer.finish(time, &mut profile_rows, &mut checks, &mut scalars);
    }
    if let Some(observer) = &field {
        observer.finish(&checks, &mut scalars);
    }
    if field.is_some() {
        // Clumping, the failure a vortex shows first (a lattice has Δx).
        let separation =
            minimum_separation(simulation.particles(), domain, simulation.support_radius())?;
        scalars.push("minimum_separation_over_spacing", separation / run.spacing);
    }
    let _ = last_limit;
    // A requested check that could not be made is said, never dropped in silence.
    let mut remarks = summary.remarks.clone();
    remarks.extend(observation_remarks);
    if let Some(spec) = &scene.output.profile
        && spec.reference.is_some()
    {
        for &sample in spec.times.iter().filter(|&&sample| sample <= time) {
            if !checks.iter().any(|check| check.time == sample) {
                let remark = format!(
                    "warning: no check at t = {sample} s: no fluid particle to compare, or a \
                     reference that is zero at every one (a relative error has no meaning)"
                );
                if !controls.quiet {
                    eprintln!("{remark}");
                }
                remarks.push(remark);
            }
        }
    }
    let command = run.spec.command_line();
    let run_summary = RunSummary {
        format: SUMMARY_FORMAT.to_string(),
        source: run.spec.target.clone(),
        case: scene.name.clone(),
        dimension: D,
        parameters: serde_json::to_value(scene).unwrap_or(serde_json::Value::Null),
        scheme_key: run
            .spec
            .preset_key()
            .unwrap_or(crate::study::study_plan::SCENE_SCHEME)
            .to_string(),
        scheme: run.scheme.clone(),
        scheme_description: run.scheme.describe(run.resolution),
        refinement: refinement_key(refinement_of(&run.scheme)).to_string(),
        resolution: run.resolution,
        spacing: run.spacing,
        smoothing_length: simulation.smoothing_length(),
        particles: ParticleCounts {
            fluid: summary.fluid_particles,
            wall: summary.wall_particles,
        },
        neighbours_per_particle: summary.neighbours_per_particle,
        reynolds: summary.reynolds,
        mach: summary.mach,
        froude: summary.froude,
        diffusion_time: summary.diffusion_time,
        time_step: TimeStepInfo {
            first: summary.time_step,
            limit: summary.time_step_limit,
        },
        pre_run_summary: summary.to_string(),
        remarks,
        steps: step,
        simulated_time: time,
        wall_seconds,
        particle_steps_per_second: if wall_seconds > 0.0 {
            particle_steps / wall_seconds
        } else {
            0.0
        },
        outcome,
        checks,
        scalars,
        command,
        tool_version: env!("CARGO_PKG_VERSION").to_string(),
        run_id: controls.run_id.clone(),
        adjustments: adjustments.clone(),
        variant: run.spec.variant.clone(),
    };
    Ok(RunResult {
        summary: run_summary,
        profiles: profile_rows,
        timeseries: series.map(|recorder| recorder.to_csv(D)),
    })
}

/// The profile sample times of `scene`.
fn profile_times(scene: &super::scene_file::SceneFile) -> Vec<f64> {
    let output = &scene.output;
    let mut times = output
        .profile
        .as_ref()
        .map(|profile| profile.times.clone())
        .unwrap_or_default();
    if let Some(field) = &output.field {
        times.extend(field.times.iter().copied());
    }
    for front in [&output.front, &output.column].into_iter().flatten() {
        times.extend(FrontObserver::sample_times(front, scene.end_time));
    }
    if let Some(pressure) = &output.wall_pressure {
        times.extend(WallPressureObserver::sample_times(pressure));
    }
    times.sort_by(f64::total_cmp);
    times.dedup();
    times
}

/// Refuses a checkpoint that cannot be this scene's state: arrays of different lengths or
/// dimension, values that are not finite, particles the scene does not hold (ids, kinds,
/// masses — a resolution or lattice edit changes them), a time outside the run, or samples
/// missing or doubled for that time. `built` is the scene as built at t = 0.
fn check_checkpoint<const D: usize>(
    checkpoint: &Checkpoint,
    built: &Particles<D>,
    end_time: f64,
    profile_times: &[f64],
    drainage_times: &[f64],
) -> Result<(), UsageError> {
    let refuse = |field: &str, what: String| {
        UsageError::new(
            format!("checkpoint.{field}"),
            what,
            "the state of this scene's run, as the run wrote it",
            "rerun from the start (`sph run … --force`): this checkpoint does not belong to the \
             scene it names",
        )
    };
    let stored = &checkpoint.particles;
    let count = stored.id.len();
    let lengths = [
        ("position", stored.position.len()),
        ("velocity", stored.velocity.len()),
        ("density", stored.density.len()),
        ("energy", stored.energy.len()),
        ("mass", stored.mass.len()),
        ("kind", stored.kind.len()),
    ];
    for (field, length) in lengths {
        if length != count {
            return Err(refuse(
                &format!("particles.{field}"),
                format!("{length} entries for {count} ids"),
            ));
        }
    }
    let rows_ok = |rows: &[Vec<f64>]| {
        rows.iter()
            .all(|row| row.len() == D && row.iter().all(|value| value.is_finite()))
    };
    for (field, rows) in [
        ("position", &stored.position),
        ("velocity", &stored.velocity),
    ] {
        if !rows_ok(rows) {
            return Err(refuse(
                &format!("particles.{field}"),
                format!("rows that are not {D} finite numbers (the scene is {D}D)"),
            ));
        }
    }
    let positive = |values: &[f64]| values.iter().all(|value| value.is_finite() && *value > 0.0);
    if !positive(&stored.density) || !positive(&stored.mass) {
        return Err(refuse(
            "particles",
            "a density or mass that is not a finite number > 0".to_string(),
        ));
    }
    if !stored.energy.iter().all(|value| value.is_finite()) {
        return Err(refuse(
            "particles.energy",
            "a value that is not finite".to_string(),
        ));
    }
    // Ids are the built particles' indices at t = 0; each must be there once, with its
    // kind and its mass (bit for bit), and only fluid may be missing (removed by a sink).
    let mut seen = vec![false; built.len()];
    for k in 0..count {
        let id = stored.id[k] as usize;
        let Some(index) = built
            .id
            .iter()
            .position(|&built_id| built_id as usize == id)
        else {
            return Err(refuse(
                "particles.id",
                format!("id {id}, which the scene does not hold"),
            ));
        };
        if std::mem::replace(&mut seen[index], true) {
            return Err(refuse("particles.id", format!("id {id} twice")));
        }
        if stored.kind[k] != built.kind[index] || stored.mass[k] != built.mass[index] {
            return Err(refuse(
                "particles",
                format!(
                    "particle {id} with kind {:?} and mass {:e}, where the scene at this \
                     resolution builds {:?} and {:e}",
                    stored.kind[k], stored.mass[k], built.kind[index], built.mass[index]
                ),
            ));
        }
    }
    let missing_walls = (0..built.len())
        .filter(|&index| !seen[index] && built.kind[index] != sph_core::ParticleKind::Fluid)
        .count();
    let missing_fluid = (0..built.len())
        .filter(|&index| !seen[index] && built.kind[index] == sph_core::ParticleKind::Fluid)
        .count();
    if missing_walls > 0 || missing_fluid != checkpoint.removed {
        return Err(refuse(
            "removed",
            format!(
                "{} removed, where {missing_fluid} fluid and {missing_walls} wall particles are \
                 missing",
                checkpoint.removed
            ),
        ));
    }
    for (field, rows) in [
        (
            "rate_state",
            checkpoint.rate_state.as_ref().map(|state| &state.velocity),
        ),
        (
            "neighbour_reference",
            checkpoint.neighbour_reference.as_ref(),
        ),
    ] {
        if let Some(rows) = rows
            && (rows.len() != count || !rows_ok(rows))
        {
            return Err(refuse(
                field,
                format!("{} rows for {count} particles", rows.len()),
            ));
        }
    }
    if let Some(state) = &checkpoint.rate_state
        && (state.density.len() != count || state.energy.len() != count)
    {
        return Err(refuse(
            "rate_state",
            format!("arrays that are not {count} long"),
        ));
    }
    let time = checkpoint.time;
    if !(time.is_finite() && time > 0.0 && time < end_time) || checkpoint.step == 0 {
        return Err(refuse(
            "time",
            format!("t = {time} s at step {}", checkpoint.step),
        ));
    }
    // Samples: exactly those before the checkpoint's time (a sample at its time is taken
    // after it, by the resumed run).
    let due = |times: &[f64]| times.iter().filter(|&&sample| sample < time).count();
    let profiles = profiles_from_csv(&checkpoint.profiles_csv)
        .map_err(|error| refuse("profiles_csv", error.to_string()))?;
    let mut recorded: Vec<f64> = profiles
        .iter()
        .filter(|row| row.observable != "density")
        .map(|row| row.time)
        .collect();
    recorded.sort_by(f64::total_cmp);
    recorded.dedup();
    let expected: Vec<f64> = profile_times
        .iter()
        .copied()
        .filter(|&sample| sample < time)
        .collect();
    if recorded != expected {
        return Err(refuse(
            "profiles_csv",
            format!("samples at {recorded:?} s, where t = {time} s has {expected:?} s"),
        ));
    }
    if checkpoint.heads.len() != due(drainage_times) {
        return Err(refuse(
            "heads",
            format!(
                "{} heads, where t = {time} s has {}",
                checkpoint.heads.len(),
                due(drainage_times)
            ),
        ));
    }
    Ok(())
}

/// The first checkpoint time after `time` on the grid `next + k·every`, in one step (an
/// interval below the time's rounding makes every checkpoint step due, never a loop).
fn next_checkpoint_after(next: f64, every: f64, time: f64) -> f64 {
    if next > time {
        return next;
    }
    let candidate = next + (((time - next) / every).floor() + 1.0) * every;
    if candidate > time {
        candidate
    } else {
        time + every
    }
}

/// Writes the snapshot at `time` (`.vtp` with the equation of state's pressure, and the
/// LAMMPS dump) and the collection of every `.vtp` in the folder (`snapshots.pvd`, which a
/// resumed run's earlier snapshots are part of).
fn write_snapshot<const D: usize>(
    out: &Path,
    scene: &super::scene_file::SceneFile,
    particles: &Particles<D>,
    domain: &sph_core::neighbor_grid::Domain<D>,
    time: f64,
    step: u64,
) -> Result<()> {
    let folder = out.join("snapshots");
    let eos = super::scene_build::equation_of_state(scene);
    let pressure: Vec<f64> = (0..particles.len())
        .map(|k| eos.pressure(particles.density[k], particles.energy[k]))
        .collect();
    write_atomic(
        &folder.join(format!("snapshot-t{time}.vtp")),
        vtk_polydata(particles, &pressure, time),
    )?;
    let mut collection = Vec::new();
    for entry in std::fs::read_dir(&folder)?.flatten() {
        let name = entry.file_name().to_string_lossy().into_owned();
        if let Some(at) = name
            .strip_prefix("snapshot-t")
            .and_then(|rest| rest.strip_suffix(".vtp"))
            .and_then(|text| text.parse::<f64>().ok())
        {
            collection.push((at, name));
        }
    }
    write_atomic(&folder.join("snapshots.pvd"), vtk_collection(&collection))?;
    let mut lower = [0.0, 0.0, -0.5];
    let mut upper = [0.0, 0.0, 0.5];
    let mut periodic = [false, false, true];
    for axis in 0..D.min(3) {
        lower[axis] = domain.lower[axis];
        upper[axis] = domain.upper[axis];
        periodic[axis] = domain.periodic[axis];
    }
    write_atomic(
        &folder.join(format!("snapshot-t{time}.dump")),
        lammps_dump(particles, step, lower, upper, periodic),
    )
}

/// The force the fluid exerts on each of the first `blocks` wall blocks at the last
/// evaluation, D components per block (summed in particle order; empty before the first
/// evaluation, or with no block recorded).
fn block_forces<const D: usize>(
    simulation: &dyn sph_core::simulation::Stepper<D>,
    block_of_id: &[Option<usize>],
    blocks: usize,
) -> Vec<f64> {
    let forces = simulation.wall_forces();
    if blocks == 0 || forces.is_empty() {
        return Vec::new();
    }
    let particles = simulation.particles();
    let mut total = vec![0.0; blocks * D];
    for (k, force) in forces.iter().enumerate().take(particles.len()) {
        if let Some(Some(block)) = block_of_id.get(particles.id[k] as usize) {
            for axis in 0..D {
                total[block * D + axis] += force[axis];
            }
        }
    }
    total
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::overrides::Override;
    use crate::run_spec::RunSpec;
    use crate::scene::SceneRun;

    /// The Couette scene at 10 across (dt = 1.25 ms) stopped at its tenth step, with a profile
    /// sample at 2 ms: the run, its checkpoint and its controls.
    fn stopped_couette() -> (SceneRun, Checkpoint, RunControls, tempfile::TempDir) {
        let folder = tempfile::tempdir().expect("temp dir");
        let set = |key: &str, value: &str| Override {
            key: key.to_string(),
            value: value.to_string(),
        };
        let spec = RunSpec {
            target: concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/couette.toml").to_string(),
            resolution: Some(10),
            scheme_key: None,
            overrides: vec![
                set("end_time", "0.05"),
                set("output.profile.times", "[0.002, 0.05]"),
            ],
            variant: Vec::new(),
            out: folder.path().join("run"),
        };
        let run = SceneRun::prepare(&spec).expect("valid scene");
        let controls = RunControls {
            stop_after: Some(0.004),
            quiet: true,
            run_id: "test".to_string(),
            ..RunControls::default()
        };
        let result = run.run(&controls).expect("runs");
        assert!(matches!(
            result.summary.outcome,
            RunOutcome::Interrupted { .. }
        ));
        let path = spec.out.join(CHECKPOINT_FILE);
        let text = std::fs::read_to_string(&path).expect("checkpoint");
        let checkpoint = Checkpoint::from_json(&text, &path).expect("as written");
        let controls = RunControls {
            stop_after: None,
            ..controls
        };
        (run, checkpoint, controls, folder)
    }

    fn refusal(
        run: &SceneRun,
        controls: &RunControls,
        checkpoint: &Checkpoint,
    ) -> Option<UsageError> {
        match run.resume(controls, checkpoint) {
            Ok(_) => None,
            Err(error) => Some(error.downcast::<UsageError>().expect("a usage error")),
        }
    }

    #[test]
    fn an_untouched_checkpoint_resumes_and_every_inconsistent_one_is_refused_by_name() {
        let (run, checkpoint, controls, _folder) = stopped_couette();
        type Edit = Box<dyn Fn(&mut Checkpoint)>;
        let edits: Vec<(&str, Edit)> = vec![
            (
                "particles.density",
                Box::new(|c: &mut Checkpoint| {
                    c.particles.density.pop();
                }),
            ),
            (
                "particles.position",
                Box::new(|c: &mut Checkpoint| c.particles.position[3].push(0.0)),
            ),
            (
                "particles.velocity",
                Box::new(|c: &mut Checkpoint| c.particles.velocity[0][0] = f64::NAN),
            ),
            (
                "particles.id",
                Box::new(|c: &mut Checkpoint| c.particles.id[1] = c.particles.id[0]),
            ),
            (
                "mass",
                Box::new(|c: &mut Checkpoint| {
                    for mass in &mut c.particles.mass {
                        *mass *= 100.0 / 121.0;
                    }
                }),
            ),
            (
                "checkpoint.time",
                Box::new(|c: &mut Checkpoint| c.time = 1.0),
            ),
            (
                "checkpoint.profiles_csv",
                Box::new(|c: &mut Checkpoint| c.time = 0.0015),
            ),
            (
                "checkpoint.removed",
                Box::new(|c: &mut Checkpoint| c.removed = 3),
            ),
            (
                "checkpoint.rate_state",
                Box::new(|c: &mut Checkpoint| {
                    if let Some(state) = &mut c.rate_state {
                        state.velocity.pop();
                    }
                }),
            ),
        ];
        for (name, edit) in &edits {
            let mut edited = checkpoint.clone();
            edit(&mut edited);
            let error = refusal(&run, &controls, &edited)
                .unwrap_or_else(|| panic!("{name}: an edited checkpoint was taken"));
            assert!(error.message.contains(name), "{name}: {error}");
        }
        assert!(
            refusal(&run, &controls, &checkpoint).is_none(),
            "the checkpoint as written resumes"
        );
    }

    #[test]
    fn the_next_checkpoint_time_is_found_in_one_step_for_any_interval() {
        assert_eq!(next_checkpoint_after(0.5, 0.1, 0.2), 0.5);
        // Below the time's rounding every checkpoint step is due: no loop, no hang.
        let next = next_checkpoint_after(1e-300, 1e-300, 1e-3);
        assert!(next >= 1e-3 && next.is_finite(), "{next}");
        let next = next_checkpoint_after(0.1, 0.1, 0.35);
        assert!((next - 0.4).abs() < 1e-12, "{next}");
    }
}
