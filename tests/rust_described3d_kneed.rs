//! The kneed 3-D walker (`described3d::kneed_walker3d`): four bodies, held
//! knees in 3-D modes, the kneestrike lock, heelstrike holding both knees.
//! With both knees held in every mode it is the straight-legged 3-D walker
//! (`described3d::walker3d`) with the two segments combined into one leg;
//! physics checks (energy in swing, angular momentum through heelstrike and
//! kneestrike) and the exact Jacobians against central differences, at a
//! generic state and at a symmetric one.
mod common;
use common::{check, fd_check};

use _core::description::{Description, PointSpec};
use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::described3d::{
    DescribedWalker3D, KneedWalker3DParams, kneed_walker3d, walker3d,
};
use _core::models::walker3d::{Leg3D, Walker3DParams, mcgeer_gait};

/// A thigh and a shank that together are about McGeer's 3-D leg (mass 1,
/// length 1, centre of mass 0.38 below the hip), with offsets and a full
/// inertia; a hip spring and damper, a hip mass, steering damping.
fn params() -> KneedWalker3DParams {
    KneedWalker3DParams {
        slope: 0.032,
        gravity: 1.0,
        thigh: Leg3D {
            mass: 0.6,
            length: 0.45,
            com: 0.2,
            com_forward: -0.004,
            com_outward: 0.015,
            inertia: [
                [0.03, 0.001, 0.002],
                [0.001, 0.029, 0.004],
                [0.002, 0.004, 0.003],
            ],
        },
        shank: Leg3D {
            mass: 0.4,
            length: 0.55,
            com: 0.2,
            com_forward: -0.003,
            com_outward: 0.012,
            inertia: [
                [0.02, -0.001, 0.001],
                [-0.001, 0.021, 0.003],
                [0.001, 0.003, 0.002],
            ],
        },
        hip_mass: 0.2,
        hip_spacing: 0.15,
        foot_radius: 0.3,
        foot_offset: 0.0,
        knee_stop: 0.0,
        hip_stiffness: 0.1,
        hip_damping: 0.02,
        steering_damping: 0.05,
        lock_knees: true,
    }
}

/// The straight leg of the two segments (knee straight): mass, centre of
/// mass and the inertia about it (parallel axes) in the right leg's frame.
fn combined(p: &KneedWalker3DParams) -> Walker3DParams {
    let (t, s) = (&p.thigh, &p.shank);
    let m = t.mass + s.mass;
    // centres in the right leg's frame, from the hip (x forward, y left, z up)
    let ct = [t.com_forward, -t.com_outward, -t.com];
    let cs = [s.com_forward, -s.com_outward, -(t.length + s.com)];
    let c: [f64; 3] = std::array::from_fn(|k| (t.mass * ct[k] + s.mass * cs[k]) / m);
    let mut inertia = [[0.0; 3]; 3];
    for (seg, at) in [(t, ct), (s, cs)] {
        let d: [f64; 3] = std::array::from_fn(|k| at[k] - c[k]);
        let dd = d[0] * d[0] + d[1] * d[1] + d[2] * d[2];
        for r in 0..3 {
            for q in 0..3 {
                let e = if r == q { 1.0 } else { 0.0 };
                inertia[r][q] += seg.inertia[r][q] + seg.mass * (dd * e - d[r] * d[q]);
            }
        }
    }
    Walker3DParams {
        slope: p.slope,
        gravity: p.gravity,
        leg: Leg3D {
            mass: m,
            length: t.length + s.length,
            com: -c[2],
            com_forward: c[0],
            com_outward: -c[1],
            inertia,
        },
        hip_mass: p.hip_mass,
        hip_spacing: p.hip_spacing,
        foot_radius: p.foot_radius,
        hip_stiffness: p.hip_stiffness,
        hip_damping: p.hip_damping,
        steering_damping: p.steering_damping,
    }
}

