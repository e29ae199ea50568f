//! Wendland C2 kernel (Wendland 1995; Dehnen & Aly 2012 normalisation).

use super::{Kernel, normalisation};
use crate::dimension::PI;

/// Wendland (1995) C2: W = σ(1 − q/2)⁴(2q + 1), q = r/h, support 2h;
/// σ = 7/(4πh²) in 2D, 21/(16πh³) in 3D.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WendlandC2<const D: usize> {
    smoothing_length: f64,
    inverse_length: f64,
    sigma: f64,
}

impl<const D: usize> WendlandC2<D> {
    /// A Wendland C2 kernel with smoothing length h (support 2h).
    pub fn new(smoothing_length: f64) -> Self {
        Self {
            smoothing_length,
            inverse_length: 1.0 / smoothing_length,
            sigma: normalisation::<D>(smoothing_length, 7.0 / (4.0 * PI), 21.0 / (16.0 * PI)),
        }
    }
}

impl<const D: usize> Kernel<D> for WendlandC2<D> {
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
        let t2 = t * t;
        self.sigma * t2 * t2 * (2.0 * q + 1.0)
    }
    #[inline(always)]
    fn gradient_factor(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_length;
        let t = (1.0 - 0.5 * q).max(0.0);
        -5.0 * self.sigma * t * t * t * self.inverse_length * self.inverse_length
    }
    fn name(&self) -> &'static str {
        "wendland-c2"
    }
}
