//! Gates for the tank drainage (paper §3.3, `scenes/tank-drainage.toml`) against Torricelli's
//! law with a fitted discharge coefficient, at 21 and 42 across.

mod common;

use std::sync::OnceLock;

const RESOLUTIONS: [usize; 2] = [21, 42];

/// The scene's summary at `resolution` (run once per test binary).
fn run(resolution: usize) -> &'static serde_json::Value {
    static RUNS: OnceLock<Vec<(tempfile::TempDir, serde_json::Value)>> = OnceLock::new();
    let runs = RUNS.get_or_init(|| {
        RESOLUTIONS
            .iter()
            .map(|n| {
                let folder = tempfile::tempdir().expect("temp dir");
                let out = folder.path().join("run");
                let output =
                    common::run_scene("tank-drainage", &out, &["--resolution", &n.to_string()]);
                assert!(
                    output.status.success(),
                    "N={n}: {}",
                    String::from_utf8_lossy(&output.stderr)
                );
                let summary = common::read_summary(&out);
                assert_eq!(summary["outcome"]["status"], "completed", "N={n}");
                (folder, summary)
            })
            .collect()
    });
    &runs[RESOLUTIONS
        .iter()
        .position(|&n| n == resolution)
        .expect("a gated resolution")]
    .1
}

/// The summary's scalar `name` at `resolution`.
fn scalar(resolution: usize, name: &str) -> f64 {
    common::scalar(run(resolution), name)
        .unwrap_or_else(|| panic!("N={resolution}: no scalar {name}"))
}

#[test]
fn fluid_left_plus_fluid_removed_equals_the_initial_count_at_every_step() {
    for n in RESOLUTIONS {
        assert_eq!(scalar(n, "particle_count_conserved"), 1.0, "N={n}");
        let removed = scalar(n, "removed_particles");
        let fluid = run(n)["particles"]["fluid"].as_f64().expect("count");
        assert!(removed > 0.5 * fluid, "N={n}: only {removed} drained");
    }
}

#[test]
fn drainage_follows_torricelli_within_one_and_a_half_percent_with_the_fitted_discharge_coefficient()
{
    for n in RESOLUTIONS {
        let rms = scalar(n, "fit_rms_residual_over_initial_head");
        let cd = scalar(n, "discharge_coefficient");
        eprintln!("N={n}: Cd = {cd:.4}, rms gap {:.3} % of y0", 100.0 * rms);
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
fn discharge_coefficient_falls_with_the_head_as_a_low_reynolds_number_orifice_does() {
    // The jet Reynolds number √(2gy)·hole/ν falls from 14 to 6 over the fitted heads, and an
    // orifice's coefficient at such Reynolds numbers rises with it (viscous losses grow as it
    // falls): one Cd for the whole drain leaves a residual that refinement does not remove.
    for n in RESOLUTIONS {
        let third = |name: &str| scalar(n, &format!("discharge_coefficient_{name}_third"));
        let (upper, middle, lower) = (third("upper"), third("middle"), third("lower"));
        let whole = scalar(n, "discharge_coefficient");
        eprintln!("N={n}: Cd {upper:.3} / {middle:.3} / {lower:.3} by thirds, {whole:.3} fitted");
        assert!(
            upper > middle && middle > lower,
            "N={n}: {upper} {middle} {lower}"
        );
        assert!(
            lower < whole && whole < upper,
            "N={n}: {whole} not within the thirds'"
        );
    }
}

#[test]
fn tank_drains_to_the_hole_with_no_water_left_on_the_walls() {
    // A no-slip wall keeps Jeffreys's draining film, √(ν z/(g t)) thick: at the end (0.6 s)
    // 12 µm at the pool, half a spacing at 42 across and a quarter at 21, too thin for a
    // particle to stand for; so nothing may stay on a wall here, and never more than the film.
    for n in RESOLUTIONS {
        let film = scalar(n, "wall_film_particles");
        let jeffreys = scalar(n, "wall_film_jeffreys_particles");
        assert!(
            film <= jeffreys,
            "N={n}: {film} particles on the walls, Jeffreys's film holds {jeffreys:.1}"
        );
        assert_eq!(
            scalar(n, "stuck_particles"),
            0.0,
            "N={n}: particles more than 2Δx above their column's level"
        );
        assert_eq!(
            scalar(n, "penetrated_particles"),
            0.0,
            "N={n}: particles inside a wall"
        );
        let left = scalar(n, "remaining_in_tank");
        let spacing = 1.05e-3 / n as f64;
        let pool_height = left * spacing * spacing / 1.05e-3;
        assert!(
            pool_height <= 1e-4,
            "N={n}: pool {pool_height:.2e} m above the hole top"
        );
    }
}

#[test]
fn the_summary_writes_its_scalars_as_an_object_with_particle_counts_as_integers() {
    let scalars = &run(RESOLUTIONS[0])["scalars"];
    for count in [
        "removed_particles",
        "stuck_particles",
        "penetrated_particles",
        "remaining_in_tank",
    ] {
        assert!(scalars[count].is_u64(), "{count}: {}", scalars[count]);
    }
    assert!(scalars["discharge_coefficient"].is_f64());
}
