//! Scenes shared by the sph-core benches: a periodic box of jittered-lattice fluid.
//!
//! Wendland C2 with h = 1.3 Δx (≈ 20 neighbours in 2D), Tait, fixed step, kick-drift-kick.
//! Each bench file compiles this module; not every file uses every item.
#![allow(dead_code)]

pub mod reference;

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;
use sph_core::Vector;
use sph_core::boundary::WallTreatment;
use sph_core::equation_of_state::{EquationOfState, Tait};
use sph_core::integrator::{AnyIntegrator, IntegratorChoice};
use sph_core::kernel::WendlandC2;
use sph_core::lattice::cubic_lattice;
use sph_core::model::{DensityMethod, Model, ModelSettings};
use sph_core::neighbor_grid::Domain;
use sph_core::simulation::Simulation;
use sph_core::terms::{
    ArtificialViscosity, Continuity, DensityDiffusion, MorrisViscosity, PairTerm, PressureGradient,
};
use sph_core::time_step::TimeStepControl;
use sph_core::{ParticleKind, Particles};

/// Lattice spacing, m.
pub const SPACING: f64 = 0.01;
/// Reference density, kg/m^D.
pub const DENSITY: f64 = 1000.0;
/// Reference sound speed, m/s.
pub const SOUND_SPEED: f64 = 10.0;
/// Smoothing length over spacing.
pub const H_OVER_DX: f64 = 1.3;

/// A periodic-box simulation with kernel Wendland C2 and terms `T`.
pub type BoxScene<const D: usize, T> = Simulation<D, WendlandC2<D>, T, AnyIntegrator<D>>;

/// The standard WCSPH terms: continuity, pressure gradient, Morris viscosity.
pub type StandardTerms = (Continuity, PressureGradient, MorrisViscosity);
/// Standard terms plus artificial viscosity and δ-SPH density diffusion.
pub type HeavyTerms = (
    Continuity,
    PressureGradient,
    MorrisViscosity,
    ArtificialViscosity,
    DensityDiffusion,
);

/// Morris viscosity of water.
pub fn morris() -> MorrisViscosity {
    MorrisViscosity {
        dynamic_viscosity: 1e-3,
        regularisation: 0.01,
    }
}

/// The standard terms.
pub fn standard_terms() -> StandardTerms {
    (Continuity, PressureGradient, morris())
}

/// The standard terms plus artificial viscosity and density diffusion.
pub fn heavy_terms() -> HeavyTerms {
    (
        Continuity,
        PressureGradient,
        morris(),
        ArtificialViscosity {
            alpha: 0.02,
            epsilon: 0.01,
        },
        DensityDiffusion {
            delta: 0.1,
            sound_speed: SOUND_SPEED,
        },
    )
}

/// Particles per axis giving about `target` particles in `D` dimensions.
pub fn per_axis<const D: usize>(target: usize) -> usize {
    (target as f64).powf(1.0 / D as f64).round() as usize
}

/// `per_axis^D` fluid particles on a lattice jittered by ±0.1 Δx with small random velocities,
/// in a periodic box; the first step has been taken, so particles are sorted by cell.
pub fn periodic_box<const D: usize, T: PairTerm<D>>(
    per_axis: usize,
    terms: T,
    density_method: DensityMethod,
) -> BoxScene<D, T> {
    let length = per_axis as f64 * SPACING;
    let lower = Vector::<D>::zeros();
    let upper = Vector::<D>::from_element(length);
    let domain = Domain {
        lower,
        upper,
        periodic: [true; D],
    };
    let mut rng = ChaCha8Rng::seed_from_u64(2024);
    let mut particles = Particles::<D>::new();
    for mut position in cubic_lattice(lower, upper, SPACING) {
        for axis in 0..D {
            position[axis] += rng.random_range(-0.1..0.1) * SPACING;
        }
        domain.wrap(&mut position);
        let velocity = Vector::<D>::from_fn(|_, _| rng.random_range(-0.01..0.01) * SOUND_SPEED);
        particles.push(
            position,
            velocity,
            DENSITY,
            DENSITY * SPACING.powi(D as i32),
            ParticleKind::Fluid,
        );
    }
    let settings = ModelSettings {
        equation_of_state: EquationOfState::Tait(Tait {
            reference_density: DENSITY,
            sound_speed: SOUND_SPEED,
        }),
        density_method,
        wall_treatment: WallTreatment::FixedParticles,
        body_force: Vector::<D>::zeros(),
        wall_acceleration: Vector::<D>::zeros(),
        heat_capacity: 1.0,
        density_floor: None,
    };
    let smoothing_length = H_OVER_DX * SPACING;
    let model = Model::new(
        WendlandC2::<D>::new(smoothing_length),
        terms,
        settings,
        domain,
    )
    .expect("valid periodic box");
    let dt = 0.1 * smoothing_length / SOUND_SPEED;
    let mut simulation = Simulation::new(
        particles,
        model,
        IntegratorChoice::KickDriftKick.build(),
        TimeStepControl::Fixed(dt),
    );
    simulation
        .step_until(f64::INFINITY)
        .expect("first step of the periodic box");
    simulation
}

/// Directed pairs (j ≠ i within the support) of the scene's current state.
pub fn directed_pairs<const D: usize, T: PairTerm<D>>(scene: &mut BoxScene<D, T>) -> u64 {
    let mean = scene
        .model
        .mean_neighbour_count(&scene.particles.position, &scene.particles.kind);
    (mean * scene.particles.len() as f64).round() as u64
}

/// A rayon pool of `threads` threads.
pub fn pool(threads: usize) -> rayon::ThreadPool {
    rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .expect("thread pool")
}

/// Whether the large sizes (2D 1e6, 3D 1e5) were asked for with `SPH_BENCH_LARGE=1`.
pub fn large() -> bool {
    std::env::var("SPH_BENCH_LARGE").is_ok_and(|v| v == "1")
}

/// This thread's user + system CPU time, s (Linux: /proc/thread-self/stat, clock ticks): a
/// steadier number than wall time on a shared machine.
pub fn thread_cpu_seconds() -> f64 {
    let stat = std::fs::read_to_string("/proc/thread-self/stat").unwrap_or_default();
    // Fields after the command name in parentheses; utime and stime are fields 14 and 15.
    let after = stat.rsplit(')').next().unwrap_or("");
    let fields: Vec<&str> = after.split_whitespace().collect();
    let ticks = |k: usize| {
        fields
            .get(k)
            .and_then(|v| v.parse::<f64>().ok())
            .unwrap_or(0.0)
    };
    (ticks(11) + ticks(12)) / 100.0
}
