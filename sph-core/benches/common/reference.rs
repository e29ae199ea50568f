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
        let position: Vec<[f64; D]> = particles
            .position
            .iter()
            .map(|x| std::array::from_fn(|a| x[a]))
            .collect();
        let velocity: Vec<[f64; D]> = particles
            .velocity
            .iter()
            .map(|v| std::array::from_fn(|a| v[a]))
            .collect();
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
        // Cells of at least the support per axis; partners from the 3^D cells around.
        let cells = ((length / support).floor() as usize).max(3);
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
        let minimum_image = |d: f64| d - length * (d / length).round();
        let (mut start, mut partner, mut gradient_factor, mut fold) =
            (vec![0], Vec::new(), Vec::new(), Vec::new());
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
                    let offset: [f64; D] = std::array::from_fn(|a| minimum_image(plain[a]));
                    let squared: f64 = offset.iter().map(|d| d * d).sum();
                    if squared < support * support {
                        across |= plain != offset;
                        row.push((j as u32, kernel.gradient_factor(squared.sqrt())));
                    }
                }
            }
            row.sort_by_key(|&(j, _)| j);
            partner.extend(row.iter().map(|&(j, _)| j));
            gradient_factor.extend(row.iter().map(|&(_, f)| f));
            start.push(partner.len());
            fold.push(across);
        }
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
                    for d in &mut offset {
                        *d -= length * (*d / length).round();
                    }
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
