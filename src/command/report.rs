//! `sph report [--quick | --full] [--out reports/]`: runs every case's study and writes
//! `report.md` with its SVGs and CSVs; `--collect DIR` builds the same report from run
//! folders made elsewhere (`sph study --plan` under Slurm or GNU parallel).

use std::path::PathBuf;
use std::process::ExitCode;
use std::time::Instant;

use crate::usage_error::UsageError;
use anyhow::Result;
use clap::Args;

use crate::atomic_write::write_atomic;
use crate::machine_info::{self, MachineInfo};
use crate::overrides::Override;
use crate::run_folder::{RunResult, find_run_folders};
use crate::study::case_section::{file_label, write_case_section};
use crate::study::lammps_cross_check::cross_check_table;
use crate::study::study_plan::{StudyPlan, Variation};

/// Arguments of `sph report`.
#[derive(Debug, Args)]
pub struct ReportArgs {
    /// A tiny configuration (seconds): channels at 10 and 20, a short tank run.
    #[arg(long, conflicts_with = "full")]
    pub quick: bool,
    /// Finer resolutions: channels to 160, tank to 168 (hours).
    #[arg(long)]
    pub full: bool,
    /// Report folder.
    #[arg(long, default_value = "reports")]
    pub out: PathBuf,
    /// Build the report from the run folders under DIR instead of running.
    #[arg(long, value_name = "DIR")]
    pub collect: Option<PathBuf>,
    /// Runs at once on local threads (results do not depend on it; wall times do).
    #[arg(long, default_value_t = 1, value_parser = clap::builder::RangedU64ValueParser::<usize>::new().range(1..))]
    pub jobs: usize,
    /// No progress lines.
    #[arg(long)]
    pub quiet: bool,
}

/// Which size of report.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ReportSize {
    /// Seconds, for tests.
    Quick,
    /// The default: about 15 minutes on 2 cores.
    Default,
    /// Finer resolutions.
    Full,
}

impl ReportSize {
    /// Name for the report's header.
    pub fn name(self) -> &'static str {
        match self {
            ReportSize::Quick => "quick",
            ReportSize::Default => "default",
            ReportSize::Full => "full",
        }
    }
}

/// The study of one case in a report: resolutions, schemes and overrides.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseStudyConfig {
    /// Registry name.
    pub case: String,
    /// Resolutions.
    pub resolutions: Vec<usize>,
    /// Scheme presets; `None`: the scene's own scheme.
    pub schemes: Vec<Option<String>>,
    /// Overrides for every run.
    pub overrides: Vec<Override>,
    /// Keys varied over values (a stability map), empty for a convergence study.
    pub variations: Vec<Variation>,
    /// The section's name and folder when it is not the case's own (a second study of the
    /// same scene).
    pub title: Option<String>,
}

fn config(
    case: &str,
    resolutions: &[usize],
    schemes: &[&str],
    overrides: &[(&str, &str)],
) -> CaseStudyConfig {
    CaseStudyConfig {
        case: case.to_string(),
        resolutions: resolutions.to_vec(),
        schemes: schemes.iter().map(|name| Some(name.to_string())).collect(),
        overrides: overrides
            .iter()
            .map(|(key, value)| Override {
                key: key.to_string(),
                value: value.to_string(),
            })
            .collect(),
        variations: Vec::new(),
        title: None,
    }
}

