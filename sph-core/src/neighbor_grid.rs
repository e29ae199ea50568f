//! `NeighborGrid<D>`: a cell-linked list (cell ≥ support radius) built by counting sort into
//! CSR arrays, with periodic axes by minimum image and a deterministic visiting order.
//!
//! Each cell keeps a precomputed stencil of its 3^D neighbour cells together with the periodic
//! image shift of each, so the pair loop never wraps a coordinate. A rebuild allocates nothing
//! once the particle count is stable.

use crate::dimension::Vector;
use crate::error::ConfigError;

/// The box particles live in, and which of its axes are periodic.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Domain<const D: usize> {
    /// Lower corner, m.
    pub lower: Vector<D>,
    /// Upper corner, m.
    pub upper: Vector<D>,
    /// Periodic axes (positions wrap, distances use the minimum image).
    pub periodic: [bool; D],
}

impl<const D: usize> Domain<D> {
    /// Edge length along `axis`.
    pub fn length(&self, axis: usize) -> f64 {
        self.upper[axis] - self.lower[axis]
    }

    /// Wraps a position into the box along the periodic axes.
    #[inline]
    pub fn wrap(&self, position: &mut Vector<D>) {
        for axis in 0..D {
            if self.periodic[axis] {
                let length = self.length(axis);
                let mut x = position[axis];
                if x < self.lower[axis] {
                    x += length;
                } else if x >= self.upper[axis] {
                    x -= length;
                }
                // A particle more than one period away (should not happen at sane steps).
                if x < self.lower[axis] || x >= self.upper[axis] {
                    x = self.lower[axis] + (x - self.lower[axis]).rem_euclid(length);
                }
                position[axis] = x;
            }
        }
    }

    /// Minimum-image separation `a − b`.
    pub fn separation(&self, a: &Vector<D>, b: &Vector<D>) -> Vector<D> {
        let mut d = a - b;
        for axis in 0..D {
            if self.periodic[axis] {
                let length = self.length(axis);
                d[axis] -= length * (d[axis] / length).round();
            }
        }
        d
    }
}

/// Cell-linked list over a [`Domain`].
#[derive(Debug, Clone)]
pub struct NeighborGrid<const D: usize> {
    domain: Domain<D>,
    support_radius: f64,
    cells_per_axis: [usize; D],
    inverse_cell_size: [f64; D],
    /// `cell_start[c]..cell_start[c + 1]` indexes `sorted` for cell `c`.
    cell_start: Vec<u32>,
    /// Particle indices ordered by cell, ascending index within a cell.
    sorted: Vec<u32>,
    /// Cell of each particle.
    cell_of: Vec<u32>,
    /// Stencil of cell `c`: `stencil[stencil_start[c]..stencil_start[c + 1]]`. A periodic
    /// axis of two cells reaches the other cell twice with different shifts; since the axis is
    /// at least two supports long, at most one of the two images is within the support.
    stencil_start: Vec<u32>,
    stencil: Vec<(u32, Vector<D>)>,
}

impl<const D: usize> NeighborGrid<D> {
    /// A grid for `domain` with cells no smaller than `support_radius`.
    ///
    /// Rejects a non-positive support, an empty box, and a periodic axis shorter than two
    /// supports (the minimum image would be ambiguous).
    pub fn new(domain: Domain<D>, support_radius: f64) -> Result<Self, ConfigError> {
        #[allow(clippy::let_unit_value)]
        let () = crate::dimension::Dimension::<D>::CHECK;
        ConfigError::require_positive(
            "support_radius",
            support_radius,
            "give a positive smoothing length",
        )?;
        let mut cells_per_axis = [1usize; D];
        let mut inverse_cell_size = [0.0; D];
        for axis in 0..D {
            let length = domain.length(axis);
            if !(length.is_finite() && length > 0.0) {
                return Err(ConfigError::new(
                    format!("domain.length[{axis}]"),
                    length,
                    "a finite length > 0",
                    "make the domain's upper corner exceed its lower corner",
                ));
            }
            if domain.periodic[axis] && length < 2.0 * support_radius {
                return Err(ConfigError::new(
                    format!("domain.length[{axis}] (periodic)"),
                    length,
                    format!(">= 2 × support radius = {}", 2.0 * support_radius),
                    "lengthen the periodic axis or use a smaller smoothing length",
                ));
            }
            let count = ((length / support_radius).floor() as usize).clamp(1, 1 << 20);
            cells_per_axis[axis] = count;
            inverse_cell_size[axis] = count as f64 / length;
        }
        let cell_count: usize = cells_per_axis.iter().product();
        if cell_count > 50_000_000 {
            return Err(ConfigError::new(
                "domain",
                format!("{cell_count} cells"),
                "at most 5e7 neighbour cells",
                "shrink the domain box to the region particles can reach",
            ));
        }
        let mut grid = Self {
            domain,
            support_radius,
            cells_per_axis,
            inverse_cell_size,
            cell_start: vec![0; cell_count + 1],
            sorted: Vec::new(),
            cell_of: Vec::new(),
            stencil_start: Vec::with_capacity(cell_count + 1),
            stencil: Vec::new(),
        };
        grid.build_stencils();
        Ok(grid)
    }

