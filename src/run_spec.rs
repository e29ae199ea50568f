//! `RunSpec`: one run as data — target (case or scene), resolution, scheme preset (or the
//! case's recommended scheme), overrides and output folder — that executes in-process or
//! prints as a self-contained `sph run` command (for `sph study --plan`).

use std::path::{Path, PathBuf};

use anyhow::Result;
use sph_cases::Scheme;

use crate::built_in_case::BuiltInCase;
use crate::overrides::{Override, apply_overrides};
use crate::run_folder::RunResult;
use crate::run_summary::RunSummary;
use crate::scheme_preset::{preset, scheme_label};
use crate::usage_error::UsageError;

/// One run, fully described.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// A built-in case name or a scene file path (`*.toml`).
    pub target: String,
    /// Particles across the characteristic length (the case's default when `None`).
    pub resolution: Option<usize>,
    /// Scheme preset name (`lammps`, `adami`, `adami-wendland-c2`, `adami-growing`); `None`:
    /// the case's recommended scheme (ignored by scene files, which carry their own).
    pub scheme_key: Option<String>,
    /// `--set` overrides, in order.
    pub overrides: Vec<Override>,
    /// Output folder.
    pub out: PathBuf,
}

/// Whether `target` names a scene file rather than a built-in case: a path, or the name of
/// a shipped scene (`lid-driven-cavity`).
pub fn is_scene_path(target: &str) -> bool {
    target.ends_with(".toml")
        || Path::new(target).is_file()
        || crate::shipped_scenes::scene(target).is_some()
}

