//! One case's part of a study or report: parameters, pre-run summaries, profiles against the
//! reference, convergence per refinement path, speed against error and (tank) the discharge
//! coefficient — markdown text plus its SVG and CSV files.

use std::path::Path;

use anyhow::Result;
use sph_verify::table::{Cell, Table};

use super::convergence_tables::{by_scheme, errors_by_time_table, summary_table};
use super::plots::{
    channel_density_svg, channel_profile_svg, convergence_svg, drainage_svg, time_series_svg,
    work_precision_svg,
};
use super::work_precision_tables::{
    failed_runs_markdown, records, time_to_reach_table, work_precision_table,
};
use crate::atomic_write::write_atomic;
use crate::run_folder::RunResult;

/// Writes the case's SVG and CSV files into `folder` and returns its markdown; links in the
/// markdown are `link_prefix` + file name (so a report one level up can point into it).
pub fn write_case_section(
    case: &str,
    runs: &[RunResult],
    folder: &Path,
    link_prefix: &str,
    heading: &str,
) -> Result<String> {
    let mut text = format!("{heading} {case}\n\n");
    if runs.is_empty() {
        text.push_str("No runs.\n\n");
        return Ok(text);
    }
    let sub = format!("{heading}#");
    let groups = by_scheme(runs);
    let file = |name: &str| folder.join(name);
    let link = |name: &str| format!("{link_prefix}{name}");

    // Parameters and schemes.
    text.push_str(&format!("{sub} Set-up\n\n"));
    if let Some(parameters) = parameters_table(&runs[0].summary.parameters) {
        text.push_str(&demote(&parameters.to_markdown()));
        text.push('\n');
    }
    let mut schemes = Table::new("Schemes", &["scheme", "refinement", "description"]);
    for group in &groups {
        let summary = &group.runs[0].summary;
        schemes.push_row(vec![
            Cell::Text(group.scheme.clone()),
            Cell::Text(summary.refinement.clone()),
            Cell::Text(summary.scheme_description.clone()),
        ]);
    }
    text.push_str(&demote(&schemes.to_markdown()));
    text.push('\n');
    text.push_str(&format!(
        "Headline error: {}.\n\n",
        runs[0].summary.headline_description()
    ));
    text.push_str("Pre-run summaries:\n\n```text\n");
    for run in runs {
        text.push_str(&format!(
            "[{} N = {}] {}\n",
            run.summary.scheme.name, run.summary.resolution, run.summary.pre_run_summary
        ));
    }
    text.push_str("```\n\n");

    // Profiles against the reference, at the finest run of each scheme that produced them.
    text.push_str(&format!("{sub} Profiles against the reference\n\n"));
    let mut any_profile = false;
    for group in &groups {
        let Some(run) = group.runs.iter().rev().find(|run| !run.profiles.is_empty()) else {
            continue;
        };
        let label = file_label(&group.scheme);
        let title = format!("{case}: {} N = {}", group.scheme, run.summary.resolution);
        let (name, svg) = if let Some(svg) = drainage_svg(run, &format!("{title}, head")) {
            (format!("drainage-{label}.svg"), svg)
        } else if let Some(svg) = channel_profile_svg(run, &title) {
            (format!("profiles-{label}.svg"), svg)
        } else {
            continue;
        };
        write_atomic(&file(&name), svg)?;
        text.push_str(&format!("![{title}]({})\n\n", link(&name)));
        any_profile = true;
        // A channel with walls measured: its density across it (the layering), per scheme.
        let density_title = format!("{title}, density across the channel");
        if let Some(svg) = channel_density_svg(run, &density_title) {
            let name = format!("density-{label}.svg");
            write_atomic(&file(&name), svg)?;
            text.push_str(&format!("![{density_title}]({})\n\n", link(&name)));
        }
    }
    if !any_profile {
        text.push_str("No profiles were recorded.\n\n");
    }
    if let Some(table) = errors_by_time_table(runs, "Error at each sample time") {
        write_atomic(&file("errors-by-time.csv"), table.to_csv())?;
        text.push_str(&demote(&table.to_markdown()));
        text.push('\n');
    }
    if let Some(table) = discharge_table(runs) {
        write_atomic(&file("discharge.csv"), table.to_csv())?;
        text.push_str(&demote(&table.to_markdown()));
        text.push_str(
            "\nCd: one coefficient fitted to the head from the start down to two hole heights; \
             by thirds: the slope of √head against time over each third of those heads (the \
             coefficient falls with the jet Reynolds number, so one coefficient leaves a \
             residual that no refinement removes). Coarser: the same scheme's next coarser run \
             (the head gap at the common sample times, over the initial head). Stuck: \
             particles in the tank more than 2 Δx above their column's level at the end. Wall \
             film: particles within 4 Δx of a side wall above the pool; Jeffreys film: the \
             draining film a no-slip wall keeps there, √(ν z/(g t)) thick, in particles' worth \
             of its cross-section.\n",
        );
        text.push('\n');
    }
    if let Some(table) = walls_table(runs) {
        write_atomic(&file("walls.csv"), table.to_csv())?;
        text.push_str(&demote(&table.to_markdown()));
        text.push_str(
            "\nSlip: how far past each wall the least-squares parabola through the particles \
             reaches zero, in Δx (positive: the fluid slips). Layering: the largest departure \
             from the bulk's of the particles per Δx bin, and of the mean SPH density, in the \
             three rows next to each wall. Flow rate: the binned profile's over the \
             reference's. dp/dx: the pressure gradient the body force stands for, −ρ0 F.\n\n",
        );
    }

    // The time series of the finest run of each scheme that recorded one.
    let series_runs: Vec<(String, &RunResult)> = groups
        .iter()
        .filter_map(|group| {
            let run = group
                .runs
                .iter()
                .rev()
                .find(|run| run.timeseries.is_some())?;
            Some((
                format!("{} N = {}", group.scheme, run.summary.resolution),
                *run,
            ))
        })
        .collect();
    if !series_runs.is_empty() {
        text.push_str(&format!(
            "{sub} Time series

"
        ));
        let energy_unit = if runs[0].summary.dimension == 2 {
            "J/m"
        } else {
            "J"
        };
        for (column, name, what, y_title) in [
            (
                "kinetic_energy",
                "timeseries-kinetic-energy.svg",
                "kinetic energy",
                format!("kinetic energy [{energy_unit}]"),
            ),
            (
                "max_density_deviation",
                "timeseries-density-deviation.svg",
                "largest density deviation",
                "largest |ρ/ρ0 − 1|".to_string(),
            ),
        ] {
            let title = format!("{case}: {what}");
            if let Some(svg) = time_series_svg(&series_runs, column, &title, &y_title) {
                write_atomic(&file(name), svg)?;
                text.push_str(&format!("![{title}]({})\n\n", link(name)));
            }
        }
    }

    // Convergence per refinement path (its tables only where a scheme ran at two
    // resolutions or more; the CSV files always).
    let single = groups.iter().all(|group| group.runs.len() < 2);
    text.push_str(&format!("{sub} Convergence\n\n"));
    if single {
        text.push_str(
            "Every scheme ran at one resolution: no observed order (it needs two resolutions, \
             a Richardson estimate three).\n\n",
        );
    }
    let mut combined = Table::new(
        "Convergence",
        &[
            "scheme",
            "refinement",
            "resolution",
            "spacing",
            "h/dx",
            "smoothing_length",
            "error",
            "observed_order",
            "status",
        ],
    );
    for group in &groups {
        let table = group.table();
        let refinement = group.runs[0].summary.refinement.clone();
        for row in &table.rows {
            let mut combined_row = vec![
                Cell::Text(group.scheme.clone()),
                Cell::Text(refinement.clone()),
            ];
            combined_row.extend(row.iter().cloned());
            combined.push_row(combined_row);
        }
        if !single {
            text.push_str(&demote(&table.to_markdown()));
            text.push('\n');
        }
    }
    write_atomic(&file("convergence.csv"), combined.to_csv())?;
    let summary = summary_table(&groups, "Observed order, Richardson estimate and GCI");
    write_atomic(&file("convergence-summary.csv"), summary.to_csv())?;
    if !single {
        text.push_str(&demote(&summary.to_markdown()));
        text.push_str(
            "\nRichardson error: the error extrapolated to zero spacing (≈ 0 for a consistent \
             scheme; a clear non-zero value is an error floor). GCI: Roache's grid convergence \
             index of the finest run.\n\n",
        );
    }
    let (error_axis, error_time) = error_axis_title(&runs[0].summary);
    if let Some(svg) = convergence_svg(
        &groups,
        &format!("{case}: error{error_time} against Δx"),
        &error_axis,
    )
    .filter(|_| !single)
    {
        write_atomic(&file("convergence.svg"), svg)?;
        text.push_str(&format!(
            "![{case} convergence]({})\n\n",
            link("convergence.svg")
        ));
    }

    // Speed against error.
    text.push_str(&format!("{sub} Speed against error\n\n"));
    let records = records(runs);
    let table = work_precision_table(&records, &format!("Work precision ({case})"));
    write_atomic(&file("work-precision.csv"), table.to_csv())?;
    text.push_str(&demote(&table.to_markdown()));
    text.push('\n');
    let reach = time_to_reach_table(&records, "Wall time to reach 1 % and 0.1 % error");
    text.push_str(&demote(&reach.to_markdown()));
    text.push('\n');
    if let Some(svg) = work_precision_svg(
        &records,
        &format!("{case}: error{error_time} against wall time"),
        &error_axis,
    ) {
        write_atomic(&file("work-precision.svg"), svg)?;
        text.push_str(&format!(
            "![{case} work precision]({})\n\n",
            link("work-precision.svg")
        ));
    }
    if let Some(gates) = gates_table(runs) {
        text.push_str(&format!("{sub} Gates\n\n"));
        write_atomic(&file("gates.csv"), gates.to_csv())?;
        text.push_str(&demote(&gates.to_markdown()));
        text.push('\n');
    }
    if let Some((every, largest)) = super::stability::stability_tables(case, runs) {
        text.push_str(&format!(
            "{sub} Stability

"
        ));
        text.push_str(
            "A run held when it completed and every bounded check passed; the varied values \
             are taken in the order the study lists them.\n\n",
        );
        write_atomic(&file("stability.csv"), every.to_csv())?;
        write_atomic(&file("stability-limits.csv"), largest.to_csv())?;
        text.push_str(&demote(&largest.to_markdown()));
        text.push('\n');
        text.push_str(&demote(&every.to_markdown()));
        text.push('\n');
    }
    let failed = failed_runs_markdown(runs);
    if failed.is_empty() {
        text.push_str("Every run completed.\n\n");
    } else {
        text.push_str("Failed runs (kept in the tables, marked on the plot):\n\n");
        text.push_str(&failed);
        text.push('\n');
    }
    Ok(text)
}

