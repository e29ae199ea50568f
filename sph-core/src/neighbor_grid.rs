//! `NeighborGrid<D>`: a cell-linked list (cells of half a support radius) built by counting
//! sort into CSR arrays, with periodic axes by minimum image and a deterministic visiting order.
//!
//! Per axis and cell coordinate the grid keeps the stencil's neighbour coordinates together
//! with their periodic image shifts, so the pair loop never wraps a coordinate. A query trims
//! each stencil row to the cells the support can reach and tests the contiguous range of
//! candidates without a branch per candidate. A rebuild allocates nothing once the particle
//! count is stable.

use crate::dimension::Vector;
use crate::error::ConfigError;
use crate::terms::lanes::{Compressed, Lanes, PAIR_LANES, VectorLanes, dot};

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

/// How far (in cells) the stencil reaches along one axis, at most.
const MAX_REACH: usize = 2;
/// Stencil entries per axis and cell coordinate: offsets −reach..=reach.
const MAX_ENTRIES: usize = 2 * MAX_REACH + 1;
/// Candidate ranges of one query, at most: 5² rows in 3D, each split in two by a periodic
/// wrap along axis 0 (rounded up to a power of two).
const MAX_RANGES: usize = 64;

/// Neighbours buffered per batch by [`NeighborGrid::for_each_neighbor`].
const QUERY_BUFFER: usize = 32;

/// One neighbour cell coordinate along an axis, with the periodic image shift that reaches it.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisEntry {
    cell: u32,
    shift: f64,
}

/// Neighbour cell coordinates of one cell coordinate along one axis, in offset order.
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisStencil {
    entries: [AxisEntry; MAX_ENTRIES],
    count: u8,
}

/// A run of consecutive cells `first..end` along axis 0 seen with one image shift: within a
/// row of cells (fixed coordinates on the other axes) it is one contiguous range of `sorted`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Run {
    first: u32,
    end: u32,
    shift: f64,
}

/// The runs along axis 0 of one cell coordinate (at most two: a periodic wrap splits one).
#[derive(Debug, Clone, Copy, PartialEq)]
struct AxisRuns {
    runs: [Run; 3],
    count: u8,
}

/// Cell-linked list over a [`Domain`].
///
/// Cells are half a support radius wide (a full support when that would make too many
/// cells), and the stencil reaches two cells each way. Per particle and stencil row the
/// search trims the row to the cells the support sphere can touch, and skips rows it cannot
/// touch at all, so about half the candidates it tests are neighbours (a third with
/// support-sized cells and a 3^D stencil). Along axis 0 the cells of a row are adjacent in
/// cell order, so each row is one contiguous range of the cell-sorted index array.
#[derive(Debug, Clone)]
pub struct NeighborGrid<const D: usize> {
    domain: Domain<D>,
    support_radius: f64,
    cells_per_axis: [usize; D],
    inverse_cell_size: [f64; D],
    /// Cell edge length per axis, m.
    cell_size: [f64; D],
    /// Flat-index stride per axis (axis 0 is the fastest).
    stride: [usize; D],
    /// `cell_start[c]..cell_start[c + 1]` indexes `sorted` for cell `c`.
    cell_start: Vec<u32>,
    /// Particle indices ordered by cell, ascending index within a cell.
    sorted: Vec<u32>,
    /// Cell of each particle.
    cell_of: Vec<u32>,
    /// Per axis ≥ 1 and cell coordinate: the stencil's cell coordinates with their shifts.
    /// A periodic axis of few cells reaches one cell twice with different shifts; since the
    /// axis is at least two supports long, at most one of the two images is within the support.
    axis_stencils: [Vec<AxisStencil>; D],
    /// Per cell coordinate along axis 0: the stencil's runs of cells.
    axis_runs: Vec<AxisRuns>,
}