/// The kneed state (14) of a straight-legged one (10): each segment's
/// pitch its leg's (knee_stop 0).
fn kneed_state(x: &[f64]) -> Vec<f64> {
    let mut k = vec![0.0; 14];
    k[..2].copy_from_slice(&x[..2]);
    k[2] = x[2];
    k[3] = x[2];
    k[4] = x[3];
    k[5] = x[3];
    k[6..8].copy_from_slice(&x[4..6]);
    k[8] = x[6];
    k[9] = x[6];
    k[10] = x[7];
    k[11] = x[7];
    k[12..14].copy_from_slice(&x[8..10]);
    k
}

/// The kneed entries that are the straight walker's (0..10).
const AS_STRAIGHT: [usize; 10] = [0, 1, 2, 4, 6, 7, 8, 10, 12, 13];

fn states() -> Vec<[f64; 10]> {
    let mut g = [0.0; 10];
    g[..8].copy_from_slice(&mcgeer_gait());
    vec![
        [0.05, 0.04, -0.2, 0.22, 0.1, -0.2, -0.9, -0.5, 0.1, -0.02],
        [-0.3, -0.07, 0.25, -0.1, 0.3, 0.1, -0.4, 0.6, -0.5, 0.3],
        g,
    ]
}

#[test]
fn knees_held_throughout_is_the_straight_legged_walker() {
    let p = params();
    let kneed = DescribedWalker3D::new(kneed_walker3d(&p).unwrap()).unwrap();
    assert!(
        !kneed.has_banked_form(),
        "four bodies: the recursive passes"
    );
    assert_eq!(
        (kneed.dim(), kneed.state_dim(), kneed.section_dim()),
        (14, 12, 7)
    );
    let sp = combined(&p);
    let d = walker3d(&sp).unwrap();
    for (path, straight) in [
        ("banked", DescribedWalker3D::new(d.clone()).unwrap()),
        ("recursive", DescribedWalker3D::recursive(d).unwrap()),
    ] {
        for x in states() {
            let xk = kneed_state(&x);
            let (mut a, mut b) = ([0.0; 10], [0.0; 14]);
            straight.rhs(0, &x, &mut a);
            kneed.rhs(0, &xk, &mut b);
            check(&format!("{path}: rhs"), &kneed_state(&a), &b, 1e-12);
            // guards: heelstrike, the hip's height, turned
            for id in 0..3 {
                let (ga, gb) = (straight.guard(0, id, &x), kneed.guard(0, id, &xk));
                assert!((ga - gb).abs() < 1e-13, "{path}: guard {id}: {ga} vs {gb}");
            }
            // heelstrike (both knees held through it)
            let (mut ra, mut rb) = ([0.0; 10], [0.0; 14]);
            straight.reset(0, 0, &x, &mut ra);
            kneed.reset(0, 0, &xk, &mut rb);
            check(
                &format!("{path}: heelstrike"),
                &kneed_state(&ra),
                &rb,
                1e-12,
            );
        }
        // whole strides and their Jacobians, from McGeer's gait lifted
        // tight tolerances: the kneed state's duplicate (held) entries count
        // in the error norm, so the step sizes differ a little
        let opts = StrideOptions {
            jacobian: true,
            rtol: 1e-13,
            atol: 1e-13,
            ..StrideOptions::default()
        };
        let mut z = [0.0; 7];
        straight.project(&mcgeer_gait(), &mut z);
        let mut x0 = [0.0; 8];
        straight.lift(&z, &mut x0);
        let mut lifted = vec![0.0; 12];
        kneed.lift(&z, &mut lifted);
        let mut full = [0.0; 10];
        full[..8].copy_from_slice(&x0);
        check(
            &format!("{path}: lift"),
            &lifted,
            &kneed_state(&full)[..12],
            1e-13,
        );
        let a = stride(&straight, &x0, &opts).unwrap();
        let b = stride(&kneed, &lifted, &opts).unwrap();
        assert_eq!(a.status, Status::Ok, "{path}: a step");
        assert_eq!(b.status, a.status, "{path}");
        assert_eq!(a.events.len(), b.events.len(), "{path}");
        let mut sa = [0.0; 10];
        sa[..8].copy_from_slice(&a.state);
        check(
            &format!("{path}: stride"),
            &b.state,
            &kneed_state(&sa)[..12],
            1e-12,
        );
        assert!((a.period - b.period).abs() < 1e-12, "{path}: period");
        // the Jacobians: a straight leg's pitch moves both its segments
        let (ja, jb) = (a.jacobian.unwrap(), b.jacobian.unwrap());
        let mut jk = vec![0.0; 64];
        for i in 0..8 {
            for c in 0..8 {
                let cols: &[usize] = match c {
                    2 => &[2, 3],
                    3 => &[4, 5],
                    6 => &[8, 9],
                    7 => &[10, 11],
                    _ => &[AS_STRAIGHT[c]],
                };
                jk[i * 8 + c] = cols.iter().map(|&k| jb[AS_STRAIGHT[i] * 12 + k]).sum();
            }
        }
        check(&format!("{path}: stride Jacobian"), &jk, &ja, 1e-10);
    }
}

