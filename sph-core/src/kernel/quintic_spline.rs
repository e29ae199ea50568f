//! Quintic spline kernel (Morris, Fox & Zhu 1997), support 3h.

use super::{Kernel, normalisation};
use crate::dimension::PI;

/// Morris et al. (1997): W = σ[(3−q)⁵ − 6(2−q)⁵ + 15(1−q)⁵], each bracket only where positive,
/// q = r/h; σ = 7/(478πh²) in 2D, 1/(120πh³) in 3D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct QuinticSpline<const D: usize> {
    smoothing_length: f64,
    inverse_length: f64,
    sigma: f64,
}

impl<const D: usize> QuinticSpline<D> {
    /// A quintic spline with smoothing length h (support 3h).
    pub fn new(smoothing_length: f64) -> Self {
        Self {
            smoothing_length,
            inverse_length: 1.0 / smoothing_length,
            sigma: normalisation::<D>(smoothing_length, 7.0 / (478.0 * PI), 1.0 / (120.0 * PI)),
        }
    }
}

impl<const D: usize> Kernel<D> for QuinticSpline<D> {
    fn smoothing_length(&self) -> f64 {
        self.smoothing_length
    }
    fn support_radius(&self) -> f64 {
        3.0 * self.smoothing_length
    }
    #[inline(always)]
    fn value(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_length;
        let a = (3.0 - q).max(0.0);
        let b = (2.0 - q).max(0.0);
        let c = (1.0 - q).max(0.0);
        let fifth = |x: f64| {
            let x2 = x * x;
            x2 * x2 * x
        };
        self.sigma * (fifth(a) - 6.0 * fifth(b) + 15.0 * fifth(c))
    }
    #[inline(always)]
    fn gradient_factor(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_length;
        let scale = self.sigma * self.inverse_length * self.inverse_length;
        if q < 1e-6 {
            // Limit of (1/q) dW/dq at q → 0: d²W/dq² = −120σ.
            return -120.0 * scale;
        }
        let a = (3.0 - q).max(0.0);
        let b = (2.0 - q).max(0.0);
        let c = (1.0 - q).max(0.0);
        let fourth = |x: f64| {
            let x2 = x * x;
            x2 * x2
        };
        -5.0 * scale * (fourth(a) - 6.0 * fourth(b) + 15.0 * fourth(c)) / q
    }
    fn name(&self) -> &'static str {
        "quintic-spline"
    }
}
