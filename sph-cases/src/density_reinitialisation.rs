//! Shepard re-initialisation of the fluid density between steps (Colagrossi & Landrini 2003,
//! eq. 10): ρᵢ = Σⱼ mⱼ Wᵢⱼ / Σⱼ (mⱼ/ρⱼ) Wᵢⱼ over fluid and wall neighbours (walls with the
//! density the solver last gave them), which ties the continuity density back to the
//! particle arrangement.

use sph_core::kernel::Kernel;
use sph_core::neighbor_grid::{Domain, NeighborGrid};
use sph_core::{ConfigError, ParticleKind, Particles};

/// The filter with its own neighbour grid.
#[derive(Debug, Clone)]
pub struct DensityReinitialisation<const D: usize> {
    grid: NeighborGrid<D>,
    filtered: Vec<f64>,
}

impl<const D: usize> DensityReinitialisation<D> {
    /// The filter over `domain` for a kernel of `support_radius`.
    pub fn new(domain: Domain<D>, support_radius: f64) -> Result<Self, ConfigError> {
        Ok(Self {
            grid: NeighborGrid::new(domain, support_radius)?,
            filtered: Vec::new(),
        })
    }

    /// Replaces every fluid density by its Shepard-filtered value (all from the densities
    /// before the filter).
    pub fn apply<K: Kernel<D>>(&mut self, particles: &mut Particles<D>, kernel: &K) {
        self.grid.rebuild(&particles.position);
        self.filtered.clear();
        self.filtered.extend_from_slice(&particles.density);
        for i in 0..particles.len() {
            if particles.kind[i] != ParticleKind::Fluid {
                continue;
            }
            let (mut mass_sum, mut volume_sum) = (0.0, 0.0);
            self.grid
                .for_each_neighbor(i, &particles.position, |j, _, squared| {
                    let weight = kernel.value(squared.sqrt());
                    mass_sum += particles.mass[j] * weight;
                    volume_sum += particles.mass[j] / particles.density[j] * weight;
                });
            if volume_sum > 0.0 {
                self.filtered[i] = mass_sum / volume_sum;
            }
        }
        particles.density.copy_from_slice(&self.filtered);
    }
}
