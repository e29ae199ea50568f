//! Where a scheme breaks: the runs of a varied study (`sph study … --vary KEY=V1,V2,…`) by
//! their variant — how each ended — and, per scheme, resolution and the other keys' values,
//! the largest value of the last varied key up to which every run held.
//!
//! A run holds when it completed and no check of its scene failed its bound: a run that ends
//! at its end time with the profile far from the reference has not held.

use sph_verify::table::{Cell, Table};

use super::study_plan::short_key;
use crate::run_folder::RunResult;
use crate::run_summary::RunOutcome;

/// Whether `run` held: completed, and every bounded check passed.
pub fn held(run: &RunResult) -> bool {
    run.summary.outcome == RunOutcome::Completed
        && !run.summary.checks.iter().any(|check| check.failed())
}

/// How `run` ended, in a few words.
fn ending(run: &RunResult) -> String {
    let summary = &run.summary;
    match summary.outcome.failure() {
        Some(reason) => reason,
        None if held(run) => "held".to_string(),
        None => {
            let failed: Vec<String> = summary
                .checks
                .iter()
                .filter(|check| check.failed())
                .map(|check| format!("{} at t = {}", check.name, check.time))
                .collect();
            format!("completed; bound failed: {}", failed.join(", "))
        }
    }
}

/// The base scheme name of a varied run (its name without the variant label).
fn base_name(run: &RunResult) -> String {
    let name = &run.summary.scheme.name;
    let label = super::study_plan::variant_label(&run.summary.variant);
    name.strip_suffix(&format!(" {label}"))
        .unwrap_or(name)
        .to_string()
}

/// The keys the runs were varied over, in order (from the first varied run).
fn keys(runs: &[RunResult]) -> Vec<String> {
    runs.iter()
        .find(|run| !run.summary.variant.is_empty())
        .map(|run| {
            run.summary
                .variant
                .iter()
                .map(|(key, _)| key.clone())
                .collect()
        })
        .unwrap_or_default()
}

/// The two stability tables of `runs` (in plan order), `None` when no run was varied.
pub fn stability_tables(case: &str, runs: &[RunResult]) -> Option<(Table, Table)> {
    let keys = keys(runs);
    let (last, others) = keys.split_last()?;
    let mut columns = vec!["scheme".to_string()];
    columns.extend(keys.iter().map(|key| short_key(key).to_string()));
    columns.extend(
        ["N", "ending", "t reached [s]", "steps", "headline error"]
            .iter()
            .map(|c| c.to_string()),
    );
    let columns: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut every = Table::new(format!("Stability of {case}: every run"), &columns);
    for run in runs {
        let summary = &run.summary;
        let mut row = vec![Cell::Text(base_name(run))];
        row.extend(keys.iter().map(|key| {
            summary
                .variant
                .iter()
                .find(|(k, _)| k == key)
                .map_or(Cell::Missing, |(_, value)| {
                    Cell::Text(value.trim_matches('"').to_string())
                })
        }));
        row.extend([
            Cell::from(summary.resolution),
            Cell::Text(ending(run)),
            Cell::Float(summary.simulated_time),
            Cell::Integer(summary.steps as i64),
            Cell::optional_float(summary.headline_error()),
        ]);
        every.push_row(row);
    }

    // Per scheme, N and the other keys' values: the values of the last key in the order given,
    // and the largest one before the first that did not hold.
    let mut columns = vec!["scheme".to_string()];
    columns.extend(others.iter().map(|key| short_key(key).to_string()));
    columns.extend([
        "N".to_string(),
        format!("largest {} that held", short_key(last)),
        format!("first {} that did not", short_key(last)),
    ]);
    let columns: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut largest = Table::new(
        format!(
            "Stability of {case}: the largest {} up to which every run held",
            short_key(last)
        ),
        &columns,
    );
    for limit in limits(runs) {
        let held_up_to = match (&limit.held_up_to, limit.first_not.is_some()) {
            (Some(value), _) => Cell::Text(value.clone()),
            (None, true) => Cell::Text("none".to_string()),
            (None, false) => Cell::Missing,
        };
        let first_not = match limit.first_not {
            Some(value) => Cell::Text(value),
            None => Cell::Text("— (every value held)".to_string()),
        };
        let mut row = vec![Cell::Text(limit.scheme)];
        row.extend(limit.others.into_iter().map(Cell::Text));
        row.extend([Cell::from(limit.resolution), held_up_to, first_not]);
        largest.push_row(row);
    }
    Some((every, largest))
}

/// Where one scheme at one resolution and one set of the other keys' values stopped holding
/// along the last varied key.
#[derive(Debug, Clone, PartialEq)]
pub struct Limit {
    /// The case the runs are of.
    pub case: String,
    /// The base scheme name.
    pub scheme: String,
    /// The other keys' values (quotes removed), in order.
    pub others: Vec<String>,
    /// N.
    pub resolution: usize,
    /// The last key's value before the first run that did not hold (`None`: the first did not).
    pub held_up_to: Option<String>,
    /// The first value that did not hold (`None`: every one held).
    pub first_not: Option<String>,
}

/// The [`Limit`]s of a varied study's `runs` (in plan order: the last key's values in the
/// order given); none when no run was varied.
pub fn limits(runs: &[RunResult]) -> Vec<Limit> {
    let keys = keys(runs);
    let Some((_, others)) = keys.split_last() else {
        return Vec::new();
    };
    let unquoted = |value: &String| value.trim_matches('"').to_string();
    let group_of = |run: &RunResult| {
        let others: Vec<String> = run.summary.variant
            [..others.len().min(run.summary.variant.len())]
            .iter()
            .map(|(_, value)| unquoted(value))
            .collect();
        (base_name(run), others, run.summary.resolution)
    };
    let mut groups: Vec<(String, Vec<String>, usize)> = Vec::new();
    for run in runs {
        let group = group_of(run);
        if !groups.contains(&group) {
            groups.push(group);
        }
    }
    groups
        .into_iter()
        .map(|group| {
            let members: Vec<&RunResult> =
                runs.iter().filter(|run| group_of(run) == group).collect();
            let value = |run: &RunResult| {
                run.summary
                    .variant
                    .last()
                    .map_or(String::new(), |(_, value)| unquoted(value))
            };
            let first_failure = members.iter().position(|run| !held(run));
            let held_up_to = match first_failure {
                Some(0) => None,
                Some(k) => Some(value(members[k - 1])),
                None => members.last().map(|run| value(run)),
            };
            let (scheme, others, resolution) = group;
            Limit {
                case: members[0].summary.case.clone(),
                scheme,
                others,
                resolution,
                held_up_to,
                first_not: first_failure.map(|k| value(members[k])),
            }
        })
        .collect()
}