impl<const D: usize> NeighborGrid<D> {
    /// A grid for `domain` with cells no smaller than half of `support_radius`.
    ///
    /// Rejects a non-positive support, an empty box, a periodic axis shorter than two
    /// supports (the minimum image would be ambiguous), and a box of more than 5e7
    /// support-sized cells.
    pub fn new(domain: Domain<D>, support_radius: f64) -> Result<Self, ConfigError> {
        #[allow(clippy::let_unit_value)]
        let () = crate::dimension::Dimension::<D>::CHECK;
        ConfigError::require_positive(
            "support_radius",
            support_radius,
            "give a positive smoothing length",
        )?;
        let mut coarse_counts = [1usize; D];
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
            coarse_counts[axis] = ((length / support_radius).floor() as usize).clamp(1, 1 << 20);
        }
        let coarse_cell_count: usize = coarse_counts.iter().product();
        if coarse_cell_count > 50_000_000 {
            return Err(ConfigError::new(
                "domain",
                format!("{coarse_cell_count} cells"),
                "at most 5e7 neighbour cells",
                "shrink the domain box to the region particles can reach",
            ));
        }
        // Half-support cells (reach 2) cut the candidates; fall back to support-sized cells
        // (reach 1) when the finer grid would be too large for memory.
        let fine_cell_count = coarse_cell_count.saturating_mul(1 << D);
        let reach = if fine_cell_count <= 50_000_000 { 2 } else { 1 };
        let mut cells_per_axis = [1usize; D];
        let mut inverse_cell_size = [0.0; D];
        let mut cell_size = [0.0; D];
        let mut stride = [1usize; D];
        for axis in 0..D {
            let length = domain.length(axis);
            let count =
                ((length * reach as f64 / support_radius).floor() as usize).clamp(1, 1 << 21);
            cells_per_axis[axis] = count;
            inverse_cell_size[axis] = count as f64 / length;
            cell_size[axis] = length / count as f64;
            if axis > 0 {
                stride[axis] = stride[axis - 1] * cells_per_axis[axis - 1];
            }
        }
        let cell_count: usize = cells_per_axis.iter().product();
        let axis_stencils = std::array::from_fn(|axis| {
            if axis == 0 {
                return Vec::new();
            }
            (0..cells_per_axis[axis])
                .map(|coordinate| axis_stencil(&domain, &cells_per_axis, axis, coordinate, reach))
                .collect()
        });
        let axis_runs = (0..cells_per_axis[0])
            .map(|coordinate| {
                let stencil = axis_stencil(&domain, &cells_per_axis, 0, coordinate, reach);
                runs_of(&stencil)
            })
            .collect();
        Ok(Self {
            domain,
            support_radius,
            cells_per_axis,
            inverse_cell_size,
            cell_size,
            stride,
            cell_start: vec![0; cell_count + 1],
            sorted: Vec::new(),
            cell_of: Vec::new(),
            axis_stencils,
            axis_runs,
        })
    }

    /// Cell coordinate along `axis` of a position; outside a non-periodic side: the edge cell.
    #[inline(always)]
    fn coordinate(&self, value: f64, axis: usize) -> usize {
        let relative = (value - self.domain.lower[axis]) * self.inverse_cell_size[axis];
        // The saturating cast is floor for relative ≥ 0, gives 0 below the box and for NaN,
        // and usize::MAX for +∞ (clamped to the edge cell); `floor` would be a libm call on
        // baseline x86-64.
        let coordinate = if relative.is_finite() {
            relative as usize
        } else {
            0
        };
        coordinate.min(self.cells_per_axis[axis] - 1)
    }

    /// Cell of a position; positions outside a non-periodic side go to the edge cell.
    #[inline]
    pub fn cell_index(&self, position: &Vector<D>) -> usize {
        let mut index = 0;
        for axis in 0..D {
            index += self.coordinate(position[axis], axis) * self.stride[axis];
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

    /// Lower bound of the distance along `axis` between `value` and any particle binned in
    /// cell coordinate `cell` (edge cells of the box also hold the particles beyond it).
    #[inline(always)]
    fn gap(&self, value: f64, axis: usize, cell: usize) -> f64 {
        let lower = self.domain.lower[axis] + cell as f64 * self.cell_size[axis];
        let upper = lower + self.cell_size[axis];
        let below = if cell == 0 {
            f64::NEG_INFINITY
        } else {
            lower - value
        };
        let above = if cell + 1 == self.cells_per_axis[axis] {
            f64::NEG_INFINITY
        } else {
            value - upper
        };
        below.max(above).max(0.0)
    }

    /// Calls `visit(j, r_ij, r²)` for every particle `j` (including `i` itself) within the
    /// support radius of particle `i`, where `r_ij = x_i − x_j` by minimum image. The order is
    /// fixed by stencil row, cell and index, so sums over it are deterministic.
    ///
    /// The candidates are tested without a branch each into a small buffer on the stack (a
    /// few hundred bytes to initialise per call, handed over in batches), so a single query
    /// costs little more than its candidates; the pair passes use the model's neighbour list.
    #[inline]
    pub fn for_each_neighbor<F: FnMut(usize, Vector<D>, f64)>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        mut visit: F,
    ) {
        let mut buffer = NeighborBuffer::<D, QUERY_BUFFER>::new();
        self.for_each_neighbor_buffered(i, positions, &mut buffer, |indices, offsets, squared| {
            for k in 0..indices.len() {
                visit(indices[k] as usize, offsets[k], squared[k]);
            }
        });
    }

    /// Calls `range(start, end, image)` for every stencil row of particle `i` that the
    /// support can reach: `sorted[start..end]` are the candidates of that row, each seen from
    /// `image = x_i − shift` (the periodic shift of the row), in row order. No unpredictable
    /// branch is taken, so the rows' latency chains (gap → sqrt → cell → cell_start) overlap.
    #[inline(always)]
    fn for_each_candidate_range<F: FnMut(u32, u32, Vector<D>)>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        mut range: F,
    ) {
        let support_squared = self.support_radius * self.support_radius;
        // The trimming below is conservative by this margin; the r² test is exact.
        let margin = 1e-9 * self.support_radius;
        let position = positions[i];
        let cell_start = &self.cell_start[..];
        let mut remaining = self.cell_of[i];
        let mut home = [0usize; D];
        for axis in (1..D).rev() {
            let stride = self.stride[axis] as u32;
            home[axis] = (remaining / stride) as usize;
            remaining %= stride;
        }
        home[0] = remaining as usize;
        // Odometer over the stencil rows: one entry per axis ≥ 1.
        let mut slot = [0usize; D];
        let runs = &self.axis_runs[home[0]];
        'rows: loop {
            let mut row_base = 0usize;
            let mut row_shift = Vector::<D>::zeros();
            let mut gap_squared = 0.0;
            for axis in 1..D {
                let entry = self.axis_stencils[axis][home[axis]].entries[slot[axis]];
                let cell = entry.cell as usize;
                row_base += cell * self.stride[axis];
                row_shift[axis] = entry.shift;
                let gap = (self.gap(position[axis] - entry.shift, axis, cell) - margin).max(0.0);
                gap_squared += gap * gap;
            }
            // A row out of reach gets a negative half width, hence an empty range.
            let half_width = (support_squared - gap_squared).max(0.0).sqrt() + margin
                - if gap_squared < support_squared {
                    0.0
                } else {
                    4.0 * self.support_radius
                };
            for run in &runs.runs[..runs.count as usize] {
                let image_x = position[0] - run.shift;
                let first = self
                    .coordinate(image_x - half_width, 0)
                    .max(run.first as usize);
                let last = self
                    .coordinate(image_x + half_width, 0)
                    .min(run.end as usize - 1);
                let start = cell_start[row_base + first];
                let end = cell_start[row_base + last + 1].max(start);
                let mut shift = row_shift;
                shift[0] = run.shift;
                range(start, end, position - shift);
            }
            // Next row.
            let mut axis = 1;
            loop {
                if axis >= D {
                    break 'rows;
                }
                slot[axis] += 1;
                if slot[axis] < self.axis_stencils[axis][home[axis]].count as usize {
                    break;
                }
                slot[axis] = 0;
                axis += 1;
            }
        }
    }

    /// The neighbours of `i` (as [`NeighborGrid::for_each_neighbor`] visits them, in the same
    /// order) collected in `buffer` and handed to `visit(j, r_ij, r²)` as slices: once per
    /// particle unless more than `CAPACITY` candidates arrive. The candidates are tested
    /// without a branch each (a hit advances the write cursor), and the caller's pair loop
    /// runs over one slice, so the only unpredictable branches are the loop exits per row.
    #[inline(always)]
    pub(crate) fn for_each_neighbor_buffered<const CAPACITY: usize, F>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        buffer: &mut NeighborBuffer<D, CAPACITY>,
        mut visit: F,
    ) where
        F: FnMut(&[u32], &[Vector<D>], &[f64]),
    {
        const { assert!(CAPACITY.is_power_of_two()) };
        let support_squared = self.support_radius * self.support_radius;
        let sorted = &self.sorted[..];
        // Phase 1: the candidate ranges of every stencil row.
        let (ranges, images, range_count) = self.candidate_ranges(i, positions);
        // Phase 2: test the candidates without a branch each (a hit advances the cursor).
        let mut count = 0usize;
        for r in 0..range_count.min(MAX_RANGES) {
            let (start, end) = ranges[r];
            let image = images[r];
            let mut k = start as usize;
            let end = end as usize;
            while k < end {
                if count + (end - k).min(CAPACITY) > CAPACITY {
                    visit(
                        &buffer.index[..count],
                        &buffer.offset[..count],
                        &buffer.distance_squared[..count],
                    );
                    count = 0;
                }
                let stop = end.min(k + CAPACITY - count);
                for &j in &sorted[k..stop] {
                    let offset = image - positions[j as usize];
                    let distance_squared = offset.norm_squared();
                    let slot = count & (CAPACITY - 1);
                    buffer.index[slot] = j;
                    buffer.offset[slot] = offset;
                    buffer.distance_squared[slot] = distance_squared;
                    count += (distance_squared < support_squared) as usize;
                }
                k = stop;
            }
        }
        if count > 0 {
            visit(
                &buffer.index[..count],
                &buffer.offset[..count],
                &buffer.distance_squared[..count],
            );
        }
    }
}

