//! McGeer's 3-D walker as a description (`described3d::walker3d`) run by
//! `DescribedWalker3D` on the banked form and by the recursive passes, the
//! two against each other: vector field, guards, heelstrike, lift and
//! project, whole strides and their Jacobians (against values recorded from
//! the hand-written walker: `tests/rust_described3d_reference.rs`); the lift
//! against its closed form; physics checks (energy, momentum through
//! heelstrike) and the exact Jacobians against central differences, also at
//! a symmetric state.
mod common;
use common::{check, fd_check, fd_hybrid};

use _core::description::{ContactKind, Description, GuardKind, MirrorSpec};
use _core::hybrid::{HybridModel, StrideOptions, stride};
use _core::models::described::DescribedWalker;
use _core::models::described3d::{DescribedWalker3D, walker3d};
use _core::models::walker3d::{Walker3DParams, mcgeer_gait};

const SWING: usize = 0;
const HEELSTRIKE: usize = 0;

/// The parameter sets: McGeer's walker, hip spacing 0 with the centre of
/// mass offset outward and a hip mass, a hip spring and damper with
/// steering damping (and the legs crossed: negative spacing).
fn params() -> Vec<(&'static str, Walker3DParams)> {
    let names = [
        "mcgeer",
        "spacing 0, outward com",
        "hip spring and damper, steering damping",
        "crossed legs",
    ];
    names.into_iter().zip(common::walker3d_variants()).collect()
}

/// (described with the banked form, described by the recursive passes)
fn walkers(p: &Walker3DParams) -> (DescribedWalker3D, DescribedWalker3D) {
    let d = walker3d(p).unwrap();
    let fast = DescribedWalker3D::new(d.clone()).unwrap();
    assert!(fast.has_banked_form(), "the banked form applies");
    let slow = DescribedWalker3D::recursive(d).unwrap();
    assert!(!slow.has_banked_form());
    (fast, slow)
}

/// Internal states to compare at: generic ones and the gait entered.
fn states() -> Vec<[f64; 10]> {
    let mut g = [0.0; 10];
    g[..8].copy_from_slice(&mcgeer_gait());
    vec![
        [0.05, 0.04, -0.2, 0.22, 0.1, -0.2, -0.9, -0.5, 0.1, -0.02],
        [-0.3, -0.07, 0.25, -0.1, 0.3, 0.1, -0.4, 0.6, -0.5, 0.3],
        [0.0, 0.0, 0.1, -0.1, 0.0, 0.0, -0.5, 0.5, 0.0, 0.0],
        g,
    ]
}

/// `x` with the swing pitch moved onto the heelstrike surface.
fn on_heelstrike(w: &DescribedWalker3D, mut x: [f64; 10]) -> [f64; 10] {
    for _ in 0..50 {
        let g = w.guard(SWING, HEELSTRIKE, &x);
        let mut grad = [0.0; 10];
        w.guard_gradient(SWING, HEELSTRIKE, &x, &mut grad);
        x[3] -= g / grad[3];
    }
    x
}

#[test]
fn the_description_is_valid_and_reads_back() {
    for (name, p) in params() {
        let d = walker3d(&p).unwrap();
        let text = d.to_json();
        let back = Description::from_json(&text).unwrap();
        assert_eq!(back, d, "{name}");
        assert_eq!(back.to_json(), text, "{name}");
        assert_eq!(d.ncoords(), 4);
        // a walker file is the JSON layout written as TOML
        let value: serde_json::Value = serde_json::from_str(&text).unwrap();
        let parsed: serde_json::Value = toml::from_str(&toml::to_string(&value).unwrap()).unwrap();
        assert_eq!(
            Description::from_json(&parsed.to_string()).unwrap(),
            d,
            "{name}"
        );
    }
}

