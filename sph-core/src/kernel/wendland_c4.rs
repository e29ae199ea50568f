//! Wendland C4 kernel (Wendland 1995; Dehnen & Aly 2012 normalisation).

use super::{Kernel, normalisation};
use crate::dimension::PI;

/// Wendland (1995) C4: W = σ(1 − q/2)⁶(35q²/12 + 3q + 1), q = r/h, support 2h;
/// σ = 9/(4πh²) in 2D, 495/(256πh³) in 3D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WendlandC4<const D: usize> {
    smoothing_length: f64,
    inverse_length: f64,
    sigma: f64,
}

impl<const D: usize> WendlandC4<D> {
    /// A Wendland C4 kernel with smoothing length h (support 2h).
    pub fn new(smoothing_length: f64) -> Self {
        Self {
            smoothing_length,
            inverse_length: 1.0 / smoothing_length,
            sigma: normalisation::<D>(smoothing_length, 9.0 / (4.0 * PI), 495.0 / (256.0 * PI)),
        }
    }
}

impl<const D: usize> Kernel<D> for WendlandC4<D> {
    fn smoothing_length(&self) -> f64 {
        self.smoothing_length
    }
    fn support_radius(&self) -> f64 {
        2.0 * self.smoothing_length
    }
    #[inline(always)]
    fn value(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_length;
        let t = (1.0 - 0.5 * q).max(0.0);
        let t3 = t * t * t;
        self.sigma * t3 * t3 * (35.0 / 12.0 * q * q + 3.0 * q + 1.0)
    }
    #[inline(always)]
    fn gradient_factor(&self, distance: f64) -> f64 {
        // dW/dq = −(14/3) σ q (1 − q/2)⁵ (1 + 5q/2).
        let q = distance * self.inverse_length;
        let t = (1.0 - 0.5 * q).max(0.0);
        let t2 = t * t;
        -14.0 / 3.0
            * self.sigma
            * t2
            * t2
            * t
            * (1.0 + 2.5 * q)
            * self.inverse_length
            * self.inverse_length
    }
    fn name(&self) -> &'static str {
        "wendland-c4"
    }
}
