//! Stride-map throughput: `cargo bench --features bench --bench stride`.
//! Each walker's group times the plain stride and the stride with its
//! Jacobian side by side, and prints their ratio (`ratio`). The
//! `described/<preset>` groups time each planar preset as `Walker2D`
//! and as the `DescribedWalker` of its description side by side, and print
//! the described walker's time over the planar one's (`versus`).
use criterion::{Criterion, criterion_group, criterion_main};
use std::hint::black_box;

use _core::hybrid::HybridModel;
use _core::hybrid::{StrideOptions, stride, strides};
use _core::models::planar::PlanarParams;
use _core::models::simplest::Simplest;
use _core::models::walker2d::{FREE, Walker2D};

#[path = "common/planar_presets.rs"]
mod planar_presets;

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
/// (10 samples each: a stride is tens of microseconds to a millisecond),
/// and their ratio printed (see [`ratio`]) when the group is selected.
fn stride_pair(
    g: &mut criterion::BenchmarkGroup<'_, criterion::measurement::WallTime>,
    name: &str,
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
    if selected(name) {
        ratio(name, model, gait);
    }
}

/// Whether the command line's filters (`cargo bench ... -- <filter>`) may
/// select group `name`: no filter, or one that is part of the name.
fn selected(name: &str) -> bool {
    let filters: Vec<String> = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with('-'))
        .collect();
    filters.is_empty() || filters.iter().any(|f| name.contains(f.as_str()))
}

/// The cost of the stride with its Jacobian over the plain stride, printed:
/// rounds of `count` strides of each, alternating (the machine's load moves
/// both alike), the fastest round of each.
fn ratio(name: &str, model: &dyn HybridModel, gait: &[f64]) {
    use std::time::Instant;
    let opts = StrideOptions::default();
    let jac = StrideOptions {
        jacobian: true,
        ..opts
    };
    let time = |o: &StrideOptions, count: usize| {
        let t = Instant::now();
        for _ in 0..count {
            black_box(stride(model, black_box(gait), o).unwrap());
        }
        t.elapsed().as_secs_f64() / count as f64
    };
    // about 20 ms a round
    let count = ((0.02 / time(&opts, 20)) as usize).clamp(10, 10_000);
    let (mut plain, mut with) = (f64::INFINITY, f64::INFINITY);
    for _ in 0..7 {
        plain = plain.min(time(&opts, count));
        with = with.min(time(&jac, count.div_ceil(6)));
    }
    println!(
        "{name}: stride {:.1} us, with jacobian {:.1} us: ratio {:.2} (fastest of 7 rounds)",
        plain * 1e6,
        with * 1e6,
        with / plain
    );
}

fn compass(c: &mut Criterion) {
    // Walker2D.compass_goswami(): Goswami et al.'s compass gait at 3 degrees
    let deg = std::f64::consts::PI / 180.0;
    let w = Walker2D::new(PlanarParams::compass_goswami(3.0 * deg)).unwrap();
    let gait = [
        0.21867 + 3.0 * deg,
        -0.32339 + 3.0 * deg,
        -1.09238,
        -0.37737,
    ];
    const NAME: &str = "compass";
    let mut g = c.benchmark_group(NAME);
    g.sample_size(20);
    let mut dx = [0.0; 4];
    g.bench_function("rhs (closed form)", |b| {
        b.iter(|| w.rhs(FREE, black_box(&gait), &mut dx))
    });
    stride_pair(&mut g, NAME, &w, &gait);
    g.finish();
}

fn mcgeer_kneed(c: &mut Criterion) {
    let w = Walker2D::new(PlanarParams::mcgeer_kneed(0.04)).unwrap();
    let gait = [0.311762341, -0.411679133, -0.367128844, -0.174536353];
    let x6 = [0.21, -0.15, -0.32, -0.35, 0.6, -0.1];
    const NAME: &str = "mcgeer_kneed";
    let mut g = c.benchmark_group(NAME);
    g.sample_size(20);
    let mut dx = [0.0; 6];
    g.bench_function("rhs (knee free, closed form)", |b| {
        b.iter(|| w.rhs(FREE, black_box(&x6), &mut dx))
    });
    let mut jac = [0.0; 36];
    g.bench_function("rhs jacobian (dual numbers)", |b| {
        b.iter(|| w.rhs_jacobian(FREE, black_box(&x6), &mut jac))
    });
    stride_pair(&mut g, NAME, &w, &gait);
    g.finish();
}

