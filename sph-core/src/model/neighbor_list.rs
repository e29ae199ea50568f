//! `NeighborList<D>`: the model's Verlet list — each particle's candidates within the support
//! plus a skin, in CSR form, kept across evaluations until some particle has moved more than
//! half the skin since the build.
//!
//! The list only says which pairs *may* interact. Every pass recomputes rᵢⱼ from the current
//! positions (minimum image) and keeps exactly the pairs with r < support, in ascending j. The
//! gather passes (summation density, wall values) depend on the current state alone; the
//! half-list passes schedule their scatter by a colouring of the list's blocks, so their
//! rounding also depends on the list, i.e. on the positions at its build
//! ([`NeighborList::reference`]), which a checkpoint stores so that a resumed run rebuilds the
//! very same list (by [`NeighborList::rebuild`] at them).
//!
//! Why the list stays valid: if neither particle of a pair moved more than skin/2 since the
//! build, their distance changed by less than the skin, so a pair within the support now was
//! within support + skin then. The check compares slot by slot (position k now against
//! position k at the build), so it also holds after any reordering the model was not told
//! about; a reordering it is told about ([`NeighborList::gather`]) is followed exactly.

use rayon::prelude::*;

use crate::dimension::Vector;
use crate::error::ConfigError;
use crate::neighbor_grid::{Domain, NeighborBuffer, NeighborGrid};
use crate::terms::lanes::{Compressed, Lanes, PAIR_LANES, VectorLanes};

/// Skin as a fraction of the support radius (shortened when a periodic axis is short).
const SKIN_FRACTION: f64 = 0.1;
/// Particles per task when building or remapping the list.
const CHUNK: usize = 1024;
/// Particles up to which the list of a `dimension`-D model is built by testing every pair
/// instead of from the grid: there that is the faster build (a small periodic box's stencil
/// of cells holds each cell as several images, and a row from all pairs comes out ascending,
/// with nothing to sort). Measured on the benches' periodic boxes (criterion, `neighbours`,
/// `list_rebuild`): on one thread the two builds break even near 500 particles in 2D, and
/// in 3D all pairs is still the faster at 2 197; the grid's build runs on every thread, the
/// other on one, and on two threads the grid is the faster at 2 197 in 3D.
const fn all_pairs_up_to(dimension: usize) -> usize {
    if dimension >= 3 { 1536 } else { 512 }
}
/// Candidates per batch of the grid query while building.
const BUILD_BUFFER: usize = 256;

/// A Verlet list with a skin over the particles of one model.
#[derive(Debug, Clone)]
pub(crate) struct NeighborList<const D: usize> {
    /// Grid with cells for support + skin, used only to build the list.
    grid: NeighborGrid<D>,
    pub(crate) support_radius: f64,
    skin: f64,
    /// The periods, for the minimum-image fold.
    periodic: Periodic<D>,
    /// Per axis: a particle closer than this to a periodic face may have neighbours across
    /// it (the support radius; −∞ on a closed axis).
    fold_reach: [f64; D],
    lower: Vector<D>,
    upper: Vector<D>,
    /// `start[i]..start[i + 1]` indexes `candidates` for particle i.
    start: Vec<u32>,
    /// Candidates j ≠ i within support + skin at the build, ascending per particle.
    candidates: Vec<u32>,
    /// Positions at the build, slot by slot.
    built_positions: Vec<Vector<D>>,
    valid: bool,
    /// Changes whenever `start` / `candidates` change (build, remap, invalidation).
    generation: u64,
    builds: u64,
    /// Per-task output of the last build or remap, concatenated into `candidates`.
    chunk_candidates: Vec<Vec<u32>>,
    chunk_counts: Vec<Vec<u32>>,
    /// The most candidates of any row (what a hit buffer must hold).
    longest_row: usize,
    /// New index of each old particle during a remap (u32::MAX: removed).
    new_index: Vec<u32>,
    scratch_start: Vec<u32>,
    scratch_candidates: Vec<u32>,
    scratch_positions: Vec<Vector<D>>,
    /// One row's later partners while the list is built from all pairs.
    row_scratch: Vec<u32>,
}

impl<const D: usize> NeighborList<D> {
    /// A list for `domain` and `support_radius`: skin 0.1 × support, less when a periodic
    /// axis is shorter than 2 × (support + skin) (zero skin: rebuilt whenever anything moved).
    pub(crate) fn new(domain: Domain<D>, support_radius: f64) -> Result<Self, ConfigError> {
        let mut skin = SKIN_FRACTION * support_radius;
        let mut period = [0.0; D];
        let mut half_period = [f64::INFINITY; D];
        let mut fold_reach = [f64::NEG_INFINITY; D];
        for axis in 0..D {
            if domain.periodic[axis] {
                // A little beyond the support, against rounding in the face distances.
                fold_reach[axis] = support_radius * (1.0 + 1e-9);
                let length = domain.length(axis);
                period[axis] = length;
                half_period[axis] = 0.5 * length;
                // Each pair must be within support + skin in one image only.
                skin = skin.min(0.5 * length - support_radius);
            }
        }
        let skin = skin.max(0.0);
        let grid = NeighborGrid::new(domain, support_radius + skin)?;
        Ok(Self {
            grid,
            support_radius,
            skin,
            periodic: Periodic {
                period,
                half_period,
            },
            fold_reach,
            lower: domain.lower,
            upper: domain.upper,
            start: vec![0],
            candidates: Vec::new(),
            built_positions: Vec::new(),
            valid: false,
            generation: 0,
            builds: 0,
            chunk_candidates: Vec::new(),
            chunk_counts: Vec::new(),
            longest_row: 0,
            new_index: Vec::new(),
            scratch_start: Vec::new(),
            scratch_candidates: Vec::new(),
            scratch_positions: Vec::new(),
            row_scratch: Vec::new(),
        })
    }

    /// The skin, m.
    pub(crate) fn skin(&self) -> f64 {
        self.skin
    }

