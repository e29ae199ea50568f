//! The model's results depend on the current state and, at the level of rounding, on the
//! neighbour list it evaluates with (the half-list passes schedule their scatter by a colouring
//! of the list): a list rebuilt elsewhere gives the same rates to rounding, a list restored from
//! its reference gives the same bits.

use rand::{Rng, SeedableRng};
use rand_chacha::ChaCha8Rng;

use super::*;
use crate::equation_of_state::Tait;
use crate::integrator::view;
use crate::kernel::WendlandC2;
use crate::particles::{GatherScratch, Particles};
use crate::terms::{Continuity, MorrisViscosity, PressureGradient, TransportVelocity};

type Terms = (Continuity, PressureGradient, MorrisViscosity);

/// Fluid on a jittered lattice in a channel periodic along x, with wall rows below and above.
fn channel(seed: u64) -> (Particles<2>, Domain<2>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let spacing = 0.01;
    let mut particles = Particles::<2>::new();
    for column in 0..30 {
        for row in -3..23 {
            let mut position = Vector::<2>::new(
                (column as f64 + 0.5) * spacing,
                (row as f64 + 0.5) * spacing,
            );
            let kind = if (0..20).contains(&row) {
                position[0] += rng.random_range(-0.1..0.1) * spacing;
                position[1] += rng.random_range(-0.1..0.1) * spacing;
                ParticleKind::Fluid
            } else {
                ParticleKind::Wall
            };
            let velocity =
                Vector::<2>::new(rng.random_range(-1.0..1.0), rng.random_range(-1.0..1.0));
            let density = 1000.0 * rng.random_range(0.99..1.01);
            particles.push(position, velocity * 0.01, density, 0.1, kind);
        }
    }
    let domain = Domain {
        lower: Vector::<2>::new(0.0, -0.04),
        upper: Vector::<2>::new(0.3, 0.24),
        periodic: [true, false],
    };
    for position in &mut particles.position {
        domain.wrap(position);
    }
    (particles, domain)
}

/// Fluid on a jittered 10³ lattice filling a box periodic along every axis.
fn periodic_cube(seed: u64) -> (Particles<3>, Domain<3>) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    let spacing = 0.01;
    let mut particles = Particles::<3>::new();
    for x in 0..10 {
        for y in 0..10 {
            for z in 0..10 {
                let mut position = Vector::<3>::new(x as f64, y as f64, z as f64);
                position = (position.add_scalar(0.5)
                    + Vector::<3>::from_fn(|_, _| rng.random_range(-0.1..0.1)))
                    * spacing;
                let velocity = Vector::<3>::from_fn(|_, _| rng.random_range(-0.01..0.01));
                let density = 1000.0 * rng.random_range(0.99..1.01);
                particles.push(position, velocity, density, 1e-3, ParticleKind::Fluid);
            }
        }
    }
    let domain = Domain {
        lower: Vector::<3>::zeros(),
        upper: Vector::<3>::from_element(0.1),
        periodic: [true; 3],
    };
    for position in &mut particles.position {
        domain.wrap(position);
    }
    (particles, domain)
}

fn model<const D: usize>(
    domain: Domain<D>,
    density_method: DensityMethod,
) -> Model<D, WendlandC2<D>, Terms> {
    Model::new(
        WendlandC2::<D>::new(0.013),
        terms(),
        settings(density_method),
        domain,
    )
    .unwrap()
}

fn terms() -> Terms {
    (
        Continuity,
        PressureGradient,
        MorrisViscosity {
            dynamic_viscosity: 1e-3,
            regularisation: 0.01,
        },
    )
}

fn settings<const D: usize>(density_method: DensityMethod) -> ModelSettings<D> {
    ModelSettings {
        equation_of_state: EquationOfState::Tait(Tait {
            reference_density: 1000.0,
            sound_speed: 10.0,
        }),
        density_method,
        wall_treatment: WallTreatment::Adami,
        // Along the first axis and against the last: (1, -9.81) in 2D, (1, 0, -9.81) in 3D.
        body_force: Vector::<D>::from_fn(|a, _| match a {
            0 => 1.0,
            a if a + 1 == D => -9.81,
            _ => 0.0,
        }),
        wall_acceleration: Vector::<D>::zeros(),
        heat_capacity: 1.0,
        density_floor: None,
    }
}

