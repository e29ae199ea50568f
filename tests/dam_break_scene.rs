//! The dam-break scene (`scenes/dam-break.toml`): the column collapses to T = 6 with no particle
//! through a wall, and its surge front leads the experiments of Martin & Moyce (1952) and
//! Koshizuka & Oka (1996) by less than 20 % — within 10 % of Martin & Moyce's from T = 2, past
//! their gate's release — the errors recomputed here from the front rows and the data file,
//! independently of the tool.

mod common;

use std::path::Path;
use std::sync::OnceLock;

const COLUMN: f64 = 0.146;
const TIME_UNIT: f64 = 0.08626347048704283;
const DATASETS: [&str; 3] = [
    "martin-moyce-1.125in",
    "martin-moyce-2.25in",
    "koshizuka-oka-1996",
];

fn scene_run() -> &'static Path {
    static FOLDER: OnceLock<tempfile::TempDir> = OnceLock::new();
    common::run_once(&FOLDER, "scenes/dam-break.toml", &[])
}

fn scalar(name: &str) -> f64 {
    common::scalar(&common::read_summary(scene_run()), name)
        .unwrap_or_else(|| panic!("no scalar {name}"))
}

/// (T, Z/a) of one experiment, from the shipped file.
fn data(dataset: &str) -> Vec<(f64, f64)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/data/dam-break-surge-front.csv");
    std::fs::read_to_string(path)
        .expect("data")
        .lines()
        .filter(|line| line.starts_with(dataset))
        .map(|line| {
            let fields: Vec<f64> = line
                .split(',')
                .skip(1)
                .map(|f| f.parse().unwrap())
                .collect();
            (fields[0], fields[1])
        })
        .collect()
}

/// The front rows of the run in `out` as (T, Z/a).
fn front(out: &Path) -> Vec<(f64, f64)> {
    let text = std::fs::read_to_string(out.join("profiles.csv")).expect("profiles");
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|&h| h == name).expect(name);
    let (observable, time, value) = (column("observable"), column("time"), column("value"));
    text.lines()
        .skip(1)
        .map(|line| line.split(',').collect::<Vec<_>>())
        .filter(|fields| fields[observable] == "front")
        .map(|fields| {
            let t: f64 = fields[time].parse().unwrap();
            let z: f64 = fields[value].parse().unwrap();
            (t / TIME_UNIT, z / COLUMN)
        })
        .collect()
}

/// The largest |Z/Z_data − 1| (signed) over the data points inside the sampled times, from
/// T = `from` on and short of the far wall (Z/a ≤ 3.8), and how many points that is.
fn worst_error_of(front: &[(f64, f64)], dataset: &str, from: f64) -> (f64, usize) {
    let (first, last) = (front[0].0, front[front.len() - 1].0);
    let mut worst: f64 = 0.0;
    let mut points = 0;
    for (time, expected) in data(dataset) {
        if !(first.max(from)..=last).contains(&time) || expected > 3.8 * (1.0 + 1e-12) {
            continue;
        }
        let k = front.partition_point(|&(t, _)| t < time).max(1);
        let ((t0, z0), (t1, z1)) = (front[k - 1], front[k]);
        let z = z0 + (time - t0) / (t1 - t0) * (z1 - z0);
        let relative = z / expected - 1.0;
        if relative.abs() > worst.abs() {
            worst = relative;
        }
        points += 1;
    }
    (worst, points)
}

/// [`worst_error_of`] the scene's run over the whole data range.
fn worst_error(dataset: &str) -> (f64, usize) {
    worst_error_of(&front(scene_run()), dataset, 0.0)
}

#[test]
fn the_column_collapses_to_six_time_units_with_no_particle_through_a_wall() {
    let summary = common::read_summary(scene_run());
    // The scene's containment check fails the run for a particle through a wall.
    assert_eq!(summary["outcome"]["status"], "completed");
    let reached = summary["simulated_time"].as_f64().expect("time") / TIME_UNIT;
    assert!(reached >= 6.0, "reached T = {reached}");
}

#[test]
fn the_surge_front_leads_every_experiment_by_less_than_twenty_percent() {
    for dataset in DATASETS {
        let (worst, points) = worst_error(dataset);
        eprintln!(
            "{dataset}: worst {:+.2} % over {points} points",
            100.0 * worst
        );
        assert!(points >= 4, "{dataset}: {points} points");
        // Measured +17.5 / +15.5 / +15.8 %.
        assert!(
            (0.0..0.2).contains(&worst),
            "{dataset}: {:+.1} %",
            100.0 * worst
        );
        let tool = scalar(&format!("front.{dataset}.worst_relative_error"));
        assert!(
            (tool - worst).abs() <= 1e-9,
            "{dataset}: the tool says {tool}, recomputed {worst}"
        );
        assert_eq!(
            scalar(&format!("front.{dataset}.points_compared")),
            points as f64
        );
    }
}

