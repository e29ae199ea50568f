//! Gates for body-force Poiseuille start-up against the Morris, Fox & Zhu (1997) series.

mod common;

use common::{channel_run, sample_times, velocity_error};
use sph_verify::convergence::least_squares_order;

const CASE: &str = "poiseuille";

#[test]
fn adami_walls_poiseuille_is_within_half_a_percent_at_forty_and_one_percent_at_twenty() {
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
fn adami_walls_poiseuille_converges_at_second_order_with_fixed_ratio() {
    let resolutions = [10, 20, 40];
    let spacings: Vec<f64> = resolutions.iter().map(|n| 1e-3 / *n as f64).collect();
    let errors: Vec<f64> = resolutions
        .iter()
        .map(|&n| velocity_error(&channel_run(CASE, "adami", n, 2), 1.125))
        .collect();
    let order = least_squares_order(&spacings, &errors).unwrap();
    assert!(order >= 1.8, "steady errors {errors:?}: order {order:.2}");
}

#[test]
fn growing_smoothing_ratio_keeps_cutting_the_steady_error() {
    let errors: Vec<f64> = [10, 20, 40]
        .iter()
        .map(|&n| velocity_error(&channel_run(CASE, "adami-growing", n, 2), 1.125))
        .collect();
    for pair in errors.windows(2) {
        assert!(
            pair[1] * 1.5 <= pair[0],
            "steady errors {errors:?} do not fall 1.5× per refinement"
        );
    }
}

#[test]
fn wendland_c2_at_fixed_ratio_stalls_at_its_lattice_viscous_floor() {
    // Lattice sums (independent of any solver) put the Morris operator of Wendland C2 at
    // h = 1.3 Δx, η² = 1e-4 h², 2.6 % low; the steady Poiseuille error equals that offset.
    let errors: Vec<f64> = [10, 20, 40]
        .iter()
        .map(|&n| velocity_error(&channel_run(CASE, "adami-wendland-c2", n, 2), 1.125))
        .collect();
    let floor = 0.026;
    assert!(
        (0.8 * floor..=1.5 * floor).contains(&errors[2]),
        "steady errors {errors:?} vs floor {floor}"
    );
    assert!(errors[1] / errors[2] < 1.5, "no stall: {errors:?}");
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
    // The slip: the steady centre speed is above the parabola's (fluid slides on fixed walls).
    let run = channel_run(CASE, "lammps", 40, 2);
    let centre = run
        .profiles
        .iter()
        .filter(|row| row.observable == "velocity_x_binned" && (row.time - 1.125).abs() < 1e-9)
        .map(|row| row.value)
        .fold(0.0, f64::max);
    assert!(
        centre > 1.03 * 2.5e-5,
        "centre speed {centre:.4e} shows no slip"
    );
}

#[test]
fn three_dimensional_slab_matches_the_series_like_the_plane_channel() {
    let steady = velocity_error(&channel_run(CASE, "adami", 20, 3), 1.125);
    assert!(
        steady <= 0.01,
        "3D N=20 steady relative L2 {steady:.3e} > 1 %"
    );
    let coarse = velocity_error(&channel_run(CASE, "adami", 10, 3), 1.125);
    assert!(
        steady * 3.0 <= coarse,
        "3D does not converge: {coarse:.3e} → {steady:.3e}"
    );
}

#[test]
fn poiseuille_error_table_snapshot() {
    let runs: Vec<_> = ["adami", "adami-wendland-c2", "adami-growing", "lammps"]
        .iter()
        .flat_map(|scheme| [10, 20, 40].map(|n| channel_run(CASE, scheme, n, 2)))
        .collect();
    let table = common::error_table("Poiseuille: relative L2 velocity error", &runs);
    insta::assert_snapshot!(table.to_markdown());
}
