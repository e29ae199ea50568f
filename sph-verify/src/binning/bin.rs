//! One bin of a binned profile.

/// The particles whose coordinate fell into one bin of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bin {
    /// Centre of the bin along the binned coordinate.
    pub centre: f64,
    /// Mean of the values in the bin; NaN when the bin is empty.
    pub mean: f64,
    /// Number of values in the bin.
    pub count: usize,
}
