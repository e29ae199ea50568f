//! The half-list pair pass: each pair of [`HalfPairs`] within the support evaluated once, its
//! two halves added to i (in lanes, see [`super::LANES`]) and to j (scattered), block colour by
//! block colour.
//!
//! The scatter goes to per-particle accumulators that are plain f64 bits in `AtomicU64`s:
//! relaxed loads and stores, which compile to ordinary moves. They are not read-modify-write
//! atomics and need not be — the colouring guarantees one writer per particle within a colour,
//! and rayon's join orders the colours — they only let disjoint, data-dependent writes from
//! several threads be expressed in safe Rust.
//!
//! A row's pairs within the support are compacted from its candidates and their kernel
//! gradient factors computed (one √ each) before the terms run. Kick-drift-kick evaluates its
//! density pass and its force pass at the same positions, so the density pass records each
//! row's hits (index j and gradient factor, compacted straight into a per-block record) and the
//! force pass replays them, recomputing only rᵢⱼ and r² (a subtraction, from the same
//! operands: the same bits). The record costs the density pass next to nothing and takes the
//! compaction and the kernel evaluations off the force pass (≈ 10 % of a 2D step). The replay
//! recomputes rᵢⱼ and r² inside the pair loop, four hits at a time in lanes, rather than into
//! a buffer the loop then reads back (the force pass's pair loop is bound by its loads and
//! stores, not its arithmetic). With the scalar pair loop, 3D was faster with the buffer;
//! in lanes, recomputing takes ≈ 10 % off a 3D step too.
//!
//! A search (the recording density pass, the one-evaluation pass) of a row that needs no
//! minimum-image fold keeps only its hits' indices and gradient factors and recomputes the
//! separations in the pair loop, as the replay does (one store per candidate and a gather of
//! stored separations per hit fewer: ≈ 7 % of a 2D step's instructions); a row near a
//! periodic face keeps its folded separations from the compaction, whose scalar fold is
//! cheaper than the fold in lanes.
//!
//! The pair loop runs the terms on four hits of a row at once ([`crate::terms::lanes`]): hit
//! k in lane k mod 4, the rest of a row (fewer than four) one at a time; each lane's sums are
//! the ones the scalar loop adds, in its order, so the results are the same bits.

use std::sync::Mutex;
use std::sync::atomic::{AtomicU64, Ordering};

use rayon::prelude::*;

use super::half_pairs::HalfPairs;
use super::neighbor_list::{HitBuffer, HitSlices, NeighborList, Offsets, Periodic, RowHits};
use super::per_thread::PerThread;
use super::{ForceRate, LaneItem, PairSum};
use crate::dimension::Vector;
use crate::integrator::StateView;
use crate::kernel::Kernel;
use crate::particles::ParticleKind;
use crate::terms::{
    FieldsView, Lanes, PAIR_LANES, Pair, PairLanes, PairTerm, ParticleFields, ParticleRate,
    VectorLanes,
};

/// One f64 that one writer at a time adds to.
#[derive(Debug, Default)]
struct Accumulator(AtomicU64);

impl Accumulator {
    #[inline(always)]
    fn get(&self) -> f64 {
        f64::from_bits(self.0.load(Ordering::Relaxed))
    }
    #[inline(always)]
    fn set(&self, value: f64) {
        self.0.store(value.to_bits(), Ordering::Relaxed);
    }
    #[inline(always)]
    fn add(&self, value: f64) {
        self.set(self.get() + value);
    }
}

/// Per-particle sums of a half-list pass. A pass's sums are read out with
/// [`SharedRates::take_into`], which zeroes them as it reads, so the next pass need not clear
/// them in a loop of its own; `clean` says whether every accumulator is zero.
#[derive(Debug, Default)]
pub(crate) struct SharedRates<const D: usize> {
    acceleration: Vec<[Accumulator; D]>,
    density_rate: Vec<Accumulator>,
    energy_rate: Vec<Accumulator>,
    /// One per particle while the terms write [`ParticleRate::auxiliary`], empty otherwise.
    auxiliary: Vec<[Accumulator; D]>,
    clean: bool,
}

/// Which optional components a pass's terms write ([`PairTerm::CHANGES_ENERGY`],
/// [`PairTerm::WRITES_AUXILIARY`]): constants, so the branches on them fold away.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Writes {
    energy: bool,
    auxiliary: bool,
}

