//! Still water (`scenes/still-water.toml`): a column at rest in an open tank for 20 √(H/g),
//! with Adami walls and with fixed wall particles. The exact solution is rest with the
//! hydrostatic pressure; the gates hold the scheme's spurious flow to it: the largest speed
//! below 1 % of √(gH) after the first √(H/g), the pressure below the top three rows within 2 %
//! (relative L2; recomputed here at the end from the particles' densities), and no growth of
//! the kinetic energy. Hydrostatic δ-SPH is a scene option, refused without a body force.

mod common;

use std::path::Path;
use std::process::Output;
use std::sync::OnceLock;

const HEIGHT: f64 = 1.0;
const GRAVITY: f64 = 9.81;
const DENSITY: f64 = 1000.0;
const SOUND_SPEED: f64 = 31.32;
const TREATMENTS: [&str; 2] = ["adami", "fixed-particles"];

fn run(out: &Path, extra: &[&str]) -> Output {
    common::run_scene("scenes/still-water.toml", out, extra)
}

fn summary(out: &Path) -> serde_json::Value {
    common::read_summary(out)
}

/// √(H/g), s.
fn time_unit() -> f64 {
    (HEIGHT / GRAVITY).sqrt()
}

/// The scene's run with each wall treatment (run once per test binary), with a snapshot at
/// the end.
fn runs() -> &'static Vec<(tempfile::TempDir, &'static str)> {
    static RUNS: OnceLock<Vec<(tempfile::TempDir, &'static str)>> = OnceLock::new();
    RUNS.get_or_init(|| {
        TREATMENTS
            .iter()
            .map(|&treatment| {
                let folder = tempfile::tempdir().expect("temp dir");
                let wall = format!("scheme.wall_treatment={treatment}");
                let end = format!("{}", 20.0 * time_unit());
                let output = run(
                    &folder.path().join("run"),
                    &["--set", &wall, "--snapshots", &end],
                );
                assert!(
                    output.status.success(),
                    "{treatment}: {}",
                    String::from_utf8_lossy(&output.stderr)
                );
                (folder, treatment)
            })
            .collect()
    })
}

/// The time series of a run: (t / √(H/g), kinetic energy, largest speed / √(gH)).
fn series(out: &Path) -> Vec<(f64, f64, f64)> {
    let series = common::read_series(out);
    let speed = series.column("max_speed");
    series
        .column("time")
        .into_iter()
        .zip(series.column("kinetic_energy"))
        .zip(speed)
        .map(|((time, energy), speed)| {
            (
                time / time_unit(),
                energy,
                speed / (GRAVITY * HEIGHT).sqrt(),
            )
        })
        .collect()
}

#[test]
fn still_water_runs_to_twenty_time_units_with_both_wall_treatments() {
    for (folder, treatment) in runs() {
        let out = folder.path().join("run");
        assert_eq!(
            summary(&out)["outcome"]["status"],
            "completed",
            "{treatment}"
        );
        let last = series(&out).last().expect("rows").0;
        assert!(
            (last - 20.0).abs() < 0.01,
            "{treatment}: ends at {last} √(H/g)"
        );
    }
}

#[test]
fn the_largest_speed_stays_below_one_percent_of_sqrt_gh_after_the_first_time_unit() {
    // Sampled every 0.1 √(H/g) (measured 2.9e-3 Adami, 1.2e-3 fixed particles).
    for (folder, treatment) in runs() {
        let rows = series(&folder.path().join("run"));
        let settled: Vec<_> = rows.iter().filter(|row| row.0 >= 1.0).collect();
        assert!(settled.len() >= 150, "{treatment}: {} rows", settled.len());
        let largest = settled.iter().map(|row| row.2).fold(0.0, f64::max);
        assert!(
            largest <= 1e-2,
            "{treatment}: max |v| = {largest:.3e} √(gH)"
        );
    }
}

#[test]
fn pressure_is_hydrostatic_within_two_percent_below_the_top_three_layers() {
    for (folder, treatment) in runs() {
        let out = folder.path().join("run");
        let summary = summary(&out);
        // The scene's gate at every √(H/g) from the first (measured worst 0.75 % / 1.09 %).
        let checks = summary["checks"].as_array().expect("checks");
        assert_eq!(checks.len(), 20, "{treatment}");
        for check in checks {
            assert_eq!(check["gate"]["passed"], true, "{treatment}: {check}");
        }
        // At the end, recomputed from the snapshot's densities through Tait: p = B((ρ/ρ0)^7
        // − 1), B = ρ0 c0²/7, against ρ0 g (H − y), over the fluid below H − 3 Δx.
        let spacing = HEIGHT / summary["resolution"].as_f64().expect("N");
        let snapshots = out.join("snapshots");
        let dump = std::fs::read_dir(&snapshots)
            .expect("snapshots")
            .filter_map(|entry| entry.ok().map(|entry| entry.path()))
            .find(|path| path.extension().is_some_and(|ext| ext == "dump"))
            .expect("a dump");
        let text = std::fs::read_to_string(dump).expect("dump");
        let atoms = text.split("ITEM: ATOMS").nth(1).expect("atoms");
        let stiffness = DENSITY * SOUND_SPEED * SOUND_SPEED / 7.0;
        let (mut error, mut norm) = (0.0, 0.0);
        for line in atoms.lines().skip(1) {
            let fields: Vec<f64> = line
                .split_whitespace()
                .map(|field| field.parse().expect("number"))
                .collect();
            let (kind, y, density) = (fields[1], fields[3], fields[8]);
            if kind != 1.0 || y >= HEIGHT - 3.0 * spacing {
                continue;
            }
            let pressure = stiffness * ((density / DENSITY).powi(7) - 1.0);
            let exact = DENSITY * GRAVITY * (HEIGHT - y);
            error += (pressure - exact).powi(2);
            norm += exact.powi(2);
        }
        let relative = (error / norm).sqrt();
        let tool = checks.last().expect("last")["relative_l2"]
            .as_f64()
            .expect("number");
        assert!(relative <= 0.02, "{treatment}: {relative:.4}");
        assert!(
            (relative - tool).abs() <= 1e-9 * tool,
            "{treatment}: recomputed {relative}, the tool says {tool}"
        );
    }
}

#[test]
fn kinetic_energy_in_the_second_half_stays_below_the_start_up_peak_and_does_not_grow() {
    // The first-half peak is the start-up transient (the lattice's free surface is not in SPH
    // balance); the second half's must stay below it, and its e-folding rate (least squares of
    // ln E against t / √(H/g)) must not be positive beyond two standard errors. At h = Δx the
    // square lattice's sliding-rows mode grows (+0.24 ± 0.01 per √(H/g), Adami walls); at
    // h = 1.25 Δx it is stable (`sph_verify::lattice_stability`).
    for (folder, treatment) in runs() {
        let rows = series(&folder.path().join("run"));
        let peak = |from: f64, to: f64| {
            rows.iter()
                .filter(|row| row.0 >= from && row.0 <= to)
                .map(|row| row.1)
                .fold(0.0, f64::max)
        };
        let (first, second) = (peak(1.0, 10.0), peak(10.0, 20.0));
        assert!(
            second <= first,
            "{treatment}: second-half peak {:.3} × the first-half peak",
            second / first
        );
        let late: Vec<(f64, f64)> = rows
            .iter()
            .filter(|row| row.0 > 10.0)
            .map(|row| (row.0, row.1.max(f64::MIN_POSITIVE).ln()))
            .collect();
        let (rate, noise) = common::least_squares_slope(&late);
        eprintln!("{treatment}: ln E rate {rate:+.3} ± {noise:.3} per √(H/g)");
        assert!(
            rate <= 2.0 * noise,
            "{treatment}: ln E grows {rate:+.3} ± {noise:.3} per √(H/g)"
        );
    }
}

#[test]
fn the_scenes_smoothing_ratio_is_inside_the_stable_band_of_the_square_lattice() {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenes/still-water.toml"
    ))
    .expect("scene");
    let scene: toml::Table = toml::from_str(&text).expect("TOML");
    let ratio = scene["scheme"]["smoothing_ratio"].as_float().expect("h/dx");
    assert_eq!(scene["scheme"]["kernel"].as_str(), Some("quintic-spline"));
    let kernel = sph_core::kernel::QuinticSpline::new(ratio);
    let (least, _) =
        sph_verify::lattice_stability::least_square_lattice_transverse_stiffness(&kernel, 1.0, 32);
    assert!(least >= 0.0, "h/Δx = {ratio}: least stiffness {least:.3e}");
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
            "--set",
            "output.field.times=[0.05]",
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
fn hydrostatic_density_diffusion_or_a_hydrostatic_column_without_a_body_force_is_refused_by_name() {
    let folder = tempfile::tempdir().expect("temp dir");
    // The Couette channel has no body force.
    let output = common::run_scene(
        "couette",
        &folder.path().join("run"),
        &[
            "--set",
            "scheme.density_diffusion={ delta = 0.1, hydrostatic = true }",
        ],
    );
    assert_eq!(output.status.code(), Some(2));
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(
        message.contains("scheme.density_diffusion.hydrostatic"),
        "{message}"
    );
    assert!(message.contains("fix:"), "{message}");
    let output = run(
        &folder.path().join("run"),
        &["--set", "physics.body_force=[0.0, 0.0]"],
    );
    assert_eq!(output.status.code(), Some(2));
    let message = String::from_utf8_lossy(&output.stderr);
    assert!(message.contains("fluid[0].initial.kind"), "{message}");
    assert!(message.contains("physics.body_force"), "{message}");
}
