//! `sph list` and `sph run`: the shipped scenes, the scheme a run uses, the run folder's files
//! and fields, and bad input refused with exit code 2 and nothing written.

use std::path::Path;
use std::process::{Command, Output};

fn sph(arguments: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

#[test]
fn list_shows_every_shipped_scene_with_its_description() {
    let output = sph(&["list"]);
    assert!(output.status.success());
    let stdout = text(&output.stdout);
    let scenes = std::fs::read_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes")).expect("scenes");
    let mut count = 0;
    for entry in scenes.filter_map(|entry| entry.ok()) {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(name) = file.strip_suffix(".toml") else {
            continue;
        };
        let scene: toml::Table =
            toml::from_str(&std::fs::read_to_string(entry.path()).expect("scene")).expect("TOML");
        let description = scene["description"].as_str().expect("a description");
        assert!(
            stdout
                .lines()
                .any(|line| line.starts_with(&format!("{name} ")) && line.ends_with(description)),
            "{name} missing from:\n{stdout}"
        );
        count += 1;
    }
    assert!(count >= 10, "{count} scenes");
}

#[test]
fn run_writes_a_summary_with_every_documented_field_and_the_profiles() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("couette");
    let output = sph(&[
        "run",
        "couette",
        "--resolution",
        "10",
        "--scheme",
        "lammps",
        "--out",
        out.to_str().expect("utf-8 path"),
        "--quiet",
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("summary.json")).expect("summary.json"),
    )
    .expect("valid JSON");
    for key in [
        "case",
        "dimension",
        "parameters",
        "resolution",
        "spacing",
        "smoothing_length",
        "particles",
        "steps",
        "simulated_time",
        "wall_seconds",
        "particle_steps_per_second",
        "time_step",
        "outcome",
        "checks",
        "command",
    ] {
        assert!(summary.get(key).is_some(), "summary.json lacks `{key}`");
    }
    assert_eq!(summary["case"], "couette-2d");
    assert_eq!(summary["resolution"], 10);
    assert_eq!(summary["outcome"]["status"], "completed");
    assert_eq!(summary["time_step"]["limit"], "fixed");
    assert!(summary["particles"]["fluid"].as_u64().expect("count") > 0);
    assert_eq!(summary["parameters"]["wall"][1]["velocity"][0], 2.5e-5);
    assert_eq!(summary["scheme_key"], "lammps");
    assert_eq!(summary["scheme"]["name"], "lammps-walls");
    let checks = summary["checks"].as_array().expect("checks");
    assert_eq!(checks.len(), 5, "one velocity check per sample time");
    assert!(checks[4]["relative_l2"].as_f64().expect("error") > 0.0);
    let profiles = std::fs::read_to_string(out.join("profiles.csv")).expect("profiles.csv");
    assert!(profiles.starts_with("observable,time,coordinate,value,reference\n"));
    assert!(profiles.contains("velocity_x_binned,"));
    // No temporary files are left behind.
    let leftovers: Vec<_> = std::fs::read_dir(&out)
        .expect("folder")
        .filter_map(|entry| entry.ok())
        .filter(|entry| entry.file_name().to_string_lossy().ends_with(".tmp"))
        .collect();
    assert!(leftovers.is_empty());
}

#[test]
fn set_overrides_reach_the_scene_and_the_scheme() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let output = sph(&[
        "run",
        "couette",
        "--resolution",
        "10",
        "--set",
        "wall[1].velocity=[5e-5, 0.0]",
        "--set",
        "output.profile.reference.lid_speed=5e-5",
        "--set",
        "scheme.kernel=wendland-c2",
        "--set",
        "scheme.smoothing_ratio=1.5",
        "--out",
        out.to_str().expect("utf-8 path"),
        "--quiet",
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let summary: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("summary.json")).expect("summary"))
            .expect("JSON");
    assert_eq!(summary["parameters"]["wall"][1]["velocity"][0], 5e-5);
    assert_eq!(
        summary["parameters"]["output"]["profile"]["reference"]["lid_speed"],
        5e-5
    );
    assert_eq!(summary["scheme"]["kernel"], "wendland-c2");
    assert_eq!(summary["scheme"]["smoothing_ratio"]["fixed"], 1.5);
}

