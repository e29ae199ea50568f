//! `sph run <case | scene.toml>`: one run, written to `DIR/summary.json` and
//! `DIR/profiles.csv`.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::overrides::Override;
use crate::run_folder::RunResult;
use crate::run_folder_claim::{ClaimMode, RunFolderClaim};
use crate::run_spec::RunSpec;
use crate::run_summary::RunOutcome;

/// Arguments of `sph run`.
#[derive(Debug, Args)]
pub struct RunArgs {
    /// A shipped scene (`sph list`) or a scene file ending in `.toml`.
    pub target: String,
    /// Particles across the characteristic length (channel width, tank width), ≥ 4.
    #[arg(long, allow_hyphen_values = true, value_parser = parse_resolution)]
    pub resolution: Option<usize>,
    /// Scheme preset: lammps | adami | adami-wendland-c2 | adami-growing (default: the scene's
    /// own [scheme]; a preset replaces its kernel, h/Δx, density method, walls, integrator,
    /// viscosity regularisation and time step).
    #[arg(long)]
    pub scheme: Option<String>,
    /// Override any key of the scene, e.g. scheme.kernel=lucy or wall[1].velocity=[5e-5, 0].
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// One value of a study's varied key (repeatable): applied as `--set` is, after every
    /// `--set`, and recorded as the run's `variant` in summary.json, so that `sph report
    /// --collect` finds the study's stability section (`sph study --plan` lines carry it).
    #[arg(long = "vary", value_name = "KEY=VALUE")]
    pub vary: Vec<String>,
    /// Output folder (default: runs/<scene>-<scheme>-n<resolution>, <scheme> the preset or the
    /// scene's scheme name).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Replace an earlier run's files in the output folder (they are removed first).
    #[arg(long)]
    pub force: bool,
    /// Print nothing but errors (no progress, no result lines).
    #[arg(long)]
    pub quiet: bool,
    /// Particle snapshots (.vtp and LAMMPS dump) at these times, s, comma-separated (scene
    /// files).
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    pub snapshots: Vec<f64>,
    /// Particle snapshots at every multiple of T up to the end time, s (scene files; with
    /// `--snapshots` or instead of it).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub snapshot_every: Option<f64>,
    /// Write DIR/checkpoint.json about every T of simulated time (scene files).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub checkpoint_every: Option<f64>,
    /// Stop as Ctrl-C does once the simulated time reaches T (checkpoint, then exit 130).
    #[arg(long, value_name = "T", allow_negative_numbers = true)]
    pub stop_after: Option<f64>,
}

/// Runs and writes the folder; exit 1 when the run failed (its summary is still written).
pub fn execute(args: RunArgs) -> Result<ExitCode> {
    let overrides = args
        .sets
        .iter()
        .map(|text| Override::parse(text))
        .collect::<Result<Vec<_>, _>>()?;
    let variant = args
        .vary
        .iter()
        .map(|text| match text.split_once('=') {
            Some((key, value)) if !key.trim().is_empty() => {
                Ok((key.trim().to_string(), value.trim().to_string()))
            }
            _ => Err(crate::usage_error::UsageError::new(
                "--vary",
                format!("`{text}`"),
                "key=value (one value of the varied key), e.g. scheme.time_step.scale=2",
                "write the key, an equals sign and the value",
            )),
        })
        .collect::<Result<Vec<_>, _>>()?;
    let mut spec = RunSpec {
        target: args.target.clone(),
        resolution: args.resolution,
        scheme_key: args.scheme.clone(),
        overrides,
        variant,
        out: PathBuf::new(),
    };
    // A scene runs its own scheme unless a preset is named: the default folder takes the
    // scheme's name.
    let scheme_label = match spec.preset_key() {
        None => scene_scheme_name(&spec),
        Some(key) => key.to_string(),
    };
    spec.out = args.out.clone().unwrap_or_else(|| {
        let resolution = args
            .resolution
            .map(|n| format!("-n{n}"))
            .unwrap_or_default();
        let stem = std::path::Path::new(&args.target)
            .file_stem()
            .map(|stem| stem.to_string_lossy().into_owned())
            .unwrap_or_else(|| args.target.clone());
        PathBuf::from("runs").join(format!("{stem}-{scheme_label}{resolution}"))
    });
    if !args.quiet {
        let scheme = if spec.preset_key().is_none() {
            String::new()
        } else {
            format!(" with scheme {scheme_label}")
        };
        let resolution = spec
            .resolution
            .map(|n| format!(" at N = {n}"))
            .unwrap_or_default();
        eprintln!("running {}{scheme}{resolution} …", spec.target);
    }
    for (key, value) in [
        ("--snapshot-every", args.snapshot_every),
        ("--checkpoint-every", args.checkpoint_every),
        ("--stop-after", args.stop_after),
    ] {
        if let Some(value) = value
            && !(value.is_finite() && value > 0.0)
        {
            return Err(crate::usage_error::UsageError::new(
                key,
                value,
                "a time in s > 0",
                "give simulated seconds, e.g. 0.1",
            )
            .into());
        }
    }
    let mut controls = crate::scene::RunControls {
        snapshots: args.snapshots.clone(),
        checkpoint_every: args.checkpoint_every,
        stop_after: args.stop_after,
        quiet: args.quiet,
        run_id: String::new(),
    };
    // Every input check (scene, overrides, estimates, controls) before the folder is touched,
    // then the folder is claimed (created, locked, proven writable) before the first step.
    let prepared = spec.prepare()?;
    if let Some(every) = args.snapshot_every {
        let end_time = prepared.scene.end_time;
        let count = (end_time / every).floor();
        if count > MAX_SNAPSHOTS as f64 {
            return Err(crate::usage_error::UsageError::new(
                "--snapshot-every",
                every,
                format!("at most {MAX_SNAPSHOTS} snapshots up to end_time = {end_time} s"),
                format!(
                    "it would write {count:.0} pairs of files; give T ≥ {:.3e} s",
                    end_time / MAX_SNAPSHOTS as f64
                ),
            )
            .into());
        }
        controls.snapshots.extend(multiples_up_to(every, end_time));
        controls.snapshots.sort_by(f64::total_cmp);
        controls.snapshots.dedup();
    }
    prepared.check_controls(&controls)?;
    let mode = if args.force {
        ClaimMode::Replace
    } else {
        ClaimMode::New
    };
    let claim = RunFolderClaim::claim(&spec.out, mode, "--out", &spec.command_line())?;
    controls.run_id = claim.run_id.clone();
    let mut result = prepared.run(&controls)?;
    result.summary.run_id = claim.run_id.clone();
    result.write(&spec.out)?;
    if !args.quiet {
        print_result(&result, &spec);
    }
    Ok(exit_code(&result))
}

