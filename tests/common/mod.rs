//! Shared helpers for the case gates: each (case, scheme, resolution) runs once per test
//! binary, however many tests read it.

#![allow(dead_code)] // each test binary uses a different subset

use std::collections::HashMap;
use std::path::Path;
use std::process::{Command, Output};
use std::sync::{Arc, Mutex, OnceLock};

use sph_cases::ProfileRow;
use sph_verify::table::{Cell, Table};

type Key = (String, String, usize, usize);
static RUNS: OnceLock<Mutex<HashMap<Key, Arc<OnceLock<ChannelRun>>>>> = OnceLock::new();

/// The sample times of Morris, Fox & Zhu (1997), the channel scenes' own.
const MORRIS_SAMPLE_TIMES: [f64; 5] = [0.0225, 0.045, 0.1125, 0.225, 1.125];

/// A channel scene's run as its folder gives it back: the scheme, the profile rows and the
/// relative L2 of each check.
#[derive(Debug, Clone)]
pub struct ChannelRun {
    /// The scheme's name.
    pub scheme_name: String,
    /// Particles across.
    pub resolution: usize,
    /// `profiles.csv`.
    pub profiles: Vec<ProfileRow>,
    /// (check, time, relative L2) from `summary.json`.
    pub checks: Vec<(String, f64, f64)>,
}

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

/// The summary's scalar `name` (`scalars` is an object name → value), `None` when absent.
pub fn scalar(summary: &serde_json::Value, name: &str) -> Option<f64> {
    summary["scalars"]
        .as_object()
        .expect("scalars is an object")
        .get(name)
        .and_then(serde_json::Value::as_f64)
}

/// The output times of the LAMMPS fixture: every 240 steps of 9.375e-5 s up to 1.125 s.
pub fn lammps_block_times() -> Vec<f64> {
    (1..=50).map(|k| k as f64 * 240.0 * 9.375e-5).collect()
}

/// Runs (once per test binary) the channel scene `case` (`couette`, `poiseuille`; `-3d` for
/// `dimension` 3) with the scheme preset `scheme_name` at `resolution`, sampled at the Morris
/// times (the LAMMPS scheme at every output block of the LAMMPS fixture as well, so the
/// cross-check sees every block).
pub fn channel_run(
    case: &str,
    scheme_name: &str,
    resolution: usize,
    dimension: usize,
) -> ChannelRun {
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
        let scene = match dimension {
            2 => case.to_string(),
            3 => format!("{case}-3d"),
            other => panic!("dimension {other}"),
        };
        let times: Vec<f64> = if scheme_name == "lammps" {
            lammps_block_times()
        } else {
            MORRIS_SAMPLE_TIMES.to_vec()
        };
        let times = format!(
            "[{}]",
            times
                .iter()
                .map(|t| format!("{t:?}"))
                .collect::<Vec<_>>()
                .join(", ")
        );
        let folder = tempfile::tempdir().expect("temp dir");
        let out = folder.path().join("run");
        let resolution_text = resolution.to_string();
        let output = run_scene(
            &scene,
            &out,
            &[
                "--scheme",
                scheme_name,
                "--resolution",
                &resolution_text,
                "--set",
                &format!("output.profile.times={times}"),
            ],
        );
        assert!(
            output.status.success(),
            "{scene} {scheme_name} N={resolution}: {}",
            String::from_utf8_lossy(&output.stderr)
        );
        let summary = read_summary(&out);
        let checks = summary["checks"]
            .as_array()
            .expect("checks")
            .iter()
            .map(|check| {
                (
                    check["name"].as_str().expect("name").to_string(),
                    check["time"].as_f64().expect("time"),
                    check["relative_l2"].as_f64().expect("relative_l2"),
                )
            })
            .collect();
        let text = std::fs::read_to_string(out.join("profiles.csv")).expect("profiles.csv");
        let number = |field: &str| field.parse::<f64>().ok();
        let profiles = text
            .lines()
            .skip(1)
            .map(|line| {
                let fields: Vec<&str> = line.split(',').collect();
                ProfileRow {
                    observable: fields[0].to_string(),
                    time: number(fields[1]).expect("time"),
                    coordinate: number(fields[2]),
                    value: number(fields[3]).expect("value"),
                    reference: number(fields[4]),
                }
            })
            .collect();
        ChannelRun {
            scheme_name: summary["scheme"]["name"]
                .as_str()
                .expect("scheme name")
                .to_string(),
            resolution,
            profiles,
            checks,
        }
    })
    .clone()
}

/// Relative L2 velocity error of `run` at `time`.
pub fn velocity_error(run: &ChannelRun, time: f64) -> f64 {
    run.checks
        .iter()
        .find(|(name, at, _)| name == "velocity_x" && (at - time).abs() < 1e-9)
        .unwrap_or_else(|| panic!("no velocity check at {time}"))
        .2
}

/// The Morris sample times.
pub fn sample_times() -> [f64; 5] {
    MORRIS_SAMPLE_TIMES
}

