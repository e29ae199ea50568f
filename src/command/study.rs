//! `sph study <case | scene.toml>`: every scheme at every resolution, then convergence tables
//! (per refinement path), speed against error and plots in the study folder; `--plan` prints
//! one self-contained `sph run` command per run instead.

use std::path::PathBuf;
use std::process::ExitCode;

use anyhow::Result;
use clap::Args;

use crate::atomic_write::write_atomic;
use crate::overrides::Override;
use crate::run_spec::shell_quote;
use crate::scheme_preset::parse_refinement;
use crate::study::case_section::write_case_section;
use crate::study::study_plan::{StudyPlan, Variation, parse_resolutions};

/// Arguments of `sph study`.
#[derive(Debug, Args)]
pub struct StudyArgs {
    /// A shipped scene (`sph list`) or a scene file.
    pub target: String,
    /// Resolutions, comma-separated.
    #[arg(long, default_value = "10,20,40")]
    pub resolutions: String,
    /// Refinement paths, comma-separated: fixed-ratio, growing-ratio (default: each scheme's
    /// own).
    #[arg(long)]
    pub refinement: Option<String>,
    /// Scheme presets, comma-separated, e.g. lammps,adami,adami-wendland-c2,adami-growing
    /// (default: the scene's own scheme).
    #[arg(long)]
    pub schemes: Option<String>,
    /// Override a parameter in every run (as `sph run --set`).
    #[arg(long = "set", value_name = "KEY=VALUE")]
    pub sets: Vec<String>,
    /// Vary a key over values (repeatable: every combination runs, the last key fastest),
    /// e.g. --vary scheme.time_step.scale=0.5,1,2,4; the study adds a stability table: how
    /// each run ended and the largest value of the last key up to which every run held.
    #[arg(long = "vary", value_name = "KEY=V1,V2,…")]
    pub vary: Vec<String>,
    /// Study folder.
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// Print one `sph run` command per run (for Slurm arrays / GNU parallel) and exit.
    #[arg(long)]
    pub plan: bool,
    /// Runs at once on local threads (results do not depend on it; wall times do).
    #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub jobs: usize,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// Builds the plan from the arguments.
pub fn plan_from(args: &StudyArgs) -> Result<StudyPlan> {
    let resolutions = parse_resolutions(&args.resolutions)?;
    let refinements = match &args.refinement {
        Some(text) => text
            .split(',')
            .map(|part| parse_refinement(part.trim()))
            .collect::<Result<Vec<_>, _>>()?,
        None => Vec::new(),
    };
    // A scene runs its own scheme unless presets are named.
    let presets: Vec<Option<String>> = match args.schemes.as_deref() {
        None => vec![None],
        Some(schemes) => schemes
            .split(',')
            .map(|part| Some(part.trim().to_string()))
            .collect(),
    };
    let overrides = args
        .sets
        .iter()
        .map(|text| Override::parse(text))
        .collect::<Result<Vec<_>, _>>()?;
    let stem = std::path::Path::new(&args.target)
        .file_stem()
        .map(|stem| stem.to_string_lossy().into_owned())
        .unwrap_or_else(|| args.target.clone());
    let out = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("studies").join(stem));
    let variations = args
        .vary
        .iter()
        .map(|text| Variation::parse(text))
        .collect::<Result<Vec<_>, _>>()?;
    Ok(StudyPlan::new(
        &args.target,
        resolutions,
        &presets,
        &refinements,
        overrides,
        &out,
    )?
    .with_variations(variations)?)
}

/// Runs the study, or prints its plan.
pub fn execute(args: StudyArgs) -> Result<ExitCode> {
    let plan = plan_from(&args)?;
    if args.plan {
        for spec in plan.runs() {
            spec.check()?;
        }
        // Each line runs from any folder: this binary and every path absolute.
        let program = std::env::current_exe()
            .map_err(|error| anyhow::anyhow!("finding the sph binary's path: {error}"))?;
        for spec in plan.runs() {
            // The plan is the product: a reader that has gone (`| head`) ends it quietly,
            // any other failure to write it is an error.
            match crate::standard_output::try_line(format_args!(
                "{}",
                spec.command_line_from_anywhere(&program)
            )) {
                Ok(()) => {}
                Err(error) if error.kind() == std::io::ErrorKind::BrokenPipe => {
                    return Ok(ExitCode::SUCCESS);
                }
                Err(error) => {
                    return Err(anyhow::anyhow!(
                        "writing the plan to standard output: {error}"
                    ));
                }
            }
        }
        let out = std::path::absolute(&plan.out).unwrap_or_else(|_| plan.out.clone());
        eprintln!(
            "then: {} report --collect {} --out {}",
            shell_quote(&program.display().to_string()),
            shell_quote(&out.display().to_string()),
            shell_quote(&out.join("report").display().to_string())
        );
        return Ok(ExitCode::SUCCESS);
    }
    let results = plan.execute(args.jobs, args.quiet)?;
    let case = results
        .first()
        .map(|run| run.summary.case.clone())
        .unwrap_or_else(|| args.target.clone());
    let mut text = format!(
        "# Study of {case}\n\nResolutions {:?}; runs in `runs/`. Rebuild with `sph report \
         --collect {}`.\n\n",
        plan.resolutions,
        plan.out.display()
    );
    text.push_str(&write_case_section(&case, &results, &plan.out, "", "##")?);
    let path = plan.out.join("study.md");
    write_atomic(&path, text)?;
    outln!("wrote {}", path.display());
    Ok(ExitCode::SUCCESS)
}