impl Writes {
    /// What the terms `T` can write (the accumulators a pass keeps and clears).
    #[inline(always)]
    pub(crate) const fn of<const D: usize, T: PairTerm<D>>() -> Self {
        Self {
            energy: T::CHANGES_ENERGY,
            auxiliary: T::WRITES_AUXILIARY,
        }
    }

    /// What `terms` write as switched on ([`PairTerm::writes_auxiliary`]): the scatter of
    /// each pair's j half, which skips the extra vector of a term set whose writer is off.
    #[inline(always)]
    pub(crate) fn switched_on<const D: usize, T: PairTerm<D>>(terms: &T) -> Self {
        Self {
            energy: T::CHANGES_ENERGY,
            auxiliary: T::WRITES_AUXILIARY && terms.writes_auxiliary(),
        }
    }
}

impl<const D: usize> SharedRates<D> {
    /// Hands particle i's sum of type `R` (of the terms `T`) to `write(i, sum, &mut out[i])` for every i, in
    /// parallel, zeroing the sums as it reads them (`out` has one entry per particle of the
    /// last pass). Afterwards every accumulator is zero again: a pass touches only the
    /// components of its `R`, all of which are taken here.
    pub(crate) fn take_into<T: PairTerm<D>, R: Shared<D>, V: Send>(
        &mut self,
        out: &mut [V],
        write: impl Fn(usize, R, &mut V) + Sync,
    ) {
        let writes = Writes::of::<D, T>();
        let whole = out.len() == self.density_rate.len();
        let shared = &*self;
        out.par_iter_mut()
            .enumerate()
            .with_min_len(crate::PARTICLES_PER_TASK)
            .for_each(|(i, value)| {
                let sum = R::load(shared, i, writes);
                R::clear(shared, i, writes);
                write(i, sum, value);
            });
        self.clean = whole;
    }

    /// Room for `n` particles' sums, the extra vector's only if `auxiliary`.
    fn resize(&mut self, n: usize, auxiliary: bool) {
        let vectors = || std::array::from_fn(|_| Accumulator::default());
        self.acceleration.resize_with(n, vectors);
        self.density_rate.resize_with(n, Accumulator::default);
        self.energy_rate.resize_with(n, Accumulator::default);
        self.auxiliary
            .resize_with(if auxiliary { n } else { 0 }, vectors);
    }

    #[inline(always)]
    pub(crate) fn acceleration(&self, p: usize) -> Vector<D> {
        vector(&self.acceleration[p])
    }

    /// Particle p's extra vector (zero when the terms write none).
    #[inline(always)]
    fn auxiliary(&self, p: usize, writes: Writes) -> Vector<D> {
        if writes.auxiliary {
            vector(&self.auxiliary[p])
        } else {
            Vector::<D>::zeros()
        }
    }

    #[inline(always)]
    fn clear_vectors(&self, p: usize, writes: Writes) {
        for accumulator in &self.acceleration[p] {
            accumulator.set(0.0);
        }
        if writes.auxiliary {
            for accumulator in &self.auxiliary[p] {
                accumulator.set(0.0);
            }
        }
    }
}

#[inline(always)]
fn add_vector<const D: usize>(accumulators: &[Accumulator; D], value: &Vector<D>) {
    for (axis, accumulator) in accumulators.iter().enumerate() {
        accumulator.add(value[axis]);
    }
}

#[inline(always)]
fn vector<const D: usize>(accumulators: &[Accumulator; D]) -> Vector<D> {
    Vector::<D>::from_fn(|axis, _| accumulators[axis].get())
}

/// The per-particle sums as slices (the extra vector's empty unless the terms write it), for
/// the pair loops: held as slices in the loop instead of reached through [`SharedRates`], the
/// compiler keeps their addresses and lengths in registers (the accumulators' stores would
/// otherwise make it reload them from the struct at every pair).
#[derive(Debug, Clone, Copy)]
pub(crate) struct Accumulators<'a, const D: usize> {
    acceleration: &'a [[Accumulator; D]],
    density_rate: &'a [Accumulator],
    energy_rate: &'a [Accumulator],
    auxiliary: &'a [[Accumulator; D]],
}

impl<const D: usize> SharedRates<D> {
    /// The sums of every particle as slices.
    fn accumulators(&self) -> Accumulators<'_, D> {
        Accumulators {
            acceleration: &self.acceleration,
            density_rate: &self.density_rate,
            energy_rate: &self.energy_rate,
            auxiliary: &self.auxiliary,
        }
    }
}

