//! `sph list`: the built-in cases with one line each (with the scheme `sph run` uses for
//! them when no `--scheme` is given), and the shipped scene files.

use std::process::ExitCode;

use anyhow::Result;
use sph_cases::registry::catalogue;

/// Prints the catalogue.
pub fn execute() -> Result<ExitCode> {
    let cases = catalogue();
    let schemes: Vec<String> = cases
        .iter()
        .map(|case| case.recommended_scheme().name)
        .collect();
    let width = cases.iter().map(|case| case.name.len()).max().unwrap_or(0);
    let scheme_width = schemes.iter().map(String::len).max().unwrap_or(0);
    for (case, scheme) in cases.iter().zip(&schemes) {
        outln!(
            "{:width$}  N = {:>3}  {scheme:scheme_width$}  {}",
            case.name,
            case.default_resolution,
            case.description
        );
    }
    outln!();
    outln!(
        "Schemes: lammps, adami, adami-wendland-c2, adami-growing (adjust with --set scheme.<field>=…);"
    );
    outln!(
        "without --scheme a case runs the recommended scheme listed beside it (the one its gates use)"
    );
    outln!(
        "and a scene file its own [scheme]; a preset on a scene replaces its kernel, h/Δx, density"
    );
    outln!("method, walls, integrator, viscosity regularisation and time step.");
    outln!();
    outln!("Shipped scene files (`sph run <name>` from any folder):");
    let names: Vec<String> = crate::shipped_scenes::SCENES
        .iter()
        .map(
            |file| match crate::shipped_scenes::scene(crate::shipped_scenes::name(file)) {
                Some(_) => crate::shipped_scenes::name(file).to_string(),
                // A built-in case has the name: the scene runs by its path.
                None => format!("scenes/{}", file.path),
            },
        )
        .collect();
    let width = names.iter().map(String::len).max().unwrap_or(0);
    for (file, name) in crate::shipped_scenes::SCENES.iter().zip(&names) {
        outln!(
            "{name:width$}  {}",
            crate::shipped_scenes::description(file)
        );
    }
    outln!("Write your own: see docs/sph-tool.md, \"Scene files\".");
    Ok(ExitCode::SUCCESS)
}
