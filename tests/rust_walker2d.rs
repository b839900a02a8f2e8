//! `Walker2D` (the described planar walker in Walker2D's coordinates)
//! against the hand-written `PlanarWalker` it replaces, in the same
//! coordinates: every part of the hybrid system (vector fields and their
//! Jacobians and tangents in each mode, guards, gradients and acceptance,
//! resets, enter and leave, lift and project, the initial mode, energies)
//! and the walker's own quantities (points, knee torques, the heelstrike
//! report, angular momenta), then whole strides with their Jacobians, on
//! every planar preset (benches/common) and a sprung, bent-stop walker.
mod common;
#[path = "../benches/common/planar_presets.rs"]
mod planar_presets;

use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::planar::{PlanarParams, PlanarWalker};
use _core::models::walker2d::{FREE, LOCKED, LOCKED_PRE, Walker2D};
use common::check;

/// Every preset and its gait (PlanarWalker's section state), and sprung
/// walkers with a bent stop (their gaits are the presets' nearby states).
fn walkers() -> Vec<(String, PlanarParams, Vec<f64>)> {
    let mut out: Vec<(String, PlanarParams, Vec<f64>)> = planar_presets::presets()
        .into_iter()
        .map(|p| (p.name.to_string(), p.planar.p.clone(), p.planar_gait))
        .collect();
    let kneed = out
        .iter()
        .find(|w| w.0 == "mcgeer_kneed")
        .unwrap()
        .2
        .clone();
    let released = out
        .iter()
        .find(|w| w.0 == "mcgeer_released")
        .unwrap()
        .2
        .clone();
    let sprung = PlanarParams {
        knee_stop: 0.08,
        hip_stiffness: 0.3,
        hip_damping: 0.05,
        ..PlanarParams::mcgeer_kneed(-0.02)
    };
    out.push(("sprung, bent stop".into(), sprung.clone(), kneed));
    out.push((
        "sprung, bent stop, released".into(),
        PlanarParams {
            release_swing_knee: true,
            ..sprung
        },
        released,
    ));
    out
}

/// The modes a walker runs in.
fn modes(p: &PlanarParams) -> Vec<usize> {
    if p.shank.is_some() && !p.lock_knees {
        vec![LOCKED_PRE, FREE, LOCKED]
    } else {
        vec![LOCKED]
    }
}

/// Internal states in `mode` near the walker's start: the entered gait and
/// two others off it (the swing shank at its stop, turning with its thigh,
/// where the mode holds it).
fn states(w: &PlanarWalker, gait: &[f64], mode: usize) -> Vec<Vec<f64>> {
    let n = w.dim();
    let mut x0 = vec![0.0; n];
    w.enter(gait, &mut x0);
    let k = n / 2;
    let mut out = vec![x0.clone()];
    for (s, d) in [(0.7, 0.13), (-0.4, -0.21)] {
        let mut x = x0.clone();
        for (i, v) in x.iter_mut().enumerate() {
            *v += d * (s + i as f64 * 0.1).sin();
        }
        if k == 3 && mode != FREE {
            x[2] = x[1] + w.p.knee_stop;
            x[5] = x[4];
        }
        out.push(x);
    }
    out
}

