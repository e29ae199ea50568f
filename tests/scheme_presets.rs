//! A scheme preset on a scene (`--scheme`) is the same run as the scene written with the
//! preset's choices, at a coarse resolution: bit for bit where the particles are the same, to
//! the order of the sums where the LAMMPS deck has a wall row that never reaches the fluid.

use std::process::Command;

fn run(arguments: &[&str], out: &std::path::Path) -> (String, serde_json::Value) {
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .arg("run")
        .args(arguments)
        .args(["--quiet", "--out", out.to_str().expect("utf-8 path")])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs");
    assert!(
        output.status.success(),
        "{arguments:?}: {}",
        String::from_utf8_lossy(&output.stderr)
    );
    let profiles = std::fs::read_to_string(out.join("profiles.csv")).expect("profiles.csv");
    let summary = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("JSON");
    (profiles, summary)
}

fn assert_same(scene: &[&str], case: &[&str]) {
    let folder = tempfile::tempdir().expect("temp dir");
    let (scene_profiles, scene_summary) = run(scene, &folder.path().join("scene"));
    let (case_profiles, case_summary) = run(case, &folder.path().join("case"));
    assert_eq!(scene_summary["checks"], case_summary["checks"], "{scene:?}");
    assert_eq!(scene_summary["steps"], case_summary["steps"], "{scene:?}");
    assert_eq!(
        scene_summary["particles"], case_summary["particles"],
        "{scene:?}"
    );
    assert!(
        scene_profiles == case_profiles,
        "{scene:?}: profiles.csv differ"
    );
}

#[test]
fn the_adami_preset_on_the_couette_scene_is_the_scene_itself() {
    // The shipped channel scenes are written with the `adami` preset's choices: laying the
    // preset on them changes no bit.
    for scene in ["couette", "poiseuille-3d"] {
        assert_same(
            &[scene, "--resolution", "10"],
            &[scene, "--resolution", "10", "--scheme", "adami"],
        );
    }
}

#[test]
fn the_lammps_preset_on_the_poiseuille_scene_is_the_lammps_deck() {
    let folder = tempfile::tempdir().expect("temp dir");
    let (deck_profiles, deck) = run(
        &["scenes/lammps-poiseuille-80.toml", "--resolution", "10"],
        &folder.path().join("deck"),
    );
    let (preset_profiles, preset) = run(
        &["poiseuille", "--resolution", "10", "--scheme", "lammps"],
        &folder.path().join("preset"),
    );
    assert_eq!(deck["steps"], preset["steps"]);
    assert_eq!(deck["scheme"], preset["scheme"]);
    assert_eq!(deck["particles"]["fluid"], preset["particles"]["fluid"]);
    // The deck has 4 wall layers, the scene one support (3 for Lucy at h = 1.3 dx): the
    // fourth never reaches the fluid, so only the order of the sums changes.
    assert!(deck["particles"]["wall"].as_u64() > preset["particles"]["wall"].as_u64());
    let l2 = |summary: &serde_json::Value| -> Vec<f64> {
        summary["checks"]
            .as_array()
            .expect("checks")
            .iter()
            .map(|check| check["relative_l2"].as_f64().expect("number"))
            .collect()
    };
    for (a, b) in l2(&deck).iter().zip(l2(&preset)) {
        assert!((a - b).abs() <= 1e-12 * b.abs(), "{a} vs {b}");
    }
    // Row by row (sorted: the particles' order differs), within 1e-12 of each profile's peak.
    let rows = |text: &str| -> Vec<(String, f64, f64, f64)> {
        let mut rows: Vec<(String, f64, f64, f64)> = text
            .lines()
            .skip(1)
            .map(|line| {
                let fields: Vec<&str> = line.split(',').collect();
                let number = |k: usize| fields[k].parse::<f64>().expect("number");
                // A row of no coordinate (a wall measure) sorts first.
                let coordinate = fields[2].parse::<f64>().unwrap_or(f64::NEG_INFINITY);
                (fields[0].to_string(), number(1), coordinate, number(3))
            })
            .collect();
        rows.sort_by(|a, b| {
            (&a.0, a.1, a.2, a.3)
                .partial_cmp(&(&b.0, b.1, b.2, b.3))
                .expect("finite")
        });
        rows
    };
    let (deck_rows, preset_rows) = (rows(&deck_profiles), rows(&preset_profiles));
    assert_eq!(deck_rows.len(), preset_rows.len());
    let peak = |observable: &str, time: f64| {
        deck_rows
            .iter()
            .filter(|row| row.0 == observable && row.1 == time)
            .map(|row| row.3.abs())
            .fold(0.0, f64::max)
    };
    for (a, b) in deck_rows.iter().zip(&preset_rows) {
        assert_eq!((&a.0, a.1), (&b.0, b.1));
        // A density layering is a departure of ρ/ρ_bulk from 1: its digits are the ratio's.
        let scale = if a.0.starts_with("density_layering") {
            1.0
        } else {
            peak(&a.0, a.1)
        };
        assert!((a.3 - b.3).abs() <= 1e-12 * scale, "{a:?} vs {b:?}");
    }
}

#[test]
fn a_preset_is_adjusted_by_keys_only_it_has() {
    // The Couette scene's own step is adaptive; under the LAMMPS preset it is the deck's
    // viscous fraction, whose `fraction` a --set can change (half the step: twice the steps).
    let folder = tempfile::tempdir().expect("temp dir");
    let (_, deck) = run(
        &["couette", "--resolution", "10", "--scheme", "lammps"],
        &folder.path().join("deck"),
    );
    let (_, halved) = run(
        &[
            "couette",
            "--resolution",
            "10",
            "--scheme",
            "lammps",
            "--set",
            "scheme.time_step.fraction=0.075",
        ],
        &folder.path().join("halved"),
    );
    assert_eq!(
        halved["steps"].as_u64().expect("steps"),
        2 * deck["steps"].as_u64().expect("steps")
    );
    assert_eq!(halved["time_step"]["limit"], "fixed");
}
