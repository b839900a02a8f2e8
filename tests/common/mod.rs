//! Helpers shared by the cargo integration tests.
#![allow(dead_code)]

use _core::models::planar::{PlanarParams, Segment};

/// Check the first `nin` columns of the n x n Jacobian `jac` of `f` at `x`
/// against central differences (step 1e-6) to `tol`.
pub fn fd_check(f: impl Fn(&[f64], &mut [f64]), jac: &[f64], x: &[f64], nin: usize, tol: f64) {
    let n = x.len();
    let h = 1e-6;
    for j in 0..nin {
        let mut xp = x.to_vec();
        let mut xm = x.to_vec();
        xp[j] += h;
        xm[j] -= h;
        let mut fp = vec![0.0; n];
        let mut fm = vec![0.0; n];
        f(&xp, &mut fp);
        f(&xm, &mut fm);
        for i in 0..n {
            let d = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (d - jac[i * n + j]).abs() < tol,
                "J[{i},{j}] = {} vs fd {d}",
                jac[i * n + j]
            );
        }
    }
}

/// |a - b| <= tol * max(1, |a|), with a message naming the quantity.
pub fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * 1f64.max(a.abs()),
        "{what}: {a} vs {b}"
    );
}

/// Straight-legged planar walkers, each with a state near its gait (independent
/// section coordinates: stance angle, both rates; just after heelstrike).
pub fn straight_walkers() -> Vec<(&'static str, PlanarParams, [f64; 3])> {
    let deg = std::f64::consts::PI / 180.0;
    let goswami = PlanarParams::compass_goswami(3.0 * deg);
    let round = PlanarParams {
        slope: 0.03,
        gravity: 9.81,
        hip_mass: 2.0,
        thigh: Segment {
            mass: 1.0,
            gyration: 0.25,
            length: 1.0,
            com: 0.6,
            com_offset: 0.01,
        },
        shank: None,
        foot_radius: 0.3,
        foot_offset: 0.02,
        hip_stiffness: 0.8,
        hip_damping: 0.05,
        ..PlanarParams::compass_goswami(0.03)
    };
    let massless_hip = PlanarParams {
        hip_mass: 0.0,
        thigh: Segment {
            mass: 1.0,
            gyration: 0.2,
            length: 1.0,
            com: 0.5,
            com_offset: 0.0,
        },
        foot_radius: 0.1,
        ..PlanarParams::compass_goswami(0.02)
    };
    vec![
        (
            "compass_goswami",
            goswami,
            [0.21867 + 3.0 * deg, -1.09238, -0.37737],
        ),
        (
            "round feet, offset, spring, damper",
            round,
            [0.286598, -1.163443, -0.852343],
        ),
        ("hip mass 0", massless_hip, [0.154177, -1.109720, -0.870088]),
    ]
}

/// Worst absolute difference, printed for the report.
pub fn worst(a: &[f64], b: &[f64]) -> f64 {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

pub fn check(what: &str, a: &[f64], b: &[f64], tol: f64) {
    let d = worst(a, b);
    println!("{what}: worst difference {d:.3e}");
    assert!(
        d <= tol,
        "{what}: {a:?} vs {b:?} (difference {d:e} > {tol:e})"
    );
}

/// Every exact Jacobian of a hybrid model's `mode` at internal state `x`
/// against central differences (step 1e-6) to `tol`: the vector field's,
/// the reset of guard `impact`, every guard's gradient, and the lift's at
/// the projected state.
pub fn fd_hybrid(
    name: &str,
    m: &dyn _core::hybrid::HybridModel,
    mode: usize,
    impact: usize,
    x: &[f64],
    tol: f64,
) {
    let (n, ns, k) = (m.dim(), m.state_dim(), m.section_dim());
    assert_eq!(x.len(), n);
    let mut j = vec![0.0; n * n];
    m.rhs_jacobian(mode, x, &mut j);
    fd_check(|a, o| m.rhs(mode, a, o), &j, x, n, tol);
    m.reset_jacobian(mode, impact, x, &mut j);
    fd_check(|a, o| m.reset(mode, impact, a, o), &j, x, n, tol);
    for id in 0..m.guards(mode).len() {
        let mut g = vec![0.0; n];
        m.guard_gradient(mode, id, x, &mut g);
        for c in 0..n {
            let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
            xp[c] += 1e-6;
            xm[c] -= 1e-6;
            let d = (m.guard(mode, id, &xp) - m.guard(mode, id, &xm)) / 2e-6;
            assert!(
                (d - g[c]).abs() < tol,
                "{name}: guard {id} d/dx{c}: {} vs {d}",
                g[c]
            );
        }
    }
    let mut z = vec![0.0; k];
    m.project(&x[..ns], &mut z);
    let mut jl = vec![0.0; ns * k];
    m.lift_jacobian(&z, &mut jl);
    for c in 0..k {
        let (mut zp, mut zm) = (z.clone(), z.clone());
        zp[c] += 1e-6;
        zm[c] -= 1e-6;
        let (mut a, mut b) = (vec![0.0; ns], vec![0.0; ns]);
        m.lift(&zp, &mut a);
        m.lift(&zm, &mut b);
        for i in 0..ns {
            let d = (a[i] - b[i]) / 2e-6;
            assert!((d - jl[i * k + c]).abs() < tol, "{name}: lift J[{i},{c}]");
        }
    }
}

/// McGeer's 3-D walker and three variants: hip spacing 0 with the centre of
/// mass offset outward and a hip mass; a hip spring and damper with
/// steering damping; and those with the legs crossed (negative spacing).
pub fn walker3d_variants() -> [_core::models::walker3d::Walker3DParams; 4] {
    let m = _core::models::walker3d::Walker3DParams::mcgeer();
    let mut flat = m.clone();
    flat.hip_spacing = 0.0;
    flat.leg.com_outward = 0.03;
    flat.hip_mass = 0.5;
    let mut sprung = m.clone();
    sprung.hip_stiffness = 0.3;
    sprung.hip_damping = 0.05;
    sprung.steering_damping = 0.1;
    sprung.hip_mass = 0.2;
    let mut crossed = sprung.clone();
    crossed.hip_spacing = -0.1;
    crossed.leg.com_outward = -0.02;
    [m, flat, sprung, crossed]
}

/// Write reference lines (`tag v0 v1 ...`, full precision) to `file`.
pub fn write_reference(file: &str, lines: &[(String, Vec<f64>)]) {
    let text: String = lines
        .iter()
        .map(|(tag, v)| {
            let vals: Vec<String> = v.iter().map(|x| format!("{x:e}")).collect();
            format!("{tag} {}\n", vals.join(" "))
        })
        .collect();
    std::fs::write(file, text).unwrap();
}
