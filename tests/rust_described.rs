//! The walker built from a description against the hand-written planar
//! walker: straight-legged walkers described as data must equal
//! `Walker2D` in every part of the hybrid system and in whole strides.
mod common;
use _core::description::{Description, GuardKind};
use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::described::{DescribedWalker, straight_legged};
use _core::models::planar::PlanarParams;
use _core::models::walker2d::Walker2D;
use common::check;

const MODE: usize = 0; // the described walker's one mode, "swing"
const PLANAR_MODE: usize = _core::models::walker2d::LOCKED;
const HEELSTRIKE: usize = 0;

use common::straight_walkers as walkers;

fn pair(p: &PlanarParams) -> (Walker2D, DescribedWalker) {
    let w = Walker2D::new(p.clone()).unwrap();
    let d = DescribedWalker::new(straight_legged(p).unwrap()).unwrap();
    (w, d)
}

/// A section state of `w`: the swing angle from the section relation.
fn on_section(w: &Walker2D, z: [f64; 3]) -> [f64; 4] {
    let mut out = [0.0; 4];
    w.lift(&z, &mut out);
    out
}

/// Some states off the section (mid-swing, before heelstrike).
fn states() -> Vec<[f64; 4]> {
    vec![
        [0.21, -0.15, -0.35, 0.6],
        [-0.25, 0.3, -1.1, -0.2],
        [0.05, 0.02, 0.3, -2.0],
    ]
}

#[test]
fn the_vector_field_and_its_jacobian_agree() {
    for (name, p, _) in walkers() {
        let (w, d) = pair(&p);
        assert_eq!(d.dim(), 4);
        for x in states() {
            let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
            w.rhs(PLANAR_MODE, &x, &mut a);
            d.rhs(MODE, &x, &mut b);
            check(&format!("{name}: rhs"), &a, &b, 1e-13);
            let (mut ja, mut jb) = ([0.0; 16], [0.0; 16]);
            w.rhs_jacobian(PLANAR_MODE, &x, &mut ja);
            d.rhs_jacobian(MODE, &x, &mut jb);
            check(&format!("{name}: rhs jacobian"), &ja, &jb, 1e-12);
            common::fd_check(|s, o| d.rhs(MODE, s, o), &jb, &x, 4, 1e-6);
            // tangent along the columns of a 4 x 4 seed
            let psi: Vec<f64> = (0..16).map(|k| 0.1 * k as f64 - 0.7).collect();
            let (mut dx, mut dpsi) = ([0.0; 4], [0.0; 16]);
            let (mut dx2, mut dpsi2) = ([0.0; 4], [0.0; 16]);
            w.rhs_tangent(PLANAR_MODE, &x, &psi, 4, &mut dx, &mut dpsi);
            d.rhs_tangent(MODE, &x, &psi, 4, &mut dx2, &mut dpsi2);
            check(&format!("{name}: rhs tangent"), &dpsi, &dpsi2, 1e-12);
        }
    }
}

#[test]
fn guards_agree() {
    for (name, p, _) in walkers() {
        let (w, d) = pair(&p);
        let gw = w.guards(PLANAR_MODE);
        let gd = d.guards(MODE);
        assert_eq!(gw.len(), gd.len());
        for (a, b) in gw.iter().zip(gd) {
            assert_eq!(a.kind, b.kind);
            assert_eq!(a.direction, b.direction);
            assert_eq!(w.transition(PLANAR_MODE, a.id), d.transition(MODE, b.id));
        }
        let mut xs = states();
        xs.push([-0.3, 0.28, -1.0, -0.3]);
        xs.push([0.1, 0.1, -1.0, -0.3]);
        for x in xs {
            for (a, b) in gw.iter().zip(gd) {
                let (va, vb) = (w.guard(PLANAR_MODE, a.id, &x), d.guard(MODE, b.id, &x));
                check(&format!("{name}: guard {}", a.kind), &[va], &[vb], 1e-13);
                let (mut ga, mut gb) = ([0.0; 4], [0.0; 4]);
                w.guard_gradient(PLANAR_MODE, a.id, &x, &mut ga);
                d.guard_gradient(MODE, b.id, &x, &mut gb);
                check(
                    &format!("{name}: guard gradient {}", a.kind),
                    &ga,
                    &gb,
                    1e-13,
                );
                assert_eq!(
                    w.guard_accepts(PLANAR_MODE, a.id, &x),
                    d.guard_accepts(MODE, b.id, &x),
                    "{name}: acceptance of {} at {x:?}",
                    a.kind
                );
            }
        }
    }
}