fn mcgeer_3d(c: &mut Criterion) {
    use _core::models::described3d::{DescribedWalker3D, walker3d};
    use _core::models::walker3d::{Walker3DParams, mcgeer_gait};
    // Walker3D.mcgeer(): the thesis's fig. 5.10 leg, h = 0.15, R = 0.3, run
    // from its description (as Python runs it)
    let w = DescribedWalker3D::new(walker3d(&Walker3DParams::mcgeer()).unwrap()).unwrap();
    let gait = mcgeer_gait();
    let x10 = [
        gait[0], gait[1], gait[2], gait[3], gait[4], gait[5], gait[6], gait[7], 0.0, 0.0,
    ];
    const NAME: &str = "mcgeer_3d";
    let mut g = c.benchmark_group(NAME);
    g.sample_size(20);
    let mut dx = [0.0; 10];
    g.bench_function("rhs (rolling disk, banked form)", |b| {
        b.iter(|| w.rhs(0, black_box(&x10), &mut dx))
    });
    let mut j = [0.0; 100];
    g.bench_function("rhs jacobian (dual numbers)", |b| {
        b.iter(|| w.rhs_jacobian(0, black_box(&x10), &mut j))
    });
    stride_pair(&mut g, NAME, &w, &gait);
    g.finish();
}

/// The fastest of 7 rounds of `count` calls of `f`, per call.
fn fastest_call(count: usize, f: &mut dyn FnMut()) -> f64 {
    use std::time::Instant;
    let mut best = f64::INFINITY;
    for _ in 0..7 {
        let t = Instant::now();
        for _ in 0..count {
            f();
        }
        best = best.min(t.elapsed().as_secs_f64() / count as f64);
    }
    best
}

/// The kneed 3-D walker (`described3d::kneed_walker3d`, four bodies) on the
/// banked tree, per right-hand side in its two kinds of mode (both knees
/// held: the knees welded, two bodies and four coordinates; the swing knee
/// free: three bodies, five coordinates), against McGeer's two-legged walker
/// on the banked form, at McGeer's gait with straight knees; the ratios
/// printed (the fastest of rounds of each, alternating).
fn kneed_3d(c: &mut Criterion) {
    use _core::models::described3d::{
        DescribedWalker3D, KneedWalker3DParams, kneed_walker3d, walker3d,
    };
    use _core::models::walker3d::{Walker3DParams, mcgeer_gait};
    let legs = DescribedWalker3D::new(walker3d(&Walker3DParams::mcgeer()).unwrap()).unwrap();
    let kneed =
        DescribedWalker3D::new(kneed_walker3d(&KneedWalker3DParams::mcgeer()).unwrap()).unwrap();
    let g = mcgeer_gait();
    let x10 = [g[0], g[1], g[2], g[3], g[4], g[5], g[6], g[7], 0.0, 0.0];
    let x14 = [
        g[0], g[1], g[2], g[2], g[3], g[3], g[4], g[5], g[6], g[6], g[7], g[7], 0.0, 0.0,
    ];
    let held = kneed.mode_index("knee_locked").unwrap();
    let free = kneed.mode_index("knee_free").unwrap();
    const NAME: &str = "kneed_3d";
    let mut group = c.benchmark_group(NAME);
    group.sample_size(20);
    let (mut d10, mut d14) = ([0.0; 10], [0.0; 14]);
    group.bench_function("rhs two legs (banked form)", |b| {
        b.iter(|| legs.rhs(0, black_box(&x10), &mut d10))
    });
    group.bench_function("rhs kneed, knees held (banked tree)", |b| {
        b.iter(|| kneed.rhs(held, black_box(&x14), &mut d14))
    });
    group.bench_function("rhs kneed, swing knee free (banked tree)", |b| {
        b.iter(|| kneed.rhs(free, black_box(&x14), &mut d14))
    });
    group.finish();
    if selected(NAME) {
        let count = 20_000;
        let (mut a, mut h, mut f) = (f64::INFINITY, f64::INFINITY, f64::INFINITY);
        for _ in 0..3 {
            a = a.min(fastest_call(count, &mut || {
                legs.rhs(0, black_box(&x10), &mut d10)
            }));
            h = h.min(fastest_call(count, &mut || {
                kneed.rhs(held, black_box(&x14), &mut d14)
            }));
            f = f.min(fastest_call(count, &mut || {
                kneed.rhs(free, black_box(&x14), &mut d14)
            }));
        }
        println!(
            "kneed_3d: rhs banked form {:.0} ns; kneed, knees held {:.0} ns (ratio {:.2}); \
             swing knee free {:.0} ns (ratio {:.2})",
            a * 1e9,
            h * 1e9,
            h / a,
            f * 1e9,
            f / a
        );
    }
}

