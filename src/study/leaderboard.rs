//! Every scheme on every case of a report in one table: the headline error at the finest
//! resolution that completed and what it measures, the observed order, the wall time to 1 %
//! and 0.1 %, the largest time-step factor that held, and the failures — as CSV to sort and
//! as markdown to read.

use sph_verify::table::{Cell, Table};
use sph_verify::work_precision::time_to_reach;

use super::convergence_tables::by_scheme;
use super::stability::limits;
use super::work_precision_tables::{TARGET_ERRORS, records};
use crate::command::report::CaseGroup;
use crate::run_folder::RunResult;

/// The time-step key the stability column reads.
const TIME_STEP_KEY: &str = "scheme.time_step.scale";

/// The leaderboard of `groups`: a row per case and scheme of the runs that were not varied (a
/// time-step sweep's runs feed the stability column of the rows of their case and scheme).
pub fn leaderboard(groups: &[CaseGroup]) -> Table {
    let mut table = Table::new(
        "Leaderboard: every scheme on every case",
        &[
            "case",
            "scheme",
            "runs",
            "finest N",
            "headline error",
            "error of",
            "observed order",
            "wall s to 1 %",
            "wall s to 0.1 %",
            "largest dt factor that held",
            "failed runs",
        ],
    );
    // The time-step factors that held, per (case, base scheme): "value (other values)".
    let mut stability: Vec<(String, String, String)> = Vec::new();
    for group in groups {
        let swept: Vec<RunResult> = group
            .runs
            .iter()
            .filter(|run| {
                run.summary
                    .variant
                    .last()
                    .is_some_and(|(key, _)| key == TIME_STEP_KEY)
            })
            .cloned()
            .collect();
        for limit in limits(&swept) {
            let held = limit.held_up_to.clone().unwrap_or_else(|| "none".into());
            let text = if limit.others.is_empty() {
                format!("{held} (N = {})", limit.resolution)
            } else {
                format!(
                    "{held} ({}, N = {})",
                    limit.others.join(", "),
                    limit.resolution
                )
            };
            stability.push((limit.case, limit.scheme, text));
        }
    }
    for group in groups {
        let plain: Vec<RunResult> = group
            .runs
            .iter()
            .filter(|run| run.summary.variant.is_empty())
            .cloned()
            .collect();
        let Some(first) = plain.first() else {
            continue;
        };
        let case = first.summary.case.clone();
        let all_records = records(&plain);
        for scheme in by_scheme(&plain) {
            let finest = scheme
                .runs
                .iter()
                .rev()
                .find(|run| run.summary.headline_error().is_some());
            let failed: Vec<String> = scheme
                .runs
                .iter()
                .filter_map(|run| {
                    run.summary
                        .outcome
                        .failure()
                        .map(|reason| format!("N = {}: {reason}", run.summary.resolution))
                })
                .collect();
            let order = scheme
                .analysis()
                .map(|analysis| analysis.least_squares_order);
            let stable: Vec<&str> = stability
                .iter()
                .filter(|(c, s, _)| *c == case && *s == scheme.scheme)
                .map(|(_, _, text)| text.as_str())
                .collect();
            let mut row = vec![
                Cell::Text(case.clone()),
                Cell::Text(scheme.scheme.clone()),
                Cell::from(scheme.runs.len()),
                finest.map_or(Cell::Missing, |run| Cell::from(run.summary.resolution)),
                Cell::optional_float(finest.and_then(|run| run.summary.headline_error())),
                finest.map_or(Cell::Missing, |run| {
                    Cell::Text(run.summary.headline_description())
                }),
                Cell::optional_float(order),
            ];
            for target in TARGET_ERRORS {
                row.push(Cell::optional_float(time_to_reach(
                    &all_records,
                    &scheme.scheme,
                    target,
                )));
            }
            row.push(if stable.is_empty() {
                Cell::Missing
            } else {
                Cell::Text(stable.join("; "))
            });
            row.push(if failed.is_empty() {
                Cell::Text("none".into())
            } else {
                Cell::Text(failed.join("; "))
            });
            table.push_row(row);
        }
    }
    table
}