/// The name of a scene's scheme (`[scheme] name`, or its `--set scheme.name`), `scene` when
/// the file cannot be read (its run then reports why).
fn scene_scheme_name(spec: &RunSpec) -> String {
    if let Some(item) = spec
        .overrides
        .iter()
        .rev()
        .find(|item| item.key == "scheme.name")
    {
        return item.value.trim_matches('"').to_string();
    }
    crate::scene::scene_text(spec)
        .ok()
        .and_then(|text| toml::from_str::<toml::Table>(&text).ok())
        .and_then(|table| {
            table
                .get("scheme")
                .and_then(|scheme| scheme.get("name"))
                .and_then(|name| name.as_str().map(str::to_string))
        })
        .unwrap_or_else(|| "scene".to_string())
        .replace(['/', '\\'], "-")
}

/// The most snapshots `--snapshot-every` may ask for.
const MAX_SNAPSHOTS: usize = 10_000;

/// The multiples of `every` up to `end` (k·every to 12 significant digits, so that 3 × 0.1 is
/// 0.3 in the snapshots' file names).
fn multiples_up_to(every: f64, end: f64) -> Vec<f64> {
    (1..)
        .map(|k| {
            format!("{:.11e}", k as f64 * every)
                .parse::<f64>()
                .unwrap_or(f64::NAN)
        })
        .take_while(|time| *time <= end * (1.0 + 1e-12))
        .collect()
}

/// `--resolution`: an integer of at least 4 particles across.
pub fn parse_resolution(text: &str) -> Result<usize, String> {
    match text.trim().parse::<usize>() {
        Ok(value) if value >= 4 => Ok(value),
        _ => Err(
            "accepted an integer ≥ 4 (particles across the characteristic length); fix: e.g. \
             --resolution 20"
                .to_string(),
        ),
    }
}

/// The exit code of a written run: 0 completed, 1 failed, 4 completed with a check outside
/// its bound, 130 interrupted.
pub fn exit_code(result: &RunResult) -> ExitCode {
    match result.summary.outcome {
        RunOutcome::Completed if result.summary.checks.iter().any(|c| c.failed()) => {
            ExitCode::from(crate::EXIT_CHECK_FAILED)
        }
        RunOutcome::Completed => ExitCode::SUCCESS,
        RunOutcome::Interrupted { .. } => ExitCode::from(crate::EXIT_INTERRUPTED),
        RunOutcome::Failed { .. } => ExitCode::from(crate::EXIT_RUN_FAILED),
    }
}

/// Prints the pre-run summary, the outcome and the checks.
pub fn print_result(result: &RunResult, spec: &RunSpec) {
    let summary = &result.summary;
    outln!("{}", summary.pre_run_summary);
    outln!("scheme: {}", summary.scheme_description);
    outln!(
        "{} steps to t = {:.6} s in {:.3} s wall ({:.3e} particle-steps/s)",
        summary.steps,
        summary.simulated_time,
        summary.wall_seconds,
        summary.particle_steps_per_second
    );
    match summary.outcome.failure() {
        None => outln!("outcome: completed"),
        Some(reason) => outln!("outcome: {reason}"),
    }
    for check in &summary.checks {
        let gate = check.gate.as_ref().map_or_else(String::new, |gate| {
            format!(
                ": {} ({} {:.3e} {} {:.3e})",
                if gate.passed { "pass" } else { "FAIL" },
                gate.norm,
                gate.value,
                if gate.passed { "≤" } else { ">" },
                gate.at_most
            )
        });
        outln!(
            "  {} at t = {}: relative L2 {:.3e}, relative L∞ {:.3e}{gate}",
            check.name,
            check.time,
            check.relative_l2,
            check.relative_linf
        );
    }
    for (name, value) in summary.scalars.iter() {
        outln!("  {name} = {value:.6}");
    }
    outln!("wrote {}", spec.out.display());
}
