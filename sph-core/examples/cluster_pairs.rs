//! A measurement for the pair passes' layout: the benches' periodic box, 2D or 3D (continuity,
//! pressure gradient, Morris viscosity; Wendland C2, h = 1.3 Δx) evaluated over cluster pairs
//! (GROMACS nbnxm style: clusters of four or eight particles, each pair of nearby clusters
//! once, every particle of the i cluster against the lanes of the j cluster, the pairs out of
//! the support masked by a zero kernel gradient), against the model's row passes at the same
//! state, in one process.
//!
//! It checks the cluster-pair rates against the model's (to rounding: the summation order
//! differs) and prints the CPU time per particle of each, alternating, one thread:
//! `cargo run --release -p sph-core --example cluster_pairs [-- particles repeats mode lanes jitter
//! dimension]`
//! (`mode`: `both` (default), `rows` or `clusters`: only that layout's passes, for counting
//! its instructions with cachegrind; `lanes`: 4 (default) or 8 particles per cluster, or
//! `4x8`: i clusters of four against j clusters of eight; prefixed `f32:` (`f32:4`, `f32:8`,
//! `f32:4x8`, `f32:4x16`, `f32:8x16`), the same passes in single precision, positions relative
//! to each cluster's origin; `jitter`: every particle moved by up to ± that many Δx along each
//! axis first, default 0: the benches' lattice; `dimension`: 2 (default) or 3, the 3D box of the
//! benches, columns over a grid in x and y sorted along z, with the lanes 4, 4x8, f32:4 and
//! f32:4x8).
//!
//! The cluster passes here cover these boxes only (no walls, no other terms, one thread): they
//! are the yardstick for a design, not a solver path.

#[path = "../benches/common/mod.rs"]
mod common;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sph_core::Vector;
use sph_core::integrator::{RateModel, view};
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::model::DensityMethod;
use sph_core::terms::ParticleRate;
use std::ops::{Add, AddAssign, Div, Mul, Sub};

/// The lanes' element: f64, or f32 for the single-precision variant (positions relative to
/// their cluster's origin, so the separations keep f32's relative precision).
trait Real:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    const ZERO: Self;
    /// The machine epsilon, as f64.
    const EPSILON: f64;
    fn of(value: f64) -> Self;
    fn to_f64(self) -> f64;
    fn sqrt(self) -> Self;
    fn max(self, other: Self) -> Self;
}

macro_rules! real {
    ($t:ty) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const EPSILON: f64 = <$t>::EPSILON as f64;
            #[inline(always)]
            fn of(value: f64) -> Self {
                value as $t
            }
            #[inline(always)]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline(always)]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline(always)]
            fn max(self, other: Self) -> Self {
                <$t>::max(self, other)
            }
        }
    };
}
real!(f64);
real!(f32);

/// W lanes of T, element by element (the compiler vectorises them: AVX2 registers for four
/// f64 or eight f32, AVX-512 for eight f64 or sixteen f32 where the build targets it).
#[derive(Clone, Copy)]
struct Lanes<T, const W: usize>([T; W]);

impl<T: Real, const W: usize> Lanes<T, W> {
    #[inline(always)]
    fn splat(value: T) -> Self {
        Self([value; W])
    }
    #[inline(always)]
    fn of(value: f64) -> Self {
        Self::splat(T::of(value))
    }
    #[inline(always)]
    fn zip(self, other: Self, f: impl Fn(T, T) -> T) -> Self {
        Self(std::array::from_fn(|l| f(self.0[l], other.0[l])))
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Self(self.0.map(T::sqrt))
    }
    #[inline(always)]
    fn max(self, other: Self) -> Self {
        self.zip(other, T::max)
    }
    /// Lane l kept where l > k, zero elsewhere.
    #[inline(always)]
    fn after(self, k: usize) -> Self {
        Self(std::array::from_fn(
            |l| if l > k { self.0[l] } else { T::ZERO },
        ))
    }
    #[inline(always)]
    fn sum(self) -> T {
        self.0.into_iter().fold(T::ZERO, |a, b| a + b)
    }
    /// Lane l, in every lane.
    #[inline(always)]
    fn broadcast(self, l: usize) -> Self {
        Self::splat(self.0[l])
    }
}

