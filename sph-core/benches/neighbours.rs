//! Neighbour search: grid rebuild, a full query sweep of the grid (every particle's neighbours
//! visited through the public `for_each_neighbor`), a rebuild of the model's neighbour list
//! (support + skin), which the pair passes reuse until a particle moved skin/2, and the remap of
//! that list which follows a sort of the particles by cell (every 25 steps). The small boxes'
//! lists are built by testing every pair (`NeighborList::rebuild`), the others from the grid.

mod common;

use common::{per_axis, periodic_box, standard_terms};
use criterion::{BatchSize, Criterion, Throughput, criterion_group, criterion_main};
use sph_core::Vector;
use sph_core::model::DensityMethod;
use std::hint::black_box;

fn bench_grid<const D: usize>(c: &mut Criterion, label: &str, target: usize) {
    let mut scene = periodic_box::<D, _>(
        per_axis::<D>(target),
        standard_terms(),
        DensityMethod::Continuity,
    );
    let positions: Vec<Vector<D>> = scene.particles.position.clone();
    let n = positions.len();
    let pairs = common::directed_pairs(&mut scene);
    let mut group = c.benchmark_group(format!("neighbours/{label}"));
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("list_rebuild", |b| {
        b.iter(|| scene.model.rebuild_neighbour_list(black_box(&positions)))
    });
    // The remap of the list that follows the sort by cell every 25 steps: 24 steps taken
    // without sorting, then the order the 25th step sorts by; each iteration remaps a copy of
    // the model's list built before the steps (the copy is made outside the timing).
    scene.reorder_interval = 0;
    for _ in 0..24 {
        scene
            .step_until(f64::INFINITY)
            .expect("periodic box stays sane");
    }
    let moved: Vec<Vector<D>> = scene.particles.position.clone();
    let grid = scene.model.grid_mut();
    grid.rebuild(&moved);
    let order = grid.sorted_order().to_vec();
    group.throughput(Throughput::Elements(n as u64));
    group.bench_function("list_remap", |b| {
        b.iter_batched(
            || scene.model.clone(),
            |mut model| {
                model.gather(black_box(&order));
                model
            },
            BatchSize::LargeInput,
        )
    });
    let grid = scene.model.grid_mut();
    grid.rebuild(&positions);
    group.bench_function("rebuild", |b| {
        b.iter(|| grid.rebuild(black_box(&positions)))
    });
    // The sweep's throughput is in directed pairs found (self pairs excluded).
    group.throughput(Throughput::Elements(pairs));
    group.bench_function("query_sweep", |b| {
        b.iter(|| {
            let mut found = 0usize;
            let mut checksum = 0.0;
            for i in 0..n {
                grid.for_each_neighbor(i, &positions, |_, _, r2| {
                    found += 1;
                    checksum += r2;
                });
            }
            (found, checksum)
        })
    });
    group.finish();
}

fn neighbours(c: &mut Criterion) {
    // The size of most verification runs: the list built by testing every pair.
    bench_grid::<2>(c, "2d/n256", 256);
    bench_grid::<3>(c, "3d/n512", 512);
    bench_grid::<2>(c, "2d/n1e4", 10_000);
    bench_grid::<2>(c, "2d/n1e5", 100_000);
    bench_grid::<3>(c, "3d/n1e4", 10_000);
    if common::large() {
        bench_grid::<2>(c, "2d/n1e6", 1_000_000);
        bench_grid::<3>(c, "3d/n1e5", 100_000);
    }
}

criterion_group!(benches, neighbours);
criterion_main!(benches);