fn bits(rates: &[ParticleRate<2>]) -> Vec<[u64; 4]> {
    rates
        .iter()
        .map(|rate| {
            [
                rate.acceleration[0].to_bits(),
                rate.acceleration[1].to_bits(),
                rate.density_rate.to_bits(),
                rate.energy_rate.to_bits(),
            ]
        })
        .collect()
}

/// The rates of both passes (the density pass's dρ/dt in place of the force pass's zero).
fn all_rates(
    model: &mut Model<2, WendlandC2<2>, Terms>,
    particles: &Particles<2>,
) -> Vec<ParticleRate<2>> {
    let mut density_rates = Vec::new();
    model.density_rates(view(particles), &mut density_rates);
    let mut rates = Vec::new();
    model.rates_at_same_positions(view(particles), &mut rates);
    for (rate, density_rate) in rates.iter_mut().zip(density_rates) {
        rate.density_rate = density_rate;
    }
    rates
}

/// Each component within `relative` of the largest magnitude that component takes.
fn assert_equal_to_rounding(a: &[ParticleRate<2>], b: &[ParticleRate<2>], relative: f64) {
    assert_eq!(a.len(), b.len());
    let components = |rate: &ParticleRate<2>| {
        [
            rate.acceleration[0],
            rate.acceleration[1],
            rate.density_rate,
            rate.energy_rate,
        ]
    };
    let mut scale = [0.0f64; 4];
    for rate in a {
        for (s, c) in scale.iter_mut().zip(components(rate)) {
            *s = s.max(c.abs());
        }
    }
    assert!(scale[0] > 0.0 && scale[2] > 0.0, "nothing to compare");
    for (k, (x, y)) in a.iter().zip(b).enumerate() {
        for (axis, (cx, cy)) in components(x).into_iter().zip(components(y)).enumerate() {
            assert!(
                (cx - cy).abs() <= relative * scale[axis],
                "particle {k} component {axis}: {cx} against {cy}"
            );
        }
    }
}

/// Moves every particle a little (some across the periodic boundary), less than skin/2.
fn jiggle(particles: &mut Particles<2>, domain: &Domain<2>, half_skin: f64, seed: u64) {
    let mut rng = ChaCha8Rng::seed_from_u64(seed);
    for position in &mut particles.position {
        position[0] += rng.random_range(-0.9..0.9) * half_skin * std::f64::consts::FRAC_1_SQRT_2;
        position[1] += rng.random_range(-0.9..0.9) * half_skin * std::f64::consts::FRAC_1_SQRT_2;
        domain.wrap(position);
    }
}

#[test]
fn rates_with_a_reused_neighbour_list_equal_those_with_a_rebuilt_one_to_rounding() {
    let (mut particles, domain) = channel(5);
    let mut reused = model(domain, DensityMethod::Continuity);
    all_rates(&mut reused, &particles);
    let half_skin = 0.5 * reused.neighbour_list_skin();
    jiggle(&mut particles, &domain, half_skin, 6);
    let kept = all_rates(&mut reused, &particles);
    assert_eq!(reused.neighbour_list_builds(), 1, "the list was kept");
    let mut fresh = model(domain, DensityMethod::Continuity);
    let rebuilt = all_rates(&mut fresh, &particles);
    assert_equal_to_rounding(&kept, &rebuilt, 1e-12);
}

#[test]
fn a_restored_neighbour_list_gives_bitwise_the_rates_of_the_list_it_was_taken_from() {
    let (mut particles, domain) = channel(5);
    let mut original = model(domain, DensityMethod::Continuity);
    all_rates(&mut original, &particles);
    let reference = original.neighbour_list_reference().unwrap().to_vec();
    jiggle(
        &mut particles,
        &domain,
        0.5 * original.neighbour_list_skin(),
        6,
    );
    let mut resumed = model(domain, DensityMethod::Continuity);
    resumed.rebuild_neighbour_list(&reference);
    let kept = all_rates(&mut original, &particles);
    let restored = all_rates(&mut resumed, &particles);
    assert_eq!(original.neighbour_list_builds(), 1);
    assert_eq!(resumed.neighbour_list_builds(), 1, "restored, then kept");
    assert_eq!(bits(&kept), bits(&restored));
}

