//! A hand-written force loop, the yardstick of the engine's force pass: pressure gradient +
//! Morris viscosity over a half list of the interacting pairs, written directly over plain
//! arrays (no term tuple, no pair context, no colouring, no atomics), with the pairs and their
//! kernel gradient factors found beforehand, as the engine's replaying force pass has them.
//! What it does per pair is what the engine does: rᵢⱼ and r² recomputed from the positions
//! (folded to the minimum image on rows that need it), the two terms' i halves summed in four
//! lanes, the j halves scattered. It leaves out what the engine's pass also does per particle
//! (the equation of state, clearing and reading out the sums), so the ratio of the two is an
//! upper bound on what the engine's pair machinery costs over the arithmetic and memory
//! traffic of the pairs themselves.

use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::kernel::{Kernel, WendlandC2};
use sph_core::terms::ParticleRate;

use super::{BoxScene, DENSITY, H_OVER_DX, SOUND_SPEED, SPACING, StandardTerms, morris};

/// The box's state and interacting pairs as plain arrays.
pub struct ReferencePairs<const D: usize> {
    position: Vec<[f64; D]>,
    velocity: Vec<[f64; D]>,
    mass: Vec<f64>,
    pressure_over_density_squared: Vec<f64>,
    inverse_density: Vec<f64>,
    /// Pairs of row i: `start[i]..start[i + 1]`, partners j > i ascending.
    start: Vec<usize>,
    partner: Vec<u32>,
    gradient_factor: Vec<f64>,
    /// Whether a row has a partner across a periodic face.
    fold: Vec<bool>,
    length: f64,
    eta_squared: f64,
    two_mu: f64,
    /// Accelerations (the output), and the energy rates the engine's pass also scatters.
    pub acceleration: Vec<[f64; D]>,
    energy_rate: Vec<f64>,
}

impl<const D: usize> ReferencePairs<D> {
    /// The pairs within the support of the periodic box's current state (cell search).
    pub fn new(scene: &BoxScene<D, StandardTerms>) -> Self {
        let particles = &scene.particles;
        let n = particles.len();
        let smoothing_length = H_OVER_DX * SPACING;
        let kernel = WendlandC2::<D>::new(smoothing_length);
        let support = kernel.support_radius();
        let domain = scene.model.domain();
        let length = domain.upper[0] - domain.lower[0];
        let position = arrays(&particles.position);
        let velocity = arrays(&particles.velocity);
        let eos = EquationOfState::Tait(Tait {
            reference_density: DENSITY,
            sound_speed: SOUND_SPEED,
        });
        let pressure_over_density_squared = particles
            .density
            .iter()
            .zip(&particles.energy)
            .map(|(&rho, &e)| eos.pressure(rho, e) / (rho * rho))
            .collect();
        let inverse_density = particles.density.iter().map(|&rho| 1.0 / rho).collect();
        let found = pairs_within(&position, domain, support, |squared| {
            kernel.gradient_factor(squared.sqrt())
        });
        let (start, partner, gradient_factor, fold) =
            (found.start, found.partner, found.mapped, found.fold);
        let viscosity = morris();
        Self {
            position,
            velocity,
            mass: particles.mass.clone(),
            pressure_over_density_squared,
            inverse_density,
            start,
            partner,
            gradient_factor,
            fold,
            length,
            eta_squared: viscosity.regularisation * smoothing_length * smoothing_length,
            two_mu: 2.0 * viscosity.dynamic_viscosity,
            acceleration: vec![[0.0; D]; n],
            energy_rate: vec![0.0; n],
        }
    }

    /// Directed interacting pairs (each pair i < j twice).
    pub fn directed_pairs(&self) -> u64 {
        2 * self.partner.len() as u64
    }

    /// The force loop: afterwards `acceleration` holds Σⱼ of pressure gradient + Morris.
    #[inline(never)]
    pub fn force_loop(&mut self) {
        let n = self.position.len();
        let (x, v, m) = (&self.position[..n], &self.velocity[..n], &self.mass[..n]);
        let pressure = &self.pressure_over_density_squared[..n];
        let inverse = &self.inverse_density[..n];
        let acceleration = &mut self.acceleration[..n];
        let energy_rate = &mut self.energy_rate[..n];
        let (length, eta_squared, two_mu) = (self.length, self.eta_squared, self.two_mu);
        for (a, e) in acceleration.iter_mut().zip(energy_rate.iter_mut()) {
            *a = [0.0; D];
            *e = 0.0;
        }
        for i in 0..n {
            let range = self.start[i]..self.start[i + 1];
            let partners = &self.partner[range.clone()];
            let factors = &self.gradient_factor[range];
            let fold = self.fold[i];
            let (xi, vi, mi, pi, ri) = (x[i], v[i], m[i], pressure[i], inverse[i]);
            let mut lanes = [[0.0; D]; 4];
            for (k, (&j, &f)) in partners.iter().zip(factors).enumerate() {
                let j = j as usize;
                let mut offset: [f64; D] = std::array::from_fn(|a| xi[a] - x[j][a]);
                if fold {
                    offset = offset.map(|d| minimum_image(d, length));
                }
                let squared: f64 = offset.iter().map(|d| d * d).sum();
                let lane = &mut lanes[k % 4];
                let mut half_j = [0.0; D];
                let common = (pi + pressure[j]) * f;
                let weight = f * squared / (squared + eta_squared);
                let viscous = two_mu * weight * (ri * inverse[j]);
                for a in 0..D {
                    let difference = vi[a] - v[j][a];
                    lane[a] -= offset[a] * (m[j] * common);
                    half_j[a] += offset[a] * (mi * common);
                    lane[a] += difference * (m[j] * viscous);
                    half_j[a] -= difference * (mi * viscous);
                    acceleration[j][a] += half_j[a];
                }
                energy_rate[j] += 0.0;
            }
            for a in 0..D {
                acceleration[i][a] += (lanes[0][a] + lanes[1][a]) + (lanes[2][a] + lanes[3][a]);
            }
        }
    }