impl<'a, const D: usize> Accumulators<'a, D> {
    /// The sums of the first `n` particles, every slice exactly `n` long (the extra vector's
    /// left empty when it is).
    #[inline(always)]
    fn first(self, n: usize) -> Self {
        Self {
            acceleration: &self.acceleration[..n],
            density_rate: &self.density_rate[..n],
            energy_rate: &self.energy_rate[..n],
            auxiliary: if self.auxiliary.is_empty() {
                self.auxiliary
            } else {
                &self.auxiliary[..n]
            },
        }
    }

    /// Adds the force components of `rate` (acceleration, and what `writes` says) to p.
    #[inline(always)]
    fn add_forces(&self, p: usize, rate: &ParticleRate<D>, writes: Writes) {
        add_vector(&self.acceleration[p], &rate.acceleration);
        if writes.energy {
            self.energy_rate[p].add(rate.energy_rate);
        }
        if writes.auxiliary {
            add_vector(&self.auxiliary[p], &rate.auxiliary);
        }
    }
}

impl<const D: usize> Clone for SharedRates<D> {
    /// A fresh, empty accumulator set (the sums are scratch of one pass).
    fn clone(&self) -> Self {
        Self::default()
    }
}

/// A pass's sum type as it sits in [`SharedRates`].
pub(crate) trait Shared<const D: usize>: Sized {
    /// Zeroes the components this sum uses, for particle p.
    fn clear(shared: &SharedRates<D>, p: usize, writes: Writes);
    /// Adds `self` to particle p; the optional components only if the pass's terms write
    /// them.
    fn add_to(&self, shared: &Accumulators<'_, D>, p: usize, writes: Writes);
    /// Particle p's sum.
    fn load(shared: &SharedRates<D>, p: usize, writes: Writes) -> Self;
}

impl<const D: usize> Shared<D> for f64 {
    #[inline(always)]
    fn clear(shared: &SharedRates<D>, p: usize, _writes: Writes) {
        shared.density_rate[p].set(0.0);
    }
    #[inline(always)]
    fn add_to(&self, shared: &Accumulators<'_, D>, p: usize, _writes: Writes) {
        shared.density_rate[p].add(*self);
    }
    #[inline(always)]
    fn load(shared: &SharedRates<D>, p: usize, _writes: Writes) -> Self {
        shared.density_rate[p].get()
    }
}

impl<const D: usize> Shared<D> for ForceRate<D> {
    #[inline(always)]
    fn clear(shared: &SharedRates<D>, p: usize, writes: Writes) {
        shared.clear_vectors(p, writes);
        shared.energy_rate[p].set(0.0);
    }
    #[inline(always)]
    fn add_to(&self, shared: &Accumulators<'_, D>, p: usize, writes: Writes) {
        shared.add_forces(p, &self.0, writes);
    }
    #[inline(always)]
    fn load(shared: &SharedRates<D>, p: usize, writes: Writes) -> Self {
        ForceRate(ParticleRate {
            acceleration: shared.acceleration(p),
            density_rate: 0.0,
            energy_rate: shared.energy_rate[p].get(),
            auxiliary: shared.auxiliary(p, writes),
        })
    }
}

impl<const D: usize> Shared<D> for ParticleRate<D> {
    #[inline(always)]
    fn clear(shared: &SharedRates<D>, p: usize, writes: Writes) {
        ForceRate::<D>::clear(shared, p, writes);
        <f64 as Shared<D>>::clear(shared, p, writes);
    }
    #[inline(always)]
    fn add_to(&self, shared: &Accumulators<'_, D>, p: usize, writes: Writes) {
        shared.add_forces(p, self, writes);
        shared.density_rate[p].add(self.density_rate);
    }
    #[inline(always)]
    fn load(shared: &SharedRates<D>, p: usize, writes: Writes) -> Self {
        ParticleRate {
            acceleration: shared.acceleration(p),
            density_rate: shared.density_rate[p].get(),
            energy_rate: shared.energy_rate[p].get(),
            auxiliary: shared.auxiliary(p, writes),
        }
    }
}

/// Everything a half-list pass reads.
pub(crate) struct PassInputs<'a, const D: usize, K, T> {
    pub(crate) list: &'a NeighborList<D>,
    pub(crate) pairs: &'a HalfPairs<D>,
    pub(crate) kernel: &'a K,
    pub(crate) terms: &'a T,
    pub(crate) state: &'a StateView<'a, D>,
    pub(crate) fields: &'a ParticleFields<D>,
}