/// The candidate ranges of a particle's stencil rows (start, end into the sorted indices)
/// with the image of its position each is seen from, and how many (at most `MAX_RANGES`
/// are kept).
type CandidateRanges<const D: usize> = ([(u32, u32); MAX_RANGES], [Vector<D>; MAX_RANGES], usize);

impl<const D: usize> NeighborGrid<D> {
    /// [`CandidateRanges`] of particle i.
    #[inline(always)]
    fn candidate_ranges(&self, i: usize, positions: &[Vector<D>]) -> CandidateRanges<D> {
        let mut ranges = [(0u32, 0u32); MAX_RANGES];
        let mut images = [Vector::<D>::zeros(); MAX_RANGES];
        let mut range_count = 0usize;
        self.for_each_candidate_range(i, positions, |start, end, image| {
            let slot = range_count & (MAX_RANGES - 1);
            ranges[slot] = (start, end);
            images[slot] = image;
            range_count += 1;
        });
        (ranges, images, range_count)
    }

    /// The indices of [`NeighborGrid::for_each_neighbor_buffered`] alone (what a neighbour
    /// list keeps), in its order, handed to `visit` in batches of up to `CAPACITY`: the
    /// candidates of a stencil row four at a time, their squared distances in lanes and the
    /// hits among them moved to the front of the group ([`Compressed`]) and written at the
    /// cursor together, the rest of the row one at a time.
    pub(crate) fn for_each_neighbor_index_buffered<const CAPACITY: usize, F>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        buffer: &mut NeighborBuffer<D, CAPACITY>,
        mut visit: F,
    ) where
        F: FnMut(&[u32]),
    {
        const { assert!(CAPACITY.is_power_of_two() && CAPACITY >= PAIR_LANES) };
        let support_squared = self.support_radius * self.support_radius;
        let sorted = &self.sorted[..];
        let (ranges, images, range_count) = self.candidate_ranges(i, positions);
        let index = &mut buffer.index;
        let mut count = 0usize;
        for r in 0..range_count.min(MAX_RANGES) {
            let (start, end) = ranges[r];
            let image = images[r];
            let mut k = start as usize;
            let end = end as usize;
            while k < end {
                if count + (end - k).min(CAPACITY) > CAPACITY {
                    visit(&index[..count]);
                    count = 0;
                }
                // At most CAPACITY - count candidates: every group's four stay in bounds.
                let stop = end.min(k + CAPACITY - count);
                let candidates = &sorted[k..stop];
                let groups = candidates.chunks_exact(PAIR_LANES);
                let rest = groups.remainder();
                for group in groups {
                    let j: [u32; PAIR_LANES] = std::array::from_fn(|l| group[l]);
                    let offset: VectorLanes<D> = std::array::from_fn(|axis| {
                        image[axis] - Lanes::from_fn(|l| positions[j[l] as usize][axis])
                    });
                    let hits = dot(&offset, &offset).less_than(support_squared).bits();
                    let kept = Compressed::new(hits).indices(j);
                    index[count..count + PAIR_LANES].copy_from_slice(&kept);
                    count += hits.count_ones() as usize;
                }
                for &j in rest {
                    let offset = image - positions[j as usize];
                    index[count] = j;
                    count += (offset.norm_squared() < support_squared) as usize;
                }
                k = stop;
            }
        }
        if count > 0 {
            visit(&index[..count]);
        }
    }
}

