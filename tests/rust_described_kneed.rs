//! Kneed walkers described as data against the hand-written planar walker:
//! `kneed` writes `Walker2D`'s kneed walker as a description (four
//! bodies, knees held in modes, knee unlock, kneestrike, heelstrike with
//! both knees held); every part of the hybrid system and whole strides must
//! agree. The described state keeps every angle (stance shank, stance
//! thigh, swing thigh, swing shank, then rates); `Walker2D`'s internal
//! state leaves the stance shank out (stance thigh, swing thigh, swing
//! shank, rates) and its section state the swing shank too.
mod common;
use _core::description::{GuardKind, GuardOutcome, HeldJoint};
use _core::hybrid::{HybridModel, Status, StrideOptions, StrideOutcome, stride};
use _core::models::described::{DescribedWalker, kneed, planar, straight_legged};
use _core::models::planar::PlanarParams;
use _core::models::walker2d::{FREE, LOCKED, LOCKED_PRE, Walker2D};
use common::check;

/// Garcia's physical walker in the "lowest-point" reading (bent knee stop
/// k = 0.1708 rad, the foot centre offset forward; SI units, no hip mass).
fn garcia_like() -> PlanarParams {
    PlanarParams::garcia_physical()
}

/// The walkers compared, each with its period-one gait (Walker2D's
/// independent section coordinates: stance thigh angle, both rates).
fn walkers() -> Vec<(&'static str, PlanarParams, [f64; 3])> {
    vec![
        (
            "mcgeer_kneed (knee stop 0)",
            PlanarParams::mcgeer_kneed(0.04),
            [0.3117623412213588, -0.367128843567981, -0.17453635315441537],
        ),
        (
            "garcia-like (bent knee stop, foot offset)",
            garcia_like(),
            [0.1533832310093537, -1.072516768594821, -0.7058003661199918],
        ),
        (
            "mcgeer_kneed, lock_knees",
            PlanarParams {
                lock_knees: true,
                ..PlanarParams::mcgeer_kneed(0.04)
            },
            [
                0.3188368171024227,
                -0.3653174182188103,
                -0.16278541136585098,
            ],
        ),
    ]
}

/// A walker with a hip spring and damper and a bent stop (vector fields).
fn sprung() -> PlanarParams {
    PlanarParams {
        knee_stop: 0.08,
        hip_stiffness: 0.3,
        hip_damping: 0.05,
        ..PlanarParams::mcgeer_kneed(-0.02)
    }
}

fn pair(p: &PlanarParams) -> (Walker2D, DescribedWalker) {
    let w = Walker2D::new(p.clone()).unwrap();
    let d = DescribedWalker::new(kneed(p).unwrap()).unwrap();
    (w, d)
}

/// (planar mode, described mode name) pairs of a walker.
fn modes(p: &PlanarParams) -> Vec<(usize, &'static str)> {
    if p.lock_knees {
        vec![(LOCKED, "knees_locked")]
    } else {
        vec![
            (LOCKED_PRE, "knee_locked"),
            (FREE, "knee_free"),
            (LOCKED, "knee_relocked"),
        ]
    }
}

/// Walker2D's internal state -> the described state (the stance shank
/// at the stance thigh + stop, turning with it).
fn embed(x: &[f64], stop: f64) -> [f64; 8] {
    [x[0] + stop, x[0], x[1], x[2], x[3], x[3], x[4], x[5]]
}

/// d embed / d x (8 x 6).
fn embed_jacobian() -> Vec<f64> {
    let rows: [usize; 8] = [0, 0, 1, 2, 3, 3, 4, 5];
    let mut e = vec![0.0; 48];
    for (i, &j) in rows.iter().enumerate() {
        e[i * 6 + j] = 1.0;
    }
    e
}

/// The described state -> Walker2D's internal state.
const PICK: [usize; 6] = [1, 2, 3, 5, 6, 7];
/// The described state -> Walker2D's section state.
const PICK_SECTION: [usize; 4] = [1, 2, 5, 6];

fn pick(x: &[f64], idx: &[usize]) -> Vec<f64> {
    idx.iter().map(|&i| x[i]).collect()
}

/// a (r x k) b (k x c).
fn mul(a: &[f64], b: &[f64], r: usize, k: usize, c: usize) -> Vec<f64> {
    let mut o = vec![0.0; r * c];
    for i in 0..r {
        for j in 0..c {
            o[i * c + j] = (0..k).map(|l| a[i * k + l] * b[l * c + j]).sum();
        }
    }
    o
}

/// Rows `idx` of an (n x c) matrix.
fn rows(a: &[f64], idx: &[usize], c: usize) -> Vec<f64> {
    idx.iter()
        .flat_map(|&i| a[i * c..(i + 1) * c].iter().copied())
        .collect()
}

