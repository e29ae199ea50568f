//! Gates for Poiseuille flow at Re = 100 over three diffusion times, 10 across, with
//! the plain scheme (`Scheme::adami()`, no density diffusion, shifting, background pressure or
//! density re-initialisation).
//!
//! A 2 % bound on the profile holds only while the particles stay on their lattice (to
//! t ≈ 0.3 L²/ν). After the lattice breaks up the profile wanders by 5–25 %, and no remedy the
//! case offers holds 2 %. Measured, 3 L²/ν at N = 10 unless noted, worst relative L2 against
//! the parabola after 2 L²/ν (runs are chaotic: a change of sampling or of the last bits moves
//! these by a few points): plain 21–25 % (N = 20: 12–22 %); c0 = 2 m/s 6 %; time-step factor
//! × 0.5 29 %; δ-SPH δ = 0.1 23 %; background pressure 0.02 / 0.1 / 1 ρ0c0²: 14 / 9 / 60 %
//! (at 1 the lattice locks and resists shear); shifting A = 2 or 5: 8–11 %, steady but too
//! fast; Shepard re-initialisation every 20 steps 16 %, with c0 = 2 m/s 3.2 % (every 5 steps:
//! 17 %), with c0 = 4 m/s 6 %; Wendland C2 at h = 1.3 Δx 5 %, at 2 Δx 20 %; quintic at
//! h = 1.2 / 1.25 / 1.3 Δx (the band where the still-water analysis finds the square lattice
//! stable) 25 / 23 / 20 %, N = 20 at 1.25 Δx 18 % (table in `sph_cases::hard::long_poiseuille`).
//! The share of the shear stress the pressure pair forces carry follows the error: plain
//! 14–24 % (N = 20: 29 %), quintic at 1.2–1.3 Δx 32–38 %, c0 = 2 m/s with re-initialisation
//! every 20 steps 0.8 %.
//! The gates below hold what is true, and the diagnosis.

use std::sync::OnceLock;

use sph_cases::hard::LongPoiseuille;
use sph_cases::{CaseRun, Scheme};

fn case() -> LongPoiseuille {
    LongPoiseuille {
        end_time_units: 3.0,
        ..LongPoiseuille::default()
    }
}

fn run() -> &'static CaseRun {
    static RUN: OnceLock<CaseRun> = OnceLock::new();
    RUN.get_or_init(|| {
        let run = case().run(10, &Scheme::adami()).expect("valid set-up");
        eprintln!("{}", run.summary);
        for (name, value) in &run.scalars {
            eprintln!("  {name} = {value:.4e}");
        }
        run
    })
}

fn scalar(name: &str) -> f64 {
    run()
        .scalar(name)
        .unwrap_or_else(|| panic!("scalar {name} missing"))
}

#[test]
fn poiseuille_at_reynolds_100_runs_three_diffusion_times_without_blowing_up() {
    assert!(run().outcome.is_completed(), "{:?}", run().outcome);
    let reached = scalar("reached_diffusion_times");
    assert!((reached - 3.0).abs() < 1e-9, "reached {reached} L²/ν");
    let speed = scalar("final_max_speed_over_centre_speed");
    assert!(speed < 1.5, "max speed {speed:.3} u_max");
    for name in [
        "density_diffusion",
        "shifting_coefficient",
        "background_pressure_factor",
        "density_reinitialisation_interval",
    ] {
        assert_eq!(scalar(name), 0.0, "{name}: the gate runs the plain scheme");
    }
}

#[test]
fn poiseuille_at_reynolds_100_follows_the_startup_series_within_two_percent_while_on_the_lattice() {
    // First sample, t = L²/(4ν): the particles are still on their square lattice.
    let first = run()
        .checks
        .iter()
        .find(|check| check.name == "velocity_x")
        .expect("a start-up check");
    let diffusion_time = case().diffusion_time();
    assert!((first.time / diffusion_time - 0.25).abs() < 1e-9);
    let row_spread = run()
        .profiles
        .iter()
        .find(|row| row.observable == "row_spread_over_spacing")
        .expect("row spread series");
    assert!(
        row_spread.value < 0.05,
        "rows spread {:.3} Δx",
        row_spread.value
    );
    let error = first.error.relative_l2;
    eprintln!("start-up series at L²/(4ν): {:.2} %", 100.0 * error);
    assert!(error <= 0.02, "{:.2} %", 100.0 * error);
}

#[test]
fn poiseuille_at_reynolds_100_stays_near_but_not_within_two_percent_of_the_parabola() {
    // A 2 % bound is NOT met after the lattice breaks up (measured at N = 10:
    // 21–25 % worst after two diffusion times, N = 20: 12–22 %). The gate holds what is true:
    // bounded within 30 %.
    let final_error = scalar("final_steady_relative_l2");
    let worst = scalar("worst_steady_relative_l2_after_two_diffusion_times");
    eprintln!(
        "final {:.2} %, worst after 2 L²/ν {:.2} %",
        100.0 * final_error,
        100.0 * worst
    );
    assert!(worst <= 0.3, "worst {:.2} %", 100.0 * worst);
}

#[test]
fn poiseuille_wandering_is_the_mean_profile_carried_off_by_pressure_forces_not_noise() {
    // The diagnosis, as measured properties of the run after 2 L²/ν:
    // (1) the error is in the mean profile: Δx-bin means are as far off as the particles;
    let particles = scalar("worst_steady_relative_l2_after_two_diffusion_times");
    let binned = scalar("worst_binned_steady_relative_l2_after_two_diffusion_times");
    assert!(
        binned >= 0.8 * particles,
        "binned {binned:.4} vs {particles:.4}"
    );
    // (2) the rows have mixed across the channel (a lattice has spread 0);
    let spread = scalar("worst_row_spread_over_spacing_after_two_diffusion_times");
    assert!(spread > 1.0, "row spread {spread:.3} Δx");
    // (3) the pressure pair forces carry a share of the shear stress (a lattice: none; the
    //     share swings with the pressure noise, so it is averaged over every 100th step), the
    //     kinetic flux of the particle noise next to none.
    let pressure = scalar("mean_pressure_stress_fraction_after_two_diffusion_times");
    let kinetic = scalar("mean_reynolds_stress_fraction_after_two_diffusion_times");
    eprintln!(
        "shear stress shares: pressure {:.1} %, viscous {:.1} %, kinetic {:.1} %",
        100.0 * pressure,
        100.0 * scalar("mean_viscous_stress_fraction_after_two_diffusion_times"),
        100.0 * kinetic
    );
    assert!(pressure > 0.05, "pressure share {:.1} %", 100.0 * pressure);
    assert!(
        kinetic.abs() < 0.05,
        "kinetic share {:.1} %",
        100.0 * kinetic
    );
    assert!(
        pressure > 2.0 * kinetic.abs(),
        "pressure {pressure:.4}, kinetic {kinetic:.4}"
    );
}
