//! The speed-against-error table, failed runs included.

use super::{RunRecord, pareto_front};
use crate::table::{Cell, Table};

/// One row per run in the given order: scheme, resolution, particles, steps, wall seconds,
/// particle-steps per second, error (— when failed), whether it is on the Pareto front, and
/// the status (`ok` or `failed: reason`).
pub fn to_table(records: &[RunRecord]) -> Table {
    let front = pareto_front(records);
    let mut table = Table::new(
        "Work precision",
        &[
            "scheme",
            "resolution",
            "particles",
            "steps",
            "wall s",
            "particle-steps/s",
            "error",
            "Pareto",
            "status",
        ],
    );
    for (index, record) in records.iter().enumerate() {
        let status = match &record.failure {
            Some(reason) => format!("failed: {reason}"),
            None if record.point().is_none() => "no error measured".to_string(),
            None => "ok".to_string(),
        };
        table.push_row(vec![
            Cell::Text(record.scheme.clone()),
            Cell::from(record.resolution),
            Cell::from(record.particles),
            Cell::count(record.steps),
            Cell::Float(record.wall_seconds),
            Cell::Float(record.particle_steps_per_second()),
            Cell::optional_float(record.error),
            Cell::Flag(front.contains(&index)),
            Cell::Text(status),
        ]);
    }
    table
}

#[cfg(test)]
mod tests {
    use super::super::pareto_front::tests::sample_records;
    use super::*;

    #[test]
    fn work_precision_table_lists_failed_runs() {
        let table = to_table(&sample_records());
        assert_eq!(table.rows.len(), 6);
        insta::assert_snapshot!(table.to_markdown());
    }
}