    /// Candidates of particle i (ascending j, j ≠ i).
    #[inline(always)]
    pub(crate) fn row(&self, i: usize) -> &[u32] {
        &self.candidates[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The most candidates of any row: a [`HitBuffer`] fitted to it serves every row (and
    /// every half row) of this list without growing.
    pub(crate) fn longest_row(&self) -> usize {
        self.longest_row
    }

    /// Builds so far.
    pub(crate) fn builds(&self) -> u64 {
        self.builds
    }

    /// Candidates stored (directed pairs within support + skin at the build).
    pub(crate) fn candidate_count(&self) -> usize {
        self.candidates.len()
    }

    /// Minimum-image fold of a separation of two wrapped positions (|d| < one period),
    /// without a branch: d − L when d > L/2, d + L when d < −L/2 (never on a closed axis,
    /// whose half period is +∞).
    #[inline(always)]
    pub(crate) fn fold(&self, separation: Vector<D>) -> Vector<D> {
        self.periodic.fold(separation)
    }

    /// The periods as a value, for a loop to keep in registers (read through the list, the
    /// compiler reloads them after every store it cannot tell apart from them).
    #[inline(always)]
    pub(crate) fn periodic(&self) -> Periodic<D> {
        self.periodic
    }

    /// Whether particle i at `position` may have a neighbour across a periodic face, so its
    /// separations must be folded to the minimum image. Otherwise every separation within
    /// the support is already the minimum image, and one beyond it stays beyond it unfolded.
    #[inline(always)]
    pub(crate) fn needs_fold(&self, position: &Vector<D>) -> bool {
        let mut near = false;
        for axis in 0..D {
            let reach = self.fold_reach[axis];
            near |= position[axis] - self.lower[axis] < reach
                || self.upper[axis] - position[axis] < reach;
        }
        near
    }

    /// Whether particle i may need the fold ([`NeighborList::needs_fold`]) at any positions
    /// the list is current for: its position at the build was within the support plus half
    /// the skin of a periodic face (it has moved less than half the skin since, so farther
    /// than that it is still farther than the support). A function of the list alone, so a
    /// pass and its replay decide alike; a row it names that needs no fold after all folds
    /// nothing (a separation within half a period is left as it is, exactly).
    pub(crate) fn may_need_fold(&self, i: usize) -> bool {
        let position = &self.built_positions[i];
        let mut near = false;
        for axis in 0..D {
            let reach = self.fold_reach[axis] + 0.5 * self.skin * (1.0 + 1e-9);
            near |= position[axis] - self.lower[axis] < reach
                || self.upper[axis] - position[axis] < reach;
        }
        near
    }

    /// Makes the list valid for `positions`: rebuilds it unless it was built for as many
    /// particles and none moved more than skin/2 since (minimum image, so a periodic wrap
    /// counts as the short move it is).
    pub(crate) fn update(&mut self, positions: &[Vector<D>]) {
        if !self.is_current(positions) {
            self.rebuild(positions);
        }
    }

    /// Whether the list still covers every pair within the support at `positions`.
    pub(crate) fn is_current(&self, positions: &[Vector<D>]) -> bool {
        if !self.valid || positions.len() != self.built_positions.len() {
            return false;
        }
        let limit = 0.25 * self.skin * self.skin;
        !positions
            .par_chunks(crate::PARTICLES_PER_TASK)
            .zip(self.built_positions.par_chunks(crate::PARTICLES_PER_TASK))
            .any(|(now, then)| {
                // Counted without a branch (so it vectorises); NaN counts as moved too far.
                let mut too_far = 0usize;
                for (now, then) in now.iter().zip(then) {
                    let squared = self.fold(now - then).norm_squared();
                    let within = squared <= limit;
                    too_far += usize::from(!within);
                }
                too_far > 0
            })
    }

    /// Builds the list at `positions`: for a few particles (up to [`all_pairs_up_to`]) by
    /// testing every pair, else from the grid. Both find the same candidates in the same
    /// order (rounding aside: the grid measures a pair from a periodic image of i, the other
    /// folds the separation).
    pub(crate) fn rebuild(&mut self, positions: &[Vector<D>]) {
        if positions.len() <= all_pairs_up_to(D) {
            self.rebuild_from_all_pairs(positions);
        } else {
            self.rebuild_from_grid(positions);
        }
        self.finish_build(positions);
    }

    /// [`NeighborList::rebuild`] from the grid: each particle's candidates from the cells
    /// around it, in parallel tasks, each row then sorted.
    fn rebuild_from_grid(&mut self, positions: &[Vector<D>]) {
        self.grid.rebuild(positions);
        let grid = &self.grid;
        assemble(
            positions.len(),
            &mut self.chunk_candidates,
            &mut self.chunk_counts,
            &mut self.start,
            &mut self.candidates,
            NeighborBuffer::<D, BUILD_BUFFER>::new,
            |buffer, i, out| {
                grid.for_each_neighbor_index_buffered(i, positions, buffer, |indices| {
                    out.extend(indices.iter().copied().filter(|&j| j as usize != i));
                });
            },
        );
    }

    /// What every build ends with: the longest row, the build positions, a new generation.
    fn finish_build(&mut self, positions: &[Vector<D>]) {
        self.longest_row = longest_row(&self.start);
        self.built_positions.clear();
        self.built_positions.extend_from_slice(positions);
        self.valid = true;
        self.generation += 1;
        self.builds += 1;
    }

    /// [`NeighborList::rebuild`] for a few particles, on this thread: each particle's later
    /// partners (j > i) by testing every later particle, then each row as its earlier
    /// partners (the rows before it that hold it, in their order) followed by its later ones,
    /// so every row comes out ascending.
    fn rebuild_from_all_pairs(&mut self, positions: &[Vector<D>]) {
        let n = positions.len();
        let (radius, periodic) = (self.support_radius + self.skin, self.periodic);
        let later = &mut self.scratch_candidates;
        let later_start = &mut self.scratch_start;
        let earlier_count = &mut self.new_index;
        later.clear();
        later_start.clear();
        later_start.push(0);
        earlier_count.clear();
        earlier_count.resize(n, 0);
        let row = &mut self.row_scratch;
        for i in 0..n {
            let count = later_pairs_within(i, positions, radius, periodic, row);
            for &j in &row[..count] {
                earlier_count[j as usize] += 1;
            }
            later.extend_from_slice(&row[..count]);
            later_start.push(later.len() as u32);
        }
        self.start.clear();
        self.start.push(0);
        let mut total = 0u32;
        for i in 0..n {
            total += earlier_count[i] + (later_start[i + 1] - later_start[i]);
            self.start.push(total);
        }
        self.candidates.clear();
        self.candidates.resize(total as usize, 0);
        // The cursor of each row's earlier partners (reusing the counts' room).
        for (i, cursor) in earlier_count.iter_mut().enumerate() {
            *cursor = self.start[i];
        }
        for i in 0..n {
            let row = &later[later_start[i] as usize..later_start[i + 1] as usize];
            for &j in row {
                let cursor = &mut earlier_count[j as usize];
                self.candidates[*cursor as usize] = i as u32;
                *cursor += 1;
            }
            // Row i's earlier partners are all written by now (they come from rows < i).
            let end = self.start[i + 1] as usize;
            self.candidates[end - row.len()..end].copy_from_slice(row);
        }
    }

    /// Changes whenever the candidates change (a build or a remap): a half list made from
    /// the list is current while this stays the same.
    pub(crate) fn generation(&self) -> u64 {
        self.generation
    }

    /// The positions the list was built at, in the current particle order (after remaps);
    /// `None` before the first build. The list is a function of these alone.
    pub(crate) fn reference(&self) -> Option<&[Vector<D>]> {
        self.valid.then_some(self.built_positions.as_slice())
    }

    /// Follows [`crate::Particles::gather`]: the particle now at k was at `indices[k]`;
    /// particles not listed were removed. The list stays exact (it is remapped, not rebuilt).
    pub(crate) fn gather(&mut self, indices: &[u32]) {
        let old_count = self.built_positions.len();
        if !self.valid {
            return;
        }
        self.new_index.clear();
        self.new_index.resize(old_count, u32::MAX);
        for (new, &old) in indices.iter().enumerate() {
            let old = old as usize;
            if old >= old_count || self.new_index[old] != u32::MAX {
                // Not a gather of the particles the list was built for.
                self.valid = false;
                self.generation += 1;
                return;
            }
            self.new_index[old] = new as u32;
        }
        std::mem::swap(&mut self.start, &mut self.scratch_start);
        std::mem::swap(&mut self.candidates, &mut self.scratch_candidates);
        let old_start = &self.scratch_start;
        let old_candidates = &self.scratch_candidates;
        let new_index = &self.new_index;
        assemble(
            indices.len(),
            &mut self.chunk_candidates,
            &mut self.chunk_counts,
            &mut self.start,
            &mut self.candidates,
            || (),
            |_, i, out| {
                let old = indices[i] as usize;
                let range = old_start[old] as usize..old_start[old + 1] as usize;
                out.extend(
                    old_candidates[range]
                        .iter()
                        .map(|&j| new_index[j as usize])
                        .filter(|&j| j != u32::MAX),
                );
            },
        );
        self.longest_row = longest_row(&self.start);
        self.scratch_positions.clear();
        self.scratch_positions
            .extend(indices.iter().map(|&k| self.built_positions[k as usize]));
        std::mem::swap(&mut self.built_positions, &mut self.scratch_positions);
        self.generation += 1;
    }

    /// Calls `visit(j, r_ij, r²)` for the neighbours j ≠ i of particle i within the support
    /// at `positions`, in ascending j (`r_ij = x_i − x_j`, minimum image).
    #[inline(always)]
    pub(crate) fn for_each_neighbor<F: FnMut(usize, Vector<D>, f64)>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        mut visit: F,
    ) {
        let support_squared = self.support_radius * self.support_radius;
        let position = positions[i];
        for &j in self.row(i) {
            let offset = self.fold(position - positions[j as usize]);
            let distance_squared = offset.norm_squared();
            if distance_squared < support_squared {
                visit(j as usize, offset, distance_squared);
            }
        }
    }

    /// The neighbours of i as [`NeighborList::for_each_neighbor`] finds them, collected in
    /// `hits` without a branch per candidate and handed to `visit(j, r_ij, r², mapped)` as
    /// slices. `map(squared, mapped)` (a kernel evaluation, e.g.
    /// [`crate::kernel::Kernel::values_of_squared`]) fills one mapped value per hit from the
    /// hits' squared distances, in a loop of its own, which the compiler vectorises, √
    /// included.
    #[inline(always)]
    pub(crate) fn with_neighbors<R>(
        &self,
        i: usize,
        positions: &[Vector<D>],
        hits: &mut HitBuffer<D>,
        map: impl Fn(&[f64], &mut [f64]),
        visit: impl FnOnce(&[u32], Offsets<'_, D>, &[f64], &[f64]) -> R,
    ) -> R {
        self.with_candidates(i, self.row(i), positions, hits, map, visit)
    }

    /// As [`NeighborList::with_neighbors`], over the given `candidates` of i (a subset of
    /// its row, ascending; e.g. the partners j > i of a half list).
    #[inline(always)]
    pub(crate) fn with_candidates<R>(
        &self,
        i: usize,
        candidates: &[u32],
        positions: &[Vector<D>],
        hits: &mut HitBuffer<D>,
        map: impl Fn(&[f64], &mut [f64]),
        visit: impl FnOnce(&[u32], Offsets<'_, D>, &[f64], &[f64]) -> R,
    ) -> R {
        let slices = hits.slices(candidates.len());
        let (index, offsets, squared, mapped) =
            self.candidates_within(i, candidates, positions, slices, map);
        visit(index, offsets, squared, mapped)
    }

    /// The `candidates` of i within the support now, ascending, compacted into the front of
    /// `slices` (each at least `candidates.len()` long; the indices and mapped values may be
    /// a record that outlives the call), with `map` (a kernel evaluation) applied to the hits'
    /// squared distances in a loop of its own. Returns them as a row's hits, not
    /// through a closure, so that the caller's pair loop is compiled in line.
    /// [`NeighborList::candidates_within`] as a call of its own, not inlined: the recording
    /// density pass runs faster so (its pair loop then has the registers to itself; measured
    /// ≈ 20 % off `sph run poiseuille --resolution 20`), the searching pass of the
    /// one-evaluation integrators slower (the LAMMPS deck ≈ 10 %), which inlines it.
    /// (Folds every separation: [`NeighborList::folded_candidates_within`].)
    #[inline(never)]
    pub(crate) fn folded_candidates_within_call<'a>(
        &self,
        i: usize,
        candidates: &[u32],
        positions: &[Vector<D>],
        slices: HitSlices<'a, D>,
        map: impl Fn(&[f64], &mut [f64]),
    ) -> RowHits<'a, D> {
        self.folded_candidates_within(i, candidates, positions, slices, map)
    }

    /// [`NeighborList::candidates_within`] with every separation folded to the minimum image
    /// (for a row [`NeighborList::may_need_fold`] names; one that needs no fold is left as it
    /// is).
    #[inline(always)]
    pub(crate) fn folded_candidates_within<'a>(
        &self,
        i: usize,
        candidates: &[u32],
        positions: &[Vector<D>],
        slices: HitSlices<'a, D>,
        map: impl Fn(&[f64], &mut [f64]),
    ) -> RowHits<'a, D> {
        self.candidates_folded_or_not(true, i, candidates, positions, slices, map)
    }

