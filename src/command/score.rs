//! `sph score <case> --profile FILE [--format csv | lammps-chunk] [--time T]`: scores another
//! solver's velocity profile against the case's analytic reference with sph-verify's norms.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, ValueEnum};
use sph_verify::external::{read_csv_profile, read_lammps_chunk, score_profile};
use sph_verify::table::{Cell, Table};

use crate::atomic_write::write_atomic;
use crate::built_in_case::{BuiltInCase, CaseSetup};
use crate::overrides::Override;
use crate::usage_error::UsageError;

/// Profile file formats.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
pub enum ProfileFormat {
    /// `coordinate,value` rows after a header (needs --time).
    Csv,
    /// LAMMPS `fix ave/chunk` 1D bins (the first value column is scored).
    LammpsChunk,
}

/// Arguments of `sph score`.
#[derive(Debug, Args)]
pub struct ScoreArgs {
    /// A channel case: couette, poiseuille (2D or 3D).
    pub case: String,
    /// The profile file.
    #[arg(long)]
    pub profile: PathBuf,
    /// Its format.
    #[arg(long, value_enum, default_value = "lammps-chunk")]
    pub format: ProfileFormat,
    /// The time the profile is at (csv), or the block to score (lammps-chunk; default: every
    /// block after t = 0), s.
    #[arg(long)]
    pub time: Option<f64>,
    /// LAMMPS time step, s (default: the deck's 0.0225 / round(0.0225 / (0.15 Δx²/ν)) with
    /// Δx = width / number of chunks).
    #[arg(long)]
    pub time_step: Option<f64>,
    /// Case parameter overrides (case.<field>=…), e.g. a different lid speed.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Also write the scores as CSV here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Scores and prints a markdown table.
pub fn execute(args: ScoreArgs) -> Result<ExitCode> {
    let overrides = args
        .sets
        .iter()
        .map(|text| Override::parse(text))
        .collect::<Result<Vec<_>, _>>()?;
    let case = BuiltInCase::named(&args.case)?.with_overrides(&overrides)?;
    let CaseSetup::Channel { flow, .. } = &case.setup else {
        return Err(UsageError::new(
            "case",
            &args.case,
            "a channel case with a velocity profile reference (couette, poiseuille, …-3d)",
            "score channel profiles; the drainage head is a time series, not a profile",
        )
        .into());
    };
    let reference = flow.reference();
    let text = std::fs::read_to_string(&args.profile).map_err(|error| {
        UsageError::new(
            "--profile",
            args.profile.display(),
            "a readable file",
            format!("check the path ({error})"),
        )
    })?;
    let mut scores: Vec<(f64, usize, sph_verify::norms::ErrorNorms)> = Vec::new();
    match args.format {
        ProfileFormat::Csv => {
            let Some(time) = args.time else {
                return Err(UsageError::new(
                    "--time",
                    "(missing)",
                    "the time of the CSV profile in s",
                    "add --time T",
                )
                .into());
            };
            let points = read_csv_profile(&text).map_err(|error| {
                UsageError::message(format!("{}: {error}", args.profile.display()))
            })?;
            let norms = score_profile(&points, reference.as_ref(), time)
                .map_err(|error| UsageError::message(format!("scoring: {error}")))?;
            scores.push((time, points.len(), norms));
        }
        ProfileFormat::LammpsChunk => {
            let blocks = read_lammps_chunk(&text).map_err(|error| {
                UsageError::message(format!("{}: {error}", args.profile.display()))
            })?;
            for block in &blocks {
                let chunks = block.coordinates.len().max(1);
                let spacing = flow.width / chunks as f64;
                let time_step = args.time_step.unwrap_or_else(|| {
                    let per_output = (0.0225
                        / (0.15 * spacing * spacing / flow.kinematic_viscosity))
                        .round()
                        .max(1.0);
                    0.0225 / per_output
                });
                let time = block.timestep as f64 * time_step;
                let wanted = match args.time {
                    Some(wanted) => (time - wanted).abs() <= 0.5 * time_step,
                    None => block.timestep > 0,
                };
                if !wanted {
                    continue;
                }
                let points = block.profile(0);
                if let Ok(norms) = score_profile(&points, reference.as_ref(), time) {
                    scores.push((time, points.len(), norms));
                }
            }
            if scores.is_empty() {
                return Err(UsageError::new(
                    "--time",
                    args.time
                        .map_or("(every block)".to_string(), |t| t.to_string()),
                    "a time that matches a block (timestep × time step)",
                    "check --time and --time-step",
                )
                .into());
            }
        }
    }
    let mut table = Table::new(
        format!(
            "{} scored against the {} reference",
            args.profile.display(),
            args.case
        ),
        &["t [s]", "points", "relative L2", "relative L∞", "L2", "L∞"],
    );
    for (time, points, norms) in &scores {
        table.push_row(vec![
            Cell::Float(*time),
            Cell::from(*points),
            Cell::Float(norms.relative_l2),
            Cell::Float(norms.relative_linf),
            Cell::Float(norms.l2),
            Cell::Float(norms.linf),
        ]);
    }
    print!("{}", table.to_markdown());
    if let Some(out) = &args.out {
        write_atomic(out, table.to_csv())?;
    }
    Ok(ExitCode::SUCCESS)
}
