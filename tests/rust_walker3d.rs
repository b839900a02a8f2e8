//! Engine-level checks of the 3-D walker: the planar limit, energy during a
//! swing, momentum through heelstrike, exact Jacobians against differences.
mod common;
use common::fd_check;

use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::planar::{PlanarParams, PlanarWalker, Segment};
use _core::models::walker3d::{FALL, HEELSTRIKE, Leg3D, SWING, Walker3D, Walker3DParams};

fn leg(com_outward: f64, tilt: f64) -> Leg3D {
    let (m, rx, ry, rz) = (1.0, 0.33, 0.326, 0.06);
    let mut inertia = [
        [m * rx * rx, 0.0, 0.0],
        [0.0, m * ry * ry, 0.0],
        [0.0, 0.0, m * rz * rz],
    ];
    inertia[0][2] = tilt;
    inertia[2][0] = tilt;
    Leg3D {
        mass: m,
        length: 1.0,
        com: 0.37,
        com_forward: 0.01,
        com_outward,
        inertia,
    }
}

fn walker(h: f64, com_outward: f64, k: f64, c: f64, cs: f64) -> Walker3D {
    Walker3D::new(Walker3DParams {
        slope: 0.032,
        gravity: 1.0,
        leg: leg(com_outward, 0.002),
        hip_mass: 0.5,
        hip_spacing: h,
        foot_radius: 0.3,
        hip_stiffness: k,
        hip_damping: c,
        steering_damping: cs,
    })
    .unwrap()
}

fn planar() -> PlanarWalker {
    let l = leg(0.0, 0.0);
    PlanarWalker::new(PlanarParams {
        slope: 0.032,
        gravity: 1.0,
        hip_mass: 0.5,
        thigh: Segment {
            mass: 1.0,
            gyration: (l.inertia[1][1] / l.mass).sqrt(),
            length: 1.0,
            com: 0.37,
            com_offset: 0.01,
        },
        shank: None,
        foot_radius: 0.3,
        foot_offset: 0.0,
        knee_stop: 0.0,
        hip_stiffness: 0.1,
        hip_damping: 0.0,
        lock_knees: false,
        release_swing_knee: false,
    })
    .unwrap()
}

#[test]
fn planar_motion_equals_the_planar_walker() {
    let w = Walker3D::new(Walker3DParams {
        leg: leg(0.0, 0.0),
        hip_stiffness: 0.1,
        ..walker(0.0, 0.0, 0.0, 0.0, 0.0).p
    })
    .unwrap();
    let p = planar();
    let x2 = [0.21, -0.3, -1.1, 0.4];
    // the planar stance foot centre sits at x = -R * angle
    let x3 = [0.0, 0.0, 0.21, -0.3, 0.0, 0.0, -1.1, 0.4, -0.3 * 0.21, 0.0];
    let (mut d2, mut d3) = ([0.0; 4], [0.0; 10]);
    p.rhs(0, &x2, &mut d2);
    w.rhs(SWING, &x3, &mut d3);
    assert!(
        d3[4].abs() < 1e-14 && d3[5].abs() < 1e-14,
        "no lateral motion"
    );
    for (a, b) in [(d3[6], d2[2]), (d3[7], d2[3])] {
        assert!((a - b).abs() < 1e-13, "pitch accelerations {a} vs {b}");
    }
    // the energies are the same function of the planar state
    assert!((w.energy(SWING, &x3) - p.energy(0, &x2)).abs() < 1e-13);
    // whole strides
    let opts = StrideOptions::default();
    let g2 = [0.2, -0.2, -0.3, 0.2];
    let g3 = [0.0, 0.0, 0.2, -0.2, 0.0, 0.0, -0.3, 0.2];
    let a = stride(&p, &g2, &opts).unwrap();
    let b = stride(&w, &g3, &opts).unwrap();
    assert_eq!(a.status, Status::Ok);
    assert_eq!(b.status, Status::Ok);
    assert!(
        (a.period - b.period).abs() < 1e-9,
        "{} vs {}",
        a.period,
        b.period
    );
    for (i, j) in [(0, 2), (1, 3), (2, 6), (3, 7)] {
        assert!(
            (a.state[i] - b.state[j]).abs() < 1e-9,
            "{i}: {} vs {}",
            a.state[i],
            b.state[j]
        );
    }
    for j in [0, 1, 4, 5] {
        assert!(b.state[j].abs() < 1e-12);
    }
}

