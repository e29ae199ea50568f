//! Initial particle arrangements: square/cubic and hexagonal lattices filling a box.

use crate::dimension::Vector;

/// Points of a square (2D) or cubic (3D) lattice of `spacing` with cell centres in the box
/// `[lower, upper)`: x = lower + (k + ½)·spacing along each axis.
pub fn cubic_lattice<const D: usize>(
    lower: Vector<D>,
    upper: Vector<D>,
    spacing: f64,
) -> Vec<Vector<D>> {
    let counts: Vec<usize> = (0..D)
        .map(|axis| {
            (((upper[axis] - lower[axis]) / spacing) + 1e-9)
                .floor()
                .max(0.0) as usize
        })
        .collect();
    let total: usize = counts.iter().product();
    let mut points = Vec::with_capacity(total);
    for flat in 0..total {
        let mut rest = flat;
        let mut point = lower;
        for axis in 0..D {
            let k = rest % counts[axis];
            rest /= counts[axis];
            point[axis] = lower[axis] + (k as f64 + 0.5) * spacing;
        }
        points.push(point);
    }
    points
}

/// Points of a hexagonal (2D) lattice with nearest-neighbour distance chosen so that the area
/// per particle is `spacing²`: rows `√3/2·a` apart, every other row shifted by a/2.
pub fn hexagonal_lattice(lower: Vector<2>, upper: Vector<2>, spacing: f64) -> Vec<Vector<2>> {
    let a = spacing * (2.0 / 3f64.sqrt()).sqrt();
    let row = a * 3f64.sqrt() / 2.0;
    let mut points = Vec::new();
    let rows = ((upper[1] - lower[1]) / row + 1e-9).floor() as usize;
    let columns = ((upper[0] - lower[0]) / a + 1e-9).floor() as usize;
    for r in 0..rows {
        let shift = if r % 2 == 0 { 0.25 } else { 0.75 };
        for c in 0..columns {
            points.push(Vector::<2>::new(
                lower[0] + (c as f64 + shift) * a,
                lower[1] + (r as f64 + 0.5) * row,
            ));
        }
    }
    points
}
