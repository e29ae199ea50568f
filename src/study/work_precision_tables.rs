//! Speed against error: one [`RunRecord`] per run, the work-precision table (Pareto front,
//! failed runs listed), and the wall time each scheme needs to reach 1 % and 0.1 %.

use sph_verify::table::{Cell, Table};
use sph_verify::work_precision::{RunRecord, time_to_reach, to_table};

use crate::run_folder::RunResult;

/// Target errors for the time-to-reach table.
pub const TARGET_ERRORS: [f64; 2] = [0.01, 0.001];

/// The record of each run, in the given order.
pub fn records(runs: &[RunResult]) -> Vec<RunRecord> {
    runs.iter()
        .map(|run| {
            let summary = &run.summary;
            RunRecord {
                scheme: summary.scheme.name.clone(),
                resolution: summary.resolution,
                particles: summary.particle_count(),
                steps: summary.steps,
                wall_seconds: summary.wall_seconds,
                error: summary.headline_error(),
                failure: summary.outcome.failure(),
            }
        })
        .collect()
}

/// The work-precision table, titled.
pub fn work_precision_table(records: &[RunRecord], title: &str) -> Table {
    let mut table = to_table(records);
    table.title = title.to_string();
    table
}

/// Wall seconds for each scheme to reach 1 % and 0.1 % (— where no run reaches it).
pub fn time_to_reach_table(records: &[RunRecord], title: &str) -> Table {
    let mut table = Table::new(
        title,
        &["scheme", "best error", "wall s to 1 %", "wall s to 0.1 %"],
    );
    let mut schemes: Vec<&str> = Vec::new();
    for record in records {
        if !schemes.contains(&record.scheme.as_str()) {
            schemes.push(&record.scheme);
        }
    }
    for scheme in schemes {
        let best = records
            .iter()
            .filter(|record| record.scheme == scheme)
            .filter_map(|record| record.point().map(|(_, error)| error))
            .fold(None, |best: Option<f64>, error| {
                Some(best.map_or(error, |best| best.min(error)))
            });
        let mut row = vec![Cell::Text(scheme.to_string()), Cell::optional_float(best)];
        for target in TARGET_ERRORS {
            row.push(Cell::optional_float(time_to_reach(records, scheme, target)));
        }
        table.push_row(row);
    }
    table
}

/// The failed runs with their reasons, as markdown bullet lines (empty when none failed).
pub fn failed_runs_markdown(runs: &[RunResult]) -> String {
    let mut text = String::new();
    for run in runs {
        if let Some(reason) = run.summary.outcome.failure() {
            text.push_str(&format!(
                "- {} N = {}: {reason}\n",
                run.summary.scheme.name, run.summary.resolution
            ));
        }
    }
    text
}