/// States off the section in `mode` (Walker2D's internal state): mid
/// swing; with the swing knee held, its shank at the stop turning with the thigh.
fn states(p: &PlanarParams, mode: usize) -> Vec<[f64; 6]> {
    let base: [[f64; 6]; 3] = [
        [0.21, -0.15, -0.32, -0.35, 0.6, -0.1],
        [-0.25, 0.3, 0.2, -1.1, -0.2, 0.4],
        [0.05, 0.02, -0.6, -0.01, 0.3, -1.4],
    ];
    base.iter()
        .map(|s| {
            let mut x = *s;
            if mode != FREE {
                x[2] = x[1] + p.knee_stop;
                x[5] = x[4];
            }
            x
        })
        .collect()
}

#[test]
fn the_vector_field_and_its_jacobian_agree_in_each_mode() {
    let mut all = walkers();
    all.push(("hip spring, damper, bent stop", sprung(), [0.0; 3]));
    for (name, p, _) in all {
        let (w, d) = pair(&p);
        assert!(d.has_closed_form(), "{name}");
        for (pm, dm) in modes(&p) {
            let m = d.mode_index(dm).unwrap();
            for x in states(&p, pm) {
                let xd = embed(&x, p.knee_stop);
                let mut fa = [0.0; 6];
                w.rhs(pm, &x, &mut fa);
                let mut fb = [0.0; 8];
                d.rhs(m, &xd, &mut fb);
                check(
                    &format!("{name}, {dm}: vector field"),
                    &fa,
                    &pick(&fb, &PICK),
                    1e-13,
                );
                // the held bodies move with their parents
                assert_eq!(fb[4], fb[5]);
                let mut ja = vec![0.0; 36];
                w.rhs_jacobian(pm, &x, &mut ja);
                let mut jb = vec![0.0; 64];
                d.rhs_jacobian(m, &xd, &mut jb);
                let jb = rows(&mul(&jb, &embed_jacobian(), 8, 8, 6), &PICK, 6);
                check(
                    &format!("{name}, {dm}: vector field jacobian"),
                    &ja,
                    &jb,
                    1e-12,
                );
                // the described walker's closed form against its recursive passes
                let (rec, closed) = d.accelerations_both_in(m, &xd);
                check(
                    &format!("{name}, {dm}: closed form vs recursive"),
                    &rec,
                    &closed.unwrap(),
                    1e-13,
                );
            }
        }
    }
}

#[test]
fn guards_and_their_gradients_agree() {
    let mut all = walkers();
    all.push(("hip spring, damper, bent stop", sprung(), [0.0; 3]));
    for (name, p, _) in all {
        let (w, d) = pair(&p);
        for (pm, dm) in modes(&p) {
            let m = d.mode_index(dm).unwrap();
            let ga = w.guards(pm);
            let gb = d.guards(m);
            assert_eq!(ga.len(), gb.len(), "{name}, {dm}");
            for (a, b) in ga.iter().zip(gb) {
                assert_eq!(a.kind, b.kind, "{name}, {dm}");
                assert_eq!(a.direction, b.direction, "{name}, {dm}");
                assert_eq!(w.transition(pm, a.id), {
                    // the planar modes' numbers against the described ones'
                    match d.transition(m, b.id) {
                        _core::hybrid::Transition::Continue { mode } => {
                            let target = &d.description().modes[mode].name;
                            let pmode = modes(&p).iter().find(|(_, n)| n == target).unwrap().0;
                            _core::hybrid::Transition::Continue { mode: pmode }
                        }
                        t => t,
                    }
                });
                for x in states(&p, pm) {
                    let xd = embed(&x, p.knee_stop);
                    let va = w.guard(pm, a.id, &x);
                    let vb = d.guard(m, b.id, &xd);
                    check(
                        &format!("{name}, {dm}: guard {}", a.kind),
                        &[va],
                        &[vb],
                        1e-13,
                    );
                    let mut g1 = [0.0; 6];
                    w.guard_gradient(pm, a.id, &x, &mut g1);
                    let mut g2 = [0.0; 8];
                    d.guard_gradient(m, b.id, &xd, &mut g2);
                    let g2 = mul(&g2, &embed_jacobian(), 1, 8, 6);
                    check(
                        &format!("{name}, {dm}: guard gradient {}", a.kind),
                        &g1,
                        &g2,
                        1e-12,
                    );
                    assert_eq!(
                        w.guard_accepts(pm, a.id, &x),
                        d.guard_accepts(m, b.id, &xd),
                        "{name}, {dm}: {} accepted",
                        a.kind
                    );
                }
            }
        }
    }
}

