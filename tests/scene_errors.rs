//! A scene that must not run is refused before anything is written: exit code 2 and a
//! message naming the key — unknown key, out-of-range value, wall thinner than the kernel
//! support, fluid overlapping a wall, a time step above the stability limit, an empty fluid
//! block.

use std::process::Command;

fn couette_scene() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/scenes/couette.toml"))
        .expect("scene")
}

fn assert_refused(scene: &str, extra: &[&str], names: &[&str]) {
    let folder = tempfile::tempdir().expect("temp dir");
    let path = folder.path().join("scene.toml");
    std::fs::write(&path, scene).expect("write scene");
    let out = folder.path().join("out");
    let output = Command::new(env!("CARGO_BIN_EXE_sph"))
        .args([
            "run",
            path.to_str().expect("utf-8"),
            "--resolution",
            "10",
            "--quiet",
            "--out",
        ])
        .arg(&out)
        .args(extra)
        .output()
        .expect("sph runs");
    let stderr = String::from_utf8_lossy(&output.stderr);
    assert_eq!(output.status.code(), Some(2), "{names:?}: {stderr}");
    for name in names {
        assert!(stderr.contains(name), "`{name}` not in: {stderr}");
    }
    assert!(!out.exists(), "{names:?}: output written");
}

#[test]
fn an_unknown_key_is_named() {
    let scene = couette_scene().replace("lattice = \"square\"", "latice = \"square\"");
    assert_refused(&scene, &[], &["latice", "lattice"]);
    assert_refused(
        &couette_scene(),
        &["--set", "physics.viscosity=1"],
        &["physics.viscosity", "physics.kinematic_viscosity"],
    );
}

#[test]
fn an_out_of_range_value_is_named_with_the_accepted_range() {
    let scene = couette_scene().replace("density = 1000.0", "density = -1000.0");
    assert_refused(&scene, &[], &["physics.density", "-1000", "> 0"]);
    assert_refused(
        &couette_scene(),
        &["--set", "dimension=4"],
        &["dimension", "2 or 3"],
    );
    assert_refused(
        &couette_scene(),
        &["--set", "scheme.kernel=gauss"],
        &["scheme.kernel", "gauss", "lucy"],
    );
}

#[test]
fn a_wall_thinner_than_the_kernel_support_is_refused() {
    // Quintic spline at h = Δx has support 3 Δx; two layers are too thin.
    let scene = couette_scene().replace(
        "lower = [0.0, \"-1 support\"]\nupper = [\"inf\", 0.0]",
        "lower = [0.0, \"-2 dx\"]\nupper = [\"inf\", 0.0]",
    );
    assert_ne!(scene, couette_scene(), "the bottom wall was edited");
    assert_refused(
        &scene,
        &[],
        &["wall[0]", "bottom", "kernel support", "3 dx"],
    );
}

#[test]
fn fluid_overlapping_a_wall_is_refused() {
    let scene = couette_scene().replace(
        "lower = [0.0, 0.0]\nupper = [\"inf\", 1e-3]",
        "lower = [0.0, \"-2 dx\"]\nupper = [\"inf\", 1e-3]",
    );
    assert_ne!(scene, couette_scene(), "the fluid block was edited");
    assert_refused(&scene, &[], &["fluid[0]", "overlaps wall[0]"]);
}

#[test]
fn a_time_step_above_the_stability_limit_is_refused() {
    let scene = couette_scene().replace(
        "time_step = { kind = \"adaptive\", acoustic = 0.25, viscous = 0.125, force = 0.25 }",
        "time_step = { kind = \"fixed\", dt = 0.01 }",
    );
    assert_ne!(scene, couette_scene(), "the time step was edited");
    assert_refused(
        &scene,
        &[],
        &["scheme.time_step", "Viscous", "stability limit"],
    );
}

#[test]
fn an_empty_fluid_block_is_refused() {
    let scene = couette_scene().replace(
        "lower = [0.0, 0.0]\nupper = [\"inf\", 1e-3]",
        "lower = [0.0, 0.0]\nupper = [\"inf\", 1e-5]",
    );
    assert_refused(&scene, &[], &["fluid[0]", "holds no particle"]);
}

