//! The multibody core on its own: the planar specialisation equals the 3-D
//! algorithm with motion in a plane, the composite-rigid-body mass matrix
//! equals Newton-Euler columns, energy is conserved on a rolling disk
//! (nonholonomic) and angular momentum through a plastic impact.
mod common;
use common::close;

use _core::dual::{Dual, Real, solve};
use _core::multibody::dynamics::{Pose, equations_of_motion, mass_matrix};
use _core::multibody::impact::{contact_rows, extended_mass, free_tree, solve_impact};
use _core::multibody::tree::MAX_VARS;
use _core::multibody::{BaseKind, Body, CoordinateMap, Joint, Plane, Space, Tree};

/// The compass gait described as data: two legs of mass 5 with the centre
/// of mass half-way, a hip mass of 10, point feet (Goswami's walker).
fn compass(radius: f64) -> (Tree, CoordinateMap) {
    let mut stance = Body::segment("stance leg", 5.0, 0.0, [0.0, 0.0, 0.5]);
    stance.add_point_mass(10.0, [0.0, 0.0, 1.0]);
    let mut tree = Tree::new(BaseKind::RollingArc { radius }, stance);
    let swing = Body::segment("swing leg", 5.0, 0.0, [0.0, 0.0, -0.5]);
    let b = tree.add(0, Joint::planar([0.0, 0.0, 1.0]), swing);
    tree.name_point("swing foot", b, [0.0, 0.0, -1.0]);
    // q = (stance angle, swing angle), both absolute
    let mut map = CoordinateMap::new(2, 2);
    map.set(0, &[(0, 1.0)], 0.0)
        .set(1, &[(1, 1.0), (0, -1.0)], 0.0);
    (tree, map)
}

#[test]
fn planar_specialisation_equals_the_3d_algorithm_in_a_plane() {
    let (mut tree, map) = compass(0.2);
    // give the legs fore-aft offsets and a sprung hip so every term is exercised
    tree.bodies[1].com = [0.03, 0.0, -0.4];
    tree.bodies[1].joint = Some(Joint::planar([0.0, 0.0, 1.0]).with_spring(0.7, 0.2));
    let gamma = 0.05f64;
    let (q, qd) = ([0.21, -0.3], [-1.1, 0.4]);
    let s = map.apply(&q, true);
    let p2 = Pose::<Plane, f64>::new(&tree, &s, (-0.2 * s[0], 0.2));
    let p3 = Pose::<Space, f64>::new(&tree, &s, [-0.2 * s[0], 0.0, 0.2]);
    let (mut m2, mut h2, mut m3, mut h3) = ([0.0; 4], [0.0; 2], [0.0; 4], [0.0; 2]);
    equations_of_motion(
        &p2,
        &map,
        &qd,
        (gamma.sin(), -gamma.cos()),
        &mut m2,
        &mut h2,
    );
    equations_of_motion(
        &p3,
        &map,
        &qd,
        [gamma.sin(), 0.0, -gamma.cos()],
        &mut m3,
        &mut h3,
    );
    for i in 0..4 {
        close(m2[i], m3[i], 1e-14, "mass matrix");
    }
    for i in 0..2 {
        close(h2[i], h3[i], 1e-14, "bias");
    }
    // and the compass gait's mass matrix in closed form (point masses)
    let (c, mh, m) = ((q[0] - q[1]).cos(), 10.0, 5.0);
    let (a, b) = (0.5, 0.5);
    // rolling foot of radius 0.2 changes the stance terms; check R = 0
    let (t0, map0) = compass(0.0);
    let p0 = Pose::<Plane, f64>::new(&t0, &map0.apply(&q, true), (0.0, 0.0));
    let mut m0 = [0.0; 4];
    mass_matrix(&p0, &map0, &mut m0);
    close(m0[0], (mh + m) * 1.0 + m * a * a, 1e-14, "M11 (Goswami)");
    close(m0[1], -m * b * 1.0 * c, 1e-14, "M12 (Goswami)");
    close(m0[3], m * b * b, 1e-14, "M22 (Goswami)");
}

/// A 3-D test tree: a disk-footed stance leg, an axle offset, a swing leg
/// with a tilted full inertia, a sprung joint.
fn tree3d(steering: f64) -> Tree {
    let mut leg = Body::with_radii("stance leg", 1.0, [0.33, 0.32, 0.06], [0.01, -0.02, 0.7]);
    leg.inertia[0][2] = 0.004;
    leg.inertia[2][0] = 0.004;
    leg.add_point_mass(0.8, [0.0, 0.0, 0.7]);
    let mut tree = Tree::new(
        BaseKind::RollingDisk {
            radius: 0.3,
            steering_damping: steering,
        },
        leg,
    );
    let mut swing = Body::with_radii("swing leg", 1.0, [0.33, 0.32, 0.06], [0.01, 0.02, -0.62]);
    swing.inertia[0][1] = -0.003;
    swing.inertia[1][0] = -0.003;
    let b = tree.add(
        0,
        Joint::revolute([0.0, 0.15, 0.7], [0.0, -1.0, 0.0]).with_spring(0.4, 0.0),
        swing,
    );
    tree.name_point("swing foot centre", b, [0.0, 0.0, -0.7]);
    tree
}