/// The force pass's rates as it replays the density pass's pairs, then as it searches them
/// (the replay flag is taken by the first call), checking that `replays` counts the first.
fn replayed_and_searched<const D: usize>(
    model: &mut Model<D, WendlandC2<D>, Terms>,
    particles: &Particles<D>,
    replays: u64,
) -> (Vec<ParticleRate<D>>, Vec<ParticleRate<D>>) {
    let mut density_rates = Vec::new();
    model.density_rates(view(particles), &mut density_rates);
    let mut replayed = Vec::new();
    model.rates_at_same_positions(view(particles), &mut replayed);
    assert_eq!(model.replays, replays, "the force pass replayed");
    let mut searched = Vec::new();
    model.rates_at_same_positions(view(particles), &mut searched);
    assert_eq!(model.replays, replays, "the second force pass searched");
    (replayed, searched)
}

#[test]
fn the_force_pass_replaying_the_density_pass_pairs_gives_the_bits_of_one_that_searches() {
    let (start, domain) = channel(7);
    let mut particles = start.clone();
    let mut model = model(domain, DensityMethod::Continuity);
    for round in 0..3 {
        let (replayed, searched) = replayed_and_searched(&mut model, &particles, round + 1);
        assert_eq!(bits(&replayed), bits(&searched), "round {round}");
        // Within half the skin of the start, some particles across the periodic face.
        particles = start.clone();
        let half_skin = 0.5 * model.neighbour_list_skin();
        jiggle(&mut particles, &domain, half_skin, 8 + round);
    }
    assert_eq!(
        model.neighbour_list_builds(),
        1,
        "one list, three position sets"
    );
}

#[test]
fn in_3d_the_force_pass_replaying_the_density_pass_pairs_gives_the_bits_of_one_that_searches() {
    // 3D replays through a buffer of separations, 2D recomputes them in the pair loop.
    let (start, domain) = periodic_cube(3);
    let mut model = model(domain, DensityMethod::Continuity);
    let bits = |rates: &[ParticleRate<3>]| -> Vec<[u64; 5]> {
        rates
            .iter()
            .map(|rate| {
                let a = rate.acceleration;
                [a[0], a[1], a[2], rate.density_rate, rate.energy_rate].map(f64::to_bits)
            })
            .collect()
    };
    let mut particles = start.clone();
    for round in 0..2 {
        let (replayed, searched) = replayed_and_searched(&mut model, &particles, round + 1);
        assert!(
            replayed.iter().any(|rate| rate.acceleration.norm() > 0.0),
            "the pairs interact"
        );
        assert_eq!(bits(&replayed), bits(&searched), "round {round}");
        particles = start.clone();
        let mut rng = ChaCha8Rng::seed_from_u64(20 + round);
        let half_skin = 0.5 * model.neighbour_list_skin();
        for position in &mut particles.position {
            *position += Vector::<3>::from_fn(|_, _| rng.random_range(-0.5..0.5)) * half_skin;
            domain.wrap(position);
        }
    }
    assert_eq!(
        model.neighbour_list_builds(),
        1,
        "one list, two position sets"
    );
}

#[test]
fn a_force_pass_after_the_particle_kinds_changed_searches_instead_of_replaying() {
    let (mut particles, domain) = channel(11);
    let mut model = model(domain, DensityMethod::Continuity);
    let mut density_rates = Vec::new();
    model.density_rates(view(&particles), &mut density_rates);
    // A fluid particle becomes a wall particle: the half list drops its wall–wall pairs.
    let fluid = particles
        .kind
        .iter()
        .position(|kind| *kind == ParticleKind::Fluid);
    particles.kind[fluid.unwrap()] = ParticleKind::Wall;
    let (mut after_change, mut searched) = (Vec::new(), Vec::new());
    model.rates_at_same_positions(view(&particles), &mut after_change);
    assert_eq!(model.replays, 0, "the record was of the old half list");
    model.rates_at_same_positions(view(&particles), &mut searched);
    assert_eq!(bits(&after_change), bits(&searched));
}

#[test]
fn a_model_cloned_between_its_density_and_force_passes_replays_the_same_pairs() {
    let (particles, domain) = channel(9);
    let mut original = model(domain, DensityMethod::Continuity);
    let mut density_rates = Vec::new();
    original.density_rates(view(&particles), &mut density_rates);
    let mut copy = original.clone();
    let (mut from_original, mut from_copy) = (Vec::new(), Vec::new());
    original.rates_at_same_positions(view(&particles), &mut from_original);
    copy.rates_at_same_positions(view(&particles), &mut from_copy);
    assert_eq!(copy.replays, 1, "the copy replayed");
    assert_eq!(bits(&from_original), bits(&from_copy));
}

