//! Gates for the still-water tank at 15 particles across H, both wall treatments,
//! with the case's gated scheme (`StillWater::scheme()`: quintic spline at h = 1.25 Δx, where
//! the square lattice is stable under compression) and its defaults (no density diffusion).

use std::sync::OnceLock;

use sph_cases::CaseRun;
use sph_cases::hard::StillWater;

const RESOLUTION: usize = 15;

fn run_at(resolution: usize) -> CaseRun {
    let run = StillWater::default()
        .run(resolution, &StillWater::scheme())
        .expect("valid set-up");
    eprintln!("{}", run.summary);
    for (name, value) in &run.scalars {
        eprintln!("  {name} = {value:.4e}");
    }
    run
}

fn run() -> &'static CaseRun {
    static RUN: OnceLock<CaseRun> = OnceLock::new();
    RUN.get_or_init(|| run_at(RESOLUTION))
}

const TREATMENTS: [&str; 2] = ["adami", "fixed-particles"];

fn scalar_of(run: &CaseRun, treatment: &str, name: &str) -> f64 {
    run.scalar(&format!("{treatment}.{name}"))
        .unwrap_or_else(|| panic!("no {treatment}.{name}"))
}

fn scalar(treatment: &str, name: &str) -> f64 {
    scalar_of(run(), treatment, name)
}

/// The bound: the least-squares rate of ln E over the second half is ≤ 0 within two
/// standard errors of the fit.
fn assert_energy_does_not_grow(run: &CaseRun) {
    for treatment in TREATMENTS {
        let rate = scalar_of(run, treatment, "kinetic_energy_growth_rate_second_half");
        let noise = scalar_of(
            run,
            treatment,
            "kinetic_energy_growth_rate_second_half_standard_error",
        );
        eprintln!("{treatment}: ln E rate {rate:+.3} ± {noise:.3} per √(H/g)");
        assert!(
            rate <= 2.0 * noise,
            "{treatment}: ln E grows {rate:+.3} ± {noise:.3} per √(H/g)"
        );
    }
}

#[test]
fn still_water_runs_to_twenty_time_units_with_both_wall_treatments() {
    for treatment in TREATMENTS {
        assert_eq!(
            scalar(treatment, "completed"),
            1.0,
            "{treatment}: {:?}",
            run().outcome
        );
    }
}

#[test]
fn spurious_speed_stays_below_one_percent_of_sqrt_gh_after_the_first_time_unit() {
    for treatment in TREATMENTS {
        let speed = scalar(treatment, "max_spurious_speed_over_sqrt_gh");
        assert!(speed <= 1e-2, "{treatment}: max |v| = {speed:.3e} √(gH)");
    }
}

#[test]
fn pressure_is_hydrostatic_within_two_percent_below_the_top_three_layers() {
    for treatment in TREATMENTS {
        // The worst sample after the first √(H/g), not only the last one.
        let error = scalar(treatment, "worst_pressure_relative_l2");
        assert!(
            error <= 0.02,
            "{treatment}: relative L2 {:.2} %",
            100.0 * error
        );
    }
}

#[test]
fn kinetic_energy_in_the_second_half_stays_below_the_start_up_peak() {
    // The first-half peak is the start-up transient at t = 1 √(H/g) (the lattice's free
    // surface is not in SPH balance); the second-half peak must stay below it.
    for treatment in TREATMENTS {
        let ratio = scalar(treatment, "kinetic_energy_growth_second_half_over_first");
        assert!(
            ratio <= 1.0,
            "{treatment}: second-half peak {ratio:.3} × the first-half peak"
        );
    }
}

#[test]
fn kinetic_energy_does_not_grow_in_the_second_half() {
    // With h = Δx the square lattice's sliding-rows mode grows (+0.24 ± 0.01 per √(H/g),
    // Adami walls; see `sph_cases::hard::still_water`); at h = 1.25 Δx it is stable.
    assert_energy_does_not_grow(run());
}

#[test]
#[ignore = "slow (≈ 50 s, both wall treatments): the same bound at 30 particles across H"]
fn kinetic_energy_does_not_grow_in_the_second_half_at_thirty_particles_across() {
    let run = run_at(30);
    for treatment in TREATMENTS {
        assert_eq!(scalar_of(&run, treatment, "completed"), 1.0, "{treatment}");
    }
    assert_energy_does_not_grow(&run);
}
