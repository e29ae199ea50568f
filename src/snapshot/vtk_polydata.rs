//! VTK XML PolyData (ASCII `.vtp`): points, one vertex per particle, and point data velocity,
//! density, kind and id — opens in ParaView.

use std::fmt::Write;

use sph_core::Particles;

use super::{by_id, kind_number, three_components};

/// The snapshot of `particles` at `time` as a `.vtp` document.
pub fn vtk_polydata<const D: usize>(particles: &Particles<D>, time: f64) -> String {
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
        let _ = writeln!(text, "          {}", particles.id[k]);
    }
    let _ = writeln!(text, "        </DataArray>");
    let _ = writeln!(text, "      </PointData>");
    let _ = writeln!(text, "    </Piece>");
    let _ = writeln!(text, "  </PolyData>");
    let _ = writeln!(text, "</VTKFile>");
    text
}