#[test]
fn martin_moyce_within_ten_percent_past_the_gate_release() {
    // A sub-range, not the whole data range: from T = 2 on, past the early times where Martin &
    // Moyce's front is still slow from the diaphragm's release (dZ/dT 0.55 against the
    // simulation's 0.9), the front is within 10 % of both of their series (measured +8 %).
    // Koshizuka & Oka's lead there is reported, not gated (+15 % at T = 2.72, where their own
    // front is 11 % behind Martin & Moyce's).
    let front = front(scene_run());
    let mut compared = 0;
    for dataset in ["martin-moyce-1.125in", "martin-moyce-2.25in"] {
        let (worst, points) = worst_error_of(&front, dataset, 2.0);
        assert!(points >= 1, "{dataset}: {points} points");
        compared += points;
        assert!(
            worst.abs() <= 0.1,
            "{dataset}: worst {:+.1} % from T = 2",
            100.0 * worst
        );
    }
    assert!(compared >= 3, "{compared} points from T = 2");
    let (worst, _) = worst_error_of(&front, "koshizuka-oka-1996", 2.0);
    eprintln!(
        "koshizuka-oka-1996 from T = 2: worst {:+.1} % (not gated)",
        100.0 * worst
    );
}

#[test]
fn the_density_floor_lets_the_wider_kernel_run_to_six_time_units() {
    // Without the scene's floor (ρ ≥ ρ0), h = 1.25 Δx stops at T = 5.1: a particle thrown into
    // the one-particle run-up jet on the far wall keeps the kernel's missing neighbours as a
    // continuity density deficit and reaches the check's 0.5 ρ0. With it the run completes and
    // the lead stays (measured +14.6 / +12.6 / +14.6 %).
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("wide");
    let output = common::run_scene(
        "scenes/dam-break.toml",
        &out,
        &["--set", "scheme.smoothing_ratio=1.25"],
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let summary = common::read_summary(&out);
    assert_eq!(summary["outcome"]["status"], "completed");
    let reached = summary["simulated_time"].as_f64().expect("time") / TIME_UNIT;
    assert!(reached >= 6.0, "reached T = {reached}");
    let front = front(&out);
    for dataset in DATASETS {
        let (worst, _) = worst_error_of(&front, dataset, 0.0);
        assert!(
            (0.0..0.2).contains(&worst),
            "{dataset}: worst {:+.1} %",
            100.0 * worst
        );
    }
}

#[test]
fn a_sound_speed_below_the_fall_speed_a_sparse_front_or_a_missing_column_is_refused() {
    let folder = tempfile::tempdir().expect("temp dir");
    for (set, key) in [
        // Mach ≥ 1 against the column's free-fall speed √(2 g 2a) = 2.39 m/s.
        (
            "physics.equation_of_state.sound_speed=2.0",
            "physics.equation_of_state.sound_speed",
        ),
        ("output.front.every=1.0", "output.front.every"),
        (
            "output.front.data[1].select={ column = \"set\", value = \"x\" }",
            "output.front.data[1].select.column",
        ),
        (
            "output.front.data[2].select={ column = \"dataset\", value = \"x\" }",
            "output.front.data[2].path",
        ),
    ] {
        let output = common::run_scene(
            "scenes/dam-break.toml",
            &folder.path().join("r"),
            &["--set", set],
        );
        assert_eq!(output.status.code(), Some(2), "{set}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(key), "{set}: {stderr}");
    }
}

#[test]
fn a_dam_break_stopped_and_resumed_ends_in_the_bits_of_an_uninterrupted_run() {
    // Its summary holds NaN (no viscosity: no Reynolds number), written as JSON null: the
    // stopped run's folder must still read back.
    let (whole, cut) = (scene_run(), tempfile::tempdir().expect("temp dir"));
    let cut = cut.path().join("cut");
    let stopped = common::run_scene("scenes/dam-break.toml", &cut, &["--stop-after", "0.25"]);
    assert_eq!(stopped.status.code(), Some(130), "stopped by --stop-after");
    let resumed = common::sph_in(
        Path::new(env!("CARGO_MANIFEST_DIR")),
        &["resume", "--quiet", cut.to_str().expect("path")],
    );
    assert!(
        resumed.status.success(),
        "{}",
        String::from_utf8_lossy(&resumed.stderr)
    );
    for file in ["profiles.csv", "timeseries.csv"] {
        let read = |folder: &Path| std::fs::read_to_string(folder.join(file)).expect(file);
        assert_eq!(read(whole), read(&cut), "{file}");
    }
    let (a, b) = (common::read_summary(whole), common::read_summary(&cut));
    assert_eq!(a["scalars"], b["scalars"]);
    assert_eq!(a["checks"], b["checks"]);
}
