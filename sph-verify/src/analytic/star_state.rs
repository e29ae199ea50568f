//! The star region between the two non-linear waves of a Riemann problem.

/// Pressure and velocity between the left and right waves, with the density on each side of
/// the contact discontinuity (Toro 2009, §4.2).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct StarState {
    /// Star pressure p*.
    pub pressure: f64,
    /// Star velocity u* (the contact speed).
    pub velocity: f64,
    /// Density left of the contact, ρ*L.
    pub density_left: f64,
    /// Density right of the contact, ρ*R.
    pub density_right: f64,
}
