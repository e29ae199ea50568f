//! Convergence tables of a study: per scheme (one refinement path each), the headline error
//! at every resolution with observed orders, and the summary (least-squares order,
//! Richardson-extrapolated error, GCI, classification).

use sph_verify::convergence::{ConvergenceAnalysis, ConvergenceRow, ConvergenceStudy};
use sph_verify::table::{Cell, Table};

use crate::run_folder::RunResult;
use crate::scheme_preset::refinement_of;

/// The runs of one scheme, coarse → fine.
#[derive(Debug, Clone)]
pub struct SchemeRuns<'a> {
    /// Scheme name.
    pub scheme: String,
    /// Its runs, by resolution.
    pub runs: Vec<&'a RunResult>,
}

/// Groups `runs` by scheme name (in order of first appearance), each sorted by resolution.
pub fn by_scheme(runs: &[RunResult]) -> Vec<SchemeRuns<'_>> {
    let mut groups: Vec<SchemeRuns<'_>> = Vec::new();
    for run in runs {
        let name = &run.summary.scheme.name;
        match groups.iter_mut().find(|group| &group.scheme == name) {
            Some(group) => group.runs.push(run),
            None => groups.push(SchemeRuns {
                scheme: name.clone(),
                runs: vec![run],
            }),
        }
    }
    for group in &mut groups {
        group.runs.sort_by_key(|run| run.summary.resolution);
    }
    groups
}

impl SchemeRuns<'_> {
    /// The convergence study of the completed runs' headline errors (spacing Δx).
    pub fn study(&self) -> Option<ConvergenceStudy> {
        let first = self.runs.first()?;
        let rows: Vec<ConvergenceRow> = self
            .runs
            .iter()
            .filter_map(|run| {
                let error = run.summary.headline_error()?;
                (error.is_finite() && error > 0.0).then_some(ConvergenceRow {
                    resolution: run.summary.resolution,
                    spacing: run.summary.spacing,
                    error,
                })
            })
            .collect();
        Some(ConvergenceStudy {
            refinement: refinement_of(&first.summary.scheme),
            rows,
        })
    }

    /// The analysis, when at least two runs completed.
    pub fn analysis(&self) -> Option<ConvergenceAnalysis> {
        self.study()?.analyse().ok()
    }

    /// Per-resolution table titled with the scheme and path (failed runs listed as such).
    pub fn table(&self) -> Table {
        let refinement = self
            .runs
            .first()
            .map(|run| refinement_of(&run.summary.scheme).name())
            .unwrap_or("");
        let title = match self.analysis() {
            Some(analysis) => format!(
                "Convergence of {} ({refinement}): least-squares order {}, {}",
                self.scheme,
                sph_verify::table::format_significant(analysis.least_squares_order),
                analysis.classification
            ),
            None => format!("Convergence of {} ({refinement})", self.scheme),
        };
        let mut table = Table::new(
            title,
            &[
                "resolution",
                "Δx [m]",
                "h/Δx",
                "h [m]",
                "error",
                "observed order",
                "status",
            ],
        );
        let mut previous: Option<(f64, f64)> = None;
        for run in &self.runs {
            let summary = &run.summary;
            let error = summary.headline_error();
            let order = match (previous, error) {
                (Some((spacing, coarse_error)), Some(error)) if error > 0.0 => {
                    Some(sph_verify::convergence::observed_order(
                        spacing,
                        coarse_error,
                        summary.spacing,
                        error,
                    ))
                }
                _ => None,
            };
            if let Some(error) = error.filter(|error| *error > 0.0) {
                previous = Some((summary.spacing, error));
            }
            table.push_row(vec![
                Cell::from(summary.resolution),
                Cell::Float(summary.spacing),
                Cell::Float(summary.smoothing_length / summary.spacing),
                Cell::Float(summary.smoothing_length),
                Cell::optional_float(error),
                Cell::optional_float(order),
                Cell::Text(
                    summary
                        .outcome
                        .failure()
                        .map_or("ok".to_string(), |reason| format!("failed: {reason}")),
                ),
            ]);
        }
        table
    }
}

