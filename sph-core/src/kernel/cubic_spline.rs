//! Cubic B-spline kernel (Monaghan & Lattanzio 1985).

use super::{Kernel, normalisation};
use crate::dimension::PI;

/// Monaghan & Lattanzio (1985): W = σ[1 − 1.5q² + 0.75q³] for q < 1, σ·0.25(2 − q)³ for
/// 1 ≤ q < 2, q = r/h; σ = 10/(7πh²) in 2D, 1/(πh³) in 3D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CubicSpline<const D: usize> {
    smoothing_length: f64,
    inverse_length: f64,
    sigma: f64,
}

impl<const D: usize> CubicSpline<D> {
    /// A cubic spline with smoothing length h (support 2h).
    pub fn new(smoothing_length: f64) -> Self {
        Self {
            smoothing_length,
            inverse_length: 1.0 / smoothing_length,
            sigma: normalisation::<D>(smoothing_length, 10.0 / (7.0 * PI), 1.0 / PI),
        }
    }
}

impl<const D: usize> Kernel<D> for CubicSpline<D> {
    fn smoothing_length(&self) -> f64 {
        self.smoothing_length
    }
    fn support_radius(&self) -> f64 {
        2.0 * self.smoothing_length
    }
    #[inline(always)]
    fn value(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_length;
        let outer = (2.0 - q).max(0.0);
        let inner = (1.0 - q).max(0.0);
        // 0.25(2−q)³ − (1−q)³ equals 1 − 1.5q² + 0.75q³ on q < 1.
        self.sigma * (0.25 * outer * outer * outer - inner * inner * inner)
    }
    #[inline(always)]
    fn gradient_factor(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_length;
        let scale = self.sigma * self.inverse_length * self.inverse_length;
        if q < 1.0 {
            scale * (-3.0 + 2.25 * q)
        } else {
            let outer = (2.0 - q).max(0.0);
            -0.75 * scale * outer * outer / q
        }
    }
    fn name(&self) -> &'static str {
        "cubic-spline"
    }
}
