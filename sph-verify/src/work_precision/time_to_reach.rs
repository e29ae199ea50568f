//! The wall time a scheme needs to reach a target error.

use super::RunRecord;

/// Wall time for `scheme` to reach `target_error`, interpolating linearly in log(time)
/// against log(error) between the two successive resolutions that bracket the target
/// (runs sorted by resolution, failed runs skipped). The cheapest run's time when even it
/// meets the target (an upper bound); `None` when no run meets it or the target is not
/// positive.
pub fn time_to_reach(records: &[RunRecord], scheme: &str, target_error: f64) -> Option<f64> {
    if target_error.is_nan() || target_error <= 0.0 {
        return None;
    }
    let mut runs: Vec<(usize, (f64, f64))> = records
        .iter()
        .filter(|record| record.scheme == scheme)
        .filter_map(|record| record.point().map(|point| (record.resolution, point)))
        .collect();
    runs.sort_by(|a, b| a.0.cmp(&b.0).then(a.1.0.total_cmp(&b.1.0)));
    let first_meeting = runs
        .iter()
        .position(|(_, (_, error))| *error <= target_error)?;
    let (_, (time, error)) = runs[first_meeting];
    let Some(previous) = first_meeting.checked_sub(1) else {
        return Some(time);
    };
    let (_, (previous_time, previous_error)) = runs[previous];
    if error <= 0.0 || error == target_error {
        return Some(time);
    }
    let fraction = (target_error.ln() - previous_error.ln()) / (error.ln() - previous_error.ln());
    Some((previous_time.ln() + fraction * (time.ln() - previous_time.ln())).exp())
}

#[cfg(test)]
mod tests {
    use super::super::pareto_front::tests::{record, sample_records};
    use super::*;

    #[test]
    fn time_to_reach_interpolates_in_log_log() {
        // Errors 0.16 → 0.077 at 0.1 → 1.6 s; on a power law e ∝ t^(−k) the interpolation
        // is exact, so check against the power law through the two points.
        let records = sample_records();
        let time = time_to_reach(&records, "lucy", 0.1).expect("bracketed");
        let slope = (0.077_f64 / 0.16).ln() / (1.6_f64 / 0.1).ln();
        let expected = 0.1 * (0.1_f64 / 0.16).powf(1.0 / slope);
        assert!((time - expected).abs() < 1e-12 * expected);
        assert!(time > 0.1 && time < 1.6);
    }

    #[test]
    fn time_to_reach_handles_unreachable_and_already_met_targets() {
        let records = sample_records();
        assert_eq!(time_to_reach(&records, "lucy", 0.001), None);
        assert_eq!(time_to_reach(&records, "lucy", 0.5), Some(0.1));
        assert_eq!(time_to_reach(&records, "nobody", 0.5), None);
        // The failed wendland run at N = 80 is skipped, so 0.03 is reached at N = 40.
        assert_eq!(time_to_reach(&records, "wendland", 0.03), Some(2.0));
        assert_eq!(time_to_reach(&[record("a", 1, 1.0, None)], "a", 1.0), None);
    }
}