#[test]
fn the_impact_map_and_its_jacobian_agree() {
    for (name, p, _) in walkers() {
        let (w, d) = pair(&p);
        // pre-impact states: past mid-stance, swing foot on the ground
        for x in [[-0.25, 0.3, -1.1, -0.2], [-0.3, 0.31, -0.9, 0.4]] {
            let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
            w.reset(PLANAR_MODE, HEELSTRIKE, &x, &mut a);
            d.reset(MODE, HEELSTRIKE, &x, &mut b);
            check(&format!("{name}: impact"), &a, &b, 1e-12);
            let (mut ja, mut jb) = ([0.0; 16], [0.0; 16]);
            w.reset_jacobian(PLANAR_MODE, HEELSTRIKE, &x, &mut ja);
            d.reset_jacobian(MODE, HEELSTRIKE, &x, &mut jb);
            check(&format!("{name}: impact jacobian"), &ja, &jb, 1e-12);
        }
    }
}

#[test]
fn lift_and_project_agree() {
    for (name, p, gait) in walkers() {
        let (w, d) = pair(&p);
        assert_eq!(d.section_dim(), w.section_dim());
        for z in [gait, [0.3, -1.0, 0.2], [0.15, 0.4, -0.1]] {
            let (mut a, mut b) = ([0.0; 4], [0.0; 4]);
            w.lift(&z, &mut a);
            d.lift(&z, &mut b);
            check(&format!("{name}: lift"), &a, &b, 1e-12);
            // the swing foot is on the ground
            assert!(d.guard(MODE, HEELSTRIKE, &b).abs() < 1e-14);
            let (mut la, mut lb) = ([0.0; 12], [0.0; 12]);
            w.lift_jacobian(&z, &mut la);
            d.lift_jacobian(&z, &mut lb);
            check(&format!("{name}: lift jacobian"), &la, &lb, 1e-12);
            let (mut pa, mut pb) = ([0.0; 3], [0.0; 3]);
            w.project(&a, &mut pa);
            d.project(&b, &mut pb);
            check(&format!("{name}: project"), &pa, &pb, 1e-12);
            let (mut qa, mut qb) = ([0.0; 12], [0.0; 12]);
            w.project_jacobian(&a, &mut qa);
            d.project_jacobian(&b, &mut qb);
            check(&format!("{name}: project jacobian"), &qa, &qb, 0.0);
        }
    }
}

#[test]
fn whole_strides_agree() {
    let o = StrideOptions {
        jacobian: true,
        rtol: 1e-12,
        atol: 1e-12,
        ..Default::default()
    };
    for (name, p, gait) in walkers() {
        let (w, d) = pair(&p);
        let x0 = on_section(&w, gait);
        let a = stride(&w, &x0, &o).unwrap();
        let b = stride(&d, &x0, &o).unwrap();
        assert_eq!(a.status, Status::Ok, "{name}: {:?}", a.status);
        assert_eq!(b.status, Status::Ok, "{name}");
        let ka: Vec<&str> = a.events.iter().map(|e| &*e.kind).collect();
        let kb: Vec<&str> = b.events.iter().map(|e| &*e.kind).collect();
        assert_eq!(ka, kb, "{name}");
        check(&format!("{name}: stride state"), &a.state, &b.state, 1e-12);
        check(&format!("{name}: period"), &[a.period], &[b.period], 1e-12);
        check(
            &format!("{name}: stride jacobian"),
            a.jacobian.as_ref().unwrap(),
            b.jacobian.as_ref().unwrap(),
            1e-10,
        );
        check(
            &format!("{name}: period gradient"),
            a.period_gradient.as_ref().unwrap(),
            b.period_gradient.as_ref().unwrap(),
            1e-10,
        );
        // and from the described walker's own lift (Newton on the swing
        // foot's height) of the same section coordinates
        let mut xd = [0.0; 4];
        d.lift(&gait, &mut xd);
        let c = stride(&d, &xd, &o).unwrap();
        assert_eq!(c.status, Status::Ok, "{name}");
        check(
            &format!("{name}: stride from its own lift"),
            &a.state,
            &c.state,
            1e-12,
        );
        check(
            &format!("{name}: period from its own lift"),
            &[a.period],
            &[c.period],
            1e-12,
        );
        check(
            &format!("{name}: stride jacobian from its own lift"),
            a.jacobian.as_ref().unwrap(),
            c.jacobian.as_ref().unwrap(),
            1e-10,
        );
    }
}