/// A table's markdown with its `### title` turned into a level-4 heading, so tables sit
/// under the section headings.
pub fn demote(markdown: &str) -> String {
    match markdown.strip_prefix("### ") {
        Some(rest) => format!("#### {rest}"),
        None => markdown.to_string(),
    }
}

/// A file-name-safe version of a scheme name.
pub fn file_label(name: &str) -> String {
    name.chars()
        .map(|c| {
            if c.is_ascii_alphanumeric() || c == '-' {
                c
            } else {
                '_'
            }
        })
        .collect()
}

/// The parameters object as a two-column table (nested keys dotted).
fn parameters_table(parameters: &serde_json::Value) -> Option<Table> {
    let serde_json::Value::Object(_) = parameters else {
        return None;
    };
    let mut keys = Vec::new();
    crate::overrides::leaf_keys(parameters, "", &mut keys);
    let mut table = Table::new("Parameters (SI units)", &["parameter", "value"]);
    for key in keys {
        let value = crate::overrides::value_at(parameters, &key);
        // An array of tables is shown by its elements' rows (`fluid[0].lower`, …).
        if let Some(serde_json::Value::Array(items)) = value
            && items.iter().any(serde_json::Value::is_object)
        {
            continue;
        }
        let cell = match value {
            Some(serde_json::Value::Number(number)) => match number.as_i64() {
                Some(integer) => Cell::Integer(integer),
                None => number.as_f64().map_or(Cell::Missing, Cell::Float),
            },
            Some(serde_json::Value::String(text)) => Cell::Text(text.clone()),
            Some(serde_json::Value::Bool(flag)) => Cell::Flag(*flag),
            Some(serde_json::Value::Array(items)) => Cell::Text(
                items
                    .iter()
                    .map(|item| item.to_string())
                    .collect::<Vec<_>>()
                    .join(", "),
            ),
            _ => Cell::Missing,
        };
        table.push_row(vec![Cell::Text(key), cell]);
    }
    Some(table)
}

