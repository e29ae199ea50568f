//! Initial particle arrangements: square/cubic, hexagonal (2D) and face-centred cubic (3D)
//! lattices filling a box.

use crate::dimension::Vector;

/// Points of a square (2D) or cubic (3D) lattice of `spacing` with cell centres in the box
/// `[lower, upper)`: x = lower + (k + ½)·spacing along each axis.
pub fn cubic_lattice<const D: usize>(
    lower: Vector<D>,
    upper: Vector<D>,
    spacing: f64,
) -> Vec<Vector<D>> {
    let counts: [usize; D] = std::array::from_fn(|axis| {
        (((upper[axis] - lower[axis]) / spacing) + 1e-9)
            .floor()
            .max(0.0) as usize
    });
    cell_centres(lower, counts, Vector::<D>::from_element(spacing))
}

/// The centres of `counts` cells of `widths` from `lower`, axis 0 fastest.
fn cell_centres<const D: usize>(
    lower: Vector<D>,
    counts: [usize; D],
    widths: Vector<D>,
) -> Vec<Vector<D>> {
    let total: usize = counts.iter().product();
    let mut points = Vec::with_capacity(total);
    for flat in 0..total {
        let mut rest = flat;
        let mut point = lower;
        for axis in 0..D {
            let k = rest % counts[axis];
            rest /= counts[axis];
            point[axis] = lower[axis] + (k as f64 + 0.5) * widths[axis];
        }
        points.push(point);
    }
    points
}

/// A rectangular lattice fitted to the box [`lower`, `upper`): along each axis
/// round(extent/`spacing`) cells (at least one), each as wide as the extent over their count,
/// a point at each cell's centre, axis 0 fastest. Returns the points and the cell widths.
pub fn fitted_lattice<const D: usize>(
    lower: Vector<D>,
    upper: Vector<D>,
    spacing: Vector<D>,
) -> (Vec<Vector<D>>, Vector<D>) {
    let mut counts = [0usize; D];
    let mut widths = Vector::<D>::zeros();
    for axis in 0..D {
        let extent = upper[axis] - lower[axis];
        counts[axis] = if extent > 0.0 {
            ((extent / spacing[axis]).round() as usize).max(1)
        } else {
            0
        };
        widths[axis] = extent / counts[axis].max(1) as f64;
    }
    (cell_centres(lower, counts, widths), widths)
}

/// Moves every point by a uniform random offset in [−`amplitude`, `amplitude`]·`scale` per
/// axis (a start off the lattice: `scale` the spacing, `amplitude` a fraction of it), drawn in order, point after point and axis after axis, from one
/// SplitMix64 generator (Steele, Lea & Flood 2014) seeded with `seed`: the same points for the
/// same seed on every machine.
pub fn perturb<const D: usize>(points: &mut [Vector<D>], amplitude: f64, scale: f64, seed: u64) {
    let mut state = seed;
    for point in points {
        for axis in 0..D {
            point[axis] += (2.0 * split_mix(&mut state) - 1.0) * amplitude * scale;
        }
    }
}

/// SplitMix64's next value as a uniform f64 in [0, 1).
fn split_mix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^= z >> 31;
    (z >> 11) as f64 / (1u64 << 53) as f64
}

/// A hexagonal lattice fitted to a box: its points and the area each stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct HexagonalLattice {
    /// The points.
    pub points: Vec<Vector<2>>,
    /// Area per point, m² (the fitted cell: column pitch × row pitch).
    pub area_per_point: f64,
}

/// Points of a hexagonal (2D) lattice of area per particle ≈ `spacing²` (nearest-neighbour
/// distance a = Δx·√(2/√3), rows √3/2·a apart, every other row shifted by half a column),
/// fitted to the box `[lower, upper)`: the row and column counts are the nearest whole
/// numbers (rows even when `even_rows`, for a periodic vertical axis) and the pitches are
/// stretched to fill the box exactly, so every face of the box is half a pitch from its
/// outermost points, as on the square lattice — a wall face then sits where the wall
/// treatment assumes it, on every side.
pub fn hexagonal_lattice(
    lower: Vector<2>,
    upper: Vector<2>,
    spacing: f64,
    even_rows: bool,
) -> HexagonalLattice {
    let nominal_column = spacing * (2.0 / 3f64.sqrt()).sqrt();
    let nominal_row = nominal_column * 3f64.sqrt() / 2.0;
    let width = upper[0] - lower[0];
    let height = upper[1] - lower[1];
    if !(width >= 0.5 * nominal_column && height >= 0.5 * nominal_row) {
        return HexagonalLattice {
            points: Vec::new(),
            area_per_point: spacing * spacing,
        };
    }
    let columns = (width / nominal_column).round().max(1.0);
    let mut rows = (height / nominal_row).round().max(1.0);
    if even_rows && rows % 2.0 == 1.0 {
        rows += if rows * nominal_row < height {
            1.0
        } else {
            -1.0
        };
        rows = rows.max(2.0);
    }
    let column = width / columns;
    let row = height / rows;
    let mut points = Vec::with_capacity((rows * columns) as usize);
    for r in 0..rows as usize {
        let shift = if r % 2 == 0 { 0.25 } else { 0.75 };
        for c in 0..columns as usize {
            points.push(Vector::<2>::new(
                lower[0] + (c as f64 + shift) * column,
                lower[1] + (r as f64 + 0.5) * row,
            ));
        }
    }
    HexagonalLattice {
        points,
        area_per_point: column * row,
    }
}