fn map4() -> CoordinateMap {
    let mut map = CoordinateMap::new(4, 4);
    map.set(0, &[(0, 1.0)], 0.0)
        .set(1, &[(1, 1.0)], 0.0)
        .set(2, &[(2, 1.0)], 0.0)
        .set(3, &[(3, 1.0), (2, -1.0)], 0.0);
    map
}

#[test]
fn composite_rigid_body_mass_matrix_equals_newton_euler_columns() {
    let tree = tree3d(0.0);
    let map = map4();
    let q = [0.1, -0.2, 0.3, -0.25];
    let s = map.apply(&q, true);
    let pose = Pose::<Space, f64>::new(&tree, &s, [0.0, 0.0, 0.3]);
    let mut m = [0.0; 16];
    mass_matrix(&pose, &map, &mut m);
    for j in 0..4 {
        let mut e = [0.0; 4];
        e[j] = 1.0;
        let sdd = map.apply(&e, false);
        let col = pose.inverse_dynamics(None, &sdd[..4], None);
        let mut mc = [0.0; 4];
        map.project(&col.tau[..4], &mut mc);
        for i in 0..4 {
            close(m[i * 4 + j], mc[i], 1e-13, "M column");
            close(m[i * 4 + j], m[j * 4 + i], 1e-13, "M symmetric");
        }
    }
}

/// State (q, q', centre x, centre y) of the 3-D tree; returns its derivative.
fn rhs3d(tree: &Tree, map: &CoordinateMap, g: [f64; 3], x: &[f64; 10]) -> [f64; 10] {
    let q = &x[..4];
    let qd = &x[4..8];
    let s = map.apply(q, true);
    let pose = Pose::<Space, f64>::new(tree, &s, [x[8], x[9], 0.0]);
    let (mut m, mut h) = ([0.0; 16], [0.0; 4]);
    equations_of_motion(&pose, map, qd, g, &mut m, &mut h);
    let mut b = [-h[0], -h[1], -h[2], -h[3]];
    assert!(solve(&mut m, &mut b, 4, 1));
    let sd = map.apply(qd, false);
    let mo = pose.motion(&sd[..MAX_VARS.min(4)]);
    let mut dx = [0.0; 10];
    dx[..4].copy_from_slice(qd);
    dx[4..8].copy_from_slice(&b);
    dx[8] = mo.v[0][0];
    dx[9] = mo.v[0][1];
    dx
}

fn energy3d(tree: &Tree, map: &CoordinateMap, g: [f64; 3], x: &[f64; 10]) -> f64 {
    let s = map.apply(&x[..4], true);
    // the centre's height is R times the banked normal's height
    let zc = 0.3 * s[1].cos();
    let pose = Pose::<Space, f64>::new(tree, &s, [x[8], x[9], zc]);
    let sd = map.apply(&x[4..8], false);
    pose.kinetic_energy(&sd[..4])
        + pose.potential_energy(g)
        + _core::multibody::dynamics::spring_energy(&pose)
}

#[test]
fn energy_is_conserved_on_a_rolling_disk() {
    let tree = tree3d(0.0);
    let map = map4();
    let gamma = 0.032f64;
    let g = [gamma.sin(), 0.0, -gamma.cos()];
    let mut x = [0.05, 0.08, 0.2, -0.2, 0.3, -0.4, -1.0, 0.6, 0.0, 0.0];
    let e0 = energy3d(&tree, &map, g, &x);
    let dt = 1e-3;
    for _ in 0..600 {
        let k1 = rhs3d(&tree, &map, g, &x);
        let step = |k: &[f64; 10], h: f64| std::array::from_fn(|i| x[i] + h * k[i]);
        let k2 = rhs3d(&tree, &map, g, &step(&k1, dt / 2.0));
        let k3 = rhs3d(&tree, &map, g, &step(&k2, dt / 2.0));
        let k4 = rhs3d(&tree, &map, g, &step(&k3, dt));
        for i in 0..10 {
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i]);
        }
    }
    let e1 = energy3d(&tree, &map, g, &x);
    assert!(x[8].abs() > 1e-2, "the disk rolled");
    assert!(
        (e1 - e0).abs() < 1e-10,
        "energy drift {} over 0.6 time units",
        e1 - e0
    );
    // a steering damper dissipates
    let damped = tree3d(0.5);
    let mut y = [0.05, 0.08, 0.2, -0.2, 0.3, -0.4, -1.0, 0.6, 0.0, 0.0];
    let d0 = energy3d(&damped, &map, g, &y);
    for _ in 0..100 {
        let k = rhs3d(&damped, &map, g, &y);
        for i in 0..10 {
            y[i] += 1e-4 * k[i];
        }
    }
    assert!(energy3d(&damped, &map, g, &y) < d0);
}