/// The studies of a report of `size`: the channel scenes under the scheme presets, and the
/// other shipped scenes with their own scheme.
pub fn report_configuration(size: ReportSize) -> Vec<CaseStudyConfig> {
    let all = ["lammps", "adami", "adami-wendland-c2", "adami-growing"];
    let fixed = ["lammps", "adami"];
    // The channel scenes under the scheme presets, in 2D and as 3D slabs.
    let mut studies = Vec::new();
    for (plane, slab) in [("couette", "couette-3d"), ("poiseuille", "poiseuille-3d")] {
        match size {
            ReportSize::Quick => studies.push(config(plane, &[10, 20], &fixed, &[])),
            ReportSize::Default => studies.extend([
                config(plane, &[10, 20, 40], &all, &[]),
                config(slab, &[10], &fixed, &[]),
            ]),
            ReportSize::Full => studies.extend([
                config(plane, &[10, 20, 40, 80, 160], &all, &[]),
                config(slab, &[10, 20], &all, &[]),
            ]),
        }
    }
    studies.push(match size {
        ReportSize::Quick => config("tank-drainage", &[21], &["adami"], &[("end_time", "0.05")]),
        ReportSize::Default => config("tank-drainage", &[21, 42], &fixed, &[]),
        ReportSize::Full => config("tank-drainage", &[21, 42, 84, 168], &fixed, &[]),
    });
    // The other shipped scenes, with their own scheme.
    let scene = |name: &str, resolutions: &[usize]| CaseStudyConfig {
        case: name.to_string(),
        resolutions: resolutions.to_vec(),
        schemes: vec![None],
        overrides: Vec::new(),
        variations: Vec::new(),
        title: None,
    };
    if size != ReportSize::Quick {
        studies.push(driving_forces(match size {
            ReportSize::Full => &[20, 40, 80],
            _ => &[20, 40],
        }));
        studies.extend(time_step_sweeps());
    }
    match size {
        ReportSize::Quick => {}
        ReportSize::Default => studies.extend([
            scene("still-water", &[15, 30]),
            scene("dam-break", &[20, 40]),
            scene("heat-conduction", &[40, 80, 160]),
            scene("taylor-green", &[25, 50]),
            plain_vortex(&[25, 50]),
            scene("sod-shock-tube", &[100, 200, 400]),
            scene("lid-driven-cavity", &[20, 40]),
            scene("long-poiseuille", &[10, 20]),
            scene("long-poiseuille-transport-velocity", &[10, 20]),
        ]),
        ReportSize::Full => studies.extend([
            scene("still-water", &[15, 30, 60]),
            scene("dam-break", &[20, 40]),
            scene("heat-conduction", &[40, 80, 160, 320]),
            scene("taylor-green", &[25, 50, 100]),
            plain_vortex(&[25, 50, 100]),
            scene("sod-shock-tube", &[100, 200, 400, 800]),
            scene("lid-driven-cavity", &[20, 40, 80]),
            scene("long-poiseuille", &[10, 20, 40]),
            scene("long-poiseuille-transport-velocity", &[10, 20, 40]),
        ]),
    }
    studies
}

/// The Taylor–Green vortex with plain WCSPH (δ = 0): what breaks without density diffusion.
fn plain_vortex(resolutions: &[usize]) -> CaseStudyConfig {
    CaseStudyConfig {
        schemes: vec![None],
        title: Some("taylor-green-plain".to_string()),
        ..config(
            "taylor-green",
            resolutions,
            &[],
            &[
                ("scheme.density_diffusion.delta", "0"),
                ("scheme.name", "wendland-c2-2-plain"),
            ],
        )
    }
}

/// The paper's Poiseuille findings (its Table 1 drives the channel at several forces): the
/// Poiseuille scene at four body forces spanning 20× at fixed ν, with fixed wall particles
/// (`lammps`) and Adami walls, for the walls table (slip, layering, flow rate).
fn driving_forces(resolutions: &[usize]) -> CaseStudyConfig {
    CaseStudyConfig {
        variations: vec![Variation {
            key: "physics.body_force".into(),
            values: ["[2e-4, 0.0]", "[5e-4, 0.0]", "[1e-3, 0.0]", "[4e-3, 0.0]"]
                .map(str::to_string)
                .to_vec(),
        }],
        title: Some("poiseuille-driving-forces".to_string()),
        ..config("poiseuille", resolutions, &["lammps", "adami"], &[])
    }
}

