//! The shipped scene files give bit for bit the same profiles and errors as the built-in
//! cases they describe, at a coarse resolution.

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
fn couette_scene_matches_the_built_in_case() {
    assert_same(
        &["scenes/couette.toml", "--resolution", "10"],
        &["couette", "--resolution", "10", "--scheme", "adami"],
    );
}

#[test]
fn poiseuille_scene_matches_the_built_in_case() {
    assert_same(
        &["scenes/poiseuille.toml", "--resolution", "10"],
        &["poiseuille", "--resolution", "10", "--scheme", "adami"],
    );
}

#[test]
fn lammps_deck_scene_matches_the_lammps_scheme_case() {
    assert_same(
        &["scenes/lammps-poiseuille-80.toml", "--resolution", "10"],
        &["poiseuille", "--resolution", "10", "--scheme", "lammps"],
    );
}

#[test]
fn tank_scene_matches_the_built_in_case() {
    let diffusion = toml::from_str::<toml::Table>(
        &std::fs::read_to_string(concat!(
            env!("CARGO_MANIFEST_DIR"),
            "/scenes/tank-drainage.toml"
        ))
        .expect("scene"),
    )
    .expect("TOML")["scheme"]["density_diffusion"]["delta"]
        .as_float()
        .expect("delta");
    let diffusion_set = format!("case.density_diffusion={diffusion}");
    assert_same(
        &["scenes/tank-drainage.toml", "--set", "end_time=0.05"],
        &[
            "tank-drainage",
            "--scheme",
            "adami",
            "--set",
            "case.end_time=0.05",
            "--set",
            &diffusion_set,
        ],
    );
}

#[test]
fn couette_slab_scene_matches_the_built_in_3d_case() {
    assert_same(
        &["scenes/couette-3d.toml", "--resolution", "10"],
        &["couette-3d", "--resolution", "10", "--scheme", "adami"],
    );
}

#[test]
fn poiseuille_slab_scene_matches_the_built_in_3d_case() {
    assert_same(
        &["scenes/poiseuille-3d.toml", "--resolution", "10"],
        &["poiseuille-3d", "--resolution", "10", "--scheme", "adami"],
    );
}