/// The kneed walker with its knees free to lock (the stance knee held, the
/// swing knee free until kneestrike), a knee stop, no damping.
fn kneed_free() -> (KneedWalker3DParams, DescribedWalker3D) {
    let mut p = params();
    p.lock_knees = false;
    p.knee_stop = 0.05;
    p.foot_offset = 0.03;
    p.hip_damping = 0.0;
    p.steering_damping = 0.0;
    let mut d = kneed_walker3d(&p).unwrap();
    // a point on the hip axle at the swing thigh's joint
    d.points
        .push(PointSpec::new("swing_hip", "swing_thigh", [0.0; 3]));
    (p, DescribedWalker3D::new(d).unwrap())
}

/// A state of the kneed walker with the held stance knee at its angle (and
/// rate), the swing knee bent.
fn free_state(p: &KneedWalker3DParams) -> [f64; 14] {
    let mut x = [
        0.05, 0.04, -0.2, 0.0, 0.22, 0.5, 0.1, -0.2, -0.9, 0.0, -0.5, 1.3, 0.1, -0.02,
    ];
    x[3] = x[2] - p.knee_stop;
    x[9] = x[8];
    x
}

#[test]
fn energy_is_conserved_in_swing() {
    let (p, m) = kneed_free();
    let free = m.mode_index("knee_free").unwrap();
    let relocked = m.mode_index("knee_relocked").unwrap();
    let mut x = free_state(&p);
    for (mode, name) in [(free, "knee free"), (relocked, "both held")] {
        if mode == relocked {
            x[5] = x[4] + p.knee_stop;
            x[11] = x[10];
        }
        // dE/dt along the flow by central differences
        let mut f = [0.0; 14];
        m.rhs(mode, &x, &mut f);
        let h = 1e-5;
        let xp: Vec<f64> = x.iter().zip(&f).map(|(a, b)| a + h * b).collect();
        let xm: Vec<f64> = x.iter().zip(&f).map(|(a, b)| a - h * b).collect();
        let rate = (m.energy(mode, &xp) - m.energy(mode, &xm)) / (2.0 * h);
        let scale = m.kinetic_energy(mode, &x);
        // the kinetic energy itself changes along the flow (it trades with
        // the potential energy)
        let dk = (m.kinetic_energy(mode, &xp) - m.kinetic_energy(mode, &xm)) / (2.0 * h);
        println!("{name}: dE/dt {rate:.3e}, dK/dt {dk:.3e} (kinetic energy {scale:.3})");
        assert!(scale > 0.1 && dk.abs() > 1e-3, "{name}: dK/dt = {dk}");
        assert!(rate.abs() < 1e-8, "{name}: dE/dt = {rate}");
    }
}

/// `x` with the swing leg (its knee held at the stop) turned onto the
/// heelstrike surface of `mode`.
fn on_heelstrike(m: &DescribedWalker3D, mode: usize, stop: f64, mut x: [f64; 14]) -> [f64; 14] {
    x[4] = -x[2];
    for _ in 0..50 {
        x[5] = x[4] + stop;
        let g = m.guard(mode, 0, &x);
        let mut grad = [0.0; 14];
        m.guard_gradient(mode, 0, &x, &mut grad);
        x[4] -= g / (grad[4] + grad[5]);
    }
    x[5] = x[4] + stop;
    assert!(m.guard(mode, 0, &x).abs() < 1e-14, "on the surface");
    x
}

