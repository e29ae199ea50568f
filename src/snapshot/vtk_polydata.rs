//! VTK XML PolyData (ASCII `.vtp`): points, one vertex per particle, and point data velocity,
//! density, pressure, kind and id (1-based, as the LAMMPS dump's) — opens in ParaView; a
//! [`vtk_collection`] (`.pvd`) lists a run's snapshots as one time series.

use std::fmt::Write;

use sph_core::Particles;

use super::{by_id, kind_number, three_components};

/// The snapshot of `particles` at `time` as a `.vtp` document, with each particle's
/// `pressure` (Pa, by particle index).
pub fn vtk_polydata<const D: usize>(
    particles: &Particles<D>,
    pressure: &[f64],
    time: f64,
) -> String {
    let order = by_id(particles);
    let count = order.len();
    let mut text = String::new();
    let _ = writeln!(text, "<?xml version=\"1.0\"?>");
    let _ = writeln!(
        text,
        "<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">"
    );
    let _ = writeln!(text, "  <PolyData>");
    let _ = writeln!(
        text,
        "    <FieldData><DataArray type=\"Float64\" Name=\"TimeValue\" NumberOfTuples=\"1\" format=\"ascii\">{time}</DataArray></FieldData>"
    );
    let _ = writeln!(
        text,
        "    <Piece NumberOfPoints=\"{count}\" NumberOfVerts=\"{count}\" NumberOfLines=\"0\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">"
    );
    let _ = writeln!(text, "      <Points>");
    let _ = writeln!(
        text,
        "        <DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for &k in &order {
        let [x, y, z] = three_components(&particles.position[k]);
        let _ = writeln!(text, "          {x} {y} {z}");
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(text, "      </Points>");
    let _ = writeln!(text, "      <Verts>");
    let _ = writeln!(
        text,
        "        <DataArray type=\"Int64\" Name=\"connectivity\" format=\"ascii\">"
    );
    for index in 0..count {
        let _ = writeln!(text, "          {index}");
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(
        text,
        "        <DataArray type=\"Int64\" Name=\"offsets\" format=\"ascii\">"
    );
    for index in 0..count {
        let _ = writeln!(text, "          {}", index + 1);
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(text, "      </Verts>");
    let _ = writeln!(
        text,
        "      <PointData Scalars=\"density\" Vectors=\"velocity\">"
    );
    let _ = writeln!(
        text,
        "        <DataArray type=\"Float64\" Name=\"velocity\" NumberOfComponents=\"3\" format=\"ascii\">"
    );
    for &k in &order {
        let [x, y, z] = three_components(&particles.velocity[k]);
        let _ = writeln!(text, "          {x} {y} {z}");
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(
        text,
        "        <DataArray type=\"Float64\" Name=\"density\" format=\"ascii\">"
    );
    for &k in &order {
        let _ = writeln!(text, "          {}", particles.density[k]);
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(
        text,
        "        <DataArray type=\"Float64\" Name=\"pressure\" format=\"ascii\">"
    );
    for &k in &order {
        let _ = writeln!(
            text,
            "          {}",
            pressure.get(k).copied().unwrap_or(f64::NAN)
        );
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(
        text,
        "        <DataArray type=\"UInt8\" Name=\"kind\" format=\"ascii\">"
    );
    for &k in &order {
        let _ = writeln!(text, "          {}", kind_number(particles.kind[k]));
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(
        text,
        "        <DataArray type=\"UInt32\" Name=\"id\" format=\"ascii\">"
    );
    for &k in &order {
        let _ = writeln!(text, "          {}", particles.id[k] + 1);
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(text, "      </PointData>");
    let _ = writeln!(text, "    </Piece>");
    let _ = writeln!(text, "  </PolyData>");
    let _ = writeln!(text, "</VTKFile>");
    text
}

/// A ParaView collection (`.pvd`) of the `.vtp` files `snapshots` — (time, file name
/// relative to the collection) — in time order: the run as one time series.
pub fn vtk_collection(snapshots: &[(f64, String)]) -> String {
    let mut sorted: Vec<&(f64, String)> = snapshots.iter().collect();
    sorted.sort_by(|a, b| a.0.total_cmp(&b.0));
    let mut text = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n",
    );
    for (time, file) in sorted {
        let _ = writeln!(
            text,
            "    <DataSet timestep=\"{time}\" group=\"\" part=\"0\" file=\"{file}\"/>"
        );
    }
    text.push_str("  </Collection>\n</VTKFile>\n");
    text
}
