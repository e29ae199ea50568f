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
        density_floor: None,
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

/// Fields for 2 particles with random values, and the pair (0, 1) between them.
fn random_pair_fields(seed: u64) -> (ParticleFields<2>, Vector<2>, Vector<2>, [f64; 2]) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let mut fields = ParticleFields::<2>::default();
    fields.resize(2);
    for k in 0..2 {
        fields.density[k] = 1000.0 * rng.random_range(0.95..1.05);
        fields.pressure[k] = rng.random_range(-50.0..500.0);
        fields.pressure_over_density_squared[k] =
            fields.pressure[k] / (fields.density[k] * fields.density[k]);
        fields.inverse_density[k] = 1.0 / fields.density[k];
        fields.sound_speed[k] = rng.random_range(9.0..11.0);
        fields.viscous_velocity[k] =
            Vector::<2>::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        fields.temperature[k] = rng.random_range(280.0..320.0);
    }
    fields.resize_correction(2);
    for k in 0..2 {
        let shear = rng.random_range(-0.2..0.2);
        fields.correction[k] = crate::dimension::Matrix::<2>::new(
            rng.random_range(0.8..1.2),
            shear,
            shear,
            rng.random_range(0.8..1.2),
        );
    }
    let offset = Vector::<2>::new(rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02));
    let velocity_difference =
        Vector::<2>::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
    let masses = [rng.random_range(0.05..0.15), rng.random_range(0.05..0.15)];
    (fields, offset, velocity_difference, masses)
}

/// The pair (0, 1) of `fields` at `offset` with kernel `kernel`.
fn pair_of<'a>(
    kernel: &WendlandC2<2>,
    fields: FieldsView<'a, 2>,
    (offset, velocity_difference, masses): (Vector<2>, Vector<2>, [f64; 2]),
    (i_is_fluid, j_is_fluid): (bool, bool),
) -> Pair<'a, 2> {
    let distance_squared = offset.norm_squared();
    Pair {
        i: 0,
        j: 1,
        offset,
        distance_squared,
        gradient_factor: kernel.gradient_factor(distance_squared.sqrt()),
        velocity_difference,
        mass_j: masses[1],
        mass_i: masses[0],
        j_is_fluid,
        i_is_fluid,
        smoothing_length: kernel.smoothing_length(),
        fields,
    }
}

fn close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-13 * scale.max(f64::MIN_POSITIVE)
}

fn assert_rates_close(a: &ParticleRate<2>, b: &ParticleRate<2>, what: &str) {
    let scale = a.acceleration.norm() + b.acceleration.norm();
    assert!(
        close(a.acceleration[0], b.acceleration[0], scale)
            && close(a.acceleration[1], b.acceleration[1], scale),
        "{what}: acceleration {:?} vs {:?}",
        a.acceleration,
        b.acceleration
    );
    let scale = a.density_rate.abs() + b.density_rate.abs();
    assert!(
        close(a.density_rate, b.density_rate, scale),
        "{what}: dρ/dt {} vs {}",
        a.density_rate,
        b.density_rate
    );
    let scale = a.auxiliary.norm() + b.auxiliary.norm();
    assert!(
        close(a.auxiliary[0], b.auxiliary[0], scale)
            && close(a.auxiliary[1], b.auxiliary[1], scale),
        "{what}: extra vector {:?} vs {:?}",
        a.auxiliary,
        b.auxiliary
    );
    let scale = a.energy_rate.abs() + b.energy_rate.abs();
    assert!(
        close(a.energy_rate, b.energy_rate, scale),
        "{what}: de/dt {} vs {}",
        a.energy_rate,
        b.energy_rate
    );
}