/// The interacting pairs of one block's rows as a pass found them, row after row: per row the
/// count, then the partners j and their mapped kernel values (gradient factors); for a row
/// that folds to the minimum image also the separations, axis by axis (a replay reads them
/// where it would otherwise fold again; left unwritten for the other rows).
#[derive(Debug, Clone)]
struct BlockHits<const D: usize> {
    counts: Vec<u32>,
    index: Vec<u32>,
    mapped: Vec<f64>,
    offset: [Vec<f64>; D],
}

impl<const D: usize> Default for BlockHits<D> {
    fn default() -> Self {
        Self {
            counts: Vec::new(),
            index: Vec::new(),
            mapped: Vec::new(),
            offset: std::array::from_fn(|_| Vec::new()),
        }
    }
}

/// The interacting pairs a pass found, block by block, for a later pass at the same positions
/// over the same half list (kick-drift-kick's force pass after its density pass): that pass
/// then skips the candidate compaction and the kernel evaluations. One lock per block per
/// pass (uncontended: a block is run by one task), which lets the blocks of a colour write
/// their own records in safe Rust.
#[derive(Debug, Default)]
pub(crate) struct RecordedHits<const D: usize> {
    blocks: Vec<Mutex<BlockHits<D>>>,
}

impl<const D: usize> Clone for RecordedHits<D> {
    /// A copy of the record (a model cloned between its density and force passes replays
    /// the same pairs as the original).
    fn clone(&self) -> Self {
        let blocks = self.blocks.iter().map(|block| {
            let block = block
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            Mutex::new(block.clone())
        });
        Self {
            blocks: blocks.collect(),
        }
    }
}

impl<const D: usize> RecordedHits<D> {
    /// Makes room for the records of `blocks` blocks (before a recording pass).
    fn prepare(&mut self, blocks: usize) {
        self.blocks.resize_with(blocks, Default::default);
    }
}

/// Where a pass gets each row's interacting pairs.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Hits {
    /// Compacted from the row's candidates at the current positions.
    Search,
    /// Compacted, and recorded (the density pass).
    Record,
    /// The hits recorded by the last `Record` pass, which ran at the same positions over the
    /// same half list (the caller's guarantee): the force pass right after the density pass.
    Replay,
}

/// What the pair loop reads and writes per particle, every slice exactly `n` long (the extra
/// vector's sums empty when the terms write none): one check of j < n then serves every
/// array at a pair, where slices of unrelated lengths cost a compare and a branch each.
#[derive(Debug, Clone, Copy)]
struct Operands<'a, const D: usize> {
    positions: &'a [Vector<D>],
    velocity: &'a [Vector<D>],
    mass: &'a [f64],
    kind: &'a [ParticleKind],
    fields: FieldsView<'a, D>,
    sums: Accumulators<'a, D>,
}

impl<'a, const D: usize> Operands<'a, D> {
    /// The operands of the first `n` particles, every slice cut to exactly `n` here, where the
    /// pair loop sees it (a length read back from memory is, to the compiler, unrelated to
    /// the others: the accumulators' stores may have changed it).
    #[inline(always)]
    fn first(
        n: usize,
        state: &StateView<'a, D>,
        fields: &'a ParticleFields<D>,
        sums: Accumulators<'a, D>,
    ) -> Self {
        Self {
            positions: &state.position[..n],
            velocity: &state.velocity[..n],
            mass: &state.mass[..n],
            kind: &state.kind[..n],
            fields: fields.view(n),
            sums: sums.first(n),
        }
    }
}

/// What a row's pair loop takes besides the per-particle operands: the block's copy of the
/// terms, the kernel's smoothing length, the neighbour list (for the separations).
struct PairInputs<'a, const D: usize, T> {
    terms: &'a T,
    smoothing_length: f64,
    list: &'a NeighborList<D>,
}