macro_rules! lane_op {
    ($trait:ident, $method:ident, $op:tt) => {
        impl<T: Real, const W: usize> $trait for Lanes<T, W> {
            type Output = Self;
            #[inline(always)]
            fn $method(self, other: Self) -> Self {
                self.zip(other, |a, b| a $op b)
            }
        }
    };
}
lane_op!(Add, add, +);
lane_op!(Sub, sub, -);
lane_op!(Mul, mul, *);
lane_op!(Div, div, /);

impl<T: Real, const W: usize> AddAssign for Lanes<T, W> {
    #[inline(always)]
    fn add_assign(&mut self, other: Self) {
        *self = *self + other;
    }
}

/// The box's particles in cluster order (clusters of W), structure of arrays; slots past the
/// particles of a column's last cluster are padding far outside every support.
struct Clusters<const W: usize, const D: usize> {
    position: [Vec<f64>; D],
    velocity: [Vec<f64>; D],
    mass: Vec<f64>,
    pressure_over_density_squared: Vec<f64>,
    inverse_density: Vec<f64>,
    /// Slot of each particle.
    slot: Vec<usize>,
    /// Per cluster of W: its origin, the lower corner of its members' bounding box (the
    /// operands are positions relative to it).
    origin: Vec<[f64; D]>,
    /// Per i-cluster: the j-clusters (itself first) within the support of its bounding box,
    /// each pair once, with the periodic shift of the j-cluster's image.
    pairs: Vec<Vec<(usize, [f64; D])>>,
}

/// Far away: a padding slot's coordinate (its distances are beyond any support, and their
/// squares finite in f32 too).
const FAR: f64 = 1e15;