/// `accumulate_pair*` must add to i what `accumulate*` adds for (i, j) and to j what it adds
/// for the swapped pair (j, i): the half-list passes rest on it.
fn assert_pair_halves_match<T: PairTerm<2>>(terms: T) {
    let kernel = WendlandC2::<2>::new(0.013);
    for seed in 0..20 {
        let (fields, offset, velocity_difference, masses) = random_pair_fields(seed);
        let view = fields.view(2);
        for (i_is_fluid, j_is_fluid) in [(true, true), (true, false), (false, true)] {
            let pair = pair_of(
                &kernel,
                view,
                (offset, velocity_difference, masses),
                (i_is_fluid, j_is_fluid),
            );
            let swapped = pair.swapped();
            let (mut expected_i, mut expected_j) =
                (ParticleRate::default(), ParticleRate::default());
            terms.accumulate(&pair, &mut expected_i);
            terms.accumulate(&swapped, &mut expected_j);
            let (mut rate_i, mut rate_j) = (ParticleRate::default(), ParticleRate::default());
            terms.accumulate_pair(&pair, &mut rate_i, &mut rate_j);
            assert_rates_close(&rate_i, &expected_i, "all terms, i");
            assert_rates_close(&rate_j, &expected_j, "all terms, j");

            let (mut expected_i, mut expected_j) =
                (ParticleRate::default(), ParticleRate::default());
            terms.accumulate_forces(&pair, &mut expected_i);
            terms.accumulate_forces(&swapped, &mut expected_j);
            let (mut rate_i, mut rate_j) = (ParticleRate::default(), ParticleRate::default());
            terms.accumulate_pair_forces(&pair, &mut rate_i, &mut rate_j);
            assert_rates_close(&rate_i, &expected_i, "forces, i");
            assert_rates_close(&rate_j, &expected_j, "forces, j");
            assert_eq!(rate_i.density_rate, 0.0, "the force half adds no dρ/dt");

            let (mut expected_i, mut expected_j) = (0.0, 0.0);
            terms.accumulate_density(&pair, &mut expected_i);
            terms.accumulate_density(&swapped, &mut expected_j);
            let (mut rate_i, mut rate_j) = (0.0, 0.0);
            terms.accumulate_pair_density(&pair, &mut rate_i, &mut rate_j);
            let scale = expected_i.abs() + expected_j.abs();
            assert!(close(rate_i, expected_i, scale), "density, i");
            assert!(close(rate_j, expected_j, scale), "density, j");

            if !T::CHANGES_ENERGY {
                // Said not to change de/dt: the passes then skip its scatter.
                let (mut rate_i, mut rate_j) = (ParticleRate::default(), ParticleRate::default());
                terms.accumulate_pair(&pair, &mut rate_i, &mut rate_j);
                terms.accumulate(&pair, &mut rate_i);
                terms.accumulate(&swapped, &mut rate_j);
                assert!(
                    rate_i.energy_rate == 0.0 && rate_j.energy_rate == 0.0,
                    "{:?} says CHANGES_ENERGY = false but changes de/dt",
                    terms
                );
            }
        }
    }
}

#[test]
fn the_pair_halves_of_every_term_match_the_term_evaluated_from_each_side() {
    assert_pair_halves_match(Continuity);
    assert_pair_halves_match(PressureGradient);
    assert_pair_halves_match(MorrisViscosity {
        dynamic_viscosity: 1e-3,
        regularisation: 0.01,
    });
    assert_pair_halves_match(ArtificialViscosity {
        alpha: 0.1,
        epsilon: 0.01,
    });
    assert_pair_halves_match(DensityDiffusion {
        delta: 0.1,
        sound_speed: 10.0,
    });
    assert_pair_halves_match(EnergyEquation {
        artificial_viscosity: None,
    });
    assert_pair_halves_match(HeatConduction {
        conductivity: 0.6,
        heat_capacity: 4186.0,
    });
    assert_pair_halves_match(RegularisedHeatConduction {
        conductivity: 0.6,
        heat_capacity: 4186.0,
        regularisation: 0.01,
    });
    assert_pair_halves_match(HydrostaticDensityDiffusion {
        delta: 0.1,
        sound_speed: 10.0,
        gravity: Vector::<2>::new(0.0, -9.81),
    });
    assert_pair_halves_match(BackgroundPressure { pressure: 10.0 });
    assert_pair_halves_match(TransportVelocity {
        background_pressure: 1000.0,
    });
    assert_pair_halves_match(KernelGradientCorrection);
    assert_pair_halves_match((
        Continuity,
        PressureGradient,
        MorrisViscosity {
            dynamic_viscosity: 1e-3,
            regularisation: 1e-4,
        },
        Some(BackgroundPressure { pressure: 10.0 }),
        Some(TransportVelocity {
            background_pressure: 1000.0,
        }),
        Some(KernelGradientCorrection),
    ));
}

