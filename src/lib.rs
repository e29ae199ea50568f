//! The `sph` command line tool: list the shipped scenes, run a scene, run a
//! convergence / speed-against-error study, score another solver's profile, and write the
//! validation report. Bad input exits with code 2 and writes nothing.
//!
//! The tool is this library, [`main`] its entry point, and `src/main.rs` calls it: a library
//! compiles alongside the crates it depends on once their interfaces are known, where a
//! binary waits for their code too.

#[macro_use]
mod standard_output;
mod atomic_write;
mod checkpoint;
mod command;
mod interrupt;
mod machine_info;
mod named_scalars;
mod overrides;
mod profiles_csv;
mod progress;
mod run_estimate;
mod run_folder;
mod run_folder_claim;
mod run_spec;
mod run_summary;
mod scene;
mod scheme_preset;
mod shipped_scenes;
mod snapshot;
mod study;
mod usage_error;

use std::process::ExitCode;

use clap::{Parser, Subcommand};

use crate::usage_error::UsageError;

/// Weakly compressible SPH validation: runs, studies and the validation report.
#[derive(Debug, Parser)]
#[command(name = "sph", version, about, long_about = None)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// The shipped scenes, one line each.
    List,
    /// One run of a scene.
    Run(command::run::RunArgs),
    /// A convergence and speed-against-error study over resolutions and schemes.
    Study(command::study::StudyArgs),
    /// The validation report: every case's study, or the runs collected from a folder.
    Report(command::report::ReportArgs),
    /// Continue a stopped scene run from its checkpoint.
    Resume(command::resume::ResumeArgs),
    /// Score another solver's velocity profile against a case's reference.
    Score(command::score::ScoreArgs),
}

/// Exit code of a run that stopped on a step failure (its summary is written).
pub const EXIT_RUN_FAILED: u8 = 1;
/// Exit code of bad input (nothing is written).
pub const EXIT_USAGE: u8 = 2;
/// Exit code of a run aborted by a second stop request (nothing more written; the last
/// checkpoint, if any, stays).
pub const EXIT_ABORTED: u8 = 3;
/// Exit code of a run that completed with a check outside the bound its scene sets (summary
/// and profiles written; the failed checks are printed and in `summary.json`).
pub const EXIT_CHECK_FAILED: u8 = 4;
/// Exit code of a run stopped cleanly (Ctrl-C, SIGTERM, SIGHUP or `--stop-after`): summary,
/// profiles so far and checkpoint written; `sph resume` continues it.
pub const EXIT_INTERRUPTED: u8 = 130;

/// Whether `arguments` (the words after `sph`) parse as an `sph` command line, with the
/// parser the tool itself uses; the error is clap's message. The README's command test checks
/// every documented command with it, so a renamed command or option fails a test.
pub fn parse_arguments(arguments: &[&str]) -> Result<(), String> {
    Cli::try_parse_from(std::iter::once("sph").chain(arguments.iter().copied()))
        .map(|_| ())
        .map_err(|error| error.to_string())
}

/// Parses the command line, runs the command and returns the process's exit code.
pub fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(error) => {
            // clap prints help and version to stdout with success; real errors exit 2.
            let _ = error.print();
            return if error.use_stderr() {
                ExitCode::from(EXIT_USAGE)
            } else {
                ExitCode::SUCCESS
            };
        }
    };
    // The command runs on a worker of the thread pool (RAYON_NUM_THREADS, default one per
    // core): the solver's parallel loops then split work among the workers directly, where
    // from the main thread every loop (a few dozen per step) would be handed to the pool and
    // waited for, a sleep and a wake-up each (a quarter of a small scene's run time).
    let run = move || match cli.command {
        Command::List => command::list::execute(),
        Command::Run(args) => command::run::execute(args),
        Command::Study(args) => command::study::execute(args),
        Command::Report(args) => command::report::execute(args),
        Command::Resume(args) => command::resume::execute(args),
        Command::Score(args) => command::score::execute(args),
    };
    let result = match rayon::ThreadPoolBuilder::new().build() {
        Ok(pool) => pool.install(run),
        Err(error) => {
            eprintln!("error: could not start the thread pool ({error}); running on this thread");
            run()
        }
    };
    match result {
        Ok(code) => code,
        Err(error) => {
            if let Some(usage) = error.downcast_ref::<UsageError>() {
                eprintln!("error: {usage}");
                ExitCode::from(EXIT_USAGE)
            } else {
                eprintln!("error: {error:#}");
                ExitCode::FAILURE
            }
        }
    }
}