#[test]
fn energy_is_conserved_over_a_swing_without_dampers() {
    let w = walker(0.15, 0.02, 0.2, 0.0, 0.0);
    let x0 = [0.02, 0.03, 0.2, -0.2, 0.02, -0.05, -0.3, 0.2];
    let opts = StrideOptions {
        rtol: 1e-12,
        atol: 1e-12,
        record: true,
        ..StrideOptions::default()
    };
    let out = stride(&w, &x0, &opts).unwrap();
    let n = w.dim();
    let mut x = vec![0.0; n];
    w.enter(&x0, &mut x);
    let e0 = w.energy(SWING, &x);
    // every recorded state of the swing (the last row is after heelstrike)
    let rows: Vec<&[f64]> = out.states.chunks(n).collect();
    assert!(rows.len() > 5);
    let mut worst: f64 = 0.0;
    for r in &rows[..rows.len() - 1] {
        worst = worst.max((w.energy(SWING, r) - e0).abs());
    }
    assert!(worst < 1e-10, "energy drift {worst}");
    let last = rows[rows.len() - 2];
    assert!(last[8].abs() > 1e-3, "the disk rolled");
    // with the dampers it drops
    let wd = walker(0.15, 0.02, 0.2, 0.3, 0.3);
    let out = stride(&wd, &x0, &opts).unwrap();
    let rows: Vec<&[f64]> = out.states.chunks(n).collect();
    assert!(wd.energy(SWING, rows[rows.len() - 2]) < wd.energy(SWING, &x) - 1e-4);
}

#[test]
fn heelstrike_conserves_momentum_about_the_new_contact() {
    let w = walker(0.15, 0.02, 0.0, 0.0, 0.0);
    // a pre-impact state near heelstrike (the map applies anywhere)
    let x = [0.05, 0.04, -0.2, 0.22, 0.1, -0.2, -0.9, -0.5, 0.1, -0.02];
    let p = w.points(&x);
    let contact = p[4];
    let (before, _) = w.angular_momenta(&x, contact);
    let mut after_state = [0.0; 10];
    w.reset(SWING, HEELSTRIKE, &x, &mut after_state);
    let r = w.heelstrike_report(&x);
    assert!(
        r.kinetic_after < r.kinetic_before,
        "a plastic impact loses energy"
    );
    // undo the mirror and the swap to read the new state in the old frame:
    // recompute the momentum about the same contact from the new state's own
    // frame: its stance contact is the old swing contact, mirrored
    let pn = w.points(&after_state);
    let (after, _) = w.angular_momenta(&after_state, pn[3]);
    // mirror y -> -y of an angular momentum: (x, y, z) -> (-x, y, -z)
    let mirrored = [-after[0], after[1], -after[2]];
    for k in 0..3 {
        assert!(
            (before[k] - mirrored[k]).abs() < 1e-12,
            "component {k}: {} vs {}",
            before[k],
            mirrored[k]
        );
    }
}

#[test]
fn dual_number_jacobians_match_finite_differences() {
    let w = walker(0.15, 0.02, 0.2, 0.1, 0.1);
    let x = [0.05, 0.04, -0.2, 0.22, 0.1, -0.2, -0.9, -0.5, 0.1, -0.02];
    let mut j = vec![0.0; 100];
    w.rhs_jacobian(SWING, &x, &mut j);
    fd_check(|a, o| w.rhs(SWING, a, o), &j, &x, 10, 1e-7);
    w.reset_jacobian(SWING, HEELSTRIKE, &x, &mut j);
    fd_check(|a, o| w.reset(SWING, HEELSTRIKE, a, o), &j, &x, 10, 1e-7);
    let mut g = vec![0.0; 10];
    w.guard_gradient(SWING, HEELSTRIKE, &x, &mut g);
    let mut gm = [0.0; 10];
    for k in 0..10 {
        let mut xp = x;
        let mut xm = x;
        xp[k] += 1e-6;
        xm[k] -= 1e-6;
        gm[k] = (w.guard(SWING, HEELSTRIKE, &xp) - w.guard(SWING, HEELSTRIKE, &xm)) / 2e-6;
        assert!((gm[k] - g[k]).abs() < 1e-8);
    }
}

