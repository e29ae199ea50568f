//! `RunSpec`: one run as data — target (a shipped scene's name or a scene file), resolution,
//! scheme preset (or the scene's own scheme), overrides and output folder — that executes
//! in-process or prints as a self-contained `sph run` command (for `sph study --plan`).

use std::path::{Path, PathBuf};

use anyhow::Result;

use crate::overrides::Override;
use crate::run_folder::RunResult;
use crate::usage_error::UsageError;

/// One run, fully described.
#[derive(Debug, Clone, PartialEq)]
pub struct RunSpec {
    /// A shipped scene's name or a scene file path (`*.toml`).
    pub target: String,
    /// Particles across the characteristic length (the scene's `resolution` when `None`).
    pub resolution: Option<usize>,
    /// Scheme preset name (`lammps`, `adami`, `adami-wendland-c2`, `adami-growing`) laid over
    /// the scene's scheme; `None` (or `scene`): the scene's own.
    pub scheme_key: Option<String>,
    /// `--set` overrides, in order.
    pub overrides: Vec<Override>,
    /// The values a study's `--vary` gives this run, as (key, value) in the study's order:
    /// applied after the overrides and recorded as the run's `variant` in `summary.json`.
    pub variant: Vec<(String, String)>,
    /// Output folder.
    pub out: PathBuf,
}

/// Whether `target` names a scene: a `.toml` path, a file, or the name of a shipped scene
/// (`lid-driven-cavity`).
pub fn is_scene_path(target: &str) -> bool {
    target.ends_with(".toml")
        || Path::new(target).is_file()
        || crate::shipped_scenes::scene(target).is_some()
}

impl RunSpec {
    /// The `sph run …` command that performs this run, with every argument quoted for a POSIX
    /// shell, so one line runs unchanged under Slurm or GNU parallel.
    pub fn command_line(&self) -> String {
        self.command_words("sph".to_string(), self.target.clone(), &self.out)
    }

    /// [`command_line`](Self::command_line) runnable from any folder (a `sph study --plan`
    /// line): `program` (the binary's absolute path) for `sph`, a scene file and the output
    /// folder as absolute paths (a shipped scene's name stays a name: it is in the binary).
    pub fn command_line_from_anywhere(&self, program: &Path) -> String {
        let absolute = |path: &Path| std::path::absolute(path).unwrap_or_else(|_| path.into());
        let shipped = crate::shipped_scenes::scene(&self.target).is_some()
            && !Path::new(&self.target).is_file();
        let target = if shipped {
            self.target.clone()
        } else {
            absolute(Path::new(&self.target)).display().to_string()
        };
        self.command_words(
            absolute(program).display().to_string(),
            target,
            &absolute(&self.out),
        )
    }

    /// The words of the `sph run` command with `program`, `target` and `out` as given.
    fn command_words(&self, program: String, target: String, out: &Path) -> String {
        let mut words = vec![program, "run".to_string(), target];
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
        for (key, value) in &self.variant {
            words.push("--vary".into());
            words.push(format!("{key}={value}"));
        }
        words.push("--out".into());
        words.push(out.display().to_string());
        words
            .iter()
            .map(|word| shell_quote(word))
            .collect::<Vec<_>>()
            .join(" ")
    }

    /// The overrides, then the variant's values: what the scene is changed by, in order.
    pub fn all_overrides(&self) -> Vec<Override> {
        let mut all = self.overrides.clone();
        all.extend(self.variant.iter().map(|(key, value)| Override {
            key: key.clone(),
            value: value.clone(),
        }));
        all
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

    /// Reads and checks everything the run needs before anything is written: the scene is
    /// read, overridden, estimated and built once.
    pub fn prepare(&self) -> Result<crate::scene::SceneRun, UsageError> {
        if !is_scene_path(&self.target) {
            let names: Vec<&str> = crate::shipped_scenes::SCENES
                .iter()
                .map(crate::shipped_scenes::name)
                .collect();
            return Err(UsageError::new(
                "case",
                format!("`{}`", self.target),
                format!(
                    "a shipped scene ({}) or a scene file ending in .toml",
                    names.join(", ")
                ),
                "run `sph list` for the scenes",
            ));
        }
        crate::scene::SceneRun::prepare(self)
    }

    /// Runs the spec; `quiet` silences progress output.
    pub fn execute(&self, quiet: bool) -> Result<RunResult> {
        self.prepare()?.run(&crate::scene::RunControls {
            quiet,
            ..Default::default()
        })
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