/// The banked form and the recursive passes: the vector field, its
/// Jacobian and its tangent (held accelerations, and one dual pass through
/// the whole field).
#[test]
fn vector_field_agrees() {
    for (name, p) in params() {
        let (fast, slow) = walkers(&p);
        for x in states() {
            let mut b = [0.0; 10];
            let mut c = [0.0; 10];
            fast.rhs(SWING, &x, &mut b);
            slow.rhs(SWING, &x, &mut c);
            check(&format!("{name}: rhs"), &c, &b, 1e-13);
            assert!(b[4..8].iter().any(|a| a.abs() > 0.1), "not 0 = 0");
            let (rec, banked) = fast.accelerations_both(&x);
            check(
                &format!("{name}: both paths"),
                &rec,
                &banked.unwrap(),
                1e-13,
            );
            let mut jb = vec![0.0; 100];
            let mut jc = vec![0.0; 100];
            fast.rhs_jacobian(SWING, &x, &mut jb);
            slow.rhs_jacobian(SWING, &x, &mut jc);
            check(&format!("{name}: rhs Jacobian"), &jc, &jb, 1e-12);
            // the tangent along arbitrary columns, and the full dual pass
            let psi: Vec<f64> = (0..80)
                .map(|k| ((k * 7919) % 23) as f64 / 11.0 - 1.0)
                .collect();
            let (mut db, mut pb) = (vec![0.0; 10], vec![0.0; 80]);
            let (mut dc, mut pc) = (vec![0.0; 10], vec![0.0; 80]);
            let (mut dd, mut pd) = (vec![0.0; 10], vec![0.0; 80]);
            fast.rhs_tangent(SWING, &x, &psi, 8, &mut db, &mut pb);
            fast.rhs_tangent_duals(&x, &psi, &mut dc, &mut pc);
            slow.rhs_tangent(SWING, &x, &psi, 8, &mut dd, &mut pd);
            check(&format!("{name}: tangent (full duals)"), &pc, &pb, 1e-12);
            check(&format!("{name}: tangent (recursive)"), &pd, &pb, 1e-12);
        }
    }
}

#[test]
fn guards_agree() {
    for (name, p) in params() {
        let (fast, slow) = walkers(&p);
        let kinds: Vec<&str> = fast.guards(SWING).iter().map(|g| &*g.kind).collect();
        assert_eq!(kinds, ["heelstrike", "fall", "turned"], "{name}");
        for (ga, gb) in fast.guards(SWING).iter().zip(slow.guards(SWING)) {
            assert_eq!(
                (ga.id, ga.direction, &*ga.kind),
                (gb.id, gb.direction, &*gb.kind)
            );
            assert_eq!(fast.transition(SWING, ga.id), slow.transition(SWING, gb.id));
        }
        for x in states() {
            // the heelstrike guard is the swing contact's height, the fall
            // guard the hip's, the turned guard the heading's cosine
            let heights = [
                fast.contact_point(&x, "swing_foot").unwrap()[2],
                fast.point(&x, "hip").unwrap()[2],
                x[0].cos(),
            ];
            for (id, height) in heights.into_iter().enumerate() {
                let a = fast.guard(SWING, id, &x);
                assert!(
                    (a - height).abs() < 1e-14,
                    "{name} guard {id}: {a} vs {height}"
                );
                let b = slow.guard(SWING, id, &x);
                assert!((a - b).abs() < 1e-13, "{name} guard {id}: {a} vs {b}");
                let (mut ga, mut gb) = ([0.0; 10], [0.0; 10]);
                fast.guard_gradient(SWING, id, &x, &mut ga);
                slow.guard_gradient(SWING, id, &x, &mut gb);
                check(&format!("{name}: guard {id} gradient"), &gb, &ga, 1e-13);
                assert_eq!(
                    fast.guard_accepts(SWING, id, &x),
                    slow.guard_accepts(SWING, id, &x),
                    "{name} guard {id} acceptance"
                );
            }
            // heelstrike is accepted with the swing foot ahead of the hip
            // and the hip ahead of the stance foot, along the heading
            let ahead = |a: &str, b: &str| {
                let (pa, pb) = (fast.point(&x, a).unwrap(), fast.point(&x, b).unwrap());
                (pa[0] - pb[0]) * x[0].cos() + (pa[1] - pb[1]) * x[0].sin() > 0.0
            };
            assert_eq!(
                fast.guard_accepts(SWING, HEELSTRIKE, &x),
                ahead("swing_foot_centre", "hip") && ahead("hip", "stance_foot_centre"),
                "{name}: heelstrike acceptance"
            );
        }
    }
}

