//! The observed order of accuracy from errors at two or more resolutions.

use crate::VerifyError;

/// Observed order between two resolutions, p = ln(e_coarse/e_fine) / ln(h_coarse/h_fine)
/// (Roache 1998, "Verification and Validation in Computational Science", eq. 5.4.1 with a
/// known exact solution). NaN or ±∞ when an error is zero or the spacings are equal.
pub fn observed_order(
    coarse_spacing: f64,
    coarse_error: f64,
    fine_spacing: f64,
    fine_error: f64,
) -> f64 {
    (coarse_error / fine_error).ln() / (coarse_spacing / fine_spacing).ln()
}

/// Least-squares order: the slope p of ln e = ln C + p ln h fitted over all points (the
/// usual estimate over ≥ 3 resolutions). Errors on length mismatch, fewer than 2 points,
/// non-positive values, or spacings that are all equal.
pub fn least_squares_order(spacings: &[f64], errors: &[f64]) -> Result<f64, VerifyError> {
    if spacings.len() != errors.len() {
        return Err(VerifyError::LengthMismatch {
            what: "spacings",
            left: spacings.len(),
            right_name: "errors",
            right: errors.len(),
        });
    }
    if spacings.len() < 2 {
        return Err(VerifyError::TooFewPoints {
            what: "least-squares order",
            needed: 2,
            got: spacings.len(),
        });
    }
    for (&spacing, &error) in spacings.iter().zip(errors) {
        for (parameter, value) in [("spacings", spacing), ("errors", error)] {
            if !(value > 0.0 && value.is_finite()) {
                return Err(VerifyError::InvalidParameter {
                    parameter,
                    value,
                    expected: "positive finite values (they are taken in log scale)",
                });
            }
        }
    }
    let log_spacings: Vec<f64> = spacings.iter().map(|h| h.ln()).collect();
    let log_errors: Vec<f64> = errors.iter().map(|e| e.ln()).collect();
    least_squares_slope(&log_spacings, &log_errors).ok_or(VerifyError::InvalidParameter {
        parameter: "spacings",
        value: spacings[0],
        expected: "at least two different spacings",
    })
}

/// The least-squares slope of `ys` against `xs` (paired); `None` for fewer than two points or
/// `xs` all equal.
pub fn least_squares_slope(xs: &[f64], ys: &[f64]) -> Option<f64> {
    if xs.len() < 2 || xs.len() != ys.len() {
        return None;
    }
    let count = xs.len() as f64;
    let (mean_x, mean_y) = (
        xs.iter().sum::<f64>() / count,
        ys.iter().sum::<f64>() / count,
    );
    let (mut covariance, mut variance) = (0.0, 0.0);
    for (x, y) in xs.iter().zip(ys) {
        covariance += (x - mean_x) * (y - mean_y);
        variance += (x - mean_x) * (x - mean_x);
    }
    (variance > 0.0).then(|| covariance / variance)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn observed_order_of_a_power_law_is_its_exponent() {
        let error = |h: f64| 3.0 * h.powf(1.7);
        assert!((observed_order(0.1, error(0.1), 0.05, error(0.05)) - 1.7).abs() < 1e-12);
        // Non-constant ratio: 0.1 → 0.03.
        assert!((observed_order(0.1, error(0.1), 0.03, error(0.03)) - 1.7).abs() < 1e-12);
    }

    #[test]
    fn least_squares_order_recovers_the_exponent_through_noise() {
        let spacings = [0.1, 0.05, 0.025, 0.0125];
        // ±2 % multiplicative perturbation, alternating: the slope stays near 2.
        let errors: Vec<f64> = spacings
            .iter()
            .enumerate()
            .map(|(i, h)| h * h * if i % 2 == 0 { 1.02 } else { 0.98 })
            .collect();
        let order = least_squares_order(&spacings, &errors).expect("valid");
        assert!((order - 2.0).abs() < 0.03, "{order}");
        let exact: Vec<f64> = spacings.iter().map(|h| 5.0 * h).collect();
        assert!((least_squares_order(&spacings, &exact).expect("valid") - 1.0).abs() < 1e-12);
    }

    #[test]
    fn least_squares_order_rejects_bad_input() {
        assert!(least_squares_order(&[0.1], &[0.1]).is_err());
        assert!(least_squares_order(&[0.1, 0.05], &[0.1, 0.0]).is_err());
        assert!(least_squares_order(&[0.1, 0.1], &[0.1, 0.05]).is_err());
        assert!(least_squares_order(&[0.1, 0.05], &[0.1]).is_err());
    }
}
