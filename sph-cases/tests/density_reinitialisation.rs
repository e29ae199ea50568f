//! Shepard density re-initialisation on a lattice.

use sph_cases::density_reinitialisation::DensityReinitialisation;
use sph_core::kernel::{Kernel, QuinticSpline};
use sph_core::lattice::cubic_lattice;
use sph_core::neighbor_grid::Domain;
use sph_core::{ParticleKind, Particles, Vector};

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