#[test]
fn heelstrike_agrees() {
    for (name, p) in params() {
        let (fast, slow) = walkers(&p);
        let mut xs: Vec<[f64; 10]> = states();
        xs.push(on_heelstrike(&fast, states()[0]));
        for x in xs {
            let mut a = [0.0; 10];
            fast.reset(SWING, HEELSTRIKE, &x, &mut a);
            let mut ja = vec![0.0; 100];
            fast.reset_jacobian(SWING, HEELSTRIKE, &x, &mut ja);
            let mut b = [0.0; 10];
            slow.reset(SWING, HEELSTRIKE, &x, &mut b);
            check(&format!("{name}: heelstrike"), &b, &a, 1e-13);
            let mut jb = vec![0.0; 100];
            slow.reset_jacobian(SWING, HEELSTRIKE, &x, &mut jb);
            check(&format!("{name}: heelstrike Jacobian"), &jb, &ja, 1e-13);
            // the legs swap and the state is mirrored left-right
            assert!((a[2] - x[3]).abs() < 1e-15 && (a[3] - x[2]).abs() < 1e-15);
            assert!((a[0] + x[0]).abs() < 1e-15 && (a[1] + x[1]).abs() < 1e-15);
        }
    }
}

/// The removed coordinate: both disks on the slope fix the swing pitch,
/// (l - R) cos(phi) (cos theta_st - cos theta_sw) + h sin(phi) = 0, the
/// swing foot behind (theta_sw < 0).
fn closed_form_swing_pitch(p: &Walker3DParams, z: &[f64; 7]) -> f64 {
    let reach = p.leg.length - p.foot_radius;
    -(z[2].cos() + p.hip_spacing / reach * z[1].tan()).acos()
}

#[test]
fn lift_and_project_agree() {
    for (name, p) in params() {
        let (fast, slow) = walkers(&p);
        assert_eq!(
            (fast.state_dim(), fast.section_dim(), fast.dim()),
            (slow.state_dim(), slow.section_dim(), slow.dim())
        );
        assert_eq!(
            (fast.state_dim(), fast.section_dim(), fast.dim()),
            (8, 7, 10)
        );
        let mut z0 = [0.0; 7];
        fast.project(&mcgeer_gait(), &mut z0);
        let zs = [z0, [0.1, -0.03, 0.25, 0.05, 0.02, -0.4, -0.2]];
        for z in zs {
            let mut a = [0.0; 8];
            fast.lift(&z, &mut a);
            // the kept coordinates copied, the swing pitch in closed form
            let mut expect = [0.0; 8];
            expect[..3].copy_from_slice(&z[..3]);
            expect[3] = closed_form_swing_pitch(&p, &z);
            expect[4..].copy_from_slice(&z[3..]);
            check(&format!("{name}: lift (closed form)"), &a, &expect, 1e-13);
            let mut ja = vec![0.0; 56];
            fast.lift_jacobian(&z, &mut ja);
            // its derivatives in bank and stance pitch by central differences
            // of the closed form
            for c in [1, 2] {
                let (mut zp, mut zm) = (z, z);
                zp[c] += 1e-6;
                zm[c] -= 1e-6;
                let d =
                    (closed_form_swing_pitch(&p, &zp) - closed_form_swing_pitch(&p, &zm)) / 2e-6;
                assert!(
                    (d - ja[3 * 7 + c]).abs() < 1e-8,
                    "{name}: d theta_sw / d z{c}: {} vs {d}",
                    ja[3 * 7 + c]
                );
            }
            let mut b = [0.0; 8];
            slow.lift(&z, &mut b);
            check(&format!("{name}: lift"), &b, &a, 1e-13);
            let mut jb = vec![0.0; 56];
            slow.lift_jacobian(&z, &mut jb);
            check(&format!("{name}: lift Jacobian"), &jb, &ja, 1e-13);
            let (mut za, mut zb) = ([0.0; 7], [0.0; 7]);
            fast.project(&a, &mut za);
            slow.project(&b, &mut zb);
            check(&format!("{name}: project"), &zb, &za, 1e-13);
            check(&format!("{name}: project(lift(z))"), &za, &z, 0.0);
            let (mut pa, mut pb) = (vec![0.0; 56], vec![0.0; 56]);
            fast.project_jacobian(&a, &mut pa);
            slow.project_jacobian(&b, &mut pb);
            assert_eq!(pa, pb);
            // on the section: both disks touch
            for m in [&fast, &slow] {
                let mut xi = [0.0; 10];
                m.enter(&a, &mut xi);
                assert!(m.guard(SWING, HEELSTRIKE, &xi).abs() < 1e-14);
            }
        }
    }
}

