//! Particle snapshots: VTK XML PolyData (`.vtp`, ParaView) and LAMMPS text dumps (OVITO).

mod lammps_dump;
mod vtk_polydata;

pub use lammps_dump::lammps_dump;
pub use vtk_polydata::{vtk_collection, vtk_polydata};

use sph_core::{ParticleKind, Particles};

/// A particle position or velocity padded to three components (2D: z = 0).
pub fn three_components<const D: usize>(vector: &sph_core::Vector<D>) -> [f64; 3] {
    let mut out = [0.0; 3];
    for axis in 0..D.min(3) {
        out[axis] = vector[axis];
    }
    out
}

/// The kind as a number: 1 fluid, 2 wall (LAMMPS atom types).
pub fn kind_number(kind: ParticleKind) -> u8 {
    match kind {
        ParticleKind::Fluid => 1,
        ParticleKind::Wall | ParticleKind::AnchoredWall => 2,
    }
}

/// Indices of the particles ordered by id, so snapshots of one run line up.
pub fn by_id<const D: usize>(particles: &Particles<D>) -> Vec<usize> {
    let mut order: Vec<usize> = (0..particles.len()).collect();
    order.sort_by_key(|&index| particles.id[index]);
    order
}
