//! `sph report --quick` on a tiny configuration writes the report with its sections, plots
//! and tables; `sph study --plan` run command by command and `sph report --collect` rebuild
//! the same tables.

use std::path::Path;
use std::process::Command;

fn sph(arguments: &[&str]) -> (i32, String, String) {
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args(arguments)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("sph runs");
    (
        output.status.code().unwrap_or(-1),
        String::from_utf8_lossy(&output.stdout).into_owned(),
        String::from_utf8_lossy(&output.stderr).into_owned(),
    )
}

fn path(path: &Path) -> &str {
    path.to_str().expect("utf-8 path")
}

/// Runs each line of a `--plan` in a shell, as written, from a folder that is neither the
/// repository nor the study's: each line names the binary and its paths absolutely.
fn run_plan(commands: &[&str]) {
    let elsewhere = tempfile::tempdir().expect("temp dir");
    for line in commands {
        assert!(line.starts_with(env!("CARGO_BIN_EXE_sph")), "{line}");
        let status = Command::new("sh")
            .arg("-c")
            .arg(line.to_string() + " --quiet")
            .current_dir(elsewhere.path())
            .status()
            .expect("sh");
        assert!(status.success(), "{line}");
    }
}

#[test]
fn quick_report_writes_every_section_plot_and_table() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("reports");
    let (code, _, stderr) = sph(&[
        "report",
        "--quick",
        "--quiet",
        "--jobs",
        "2",
        "--out",
        path(&out),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let report = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    for heading in [
        "# SPH validation report",
        "## couette-2d",
        "## poiseuille-2d",
        "## tank-drainage",
        "### Set-up",
        "### Profiles against the reference",
        "### Convergence",
        "### Speed against error",
        "## LAMMPS cross-check",
        "Observed order, Richardson estimate and GCI",
        "Wall time to reach 1 % and 0.1 % error",
        "Discharge coefficient",
        "- machine:",
        "- commit:",
        "- date:",
    ] {
        assert!(report.contains(heading), "report.md lacks `{heading}`");
    }
    for file in [
        "couette/profiles-adami-quintic.svg",
        "couette/convergence.svg",
        "couette/work-precision.svg",
        "couette/convergence.csv",
        "couette/convergence-summary.csv",
        "couette/work-precision.csv",
        "couette/runs/adami-n10/summary.json",
        "couette/runs/lammps-n20/profiles.csv",
        "tank-drainage/drainage-adami-quintic.svg",
        "poiseuille/density-adami-quintic.svg",
        "tank-drainage/discharge.csv",
        "lammps-cross-check.csv",
    ] {
        assert!(out.join(file).is_file(), "missing {file}");
    }
    // Every image the report links exists.
    for link in report.split("](").skip(1) {
        let target = link.split(')').next().expect("link");
        if target.ends_with(".svg") {
            assert!(out.join(target).is_file(), "broken link {target}");
        }
    }
    // The leaderboard: a row per scheme of each case, its order the convergence summary's.
    assert!(
        report.contains("## Leaderboard"),
        "report.md lacks the leaderboard"
    );
    assert!(
        out.join("leaderboard.md").is_file(),
        "missing leaderboard.md"
    );
    let read = |file: &Path| -> Vec<csv::StringRecord> {
        csv::Reader::from_path(file)
            .unwrap_or_else(|error| panic!("{}: {error}", file.display()))
            .records()
            .map(|record| record.expect("a row"))
            .collect()
    };
    let board = read(&out.join("leaderboard.csv"));
    let summary = read(&out.join("couette/convergence-summary.csv"));
    assert!(!summary.is_empty());
    for row in &summary {
        let scheme = &row[0];
        let entry = board
            .iter()
            .find(|entry| &entry[0] == "couette-2d" && &entry[1] == scheme)
            .unwrap_or_else(|| panic!("no leaderboard row for couette-2d {scheme}"));
        assert_eq!(&entry[3], "20", "{scheme}: the finest N");
        assert_eq!(&entry[6], &row[3], "{scheme}: the observed order");
        assert_eq!(&entry[10], "none", "{scheme}: failed runs");
    }
}

#[test]
fn a_planned_study_run_command_by_command_collects_into_the_same_tables() {
    let folder = tempfile::tempdir().expect("temp dir");
    let planned = folder.path().join("planned");
    let (code, plan, stderr) = sph(&[
        "study",
        "couette",
        "--resolutions",
        "10,20",
        "--schemes",
        "adami",
        "--refinement",
        "fixed-ratio,growing-ratio",
        "--plan",
        "--out",
        path(&planned),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let commands: Vec<&str> = plan.lines().collect();
    assert_eq!(commands.len(), 4, "{plan}");
    assert!(!planned.exists(), "--plan runs nothing");
    run_plan(&commands);
    let collected = folder.path().join("collected");
    let (code, _, stderr) = sph(&[
        "report",
        "--collect",
        path(&planned),
        "--out",
        path(&collected),
    ]);
    assert_eq!(code, 0, "{stderr}");
    // The same study in-process, on two threads.
    let direct = folder.path().join("direct");
    let (code, _, stderr) = sph(&[
        "study",
        "couette",
        "--resolutions",
        "10,20",
        "--schemes",
        "adami",
        "--refinement",
        "fixed-ratio,growing-ratio",
        "--jobs",
        "2",
        "--quiet",
        "--out",
        path(&direct),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let errors = |file: &Path| -> Vec<String> {
        // scheme, refinement, resolution, spacing, h/dx, h, error (not the wall times).
        std::fs::read_to_string(file)
            .expect("csv")
            .lines()
            .map(|line| line.split(',').take(7).collect::<Vec<_>>().join(","))
            .collect::<std::collections::BTreeSet<_>>()
            .into_iter()
            .collect()
    };
    let from_plan = errors(&collected.join("couette-2d/convergence.csv"));
    assert_eq!(from_plan, errors(&direct.join("convergence.csv")));
    assert_eq!(from_plan.len(), 5, "header and four runs: {from_plan:?}");
    assert!(from_plan.iter().any(|line| line.contains("growing-ratio")));
    let study = std::fs::read_to_string(direct.join("study.md")).expect("study.md");
    assert!(study.contains("h/Δx growing with resolution"), "{study}");
}

#[test]
fn a_collected_report_of_two_resolutions_says_what_it_cannot_estimate_plots_its_time_series_and_leaves_out_lammps()
 {
    // A two-resolution study of the Couette scene under its own (Adami) scheme, collected.
    let folder = tempfile::tempdir().expect("temp dir");
    let study = folder.path().join("study");
    let (code, _, stderr) = sph(&[
        "study",
        "couette",
        "--resolutions",
        "10,12",
        "--set",
        "end_time=0.05",
        "--set",
        "output.profile.times=[0.05]",
        "--set",
        "output.series={ every = 0.01 }",
        "--quiet",
        "--out",
        path(&study),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let out = folder.path().join("report");
    let (code, _, stderr) = sph(&["report", "--collect", path(&study), "--out", path(&out)]);
    assert_eq!(code, 0, "{stderr}");
    let report = std::fs::read_to_string(out.join("report.md")).expect("report.md");
    assert!(
        report.contains("Generated by `sph report --collect` from"),
        "{report}"
    );
    assert!(
        !report.contains("in all."),
        "a collected report has no time of its own"
    );
    assert!(
        report.contains("needs 3 runs"),
        "Richardson and GCI need three"
    );
    assert!(
        !report.contains("LAMMPS cross-check") && !out.join("lammps-cross-check.csv").exists(),
        "no LAMMPS-scheme channel run, no cross-check"
    );
    // The runs record a time series: the section plots it.
    assert!(report.contains("### Time series"), "{report}");
    for plot in [
        "timeseries-kinetic-energy.svg",
        "timeseries-density-deviation.svg",
    ] {
        let svg = std::fs::read_to_string(out.join("couette-2d").join(plot)).expect(plot);
        assert!(
            svg.contains("kinetic energy") || svg.contains("ρ/ρ0"),
            "{plot}"
        );
    }
}

#[test]
fn a_report_removes_the_case_folders_of_the_earlier_report_it_replaces_and_nothing_else() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("reports");
    let (code, _, stderr) = sph(&["report", "--quick", "--out", path(&out)]);
    assert_eq!(code, 0, "{stderr}");
    // A case folder the earlier report listed but this one will not write, and a user's own.
    std::fs::create_dir_all(out.join("retired-case/runs")).expect("mkdir");
    std::fs::create_dir_all(out.join("notes")).expect("mkdir");
    let list = out.join(".sph-report-folders");
    let mut text = std::fs::read_to_string(&list).expect("the folder list");
    assert!(text.contains("couette"), "{text}");
    text.push_str("retired-case\n../escape\n");
    std::fs::write(&list, text).expect("write");
    let (code, _, stderr) = sph(&["report", "--quick", "--out", path(&out)]);
    assert_eq!(code, 0, "{stderr}");
    assert!(!out.join("retired-case").exists());
    assert!(out.join("notes").exists() && out.join("couette").exists());
    assert!(folder.path().exists());
}

#[test]
fn a_planned_varied_study_carries_its_variant_and_collects_with_its_stability_section() {
    let folder = tempfile::tempdir().expect("temp dir");
    let planned = folder.path().join("planned");
    // The scene by its path relative to the repository: each line names it absolutely.
    let (code, plan, stderr) = sph(&[
        "study",
        "scenes/couette.toml",
        "--resolutions",
        "10",
        "--set",
        "end_time=0.045",
        "--set",
        "output.profile.times=[0.0225, 0.045]",
        "--vary",
        "scheme.time_step.scale=1,2",
        "--plan",
        "--out",
        path(&planned),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let commands: Vec<&str> = plan.lines().collect();
    assert_eq!(commands.len(), 2, "{plan}");
    assert!(
        commands[1].contains("--vary scheme.time_step.scale=2"),
        "{plan}"
    );
    run_plan(&commands);
    let summary: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(
            std::fs::read_dir(planned.join("runs"))
                .expect("runs")
                .filter_map(|entry| entry.ok())
                .map(|entry| entry.path().join("summary.json"))
                .find(|path| path.to_string_lossy().contains("scale-2"))
                .expect("the scale-2 run"),
        )
        .expect("summary"),
    )
    .expect("JSON");
    assert_eq!(
        summary["variant"],
        serde_json::json!([["scheme.time_step.scale", "2"]])
    );
    let collected = folder.path().join("collected");
    let (code, _, stderr) = sph(&[
        "report",
        "--collect",
        path(&planned),
        "--out",
        path(&collected),
    ]);
    assert_eq!(code, 0, "{stderr}");
    let report = std::fs::read_to_string(collected.join("report.md")).expect("report.md");
    assert!(
        report.contains("the largest scale up to which every run held"),
        "{report}"
    );
}
