//! Lucy quartic kernel (Lucy 1977), the kernel of LAMMPS SPH pair styles.

use super::{Kernel, normalisation};
use crate::dimension::PI;

/// Lucy (1977): W = σ (1 + 3q)(1 − q)³, q = r/R with support radius R = 2h;
/// σ = 5/(πR²) in 2D, 105/(16πR³) in 3D (as in LAMMPS `pair sph/taitwater`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Lucy<const D: usize> {
    smoothing_length: f64,
    support_radius: f64,
    inverse_support: f64,
    sigma: f64,
}

impl<const D: usize> Lucy<D> {
    /// A Lucy kernel with smoothing length h (support radius 2h).
    pub fn new(smoothing_length: f64) -> Self {
        let support_radius = 2.0 * smoothing_length;
        Self {
            smoothing_length,
            support_radius,
            inverse_support: 1.0 / support_radius,
            sigma: normalisation::<D>(support_radius, 5.0 / PI, 105.0 / (16.0 * PI)),
        }
    }

    /// A Lucy kernel given its support radius, which LAMMPS calls `h` (the pair cutoff).
    pub fn from_support_radius(support_radius: f64) -> Self {
        Self::new(0.5 * support_radius)
    }
}

impl<const D: usize> Kernel<D> for Lucy<D> {
    fn smoothing_length(&self) -> f64 {
        self.smoothing_length
    }
    fn support_radius(&self) -> f64 {
        self.support_radius
    }
    #[inline(always)]
    fn value(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_support;
        let t = (1.0 - q).max(0.0);
        self.sigma * (1.0 + 3.0 * q) * t * t * t
    }
    #[inline(always)]
    fn gradient_factor(&self, distance: f64) -> f64 {
        let q = distance * self.inverse_support;
        let t = (1.0 - q).max(0.0);
        -12.0 * self.sigma * t * t * self.inverse_support * self.inverse_support
    }
    fn name(&self) -> &'static str {
        "lucy"
    }
}
