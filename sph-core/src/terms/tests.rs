//! Pair terms conserve linear momentum on a random closed cloud.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::boundary::WallTreatment;
use crate::dimension::Vector;
use crate::equation_of_state::{EquationOfState, Tait};
use crate::kernel::{Kernel, WendlandC2};
use crate::model::{DensityMethod, Model, ModelSettings};
use crate::neighbor_grid::Domain;
use crate::particles::{ParticleKind, Particles};
use crate::simulation::evaluate_rates;

fn random_cloud<const D: usize>(seed: u64) -> Particles<D> {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut particles = Particles::<D>::new();
    for _ in 0..400 {
        let position = Vector::<D>::from_fn(|_, _| rng.random_range(0.0..1.0));
        let velocity = Vector::<D>::from_fn(|_, _| rng.random_range(-1.0..1.0));
        let density = 1000.0 * rng.random_range(0.97..1.03);
        let mass = rng.random_range(0.5..1.5);
        particles.push(position, velocity, density, mass, ParticleKind::Fluid);
    }
    particles
}

fn total_momentum_rate<const D: usize, T: PairTerm<D>>(terms: T, seed: u64) -> (f64, f64) {
    let particles = random_cloud::<D>(seed);
    let kernel = WendlandC2::<D>::new(0.08);
    let settings = ModelSettings {
        equation_of_state: EquationOfState::Tait(Tait {
            reference_density: 1000.0,
            sound_speed: 10.0,
        }),
        density_method: DensityMethod::Continuity,
        wall_treatment: WallTreatment::FixedParticles,
        body_force: Vector::<D>::zeros(),
        wall_acceleration: Vector::<D>::zeros(),
        heat_capacity: 1.0,
    };
    let domain = Domain {
        lower: Vector::<D>::from_element(-0.5),
        upper: Vector::<D>::from_element(1.5),
        periodic: [false; D],
    };
    let _ = kernel.support_radius();
    let mut model = Model::new(kernel, (Continuity, terms), settings, domain).unwrap();
    let rates = evaluate_rates(&mut model, &particles);
    let mut total = Vector::<D>::zeros();
    let mut scale = 0.0;
    for (rate, mass) in rates.iter().zip(&particles.mass) {
        total += rate.acceleration * *mass;
        scale += (rate.acceleration * *mass).norm();
    }
    (total.norm(), scale)
}

fn assert_conserves<T: PairTerm<2> + PairTerm<3> + Copy>(terms: T) {
    let (total, scale) = total_momentum_rate::<2, _>(terms, 11);
    assert!(scale > 0.0);
    assert!(
        total <= 1e-12 * scale,
        "2D: |Σ m a| = {total}, Σ |m a| = {scale}"
    );
    let (total, scale) = total_momentum_rate::<3, _>(terms, 12);
    assert!(scale > 0.0);
    assert!(
        total <= 1e-12 * scale,
        "3D: |Σ m a| = {total}, Σ |m a| = {scale}"
    );
}

#[test]
fn pressure_gradient_conserves_linear_momentum() {
    assert_conserves(PressureGradient);
}

#[test]
fn morris_viscosity_conserves_linear_momentum() {
    assert_conserves(MorrisViscosity {
        dynamic_viscosity: 1e-3,
        regularisation: 0.01,
    });
}

#[test]
fn artificial_viscosity_conserves_linear_momentum() {
    assert_conserves(ArtificialViscosity {
        alpha: 0.5,
        epsilon: 0.01,
    });
}

#[test]
fn all_momentum_terms_together_conserve_linear_momentum() {
    assert_conserves((
        PressureGradient,
        MorrisViscosity {
            dynamic_viscosity: 1e-3,
            regularisation: 1e-4,
        },
        ArtificialViscosity {
            alpha: 0.1,
            epsilon: 0.01,
        },
    ));
}