/// Runs the pass: afterwards `R::load(shared, p)` is particle p's sum over all its pairs (to
/// be read with [`SharedRates::take_into`]).
pub(crate) fn half_pass<const D: usize, K, T, R>(
    inputs: &PassInputs<'_, D, K, T>,
    shared: &mut SharedRates<D>,
    recorded: &mut RecordedHits<D>,
    hit_buffers: &mut PerThread<HitBuffer<D>>,
    source: Hits,
) where
    K: Kernel<D>,
    T: PairTerm<D>,
    R: PairSum<D, T> + Shared<D>,
{
    let n = inputs.state.position.len();
    shared.resize(n, T::WRITES_AUXILIARY);
    if !shared.clean {
        // Sums a pass left unread (or a fresh set): zero every component.
        let all = &*shared;
        (0..n)
            .into_par_iter()
            .with_min_len(crate::PARTICLES_PER_TASK)
            .for_each(|p| ParticleRate::<D>::clear(all, p, Writes::of::<D, T>()));
    }
    // Dirty until the caller takes the sums.
    shared.clean = false;
    let sums = shared.accumulators();
    if source == Hits::Record {
        recorded.prepare(inputs.pairs.block_count(n));
    }
    let recorded = &*recorded;
    let longest = inputs.list.longest_row();
    hit_buffers.prepare(|hits| hits.reserve(longest));
    let hit_buffers = &*hit_buffers;
    let writes = Writes::of::<D, T>();
    for colour in inputs.pairs.colours() {
        colour.par_iter().for_each(|&block| {
            let operands = Operands::first(n, inputs.state, inputs.fields, sums);
            // The block's own copies of the kernel and the terms: their parameters then stay
            // in registers (reached through the shared references, the compiler reloads them
            // at every pair, as the accumulators' stores might have changed them).
            let kernel = *inputs.kernel;
            let terms = inputs.terms.clone();
            let pair_inputs = PairInputs {
                terms: &terms,
                smoothing_length: kernel.smoothing_length(),
                list: inputs.list,
            };
            // The pair terms take the kernel gradient factor of each pair.
            let map = |squared: &[f64], out: &mut [f64]| {
                kernel.gradient_factors_of_squared(squared, out);
            };
            let block_rows = inputs.pairs.block_rows(block, n);
            if source == Hits::Search {
                let mut hits = hit_buffers.lock();
                for i in block_rows {
                    let candidates = inputs.pairs.row(i);
                    let slices = hits.slices(candidates.len());
                    let fold = inputs.pairs.may_need_fold(i);
                    let (sum, _): (R, usize) = searched_row::<D, T, R, false>(
                        &pair_inputs,
                        operands,
                        fold,
                        i,
                        candidates,
                        slices,
                        map,
                    );
                    sum.add_to(&operands.sums, i, writes);
                }
                return;
            }
            let mut block_hits = recorded.blocks[block as usize]
                .lock()
                .unwrap_or_else(std::sync::PoisonError::into_inner);
            let BlockHits {
                counts,
                index,
                mapped,
                offset,
            } = &mut *block_hits;
            if source == Hits::Record {
                let mut hits = hit_buffers.lock();
                // Room for every candidate of the block's rows (a row keeps at most its
                // candidates), so no row's compaction can run past the end.
                let room = inputs.pairs.candidates_of(block_rows.clone()).len();
                if index.len() < room {
                    index.resize(room, 0);
                    mapped.resize(room, 0.0);
                    for axis in offset.iter_mut() {
                        axis.resize(room, 0.0);
                    }
                }
                counts.clear();
                let mut first = 0;
                for i in block_rows {
                    let candidates = inputs.pairs.row(i);
                    let kept = (&mut index[first..], &mut mapped[first..]);
                    let kept_offsets = offset.each_mut().map(|axis| &mut axis[first..]);
                    let slices = hits.slices_with(candidates.len(), kept.0, kept.1, kept_offsets);
                    let fold = inputs.pairs.may_need_fold(i);
                    let (sum, count): (R, usize) = searched_row::<D, T, R, true>(
                        &pair_inputs,
                        operands,
                        fold,
                        i,
                        candidates,
                        slices,
                        map,
                    );
                    sum.add_to(&operands.sums, i, writes);
                    counts.push(count as u32);
                    first += count;
                }
            } else {
                debug_assert_eq!(
                    counts.len(),
                    block_rows.len(),
                    "a replay of another half list"
                );
                let mut first = 0;
                for (i, &count) in block_rows.zip(counts.iter()) {
                    let last = first + count as usize;
                    let (indices, mapped) = (&index[first..last], &mapped[first..last]);
                    let sum: R = if inputs.pairs.may_need_fold(i) {
                        // The recording pass kept this row's folded separations.
                        let offsets = Offsets(offset.each_ref().map(|axis| &axis[first..last]));
                        let separations = Recorded { offsets };
                        pair_sum_with(&pair_inputs, operands, i, indices, mapped, separations)
                    } else {
                        unfolded_pair_sum(&pair_inputs, operands, i, indices, mapped)
                    };
                    sum.add_to(&operands.sums, i, writes);
                    first = last;
                }
            }
        });
    }
}