    fn build_stencils(&mut self) {
        let cell_count = self.cell_start.len() - 1;
        let offsets = 3usize.pow(D as u32);
        self.stencil_start.push(0);
        for cell in 0..cell_count {
            let coords = self.coordinates_of(cell);
            for code in 0..offsets {
                let mut rest = code;
                let mut neighbour = [0usize; D];
                let mut shift = Vector::<D>::zeros();
                let mut inside = true;
                for axis in 0..D {
                    let offset = (rest % 3) as i64 - 1;
                    rest /= 3;
                    let count = self.cells_per_axis[axis] as i64;
                    let mut k = coords[axis] as i64 + offset;
                    if k < 0 || k >= count {
                        if self.domain.periodic[axis] {
                            let length = self.domain.length(axis);
                            if k < 0 {
                                k += count;
                                shift[axis] = -length;
                            } else {
                                k -= count;
                                shift[axis] = length;
                            }
                        } else {
                            inside = false;
                        }
                    }
                    neighbour[axis] = k as usize;
                }
                if inside {
                    self.stencil
                        .push((self.flat_index(&neighbour) as u32, shift));
                }
            }
            self.stencil_start.push(self.stencil.len() as u32);
        }
    }

    fn coordinates_of(&self, mut cell: usize) -> [usize; D] {
        let mut coords = [0usize; D];
        for axis in 0..D {
            coords[axis] = cell % self.cells_per_axis[axis];
            cell /= self.cells_per_axis[axis];
        }
        coords
    }

    fn flat_index(&self, coords: &[usize; D]) -> usize {
        let mut index = 0;
        for axis in (0..D).rev() {
            index = index * self.cells_per_axis[axis] + coords[axis];
        }
        index
    }

    /// Cell of a position; positions outside a non-periodic side go to the edge cell.
    #[inline]
    pub fn cell_index(&self, position: &Vector<D>) -> usize {
        let mut index = 0;
        for axis in (0..D).rev() {
            let relative =
                (position[axis] - self.domain.lower[axis]) * self.inverse_cell_size[axis];
            let count = self.cells_per_axis[axis];
            let k = if relative.is_finite() {
                (relative.floor().max(0.0) as usize).min(count - 1)
            } else {
                0
            };
            index = index * count + k;
        }
        index
    }

    /// Re-bins all particles (counting sort: stable, so the order is deterministic).
    pub fn rebuild(&mut self, positions: &[Vector<D>]) {
        let n = positions.len();
        self.cell_of.resize(n, 0);
        self.sorted.resize(n, 0);
        self.cell_start.iter_mut().for_each(|c| *c = 0);
        for (i, position) in positions.iter().enumerate() {
            let cell = self.cell_index(position);
            self.cell_of[i] = cell as u32;
            self.cell_start[cell + 1] += 1;
        }
        for c in 1..self.cell_start.len() {
            self.cell_start[c] += self.cell_start[c - 1];
        }
        // Scatter using cell_start[c] as a cursor, then shift the starts back.
        for i in 0..n {
            let cell = self.cell_of[i] as usize;
            let slot = self.cell_start[cell];
            self.sorted[slot as usize] = i as u32;
            self.cell_start[cell] += 1;
        }
        for c in (1..self.cell_start.len()).rev() {
            self.cell_start[c] = self.cell_start[c - 1];
        }
        self.cell_start[0] = 0;
    }

    /// Particle indices in cell order: gathering particles by this makes cells contiguous.
    pub fn sorted_order(&self) -> &[u32] {
        &self.sorted
    }

    /// The domain.
    pub fn domain(&self) -> &Domain<D> {
        &self.domain
    }

    /// The support radius the cells were sized for.
    pub fn support_radius(&self) -> f64 {
        self.support_radius
    }

    /// Number of cells.
    pub fn cell_count(&self) -> usize {
        self.cell_start.len() - 1
    }

