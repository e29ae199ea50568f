//! A scene's density floor (`scheme.density_floor`): in the draining tank, whose jet thins to
//! a few particles, fluid densities fall below ρ0 without it (the shipped scene with its floor
//! line removed) and never with it (the shipped scene); a floor on a summation density, or one
//! that is not positive, is refused by name.

mod common;

use std::path::Path;

/// The fluid densities of the tank's snapshot at t = 0.3 s of the scene at `scene`.
fn fluid_densities(scene: &str, out: &Path) -> Vec<f64> {
    let arguments = ["--set", "end_time=0.3", "--snapshots", "0.3"];
    let output = common::run_scene(scene, out, &arguments);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let dump = std::fs::read_to_string(out.join("snapshots/snapshot-t0.3.dump")).expect("dump");
    let atoms = dump.split("ITEM: ATOMS").nth(1).expect("atoms");
    // id type x y z vx vy vz rho; type 1 is fluid.
    atoms
        .lines()
        .skip(1)
        .map(|line| line.split_whitespace().collect::<Vec<_>>())
        .filter(|fields| fields[1] == "1")
        .map(|fields| fields[8].parse().expect("density"))
        .collect()
}

#[test]
fn the_density_floor_keeps_every_fluid_particle_at_or_above_it() {
    let folder = tempfile::tempdir().expect("temp dir");
    let shipped = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/tank-drainage.toml");
    let text = std::fs::read_to_string(&shipped).expect("the tank scene");
    let floor_line = "density_floor = 1000.0\n";
    assert!(
        text.contains(floor_line),
        "the shipped tank floors its density"
    );
    let unfloored = folder.path().join("tank-without-floor.toml");
    std::fs::write(&unfloored, text.replace(floor_line, "")).expect("written");
    let plain = fluid_densities(
        unfloored.to_str().expect("path"),
        &folder.path().join("plain"),
    );
    let floored = fluid_densities("scenes/tank-drainage.toml", &folder.path().join("floored"));
    // Measured: 2 of 42 fluid particles below ρ0 (998.9 kg/m² the lowest) without the floor.
    assert!(
        plain.iter().any(|&density| density < 1000.0),
        "no density below ρ0 without the floor: the test shows nothing"
    );
    assert!(!floored.is_empty());
    assert!(
        floored.iter().all(|&density| density >= 1000.0),
        "lowest {}",
        floored.iter().copied().fold(f64::INFINITY, f64::min)
    );
}

#[test]
fn a_floor_on_a_summation_density_or_below_zero_is_refused() {
    let folder = tempfile::tempdir().expect("temp dir");
    for extra in [
        &["--set", "scheme.density_floor=-1.0"][..],
        &[
            "--set",
            "scheme.density_floor=1000.0",
            "--set",
            "scheme.density_method=\"summation\"",
        ][..],
    ] {
        let output =
            common::run_scene("scenes/tank-drainage.toml", &folder.path().join("r"), extra);
        assert_eq!(output.status.code(), Some(2), "{extra:?}");
        let stderr = String::from_utf8_lossy(&output.stderr);
        assert!(
            stderr.contains("scheme.density_floor"),
            "{extra:?}: {stderr}"
        );
    }
}
