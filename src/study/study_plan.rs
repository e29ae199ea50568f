//! `StudyPlan`: a target, resolutions, schemes and refinement paths → one [`RunSpec`] per run,
//! executed in-process on local threads or printed as commands (`--plan`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::run_folder_claim::{ClaimMode, RunFolderClaim};
use anyhow::Result;
use rayon::prelude::*;
use sph_verify::convergence::Refinement;

use crate::built_in_case::BuiltInCase;
use crate::overrides::Override;
use crate::run_folder::RunResult;
use crate::run_spec::{RunSpec, is_scene_path};
use crate::scheme_preset::{on_refinement, preset, refinement_key, refinement_of, scheme_label};
use crate::usage_error::UsageError;

/// One scheme of a study: its preset (or the case's recommended scheme) and the refinement
/// path it is run on.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyScheme {
    /// Preset name (`lammps`, `adami`, `adami-wendland-c2`, `adami-growing`); `None`: the
    /// case's recommended scheme.
    pub preset: Option<String>,
    /// The base scheme's name in folders: the preset, else the recommended scheme's label.
    pub base_label: String,
    /// The path, or `None` for the scheme's own.
    pub refinement: Option<Refinement>,
}

impl StudyScheme {
    /// Folder label: the base label, plus the path when it is not the scheme's own.
    pub fn label(&self) -> String {
        match self.refinement {
            None => self.base_label.clone(),
            Some(path) => format!("{}-{}", self.base_label, refinement_key(path)),
        }
    }
}

/// A study: every scheme at every resolution.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyPlan {
    /// Built-in case or scene file.
    pub target: String,
    /// Resolutions, coarse → fine.
    pub resolutions: Vec<usize>,
    /// Schemes and their paths.
    pub schemes: Vec<StudyScheme>,
    /// Extra overrides for every run (e.g. a shorter end time).
    pub overrides: Vec<Override>,
    /// Study folder; runs go to `out/runs/<scheme>-n<N>`.
    pub out: PathBuf,
}

impl StudyPlan {
    /// Builds the plan, checking the preset names, paths and resolutions. A `None` preset is
    /// the case's recommended scheme.
    pub fn new(
        target: &str,
        resolutions: Vec<usize>,
        presets: &[Option<String>],
        refinements: &[Refinement],
        overrides: Vec<Override>,
        out: &Path,
    ) -> Result<Self, UsageError> {
        if resolutions.is_empty() || resolutions.contains(&0) {
            return Err(UsageError::new(
                "--resolutions",
                format!("{resolutions:?}"),
                "a comma-separated list of positive integers, e.g. 10,20,40",
                "list at least two resolutions for a convergence order",
            ));
        }
        let mut resolutions = resolutions;
        resolutions.sort_unstable();
        resolutions.dedup();
        let mut schemes = Vec::new();
        // A scene file's own scheme goes by the "preset" SCENE_SCHEME.
        let presets: Vec<Option<String>> = presets
            .iter()
            .map(|name| match name {
                None if is_scene_path(target) => Some(SCENE_SCHEME.to_string()),
                other => other.clone(),
            })
            .collect();
        for name in &presets {
            let scheme = base_scheme(target, name.as_deref())?;
            let base_label = name.clone().unwrap_or_else(|| scheme_label(&scheme));
            if refinements.is_empty() {
                schemes.push(StudyScheme {
                    preset: name.clone(),
                    base_label: base_label.clone(),
                    refinement: None,
                });
            }
            for &path in refinements {
                schemes.push(StudyScheme {
                    preset: name.clone(),
                    base_label: base_label.clone(),
                    refinement: (path != refinement_of(&scheme)).then_some(path),
                });
            }
        }
        schemes.dedup();
        Ok(Self {
            target: target.to_string(),
            resolutions,
            schemes,
            overrides,
            out: out.to_path_buf(),
        })
    }

    /// One spec per (scheme, resolution), schemes outer, resolutions coarse → fine.
    pub fn runs(&self) -> Vec<RunSpec> {
        let coarsest = self.resolutions[0];
        let mut runs = Vec::new();
        for scheme in &self.schemes {
            for &resolution in &self.resolutions {
                let mut overrides = self.overrides.clone();
                if let Some(path) = scheme.refinement
                    && let Ok(base) = base_scheme(&self.target, scheme.preset.as_deref())
                {
                    let moved = on_refinement(&base, path, coarsest);
                    let ratio = serde_json::to_value(moved.smoothing_ratio)
                        .map(|value| inline_toml(&value))
                        .unwrap_or_default();
                    overrides.push(Override {
                        key: "scheme.smoothing_ratio".into(),
                        value: ratio,
                    });
                    overrides.push(Override {
                        key: "scheme.name".into(),
                        value: moved.name.clone(),
                    });
                }
                runs.push(RunSpec {
                    target: self.target.clone(),
                    resolution: Some(resolution),
                    scheme_key: scheme.preset.clone(),
                    overrides,
                    out: self
                        .out
                        .join("runs")
                        .join(format!("{}-n{resolution}", scheme.label())),
                });
            }
        }
        runs
    }