#[test]
fn the_initial_mode_agrees() {
    // the swing knee stays held while its stop pushes, else the stride
    // starts with the knee unlocking
    let p = sprung();
    let (w, d) = pair(&p);
    let mut seen = [false; 2];
    for x in states(&p, LOCKED).iter().chain(&states(&p, LOCKED_PRE)) {
        for s in [-2.0, -0.5, 0.5, 2.0] {
            let mut x = *x;
            x[3] *= s;
            let a = w.initial_mode(&x);
            let b = d.initial_mode(&embed(&x, p.knee_stop));
            let name = &d.description().modes[b].name;
            let expect = if a == LOCKED_PRE {
                "knee_locked"
            } else {
                "knee_free"
            };
            assert_eq!(name, expect);
            seen[usize::from(a == FREE)] = true;
        }
    }
    assert_eq!(seen, [true, true], "both starts seen");
}

#[test]
fn each_impact_map_and_its_jacobian_agree() {
    for (name, p, _) in walkers() {
        let (w, d) = pair(&p);
        for (pm, dm) in modes(&p) {
            let m = d.mode_index(dm).unwrap();
            for (a, b) in w.guards(pm).iter().zip(d.guards(m)) {
                if !matches!(&*a.kind, "heelstrike" | "kneestrike") {
                    continue;
                }
                for x in states(&p, pm) {
                    let xd = embed(&x, p.knee_stop);
                    let mut oa = [0.0; 6];
                    w.reset(pm, a.id, &x, &mut oa);
                    let mut ob = [0.0; 8];
                    d.reset(m, b.id, &xd, &mut ob);
                    check(
                        &format!("{name}, {dm}: {}", a.kind),
                        &oa,
                        &pick(&ob, &PICK),
                        1e-12,
                    );
                    let mut ja = vec![0.0; 36];
                    w.reset_jacobian(pm, a.id, &x, &mut ja);
                    let mut jb = vec![0.0; 64];
                    d.reset_jacobian(m, b.id, &xd, &mut jb);
                    let jb = rows(&mul(&jb, &embed_jacobian(), 8, 8, 6), &PICK, 6);
                    check(
                        &format!("{name}, {dm}: {} jacobian", a.kind),
                        &ja,
                        &jb,
                        1e-12,
                    );
                }
            }
        }
    }
}

/// Walker2D's section state -> the described state, and its Jacobian
/// (8 x 4): the swing shank at the stop, the stance shank likewise.
fn from_section(x: &[f64], stop: f64) -> [f64; 8] {
    embed(&[x[0], x[1], x[1] + stop, x[2], x[3], x[3]], stop)
}

/// The stride Jacobian and period gradient of `Walker2D` (`a`, in its
/// section state of `pick.len()` entries) against the described walker's
/// (`b`, 8 entries), carried into the same coordinates: `embed` maps the
/// section state into the described state, `pick` picks it back out.
fn check_section_jacobians(
    name: &str,
    a: &StrideOutcome,
    b: &StrideOutcome,
    embed: &[f64],
    pick: &[usize],
) {
    let k = pick.len();
    let jb = rows(&mul(b.jacobian.as_ref().unwrap(), embed, 8, 8, k), pick, k);
    check(
        &format!("{name}: stride jacobian"),
        a.jacobian.as_ref().unwrap(),
        &jb,
        1e-10,
    );
    let gb = mul(b.period_gradient.as_ref().unwrap(), embed, 1, 8, k);
    check(
        &format!("{name}: period gradient"),
        a.period_gradient.as_ref().unwrap(),
        &gb,
        1e-10,
    );
}

fn from_section_jacobian() -> Vec<f64> {
    let rows: [usize; 8] = [0, 0, 1, 1, 2, 2, 3, 3];
    let mut e = vec![0.0; 32];
    for (i, &j) in rows.iter().enumerate() {
        e[i * 4 + j] = 1.0;
    }
    e
}