    #[inline(always)]
    pub(crate) fn candidates_within<'a>(
        &self,
        i: usize,
        candidates: &[u32],
        positions: &[Vector<D>],
        slices: HitSlices<'a, D>,
        map: impl Fn(&[f64], &mut [f64]),
    ) -> RowHits<'a, D> {
        let fold = self.needs_fold(&positions[i]);
        self.candidates_folded_or_not(fold, i, candidates, positions, slices, map)
    }

    /// [`NeighborList::candidates_within`] with the fold decided by the caller (`fold`
    /// true: every separation folded to the minimum image, which leaves one that needs no
    /// fold as it is; false: the caller's guarantee that none needs it).
    #[inline(always)]
    pub(crate) fn candidates_folded_or_not<'a>(
        &self,
        fold: bool,
        i: usize,
        candidates: &[u32],
        positions: &[Vector<D>],
        slices: HitSlices<'a, D>,
        map: impl Fn(&[f64], &mut [f64]),
    ) -> RowHits<'a, D> {
        let position = positions[i];
        let mut slices = slices;
        let count = if fold {
            self.compact::<true, true>(position, candidates, positions, &mut slices)
        } else {
            self.compact::<false, true>(position, candidates, positions, &mut slices)
        };
        let HitSlices {
            index,
            mapped,
            offset,
            distance_squared: squared,
        } = slices;
        let mapped = &mut mapped[..count];
        map(&squared[..count], mapped);
        (
            &index[..count],
            Offsets(offset.map(|axis| &axis[..count])),
            &squared[..count],
            mapped,
        )
    }

    /// The `candidates` of a particle at `position` within the support now, ascending, as
    /// [`NeighborList::candidates_within`] finds them for a particle that needs no fold to
    /// the minimum image ([`NeighborList::needs_fold`] false: the caller's guarantee), but
    /// only their indices and mapped values. The separations are not stored: the pair loop
    /// recomputes them from the same operands ([`Periodic::separation`], the same bits), as a
    /// replay does, which is one store fewer per candidate and one gather of stored
    /// separations fewer per hit. (For a row that needs the fold, recomputing costs more
    /// than it saves: the fold in lanes is more instructions than the stored separations.)
    #[inline(always)]
    pub(crate) fn unfolded_hits_within<'a>(
        &self,
        position: Vector<D>,
        candidates: &[u32],
        positions: &[Vector<D>],
        slices: HitSlices<'a, D>,
        map: impl Fn(&[f64], &mut [f64]),
    ) -> (&'a [u32], &'a [f64]) {
        debug_assert!(!self.needs_fold(&position));
        let mut slices = slices;
        let count = self.compact::<false, false>(position, candidates, positions, &mut slices);
        let (index, mapped, squared) = (slices.index, slices.mapped, slices.distance_squared);
        let mapped = &mut mapped[..count];
        map(&squared[..count], mapped);
        (&index[..count], mapped)
    }

    /// [`NeighborList::unfolded_hits_within`] as a call of its own, not inlined (for the
    /// recording density pass, as [`NeighborList::folded_candidates_within_call`]).
    #[inline(never)]
    pub(crate) fn unfolded_hits_within_call<'a>(
        &self,
        position: Vector<D>,
        candidates: &[u32],
        positions: &[Vector<D>],
        slices: HitSlices<'a, D>,
        map: impl Fn(&[f64], &mut [f64]),
    ) -> (&'a [u32], &'a [f64]) {
        self.unfolded_hits_within(position, candidates, positions, slices, map)
    }

    /// Writes the candidates within the support to the front of the `slices`' indices,
    /// separations (axis by axis) and squared distances (each at least as long as
    /// `candidates`); returns how many. `FOLD`: fold to the minimum image (see
    /// [`NeighborList::needs_fold`]); `OFFSETS`: store the separations (else they are left
    /// alone).
    ///
    /// Four candidates at a time: their separations in lanes ([`Periodic::separation_lanes`],
    /// the operations of [`Periodic::separation`] lane by lane), the hits among them moved to
    /// the front of the group ([`Compressed`]) and the whole group written at the cursor, which
    /// then advances by the number of hits; the rest of the row (fewer than four) one at a
    /// time, without a branch. Same hits, same order, same bits as one candidate at a time.
    #[inline(always)]
    fn compact<const FOLD: bool, const OFFSETS: bool>(
        &self,
        position: Vector<D>,
        candidates: &[u32],
        positions: &[Vector<D>],
        slices: &mut HitSlices<'_, D>,
    ) -> usize {
        let support_squared = self.support_radius * self.support_radius;
        let periodic = self.periodic;
        let length = candidates.len();
        let index = &mut slices.index[..length];
        let squared = &mut slices.distance_squared[..length];
        let mut offsets = slices.offset.each_mut().map(|axis| &mut axis[..length]);
        let mut count = 0usize;
        let groups = candidates.chunks_exact(PAIR_LANES);
        let rest = groups.remainder();
        for group in groups {
            let j: [u32; PAIR_LANES] = std::array::from_fn(|l| group[l]);
            let others = j.map(|j| positions[j as usize]);
            let (offset, distance_squared) = periodic.separation_lanes::<FOLD>(&position, &others);
            let hits = distance_squared.less_than(support_squared).bits();
            let lanes = Compressed::new(hits);
            // The cursor is at most the group's first candidate, so the four stay in bounds.
            let to = count..count + PAIR_LANES;
            index[to.clone()].copy_from_slice(&lanes.indices(j));
            squared[to.clone()].copy_from_slice(&lanes.values(distance_squared.to_array()));
            if OFFSETS {
                for (axis, offset) in offsets.iter_mut().zip(offset) {
                    axis[to.clone()].copy_from_slice(&lanes.values(offset.to_array()));
                }
            }
            count += hits.count_ones() as usize;
        }
        for &j in rest {
            let (offset, distance_squared) =
                periodic.separation::<FOLD>(position, positions[j as usize]);
            index[count] = j;
            if OFFSETS {
                for (axis, offsets) in offsets.iter_mut().enumerate() {
                    offsets[count] = offset[axis];
                }
            }
            squared[count] = distance_squared;
            count += (distance_squared < support_squared) as usize;
        }
        count
    }
}

