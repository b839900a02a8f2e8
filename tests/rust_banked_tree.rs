//! Any tree on a rolling disk with one bank compiled for its banked frame
//! (multibody::banked_tree) equals the recursive passes: M and h to 1e-13
//! on trees of one to four bodies (a chain and a branching tree), with
//! absolute, relative and held joint variables, springs and dampers on
//! free and held joints, steering damping, a point pivot (radius 0),
//! centres of mass off every axis and on them, full inertias, gravity with
//! a sideways part, at generic states and at symmetric ones (zero bank,
//! zero rates); so does M q'' + h formed without M (`residual`). Its
//! derivatives on dual numbers equal central differences.
mod common;
use common::close;

use _core::dual::Dual;
use _core::multibody::banked_tree::BankedTree;
use _core::multibody::dynamics::{Pose, equations_of_motion};
use _core::multibody::{BaseKind, Body, CoordinateMap, Joint, Space, Tree};

fn body(name: &str, mass: f64, com: [f64; 3], k: f64) -> Body {
    Body {
        name: name.to_string(),
        mass,
        com,
        inertia: [
            [0.2 * k, 0.01 * k, -0.02 * k],
            [0.01 * k, 0.18 * k, 0.015 * k],
            [-0.02 * k, 0.015 * k, 0.03 * k],
        ],
        parent: 0,
        joint: None,
    }
}

/// A tree of `nb` bodies (1 to 4) on a disk of `radius`: the root (a
/// stance shank), then a thigh on it, a swing thigh on the thigh, a swing
/// shank on the swing thigh (`branching`: the swing thigh on the root).
/// `offsets`: centres of mass and joints off the body's axis (else on it).
fn tree(nb: usize, radius: f64, branching: bool, offsets: bool) -> Tree {
    let off = if offsets { 1.0 } else { 0.0 };
    let mut root = body("stance shank", 0.4, [0.02 * off, -0.03 * off, 0.3], 1.0);
    root.add_point_mass(0.3 * off, [0.0, 0.05, 0.45]);
    let mut t = Tree::new(
        BaseKind::RollingDisk {
            radius,
            steering_damping: 0.2 * off,
        },
        root,
    );
    let axis = |s: f64| [0.0, s, 0.0];
    if nb > 1 {
        t.add(
            0,
            Joint::revolute([0.01 * off, 0.0, 0.55], axis(-1.0)).with_spring(0.6 * off, 0.1),
            body("thigh", 0.6, [-0.01 * off, 0.02 * off, 0.2], 0.7),
        );
    }
    if nb > 2 {
        let parent = if branching { 0 } else { 1 };
        t.add(
            parent,
            Joint::revolute([0.0, 0.16 * off, 0.45], axis(1.0)).with_spring(0.8, 0.15 * off),
            body("swing thigh", 0.6, [0.0, 0.01 * off, -0.2], 0.7),
        );
    }
    if nb > 3 {
        t.add(
            2,
            Joint::revolute([0.0, 0.0, -0.45], axis(-1.0)).with_spring(0.3 * off, 0.05),
            body("swing shank", 0.4, [0.01 * off, 0.0, -0.25], 1.0),
        );
    }
    t
}