/// Row i of a searching pass: its hits compacted from `candidates` into `slices` (every
/// separation folded when `fold`, the half list's [`HalfPairs::may_need_fold`]; kept only
/// then), the sum of their i halves while the j halves go to the sums, and how many hits.
/// `CALL`: the compaction as a call of its own (the recording pass), else inlined (the
/// one-evaluation pass): a measured choice, see
/// [`NeighborList::folded_candidates_within_call`].
#[inline(always)]
fn searched_row<const D: usize, T, R, const CALL: bool>(
    inputs: &PairInputs<'_, D, T>,
    operands: Operands<'_, D>,
    fold: bool,
    i: usize,
    candidates: &[u32],
    slices: HitSlices<'_, D>,
    map: impl Fn(&[f64], &mut [f64]),
) -> (R, usize)
where
    T: PairTerm<D>,
    R: PairSum<D, T> + Shared<D>,
{
    let (list, positions) = (inputs.list, operands.positions);
    if fold {
        let row = if CALL {
            list.folded_candidates_within_call(i, candidates, positions, slices, map)
        } else {
            list.folded_candidates_within(i, candidates, positions, slices, map)
        };
        let count = row.0.len();
        (pair_sum(inputs, operands, i, row), count)
    } else {
        let position = positions[i];
        let (indices, mapped) = if CALL {
            list.unfolded_hits_within_call(position, candidates, positions, slices, map)
        } else {
            list.unfolded_hits_within(position, candidates, positions, slices, map)
        };
        let sum = unfolded_pair_sum(inputs, operands, i, indices, mapped);
        (sum, indices.len())
    }
}

/// Σ over row i's hits of the i halves (returned) while the j halves go to the sums.
#[inline(always)]
fn pair_sum<const D: usize, T, R>(
    inputs: &PairInputs<'_, D, T>,
    operands: Operands<'_, D>,
    i: usize,
    (indices, offsets, squared, factors): RowHits<'_, D>,
) -> R
where
    T: PairTerm<D>,
    R: PairSum<D, T> + Shared<D>,
{
    let separations = Stored { offsets, squared };
    pair_sum_with(inputs, operands, i, indices, factors, separations)
}

/// [`pair_sum_with`] over hits `indices` of a row that needs no fold to the minimum image
/// (with their kernel gradient factors `factors`), the separations recomputed from the
/// positions at each pair.
#[inline(always)]
fn unfolded_pair_sum<const D: usize, T, R>(
    inputs: &PairInputs<'_, D, T>,
    operands: Operands<'_, D>,
    i: usize,
    indices: &[u32],
    factors: &[f64],
) -> R
where
    T: PairTerm<D>,
    R: PairSum<D, T> + Shared<D>,
{
    let separations = Recomputed::new(inputs.list, operands.positions, i);
    pair_sum_with(inputs, operands, i, indices, factors, separations)
}

/// Σ over row i's hits `indices` of the i halves (returned) while the j halves go to the
/// sums; each hit's separation and squared distance from `separations`.
#[inline(always)]
fn pair_sum_with<const D: usize, T, R, S>(
    inputs: &PairInputs<'_, D, T>,
    operands: Operands<'_, D>,
    i: usize,
    indices: &[u32],
    gradient_factors: &[f64],
    separations: S,
) -> R
where
    T: PairTerm<D>,
    R: PairSum<D, T> + Shared<D>,
    S: Separations<D>,
{
    let items = HalfPairItems {
        terms: inputs.terms,
        writes: Writes::switched_on(inputs.terms),
        i,
        indices,
        separations,
        gradient_factors: &gradient_factors[..indices.len()],
        velocity_i: operands.velocity[i],
        mass_i: operands.mass[i],
        i_is_fluid: operands.kind[i] == ParticleKind::Fluid,
        operands,
        smoothing_length: inputs.smoothing_length,
    };
    lane_pair_sum(&items)
}