/// The minimum-image fold of a domain's periodic axes.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Periodic<const D: usize> {
    /// Period along each axis (0 when not periodic).
    period: [f64; D],
    /// Half the period (+∞ when not periodic): a separation beyond it folds by one period.
    half_period: [f64; D],
}

impl<const D: usize> Periodic<D> {
    /// [`NeighborList::fold`].
    #[inline(always)]
    fn fold(&self, mut separation: Vector<D>) -> Vector<D> {
        for axis in 0..D {
            let d = separation[axis];
            let half = self.half_period[axis];
            let period = self.period[axis];
            let wrap = f64::from(u8::from(d > half)) - f64::from(u8::from(d < -half));
            separation[axis] = d - wrap * period;
        }
        separation
    }

    /// rᵢⱼ = `position` − `other` (folded to the minimum image if `FOLD`) and its square: the
    /// one computation of the compaction and of the replay, so a replay has the compaction's
    /// bits.
    #[inline(always)]
    pub(crate) fn separation<const FOLD: bool>(
        &self,
        position: Vector<D>,
        other: Vector<D>,
    ) -> (Vector<D>, f64) {
        let separation = position - other;
        let offset = if FOLD {
            self.fold(separation)
        } else {
            separation
        };
        (offset, offset.norm_squared())
    }