#[test]
fn lift_and_project_agree() {
    for (name, p, z) in walkers() {
        let (w, d) = pair(&p);
        assert_eq!(d.section_dim(), w.section_dim(), "{name}");
        let mut xa = [0.0; 4];
        w.lift(&z, &mut xa);
        // the described section coordinates: the stance shank's angle (the
        // thigh's + stop) and both rates
        let zd = [z[0] + p.knee_stop, z[1], z[2]];
        let mut xb = [0.0; 8];
        d.lift(&zd, &mut xb);
        check(
            &format!("{name}: lift"),
            &from_section(&xa, p.knee_stop),
            &xb,
            1e-12,
        );
        let mut pb = [0.0; 3];
        d.project(&xb, &mut pb);
        check(&format!("{name}: project"), &zd, &pb, 0.0);
        let mut la = vec![0.0; 12];
        w.lift_jacobian(&z, &mut la);
        let mut lb = vec![0.0; 24];
        d.lift_jacobian(&zd, &mut lb);
        check(
            &format!("{name}: lift jacobian"),
            &mul(&from_section_jacobian(), &la, 8, 4, 3),
            &lb,
            1e-12,
        );
        let mut pj = vec![0.0; 24];
        d.project_jacobian(&xb, &mut pj);
        let mut pz = [0.0; 3];
        let pjv = mul(&pj, &xb, 3, 8, 1);
        pz.copy_from_slice(&pjv);
        check(&format!("{name}: project jacobian"), &pz, &pb, 0.0);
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
    for (name, p, z) in walkers() {
        let (w, d) = pair(&p);
        let mut x0 = [0.0; 4];
        w.lift(&z, &mut x0);
        let a = stride(&w, &x0, &o).unwrap();
        let xd = from_section(&x0, p.knee_stop);
        let b = stride(&d, &xd, &o).unwrap();
        assert_eq!(a.status, Status::Ok, "{name}: {:?}", a.status);
        assert_eq!(b.status, Status::Ok, "{name}: {:?}", b.status);
        let ka: Vec<&str> = a.events.iter().map(|e| &*e.kind).collect();
        let kb: Vec<&str> = b.events.iter().map(|e| &*e.kind).collect();
        assert_eq!(ka, kb, "{name}");
        println!("{name}: events {kb:?}");
        check(
            &format!("{name}: stride state"),
            &a.state,
            &pick(&b.state, &PICK_SECTION),
            1e-12,
        );
        check(&format!("{name}: period"), &[a.period], &[b.period], 1e-12);
        for (ea, eb) in a.events.iter().zip(&b.events) {
            check(
                &format!("{name}: {} time", ea.kind),
                &[ea.time],
                &[eb.time],
                1e-12,
            );
        }
        check_section_jacobians(name, &a, &b, &from_section_jacobian(), &PICK_SECTION);
        // from the described walker's own lift of the same coordinates
        let zd = [z[0] + p.knee_stop, z[1], z[2]];
        let mut xl = [0.0; 8];
        d.lift(&zd, &mut xl);
        let c = stride(&d, &xl, &o).unwrap();
        assert_eq!(c.status, Status::Ok, "{name}");
        check(
            &format!("{name}: stride from its own lift"),
            &a.state,
            &pick(&c.state, &PICK_SECTION),
            1e-12,
        );
        check(
            &format!("{name}: period from its own lift"),
            &[a.period],
            &[c.period],
            1e-12,
        );
    }
}

#[test]
fn energy_is_conserved_during_each_swing_phase() {
    for (name, p, z) in walkers() {
        let (w, d) = pair(&p);
        let mut x0 = [0.0; 4];
        w.lift(&z, &mut x0);
        let xd = from_section(&x0, p.knee_stop);
        let o = StrideOptions {
            rtol: 1e-13,
            atol: 1e-13,
            record: true,
            ..Default::default()
        };
        let r = stride(&d, &xd, &o).unwrap();
        assert_eq!(r.status, Status::Ok, "{name}");
        // the phases between events: the energy of each is constant
        let mut start = 0.0;
        for ev in &r.events {
            let rows: Vec<usize> = (0..r.times.len())
                .filter(|&k| r.times[k] >= start && r.times[k] < ev.time - 1e-9)
                .collect();
            let mode = |k: usize| d.initial_mode(&r.states[8 * k..8 * k + 8]);
            let e: Vec<f64> = rows
                .iter()
                .map(|&k| d.energy(mode(k), &r.states[8 * k..8 * k + 8]))
                .collect();
            let drift = e.iter().map(|v| (v - e[0]).abs()).fold(0.0, f64::max);
            println!(
                "{name}: energy drift before {} {drift:.3e} (of {:.4}, {} samples)",
                ev.kind,
                e[0],
                e.len()
            );
            assert!(e.len() > 2 && drift < 1e-10 * e[0].abs().max(1.0), "{name}");
            start = ev.time + 1e-9;
        }
        // and the same energy as Walker2D's
        for (pm, dm) in modes(&p) {
            let m = d.mode_index(dm).unwrap();
            for x in states(&p, pm) {
                let ea = w.energy(pm, &x);
                let eb = d.energy(m, &embed(&x, p.knee_stop));
                check(&format!("{name}, {dm}: energy"), &[ea], &[eb], 1e-13);
                // dE/dt along the vector field is 0
                let xd = embed(&x, p.knee_stop);
                let mut f = [0.0; 8];
                d.rhs(m, &xd, &mut f);
                let h = 1e-5;
                let at = |s: f64| {
                    let y: Vec<f64> = xd.iter().zip(&f).map(|(a, b)| a + s * b).collect();
                    d.energy(m, &y)
                };
                let rate = (at(h) - at(-h)) / (2.0 * h);
                assert!(rate.abs() < 1e-8, "{name}, {dm}: energy rate {rate:e}");
            }
        }
    }
}

#[test]
fn angular_momenta_are_conserved_through_kneestrike_and_heelstrike() {
    for (name, p, _) in walkers() {
        let (_, d) = pair(&p);
        let swing = ["swing_thigh", "swing_shank"];
        if !p.lock_knees {
            // kneestrike: the knee's impulse is internal to the swing leg and
            // the hip is free, so the swing leg's momentum about the hip is
            // conserved, and the whole walker's about the stance contact
            let m = d.mode_index("knee_free").unwrap();
            let id = d
                .guards(m)
                .iter()
                .find(|g| g.kind == "kneestrike")
                .unwrap()
                .id;
            for x in states(&p, FREE) {
                let x = embed(&x, p.knee_stop);
                let mut xp = [0.0; 8];
                d.reset(m, id, &x, &mut xp);
                let hip = d.point(&x, "hip").unwrap();
                let c = d.contact_point(&x, "stance_foot").unwrap();
                let (a0, a1) = (
                    d.angular_momentum_of(&x, hip, &swing).unwrap(),
                    d.angular_momentum_of(&xp, hip, &swing).unwrap(),
                );
                let (b0, b1) = (d.angular_momentum(&x, c), d.angular_momentum(&xp, c));
                println!(
                    "{name}: kneestrike, swing leg about the hip {:.3e}, whole about the stance contact {:.3e}",
                    (a0 - a1).abs(),
                    (b0 - b1).abs()
                );
                assert!((a0 - a1).abs() < 1e-13 * a0.abs().max(1.0), "{name}");
                assert!((b0 - b1).abs() < 1e-13 * b0.abs().max(1.0), "{name}");
                // the swing knee is locked after it
                assert_eq!(xp[6], xp[7]);
                assert!(d.kinetic_energy(m, &xp) < d.kinetic_energy(m, &x));
            }
        }
        // heelstrike with both knees held: the whole walker about the new contact
        let (_, dm) = *modes(&p).last().unwrap();
        let m = d.mode_index(dm).unwrap();
        for x in states(&p, LOCKED) {
            let mut x = embed(&x, p.knee_stop);
            x[0] = x[1] + p.knee_stop;
            x[2] = -0.4;
            x[3] = x[2] + p.knee_stop;
            let mut xp = [0.0; 8];
            d.reset(m, 0, &x, &mut xp);
            let before = d.angular_momentum(&x, d.contact_point(&x, "swing_foot").unwrap());
            let after = d.angular_momentum(&xp, d.contact_point(&xp, "stance_foot").unwrap());
            let diff = (before - after).abs();
            println!("{name}: heelstrike, angular momentum about the new contact {diff:.3e}");
            assert!(diff < 1e-12 * before.abs().max(1.0), "{name}");
            assert!(d.kinetic_energy(m, &xp) < d.kinetic_energy(m, &x));
        }
    }
}

#[test]
fn a_bad_kneed_description_names_the_field() {
    let good = kneed(&PlanarParams::mcgeer_kneed(0.04)).unwrap();
    let expect = |d: _core::description::Description, field: &str| {
        let e = DescribedWalker::new(d).unwrap_err().to_string();
        assert!(e.starts_with(&format!("{field}:")), "{field}: got {e}");
    };
    let mut d = good.clone();
    d.modes[0].held[1].joint = "stance_shank".into();
    expect(d, "modes[0].held[1].joint");
    let mut d = good.clone();
    d.modes[0].held[1].joint = "stance_thigh".into();
    expect(d, "modes[0].held[1].joint");
    let mut d = good.clone();
    d.modes[0].held[0].angle = f64::NAN;
    expect(d, "modes[0].held[0].angle");
    let mut d = good.clone();
    d.modes[0].guards[2].kind = GuardKind::HoldingTorque {
        joint: "swing_thigh".into(),
        sign: -1.0,
    };
    expect(d, "modes[0].guards[2].kind.joint");
    let mut d = good.clone();
    d.modes[0].guards[2].kind = GuardKind::HoldingTorque {
        joint: "swing_shank".into(),
        sign: 2.0,
    };
    expect(d, "modes[0].guards[2].kind.sign");
    let mut d = good.clone();
    d.modes[1].guards[0].kind = GuardKind::JointAtStop {
        joint: "stance_thigh".into(),
        stop: 0.0,
    };
    expect(d, "modes[1].guards[0].kind.joint");
    let mut d = good.clone();
    d.modes[1].guards[0].kind = GuardKind::JointAtStop {
        joint: "swing_shank".into(),
        stop: f64::INFINITY,
    };
    expect(d, "modes[1].guards[0].kind.stop");
    let mut d = good.clone();
    d.modes[1].guards[0].outcome = GuardOutcome::Continue {
        mode: "double support".into(),
        lock: Some("swing_shank".into()),
    };
    expect(d, "modes[1].guards[0].outcome.mode");
    let mut d = good.clone();
    d.modes[1].guards[0].outcome = GuardOutcome::Continue {
        mode: "knee_relocked".into(),
        lock: Some("stance_thigh".into()),
    };
    expect(d, "modes[1].guards[0].outcome.lock");
    let mut d = good.clone();
    d.modes[1].guards[0].outcome = GuardOutcome::Continue {
        mode: "knee_relocked".into(),
        lock: Some("hip".into()),
    };
    expect(d, "modes[1].guards[0].outcome.lock");
    let mut d = good.clone();
    d.modes[1].guards[0].outcome = GuardOutcome::Continue {
        mode: "knee_relocked".into(),
        lock: None,
    };
    expect(d, "modes[1].guards[0].outcome.mode");
    let mut d = good.clone();
    d.modes[0].guards[2].outcome = GuardOutcome::Continue {
        mode: "knee_locked".into(),
        lock: None,
    };
    expect(d, "modes[0].guards[2].outcome.mode");
    let mut d = good.clone();
    d.impacts[0].held.push("stance_shank".into());
    expect(d, "impacts[0].held[2]");
    let mut d = good.clone();
    d.modes[0].held.push(HeldJoint {
        joint: "swing_thigh".into(),
        angle: 0.0,
    });
    expect(d, "section.removes");
    // `planar` picks the builder
    let goswami = PlanarParams::compass_goswami(0.05);
    assert_eq!(
        planar(&goswami).unwrap(),
        straight_legged(&goswami).unwrap()
    );
    assert_eq!(planar(&PlanarParams::mcgeer_kneed(0.04)).unwrap(), good);
    // what the builder refuses
    let e = kneed(&PlanarParams::compass_goswami(0.05))
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("shank:"), "{e}");
    // the release rule's fields
    let rel = kneed(&PlanarParams {
        release_swing_knee: true,
        ..PlanarParams::mcgeer_kneed(0.04)
    })
    .unwrap();
    assert!(DescribedWalker::new(rel.clone()).is_ok());
    let mut d = rel.clone();
    d.impacts[0].release.as_mut().unwrap().joint = "swing_thigh".into();
    expect(d, "impacts[0].release.joint");
    let mut d = rel.clone();
    d.impacts[0].release.as_mut().unwrap().sign = 0.0;
    expect(d, "impacts[0].release.sign");
    let mut d = rel.clone();
    d.section.free_rates[0] = "swing_thigh".into();
    expect(d, "section.free_rates[0]");
    let mut d = rel.clone();
    d.modes[1].guards.remove(0);
    d.modes[1].guards[0].name = "early".into();
    expect(d, "section.free_rates[0]");
}

