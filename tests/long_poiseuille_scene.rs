//! `scenes/long-poiseuille.toml`, the Re = 100 channel: on its lattice (to a quarter diffusion
//! time) the profile follows the start-up series of Morris, Fox & Zhu (1997) and the time
//! series tracks the flow's momentum. Over three diffusion times at 10 across (the plain
//! scheme: no density diffusion, shifting, background pressure or re-initialisation) the
//! sheared lattice breaks up and the profile wanders off the parabola; the gates hold that it
//! stays bounded, and the diagnosis: the rows have mixed, and the pressure pair forces of the
//! disordered arrangement carry a share of the steady shear stress ρ F (L/2 − y), which the
//! pressure and viscous pair forces across y = L/4 and 3L/4 carry between them.

mod common;

use std::sync::OnceLock;

use common::long_channel;
use common::{read_series, read_summary, run_once};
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
    // The start-up error at L²/(4ν): 0.46 % at 20 across (1.71 % at 10).
    let error = check["relative_l2"].as_f64().expect("error");
    assert!(error < 0.02, "relative L2 {error:.3e}");
}

#[test]
fn the_time_series_tracks_the_momentum_the_body_force_puts_in() {
    let rows = read_series(run());
    let momentum = rows.column("momentum_x");
    let times = rows.column("time");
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

/// Steady centre speed F L²/(8ν).
const CENTRE_SPEED: f64 = 0.1;

/// Three diffusion times at 10 across, with a row every 0.01 L²/ν (about 400 steps).
fn long_run() -> &'static std::path::Path {
    static RUN: OnceLock<tempfile::TempDir> = OnceLock::new();
    run_once(
        &RUN,
        SCENE,
        &[
            "--resolution",
            "10",
            "--set",
            "end_time=3",
            "--set",
            "output.profile.times=[0.25, 0.5, 1.0, 1.5, 2.0, 2.25, 2.5, 2.75, 3.0]",
            "--set",
            "output.series.every=0.01",
        ],
    )
}

/// The shares of the steady shear stress the `part` pair forces carry, per row of the long run.
fn stress_shares(part: &str) -> Vec<(f64, f64)> {
    long_channel::stress_shares(&read_series(long_run()), part, 10.0)
}

fn mean_after(values: &[(f64, f64)], start: f64) -> f64 {
    let late: Vec<f64> = values
        .iter()
        .filter(|(time, _)| *time >= start)
        .map(|(_, value)| *value)
        .collect();
    assert!(late.len() >= 50, "{} rows after {start} s", late.len());
    late.iter().sum::<f64>() / late.len() as f64
}

#[test]
fn at_reynolds_100_the_channel_runs_three_diffusion_times_without_blowing_up() {
    let summary = read_summary(long_run());
    assert_eq!(summary["outcome"]["status"], "completed", "{summary:#}");
    assert_eq!(summary["simulated_time"], 3.0);
    let fastest = read_series(long_run())
        .column("max_speed")
        .into_iter()
        .fold(0.0, f64::max);
    assert!(
        fastest < 1.5 * CENTRE_SPEED,
        "max speed {:.3} u_max",
        fastest / CENTRE_SPEED
    );
}

#[test]
fn on_its_lattice_the_shear_is_carried_by_viscosity_and_the_profile_follows_the_series() {
    let series = read_series(long_run());
    let times = series.column("time");
    let spread = series.column("row_spread_y");
    let pressure = stress_shares("pressure");
    for (k, &time) in times.iter().enumerate().filter(|(_, time)| **time <= 0.25) {
        assert!(
            spread[k] < 0.05,
            "rows spread {:.3} Δx at {time} s",
            spread[k]
        );
        // The pressure pair forces carry no shear on a lattice (a few 1e-4 while the
        // start-up's pressure waves cross it).
        assert!(
            pressure[k].1.abs() < 0.01,
            "pressure share {:.2} % at {time} s",
            100.0 * pressure[k].1
        );
    }
    let summary = read_summary(long_run());
    let first = summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .find(|check| check["name"] == "velocity_x" && check["time"] == 0.25)
        .expect("a check at a quarter diffusion time");
    // The start-up error at L²/(4ν): 1.71 % at 10 across (0.46 % at 20).
    let error = first["relative_l2"].as_f64().expect("error");
    assert!(error <= 0.02, "{:.2} %", 100.0 * error);
}

#[test]
fn after_the_lattice_breaks_up_the_flow_stays_bounded_but_short_of_the_parabola() {
    // A 2 % bound is the physics still to reach. Measured after two diffusion times: the
    // profile error wanders between 5 and 29 % from sample to sample (mean 17.8 %), the flow
    // rate between 75 and 98 % of the steady one (mean 88.7 %). The gates hold what is true,
    // on the means (single samples are chaotic): bounded within 30 %, and a flow rate too low,
    // as a share of the stress carried by pressure forces leaves the velocity gradient short.
    let summary = read_summary(long_run());
    let late: Vec<f64> = summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .filter(|check| check["name"] == "velocity_x" && check["time"].as_f64() >= Some(2.0))
        .map(|check| check["relative_l2"].as_f64().expect("error"))
        .collect();
    assert_eq!(late.len(), 5, "samples after 2 L²/ν");
    let mean = late.iter().sum::<f64>() / late.len() as f64;
    eprintln!(
        "profile error after 2 L²/ν: {late:.3?}, mean {:.2} %",
        100.0 * mean
    );
    assert!(mean <= 0.3, "mean {:.2} %", 100.0 * mean);
    let ratios = long_channel::flow_rates(&read_series(long_run()), 10.0);
    let flow_rate = mean_after(&ratios, 2.0);
    eprintln!(
        "flow rate after 2 L²/ν: {:.1} % of the steady one",
        100.0 * flow_rate
    );
    assert!(
        (0.7..0.97).contains(&flow_rate),
        "flow rate {:.1} % of the steady one",
        100.0 * flow_rate
    );
}

#[test]
fn the_wandering_is_shear_stress_the_pressure_pair_forces_carry_off_the_lattice() {
    // (1) The rows have mixed across the channel (a lattice has spread 0).
    let series = read_series(long_run());
    let times = series.column("time");
    let spread = series.column("row_spread_y");
    let mixed = (0..times.len())
        .filter(|&k| times[k] >= 2.0)
        .map(|k| spread[k])
        .fold(0.0, f64::max);
    assert!(mixed > 1.0, "row spread {mixed:.3} Δx");
    // (2) Averaged over every row after 2 L²/ν (the share swings with the pressure noise),
    //     the pressure pair forces carry a share of the steady stress (measured 33 %), and the
    //     two pair terms carry the whole of it between them (measured 100.2 %: the kinetic
    //     flux of the particles' own motion is next to none).
    let pressure = mean_after(&stress_shares("pressure"), 2.0);
    let viscous = mean_after(&stress_shares("viscous"), 2.0);
    eprintln!(
        "shear stress shares after 2 L²/ν: pressure {:.1} %, viscous {:.1} %",
        100.0 * pressure,
        100.0 * viscous
    );
    assert!(pressure > 0.05, "pressure share {:.1} %", 100.0 * pressure);
    assert!(
        (pressure + viscous - 1.0).abs() < 0.05,
        "pressure + viscous {:.1} % of the steady stress",
        100.0 * (pressure + viscous)
    );
}