/// A face-centred cubic lattice fitted to a box: its points and the volume each stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct FccLattice {
    /// The points.
    pub points: Vec<Vector<3>>,
    /// Volume per point, m³ (the box's volume over the points).
    pub volume_per_point: f64,
}

/// Points of a face-centred cubic lattice of volume per particle ≈ `spacing³` (cube side
/// 4^{1/3} Δx, four points per cube; nearest neighbours 2^{-1/6} Δx·√2 ≈ 1.12 Δx apart) fitted
/// to the box `[lower, upper)`: the sites of a cubic lattice of pitch p = 2^{-1/3} Δx whose
/// indices sum to an even number, the pitch along each axis stretched to a whole number of
/// planes (even along the `periodic` axes, so the pattern continues across them), every face
/// half a pitch from its outermost plane, as on the square lattice. The LAMMPS paper's
/// Couette flow starts on fcc sites.
pub fn fcc_lattice(
    lower: Vector<3>,
    upper: Vector<3>,
    spacing: f64,
    periodic: [bool; 3],
) -> FccLattice {
    let nominal = spacing / 2f64.powf(1.0 / 3.0);
    let mut counts = [0usize; 3];
    let mut pitches = [0.0; 3];
    let mut volume = 1.0;
    for axis in 0..3 {
        let extent = upper[axis] - lower[axis];
        if extent.is_nan() || extent < 0.5 * nominal {
            return FccLattice {
                points: Vec::new(),
                volume_per_point: spacing.powi(3),
            };
        }
        let mut count = (extent / nominal).round().max(1.0) as usize;
        if periodic[axis] && count % 2 == 1 {
            count = if count as f64 * nominal < extent {
                count + 1
            } else {
                (count - 1).max(2)
            };
        }
        counts[axis] = count;
        pitches[axis] = extent / count as f64;
        volume *= extent;
    }
    let mut points = Vec::with_capacity(counts.iter().product::<usize>() / 2 + 1);
    for k in 0..counts[2] {
        for j in 0..counts[1] {
            for i in 0..counts[0] {
                if (i + j + k) % 2 == 0 {
                    points.push(Vector::<3>::new(
                        lower[0] + (i as f64 + 0.5) * pitches[0],
                        lower[1] + (j as f64 + 0.5) * pitches[1],
                        lower[2] + (k as f64 + 0.5) * pitches[2],
                    ));
                }
            }
        }
    }
    let volume_per_point = volume / points.len().max(1) as f64;
    FccLattice {
        points,
        volume_per_point,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_fitted_lattice_has_whole_cells_that_fill_the_box() {
        let (points, widths) = fitted_lattice(
            Vector::<2>::new(0.5, 0.0),
            Vector::<2>::new(1.5, 0.3),
            Vector::<2>::new(0.13, 0.1),
        );
        // round(1/0.13) = 8 columns of 0.125, round(0.3/0.1) = 3 rows of 0.1.
        assert_eq!(points.len(), 24);
        assert!((widths[0] - 0.125).abs() < 1e-15 && (widths[1] - 0.1).abs() < 1e-15);
        assert!((points[0] - Vector::<2>::new(0.5625, 0.05)).norm() < 1e-15);
        assert!((points[23] - Vector::<2>::new(1.4375, 0.25)).norm() < 1e-15);
        // Axis 0 fastest, as the cubic lattice.
        assert!((points[1][0] - 0.6875).abs() < 1e-15 && points[1][1] == points[0][1]);
    }

    #[test]
    fn a_perturbation_stays_within_its_amplitude_and_is_the_same_for_the_same_seed() {
        let lattice = cubic_lattice(Vector::<2>::zeros(), Vector::<2>::new(1.0, 1.0), 0.1);
        let mut first = lattice.clone();
        perturb(&mut first, 0.2, 0.1, 7);
        let mut again = lattice.clone();
        perturb(&mut again, 0.2, 0.1, 7);
        let mut other = lattice.clone();
        perturb(&mut other, 0.2, 0.1, 8);
        assert_eq!(first, again);
        assert_ne!(first, other);
        let offsets: Vec<f64> = first
            .iter()
            .zip(&lattice)
            .flat_map(|(moved, site)| (moved - site).iter().copied().collect::<Vec<_>>())
            .collect();
        assert!(offsets.iter().all(|offset| offset.abs() <= 0.02 + 1e-15));
        // Uniform on [−a, a]: the mean is near 0, the largest near a (200 draws).
        let mean = offsets.iter().sum::<f64>() / offsets.len() as f64;
        let largest = offsets.iter().fold(0.0f64, |m, o| m.max(o.abs()));
        assert!(
            mean.abs() < 0.003 && largest > 0.019,
            "mean {mean}, largest {largest}"
        );
    }

    #[test]
    fn a_hexagonal_lattice_leaves_half_a_row_at_the_bottom_and_top_faces() {
        let spacing = 1e-3 / 20.0;
        let lower = Vector::<2>::new(0.0, 0.0);
        let upper = Vector::<2>::new(5e-4, 1e-3);
        let lattice = hexagonal_lattice(lower, upper, spacing, false);
        let ys: Vec<f64> = lattice.points.iter().map(|point| point[1]).collect();
        let lowest = ys.iter().copied().fold(f64::INFINITY, f64::min);
        let highest = ys.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let mut rows: Vec<f64> = ys.clone();
        rows.sort_by(f64::total_cmp);
        rows.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        let pitch = rows[1] - rows[0];
        assert!((lowest - 0.5 * pitch).abs() < 1e-12 * upper[1]);
        assert!((upper[1] - highest - 0.5 * pitch).abs() < 1e-12 * upper[1]);
        // The area per point is the box's area over the points, within 6 % of Δx².
        let area = 5e-4 * 1e-3 / lattice.points.len() as f64;
        assert!((lattice.area_per_point - area).abs() < 1e-12 * area);
        assert!((area / (spacing * spacing) - 1.0).abs() < 0.06);
    }

    #[test]
    fn a_hexagonal_lattice_with_even_rows_tiles_a_periodic_box() {
        let spacing = 0.1;
        let lattice = hexagonal_lattice(
            Vector::<2>::new(0.0, 0.0),
            Vector::<2>::new(1.0, 1.0),
            spacing,
            true,
        );
        let rows = lattice.points.len() as f64 / (1.0 / (spacing * 1.0746)).round();
        assert_eq!(rows % 2.0, 0.0, "{rows} rows");
    }

    #[test]
    fn an_fcc_lattice_has_twelve_nearest_neighbours_at_the_fcc_distance_and_fills_its_box() {
        // A spacing whose planes nearly fit the box (12 planes of 0.0833 against a nominal
        // 0.0833): about one point per Δx³, the volume shared exactly.
        let spacing = 0.105;
        let (lower, upper) = (Vector::<3>::zeros(), Vector::<3>::new(1.0, 1.0, 1.0));
        let lattice = fcc_lattice(lower, upper, spacing, [true, true, true]);
        let count = lattice.points.len() as f64;
        assert!(
            (count * spacing.powi(3) - 1.0).abs() < 0.01,
            "{count} points"
        );
        assert!((lattice.volume_per_point * count - 1.0).abs() < 1e-12);
        // The planes along x: an even count (periodic), evenly pitched, the faces half a pitch
        // from the outermost.
        let mut planes: Vec<f64> = lattice.points.iter().map(|p| p[0]).collect();
        planes.sort_by(f64::total_cmp);
        planes.dedup_by(|a, b| (*a - *b).abs() < 1e-12);
        assert_eq!(planes.len() % 2, 0, "{} planes", planes.len());
        let pitch = 1.0 / planes.len() as f64;
        assert!((planes[0] - 0.5 * pitch).abs() < 1e-12, "{}", planes[0]);
        let nominal = spacing / 2f64.powf(1.0 / 3.0);
        assert!((pitch / nominal - 1.0).abs() < 0.1, "pitch {pitch}");
        // Periodic in every axis: each point has 12 neighbours at the nearest distance.
        let nearest = pitch * 2f64.sqrt();
        let image = |d: f64| d - d.round();
        for point in lattice.points.iter().step_by(97) {
            let close = lattice
                .points
                .iter()
                .filter(|other| {
                    let r = Vector::<3>::new(
                        image(other[0] - point[0]),
                        image(other[1] - point[1]),
                        image(other[2] - point[2]),
                    )
                    .norm();
                    r > 0.0 && r < 1.01 * nearest
                })
                .count();
            assert_eq!(close, 12, "at {point:?}");
        }
    }
}
