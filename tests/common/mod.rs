//! Shared helpers for the case gates: each (case, scheme, resolution) runs once per test
//! binary, however many tests read it.

#![allow(dead_code)] // each test binary uses a different subset

use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Output};
use std::sync::{Arc, Mutex, OnceLock};

use sph_cases::channel::MORRIS_SAMPLE_TIMES;
use sph_cases::{CaseRun, ChannelFlow, Scheme};
use sph_verify::table::{Cell, Table};

type Key = (String, String, usize, usize);
static RUNS: OnceLock<Mutex<HashMap<Key, Arc<OnceLock<CaseRun>>>>> = OnceLock::new();

/// Runs the `sph` tool with `arguments` in `folder`.
pub fn sph_in(folder: &Path, arguments: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(arguments)
        .current_dir(folder)
        .output()
        .expect("sph runs")
}

/// `sph run <scene> --quiet <extra> --out <out>` from the repository's root.
pub fn run_scene(scene: &str, out: &Path, extra: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(["run", scene, "--quiet"])
        .args(extra)
        .arg("--out")
        .arg(out)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs")
}

/// The run folder of `sph run <scene> <extra>`, made once in `cell` for every test of a binary
/// (the run must succeed).
pub fn run_once(
    cell: &'static OnceLock<tempfile::TempDir>,
    scene: &str,
    extra: &[&str],
) -> &'static Path {
    let folder = cell.get_or_init(|| {
        let folder = tempfile::tempdir().expect("temp dir");
        let output = run_scene(scene, &folder.path().join("run"), extra);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        folder
    });
    folder.path().join("run").leak()
}

/// A run folder's `summary.json`.
pub fn read_summary(out: &Path) -> serde_json::Value {
    let text = std::fs::read_to_string(out.join("summary.json")).expect("summary.json");
    serde_json::from_str(&text).expect("JSON")
}

/// The output times of the LAMMPS fixture: every 240 steps of 9.375e-5 s up to 1.125 s.
pub fn lammps_block_times() -> Vec<f64> {
    (1..=50).map(|k| k as f64 * 240.0 * 9.375e-5).collect()
}

/// The scheme preset by name.
pub fn scheme(name: &str) -> Scheme {
    Scheme::preset(name).unwrap_or_else(|| panic!("no scheme preset {name}"))
}

/// The channel case by name, sampled at the Morris times (the LAMMPS scheme additionally at
/// every output block of the LAMMPS fixture, so the cross-check sees every block).
pub fn channel(case: &str, scheme_name: &str) -> ChannelFlow {
    let mut flow = match case {
        "couette" => ChannelFlow::couette(),
        "poiseuille" => ChannelFlow::poiseuille(),
        other => panic!("no channel case {other}"),
    };
    if scheme_name == "lammps" {
        flow.sample_times = lammps_block_times();
    }
    flow
}

/// Runs (once) and returns the channel case at `resolution` in `dimension` D.
pub fn channel_run(case: &str, scheme_name: &str, resolution: usize, dimension: usize) -> CaseRun {
    let key = (
        case.to_string(),
        scheme_name.to_string(),
        resolution,
        dimension,
    );
    let cell = {
        let mut runs = RUNS
            .get_or_init(|| Mutex::new(HashMap::new()))
            .lock()
            .unwrap();
        runs.entry(key).or_default().clone()
    };
    cell.get_or_init(|| {
        let flow = channel(case, scheme_name);
        let scheme = scheme(scheme_name);
        let run = match dimension {
            2 => flow.run::<2>(resolution, &scheme),
            3 => flow.run::<3>(resolution, &scheme),
            other => panic!("dimension {other}"),
        }
        .expect("valid set-up");
        assert!(
            run.outcome.is_completed(),
            "{case} {scheme_name} N={resolution}: {:?}",
            run.outcome
        );
        run
    })
    .clone()
}

/// Relative L2 velocity error of `run` at `time`.
pub fn velocity_error(run: &CaseRun, time: f64) -> f64 {
    let check = run.check("velocity_x", time).expect("velocity check");
    assert!((check.time - time).abs() < 1e-9, "no sample at {time}");
    check.error.relative_l2
}

/// The Morris sample times.
pub fn sample_times() -> [f64; 5] {
    MORRIS_SAMPLE_TIMES
}

/// Error table (relative L2 of the velocity) over schemes × resolutions × sample times.
pub fn error_table(title: &str, runs: &[CaseRun]) -> Table {
    let mut columns = vec!["scheme", "N"];
    let labels: Vec<String> = sample_times()
        .iter()
        .map(|t| format!("t = {t} s"))
        .collect();
    columns.extend(labels.iter().map(String::as_str));
    let mut table = Table::new(title, &columns);
    for run in runs {
        let mut row = vec![
            Cell::Text(run.scheme.name.clone()),
            Cell::Integer(run.resolution as i64),
        ];
        row.extend(
            sample_times()
                .iter()
                .map(|&t| Cell::Float(velocity_error(run, t))),
        );
        table.push_row(row);
    }
    table
}
