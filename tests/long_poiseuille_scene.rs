//! `scenes/long-poiseuille.toml`, the Re = 100 channel: on its lattice (to a quarter diffusion
//! time) the profile follows the start-up series of Morris, Fox & Zhu (1997), and the time
//! series tracks the flow's momentum. (The drift after the lattice breaks up is measured by
//! the built-in case's gates.)

mod common;

use std::sync::OnceLock;

use common::{read_summary, run_once};
use sph_verify::ProfileReference;
use sph_verify::analytic::PoiseuilleStartup;

const SCENE: &str = "scenes/long-poiseuille.toml";

fn run() -> &'static std::path::Path {
    static RUN: OnceLock<tempfile::TempDir> = OnceLock::new();
    run_once(
        &RUN,
        SCENE,
        &[
            "--resolution",
            "20",
            "--set",
            "end_time=0.25",
            "--set",
            "output.profile.times=[0.125, 0.25]",
        ],
    )
}

#[test]
fn on_its_lattice_the_channel_follows_the_start_up_series_within_two_percent() {
    let summary = read_summary(run());
    let check = summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .find(|check| check["name"] == "velocity_x" && check["time"] == 0.25)
        .expect("a check at a quarter diffusion time");
    // The built-in case's start-up error at L²/(4ν): 1.71 % at 10 across, 0.46 % at 20.
    let error = check["relative_l2"].as_f64().expect("error");
    assert!(error < 0.02, "relative L2 {error:.3e}");
}

#[test]
fn the_time_series_tracks_the_momentum_the_body_force_puts_in() {
    let text = std::fs::read_to_string(run().join("timeseries.csv")).expect("timeseries.csv");
    let header: Vec<&str> = text.lines().next().expect("header").split(',').collect();
    let column = header
        .iter()
        .position(|name| *name == "momentum_x")
        .expect("momentum_x");
    let value = |line: &str, column: usize| -> f64 {
        line.split(',')
            .nth(column)
            .expect("value")
            .parse()
            .expect("number")
    };
    let momentum: Vec<f64> = text
        .lines()
        .skip(1)
        .map(|line| value(line, column))
        .collect();
    let times: Vec<f64> = text.lines().skip(1).map(|line| value(line, 0)).collect();
    // Every 0.05 s to 0.25 s, and the start; the flow accelerates from rest.
    assert_eq!(momentum.len(), 6, "{} rows", momentum.len());
    assert_eq!(momentum[0], 0.0);
    assert!(
        momentum.windows(2).take(4).all(|pair| pair[1] > pair[0]),
        "{momentum:?}"
    );
    // On the lattice (to t = 0.25 s) the momentum is the start-up series' flow rate,
    // P = ρ0 Lx ∫ u dy (Lx = 0.5 mm), within the 2 % the profile is held to (measured 0.6 % high;
    // 2.1–2.4 % at 10 across over the same times: second order, as the profile).
    let series = PoiseuilleStartup {
        width: 1e-3,
        body_force: 0.8,
        kinematic_viscosity: 1e-6,
    };
    let steps = 2000;
    for (&time, &value) in times.iter().zip(&momentum).skip(1).take(5) {
        let dy = 1e-3 / steps as f64;
        let rate: f64 = (0..steps)
            .map(|k| series.value((k as f64 + 0.5) * dy, time) * dy)
            .sum();
        let expected = 1000.0 * 5e-4 * rate;
        eprintln!("P({time}) = {value:.4e}, series {expected:.4e}");
        assert!(
            (value / expected - 1.0).abs() < 0.02,
            "P({time}) = {value:.4e}, series {expected:.4e}"
        );
    }
}
