//! No run lost, no wrong result silent: what the `sph` tool does with bad input and faults —
//! a run folder belongs to one run, every float it reads is checked, output problems are
//! found before the compute, SIGTERM and SIGHUP stop a run as Ctrl-C does, runs that cannot
//! fit or finish are refused with their estimate, a checkpoint that is not the run's is
//! refused, and what the tool changes from the scene is said.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Output, Stdio};
use std::time::{Duration, Instant};

const COUETTE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/couette.toml");

fn sph(arguments: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs")
}

fn spawn(arguments: &[&str]) -> Child {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("sph starts")
}

fn text(bytes: &[u8]) -> String {
    String::from_utf8_lossy(bytes).into_owned()
}

fn path(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// The Couette scene cut to `end_time` (its one profile sample there); at 10 across its step
/// is 1.25 ms, so 0.05 s is 40 steps and a stop after 4 ms comes at step 10.
fn short_couette(end_time: &str) -> Vec<String> {
    vec![
        "--set".into(),
        format!("end_time={end_time}"),
        "--set".into(),
        format!("output.profile.times=[{end_time}]"),
    ]
}

fn run_short(out: &Path, extra: &[&str]) -> Output {
    let mut arguments: Vec<String> = vec![
        "run".into(),
        COUETTE.into(),
        "--resolution".into(),
        "10".into(),
        "--quiet".into(),
        "--out".into(),
        path(out).into(),
    ];
    arguments.extend(short_couette("0.05"));
    arguments.extend(extra.iter().map(|word| word.to_string()));
    let words: Vec<&str> = arguments.iter().map(String::as_str).collect();
    sph(&words)
}

fn summary(folder: &Path) -> serde_json::Value {
    serde_json::from_str(&std::fs::read_to_string(folder.join("summary.json")).expect("summary"))
        .expect("JSON")
}

fn assert_refused(output: &Output, names: &[&str]) -> String {
    let stderr = text(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{stderr}");
    for name in names {
        assert!(stderr.contains(name), "`{name}` not in: {stderr}");
    }
    stderr
}

/// Waits for `child` at most `limit`; kills it and fails when it takes longer.
fn wait_within(child: &mut Child, limit: Duration) -> i32 {
    let started = Instant::now();
    loop {
        if let Some(status) = child.try_wait().expect("wait") {
            return status.code().unwrap_or(-1);
        }
        if started.elapsed() > limit {
            let _ = child.kill();
            panic!("sph did not finish within {limit:?}");
        }
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// A long scene run (Couette at 40 across to 1.125 s) started in the background, returned
/// once it has claimed its folder and taken its first steps.
fn long_run(out: &Path, extra: &[&str]) -> Child {
    let mut arguments = vec![
        "run",
        COUETTE,
        "--resolution",
        "40",
        "--quiet",
        "--out",
        path(out),
    ];
    arguments.extend(extra);
    let child = spawn(&arguments);
    let lock = out.join(".sph-run.lock");
    let started = Instant::now();
    while !std::fs::read_to_string(&lock).is_ok_and(|holder| holder.contains("process")) {
        assert!(started.elapsed() < Duration::from_secs(60), "no lock");
        std::thread::sleep(Duration::from_millis(20));
    }
    std::thread::sleep(Duration::from_millis(700));
    child
}

fn signal(child: &Child, name: &str) {
    let status = Command::new("kill")
        .args([&format!("-{name}"), &child.id().to_string()])
        .status()
        .expect("kill runs");
    assert!(status.success(), "kill -{name}");
}

#[test]
fn an_out_folder_holding_an_earlier_run_is_refused_unless_forced_which_clears_it() {
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    let first = run_short(&out, &["--checkpoint-every", "0.002"]);
    assert!(first.status.success(), "{}", text(&first.stderr));
    assert!(out.join("checkpoint.json").exists());
    let before = std::fs::read_to_string(out.join("summary.json")).expect("summary");
    let again = run_short(&out, &["--set", "physics.kinematic_viscosity=2e-6"]);
    assert_refused(&again, &["--out", "summary.json", "--force"]);
    assert_eq!(
        before,
        std::fs::read_to_string(out.join("summary.json")).expect("summary"),
        "the earlier run's summary is untouched"
    );
    let forced = run_short(&out, &["--force"]);
    assert!(forced.status.success(), "{}", text(&forced.stderr));
    assert!(
        !out.join("checkpoint.json").exists(),
        "the earlier run's checkpoint is cleared"
    );
}

#[test]
fn a_second_run_on_a_folder_in_use_is_refused_at_once_naming_the_first() {
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    let mut first = long_run(&out, &[]);
    let started = Instant::now();
    let second = run_short(&out, &["--force"]);
    assert!(
        started.elapsed() < Duration::from_secs(20),
        "refused at once"
    );
    let stderr = assert_refused(&second, &["--out", "another run holds it"]);
    assert!(
        stderr.contains(&format!("process {}", first.id())),
        "names the first run: {stderr}"
    );
    let _ = first.kill();
    let _ = first.wait();
}

#[test]
fn resume_refuses_a_checkpoint_from_another_run_and_a_run_that_already_ended() {
    let root = tempfile::tempdir().expect("temp dir");
    let stop = |name: &str| -> PathBuf {
        let out = root.path().join(name);
        let output = run_short(&out, &["--stop-after", "0.004"]);
        assert_eq!(output.status.code(), Some(130), "{}", text(&output.stderr));
        out
    };
    let first = stop("first");
    let second = stop("second");
    std::fs::copy(
        first.join("checkpoint.json"),
        second.join("checkpoint.json"),
    )
    .expect("copy");
    assert_refused(
        &sph(&["resume", path(&second), "--quiet"]),
        &["folder", "belong to one run"],
    );
    let resumed = sph(&["resume", path(&first), "--quiet"]);
    assert!(resumed.status.success(), "{}", text(&resumed.stderr));
    assert_refused(
        &sph(&["resume", path(&first), "--quiet"]),
        &["already ended (completed)", "--force"],
    );
}

#[test]
fn nan_and_infinite_values_are_refused_with_their_key_and_nothing_is_written() {
    let root = tempfile::tempdir().expect("temp dir");
    for (key, value) in [
        ("physics.kinematic_viscosity", "nan"),
        ("physics.equation_of_state.sound_speed", "nan"),
        ("physics.density", "inf"),
        ("physics.body_force", "[nan, 0.0]"),
        ("end_time", "nan"),
        ("checks.density_ratio_band", "[nan, 1.5]"),
        ("checks.containment.lower", "[nan, 0.0]"),
        ("scheme.viscosity_regularisation", "-inf"),
    ] {
        let out = root.path().join(key);
        let output = run_short(&out, &["--set", &format!("{key}={value}")]);
        assert_refused(&output, &[key]);
        assert!(!out.exists(), "{key}={value} wrote {}", out.display());
    }
    // In the file itself: a NaN corner is refused, not read as "the whole domain".
    let scene = std::fs::read_to_string(COUETTE)
        .expect("scene")
        .replace("upper = [\"inf\", 1e-3]", "upper = [nan, 1e-3]");
    let file = root.path().join("nan-corner.toml");
    std::fs::write(&file, scene).expect("write");
    let out = root.path().join("nan-corner");
    let output = sph(&["run", path(&file), "--quiet", "--out", path(&out)]);
    assert_refused(&output, &["NaN"]);
    // A shipped scene by its name takes the same path.
    let output = sph(&[
        "run",
        "long-poiseuille",
        "--set",
        "physics.kinematic_viscosity=nan",
        "--quiet",
        "--out",
        path(&root.path().join("shipped")),
    ]);
    assert_refused(&output, &["physics.kinematic_viscosity"]);
}

#[test]
fn an_out_that_cannot_be_written_is_refused_before_the_run() {
    let root = tempfile::tempdir().expect("temp dir");
    let file = root.path().join("a-file");
    std::fs::write(&file, "not a folder").expect("write");
    for out in [file.clone(), PathBuf::from("/proc/sph-cannot-write-here")] {
        let started = Instant::now();
        let output = run_short(&out, &[]);
        assert_refused(&output, &["--out"]);
        assert!(
            started.elapsed() < Duration::from_secs(20),
            "before the run"
        );
    }
    assert_eq!(
        std::fs::read_to_string(&file).expect("file"),
        "not a folder"
    );
}

#[test]
fn sigterm_and_sighup_stop_a_run_cleanly_with_its_checkpoint_and_summary() {
    for name in ["TERM", "HUP"] {
        let root = tempfile::tempdir().expect("temp dir");
        let out = root.path().join("run");
        let mut child = long_run(&out, &[]);
        signal(&child, name);
        let code = wait_within(&mut child, Duration::from_secs(60));
        assert_eq!(code, 130, "SIG{name}: exit code of a clean stop");
        assert_eq!(
            summary(&out)["outcome"]["status"],
            "interrupted",
            "SIG{name}"
        );
        assert!(out.join("checkpoint.json").exists(), "SIG{name}");
        assert!(out.join("profiles.csv").exists(), "SIG{name}");
    }
}

#[test]
fn a_second_stop_request_aborts_with_its_own_exit_code() {
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    let mut child = long_run(&out, &[]);
    // Held stopped, the two requests arrive together when it continues.
    signal(&child, "STOP");
    signal(&child, "TERM");
    signal(&child, "HUP");
    signal(&child, "CONT");
    let code = wait_within(&mut child, Duration::from_secs(60));
    assert_eq!(code, 3, "aborted, distinct from a clean stop (130)");
}

#[test]
fn a_tiny_checkpoint_interval_finishes_instead_of_hanging() {
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    let mut arguments: Vec<String> = [
        "run",
        COUETTE,
        "--resolution",
        "10",
        "--quiet",
        "--checkpoint-every",
        "1e-300",
        "--out",
        path(&out),
    ]
    .iter()
    .map(|word| word.to_string())
    .collect();
    arguments.extend(short_couette("0.002"));
    let words: Vec<&str> = arguments.iter().map(String::as_str).collect();
    let mut child = spawn(&words);
    assert_eq!(wait_within(&mut child, Duration::from_secs(120)), 0);
    assert_eq!(summary(&out)["outcome"]["status"], "completed");
}

#[test]
fn runs_that_cannot_fit_the_memory_or_finish_are_refused_with_their_estimate() {
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    for target in [COUETTE, "couette-3d"] {
        let output = sph(&[
            "run",
            target,
            "--resolution",
            "1000000000",
            "--quiet",
            "--out",
            path(&out),
        ]);
        assert_refused(&output, &["--resolution", "GiB"]);
    }
    let output = run_short(&out, &["--set", "physics.kinematic_viscosity=1e6"]);
    assert_refused(&output, &["time step", "Viscous", "steps", "days"]);
    assert!(!out.exists());
}

#[test]
fn an_edited_or_foreign_checkpoint_is_refused() {
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    let output = run_short(&out, &["--stop-after", "0.004"]);
    assert_eq!(output.status.code(), Some(130), "{}", text(&output.stderr));
    let checkpoint = out.join("checkpoint.json");
    let original = std::fs::read_to_string(&checkpoint).expect("checkpoint");
    let edit = |change: &dyn Fn(&mut serde_json::Value)| {
        let mut value: serde_json::Value = serde_json::from_str(&original).expect("JSON");
        change(&mut value);
        serde_json::to_string(&value).expect("JSON")
    };
    for (what, edited) in [
        (
            "time",
            edit(&|value| value["time"] = serde_json::json!(0.5 * value["time"].as_f64().unwrap())),
        ),
        ("resolution", edit(&|value| value["resolution"] = 12.into())),
        (
            "lengths",
            edit(&|value| {
                value["particles"]["density"]
                    .as_array_mut()
                    .expect("densities")
                    .pop();
            }),
        ),
        ("truncated", original[..original.len() / 2].to_string()),
    ] {
        std::fs::write(&checkpoint, &edited).expect("write");
        let output = sph(&["resume", path(&out), "--quiet"]);
        assert_refused(&output, &["checkpoint"]);
        let after = summary(&out);
        assert_eq!(
            after["outcome"]["status"], "interrupted",
            "{what}: untouched"
        );
    }
}

#[test]
fn messages_name_the_nearest_key_and_refuse_what_they_cannot_honour() {
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("never");
    // The nearest key, among the keys of its own table, in the scene's own spelling.
    let stderr = assert_refused(
        &run_short(&out, &["--set", "physics.densty=1000"]),
        &["did you mean `physics.density`"],
    );
    assert!(
        !stderr.contains("scheme.kernel"),
        "only its table: {stderr}"
    );
    let stderr = assert_refused(
        &run_short(&out, &["--set", "physics.density=soft"]),
        &["physics.density"],
    );
    assert!(!stderr.contains("scene.physics"), "{stderr}");
    // Flags.
    assert_refused(
        &sph(&["run", "couette", "--resolution", "-5", "--quiet"]),
        &["-5", "≥ 4"],
    );
    assert_refused(
        &sph(&["run", COUETTE, "--resolution", "3", "--quiet"]),
        &["resolution", "≥ 4"],
    );
    for times in ["0.5", "-0.001", "nan", "0.01,0.06"] {
        assert_refused(
            &run_short(&out, &["--snapshots", times]),
            &["--snapshots", "end_time"],
        );
    }
    assert_refused(
        &sph(&["study", "couette", "--jobs", "0", "--plan"]),
        &["--jobs", "0"],
    );
    // Physics the scheme cannot hold.
    assert_refused(
        &run_short(
            &out,
            &["--set", "physics.equation_of_state.sound_speed=1e-7"],
        ),
        &["sound_speed", "Mach"],
    );
    assert!(!out.exists());
}

#[test]
fn quiet_prints_nothing_on_success() {
    let root = tempfile::tempdir().expect("temp dir");
    let output = run_short(&root.path().join("run"), &[]);
    assert!(output.status.success());
    assert_eq!(text(&output.stdout), "");
    assert_eq!(text(&output.stderr), "");
}

#[test]
fn a_wall_reaching_into_the_fluid_is_refused_on_the_hexagonal_lattice_too() {
    let root = tempfile::tempdir().expect("temp dir");
    let scene = std::fs::read_to_string(COUETTE)
        .expect("scene")
        .replace("lattice = \"square\"", "lattice = \"hexagonal\"")
        .replace(
            "lower = [0.0, 1e-3]\nupper = [\"inf\", \"1e-3 + 1 support\"]",
            "lower = [0.0, \"1e-3 - 3 dx\"]\nupper = [\"inf\", \"1e-3 + 1 support\"]",
        );
    assert!(scene.contains("1e-3 - 3 dx"), "the lid was edited");
    let file = root.path().join("hexagonal.toml");
    std::fs::write(&file, scene).expect("write");
    let out = root.path().join("run");
    let output = sph(&["run", path(&file), "--quiet", "--out", path(&out)]);
    assert_refused(&output, &["overlaps wall", "lid"]);
}

#[test]
fn a_periodic_length_the_tool_rounds_is_said_in_the_summary() {
    // At 10 across the quintic's support is 3 Δx, so the 5e-4 m period (5 Δx) runs as 7 Δx.
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    let output = run_short(&out, &[]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let summary = summary(&out);
    let adjustments = summary["adjustments"].as_array().expect("adjustments");
    assert!(
        adjustments.iter().any(|line| {
            let line = line.as_str().unwrap_or("");
            line.contains("5.000000e-4") && line.contains("7.000000e-4")
        }),
        "{adjustments:?}"
    );
    assert!(
        summary["pre_run_summary"]
            .as_str()
            .is_some_and(|text| text.contains("periodic length")),
        "the pre-run summary says it too"
    );
}

#[test]
fn a_hexagonal_couette_scene_meets_the_square_lattice_gate() {
    // The gate of the square lattice (tests/couette.rs): within 1 % of the Morris series at
    // 20 across from t = 0.045 s on. With rows that left 1.5 row spacings under the lid
    // against 1.2 over the bottom wall the hexagonal start ended 3.3 % off.
    let root = tempfile::tempdir().expect("temp dir");
    let out = root.path().join("run");
    let output = sph(&[
        "run",
        COUETTE,
        "--set",
        "lattice=hexagonal",
        "--quiet",
        "--out",
        path(&out),
    ]);
    assert!(output.status.success(), "{}", text(&output.stderr));
    let summary = summary(&out);
    for check in summary["checks"].as_array().expect("checks") {
        let time = check["time"].as_f64().expect("time");
        let error = check["relative_l2"].as_f64().expect("error");
        if time >= 0.045 {
            assert!(error <= 0.01, "t = {time}: relative L2 {error:.3e} > 1 %");
        }
    }
}

#[test]
fn a_moving_wall_that_would_leave_a_bounded_domain_is_refused() {
    // A lid moving along a non-periodic axis translates out of the box within the run; the
    // fluid would stay at rest with exit 0.
    let output = run_short(
        &tempfile::tempdir().expect("temp dir").path().join("run"),
        &["--set", "domain.periodic=[false, false]"],
    );
    assert_refused(&output, &["wall[1].velocity", "lid", "periodic"]);
}