/// Coordinates (heading, bank, then pitches) and the joint variables:
/// `absolute`: a pitch per body, joint = q_i - q_parent (signed by the
/// axis); else relative joint angles with offsets; `held`: the joints
/// held at these angles (no coordinate), by body.
fn map(t: &Tree, absolute: bool, held: &[(usize, f64)]) -> CoordinateMap {
    let nb = t.bodies.len();
    let free: Vec<usize> = (0..nb)
        .filter(|i| held.iter().all(|&(b, _)| b != *i))
        .collect();
    let coord = |i: usize| 2 + free.iter().position(|&f| f == i).unwrap();
    let mut m = CoordinateMap::new(nb + 2, 2 + free.len());
    m.set(0, &[(0, 1.0)], 0.0)
        .set(1, &[(1, 1.0)], 0.0)
        .set(2, &[(2, 1.0)], 0.0);
    for i in 1..nb {
        if let Some(&(_, a)) = held.iter().find(|&&(b, _)| b == i) {
            m.set(2 + i, &[], a);
            continue;
        }
        let j = t.bodies[i].joint.as_ref().unwrap();
        let a = -j.axis[1];
        if absolute {
            // the body's pitch about -y less its nearest free ancestor's
            // (and the held angles between)
            let mut p = t.bodies[i].parent;
            let mut offset = 0.0;
            while let Some(&(_, h)) = held.iter().find(|&&(b, _)| b == p) {
                let jp = t.bodies[p].joint.as_ref().unwrap();
                offset += -jp.axis[1] * h;
                p = t.bodies[p].parent;
            }
            m.set(2 + i, &[(coord(i), a), (coord(p), -a)], -a * offset);
        } else {
            m.set(2 + i, &[(coord(i), 1.0)], 0.05 * i as f64);
        }
    }
    m
}

fn compare(t: &Tree, m: &CoordinateMap, x: &[f64], what: &str) {
    let n = m.ncoords;
    let form = BankedTree::compile(t, m).unwrap_or_else(|| panic!("{what}: one bank"));
    assert_eq!(form.coordinates(), n);
    let g = [0.3, -0.1, -9.7];
    let radius = match t.base {
        BaseKind::RollingDisk { radius, .. } => radius,
        _ => unreachable!(),
    };
    let s = m.apply(&x[..n], true);
    let pose = Pose::<Space, f64>::new(t, &s, [0.0, 0.0, radius * x[1].cos()]);
    let (mut m_rec, mut h_rec) = ([0.0; 64], [0.0; 8]);
    equations_of_motion(&pose, m, &x[n..2 * n], g, &mut m_rec, &mut h_rec);
    let (mut mm, mut h) = ([0.0; 64], [0.0; 8]);
    let v = form.equations(&x[..n], &x[n..2 * n], &g, &mut mm, &mut h);
    for i in 0..n * n {
        close(mm[i], m_rec[i], 1e-13, &format!("{what}: M[{i}]"));
    }
    for i in 0..n {
        close(h[i], h_rec[i], 1e-13, &format!("{what}: h[{i}]"));
    }
    // M q'' + h without M, at some accelerations
    let qdd: Vec<f64> = (0..n).map(|k| 0.3 - 0.17 * k as f64).collect();
    let mut r = [0.0; 8];
    let vr = form.residual(&x[..n], &x[n..2 * n], &qdd, &g, &mut r);
    for i in 0..n {
        let expect = h[i] + (0..n).map(|k| mm[i * n + k] * qdd[k]).sum::<f64>();
        close(r[i], expect, 1e-13, &format!("{what}: (M q'' + h)[{i}]"));
    }
    assert_eq!(vr, v, "{what}: the centre's velocity");
    // the disk centre's ground velocity
    let sd = m.apply(&x[n..2 * n], false);
    for (k, vk) in v.iter().enumerate() {
        let expect: f64 = (0..3).map(|j| pose.base_v[j][k] * sd[j]).sum();
        close(*vk, expect, 1e-13, &format!("{what}: centre velocity {k}"));
    }
}

fn states(n: usize) -> Vec<(String, Vec<f64>)> {
    let generic: Vec<f64> = (0..2 * n)
        .map(|i| 0.37 * ((i as f64) * 1.7 + 0.3).sin() - 0.1 * i as f64 * 0.1)
        .collect();
    let mut symmetric = vec![0.0; 2 * n];
    for k in 2..n {
        symmetric[k] = 0.2 * (k as f64 - 3.0);
        symmetric[n + k] = -0.4 + 0.3 * k as f64;
    }
    vec![
        ("generic".to_string(), generic),
        ("zero heading, bank and their rates".to_string(), symmetric),
        ("at rest, upright".to_string(), vec![0.0; 2 * n]),
    ]
}

