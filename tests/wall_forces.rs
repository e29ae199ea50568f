//! The force the fluid exerts on a wall block (`[output.series] wall_forces = true`) against
//! the analytic wall loads: the Couette lid's drag at steady state, μ U Lx / L, and the
//! hydrostatic loads of still water, ρ0 g H W on the tank and ½ ρ0 g H² on each side wall.
//! Recording the forces changes nothing in the run.

mod common;

use std::path::Path;

/// The last row of a run's time series, as (column, value).
fn last_row(out: &Path) -> Vec<(String, f64)> {
    let series = common::read_series(out);
    let last = series.rows.last().expect("rows").clone();
    series.header.into_iter().zip(last).collect()
}

fn value(row: &[(String, f64)], name: &str) -> f64 {
    row.iter()
        .find(|(column, _)| column == name)
        .unwrap_or_else(|| panic!("no column {name}"))
        .1
}

#[test]
fn the_couette_lid_feels_the_viscous_drag_of_the_steady_profile() {
    let folder = tempfile::tempdir().expect("temp dir");
    let (with, without) = (folder.path().join("with"), folder.path().join("without"));
    for (out, extra) in [
        (
            &with,
            vec!["--set", "output.series={ every = 0.1, wall_forces = true }"],
        ),
        (&without, vec![]),
    ] {
        let output = common::run_scene("couette", out, &extra);
        assert!(
            output.status.success(),
            "{}",
            String::from_utf8_lossy(&output.stderr)
        );
    }
    let read = |out: &Path| std::fs::read_to_string(out.join("profiles.csv")).expect("profiles");
    assert!(
        read(&with) == read(&without),
        "recording the forces changed the run"
    );
    // τ = μ U / L on the lid (width Lx = 0.5 mm per unit depth), at t = 1.125 L²/ν where the
    // slowest mode is down to 1.5e-5: the fluid holds the lid back and drags the floor along.
    let drag = 1e-3 * 2.5e-5 / 1e-3 * 5e-4;
    let row = last_row(&with);
    let (lid, bottom) = (
        value(&row, "wall_force_lid_x"),
        value(&row, "wall_force_bottom_x"),
    );
    eprintln!("lid {lid:.5e}, bottom {bottom:.5e} N/m against ∓{drag:.5e}");
    assert!(
        (lid + drag).abs() <= 5e-3 * drag,
        "lid {lid:.5e} N/m, analytic {:.5e}",
        -drag
    );
    assert!(
        (bottom - drag).abs() <= 5e-3 * drag,
        "bottom {bottom:.5e} N/m, analytic {drag:.5e}"
    );
}

#[test]
fn still_water_loads_its_tank_with_the_hydrostatic_forces() {
    // The still-water scene with its tank split into a floor and two side walls (each side
    // with the corner below it), Adami walls, 15 across, 20 √(H/g).
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/still-water.toml"
    ))
    .expect("scene");
    let (start, end) = (
        text.find("[[wall]]").expect("a wall"),
        text.find("[physics]").expect("physics"),
    );
    let hydrostatic = "initial = { kind = \"hydrostatic\", surface = 1.0, floor = 0.0 }";
    let walls = format!(
        "[[wall]]\nname = \"floor\"\nlower = [0.0, \"-1 support\"]\nupper = [2.0, 0.0]\n{hydrostatic}\n\n\
         [[wall]]\nname = \"left\"\nlower = [\"-1 support\", \"-1 support\"]\nupper = [0.0, 1.25]\n{hydrostatic}\n\n\
         [[wall]]\nname = \"right\"\nlower = [2.0, \"-1 support\"]\nupper = [\"2 + 1 support\", 1.25]\n{hydrostatic}\n\n"
    );
    let scene = format!("{}{walls}{}", &text[..start], &text[end..]);
    let folder = tempfile::tempdir().expect("temp dir");
    let path = folder.path().join("tank.toml");
    std::fs::write(&path, scene).expect("write");
    let out = folder.path().join("run");
    let output = common::run_scene(
        path.to_str().expect("utf-8"),
        &out,
        &["--set", "output.series={ every = 0.1, wall_forces = true }"],
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let row = last_row(&out);
    let (density, gravity, height, width) = (1000.0, 9.81, 1.0, 2.0);
    let weight = density * gravity * height * width;
    let side = 0.5 * density * gravity * height * height;
    let vertical: f64 = ["floor", "left", "right"]
        .iter()
        .map(|wall| value(&row, &format!("wall_force_{wall}_y")))
        .sum();
    let (left, right) = (
        value(&row, "wall_force_left_x"),
        value(&row, "wall_force_right_x"),
    );
    eprintln!("tank {vertical:.1} N/m (−{weight:.1}), sides {left:.1} / {right:.1} (∓{side:.1})");
    // Measured −19 716 (+0.49 %: the column's compression adds that much mass) and ∓4 933
    // (+0.57 %).
    assert!(
        (vertical + weight).abs() <= 1e-2 * weight,
        "vertical {vertical:.1} N/m against −{weight:.1}"
    );
    assert!(
        (left + side).abs() <= 1e-2 * side && (right - side).abs() <= 1e-2 * side,
        "sides {left:.1} / {right:.1} N/m against ∓{side:.1}"
    );
}
