//! Axis ranges that enclose the data with a margin, on linear and logarithmic axes.

/// A padded [low, high] enclosing the finite `values` (5 % margin each side); a unit range
/// around a single value, [0, 1] without data.
pub(crate) fn linear_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (low, high) = bounds(values.filter(|value| value.is_finite()));
    match (low, high) {
        (Some(low), Some(high)) if high > low => {
            let margin = 0.05 * (high - low);
            (low - margin, high + margin)
        }
        (Some(value), Some(_)) => {
            let half = if value == 0.0 { 1.0 } else { 0.1 * value.abs() };
            (value - half, value + half)
        }
        _ => (0.0, 1.0),
    }
}

/// A padded [low, high] enclosing the finite positive `values` on a log axis (a factor 1.3
/// margin each side); a decade around a single value, [0.1, 1] without data.
pub(crate) fn log_range(values: impl Iterator<Item = f64>) -> (f64, f64) {
    let (low, high) = bounds(values.filter(|value| value.is_finite() && *value > 0.0));
    match (low, high) {
        (Some(low), Some(high)) if high > low => (low / 1.3, high * 1.3),
        (Some(value), Some(_)) => (value / 3.0, value * 3.0),
        _ => (0.1, 1.0),
    }
}

fn bounds(values: impl Iterator<Item = f64>) -> (Option<f64>, Option<f64>) {
    values.fold(
        (None, None),
        |(low, high): (Option<f64>, Option<f64>), value| {
            (
                Some(low.map_or(value, |low| low.min(value))),
                Some(high.map_or(value, |high| high.max(value))),
            )
        },
    )
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ranges_enclose_the_data() {
        assert_eq!(
            linear_range([0.0, 10.0, f64::NAN].into_iter()),
            (-0.5, 10.5)
        );
        assert_eq!(linear_range(std::iter::empty()), (0.0, 1.0));
        let (low, high) = log_range([1e-3, 0.0, 1e-1].into_iter());
        assert!(low < 1e-3 && high > 1e-1 && low > 0.0);
    }
}