/// The released walkers (the thesis's heelstrike) with their gaits
/// (Walker2D's section coordinates: stance thigh angle, stance and
/// swing thigh rates, swing shank rate).
fn released() -> Vec<(&'static str, PlanarParams, [f64; 4])> {
    vec![
        (
            "mcgeer_kneed, release_swing_knee",
            PlanarParams {
                release_swing_knee: true,
                ..PlanarParams::mcgeer_kneed(0.04)
            },
            [
                0.306535921175152,
                -0.3654501775849736,
                0.039450789026096646,
                -0.6265354936283932,
            ],
        ),
        (
            "garcia-like, release_swing_knee",
            PlanarParams {
                release_swing_knee: true,
                ..garcia_like()
            },
            [
                0.1449099915801774,
                -1.0167162982318163,
                -0.23022351471424632,
                -1.452506826475777,
            ],
        ),
    ]
}

/// A released walker's section state (5) -> the described state.
fn from_section5(x: &[f64], stop: f64) -> [f64; 8] {
    embed(&[x[0], x[1], x[1] + stop, x[2], x[3], x[4]], stop)
}

fn from_section5_jacobian() -> Vec<f64> {
    let rows: [usize; 8] = [0, 0, 1, 1, 2, 2, 3, 4];
    let mut e = vec![0.0; 40];
    for (i, &j) in rows.iter().enumerate() {
        e[i * 5 + j] = 1.0;
    }
    e
}