#[test]
fn strides_and_their_jacobians_agree() {
    let opts = StrideOptions {
        jacobian: true,
        ..StrideOptions::default()
    };
    for (name, p) in params() {
        let (fast, slow) = walkers(&p);
        // from McGeer's gait, and from it with the section constraint met
        let mut z = [0.0; 7];
        fast.project(&mcgeer_gait(), &mut z);
        let mut lifted = [0.0; 8];
        fast.lift(&z, &mut lifted);
        for x0 in [mcgeer_gait(), lifted] {
            let a = stride(&fast, &x0, &opts).unwrap();
            let b = stride(&slow, &x0, &opts).unwrap();
            assert_eq!(a.status, b.status, "{name}");
            assert_eq!(a.events.len(), b.events.len(), "{name}");
            check(&format!("{name}: stride"), &b.state, &a.state, 1e-12);
            assert!((a.period - b.period).abs() < 1e-12, "{name}: period");
            if let (Some(ja), Some(jb)) = (&a.jacobian, &b.jacobian) {
                check(&format!("{name}: stride Jacobian"), jb, ja, 1e-10);
                let (ga, gb) = (
                    a.period_gradient.as_ref().unwrap(),
                    b.period_gradient.as_ref().unwrap(),
                );
                check(&format!("{name}: period gradient"), gb, ga, 1e-10);
            } else {
                assert_eq!(a.jacobian.is_some(), b.jacobian.is_some());
            }
        }
    }
}

/// McGeer's gait is a fixed point of the described walker's stride too.
#[test]
fn mcgeer_gait_is_a_gait_of_the_description() {
    let d = walker3d(&Walker3DParams::mcgeer()).unwrap();
    let m = DescribedWalker3D::new(d).unwrap();
    let out = stride(&m, &mcgeer_gait(), &StrideOptions::default()).unwrap();
    check(
        "McGeer gait after a stride",
        &out.state,
        &mcgeer_gait(),
        1e-8,
    );
}

#[test]
fn energy_is_conserved_during_swing() {
    let mut p = Walker3DParams::mcgeer();
    p.hip_stiffness = 0.2;
    p.hip_mass = 0.3;
    let m = DescribedWalker3D::new(walker3d(&p).unwrap()).unwrap();
    let opts = StrideOptions {
        rtol: 1e-12,
        atol: 1e-12,
        record: true,
        ..StrideOptions::default()
    };
    let out = stride(&m, &mcgeer_gait(), &opts).unwrap();
    let n = m.dim();
    let mut x = vec![0.0; n];
    m.enter(&mcgeer_gait(), &mut x);
    let e0 = m.energy(SWING, &x);
    let rows: Vec<&[f64]> = out.states.chunks(n).collect();
    assert!(rows.len() > 5);
    let worst = rows[..rows.len() - 1]
        .iter()
        .map(|r| (m.energy(SWING, r) - e0).abs())
        .fold(0.0, f64::max);
    println!("energy drift over the swing: {worst:.3e}");
    assert!(worst < 1e-10, "energy drift {worst}");
    assert!(rows[rows.len() - 2][8].abs() > 1e-3, "the disk rolled");
}