impl<const W: usize, const D: usize> Clusters<W, D> {
    /// Columns `width` wide along every axis but the last (a row of them in 2D, a grid in
    /// 3D), each sorted along the last axis and cut into clusters of W; for each i cluster
    /// (`i_size` slots, a part of a j cluster of W), the j clusters within `reach` (bounding
    /// box to bounding box, minimum image), its own first.
    fn new(
        particles: &sph_core::Particles<D>,
        fields: (&[f64], &[f64]),
        length: f64,
        width: f64,
        reach: f64,
        i_size: usize,
    ) -> Self {
        let n = particles.len();
        let (grid_axes, last) = (D - 1, D - 1);
        let per_axis = (length / width).floor() as usize;
        let width = length / per_axis as f64;
        let columns = per_axis.pow(grid_axes as u32);
        let column_of_position = |position: &Vector<D>| {
            (0..grid_axes).fold(0, |c, axis| {
                c * per_axis + ((position[axis] / width) as usize).min(per_axis - 1)
            })
        };
        let mut by_column: Vec<Vec<usize>> = vec![Vec::new(); columns];
        for (p, position) in particles.position.iter().enumerate() {
            by_column[column_of_position(position)].push(p);
        }
        let mut order: Vec<Option<usize>> = Vec::new();
        // Per cluster: its column; per column: its first cluster.
        let mut column_of = Vec::new();
        let mut first_cluster = vec![0usize; columns + 1];
        for (c, members) in by_column.iter_mut().enumerate() {
            members.sort_by(|&a, &b| {
                particles.position[a][last].total_cmp(&particles.position[b][last])
            });
            first_cluster[c] = order.len() / W;
            for chunk in members.chunks(W) {
                for k in 0..W {
                    order.push(chunk.get(k).copied());
                }
                column_of.push(c);
            }
        }
        first_cluster[columns] = order.len() / W;
        let slots = order.len();
        let mut clusters = Self {
            position: std::array::from_fn(|_| vec![FAR; slots]),
            velocity: std::array::from_fn(|_| vec![0.0; slots]),
            mass: vec![0.0; slots],
            pressure_over_density_squared: vec![0.0; slots],
            inverse_density: vec![0.0; slots],
            slot: vec![0; n],
            origin: Vec::new(),
            pairs: Vec::new(),
        };
        for (s, p) in order.iter().enumerate() {
            if let Some(p) = *p {
                for axis in 0..D {
                    clusters.position[axis][s] = particles.position[p][axis];
                    clusters.velocity[axis][s] = particles.velocity[p][axis];
                }
                clusters.mass[s] = particles.mass[p];
                clusters.pressure_over_density_squared[s] = fields.0[p];
                clusters.inverse_density[s] = fields.1[p];
                clusters.slot[p] = s;
            }
        }
        // Bounding boxes (lower and upper corners) of the real members of every group of
        // `size` slots.
        let boxes = |size: usize| -> Vec<([f64; D], [f64; D])> {
            (0..slots / size)
                .map(|k| {
                    let (mut lower, mut upper) = ([f64::INFINITY; D], [-f64::INFINITY; D]);
                    for s in k * size..(k + 1) * size {
                        if order[s].is_some() {
                            for axis in 0..D {
                                lower[axis] = lower[axis].min(clusters.position[axis][s]);
                                upper[axis] = upper[axis].max(clusters.position[axis][s]);
                            }
                        }
                    }
                    (lower, upper)
                })
                .collect()
        };
        let (j_boxes, i_boxes) = (boxes(W), boxes(i_size));
        clusters.origin = j_boxes
            .iter()
            .map(|(lower, _)| lower.map(|v| if v.is_finite() { v } else { 0.0 }))
            .collect();
        // The image shift bringing b's box nearest to a's, and the gap between them.
        type Box<const D: usize> = ([f64; D], [f64; D]);
        let gap = |a: &Box<D>, b: &Box<D>| {
            let mut shift = [0.0; D];
            let mut squared = 0.0;
            for axis in 0..D {
                let centre_a = 0.5 * (a.0[axis] + a.1[axis]);
                let centre_b = 0.5 * (b.0[axis] + b.1[axis]);
                let s = -((centre_b - centre_a) / length).round() * length;
                shift[axis] = s;
                let low = b.0[axis] + s - a.1[axis];
                let high = a.0[axis] - (b.1[axis] + s);
                let d = low.max(high).max(0.0);
                squared += d * d;
            }
            (shift, squared)
        };
        let reach_columns = (reach / width).ceil() as isize + 1;
        let span = (2 * reach_columns + 1) as usize;
        for (h, i_box) in i_boxes.iter().enumerate() {
            let a = h * i_size / W;
            // Its own j cluster always (all padding, it adds nothing).
            let mut list = vec![(
                a,
                gap(i_box, &j_boxes[a])
                    .0
                    .map(|s| if s.is_finite() { s } else { 0.0 }),
            )];
            if !i_box.0[0].is_finite() {
                // An i cluster of padding only: no other pair.
                clusters.pairs.push(list);
                continue;
            }
            // The column's index along each grid axis, the last grid axis last.
            let mut home = [0isize; D];
            let mut rest = column_of[a];
            for axis in (0..grid_axes).rev() {
                home[axis] = (rest % per_axis) as isize;
                rest /= per_axis;
            }
            for combination in 0..span.pow(grid_axes as u32) {
                let mut rest = combination;
                let mut c = 0;
                for axis in 0..grid_axes {
                    let offset = (rest % span) as isize - reach_columns;
                    rest /= span;
                    let index = (home[axis] + offset).rem_euclid(per_axis as isize) as usize;
                    c = c * per_axis + index;
                }
                for b in first_cluster[c]..first_cluster[c + 1] {
                    if b <= a {
                        continue;
                    }
                    let (shift, squared) = gap(i_box, &j_boxes[b]);
                    if squared < reach * reach && !list.iter().any(|&(k, _)| k == b) {
                        list.push((b, shift));
                    }
                }
            }
            list.sort_by_key(|&(b, _)| b);
            clusters.pairs.push(list);
        }
        clusters
    }

    fn cluster_pairs(&self) -> usize {
        self.pairs.iter().map(Vec::len).sum()
    }
}

