//! Engine-level checks of McGeer's 3-D walker, run from its description
//! (`described3d::walker3d` on `DescribedWalker3D`): the planar limit
//! against the planar walker, energy during a swing, momentum through
//! heelstrike, exact Jacobians against differences, the banked form against
//! the recursive passes.
mod common;
use common::fd_check;

use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::described3d::{DescribedWalker3D, walker3d};
use _core::models::planar::{PlanarParams, Segment};
use _core::models::walker2d::Walker2D;
use _core::models::walker3d::{Leg3D, Walker3DParams};

/// The description's mode and guards (in the order `walker3d` writes them).
const SWING: usize = 0;
const HEELSTRIKE: usize = 0;
const FALL: usize = 1;

/// The described walker of `p` (on the banked form).
fn described(p: Walker3DParams) -> DescribedWalker3D {
    let w = DescribedWalker3D::new(walker3d(&p).unwrap()).unwrap();
    assert!(w.has_banked_form());
    w
}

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

fn params(h: f64, com_outward: f64, k: f64, c: f64, cs: f64) -> Walker3DParams {
    Walker3DParams {
        slope: 0.032,
        gravity: 1.0,
        leg: leg(com_outward, 0.002),
        hip_mass: 0.5,
        hip_spacing: h,
        foot_radius: 0.3,
        hip_stiffness: k,
        hip_damping: c,
        steering_damping: cs,
    }
}

fn walker(h: f64, com_outward: f64, k: f64, c: f64, cs: f64) -> DescribedWalker3D {
    described(params(h, com_outward, k, c, cs))
}

fn planar() -> Walker2D {
    let l = leg(0.0, 0.0);
    Walker2D::new(PlanarParams {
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
    let w = described(Walker3DParams {
        leg: leg(0.0, 0.0),
        hip_stiffness: 0.1,
        ..params(0.0, 0.0, 0.0, 0.0, 0.0)
    });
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
    let contact = w.contact_point(&x, "swing_foot").unwrap();
    let before = w.angular_momentum(&x, contact);
    let mut after_state = [0.0; 10];
    w.reset(SWING, HEELSTRIKE, &x, &mut after_state);
    let r = w.impact_report(&x, "heelstrike").unwrap();
    assert!(
        r.kinetic_after < r.kinetic_before,
        "a plastic impact loses energy"
    );
    assert!(r.impulse[2] > 0.0, "the ground pushes");
    assert!(
        (r.kinetic_before - w.kinetic_energy(SWING, &x)).abs() < 1e-14,
        "the kinetic energy before, in extended coordinates: {} vs {}",
        r.kinetic_before,
        w.kinetic_energy(SWING, &x)
    );
    // the report's momenta, in extended coordinates, about the same point
    for (k, h) in before.iter().enumerate() {
        assert!((r.momentum_before[k] - h).abs() < 1e-14);
        assert!(
            (r.momentum_after[k] - h).abs() < 1e-12,
            "component {k}: {} vs {h}",
            r.momentum_after[k]
        );
    }
    assert!(before.iter().any(|h| h.abs() > 1e-2), "not 0 = 0");
    // the new state's own momentum about its stance contact: the old swing
    // contact, mirrored (y -> -y; an angular momentum maps (x, y, z) ->
    // (-x, y, -z)), on the slope (the state is off the heelstrike surface:
    // the new state puts its contact on the slope, the walker and the point
    // moved together, which leaves the momentum about the point alone)
    let new_contact = w.contact_point(&after_state, "stance_foot").unwrap();
    for (a, b) in new_contact.iter().zip([contact[0], -contact[1], 0.0]) {
        assert!((a - b).abs() < 1e-13, "contact {a} vs {b}");
    }
    assert!(contact[2].abs() > 1e-3, "off the surface");
    let after = w.angular_momentum(&after_state, new_contact);
    let mirrored = [-after[0], after[1], -after[2]];
    for k in 0..3 {
        assert!(
            (before[k] - mirrored[k]).abs() < 1e-12,
            "component {k}: {} vs {}",
            before[k],
            mirrored[k]
        );
    }
    // the old stance foot, the new swing foot: the rate of its lowest
    // point's height just after (the heelstrike guard's along the flow) is
    // the normal velocity of the material point there (the lowest point is
    // a minimum over the disk), the report's takeoff speed
    let mut grad = [0.0; 10];
    w.guard_gradient(SWING, HEELSTRIKE, &after_state, &mut grad);
    let mut dx = [0.0; 10];
    w.rhs(SWING, &after_state, &mut dx);
    let rate: f64 = grad.iter().zip(&dx).map(|(g, d)| g * d).sum();
    assert!(
        (rate - r.takeoff_speed).abs() < 1e-12,
        "takeoff {} vs the guard's rate {rate}",
        r.takeoff_speed
    );
    assert!(r.takeoff_speed.abs() > 1e-3, "not 0 = 0");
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
    let w = described(Walker3DParams {
        slope: 0.03,
        gravity: 9.81,
        leg: symmetric,
        hip_mass: 0.0,
        hip_spacing: 0.0,
        foot_radius: 0.3,
        hip_stiffness: 0.0,
        hip_damping: 0.0,
        steering_damping: 0.0,
    });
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
        described(Walker3DParams {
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
        }),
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
            let banked = banked.expect("the banked form");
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
            let swing = w.contact_point(x, "swing_foot").unwrap();
            let hip = w.point(x, "hip").unwrap();
            let hs = w.guard(SWING, HEELSTRIKE, x);
            let fall = w.guard(SWING, FALL, x);
            assert!(
                (hs - swing[2]).abs() < 1e-14,
                "heelstrike {hs} vs {}",
                swing[2]
            );
            assert!((fall - hip[2]).abs() < 1e-14, "hip {fall} vs {}", hip[2]);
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
                w.rhs_tangent_portable(x, psi, &mut dx3, &mut dp3)
                    .expect("the banked form");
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