#[test]
fn every_part_of_the_hybrid_system_agrees() {
    for (name, p, gait) in walkers() {
        let old = PlanarWalker::new(p.clone()).unwrap();
        let new = Walker2D::new(p.clone()).unwrap();
        assert_eq!(new.dim(), old.dim(), "{name}");
        assert_eq!(new.state_dim(), old.state_dim(), "{name}");
        assert_eq!(new.section_dim(), old.section_dim(), "{name}");
        let (n, ns, k) = (old.dim(), old.state_dim(), old.section_dim());
        let tag = |what: &str| format!("{name}: {what}");

        // enter and leave, at the gait
        let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
        old.enter(&gait, &mut a);
        new.enter(&gait, &mut b);
        check(&tag("enter"), &a, &b, 1e-15);
        let (mut ja, mut jb) = (vec![0.0; n * ns], vec![0.0; n * ns]);
        old.enter_jacobian(&gait, &mut ja);
        new.enter_jacobian(&gait, &mut jb);
        check(&tag("enter jacobian"), &ja, &jb, 1e-15);
        let (mut la, mut lb) = (vec![0.0; ns], vec![0.0; ns]);
        old.leave(&a, &mut la);
        new.leave(&a, &mut lb);
        check(&tag("leave"), &la, &lb, 1e-15);
        let (mut ja, mut jb) = (vec![0.0; ns * n], vec![0.0; ns * n]);
        old.leave_jacobian(&a, &mut ja);
        new.leave_jacobian(&a, &mut jb);
        check(&tag("leave jacobian"), &ja, &jb, 1e-15);
        assert_eq!(new.initial_mode(&a), old.initial_mode(&a), "{name}");

        // lift and project
        let (mut za, mut zb) = (vec![0.0; k], vec![0.0; k]);
        old.project(&gait, &mut za);
        new.project(&gait, &mut zb);
        check(&tag("project"), &za, &zb, 1e-15);
        let (mut xa, mut xb) = (vec![0.0; ns], vec![0.0; ns]);
        old.lift(&za, &mut xa);
        new.lift(&za, &mut xb);
        check(&tag("lift"), &xa, &xb, 1e-13);
        let (mut ja, mut jb) = (vec![0.0; ns * k], vec![0.0; ns * k]);
        old.lift_jacobian(&za, &mut ja);
        new.lift_jacobian(&za, &mut jb);
        check(&tag("lift jacobian"), &ja, &jb, 1e-12);
        let (mut ja, mut jb) = (vec![0.0; k * ns], vec![0.0; k * ns]);
        old.project_jacobian(&gait, &mut ja);
        new.project_jacobian(&gait, &mut jb);
        check(&tag("project jacobian"), &ja, &jb, 1e-15);

        for mode in modes(&p) {
            for x in states(&old, &gait, mode) {
                let tag = |what: &str| format!("{name}, mode {mode}: {what}");
                let (mut da, mut db) = (vec![0.0; n], vec![0.0; n]);
                old.rhs(mode, &x, &mut da);
                new.rhs(mode, &x, &mut db);
                check(&tag("rhs"), &da, &db, 1e-12);
                let (mut ja, mut jb) = (vec![0.0; n * n], vec![0.0; n * n]);
                old.rhs_jacobian(mode, &x, &mut ja);
                new.rhs_jacobian(mode, &x, &mut jb);
                check(&tag("rhs jacobian"), &ja, &jb, 1e-11);
                let psi: Vec<f64> = (0..n * ns).map(|i| (0.3 * i as f64).cos()).collect();
                let (mut ta, mut tb) = (vec![0.0; n * ns], vec![0.0; n * ns]);
                old.rhs_tangent(mode, &x, &psi, ns, &mut da, &mut ta);
                new.rhs_tangent(mode, &x, &psi, ns, &mut db, &mut tb);
                check(&tag("rhs tangent"), &ta, &tb, 1e-11);
                common::close(
                    old.energy(mode, &x),
                    new.energy(mode, &x),
                    1e-13,
                    &tag("energy"),
                );
                common::close(
                    old.kinetic_energy(mode, &x),
                    new.kinetic_energy(mode, &x),
                    1e-13,
                    &tag("kinetic energy"),
                );
                let (ga, gb) = (old.guards(mode), new.guards(mode));
                assert_eq!(ga.len(), gb.len(), "{}", tag("guards"));
                for (g, h) in ga.iter().zip(gb) {
                    assert_eq!(g.kind, h.kind, "{}", tag("guard kind"));
                    assert_eq!(g.direction, h.direction, "{}", tag(g.kind));
                    let what = tag(g.kind);
                    common::close(
                        old.guard(mode, g.id, &x),
                        new.guard(mode, h.id, &x),
                        1e-12,
                        &what,
                    );
                    let (mut ga, mut gb) = (vec![0.0; n], vec![0.0; n]);
                    old.guard_gradient(mode, g.id, &x, &mut ga);
                    new.guard_gradient(mode, h.id, &x, &mut gb);
                    check(&format!("{what} gradient"), &ga, &gb, 1e-11);
                    assert_eq!(
                        old.guard_accepts(mode, g.id, &x),
                        new.guard_accepts(mode, h.id, &x),
                        "{what} accepts"
                    );
                    let (mut ra, mut rb) = (vec![0.0; n], vec![0.0; n]);
                    old.reset(mode, g.id, &x, &mut ra);
                    new.reset(mode, h.id, &x, &mut rb);
                    check(&format!("{what} reset"), &ra, &rb, 1e-12);
                    let (mut ja, mut jb) = (vec![0.0; n * n], vec![0.0; n * n]);
                    old.reset_jacobian(mode, g.id, &x, &mut ja);
                    new.reset_jacobian(mode, h.id, &x, &mut jb);
                    check(&format!("{what} reset jacobian"), &ja, &jb, 1e-11);
                    assert_eq!(
                        format!("{:?}", old.transition(mode, g.id)),
                        format!("{:?}", new.transition(mode, h.id)),
                        "{what} transition"
                    );
                }
                let (ka, kb) = (old.knee_torques(mode, &x), new.knee_torques(mode, &x));
                check(&tag("knee torques"), &[ka.0, ka.1], &[kb.0, kb.1], 1e-11);
            }
        }

        // the walker's own quantities at the state just before heelstrike
        let r = stride(&old, &gait, &StrideOptions::default()).unwrap();
        let mut before = vec![0.0; n];
        old.enter(&r.before_impact, &mut before);
        let x = &before;
        let flat = |p: ((f64, f64), (f64, f64), (f64, f64))| {
            vec![p.0.0, p.0.1, p.1.0, p.1.1, p.2.0, p.2.1]
        };
        check(
            &tag("points"),
            &flat(old.points(x)),
            &flat(new.points(x)),
            1e-14,
        );
        let (sa, sb) = (old.swing_contact(x), new.swing_contact(x));
        check(&tag("swing contact"), &[sa.0, sa.1], &[sb.0, sb.1], 1e-14);
        let (sa, sb) = (old.stance_contact(x), new.stance_contact(x));
        check(&tag("stance contact"), &[sa.0, sa.1], &[sb.0, sb.1], 1e-14);
        let (ha, hb) = (old.heelstrike_report(x), new.heelstrike_report(x));
        let report = |h: &_core::models::planar::ImpactReport| {
            vec![
                h.impulse[0],
                h.impulse[1],
                h.stance_knee_impulse,
                h.swing_knee_impulse,
                h.takeoff_speed,
                h.kinetic_before,
                h.kinetic_after,
            ]
        };
        check(&tag("heelstrike report"), &report(&ha), &report(&hb), 1e-12);
        let about = new.swing_contact(x);
        let (ma, mb) = (old.angular_momenta(x, about), new.angular_momenta(x, about));
        check(
            &tag("angular momenta"),
            &[ma.0, ma.1, ma.2],
            &[mb.0, mb.1, mb.2],
            1e-12,
        );
        let (ma, mb) = (old.shank_momenta(x), new.shank_momenta(x));
        check(&tag("shank momenta"), &[ma.0, ma.1], &[mb.0, mb.1], 1e-12);
        assert_eq!(old.beta(), new.beta(), "{name}");
        assert_eq!(old.total_mass(), new.total_mass(), "{name}");
        assert_eq!(old.leg_length(), new.leg_length(), "{name}");
    }
}