/// One cluster's operands, lane l its slot l, positions relative to the cluster's origin.
#[derive(Clone, Copy)]
struct Operands<T, const W: usize, const D: usize> {
    position: [Lanes<T, W>; D],
    velocity: [Lanes<T, W>; D],
    mass: Lanes<T, W>,
    pressure_over_density_squared: Lanes<T, W>,
    inverse_density: Lanes<T, W>,
}

impl<T: Real, const W: usize, const D: usize> Operands<T, W, D> {
    /// The positions seen from another cluster's origin, `offset` being this origin's offset
    /// from that one.
    #[inline(always)]
    fn positions_from(&self, offset: [T; D]) -> [Lanes<T, W>; D] {
        std::array::from_fn(|axis| self.position[axis] + Lanes::splat(offset[axis]))
    }

    /// Lane k's separation from each of the positions `others`, axis by axis.
    #[inline(always)]
    fn separation(&self, k: usize, others: &[Lanes<T, W>; D]) -> [Lanes<T, W>; D] {
        std::array::from_fn(|axis| self.position[axis].broadcast(k) - others[axis])
    }
}

/// Per i cluster, its j clusters with the offset of each one's origin (periodic image
/// included) from the i cluster's.
type PairList<T, const D: usize> = Vec<Vec<(usize, [T; D])>>;

impl<const W: usize, const D: usize> Clusters<W, D> {
    /// The operands cluster by cluster (one load per operand per cluster pair), and the pair
    /// list with the origins' offsets (made in f64, then rounded to T).
    #[allow(clippy::type_complexity)]
    fn operands<T: Real>(&self, i_size: usize) -> (Vec<Operands<T, W, D>>, PairList<T, D>) {
        let lanes = |v: &[f64], k: usize, origin: f64| {
            Lanes(std::array::from_fn(|l| T::of(v[k * W + l] - origin)))
        };
        let operands = (0..self.mass.len() / W)
            .map(|k| {
                let o = self.origin[k];
                Operands {
                    position: std::array::from_fn(|axis| lanes(&self.position[axis], k, o[axis])),
                    velocity: std::array::from_fn(|axis| lanes(&self.velocity[axis], k, 0.0)),
                    mass: lanes(&self.mass, k, 0.0),
                    pressure_over_density_squared: lanes(
                        &self.pressure_over_density_squared,
                        k,
                        0.0,
                    ),
                    inverse_density: lanes(&self.inverse_density, k, 0.0),
                }
            })
            .collect();
        let pairs = self
            .pairs
            .iter()
            .enumerate()
            .map(|(h, list)| {
                let a = self.origin[h * i_size / W];
                list.iter()
                    .map(|&(b, shift)| {
                        let o = self.origin[b];
                        (
                            b,
                            std::array::from_fn(|axis| T::of(o[axis] + shift[axis] - a[axis])),
                        )
                    })
                    .collect()
            })
            .collect();
        (operands, pairs)
    }
}

/// The box's passes over cluster pairs: dρ/dt (continuity) and the acceleration (pressure
/// gradient, Morris viscosity), each pass on its own, as kick-drift-kick runs them.
struct ClusterPasses<T> {
    /// F(0) = ∇W/r at r = 0; F(r) = F(0) t³, t = max(1 − r/2h, 0) (Wendland C2, 2D and 3D).
    gradient_at_zero: T,
    inverse_length: T,
    eta_squared: T,
    two_viscosity: T,
}

/// a · b over the D axes.
#[inline(always)]
fn dot<T: Real, const W: usize, const D: usize>(
    a: &[Lanes<T, W>; D],
    b: &[Lanes<T, W>; D],
) -> Lanes<T, W> {
    let mut sum = a[0] * b[0];
    for axis in 1..D {
        sum += a[axis] * b[axis];
    }
    sum
}

impl<T: Real> ClusterPasses<T> {
    #[inline(always)]
    fn gradient_factor<const W: usize>(&self, squared: Lanes<T, W>) -> Lanes<T, W> {
        let q = squared.sqrt() * Lanes::splat(self.inverse_length);
        let t = (Lanes::of(1.0) - Lanes::of(0.5) * q).max(Lanes::of(0.0));
        Lanes::splat(self.gradient_at_zero) * t * t * t
    }

