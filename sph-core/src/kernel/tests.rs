//! Kernel properties: normalisation, zero mean gradient, gradient = finite difference,
//! compact support — for every kernel in 2D and 3D.

use super::*;

fn lattice_moments<const D: usize, K: Kernel<D>>(kernel: &K, points_per_h: f64) -> (f64, [f64; 3]) {
    // An offset lattice (not symmetric about the origin), so ∫∇W = 0 is a real test.
    let spacing = kernel.smoothing_length() / points_per_h;
    let reach = (kernel.support_radius() / spacing).ceil() as i64 + 1;
    let offset = [0.37, 0.21, 0.13];
    let cell_volume = spacing.powi(D as i32);
    let mut integral = 0.0;
    let mut gradient = [0.0; 3];
    let third_range = if D == 3 { -reach..=reach } else { 0..=0 };
    for a in -reach..=reach {
        for b in -reach..=reach {
            for c in third_range.clone() {
                let coords = [a, b, c];
                let mut point = [0.0; 3];
                let mut r2 = 0.0;
                for axis in 0..D {
                    point[axis] = (coords[axis] as f64 + offset[axis]) * spacing;
                    r2 += point[axis] * point[axis];
                }
                let r = r2.sqrt();
                integral += kernel.value(r) * cell_volume;
                let factor = kernel.gradient_factor(r);
                for axis in 0..D {
                    gradient[axis] += factor * point[axis] * cell_volume;
                }
            }
        }
    }
    (integral, gradient)
}

fn check_kernel<const D: usize, K: Kernel<D>>(kernel: K, points_per_h: f64) {
    let (integral, gradient) = lattice_moments::<D, K>(&kernel, points_per_h);
    let h = kernel.smoothing_length();
    assert!(
        (integral - 1.0).abs() <= 1e-6,
        "{} {D}D: ∫W = {integral}",
        kernel.name()
    );
    for (axis, g) in gradient.iter().enumerate() {
        // ∇W scales as 1/h; compare the dimensionless h·∫∇W.
        assert!(
            (g * h).abs() <= 1e-6,
            "{} {D}D: ∫∇W[{axis}]·h = {}",
            kernel.name(),
            g * h
        );
    }
    // Gradient equals the central finite difference of the value.
    let support = kernel.support_radius();
    for k in 1..40 {
        let r = support * k as f64 / 40.0;
        let step = 1e-6 * h;
        let finite_difference = (kernel.value(r + step) - kernel.value(r - step)) / (2.0 * step);
        let analytic = kernel.gradient_factor(r) * r;
        let scale = kernel.value(0.0) / h;
        assert!(
            (finite_difference - analytic).abs() <= 1e-6 * scale,
            "{} {D}D at r = {r}: dW/dr {analytic} vs finite difference {finite_difference}",
            kernel.name()
        );
    }
    // Compact support, and no negative values inside.
    assert!(kernel.value(support) <= 1e-12 * kernel.value(0.0));
    assert_eq!(kernel.value(support * 1.5), 0.0);
    assert_eq!(kernel.gradient_factor(support * 1.01), 0.0);
    assert!(kernel.gradient_factor(0.0).is_finite());
    for k in 0..100 {
        assert!(kernel.value(support * k as f64 / 100.0) >= 0.0);
    }
}

#[test]
fn every_kernel_is_normalised_with_zero_mean_gradient_in_two_dimensions() {
    let h = 1.7e-3;
    check_kernel::<2, _>(Lucy::<2>::new(h), 60.0);
    check_kernel::<2, _>(CubicSpline::<2>::new(h), 60.0);
    check_kernel::<2, _>(WendlandC2::<2>::new(h), 60.0);
    check_kernel::<2, _>(WendlandC4::<2>::new(h), 60.0);
    check_kernel::<2, _>(QuinticSpline::<2>::new(h), 60.0);
}

#[test]
fn every_kernel_is_normalised_with_zero_mean_gradient_in_three_dimensions() {
    let h = 0.3;
    check_kernel::<3, _>(Lucy::<3>::new(h), 24.0);
    check_kernel::<3, _>(CubicSpline::<3>::new(h), 24.0);
    check_kernel::<3, _>(WendlandC2::<3>::new(h), 24.0);
    check_kernel::<3, _>(WendlandC4::<3>::new(h), 24.0);
    check_kernel::<3, _>(QuinticSpline::<3>::new(h), 24.0);
}

#[test]
fn lucy_from_support_radius_matches_the_lammps_gradient_constant() {
    // LAMMPS pair sph/taitwater (2D): (1/r) dW/dr = −(60/π)(R − r)²/R⁶ with R its cutoff `h`.
    let support = 6.5e-5;
    let kernel = Lucy::<2>::from_support_radius(support);
    let r = 0.3 * support;
    let lammps = -60.0 / std::f64::consts::PI * (support - r).powi(2) / support.powi(6);
    assert!((kernel.gradient_factor(r) / lammps - 1.0).abs() < 1e-12);
}