#[test]
fn heelstrike_conserves_angular_momentum_about_the_new_contact() {
    for (name, p) in params() {
        let (fast, _) = walkers(&p);
        let x = on_heelstrike(&fast, states()[0]);
        let contact = fast.contact_point(&x, "swing_foot").unwrap();
        let before = fast.angular_momentum(&x, contact);
        let mut after = [0.0; 10];
        fast.reset(SWING, HEELSTRIKE, &x, &mut after);
        // the new state is mirrored: its stance contact is the old swing
        // contact mirrored, and its momentum the mirror image
        let new_contact = fast.contact_point(&after, "stance_foot").unwrap();
        check(
            &format!("{name}: contact point mirrored"),
            &new_contact,
            &[contact[0], -contact[1], contact[2]],
            1e-13,
        );
        let h = fast.angular_momentum(&after, new_contact);
        let mirrored = [-h[0], h[1], -h[2]];
        check(
            &format!("{name}: angular momentum"),
            &mirrored,
            &before,
            1e-12,
        );
        assert!(fast.kinetic_energy(SWING, &after) < fast.kinetic_energy(SWING, &x));
        // the impact's report: the same momentum before, kept after
        let r = fast.impact_report(&x, "heelstrike").unwrap();
        check(
            &format!("{name}: reported momentum before"),
            &r.momentum_before,
            &before,
            1e-14,
        );
        check(
            &format!("{name}: reported momentum after"),
            &r.momentum_after,
            &before,
            1e-12,
        );
        let lost = r.kinetic_before - r.kinetic_after;
        let e = fast.kinetic_energy(SWING, &x) - fast.kinetic_energy(SWING, &after);
        assert!(
            (lost - e).abs() < 1e-13,
            "{name}: energy lost {lost} vs {e}"
        );
    }
}

fn fd_all(name: &str, m: &DescribedWalker3D, x: &[f64; 10], tol: f64) {
    fd_hybrid(name, m, SWING, HEELSTRIKE, x, tol);
}

#[test]
fn exact_jacobians_match_finite_differences() {
    for (name, p) in params() {
        let (fast, slow) = walkers(&p);
        let x = on_heelstrike(&fast, states()[0]);
        fd_all(name, &fast, &x, 1e-7);
        fd_all(name, &slow, &x, 1e-7);
    }
}

