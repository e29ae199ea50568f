//! The LAMMPS deck as a criterion bench: `scenes/lammps-poiseuille-80.toml` (the LAMMPS SPH
//! deck's 2D Poiseuille channel at 80 particles across: Lucy kernel, support 2.6 Δx,
//! continuity density, Tait, Morris viscosity, 4 layers of fixed wall particles, the LAMMPS
//! `fix sph` integrator, dt = 0.15 Δx²/ν) run by the `sph` tool, as a user runs it
//! (`docs/performance.md` compares it with LAMMPS run on the same machine).
//!
//! One iteration is the scene run to its first sample time, t = 0.0225 s (960 steps, 3520
//! particles); the time counted is the run's own time loop (`wall_seconds` of its
//! `summary.json`: start-up, lattice and first neighbour search excluded), so criterion's
//! throughput is particle-steps per second of stepping. `cargo bench --bench lammps_deck`.

use std::path::Path;
use std::process::Command;
use std::time::Duration;

use criterion::{Criterion, Throughput, criterion_group, criterion_main};

/// Runs the deck to 0.0225 s on `threads` threads into `out`: (steps, particles, wall seconds).
fn run_deck(threads: usize, out: &Path) -> (u64, u64, f64) {
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", "lammps-poiseuille-80", "--quiet", "--force"])
        .args(["--set", "end_time=0.0225"])
        .args(["--set", "output.profile.times=[0.0225]"])
        .arg("--out")
        .arg(out)
        .env("RAYON_NUM_THREADS", threads.to_string())
        .output()
        .expect("sph runs");
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    let summary: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    let number = |value: &serde_json::Value| value.as_f64().expect("a number");
    let particles = number(&summary["particles"]["fluid"]) + number(&summary["particles"]["wall"]);
    (
        summary["steps"].as_u64().expect("steps"),
        particles as u64,
        number(&summary["wall_seconds"]),
    )
}

fn bench_deck(c: &mut Criterion) {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let (steps, particles, _) = run_deck(1, &out);
    let mut group = c.benchmark_group("lammps_deck/poiseuille-80");
    group.sample_size(10);
    group.throughput(Throughput::Elements(particles * steps));
    for threads in [1, 2] {
        group.bench_function(format!("{threads}t"), |b| {
            b.iter_custom(|iterations| {
                (0..iterations)
                    .map(|_| {
                        let (run_steps, _, seconds) = run_deck(threads, &out);
                        assert_eq!(run_steps, steps, "same steps every run");
                        Duration::from_secs_f64(seconds)
                    })
                    .sum()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, bench_deck);
criterion_main!(benches);
