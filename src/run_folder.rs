//! A run's output folder: `summary.json` and `profiles.csv`, written atomically, and read
//! back by `sph report --collect`.

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use sph_cases::ProfileRow;

use crate::atomic_write::write_atomic;
use crate::profiles_csv::{profiles_from_csv, profiles_to_csv};
use crate::run_summary::{RunSummary, SUMMARY_FORMAT};

/// File name of a run's summary.
pub const SUMMARY_FILE: &str = "summary.json";
/// File name of a run's profiles.
pub const PROFILES_FILE: &str = "profiles.csv";
/// The per-run time series of a scene run that asks for one.
pub const TIMESERIES_FILE: &str = "timeseries.csv";

/// A finished (or failed) run: its summary and its profiles.
#[derive(Debug, Clone, PartialEq)]
pub struct RunResult {
    /// summary.json.
    pub summary: RunSummary,
    /// profiles.csv.
    pub profiles: Vec<ProfileRow>,
    /// timeseries.csv, when the run records one.
    pub timeseries: Option<String>,
}

impl RunResult {
    /// Writes `profiles.csv` (and `timeseries.csv`) then `summary.json` into `folder` (the summary last, so a folder
    /// with a summary is complete).
    pub fn write(&self, folder: &Path) -> Result<()> {
        write_atomic(
            &folder.join(PROFILES_FILE),
            profiles_to_csv(&self.profiles)?,
        )?;
        if let Some(series) = &self.timeseries {
            write_atomic(&folder.join(TIMESERIES_FILE), series.clone())?;
        }
        let json = serde_json::to_string_pretty(&self.summary)?;
        write_atomic(&folder.join(SUMMARY_FILE), json + "\n")?;
        Ok(())
    }

    /// The (time, value) rows of one scalar series of `profiles.csv` (the tank's `head`), in
    /// the file's order.
    pub fn series(&self, observable: &str) -> Vec<(f64, f64)> {
        self.profiles
            .iter()
            .filter(|row| row.observable == observable)
            .map(|row| (row.time, row.value))
            .collect()
    }

    /// Reads a run folder written by [`RunResult::write`].
    pub fn read(folder: &Path) -> Result<Self> {
        let summary_path = folder.join(SUMMARY_FILE);
        let text = std::fs::read_to_string(&summary_path)
            .with_context(|| format!("reading {}", summary_path.display()))?;
        let summary: RunSummary = serde_json::from_str(&text)
            .with_context(|| format!("parsing {}", summary_path.display()))?;
        anyhow::ensure!(
            summary.format == SUMMARY_FORMAT,
            "{}: format `{}`, expected `{SUMMARY_FORMAT}`",
            summary_path.display(),
            summary.format
        );
        let profiles_path = folder.join(PROFILES_FILE);
        let profiles = match std::fs::read_to_string(&profiles_path) {
            Ok(text) => profiles_from_csv(&text)
                .with_context(|| format!("parsing {}", profiles_path.display()))?,
            Err(_) => Vec::new(),
        };
        let timeseries = std::fs::read_to_string(folder.join(TIMESERIES_FILE)).ok();
        Ok(Self {
            summary,
            profiles,
            timeseries,
        })
    }
}

/// Every folder under `root` (itself included) that holds a summary.json, sorted by path.
pub fn find_run_folders(root: &Path) -> Result<Vec<PathBuf>> {
    let mut found = Vec::new();
    let mut pending = vec![root.to_path_buf()];
    while let Some(folder) = pending.pop() {
        if folder.join(SUMMARY_FILE).is_file() {
            found.push(folder.clone());
        }
        let entries =
            std::fs::read_dir(&folder).with_context(|| format!("listing {}", folder.display()))?;
        for entry in entries {
            let path = entry?.path();
            if path.is_dir() {
                pending.push(path);
            }
        }
    }
    found.sort();
    Ok(found)
}
