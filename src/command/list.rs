//! `sph list`: the shipped scene files with one line each, and the scheme presets.

use std::process::ExitCode;

use anyhow::Result;

use crate::shipped_scenes::{SCENES, description, name};

/// Prints the catalogue.
pub fn execute() -> Result<ExitCode> {
    outln!("Shipped scene files (`sph run <name>` from any folder):");
    let width = SCENES
        .iter()
        .map(|file| name(file).len())
        .max()
        .unwrap_or(0);
    for file in SCENES {
        outln!("{:width$}  {}", name(file), description(file));
    }
    outln!();
    outln!("Schemes: a scene runs its own [scheme]; --scheme lammps, adami, adami-wendland-c2 or");
    outln!("adami-growing replaces its kernel, h/Δx, density method, walls, integrator, viscosity");
    outln!("regularisation and time step (adjust with --set scheme.<field>=…).");
    outln!("Write your own: see docs/sph-tool.md, \"Scene files\".");
    Ok(ExitCode::SUCCESS)
}
