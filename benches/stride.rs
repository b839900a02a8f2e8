//! Stride-map throughput: `cargo bench --bench stride`.
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use _core::hybrid::{StrideOptions, stride, strides};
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

criterion_group!(benches, simplest);
criterion_main!(benches);
