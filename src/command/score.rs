//! `sph score <scene> --profile FILE [--format csv | lammps-chunk] [--time T]`: scores another
//! solver's velocity profile against a channel scene's analytic reference (its
//! `output.profile.reference`) with sph-verify's norms.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::{Args, ValueEnum};
use sph_verify::external::{read_csv_profile, read_lammps_chunk, score_profile};
use sph_verify::table::{Cell, Table};

use crate::atomic_write::write_atomic;
use crate::overrides::Override;
use crate::run_spec::RunSpec;
use crate::scene::scene_file::ReferenceSpec;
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
    /// A channel scene (couette, poiseuille, their -3d slabs, or a scene file whose profile
    /// reference is a channel series).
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
    /// LAMMPS time step, s (default: the deck's T / round(T / (0.15 Δx²/ν)) with T the scene's
    /// first profile time and Δx = width / number of chunks).
    #[arg(long)]
    pub time_step: Option<f64>,
    /// Scene overrides (as `sph run --set`), e.g.
    /// output.profile.reference.lid_speed=0.01.
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Also write the scores as CSV here.
    #[arg(long)]
    pub out: Option<PathBuf>,
}

/// Refuses a profile with no point, a value or coordinate that is not finite, or a
/// coordinate outside the channel (a profile in other units or of another case).
fn check_points(
    file: &std::path::Path,
    points: &[(f64, f64)],
    width: f64,
) -> Result<(), UsageError> {
    let refuse = |what: String, fix: &str| {
        UsageError::new(
            "--profile",
            file.display(),
            format!("a profile of finite coordinates in [0, {width}] m and finite velocities"),
            format!("{what}; {fix}"),
        )
    };
    if points.is_empty() {
        return Err(refuse("it holds no point".to_string(), "check the file"));
    }
    for (index, &(coordinate, value)) in points.iter().enumerate() {
        if !(coordinate.is_finite() && value.is_finite()) {
            return Err(refuse(
                format!("point {} is ({coordinate}, {value})", index + 1),
                "remove or fix the non-finite rows",
            ));
        }
        let margin = 1e-9 * width;
        if coordinate < -margin || coordinate > width + margin {
            return Err(refuse(
                format!("point {} lies at {coordinate} m", index + 1),
                "give coordinates in m across the channel (or set output.profile.reference.width)",
            ));
        }
    }
    Ok(())
}

/// Refuses an `--out` that is a folder, or a run's own file in a run folder.
fn check_score_out(out: &std::path::Path) -> Result<(), UsageError> {
    let in_run_folder = out
        .parent()
        .is_some_and(|folder| folder.join(crate::run_folder_claim::LOCK_FILE).exists());
    let name = out
        .file_name()
        .map(|name| name.to_string_lossy().into_owned());
    let run_file = name
        .as_deref()
        .is_some_and(|name| matches!(name, "summary.json" | "profiles.csv" | "checkpoint.json"));
    if out.is_dir() || (in_run_folder && run_file) {
        return Err(UsageError::new(
            "--out",
            out.display(),
            "a CSV file path that is not a folder nor a run's own file",
            "give a new file name, e.g. --out scores.csv",
        ));
    }
    Ok(())
}

/// Scores and prints a markdown table.
pub fn execute(args: ScoreArgs) -> Result<ExitCode> {
    let overrides = args
        .sets
        .iter()
        .map(|text| Override::parse(text))
        .collect::<Result<Vec<_>, _>>()?;
    let scene = crate::scene::SceneRun::prepare(&RunSpec {
        target: args.case.clone(),
        resolution: None,
        scheme_key: None,
        overrides,
        variant: Vec::new(),
        out: PathBuf::new(),
    })?
    .scene;
    let profile = scene.output.profile.as_ref();
    let (reference_spec, width, kinematic_viscosity) =
        match profile.and_then(|profile| profile.reference.as_ref()) {
            Some(
                spec @ (ReferenceSpec::CouetteStartup {
                    width,
                    kinematic_viscosity,
                    ..
                }
                | ReferenceSpec::PoiseuilleStartup {
                    width,
                    kinematic_viscosity,
                    ..
                }),
            ) => (spec, *width, *kinematic_viscosity),
            _ => {
                return Err(UsageError::new(
                    "case",
                    &args.case,
                    "a scene whose output.profile.reference is a channel series (couette, \
                     poiseuille, …-3d)",
                    "score channel profiles; other flows are scored by their own scene runs",
                )
                .into());
            }
        };
    let interval = scene.output_interval();
    for (flag, value) in [("--time", args.time), ("--time-step", args.time_step)] {
        if let Some(value) = value
            && !(value.is_finite() && value > 0.0)
        {
            return Err(UsageError::new(
                flag,
                value,
                "a time in s > 0",
                "give simulated seconds, e.g. 0.1125",
            )
            .into());
        }
    }
    if let Some(out) = &args.out {
        check_score_out(out)?;
    }
    let Some(reference) = crate::scene::observation::reference(reference_spec) else {
        return Err(anyhow::anyhow!("{}: no reference profile", args.case));
    };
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
            check_points(&args.profile, &points, width)?;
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
                let spacing = width / chunks as f64;
                let time_step = args.time_step.unwrap_or_else(|| {
                    sph_cases::Scheme::viscous_fraction_step(
                        sph_cases::Scheme::LAMMPS_STEP_FRACTION,
                        interval,
                        spacing,
                        kinematic_viscosity,
                    )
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
                check_points(&args.profile, &points, width)?;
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
    outln!("{}", table.to_markdown().trim_end());
    if let Some(out) = &args.out {
        write_atomic(out, table.to_csv())?;
    }
    Ok(ExitCode::SUCCESS)
}
