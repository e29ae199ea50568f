//! The heat-conduction scene (`scenes/heat-conduction.toml`): a hot layer diffusing in a
//! periodic slab against the erf solution with its images (Carslaw & Jaeger 1959) — the
//! particles' temperatures read back from profiles.csv — converging with resolution, as the
//! built-in heat-conduction case does; heat is refused where the thermal term set cannot hold.

mod common;

use std::path::Path;

use sph_cases::Scheme;
use sph_cases::hard::HeatConductionSlab;
use sph_verify::analytic::PeriodicHotLayer;

const END: f64 = 25.0;

/// The largest |T − T_exact| (K) over the particles at the end, from the run's profile rows.
fn largest_error(out: &Path) -> f64 {
    let exact = PeriodicHotLayer {
        length: 1.0,
        lower: 0.25,
        upper: 0.75,
        cold_temperature: 300.0,
        hot_temperature: 400.0,
        diffusivity: 1e-4,
    };
    let text = std::fs::read_to_string(out.join("profiles.csv")).expect("profiles.csv");
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|&h| h == name).expect(name);
    let (observable, time, x, value) = (
        column("observable"),
        column("time"),
        column("coordinate"),
        column("value"),
    );
    let mut largest: f64 = 0.0;
    let mut rows = 0;
    for line in text.lines().skip(1) {
        let fields: Vec<&str> = line.split(',').collect();
        if fields[observable] != "temperature" || fields[time].parse::<f64>().unwrap() != END {
            continue;
        }
        let (x, temperature): (f64, f64) =
            (fields[x].parse().unwrap(), fields[value].parse().unwrap());
        largest = largest.max((temperature - exact.temperature(x, END)).abs());
        rows += 1;
    }
    assert!(rows > 0, "no temperature rows at t = {END}");
    largest
}

fn run(resolution: &str) -> (tempfile::TempDir, f64) {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let output = common::run_scene(
        "scenes/heat-conduction.toml",
        &out,
        &["--resolution", resolution],
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let error = largest_error(&out);
    (folder, error)
}

#[test]
fn the_layer_diffuses_as_the_erf_solution_and_converges_with_resolution() {
    let (_coarse, coarse) = run("80");
    let (_fine, fine) = run("160");
    let order = (coarse / fine).log2();
    eprintln!("largest error 80: {coarse:.3e} K, 160: {fine:.3e} K, order {order:.2}");
    // Measured 0.073 K and 0.012 K of a 100 K jump: order 2.6.
    assert!(fine <= 0.1, "largest error {fine:.3e} K at 160 across");
    assert!(order >= 1.5, "observed order {order:.2}");
}

#[test]
fn the_scene_finds_the_built_in_case_error() {
    let (folder, scene) = run("80");
    let case = HeatConductionSlab::default()
        .run(80, &Scheme::adami())
        .expect("valid set-up");
    let built_in = case.scalar("max_error_over_jump").expect("scalar") * 100.0;
    // The same particles, terms and steps (128 of 0.125 h²/α): the same largest error.
    assert!(
        (scene - built_in).abs() <= 1e-9 * built_in,
        "scene {scene:.6e} K, case {built_in:.6e} K"
    );
    let summary = common::read_summary(&folder.path().join("run"));
    assert_eq!(summary["steps"].as_u64(), Some(case.steps));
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
