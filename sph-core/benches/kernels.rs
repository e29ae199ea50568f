//! Kernel evaluation: W(r) and (1/r) dW/dr per kernel, ns per evaluation.

use criterion::{Criterion, Throughput, criterion_group, criterion_main};
use sph_core::kernel::{CubicSpline, Kernel, Lucy, QuinticSpline, WendlandC2, WendlandC4};
use std::hint::black_box;

const SAMPLES: usize = 1024;

fn bench_kernel<const D: usize, K: Kernel<D>>(c: &mut Criterion, dimension: &str, kernel: K) {
    let support = kernel.support_radius();
    // Distances from 0 to 1.1 × support: about 9 % of them fall outside the support.
    let distances: Vec<f64> = (0..SAMPLES)
        .map(|k| 1.1 * support * k as f64 / SAMPLES as f64)
        .collect();
    let mut group = c.benchmark_group(format!("kernel/{dimension}/{}", kernel.name()));
    group.throughput(Throughput::Elements(SAMPLES as u64));
    group.bench_function("value", |b| {
        b.iter(|| {
            let kernel = black_box(kernel);
            let mut sum = 0.0;
            for &r in black_box(&distances) {
                sum += kernel.value(r);
            }
            sum
        })
    });
    group.bench_function("gradient_factor", |b| {
        b.iter(|| {
            let kernel = black_box(kernel);
            let mut sum = 0.0;
            for &r in black_box(&distances) {
                sum += kernel.gradient_factor(r);
            }
            sum
        })
    });
    group.bench_function("value_and_gradient_from_r2", |b| {
        let squared: Vec<f64> = distances.iter().map(|r| r * r).collect();
        b.iter(|| {
            let kernel = black_box(kernel);
            let mut sum = 0.0;
            for &r2 in black_box(&squared) {
                let r = f64::sqrt(r2);
                sum += kernel.value(r) + kernel.gradient_factor(r);
            }
            sum
        })
    });
    group.finish();
}

fn kernels(c: &mut Criterion) {
    let h = 0.013;
    bench_kernel::<2, _>(c, "2d", Lucy::<2>::new(h));
    bench_kernel::<2, _>(c, "2d", CubicSpline::<2>::new(h));
    bench_kernel::<2, _>(c, "2d", WendlandC2::<2>::new(h));
    bench_kernel::<2, _>(c, "2d", WendlandC4::<2>::new(h));
    bench_kernel::<2, _>(c, "2d", QuinticSpline::<2>::new(h));
    bench_kernel::<3, _>(c, "3d", WendlandC2::<3>::new(h));
}

criterion_group!(benches, kernels);
criterion_main!(benches);