/// Every bounded check of every run (the scene's `bound`): the norm, its value, the bound
/// and whether it held; `None` when no run has one.
fn gates_table(runs: &[RunResult]) -> Option<Table> {
    let mut table = Table::new(
        "Bounded checks",
        &[
            "scheme",
            "resolution",
            "check",
            "t [s]",
            "norm",
            "value",
            "at most",
            "result",
        ],
    );
    for run in runs {
        let summary = &run.summary;
        for check in &summary.checks {
            let Some(gate) = &check.gate else {
                continue;
            };
            table.push_row(vec![
                Cell::Text(summary.scheme.name.clone()),
                Cell::from(summary.resolution),
                Cell::Text(check.name.clone()),
                Cell::Float(check.time),
                Cell::Text(gate.norm.clone()),
                Cell::Float(gate.value),
                Cell::Float(gate.at_most),
                Cell::Text(if gate.passed { "pass" } else { "FAIL" }.to_string()),
            ]);
        }
    }
    (!table.rows.is_empty()).then_some(table)
}

/// The wall analysis of a channel's runs (`output.profile.walls`) at their last sample.
fn walls_table(runs: &[RunResult]) -> Option<Table> {
    if !runs.iter().any(|run| {
        run.summary
            .scalar("slip_length_lower_over_spacing")
            .is_some()
    }) {
        return None;
    }
    let mut table = Table::new(
        "Walls: slip, layering and flow rate at the last sample",
        &[
            "scheme",
            "resolution",
            "F [m/s²]",
            "dp/dx [Pa/m]",
            "slip lower [Δx]",
            "slip upper [Δx]",
            "layering lower",
            "layering upper",
            "density layering lower",
            "density layering upper",
            "flow rate / reference",
        ],
    );
    for run in runs {
        let summary = &run.summary;
        let physics = &summary.parameters["physics"];
        let force = physics["body_force"][0].as_f64();
        let density = physics["density"].as_f64();
        let scalar = |name: &str| Cell::optional_float(summary.scalar(name));
        table.push_row(vec![
            Cell::Text(summary.scheme.name.clone()),
            Cell::from(summary.resolution),
            Cell::optional_float(force),
            Cell::optional_float(force.zip(density).map(|(force, density)| -density * force)),
            scalar("slip_length_lower_over_spacing"),
            scalar("slip_length_upper_over_spacing"),
            scalar("layering_lower"),
            scalar("layering_upper"),
            scalar("density_layering_lower"),
            scalar("density_layering_upper"),
            scalar("flow_rate_over_reference"),
        ]);
    }
    Some(table)
}