    /// The kernel gradient factor of i = lane k of a against the lanes of b, the pairs a
    /// half list leaves out (j ≤ i within one cluster) zeroed.
    #[inline(always)]
    fn factor<const W: usize>(
        &self,
        squared: Lanes<T, W>,
        diagonal: bool,
        k: usize,
    ) -> Lanes<T, W> {
        let factor = self.gradient_factor(squared);
        if diagonal { factor.after(k) } else { factor }
    }

    /// dρ/dt of every slot.
    fn density<const W: usize, const I: usize, const D: usize>(
        &self,
        (operands, pairs): &(Vec<Operands<T, W, D>>, PairList<T, D>),
        out: &mut [Lanes<T, W>],
    ) {
        out.iter_mut().for_each(|v| *v = Lanes::of(0.0));
        over_cluster_pairs::<T, W, I, D, _, _, _>(
            pairs,
            operands,
            out,
            [Lanes::of(0.0); I],
            #[inline(always)]
            |oi, first, oj, offset, diagonal, sum_i| {
                self.density_pair(oi, first, oj, offset, diagonal, sum_i)
            },
            |out, b, sum_j| out[b] += sum_j,
            |out, a, k, sum_i| out[a].0[k] = out[a].0[k] + sum_i.sum(),
        );
    }

    /// One cluster pair's dρ/dt: the i halves added to `sum_i`, the j halves returned.
    #[inline(always)]
    fn density_pair<const W: usize, const I: usize, const D: usize>(
        &self,
        oi: &Operands<T, W, D>,
        first: usize,
        oj: &Operands<T, W, D>,
        offset: [T; D],
        diagonal: bool,
        sum_i: &mut [Lanes<T, W>; I],
    ) -> Lanes<T, W> {
        let xj = oj.positions_from(offset);
        let mut sum_j = Lanes::of(0.0);
        for (k, sum) in sum_i.iter_mut().enumerate() {
            let k = first + k;
            let dx = oi.separation(k, &xj);
            let factor = self.factor(dot(&dx, &dx), diagonal, k);
            let dv: [Lanes<T, W>; D] =
                std::array::from_fn(|axis| oi.velocity[axis].broadcast(k) - oj.velocity[axis]);
            let projection = factor * dot(&dv, &dx);
            *sum += oj.mass * projection;
            sum_j += oi.mass.broadcast(k) * projection;
        }
        sum_j
    }

    /// The acceleration of every slot, axis by axis.
    fn forces<const W: usize, const I: usize, const D: usize>(
        &self,
        (operands, pairs): &(Vec<Operands<T, W, D>>, PairList<T, D>),
        acceleration: &mut [Vec<Lanes<T, W>>; D],
    ) {
        for axis in acceleration.iter_mut() {
            axis.iter_mut().for_each(|v| *v = Lanes::of(0.0));
        }
        over_cluster_pairs::<T, W, I, D, _, _, _>(
            pairs,
            operands,
            acceleration,
            [[Lanes::of(0.0); D]; I],
            #[inline(always)]
            |oi, first, oj, offset, diagonal, sum_i| {
                self.force_pair(oi, first, oj, offset, diagonal, sum_i)
            },
            |out, b, sum_j| {
                for axis in 0..D {
                    out[axis][b] += sum_j[axis];
                }
            },
            |out, a, k, sum_i| {
                for axis in 0..D {
                    out[axis][a].0[k] = out[axis][a].0[k] + sum_i[axis].sum();
                }
            },
        );
    }