/// Something that visits the neighbours of a particle: the grid, or the model's neighbour
/// list. `visit(j, r_ij, r²)` sees every j within the support radius (i itself may be among
/// them), in an order fixed by the structure, so sums over it are deterministic.
pub(crate) trait NeighborVisitor<const D: usize>: Sync {
    /// Calls `visit` for the neighbours of particle `i`.
    fn visit_neighbors<F: FnMut(usize, Vector<D>, f64)>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        visit: F,
    );
}

impl<const D: usize> NeighborVisitor<D> for NeighborGrid<D> {
    #[inline(always)]
    fn visit_neighbors<F: FnMut(usize, Vector<D>, f64)>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        visit: F,
    ) {
        self.for_each_neighbor(i, positions, visit);
    }
}

/// Scratch for [`NeighborGrid::for_each_neighbor_buffered`]: one particle's neighbours
/// (index, r_ij, r²). Kept by the caller across particles so it is initialised once.
#[derive(Debug, Clone)]
pub(crate) struct NeighborBuffer<const D: usize, const CAPACITY: usize> {
    index: [u32; CAPACITY],
    offset: [Vector<D>; CAPACITY],
    distance_squared: [f64; CAPACITY],
}

impl<const D: usize, const CAPACITY: usize> NeighborBuffer<D, CAPACITY> {
    /// An empty buffer.
    pub(crate) fn new() -> Self {
        Self {
            index: [0; CAPACITY],
            offset: [Vector::<D>::zeros(); CAPACITY],
            distance_squared: [0.0; CAPACITY],
        }
    }
}