#[test]
fn heelstrike_conserves_angular_momentum_about_the_new_contact() {
    let (p, m) = kneed_free();
    let relocked = m.mode_index("knee_relocked").unwrap();
    let mut x = on_heelstrike(&m, relocked, p.knee_stop, free_state(&p));
    x[11] = x[10];
    let contact = m.contact_point(&x, "swing_foot").unwrap();
    let before = m.angular_momentum(&x, contact);
    let mut after = [0.0; 14];
    m.reset(relocked, 0, &x, &mut after);
    let new_contact = m.contact_point(&after, "stance_foot").unwrap();
    check(
        "contact point mirrored",
        &new_contact,
        &[contact[0], -contact[1], contact[2]],
        1e-13,
    );
    let h = m.angular_momentum(&after, new_contact);
    check("angular momentum", &[-h[0], h[1], -h[2]], &before, 1e-12);
    // both knees held through it: the new stance knee and the new swing knee
    // keep their angles and turn with their parents
    assert!((after[3] - after[2] + p.knee_stop).abs() < 1e-14);
    assert!((after[5] - after[4] - p.knee_stop).abs() < 1e-14);
    assert!((after[9] - after[8]).abs() < 1e-12, "stance knee rate");
    assert!((after[11] - after[10]).abs() < 1e-12, "swing knee rate");
    assert!(m.kinetic_energy(relocked, &after) < m.kinetic_energy(relocked, &x));
}

#[test]
fn kneestrike_conserves_angular_momenta() {
    let (p, m) = kneed_free();
    let free = m.mode_index("knee_free").unwrap();
    let mut x = free_state(&p);
    x[5] = x[4] + p.knee_stop; // at the stop, still turning into it
    let mut after = [0.0; 14];
    m.reset(free, 0, &x, &mut after);
    // the angles and the disk centre stay; the knee's relative rate stops
    for i in (0..6).chain(12..14) {
        assert_eq!(after[i], x[i], "entry {i}");
    }
    assert!((after[11] - after[10]).abs() < 1e-13, "the knee locked");
    assert!((x[11] - x[10]).abs() > 0.5, "it was turning");
    // the whole walker about the stance contact (every component)
    let c = m.contact_point(&x, "stance_foot").unwrap();
    check(
        "whole walker about the stance contact",
        &m.angular_momentum(&after, c),
        &m.angular_momentum(&x, c),
        1e-12,
    );
    // the swing leg about its hip, along the hip axle: the hip is free
    let (hip, axle_end) = (
        m.point(&x, "hip").unwrap(),
        m.point(&x, "swing_hip").unwrap(),
    );
    let axis: Vec<f64> = (0..3)
        .map(|k| (axle_end[k] - hip[k]) / (0.5 * p.hip_spacing))
        .collect();
    let along = |v: [f64; 3]| v[0] * axis[0] + v[1] * axis[1] + v[2] * axis[2];
    let swing_leg = ["swing_thigh", "swing_shank"];
    let (h0, h1) = (
        along(m.angular_momentum_of(&x, axle_end, &swing_leg).unwrap()),
        along(m.angular_momentum_of(&after, axle_end, &swing_leg).unwrap()),
    );
    println!("swing leg about the hip axle: {h0} -> {h1}");
    assert!((h0 - h1).abs() < 1e-13 * (1.0 + h0.abs()), "{h0} vs {h1}");
    // the swing shank alone about its knee is not conserved: the lock's
    // impulse acts on it
    let knee = m.point(&x, "swing_knee").unwrap();
    let (s0, s1) = (
        along(m.angular_momentum_of(&x, knee, &["swing_shank"]).unwrap()),
        along(
            m.angular_momentum_of(&after, knee, &["swing_shank"])
                .unwrap(),
        ),
    );
    assert!((s0 - s1).abs() > 1e-3, "the lock's impulse on the shank");
    assert!(m.kinetic_energy(free, &after) < m.kinetic_energy(free, &x));
}