/// The time-step sweep: on three scenes whose step different limits set — the Morris channel
/// (viscous, to 0.5 L²/ν), the Re = 100 channel (acoustic, to 0.01 L²/ν) and the dam break
/// (acoustic and force, to T = t √(2g/a) = 1) — every integrator at multiples of the default
/// step factors from 0.25 to 8, at 10 across. A channel run holds while its profile stays
/// within 50 % relative L2 of the start-up series.
pub fn time_step_sweeps() -> Vec<CaseStudyConfig> {
    let variations = vec![
        Variation {
            key: "scheme.integrator".into(),
            values: ["kick-drift-kick", "predictor-corrector", "lammps-verlet"]
                .map(str::to_string)
                .to_vec(),
        },
        Variation {
            key: "scheme.time_step.scale".into(),
            values: ["0.25", "0.5", "1", "2", "2.5", "3", "4", "6", "8"]
                .map(str::to_string)
                .to_vec(),
        },
    ];
    let bound = (
        "output.profile.bound",
        "{ norm = \"relative-l2\", at_most = 0.5 }",
    );
    [
        (
            "poiseuille",
            "time-step-sweep-viscous",
            vec![
                ("end_time", "0.5"),
                ("output.profile.times", "[0.5]"),
                bound,
            ],
        ),
        (
            "long-poiseuille",
            "time-step-sweep-acoustic",
            vec![
                ("end_time", "0.01"),
                ("output.profile.times", "[0.01]"),
                bound,
            ],
        ),
        (
            "dam-break",
            "time-step-sweep-dam-break",
            vec![("end_time", "0.08627")],
        ),
    ]
    .into_iter()
    .map(|(scene, title, overrides)| CaseStudyConfig {
        schemes: vec![None],
        variations: variations.clone(),
        title: Some(title.to_string()),
        ..config(scene, &[10], &[], &overrides)
    })
    .collect()
}

/// Runs (or collects) and writes the report.
pub fn execute(args: ReportArgs) -> Result<ExitCode> {
    let started = Instant::now();
    // The commit the runs are made with: read before they write their outputs (which may be
    // tracked files), and those outputs never count as changes.
    let commit = machine_info::commit(Some(&args.out));
    let size = if args.quick {
        ReportSize::Quick
    } else if args.full {
        ReportSize::Full
    } else {
        ReportSize::Default
    };
    let (groups, how) = match &args.collect {
        Some(folder) => (
            collect(folder)?,
            format!("`sph report --collect` from `{}`", folder.display()),
        ),
        None => (
            run_studies(size, &args)?,
            format!(
                "`sph report{}`",
                match size {
                    ReportSize::Quick => " --quick",
                    ReportSize::Default => "",
                    ReportSize::Full => " --full",
                }
            ),
        ),
    };
    let how = if args.collect.is_some() {
        how
    } else {
        format!("{how} (the {} configuration)", size.name())
    };
    // A collected report's own time is only the reading: its runs' time loops are the cost.
    let seconds = args
        .collect
        .is_none()
        .then(|| started.elapsed().as_secs_f64());
    let path = write_report(&groups, &args.out, &how, seconds, commit)?;
    forget_earlier_folders(&args.out, &groups)?;
    outln!(
        "wrote {} in {:.0} s",
        path.display(),
        started.elapsed().as_secs_f64()
    );
    Ok(ExitCode::SUCCESS)
}

/// The file in a report folder that lists the case folders the report wrote.
const FOLDERS_FILE: &str = ".sph-report-folders";

/// Removes the case folders an earlier report in `out` wrote (listed in its
/// [`FOLDERS_FILE`]) that this one did not, so that a report folder holds one report; then
/// lists this one's. Folders the tool did not list are never touched.
fn forget_earlier_folders(out: &std::path::Path, groups: &[CaseGroup]) -> Result<()> {
    let list = out.join(FOLDERS_FILE);
    let current: Vec<&str> = groups.iter().map(|group| group.folder.as_str()).collect();
    if let Ok(text) = std::fs::read_to_string(&list) {
        for folder in text.lines().map(str::trim).filter(|line| !line.is_empty()) {
            // Only a plain name inside the report folder.
            let plain = !folder.contains(['/', '\\']) && folder != "." && folder != "..";
            let path = out.join(folder);
            if plain && !current.contains(&folder) && path.is_dir() {
                std::fs::remove_dir_all(&path).map_err(|error| {
                    anyhow::anyhow!("removing the earlier report's {}: {error}", path.display())
                })?;
            }
        }
    }
    let mut text = current.join("\n");
    text.push('\n');
    write_atomic(&list, text)?;
    Ok(())
}