    /// One cluster pair's accelerations: the i halves added to `sum`, the j halves returned.
    #[inline(always)]
    fn force_pair<const W: usize, const I: usize, const D: usize>(
        &self,
        oi: &Operands<T, W, D>,
        first: usize,
        oj: &Operands<T, W, D>,
        offset: [T; D],
        diagonal: bool,
        sum: &mut [[Lanes<T, W>; D]; I],
    ) -> [Lanes<T, W>; D] {
        let eta_squared = Lanes::splat(self.eta_squared);
        let two_viscosity = Lanes::splat(self.two_viscosity);
        let xj = oj.positions_from(offset);
        let (mj, pj, rj) = (
            oj.mass,
            oj.pressure_over_density_squared,
            oj.inverse_density,
        );
        let mut sum_j = [Lanes::of(0.0); D];
        for (m, k) in (first..first + I).enumerate() {
            let dx = oi.separation(k, &xj);
            let squared = dot(&dx, &dx);
            let factor = self.factor(squared, diagonal, k);
            let mi = oi.mass.broadcast(k);
            let pressure = (oi.pressure_over_density_squared.broadcast(k) + pj) * factor;
            let weight = factor * squared / (squared + eta_squared);
            let viscous = two_viscosity * weight * (oi.inverse_density.broadcast(k) * rj);
            for axis in 0..D {
                let dv = oi.velocity[axis].broadcast(k) - oj.velocity[axis];
                sum[m][axis] += dv * (mj * viscous) - dx[axis] * (mj * pressure);
                sum_j[axis] += dx[axis] * (mi * pressure) - dv * (mi * viscous);
            }
        }
        sum_j
    }
}

/// A pass over every i cluster's list: `pair` of the i cluster against its own j cluster
/// (`diagonal`: j ≤ i masked) and then the others, its i halves summed in lanes (`zero` to
/// start), its j halves added by `add_j`; then `add_i` adds the i halves of each of the I
/// particles (j cluster a, slot k). Inlined, so `diagonal` is a constant at each call.
#[inline(always)]
#[allow(clippy::type_complexity)]
fn over_cluster_pairs<
    T: Real,
    const W: usize,
    const I: usize,
    const D: usize,
    S: Copy,
    J,
    O: ?Sized,
>(
    pairs: &PairList<T, D>,
    operands: &[Operands<T, W, D>],
    out: &mut O,
    zero: [S; I],
    pair: impl Fn(&Operands<T, W, D>, usize, &Operands<T, W, D>, [T; D], bool, &mut [S; I]) -> J,
    add_j: impl Fn(&mut O, usize, J),
    add_i: impl Fn(&mut O, usize, usize, S),
) {
    for (h, list) in pairs.iter().enumerate() {
        let (a, first) = (h * I / W, h * I % W);
        let oi = operands[a];
        let mut sum_i = zero;
        // Its own j cluster first (the list starts with it), then the others.
        let ((_, offset), others) = list.split_first().expect("a cluster pairs with itself");
        add_j(
            out,
            a,
            pair(&oi, first, &operands[a], *offset, true, &mut sum_i),
        );
        for &(b, offset) in others {
            add_j(
                out,
                b,
                pair(&oi, first, &operands[b], offset, false, &mut sum_i),
            );
        }
        for (k, sum) in sum_i.into_iter().enumerate() {
            add_i(out, a, first + k, sum);
        }
    }
}

