//! The Taylor–Green vortex (`scenes/taylor-green.toml`) against the exact solution of Taylor &
//! Green (1937): the velocity field recomputed here from the particles of the last snapshot,
//! and the kinetic energy's decay rate fitted here to the run's time series, independently of
//! the tool's checks; plain WCSPH (δ = 0) clumps and decays too fast.

use std::f64::consts::PI;
mod common;

use std::path::Path;
use std::process::Output;
use std::sync::OnceLock;

const KINEMATIC_VISCOSITY: f64 = 0.01;

fn run(out: &Path, extra: &[&str]) -> Output {
    common::run_scene("scenes/taylor-green.toml", out, extra)
}

/// The scene's run folder, with a snapshot at t = 2 L/U (run once for every test).
fn scene_run() -> &'static Path {
    static FOLDER: OnceLock<tempfile::TempDir> = OnceLock::new();
    common::run_once(&FOLDER, "scenes/taylor-green.toml", &["--snapshots", "2"])
}

fn summary() -> serde_json::Value {
    common::read_summary(scene_run())
}

/// The scene's check `name` at every time it was made: (time, relative L2).
fn checks(name: &str) -> Vec<(f64, f64)> {
    summary()["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .filter(|check| check["name"] == name)
        .map(|check| {
            (
                check["time"].as_f64().expect("time"),
                check["relative_l2"].as_f64().expect("relative_l2"),
            )
        })
        .collect()
}

/// The summary's smallest particle separation, in Δx.
fn minimum_separation(summary: &serde_json::Value) -> f64 {
    common::scalar(summary, "minimum_separation_over_spacing").expect("minimum separation")
}

/// The exact decay rate of the kinetic energy, 4 ν k², k = 2π/L (L = 1 m).
fn exact_decay_rate() -> f64 {
    4.0 * KINEMATIC_VISCOSITY * (2.0 * PI).powi(2)
}

/// The decay rate −d ln E / dt, least squares over the run's time series (every 0.05 L/U).
fn fitted_decay_rate(out: &Path) -> f64 {
    let series = common::read_series(out);
    let points: Vec<(f64, f64)> = series
        .column("time")
        .into_iter()
        .zip(series.column("kinetic_energy"))
        .map(|(time, energy)| (time, energy.ln()))
        .collect();
    assert!(points.len() >= 40, "{} series rows", points.len());
    -common::least_squares_slope(&points).0
}

#[test]
fn kinetic_energy_decays_within_five_percent_of_the_analytic_rate_with_density_diffusion() {
    // Measured +1.8 %.
    let error = fitted_decay_rate(scene_run()) / exact_decay_rate() - 1.0;
    assert!(
        error.abs() <= 0.05,
        "decay-rate error {:+.2} %",
        100.0 * error
    );
}

#[test]
fn plain_wcsph_clumps_and_decays_far_too_fast() {
    // δ = 0: the same scene without density diffusion. Its gates fail (exit 4); what it shows
    // is the failure: measured +22 % decay rate, 31 % velocity error, particles 1e-3 Δx apart.
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("plain");
    let output = run(&out, &["--set", "scheme.density_diffusion.delta=0"]);
    assert_eq!(
        output.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let plain = common::read_summary(&out);
    assert_eq!(plain["outcome"]["status"], "completed");
    let error = fitted_decay_rate(&out) / exact_decay_rate() - 1.0;
    let separation = minimum_separation(&plain);
    let fixed = minimum_separation(&summary());
    assert!(
        error > 0.1,
        "plain WCSPH decay-rate error only {:+.2} %",
        100.0 * error
    );
    assert!(
        separation < 0.1 && fixed > 0.2,
        "min separation plain {separation:.3} Δx, δ-SPH {fixed:.3} Δx"
    );
}

#[test]
fn the_run_records_its_initial_arrangement() {
    let perturbation = &summary()["parameters"]["fluid"][0]["perturbation"];
    assert_eq!(perturbation["amplitude"], 0.2);
    assert!(perturbation["seed"].as_u64().is_some(), "{perturbation}");
}

#[test]
fn every_particle_velocity_is_within_five_percent_of_the_exact_vortex_at_two_time_units() {
    // From the snapshot: id type x y z vx vy vz rho per particle.
    let dump = std::fs::read_to_string(scene_run().join("snapshots/snapshot-t2.dump"))
        .expect("snapshot at t = 2");
    let atoms = dump.split("ITEM: ATOMS").nth(1).expect("atoms");
    let (time, k) = (2.0, 2.0 * PI);
    let decay = (-2.0 * KINEMATIC_VISCOSITY * k * k * time).exp();
    let (mut error, mut norm, mut count) = (0.0, 0.0, 0);
    for line in atoms.lines().skip(1) {
        let fields: Vec<f64> = line
            .split_whitespace()
            .map(|f| f.parse().unwrap())
            .collect();
        let (x, y, u, v) = (fields[2], fields[3], fields[5], fields[6]);
        let exact_u = (k * x).sin() * (k * y).cos() * decay;
        let exact_v = -(k * x).cos() * (k * y).sin() * decay;
        error += (u - exact_u).powi(2) + (v - exact_v).powi(2);
        norm += exact_u.powi(2) + exact_v.powi(2);
        count += 1;
    }
    assert_eq!(count, 2500);
    let relative_l2 = (error / norm).sqrt();
    // Measured 4.3 %.
    assert!(
        relative_l2 <= 0.05,
        "velocity relative L2 {relative_l2:.3e}"
    );
    let tool = checks("velocity")
        .last()
        .copied()
        .expect("a check at t = 2");
    assert_eq!(tool.0, 2.0);
    assert!(
        (tool.1 - relative_l2).abs() <= 1e-6 * relative_l2,
        "the tool says {}",
        tool.1
    );
}

#[test]
fn the_scene_gates_pass_and_record_the_clumping_measure() {
    let summary = summary();
    let gated: Vec<&serde_json::Value> = summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .filter(|check| !check["gate"].is_null())
        .collect();
    assert_eq!(gated.len(), 2, "velocity and kinetic energy at t = 2");
    assert!(gated.iter().all(|check| check["gate"]["passed"] == true));
    let separation = minimum_separation(&summary);
    assert!(separation > 0.2, "particles {separation:.3} Δx apart");
}

#[test]
fn shifting_and_the_initial_flow_are_refused_where_they_cannot_hold() {
    let folder = tempfile::tempdir().expect("temp dir");
    let original = std::fs::read_to_string(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/taylor-green.toml"),
    )
    .expect("scene");
    let edited = |from: &str, to: &str| {
        assert!(original.contains(from), "{from}");
        original.replacen(from, to, 1)
    };
    let set = |value: &str| -> Vec<String> { vec!["--set".into(), value.into()] };
    for (text, extra, key) in [
        (
            original.clone(),
            set("scheme.shifting={ coefficient = -1.0 }"),
            "scheme.shifting.coefficient",
        ),
        (
            edited(
                "name = \"vortex\"",
                "name = \"vortex\"\nvelocity = [1.0, 0.0]",
            ),
            vec![],
            "fluid[0].initial",
        ),
        (
            edited("amplitude = 0.2", "amplitude = 0.6"),
            vec![],
            "fluid[0].perturbation.amplitude",
        ),
        (
            original.clone(),
            set("output.field.bounds.velocity={ norm = \"l2\", at_most = 0.1, times = [0.3] }"),
            "output.field.bounds.velocity.times",
        ),
        (
            original
                .replacen("dimension = 2", "dimension = 3", 1)
                .replace("lower = [0.0, 0.0]", "lower = [0.0, 0.0, 0.0]")
                .replace("upper = [1.0, 1.0]", "upper = [1.0, 1.0, 1.0]")
                .replace("periodic = [true, true]", "periodic = [true, true, true]"),
            vec![],
            "fluid[0].initial.kind",
        ),
    ] {
        let (scene, out) = (
            folder.path().join("scene.toml"),
            folder.path().join("refused"),
        );
        std::fs::write(&scene, text).expect("scene written");
        let mut arguments = vec!["run", scene.to_str().expect("path"), "--out"];
        arguments.push(out.to_str().expect("path"));
        arguments.extend(extra.iter().map(String::as_str));
        let output = common::sph_in(folder.path(), &arguments);
        assert_eq!(output.status.code(), Some(2), "{key}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(key), "{key}: {stderr}");
    }
}

/// The run at 30 across with `extra`: (velocity relative L2 at t = 2, minimum separation / Δx).
fn coarse_run(extra: &[&str]) -> (f64, f64) {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("coarse");
    // The gates are set for 50 across: at 30 the velocity gate fails (exit 4), the run completes.
    let output = run(&out, &[&["--resolution", "30"], extra].concat());
    assert!(
        matches!(output.status.code(), Some(0 | 4)),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let summary = common::read_summary(&out);
    assert_eq!(summary["outcome"]["status"], "completed");
    let velocity = summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .rfind(|check| check["name"] == "velocity" && check["time"] == 2.0)
        .expect("velocity check at t = 2")["relative_l2"]
        .as_f64()
        .expect("number");
    let separation = minimum_separation(&summary);
    (velocity, separation)
}

#[test]
fn particle_shifting_keeps_the_vortex_particles_apart_without_losing_accuracy() {
    let (plain_velocity, plain_separation) = coarse_run(&[]);
    let (velocity, separation) = coarse_run(&["--set", "scheme.shifting={ coefficient = 2.0 }"]);
    eprintln!(
        "30 across, t = 2: velocity relative L2 {plain_velocity:.4} → {velocity:.4} with shifting \
         A = 2, minimum separation {plain_separation:.3} → {separation:.3} Δx"
    );
    // Measured 0.31 → 0.59 Δx, 6.9 → 7.1 %.
    assert!(
        separation >= plain_separation + 0.15,
        "shifting: {separation:.3} Δx against {plain_separation:.3} without"
    );
    assert!(
        velocity <= 1.1 * plain_velocity,
        "shifting: velocity error {velocity:.4} against {plain_velocity:.4} without"
    );
}

#[test]
fn a_run_with_shifting_stopped_and_resumed_ends_in_the_bits_of_an_uninterrupted_one() {
    let folder = tempfile::tempdir().expect("temp dir");
    let shifted = [
        "--resolution",
        "30",
        "--set",
        "scheme.shifting={ coefficient = 2.0 }",
    ];
    let (whole, cut) = (folder.path().join("whole"), folder.path().join("cut"));
    run(&whole, &shifted);
    let stopped = run(&cut, &[&shifted[..], &["--stop-after", "1.0"]].concat());
    assert_eq!(stopped.status.code(), Some(130), "stopped by --stop-after");
    let resumed = common::sph_in(
        folder.path(),
        &["resume", "--quiet", cut.to_str().expect("path")],
    );
    assert!(
        matches!(resumed.status.code(), Some(0 | 4)),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    for file in ["profiles.csv", "timeseries.csv"] {
        let read = |folder: &Path| std::fs::read_to_string(folder.join(file)).expect(file);
        assert_eq!(read(&whole), read(&cut), "{file}");
    }
}
