//! Stride-map throughput: `cargo bench --bench stride`.
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use _core::hybrid::HybridModel;
use _core::hybrid::{StrideOptions, stride, strides};
use _core::models::planar::{FREE, PlanarParams, PlanarWalker};
use _core::models::simplest::Simplest;

const LONG: [f64; 4] = [
    0.200310900544,
    -0.199832473004,
    0.400621801088,
    -0.0158229999,
];

fn simplest(c: &mut Criterion) {
    let m = Simplest::new(0.009).unwrap();
    let opts = StrideOptions::default();
    let mut g = c.benchmark_group("simplest");
    g.sample_size(20);
    g.bench_function("stride rtol=atol=1e-10", |b| {
        b.iter(|| stride(&m, black_box(&LONG), &opts).unwrap())
    });
    let jac = StrideOptions {
        jacobian: true,
        ..opts
    };
    g.bench_function("stride + variational jacobian", |b| {
        b.iter(|| stride(&m, black_box(&LONG), &jac).unwrap())
    });
    let batch: Vec<f64> = (0..1000).flat_map(|_| LONG).collect();
    g.sample_size(10);
    g.bench_function("strides x1000 (rayon)", |b| {
        b.iter(|| strides(&m, black_box(&batch), &opts).unwrap())
    });
    g.finish();
}

fn mcgeer_kneed(c: &mut Criterion) {
    let w = PlanarWalker::new(PlanarParams::mcgeer_kneed(0.04)).unwrap();
    let gait = [0.311762341, -0.411679133, -0.367128844, -0.174536353];
    let x6 = [0.21, -0.15, -0.32, -0.35, 0.6, -0.1];
    let opts = StrideOptions::default();
    let mut g = c.benchmark_group("mcgeer_kneed");
    g.sample_size(20);
    let mut dx = [0.0; 6];
    g.bench_function("rhs (knee free, Newton-Euler)", |b| {
        b.iter(|| w.rhs(FREE, black_box(&x6), &mut dx))
    });
    let mut jac = [0.0; 36];
    g.bench_function("rhs jacobian (dual numbers)", |b| {
        b.iter(|| w.rhs_jacobian(FREE, black_box(&x6), &mut jac))
    });
    g.sample_size(10);
    g.bench_function("stride rtol=atol=1e-10", |b| {
        b.iter(|| stride(&w, black_box(&gait), &opts).unwrap())
    });
    g.finish();
}

criterion_group!(benches, simplest, mcgeer_kneed);
criterion_main!(benches);