/// `sph run long-poiseuille` (a shipped scene) at 8 across for 0.02 L²/ν with `extra`
/// arguments, in `folder/name` (or the default folder under `folder` when `name` is `None`);
/// its summary.
fn short_channel_summary(
    folder: &Path,
    name: Option<&str>,
    extra: &[&str],
) -> (serde_json::Value, std::path::PathBuf) {
    let mut arguments = vec![
        "run",
        "long-poiseuille",
        "--resolution",
        "8",
        "--set",
        "end_time=0.02",
        "--set",
        "output.profile.times=[0.02]",
        "--quiet",
    ];
    arguments.extend(extra);
    let out = name.map(|name| folder.join(name));
    let out_text = out
        .as_ref()
        .map(|out| out.to_str().expect("utf-8 path").to_string());
    if let Some(out_text) = &out_text {
        arguments.extend(["--out", out_text.as_str()]);
    }
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(&arguments)
        .current_dir(folder)
        .output()
        .expect("sph runs");
    assert!(
        output.status.code().is_some_and(|code| code <= 1),
        "{arguments:?}: {}",
        text(&output.stderr)
    );
    let summary_path = match out {
        Some(out) => out.join("summary.json"),
        None => {
            let runs: Vec<_> = std::fs::read_dir(folder.join("runs"))
                .expect("runs/ written")
                .filter_map(|entry| entry.ok())
                .map(|entry| entry.path())
                .collect();
            assert_eq!(runs.len(), 1, "{runs:?}");
            runs[0].join("summary.json")
        }
    };
    let summary = serde_json::from_str(&std::fs::read_to_string(&summary_path).expect("summary"))
        .expect("JSON");
    (summary, summary_path)
}

#[test]
fn run_without_scheme_uses_the_scenes_own_scheme() {
    let folder = tempfile::tempdir().expect("temp dir");
    let (summary, path) = short_channel_summary(folder.path(), None, &[]);
    assert_eq!(summary["scheme"]["name"], "adami-quintic");
    assert_eq!(summary["scheme"]["kernel"], "quintic-spline");
    assert_eq!(summary["scheme"]["smoothing_ratio"]["fixed"], 1.0);
    assert_eq!(summary["scheme_key"], "scene");
    assert_eq!(summary["parameters"]["end_time"], 0.02);
    // The default folder names the scheme run, and the recorded command reproduces it.
    assert_eq!(
        path.parent().and_then(|run| run.file_name()),
        Some(std::ffi::OsStr::new("long-poiseuille-adami-quintic-n8"))
    );
    let command = summary["command"].as_str().expect("command");
    assert!(!command.contains("--scheme"), "{command}");
}

#[test]
fn an_explicit_scheme_is_honoured_and_set_overrides_apply_on_top_of_either_scheme() {
    let folder = tempfile::tempdir().expect("temp dir");
    let (summary, _) = short_channel_summary(
        folder.path(),
        Some("lammps"),
        &["--scheme", "adami-wendland-c2"],
    );
    assert_eq!(summary["scheme_key"], "adami-wendland-c2");
    assert_eq!(summary["scheme"]["name"], "adami-wendland-c2");
    assert_eq!(summary["scheme"]["smoothing_ratio"]["fixed"], 1.3);
    let (summary, _) = short_channel_summary(
        folder.path(),
        Some("scene-wendland"),
        &["--set", "scheme.kernel=wendland-c2"],
    );
    assert_eq!(summary["scheme"]["kernel"], "wendland-c2");
    assert_eq!(summary["scheme"]["smoothing_ratio"]["fixed"], 1.0);
}

fn assert_refused(arguments: &[&str], names: &[&str]) {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("never");
    let mut all: Vec<&str> = arguments.to_vec();
    let out_text = out.to_str().expect("utf-8 path").to_string();
    all.extend(["--out", &out_text, "--quiet"]);
    let output = sph(&all);
    assert_eq!(
        output.status.code(),
        Some(2),
        "{arguments:?}: {}",
        text(&output.stderr)
    );
    let stderr = text(&output.stderr);
    for name in names {
        assert!(
            stderr.contains(name),
            "{arguments:?}: `{name}` not in: {stderr}"
        );
    }
    assert!(!out.exists(), "{arguments:?} wrote {}", out.display());
    assert!(!Path::new(&out).join("summary.json").exists());
}

#[test]
fn bad_input_exits_with_code_two_names_the_problem_and_writes_nothing() {
    assert_refused(
        &["run", "couette-4d"],
        &["couette-4d", "couette", "sph list"],
    );
    assert_refused(
        &["run", "couette", "--scheme", "pysph"],
        &["--scheme", "pysph", "adami"],
    );
    assert_refused(
        &["run", "couette", "--set", "scheme.kernl=lucy"],
        &["scheme.kernl", "scheme.kernel"],
    );
    assert_refused(
        &["run", "couette", "--set", "scheme.kernel=gauss"],
        &["scheme.kernel", "gauss", "quintic-spline"],
    );
    assert_refused(
        &["run", "couette", "--set", "physics.kinematic_viscosity=-1"],
        &["physics.kinematic_viscosity", "-1", "> 0"],
    );
    assert_refused(
        &["run", "couette", "--set", "case.lid_speed=1"],
        &[
            "case.lid_speed",
            "did you mean `output.profile.reference.lid_speed`",
        ],
    );
    assert_refused(
        &["run", "couette", "--resolution", "2"],
        &["resolution", "2"],
    );
    assert_refused(
        &["run", "couette", "--set", "lid_speed"],
        &["--set", "key=value"],
    );
    assert_refused(&["run", "couette", "--set", "width=1"], &["width"]);
    assert_refused(
        &["run", "long-poiseuille-diagnostics"],
        &["long-poiseuille-diagnostics", "long-poiseuille", "sph list"],
    );
}
