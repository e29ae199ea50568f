//! The two pair passes of a kick-drift-kick step, in directed pair interactions per second
//! (each pair i < j counts twice: both particles get its terms): the density pass
//! (`density_rates`: continuity) and the force pass (`rates_at_same_positions`: EOS + pressure
//! gradient + Morris viscosity). Both run over the model's half list of pairs within the
//! support; at fixed positions it is found once and reused, so `density` and `force` are the
//! pair work alone. `density/new-positions` alternates between two position sets 1e-12 m
//! apart, so that every density pass finds its pairs anew, as the density pass of a step
//! does. The skin list behind it stays valid (its rebuild is in the `neighbours` bench).
//! `density+force` is the two in a row, as a step runs them: the force pass then replays the
//! density pass's interacting pairs instead of finding them again (throughput counted over
//! both passes: twice the directed pairs). `reference-force/1t` is the yardstick: the force
//! pass's pair loop written by hand over plain arrays, with the pairs found beforehand
//! (`common::reference`); it is checked against the engine's force pass before it is timed.
//! `reference-density/1t` is the density pass's: continuity written by hand, finding its hits
//! among candidates within the support + the engine's skin as the engine's density pass does
//! (`density/new-positions` is the engine's counterpart); checked against the engine too.

mod common;

use common::{per_axis, periodic_box, pool, standard_terms};
use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sph_core::integrator::{RateModel, view};
use sph_core::model::DensityMethod;
use sph_core::terms::ParticleRate;

fn bench_passes<const D: usize>(c: &mut Criterion, label: &str, target: usize) {
    let mut scene = periodic_box::<D, _>(
        per_axis::<D>(target),
        standard_terms(),
        DensityMethod::Continuity,
    );
    let pairs = common::directed_pairs(&mut scene);
    let mut group = c.benchmark_group(format!("passes/{label}"));
    for threads in [1, 2] {
        group.throughput(Throughput::Elements(pairs));
        // The pool is entered inside each iteration: criterion's state is not `Send`.
        let pool = pool(threads);
        let mut density_rates: Vec<f64> = Vec::new();
        let mut rates: Vec<ParticleRate<D>> = Vec::new();
        let particles = &scene.particles;
        let model = &mut scene.model;
        group.bench_function(format!("density/{threads}t"), |b| {
            b.iter(|| pool.install(|| model.density_rates(view(particles), &mut density_rates)))
        });
        let mut moved = particles.clone();
        for position in &mut moved.position {
            position[0] += 1e-12;
            model.domain().wrap(position);
        }
        let mut flip = false;
        group.bench_function(format!("density/new-positions/{threads}t"), |b| {
            b.iter(|| {
                flip = !flip;
                let state = if flip { &moved } else { particles };
                pool.install(|| model.density_rates(view(state), &mut density_rates))
            })
        });
        model.density_rates(view(particles), &mut density_rates);
        group.bench_function(format!("force/{threads}t"), |b| {
            b.iter(|| pool.install(|| model.rates_at_same_positions(view(particles), &mut rates)))
        });
        group.throughput(Throughput::Elements(2 * pairs));
        group.bench_function(format!("density+force/{threads}t"), |b| {
            b.iter(|| {
                pool.install(|| {
                    model.density_rates(view(particles), &mut density_rates);
                    model.rates_at_same_positions(view(particles), &mut rates);
                })
            })
        });
    }
    let mut reference = common::reference::ReferencePairs::new(&scene);
    assert_eq!(
        reference.directed_pairs(),
        pairs,
        "the reference finds the engine's pairs"
    );
    let mut rates: Vec<ParticleRate<D>> = Vec::new();
    scene
        .model
        .rates_at_same_positions(view(&scene.particles), &mut rates);
    reference.force_loop();
    let difference = reference.relative_difference(&rates);
    assert!(
        difference < 1e-12,
        "the reference force loop differs from the engine's force pass by {difference:e} of the largest acceleration"
    );
    group.throughput(Throughput::Elements(pairs));
    group.bench_function("reference-force/1t", |b| b.iter(|| reference.force_loop()));
    let skin = scene.model.neighbour_list_skin();
    let mut density = common::reference::ReferenceDensity::new(&scene, skin);
    assert_eq!(
        density.density_loop(),
        pairs,
        "the reference density loop finds the engine's pairs"
    );
    let mut density_rates = Vec::new();
    scene
        .model
        .density_rates(view(&scene.particles), &mut density_rates);
    let difference = density.relative_difference(&density_rates);
    assert!(
        difference < 1e-12,
        "the reference density loop differs from the engine's density pass by {difference:e} of the largest rate"
    );
    eprintln!(
        "passes/{label}: reference-density has {} candidate pairs i < j (support + skin {skin:e} m) for {} interacting",
        density.candidate_pairs(),
        pairs / 2
    );
    group.bench_function("reference-density/1t", |b| {
        b.iter(|| density.density_loop())
    });
    group.finish();
}

fn passes(c: &mut Criterion) {
    bench_passes::<2>(c, "2d/n1e5", 100_000);
    bench_passes::<3>(c, "3d/n1e4", 10_000);
    if common::large() {
        bench_passes::<2>(c, "2d/n1e6", 1_000_000);
    }
}

criterion_group!(benches, passes);
criterion_main!(benches);
