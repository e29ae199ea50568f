//! `sph list`: the built-in cases with one line each, and the shipped scene files.

use std::process::ExitCode;

use anyhow::Result;
use sph_cases::registry::catalogue;

/// Prints the catalogue.
pub fn execute() -> Result<ExitCode> {
    let cases = catalogue();
    let width = cases.iter().map(|case| case.name.len()).max().unwrap_or(0);
    for case in &cases {
        println!(
            "{:width$}  N = {:>3}  {}",
            case.name, case.default_resolution, case.description
        );
    }
    println!();
    println!(
        "Schemes: lammps, adami, adami-wendland-c2, adami-growing (adjust with --set scheme.<field>=…)."
    );
    println!("Scene files: `sph run scenes/couette.toml` (see README, \"The sph tool\").");
    Ok(ExitCode::SUCCESS)
}