impl RunSpec {
    /// The `sph run …` command that performs this run, with every argument quoted for a POSIX
    /// shell, so one line runs unchanged under Slurm or GNU parallel.
    pub fn command_line(&self) -> String {
        let mut words = vec!["sph".to_string(), "run".to_string(), self.target.clone()];
        if let Some(resolution) = self.resolution {
            words.push("--resolution".into());
            words.push(resolution.to_string());
        }
        if let Some(key) = self.preset_key() {
            words.push("--scheme".into());
            words.push(key.to_string());
        }
        for item in &self.overrides {
            words.push("--set".into());
            words.push(format!("{}={}", item.key, item.value));
        }
        words.push("--out".into());
        words.push(self.out.display().to_string());
        words
            .iter()
            .map(|word| shell_quote(word))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The preset asked for by name: `None` when no preset is named, or for a scene file
    /// when the key is [`SCENE_SCHEME`](crate::study::study_plan::SCENE_SCHEME) (its own
    /// scheme).
    pub fn preset_key(&self) -> Option<&str> {
        self.scheme_key
            .as_deref()
            .filter(|key| *key != crate::study::study_plan::SCENE_SCHEME)
    }

    /// Checks the input without running: names, keys, values and the case's own validation.
    pub fn check(&self) -> Result<()> {
        self.prepare().map(|_| ()).map_err(Into::into)
    }

    /// Reads and checks everything the run needs before anything is written: a scene is read,
    /// overridden, estimated and built once; a built-in case's parameters and scheme checked.
    pub fn prepare(&self) -> Result<PreparedRun, UsageError> {
        if is_scene_path(&self.target) {
            return Ok(PreparedRun::Scene(Box::new(
                crate::scene::SceneRun::prepare(self)?,
            )));
        }
        let (case, scheme) = self.built_in()?;
        let resolution = self.resolution.unwrap_or(case.info.default_resolution);
        case.validate(resolution)?;
        crate::run_estimate::check_built_in(&self.target, resolution)?;
        Ok(PreparedRun::BuiltIn {
            case: Box::new(case),
            scheme: Box::new(scheme),
        })
    }

    /// Runs the spec (scene file or built-in case); `quiet` silences progress output.
    pub fn execute(&self, quiet: bool) -> Result<RunResult> {
        self.prepare()?.execute(
            self,
            &crate::scene::RunControls {
                quiet,
                ..Default::default()
            },
        )
    }

    /// The scheme before `scheme.*` overrides: the preset asked for, else the case's
    /// recommended scheme.
    fn base_scheme(&self, case: &BuiltInCase) -> Result<Scheme, UsageError> {
        match &self.scheme_key {
            Some(key) => preset(key),
            None => Ok(case.info.recommended_scheme()),
        }
    }

    /// How the scheme is named in the default folder and in `summary.json`'s `scheme_key`:
    /// the preset asked for, else the label of the case's recommended scheme
    /// ([`scheme_label`]). An unknown case is a usage error.
    pub fn scheme_label(&self) -> Result<String, UsageError> {
        match &self.scheme_key {
            Some(key) => Ok(key.clone()),
            None => Ok(scheme_label(
                &self.base_scheme(&BuiltInCase::named(&self.target)?)?,
            )),
        }
    }

    fn built_in(&self) -> Result<(BuiltInCase, Scheme), UsageError> {
        let case = BuiltInCase::named(&self.target)?.with_overrides(&self.overrides)?;
        let scheme = apply_overrides(&self.base_scheme(&case)?, "scheme", &self.overrides)?;
        if let Some(item) = self.overrides.iter().find(|item| {
            item.strip_prefix("scheme").is_none() && item.strip_prefix("case").is_none()
        }) {
            return Err(UsageError::new(
                &item.key,
                &item.value,
                "keys starting with `scheme.` or `case.`",
                "prefix the field with scheme. or case. (see `sph list`)",
            ));
        }
        Ok((case, scheme))
    }
}

/// A run whose input has been checked, ready to execute.
pub enum PreparedRun {
    /// A scene file, read and built once.
    Scene(Box<crate::scene::SceneRun>),
    /// A built-in case with its scheme.
    BuiltIn {
        /// The case with its overrides.
        case: Box<BuiltInCase>,
        /// The scheme with its overrides.
        scheme: Box<Scheme>,
    },
}

impl PreparedRun {
    /// Refuses run controls this run cannot honour: snapshot times outside (0, end time],
    /// and any control on a built-in case (which runs inside `sph-cases`, without hooks).
    pub fn check_controls(
        &self,
        spec: &RunSpec,
        controls: &crate::scene::RunControls,
    ) -> Result<(), UsageError> {
        match self {
            PreparedRun::Scene(run) => {
                let end_time = run.scene.end_time;
                if let Some(&bad) = controls
                    .snapshots
                    .iter()
                    .find(|time| !(time.is_finite() && **time > 0.0 && **time <= end_time))
                {
                    return Err(UsageError::new(
                        "--snapshots",
                        bad,
                        format!("times in (0, end_time = {end_time}] s"),
                        "give snapshot times within the run, e.g. --snapshots 0.1,0.5",
                    ));
                }
                Ok(())
            }
            PreparedRun::BuiltIn { .. } => {
                let given = [
                    ("--snapshots", !controls.snapshots.is_empty()),
                    ("--checkpoint-every", controls.checkpoint_every.is_some()),
                    ("--stop-after", controls.stop_after.is_some()),
                ];
                match given.iter().find(|(_, given)| *given) {
                    Some((flag, _)) => Err(UsageError::new(
                        flag,
                        &spec.target,
                        "a scene file (built-in cases run inside sph-cases, without hooks)",
                        format!(
                            "run the scene file instead, e.g. `sph run scenes/{}.toml …`",
                            spec.target
                        ),
                    )),
                    None => Ok(()),
                }
            }
        }
    }

    /// Runs it.
    pub fn execute(
        &self,
        spec: &RunSpec,
        controls: &crate::scene::RunControls,
    ) -> Result<RunResult> {
        self.check_controls(spec, controls)?;
        match self {
            PreparedRun::Scene(run) => run.run(controls),
            PreparedRun::BuiltIn { case, scheme } => {
                let resolution = spec.resolution.unwrap_or(case.info.default_resolution);
                let run = case.run(resolution, scheme)?;
                let summary = RunSummary::from_case_run(
                    &run,
                    &spec.target,
                    &spec.scheme_label()?,
                    case.parameters(),
                    spec.command_line(),
                );
                Ok(RunResult {
                    summary,
                    profiles: run.profiles,
                    timeseries: None,
                })
            }
        }
    }
}

/// `word` quoted for a POSIX shell when it holds anything but safe characters.
pub fn shell_quote(word: &str) -> String {
    let safe = !word.is_empty()
        && word
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || "-_./=:,+@%".contains(c));
    if safe {
        word.to_string()
    } else {
        format!("'{}'", word.replace('\'', "'\\''"))
    }
}