#[test]
fn the_kernel_gradient_correction_added_to_the_pressure_gradient_is_the_corrected_gradient_and_conserves_momentum()
 {
    let kernel = WendlandC2::<2>::new(0.013);
    for seed in 0..10 {
        let (fields, offset, velocity_difference, masses) = random_pair_fields(seed);
        let view = fields.view(2);
        for j_is_fluid in [true, false] {
            let pair = pair_of(
                &kernel,
                view,
                (offset, velocity_difference, masses),
                (true, j_is_fluid),
            );
            let (mut rate_i, mut rate_j) = (ParticleRate::default(), ParticleRate::default());
            (PressureGradient, KernelGradientCorrection).accumulate_pair(
                &pair,
                &mut rate_i,
                &mut rate_j,
            );
            // −mⱼ (pᵢ/ρᵢ² Bᵢ + pⱼ/ρⱼ² Bⱼ) ∇ᵢWᵢⱼ, a wall neighbour with the fluid particle's B.
            let b_j = if j_is_fluid {
                fields.correction[1]
            } else {
                fields.correction[0]
            };
            let expected = -(fields.correction[0] * fields.pressure_over_density_squared[0]
                + b_j * fields.pressure_over_density_squared[1])
                * pair.kernel_gradient()
                * masses[1];
            let scale = expected.norm();
            assert!(
                (rate_i.acceleration - expected).norm() <= 1e-12 * scale,
                "{seed}"
            );
            let total = rate_i.acceleration * masses[0] + rate_j.acceleration * masses[1];
            assert!(
                total.norm() <= 1e-12 * scale * masses[0],
                "{seed}: {total:?}"
            );
        }
    }
}

#[test]
fn the_transport_acceleration_pushes_a_particle_away_from_its_neighbour_and_leaves_its_momentum_alone()
 {
    let kernel = WendlandC2::<2>::new(0.013);
    let (fields, _, velocity_difference, masses) = random_pair_fields(3);
    let view = fields.view(2);
    // j sits at +x of i, closer than the support.
    let offset = Vector::<2>::new(-0.01, 0.0);
    let pair = pair_of(
        &kernel,
        view,
        (offset, velocity_difference, masses),
        (true, true),
    );
    let term = TransportVelocity {
        background_pressure: 1000.0,
    };
    let (mut rate_i, mut rate_j) = (ParticleRate::default(), ParticleRate::default());
    term.accumulate_pair(&pair, &mut rate_i, &mut rate_j);
    assert!(rate_i.auxiliary[0] < 0.0, "{:?}", rate_i.auxiliary);
    assert!(rate_j.auxiliary[0] > 0.0, "{:?}", rate_j.auxiliary);
    assert_eq!(rate_i.auxiliary[1], 0.0);
    // The pair's "forces" mᵢâᵢ + mⱼâⱼ cancel, and the momentum equation gets nothing.
    let total = rate_i.auxiliary * masses[0] + rate_j.auxiliary * masses[1];
    assert!(total.norm() <= 1e-13 * (rate_i.auxiliary * masses[0]).norm());
    assert_eq!(rate_i.acceleration, Vector::<2>::zeros());
    assert_eq!(rate_j.acceleration, Vector::<2>::zeros());
    // â = −(p_b/mᵢ)(Vᵢ² + Vⱼ²)∇ᵢWᵢⱼ, Vₖ = mₖ/ρₖ.
    let volumes = [0, 1].map(|k| masses[k] / fields.density[k]);
    let expected =
        -pair.kernel_gradient() * (1000.0 * (volumes[0].powi(2) + volumes[1].powi(2)) / masses[0]);
    assert!((rate_i.auxiliary - expected).norm() <= 1e-13 * expected.norm());
}

/// Fields for `n` particles with random values (as [`random_pair_fields`]).
fn random_fields(n: usize, rng: &mut ChaCha8Rng) -> ParticleFields<2> {
    let mut fields = ParticleFields::<2>::default();
    fields.resize(n);
    fields.resize_correction(n);
    for k in 0..n {
        fields.density[k] = 1000.0 * rng.random_range(0.95..1.05);
        fields.pressure[k] = rng.random_range(-50.0..500.0);
        fields.pressure_over_density_squared[k] =
            fields.pressure[k] / (fields.density[k] * fields.density[k]);
        fields.inverse_density[k] = 1.0 / fields.density[k];
        fields.sound_speed[k] = rng.random_range(9.0..11.0);
        fields.viscous_velocity[k] =
            Vector::<2>::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
        fields.temperature[k] = rng.random_range(280.0..320.0);
        let shear = rng.random_range(-0.2..0.2);
        fields.correction[k] = crate::dimension::Matrix::<2>::new(
            rng.random_range(0.8..1.2),
            shear,
            shear,
            rng.random_range(0.8..1.2),
        );
    }
    fields
}

