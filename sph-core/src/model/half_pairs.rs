//! `HalfPairs<D>`: every candidate pair of the neighbour list once (i < j, within support +
//! skin at the list's build), by row i, and a colouring of the rows into blocks for the
//! half-list passes. A pass keeps, row by row, the candidates within the support at the current
//! positions (without a branch, as the gather passes do), so it evaluates exactly the
//! interacting pairs while the half list itself is remade only when the neighbour list is.
//!
//! A half-list pass evaluates each pair once and adds its two halves to i and j (Newton's
//! third law for the momentum terms), so it does half the pair work of a gather pass. Its
//! scatter to j must neither race nor depend on the thread count. Rows are cut into blocks of
//! [`block_size`] consecutive particles; block b writes the blocks of its rows and of their
//! candidates j. Blocks are coloured greedily in ascending order so that no two blocks of one
//! colour write a common block; a pass runs the colours one after another and the blocks of a
//! colour in parallel, each block its rows in ascending i and each row its partners in
//! ascending j. Every particle is then written by at most one block per colour, in an order
//! fixed by the colouring and the pairs: the sums are bitwise the same for any thread count.
//!
//! The colouring is a function of the neighbour list, i.e. of the positions at its build (the
//! interacting pairs alone would need a search per evaluation: it cost as much as the density
//! pass). Two runs with the same list history give the same bits; a checkpoint stores the
//! list's reference positions so that a resumed run does. The periodic wrap is no special
//! case: a pair across a periodic face is owned by its lower index and simply makes its block
//! write a far block, which the colouring sees.

use rayon::prelude::*;

use super::neighbor_list::NeighborList;
use crate::particles::ParticleKind;

/// Rows per block of the colouring for `count` particles: 256 for large systems (few colours,
/// little scheduling), down to 32 so that small ones (a few thousand particles) still have
/// several blocks per colour to run in parallel. A function of the particle count alone, so
/// the thread count never changes the schedule.
pub(crate) fn block_size(count: usize) -> usize {
    (count / 64).next_power_of_two().clamp(32, 256)
}

/// Rows of block `block` (of `block_size` rows) among `count` particles.
fn rows_of(block: usize, block_size: usize, count: usize) -> std::ops::Range<usize> {
    let first = block * block_size;
    first..(first + block_size).min(count)
}

/// The candidate pairs i < j of one neighbour list, with the block colouring.
#[derive(Debug, Clone, Default)]
pub(crate) struct HalfPairs<const D: usize> {
    /// `start[i]..start[i + 1]` indexes `partners` for row i.
    start: Vec<u32>,
    /// Candidates j > i of each row, ascending.
    partners: Vec<u32>,
    /// Block ids of each colour, ascending; the colours in the order a pass runs them.
    colours: Vec<Vec<u32>>,
    /// The neighbour list's generation the pairs were made from (0: never made; a list in
    /// use has been built, so its generation is at least 1).
    generation: u64,
    /// Which particles the predicate kept pairs for (its input, compared before reuse).
    key: Vec<ParticleKind>,
    /// Rows per block ([`block_size`] of the particle count).
    block: usize,
    /// Per-block output of the last build: partners, per-row counts, blocks written.
    block_partners: Vec<Vec<u32>>,
    block_counts: Vec<Vec<u32>>,
    block_writes: Vec<Vec<u32>>,
    /// Colouring scratch: `claimed[c][w]` when a block of colour c writes block w.
    claimed: Vec<Vec<bool>>,
    /// Per row: whether it may need the fold to the minimum image
    /// ([`NeighborList::may_need_fold`]), so that a pass tests a flag, not the position.
    may_fold: Vec<bool>,
}

impl<const D: usize> HalfPairs<D> {
    /// Makes the pairs those of `list` (which must be current): remade unless they were made
    /// from the same generation of the list with the same `key`. `keep(i, j)` drops pairs no
    /// pass needs (e.g. wall–wall pairs with Adami walls); it must be a function of `key`.
    /// Returns whether they were remade.
    pub(crate) fn update(
        &mut self,
        list: &NeighborList<D>,
        key: &[ParticleKind],
        keep: impl Fn(usize, usize) -> bool + Sync,
    ) -> bool {
        if self.generation == list.generation() && self.key.as_slice() == key {
            return false;
        }
        self.build(list, key.len(), keep);
        self.may_fold.clear();
        self.may_fold
            .extend((0..key.len()).map(|i| list.may_need_fold(i)));
        self.generation = list.generation();
        self.key.clear();
        self.key.extend_from_slice(key);
        true
    }

