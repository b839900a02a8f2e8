//! The planar walker on the multibody core against the hand-unrolled one it
//! replaces: right-hand sides, their Jacobians, guards, impact maps, knee
//! torques, energies, momenta and whole strides agree to 1e-13.
use _core::hybrid::{HybridModel, StrideOptions, stride};
use _core::models::planar::{
    FALL, FREE, HEELSTRIKE, KNEE_UNLOCK, KNEESTRIKE, LOCKED, LOCKED_PRE, PlanarParams,
    PlanarWalker, Segment,
};
use _core::models::planar_legacy as legacy;

fn seg(mass: f64, gyration: f64, length: f64, com: f64, com_offset: f64) -> Segment {
    Segment {
        mass,
        gyration,
        length,
        com,
        com_offset,
    }
}

fn cases() -> Vec<PlanarParams> {
    let mcgeer = PlanarParams::mcgeer_kneed(0.04);
    vec![
        PlanarParams {
            hip_stiffness: 0.3,
            hip_damping: 0.05,
            ..mcgeer.clone()
        },
        PlanarParams {
            knee_stop: 0.05,
            hip_mass: 0.4,
            thigh: seg(0.2, 0.1, 0.45, 0.18, 0.02),
            shank: Some(seg(0.1, 0.15, 0.55, 0.25, -0.03)),
            foot_radius: 0.15,
            foot_offset: -0.02,
            ..mcgeer.clone()
        },
        PlanarParams {
            shank: None,
            thigh: seg(0.3, 0.3, 1.0, 0.4, 0.01),
            foot_radius: 0.3,
            foot_offset: 0.03,
            hip_stiffness: 0.2,
            ..mcgeer.clone()
        },
        PlanarParams {
            shank: None,
            thigh: seg(5.0, 0.0, 1.0, 0.5, 0.0),
            hip_mass: 10.0,
            gravity: 9.81,
            foot_radius: 0.0,
            foot_offset: 0.0,
            slope: 3f64.to_radians(),
            ..mcgeer
        },
    ]
}

fn states(kneed: bool) -> Vec<Vec<f64>> {
    if kneed {
        vec![
            vec![0.21, -0.15, -0.32, -0.35, 0.6, -0.1],
            vec![0.31, -0.41, -0.37, -1.2, 0.4, 2.0],
            vec![-0.1, 0.2, 0.05, -0.9, -0.3, 0.7],
        ]
    } else {
        vec![
            vec![0.2, -0.2, -0.2, -0.02],
            vec![-0.1, 0.3, -1.1, 0.5],
            vec![0.25, -0.25, -1.0, -0.4],
        ]
    }
}

fn close(a: &[f64], b: &[f64], tol: f64, what: &str) {
    assert_eq!(a.len(), b.len(), "{what}: lengths");
    for (i, (x, y)) in a.iter().zip(b).enumerate() {
        let scale = 1.0f64.max(x.abs()).max(y.abs());
        assert!(
            (x - y).abs() <= tol * scale,
            "{what}[{i}]: {x} vs {y} (diff {})",
            x - y
        );
    }
}