/// At a symmetric state of a symmetric walker (no hip spacing, no outward
/// offset, no products of inertia; zero heading, bank and lateral rates) the
/// lateral terms of the heelstrike's KKT system are exactly zero but their
/// derivatives are not. The dual-number elimination must keep them: with a
/// multiplier skipped on its value alone, the heading- and bank-rate rows of
/// the reset Jacobian were wrong (and the stride Jacobian's eigenvalues with it).
#[test]
fn reset_jacobian_at_a_symmetric_state_matches_finite_differences() {
    let mut symmetric = leg(0.0, 0.0);
    symmetric.com_forward = 0.0;
    let w = Walker3D::new(Walker3DParams {
        slope: 0.03,
        gravity: 9.81,
        leg: symmetric,
        hip_mass: 0.0,
        hip_spacing: 0.0,
        foot_radius: 0.3,
        hip_stiffness: 0.0,
        hip_damping: 0.0,
        steering_damping: 0.0,
    })
    .unwrap();
    // just before heelstrike: legs at +-0.3, no lateral motion
    let mut x = [0.0, 0.0, -0.3, 0.3, 0.0, 0.0, -1.2, -0.9, 0.0, 0.0];
    for _ in 0..50 {
        let g = w.guard(SWING, HEELSTRIKE, &x);
        let mut grad = [0.0; 10];
        w.guard_gradient(SWING, HEELSTRIKE, &x, &mut grad);
        x[3] -= g / grad[3];
    }
    let mut j = vec![0.0; 100];
    w.reset_jacobian(SWING, HEELSTRIKE, &x, &mut j);
    fd_check(|a, o| w.reset(SWING, HEELSTRIKE, a, o), &j, &x, 10, 1e-7);
    // the lateral rows are not all zero: the derivative carried something
    let lateral: f64 = (0..10)
        .map(|c| j[4 * 10 + c].abs() + j[5 * 10 + c].abs())
        .sum();
    assert!(
        lateral > 1e-3,
        "heading and bank rate rows vanished: {lateral}"
    );
}

#[test]
fn the_section_constraint_holds_after_heelstrike() {
    let w = walker(0.15, 0.02, 0.0, 0.0, 0.0);
    let x = [0.05, 0.04, -0.2, 0.22, 0.1, -0.2, -0.9, -0.5, 0.0, 0.0];
    // put the state on the heelstrike surface first: solve for the swing pitch
    let mut xs = x;
    for _ in 0..50 {
        let g = w.guard(SWING, HEELSTRIKE, &xs);
        let mut grad = [0.0; 10];
        w.guard_gradient(SWING, HEELSTRIKE, &xs, &mut grad);
        xs[3] -= g / grad[3];
    }
    assert!(w.guard(SWING, HEELSTRIKE, &xs).abs() < 1e-14);
    let mut after = [0.0; 10];
    w.reset(SWING, HEELSTRIKE, &xs, &mut after);
    assert!(
        w.guard(SWING, HEELSTRIKE, &after).abs() < 1e-13,
        "both feet on the ground"
    );
    // lift(project(x)) = x on the section
    let (mut z, mut back) = ([0.0; 7], [0.0; 8]);
    w.project(&after[..8], &mut z);
    w.lift(&z, &mut back);
    for k in 0..8 {
        assert!(
            (back[k] - after[k]).abs() < 1e-12,
            "{k}: {} vs {}",
            back[k],
            after[k]
        );
    }
}

/// The vector field comes from the banked form compiled out of the tree
/// (multibody::banked_form); it must equal the recursive Newton-Euler and
/// composite-rigid-body passes in the ground frame on the same description.
#[test]
fn banked_form_equals_the_recursive_passes() {
    let walkers = [
        walker(0.0, 0.0, 0.0, 0.0, 0.0),
        walker(0.15, 0.02, 0.0, 0.0, 0.0),
        walker(-0.1, -0.03, 0.4, 0.1, 0.2),
        Walker3D::new(Walker3DParams {
            slope: 0.05,
            gravity: 9.81,
            leg: Leg3D {
                mass: 2.0,
                length: 0.9,
                com: 0.3,
                com_forward: -0.02,
                com_outward: 0.04,
                inertia: [
                    [0.2, 0.01, -0.02],
                    [0.01, 0.18, 0.015],
                    [-0.02, 0.015, 0.03],
                ],
            },
            hip_mass: 0.0,
            hip_spacing: 0.2,
            foot_radius: 0.0,
            hip_stiffness: 1.5,
            hip_damping: 0.0,
            steering_damping: 0.3,
        })
        .unwrap(),
    ];
    let states: [[f64; 10]; 4] = [
        [0.0, 0.0, 0.2, -0.2, 0.0, 0.0, -0.3, -0.4, 0.0, 0.0],
        [0.1, -0.05, 0.21, -0.15, 0.3, -0.2, -0.32, -0.35, 0.4, -0.1],
        [-0.7, 0.4, -0.3, 0.45, -1.1, 0.9, 1.2, -0.7, 1.0, 2.0],
        [2.0, -0.6, 0.9, -1.1, 0.5, 1.5, -2.0, 3.0, -0.3, 0.2],
    ];
    let mut worst: f64 = 0.0;
    for w in &walkers {
        for x in &states {
            let (rec, banked) = w.accelerations_both(x);
            for i in 0..6 {
                let d = (rec[i] - banked[i]).abs() / (1.0 + rec[i].abs());
                assert!(
                    d < 1e-13,
                    "entry {i}: recursive {} banked {} at {x:?}",
                    rec[i],
                    banked[i]
                );
                worst = worst.max(d);
            }
            // the states are far from equilibrium: the check is not 0 = 0
            assert!(rec[..4].iter().any(|a| a.abs() > 0.1));
        }
    }
    eprintln!("banked form vs recursive passes: worst relative difference {worst:e}");
    // the guards' heights from the banked form equal the points the tree's
    // kinematics put in the ground frame
    for w in &walkers {
        for x in &states {
            let pts = w.points(x);
            let hs = w.guard(SWING, HEELSTRIKE, x);
            let fall = w.guard(SWING, FALL, x);
            assert!(
                (hs - pts[4][2]).abs() < 1e-14,
                "heelstrike {hs} vs {}",
                pts[4][2]
            );
            assert!(
                (fall - pts[0][2]).abs() < 1e-14,
                "hip {fall} vs {}",
                pts[0][2]
            );
        }
    }
}