/// One row per scheme: path, least-squares and finest pairwise order, Richardson, GCI.
pub fn summary_table(groups: &[SchemeRuns<'_>], title: &str) -> Table {
    let mut table = Table::new(
        title,
        &[
            "scheme",
            "refinement",
            "runs",
            "least-squares order",
            "finest pairwise order",
            "Richardson error",
            "GCI order",
            "GCI (finest)",
            "asymptotic ratio",
            "classification",
        ],
    );
    for group in groups {
        let refinement = group
            .runs
            .first()
            .map(|run| refinement_of(&run.summary.scheme).name().to_string())
            .unwrap_or_default();
        let completed = group
            .runs
            .iter()
            .filter(|run| run.summary.headline_error().is_some())
            .count();
        let mut row = vec![
            Cell::Text(group.scheme.clone()),
            Cell::Text(refinement),
            Cell::Text(format!("{completed}/{}", group.runs.len())),
        ];
        match group.analysis() {
            // Richardson's estimate and the GCI need three resolutions: with two, say so.
            Some(analysis) if completed < 3 => row.extend([
                Cell::Float(analysis.least_squares_order),
                Cell::optional_float(analysis.pairwise_orders.last().copied()),
                Cell::Text("needs 3 runs".to_string()),
                Cell::Text("needs 3 runs".to_string()),
                Cell::Text("needs 3 runs".to_string()),
                Cell::Text("needs 3 runs".to_string()),
                Cell::Text(analysis.classification.name().to_string()),
            ]),
            Some(analysis) => row.extend([
                Cell::Float(analysis.least_squares_order),
                Cell::optional_float(analysis.pairwise_orders.last().copied()),
                Cell::Float(analysis.richardson),
                Cell::Float(analysis.gci.order),
                Cell::Float(analysis.gci.fine_absolute),
                Cell::optional_float(analysis.gci.asymptotic_ratio),
                Cell::Text(analysis.classification.name().to_string()),
            ]),
            None => row.extend([
                Cell::Missing,
                Cell::Missing,
                Cell::Missing,
                Cell::Missing,
                Cell::Missing,
                Cell::Missing,
                Cell::Text("fewer than 2 completed runs".to_string()),
            ]),
        }
        table.push_row(row);
    }
    table
}

/// Every check's relative L2 error at every time, one row per run (columns: the times).
pub fn errors_by_time_table(runs: &[RunResult], title: &str) -> Option<Table> {
    let mut times: Vec<f64> = Vec::new();
    let name = runs
        .iter()
        .find_map(|run| run.summary.checks.first().map(|check| check.name.clone()))?;
    for run in runs {
        for check in run.summary.checks.iter().filter(|check| check.name == name) {
            if !times.iter().any(|time| (time - check.time).abs() < 1e-12) {
                times.push(check.time);
            }
        }
    }
    times.sort_by(f64::total_cmp);
    let mut columns = vec!["scheme".to_string(), "resolution".to_string()];
    columns.extend(
        times
            .iter()
            .map(|time| format!("t = {} s", sph_verify::table::format_significant(*time))),
    );
    let column_refs: Vec<&str> = columns.iter().map(String::as_str).collect();
    let mut table = Table::new(format!("{title} (relative L2 of `{name}`)"), &column_refs);
    for run in runs {
        let mut row = vec![
            Cell::Text(run.summary.scheme.name.clone()),
            Cell::from(run.summary.resolution),
        ];
        for time in &times {
            let error = run
                .summary
                .checks
                .iter()
                .find(|check| check.name == name && (check.time - time).abs() < 1e-12)
                .map(|check| check.relative_l2);
            row.push(Cell::optional_float(error));
        }
        table.push_row(row);
    }
    Some(table)
}