const PICK_SECTION5: [usize; 5] = [1, 2, 5, 6, 7];

#[test]
fn released_walkers_agree() {
    // integrated at 1e-13: the described state has 8 entries to
    // Walker2D's 6, so the RMS error norm and the steps differ; at 1e-12
    // McGeer's released stride differs by 9.4e-12 (1.4e-13 at 1e-13)
    let o = StrideOptions {
        jacobian: true,
        rtol: 1e-13,
        atol: 1e-13,
        ..Default::default()
    };
    for (name, p, z) in released() {
        let (w, d) = pair(&p);
        assert_eq!(d.section_dim(), w.section_dim(), "{name}");
        // lift and project: the swing shank's rate is a section coordinate
        let mut xa = [0.0; 5];
        w.lift(&z, &mut xa);
        let zd = [z[0] + p.knee_stop, z[1], z[2], z[3]];
        let mut xb = [0.0; 8];
        d.lift(&zd, &mut xb);
        check(
            &format!("{name}: lift"),
            &from_section5(&xa, p.knee_stop),
            &xb,
            1e-12,
        );
        let mut pb = [0.0; 4];
        d.project(&xb, &mut pb);
        check(&format!("{name}: project"), &zd, &pb, 0.0);
        let mut la = vec![0.0; 20];
        w.lift_jacobian(&z, &mut la);
        let mut lb = vec![0.0; 32];
        d.lift_jacobian(&zd, &mut lb);
        check(
            &format!("{name}: lift jacobian"),
            &mul(&from_section5_jacobian(), &la, 8, 5, 4),
            &lb,
            1e-12,
        );
        // whole strides
        let a = stride(&w, &xa, &o).unwrap();
        let xd = from_section5(&xa, p.knee_stop);
        let b = stride(&d, &xd, &o).unwrap();
        assert_eq!(a.status, Status::Ok, "{name}: {:?}", a.status);
        assert_eq!(b.status, Status::Ok, "{name}: {:?}", b.status);
        let ka: Vec<&str> = a.events.iter().map(|e| &*e.kind).collect();
        let kb: Vec<&str> = b.events.iter().map(|e| &*e.kind).collect();
        assert_eq!(ka, kb, "{name}");
        println!("{name}: events {kb:?}");
        check(
            &format!("{name}: stride state"),
            &a.state,
            &pick(&b.state, &PICK_SECTION5),
            1e-12,
        );
        check(&format!("{name}: period"), &[a.period], &[b.period], 1e-12);
        check_section_jacobians(name, &a, &b, &from_section5_jacobian(), &PICK_SECTION5);
        // the heelstrike at the gait releases the new swing knee
        let before = &a.before_impact;
        let rep = w.heelstrike_report(&w_internal(before, p.knee_stop));
        assert_eq!(rep.swing_knee_impulse, 0.0, "{name}: released");
        // the heelstrike map and its Jacobian there and at nearby states,
        // and the shank's momentum about its free knee through it
        let m = d.mode_index("knee_relocked").unwrap();
        let xi = w_internal(before, p.knee_stop);
        for s in [1.0, 0.9, 1.1] {
            let mut x = xi;
            x[3] *= s;
            let xd = embed(&x, p.knee_stop);
            let mut oa = [0.0; 6];
            w.reset(LOCKED, 0, &x, &mut oa);
            let mut ob = [0.0; 8];
            d.reset(m, 0, &xd, &mut ob);
            check(
                &format!("{name}: released heelstrike"),
                &oa,
                &pick(&ob, &PICK),
                1e-12,
            );
            let mut ja = vec![0.0; 36];
            w.reset_jacobian(LOCKED, 0, &x, &mut ja);
            let mut jb = vec![0.0; 64];
            d.reset_jacobian(m, 0, &xd, &mut jb);
            let jb = rows(&mul(&jb, &embed_jacobian(), 8, 8, 6), &PICK, 6);
            check(
                &format!("{name}: released heelstrike jacobian"),
                &ja,
                &jb,
                1e-12,
            );
            let k0 = d.point(&xd, "stance_knee").unwrap();
            let h0 = d.angular_momentum_of(&xd, k0, &["stance_shank"]).unwrap();
            let k1 = d.point(&ob, "swing_knee").unwrap();
            let h1 = d.angular_momentum_of(&ob, k1, &["swing_shank"]).unwrap();
            println!(
                "{name}: released shank about its knee {h0:.6} -> {h1:.6}, difference {:.3e}",
                (h0 - h1).abs()
            );
            assert!((h0 - h1).abs() < 1e-12 * h0.abs().max(1.0), "{name}");
        }
        // entering: a swing shank turning into its stop locks at once, one
        // turning away starts with the knee free
        for r in [z[2] - 0.3, z[2] + 0.3, z[2]] {
            let x5 = [xa[0], xa[1], xa[2], xa[3], r];
            let mut ea = [0.0; 6];
            w.enter(&x5, &mut ea);
            let xd = from_section5(&x5, p.knee_stop);
            let mut eb = [0.0; 8];
            d.enter(&xd, &mut eb);
            check(&format!("{name}: enter"), &ea, &pick(&eb, &PICK), 1e-12);
            let mut ja = vec![0.0; 30];
            w.enter_jacobian(&x5, &mut ja);
            let mut jb = vec![0.0; 64];
            d.enter_jacobian(&xd, &mut jb);
            let jb = rows(&mul(&jb, &from_section5_jacobian(), 8, 8, 5), &PICK, 5);
            check(&format!("{name}: enter jacobian"), &ja, &jb, 1e-12);
            let ma = w.initial_mode(&ea);
            let mb = d.initial_mode(&eb);
            let names = ["knee_locked", "knee_free", "knee_relocked"];
            assert_eq!(names[ma], d.description().modes[mb].name, "{name}");
        }
    }
}

