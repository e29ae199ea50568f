//! One resolution of a convergence study.

/// The error measured at one resolution.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ConvergenceRow {
    /// Resolution, e.g. particles across the channel.
    pub resolution: usize,
    /// Characteristic spacing (Δx or h, the same choice for every row), in m.
    pub spacing: f64,
    /// Error at this resolution (any norm, the same for every row).
    pub error: f64,
}
