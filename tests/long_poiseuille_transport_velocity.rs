//! `scenes/long-poiseuille-transport-velocity.toml`: the Re = 100 channel for 10 diffusion
//! times with the transport-velocity formulation and δ-SPH. Against the start-up series of
//! Morris, Fox & Zhu (1997), which is the steady parabola u = F y (L − y)/(2ν) after 2 L²/ν:
//! at 20 across the profile stays within 2 % over the whole run, the flow rate stays at the
//! steady one (the transport velocity's known trap is a flow that slowly loses or gains it),
//! the arrangement stays ordered with no shear carried by the pressure pair forces, and the
//! error falls with resolution from 10 to 20 across.

mod common;

use std::sync::OnceLock;

use common::long_channel::{flow_rates, stress_shares};
use common::{read_series, read_summary, run_once};

const SCENE: &str = "scenes/long-poiseuille-transport-velocity.toml";

fn run(resolution: usize) -> &'static std::path::Path {
    static COARSE: OnceLock<tempfile::TempDir> = OnceLock::new();
    static FINE: OnceLock<tempfile::TempDir> = OnceLock::new();
    let cell = match resolution {
        10 => &COARSE,
        20 => &FINE,
        _ => unreachable!("runs at 10 and 20 across"),
    };
    run_once(cell, SCENE, &["--resolution", &resolution.to_string()])
}

/// The profile's relative L2 error against the series at every sampled time from 2 L²/ν.
fn steady_errors(resolution: usize) -> Vec<(f64, f64)> {
    let summary = read_summary(run(resolution));
    assert_eq!(summary["outcome"]["status"], "completed", "{summary:#}");
    assert_eq!(summary["simulated_time"], 10.0);
    summary["checks"]
        .as_array()
        .expect("checks")
        .iter()
        .filter(|check| check["name"] == "velocity_x" && check["time"].as_f64() >= Some(2.0))
        .map(|check| {
            (
                check["time"].as_f64().expect("time"),
                check["relative_l2"].as_f64().expect("error"),
            )
        })
        .collect()
}

#[test]
fn at_20_across_the_profile_stays_within_two_percent_of_the_parabola_for_ten_diffusion_times() {
    let errors = steady_errors(20);
    assert_eq!(errors.len(), 9, "samples from 2 to 10 L²/ν");
    for (time, error) in errors {
        eprintln!("t = {time} L²/ν: {:.3} %", 100.0 * error);
        assert!(error <= 0.02, "{:.3} % at {time} L²/ν", 100.0 * error);
    }
}

#[test]
fn the_flow_rate_stays_at_the_steady_one_from_two_to_ten_diffusion_times() {
    let ratios: Vec<(f64, f64)> = flow_rates(&read_series(run(20)), 20.0)
        .into_iter()
        .filter(|(time, _)| *time >= 2.0)
        .collect();
    assert!(ratios.len() >= 150, "{} rows", ratios.len());
    let (first, last) = (ratios[0], ratios[ratios.len() - 1]);
    eprintln!(
        "flow rate / steady: {:.4} at {} L²/ν, {:.4} at {} L²/ν",
        first.1, first.0, last.1, last.0
    );
    for (time, ratio) in &ratios {
        assert!((ratio - 1.0).abs() <= 0.02, "{ratio:.4} at {time} L²/ν");
    }
    // No drift: the last row within 0.2 % of the first (a flow that loses or gains a tenth
    // of a percent per diffusion time would leave it by 0.8 %).
    assert!(
        (last.1 / first.1 - 1.0).abs() <= 0.002,
        "{:.4} → {:.4}",
        first.1,
        last.1
    );
}

#[test]
fn the_arrangement_stays_ordered_and_the_pressure_pair_forces_carry_no_shear() {
    let series = read_series(run(20));
    let (times, spread) = (series.column("time"), series.column("row_spread_y"));
    let shares = stress_shares(&series, "pressure", 20.0);
    for k in (0..times.len()).filter(|&k| times[k] >= 2.0) {
        assert!(
            spread[k] < 0.5,
            "rows spread {:.3} Δx at {}",
            spread[k],
            times[k]
        );
        let share = shares[k].1;
        assert!(
            share.abs() < 0.01,
            "pressure share {:.2} % at {}",
            100.0 * share,
            times[k]
        );
    }
}

#[test]
fn from_10_to_20_across_the_steady_error_falls_at_second_order() {
    let mean = |resolution| {
        let errors = steady_errors(resolution);
        errors.iter().map(|(_, error)| error).sum::<f64>() / errors.len() as f64
    };
    let (coarse, fine) = (mean(10), mean(20));
    let order = (coarse / fine).log2();
    eprintln!(
        "mean error from 2 L²/ν: {:.3} % at 10, {:.3} % at 20 across: order {order:.2}",
        100.0 * coarse,
        100.0 * fine
    );
    assert!(order >= 1.5, "observed order {order:.2}");
}