/// A symmetric walker at a symmetric state (heading = bank = 0, no lateral
/// rates, the legs mirror images on the heelstrike surface): lateral terms
/// are exactly zero there, their derivatives not; the dual numbers must
/// keep them through every exact-value branch (pivots, solves).
#[test]
fn exact_jacobians_at_a_symmetric_state() {
    let mut p = Walker3DParams::mcgeer();
    p.hip_spacing = 0.0;
    p.leg.com_outward = 0.0;
    p.leg.com_forward = 0.0;
    p.leg.inertia = [[0.1, 0.0, 0.0], [0.0, 0.1, 0.0], [0.0, 0.0, 0.006]];
    let (fast, slow) = walkers(&p);
    let x = on_heelstrike(&fast, [0.0, 0.0, -0.3, 0.3, 0.0, 0.0, -1.2, -0.9, 0.0, 0.0]);
    assert!((x[3] - 0.3).abs() < 1e-12, "legs mirror images");
    let mut jw = vec![0.0; 100];
    fast.reset_jacobian(SWING, HEELSTRIKE, &x, &mut jw);
    for (path, m) in [("banked", &fast), ("recursive", &slow)] {
        fd_all(path, m, &x, 1e-7);
        let mut j = vec![0.0; 100];
        m.reset_jacobian(SWING, HEELSTRIKE, &x, &mut j);
        let lateral: f64 = (0..10).map(|c| j[40 + c].abs() + j[50 + c].abs()).sum();
        assert!(
            lateral > 1e-3,
            "{path}: heading and bank rate rows vanished"
        );
        check(
            &format!("symmetric {path}: heelstrike Jacobian"),
            &j,
            &jw,
            1e-13,
        );
    }
    // the stride Jacobian from a symmetric section state
    let opts = StrideOptions {
        jacobian: true,
        ..StrideOptions::default()
    };
    let mut x0 = [0.0, 0.0, 0.29, -0.29, 0.0, 0.0, -0.36, -0.25];
    let mut z = [0.0; 7];
    fast.project(&x0, &mut z);
    fast.lift(&z, &mut x0);
    let a = stride(&slow, &x0, &opts).unwrap();
    let b = stride(&fast, &x0, &opts).unwrap();
    assert_eq!(b.status, _core::hybrid::Status::Ok, "a step");
    check("symmetric: stride", &b.state, &a.state, 1e-12);
    let jb = b.jacobian.unwrap();
    check(
        "symmetric: stride Jacobian",
        &jb,
        &a.jacobian.unwrap(),
        1e-10,
    );
    // and against central differences of whole strides
    let plain = StrideOptions {
        rtol: 1e-12,
        atol: 1e-12,
        ..StrideOptions::default()
    };
    for c in 0..8 {
        let (mut xp, mut xm) = (x0, x0);
        xp[c] += 1e-5;
        xm[c] -= 1e-5;
        let sp = stride(&fast, &xp, &plain).unwrap().state;
        let sm = stride(&fast, &xm, &plain).unwrap().state;
        for i in 0..8 {
            let d = (sp[i] - sm[i]) / 2e-5;
            assert!(
                (d - jb[i * 8 + c]).abs() < 2e-5,
                "stride J[{i},{c}] = {} vs fd {d}",
                jb[i * 8 + c]
            );
        }
    }
}

fn expect_err(d: Description, field: &str) {
    match DescribedWalker3D::new(d) {
        Err(e) => assert!(
            e.to_string().contains(field),
            "expected an error naming {field}, got {e}"
        ),
        Ok(_) => panic!("expected an error naming {field}"),
    }
}