    /// [`Periodic::separation`] of `position` against four others, component by component:
    /// the same operations lane by lane (r² as nalgebra's `norm_squared` sums it).
    #[inline(always)]
    pub(crate) fn separation_lanes<const FOLD: bool>(
        &self,
        position: &Vector<D>,
        others: &[Vector<D>; PAIR_LANES],
    ) -> (VectorLanes<D>, Lanes) {
        let offset: VectorLanes<D> = std::array::from_fn(|axis| {
            let d = position[axis] - Lanes::from_fn(|l| others[l][axis]);
            if FOLD {
                let half = self.half_period[axis];
                let (one, zero) = (Lanes::splat(1.0), Lanes::splat(0.0));
                let wrap = Lanes::select(d.greater_than(half), one, zero)
                    - Lanes::select(d.less_than(-half), one, zero);
                d - wrap * self.period[axis]
            } else {
                d
            }
        });
        let squared = crate::terms::lanes::dot(&offset, &offset);
        (offset, squared)
    }
}

/// A row's hits: indices j, separations rᵢⱼ, squared distances, mapped values (e.g. kernel
/// gradient factors).
pub(crate) type RowHits<'a, const D: usize> = (&'a [u32], Offsets<'a, D>, &'a [f64], &'a [f64]);

/// A row's separations rᵢⱼ, axis by axis (hit k's is component k of each axis), so that
/// consecutive hits' components load as one vector.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Offsets<'a, const D: usize>(pub(crate) [&'a [f64]; D]);

impl<const D: usize> Offsets<'_, D> {
    /// Hit k's separation.
    #[inline(always)]
    pub(crate) fn at(&self, k: usize) -> Vector<D> {
        Vector::<D>::from_fn(|axis, _| self.0[axis][k])
    }

    /// The separations of hits `first..first + 4`, axis by axis.
    #[inline(always)]
    pub(crate) fn lanes(&self, first: usize) -> VectorLanes<D> {
        self.0
            .map(|axis| Lanes::from_slice(&axis[first..first + PAIR_LANES]))
    }
}

/// Where [`NeighborList::candidates_within`] writes a row's hits.
pub(crate) struct HitSlices<'a, const D: usize> {
    index: &'a mut [u32],
    mapped: &'a mut [f64],
    offset: [&'a mut [f64]; D],
    distance_squared: &'a mut [f64],
}

/// Scratch of one task in the pair passes: one particle's neighbours (index, r_ij axis by
/// axis, r²).
#[derive(Debug, Clone)]
pub(crate) struct HitBuffer<const D: usize> {
    index: Vec<u32>,
    offset: [Vec<f64>; D],
    distance_squared: Vec<f64>,
    mapped: Vec<f64>,
}

impl<const D: usize> Default for HitBuffer<D> {
    fn default() -> Self {
        Self {
            index: Vec::new(),
            offset: std::array::from_fn(|_| Vec::new()),
            distance_squared: Vec::new(),
            mapped: Vec::new(),
        }
    }
}

impl<const D: usize> HitBuffer<D> {
    /// This buffer as slices for [`NeighborList::candidates_within`] of up to `length`
    /// candidates.
    #[inline(always)]
    pub(crate) fn slices(&mut self, length: usize) -> HitSlices<'_, D> {
        self.reserve(length);
        HitSlices {
            index: &mut self.index[..length],
            mapped: &mut self.mapped[..length],
            offset: self.offset.each_mut().map(|axis| &mut axis[..length]),
            distance_squared: &mut self.distance_squared[..length],
        }
    }

    /// Slices for [`NeighborList::candidates_within`] of up to `length` candidates: the
    /// given `index`, `mapped` and `offset` (a record), this buffer's squared distances.
    #[inline(always)]
    pub(crate) fn slices_with<'a>(
        &'a mut self,
        length: usize,
        index: &'a mut [u32],
        mapped: &'a mut [f64],
        offset: [&'a mut [f64]; D],
    ) -> HitSlices<'a, D> {
        self.reserve(length);
        HitSlices {
            index,
            mapped,
            offset,
            distance_squared: &mut self.distance_squared[..length],
        }
    }

    /// Room for rows of up to `length` candidates (fitted before a pass, so that no thread
    /// grows its buffer inside one: which thread meets the longest row varies).
    #[inline(always)]
    pub(crate) fn reserve(&mut self, length: usize) {
        if self.index.len() < length {
            self.index.resize(length, 0);
            for axis in &mut self.offset {
                axis.resize(length, 0.0);
            }
            self.distance_squared.resize(length, 0.0);
            self.mapped.resize(length, 0.0);
        }
    }
}

