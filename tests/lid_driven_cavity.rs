//! The shipped lid-driven cavity (Re = 100) against Ghia, Ghia & Shin (1982) Table I, run by
//! name from an unrelated folder; its bound as a gate (exit 4 when it fails, the run still
//! written); and the inputs around it that must be refused: a lid given a `velocity` in a
//! closed box, a wall with both velocities, a table that is missing or lacks the column.

mod common;

use std::path::Path;
use std::process::Output;

const SCENE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/lid-driven-cavity.toml");
const GHIA: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/scenes/data/ghia-1982-re100-u-vertical-centreline.csv"
);

fn sph(arguments: &[&str], folder: &Path) -> Output {
    common::sph_in(folder, arguments)
}

fn summary(out: &Path) -> serde_json::Value {
    common::read_summary(out)
}

/// Ghia's (y, u) points, from the shipped file.
fn ghia_points() -> Vec<(f64, f64)> {
    std::fs::read_to_string(GHIA)
        .expect("Ghia table")
        .lines()
        .filter(|line| line.starts_with(|c: char| c.is_ascii_digit()))
        .map(|line| {
            let (y, u) = line.split_once(',').expect("two columns");
            (y.parse().expect("y"), u.parse().expect("u"))
        })
        .collect()
}

/// The largest |binned u − Ghia u| over Ghia's points inside the bins' centres at `time`,
/// computed here from profiles.csv.
fn largest_difference(out: &Path, time: &str) -> (f64, usize) {
    let text = std::fs::read_to_string(out.join("profiles.csv")).expect("profiles.csv");
    let mut bins: Vec<(f64, f64)> = text
        .lines()
        .filter_map(|line| {
            let fields: Vec<&str> = line.split(',').collect();
            (fields[0] == "velocity_x_binned" && fields[1] == time).then(|| {
                (
                    fields[2].parse().expect("coordinate"),
                    fields[3].parse().expect("value"),
                )
            })
        })
        .collect();
    bins.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut largest: f64 = 0.0;
    let mut compared = 0;
    for (y, u) in ghia_points() {
        let Some(k) = bins.iter().position(|bin| bin.0 >= y) else {
            continue;
        };
        if k == 0 && bins[0].0 > y {
            continue;
        }
        let value = if bins[k].0 == y {
            bins[k].1
        } else {
            let ((y0, u0), (y1, u1)) = (bins[k - 1], bins[k]);
            u0 + (y - y0) / (y1 - y0) * (u1 - u0)
        };
        largest = largest.max((value - u).abs());
        compared += 1;
    }
    (largest, compared)
}

#[test]
fn the_cavity_at_re_100_matches_ghia_on_the_centre_line_within_five_percent_of_the_lid_speed() {
    let folder = tempfile::tempdir().expect("temp dir");
    let output = sph(
        &["run", "lid-driven-cavity", "--quiet", "--out", "cavity"],
        folder.path(),
    );
    let out = folder.path().join("cavity");
    assert_eq!(
        output.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let (largest, compared) = largest_difference(&out, "10");
    // The 15 interior points of Table I (the two wall rows lie outside the bins' centres).
    assert_eq!(compared, 15);
    assert!(
        largest <= 0.05,
        "max |u − u_Ghia| = {largest} m/s (U = 1 m/s)"
    );
    let summary = summary(&out);
    let checks = summary["checks"].as_array().expect("checks");
    let last = checks.last().expect("a check");
    assert_eq!(last["time"], 10.0);
    assert!((last["linf"].as_f64().expect("linf") - largest).abs() < 1e-12);
    assert_eq!(last["gate"]["passed"], true);
    // Only the last sample is gated (the spin-up is not compared with a steady profile).
    assert!(
        checks[..checks.len() - 1]
            .iter()
            .all(|c| c.get("gate").is_none())
    );
}

#[test]
fn a_check_outside_its_bound_exits_with_4_and_the_run_is_still_written() {
    let folder = tempfile::tempdir().expect("temp dir");
    let output = sph(
        &[
            "run",
            SCENE,
            "--resolution",
            "20",
            "--set",
            "end_time=1.0",
            "--set",
            "output.profile.times=[1.0]",
            "--set",
            "output.profile.bound.times=[1.0]",
            "--quiet",
            "--out",
            "cavity",
        ],
        folder.path(),
    );
    assert_eq!(
        output.status.code(),
        Some(4),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let out = folder.path().join("cavity");
    let summary = summary(&out);
    assert_eq!(summary["outcome"]["status"], "completed");
    let gate = &summary["checks"][0]["gate"];
    assert_eq!(gate["passed"], false);
    assert!(gate["value"].as_f64().expect("value") > 0.05);
    assert!(out.join("profiles.csv").is_file());
}

fn assert_refused(scene: &str, with_table: bool, names: &[&str]) {
    let folder = tempfile::tempdir().expect("temp dir");
    if with_table {
        std::fs::create_dir(folder.path().join("data")).expect("data folder");
        std::fs::copy(
            GHIA,
            folder
                .path()
                .join("data/ghia-1982-re100-u-vertical-centreline.csv"),
        )
        .expect("copy table");
    }
    std::fs::write(folder.path().join("scene.toml"), scene).expect("write scene");
    let output = sph(
        &[
            "run",
            "scene.toml",
            "--resolution",
            "10",
            "--quiet",
            "--out",
            "out",
        ],
        folder.path(),
    );
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{names:?}: {stderr}");
    for name in names {
        assert!(stderr.contains(name), "`{name}` not in: {stderr}");
    }
    assert!(
        !folder.path().join("out").exists(),
        "{names:?}: output written"
    );
}

fn cavity() -> String {
    std::fs::read_to_string(SCENE).expect("scene")
}

#[test]
fn a_lid_that_moves_out_of_a_closed_box_is_refused_and_pointed_to_surface_velocity() {
    let scene = cavity().replace("surface_velocity = [1.0, 0.0]", "velocity = [1.0, 0.0]");
    assert_ne!(scene, cavity());
    assert_refused(
        &scene,
        true,
        &["wall[1].velocity", "lid", "surface_velocity"],
    );
}

#[test]
fn a_wall_with_both_a_velocity_and_a_surface_velocity_is_refused() {
    let scene = cavity().replace(
        "surface_velocity = [1.0, 0.0]",
        "surface_velocity = [1.0, 0.0]\nvelocity = [0.5, 0.0]",
    );
    assert_refused(
        &scene,
        true,
        &["wall[1].surface_velocity", "one of the two"],
    );
}

#[test]
fn a_missing_table_or_column_is_named() {
    assert_refused(
        &cavity(),
        false,
        &["output.profile.reference.path", "ghia-1982"],
    );
    let scene = cavity().replace("value = \"u\"", "value = \"w\"");
    assert_refused(
        &scene,
        true,
        &["output.profile.reference.value", "w", "y, u"],
    );
    let scene = cavity().replace("times = [10.0] }", "times = [7.0] }");
    assert_refused(&scene, true, &["output.profile.bound.times", "7"]);
}
