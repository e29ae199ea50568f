//! Richardson extrapolation of a sequence of results to zero spacing.

use crate::VerifyError;

/// Richardson extrapolation from the two finest of `values` (ordered coarse → fine):
/// f₀ ≈ f_fine + (f_fine − f_coarse)/(r^p − 1) with r = h_coarse/h_fine = `ratio` and order
/// p (Richardson 1911; Roache 1998 eq. 5.4.1). Errors with fewer than 2 values or r^p ≤ 1.
pub fn richardson_extrapolate(values: &[f64], ratio: f64, order: f64) -> Result<f64, VerifyError> {
    let [.., coarse, fine] = values else {
        return Err(VerifyError::TooFewPoints {
            what: "Richardson extrapolation",
            needed: 2,
            got: values.len(),
        });
    };
    let amplification = ratio.powf(order);
    if !(amplification > 1.0 && amplification.is_finite()) {
        return Err(VerifyError::InvalidParameter {
            parameter: "ratio^order",
            value: amplification,
            expected: "r^p > 1 (refinement ratio above 1 and a positive order)",
        });
    }
    Ok(fine + (fine - coarse) / (amplification - 1.0))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn richardson_removes_the_leading_error_term() {
        // f(h) = 1 + 0.5 h²: exact at h → 0 is 1, whatever the grids.
        let f = |h: f64| 1.0 + 0.5 * h * h;
        let values = [f(0.4), f(0.2), f(0.1)];
        let extrapolated = richardson_extrapolate(&values, 2.0, 2.0).expect("valid");
        assert!((extrapolated - 1.0).abs() < 1e-14);
        // With a second-order term left over, the extrapolation is one order better.
        let g = |h: f64| 1.0 + h + h * h;
        let improved = richardson_extrapolate(&[g(0.02), g(0.01)], 2.0, 1.0).expect("valid");
        assert!((improved - 1.0).abs() < (g(0.01) - 1.0).abs() / 50.0);
    }

    #[test]
    fn richardson_rejects_one_value_or_no_refinement() {
        assert!(richardson_extrapolate(&[1.0], 2.0, 1.0).is_err());
        assert!(richardson_extrapolate(&[1.0, 2.0], 1.0, 1.0).is_err());
    }
}
