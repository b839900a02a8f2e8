//! The 3-D walker's vector field, its Jacobian or whole strides, run from
//! its description (`DescribedWalker3D`) on the banked form or by the
//! recursive passes, for instruction counts and timings side by side:
//! `valgrind --tool=callgrind target/release/examples/described3d_count rhs 20000 described3d`
//! (first argument `rhs`, `rhsjac`, `plain` or `jac` strides; then the count;
//! then `described3d`, the banked form, `recursive`, or `kneed3d`: the
//! kneed 3-D walker of `KneedWalker3DParams::mcgeer()`, its right-hand side
//! in its initial mode (both knees held: four coordinates on the banked
//! tree), or `kneed3d_free` in its mode with the swing knee free (five), at
//! McGeer's gait with straight knees; its strides from there).
//! `describe` prints the kneed walker's description (JSON).
use _core::hybrid::{HybridModel, StrideOptions, stride};
use _core::models::described3d::{
    DescribedWalker3D, KneedWalker3DParams, kneed_walker3d, walker3d,
};
use _core::models::walker3d::{Walker3DParams, mcgeer_gait};

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let what = args.get(1).map(|s| s.as_str()).unwrap_or("rhs");
    let count: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(10);
    let d = walker3d(&Walker3DParams::mcgeer()).expect("its description");
    let banked = DescribedWalker3D::new(d.clone()).expect("the described walker");
    let recursive = DescribedWalker3D::recursive(d).expect("the described walker");
    let kneed_description =
        kneed_walker3d(&KneedWalker3DParams::mcgeer()).expect("the kneed description");
    if what == "describe" {
        println!("{}", kneed_description.to_json());
        return;
    }
    let kneed = DescribedWalker3D::new(kneed_description).expect("the kneed walker");
    let model: &dyn HybridModel = match args.get(3).map(|s| s.as_str()) {
        Some("recursive") => &recursive,
        Some("kneed3d" | "kneed3d_free") => &kneed,
        _ => &banked,
    };
    let mode = match args.get(3).map(|s| s.as_str()) {
        Some("kneed3d_free") => kneed.mode_index("knee_free").expect("its free-knee mode"),
        _ => 0,
    };
    let gait = mcgeer_gait();
    let mut x10 = [0.0; 14];
    if model.dim() == 14 {
        // each segment's pitch its leg's
        let g = &gait;
        x10 = [
            g[0], g[1], g[2], g[2], g[3], g[3], g[4], g[5], g[6], g[6], g[7], g[7], 0.0, 0.0,
        ];
    } else {
        x10[..8].copy_from_slice(&gait);
    }
    let n = model.dim();
    // a stride's start: McGeer's gait, for the kneed walker lifted from the
    // two-legged walker's section state (knees straight)
    let start: Vec<f64> = if model.dim() == 14 {
        let mut z = [0.0; 7];
        banked.project(&gait, &mut z);
        let mut x = vec![0.0; 12];
        kneed.lift(&z, &mut x);
        x
    } else {
        gait.to_vec()
    };
    let mut out = [0.0; 196];
    let mut acc = 0.0;
    let opts = StrideOptions {
        jacobian: what == "jac",
        ..StrideOptions::default()
    };
    for _ in 0..count {
        match what {
            "rhs" => model.rhs(mode, std::hint::black_box(&x10[..n]), &mut out[..n]),
            "rhsjac" => {
                model.rhs_jacobian(mode, std::hint::black_box(&x10[..n]), &mut out[..n * n])
            }
            _ => {
                let o = stride(model, std::hint::black_box(&start[..]), &opts).expect("a stride");
                out[5] = o.state[5];
            }
        }
        acc += out[5];
    }
    println!("{count} x {what}: {acc}");
}