    /// The largest difference from the engine's accelerations, relative to the largest
    /// acceleration (the two sum in different orders, so they agree to rounding).
    pub fn relative_difference(&self, rates: &[ParticleRate<D>]) -> f64 {
        let mut largest: f64 = 0.0;
        let mut difference: f64 = 0.0;
        for (reference, rate) in self.acceleration.iter().zip(rates) {
            for a in 0..D {
                largest = largest.max(rate.acceleration[a].abs());
                difference = difference.max((reference[a] - rate.acceleration[a]).abs());
            }
        }
        difference / largest
    }
}

/// The `D` components of each vector as a plain array.
fn arrays<const D: usize>(vectors: &[sph_core::Vector<D>]) -> Vec<[f64; D]> {
    vectors
        .iter()
        .map(|x| std::array::from_fn(|a| x[a]))
        .collect()
}

/// `d` folded to the minimum image in a periodic box of side `length`.
#[inline(always)]
fn minimum_image(d: f64, length: f64) -> f64 {
    d - length * (d / length).round()
}

/// The pairs i < j within `radius` of each other (minimum image across the periodic faces),
/// by row i, partners ascending, each with `map(r²)`; `fold[i]` when a partner of row i lies
/// across a periodic face. A plain cell search, independent of the engine's.
pub struct FoundPairs {
    pub start: Vec<usize>,
    pub partner: Vec<u32>,
    pub mapped: Vec<f64>,
    pub fold: Vec<bool>,
}

pub fn pairs_within<const D: usize>(
    position: &[[f64; D]],
    domain: &sph_core::neighbor_grid::Domain<D>,
    radius: f64,
    map: impl Fn(f64) -> f64,
) -> FoundPairs {
    let n = position.len();
    let length = domain.upper[0] - domain.lower[0];
    // Cells of at least the radius per axis; partners from the 3^D cells around.
    let cells = ((length / radius).floor() as usize).max(3);
    let cell_of = |x: &[f64; D]| -> [usize; D] {
        std::array::from_fn(|a| {
            (((x[a] - domain.lower[a]) / length * cells as f64) as usize).min(cells - 1)
        })
    };
    let flat = |c: [usize; D]| c.iter().fold(0, |k, &c| k * cells + c);
    let mut members = vec![Vec::new(); cells.pow(D as u32)];
    for (p, x) in position.iter().enumerate() {
        members[flat(cell_of(x))].push(p as u32);
    }
    let mut found = FoundPairs {
        start: vec![0],
        partner: Vec::new(),
        mapped: Vec::new(),
        fold: Vec::new(),
    };
    let mut row = Vec::new();
    for i in 0..n {
        let home = cell_of(&position[i]);
        row.clear();
        let mut across = false;
        for stencil in 0..3usize.pow(D as u32) {
            let mut cell = [0; D];
            let mut rest = stencil;
            for a in 0..D {
                cell[a] = (home[a] + cells + rest % 3 - 1) % cells;
                rest /= 3;
            }
            for &j in &members[flat(cell)] {
                let j = j as usize;
                if j <= i {
                    continue;
                }
                let plain: [f64; D] = std::array::from_fn(|a| position[i][a] - position[j][a]);
                let offset: [f64; D] = std::array::from_fn(|a| minimum_image(plain[a], length));
                let squared: f64 = offset.iter().map(|d| d * d).sum();
                if squared < radius * radius {
                    across |= plain != offset;
                    row.push((j as u32, map(squared)));
                }
            }
        }
        row.sort_by_key(|&(j, _)| j);
        found.partner.extend(row.iter().map(|&(j, _)| j));
        found.mapped.extend(row.iter().map(|&(_, f)| f));
        found.start.push(found.partner.len());
        found.fold.push(across);
    }
    found
}