/// Discharge coefficient and fit residuals per run (tank drainage), `None` without any: the
/// one-coefficient fit, the coefficient over each third of the fitted heads (a coefficient
/// that changes with the head leaves a residual against the one-coefficient law that
/// refinement cannot remove), how far each run is from the next coarser run of its scheme
/// (what does fall with refinement when the scheme converges), and the particles left on the
/// walls against Jeffreys's draining film (in particles' worth of its cross-section).
fn discharge_table(runs: &[RunResult]) -> Option<Table> {
    if !runs
        .iter()
        .any(|run| run.summary.scalar("discharge_coefficient").is_some())
    {
        return None;
    }
    let mut table = Table::new(
        "Discharge coefficient (Torricelli fit)",
        &[
            "scheme",
            "resolution",
            "Cd",
            "Cd upper third",
            "Cd middle third",
            "Cd lower third",
            "RMS residual / head",
            "max residual / head",
            "Cd − coarser",
            "head gap to coarser (RMS / head)",
            "stuck particles",
            "wall film",
            "Jeffreys film",
            "reached t [s]",
            "status",
        ],
    );
    for run in runs {
        let summary = &run.summary;
        let scalar = |name: &str| Cell::optional_float(summary.scalar(name));
        let coarser = next_coarser(runs, run);
        let cd_change = coarser.and_then(|coarser| {
            Some(
                summary.scalar("discharge_coefficient")?
                    - coarser.summary.scalar("discharge_coefficient")?,
            )
        });
        table.push_row(vec![
            Cell::Text(summary.scheme.name.clone()),
            Cell::from(summary.resolution),
            scalar("discharge_coefficient"),
            scalar("discharge_coefficient_upper_third"),
            scalar("discharge_coefficient_middle_third"),
            scalar("discharge_coefficient_lower_third"),
            scalar("fit_rms_residual_over_initial_head"),
            scalar("fit_max_residual_over_initial_head"),
            Cell::optional_float(cd_change),
            Cell::optional_float(coarser.and_then(|coarser| head_gap(run, coarser))),
            scalar("stuck_particles"),
            scalar("wall_film_particles"),
            scalar("wall_film_jeffreys_particles"),
            Cell::Float(summary.simulated_time),
            Cell::Text(
                summary
                    .outcome
                    .failure()
                    .map_or("ok".to_string(), |reason| format!("failed: {reason}")),
            ),
        ]);
    }
    Some(table)
}