#[test]
fn banked_tree_equals_the_recursive_passes() {
    let mut compared = 0;
    for nb in 1..=4 {
        for branching in [false, true] {
            if branching && nb < 3 {
                continue;
            }
            for offsets in [true, false] {
                for radius in [0.3, 0.0] {
                    let t = tree(nb, radius, branching, offsets);
                    let mut maps = vec![
                        ("absolute".to_string(), map(&t, true, &[])),
                        ("relative".to_string(), map(&t, false, &[])),
                    ];
                    if nb > 1 {
                        maps.push(("held knee".to_string(), map(&t, true, &[(1, 0.1)])));
                    }
                    if nb == 4 {
                        maps.push((
                            "both held".to_string(),
                            map(&t, true, &[(1, 0.1), (3, -0.2)]),
                        ));
                        maps.push(("relative, held".to_string(), map(&t, false, &[(3, 0.0)])));
                    }
                    for (name, m) in &maps {
                        for (sname, x) in states(m.ncoords) {
                            let what = format!(
                                "{nb} bodies, branching {branching}, offsets {offsets}, \
                                 radius {radius}, {name}, {sname}"
                            );
                            compare(&t, m, &x, &what);
                            compared += 1;
                        }
                    }
                }
            }
        }
    }
    assert_eq!(compared, 252);
}

/// Not one bank: a joint about another axis, or a planar base.
#[test]
fn banked_tree_declines_other_trees() {
    let mut t = tree(2, 0.3, false, true);
    let m = map(&t, true, &[]);
    assert!(BankedTree::compile(&t, &m).is_some());
    t.add(
        1,
        Joint::revolute([0.0, 0.0, 0.4], [1.0, 0.0, 0.0]),
        body("tilted", 0.2, [0.0, 0.0, 0.1], 1.0),
    );
    let m = map(&t, false, &[]);
    assert!(BankedTree::compile(&t, &m).is_none(), "a joint about x");
    let planar = Tree::new(
        BaseKind::RollingArc { radius: 0.3 },
        body("leg", 1.0, [0.0, 0.0, 0.5], 1.0),
    );
    let mut pm = CoordinateMap::new(1, 1);
    pm.set(0, &[(0, 1.0)], 0.0);
    assert!(BankedTree::compile(&planar, &pm).is_none(), "a planar base");
}

/// M and h on dual numbers: their derivatives along every coordinate and
/// rate equal central differences of the plain values (the four-body tree,
/// one knee held, at a generic state and at the symmetric one).
#[test]
fn banked_tree_derivatives_equal_central_differences() {
    let t = tree(4, 0.3, false, true);
    let m = map(&t, true, &[(1, 0.1)]);
    let n = m.ncoords;
    let form = BankedTree::compile(&t, &m).unwrap();
    let g = [0.3, -0.1, -9.7];
    for (sname, x) in states(n) {
        let mut xd = [Dual::<10>::constant(0.0); 10];
        for i in 0..2 * n {
            xd[i] = Dual::variable(x[i], i);
        }
        let (mut md, mut hd) = (
            [Dual::<10>::constant(0.0); 64],
            [Dual::<10>::constant(0.0); 8],
        );
        form.equations(&xd[..n], &xd[n..2 * n], &g, &mut md, &mut hd);
        for j in 0..2 * n {
            let eval = |e: f64| {
                let mut y = x.clone();
                y[j] += e;
                let (mut mm, mut h) = ([0.0; 64], [0.0; 8]);
                form.equations(&y[..n], &y[n..2 * n], &g, &mut mm, &mut h);
                (mm, h)
            };
            let e = 1e-6;
            let ((mp, hp), (mn, hn)) = (eval(e), eval(-e));
            for i in 0..n * n {
                close(
                    md[i].d[j],
                    (mp[i] - mn[i]) / (2.0 * e),
                    1e-7,
                    &format!("{sname}: dM[{i}]/dx{j}"),
                );
            }
            for i in 0..n {
                close(
                    hd[i].d[j],
                    (hp[i] - hn[i]) / (2.0 * e),
                    1e-7,
                    &format!("{sname}: dh[{i}]/dx{j}"),
                );
                assert!(hd[i].v.is_finite());
            }
        }
    }
}
