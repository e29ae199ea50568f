//! Gates for the heat-conduction slab against the erf solution at three resolutions.

use std::sync::OnceLock;

use sph_cases::hard::HeatConductionSlab;
use sph_cases::{CaseRun, Scheme};
use sph_verify::convergence::least_squares_order;

const RESOLUTIONS: [usize; 3] = [40, 80, 160];

fn runs() -> &'static Vec<CaseRun> {
    static RUNS: OnceLock<Vec<CaseRun>> = OnceLock::new();
    RUNS.get_or_init(|| {
        RESOLUTIONS
            .iter()
            .map(|&n| {
                let run = HeatConductionSlab::default()
                    .run(n, &Scheme::adami())
                    .expect("valid set-up");
                assert!(run.outcome.is_completed(), "N={n}: {:?}", run.outcome);
                eprintln!(
                    "N={n}: relative L2 {:.3e}, {} steps",
                    run.scalar("relative_l2").unwrap(),
                    run.steps
                );
                run
            })
            .collect()
    })
}

#[test]
fn temperature_step_matches_the_erf_solution_within_one_percent_at_the_finest_resolution() {
    let finest = runs().last().unwrap();
    let error = finest.scalar("relative_l2").unwrap();
    assert!(error <= 0.01, "relative L2 {error:.3e}");
}

#[test]
fn heat_conduction_converges_at_order_one_and_a_half_or_better() {
    let spacings: Vec<f64> = runs().iter().map(|run| run.spacing).collect();
    let errors: Vec<f64> = runs()
        .iter()
        .map(|run| run.scalar("relative_l2").unwrap())
        .collect();
    let order = least_squares_order(&spacings, &errors).expect("three positive errors");
    eprintln!("observed order {order:.2} over N = {RESOLUTIONS:?}: errors {errors:?}");
    assert!(order >= 1.5, "observed order {order:.2}");
}