/// The fastest of 7 rounds of `count` strides of `model` from `gait`, per stride.
fn fastest(model: &dyn HybridModel, gait: &[f64], opts: &StrideOptions, count: usize) -> f64 {
    use std::time::Instant;
    let mut best = f64::INFINITY;
    for _ in 0..7 {
        let t = Instant::now();
        for _ in 0..count {
            black_box(stride(model, black_box(gait), opts).unwrap());
        }
        best = best.min(t.elapsed().as_secs_f64() / count as f64);
    }
    best
}

/// The described walker's stride time over Walker2D's, plain and with
/// the Jacobian, printed: rounds of each alternating (the machine's load
/// moves both alike), the fastest round of each.
fn versus(p: &planar_presets::Preset) {
    let plain = StrideOptions::default();
    let jac = StrideOptions {
        jacobian: true,
        ..plain
    };
    let mut line = format!("described/{}:", p.name);
    for (what, o) in [("stride", &plain), ("jacobian stride", &jac)] {
        let first = fastest(&p.planar, &p.planar_gait, o, 5);
        // about 10 ms a round
        let count = ((0.01 / first) as usize).clamp(5, 5_000);
        let (mut a, mut b) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..3 {
            a = a.min(fastest(&p.planar, &p.planar_gait, o, count));
            b = b.min(fastest(&p.described, &p.described_gait, o, count));
        }
        line += &format!(
            " {what} planar {:.1} us, described {:.1} us, ratio {:.2};",
            a * 1e6,
            b * 1e6,
            b / a
        );
    }
    println!("{line}");
}

/// Each planar preset through Walker2D and through DescribedWalker,
/// plain strides and strides with the Jacobian (10 samples, short
/// measurement: 24 timings), then the ratios (see [`versus`]).
fn described(c: &mut Criterion) {
    let plain = StrideOptions::default();
    let jac = StrideOptions {
        jacobian: true,
        ..plain
    };
    for p in planar_presets::presets() {
        let name = format!("described/{}", p.name);
        let mut g = c.benchmark_group(&name);
        g.sample_size(10)
            .warm_up_time(std::time::Duration::from_millis(500))
            .measurement_time(std::time::Duration::from_secs(2));
        for (what, o) in [("stride", &plain), ("jacobian stride", &jac)] {
            g.bench_function(format!("{what} planar"), |b| {
                b.iter(|| stride(&p.planar, black_box(&p.planar_gait), o).unwrap())
            });
            g.bench_function(format!("{what} described"), |b| {
                b.iter(|| stride(&p.described, black_box(&p.described_gait), o).unwrap())
            });
        }
        g.finish();
        if selected(&name) {
            versus(&p);
        }
    }
}

criterion_group!(
    benches,
    simplest,
    compass,
    mcgeer_kneed,
    mcgeer_3d,
    kneed_3d,
    described
);
criterion_main!(benches);