    /// Whether row i may need the fold ([`NeighborList::may_need_fold`] of the list the
    /// pairs were made from).
    #[inline(always)]
    pub(crate) fn may_need_fold(&self, i: usize) -> bool {
        self.may_fold[i]
    }

    /// Candidates j > i of row i, ascending.
    #[inline(always)]
    pub(crate) fn row(&self, i: usize) -> &[u32] {
        &self.partners[self.start[i] as usize..self.start[i + 1] as usize]
    }

    /// The candidates of the consecutive rows `rows`, row after row.
    pub(crate) fn candidates_of(&self, rows: std::ops::Range<usize>) -> &[u32] {
        &self.partners[self.start[rows.start] as usize..self.start[rows.end] as usize]
    }

    /// The colours, each a list of block ids, in pass order.
    pub(crate) fn colours(&self) -> &[Vec<u32>] {
        &self.colours
    }

    /// Rows of block `block` among `count` particles.
    pub(crate) fn block_rows(&self, block: u32, count: usize) -> std::ops::Range<usize> {
        rows_of(block as usize, self.block, count)
    }

    /// Blocks among `count` particles.
    pub(crate) fn block_count(&self, count: usize) -> usize {
        count.div_ceil(self.block.max(1))
    }

    /// Rows per block.
    #[cfg(test)]
    pub(crate) fn block(&self) -> usize {
        self.block
    }

    fn build(
        &mut self,
        list: &NeighborList<D>,
        count: usize,
        keep: impl Fn(usize, usize) -> bool + Sync,
    ) {
        self.fill(count, |i, partners| {
            let row = list.row(i);
            // Rows are ascending: the candidates j > i are a suffix.
            let higher = &row[row.partition_point(|&j| (j as usize) <= i)..];
            partners.extend(higher.iter().copied().filter(|&j| keep(i, j as usize)));
        });
    }

    /// Runs `row(i, partners)` (append row i's partners j > i, ascending) over every
    /// particle, blocks in parallel, and assembles the pairs and the colouring.
    fn fill(&mut self, count: usize, row: impl Fn(usize, &mut Vec<u32>) + Sync) {
        let block_size = block_size(count);
        self.block = block_size;
        let blocks = count.div_ceil(block_size);
        self.block_partners.resize_with(blocks, Vec::new);
        self.block_counts.resize_with(blocks, Vec::new);
        self.block_writes.resize_with(blocks, Vec::new);
        self.block_partners[..blocks]
            .par_iter_mut()
            .zip(self.block_counts[..blocks].par_iter_mut())
            .zip(self.block_writes[..blocks].par_iter_mut())
            .enumerate()
            .for_each(|(block, ((out, counts), writes))| {
                out.clear();
                counts.clear();
                writes.clear();
                writes.push(block as u32);
                for i in rows_of(block, block_size, count) {
                    let begin = out.len();
                    row(i, out);
                    counts.push((out.len() - begin) as u32);
                }
                // A block writes a handful of blocks: a linear scan keeps them distinct.
                let mut last = u32::MAX;
                for &j in out.iter() {
                    let written = j / block_size as u32;
                    if written != last && !writes.contains(&written) {
                        writes.push(written);
                    }
                    last = written;
                }
                writes.sort_unstable();
                writes.dedup();
            });
        self.start.clear();
        self.start.reserve(count + 1);
        self.start.push(0);
        self.partners.clear();
        let mut total = 0u32;
        for (out, counts) in self.block_partners[..blocks]
            .iter()
            .zip(&self.block_counts[..blocks])
        {
            for &n in counts {
                total += n;
                self.start.push(total);
            }
            self.partners.extend_from_slice(out);
        }
        self.colour(blocks);
    }

    /// Greedy colouring in ascending block order: each block takes the first colour none of
    /// whose blocks writes a block it writes.
    fn colour(&mut self, blocks: usize) {
        for colour in &mut self.colours {
            colour.clear();
        }
        for claimed in &mut self.claimed {
            claimed.clear();
            claimed.resize(blocks, false);
        }
        for block in 0..blocks {
            let writes = &self.block_writes[block];
            let free = self
                .claimed
                .iter()
                .position(|claimed| writes.iter().all(|&w| !claimed[w as usize]));
            let colour = free.unwrap_or_else(|| {
                self.claimed.push(vec![false; blocks]);
                if self.colours.len() < self.claimed.len() {
                    self.colours.push(Vec::new());
                }
                self.claimed.len() - 1
            });
            for &w in writes {
                self.claimed[colour][w as usize] = true;
            }
            self.colours[colour].push(block as u32);
        }
        let used = self.colours.iter().take_while(|c| !c.is_empty()).count();
        self.colours.truncate(used);
        self.claimed.truncate(used);
    }
}
