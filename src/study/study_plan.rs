//! `StudyPlan`: a target, resolutions, schemes and refinement paths → one [`RunSpec`] per run,
//! executed in-process on local threads or printed as commands (`--plan`).

use std::path::{Path, PathBuf};
use std::time::Instant;

use crate::run_folder_claim::{ClaimMode, RunFolderClaim};
use anyhow::Result;
use rayon::prelude::*;
use sph_verify::convergence::Refinement;

use crate::overrides::Override;
use crate::run_folder::RunResult;
use crate::run_spec::RunSpec;
use crate::scheme_preset::{on_refinement, refinement_key, refinement_of, scheme_label};
use crate::usage_error::UsageError;

/// One scheme of a study: its preset (or the scene's own scheme) and the refinement
/// path it is run on.
#[derive(Debug, Clone, PartialEq)]
pub struct StudyScheme {
    /// Preset name (`lammps`, `adami`, `adami-wendland-c2`, `adami-growing`, or `scene` for the
    /// scene's own scheme).
    pub preset: Option<String>,
    /// The base scheme's name in folders: the preset, else the scene scheme's label.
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

/// One `--vary KEY=V1,V2,…`: a key of `--set` and the values the study's runs take in turn
/// (a stability map: the time-step scale, the integrator, the sound speed, …).
#[derive(Debug, Clone, PartialEq)]
pub struct Variation {
    /// The dotted key, as `--set` takes it.
    pub key: String,
    /// Its values, in the order given (TOML, as `--set` takes them).
    pub values: Vec<String>,
}

impl Variation {
    /// Parses `KEY=V1,V2,…`; commas inside brackets, braces or quotes belong to a value.
    pub fn parse(text: &str) -> Result<Self, UsageError> {
        let refuse = |fix: &str| {
            UsageError::new(
                "--vary",
                format!("`{text}`"),
                "KEY=V1,V2,… with a key as --set takes it and at least one value",
                fix,
            )
        };
        let Some((key, list)) = text.split_once('=') else {
            return Err(refuse("e.g. --vary scheme.time_step.scale=0.5,1,2,4"));
        };
        let key = key.trim();
        if key.is_empty() {
            return Err(refuse("name the key before `=`"));
        }
        let mut values = Vec::new();
        let (mut depth, mut quoted, mut current) = (0i32, false, String::new());
        for c in list.chars() {
            match c {
                '"' => quoted = !quoted,
                '[' | '{' if !quoted => depth += 1,
                ']' | '}' if !quoted => depth -= 1,
                ',' if !quoted && depth == 0 => {
                    values.push(current.trim().to_string());
                    current.clear();
                    continue;
                }
                _ => {}
            }
            current.push(c);
        }
        values.push(current.trim().to_string());
        if values.iter().any(String::is_empty) {
            return Err(refuse("give a value between every pair of commas"));
        }
        let mut seen = values.clone();
        seen.sort();
        seen.dedup();
        if seen.len() != values.len() {
            return Err(refuse("list each value once"));
        }
        Ok(Self {
            key: key.to_string(),
            values,
        })
    }
}

/// The last segment of a dotted key.
pub fn short_key(key: &str) -> &str {
    key.rsplit('.').next().unwrap_or(key)
}

/// Every combination of the variations' values (the last varies fastest); one empty
/// combination when there are none.
fn combinations(variations: &[Variation]) -> Vec<Vec<(String, String)>> {
    let mut all = vec![Vec::new()];
    for variation in variations {
        all = all
            .into_iter()
            .flat_map(|combination: Vec<(String, String)>| {
                variation.values.iter().map(move |value| {
                    let mut next = combination.clone();
                    next.push((variation.key.clone(), value.clone()));
                    next
                })
            })
            .collect();
    }
    all
}

/// A combination as a label (`integrator=lammps-verlet scale=2`).
pub fn variant_label(variant: &[(String, String)]) -> String {
    variant
        .iter()
        .map(|(key, value)| format!("{}={}", short_key(key), value.trim_matches('"')))
        .collect::<Vec<_>>()
        .join(" ")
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
    /// Keys varied over every combination of their values, per scheme and resolution.
    pub variations: Vec<Variation>,
    /// Study folder; runs go to `out/runs/<scheme>-n<N>`.
    pub out: PathBuf,
}

impl StudyPlan {
    /// Builds the plan, checking the preset names, paths and resolutions. A `None` preset is
    /// the scene's own scheme.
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
            .map(|name| name.clone().or_else(|| Some(SCENE_SCHEME.to_string())))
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
            variations: Vec::new(),
            out: out.to_path_buf(),
        })
    }

    /// The plan with `variations` (checked: each key once, none a key the study sets itself).
    pub fn with_variations(mut self, variations: Vec<Variation>) -> Result<Self, UsageError> {
        for (index, variation) in variations.iter().enumerate() {
            if variations[..index]
                .iter()
                .any(|other| other.key == variation.key)
                || matches!(variation.key.as_str(), "scheme.name" | "resolution")
            {
                return Err(UsageError::new(
                    "--vary",
                    &variation.key,
                    "each key once, and not scheme.name or resolution",
                    "list all values of a key in one --vary; vary the resolution with \
                     --resolutions",
                ));
            }
        }
        self.variations = variations;
        Ok(self)
    }

    /// Every run, with the variant it takes (`RunSpec::variant`): schemes outer, then the
    /// combinations of the varied values (the last key fastest), then resolutions coarse →
    /// fine. A varied run's scheme name carries its variant (`adami-quintic scale=2`), so
    /// tables keep them apart.
    pub fn runs(&self) -> Vec<RunSpec> {
        let coarsest = self.resolutions[0];
        let mut runs = Vec::new();
        for scheme in &self.schemes {
            let base = base_scheme(&self.target, scheme.preset.as_deref()).ok();
            for variant in combinations(&self.variations) {
                for &resolution in &self.resolutions {
                    let mut overrides = self.overrides.clone();
                    let mut name = base.as_ref().map(|base| base.name.clone());
                    if let Some(path) = scheme.refinement
                        && let Some(base) = &base
                    {
                        let moved = on_refinement(base, path, coarsest);
                        let ratio = serde_json::to_value(moved.smoothing_ratio)
                            .map(|value| inline_toml(&value))
                            .unwrap_or_default();
                        overrides.push(Override {
                            key: "scheme.smoothing_ratio".into(),
                            value: ratio,
                        });
                        name = Some(moved.name.clone());
                    }
                    let label = variant_label(&variant);
                    if let Some(name) = name
                        && (scheme.refinement.is_some() || !variant.is_empty())
                    {
                        let name = if label.is_empty() {
                            name
                        } else {
                            format!("{name} {label}")
                        };
                        overrides.push(Override {
                            key: "scheme.name".into(),
                            value: name,
                        });
                    }
                    let folder = if label.is_empty() {
                        format!("{}-n{resolution}", scheme.label())
                    } else {
                        format!(
                            "{}-{}-n{resolution}",
                            scheme.label(),
                            crate::study::case_section::file_label(&label.replace('=', "-"))
                        )
                    };
                    runs.push(RunSpec {
                        target: self.target.clone(),
                        resolution: Some(resolution),
                        scheme_key: scheme.preset.clone(),
                        overrides,
                        variant: variant.clone(),
                        out: self.out.join("runs").join(folder),
                    });
                }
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

/// The scheme of preset `name` (`None`: the scene's own) on the scene `target`.
fn base_scheme(target: &str, name: Option<&str>) -> Result<sph_cases::Scheme, UsageError> {
    let spec = RunSpec {
        target: target.to_string(),
        resolution: None,
        scheme_key: Some(name.unwrap_or(SCENE_SCHEME).to_string()),
        overrides: Vec::new(),
        variant: Vec::new(),
        out: PathBuf::new(),
    };
    Ok(spec.prepare()?.scheme)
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_variation_keeps_commas_inside_brackets_and_refuses_repeats_and_gaps() {
        let variation = Variation::parse("fluid[0].velocity=[1.0, 0.0],[2.0, 0.0]").expect("ok");
        assert_eq!(variation.key, "fluid[0].velocity");
        assert_eq!(variation.values, ["[1.0, 0.0]", "[2.0, 0.0]"]);
        for bad in ["scale", "=1,2", "scheme.time_step.scale=1,,2", "x=1,1"] {
            let error = Variation::parse(bad).expect_err(bad);
            assert!(error.message.contains("--vary"), "{error}");
        }
    }

    #[test]
    fn a_varied_plan_runs_every_combination_with_the_last_key_fastest() {
        let folder = tempfile::tempdir().expect("temp dir");
        let scene = concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/couette.toml");
        let plan = StudyPlan::new(scene, vec![20, 10], &[None], &[], Vec::new(), folder.path())
            .expect("plan")
            .with_variations(vec![
                Variation::parse("scheme.integrator=kick-drift-kick,lammps-verlet").expect("ok"),
                Variation::parse("scheme.time_step.scale=1,2").expect("ok"),
            ])
            .expect("variations");
        let runs = plan.runs();
        assert_eq!(runs.len(), 8);
        let labels: Vec<String> = runs
            .iter()
            .map(|spec| {
                format!(
                    "{} {}",
                    variant_label(&spec.variant),
                    spec.resolution.unwrap()
                )
            })
            .collect();
        assert_eq!(
            labels[..4],
            [
                "integrator=kick-drift-kick scale=1 10",
                "integrator=kick-drift-kick scale=1 20",
                "integrator=kick-drift-kick scale=2 10",
                "integrator=kick-drift-kick scale=2 20",
            ]
        );
        let spec = &runs[7];
        assert!(
            spec.out
                .ends_with("runs/scene-integrator-lammps-verlet_scale-2-n20")
        );
        let name = spec.overrides.last().expect("the name");
        assert_eq!(
            (name.key.as_str(), name.value.as_str()),
            (
                "scheme.name",
                "adami-quintic integrator=lammps-verlet scale=2"
            )
        );
        let error = plan
            .clone()
            .with_variations(vec![Variation::parse("resolution=10,20").expect("ok")])
            .expect_err("the resolution is --resolutions");
        assert!(error.message.contains("--resolutions"), "{error}");
    }
}
