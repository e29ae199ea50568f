//! The scheme presets' checks and the lattice stability analysis behind the still-water
//! scheme, through the crate's public API.

use sph_cases::Scheme;
use sph_cases::scheme::SmoothingRatio;
use sph_core::Vector;
use sph_core::kernel::{Kernel, QuinticSpline, WendlandC2};
use sph_verify::lattice_stability::least_square_lattice_transverse_stiffness;

#[test]
fn smoothing_ratio_out_of_range_is_rejected_with_its_name_value_and_fix() {
    let scheme = Scheme {
        smoothing_ratio: SmoothingRatio::Fixed(7.0),
        ..Scheme::adami()
    };
    let error = scheme.validate(20).unwrap_err();
    let message = error.to_string();
    assert!(message.contains("h/Δx"), "{message}");
    assert!(message.contains('7'), "{message}");
    assert!(message.contains("[0.5, 4]"), "{message}");
    assert!(message.contains("fix:"), "{message}");
}

#[test]
fn every_preset_is_valid_at_the_study_resolutions() {
    for name in Scheme::PRESET_NAMES {
        let scheme = Scheme::preset(name).unwrap();
        for resolution in [10, 20, 40, 80, 160] {
            scheme.validate(resolution).unwrap();
        }
    }
}

#[test]
fn growing_ratio_raises_the_neighbour_count_with_resolution() {
    let growing = Scheme::adami_growing().smoothing_ratio;
    assert!((growing.at(10) - 1.3).abs() < 1e-12);
    assert!(growing.at(20) > growing.at(10) && growing.at(40) > growing.at(20));
}

fn least(kernel: &impl Kernel<2>) -> (f64, Vector<2>) {
    least_square_lattice_transverse_stiffness(kernel, 1.0, 32)
}

#[test]
fn square_lattice_is_unstable_under_compression_with_the_quintic_spline_at_h_equal_spacing() {
    // Rows sliding past each other, alternating row by row: k = (0, π/Δx) or (π/Δx, 0).
    let (stiffness, wavevector) = least(&QuinticSpline::new(1.0));
    assert!(
        (stiffness + 9.83e-3).abs() < 1e-4,
        "λ = {stiffness:.4e} at {wavevector:?}"
    );
    let along_an_axis = wavevector.min().abs() < 1e-12;
    assert!(
        along_an_axis && (wavevector.max() - std::f64::consts::PI).abs() < 1e-12,
        "{wavevector:?}"
    );
}

#[test]
fn square_lattice_is_stable_under_compression_inside_the_quintic_band_only() {
    for ratio in [1.2, 1.25, 1.3] {
        let (stiffness, wavevector) = least(&QuinticSpline::new(ratio));
        assert!(
            stiffness >= 0.0,
            "h/Δx = {ratio}: λ = {stiffness:.3e} at {wavevector:?}"
        );
    }
    for ratio in [1.15, 1.35] {
        let (stiffness, _) = least(&QuinticSpline::new(ratio));
        assert!(stiffness < -1e-3, "h/Δx = {ratio}: λ = {stiffness:.3e}");
    }
    let (stiffness, _) = least(&WendlandC2::new(1.3));
    assert!(stiffness < -1e-2, "Wendland C2 at 1.3: λ = {stiffness:.3e}");
}