/// The longest row of CSR row starts `start`.
fn longest_row(start: &[u32]) -> usize {
    start
        .windows(2)
        .map(|pair| (pair[1] - pair[0]) as usize)
        .max()
        .unwrap_or(0)
}

/// Writes the particles j > i within `radius` of particle i (minimum image), ascending, to the
/// front of `row`; returns how many. Every later particle tested, four at a time (their
/// separations in lanes, the hits moved to the front of the group by [`Compressed`] and the
/// group written at the cursor), the rest one at a time: the compaction of a list row
/// ([`NeighborList::compact`]) over the contiguous later particles. Written through that
/// compaction (every index as a candidate, the squared distances stored) the long channel at
/// 20 across counted 1.6 % more instructions, a fifth more in the build.
fn later_pairs_within<const D: usize>(
    i: usize,
    positions: &[Vector<D>],
    radius: f64,
    periodic: Periodic<D>,
    row: &mut Vec<u32>,
) -> usize {
    let radius_squared = radius * radius;
    let position = positions[i];
    let later = &positions[i + 1..];
    // Room for every later particle and a whole group past the last hit (grown once).
    if row.len() < later.len() + PAIR_LANES {
        row.resize(later.len() + PAIR_LANES, 0);
    }
    let mut count = 0usize;
    let groups = later.chunks_exact(PAIR_LANES);
    let rest = groups.remainder();
    let mut first = (i + 1) as u32;
    for group in groups {
        let others: &[Vector<D>; PAIR_LANES] = group.try_into().expect("a group of four");
        let (_, squared) = periodic.separation_lanes::<true>(&position, others);
        let hits = squared.less_than(radius_squared).bits();
        let j: [u32; PAIR_LANES] = std::array::from_fn(|l| first + l as u32);
        row[count..count + PAIR_LANES].copy_from_slice(&Compressed::new(hits).indices(j));
        count += hits.count_ones() as usize;
        first += PAIR_LANES as u32;
    }
    for other in rest {
        let (_, squared) = periodic.separation::<true>(position, *other);
        row[count] = first;
        count += (squared < radius_squared) as usize;
        first += 1;
    }
    count
}

/// Sorts one row's distinct candidates ascending. A remap after a reordering by cell keeps a
/// row in order but for the particles that changed cells since the last sort (the sort by cell
/// is stable), so a row that is sorted is left as it is and a short one is sorted by insertion
/// (linear in the length plus the displacements). Rows from the grid come as runs of a few
/// ascending indices (the list's cells are support + skin, not the cells the particles are
/// sorted by), which insertion sorts as fast as the standard sort does (`neighbours` bench,
/// `list_rebuild` and `list_remap`). A long row whose indices span at most
/// [`BITMAP_SPAN_PER_CANDIDATE`] times its length is sorted through a bitmap of that span
/// (`bitmap`, scratch): a bit set per candidate, then the set bits read in order — a few
/// instructions per candidate and per 64 indices of span, where the standard sort compares
/// and moves each candidate ≈ log₂ n times (measured: `sod-shock-tube --resolution 100`, ≈ 200
/// neighbours per particle and a list rebuilt often, 13 % fewer instructions). Every sort
/// gives the one ascending order of distinct values: the row is the same whichever runs.
fn sort_row(row: &mut [u32], bitmap: &mut Vec<u64>) {
    const INSERTION_UP_TO: usize = 64;
    if row.is_sorted() {
        return;
    }
    if row.len() > INSERTION_UP_TO {
        if !sort_by_bitmap(row, bitmap) {
            row.sort_unstable();
        }
        return;
    }
    for k in 1..row.len() {
        let value = row[k];
        let mut slot = k;
        while slot > 0 && row[slot - 1] > value {
            row[slot] = row[slot - 1];
            slot -= 1;
        }
        row[slot] = value;
    }
}

/// Indices of span per candidate up to which [`sort_row`] sorts a long row by a bitmap.
const BITMAP_SPAN_PER_CANDIDATE: usize = 32;

/// Sorts `row` (distinct values) ascending through a bitmap of its span if that span is at
/// most [`BITMAP_SPAN_PER_CANDIDATE`] × its length; returns whether it did (the row is left
/// as it was otherwise, also if it held a value twice).
fn sort_by_bitmap(row: &mut [u32], bitmap: &mut Vec<u64>) -> bool {
    let (low, high) = row
        .iter()
        .fold((u32::MAX, 0), |(low, high), &j| (low.min(j), high.max(j)));
    let span = (high - low) as usize + 1;
    if span > BITMAP_SPAN_PER_CANDIDATE * row.len() {
        return false;
    }
    bitmap.clear();
    bitmap.resize(span.div_ceil(64), 0);
    for &j in row.iter() {
        let offset = (j - low) as usize;
        bitmap[offset / 64] |= 1 << (offset % 64);
    }
    let set: usize = bitmap.iter().map(|word| word.count_ones() as usize).sum();
    if set != row.len() {
        return false;
    }
    let mut k = 0;
    for (w, &word) in bitmap.iter().enumerate() {
        let mut bits = word;
        while bits != 0 {
            row[k] = low + (64 * w) as u32 + bits.trailing_zeros();
            k += 1;
            bits &= bits - 1;
        }
    }
    true
}

