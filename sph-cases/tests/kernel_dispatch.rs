//! The run-time kernel choice against the kernel types it stands for.

use sph_cases::kernel_dispatch::AnyKernel;
use sph_core::kernel::{
    CubicSpline, Kernel, KernelChoice, Lucy, QuinticSpline, WendlandC2, WendlandC4,
};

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
