//! Gates for transient Couette start-up against the Morris, Fox & Zhu (1997) series.
//!
//! The steady Couette profile is linear, which the SPH viscous operator reproduces almost
//! exactly; what is left at steady state (4e-4 → 9e-5 relative L2 at 10 → 40 across) is a first
//! order no-slip offset of Adami's wall-velocity average. The transient profiles carry the
//! discretisation error, so the convergence gates look at t = 0.1125 s.

mod common;

use common::{channel_run, sample_times, velocity_error};
use sph_verify::convergence::least_squares_order;

const CASE: &str = "couette";
const TRANSIENT: f64 = 0.1125;

#[test]
fn adami_walls_couette_is_within_half_a_percent_at_forty_and_one_percent_at_twenty() {
    for time in sample_times().into_iter().filter(|t| *t >= 0.045) {
        let fine = velocity_error(&channel_run(CASE, "adami", 40, 2), time);
        let medium = velocity_error(&channel_run(CASE, "adami", 20, 2), time);
        assert!(
            fine <= 0.005,
            "N=40 t={time}: relative L2 {fine:.3e} > 0.5 %"
        );
        assert!(
            medium <= 0.01,
            "N=20 t={time}: relative L2 {medium:.3e} > 1 %"
        );
    }
    let earliest = velocity_error(&channel_run(CASE, "adami", 40, 2), 0.0225);
    assert!(
        earliest <= 0.02,
        "N=40 t=0.0225: relative L2 {earliest:.3e} > 2 %"
    );
}

#[test]
fn adami_walls_are_ten_times_more_accurate_than_lammps_walls_at_forty() {
    for time in sample_times().into_iter().filter(|t| *t >= 0.045) {
        let adami = velocity_error(&channel_run(CASE, "adami", 40, 2), time);
        let lammps = velocity_error(&channel_run(CASE, "lammps", 40, 2), time);
        assert!(
            10.0 * adami <= lammps,
            "t={time}: adami {adami:.3e} vs lammps walls {lammps:.3e}"
        );
    }
}

#[test]
fn adami_walls_couette_transient_converges_at_second_order_with_fixed_ratio() {
    let resolutions = [10, 20, 40];
    let spacings: Vec<f64> = resolutions.iter().map(|n| 1e-3 / *n as f64).collect();
    let errors: Vec<f64> = resolutions
        .iter()
        .map(|&n| velocity_error(&channel_run(CASE, "adami", n, 2), TRANSIENT))
        .collect();
    let order = least_squares_order(&spacings, &errors).unwrap();
    assert!(
        order >= 1.8,
        "errors at t={TRANSIENT} {errors:?}: order {order:.2}"
    );
}

#[test]
fn growing_smoothing_ratio_keeps_cutting_the_transient_error() {
    let errors: Vec<f64> = [10, 20, 40]
        .iter()
        .map(|&n| velocity_error(&channel_run(CASE, "adami-growing", n, 2), TRANSIENT))
        .collect();
    for pair in errors.windows(2) {
        assert!(
            pair[1] * 1.5 <= pair[0],
            "errors at t={TRANSIENT} {errors:?} do not fall 1.5× per refinement"
        );
    }
}

#[test]
fn lammps_walls_error_is_first_order_from_wall_slip() {
    let resolutions = [10, 20, 40];
    let spacings: Vec<f64> = resolutions.iter().map(|n| 1e-3 / *n as f64).collect();
    let errors: Vec<f64> = resolutions
        .iter()
        .map(|&n| velocity_error(&channel_run(CASE, "lammps", n, 2), 1.125))
        .collect();
    let order = least_squares_order(&spacings, &errors).unwrap();
    assert!(
        (0.7..=1.3).contains(&order),
        "steady errors {errors:?}: order {order:.2}"
    );
    // The slip: the bin next to the lid lags the lid more than the linear profile says.
    let run = channel_run(CASE, "lammps", 40, 2);
    let top = run
        .profiles
        .iter()
        .filter(|row| row.observable == "velocity_x_binned" && (row.time - 1.125).abs() < 1e-9)
        .max_by(|a, b| a.coordinate.unwrap().total_cmp(&b.coordinate.unwrap()))
        .unwrap();
    let lag = (top.reference.unwrap() - top.value) / 2.5e-5;
    assert!(
        lag > 0.005,
        "top bin lags the exact profile by {lag:.4} of the lid speed: no slip"
    );
}

#[test]
fn three_dimensional_slab_matches_the_series_like_the_plane_channel() {
    for time in sample_times().into_iter().filter(|t| *t >= 0.045) {
        let error = velocity_error(&channel_run(CASE, "adami", 20, 3), time);
        assert!(
            error <= 0.01,
            "3D N=20 t={time}: relative L2 {error:.3e} > 1 %"
        );
    }
    let coarse = velocity_error(&channel_run(CASE, "adami", 10, 3), TRANSIENT);
    let fine = velocity_error(&channel_run(CASE, "adami", 20, 3), TRANSIENT);
    assert!(
        fine * 3.0 <= coarse,
        "3D does not converge at t={TRANSIENT}: {coarse:.3e} → {fine:.3e}"
    );
}

#[test]
fn couette_error_table_snapshot() {
    let runs: Vec<_> = ["adami", "adami-wendland-c2", "adami-growing", "lammps"]
        .iter()
        .flat_map(|scheme| [10, 20, 40].map(|n| channel_run(CASE, scheme, n, 2)))
        .collect();
    let table = common::error_table("Couette: relative L2 velocity error", &runs);
    insta::assert_snapshot!(table.to_markdown());
}

#[test]
fn a_three_dimensional_slab_on_fcc_sites_matches_the_series_as_the_cubic_one_does() {
    // The paper's Couette flow starts on fcc sites. The slab's scene on them keeps the cubic
    // slab's 1 % at N = 20 from t = 0.045 s on, and its transient error falls with N.
    let folder = tempfile::tempdir().expect("temp dir");
    let errors = |resolution: usize| -> Vec<(f64, f64)> {
        let out = folder.path().join(format!("fcc-{resolution}"));
        let output = common::run_scene(
            "scenes/couette-3d.toml",
            &out,
            &[
                "--resolution",
                &resolution.to_string(),
                "--set",
                "lattice=\"fcc\"",
            ],
        );
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
        let summary = common::read_summary(&out);
        let adjustments = summary["adjustments"].to_string();
        assert!(adjustments.contains("fcc lattice"), "{adjustments}");
        summary["checks"]
            .as_array()
            .expect("checks")
            .iter()
            .map(|check| {
                (
                    check["time"].as_f64().expect("time"),
                    check["relative_l2"].as_f64().expect("error"),
                )
            })
            .collect()
    };
    let fine = errors(20);
    for &(time, error) in fine.iter().filter(|(time, _)| *time >= 0.045) {
        assert!(
            error <= 0.01,
            "fcc N=20 t={time}: relative L2 {error:.3e} > 1 %"
        );
    }
    let at_transient = |rows: &[(f64, f64)]| {
        rows.iter()
            .find(|(time, _)| (time - TRANSIENT).abs() < 1e-12)
            .expect("the transient sample")
            .1
    };
    let coarse = errors(10);
    assert!(
        at_transient(&fine) < at_transient(&coarse),
        "fcc does not converge at t={TRANSIENT}: {:.3e} → {:.3e}",
        at_transient(&coarse),
        at_transient(&fine)
    );
}