/// A hand-written density pass, the yardstick of the engine's: continuity over a half list of
/// candidates (the pairs within support + the engine's skin, found by [`pairs_within`]), each
/// row's candidates within the support compacted without a branch, their kernel gradient
/// factors computed in a loop of their own (one √ each), then the pair loop: the i half in
/// four lanes, the j half scattered. The work per candidate and per hit is the engine's
/// density pass's (`density/new-positions`: it too finds its hits among the candidates), over
/// plain arrays, with no term tuple, colouring or atomics.
pub struct ReferenceDensity<const D: usize> {
    position: Vec<[f64; D]>,
    velocity: Vec<[f64; D]>,
    mass: Vec<f64>,
    candidates: FoundPairs,
    kernel: WendlandC2<D>,
    length: f64,
    /// Scratch of one row: the hits' indices, separations, squared distances, factors.
    index: Vec<u32>,
    offset: Vec<[f64; D]>,
    squared: Vec<f64>,
    factor: Vec<f64>,
    /// The output: dρ/dt.
    pub density_rate: Vec<f64>,
}

impl<const D: usize> ReferenceDensity<D> {
    /// The candidates of the box's current state within the support + `skin`.
    pub fn new(scene: &BoxScene<D, StandardTerms>, skin: f64) -> Self {
        let particles = &scene.particles;
        let kernel = WendlandC2::<D>::new(H_OVER_DX * SPACING);
        let domain = scene.model.domain();
        let position = arrays(&particles.position);
        let candidates = pairs_within(&position, domain, kernel.support_radius() + skin, |_| 0.0);
        let widest = (0..position.len())
            .map(|i| candidates.start[i + 1] - candidates.start[i])
            .max()
            .unwrap_or(0);
        Self {
            velocity: arrays(&particles.velocity),
            mass: particles.mass.clone(),
            length: domain.upper[0] - domain.lower[0],
            density_rate: vec![0.0; position.len()],
            position,
            candidates,
            kernel,
            index: vec![0; widest],
            offset: vec![[0.0; D]; widest],
            squared: vec![0.0; widest],
            factor: vec![0.0; widest],
        }
    }

    /// Candidate pairs i < j.
    pub fn candidate_pairs(&self) -> usize {
        self.candidates.partner.len()
    }

    /// The density loop: afterwards `density_rate` holds Σⱼ mⱼ vᵢⱼ·∇ᵢWᵢⱼ; returns the
    /// directed pairs it found within the support.
    #[inline(never)]
    pub fn density_loop(&mut self) -> u64 {
        let n = self.position.len();
        let (x, v, m) = (&self.position[..n], &self.velocity[..n], &self.mass[..n]);
        let rate = &mut self.density_rate[..n];
        let (length, kernel) = (self.length, self.kernel);
        let support_squared = kernel.support_radius() * kernel.support_radius();
        rate.fill(0.0);
        let mut hits = 0;
        for i in 0..n {
            let candidates =
                &self.candidates.partner[self.candidates.start[i]..self.candidates.start[i + 1]];
            let fold = self.candidates.fold[i];
            let (xi, vi, mi) = (x[i], v[i], m[i]);
            let width = candidates.len();
            let (index, offset) = (&mut self.index[..width], &mut self.offset[..width]);
            let (squared, factor) = (&mut self.squared[..width], &mut self.factor[..width]);
            let mut count = 0;
            for &j in candidates {
                let mut separation: [f64; D] = std::array::from_fn(|a| xi[a] - x[j as usize][a]);
                if fold {
                    separation = separation.map(|d| minimum_image(d, length));
                }
                let r2: f64 = separation.iter().map(|d| d * d).sum();
                index[count] = j;
                offset[count] = separation;
                squared[count] = r2;
                count += (r2 < support_squared) as usize;
            }
            for (f, r2) in factor[..count].iter_mut().zip(&squared[..count]) {
                *f = kernel.gradient_factor(r2.sqrt());
            }
            let mut lanes = [0.0; 4];
            for k in 0..count {
                let j = index[k] as usize;
                let projection: f64 = factor[k]
                    * (0..D)
                        .map(|a| (vi[a] - v[j][a]) * offset[k][a])
                        .sum::<f64>();
                lanes[k % 4] += m[j] * projection;
                rate[j] += mi * projection;
            }
            rate[i] += (lanes[0] + lanes[1]) + (lanes[2] + lanes[3]);
            hits += count as u64;
        }
        2 * hits
    }

    /// The largest difference from the engine's density rates, relative to the largest.
    pub fn relative_difference(&self, rates: &[f64]) -> f64 {
        let largest = rates.iter().fold(0.0f64, |l, r| l.max(r.abs()));
        let difference = self
            .density_rate
            .iter()
            .zip(rates)
            .fold(0.0f64, |d, (a, b)| d.max((a - b).abs()));
        difference / largest
    }
}