/// The variational right-hand side with the accelerations held (the
/// residual M a + h on dual numbers, M factored once in plain numbers, the
/// model's `rhs_tangent`) equals the one dual-number pass through the whole
/// vector field, solve included (`rhs_tangent_duals`), to 1e-12: walkers
/// with and without hip spacing, springs and dampers, at states including a
/// symmetric one (hip spacing 0, no heading, bank or lateral rates), where
/// lateral terms vanish but their derivatives do not.
#[test]
fn held_accelerations_tangent_equals_the_full_dual_pass() {
    let walkers = [
        walker(0.0, 0.0, 0.0, 0.0, 0.0),
        walker(0.15, 0.02, 0.0, 0.0, 0.0),
        walker(-0.1, -0.03, 0.4, 0.1, 0.2),
    ];
    let states: [[f64; 10]; 4] = [
        [0.0, 0.0, 0.2, -0.2, 0.0, 0.0, -0.3, -0.4, 0.0, 0.0],
        [0.1, -0.05, 0.21, -0.15, 0.3, -0.2, -0.32, -0.35, 0.4, -0.1],
        [-0.7, 0.4, -0.3, 0.45, -1.1, 0.9, 1.2, -0.7, 1.0, 2.0],
        [2.0, -0.6, 0.9, -1.1, 0.5, 1.5, -2.0, 3.0, -0.3, 0.2],
    ];
    // sensitivities: the identity on the section state, and a dense matrix
    let mut eye = vec![0.0; 80];
    for i in 0..8 {
        eye[i * 8 + i] = 1.0;
    }
    let dense: Vec<f64> = (0..80)
        .map(|k| ((k * 37 % 23) as f64 - 11.0) / 7.0 + if k % 9 == 0 { 1.0 } else { 0.0 })
        .collect();
    let mut worst: f64 = 0.0;
    for w in &walkers {
        for x in &states {
            for psi in [&eye, &dense] {
                let (mut dx1, mut dp1) = (vec![0.0; 10], vec![0.0; 80]);
                let (mut dx2, mut dp2) = (vec![0.0; 10], vec![0.0; 80]);
                w.rhs_tangent(SWING, x, psi, 8, &mut dx1, &mut dp1);
                w.rhs_tangent_duals(x, psi, &mut dx2, &mut dp2);
                // the AVX build of the pass (where the processor has it) and
                // the portable one: the same operations, the same bits
                let (mut dx3, mut dp3) = (vec![0.0; 10], vec![0.0; 80]);
                w.rhs_tangent_portable(x, psi, &mut dx3, &mut dp3);
                assert_eq!(dx1, dx3);
                assert_eq!(dp1, dp3);
                for (a, b) in dx1.iter().chain(&dp1).zip(dx2.iter().chain(&dp2)) {
                    let d = (a - b).abs() / (1.0 + b.abs());
                    worst = worst.max(d);
                    assert!(d < 1e-12, "{a} vs {b} at {x:?}");
                }
            }
        }
    }
    eprintln!("held accelerations vs full dual pass: worst relative difference {worst:e}");
}