#[test]
fn bad_3d_descriptions_name_the_field() {
    let good = walker3d(&Walker3DParams::mcgeer()).unwrap();
    let mut d = good.clone();
    d.space = 4;
    expect_err(d, "space");
    let mut d = good.clone();
    d.contacts[0].kind = ContactKind::RollingArc;
    expect_err(d, "contacts[0].kind");
    let mut d = good.clone();
    d.contacts[1].kind = ContactKind::RollingDisk {
        steering_damping: -1.0,
    };
    expect_err(d, "contacts[1].kind.steering_damping");
    let mut d = good.clone();
    d.contacts[1].kind = ContactKind::RollingDisk {
        steering_damping: 0.5,
    };
    expect_err(d, "impacts[0].contact");
    let mut d = good.clone();
    if let Some(j) = d.bodies[1].joint.as_mut() {
        j.axis = Some([0.0, -2.0, 0.0]);
    }
    expect_err(d, "bodies[1].joint.axis");
    let mut d = good.clone();
    if let Some(j) = d.bodies[1].joint.as_mut() {
        j.axis = Some([1.0, 0.0, 0.0]);
    }
    expect_err(d, "bodies[1].joint.axis");
    let mut d = good.clone();
    if let Some(i) = d.bodies[0].inertia.as_mut() {
        i[0][1] = 0.5;
    }
    expect_err(d, "bodies[0].inertia");
    let mut d = good.clone();
    d.bodies[0].gyration = 0.3;
    expect_err(d, "bodies[0].gyration");
    let mut d = good.clone();
    d.mirror = Some(MirrorSpec {
        coordinates: vec!["nobody".into()],
    });
    expect_err(d, "mirror.coordinates[0]");
    let mut d = good.clone();
    d.impacts[0].swap_legs = false;
    expect_err(d, "impacts[0]");
    // five bodies: more than the state (MAX_DIM = 14) holds
    let mut d = good.clone();
    for k in 0..3 {
        let mut b = d.bodies[1].clone();
        b.name = format!("extra {k}");
        d.bodies.push(b);
    }
    expect_err(d, "bodies");
    let mut d = good.clone();
    d.space = 2;
    expect_err(d, "bodies[0].inertia");
    // the planar walker refuses a 3-D description and the other way round
    match DescribedWalker::new(good.clone()) {
        Err(e) => assert!(e.to_string().contains("space"), "{e}"),
        Ok(_) => panic!("a planar walker from a 3-D description"),
    }
    let planar = _core::models::described::straight_legged(
        &_core::models::planar::PlanarParams::mcgeer_kneed(0.0),
    );
    assert!(planar.is_err(), "kneed params are not straight-legged");
    // JSON: a 3-D field in a planar description names it
    let (_, pp, _) = common::straight_walkers().remove(0);
    let mut flat = _core::models::described::planar(&pp).unwrap();
    flat.modes[0].guards[0].kind = GuardKind::Turned;
    match Description::from_json(&flat.to_json()) {
        Err(e) => assert!(e.to_string().contains("modes[0].guards[0].kind"), "{e}"),
        Ok(_) => panic!("a planar description watching the heading"),
    }
    let mut flat = _core::models::described::planar(&pp).unwrap();
    flat.mirror = Some(MirrorSpec::default());
    assert!(Description::from_json(&flat.to_json()).is_err());
    let bad = good.to_json().replace("\"space\":3", "\"space\":-3");
    match Description::from_json(&bad) {
        Err(e) => assert!(e.to_string().contains("space"), "{e}"),
        Ok(_) => panic!("space -3"),
    }
    // bad parameters: named as Walker3D names them
    let mut p = Walker3DParams::mcgeer();
    p.foot_radius = 2.0;
    match walker3d(&p) {
        Err(e) => assert!(e.to_string().contains("foot_radius"), "{e}"),
        Ok(_) => panic!("a foot longer than the leg"),
    }
}

/// The vector field's cost, on the banked form and by the recursive passes
/// (run with `--ignored --nocapture`, best in release).
#[test]
#[ignore]
fn rhs_timing() {
    let p = Walker3DParams::mcgeer();
    let (fast, slow) = walkers(&p);
    let mut x = [0.0; 10];
    x[..8].copy_from_slice(&mcgeer_gait());
    let n = 2_000_000;
    let time = |name: &str, f: &dyn Fn(&[f64], &mut [f64])| {
        let mut dx = [0.0; 10];
        let mut xs = x;
        let t = std::time::Instant::now();
        for k in 0..n {
            xs[2] = x[2] + (k % 7) as f64 * 1e-9;
            f(std::hint::black_box(&xs), &mut dx);
            std::hint::black_box(&dx);
        }
        let ns = t.elapsed().as_nanos() as f64 / n as f64;
        println!("{name}: {ns:.1} ns per call");
        ns
    };
    let b = time("DescribedWalker3D rhs (banked)", &|x, o| {
        fast.rhs(SWING, x, o)
    });
    let c = time("DescribedWalker3D rhs (recursive)", &|x, o| {
        slow.rhs(SWING, x, o)
    });
    let psi: Vec<f64> = (0..80)
        .map(|k| if k % 9 == 0 { 1.0 } else { 0.0 })
        .collect();
    let mut dpsi = vec![0.0; 80];
    let d = time("DescribedWalker3D rhs_tangent (recursive)", &|x, o| {
        slow.rhs_tangent(SWING, x, &psi, 8, o, &mut dpsi.clone())
    });
    let e = time("DescribedWalker3D rhs_tangent (banked)", &|x, o| {
        fast.rhs_tangent(SWING, x, &psi, 8, o, &mut dpsi.clone())
    });
    dpsi[0] = 0.0;
    println!(
        "recursive over banked: rhs {:.2}, tangent {:.2}",
        c / b,
        d / e
    );
}