    /// Runs every spec on `jobs` local threads and writes each run folder; the results come
    /// back in plan order, whatever the thread count. Every spec is checked first, so input
    /// errors stop the study before anything runs or is written.
    pub fn execute(&self, jobs: usize, quiet: bool) -> Result<Vec<RunResult>> {
        let runs = self.runs();
        for spec in &runs {
            spec.check()?;
        }
        let total = runs.len();
        let started = Instant::now();
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(jobs.clamp(1, total.max(1)))
            .build()?;
        let counter = std::sync::atomic::AtomicUsize::new(0);
        let results: Vec<Result<RunResult>> = pool.install(|| {
            runs.par_iter()
                .with_max_len(1)
                .map(|spec| {
                    // A study owns its run folders: an earlier study's run is replaced.
                    let claim = RunFolderClaim::claim(
                        &spec.out,
                        ClaimMode::Replace,
                        "--out",
                        &spec.command_line(),
                    )?;
                    let mut result = spec.execute(true)?;
                    result.summary.run_id = claim.run_id.clone();
                    result.write(&spec.out)?;
                    let done = counter.fetch_add(1, std::sync::atomic::Ordering::Relaxed) + 1;
                    if !quiet {
                        let summary = &result.summary;
                        let status = summary
                            .outcome
                            .failure()
                            .unwrap_or_else(|| "completed".to_string());
                        eprintln!(
                            "[{done}/{total}] {} {} N = {}: {status}; error {}; {:.2} s ({:.0} s elapsed)",
                            summary.case,
                            summary.scheme.name,
                            summary.resolution,
                            summary
                                .headline_error()
                                .map_or("—".to_string(), |error| format!("{error:.3e}")),
                            summary.wall_seconds,
                            started.elapsed().as_secs_f64()
                        );
                    }
                    Ok(result)
                })
                .collect()
        });
        results.into_iter().collect()
    }
}

/// The preset name a scene file's own scheme goes by.
pub const SCENE_SCHEME: &str = "scene";

/// The scheme of preset `name` (`None`: the case's recommended scheme, or the scene's own),
/// on the scene file `target` when it is one.
fn base_scheme(target: &str, name: Option<&str>) -> Result<sph_cases::Scheme, UsageError> {
    if is_scene_path(target) {
        let spec = RunSpec {
            target: target.to_string(),
            resolution: None,
            scheme_key: Some(name.unwrap_or(SCENE_SCHEME).to_string()),
            overrides: Vec::new(),
            out: PathBuf::new(),
        };
        return Ok(crate::scene::SceneRun::prepare(&spec)?.scheme);
    }
    match name {
        Some(name) => preset(name),
        None => Ok(BuiltInCase::named(target)?.info.recommended_scheme()),
    }
}

/// Parses `10,20,40`.
pub fn parse_resolutions(text: &str) -> Result<Vec<usize>, UsageError> {
    text.split(',')
        .map(|part| {
            part.trim().parse::<usize>().map_err(|_| {
                UsageError::new(
                    "--resolutions",
                    format!("`{text}`"),
                    "a comma-separated list of positive integers, e.g. 10,20,40",
                    format!("`{}` is not a whole number", part.trim()),
                )
            })
        })
        .collect()
}

/// A JSON value as TOML inline syntax (`{ growing = { base = 1.0 } }`), for `--set` values.
pub fn inline_toml(value: &serde_json::Value) -> String {
    use serde_json::Value;
    match value {
        Value::Null => "\"\"".to_string(),
        Value::Bool(flag) => flag.to_string(),
        Value::Number(number) => {
            let text = number.to_string();
            // TOML needs a float to look like one when the field is a float.
            if number.is_f64() && !text.contains(['.', 'e', 'E']) {
                format!("{text}.0")
            } else {
                text
            }
        }
        Value::String(text) => format!("{text:?}"),
        Value::Array(items) => format!(
            "[{}]",
            items.iter().map(inline_toml).collect::<Vec<_>>().join(", ")
        ),
        Value::Object(map) => format!(
            "{{ {} }}",
            map.iter()
                .map(|(key, item)| format!("{key} = {}", inline_toml(item)))
                .collect::<Vec<_>>()
                .join(", ")
        ),
    }
}