/// The stencil's cell coordinates along `axis` for cell coordinate `coordinate`, with the
/// periodic shift of each (the neighbour's image is at x_j + shift).
fn axis_stencil<const D: usize>(
    domain: &Domain<D>,
    cells_per_axis: &[usize; D],
    axis: usize,
    coordinate: usize,
    reach: usize,
) -> AxisStencil {
    let mut stencil = AxisStencil {
        entries: [AxisEntry {
            cell: 0,
            shift: 0.0,
        }; MAX_ENTRIES],
        count: 0,
    };
    let count = cells_per_axis[axis] as i64;
    let reach = reach as i64;
    for offset in -reach..=reach {
        let mut k = coordinate as i64 + offset;
        let mut shift = 0.0;
        if k < 0 || k >= count {
            if !domain.periodic[axis] {
                continue;
            }
            let length = domain.length(axis);
            if k < 0 {
                k += count;
                shift = -length;
            } else {
                k -= count;
                shift = length;
            }
        }
        stencil.entries[stencil.count as usize] = AxisEntry {
            cell: k as u32,
            shift,
        };
        stencil.count += 1;
    }
    stencil
}

/// Merges consecutive stencil cells with the same shift into runs.
fn runs_of(stencil: &AxisStencil) -> AxisRuns {
    let empty = Run {
        first: 0,
        end: 0,
        shift: 0.0,
    };
    let mut runs = AxisRuns {
        runs: [empty; 3],
        count: 0,
    };
    for entry in &stencil.entries[..stencil.count as usize] {
        if runs.count > 0 {
            let last = &mut runs.runs[runs.count as usize - 1];
            if last.shift == entry.shift && last.end == entry.cell {
                last.end += 1;
                continue;
            }
        }
        runs.runs[runs.count as usize] = Run {
            first: entry.cell,
            end: entry.cell + 1,
            shift: entry.shift,
        };
        runs.count += 1;
    }
    runs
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
            // The index-only query finds the same, in the same order (batches of 8 here, so
            // that rows flush mid-range).
            let mut indices = Vec::new();
            let mut buffer = NeighborBuffer::<D, 8>::new();
            grid.for_each_neighbor_index_buffered(i, &positions, &mut buffer, |batch| {
                indices.extend(batch.iter().map(|&j| j as usize));
            });
            assert_eq!(indices, unsorted, "particle {i}: the index-only query");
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
