//! Run-time kernel choice → statically dispatched kernel type.

use sph_core::kernel::{
    CubicSpline, Kernel, KernelChoice, Lucy, QuinticSpline, WendlandC2, WendlandC4,
};

/// Something generic over the kernel type, called once with the chosen kernel.
pub trait KernelVisitor<const D: usize> {
    /// What the visit returns.
    type Output;
    /// Runs with the concrete kernel.
    fn visit<K: Kernel<D> + 'static>(self, kernel: K) -> Self::Output;
}

/// Builds the kernel `choice` with `smoothing_length` and hands it to `visitor`.
pub fn with_kernel<const D: usize, V: KernelVisitor<D>>(
    choice: KernelChoice,
    smoothing_length: f64,
    visitor: V,
) -> V::Output {
    match choice {
        KernelChoice::Lucy => visitor.visit(Lucy::<D>::new(smoothing_length)),
        KernelChoice::CubicSpline => visitor.visit(CubicSpline::<D>::new(smoothing_length)),
        KernelChoice::WendlandC2 => visitor.visit(WendlandC2::<D>::new(smoothing_length)),
        KernelChoice::WendlandC4 => visitor.visit(WendlandC4::<D>::new(smoothing_length)),
        KernelChoice::QuinticSpline => visitor.visit(QuinticSpline::<D>::new(smoothing_length)),
    }
}