/// Builds CSR arrays (`start`, `candidates`) for `count` particles in parallel: `fill(scratch,
/// i, out)` appends particle i's entries, which are then sorted ascending. Tasks of [`CHUNK`]
/// particles write their own buffers, concatenated in order, so the result does not depend on
/// the thread count.
#[allow(clippy::too_many_arguments)]
fn assemble<S, I, F>(
    count: usize,
    chunk_candidates: &mut Vec<Vec<u32>>,
    chunk_counts: &mut Vec<Vec<u32>>,
    start: &mut Vec<u32>,
    candidates: &mut Vec<u32>,
    init: I,
    fill: F,
) where
    I: Fn() -> S + Sync + Send,
    F: Fn(&mut S, usize, &mut Vec<u32>) + Sync + Send,
{
    let chunks = count.div_ceil(CHUNK);
    chunk_candidates.resize_with(chunks, Vec::new);
    chunk_counts.resize_with(chunks, Vec::new);
    chunk_candidates[..chunks]
        .par_iter_mut()
        .zip(chunk_counts[..chunks].par_iter_mut())
        .enumerate()
        .for_each_init(
            || (init(), Vec::new()),
            |(scratch, bitmap), (chunk, (out, counts))| {
                out.clear();
                counts.clear();
                for i in chunk * CHUNK..((chunk + 1) * CHUNK).min(count) {
                    let begin = out.len();
                    fill(scratch, i, out);
                    sort_row(&mut out[begin..], bitmap);
                    counts.push((out.len() - begin) as u32);
                }
            },
        );
    start.clear();
    start.reserve(count + 1);
    start.push(0);
    candidates.clear();
    let mut total = 0u32;
    for (out, counts) in chunk_candidates[..chunks]
        .iter()
        .zip(&chunk_counts[..chunks])
    {
        for &n in counts {
            total += n;
            start.push(total);
        }
        candidates.extend_from_slice(out);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use rand::{Rng, SeedableRng};
    use rand_chacha::ChaCha8Rng;

    fn domain<const D: usize>(periodic: [bool; D]) -> Domain<D> {
        let mut upper = Vector::<D>::from_element(0.7);
        upper[0] = 1.1;
        Domain {
            lower: Vector::<D>::from_element(-0.3),
            upper,
            periodic,
        }
    }

    fn random_positions<const D: usize>(
        domain: &Domain<D>,
        count: usize,
        seed: u64,
    ) -> Vec<Vector<D>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        (0..count)
            .map(|_| {
                Vector::<D>::from_fn(|axis, _| {
                    rng.random_range(domain.lower[axis]..domain.upper[axis])
                })
            })
            .collect()
    }

    /// Every particle moved by less than `largest` in a random direction, then wrapped.
    fn moved<const D: usize>(
        domain: &Domain<D>,
        positions: &[Vector<D>],
        largest: f64,
        seed: u64,
    ) -> Vec<Vector<D>> {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        positions
            .iter()
            .map(|position| {
                let direction = Vector::<D>::from_fn(|_, _| rng.random_range(-1.0..1.0));
                let step = direction.normalize() * rng.random_range(0.0..largest);
                let mut moved = position + step;
                domain.wrap(&mut moved);
                moved
            })
            .collect()
    }

    fn brute_force<const D: usize>(
        domain: &Domain<D>,
        positions: &[Vector<D>],
        i: usize,
        support: f64,
    ) -> Vec<usize> {
        (0..positions.len())
            .filter(|&j| j != i && domain.separation(&positions[i], &positions[j]).norm() < support)
            .collect()
    }

    fn neighbours_of<const D: usize>(
        list: &NeighborList<D>,
        positions: &[Vector<D>],
        i: usize,
    ) -> Vec<usize> {
        let mut found = Vec::new();
        list.for_each_neighbor(i, positions, |j, _, _| found.push(j));
        let mut hits = HitBuffer::default();
        let buffered = list.with_neighbors(
            i,
            positions,
            &mut hits,
            |squared, out| out.copy_from_slice(squared),
            |indices, _, _, _| indices.iter().map(|&j| j as usize).collect::<Vec<_>>(),
        );
        assert_eq!(found, buffered);
        found
    }

    fn check_reuse<const D: usize>(periodic: [bool; D], seed: u64) {
        let domain = domain(periodic);
        let support = 0.13;
        let mut list = NeighborList::new(domain, support).unwrap();
        assert!(list.skin() > 0.0);
        let built = random_positions(&domain, 700, seed);
        list.update(&built);
        assert_eq!(list.builds(), 1);
        // Within half the skin the list is kept and still finds every pair, in ascending j.
        let now = moved(&domain, &built, 0.49 * list.skin(), seed + 100);
        list.update(&now);
        assert_eq!(list.builds(), 1, "kept after moves below skin/2");
        for i in 0..now.len() {
            let found = neighbours_of(&list, &now, i);
            assert_eq!(
                found,
                brute_force(&domain, &now, i, support),
                "particle {i}"
            );
            for pair in found.windows(2) {
                assert!(pair[0] < pair[1]);
            }
        }
        // Beyond it, rebuilt.
        let far = moved(&domain, &built, 3.0 * list.skin(), seed + 200);
        list.update(&far);
        assert_eq!(list.builds(), 2);
        for i in 0..far.len() {
            assert_eq!(
                neighbours_of(&list, &far, i),
                brute_force(&domain, &far, i, support)
            );
        }
        // A different particle count: rebuilt.
        list.update(&far[..600]);
        assert_eq!(list.builds(), 3);
    }

    #[test]
    fn neighbour_list_kept_within_half_the_skin_finds_exactly_the_brute_force_pairs() {
        check_reuse::<2>([false, false], 1);
        check_reuse::<2>([true, false], 2);
        check_reuse::<2>([true, true], 3);
        check_reuse::<3>([false, false, false], 4);
        check_reuse::<3>([true, false, true], 5);
    }

    fn check_builds_agree<const D: usize>(periodic: [bool; D], count: usize, seed: u64) {
        let domain = domain(periodic);
        let positions = random_positions(&domain, count, seed);
        let mut from_grid = NeighborList::new(domain, 0.13).unwrap();
        from_grid.rebuild_from_grid(&positions);
        let mut from_all_pairs = NeighborList::new(domain, 0.13).unwrap();
        from_all_pairs.rebuild_from_all_pairs(&positions);
        assert_eq!(from_grid.start, from_all_pairs.start, "{count} particles");
        assert_eq!(from_grid.candidates, from_all_pairs.candidates);
        assert!(
            !from_grid.candidates.is_empty(),
            "{count} particles: no pairs to compare"
        );
    }

    #[test]
    fn the_list_from_all_pairs_holds_the_grids_candidates_in_its_order() {
        // Counts around the groups of four and around the 2D switch of `rebuild`.
        for (k, count) in [1, 2, 5, 130, 257, 511, 513].into_iter().enumerate() {
            let seed = 40 + k as u64;
            if count > 100 {
                check_builds_agree::<2>([false, false], count, seed);
                check_builds_agree::<2>([true, true], count, seed);
                check_builds_agree::<3>([true, false, true], count, seed);
            } else {
                // So few that there may be no pair: compared without asking for one.
                let domain = domain([true, false]);
                let positions = random_positions(&domain, count, seed);
                let mut list = NeighborList::new(domain, 0.13).unwrap();
                list.rebuild_from_all_pairs(&positions);
                let mut grid = NeighborList::new(domain, 0.13).unwrap();
                grid.rebuild_from_grid(&positions);
                assert_eq!((list.start, list.candidates), (grid.start, grid.candidates));
            }
        }
        check_builds_agree::<2>([true, false], 700, 50);
        check_builds_agree::<3>([true, true, true], 900, 51);
    }

    #[test]
    fn remapped_neighbour_list_equals_one_built_for_the_reordered_particles() {
        let domain = domain([true, false]);
        let positions = random_positions(&domain, 500, 7);
        let mut list = NeighborList::new(domain, 0.13).unwrap();
        list.update(&positions);
        // Reverse the order and drop every seventh particle.
        let indices: Vec<u32> = (0..positions.len() as u32)
            .rev()
            .filter(|k| k % 7 != 3)
            .collect();
        list.gather(&indices);
        let gathered: Vec<Vector<2>> = indices.iter().map(|&k| positions[k as usize]).collect();
        assert!(list.is_current(&gathered));
        let mut fresh = NeighborList::new(domain, 0.13).unwrap();
        fresh.update(&gathered);
        assert_eq!(list.start, fresh.start);
        assert_eq!(list.candidates, fresh.candidates);
        assert_eq!(list.builds(), 1);
    }

    #[test]
    fn a_row_is_sorted_ascending_whatever_its_order_length_and_span() {
        let mut rng = ChaCha8Rng::seed_from_u64(11);
        let mut bitmap = Vec::new();
        // Strides 3 and 100: a long row's span within and beyond the bitmap's reach.
        for (length, stride) in [0, 1, 2, 5, 63, 64, 65, 200]
            .into_iter()
            .flat_map(|length| [(length, 3), (length, 100)])
        {
            let mut values: Vec<u32> = (0..length as u32).map(|k| stride * k + 1).collect();
            let expected = values.clone();
            let mut sort_row = |values: &mut Vec<u32>| sort_row(values, &mut bitmap);
            sort_row(&mut values);
            assert_eq!(values, expected, "sorted, length {length}");
            for _ in 0..20 {
                // Nearly sorted (a few swaps) and shuffled.
                for _ in 0..3.min(length) {
                    let (a, b) = (rng.random_range(0..length), rng.random_range(0..length));
                    values.swap(a, b);
                }
                sort_row(&mut values);
                assert_eq!(values, expected, "nearly sorted, length {length}");
                for k in (1..length).rev() {
                    values.swap(k, rng.random_range(0..=k));
                }
                sort_row(&mut values);
                assert_eq!(values, expected, "shuffled, length {length}");
            }
        }
        // A value twice (not a row of the list): the bitmap declines, the standard sort keeps both.
        let mut values: Vec<u32> = (0..100).rev().chain([50]).collect();
        sort_row(&mut values, &mut bitmap);
        let mut expected: Vec<u32> = (0..100).chain([50]).collect();
        expected.sort_unstable();
        assert_eq!(values, expected);
    }

    /// Row by row: the compaction's hits, separations and squared distances against one
    /// candidate at a time in plain scalar code (the fold, the difference, the square).
    fn check_compaction<const D: usize>(periodic: [bool; D], seed: u64) {
        let domain = domain(periodic);
        let positions = random_positions(&domain, 600, seed);
        let support = 0.13;
        let mut list = NeighborList::new(domain, support).unwrap();
        list.update(&positions);
        let mut hits = HitBuffer::default();
        hits.reserve(list.longest_row());
        let (mut folded_rows, mut lengths) = (0, [false; PAIR_LANES]);
        for i in 0..positions.len() {
            let row = list.row(i);
            lengths[row.len() % PAIR_LANES] = true;
            let mut expected = Vec::new();
            for &j in row {
                let mut offset = positions[i] - positions[j as usize];
                for axis in 0..D {
                    if periodic[axis] {
                        let period = domain.length(axis);
                        if offset[axis] > 0.5 * period {
                            offset[axis] -= period;
                        } else if offset[axis] < -0.5 * period {
                            offset[axis] += period;
                        }
                    }
                }
                let squared = offset.norm_squared();
                if squared < support * support {
                    expected.push((j, offset.map(f64::to_bits), squared.to_bits()));
                }
            }
            let slices = hits.slices(row.len());
            let (index, offsets, squared, _) =
                list.candidates_within(i, row, &positions, slices, |_, _| {});
            let found: Vec<_> = (0..index.len())
                .map(|k| {
                    (
                        index[k],
                        offsets.at(k).map(f64::to_bits),
                        squared[k].to_bits(),
                    )
                })
                .collect();
            assert_eq!(found, expected, "row {i}");
            if list.needs_fold(&positions[i]) {
                folded_rows += 1;
            } else {
                let slices = hits.slices(row.len());
                let (index, _) =
                    list.unfolded_hits_within(positions[i], row, &positions, slices, |_, _| {});
                let indices: Vec<u32> = expected.iter().map(|hit| hit.0).collect();
                assert_eq!(index, indices.as_slice(), "row {i} without separations");
            }
        }
        assert!(
            lengths.iter().all(|&seen| seen),
            "rows of every length mod 4"
        );
        if periodic.contains(&true) {
            assert!(folded_rows > 0, "rows across a periodic face");
        }
    }

    #[test]
    fn the_compaction_in_lanes_keeps_the_bits_of_one_candidate_at_a_time() {
        check_compaction([false, false], 21);
        check_compaction([true, false], 22);
        check_compaction([true, true], 23);
        check_compaction([true, false, true], 24);
        check_compaction([false, false, false], 25);
    }

    #[test]
    fn short_periodic_axis_shortens_the_skin() {
        // 2.2 supports: the skin may not exceed 0.1 support.
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::new(0.22, 1.0),
            periodic: [true, false],
        };
        let list = NeighborList::new(domain, 0.1).unwrap();
        assert!((list.skin() - 0.01).abs() < 1e-12, "{}", list.skin());
    }
}
