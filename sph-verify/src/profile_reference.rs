//! The interface every analytic (or tabulated) reference profile offers to the error norms.

/// A reference value `u(coordinate, time)` along one coordinate, for example the velocity
/// across a channel; the norms evaluate it at the particle (or bin) positions.
pub trait ProfileReference {
    /// Reference value at `coordinate` (for channels: y across the channel) and `time`.
    fn value(&self, coordinate: f64, time: f64) -> f64;
}