#[test]
fn energy_is_conserved_during_a_swing() {
    // no damper: kinetic + potential + spring is constant along the swing
    for (name, mut p, gait) in walkers() {
        p.hip_damping = 0.0;
        let (w, d) = pair(&p);
        let x0 = on_section(&w, gait);
        let o = StrideOptions {
            rtol: 1e-13,
            atol: 1e-13,
            record: true,
            ..Default::default()
        };
        let r = stride(&d, &x0, &o).unwrap();
        assert_eq!(r.status, Status::Ok, "{name}");
        let e0 = d.energy(MODE, &x0);
        // every recorded state before the impact (the last is after it)
        let rows = r.times.len();
        let mut drift: f64 = 0.0;
        for k in 0..rows - 1 {
            let x = &r.states[4 * k..4 * k + 4];
            drift = drift.max((d.energy(MODE, x) - e0).abs());
        }
        println!("{name}: energy drift during the swing {drift:.3e} (of {e0:.3})");
        assert!(drift < 1e-10 * e0.abs().max(1.0), "{name}: drift {drift:e}");
        // and exactly: dE/dt along the vector field is 0
        for x in states() {
            let mut f = [0.0; 4];
            d.rhs(MODE, &x, &mut f);
            let h = 1e-5;
            let at = |s: f64| {
                let y: Vec<f64> = x.iter().zip(&f).map(|(a, b)| a + s * b).collect();
                d.energy(MODE, &y)
            };
            let rate = (at(h) - at(-h)) / (2.0 * h);
            assert!(rate.abs() < 1e-8, "{name}: energy rate {rate:e}");
        }
    }
}

#[test]
fn angular_momentum_about_the_new_contact_is_conserved_through_the_impact() {
    for (name, p, _) in walkers() {
        let (_, d) = pair(&p);
        for x in [[-0.25, 0.3, -1.1, -0.2], [-0.3, 0.31, -0.9, 0.4]] {
            let mut xp = [0.0; 4];
            d.reset(MODE, HEELSTRIKE, &x, &mut xp);
            // before: about the swing foot's contact point; after (legs
            // swapped, the frame rolled on): about the stance contact point
            let before = d.angular_momentum(&x, d.contact_point(&x, "swing_foot").unwrap());
            let after = d.angular_momentum(&xp, d.contact_point(&xp, "stance_foot").unwrap());
            let diff = (before - after).abs();
            println!("{name}: angular momentum {before:.6} -> {after:.6}, difference {diff:.3e}");
            assert!(diff < 1e-12 * before.abs().max(1.0), "{name}");
            // the impact is dissipative
            assert!(d.kinetic_energy(MODE, &xp) < d.kinetic_energy(MODE, &x));
        }
    }
}