/// Σ over a row's hits of the i halves, the j halves scattered: each full group of
/// [`PAIR_LANES`] hits evaluated at once by the terms' lane forms, hit k in lane k mod 4, the
/// rest (fewer than four) one by one into lanes 0, 1, 2; the lanes then summed as
/// [`lane_sum`](super::lane_sum) sums them. The same sums, in the same order, as `lane_sum` over
/// the items.
/// (Padding the last group to four lanes and masking the extra ones out instead was measured
/// slower: the rest is 1.5 hits per row on average.)
#[inline(always)]
fn lane_pair_sum<const D: usize, T, R, S>(items: &HalfPairItems<'_, D, T, S>) -> R
where
    T: PairTerm<D>,
    R: PairSum<D, T> + Shared<D>,
    S: Separations<D>,
{
    let count = items.indices.len();
    let full = count - count % PAIR_LANES;
    let mut lanes = R::lanes_identity();
    let mut base = 0;
    while base < full {
        let pairs = items.lanes(base);
        let mut others = R::lanes_identity();
        R::accumulate_lanes(items.terms, &pairs, &mut lanes, &mut others);
        for (l, &j) in pairs.j.iter().enumerate() {
            R::lane(&others, l).add_to(&items.operands.sums, j, items.writes);
        }
        base += PAIR_LANES;
    }
    let [mut l0, mut l1, mut l2, l3] = std::array::from_fn(|l| R::lane(&lanes, l));
    let rest = count - full;
    if rest > 0 {
        items.add(full, &mut l0);
    }
    if rest > 1 {
        items.add(full + 1, &mut l1);
    }
    if rest > 2 {
        items.add(full + 2, &mut l2);
    }
    l0.plus(l1).plus(l2.plus(l3))
}

/// Where a row's pair separations rᵢⱼ and squared distances come from.
trait Separations<const D: usize> {
    /// Hit k's (partner j's) separation and its square.
    fn at(&self, k: usize, j: usize) -> (Vector<D>, f64);
    /// Hits `hits` (partners `j`) at once, component by component: lane l is what
    /// [`Separations::at`] gives hit `hits[l]`.
    #[inline(always)]
    fn lanes(
        &self,
        hits: &[usize; PAIR_LANES],
        j: &[usize; PAIR_LANES],
    ) -> (VectorLanes<D>, Lanes) {
        let separations: [(Vector<D>, f64); PAIR_LANES] =
            std::array::from_fn(|l| self.at(hits[l], j[l]));
        (
            std::array::from_fn(|axis| Lanes::from_fn(|l| separations[l].0[axis])),
            Lanes::from_fn(|l| separations[l].1),
        )
    }
}

/// As a search compacted them (one entry per hit, axis by axis).
struct Stored<'a, const D: usize> {
    offsets: Offsets<'a, D>,
    squared: &'a [f64],
}

impl<const D: usize> Separations<D> for Stored<'_, D> {
    #[inline(always)]
    fn at(&self, k: usize, _j: usize) -> (Vector<D>, f64) {
        (self.offsets.at(k), self.squared[k])
    }

    /// Consecutive hits (the pair loop's groups): one vector load per axis.
    #[inline(always)]
    fn lanes(
        &self,
        hits: &[usize; PAIR_LANES],
        _j: &[usize; PAIR_LANES],
    ) -> (VectorLanes<D>, Lanes) {
        let first = hits[0];
        debug_assert!((0..PAIR_LANES).all(|l| hits[l] == first + l));
        (
            self.offsets.lanes(first),
            Lanes::from_slice(&self.squared[first..first + PAIR_LANES]),
        )
    }
}

/// As a recording pass kept them for a row that folds (axis by axis); the squared distances
/// recomputed from them, as the compaction computed them ([`Periodic::separation`]: r² of the
/// folded separation), so they are its bits.
struct Recorded<'a, const D: usize> {
    offsets: Offsets<'a, D>,
}

impl<const D: usize> Separations<D> for Recorded<'_, D> {
    #[inline(always)]
    fn at(&self, k: usize, _j: usize) -> (Vector<D>, f64) {
        let offset = self.offsets.at(k);
        (offset, offset.norm_squared())
    }

    /// Consecutive hits (the pair loop's groups): one vector load per axis.
    #[inline(always)]
    fn lanes(
        &self,
        hits: &[usize; PAIR_LANES],
        _j: &[usize; PAIR_LANES],
    ) -> (VectorLanes<D>, Lanes) {
        debug_assert!((0..PAIR_LANES).all(|l| hits[l] == hits[0] + l));
        let offset = self.offsets.lanes(hits[0]);
        let squared = crate::terms::lanes::dot(&offset, &offset);
        (offset, squared)
    }
}

