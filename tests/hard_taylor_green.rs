//! Gates for the Taylor–Green vortex at 50 × 50 particles, Re = 100, to t = 2 L/U.

use std::sync::OnceLock;

use sph_cases::hard::TaylorGreenVortex;
use sph_cases::{CaseRun, Scheme};

fn report(label: &str, run: &CaseRun) {
    eprintln!(
        "{label}: decay rate {:.4} (exact {:.4}, error {:+.2} %), velocity relative L2 {:.3e}, l1(t=1) {:.3e}, min separation {:.3} Δx, start amplitude {} Δx, {} steps, {:.1} s",
        run.scalar("energy_decay_rate").unwrap(),
        run.scalar("energy_decay_rate_exact").unwrap(),
        100.0 * run.scalar("energy_decay_rate_relative_error").unwrap(),
        run.scalar("final_velocity_relative_l2").unwrap(),
        run.scalar("velocity_l1_at_unit_time").unwrap(),
        run.scalar("minimum_separation_over_spacing").unwrap(),
        run.scalar("initial_perturbation_amplitude").unwrap(),
        run.steps,
        run.wall_seconds
    );
}

fn with_diffusion() -> &'static CaseRun {
    static RUN: OnceLock<CaseRun> = OnceLock::new();
    RUN.get_or_init(|| {
        let run = TaylorGreenVortex::default()
            .run(50, &Scheme::adami())
            .expect("valid set-up");
        assert!(run.outcome.is_completed(), "{:?}", run.outcome);
        report("δ-SPH, perturbed start", &run);
        run
    })
}

fn plain() -> &'static CaseRun {
    static RUN: OnceLock<CaseRun> = OnceLock::new();
    RUN.get_or_init(|| {
        let run = TaylorGreenVortex::plain()
            .run(50, &Scheme::adami())
            .expect("valid set-up");
        report("plain WCSPH, perturbed start", &run);
        run
    })
}

#[test]
fn kinetic_energy_decays_within_five_percent_of_the_analytic_rate_with_density_diffusion() {
    let error = with_diffusion()
        .scalar("energy_decay_rate_relative_error")
        .unwrap();
    assert!(
        error.abs() <= 0.05,
        "decay-rate error {:+.2} %",
        100.0 * error
    );
}

#[test]
fn velocity_field_stays_within_five_percent_relative_l2_at_two_time_units() {
    // Measured 4.3 % (and PySPH's l1 metric at t = 1: 3.6 %).
    let error = with_diffusion()
        .scalar("final_velocity_relative_l2")
        .unwrap();
    assert!(error <= 0.05, "velocity relative L2 {error:.3e}");
}

#[test]
fn plain_wcsph_clumps_and_decays_far_too_fast() {
    let plain = plain();
    let error = plain.scalar("energy_decay_rate_relative_error").unwrap();
    let separation = plain.scalar("minimum_separation_over_spacing").unwrap();
    let fixed = with_diffusion()
        .scalar("minimum_separation_over_spacing")
        .unwrap();
    // Measured: +22 % decay rate, particles 1e-3 Δx apart (pairs sitting on each other).
    assert!(
        error > 0.1,
        "plain WCSPH decay-rate error only {:+.2} %",
        100.0 * error
    );
    assert!(
        separation < 0.1 && fixed > 0.2,
        "min separation plain {separation:.3} Δx, δ-SPH {fixed:.3} Δx"
    );
}

#[test]
fn every_result_records_its_initial_arrangement() {
    for run in [with_diffusion(), plain()] {
        assert_eq!(run.scalar("initial_perturbation_amplitude"), Some(0.2));
        assert!(run.scalar("initial_perturbation_seed").is_some());
    }
}