fn random_rate(rng: &mut ChaCha8Rng) -> ParticleRate<2> {
    let mut value = || rng.random_range(-1.0..1.0);
    ParticleRate {
        acceleration: Vector::<2>::new(value(), value()),
        density_rate: value(),
        energy_rate: value(),
        auxiliary: Vector::<2>::new(value(), value()),
    }
}

fn same_bits(a: &ParticleRate<2>, b: &ParticleRate<2>) -> bool {
    let bits = |r: &ParticleRate<2>| {
        [
            r.acceleration[0],
            r.acceleration[1],
            r.density_rate,
            r.energy_rate,
            r.auxiliary[0],
            r.auxiliary[1],
        ]
        .map(f64::to_bits)
    };
    bits(a) == bits(b)
}

/// Evaluates `terms` on random lanes (particle 0 against 1–4, walls among them, approaching
/// and receding pairs, zero velocity differences) both ways and asserts the same bits.
fn assert_lanes_match_scalar<T: PairTerm<2>>(terms: T, what: &str) {
    let kernel = WendlandC2::<2>::new(0.013);
    for seed in 0..40u64 {
        let mut rng = ChaCha8Rng::seed_from_u64(seed);
        let fields = random_fields(1 + PAIR_LANES, &mut rng);
        let view = fields.view(1 + PAIR_LANES);
        let i_is_fluid = seed % 5 != 4;
        // Particle 0's velocity and kind, then its four neighbours' (one at rest relative to
        // it now and then).
        let mut velocity = vec![Vector::<2>::new(
            rng.random_range(-1.0..1.0),
            rng.random_range(-1.0..1.0),
        )];
        let mut kind = vec![if i_is_fluid {
            ParticleKind::Fluid
        } else {
            ParticleKind::Wall
        }];
        for l in 0..PAIR_LANES {
            velocity.push(if (seed + l as u64).is_multiple_of(7) {
                velocity[0]
            } else {
                Vector::<2>::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0))
            });
            kind.push(if rng.random_range(0.0..1.0) < 0.7 {
                ParticleKind::Fluid
            } else {
                ParticleKind::Wall
            });
        }
        let mass_i = rng.random_range(0.05..0.15);
        let lane_pairs: [Pair<2>; PAIR_LANES] = std::array::from_fn(|l| {
            let offset =
                Vector::<2>::new(rng.random_range(-0.02..0.02), rng.random_range(-0.02..0.02));
            let masses = [mass_i, rng.random_range(0.05..0.15)];
            Pair {
                i: 0,
                j: 1 + l,
                ..pair_of(
                    &kernel,
                    view,
                    (offset, velocity[0] - velocity[1 + l], masses),
                    (i_is_fluid, kind[1 + l] == ParticleKind::Fluid),
                )
            }
        });
        let pairs = PairLanes {
            i: 0,
            j: std::array::from_fn(|l| lane_pairs[l].j),
            offset: std::array::from_fn(|axis| Lanes::from_fn(|l| lane_pairs[l].offset[axis])),
            distance_squared: Lanes::from_fn(|l| lane_pairs[l].distance_squared),
            gradient_factor: Lanes::from_fn(|l| lane_pairs[l].gradient_factor),
            velocity_i: velocity[0],
            velocity: &velocity,
            mass_j: Lanes::from_fn(|l| lane_pairs[l].mass_j),
            mass_i,
            kind: &kind,
            i_is_fluid,
            smoothing_length: kernel.smoothing_length(),
            fields: view,
        };
        for l in 0..PAIR_LANES {
            let pair = pairs.lane(l);
            assert_eq!(pair.offset, lane_pairs[l].offset);
            assert_eq!(pair.velocity_difference, lane_pairs[l].velocity_difference);
            assert_eq!(pair.j_is_fluid, lane_pairs[l].j_is_fluid);
        }
        let start_i: [ParticleRate<2>; PAIR_LANES] = std::array::from_fn(|_| random_rate(&mut rng));
        let start_j: [ParticleRate<2>; PAIR_LANES] = std::array::from_fn(|_| random_rate(&mut rng));
        let lanes_of = |rates: &[ParticleRate<2>; PAIR_LANES]| {
            let mut lanes = RateLanes::splat(&rates[0]);
            for (l, rate) in rates.iter().enumerate() {
                lanes.set_lane(l, *rate);
            }
            lanes
        };
        type Scalar<T> = fn(&T, &Pair<2>, &mut ParticleRate<2>, &mut ParticleRate<2>);
        type Lane<T> = fn(&T, &PairLanes<2>, &mut RateLanes<2>, &mut RateLanes<2>);
        let passes: [(&str, Scalar<T>, Lane<T>); 3] = [
            ("all", T::accumulate_pair, T::accumulate_pair_lanes),
            (
                "forces",
                T::accumulate_pair_forces,
                T::accumulate_pair_forces_lanes,
            ),
            (
                "density",
                |terms, pair, i, j| {
                    terms.accumulate_pair_density(pair, &mut i.density_rate, &mut j.density_rate)
                },
                |terms, pairs, i, j| {
                    terms.accumulate_pair_density_lanes(
                        pairs,
                        &mut i.density_rate,
                        &mut j.density_rate,
                    )
                },
            ),
        ];
        for (pass, scalar, lane) in passes {
            let (mut lanes_i, mut lanes_j) = (lanes_of(&start_i), lanes_of(&start_j));
            lane(&terms, &pairs, &mut lanes_i, &mut lanes_j);
            for l in 0..PAIR_LANES {
                let (mut rate_i, mut rate_j) = (start_i[l], start_j[l]);
                scalar(&terms, &lane_pairs[l], &mut rate_i, &mut rate_j);
                assert!(
                    same_bits(&lanes_i.lane(l), &rate_i) && same_bits(&lanes_j.lane(l), &rate_j),
                    "{what}, {pass} pass, seed {seed}, lane {l}: lanes {:?} / {:?}, scalar {:?} / {:?}",
                    lanes_i.lane(l),
                    lanes_j.lane(l),
                    rate_i,
                    rate_j
                );
            }
        }
    }
}

