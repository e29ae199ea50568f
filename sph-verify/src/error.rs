//! The one error type of the crate: misuse of an API (bad lengths, too few points, malformed
//! input text). Results that are merely bad numbers are data, not errors.

use thiserror::Error;

/// Why a verification call could not produce a result.
#[derive(Debug, Error, Clone, PartialEq)]
pub enum VerifyError {
    /// Two slices that must pair up element by element have different lengths.
    #[error("length mismatch: {what} has {left} values but {right_name} has {right}")]
    LengthMismatch {
        /// What was being paired (for example "values").
        what: &'static str,
        /// Length of the first slice.
        left: usize,
        /// Name of the second slice.
        right_name: &'static str,
        /// Length of the second slice.
        right: usize,
    },
    /// An input needs more points than it was given.
    #[error("{what} needs at least {needed} points, got {got}")]
    TooFewPoints {
        /// What was being computed.
        what: &'static str,
        /// Minimum number of points.
        needed: usize,
        /// Number of points given.
        got: usize,
    },
    /// The reference is zero everywhere, so relative norms are undefined.
    #[error("the reference is zero at every point, so relative norms are undefined")]
    ZeroReferenceNorm,
    /// A parameter is outside the range where the computation makes sense.
    #[error("parameter `{parameter}` = {value} is invalid: expected {expected}")]
    InvalidParameter {
        /// Name of the parameter.
        parameter: &'static str,
        /// The value given.
        value: f64,
        /// The accepted range or condition, in words.
        expected: &'static str,
    },
    /// Input text could not be parsed.
    #[error("line {line}: expected {expected}, found `{found}`")]
    Parse {
        /// One-based line number in the input text.
        line: usize,
        /// What the parser expected there.
        expected: String,
        /// The offending text.
        found: String,
    },
    /// The ODE integrator stopped before the end time.
    #[error("ODE integration failed: {0}")]
    Integration(String),
    /// The plotting backend reported an error.
    #[error("plot rendering failed: {0}")]
    Plot(String),
}
