//! Gates for the tank drainage (paper §3.3) against Torricelli's law, at two resolutions.

use std::sync::OnceLock;

use sph_cases::{CaseRun, Scheme, TankDrainage};

fn run(resolution: usize) -> &'static CaseRun {
    static COARSE: OnceLock<CaseRun> = OnceLock::new();
    static FINE: OnceLock<CaseRun> = OnceLock::new();
    let cell = if resolution == 21 { &COARSE } else { &FINE };
    cell.get_or_init(|| {
        let run = TankDrainage::default()
            .run(resolution, &Scheme::adami())
            .expect("valid set-up");
        assert!(
            run.outcome.is_completed(),
            "N={resolution}: {:?}",
            run.outcome
        );
        run
    })
}

const RESOLUTIONS: [usize; 2] = [21, 42];

#[test]
fn fluid_left_plus_fluid_removed_equals_the_initial_count_at_every_step() {
    for n in RESOLUTIONS {
        let run = run(n);
        assert_eq!(run.scalar("particle_count_conserved"), Some(1.0), "N={n}");
        let removed = run.scalar("removed_particles").unwrap();
        assert!(
            removed > 0.5 * run.summary.fluid_particles as f64,
            "N={n}: only {removed} drained"
        );
    }
}

#[test]
fn drainage_follows_torricelli_within_one_and_a_half_percent_with_the_fitted_discharge_coefficient()
{
    for n in RESOLUTIONS {
        let run = run(n);
        let rms = run.scalar("fit_rms_residual_over_initial_head").unwrap();
        let cd = run.scalar("discharge_coefficient").unwrap();
        eprintln!(
            "N={n}: Cd = {cd:.4}, rms gap {:.3} % of y0, {} steps, {:.1} s",
            100.0 * rms,
            run.steps,
            run.wall_seconds
        );
        assert!(
            rms <= 0.015,
            "N={n}: rms gap {:.2} % of y0 (Cd = {cd:.3})",
            100.0 * rms
        );
        // A physical slot at this jet Reynolds number (~14) discharges with Cd ≈ 0.5–0.7.
        assert!((0.3..=0.8).contains(&cd), "N={n}: Cd = {cd:.3}");
    }
}

#[test]
fn tank_drains_to_the_hole_with_no_water_left_on_the_walls() {
    for n in RESOLUTIONS {
        let run = run(n);
        assert_eq!(
            run.scalar("stuck_particles"),
            Some(0.0),
            "N={n}: particles above the pool + 2Δx"
        );
        assert_eq!(
            run.scalar("penetrated_particles"),
            Some(0.0),
            "N={n}: particles inside a wall"
        );
        let left = run.scalar("remaining_in_tank").unwrap();
        let spacing = 1.05e-3 / n as f64;
        let pool_height = left * spacing * spacing / 1.05e-3;
        assert!(
            pool_height <= 1e-4,
            "N={n}: pool {pool_height:.2e} m above the hole top"
        );
    }
}