#[test]
fn summation_density_is_bitwise_the_same_whether_the_neighbour_list_was_reused_or_rebuilt() {
    let (mut particles, domain) = channel(8);
    let mut reused: Model<2, WendlandC2<2>, (PressureGradient, MorrisViscosity)> = Model::new(
        WendlandC2::<2>::new(0.013),
        (
            PressureGradient,
            MorrisViscosity {
                dynamic_viscosity: 1e-3,
                regularisation: 0.01,
            },
        ),
        ModelSettings {
            density_method: DensityMethod::Summation,
            ..model(domain, DensityMethod::Continuity).settings
        },
        domain,
    )
    .unwrap();
    let mut fresh = reused.clone();
    let mut rates = Vec::new();
    reused.rates(view(&particles), &mut rates);
    for position in &mut particles.position {
        position[0] += 0.3 * reused.neighbour_list_skin();
        domain.wrap(position);
    }
    reused.rates(view(&particles), &mut rates);
    assert_eq!(reused.neighbour_list_builds(), 1);
    let kept = (rates.clone(), reused.fields().density.clone());
    fresh.rates(view(&particles), &mut rates);
    let rebuilt = (rates.clone(), fresh.fields().density.clone());
    // Density is a gather over the exact neighbours: the state alone fixes its bits.
    assert_eq!(
        kept.1.iter().map(|x| x.to_bits()).collect::<Vec<_>>(),
        rebuilt.1.iter().map(|x| x.to_bits()).collect::<Vec<_>>()
    );
    // The forces come from the half list: equal to rounding.
    let forces = |rates: &[ParticleRate<2>]| {
        rates
            .iter()
            .map(|rate| ParticleRate {
                density_rate: 1.0,
                ..*rate
            })
            .collect::<Vec<_>>()
    };
    assert_equal_to_rounding(&forces(&kept.0), &forces(&rebuilt.0), 1e-12);
}

#[test]
fn a_reordering_the_model_is_told_about_or_not_gives_the_same_rates_to_rounding() {
    let (mut particles, domain) = channel(9);
    let mut told = model(domain, DensityMethod::Continuity);
    let mut untold = told.clone();
    all_rates(&mut told, &particles);
    all_rates(&mut untold, &particles);
    // Reverse the particles and drop a few.
    let indices: Vec<u32> = (0..particles.len() as u32)
        .rev()
        .filter(|k| k % 11 != 0)
        .collect();
    particles.gather(&indices, &mut GatherScratch::default());
    told.gather(&indices);
    let remapped = all_rates(&mut told, &particles);
    let rebuilt = all_rates(&mut untold, &particles);
    assert_eq!(told.neighbour_list_builds(), 1, "remapped, not rebuilt");
    assert_eq!(untold.neighbour_list_builds(), 2, "noticed and rebuilt");
    assert_equal_to_rounding(&remapped, &rebuilt, 1e-12);
}

