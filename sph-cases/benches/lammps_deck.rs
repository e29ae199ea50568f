//! The LAMMPS-equivalent configuration as a criterion bench: the LAMMPS SPH deck's
//! 2D Poiseuille channel at 80 particles across (Lucy kernel, support 2.6 Δx, continuity
//! density, Tait, Morris viscosity, 4 layers of fixed wall particles, the LAMMPS `fix sph`
//! integrator, dt = 0.15 Δx²/ν) — the built-in `poiseuille` case with `Scheme::lammps()`,
//! which `tests/scene_matches_case.rs` holds bit for bit equal to
//! `scenes/lammps-poiseuille-80.toml` (`docs/performance.md` compares it with LAMMPS run on the
//! same machine).
//!
//! One iteration is the case run to its first sample time, t = 0.0225 s (960 steps, 3520
//! particles); the time counted is the case's own time loop (`CaseRun::wall_seconds`: the
//! set-up, lattice and first neighbour search excluded), so criterion's throughput is
//! particle-steps per second of stepping. `cargo bench -p sph-cases --bench lammps_deck`.

use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sph_cases::{ChannelFlow, Scheme};

const RESOLUTION: usize = 80;
const END_TIME: f64 = 0.0225;

fn deck() -> ChannelFlow {
    ChannelFlow {
        sample_times: vec![END_TIME],
        ..ChannelFlow::poiseuille()
    }
}

fn bench_deck(c: &mut Criterion) {
    let case = deck();
    let scheme = Scheme::lammps();
    let probe = case
        .run::<2>(RESOLUTION, &scheme)
        .expect("the LAMMPS deck runs");
    let particles = probe.summary.fluid_particles + probe.summary.wall_particles;
    let particle_steps = particles as u64 * probe.steps;
    let mut group = c.benchmark_group("lammps_deck/poiseuille-80");
    group.sample_size(10);
    group.throughput(Throughput::Elements(particle_steps));
    for threads in [1, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .expect("thread pool");
        group.bench_function(format!("{threads}t"), |b| {
            b.iter_custom(|iterations| {
                (0..iterations)
                    .map(|_| {
                        let run = pool
                            .install(|| case.run::<2>(RESOLUTION, &scheme))
                            .expect("the LAMMPS deck runs");
                        assert_eq!(run.steps, probe.steps, "same steps every run");
                        Duration::from_secs_f64(run.wall_seconds)
                    })
                    .sum()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_deck);
criterion_main!(benches);