/// Runs every study of the configuration; the runs of each case go to `out/<case>/runs/`.
fn run_studies(size: ReportSize, args: &ReportArgs) -> Result<Vec<CaseGroup>> {
    let configuration = report_configuration(size);
    let plans = configuration
        .iter()
        .map(|study| {
            StudyPlan::new(
                &study.case,
                study.resolutions.clone(),
                &study.schemes,
                &[],
                study.overrides.clone(),
                &args.out.join(study.title.as_ref().unwrap_or(&study.case)),
            )?
            .with_variations(study.variations.clone())
        })
        .collect::<Result<Vec<_>, _>>()?;
    for plan in &plans {
        for spec in plan.runs() {
            spec.check()?;
        }
    }
    let mut groups = Vec::new();
    for (plan, study) in plans.iter().zip(&configuration) {
        let results = plan.execute(args.jobs, args.quiet)?;
        let case = study.title.clone().unwrap_or_else(|| {
            results
                .first()
                .map_or(plan.target.clone(), |run| run.summary.case.clone())
        });
        groups.push(CaseGroup {
            case,
            folder: study.title.clone().unwrap_or_else(|| plan.target.clone()),
            runs: results,
        });
    }
    Ok(groups)
}

/// The runs of one case and the report subfolder their files go to.
#[derive(Debug, Clone, PartialEq)]
pub struct CaseGroup {
    /// Case name as the runs report it.
    pub case: String,
    /// Subfolder of the report for its SVGs and CSVs.
    pub folder: String,
    /// Its runs.
    pub runs: Vec<RunResult>,
}

/// Reads every run folder under `folder`, grouped by case (in order of first appearance).
pub fn collect(folder: &std::path::Path) -> Result<Vec<CaseGroup>> {
    let refuse = |what: String| {
        UsageError::new(
            "--collect",
            folder.display(),
            "a folder holding run folders (each with the summary.json `sph run` wrote)",
            what,
        )
    };
    if !folder.is_dir() {
        return Err(refuse("give an existing folder, e.g. a study's --out".to_string()).into());
    }
    let mut groups: Vec<CaseGroup> = Vec::new();
    let folders = find_run_folders(folder).map_err(|error| refuse(format!("{error:#}")))?;
    for run_folder in folders {
        let run = RunResult::read(&run_folder).map_err(|error| {
            refuse(format!(
                "{error:#}; remove or rerun {} (`--force`)",
                run_folder.display()
            ))
        })?;
        match groups
            .iter_mut()
            .find(|group| group.case == run.summary.case)
        {
            Some(group) => group.runs.push(run),
            None => groups.push(CaseGroup {
                case: run.summary.case.clone(),
                folder: file_label(&run.summary.case),
                runs: vec![run],
            }),
        }
    }
    if groups.is_empty() {
        return Err(refuse("it holds no run folder with a summary.json".to_string()).into());
    }
    Ok(groups)
}