/// A released walker's section state (5) -> its internal state (6), the
/// swing shank at the stop.
fn w_internal(x: &[f64], stop: f64) -> [f64; 6] {
    [x[0], x[1], x[1] + stop, x[2], x[3], x[4]]
}

#[test]
fn a_stride_through_knee_unlock_agrees() {
    // no gait of these walkers starts with the swing knee's stop pushing
    // (each starts with the knee already unlocking); from this state the
    // sprung walker's stop pushes at first, then the knee unlocks, strikes,
    // and the walker falls (the swing leg thrown back too fast); at 1e-13
    // (at 1e-12 the integrators' steps differ: 2.7e-12 in the kneestrike time)
    let o = StrideOptions {
        rtol: 1e-13,
        atol: 1e-13,
        ..Default::default()
    };
    let p = sprung();
    let (w, d) = pair(&p);
    let mut x0 = [0.0; 4];
    w.lift(&[0.1, -0.05, 2.0], &mut x0);
    let a = stride(&w, &x0, &o).unwrap();
    let b = stride(&d, &from_section(&x0, p.knee_stop), &o).unwrap();
    let ka: Vec<&str> = a.events.iter().map(|e| &*e.kind).collect();
    let kb: Vec<&str> = b.events.iter().map(|e| &*e.kind).collect();
    assert_eq!(ka, ["knee unlock", "kneestrike", "fall"]);
    assert_eq!(ka, kb);
    assert_eq!(a.status, b.status);
    assert_eq!(a.status, Status::Fell("hip reached the ground".to_string()));
    for (ea, eb) in a.events.iter().zip(&b.events) {
        check(
            &format!("through knee unlock: {} time", ea.kind),
            &[ea.time],
            &[eb.time],
            1e-12,
        );
    }
    check(
        "through knee unlock: state at the fall",
        &a.state,
        &pick(&b.state, &PICK_SECTION),
        1e-12,
    );
}

