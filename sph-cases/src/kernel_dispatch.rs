//! A run-time kernel choice as one value: [`AnyKernel`] matches on the choice at every
//! evaluation. The pair loops of the shipped kernels are compiled for their own types
//! ([`crate::stepper`]); this serves the rest, and the case code that evaluates the kernel
//! outside the solver (shifting, measurements).

use sph_core::kernel::{
    CubicSpline, Kernel, KernelChoice, Lucy, QuinticSpline, WendlandC2, WendlandC4,
};

/// Any of the kernels as one value, for case code that evaluates the kernel outside the
/// solver's pair loops (particle shifting, measurements): one match per evaluation, compiled
/// once instead of once per kernel. The values are the chosen kernel's, bit for bit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum AnyKernel<const D: usize> {
    /// Lucy quartic.
    Lucy(Lucy<D>),
    /// Cubic B-spline.
    CubicSpline(CubicSpline<D>),
    /// Wendland C2.
    WendlandC2(WendlandC2<D>),
    /// Wendland C4.
    WendlandC4(WendlandC4<D>),
    /// Quintic spline.
    QuinticSpline(QuinticSpline<D>),
}

impl<const D: usize> AnyKernel<D> {
    /// The kernel `choice` with `smoothing_length`.
    pub fn new(choice: KernelChoice, smoothing_length: f64) -> Self {
        match choice {
            KernelChoice::Lucy => Self::Lucy(Lucy::new(smoothing_length)),
            KernelChoice::CubicSpline => Self::CubicSpline(CubicSpline::new(smoothing_length)),
            KernelChoice::WendlandC2 => Self::WendlandC2(WendlandC2::new(smoothing_length)),
            KernelChoice::WendlandC4 => Self::WendlandC4(WendlandC4::new(smoothing_length)),
            KernelChoice::QuinticSpline => {
                Self::QuinticSpline(QuinticSpline::new(smoothing_length))
            }
        }
    }
}

macro_rules! each_kernel {
    ($value:expr, $kernel:ident => $body:expr) => {
        match $value {
            AnyKernel::Lucy($kernel) => $body,
            AnyKernel::CubicSpline($kernel) => $body,
            AnyKernel::WendlandC2($kernel) => $body,
            AnyKernel::WendlandC4($kernel) => $body,
            AnyKernel::QuinticSpline($kernel) => $body,
        }
    };
}

impl<const D: usize> Kernel<D> for AnyKernel<D> {
    fn smoothing_length(&self) -> f64 {
        each_kernel!(self, kernel => kernel.smoothing_length())
    }
    fn support_radius(&self) -> f64 {
        each_kernel!(self, kernel => kernel.support_radius())
    }
    fn value(&self, distance: f64) -> f64 {
        each_kernel!(self, kernel => kernel.value(distance))
    }
    fn gradient_factor(&self, distance: f64) -> f64 {
        each_kernel!(self, kernel => kernel.gradient_factor(distance))
    }
    fn name(&self) -> &'static str {
        each_kernel!(self, kernel => Kernel::<D>::name(kernel))
    }
    /// One match per call, then the chosen kernel's own (vectorised) loop.
    fn gradient_factors_of_squared(&self, squared: &[f64], out: &mut [f64]) {
        each_kernel!(self, kernel => kernel.gradient_factors_of_squared(squared, out))
    }
    /// One match per call, then the chosen kernel's own loop.
    fn values_of_squared(&self, squared: &[f64], out: &mut [f64]) {
        each_kernel!(self, kernel => kernel.values_of_squared(squared, out))
    }
}