/// Writes `out/report.md` and each case's files under `out/<case>/`; `commit` is the one the
/// runs were made with (`machine_info::commit`, read before they ran).
pub fn write_report(
    groups: &[CaseGroup],
    out: &std::path::Path,
    how: &str,
    seconds: Option<f64>,
    commit: String,
) -> Result<PathBuf> {
    let machine = MachineInfo::current(commit);
    let total_runs: usize = groups.iter().map(|group| group.runs.len()).sum();
    let run_seconds: f64 = groups
        .iter()
        .flat_map(|group| group.runs.iter().map(|run| run.summary.wall_seconds))
        .sum();
    let mut text = String::from("# SPH validation report\n\n");
    let all = seconds.map_or(String::new(), |seconds| format!(", {seconds:.0} s in all"));
    text.push_str(&format!(
        "Generated by {how}: {total_runs} runs, {run_seconds:.0} s in their time loops{all}.\n\n"
    ));
    text.push_str(&machine.to_markdown());
    text.push_str(
        "\nEach case lists its parameters and pre-run summaries, the profiles against the \
         analytic reference, the error at every sample time, the convergence of the headline \
         error along each refinement path (fixed h/Δx, and h/Δx growing with resolution) with \
         observed orders, Richardson estimate and GCI, and speed against error (Pareto front; \
         failed runs are listed, not dropped). Numbers are at 3 significant digits; the CSV \
         files beside each section hold full precision.\n\n",
    );
    text.push_str("## Contents\n\n");
    let titles = section_titles(groups);
    for title in &titles {
        text.push_str(&format!("- [{title}](#{})\n", heading_anchor(title)));
    }
    // The LAMMPS cross-check only beside a run of the LAMMPS scheme on a 2D channel.
    let cross_check =
        crate::study::lammps_cross_check::applies(groups.iter().flat_map(|group| &group.runs));
    if cross_check {
        text.push_str("- [LAMMPS cross-check](#lammps-cross-check)\n");
    }
    text.push_str("- [Leaderboard](#leaderboard)\n");
    text.push('\n');
    for (group, title) in groups.iter().zip(&titles) {
        let section = write_case_section(
            title,
            &group.runs,
            &out.join(&group.folder),
            &format!("{}/", group.folder),
            "##",
        )?;
        text.push_str(&section);
    }
    if cross_check {
        text.push_str("## LAMMPS cross-check\n\n");
        text.push_str(
            "LAMMPS SPH (`sph/taitwater/morris`, Lucy kernel, 4 fixed wall layers, N = 40) \
             profiles from `sph-verify/tests/fixtures/lammps/`, scored with sph-verify against \
             the Morris et al. (1997) series, beside our run of the LAMMPS scheme on the same Δx \
             bins.\n\n",
        );
        let all_runs: Vec<RunResult> = groups
            .iter()
            .flat_map(|group| group.runs.iter().cloned())
            .collect();
        let table = cross_check_table(&all_runs);
        write_atomic(&out.join("lammps-cross-check.csv"), table.to_csv())?;
        text.push_str(&crate::study::case_section::demote(&table.to_markdown()));
        text.push('\n');
    }
    // Every scheme on every case, also as its own page and CSV (to sort).
    let board = crate::study::leaderboard::leaderboard(groups);
    write_atomic(&out.join("leaderboard.csv"), board.to_csv())?;
    let intro = format!(
        "One row per scheme and case of this report (`leaderboard.csv` to sort): the headline \
         error at the finest resolution that completed (the `error of` column says what it \
         measures; errors of different cases are not comparable), the least-squares observed \
         order over the resolutions, the wall time to 1 % and 0.1 % (log-interpolated between \
         runs; — where no run reached it), the largest time-step factor up to which every run \
         of a time-step sweep held (per integrator), and the runs that failed. Generated by \
         {how}.\n\n"
    );
    write_atomic(
        &out.join("leaderboard.md"),
        format!(
            "# Leaderboard\n\n{intro}{}",
            crate::study::case_section::demote(&board.to_markdown())
        ),
    )?;
    text.push_str("## Leaderboard\n\n");
    text.push_str(&intro);
    text.push_str(&crate::study::case_section::demote(&board.to_markdown()));
    text.push('\n');
    let path = out.join("report.md");
    write_atomic(&path, text)?;
    Ok(path)
}

/// Each group's section title: its case, or its report folder when another group reports the
/// same case (two studies of one scene), so that no two sections and no two contents lines
/// share a name.
fn section_titles(groups: &[CaseGroup]) -> Vec<String> {
    let shared = |case: &str| groups.iter().filter(|group| group.case == case).count() > 1;
    let mut titles: Vec<String> = Vec::with_capacity(groups.len());
    for group in groups {
        let base = if shared(&group.case) && group.folder != group.case {
            group.folder.clone()
        } else {
            group.case.clone()
        };
        let mut title = base.clone();
        let mut copy = 1;
        while titles.contains(&title) {
            copy += 1;
            title = format!("{base} ({copy})");
        }
        titles.push(title);
    }
    titles
}

/// The anchor a markdown renderer (GitHub's) gives the heading `title`: lower case, spaces as
/// hyphens, punctuation other than `-` and `_` dropped.
fn heading_anchor(title: &str) -> String {
    title
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn group(case: &str, folder: &str) -> CaseGroup {
        CaseGroup {
            case: case.to_string(),
            folder: folder.to_string(),
            runs: Vec::new(),
        }
    }

    #[test]
    fn two_studies_of_one_case_get_sections_of_different_names() {
        let groups = [
            group("couette-2d", "couette"),
            group("taylor-green", "taylor-green"),
            group("taylor-green", "taylor-green-plain"),
            group("taylor-green", "taylor-green-plain"),
        ];
        assert_eq!(
            section_titles(&groups),
            [
                "couette-2d",
                "taylor-green",
                "taylor-green-plain",
                "taylor-green-plain (2)"
            ]
        );
    }

    #[test]
    fn a_heading_anchor_is_what_a_markdown_renderer_links_to() {
        assert_eq!(heading_anchor("LAMMPS cross-check"), "lammps-cross-check");
        assert_eq!(heading_anchor("couette-2d"), "couette-2d");
        assert_eq!(
            heading_anchor("taylor-green-plain (2)"),
            "taylor-green-plain-2"
        );
    }
}