#[test]
fn vector_fields_jacobians_guards_and_torques_agree() {
    for p in cases() {
        let new = PlanarWalker::new(p.clone()).unwrap();
        let old = legacy::PlanarWalker::new(legacy_params(&p)).unwrap();
        let n = new.dim();
        assert_eq!(n, old.dim());
        for x in states(new.kneed()) {
            let modes: &[usize] = if new.kneed() {
                &[LOCKED_PRE, FREE, LOCKED]
            } else {
                &[LOCKED]
            };
            for &mode in modes {
                // a held knee: the state sits on the locked manifold (the new
                // core holds the knee through its coordinate map, the old one
                // by reducing the free equations)
                let mut x = x.clone();
                if new.kneed() && mode != FREE {
                    x[2] = x[1] + p.knee_stop;
                    x[5] = x[4];
                }
                let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
                new.rhs(mode, &x, &mut a);
                old.rhs(mode, &x, &mut b);
                close(&a, &b, 1e-13, "rhs");
                let (mut ja, mut jb) = (vec![0.0; n * n], vec![0.0; n * n]);
                new.rhs_jacobian(mode, &x, &mut ja);
                old.rhs_jacobian(mode, &x, &mut jb);
                if new.kneed() && mode != FREE {
                    // along the manifold: the columns of x1 + x2 and x4 + x5
                    for r in 0..n {
                        for (c1, c2) in [(1, 2), (4, 5)] {
                            ja[r * n + c1] += ja[r * n + c2];
                            jb[r * n + c1] += jb[r * n + c2];
                            ja[r * n + c2] = 0.0;
                            jb[r * n + c2] = 0.0;
                        }
                    }
                }
                close(&ja, &jb, 1e-12, "rhs jacobian");
                let ta = new.knee_torques(mode, &x);
                let tb = old.knee_torques(mode, &x);
                close(&[ta.0, ta.1], &[tb.0, tb.1], 1e-13, "knee torques");
                for id in [HEELSTRIKE, FALL, KNEE_UNLOCK, KNEESTRIKE] {
                    close(
                        &[new.guard(mode, id, &x)],
                        &[old.guard(mode, id, &x)],
                        1e-13,
                        "guard",
                    );
                    let (mut ga, mut gb) = (vec![0.0; n], vec![0.0; n]);
                    new.guard_gradient(mode, id, &x, &mut ga);
                    old.guard_gradient(mode, id, &x, &mut gb);
                    if new.kneed() && mode != FREE {
                        for g in [&mut ga, &mut gb] {
                            g[1] += g[2];
                            g[4] += g[5];
                            g[2] = 0.0;
                            g[5] = 0.0;
                        }
                    }
                    close(&ga, &gb, 1e-13, "guard gradient");
                }
            }
            close(
                &[new.energy(LOCKED, &x)],
                &[old.energy(LOCKED, &x)],
                1e-13,
                "energy",
            );
            let about = (0.3, 0.1);
            let (ma, mb) = (
                new.angular_momenta(&x, about),
                old.angular_momenta(&x, about),
            );
            close(&[ma.0, ma.1, ma.2], &[mb.0, mb.1, mb.2], 1e-13, "momenta");
            let (pa, pb) = (new.points(&x), old.points(&x));
            close(
                &[pa.0.0, pa.0.1, pa.1.0, pa.1.1, pa.2.0, pa.2.1],
                &[pb.0.0, pb.0.1, pb.1.0, pb.1.1, pb.2.0, pb.2.1],
                1e-13,
                "points",
            );
            let resets: &[usize] = if new.kneed() {
                &[HEELSTRIKE, KNEESTRIKE]
            } else {
                &[HEELSTRIKE]
            };
            for &id in resets {
                let (mut a, mut b) = (vec![0.0; n], vec![0.0; n]);
                new.reset(FREE, id, &x, &mut a);
                old.reset(FREE, id, &x, &mut b);
                close(&a, &b, 1e-13, "reset");
                let (mut ja, mut jb) = (vec![0.0; n * n], vec![0.0; n * n]);
                new.reset_jacobian(FREE, id, &x, &mut ja);
                old.reset_jacobian(FREE, id, &x, &mut jb);
                close(&ja, &jb, 1e-12, "reset jacobian");
            }
            let (ra, rb) = (new.heelstrike_report(&x), old.heelstrike_report(&x));
            close(
                &[
                    ra.impulse[0],
                    ra.impulse[1],
                    ra.stance_knee_impulse,
                    ra.swing_knee_impulse,
                    ra.takeoff_speed,
                    ra.kinetic_before,
                    ra.kinetic_after,
                ],
                &[
                    rb.impulse[0],
                    rb.impulse[1],
                    rb.stance_knee_impulse,
                    rb.swing_knee_impulse,
                    rb.takeoff_speed,
                    rb.kinetic_before,
                    rb.kinetic_after,
                ],
                1e-13,
                "heelstrike report",
            );
        }
    }
}

fn legacy_params(p: &PlanarParams) -> legacy::PlanarParams {
    let s = |s: &Segment| legacy::Segment {
        mass: s.mass,
        gyration: s.gyration,
        length: s.length,
        com: s.com,
        com_offset: s.com_offset,
    };
    legacy::PlanarParams {
        slope: p.slope,
        gravity: p.gravity,
        hip_mass: p.hip_mass,
        thigh: s(&p.thigh),
        shank: p.shank.as_ref().map(s),
        foot_radius: p.foot_radius,
        foot_offset: p.foot_offset,
        knee_stop: p.knee_stop,
        hip_stiffness: p.hip_stiffness,
        hip_damping: p.hip_damping,
        lock_knees: p.lock_knees,
    }
}

#[test]
fn strides_agree() {
    let opts = StrideOptions {
        jacobian: true,
        ..StrideOptions::default()
    };
    let mcgeer = PlanarParams::mcgeer_kneed(0.04);
    let compass = cases().pop().unwrap();
    for (p, x0) in [
        (mcgeer, vec![0.3118, -0.4117, -0.3671, -0.1745]),
        (compass, vec![0.21867, -0.32339, -1.09238, -0.37737]),
    ] {
        let new = PlanarWalker::new(p.clone()).unwrap();
        let old = legacy::PlanarWalker::new(legacy_params(&p)).unwrap();
        let a = stride(&new, &x0, &opts).unwrap();
        let b = stride(&old, &x0, &opts).unwrap();
        assert_eq!(a.status, b.status);
        assert_eq!(a.events.len(), b.events.len());
        close(&a.state, &b.state, 1e-13, "stride state");
        close(&[a.period], &[b.period], 1e-13, "stride period");
        close(
            a.jacobian.as_ref().unwrap(),
            b.jacobian.as_ref().unwrap(),
            1e-11,
            "stride jacobian",
        );
    }
}
