//! Engine-level checks of the linked-rigid-body planar walker.
mod common;
use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::planar::{PlanarParams, Segment};
use _core::models::walker2d::{FREE, LOCKED, Walker2D};

/// The id of the guard called `kind` in `mode`.
fn guard(w: &Walker2D, mode: usize, kind: &str) -> usize {
    w.guards(mode).iter().find(|g| g.kind == kind).unwrap().id
}

fn mcgeer(hip_stiffness: f64) -> Walker2D {
    Walker2D::new(PlanarParams {
        hip_stiffness,
        ..PlanarParams::mcgeer_kneed(0.04)
    })
    .unwrap()
}

const X: [f64; 6] = [0.21, -0.15, -0.32, -0.35, 0.6, -0.1];

fn fd_check(f: impl Fn(&[f64], &mut [f64]), jac: &[f64], x: &[f64], tol: f64) {
    common::fd_check(f, jac, x, x.len(), tol);
}

#[test]
fn dual_number_jacobians_match_finite_differences() {
    let w = mcgeer(0.3);
    for mode in [FREE, LOCKED] {
        let mut x = X;
        if mode == LOCKED {
            x[2] = x[1];
            x[5] = x[4];
        }
        let mut j = vec![0.0; 36];
        w.rhs_jacobian(mode, &x, &mut j);
        fd_check(|a, o| w.rhs(mode, a, o), &j, &x, 1e-7);
    }
    let mut j = vec![0.0; 36];
    let kneestrike = guard(&w, FREE, "kneestrike");
    w.reset_jacobian(FREE, kneestrike, &X, &mut j);
    fd_check(|a, o| w.reset(FREE, kneestrike, a, o), &j, &X, 1e-7);
    let mut xl = X;
    xl[2] = xl[1];
    xl[5] = xl[4];
    let heelstrike = guard(&w, LOCKED, "heelstrike");
    w.reset_jacobian(LOCKED, heelstrike, &xl, &mut j);
    fd_check(|a, o| w.reset(LOCKED, heelstrike, a, o), &j, &xl, 1e-7);
}

#[test]
fn newton_euler_dynamics_conserve_the_extended_energy() {
    // d/dt (kinetic + potential + spring) = 0 along the vector field, with the
    // kinetic energy from the extended (free-base) mass matrix: checks the
    // recursive pass against an independent formulation.
    let w = mcgeer(0.3);
    let mut dx = [0.0; 6];
    w.rhs(FREE, &X, &mut dx);
    let h = 1e-6;
    let mut xp = X;
    let mut xm = X;
    for i in 0..6 {
        xp[i] += h * dx[i];
        xm[i] -= h * dx[i];
    }
    let de = (w.energy(FREE, &xp) - w.energy(FREE, &xm)) / (2.0 * h);
    assert!(de.abs() < 1e-8, "energy rate {de}");
}

#[test]
fn a_kneed_stride_runs_through_kneestrike_and_heelstrike() {
    let w = mcgeer(0.0);
    let x = [0.311762341, -0.411679133, -0.367128844, -0.174536353];
    let o = StrideOptions {
        jacobian: true,
        ..Default::default()
    };
    let r = stride(&w, &x, &o).unwrap();
    assert_eq!(r.status, Status::Ok);
    let kinds: Vec<&str> = r.events.iter().map(|e| &*e.kind).collect();
    assert_eq!(kinds, ["kneestrike", "heelstrike"]);
    // the section relation holds after heelstrike: q_sw = -q_st - 2 beta
    assert!((r.state[1] + r.state[0] + 2.0 * w.beta()).abs() < 1e-9);
    assert_eq!(r.jacobian.unwrap().len(), 16);
}

#[test]
fn bad_parameters_are_rejected_by_name() {
    let mut p = PlanarParams {
        gravity: 1.0,
        hip_mass: 1.0,
        thigh: Segment {
            mass: 1.0,
            gyration: 0.1,
            length: 1.0,
            com: 0.5,
            com_offset: 0.0,
        },
        ..PlanarParams::compass_goswami(0.01)
    };
    p.thigh.mass = -1.0;
    let e = Walker2D::new(p.clone()).unwrap_err().to_string();
    assert!(e.contains("leg.mass"), "{e}");
    p.thigh.mass = 1.0;
    p.foot_radius = 2.0;
    let e = Walker2D::new(p.clone()).unwrap_err().to_string();
    assert!(e.contains("foot_radius"), "{e}");
}

/// The planar walkers' vector field comes from the closed form compiled out
/// of the tree (multibody::closed_form); it must equal the recursive
/// Newton-Euler + composite-rigid-body passes on the same description.
#[test]
fn closed_form_equals_the_recursive_passes() {
    let leg = Segment {
        mass: 0.3,
        gyration: 0.2,
        length: 1.0,
        com: 0.4,
        com_offset: 0.03,
    };
    let straight = |foot_radius: f64, foot_offset: f64, k: f64, c: f64| PlanarParams {
        slope: 0.02,
        gravity: 1.0,
        hip_mass: 1.0,
        thigh: leg,
        shank: None,
        foot_radius,
        foot_offset,
        knee_stop: 0.0,
        hip_stiffness: k,
        hip_damping: c,
        lock_knees: false,
        release_swing_knee: false,
    };
    let walkers = [
        straight(0.0, 0.0, 0.0, 0.0),
        straight(0.3, 0.05, 0.4, 0.1),
        PlanarParams::mcgeer_kneed(0.04),
        PlanarParams {
            knee_stop: 0.08,
            hip_stiffness: 0.3,
            hip_damping: 0.05,
            ..PlanarParams::mcgeer_kneed(-0.02)
        },
        PlanarParams {
            lock_knees: true,
            ..PlanarParams::mcgeer_kneed(0.04)
        },
    ];
    let states: [[f64; 6]; 3] = [
        [0.21, -0.15, -0.32, -0.35, 0.6, -0.1],
        [-0.3, 0.45, 0.9, 1.2, -0.7, 2.5],
        [0.05, 0.02, -0.6, -0.01, 0.3, -1.4],
    ];
    let mut compared = 0;
    for p in walkers {
        let stop = p.knee_stop;
        let w = Walker2D::new(p).unwrap();
        for s in states {
            for mode in [FREE, LOCKED] {
                // a walker with its knees locked has no free-knee mode
                if w.p.lock_knees && mode == FREE {
                    continue;
                }
                let mut x = s;
                if !w.kneed() {
                    x = [s[0], s[1], s[3], s[4], 0.0, 0.0];
                } else if mode == LOCKED {
                    // the swing shank at its stop, turning with the thigh
                    x[2] = x[1] + stop;
                    x[5] = x[4];
                }
                let n = if w.kneed() { 3 } else { 2 };
                let (rec, closed) = w.accelerations_both(mode, &x);
                let closed = closed.expect("every planar walker has a closed form");
                for i in 0..n {
                    let scale = 1.0 + rec[i].abs();
                    assert!(
                        (rec[i] - closed[i]).abs() < 1e-13 * scale,
                        "mode {mode}, acceleration {i}: recursive {} closed form {}",
                        rec[i],
                        closed[i]
                    );
                }
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 27); // 5 walkers x 3 states x 2 modes, the locked one in 1
}