/// Every Jacobian of `m` at `x` in each mode (vector field, guards, resets)
/// and the lift's, against central differences.
fn fd_all(name: &str, m: &DescribedWalker3D, x: &[f64; 14], tol: f64) {
    for mode in 0..m.modes() {
        let mut j = vec![0.0; 196];
        m.rhs_jacobian(mode, x, &mut j);
        fd_check(|a, o| m.rhs(mode, a, o), &j, x, 12, tol);
        // the tangent the integrator uses against the dual pass through it
        let mut psi = vec![0.0; 14 * 12];
        for (i, v) in psi.iter_mut().enumerate() {
            *v = ((i * 7 % 11) as f64 - 5.0) * 0.1;
        }
        let (mut dx, mut dp, mut dx2, mut dp2) =
            (vec![0.0; 14], vec![0.0; 168], vec![0.0; 14], vec![0.0; 168]);
        m.rhs_tangent(mode, x, &psi, 12, &mut dx, &mut dp);
        m.rhs_tangent_duals_in(mode, x, &psi, &mut dx2, &mut dp2);
        check(&format!("{name}: mode {mode} tangent"), &dp, &dp2, 1e-12);
        for id in 0..m.guards(mode).len() {
            let mut g = [0.0; 14];
            m.guard_gradient(mode, id, x, &mut g);
            for k in 0..14 {
                let (mut xp, mut xm) = (*x, *x);
                xp[k] += 1e-6;
                xm[k] -= 1e-6;
                let d = (m.guard(mode, id, &xp) - m.guard(mode, id, &xm)) / 2e-6;
                assert!(
                    (d - g[k]).abs() < tol,
                    "{name}: mode {mode} guard {id} d/dx{k}: {} vs {d}",
                    g[k]
                );
            }
            m.reset_jacobian(mode, id, x, &mut j);
            fd_check(|a, o| m.reset(mode, id, a, o), &j, x, 14, tol);
        }
    }
    // the lift at a section state whose swing foot can reach the slope
    // (the swing leg about the mirror image of the stance leg)
    let mut xs = *x;
    xs[4] = -xs[2];
    xs[5] = xs[4] + 0.02;
    let k = m.section_dim();
    let mut z = vec![0.0; k];
    m.project(&xs[..12], &mut z);
    let mut jl = vec![0.0; 12 * k];
    m.lift_jacobian(&z, &mut jl);
    for c in 0..k {
        let (mut zp, mut zm) = (z.clone(), z.clone());
        zp[c] += 1e-6;
        zm[c] -= 1e-6;
        let (mut a, mut b) = ([0.0; 12], [0.0; 12]);
        m.lift(&zp, &mut a);
        m.lift(&zm, &mut b);
        for i in 0..12 {
            let d = (a[i] - b[i]) / 2e-6;
            assert!(
                (d - jl[i * k + c]).abs() < tol,
                "{name}: lift J[{i},{c}] = {} vs {d}",
                jl[i * k + c]
            );
        }
    }
}

#[test]
fn exact_jacobians_match_finite_differences() {
    let (p, m) = kneed_free();
    fd_all("generic", &m, &free_state(&p), 1e-7);
    let mut locked = params();
    locked.knee_stop = -0.03;
    let m = DescribedWalker3D::new(kneed_walker3d(&locked).unwrap()).unwrap();
    fd_all("knees locked", &m, &free_state(&locked), 1e-7);
}

/// A symmetric kneed walker (hip spacing 0, no lateral offsets, diagonal
/// inertias) at a symmetric state (heading = bank = 0, no lateral rates):
/// the lateral terms are exactly zero there, their derivatives not.
#[test]
fn exact_jacobians_at_a_symmetric_state() {
    let mut p = params();
    p.lock_knees = false;
    p.hip_spacing = 0.0;
    p.knee_stop = 0.05;
    for seg in [&mut p.thigh, &mut p.shank] {
        seg.com_outward = 0.0;
        seg.com_forward = 0.0;
        for r in 0..3 {
            for c in 0..3 {
                if r != c {
                    seg.inertia[r][c] = 0.0;
                }
            }
        }
    }
    let m = DescribedWalker3D::new(kneed_walker3d(&p).unwrap()).unwrap();
    let mut x = [
        0.0, 0.0, -0.3, 0.0, 0.3, 0.4, 0.0, 0.0, -1.2, 0.0, -0.9, 0.8, 0.0, 0.0,
    ];
    x[3] = x[2] - p.knee_stop;
    x[9] = x[8];
    fd_all("symmetric", &m, &x, 1e-7);
    // the heading and bank rate rows of heelstrike and kneestrike do not
    // vanish (the dual numbers keep them through the exact-zero branches)
    let relocked = m.mode_index("knee_relocked").unwrap();
    let mut j = vec![0.0; 196];
    for (mode, what) in [(relocked, "heelstrike"), (0, "kneestrike")] {
        m.reset_jacobian(mode, 0, &x, &mut j);
        let lateral: f64 = (0..14)
            .map(|c| j[6 * 14 + c].abs() + j[7 * 14 + c].abs())
            .sum();
        assert!(
            lateral > 1e-3,
            "{what}: heading and bank rate rows vanished"
        );
    }
}

