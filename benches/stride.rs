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

/// A plain stride and one with its Jacobian, from `gait`, in group `g`
/// (10 samples each: a stride is tens of microseconds to a millisecond).
fn stride_pair(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    model: &dyn HybridModel,
    gait: &[f64],
) {
    let opts = StrideOptions::default();
    let jac = StrideOptions {
        jacobian: true,
        ..opts
    };
    g.sample_size(10);
    g.bench_function("stride rtol=atol=1e-10", |b| {
        b.iter(|| stride(model, black_box(gait), &opts).unwrap())
    });
    g.bench_function("stride with jacobian", |b| {
        b.iter(|| stride(model, black_box(gait), &jac).unwrap())
    });
}

fn compass(c: &mut Criterion) {
    // Walker2D.compass_goswami(): Goswami et al.'s compass gait at 3 degrees
    let deg = std::f64::consts::PI / 180.0;
    let w = PlanarWalker::new(PlanarParams::compass_goswami(3.0 * deg)).unwrap();
    let gait = [
        0.21867 + 3.0 * deg,
        -0.32339 + 3.0 * deg,
        -1.09238,
        -0.37737,
    ];
    let mut g = c.benchmark_group("compass");
    g.sample_size(20);
    let mut dx = [0.0; 4];
    g.bench_function("rhs (closed form)", |b| {
        b.iter(|| w.rhs(FREE, black_box(&gait), &mut dx))
    });
    stride_pair(&mut g, &w, &gait);
    g.finish();
}

fn mcgeer_kneed(c: &mut Criterion) {
    let w = PlanarWalker::new(PlanarParams::mcgeer_kneed(0.04)).unwrap();
    let gait = [0.311762341, -0.411679133, -0.367128844, -0.174536353];
    let x6 = [0.21, -0.15, -0.32, -0.35, 0.6, -0.1];
    let mut g = c.benchmark_group("mcgeer_kneed");
    g.sample_size(20);
    let mut dx = [0.0; 6];
    g.bench_function("rhs (knee free, closed form)", |b| {
        b.iter(|| w.rhs(FREE, black_box(&x6), &mut dx))
    });
    let mut jac = [0.0; 36];
    g.bench_function("rhs jacobian (dual numbers)", |b| {
        b.iter(|| w.rhs_jacobian(FREE, black_box(&x6), &mut jac))
    });
    stride_pair(&mut g, &w, &gait);
    g.finish();
}

fn mcgeer_3d(c: &mut Criterion) {
    use _core::models::walker3d::{Leg3D, Walker3D, Walker3DParams};
    // Walker3D.mcgeer(): the thesis's fig. 5.10 leg (inertia from its d and
    // alpha parameters, as the Python preset computes it), h = 0.15, R = 0.3
    let inertia = [
        [
            0.1068592215389816,
            -0.0008415325749335197,
            0.005270165370754768,
        ],
        [
            -0.0008415325749335197,
            0.10450404546615612,
            0.016027988527007965,
        ],
        [
            0.005270165370754768,
            0.016027988527007965,
            0.0062663867261956024,
        ],
    ];
    let w = Walker3D::new(Walker3DParams {
        slope: 0.032,
        gravity: 1.0,
        leg: Leg3D {
            mass: 1.0,
            length: 1.0,
            com: 0.38,
            com_forward: -0.004,
            com_outward: 0.015,
            inertia,
        },
        hip_mass: 0.0,
        hip_spacing: 0.15,
        foot_radius: 0.3,
        hip_stiffness: 0.0,
        hip_damping: 0.0,
        steering_damping: 0.0,
    })
    .unwrap();
    let gait = [
        -0.413891662621,
        0.022890464647,
        0.287940212706,
        -0.270127802557,
        0.032367166639,
        0.060149256811,
        -0.359624542101,
        -0.252062341412,
    ];
    let x10 = [
        gait[0], gait[1], gait[2], gait[3], gait[4], gait[5], gait[6], gait[7], 0.0, 0.0,
    ];
    let mut g = c.benchmark_group("mcgeer_3d");
    g.sample_size(20);
    let mut dx = [0.0; 10];
    g.bench_function("rhs (rolling disk, banked form)", |b| {
        b.iter(|| w.rhs(0, black_box(&x10), &mut dx))
    });
    let mut j = [0.0; 100];
    g.bench_function("rhs jacobian (dual numbers)", |b| {
        b.iter(|| w.rhs_jacobian(0, black_box(&x10), &mut j))
    });
    stride_pair(&mut g, &w, &gait);
    g.finish();
}

criterion_group!(benches, simplest, compass, mcgeer_kneed, mcgeer_3d);
criterion_main!(benches);
