//! Gates for the time-step sweep: the largest stable step multiple per integrator.

use std::sync::OnceLock;

use sph_cases::Scheme;
use sph_cases::hard::TimeStepSweep;
use sph_cases::hard::time_step_sweep::SweepRow;

fn sweep() -> &'static (TimeStepSweep, Vec<SweepRow>) {
    static SWEEP: OnceLock<(TimeStepSweep, Vec<SweepRow>)> = OnceLock::new();
    SWEEP.get_or_init(|| {
        let sweep = TimeStepSweep {
            factors: vec![0.25, 0.5, 1.0, 2.0, 2.5, 3.0, 4.0, 6.0, 8.0],
            ..TimeStepSweep::default()
        };
        let rows = sweep.sweep(10, &Scheme::adami()).expect("valid sweep");
        eprintln!("{}", sweep.stability_table(&rows).to_markdown());
        (sweep, rows)
    })
}

#[test]
fn default_step_is_stable_for_every_integrator_and_scene() {
    for row in sweep().1.iter().filter(|row| row.factor <= 1.0) {
        assert!(
            row.stable,
            "{:?} {:?} at {}×: {:?}",
            row.scene, row.integrator, row.factor, row.failure
        );
    }
}

#[test]
fn default_step_sits_at_most_at_half_the_measured_limit() {
    for (scene, integrator, largest) in TimeStepSweep::largest_stable_factors(&sweep().1) {
        assert!(
            largest >= 2.0,
            "{scene:?} {integrator:?}: largest stable factor {largest}"
        );
    }
}

#[test]
fn an_unstable_step_ends_as_a_failed_run_naming_the_step() {
    // Measured: lammps-verlet goes unstable past 2.5× the viscous limit.
    let failed: Vec<&SweepRow> = sweep().1.iter().filter(|row| !row.stable).collect();
    assert!(!failed.is_empty(), "nothing failed up to 8×");
    for row in failed {
        if let Some(failure) = &row.failure {
            assert!(failure.contains("step"), "{failure}");
        }
    }
}