/// A bad kneed walker is an error naming the field; held joints in 3-D are
/// validated as in the plane; the 3-D limits still refused name theirs.
#[test]
fn bad_kneed_walkers_name_the_field() {
    let mut p = params();
    p.shank.mass = -1.0;
    let e = kneed_walker3d(&p).unwrap_err().to_string();
    assert!(e.starts_with("shank.mass:"), "{e}");
    let mut p = params();
    p.foot_radius = 0.6;
    let e = kneed_walker3d(&p).unwrap_err().to_string();
    assert!(e.starts_with("foot_radius:"), "{e}");
    let mut p = params();
    p.thigh.inertia[0][1] = 0.5;
    let e = kneed_walker3d(&p).unwrap_err().to_string();
    assert!(e.starts_with("thigh.inertia:"), "{e}");
    let good = kneed_walker3d(&params()).unwrap();
    let expect = |d: Description, field: &str| {
        let e = DescribedWalker3D::new(d).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{field}:")), "{field}: {e}");
    };
    let mut d = good.clone();
    d.impacts[0].release = Some(_core::description::Release {
        joint: "stance_thigh".into(),
        sign: -1.0,
    });
    expect(d, "impacts[0].release");
    let mut d = good.clone();
    d.modes[0].held[0].joint = "nobody".into();
    expect(d, "modes[0].held[0].joint");
    let mut free = params();
    free.lock_knees = false;
    let mut d = kneed_walker3d(&free).unwrap();
    d.section.free_rates = vec!["swing_shank".into()];
    expect(d, "section.free_rates");
    // five bodies do not fit
    let mut d = good;
    let mut extra = d.bodies[3].clone();
    extra.name = "toe".into();
    extra.parent = Some("swing_shank".into());
    d.bodies.push(extra);
    expect(d, "bodies");
}

/// `x` with the joints `mode` holds at their angles (a held body's pitch
/// its parent's plus the angle, its rate its parent's), as the walker keeps
/// them.
fn held_at(d: &Description, mode: usize, mut x: [f64; 14]) -> [f64; 14] {
    let index = |name: &str| d.bodies.iter().position(|b| b.name == name).unwrap();
    for h in &d.modes[mode].held {
        let i = index(&h.joint);
        let p = index(d.bodies[i].parent.as_deref().unwrap());
        x[2 + i] = x[2 + p] + h.angle;
        x[8 + i] = x[8 + p];
    }
    x
}

/// The n x n Jacobian `j` (n = 14, or 12 without the disk centre) along
/// the perturbations of the state that keep the joints `mode` holds held:
/// each held body's columns (angle and rate) added to its parent's, then
/// set to zero.
fn held_columns(d: &Description, mode: usize, j: &[f64]) -> Vec<f64> {
    let n = (j.len() as f64).sqrt() as usize;
    let index = |name: &str| d.bodies.iter().position(|b| b.name == name).unwrap();
    let mut out = j.to_vec();
    // children after parents: add the deepest first
    let mut held: Vec<(usize, usize)> = d.modes[mode]
        .held
        .iter()
        .map(|h| {
            let i = index(&h.joint);
            (i, index(d.bodies[i].parent.as_deref().unwrap()))
        })
        .collect();
    held.sort();
    for &(i, p) in held.iter().rev() {
        for r in 0..n {
            for off in [2, 8] {
                out[r * n + off + p] += out[r * n + off + i];
                out[r * n + off + i] = 0.0;
            }
        }
    }
    out
}

