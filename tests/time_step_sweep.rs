//! The time-step sweep as a study: `sph study <scene> --vary scheme.integrator=… --vary
//! scheme.time_step.scale=…` on three scenes whose step different limits set (the Morris
//! channel: viscous; the Re = 100 channel: acoustic; the dam break: acoustic and force), every
//! integrator from 0.25× to 8× the default factors at 10 across. The default step must hold
//! for every integrator with at least a factor of two to spare, and a step too long must end
//! as a failed run naming its step.

mod common;

use std::path::Path;
use std::sync::OnceLock;

const SCALES: &str = "0.25,0.5,1,2,2.5,3,4,6,8";
const INTEGRATORS: &str = "kick-drift-kick,predictor-corrector,lammps-verlet";

/// (scene, integrator, scale, summary) of one run.
type SweepRun = (String, String, f64, serde_json::Value);

/// Every run of the three sweeps.
fn sweep() -> &'static Vec<SweepRun> {
    static SWEEP: OnceLock<(tempfile::TempDir, Vec<SweepRun>)> = OnceLock::new();
    &SWEEP
        .get_or_init(|| {
            let folder = tempfile::tempdir().expect("temp dir");
            let bound = "output.profile.bound={ norm = \"relative-l2\", at_most = 0.5 }";
            let scenes: [(&str, Vec<&str>); 3] = [
                (
                    "poiseuille",
                    vec!["end_time=0.5", "output.profile.times=[0.5]", bound],
                ),
                (
                    "long-poiseuille",
                    vec!["end_time=0.01", "output.profile.times=[0.01]", bound],
                ),
                ("dam-break", vec!["end_time=0.08627"]),
            ];
            let mut rows = Vec::new();
            for (scene, sets) in scenes {
                let out = folder.path().join(scene.replace(['/', '.'], "-"));
                let mut arguments = vec![
                    "study".to_string(),
                    scene.to_string(),
                    "--resolutions".into(),
                    "10".into(),
                    "--vary".into(),
                    format!("scheme.integrator={INTEGRATORS}"),
                    "--vary".into(),
                    format!("scheme.time_step.scale={SCALES}"),
                    "--quiet".into(),
                    "--out".into(),
                    out.to_str().expect("utf-8").to_string(),
                ];
                for set in sets {
                    arguments.extend(["--set".to_string(), set.to_string()]);
                }
                let words: Vec<&str> = arguments.iter().map(String::as_str).collect();
                let output = common::sph_in(Path::new(env!("CARGO_MANIFEST_DIR")), &words);
                assert!(
                    output.status.success(),
                    "{scene}: {}",
                    String::from_utf8_lossy(&output.stderr)
                );
                let study = std::fs::read_to_string(out.join("study.md")).expect("study.md");
                eprintln!("{}", stability_limits(&study));
                for entry in std::fs::read_dir(out.join("runs")).expect("runs") {
                    let path = entry.expect("entry").path();
                    let summary = common::read_summary(&path);
                    let value = |key: &str| -> String {
                        summary["variant"]
                            .as_array()
                            .expect("variant")
                            .iter()
                            .find(|pair| pair[0] == key)
                            .and_then(|pair| pair[1].as_str())
                            .expect("varied key")
                            .to_string()
                    };
                    let integrator = value("scheme.integrator");
                    assert_eq!(summary["scheme"]["integrator"], integrator.as_str());
                    let scale: f64 = value("scheme.time_step.scale").parse().expect("number");
                    rows.push((scene.to_string(), integrator, scale, summary));
                }
            }
            assert_eq!(rows.len(), 3 * 3 * 9, "every run of the three sweeps");
            (folder, rows)
        })
        .1
}

/// The study's table of the largest scale that held, for the log.
fn stability_limits(study: &str) -> String {
    study
        .split("#### ")
        .find(|part| part.contains("the largest scale up to which"))
        .unwrap_or("")
        .to_string()
}

/// Completed, and no bounded check failed.
fn held(summary: &serde_json::Value) -> bool {
    summary["outcome"]["status"] == "completed"
        && summary["checks"]
            .as_array()
            .expect("checks")
            .iter()
            .all(|check| check["gate"].is_null() || check["gate"]["passed"] == true)
}

#[test]
fn default_step_holds_for_every_integrator_and_scene() {
    for (scene, integrator, scale, summary) in sweep() {
        if *scale <= 1.0 {
            assert!(
                held(summary),
                "{scene} {integrator} at {scale}×: {}",
                summary["outcome"]
            );
        }
    }
}

#[test]
fn default_step_sits_at_most_at_half_the_measured_limit() {
    let mut groups: Vec<(&str, &str)> = sweep()
        .iter()
        .map(|(scene, integrator, _, _)| (scene.as_str(), integrator.as_str()))
        .collect();
    groups.sort();
    groups.dedup();
    for (scene, integrator) in groups {
        let mut runs: Vec<(f64, bool)> = sweep()
            .iter()
            .filter(|row| row.0 == scene && row.1 == integrator)
            .map(|row| (row.2, held(&row.3)))
            .collect();
        runs.sort_by(|a, b| a.0.total_cmp(&b.0));
        let largest = runs
            .iter()
            .take_while(|(_, held)| *held)
            .last()
            .map_or(0.0, |(scale, _)| *scale);
        assert!(
            largest >= 2.0,
            "{scene} {integrator}: largest scale that held {largest}"
        );
    }
}

#[test]
fn an_unstable_step_ends_as_a_failed_run_naming_the_step() {
    // Measured: the LAMMPS integrator fails past 2–4× on every scene.
    let failed: Vec<_> = sweep()
        .iter()
        .filter(|row| row.3["outcome"]["status"] == "failed")
        .collect();
    assert!(!failed.is_empty(), "nothing failed up to 8×");
    for (scene, integrator, scale, summary) in failed {
        let outcome = &summary["outcome"];
        assert!(
            outcome["step"].as_u64().is_some() && outcome["message"].is_string(),
            "{scene} {integrator} {scale}×: {outcome}"
        );
    }
}