    /// Calls `visit(j, r_ij, r²)` for every particle `j` (including `i` itself) within the
    /// support radius of particle `i`, where `r_ij = x_i − x_j` by minimum image. The order is
    /// fixed by cell and index, so sums over it are deterministic.
    #[inline]
    pub fn for_each_neighbor<F: FnMut(usize, Vector<D>, f64)>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        mut visit: F,
    ) {
        let support_squared = self.support_radius * self.support_radius;
        let position = positions[i];
        let cell = self.cell_of[i] as usize;
        let range = self.stencil_start[cell] as usize..self.stencil_start[cell + 1] as usize;
        for &(neighbour_cell, shift) in &self.stencil[range] {
            let start = self.cell_start[neighbour_cell as usize] as usize;
            let end = self.cell_start[neighbour_cell as usize + 1] as usize;
            let image = position - shift;
            for &j in &self.sorted[start..end] {
                let offset = image - positions[j as usize];
                let distance_squared = offset.norm_squared();
                if distance_squared < support_squared {
                    visit(j as usize, offset, distance_squared);
                }
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn brute_force<const D: usize>(
        domain: &Domain<D>,
        positions: &[Vector<D>],
        support: f64,
    ) -> Vec<Vec<usize>> {
        (0..positions.len())
            .map(|i| {
                (0..positions.len())
                    .filter(|&j| domain.separation(&positions[i], &positions[j]).norm() < support)
                    .collect()
            })
            .collect()
    }

    fn check_against_brute_force<const D: usize>(periodic: [bool; D], seed: u64) {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let lower = Vector::<D>::from_element(-0.3);
        let mut upper = Vector::<D>::from_element(0.7);
        upper[0] = 1.4;
        let domain = Domain {
            lower,
            upper,
            periodic,
        };
        let support = 0.17;
        let positions: Vec<Vector<D>> = (0..600)
            .map(|_| Vector::<D>::from_fn(|axis, _| rng.random_range(lower[axis]..upper[axis])))
            .collect();
        let mut grid = NeighborGrid::new(domain, support).unwrap();
        grid.rebuild(&positions);
        let expected = brute_force(&domain, &positions, support);
        for i in 0..positions.len() {
            let mut found = Vec::new();
            grid.for_each_neighbor(i, &positions, |j, offset, r2| {
                let exact = domain.separation(&positions[i], &positions[j]);
                assert!((offset - exact).norm() < 1e-12);
                assert!((r2 - exact.norm_squared()).abs() < 1e-12);
                found.push(j);
            });
            let unsorted = found.clone();
            found.sort_unstable();
            found.dedup();
            assert_eq!(
                unsorted.len(),
                found.len(),
                "particle {i} visited a neighbour twice"
            );
            assert_eq!(found, expected[i], "particle {i}, periodic {periodic:?}");
        }
    }

    #[test]
    fn grid_finds_exactly_the_brute_force_pairs_in_two_dimensions() {
        check_against_brute_force::<2>([false, false], 1);
        check_against_brute_force::<2>([true, false], 2);
        check_against_brute_force::<2>([true, true], 3);
    }

    #[test]
    fn grid_finds_exactly_the_brute_force_pairs_in_three_dimensions() {
        check_against_brute_force::<3>([false, false, false], 4);
        check_against_brute_force::<3>([true, false, true], 5);
        check_against_brute_force::<3>([true, true, true], 6);
    }

    #[test]
    fn periodic_axis_of_two_cells_finds_each_pair_once() {
        // Length 2.2 supports: two cells along x, the stencil reaches the other cell twice.
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::new(0.22, 1.0),
            periodic: [true, false],
        };
        let mut rng = ChaCha8Rng::seed_from_u64(9);
        let positions: Vec<Vector<2>> = (0..200)
            .map(|_| Vector::<2>::new(rng.random_range(0.0..0.22), rng.random_range(0.0..1.0)))
            .collect();
        let mut grid = NeighborGrid::new(domain, 0.1).unwrap();
        grid.rebuild(&positions);
        let expected = brute_force(&domain, &positions, 0.1);
        for (i, expected_neighbours) in expected.iter().enumerate() {
            let mut found = Vec::new();
            grid.for_each_neighbor(i, &positions, |j, _, _| found.push(j));
            found.sort_unstable();
            assert_eq!(&found, expected_neighbours);
        }
    }

    #[test]
    fn periodic_axis_shorter_than_two_supports_is_rejected() {
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::new(0.15, 1.0),
            periodic: [true, false],
        };
        let error = NeighborGrid::new(domain, 0.1).unwrap_err();
        assert!(error.parameter.contains("domain.length[0]"), "{error}");
        assert!(error.to_string().contains("0.15"));
    }

    #[test]
    fn rebuild_keeps_its_buffers() {
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::new(1.0, 1.0),
            periodic: [true, true],
        };
        let positions: Vec<Vector<2>> = (0..100)
            .map(|k| Vector::<2>::new((k % 10) as f64 * 0.1, (k / 10) as f64 * 0.1))
            .collect();
        let mut grid = NeighborGrid::new(domain, 0.15).unwrap();
        grid.rebuild(&positions);
        let pointer = grid.sorted.as_ptr();
        grid.rebuild(&positions);
        assert_eq!(pointer, grid.sorted.as_ptr());
    }
}
