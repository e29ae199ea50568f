//! The still-water scene (`scenes/still-water.toml`): a column at rest stays at rest — its RMS
//! speed, from the kinetic energy the time series records, stays below 1 % of √(gH) after the
//! first √(H/g), the bound the built-in still-water case sets on its spurious speed — and
//! hydrostatic δ-SPH is a scene option, refused without a body force.

mod common;

use std::path::Path;
use std::process::Output;

const HEIGHT: f64 = 1.0;
const WIDTH: f64 = 2.0;
const GRAVITY: f64 = 9.81;
const DENSITY: f64 = 1000.0;

fn run(out: &Path, extra: &[&str]) -> Output {
    common::run_scene("scenes/still-water.toml", out, extra)
}

fn summary(out: &Path) -> serde_json::Value {
    common::read_summary(out)
}

#[test]
fn a_column_of_water_at_rest_stays_at_rest_for_twenty_time_units() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let output = run(&out, &[]);
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    assert_eq!(summary(&out)["outcome"]["status"], "completed");
    let text = std::fs::read_to_string(out.join("timeseries.csv")).expect("timeseries.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let column = |name: &str| header.iter().position(|&h| h == name).expect(name);
    let (time, energy) = (column("time"), column("kinetic_energy"));
    let unit = (HEIGHT / GRAVITY).sqrt();
    let speed_unit = (GRAVITY * HEIGHT).sqrt();
    // The fluid's mass is at least ρ0 W H (the column is compressed below its surface), so
    // √(2 E / ρ0 W H) bounds its RMS speed from above.
    let mut rows = 0;
    let mut last_time = 0.0;
    for line in lines {
        let fields: Vec<f64> = line
            .split(',')
            .map(|field| field.parse().unwrap_or(f64::NAN))
            .collect();
        last_time = fields[time];
        if fields[time] < unit {
            continue;
        }
        rows += 1;
        let rms = (2.0 * fields[energy] / (DENSITY * WIDTH * HEIGHT)).sqrt();
        assert!(
            rms <= 1e-2 * speed_unit,
            "t = {:.3} √(H/g): RMS speed {:.3e} √(gH)",
            fields[time] / unit,
            rms / speed_unit
        );
    }
    assert!(rows >= 50, "{rows} rows after the first √(H/g)");
    assert!(
        (last_time / unit - 20.0).abs() < 0.01,
        "ends at {last_time} s"
    );
}

#[test]
fn hydrostatic_density_diffusion_is_a_scene_option() {
    let folder = tempfile::tempdir().expect("temp dir");
    let out = folder.path().join("run");
    let output = run(
        &out,
        &[
            "--set",
            "scheme.density_diffusion={ delta = 0.1, hydrostatic = true }",
            "--set",
            "end_time=0.05",
        ],
    );
    assert!(
        output.status.success(),
        "{}",
        String::from_utf8_lossy(&output.stderr)
    );
    let remarks = summary(&out)["remarks"].to_string();
    let terms = remarks
        .split("scene terms: ")
        .nth(1)
        .expect("the scene's terms in the remarks");
    let names: Vec<&str> = terms
        .split('"')
        .next()
        .expect("one remark")
        .split(", ")
        .map(str::trim)
        .collect();
    assert!(
        names.contains(&"hydrostatic-density-diffusion"),
        "{names:?}"
    );
    assert!(!names.contains(&"density-diffusion"), "{names:?}");
}

#[test]
fn hydrostatic_density_diffusion_without_a_body_force_is_refused_by_name() {
    let folder = tempfile::tempdir().expect("temp dir");
    let output = run(
        &folder.path().join("run"),
        &[
            "--set",
            "scheme.density_diffusion={ delta = 0.1, hydrostatic = true }",
            "--set",
            "physics.body_force=[0.0, 0.0]",
        ],
    );
    assert_eq!(output.status.code(), Some(2));
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("scheme.density_diffusion.hydrostatic"),
        "{message}"
    );
    assert!(message.contains("fix:"), "{message}");
}