/// Planar descriptions write no 3-D field: their JSON is as before.
#[test]
fn planar_json_has_no_3d_fields() {
    for (name, p, _) in common::straight_walkers() {
        let text = _core::models::described::planar(&p).unwrap().to_json();
        for key in [
            "\"space\"",
            "rolling_",
            "\"axis\"",
            "\"inertia\"",
            "\"mirror\"",
        ] {
            assert!(!text.contains(key), "{name}: {key} in {text}");
        }
    }
}

/// A hip axis tilted off the legs' y axis: no banked form, the bodies no
/// longer share the bank (the disk's lowest point from its own normal). Its
/// swing (the heelstrike made a fall: a 3-D leg swap needs the planar axis)
/// conserves energy, and its exact Jacobians match differences.
#[test]
fn a_tilted_hip_axis_runs_on_the_recursive_passes() {
    let mut d = walker3d(&Walker3DParams::mcgeer()).unwrap();
    let t: f64 = 0.1;
    if let Some(j) = d.bodies[1].joint.as_mut() {
        j.axis = Some([0.0, -t.cos(), t.sin()]);
    }
    d.impacts.clear();
    d.modes[0].guards[0].outcome = _core::description::GuardOutcome::Fall {
        reason: "heelstrike".into(),
    };
    let m = DescribedWalker3D::new(d).unwrap();
    assert!(!m.has_banked_form());
    let opts = StrideOptions {
        rtol: 1e-12,
        atol: 1e-12,
        record: true,
        ..StrideOptions::default()
    };
    let out = stride(&m, &mcgeer_gait(), &opts).unwrap();
    let n = m.dim();
    let mut x = vec![0.0; n];
    m.enter(&mcgeer_gait(), &mut x);
    let e0 = m.energy(SWING, &x);
    let rows: Vec<&[f64]> = out.states.chunks(n).collect();
    assert!(rows.len() > 5);
    let worst = rows
        .iter()
        .map(|r| (m.energy(SWING, r) - e0).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-10, "energy drift {worst}");
    let x = [0.05, 0.04, -0.2, 0.22, 0.1, -0.2, -0.9, -0.5, 0.1, -0.02];
    let mut j = vec![0.0; 100];
    m.rhs_jacobian(SWING, &x, &mut j);
    fd_check(|a, o| m.rhs(SWING, a, o), &j, &x, 10, 1e-7);
    let mut g = [0.0; 10];
    m.guard_gradient(SWING, HEELSTRIKE, &x, &mut g);
    for k in 0..10 {
        let (mut xp, mut xm) = (x, x);
        xp[k] += 1e-6;
        xm[k] -= 1e-6;
        let d = (m.guard(SWING, HEELSTRIKE, &xp) - m.guard(SWING, HEELSTRIKE, &xm)) / 2e-6;
        assert!((d - g[k]).abs() < 1e-8, "d/dx{k}: {} vs {d}", g[k]);
    }
    // the swing disk's lowest point: the contact point is on the slope at a root
    let xs = {
        let mut xs = x;
        for _ in 0..50 {
            let mut grad = [0.0; 10];
            m.guard_gradient(SWING, HEELSTRIKE, &xs, &mut grad);
            xs[3] -= m.guard(SWING, HEELSTRIKE, &xs) / grad[3];
        }
        xs
    };
    let c = m.contact_point(&xs, "swing_foot").unwrap();
    assert!(c[2].abs() < 1e-13, "contact height {}", c[2]);
}