#[test]
fn rewired_kneed_descriptions_never_panic() {
    // every joint-naming field of the kneed descriptions pointed at every
    // body (and a missing one): an error naming a field, or a walker whose
    // every part runs (NaN allowed, no panic)
    let bodies = [
        "stance_shank",
        "stance_thigh",
        "swing_thigh",
        "swing_shank",
        "pelvis",
    ];
    let mut built = 0;
    let mut refused = 0;
    for release in [false, true] {
        let good = kneed(&PlanarParams {
            release_swing_knee: release,
            ..PlanarParams::mcgeer_kneed(0.04)
        })
        .unwrap();
        let mut variants = Vec::new();
        for b in bodies {
            for m in 0..good.modes.len() {
                for h in 0..good.modes[m].held.len() {
                    let mut d = good.clone();
                    d.modes[m].held[h].joint = b.into();
                    variants.push(d);
                }
                for g in 0..good.modes[m].guards.len() {
                    let mut d = good.clone();
                    match &mut d.modes[m].guards[g].kind {
                        GuardKind::JointAtStop { joint, .. }
                        | GuardKind::HoldingTorque { joint, .. } => *joint = b.into(),
                        _ => continue,
                    }
                    variants.push(d);
                    let mut d = good.clone();
                    if let GuardOutcome::Continue { lock, .. } = &mut d.modes[m].guards[g].outcome {
                        *lock = Some(b.into());
                        variants.push(d);
                    }
                }
            }
            for h in 0..good.impacts[0].held.len() {
                let mut d = good.clone();
                d.impacts[0].held[h] = b.into();
                variants.push(d);
            }
            if release {
                let mut d = good.clone();
                d.impacts[0].release.as_mut().unwrap().joint = b.into();
                variants.push(d);
                let mut d = good.clone();
                d.section.free_rates[0] = b.into();
                variants.push(d);
            }
            let mut d = good.clone();
            d.section.removes = b.into();
            variants.push(d);
        }
        for d in variants {
            match DescribedWalker::new(d) {
                Err(_) => refused += 1,
                Ok(w) => {
                    built += 1;
                    let x = embed(&[0.21, -0.15, -0.32, -0.35, 0.6, -0.1], 0.0);
                    let mut o = [0.0; 8];
                    let mut j = vec![0.0; 64];
                    for m in 0..w.modes() {
                        w.rhs(m, &x, &mut o);
                        w.rhs_jacobian(m, &x, &mut j);
                        for g in w.guards(m) {
                            w.guard(m, g.id, &x);
                            w.reset(m, g.id, &x, &mut o);
                            w.reset_jacobian(m, g.id, &x, &mut j);
                        }
                    }
                    let k = w.section_dim();
                    let mut xl = vec![0.0; 8];
                    w.lift(&vec![0.1; k], &mut xl);
                    w.enter(&x, &mut o);
                    w.initial_mode(&x);
                }
            }
        }
    }
    println!("rewired descriptions: {built} built, {refused} refused");
    assert!(built > 0 && refused > 0);
}