/// The kneed walker's vector field on the banked tree (held knees welded to
/// their thighs) equals the recursive passes in every mode, at a generic
/// state and at a symmetric one (no heading, bank or their rates), with its
/// exact Jacobian; so do whole strides and their Jacobians.
#[test]
fn banked_tree_equals_the_recursive_passes_in_every_mode() {
    let (p, fast) = kneed_free();
    let slow = DescribedWalker3D::recursive(fast.description().clone()).unwrap();
    let locked = DescribedWalker3D::new(kneed_walker3d(&params()).unwrap()).unwrap();
    let locked_slow = DescribedWalker3D::recursive(locked.description().clone()).unwrap();
    let mut symmetric = free_state(&p);
    for i in [0, 1, 6, 7, 12, 13] {
        symmetric[i] = 0.0;
    }
    for (name, a, b) in [
        ("free knees", &fast, &slow),
        ("locked", &locked, &locked_slow),
    ] {
        for mode in 0..a.modes() {
            assert_eq!(a.vector_field_path(mode), "banked tree", "{name}");
            assert_eq!(b.vector_field_path(mode), "recursive passes", "{name}");
            for x in [free_state(&p), symmetric] {
                let x = held_at(a.description(), mode, x);
                let (mut fa, mut fb) = ([0.0; 14], [0.0; 14]);
                a.rhs(mode, &x, &mut fa);
                b.rhs(mode, &x, &mut fb);
                check(&format!("{name}, mode {mode}: rhs"), &fa, &fb, 1e-13);
                // along perturbations that keep the held joints held (a held
                // body's entries move with its parent's): the recursive passes
                // read a held body's own entries, the banked tree its parent's
                let (mut ja, mut jb) = ([0.0; 196], [0.0; 196]);
                a.rhs_jacobian(mode, &x, &mut ja);
                b.rhs_jacobian(mode, &x, &mut jb);
                let (ja, jb) = (
                    held_columns(a.description(), mode, &ja),
                    held_columns(a.description(), mode, &jb),
                );
                check(
                    &format!("{name}, mode {mode}: rhs Jacobian"),
                    &ja,
                    &jb,
                    1e-12,
                );
            }
        }
    }
    // strides from McGeer's gait lifted (knees straight)
    let opts = StrideOptions {
        jacobian: true,
        ..StrideOptions::default()
    };
    let straight = DescribedWalker3D::new(walker3d(&combined(&params())).unwrap()).unwrap();
    let mut z = [0.0; 7];
    straight.project(&mcgeer_gait(), &mut z);
    for (name, a, b) in [
        ("free knees", &fast, &slow),
        ("locked", &locked, &locked_slow),
    ] {
        let mut x0 = vec![0.0; 12];
        a.lift(&z, &mut x0);
        let (ra, rb) = (
            stride(a, &x0, &opts).unwrap(),
            stride(b, &x0, &opts).unwrap(),
        );
        assert_eq!(ra.status, rb.status, "{name}");
        assert_eq!(ra.events.len(), rb.events.len(), "{name}");
        // the free swing knee through kneestrike (its unlock already past at
        // the start) to heelstrike
        let kinds: Vec<String> = ra.events.iter().map(|e| e.kind.to_string()).collect();
        let expect: &[&str] = if name == "locked" {
            &["heelstrike"]
        } else {
            &["kneestrike", "heelstrike"]
        };
        assert_eq!(kinds, expect, "{name}");
        check(&format!("{name}: stride"), &ra.state, &rb.state, 1e-11);
        assert!((ra.period - rb.period).abs() < 1e-11, "{name}: period");
        // along perturbations that keep the initial mode's held joints held
        let mut x14 = x0.clone();
        x14.extend([0.0, 0.0]);
        let first = a.initial_mode(&x14);
        let (ja, jb) = (
            held_columns(a.description(), first, &ra.jacobian.unwrap()),
            held_columns(a.description(), first, &rb.jacobian.unwrap()),
        );
        check(&format!("{name}: stride Jacobian"), &ja, &jb, 1e-9);
    }
}
