//! A fixed number of strides of the 3-D walker (McGeer's leg, as in
//! `benches/stride.rs`), plain or with the Jacobian, for instruction counts:
//! `valgrind --tool=callgrind target/release/examples/stride_count jac 20`
//! (`plain`, `jac`; `rhs` and `rhsjac` time the vector field and its
//! Jacobian alone; `time` prints the wall times and their ratio). A third
//! argument `compass` or `kneed` strides the planar walkers of the benchmark
//! instead (plain, jac, time).
use _core::hybrid::{HybridModel, StrideOptions, stride};
use _core::models::planar::{PlanarParams, PlanarWalker};
use _core::models::walker3d::{MCGEER_GAIT, Walker3D, Walker3DParams};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let jacobian = args.get(1).map(|s| s == "jac").unwrap_or(false);
    let count: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let w = Walker3D::new(Walker3DParams::mcgeer()).unwrap();
    let gait = MCGEER_GAIT;
    let deg = std::f64::consts::PI / 180.0;
    let (model, start): (Box<dyn HybridModel>, Vec<f64>) = match args.get(3).map(|s| s.as_str()) {
        Some("compass") => (
            Box::new(PlanarWalker::new(PlanarParams::compass_goswami(3.0 * deg)).unwrap()),
            vec![
                0.21867 + 3.0 * deg,
                -0.32339 + 3.0 * deg,
                -1.09238,
                -0.37737,
            ],
        ),
        Some("kneed") => (
            Box::new(PlanarWalker::new(PlanarParams::mcgeer_kneed(0.04)).unwrap()),
            vec![0.311762341, -0.411679133, -0.367128844, -0.174536353],
        ),
        _ => (Box::new(w.clone()), gait.to_vec()),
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
    let mut nfev = 0;
    let mut acc = 0.0;
    for _ in 0..count {
        let o = stride(&*model, std::hint::black_box(&start), &opts).unwrap();
        nfev += o.rhs_evaluations;
        acc += o.state[0];
    }
    println!("{count} strides (jacobian: {jacobian}): {nfev} rhs evaluations, {acc}");
}
