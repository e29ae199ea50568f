//! Long-run machinery on scene files: a run stopped (as by Ctrl-C) and resumed from its
//! checkpoint ends bit for bit where an uninterrupted run ends, for kick-drift-kick and the
//! LAMMPS integrator; snapshots are written in both formats.

use std::path::Path;
use std::process::Command;

fn sph(arguments: &[&str]) -> (i32, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn path(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

fn assert_resume_matches(scene: &str, resolution: &str, extra: &[&str], stop_after: &str) {
    let folder = tempfile::tempdir().expect("temp dir");
    let whole = folder.path().join("whole");
    let parts = folder.path().join("parts");
    let mut arguments = vec!["run", scene, "--resolution", resolution, "--quiet"];
    arguments.extend(extra);
    let mut uninterrupted = arguments.clone();
    uninterrupted.extend(["--out", path(&whole)]);
    let (code, stderr) = sph(&uninterrupted);
    assert_eq!(code, 0, "{stderr}");
    let mut stopped = arguments.clone();
    stopped.extend([
        "--checkpoint-every",
        "0.05",
        "--stop-after",
        stop_after,
        "--out",
        path(&parts),
    ]);
    let (code, stderr) = sph(&stopped);
    assert_eq!(code, 130, "stopped run exits 130: {stderr}");
    let interrupted = std::fs::read_to_string(parts.join("summary.json")).expect("summary");
    assert!(interrupted.contains("\"interrupted\""), "{interrupted}");
    assert!(parts.join("checkpoint.json").exists());
    let (code, stderr) = sph(&["resume", path(&parts), "--quiet"]);
    assert_eq!(code, 0, "{stderr}");
    let read = |folder: &Path, name: &str| std::fs::read_to_string(folder.join(name)).expect(name);
    assert!(
        read(&whole, "profiles.csv") == read(&parts, "profiles.csv"),
        "{scene}: resumed profiles differ from the uninterrupted run"
    );
    if whole.join("timeseries.csv").exists() {
        assert!(
            read(&whole, "timeseries.csv") == read(&parts, "timeseries.csv"),
            "{scene}: resumed time series differs from the uninterrupted run"
        );
    }
    let checks = |folder: &Path| {
        serde_json::from_str::<serde_json::Value>(&read(folder, "summary.json")).expect("JSON")
            ["checks"]
            .clone()
    };
    assert_eq!(checks(&whole), checks(&parts));
}

#[test]
fn a_resumed_kick_drift_kick_run_ends_where_an_uninterrupted_one_does() {
    assert_resume_matches("scenes/couette.toml", "10", &[], "0.3");
}

#[test]
fn a_resumed_run_writes_the_time_series_an_uninterrupted_one_writes() {
    assert_resume_matches(
        "scenes/lid-driven-cavity.toml",
        "10",
        &[
            "--set",
            "end_time=0.5",
            "--set",
            "output.profile.times=[0.5]",
            "--set",
            "output.profile.bound.times=[0.5]",
            "--set",
            "output.profile.bound.at_most=1.0",
        ],
        "0.2",
    );
}

#[test]
fn a_resumed_run_with_density_reinitialisation_and_series_diagnostics_ends_in_the_same_bits() {
    // The long channel (its series has plane forces and row spread) with Shepard
    // re-initialisation every 20 steps, stopped after a quarter diffusion time.
    assert_resume_matches(
        "scenes/long-poiseuille.toml",
        "10",
        &[
            "--set",
            "end_time=0.5",
            "--set",
            "output.profile.times=[0.25, 0.5]",
            "--set",
            "scheme.density_reinitialisation={ every = 20 }",
        ],
        "0.25",
    );
}

#[test]
fn a_resumed_lammps_integrator_run_ends_where_an_uninterrupted_one_does() {
    assert_resume_matches("scenes/lammps-poiseuille-80.toml", "10", &[], "0.3");
}

#[test]
fn a_resumed_run_keeps_the_scheme_preset_it_was_started_with() {
    // The Couette scene under the LAMMPS preset: the resumed half must run the preset's Lucy
    // kernel, fixed walls and LAMMPS integrator, not the scene's own scheme.
    assert_resume_matches("couette", "10", &["--scheme", "lammps"], "0.3");
}

#[test]
fn a_resumed_tank_run_with_sinks_ends_where_an_uninterrupted_one_does() {
    assert_resume_matches(
        "scenes/tank-drainage.toml",
        "21",
        &["--set", "end_time=0.03"],
        "0.012",
    );
}

#[test]
fn snapshots_are_written_as_vtk_polydata_and_lammps_dumps() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let (code, stderr) = sph(&[
        "run",
        "scenes/couette.toml",
        "--resolution",
        "10",
        "--snapshots",
        "0.1,0.5",
        "--set",
        "end_time=0.5",
        "--set",
        "output.profile.times=[0.5]",
        "--quiet",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 0, "{stderr}");
    for time in ["0.1", "0.5"] {
        let vtp = std::fs::read_to_string(out.join(format!("snapshots/snapshot-t{time}.vtp")))
            .expect("vtp");
        assert!(vtp.contains("<VTKFile type=\"PolyData\""));
        for name in [
            "Name=\"velocity\"",
            "Name=\"density\"",
            "Name=\"pressure\"",
            "Name=\"kind\"",
        ] {
            assert!(vtp.contains(name), "{name}");
        }
        let dump = std::fs::read_to_string(out.join(format!("snapshots/snapshot-t{time}.dump")))
            .expect("dump");
        assert!(dump.starts_with("ITEM: TIMESTEP\n"));
        assert!(dump.contains("ITEM: ATOMS id type x y z vx vy vz rho\n"));
        let atoms = dump
            .lines()
            .skip_while(|line| !line.starts_with("ITEM: ATOMS"))
            .count()
            - 1;
        assert_eq!(
            dump.lines()
                .nth(3)
                .expect("count")
                .parse::<usize>()
                .expect("n"),
            atoms
        );
        // The same 1-based ids in both files, the first particle first.
        let first_dump_id = dump
            .lines()
            .skip_while(|line| !line.starts_with("ITEM: ATOMS"))
            .nth(1)
            .and_then(|line| line.split_whitespace().next())
            .expect("an atom");
        let ids = vtp.split("Name=\"id\"").nth(1).expect("ids");
        let first_vtp_id = ids.lines().nth(1).expect("an id").trim();
        assert_eq!((first_dump_id, first_vtp_id), ("1", "1"));
    }
    // ParaView's collection lists both, in time order.
    let pvd = std::fs::read_to_string(out.join("snapshots/snapshots.pvd")).expect("pvd");
    let first = pvd.find("file=\"snapshot-t0.1.vtp\"").expect("0.1 listed");
    let second = pvd.find("file=\"snapshot-t0.5.vtp\"").expect("0.5 listed");
    assert!(
        first < second && pvd.contains("type=\"Collection\""),
        "{pvd}"
    );
}

#[test]
fn snapshots_every_interval_are_written_at_its_multiples_and_refused_when_too_many() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let base = [
        "run",
        "scenes/couette.toml",
        "--resolution",
        "10",
        "--set",
        "end_time=0.5",
        "--set",
        "output.profile.times=[0.5]",
        "--quiet",
    ];
    let (code, stderr) =
        sph(&[&base[..], &["--snapshot-every", "0.1", "--out", path(&out)]].concat());
    assert_eq!(code, 0, "{stderr}");
    for time in ["0.1", "0.2", "0.3", "0.4", "0.5"] {
        assert!(
            out.join(format!("snapshots/snapshot-t{time}.vtp")).exists(),
            "{time}"
        );
    }
    let (code, stderr) = sph(&[
        &base[..],
        &[
            "--snapshot-every",
            "1e-9",
            "--out",
            path(&folder.path().join("many")),
        ],
    ]
    .concat());
    assert_eq!(code, 2, "{stderr}");
    assert!(stderr.contains("--snapshot-every"), "{stderr}");
    assert!(!folder.path().join("many").exists());
}
