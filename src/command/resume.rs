//! `sph resume DIR`: continues a stopped scene run from `DIR/checkpoint.json` to the same
//! result an uninterrupted run gives, and rewrites the folder's summary and profiles.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::checkpoint::{CHECKPOINT_FILE, Checkpoint};
use crate::overrides::Override;
use crate::run_folder::{RunResult, SUMMARY_FILE};
use crate::run_folder_claim::{ClaimMode, RunFolderClaim};
use crate::run_spec::RunSpec;
use crate::run_summary::RunOutcome;
use crate::scene::{RunControls, SceneRun};
use crate::usage_error::UsageError;

/// Arguments of `sph resume`.
#[derive(Debug, Args)]
pub struct ResumeArgs {
    /// The run folder holding checkpoint.json.
    pub folder: PathBuf,
    /// No progress output.
    #[arg(long)]
    pub quiet: bool,
    /// Stop again (as Ctrl-C) once the simulated time reaches T.
    #[arg(long, value_name = "T")]
    pub stop_after: Option<f64>,
}

/// Resumes the run.
pub fn execute(args: ResumeArgs) -> Result<ExitCode> {
    if let Some(value) = args.stop_after
        && !(value.is_finite() && value > 0.0)
    {
        return Err(UsageError::new(
            "--stop-after",
            value,
            "a time in s > 0",
            "give simulated seconds, e.g. 0.1",
        )
        .into());
    }
    let folder = &args.folder;
    let path = folder.join(CHECKPOINT_FILE);
    if !path.is_file() {
        return Err(UsageError::new(
            "folder",
            folder.display(),
            "a run folder with checkpoint.json (written by --checkpoint-every or a stop)",
            "check the path; a run stopped by kill -9 before its first checkpoint cannot resume",
        )
        .into());
    }
    // The folder is locked first, so no run writes the checkpoint while it is read.
    let command = format!(
        "sph resume {}",
        crate::run_spec::shell_quote(&folder.display().to_string())
    );
    let _claim = RunFolderClaim::claim(folder, ClaimMode::Resume, "folder", &command)?;
    let text = std::fs::read_to_string(&path).map_err(|error| {
        UsageError::new(
            "folder",
            folder.display(),
            "a run folder with a readable checkpoint.json",
            format!("check the file's permissions ({error})"),
        )
    })?;
    let checkpoint = Checkpoint::from_json(&text, &path)?;
    if folder.join(SUMMARY_FILE).is_file() {
        let summary = RunResult::read(folder)
            .map_err(|error| {
                UsageError::new(
                    "folder",
                    folder.display(),
                    "a run folder whose summary.json this tool wrote",
                    format!("restore or remove summary.json ({error:#})"),
                )
            })?
            .summary;
        if summary.run_id != checkpoint.run_id {
            return Err(UsageError::new(
                "folder",
                folder.display(),
                "a folder whose checkpoint and summary belong to one run",
                format!(
                    "checkpoint.json is from run {} but summary.json from run {}; rerun from the \
                     start with `{}`",
                    checkpoint.run_id, summary.run_id, summary.command
                ),
            )
            .into());
        }
        let finished = match &summary.outcome {
            RunOutcome::Completed => Some("completed".to_string()),
            RunOutcome::Failed { .. } => summary.outcome.failure(),
            RunOutcome::Interrupted { .. } => None,
        };
        if let Some(how) = finished {
            return Err(UsageError::new(
                "folder",
                folder.display(),
                "a stopped run (summary status `interrupted`, or no summary yet)",
                format!(
                    "the run already ended ({how}) at t = {} s; resuming would only repeat it — \
                     rerun it with `{} --force` to compute it again",
                    summary.simulated_time, summary.command
                ),
            )
            .into());
        }
    }
    let spec = RunSpec {
        target: checkpoint.target.clone(),
        resolution: Some(checkpoint.resolution),
        scheme_key: checkpoint.scheme_key.clone(),
        overrides: checkpoint
            .overrides
            .iter()
            .map(|(key, value)| Override {
                key: key.clone(),
                value: value.clone(),
            })
            .collect(),
        variant: checkpoint.variant.clone(),
        out: args.folder.clone(),
    };
    let run = SceneRun::from_text(&spec, checkpoint.scene_text.clone())?;
    let controls = RunControls {
        snapshots: checkpoint.snapshots.clone(),
        checkpoint_every: checkpoint.checkpoint_every,
        stop_after: args.stop_after,
        quiet: args.quiet,
        run_id: checkpoint.run_id.clone(),
    };
    if !args.quiet {
        eprintln!(
            "resuming {} at t = {} s (step {})",
            spec.target, checkpoint.time, checkpoint.step
        );
    }
    let mut result = run.resume(&controls, &checkpoint)?;
    result.summary.run_id = checkpoint.run_id.clone();
    result.write(&spec.out)?;
    if !args.quiet {
        crate::command::run::print_result(&result, &spec);
    }
    Ok(crate::command::run::exit_code(&result))
}
