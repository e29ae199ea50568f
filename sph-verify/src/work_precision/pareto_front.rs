//! The runs no other run beats on both wall time and error.

use super::RunRecord;

/// Indices of the Pareto-optimal runs, minimising both wall time and error: a run is on the
/// front unless another successful run is no slower and no less accurate and strictly better
/// in one of the two. Failed runs (see [`RunRecord::point`]) are excluded. Ordered by wall
/// time, then error, then index.
pub fn pareto_front(records: &[RunRecord]) -> Vec<usize> {
    let points: Vec<(usize, (f64, f64))> = records
        .iter()
        .enumerate()
        .filter_map(|(index, record)| record.point().map(|point| (index, point)))
        .collect();
    let mut front: Vec<(usize, (f64, f64))> = points
        .iter()
        .filter(|(_, (time, error))| {
            !points.iter().any(|(_, (other_time, other_error))| {
                other_time <= time
                    && other_error <= error
                    && (other_time < time || other_error < error)
            })
        })
        .copied()
        .collect();
    front.sort_by(|a, b| {
        a.1.0
            .total_cmp(&b.1.0)
            .then(a.1.1.total_cmp(&b.1.1))
            .then(a.0.cmp(&b.0))
    });
    front.into_iter().map(|(index, _)| index).collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    pub(crate) fn record(
        scheme: &str,
        resolution: usize,
        seconds: f64,
        error: Option<f64>,
    ) -> RunRecord {
        RunRecord {
            scheme: scheme.to_string(),
            resolution,
            particles: resolution * resolution / 2,
            steps: 100 * resolution as u64,
            wall_seconds: seconds,
            error,
            failure: error
                .is_none()
                .then(|| "density ratio 1.7 at step 812".to_string()),
        }
    }

    pub(crate) fn sample_records() -> Vec<RunRecord> {
        vec![
            record("lucy", 20, 0.1, Some(0.16)),
            record("lucy", 40, 1.6, Some(0.077)),
            record("lucy", 80, 25.0, Some(0.036)),
            record("wendland", 20, 0.2, Some(0.2)), // dominated by lucy 20
            record("wendland", 40, 2.0, Some(0.03)), // beats lucy 80
            record("wendland", 80, 30.0, None),     // failed
        ]
    }

    #[test]
    fn pareto_front_keeps_only_undominated_successful_runs() {
        assert_eq!(pareto_front(&sample_records()), vec![0, 1, 4]);
    }

    #[test]
    fn equal_runs_are_both_on_the_front() {
        let records = vec![
            record("a", 10, 1.0, Some(0.1)),
            record("b", 10, 1.0, Some(0.1)),
        ];
        assert_eq!(pareto_front(&records), vec![0, 1]);
        assert!(pareto_front(&[record("a", 10, 1.0, None)]).is_empty());
    }
}