#[test]
fn the_half_list_holds_each_pair_within_the_support_once_and_no_colour_writes_a_block_twice() {
    for wall_treatment in [WallTreatment::FixedParticles, WallTreatment::Adami] {
        let (particles, domain) = channel(9);
        let mut model = model(domain, DensityMethod::Continuity);
        model.settings.wall_treatment = wall_treatment;
        let mut density_rates = Vec::new();
        model.density_rates(view(&particles), &mut density_rates);
        let pairs = &model.pairs;
        let n = particles.len();
        let support = model.kernel.support_radius();
        let reach = support + model.neighbour_list_skin();
        let adami = wall_treatment == WallTreatment::Adami;
        // Brute force, minimum image along the periodic x: the rows hold, ascending, every
        // needed pair within the support and nothing beyond support + skin (the list was
        // built at these positions).
        let period = domain.upper[0] - domain.lower[0];
        for i in 0..n {
            let row = pairs.row(i);
            assert!(row.windows(2).all(|w| w[0] < w[1]), "row {i} ascending");
            for j in i + 1..n {
                let mut offset = particles.position[i] - particles.position[j];
                offset[0] -= period * (offset[0] / period).round();
                let needed = !adami
                    || particles.kind[i] == ParticleKind::Fluid
                    || particles.kind[j] == ParticleKind::Fluid;
                let held = row.contains(&(j as u32));
                if offset.norm() < support && needed {
                    assert!(held, "pair ({i}, {j}) missing, {wall_treatment:?}");
                }
                if held {
                    assert!(needed, "pair ({i}, {j}) not needed, {wall_treatment:?}");
                    assert!(
                        offset.norm() < reach * (1.0 + 1e-12),
                        "pair ({i}, {j}) too far"
                    );
                }
            }
            assert!(
                row.iter().all(|&j| j as usize > i),
                "row {i} holds j > i only"
            );
        }
        // Within a colour, the blocks written (own rows and partners) are disjoint.
        let block_of = |p: usize| p / pairs.block();
        for colour in pairs.colours() {
            let mut writer = vec![None; n.div_ceil(pairs.block())];
            for &block in colour {
                for i in pairs.block_rows(block, n) {
                    for written in
                        std::iter::once(i).chain(pairs.row(i).iter().map(|&j| j as usize))
                    {
                        let owner = writer[block_of(written)].get_or_insert(block);
                        assert_eq!(
                            *owner,
                            block,
                            "two blocks of one colour write block {}",
                            block_of(written)
                        );
                    }
                }
            }
        }
    }
}

fn settings_with_floor(
    density_method: DensityMethod,
    density_floor: Option<f64>,
) -> ModelSettings<2> {
    ModelSettings {
        equation_of_state: EquationOfState::TaitNonNegative(Tait {
            reference_density: 1000.0,
            sound_speed: 10.0,
        }),
        density_method,
        wall_treatment: WallTreatment::Adami,
        body_force: Vector::<2>::zeros(),
        wall_acceleration: Vector::<2>::zeros(),
        heat_capacity: 1.0,
        density_floor,
    }
}

#[test]
fn the_density_floor_raises_fluid_density_only() {
    let (_, domain) = channel(1);
    let settings = settings_with_floor(DensityMethod::Continuity, Some(1000.0));
    let model = Model::new(WendlandC2::<2>::new(0.013), (Continuity,), settings, domain).unwrap();
    let mut density = vec![900.0, 1100.0, 900.0];
    let kind = [ParticleKind::Fluid, ParticleKind::Fluid, ParticleKind::Wall];
    model.constrain_density(&mut density, &kind);
    assert_eq!(density, vec![1000.0, 1100.0, 900.0]);
}

#[test]
fn a_density_floor_that_is_not_positive_or_with_summation_density_is_rejected() {
    let (_, domain) = channel(1);
    let kernel = WendlandC2::<2>::new(0.013);
    for floor in [0.0, -1.0, f64::NAN] {
        let settings = settings_with_floor(DensityMethod::Continuity, Some(floor));
        let error = Model::new(kernel, (Continuity,), settings, domain).unwrap_err();
        assert_eq!(error.parameter, "density_floor", "{floor}");
    }
    let settings = settings_with_floor(DensityMethod::Summation, Some(1000.0));
    let error = Model::new(kernel, (PressureGradient,), settings, domain).unwrap_err();
    assert_eq!(error.parameter, "density_floor");
    assert!(error.fix.contains("continuity"), "{}", error.fix);
}

