//! LAMMPS text dump (`ITEM: TIMESTEP` … `ITEM: ATOMS id type x y z vx vy vz rho`) — opens in
//! OVITO. Types: 1 fluid, 2 wall; 2D scenes have z = 0 and a thin z box.

use std::fmt::Write;

use sph_core::Particles;

use super::{by_id, kind_number, three_components};

/// The snapshot of `particles` after `step` steps in a box `lower`–`upper` with the given
/// periodic axes (`pp`) or fixed ones (`ff`), particles ordered by id.
pub fn lammps_dump<const D: usize>(
    particles: &Particles<D>,
    step: u64,
    lower: [f64; 3],
    upper: [f64; 3],
    periodic: [bool; 3],
) -> String {
    let order = by_id(particles);
    let mut text = String::new();
    let _ = writeln!(text, "ITEM: TIMESTEP\n{step}");
    let _ = writeln!(text, "ITEM: NUMBER OF ATOMS\n{}", order.len());
    let flags: Vec<&str> = periodic
        .iter()
        .map(|&periodic| if periodic { "pp" } else { "ff" })
        .collect();
    let _ = writeln!(text, "ITEM: BOX BOUNDS {}", flags.join(" "));
    for axis in 0..3 {
        let _ = writeln!(text, "{} {}", lower[axis], upper[axis]);
    }
    let _ = writeln!(text, "ITEM: ATOMS id type x y z vx vy vz rho");
    for &k in &order {
        let [x, y, z] = three_components(&particles.position[k]);
        let [vx, vy, vz] = three_components(&particles.velocity[k]);
        let _ = writeln!(
            text,
            "{} {} {x} {y} {z} {vx} {vy} {vz} {}",
            particles.id[k] + 1,
            kind_number(particles.kind[k]),
            particles.density[k]
        );
    }
    text
}
