//! Gates for Sod's shock tube (`scenes/sod-shock-tube.toml`) against the exact Riemann
//! solution at t = 0.2: the L1 errors at the finest of three resolutions, their first-order
//! convergence, and the failure continuity density meets at the sharp jump.

mod common;

use std::sync::OnceLock;

use common::{read_summary, run_once, run_scene};
use sph_verify::convergence::least_squares_order;

const SCENE: &str = "scenes/sod-shock-tube.toml";
const RESOLUTIONS: [&str; 3] = ["50", "100", "200"];

fn summaries() -> &'static Vec<serde_json::Value> {
    static RUNS: [OnceLock<tempfile::TempDir>; 3] =
        [OnceLock::new(), OnceLock::new(), OnceLock::new()];
    static SUMMARIES: OnceLock<Vec<serde_json::Value>> = OnceLock::new();
    SUMMARIES.get_or_init(|| {
        RUNS.iter()
            .zip(RESOLUTIONS)
            .map(|(cell, resolution)| {
                let summary = read_summary(run_once(cell, SCENE, &["--resolution", resolution]));
                assert_eq!(
                    summary["outcome"]["status"], "completed",
                    "N = {resolution}"
                );
                summary
            })
            .collect()
    })
}

/// The mean absolute error (L1) of the check `name` at t = 0.2.
fn l1(summary: &serde_json::Value, name: &str) -> f64 {
    summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .find(|check| check["name"] == name && check["time"] == 0.2)
        .and_then(|check| check["l1"].as_f64())
        .unwrap_or_else(|| panic!("no {name} check at t = 0.2"))
}

#[test]
fn sod_density_velocity_and_pressure_are_within_two_percent_l1_at_the_finest_resolution() {
    let finest = summaries().last().expect("runs");
    // Measured 7.9e-3, 1.5e-2 and 8.3e-3 (the velocity scale is u* = 0.93, the others 1).
    for (name, bound) in [("density", 0.01), ("velocity_x", 0.02), ("pressure", 0.01)] {
        let error = l1(finest, name);
        assert!(error <= bound, "{name}: L1 {error:.3e}");
    }
}

#[test]
fn the_scene_gates_its_errors_from_200_across_and_reports_them_ungated_below() {
    let gates = |summary: &serde_json::Value| -> Vec<bool> {
        summary["checks"]
            .as_array()
            .expect("checks")
            .iter()
            .filter_map(|check| check["gate"]["passed"].as_bool())
            .collect()
    };
    let (coarsest, finest) = (&summaries()[0], &summaries()[2]);
    assert_eq!(gates(finest), [true, true, true]);
    assert!(gates(coarsest).is_empty());
    let remarks = coarsest["remarks"].to_string();
    assert!(
        remarks.contains("output.field.bounds.density: applies from resolution 200"),
        "{remarks}"
    );
}

#[test]
fn sod_density_error_converges_at_first_order() {
    let spacings: Vec<f64> = summaries()
        .iter()
        .map(|summary| summary["spacing"].as_f64().expect("spacing"))
        .collect();
    let errors: Vec<f64> = summaries()
        .iter()
        .map(|summary| l1(summary, "density"))
        .collect();
    let order = least_squares_order(&spacings, &errors).expect("three positive errors");
    eprintln!("density L1 {errors:.3?}: observed order {order:.2}");
    assert!((0.8..=1.3).contains(&order), "observed order {order:.2}");
}

#[test]
fn continuity_density_from_the_sharp_jump_fails_fast_with_the_particle_named() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let output = run_scene(
        SCENE,
        &out,
        &[
            "--resolution",
            "100",
            "--set",
            "scheme.density_method=continuity",
        ],
    );
    let summary = read_summary(&out);
    let outcome = &summary["outcome"];
    assert_eq!(outcome["status"], "failed", "{outcome}");
    assert_eq!(outcome["field"], "energy");
    assert!(outcome["step"].as_u64().expect("step") < 100, "{outcome}");
    assert!(outcome["particle"].as_u64().is_some(), "{outcome}");
    // A failed run exits 1 (a usage error would be 2), its summary written.
    assert_eq!(output.status.code(), Some(1));
}