/// A term that writes the rates' extra vector: Σⱼ mⱼ (1/ρᵢ² + 1/ρⱼ²) ∇ᵢWᵢⱼ (the background
/// pressure's acceleration for p_b = −1, which a transport-velocity scheme keeps apart from
/// the momentum), under the name it is given.
#[derive(Debug, Clone, Copy)]
struct ExtraVectorProbe(&'static str);

impl PairTerm<2> for ExtraVectorProbe {
    const CHANGES_ENERGY: bool = false;
    const WRITES_AUXILIARY: bool = true;
    fn accumulate(&self, pair: &Pair<2>, rate: &mut ParticleRate<2>) {
        let density = pair.fields.density;
        let sum = 1.0 / density[pair.i].powi(2) + 1.0 / density[pair.j].powi(2);
        rate.auxiliary += pair.kernel_gradient() * (pair.mass_j * sum);
    }
    fn auxiliary_name(&self, out: &mut Vec<&'static str>) {
        out.push(self.0);
    }
    fn names(&self, out: &mut Vec<&'static str>) {
        out.push("extra-vector-probe");
    }
}

type ProbedTerms = (
    Continuity,
    PressureGradient,
    MorrisViscosity,
    ExtraVectorProbe,
);

/// The probe's sum for every particle over all pairs within the support, by brute force with
/// the minimum image along the channel's periodic axis (ρ from `density`).
fn brute_force_probe(
    particles: &Particles<2>,
    domain: &Domain<2>,
    density: &[f64],
) -> Vec<Vector<2>> {
    let kernel = WendlandC2::<2>::new(0.013);
    let length = domain.upper[0] - domain.lower[0];
    (0..particles.len())
        .map(|i| {
            let mut sum = Vector::<2>::zeros();
            if particles.kind[i] != ParticleKind::Fluid {
                return sum;
            }
            for j in (0..particles.len()).filter(|&j| j != i) {
                let mut offset = particles.position[i] - particles.position[j];
                offset[0] -= length * (offset[0] / length).round();
                let distance = offset.norm();
                if distance < kernel.support_radius() {
                    let weight = 1.0 / density[i].powi(2) + 1.0 / density[j].powi(2);
                    sum += offset * (kernel.gradient_factor(distance) * particles.mass[j] * weight);
                }
            }
            sum
        })
        .collect()
}

#[test]
fn a_term_declaring_the_extra_vector_gets_its_pair_sums_and_leaves_every_other_rate_bitwise_alone()
{
    let (particles, domain) = channel(11);
    let (continuity, pressure, viscosity) = terms();
    let probed: ProbedTerms = (continuity, pressure, viscosity, ExtraVectorProbe("probe"));
    let mut with_probe = Model::new(
        WendlandC2::<2>::new(0.013),
        probed,
        settings(DensityMethod::Continuity),
        domain,
    )
    .unwrap();
    let mut without = model(domain, DensityMethod::Continuity);
    assert_eq!(with_probe.auxiliary_name(), Some("probe"));
    assert_eq!(without.auxiliary_name(), None);
    // Both ways a step evaluates: every term in one pass, and the force pass after the density
    // pass (which replays its pairs).
    let mut full = Vec::new();
    with_probe.rates(view(&particles), &mut full);
    let density = with_probe.fields().density.clone();
    let mut plain = Vec::new();
    without.rates(view(&particles), &mut plain);
    let mut density_rates = Vec::new();
    with_probe.density_rates(view(&particles), &mut density_rates);
    let mut forces = Vec::new();
    with_probe.rates_at_same_positions(view(&particles), &mut forces);
    assert_eq!(bits(&full), bits(&plain), "the probe changed another rate");
    assert!(
        plain
            .iter()
            .all(|rate| rate.auxiliary == Vector::<2>::zeros())
    );
    let expected = brute_force_probe(&particles, &domain, &density);
    let scale = expected.iter().map(|v| v.norm()).fold(0.0, f64::max);
    assert!(scale > 0.0, "nothing to compare");
    let fluid = particles
        .kind
        .iter()
        .filter(|k| **k == ParticleKind::Fluid)
        .count();
    let mut compared = 0;
    for (k, want) in expected.iter().enumerate() {
        for (pass, rates) in [("every term", &full), ("forces", &forces)] {
            let got = rates[k].auxiliary;
            assert!(
                (got - want).norm() <= 1e-12 * scale,
                "{pass} pass, particle {k} ({:?}): {got:?} against {want:?}",
                particles.kind[k]
            );
        }
        compared += usize::from(particles.kind[k] == ParticleKind::Fluid);
    }
    assert_eq!(compared, fluid);
}

#[test]
fn two_terms_writing_different_extra_vectors_are_refused_and_the_same_one_twice_is_not() {
    let (_, domain) = channel(1);
    let kernel = WendlandC2::<2>::new(0.013);
    let two = (
        PressureGradient,
        ExtraVectorProbe("first"),
        Some(ExtraVectorProbe("second")),
    );
    let error = Model::new(kernel, two, settings(DensityMethod::Summation), domain).unwrap_err();
    assert_eq!(error.parameter, "terms");
    assert!(
        error.value.contains("first") && error.value.contains("second"),
        "{error}"
    );
    let one_off = (
        PressureGradient,
        ExtraVectorProbe("first"),
        None::<ExtraVectorProbe>,
    );
    let model = Model::new(kernel, one_off, settings(DensityMethod::Summation), domain).unwrap();
    assert_eq!(model.auxiliary_name(), Some("first"));
    let same = (
        PressureGradient,
        ExtraVectorProbe("first"),
        ExtraVectorProbe("first"),
    );
    assert!(Model::new(kernel, same, settings(DensityMethod::Summation), domain).is_ok());
}

#[test]
fn the_transport_velocity_switched_off_leaves_the_rates_bitwise_alone_and_on_writes_the_background_pressure_acceleration()
 {
    let (particles, domain) = channel(5);
    let (continuity, pressure, viscosity) = terms();
    let background_pressure = 250.0;
    let with = |term: Option<TransportVelocity>| {
        Model::new(
            WendlandC2::<2>::new(0.013),
            (continuity, pressure, viscosity, term),
            settings(DensityMethod::Continuity),
            domain,
        )
        .unwrap()
    };
    let mut off = with(None);
    let mut on = with(Some(TransportVelocity {
        background_pressure,
    }));
    let mut without = model(domain, DensityMethod::Continuity);
    assert_eq!(off.auxiliary_name(), None);
    assert_eq!(on.auxiliary_name(), Some("transport-acceleration"));
    let (mut plain, mut switched_off, mut switched_on) = (Vec::new(), Vec::new(), Vec::new());
    without.rates(view(&particles), &mut plain);
    off.rates(view(&particles), &mut switched_off);
    on.rates(view(&particles), &mut switched_on);
    assert_eq!(bits(&switched_off), bits(&plain), "switched off");
    assert_eq!(
        bits(&switched_on),
        bits(&plain),
        "the momentum is not changed"
    );
    // â = −(p_b/mᵢ) Σⱼ (Vᵢ² + Vⱼ²) ∇ᵢWᵢⱼ by brute force; the channel's particles all have one
    // mass, so (Vᵢ² + Vⱼ²)/mᵢ = mⱼ (1/ρᵢ² + 1/ρⱼ²): the probe's sum times −p_b.
    assert!(particles.mass.iter().all(|&mass| mass == particles.mass[0]));
    let density = on.fields().density.clone();
    let expected = brute_force_probe(&particles, &domain, &density);
    let scale = expected.iter().map(|v| v.norm()).fold(0.0, f64::max) * background_pressure;
    assert!(scale > 0.0, "nothing to compare");
    for (k, want) in expected.iter().enumerate() {
        let got = switched_on[k].auxiliary;
        assert!(
            (got + want * background_pressure).norm() <= 1e-12 * scale,
            "particle {k}: {got:?} against {:?}",
            -want * background_pressure
        );
        assert_eq!(switched_off[k].auxiliary, Vector::<2>::zeros());
    }
}

#[test]
fn a_strong_transport_velocity_acceleration_sets_the_adaptive_step_as_a_force_would() {
    use crate::integrator::KickDriftKick;
    use crate::simulation::Simulation;
    use crate::time_step::{TimeStepControl, TimeStepFactors, TimeStepLimit};
    let (particles, domain) = channel(6);
    let (continuity, pressure, viscosity) = terms();
    // â ~ (p_b/ρ)·(the lattice's jitter)/Δx: 2e4 m/s² here, where the flow's own
    // accelerations are ~1e2 and the acoustic step would allow ~8e3 m/s² before the force
    // limit binds.
    let step_limit = |background_pressure: Option<f64>| {
        let model = Model::new(
            WendlandC2::<2>::new(0.013),
            (
                continuity,
                pressure,
                viscosity,
                background_pressure.map(|background_pressure| TransportVelocity {
                    background_pressure,
                }),
            ),
            settings(DensityMethod::Continuity),
            domain,
        )
        .unwrap();
        let mut simulation = Simulation::new(
            particles.clone(),
            model,
            KickDriftKick::default(),
            TimeStepControl::Adaptive(TimeStepFactors::default()),
        );
        simulation.step_until(f64::INFINITY).expect("a sane step");
        simulation.proposed_step()
    };
    let (plain, plain_limit) = step_limit(None);
    let (transport, transport_limit) = step_limit(Some(2e6));
    assert_eq!(plain_limit, TimeStepLimit::Acoustic);
    assert_eq!(transport_limit, TimeStepLimit::Force);
    assert!(transport < plain, "{transport} against {plain}");
}