#[test]
fn a_bad_description_names_the_field() {
    let good = straight_legged(&PlanarParams::compass_goswami(0.05)).unwrap();
    assert!(DescribedWalker::new(good.clone()).is_ok());
    let expect = |d: Description, field: &str| {
        let e = DescribedWalker::new(d).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{field}:")), "{field}: got {e}");
    };
    let mut d = good.clone();
    d.bodies[1].mass = -1.0;
    expect(d, "bodies[1].mass");
    let mut d = good.clone();
    d.bodies[1].parent = Some("pelvis".into());
    expect(d, "bodies[1].parent");
    let mut d = good.clone();
    d.bodies[0].joint = d.bodies[1].joint.clone();
    expect(d, "bodies[0].joint");
    let mut d = good.clone();
    d.contacts[1].radius = f64::NAN;
    expect(d, "contacts[1].radius");
    let mut d = good.clone();
    d.contacts[1].centre = "hip".into();
    expect(d, "contacts[1].centre");
    let mut d = good.clone();
    d.stance = "swing_foot".into();
    expect(d, "stance");
    let mut d = good.clone();
    d.modes[0].guards[1].kind = GuardKind::PointHeight {
        point: "knee".into(),
    };
    expect(d, "modes[0].guards[1].kind.point");
    let mut d = good.clone();
    d.modes[0].guards[0].accept[1].of = "toe".into();
    expect(d, "modes[0].guards[0].accept[1].of");
    let mut d = good.clone();
    d.impacts[0].contact = "stance_foot".into();
    expect(d, "impacts[0].contact");
    let mut d = good.clone();
    d.swap[1].from = "swing_leg".into();
    expect(d, "swap[1].from");
    let mut d = good.clone();
    d.swap[0].sign = 0.5;
    expect(d, "swap[0].sign");
    let mut d = good.clone();
    d.section.removes = "stance_leg".into();
    expect(d, "section.removes");
    let mut d = good.clone();
    d.section.contact = "stance_foot".into();
    expect(d, "section.contact");
    let mut d = good.clone();
    d.contacts.push(_core::description::ContactSpec {
        name: "heel".into(),
        body: "stance_leg".into(),
        centre: "hip".into(),
        radius: 0.0,
        kind: Default::default(),
    });
    d.section.contact = "heel".into();
    let heel = d.clone();
    expect(d, "section.removes");
    let mut d = heel;
    d.section.contact = "swing_foot".into();
    d.impacts[0].contact = "heel".into();
    expect(d, "impacts[0].contact");
    let mut d = good.clone();
    d.contacts[0].radius = 0.1;
    expect(d, "impacts[0].contact");
    let mut d = good.clone();
    d.initial_mode = "double support".into();
    expect(d, "initial_mode");
    let mut d = good.clone();
    d.slope = 2.0;
    expect(d, "slope");
    let mut d = good.clone();
    d.modes[0].held.push(_core::description::HeldJoint {
        joint: "stance_leg".into(),
        angle: 0.0,
    });
    expect(d, "modes[0].held[0].joint");
    let mut d = good.clone();
    d.modes[0].held.push(_core::description::HeldJoint {
        joint: "swing_leg".into(),
        angle: 0.0,
    });
    expect(d, "section.removes");
    // capacity: more bodies than the state can hold
    let mut d = good.clone();
    for k in 0..5 {
        let mut b = d.bodies[1].clone();
        b.name = format!("extra {k}");
        d.bodies.push(b);
    }
    let e = DescribedWalker::new(d).unwrap_err().to_string();
    assert!(e.starts_with("bodies:") && e.contains("at most"), "{e}");
    // a kneed walker has its own builder
    let e = straight_legged(&PlanarParams::mcgeer_kneed(0.0))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("shank:"), "{e}");
}

/// Walkers the hand-written models do not have: the straight-legged walker
/// with a sprung torso on the stance leg's hip (3 bodies; the closed form
/// still compiles) and with two arms hung from the torso's shoulder (5
/// bodies, the most a description may have; the recursive passes).
fn beyond_planar(arms: bool) -> DescribedWalker {
    use _core::description::{BodySpec, JointSpec, PointSpec, SwapEntry};
    let p = PlanarParams {
        foot_radius: 0.2,
        foot_offset: 0.01,
        ..PlanarParams::compass_goswami(0.04)
    };
    let mut d = straight_legged(&p).unwrap();
    let hip = d.points[1].local;
    let body =
        |name: &str, parent: &str, at: [f64; 3], k: f64, mass: f64, com: [f64; 3]| BodySpec {
            name: name.into(),
            parent: Some(parent.into()),
            joint: Some(JointSpec {
                origin: at,
                axis: None,
                stiffness: k,
                damping: 0.0,
            }),
            mass,
            gyration: 0.15,
            inertia: None,
            com,
            point_masses: Vec::new(),
        };
    d.bodies.push(body(
        "torso",
        "stance_leg",
        hip,
        40.0,
        3.0,
        [0.02, 0.0, 0.3],
    ));
    d.points.push(PointSpec {
        name: "shoulder".into(),
        body: "torso".into(),
        local: [0.0, 0.0, 0.5],
    });
    let keep = |name: &str| SwapEntry {
        from: name.into(),
        sign: 1.0,
        shift: 0.0,
    };
    d.swap.push(keep("torso"));
    if arms {
        for name in ["arm a", "arm b"] {
            d.bodies.push(body(
                name,
                "torso",
                [0.0, 0.0, 0.5],
                2.0,
                0.5,
                [0.0, 0.0, -0.3],
            ));
        }
        // the arms swing with the legs: they swap too
        d.swap.push(keep("arm b"));
        d.swap.push(keep("arm a"));
    }
    DescribedWalker::new(d).unwrap()
}

