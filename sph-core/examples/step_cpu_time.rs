//! CPU time per step of the benches' periodic box (2D, N ≈ 1e5, one thread), from the
//! thread's own CPU clock: a steadier number than wall time on a shared machine.
//! `cargo run --release -p sph-core --example step_cpu_time [-- particles steps threads reorder
//! dimension]` (`reorder`: steps between sorts by cell, 0 = never, `-` the simulation's
//! default; `dimension`: 2 or 3, default 2)
//! (with more than one thread the CPU column is the calling thread's share only: read the
//! wall column then, on a quiet machine).

#[path = "../benches/common/mod.rs"]
mod common;

use sph_core::integrator::{RateModel, view};
use sph_core::model::DensityMethod;
use sph_core::terms::ParticleRate;

fn main() {
    let mut args = std::env::args().skip(1);
    let target: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(100_000);
    let steps: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(200);
    let threads: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(1);
    let reorder: Option<u64> = args.next().and_then(|v| v.parse().ok());
    let dimension: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(2);
    match dimension {
        2 => run::<2>(target, steps, threads, reorder),
        3 => run::<3>(target, steps, threads, reorder),
        other => eprintln!("dimension {other}: accepted 2 or 3"),
    }
}

fn run<const D: usize>(target: usize, steps: usize, threads: usize, reorder: Option<u64>) {
    let pool = common::pool(threads);
    pool.install(|| {
        let mut scene = common::periodic_box::<D, _>(
            common::per_axis::<D>(target),
            common::standard_terms(),
            DensityMethod::Continuity,
        );
        if let Some(interval) = reorder {
            scene.reorder_interval = interval;
        }
        let n = scene.particles.len();
        // Rayon runs the one-thread pool's work on its worker thread: time it there.
        let cpu_start = common::thread_cpu_seconds();
        let wall = std::time::Instant::now();
        for _ in 0..steps {
            scene.step_until(f64::INFINITY).expect("box stays sane");
        }
        let cpu = common::thread_cpu_seconds() - cpu_start;
        let wall = wall.elapsed().as_secs_f64();
        let builds = scene.model.neighbour_list_builds();
        println!(
            "particles {n}, steps {steps}, threads {threads}: {:.1} ns/particle-step CPU, {:.1} wall; \
             neighbour list built {builds} times",
            1e9 * cpu / (n * steps) as f64,
            1e9 * wall / (n * steps) as f64
        );
        // The passes alone, at fixed positions (ns per particle: this thread's CPU, and wall).
        let repeats = steps.max(10);
        let per_particle = |seconds: f64| 1e9 * seconds / (n * repeats) as f64;
        let timed = |work: &mut dyn FnMut()| {
            let cpu = common::thread_cpu_seconds();
            let wall = std::time::Instant::now();
            work();
            let wall = wall.elapsed().as_secs_f64();
            let cpu = common::thread_cpu_seconds() - cpu;
            format!("{:.1} CPU / {:.1} wall", per_particle(cpu), per_particle(wall))
        };
        let mut density_rates = Vec::new();
        let mut rates: Vec<ParticleRate<D>> = Vec::new();
        let particles = scene.particles.clone();
        let model = &mut scene.model;
        let density = timed(&mut || {
            for _ in 0..repeats {
                model.density_rates(view(&particles), &mut density_rates);
            }
        });
        let force = timed(&mut || {
            for _ in 0..repeats {
                model.rates_at_same_positions(view(&particles), &mut rates);
            }
        });
        // The two as kick-drift-kick runs them: the force pass replays the density pass's pairs.
        let both = timed(&mut || {
            for _ in 0..repeats {
                model.density_rates(view(&particles), &mut density_rates);
                model.rates_at_same_positions(view(&particles), &mut rates);
            }
        });
        // Alternating between two nearby position sets: every density pass finds its pairs anew.
        let mut moved = particles.clone();
        for position in &mut moved.position {
            position[0] += 1e-12;
            model.domain().wrap(position);
        }
        let density_new_positions = timed(&mut || {
            for k in 0..repeats {
                let state = if k % 2 == 0 { &moved } else { &particles };
                model.density_rates(view(state), &mut density_rates);
            }
        });
        println!(
            "ns per particle: density pass {density}, force pass {force}, \
             density then force pass {both}, density pass at new positions {density_new_positions}"
        );
    });
}
