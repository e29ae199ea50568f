//! Gates for Sod's shock tube against the exact Riemann solution at t = 0.2.

use std::sync::OnceLock;

use sph_cases::hard::SodShockTubeCase;
use sph_cases::{CaseRun, Scheme};
use sph_verify::convergence::least_squares_order;

const RESOLUTIONS: [usize; 3] = [50, 100, 200];

fn runs() -> &'static Vec<CaseRun> {
    static RUNS: OnceLock<Vec<CaseRun>> = OnceLock::new();
    RUNS.get_or_init(|| {
        RESOLUTIONS
            .iter()
            .map(|&n| {
                let run = SodShockTubeCase::default()
                    .run(n, &Scheme::adami())
                    .expect("valid set-up");
                assert!(run.outcome.is_completed(), "N={n}: {:?}", run.outcome);
                eprintln!(
                    "N={n}: L1 ρ {:.3e}, u {:.3e}, p {:.3e}; {} steps",
                    run.scalar("density_l1").unwrap(),
                    run.scalar("velocity_x_l1").unwrap(),
                    run.scalar("pressure_l1").unwrap(),
                    run.steps
                );
                run
            })
            .collect()
    })
}

#[test]
fn sod_density_velocity_and_pressure_are_within_two_percent_l1_at_the_finest_resolution() {
    let finest = runs().last().unwrap();
    // Measured 7.9e-3, 1.5e-2 and 8.3e-3 (the velocity scale is u* = 0.93, the others 1).
    for (name, bound) in [
        ("density_l1", 0.01),
        ("velocity_x_l1", 0.02),
        ("pressure_l1", 0.01),
    ] {
        let error = finest.scalar(name).unwrap();
        assert!(error <= bound, "{name} = {error:.3e}");
    }
}

#[test]
fn sod_density_error_converges_at_first_order() {
    let spacings: Vec<f64> = runs().iter().map(|run| run.spacing).collect();
    let errors: Vec<f64> = runs()
        .iter()
        .map(|run| run.scalar("density_l1").unwrap())
        .collect();
    let order = least_squares_order(&spacings, &errors).expect("three positive errors");
    eprintln!("observed order of the density L1 error: {order:.2}");
    assert!((0.8..=1.3).contains(&order), "observed order {order:.2}");
}

#[test]
fn continuity_density_from_the_sharp_jump_fails_fast_with_the_particle_named() {
    let case = SodShockTubeCase {
        density_method: None,
        ..SodShockTubeCase::default()
    };
    let run = case.run(100, &Scheme::adami()).expect("valid set-up");
    match &run.outcome {
        sph_cases::Outcome::Failed(error) => {
            assert_eq!(error.field, "energy");
            assert!(error.step < 100, "detected at step {}", error.step);
        }
        other => panic!("expected a failure, got {other:?}"),
    }
}
