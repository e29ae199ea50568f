//! The dam-break scene (`scenes/dam-break.toml`): the column collapses along a 15a tank to
//! T = 10.5 with no particle through a wall. Against Martin & Moyce (1952) and Koshizuka & Oka
//! (1996), each in the data's own conventions, and against the released column's pressure
//! (Penney & Thornhill 1952), the errors recomputed here from the rows and the data files,
//! independently of the tool. What the scene does not meet (the front within 5 % on the
//! normalised clock, its speed, the late column, the pressure once the transient has settled)
//! is stated here as the measured gap with its cause (docs/validation/).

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

/// (time, value) pairs of a data file's two numeric columns (the last two), of the rows that
/// start with `dataset` (all rows for none).
fn table(file: &str, dataset: Option<&str>) -> Vec<(f64, f64)> {
    let path = Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("scenes/data")
        .join(file);
    std::fs::read_to_string(path)
        .expect("data")
        .lines()
        .filter(|line| !line.starts_with('#'))
        .skip(1)
        .filter(|line| dataset.is_none_or(|name| line.starts_with(&format!("{name},"))))
        .map(|line| {
            let fields: Vec<f64> = line
                .split(',')
                .rev()
                .take(2)
                .map(|f| f.parse().expect("a number"))
                .collect();
            (fields[1], fields[0])
        })
        .collect()
}

/// The rows `observable` of the run in `out` as (time, coordinate, value, reference).
fn rows(out: &Path, observable: &str) -> Vec<(f64, f64, f64, f64)> {
    let text = std::fs::read_to_string(out.join("profiles.csv")).expect("profiles");
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|&h| h == name).expect(name);
    let number = |text: &str| text.parse::<f64>().unwrap_or(f64::NAN);
    let (kind, time, coordinate, value, reference) = (
        column("observable"),
        column("time"),
        column("coordinate"),
        column("value"),
        column("reference"),
    );
    text.lines()
        .skip(1)
        .map(|line| line.split(',').collect::<Vec<_>>())
        .filter(|fields| fields[kind] == observable)
        .map(|fields| {
            (
                number(fields[time]),
                number(fields[coordinate]),
                number(fields[value]),
                number(fields[reference]),
            )
        })
        .collect()
}

/// `samples` (ascending in time) at `time`, linear between samples; `None` outside them.
fn at(samples: &[(f64, f64)], time: f64) -> Option<f64> {
    let (first, last) = (samples.first()?.0, samples.last()?.0);
    if !(first..=last).contains(&time) {
        return None;
    }
    let k = samples.partition_point(|&(t, _)| t < time).max(1);
    let ((t0, z0), (t1, z1)) = (samples[k - 1], samples[k]);
    Some(z0 + (time - t0) / (t1 - t0) * (z1 - z0))
}

/// The front rows of the run in `out` as (T, Z/a).
fn front(out: &Path) -> Vec<(f64, f64)> {
    rows(out, "front")
        .into_iter()
        .map(|(t, _, z, _)| (t / TIME_UNIT, z / COLUMN))
        .collect()
}

