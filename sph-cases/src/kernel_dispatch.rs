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

#[cfg(test)]
mod tests {
    use super::*;

    /// Squared distances from 0 to beyond the support, unevenly spaced.
    fn squared_distances(support: f64) -> Vec<f64> {
        (0..203)
            .map(|k| {
                let r = support * 1.1 * (k as f64 / 202.0).powf(0.9);
                r * r
            })
            .collect()
    }

    fn assert_row_maps_match<const D: usize, K: Kernel<D>>(kernel: K) {
        let any = AnyKernel::<D>::new(
            KernelChoice::ALL
                .into_iter()
                .find(|choice| choice.name() == kernel.name())
                .expect("a shipped kernel"),
            kernel.smoothing_length(),
        );
        let squared = squared_distances(kernel.support_radius());
        let (mut gradients, mut values) = (vec![0.0; squared.len()], vec![0.0; squared.len()]);
        any.gradient_factors_of_squared(&squared, &mut gradients);
        any.values_of_squared(&squared, &mut values);
        for (k, &r2) in squared.iter().enumerate() {
            let r = r2.sqrt();
            assert_eq!(
                gradients[k].to_bits(),
                kernel.gradient_factor(r).to_bits(),
                "{} gradient factor at r = {r}",
                kernel.name()
            );
            assert_eq!(
                values[k].to_bits(),
                kernel.value(r).to_bits(),
                "{} value at r = {r}",
                kernel.name()
            );
        }
    }

    #[test]
    fn a_kernel_chosen_at_run_time_maps_a_row_to_its_kernel_s_bits() {
        let h = 1.3e-3;
        assert_row_maps_match::<2, _>(Lucy::<2>::new(h));
        assert_row_maps_match::<2, _>(CubicSpline::<2>::new(h));
        assert_row_maps_match::<2, _>(WendlandC2::<2>::new(h));
        assert_row_maps_match::<2, _>(WendlandC4::<2>::new(h));
        assert_row_maps_match::<2, _>(QuinticSpline::<2>::new(h));
        assert_row_maps_match::<3, _>(WendlandC4::<3>::new(h));
        assert_row_maps_match::<3, _>(QuinticSpline::<3>::new(h));
    }
}