#[test]
fn strides_and_their_jacobians_agree() {
    for (name, p, gait) in walkers() {
        let old = PlanarWalker::new(p.clone()).unwrap();
        let new = Walker2D::new(p).unwrap();
        for jacobian in [false, true] {
            let o = StrideOptions {
                jacobian,
                ..Default::default()
            };
            let a = stride(&old, &gait, &o).unwrap();
            let b = stride(&new, &gait, &o).unwrap();
            let tag = |what: &str| format!("{name} (jacobian {jacobian}): {what}");
            assert_eq!(a.status, b.status, "{}", tag("status"));
            if a.status != Status::Ok {
                continue;
            }
            check(&tag("state"), &a.state, &b.state, 1e-13);
            check(&tag("period"), &[a.period], &[b.period], 1e-13);
            let kinds = |r: &_core::hybrid::StrideOutcome| -> Vec<&str> {
                r.events.iter().map(|e| e.kind).collect()
            };
            assert_eq!(kinds(&a), kinds(&b), "{}", tag("events"));
            let times = |r: &_core::hybrid::StrideOutcome| -> Vec<f64> {
                r.events.iter().map(|e| e.time).collect()
            };
            check(&tag("event times"), &times(&a), &times(&b), 1e-13);
            assert_eq!(
                a.rhs_evaluations,
                b.rhs_evaluations,
                "{}",
                tag("evaluations")
            );
            if jacobian {
                check(
                    &tag("stride jacobian"),
                    a.jacobian.as_ref().unwrap(),
                    b.jacobian.as_ref().unwrap(),
                    1e-12,
                );
                check(
                    &tag("period gradient"),
                    a.period_gradient.as_ref().unwrap(),
                    b.period_gradient.as_ref().unwrap(),
                    1e-12,
                );
            }
        }
    }
}