#[test]
fn lanes_match_the_scalar_terms_bit_for_bit() {
    assert_lanes_match_scalar(Continuity, "continuity");
    assert_lanes_match_scalar(PressureGradient, "pressure gradient");
    let morris = MorrisViscosity {
        dynamic_viscosity: 1e-3,
        regularisation: 0.01,
    };
    assert_lanes_match_scalar(morris, "Morris viscosity");
    let artificial = ArtificialViscosity {
        alpha: 0.1,
        epsilon: 0.01,
    };
    assert_lanes_match_scalar(artificial, "artificial viscosity");
    let diffusion = DensityDiffusion {
        delta: 0.1,
        sound_speed: 10.0,
    };
    assert_lanes_match_scalar(diffusion, "density diffusion");
    let hydrostatic = HydrostaticDensityDiffusion::<2> {
        delta: 0.1,
        sound_speed: 10.0,
        gravity: Vector::<2>::new(0.5, -9.81),
    };
    assert_lanes_match_scalar(hydrostatic, "hydrostatic density diffusion");
    // Gravity along one axis: products with a zero component, whose signs the swapped pair
    // must reproduce.
    assert_lanes_match_scalar(
        HydrostaticDensityDiffusion::<2> {
            gravity: Vector::<2>::new(0.0, -9.81),
            ..hydrostatic
        },
        "hydrostatic density diffusion, vertical gravity",
    );
    assert_lanes_match_scalar(
        BackgroundPressure { pressure: 500.0 },
        "background pressure",
    );
    assert_lanes_match_scalar(
        TransportVelocity {
            background_pressure: 1000.0,
        },
        "transport velocity",
    );
    for viscosity in [Some(artificial), None] {
        assert_lanes_match_scalar(
            EnergyEquation {
                artificial_viscosity: viscosity,
            },
            "energy equation",
        );
    }
    let conduction = RegularisedHeatConduction {
        conductivity: 0.6,
        heat_capacity: 4000.0,
        regularisation: 0.01,
    };
    assert_lanes_match_scalar(conduction, "regularised heat conduction");
    // The one term without lanes of its own runs lane by lane.
    assert_lanes_match_scalar(KernelGradientCorrection, "kernel gradient correction");
    // A term set as the scenes run it, some members off.
    assert_lanes_match_scalar(
        (
            Some(Continuity),
            PressureGradient,
            Some(morris),
            Some(artificial),
            None::<DensityDiffusion>,
            Some(diffusion),
            Some((None::<BackgroundPressure>, Some(KernelGradientCorrection))),
        ),
        "a scene's term set",
    );
    assert_lanes_match_scalar(
        (
            Some(Continuity),
            Some(PressureGradient),
            Some(artificial),
            Some(EnergyEquation {
                artificial_viscosity: Some(artificial),
            }),
            Some(conduction),
        ),
        "the thermal term set",
    );
}
