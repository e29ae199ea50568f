//! A scene's density floor (`scheme.density_floor`): in the draining tank, whose jet thins to
//! a few particles, fluid densities fall below ρ0 without it and never with it; a floor on a
//! summation density, or one that is not positive, is refused by name.

mod common;

use std::path::Path;

/// The fluid densities of the tank's snapshot at t = 0.3 s, run with `extra`.
fn fluid_densities(out: &Path, extra: &[&str]) -> Vec<f64> {
    let arguments = [&["--set", "end_time=0.3", "--snapshots", "0.3"], extra].concat();
    let output = common::run_scene("scenes/tank-drainage.toml", out, &arguments);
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
    let plain = fluid_densities(&folder.path().join("plain"), &[]);
    let floored = fluid_densities(
        &folder.path().join("floored"),
        &["--set", "scheme.density_floor=1000.0"],
    );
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