fn main() {
    let mut args = std::env::args().skip(1);
    let target: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(100_000);
    let repeats: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(20);
    let mode = args.next().unwrap_or_else(|| "both".to_string());
    let lanes = args.next().unwrap_or_else(|| "4".to_string());
    let jitter: f64 = args.next().and_then(|v| v.parse().ok()).unwrap_or(0.0);
    let dimension: usize = args.next().and_then(|v| v.parse().ok()).unwrap_or(2);
    let pool = common::pool(1);
    let mode = mode.as_str();
    pool.install(|| match (lanes.as_str(), dimension) {
        ("4", 2) => run::<f64, 4, 4, 2>(target, repeats, mode, jitter),
        ("8", 2) => run::<f64, 8, 8, 2>(target, repeats, mode, jitter),
        ("4x8", 2) => run::<f64, 8, 4, 2>(target, repeats, mode, jitter),
        ("f32:4", 2) => run::<f32, 4, 4, 2>(target, repeats, mode, jitter),
        ("f32:8", 2) => run::<f32, 8, 8, 2>(target, repeats, mode, jitter),
        ("f32:4x8", 2) => run::<f32, 8, 4, 2>(target, repeats, mode, jitter),
        ("f32:4x16", 2) => run::<f32, 16, 4, 2>(target, repeats, mode, jitter),
        ("f32:8x16", 2) => run::<f32, 16, 8, 2>(target, repeats, mode, jitter),
        ("4", 3) => run::<f64, 4, 4, 3>(target, repeats, mode, jitter),
        ("4x8", 3) => run::<f64, 8, 4, 3>(target, repeats, mode, jitter),
        ("f32:4", 3) => run::<f32, 4, 4, 3>(target, repeats, mode, jitter),
        ("f32:4x8", 3) => run::<f32, 8, 4, 3>(target, repeats, mode, jitter),
        (other, 2) => eprintln!(
            "lanes {other}: accepted in 2D 4, 8 or 4x8 (f64), f32:4, f32:8, f32:4x8, f32:4x16 or \
             f32:8x16"
        ),
        (other, 3) => eprintln!("lanes {other}: accepted in 3D 4 or 4x8 (f64), f32:4 or f32:4x8"),
        (_, other) => eprintln!("dimension {other}: accepted 2 or 3"),
    });
}