/// Error table (relative L2 of the velocity) over schemes × resolutions × sample times.
pub fn error_table(title: &str, runs: &[ChannelRun]) -> Table {
    let mut columns = vec!["scheme", "N"];
    let labels: Vec<String> = sample_times()
        .iter()
        .map(|t| format!("t = {t} s"))
        .collect();
    columns.extend(labels.iter().map(String::as_str));
    let mut table = Table::new(title, &columns);
    for run in runs {
        let mut row = vec![
            Cell::Text(run.scheme_name.clone()),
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

/// The least-squares slope of y against x through `points`, and its standard error
/// √(Σ residual² / ((n − 2) Σ (x − x̄)²)).
pub fn least_squares_slope(points: &[(f64, f64)]) -> (f64, f64) {
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(x, y), p| (x + p.0 / n, y + p.1 / n));
    let sxx: f64 = points.iter().map(|p| (p.0 - mx).powi(2)).sum();
    let slope = points.iter().map(|p| (p.0 - mx) * (p.1 - my)).sum::<f64>() / sxx;
    let residual: f64 = points
        .iter()
        .map(|p| (p.1 - my - slope * (p.0 - mx)).powi(2))
        .sum();
    (slope, (residual / ((n - 2.0) * sxx)).sqrt())
}

/// A run folder's `timeseries.csv`: the header and the rows as numbers (the step limit's
/// name reads as NaN).
pub struct Series {
    /// Column names.
    pub header: Vec<String>,
    /// Rows, one value per column.
    pub rows: Vec<Vec<f64>>,
}

impl Series {
    /// The column `name` (the test fails when it is missing).
    pub fn column(&self, name: &str) -> Vec<f64> {
        let k = self
            .header
            .iter()
            .position(|h| h == name)
            .unwrap_or_else(|| panic!("no column {name} in {:?}", self.header));
        self.rows.iter().map(|row| row[k]).collect()
    }
}

/// Reads `timeseries.csv` of the run folder `out`.
pub fn read_series(out: &Path) -> Series {
    let text = std::fs::read_to_string(out.join("timeseries.csv")).expect("timeseries.csv");
    let mut lines = text.lines();
    let header = lines
        .next()
        .expect("header")
        .split(',')
        .map(str::to_string)
        .collect();
    let rows = lines
        .map(|line| {
            line.split(',')
                .map(|field| field.parse().unwrap_or(f64::NAN))
                .collect()
        })
        .collect();
    Series { header, rows }
}

/// The Re = 100 channel of `scenes/long-poiseuille*.toml`: width L, body force F, density ρ0
/// and kinematic viscosity ν, periodic along x, one particle per Δx = L/N.
pub mod long_channel {
    use super::Series;

    /// L, m.
    pub const WIDTH: f64 = 1e-3;
    /// F, m/s².
    pub const BODY_FORCE: f64 = 0.8;
    /// ρ0, kg/m².
    pub const DENSITY: f64 = 1000.0;
    /// ν, m²/s.
    pub const VISCOSITY: f64 = 1e-6;

    /// The periodic length of a run with `fluid` particles at `resolution` across: the fluid
    /// is `resolution` particles high, Δx = L/N apart.
    fn periodic_length(fluid: f64, resolution: f64) -> f64 {
        fluid / resolution * WIDTH / resolution
    }

    /// Per row of the series, its time and the momentum over the steady flow's,
    /// ρ0 Lx ∫ u dy = ρ0 Lx F L³/(12 ν): the flow rate over the steady one.
    pub fn flow_rates(series: &Series, resolution: f64) -> Vec<(f64, f64)> {
        let (times, momentum, fluid) = (
            series.column("time"),
            series.column("momentum_x"),
            series.column("fluid_particles"),
        );
        (0..times.len())
            .map(|k| {
                let length = periodic_length(fluid[k], resolution);
                let steady = DENSITY * length * BODY_FORCE * WIDTH.powi(3) / (12.0 * VISCOSITY);
                (times[k], momentum[k] / steady)
            })
            .collect()
    }

    /// Per row of the series, its time and the share of the steady shear stress
    /// ρ F (L/2 − y) Lx that the `part` pair forces (`pressure`, `viscous`) carry across
    /// y = L/4 and 3L/4, averaged over the two planes.
    pub fn stress_shares(series: &Series, part: &str, resolution: f64) -> Vec<(f64, f64)> {
        let (lower, upper) = (
            series.column(&format!("plane_1_{part}_force_x")),
            series.column(&format!("plane_2_{part}_force_x")),
        );
        let fluid = series.column("fluid_particles");
        let times = series.column("time");
        (0..times.len())
            .map(|k| {
                let length = periodic_length(fluid[k], resolution);
                let exact = DENSITY * BODY_FORCE * (0.5 * WIDTH - 0.25 * WIDTH) * length;
                // The fluid above the lower plane is held back (−x), above the upper one
                // pulled on.
                (times[k], 0.5 * (-lower[k] + upper[k]) / exact)
            })
            .collect()
    }
}