/// The largest |Z/Z_data − 1| (signed) over the data points inside the sampled times, from
/// T = `from` on, up to Z/a = `up_to` (Koshizuka & Oka's short of their tank's far wall,
/// Z/a ≤ 3.8), and how many points that is.
fn worst_error_of(front: &[(f64, f64)], dataset: &str, from: f64, up_to: f64) -> (f64, usize) {
    let (first, last) = (front[0].0, front[front.len() - 1].0);
    let mut worst: f64 = 0.0;
    let mut points = 0;
    for (time, expected) in table("dam-break-surge-front.csv", Some(dataset)) {
        let up_to = if dataset == "koshizuka-oka-1996" {
            up_to.min(3.8)
        } else {
            up_to
        };
        if !(first.max(from)..=last).contains(&time) || expected > up_to * (1.0 + 1e-12) {
            continue;
        }
        let z = at(front, time).expect("inside the sampled times");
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
    worst_error_of(&front(scene_run()), dataset, 0.0, f64::INFINITY)
}

#[test]
fn the_column_collapses_to_ten_and_a_half_time_units_with_no_particle_through_a_wall() {
    let summary = common::read_summary(scene_run());
    // The scene's containment check fails the run for a particle through a wall.
    assert_eq!(summary["outcome"]["status"], "completed");
    let reached = summary["simulated_time"].as_f64().expect("time") / TIME_UNIT;
    assert!(reached >= 10.5 - 1e-9, "reached T = {reached}");
}

#[test]
fn the_normalised_clock_shifts_an_instant_release_by_what_landet_reports() {
    // Martin & Moyce shifted every record so that the front passes Z = 1.44 at T = 1.19; the
    // same rule applied to the run shifts it by ΔT = 0.25 (0.29 at 40 across), inside the
    // 0.21–0.27 that Landet et al. (2018) report for solvers that release instantly.
    let front = front(scene_run());
    let k = front
        .iter()
        .position(|&(_, z)| z >= 1.44)
        .expect("Z = 1.44");
    let ((t0, z0), (t1, z1)) = (front[k - 1], front[k]);
    let shift = 1.19 - (t0 + (1.44 - z0) / (z1 - z0) * (t1 - t0));
    assert!((0.21..=0.27).contains(&shift), "ΔT = {shift}");
    let tool = scalar("front.table2-2.25in.clock_shift") / TIME_UNIT;
    assert!(
        (tool - shift).abs() < 1e-9,
        "the tool says {tool}, recomputed {shift}"
    );
    // On that clock the front trails Table 2 (2.25 in) by 5 % or less up to Z = 4 and by
    // 11.3 % at most over the whole range (to Z = 14; 8.7 % at 40 across): the 5 % gate is
    // not met, the lag grows where the tongue is a few particles thick.
    let data = table("martin-moyce-1952-table2.csv", Some("table2-2.25in"));
    let shifted: Vec<(f64, f64)> = front.iter().map(|&(t, z)| (t + shift, z)).collect();
    let mut worst: f64 = 0.0;
    for &(time, expected) in &data {
        let Some(z) = at(&shifted, time) else {
            continue;
        };
        let relative = z / expected - 1.0;
        if expected <= 4.0 && time > 1.0 {
            assert!(
                relative.abs() <= 0.06,
                "T = {time}: {:+.1} %",
                100.0 * relative
            );
        }
        if relative.abs() > worst.abs() {
            worst = relative;
        }
    }
    let tool = scalar("front.table2-2.25in.worst_relative_error");
    assert!(
        (tool - worst).abs() < 1e-9,
        "the tool says {tool}, recomputed {worst}"
    );
    assert!(
        (-0.12..0.0).contains(&worst),
        "worst {:+.1} %",
        100.0 * worst
    );
}

#[test]
fn the_front_speed_lies_between_the_two_column_sizes_and_short_of_the_larger() {
    // dZ/dT over 5 ≤ Z ≤ 9 needs no clock. The two columns disagree (2.25 in: 1.74; 1.125 in:
    // 1.26, its data reach Z = 6.8); inviscid shallow water (Ritter) gives 2. The run's 1.51
    // (1.56 at 40 across) is 13 % short of the larger column: the 5 % gate is not met.
    let speed = scalar("front.table2-2.25in.speed");
    let larger = scalar("front.table2-2.25in.speed_reference");
    let smaller = scalar("front.table2-1.125in.speed_reference");
    let slope = |points: &[(f64, f64)]| common::least_squares_slope(points).0;
    let inside = |points: &[(f64, f64)]| -> Vec<(f64, f64)> {
        points
            .iter()
            .copied()
            .filter(|&(_, z)| (5.0..=9.0).contains(&z))
            .collect()
    };
    let data = table("martin-moyce-1952-table2.csv", Some("table2-2.25in"));
    assert!((slope(&inside(&data)) - larger).abs() < 1e-9, "{larger}");
    let front = front(scene_run());
    let past = front.iter().position(|&(_, z)| z > 9.0).expect("Z = 9");
    assert!(
        (slope(&inside(&front[..past])) - speed).abs() < 1e-9,
        "{speed}"
    );
    assert!(
        smaller < speed && speed < larger,
        "{smaller} < {speed} < {larger}"
    );
    assert!(speed < 2.0, "faster than Ritter's inviscid front: {speed}");
}

#[test]
fn the_column_at_the_back_wall_falls_as_martin_and_moyce_measured_until_half_height() {
    // Table 6 is on the release's clock: no shift. Within 5 % while the column is above
    // half its height (τ ≤ 1.84, measured ≤ 3.6 % to τ = 1.66); later the run's column
    // drains more slowly (+11 % at τ = 2, +59 % at τ = 7.4, where 0.06 of it is left).
    let time_unit = (COLUMN / 9.81_f64).sqrt();
    let column: Vec<(f64, f64)> = rows(scene_run(), "column")
        .into_iter()
        .map(|(t, _, h, _)| (t / time_unit, h / (2.0 * COLUMN)))
        .collect();
    let mut compared = 0;
    for (tau, expected) in table("martin-moyce-1952-table6.csv", None) {
        let Some(height) = at(&column, tau) else {
            continue;
        };
        let relative = height / expected - 1.0;
        if expected >= 0.6 {
            compared += 1;
            assert!(
                relative.abs() <= 0.05,
                "τ = {tau}: {:+.1} %",
                100.0 * relative
            );
        } else {
            assert!(relative > 0.0, "τ = {tau}: the run drains more slowly");
        }
    }
    assert!(compared >= 7, "{compared} points above half height");
}

#[test]
fn the_wall_pressure_is_hydrostatic_until_the_release_reaches_the_wall() {
    // Before the rarefaction from the released face arrives (a / c0 = 6.1 ms at the back
    // wall), the back wall carries the hydrostatic start, ρ0 g (H − y). The probes read it
    // within one spacing of head, ρ0 g Δx (their Shepard average is one-sided at the floor
    // and the top: its particles' mean height is off by a fraction of a spacing).
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("early");
    let output = common::run_scene(
        "scenes/dam-break.toml",
        &out,
        &[
            "--set",
            "end_time=0.01",
            "--set",
            "output.front.every=0.001",
            "--set",
            "output.column.every=0.001",
            "--set",
            "output.wall_pressure.window=[0.0, 0.01]",
        ],
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let back_wall = rows(&out, "wall_pressure:back-wall");
    let early: Vec<_> = back_wall.iter().filter(|row| row.0 <= 0.003).collect();
    assert!(early.len() >= 21 * 5, "{} rows", early.len());
    for &&(time, height, value, _) in &early {
        let hydrostatic = 1000.0 * 9.81 * (2.0 * COLUMN - height);
        assert!(
            (value - hydrostatic).abs() <= 1000.0 * 9.81 * COLUMN / 20.0,
            "t = {time}, y = {height}: {value} against {hydrostatic}"
        );
    }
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
        let (worst, points) = worst_error_of(&front, dataset, 2.0, f64::INFINITY);
        assert!(points >= 1, "{dataset}: {points} points");
        compared += points;
        assert!(
            worst.abs() <= 0.1,
            "{dataset}: worst {:+.1} % from T = 2",
            100.0 * worst
        );
    }
    assert!(compared >= 3, "{compared} points from T = 2");
    let (worst, _) = worst_error_of(&front, "koshizuka-oka-1996", 2.0, f64::INFINITY);
    eprintln!(
        "koshizuka-oka-1996 from T = 2: worst {:+.1} % (not gated)",
        100.0 * worst
    );
}

#[test]
fn the_density_floor_lets_the_wider_kernel_run_to_the_end() {
    // Without a floor (ρ ≥ ρ0), h = 1.25 Δx stopped at T = 5.1 in a 4a tank: a particle thrown
    // into the one-particle run-up jet on the far wall keeps the kernel's missing neighbours as
    // a continuity density deficit and reaches the check's 0.5 ρ0. With it the run completes
    // and the lead over the 4a tank's range stays (measured +14.6 / +12.6 / +14.6 % there).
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
    assert!(reached >= 10.5 - 1e-9, "reached T = {reached}");
    let front = front(&out);
    for dataset in DATASETS {
        // Over the 4a tank's range, Z ≤ 3.8 (further on the thin tongue trails: −20.8 % at
        // the end of the 2.25 in series).
        let (worst, _) = worst_error_of(&front, dataset, 0.0, 3.8);
        assert!(
            (0.0..0.2).contains(&worst),
            "{dataset}: worst {:+.1} %",
            100.0 * worst
        );
    }
}

#[test]
fn a_sound_speed_below_the_fall_speed_and_other_bad_settings_are_refused_by_name() {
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
        // A column read along the floor, a window past the end, fcc in 2D.
        (
            "output.column.definition=\"floor-tongue\"",
            "output.column.definition",
        ),
        (
            "output.wall_pressure.window=[0.5, 2.0]",
            "output.wall_pressure.window",
        ),
        ("lattice=\"fcc\"", "lattice"),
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
