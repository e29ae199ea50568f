//! L1, L2 and L∞ norms of the error, absolute and relative to the reference.

use crate::{ProfileReference, VerifyError};

/// Discrete error norms of e_i = value_i − reference_i over N points, as means so that they
/// do not grow with N: L1 = Σ|e|/N, L2 = √(Σe²/N), L∞ = max|e|; each relative norm is the
/// same norm of e divided by that norm of the reference (so relative L2 = ‖e‖₂/‖ref‖₂).
///
/// Non-finite values are data, not misuse: a NaN in `values` makes the norms NaN.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ErrorNorms {
    /// Mean absolute error Σ|e|/N.
    pub l1: f64,
    /// Root-mean-square error √(Σe²/N).
    pub l2: f64,
    /// Largest absolute error max|e|.
    pub linf: f64,
    /// L1 error over L1 norm of the reference, Σ|e| / Σ|ref|.
    pub relative_l1: f64,
    /// L2 error over L2 norm of the reference, √(Σe² / Σref²).
    pub relative_l2: f64,
    /// L∞ error over L∞ norm of the reference, max|e| / max|ref|.
    pub relative_linf: f64,
}

impl ErrorNorms {
    /// Norms of `values − reference`, point by point. Errors when the slices differ in length
    /// ([`VerifyError::LengthMismatch`]), are empty ([`VerifyError::TooFewPoints`]) or the
    /// reference is zero at every point, which leaves the relative norms undefined
    /// ([`VerifyError::ZeroReferenceNorm`]; score such a state with absolute norms of your
    /// own, e.g. at t = 0 of a start-up flow).
    pub fn compute(values: &[f64], reference: &[f64]) -> Result<Self, VerifyError> {
        if values.len() != reference.len() {
            return Err(VerifyError::LengthMismatch {
                what: "values",
                left: values.len(),
                right_name: "reference",
                right: reference.len(),
            });
        }
        if values.is_empty() {
            return Err(VerifyError::TooFewPoints {
                what: "error norms",
                needed: 1,
                got: 0,
            });
        }
        let count = values.len() as f64;
        let (mut error_sum, mut error_squares, mut error_max) = (0.0, 0.0, 0.0_f64);
        let (mut reference_sum, mut reference_squares, mut reference_max) = (0.0, 0.0, 0.0_f64);
        for (&value, &exact) in values.iter().zip(reference) {
            let error = (value - exact).abs();
            error_sum += error;
            error_squares += error * error;
            // `max` would drop a NaN; keep it so a blown-up run cannot look accurate.
            error_max = if error.is_nan() {
                f64::NAN
            } else {
                error_max.max(error)
            };
            reference_sum += exact.abs();
            reference_squares += exact * exact;
            reference_max = reference_max.max(exact.abs());
        }
        if reference_max == 0.0 {
            return Err(VerifyError::ZeroReferenceNorm);
        }
        Ok(Self {
            l1: error_sum / count,
            l2: (error_squares / count).sqrt(),
            linf: error_max,
            relative_l1: error_sum / reference_sum,
            relative_l2: (error_squares / reference_squares).sqrt(),
            relative_linf: error_max / reference_max,
        })
    }

    /// Norms of (coordinate, value) points against `reference` evaluated at each coordinate
    /// and `time`; errors as [`Self::compute`].
    pub fn at_points(
        points: &[(f64, f64)],
        reference: &dyn ProfileReference,
        time: f64,
    ) -> Result<Self, VerifyError> {
        let values: Vec<f64> = points.iter().map(|&(_, value)| value).collect();
        let exact: Vec<f64> = points
            .iter()
            .map(|&(coordinate, _)| reference.value(coordinate, time))
            .collect();
        Self::compute(&values, &exact)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn norms_of_a_known_error_vector() {
        // e = (1, −2, 2, 0) against reference (2, 2, 2, 2): hand-computed values.
        let norms = ErrorNorms::compute(&[3.0, 0.0, 4.0, 2.0], &[2.0; 4]).expect("valid");
        assert!((norms.l1 - 5.0 / 4.0).abs() < 1e-15);
        assert!((norms.l2 - (9.0_f64 / 4.0).sqrt()).abs() < 1e-15);
        assert_eq!(norms.linf, 2.0);
        assert!((norms.relative_l1 - 5.0 / 8.0).abs() < 1e-15);
        assert!((norms.relative_l2 - 0.75).abs() < 1e-15);
        assert_eq!(norms.relative_linf, 1.0);
    }

    #[test]
    fn relative_norms_do_not_depend_on_scale_or_count() {
        let reference: Vec<f64> = (0..10).map(|i| f64::from(i) + 1.0).collect();
        let values: Vec<f64> = reference.iter().map(|r| r * 1.05).collect();
        let once = ErrorNorms::compute(&values, &reference).expect("valid");
        assert!((once.relative_l2 - 0.05).abs() < 1e-14);
        let doubled_values: Vec<f64> = values.iter().chain(&values).map(|v| v * 1e3).collect();
        let doubled_reference: Vec<f64> = reference
            .iter()
            .chain(&reference)
            .map(|v| v * 1e3)
            .collect();
        let twice = ErrorNorms::compute(&doubled_values, &doubled_reference).expect("valid");
        assert!((twice.relative_l1 - once.relative_l1).abs() < 1e-14);
        assert!((twice.relative_l2 - once.relative_l2).abs() < 1e-14);
    }

    #[test]
    fn misuse_is_reported() {
        assert!(matches!(
            ErrorNorms::compute(&[1.0], &[1.0, 2.0]),
            Err(VerifyError::LengthMismatch { .. })
        ));
        assert!(matches!(
            ErrorNorms::compute(&[], &[]),
            Err(VerifyError::TooFewPoints { .. })
        ));
        assert_eq!(
            ErrorNorms::compute(&[1.0, 0.0], &[0.0, 0.0]),
            Err(VerifyError::ZeroReferenceNorm)
        );
    }

    #[test]
    fn a_nan_value_makes_every_norm_nan() {
        let norms = ErrorNorms::compute(&[1.0, f64::NAN], &[1.0, 1.0]).expect("valid lengths");
        assert!(norms.l1.is_nan() && norms.l2.is_nan() && norms.linf.is_nan());
        assert!(norms.relative_linf.is_nan());
    }

    #[test]
    fn norms_at_points_evaluate_the_reference_there() {
        struct Linear;
        impl ProfileReference for Linear {
            fn value(&self, coordinate: f64, time: f64) -> f64 {
                coordinate * time
            }
        }
        let points = [(1.0, 2.0), (2.0, 4.0), (3.0, 7.0)];
        let norms = ErrorNorms::at_points(&points, &Linear, 2.0).expect("valid");
        assert!((norms.linf - 1.0).abs() < 1e-15);
        assert!((norms.l1 - 1.0 / 3.0).abs() < 1e-15);
    }
}