#[test]
fn plastic_impact_conserves_angular_momentum_about_the_contact() {
    let tree = tree3d(0.0);
    let map = map4();
    let free = free_tree::<Space, f64>(&tree);
    let q = [0.1, 0.05, -0.2, 0.2];
    let qd = [0.2, -0.3, -1.1, 0.5];
    let s = map.apply(&q, true);
    let pose = Pose::<Space, f64>::new(&tree, &s, [0.0, 0.0, 0.3 * s[1].cos()]);
    let sd = map.apply(&qd, false);
    let ext = pose.extended(&free);
    let ne = free.nvars();
    let mut me = vec![0.0; ne * ne];
    extended_mass(&ext, &mut me);
    let mut u = vec![0.0; ne];
    pose.extended_velocity(&sd[..4], &mut u);
    // the rolling velocities seen through the extended coordinates
    close(
        pose.kinetic_energy(&sd[..4]),
        _core::multibody::impact::quadratic(&me, &u),
        1e-13,
        "kinetic energy",
    );
    let (b, l) = tree.point("swing foot centre");
    let c2 = pose.point(b, &l);
    let contact = [c2[0], c2[1], c2[2] - 0.3];
    let mut g = vec![0.0; 3 * ne];
    contact_rows(&ext, b, contact, &mut g);
    let mut up = vec![0.0; ne];
    let mut lam = vec![0.0; 3];
    assert!(solve_impact(&me, &g, 3, &u, &mut up, &mut lam));
    // the contact point stops
    let after = ext.motion(&up);
    let vc = ext.point_velocity(&after, b, contact);
    for v in vc {
        assert!(v.abs() < 1e-13);
    }
    let before = ext.angular_momentum(&u, contact, &[0, 1]);
    let after_h = ext.angular_momentum(&up, contact, &[0, 1]);
    for k in 0..3 {
        close(
            before[k],
            after_h[k],
            1e-12,
            "angular momentum about the contact",
        );
    }
    // the free joint: momentum of the swing... the stance leg about the hip axis is
    // not conserved (the impulse acts on the swing leg); the swing leg's about the
    // hip axis is not either; the whole walker's about the contact is.
    let _ = Dual::<1>::constant(0.0).value();
}

/// A leg pair on a rolling disk compiled for its banked frame
/// (multibody::banked_form) equals the recursive passes, for the swing
/// coordinate absolute (the 3-D walker's) or relative to the stance leg with
/// an offset, an axle either way round, and gravity with a sideways part.
#[test]
fn banked_form_equals_the_recursive_passes_in_any_pitch_coordinates() {
    use _core::multibody::banked_form::BankedForm;
    let inertia = [
        [0.2, 0.01, -0.02],
        [0.01, 0.18, 0.015],
        [-0.02, 0.015, 0.03],
    ];
    let mut stance = Body {
        name: "stance".to_string(),
        mass: 1.3,
        com: [0.02, -0.03, 0.4],
        inertia,
        parent: 0,
        joint: None,
    };
    stance.add_point_mass(0.7, [0.0, 0.08, 0.7]);
    let mut compared = 0;
    for axis_y in [-1.0, 1.0] {
        let mut tree = Tree::new(
            BaseKind::RollingDisk {
                radius: 0.25,
                steering_damping: 0.2,
            },
            stance.clone(),
        );
        let swing = Body {
            name: "swing".to_string(),
            mass: 0.9,
            com: [-0.01, 0.05, -0.35],
            inertia,
            parent: 0,
            joint: None,
        };
        tree.add(
            0,
            Joint::revolute([0.0, 0.16, 0.7], [0.0, axis_y, 0.0]).with_spring(0.8, 0.15),
            swing,
        );
        let mut absolute = CoordinateMap::new(4, 4);
        absolute
            .set(0, &[(0, 1.0)], 0.0)
            .set(1, &[(1, 1.0)], 0.0)
            .set(2, &[(2, 1.0)], 0.0)
            .set(3, &[(3, -axis_y), (2, axis_y)], 0.0);
        let mut relative = absolute.clone();
        relative.set(3, &[(3, 1.0)], 0.05);
        for map in [absolute, relative] {
            let form = BankedForm::compile(&tree, &map).expect("a leg pair on a disk");
            let g = [0.3, -0.1, -9.7];
            for x in [
                [0.1, -0.05, 0.21, -0.15, 0.3, -0.2, -0.32, -0.35],
                [-0.7, 0.4, -0.3, 0.45, -1.1, 0.9, 1.2, -0.7],
            ] {
                let s = map.apply(&x[..4], true);
                let pose = Pose::<Space, f64>::new(&tree, &s, [0.0, 0.0, 0.25 * x[1].cos()]);
                let (mut m_rec, mut h_rec) = ([0.0; 16], [0.0; 4]);
                equations_of_motion(&pose, &map, &x[4..], g, &mut m_rec, &mut h_rec);
                let (mut m, mut h) = ([0.0; 16], [0.0; 4]);
                form.equations(&x[..4], &x[4..], &g, &mut m, &mut h);
                for i in 0..16 {
                    close(m[i], m_rec[i], 1e-13, &format!("M[{i}]"));
                }
                for i in 0..4 {
                    close(h[i], h_rec[i], 1e-13, &format!("h[{i}]"));
                }
                compared += 1;
            }
        }
    }
    assert_eq!(compared, 8);
}