fn sod_scene() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/sod-shock-tube.toml"
    ))
    .expect("scene")
}

#[test]
fn a_gas_without_its_constants_or_with_a_liquids_is_refused_with_the_key_named() {
    let gas = sod_scene();
    assert_refused(
        &gas,
        &["--set", "physics.equation_of_state.sound_speed=1.0"],
        &["physics.equation_of_state.sound_speed", "ideal gas"],
    );
    assert_refused(
        &gas,
        &["--set", "physics.equation_of_state.adiabatic_index=1.0"],
        &["physics.equation_of_state.adiabatic_index", "γ > 1"],
    );
    assert_refused(
        &gas.replacen("pressure = 0.1\n", "", 1),
        &[],
        &["fluid[1].pressure", "missing"],
    );
    assert_refused(
        &gas,
        &["--set", "physics.kinematic_viscosity=1e-3"],
        &["physics.kinematic_viscosity", "thermal term set"],
    );
    assert_refused(
        &gas,
        &["--set", "fluid[1].spacing=[\"-1 dx\", \"1 dx\"]"],
        &["fluid[1].spacing[0]", "positive"],
    );
    // A liquid's block takes no pressure; a bound names a check the reference makes.
    assert_refused(
        &couette_scene(),
        &["--set", "fluid[0].pressure=1.0"],
        &["fluid[0].pressure", "ideal gas"],
    );
    assert_refused(
        &gas.replace("bounds.pressure =", "bounds.energy ="),
        &[],
        &[
            "output.field.bounds.energy",
            "density, velocity_x, pressure",
        ],
    );
}

#[test]
fn series_diagnostics_and_density_reinitialisation_are_refused_where_they_cannot_hold() {
    let couette = couette_scene();
    let series = "output.series={ every = 0.1, row_spread = 0 }";
    assert_refused(
        &couette,
        &["--set", series],
        &["output.series.row_spread", "not periodic"],
    );
    assert_refused(
        &couette,
        &[
            "--set",
            "output.series={ every = 0.1, planes = { normal = 2, at = [0.5e-3] } }",
        ],
        &["output.series.planes.normal", "0 … 1"],
    );
    assert_refused(
        &couette,
        &[
            "--set",
            "output.series={ every = 0.1, planes = { normal = 1, at = [] } }",
        ],
        &["output.series.planes.at", "one or more"],
    );
    assert_refused(
        &couette,
        &["--set", "scheme.density_reinitialisation={ every = 0 }"],
        &["scheme.density_reinitialisation.every", "≥ 1"],
    );
    assert_refused(
        &couette,
        &[
            "--set",
            "scheme.density_method=summation",
            "--set",
            "scheme.density_reinitialisation={ every = 20 }",
        ],
        &["scheme.density_reinitialisation", "continuity"],
    );
}

#[test]
fn the_transport_velocity_is_refused_without_a_positive_background_pressure_or_kick_drift_kick_and_it_and_the_kernel_gradient_correction_for_a_gas()
 {
    let couette = couette_scene();
    for pressure in ["0.0", "-1.0"] {
        assert_refused(
            &couette,
            &[
                "--set",
                &format!("scheme.transport_velocity={{ background_pressure = {pressure} }}"),
            ],
            &["scheme.transport_velocity.background_pressure", "ρ0 c0²"],
        );
    }
    assert_refused(
        &couette,
        &[
            "--set",
            "scheme.transport_velocity={ background_pressure = 1000.0 }",
            "--set",
            "scheme.integrator=predictor-corrector",
        ],
        &[
            "scheme.transport_velocity",
            "predictor-corrector",
            "kick-drift-kick",
        ],
    );
    assert_refused(
        &sod_scene(),
        &[
            "--set",
            "scheme.transport_velocity={ background_pressure = 1000.0 }",
        ],
        &["scheme.transport_velocity", "thermal term set"],
    );
    assert_refused(
        &sod_scene(),
        &["--set", "scheme.kernel_gradient_correction=true"],
        &["scheme.kernel_gradient_correction", "thermal term set"],
    );
}
