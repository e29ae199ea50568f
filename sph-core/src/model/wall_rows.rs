//! `WallRows`: each Adami wall particle's fluid candidates in the neighbour list, and the
//! wall pass over them.
//!
//! The wall values are a gather over each wall particle's fluid neighbours within the support
//! ([`crate::boundary::adami`]). Searched through the whole neighbour list, a wall particle
//! visits every candidate, wall or fluid, with a branch on its kind and one on its distance
//! (unpredictable at the wall's edge), and evaluates the kernel one hit at a time: in a small
//! channel, where the walls are a third of the particles, that was a quarter of a 3D step. The
//! kinds change only when the particles do, so the fluid candidates of each wall particle are
//! kept per generation of the list, and the pass compacts them by distance without a branch
//! and evaluates the kernel over the hits in a loop of its own (vectorised), as the pair passes
//! do. The sums then add the same terms in the same (ascending) order: the same bits.

use rayon::prelude::*;

use super::neighbor_list::{HitBuffer, NeighborList};
use super::per_thread::PerThread;
use crate::boundary::adami::{WallSums, WallValues, set_wall_fields};
use crate::dimension::Vector;
use crate::integrator::StateView;
use crate::kernel::Kernel;
use crate::model::ModelSettings;
use crate::particles::ParticleKind;
use crate::terms::ParticleFields;

/// Wall particles per task of the wall pass.
const WALLS_PER_TASK: usize = 256;

/// The wall particles and, per wall particle, its fluid candidates (ascending), of one
/// generation of the neighbour list and one set of particle kinds.
#[derive(Debug, Clone, Default)]
pub(crate) struct WallRows<const D: usize> {
    /// The wall particles, ascending.
    walls: Vec<u32>,
    /// `start[w]..start[w + 1]` indexes `fluid` for wall particle `walls[w]`.
    start: Vec<u32>,
    /// Fluid candidates of each wall particle, ascending.
    fluid: Vec<u32>,
    /// The list generation the rows were made from (0: never made; a list in use has been
    /// built, so its generation is at least 1).
    generation: u64,
    /// The kinds they were made for (compared before reuse).
    key: Vec<ParticleKind>,
    /// The most fluid candidates of any wall particle (what a hit buffer must hold).
    longest: usize,
    /// Each wall particle's values, before they are written to the fields.
    values: Vec<WallValues<D>>,
}

impl<const D: usize> WallRows<D> {
    /// Makes the rows those of `list` (which must be current) for the particles' kinds
    /// `kind`, unless they were made from the same generation with the same kinds.
    fn update(&mut self, list: &NeighborList<D>, kind: &[ParticleKind]) {
        if self.generation == list.generation() && self.key.as_slice() == kind {
            return;
        }
        self.walls.clear();
        self.start.clear();
        self.fluid.clear();
        self.start.push(0);
        self.longest = 0;
        for (i, kind_i) in kind.iter().enumerate() {
            if !kind_i.is_wall() {
                continue;
            }
            let begin = self.fluid.len();
            let fluid = list
                .row(i)
                .iter()
                .copied()
                .filter(|&j| kind[j as usize] == ParticleKind::Fluid);
            self.fluid.extend(fluid);
            self.longest = self.longest.max(self.fluid.len() - begin);
            self.walls.push(i as u32);
            self.start.push(self.fluid.len() as u32);
        }
        self.generation = list.generation();
        self.key.clear();
        self.key.extend_from_slice(kind);
    }

    /// Fluid candidates of wall particle `walls[w]`.
    #[inline(always)]
    fn row(&self, w: usize) -> &[u32] {
        &self.fluid[self.start[w] as usize..self.start[w + 1] as usize]
    }

    /// The wall particles, ascending.
    pub(crate) fn walls(&self) -> &[u32] {
        &self.walls
    }
}

/// Adami wall values ([`crate::boundary::adami::extrapolate_wall_values`]) over the list's
/// fluid candidates of each wall particle: the same sums, in the same order, as a search of
/// the whole list; `rows` are made current first.
pub(crate) fn extrapolate_wall_values<const D: usize, K: Kernel<D>>(
    rows: &mut WallRows<D>,
    list: &NeighborList<D>,
    kernel: &K,
    state: &StateView<'_, D>,
    settings: &ModelSettings<D>,
    fields: &mut ParticleFields<D>,
    hit_buffers: &mut PerThread<HitBuffer<D>>,
) {
    rows.update(list, state.kind);
    let effective_gravity: Vector<D> = settings.body_force - settings.wall_acceleration;
    let longest = rows.longest;
    hit_buffers.prepare(|hits| hits.reserve(longest));
    let hit_buffers = &*hit_buffers;
    let mut values = std::mem::take(&mut rows.values);
    values.resize(
        rows.walls.len(),
        WallValues::of_no_fluid(Vector::<D>::zeros()),
    );
    {
        let (rows, fields): (&WallRows<D>, &ParticleFields<D>) = (rows, fields);
        let positions = state.position;
        values
            .par_chunks_mut(WALLS_PER_TASK)
            .enumerate()
            .for_each(|(chunk, values)| {
                let mut hits = hit_buffers.lock();
                let map = |squared: &[f64], out: &mut [f64]| kernel.values_of_squared(squared, out);
                for (k, values) in values.iter_mut().enumerate() {
                    let w = chunk * WALLS_PER_TASK + k;
                    let i = rows.walls[w] as usize;
                    let candidates = rows.row(w);
                    let slices = hits.slices(candidates.len());
                    let (index, offsets, _, weights) =
                        list.candidates_within(i, candidates, positions, slices, map);
                    let mut sums = WallSums::default();
                    for (k, (&j, &weight)) in index.iter().zip(weights).enumerate() {
                        let j = j as usize;
                        sums.add(
                            j,
                            offsets.at(k),
                            weight,
                            fields,
                            state.velocity,
                            &effective_gravity,
                        );
                    }
                    *values = sums.values(state.velocity[i]);
                }
            });
    }
    for (&i, &values) in rows.walls.iter().zip(&values) {
        set_wall_fields(i as usize, values, settings, state, fields);
    }
    rows.values = values;
}
