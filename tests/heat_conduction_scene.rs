//! The heat-conduction scene (`scenes/heat-conduction.toml`): a hot layer diffusing in a
//! periodic slab against the erf solution with its images (Carslaw & Jaeger 1959) — the
//! particles' temperatures read back from profiles.csv — converging with resolution; heat is
//! refused where the thermal term set cannot hold.

mod common;

use std::sync::OnceLock;

use sph_verify::analytic::PeriodicHotLayer;
use sph_verify::convergence::least_squares_order;

const END: f64 = 25.0;
const RESOLUTIONS: [usize; 3] = [40, 80, 160];
const EXACT: PeriodicHotLayer = PeriodicHotLayer {
    length: 1.0,
    lower: 0.25,
    upper: 0.75,
    cold_temperature: 300.0,
    hot_temperature: 400.0,
    diffusivity: 1e-4,
};

/// At the end of a run: the largest |T − T_exact| (K) over the particles, and the relative L2
/// of the temperature excess T − T_cold over the particles within 6 √(αt) of a front (where
/// the layer has changed), from the run's profile rows.
#[derive(Debug, Clone, Copy)]
struct Errors {
    largest: f64,
    excess_relative_l2: f64,
}

fn errors(text: &str) -> Errors {
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|&h| h == name).expect(name);
    let (observable, time, x, value) = (
        column("observable"),
        column("time"),
        column("coordinate"),
        column("value"),
    );
    let zone = 6.0 * (EXACT.diffusivity * END).sqrt();
    let (mut largest, mut error, mut norm, mut rows) = (0.0f64, 0.0, 0.0, 0);
    for line in text.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        if fields[observable] != "temperature" || fields[time].parse::<f64>().unwrap() != END {
            continue;
        }
        let (x, temperature): (f64, f64) =
            (fields[x].parse().unwrap(), fields[value].parse().unwrap());
        let exact = EXACT.temperature(x, END);
        largest = largest.max((temperature - exact).abs());
        if (x - EXACT.lower).abs() <= zone || (x - EXACT.upper).abs() <= zone {
            error += (temperature - exact).powi(2);
            norm += (exact - EXACT.cold_temperature).powi(2);
        }
        rows += 1;
    }
    assert!(rows > 0, "no temperature rows at t = {END}");
    Errors {
        largest,
        excess_relative_l2: (error / norm).sqrt(),
    }
}

/// The scene's errors at each of [`RESOLUTIONS`] (run once per test binary).
fn runs() -> &'static [Errors; 3] {
    static RUNS: OnceLock<[Errors; 3]> = OnceLock::new();
    RUNS.get_or_init(|| {
        RESOLUTIONS.map(|n| {
            let folder = tempfile::tempdir().expect("temp dir");
            let out = folder.path().join("run");
            let output =
                common::run_scene("heat-conduction", &out, &["--resolution", &n.to_string()]);
            assert!(
                output.status.success(),
                "{}",
                String::from_utf8_lossy(&output.stderr)
            );
            let found =
                errors(&std::fs::read_to_string(out.join("profiles.csv")).expect("profiles.csv"));
            eprintln!("N = {n}: {found:?}");
            found
        })
    })
}

#[test]
fn the_layer_diffuses_as_the_erf_solution_within_a_thousandth_of_the_jump() {
    // Measured 0.073 K and 0.012 K of a 100 K jump at 80 and 160 across: order 2.6.
    let [_, coarse, fine] = runs().map(|errors| errors.largest);
    assert!(fine <= 0.1, "largest error {fine:.3e} K at 160 across");
    let order = (coarse / fine).log2();
    assert!(order >= 1.5, "observed order {order:.2} (80 → 160)");
}

#[test]
fn the_temperature_excess_is_within_one_percent_and_converges_at_order_one_and_a_half() {
    let errors = runs().map(|errors| errors.excess_relative_l2);
    let finest = errors[2];
    assert!(
        finest <= 0.01,
        "relative L2 of the excess {finest:.3e} at 160"
    );
    let spacings = RESOLUTIONS.map(|n| 1.0 / n as f64);
    let order = least_squares_order(&spacings, &errors).expect("three positive errors");
    assert!(order >= 1.5, "observed order {order:.2}: errors {errors:?}");
}

#[test]
fn heat_is_refused_without_temperatures_or_with_terms_the_thermal_set_lacks() {
    let folder = tempfile::tempdir().expect("temp dir");
    for (set, key) in [
        (
            "fluid[1]={ lower = [0.25, 0.0], upper = [0.75, \"inf\"] }",
            "fluid[1].temperature",
        ),
        (
            "physics.kinematic_viscosity=1e-6",
            "physics.kinematic_viscosity",
        ),
        (
            "scheme.density_diffusion={ delta = 0.1 }",
            "scheme.density_diffusion",
        ),
        (
            "physics.heat.conductivity=-1.0",
            "physics.heat.conductivity",
        ),
    ] {
        let output = common::run_scene(
            "scenes/heat-conduction.toml",
            &folder.path().join("r"),
            &["--set", set],
        );
        assert_eq!(output.status.code(), Some(2), "{set}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(stderr.contains(key), "{set}: {stderr}");
    }
    // Without heat, a temperature and a missing pressure gradient mean nothing.
    let output = common::run_scene(
        "scenes/couette.toml",
        &folder.path().join("c"),
        &["--set", "scheme.pressure_gradient=false"],
    );
    assert_eq!(output.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&output.stderr).contains("scheme.pressure_gradient"));
}