#[test]
fn walkers_beyond_the_planar_walker_run_from_their_description() {
    for arms in [false, true] {
        let w = beyond_planar(arms);
        let n = w.dim();
        assert_eq!(w.has_closed_form(), !arms);
        let mut x = vec![-0.25, 0.3, 0.05, 0.1, -0.2, -1.1, -0.2, 0.3, 0.5, -0.4];
        x.truncate(n / 2);
        x.extend_from_slice(&[-1.1, -0.2, 0.3, 0.5, -0.4][..n / 2]);
        // recursive passes and closed form
        let (a, b) = w.accelerations_both(&x);
        if let Some(b) = b {
            check(&format!("arms {arms}: closed form"), &a, &b, 1e-12);
        }
        // exact Jacobians against central differences
        let mut j = vec![0.0; n * n];
        w.rhs_jacobian(MODE, &x, &mut j);
        common::fd_check(|s, o| w.rhs(MODE, s, o), &j, &x, n, 1e-6);
        // the swing foot on the ground, then the impact
        let mut z: Vec<f64> = x.clone();
        z.remove(1);
        let mut xs = vec![0.0; n];
        w.lift(&z, &mut xs);
        assert!(w.guard(MODE, HEELSTRIKE, &xs).abs() < 1e-14);
        let mut zz = vec![0.0; n - 1];
        w.project(&xs, &mut zz);
        check(&format!("arms {arms}: project(lift)"), &zz, &z, 1e-15);
        let mut lj = vec![0.0; n * (n - 1)];
        w.lift_jacobian(&z, &mut lj);
        let h = 1e-6;
        for c in 0..n - 1 {
            let (mut zp, mut zm) = (z.clone(), z.clone());
            zp[c] += h;
            zm[c] -= h;
            let (mut xp, mut xm) = (vec![0.0; n], vec![0.0; n]);
            w.lift(&zp, &mut xp);
            w.lift(&zm, &mut xm);
            for r in 0..n {
                let fd = (xp[r] - xm[r]) / (2.0 * h);
                assert!((fd - lj[r * (n - 1) + c]).abs() < 1e-7, "lift J[{r},{c}]");
            }
        }
        let mut g = vec![0.0; n];
        w.guard_gradient(MODE, HEELSTRIKE, &xs, &mut g);
        common::fd_check(
            |s, o| {
                o.fill(0.0);
                o[0] = w.guard(MODE, HEELSTRIKE, s);
            },
            &{
                let mut m = vec![0.0; n * n];
                m[..n].copy_from_slice(&g);
                m
            },
            &xs,
            n,
            1e-7,
        );
        w.reset_jacobian(MODE, HEELSTRIKE, &xs, &mut j);
        common::fd_check(|s, o| w.reset(MODE, HEELSTRIKE, s, o), &j, &xs, n, 1e-6);
        let mut xp = vec![0.0; n];
        w.reset(MODE, HEELSTRIKE, &xs, &mut xp);
        let before = w.angular_momentum(&xs, w.contact_point(&xs, "swing_foot").unwrap());
        let after = w.angular_momentum(&xp, w.contact_point(&xp, "stance_foot").unwrap());
        println!("arms {arms}: angular momentum through the impact {before} -> {after}");
        assert!((before - after).abs() < 1e-12 * before.abs().max(1.0));
        // energy: dE/dt = 0 along the vector field (springs, no dampers)
        let mut f = vec![0.0; n];
        w.rhs(MODE, &x, &mut f);
        let at = |s: f64| {
            let y: Vec<f64> = x.iter().zip(&f).map(|(a, b)| a + s * b).collect();
            w.energy(MODE, &y)
        };
        let rate = (at(1e-5) - at(-1e-5)) / 2e-5;
        assert!(rate.abs() < 1e-7, "arms {arms}: energy rate {rate:e}");
        // and a stride with its Jacobian runs (walking or falling)
        let o = StrideOptions {
            jacobian: true,
            ..Default::default()
        };
        let r = stride(&w, &xs, &o).unwrap();
        println!("arms {arms}: stride {:?} after {}", r.status, r.period);
        if r.status == Status::Ok {
            assert_eq!(r.jacobian.unwrap().len(), n * n);
        }
    }
}