/// Recomputed from the positions at each pair of a row that needs no fold (a replay of an
/// earlier pass's hits, or a search that kept no separations), by the compaction's own
/// [`Periodic::separation`], so they are its bits.
struct Recomputed<'a, const D: usize> {
    /// The list's periods, copied (kept in registers across the row).
    periodic: Periodic<D>,
    support_radius: f64,
    position: Vector<D>,
    positions: &'a [Vector<D>],
}

impl<'a, const D: usize> Recomputed<'a, D> {
    /// Row i's separations: rᵢⱼ = `positions[i]` − `positions[j]`.
    #[inline(always)]
    fn new(list: &'a NeighborList<D>, positions: &'a [Vector<D>], i: usize) -> Self {
        Self {
            periodic: list.periodic(),
            support_radius: list.support_radius,
            position: positions[i],
            positions,
        }
    }
}

impl<const D: usize> Separations<D> for Recomputed<'_, D> {
    #[inline(always)]
    fn at(&self, _k: usize, j: usize) -> (Vector<D>, f64) {
        let separation = self
            .periodic
            .separation::<false>(self.position, self.positions[j]);
        debug_assert!(
            separation.1 < self.support_radius * self.support_radius,
            "replayed hits of other positions"
        );
        separation
    }

    /// [`Periodic::separation_lanes`]: the same operations as `at`, four hits at once.
    #[inline(always)]
    fn lanes(
        &self,
        _hits: &[usize; PAIR_LANES],
        j: &[usize; PAIR_LANES],
    ) -> (VectorLanes<D>, Lanes) {
        let others: [Vector<D>; PAIR_LANES] = std::array::from_fn(|l| self.positions[j[l]]);
        self.periodic
            .separation_lanes::<false>(&self.position, &others)
    }
}

/// The pairs of row i as a lane sum's items; each item also adds the j half to the sums.
struct HalfPairItems<'a, const D: usize, T, S> {
    terms: &'a T,
    /// What the j halves add to the sums.
    writes: Writes,
    i: usize,
    indices: &'a [u32],
    separations: S,
    gradient_factors: &'a [f64],
    velocity_i: Vector<D>,
    mass_i: f64,
    i_is_fluid: bool,
    operands: Operands<'a, D>,
    smoothing_length: f64,
}

impl<'a, const D: usize, T, S: Separations<D>> HalfPairItems<'a, D, T, S> {
    /// Hits `first..first + 4` (hit `first + l` in lane l) as the terms' lanes.
    #[inline(always)]
    fn lanes(&self, first: usize) -> PairLanes<'a, D> {
        let operands = &self.operands;
        let hits: [usize; PAIR_LANES] = std::array::from_fn(|l| first + l);
        // One bounds check for the four.
        let indices = &self.indices[first..first + PAIR_LANES];
        let j: [usize; PAIR_LANES] = std::array::from_fn(|l| indices[l] as usize);
        let (offset, distance_squared) = self.separations.lanes(&hits, &j);
        PairLanes {
            i: self.i,
            j,
            offset,
            distance_squared,
            gradient_factor: Lanes::from_slice(&self.gradient_factors[first..first + PAIR_LANES]),
            velocity_i: self.velocity_i,
            velocity: operands.velocity,
            mass_j: Lanes::from_fn(|l| operands.mass[j[l]]),
            mass_i: self.mass_i,
            kind: operands.kind,
            i_is_fluid: self.i_is_fluid,
            smoothing_length: self.smoothing_length,
            fields: operands.fields,
        }
    }
}

impl<const D: usize, T: PairTerm<D>, R: PairSum<D, T> + Shared<D>, S: Separations<D>> LaneItem<R>
    for HalfPairItems<'_, D, T, S>
{
    #[inline(always)]
    fn add(&self, k: usize, sum: &mut R) {
        let j = self.indices[k] as usize;
        let operands = &self.operands;
        let (offset, distance_squared) = self.separations.at(k, j);
        let pair = Pair {
            i: self.i,
            j,
            offset,
            distance_squared,
            gradient_factor: self.gradient_factors[k],
            velocity_difference: self.velocity_i - operands.velocity[j],
            mass_j: operands.mass[j],
            mass_i: self.mass_i,
            j_is_fluid: operands.kind[j] == ParticleKind::Fluid,
            i_is_fluid: self.i_is_fluid,
            smoothing_length: self.smoothing_length,
            fields: operands.fields,
        };
        let mut other = R::plus_identity();
        R::accumulate_pair(self.terms, &pair, sum, &mut other);
        other.add_to(&operands.sums, j, self.writes);
    }
}
