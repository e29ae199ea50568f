//! Particle shifting between steps (Skillen et al. 2013 after Lind et al. 2012): particles move
//! down the gradient of their kernel-sum concentration, and their velocity and density are
//! corrected to the new position by a first-order Taylor expansion.
//!
//! It runs in the case, between solver steps, on the public particle arrays with its own
//! neighbour grid; the integrator's cached rates are then invalidated.

use rayon::prelude::*;
use sph_core::kernel::Kernel;
use sph_core::neighbor_grid::{Domain, NeighborGrid};
use sph_core::{ConfigError, ParticleKind, Particles, Vector};

/// Particles per parallel task of the shifting loops (each costs a neighbour sum).
const PARTICLES_PER_TASK: usize = 1024;

/// Skillen, Lind, Stansby & Rogers (2013, CMAME 265) eq. 12–13:
/// δrᵢ = −D ∇Cᵢ, ∇Cᵢ = Σⱼ (mⱼ/ρⱼ) ∇ᵢWᵢⱼ, D = A h |vᵢ| dt; then vᵢ += (δrᵢ·∇)vᵢ and
/// ρᵢ += δrᵢ·∇ρᵢ with ∇fᵢ = Σⱼ (mⱼ/ρⱼ)(fⱼ − fᵢ)∇ᵢWᵢⱼ (Xu, Stansby & Laurence 2009).
#[derive(Debug, Clone)]
pub struct ParticleShifting<const D: usize> {
    /// A, dimensionless (Skillen et al.: 1–6; 2 here).
    pub coefficient: f64,
    grid: NeighborGrid<D>,
    shifts: Vec<Vector<D>>,
}

impl<const D: usize> ParticleShifting<D> {
    /// Shifting with coefficient `coefficient` over `domain` for a kernel of `support_radius`.
    pub fn new(
        coefficient: f64,
        domain: Domain<D>,
        support_radius: f64,
    ) -> Result<Self, ConfigError> {
        ConfigError::require_non_negative(
            "shifting_coefficient",
            coefficient,
            "A ≥ 0 (2 is usual)",
        )?;
        Ok(Self {
            coefficient,
            grid: NeighborGrid::new(domain, support_radius)?,
            shifts: Vec::new(),
        })
    }

    /// Shifts the fluid particles after a step of `dt`, returns the largest shift, m.
    pub fn apply<K: Kernel<D>>(
        &mut self,
        particles: &mut Particles<D>,
        kernel: &K,
        dt: f64,
    ) -> f64 {
        let n = particles.len();
        self.grid.rebuild(&particles.position);
        self.shifts.clear();
        self.shifts.resize(n, Vector::<D>::zeros());
        let h = kernel.smoothing_length();
        // Each particle's sums read the others and write only its own entry, in the grid's
        // order for that particle: the same bits on any number of threads.
        let (grid, state) = (&self.grid, &*particles);
        let coefficient = self.coefficient;
        self.shifts
            .par_iter_mut()
            .enumerate()
            .with_min_len(PARTICLES_PER_TASK)
            .for_each(|(i, shift)| {
                if state.kind[i] != ParticleKind::Fluid {
                    return;
                }
                let mut concentration_gradient = Vector::<D>::zeros();
                grid.for_each_neighbor(i, &state.position, |j, offset, squared| {
                    if j != i {
                        let volume = state.mass[j] / state.density[j];
                        concentration_gradient +=
                            offset * (volume * kernel.gradient_factor(squared.sqrt()));
                    }
                });
                let diffusion = coefficient * h * state.velocity[i].norm() * dt;
                *shift = -concentration_gradient * diffusion;
            });
        // Taylor corrections with the gradients at the old positions.
        let shifts = &self.shifts;
        let corrections: Vec<(Vector<D>, f64)> = (0..n)
            .into_par_iter()
            .with_min_len(PARTICLES_PER_TASK)
            .map(|i| {
                let shift = shifts[i];
                let mut velocity_change = Vector::<D>::zeros();
                let mut density_change = 0.0;
                if shift == Vector::<D>::zeros() {
                    return (velocity_change, density_change);
                }
                grid.for_each_neighbor(i, &state.position, |j, offset, squared| {
                    if j == i {
                        return;
                    }
                    let volume = state.mass[j] / state.density[j];
                    // δr·∇ᵢWᵢⱼ, with ∇ᵢWᵢⱼ = F (xᵢ − xⱼ).
                    let projection =
                        volume * kernel.gradient_factor(squared.sqrt()) * shift.dot(&offset);
                    velocity_change += (state.velocity[j] - state.velocity[i]) * projection;
                    density_change += (state.density[j] - state.density[i]) * projection;
                });
                (velocity_change, density_change)
            })
            .collect();
        let largest = shifts.iter().map(|shift| shift.norm()).fold(0.0, f64::max);
        let domain = *self.grid.domain();
        for i in 0..n {
            if particles.kind[i] != ParticleKind::Fluid {
                continue;
            }
            particles.position[i] += self.shifts[i];
            domain.wrap(&mut particles.position[i]);
            particles.velocity[i] += corrections[i].0;
            particles.density[i] += corrections[i].1;
        }
        largest
    }
}

/// Smallest distance between two particles, m (a clumping measure: a lattice has Δx).
pub fn minimum_separation<const D: usize>(
    particles: &Particles<D>,
    domain: Domain<D>,
    support_radius: f64,
) -> Result<f64, ConfigError> {
    let mut grid = NeighborGrid::new(domain, support_radius)?;
    grid.rebuild(&particles.position);
    let mut smallest = f64::INFINITY;
    for i in 0..particles.len() {
        grid.for_each_neighbor(i, &particles.position, |j, _, squared| {
            if j != i {
                smallest = smallest.min(squared.sqrt());
            }
        });
    }
    Ok(smallest)
}