/// The lift's Newton search on the swing foot's height has a trivial root
/// besides the step: the swing leg turned onto the stance leg (both feet on
/// one spot). Near mid-stance the two roots close in on each other and the
/// search from the mirror image used to land on the trivial one or fail
/// (NaN); it must find the step, the legs symmetric about the normal, as
/// the symmetric closed form (q_sw = -q_st - 2 beta) has it, right down to
/// the stance leg at beta from mid-stance (the roots 2e-3 apart).
#[test]
fn the_lift_finds_the_step_not_the_legs_together() {
    for (name, p, gait) in walkers() {
        let old = PlanarWalker::new(p.clone()).unwrap();
        let new = Walker2D::new(p).unwrap();
        let (ns, k) = (old.state_dim(), old.section_dim());
        let mut z = vec![0.0; k];
        old.project(&gait, &mut z);
        let beta = old.beta();
        let mut worst = 0.0f64;
        for i in 0..60 {
            // the stance leg's hip-to-foot line from 0.6 rad ahead of the
            // normal to 0.6 behind, through the degenerate mid-stance
            let line = 0.6 - 1.2 * i as f64 / 59.0;
            z[0] = line - beta;
            let (mut a, mut b) = (vec![0.0; ns], vec![0.0; ns]);
            old.lift(&z, &mut a);
            new.lift(&z, &mut b);
            if line.abs() < 1e-3 {
                continue; // the two roots one (legs together at mid-stance)
            }
            assert!(b[1].is_finite(), "{name}: lift at {line}: {b:?}");
            worst = worst.max((a[1] - b[1]).abs());
            assert!(
                (a[1] - b[1]).abs() < 1e-12,
                "{name}: lift at line {line}: {} vs the symmetric {}",
                b[1],
                a[1]
            );
        }
        println!("{name}: lift worst {worst:.2e}");
    }
}

const REFERENCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/planar_strides.txt");

/// Reference lines of a walker (`tag v0 v1 ...`): per walker, the stride
/// plain and with its Jacobian (state, period, event times, Jacobian,
/// period gradient) and at the state just before heelstrike the points,
/// the heelstrike report, the angular momenta about the swing contact, the
/// shanks' momenta, and in each mode the knee torques at the entered gait.
macro_rules! reference_lines {
    ($make:expr) => {{
        let mut out: Vec<(String, Vec<f64>)> = Vec::new();
        for (name, p, gait) in walkers() {
            let w = $make(p.clone());
            let name = name.replace(' ', "_").replace(',', "");
            for jacobian in [false, true] {
                let o = StrideOptions {
                    jacobian,
                    ..Default::default()
                };
                let r = stride(&w, &gait, &o).unwrap();
                let tag =
                    |q: &str| format!("{name} {} {q}", if jacobian { "jac" } else { "plain" });
                out.push((tag("status"), vec![r.status.code() as f64]));
                out.push((tag("state"), r.state.clone()));
                out.push((tag("period"), vec![r.period]));
                out.push((tag("events"), r.events.iter().map(|e| e.time).collect()));
                if r.status != Status::Ok {
                    continue;
                }
                if jacobian {
                    out.push((tag("jacobian"), r.jacobian.clone().unwrap()));
                    out.push((tag("period_gradient"), r.period_gradient.clone().unwrap()));
                } else {
                    let mut x = vec![0.0; w.dim()];
                    w.enter(&r.before_impact, &mut x);
                    let (h, c1, c2) = w.points(&x);
                    out.push((tag("points"), vec![h.0, h.1, c1.0, c1.1, c2.0, c2.1]));
                    let i = w.heelstrike_report(&x);
                    out.push((
                        tag("heelstrike"),
                        vec![
                            i.impulse[0],
                            i.impulse[1],
                            i.stance_knee_impulse,
                            i.swing_knee_impulse,
                            i.takeoff_speed,
                            i.kinetic_before,
                            i.kinetic_after,
                        ],
                    ));
                    let m = w.angular_momenta(&x, w.swing_contact(&x));
                    out.push((tag("momenta"), vec![m.0, m.1, m.2]));
                    let s = w.shank_momenta(&x);
                    out.push((tag("shank_momenta"), vec![s.0, s.1]));
                    let mut x0 = vec![0.0; w.dim()];
                    w.enter(&gait, &mut x0);
                    for mode in modes(&p) {
                        let k = w.knee_torques(mode, &x0);
                        out.push((tag(&format!("knee_torques_{mode}")), vec![k.0, k.1]));
                    }
                }
            }
        }
        out
    }};
}

/// `PASSIVEWALK_BLESS=1` writes the reference from the hand-written planar
/// walker (once, before its deletion).
#[test]
fn walker2d_matches_the_planar_walker_reference() {
    if std::env::var_os("PASSIVEWALK_BLESS").is_some() {
        common::write_reference(
            REFERENCE,
            &reference_lines!(|p| PlanarWalker::new(p).unwrap()),
        );
        return;
    }
    let now = reference_lines!(|p| Walker2D::new(p).unwrap());
    let text = std::fs::read_to_string(REFERENCE).unwrap();
    let reference: Vec<&str> = text.lines().collect();
    assert_eq!(reference.len(), now.len());
    for (line, (tag, v)) in reference.iter().zip(&now) {
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words[..3].join(" "), *tag);
        let r: Vec<f64> = words[3..].iter().map(|w| w.parse().unwrap()).collect();
        let tol = if tag.ends_with("jacobian") || tag.ends_with("gradient") {
            1e-12
        } else {
            1e-13
        };
        check(tag, &r, v, tol * 10.0);
    }
}