/// The run of `run`'s scheme at the finest resolution coarser than its own.
fn next_coarser<'a>(runs: &'a [RunResult], run: &RunResult) -> Option<&'a RunResult> {
    runs.iter()
        .filter(|other| {
            other.summary.scheme.name == run.summary.scheme.name
                && other.summary.resolution < run.summary.resolution
        })
        .max_by_key(|other| other.summary.resolution)
}

/// RMS difference of two drains' heads at their common sample times while the finer run's
/// head is at least two hole heights (the fit's window), over the initial head.
fn head_gap(fine: &RunResult, coarse: &RunResult) -> Option<f64> {
    let drainage = &fine.summary.parameters["output"]["drainage"];
    let hole = drainage["hole_height"].as_f64()?;
    let initial_head = drainage["water_height"].as_f64()? - 0.5 * hole;
    let coarse = coarse.series("head");
    let gaps: Vec<f64> = fine
        .series("head")
        .into_iter()
        .take_while(|&(_, head)| head >= 2.0 * hole)
        .filter_map(|(time, head)| {
            let (_, other) = coarse.iter().find(|(t, _)| *t == time)?;
            Some(head - other)
        })
        .collect();
    (!gaps.is_empty()).then(|| {
        (gaps.iter().map(|gap| gap * gap).sum::<f64>() / gaps.len() as f64).sqrt() / initial_head
    })
}

/// The headline error as a plot's y title (which norm of what, short enough for the axis) and
/// the time it is taken at, ` at t = … s` for the plot's title (empty when it has none).
fn error_axis_title(summary: &crate::run_summary::RunSummary) -> (String, String) {
    match summary.checks.first() {
        Some(_) => {
            let description = summary.headline_description().replace('`', "");
            match description.split_once(" at t = ") {
                Some((what, time)) => (what.to_string(), format!(" at t = {time}")),
                None => (description, String::new()),
            }
        }
        None => (
            "Torricelli fit RMS / initial head".to_string(),
            String::new(),
        ),
    }
}
