//! Scoring a profile from any source against any reference.

use crate::norms::ErrorNorms;
use crate::{ProfileReference, VerifyError};

/// Error norms of (coordinate, value) `points` against `reference` at `time`, evaluated at
/// the points themselves; the same as [`ErrorNorms::at_points`], with its errors.
pub fn score_profile(
    points: &[(f64, f64)],
    reference: &dyn ProfileReference,
    time: f64,
) -> Result<ErrorNorms, VerifyError> {
    ErrorNorms::at_points(points, reference, time)
}
