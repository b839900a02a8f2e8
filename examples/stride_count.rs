//! A fixed number of strides of the 3-D walker (McGeer's leg, run from its
//! description as in `benches/stride.rs`), plain or with the Jacobian, for
//! instruction counts:
//! `valgrind --tool=callgrind target/release/examples/stride_count jac 20`
//! (`plain`, `jac`; `rhs` and `rhsjac` time the vector field and its
//! Jacobian alone; `time` prints the wall times and their ratio). A third
//! argument `compass` or `kneed` strides the planar walkers of the benchmark
//! instead (plain, jac, time), or any preset of `benches/common/planar_presets.rs`
//! (`compass`, `round_feet`, `mcgeer_kneed`, `mcgeer_released`,
//! `mcgeer_locked`, `garcia_physical`); with `--described` (anywhere) its
//! `DescribedWalker` (every angle in its state) instead of its `Walker2D`
//! (the same walker in Walker2D's coordinates).
//! Instructions per stride:
//! `valgrind --tool=callgrind --toggle-collect='*strides_counted*' \
//! target/release/examples/stride_count jac 20 mcgeer_kneed --described`,
//! the total `Ir` over 20 (`benches/stride_instructions.sh` runs every preset).
use _core::hybrid::{HybridModel, StrideOptions, stride};
use _core::models::described3d::{DescribedWalker3D, walker3d};
use _core::models::walker3d::{Walker3DParams, mcgeer_gait};

#[path = "../benches/common/planar_presets.rs"]
mod planar_presets;

/// `count` strides from `start` (its own function, for callgrind's
/// `--toggle-collect`): the right-hand-side evaluations and a checksum.
#[inline(never)]
fn strides_counted(
    model: &dyn HybridModel,
    start: &[f64],
    opts: &StrideOptions,
    count: usize,
) -> (usize, f64) {
    let mut nfev = 0;
    let mut acc = 0.0;
    for _ in 0..count {
        let o = stride(model, std::hint::black_box(start), opts).unwrap();
        nfev += o.rhs_evaluations;
        acc += o.state[0];
    }
    (nfev, acc)
}

fn main() {
    let all: Vec<String> = std::env::args().collect();
    let described = all.iter().any(|a| a == "--described");
    let args: Vec<String> = all.into_iter().filter(|a| a != "--described").collect();
    let jacobian = args.get(1).map(|s| s == "jac").unwrap_or(false);
    let count: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let w = DescribedWalker3D::new(walker3d(&Walker3DParams::mcgeer()).unwrap()).unwrap();
    let gait = mcgeer_gait();
    let (model, start): (Box<dyn HybridModel>, Vec<f64>) = match args.get(3).map(|s| s.as_str()) {
        Some(name) => {
            let name = if name == "kneed" {
                "mcgeer_kneed"
            } else {
                name
            };
            let p = planar_presets::preset_named(name)
                .unwrap_or_else(|| panic!("no planar preset named {name:?}"));
            if described {
                (Box::new(p.described), p.described_gait)
            } else {
                (Box::new(p.planar), p.planar_gait)
            }
        }
        None => (Box::new(w.clone()), gait.to_vec()),
    };
    let x10 = [
        gait[0], gait[1], gait[2], gait[3], gait[4], gait[5], gait[6], gait[7], 0.0, 0.0,
    ];
    // the vector field alone, or its Jacobian, `count` times
    if let Some(what @ ("rhs" | "rhsjac")) = args.get(1).map(|s| s.as_str()) {
        let mut out = [0.0; 100];
        let mut acc = 0.0;
        for _ in 0..count {
            if what == "rhs" {
                w.rhs(0, std::hint::black_box(&x10), &mut out[..10]);
            } else {
                w.rhs_jacobian(0, std::hint::black_box(&x10), &mut out);
            }
            acc += out[5];
        }
        println!("{count} x {what}: {acc}");
        return;
    }
    // wall time: rounds alternating plain strides and strides with the
    // Jacobian, the fastest round of each
    if args.get(1).map(|s| s == "time").unwrap_or(false) {
        let plain = StrideOptions::default();
        let jac = StrideOptions {
            jacobian: true,
            ..plain
        };
        let round = |o: &StrideOptions, n: usize| {
            let t = std::time::Instant::now();
            for _ in 0..n {
                std::hint::black_box(stride(&*model, std::hint::black_box(&start), o).unwrap());
            }
            t.elapsed().as_secs_f64() / n as f64
        };
        let (mut tp, mut tj) = (f64::INFINITY, f64::INFINITY);
        for _ in 0..count {
            tp = tp.min(round(&plain, 300));
            tj = tj.min(round(&jac, 50));
        }
        println!(
            "plain {:.1} us, with jacobian {:.1} us, ratio {:.2} (fastest of {count} rounds)",
            tp * 1e6,
            tj * 1e6,
            tj / tp
        );
        return;
    }
    let opts = StrideOptions {
        jacobian,
        ..StrideOptions::default()
    };
    let (nfev, acc) = strides_counted(&*model, &start, &opts, count);
    println!("{count} strides (jacobian: {jacobian}): {nfev} rhs evaluations, {acc}");
}
