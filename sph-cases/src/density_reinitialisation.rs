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

#[cfg(test)]
mod tests {
    use super::*;
    use sph_core::Vector;
    use sph_core::kernel::QuinticSpline;
    use sph_core::lattice::cubic_lattice;

    #[test]
    fn a_lattice_of_uniform_density_keeps_it_and_a_noisy_one_is_smoothed() {
        let domain = Domain {
            lower: Vector::<2>::zeros(),
            upper: Vector::<2>::new(1.0, 1.0),
            periodic: [true, true],
        };
        let spacing = 1.0 / 20.0;
        let mut particles = Particles::<2>::new();
        for position in cubic_lattice(domain.lower, domain.upper, spacing) {
            let mass = 1000.0 * spacing * spacing;
            particles.push(
                position,
                Vector::<2>::zeros(),
                1000.0,
                mass,
                ParticleKind::Fluid,
            );
        }
        let kernel = QuinticSpline::<2>::new(spacing);
        let mut filter =
            DensityReinitialisation::new(domain, kernel.support_radius()).expect("valid grid");
        filter.apply(&mut particles, &kernel);
        assert!(
            particles
                .density
                .iter()
                .all(|&rho| (rho / 1000.0 - 1.0).abs() < 1e-12),
            "uniform stays uniform"
        );
        // A checkerboard of ±1 %: the filter's weighted mean takes most of it out.
        for k in 0..particles.len() {
            let cell = (particles.position[k] / spacing).map(|c| c.floor() as i64);
            let sign = if (cell[0] + cell[1]) % 2 == 0 {
                1.0
            } else {
                -1.0
            };
            particles.density[k] = 1000.0 * (1.0 + 0.01 * sign);
        }
        filter.apply(&mut particles, &kernel);
        let worst = particles
            .density
            .iter()
            .map(|&rho| (rho / 1000.0 - 1.0).abs())
            .fold(0.0, f64::max);
        assert!(
            worst < 0.005,
            "largest deviation after the filter {worst:.2e}"
        );
    }
}