fn run<T: Real, const W: usize, const I: usize, const D: usize>(
    target: usize,
    repeats: usize,
    mode: &str,
    jitter: f64,
) {
    let mut scene = common::periodic_box::<D, _>(
        common::per_axis::<D>(target),
        common::standard_terms(),
        DensityMethod::Continuity,
    );
    let mut particles = scene.particles.clone();
    let n = particles.len();
    if jitter > 0.0 {
        // Every particle moved by up to ± jitter Δx along each axis: a disordered state.
        let mut rng = ChaCha8Rng::seed_from_u64(7);
        for position in &mut particles.position {
            for axis in 0..D {
                position[axis] += rng.random_range(-jitter..jitter) * common::SPACING;
            }
            scene.model.domain().wrap(position);
        }
    }
    let domain = scene.model.domain();
    let length = domain.upper[0] - domain.lower[0];
    let smoothing_length = common::H_OVER_DX * common::SPACING;
    let kernel = WendlandC2::<D>::new(smoothing_length);
    let support = kernel.support_radius();
    let tait = sph_core::equation_of_state::Tait {
        reference_density: common::DENSITY,
        sound_speed: common::SOUND_SPEED,
    };
    let pressure_over_density_squared: Vec<f64> = particles
        .density
        .iter()
        .map(|&rho| tait.pressure(rho) / (rho * rho))
        .collect();
    let inverse_density: Vec<f64> = particles.density.iter().map(|&rho| 1.0 / rho).collect();
    let morris = common::morris();
    let passes = ClusterPasses::<T> {
        gradient_at_zero: T::of(kernel.gradient_factor(0.0)),
        inverse_length: T::of(1.0 / smoothing_length),
        eta_squared: T::of(morris.regularisation * smoothing_length * smoothing_length),
        two_viscosity: T::of(2.0 * morris.dynamic_viscosity),
    };
    // The cluster pairs within the support plus the skin the model's list keeps, as a list
    // kept over several steps would hold them (and, for the record, within the support alone).
    let skin = scene.model.neighbour_list_skin();
    let build = |reach: f64| {
        Clusters::<W, D>::new(
            &particles,
            (&pressure_over_density_squared, &inverse_density),
            length,
            2.0 * common::SPACING,
            reach,
            I,
        )
    };
    let clusters = build(support + skin);
    let tight = build(support).cluster_pairs();
    let slots = clusters.mass.len();
    let neighbours = scene
        .model
        .mean_neighbour_count(&particles.position, &particles.kind);
    let half_pairs = (neighbours * n as f64 / 2.0).round();
    let lane_pairs = |cluster_pairs: usize| (cluster_pairs * I * W) as f64 / half_pairs;
    println!(
        "particles {n}, slots {slots} ({:.3} per particle), cluster pairs {} ({:.1} per i cluster); \
         lane pairs per half pair within the support: {:.2} (within the support alone {:.2})",
        slots as f64 / n as f64,
        clusters.cluster_pairs(),
        clusters.cluster_pairs() as f64 / (slots / I) as f64,
        lane_pairs(clusters.cluster_pairs()),
        lane_pairs(tight),
    );

    // The model's rates at this state, and the cluster passes' (checked to rounding).
    let mut density_rates = Vec::new();
    let mut rates: Vec<ParticleRate<D>> = Vec::new();
    let model = &mut scene.model;
    model.density_rates(view(&particles), &mut density_rates);
    model.rates_at_same_positions(view(&particles), &mut rates);
    let operands = clusters.operands::<T>(I);
    let groups = slots / W;
    let zero = Lanes::<T, W>::of(0.0);
    let mut cluster_density = vec![zero; groups];
    let mut acceleration: [Vec<Lanes<T, W>>; D] = std::array::from_fn(|_| vec![zero; groups]);
    passes.density::<W, I, D>(&operands, &mut cluster_density);
    passes.forces::<W, I, D>(&operands, &mut acceleration);
    let slot_value = |v: &[Lanes<T, W>], s: usize| v[s / W].0[s % W].to_f64();
    let scale_density = density_rates.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let scale_force = rates
        .iter()
        .fold(0.0f64, |m, r| m.max(r.acceleration.norm()));
    // Largest difference over the largest rate, and root mean square difference over the
    // root mean square rate.
    let (mut worst, mut squares) = ([0.0f64; 2], [0.0f64; 4]);
    for p in 0..n {
        let s = clusters.slot[p];
        let d = (slot_value(&cluster_density, s) - density_rates[p]).abs();
        let a = Vector::<D>::from_fn(|axis, _| slot_value(&acceleration[axis], s));
        let e = (a - rates[p].acceleration).norm();
        assert!(
            d.is_finite() && e.is_finite(),
            "particle {p}: a cluster rate is not finite"
        );
        worst = [
            worst[0].max(d / scale_density),
            worst[1].max(e / scale_force),
        ];
        squares[0] += d * d;
        squares[1] += density_rates[p] * density_rates[p];
        squares[2] += e * e;
        squares[3] += rates[p].acceleration.norm_squared();
    }
    let rms = [
        (squares[0] / squares[1]).sqrt(),
        (squares[2] / squares[3]).sqrt(),
    ];
    println!(
        "difference from the model's rates: largest over the largest rate dρ/dt {:.1e}, \
         acceleration {:.1e}; root mean square over the rates' dρ/dt {:.1e}, acceleration {:.1e}",
        worst[0], worst[1], rms[0], rms[1]
    );
    // Rounding only: a few thousand of the lanes' epsilons (the model's sums are f64).
    let bound = 1e4 * T::EPSILON;
    assert!(
        worst[0] < bound && worst[1] < bound,
        "the cluster passes disagree with the model beyond rounding ({bound:.0e})"
    );

    let per_particle = |seconds: f64| 1e9 * seconds / (n * repeats) as f64;
    let mut row_times = Vec::new();
    let mut cluster_times = Vec::new();
    for _ in 0..3 {
        if mode != "clusters" {
            let cpu = common::thread_cpu_seconds();
            for _ in 0..repeats {
                model.density_rates(view(&particles), &mut density_rates);
                model.rates_at_same_positions(view(&particles), &mut rates);
            }
            row_times.push(per_particle(common::thread_cpu_seconds() - cpu));
        }
        if mode != "rows" {
            let cpu = common::thread_cpu_seconds();
            for _ in 0..repeats {
                passes.density::<W, I, D>(&operands, &mut cluster_density);
                passes.forces::<W, I, D>(&operands, &mut acceleration);
            }
            cluster_times.push(per_particle(common::thread_cpu_seconds() - cpu));
        }
    }
    println!(
        "ns per particle, density then force pass, three rounds alternating: rows {row_times:.1?}, \
         clusters {cluster_times:.1?}"
    );
}
