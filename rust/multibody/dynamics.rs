//! Recursive dynamics over a [`Tree`]: kinematics, inverse dynamics
//! (Newton-Euler), the mass matrix, point velocities and Jacobians, energy and
//! angular momentum, for any [`Geometry`] and any scalar.
//!
//! Choice of algorithm. The equations of motion M(q) q'' + h(q, q') = 0 come
//! from the recursive Newton-Euler algorithm (RNEA): one forward pass of
//! velocities and accelerations from the base out, one backward pass of
//! forces from the leaves in, joint forces read off as the projections of the
//! transmitted loads on the joint axes. h is one RNEA with q'' = 0 and gravity
//! (an upward acceleration of the base); column j of M is one RNEA with
//! q'' = e_j, no velocity and no gravity. With the 2 to 4 degrees of freedom of
//! a walker this costs about what a composite-rigid-body pass would, it needs
//! no second algorithm, and the same backward pass gives the constraint
//! torques of locked joints (knee locking torques). The configuration-only
//! work (orientations, joint positions, world axes, the base's motion
//! subspace) is done once per call in [`Pose`] and shared by all passes.
//!
//! Everything is generic over the scalar `T: Real`, so dual numbers give exact
//! Jacobians, and over the space `G: Geometry<T>`, so one code serves planar
//! and 3-D walkers. Fixed-size arrays; nothing allocates.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::algebra::Geometry;
use super::tree::{BaseKind, CoordinateMap, MAX_BODIES, MAX_VARS, Tree};
use crate::dual::Real;

/// A tree at one configuration: everything that depends on positions only.
pub struct Pose<'a, G: Geometry<T>, T: Real> {
    pub tree: &'a Tree,
    /// Joint variables (base variables first, then one per joint).
    pub s: [T; MAX_VARS],
    /// Orientation of each body frame.
    pub rot: [G::R; MAX_BODIES],
    /// World position of each body frame's origin (its joint, or the base
    /// reference point for the root).
    pub origin: [G::V; MAX_BODIES],
    /// Each body's centre of mass relative to its origin, in the world.
    pub com: [G::V; MAX_BODIES],
    /// Each body's joint axis in the world (unused for the root).
    pub axis: [G::W; MAX_BODIES],
    /// Each body's inertia about its centre of mass, in the world.
    pub iw: [G::J; MAX_BODIES],
    /// Each body's origin relative to its parent's (unused for the root).
    pub rel: [G::V; MAX_BODIES],
    /// Each body's parent (the root's own index for the root).
    pub parent: [usize; MAX_BODIES],
    /// The base's motion subspace: per base variable, the root's angular
    /// velocity and its origin's velocity per unit rate.
    pub base_w: [G::W; 6],
    pub base_v: [G::V; 6],
    /// Number of base variables.
    pub nbase: usize,
    kind: BaseKind,
    /// Extra data of the rolling disk: the frame after heading and bank
    /// (x', banked z'') and the heading axis, for the bias acceleration.
    disk: Option<DiskFrame<G, T>>,
}

#[derive(Clone, Copy)]
struct DiskFrame<G: Geometry<T>, T: Real> {
    /// (heading axis z, banked x', pitch axis) as world angular unit vectors.
    axes: [G::W; 3],
    /// Radius times the banked up axis z'' (centre minus contact point).
    up: G::V,
}

/// Output of the backward pass: the generalised forces on the joint
/// variables (the loads transmitted across each joint, projected on its
/// motion; for a locked joint, its constraint torque).
pub struct Loads<T: Real> {
    pub tau: [T; MAX_VARS],
}

/// Velocities of every body: angular and of its origin.
pub struct Motion<G: Geometry<T>, T: Real> {
    pub w: [G::W; MAX_BODIES],
    pub v: [G::V; MAX_BODIES],
}

impl<'a, G: Geometry<T>, T: Real> Pose<'a, G, T> {
    /// The pose at joint variables `s` (base variables, then joints), the
    /// root's origin at `base_origin` (world). For a rolling base, the
    /// variables are its angles; for a free base, only its orientation angles
    /// matter (see [`BaseKind`]).
    #[inline(always)]
    pub fn new(tree: &'a Tree, s: &[T], base_origin: G::V) -> Self {
        Self::new_n::<0>(tree, s, base_origin)
    }

    /// [`Self::new`] for a tree of exactly `NB` bodies (0: any), so that the
    /// passes over the bodies unroll in a model's hot path.
    #[inline(always)]
    pub fn new_n<const NB: usize>(tree: &'a Tree, s: &[T], base_origin: G::V) -> Self {
        let nb = bodies::<NB>(tree);
        let nv = tree.nvars();
        let zero = T::cst(0.0);
        // built in place (the struct is large in 3-D: no moves of its arrays)
        let mut p = Pose {
            tree,
            s: [zero; MAX_VARS],
            rot: [G::identity(); MAX_BODIES],
            origin: [G::zero_v(); MAX_BODIES],
            com: [G::zero_v(); MAX_BODIES],
            axis: [G::zero_w(); MAX_BODIES],
            iw: [G::zero_j(); MAX_BODIES],
            rel: [G::zero_v(); MAX_BODIES],
            parent: [0usize; MAX_BODIES],
            base_w: [G::zero_w(); 6],
            base_v: [G::zero_v(); 6],
            nbase: tree.nbase(),
            kind: tree.base,
            disk: None,
        };
        p.s[..nv].copy_from_slice(&s[..nv]);
        let sv = &p.s;
        // the root's orientation
        match tree.base {
            BaseKind::RollingArc { radius } => {
                // one angle about -y; the centre stays at height R and rolls
                p.rot[0] = G::turn(&G::identity(), &[0.0, -1.0, 0.0], sv[0]);
                p.base_w[0] = G::rotate_w(&G::identity(), &[0.0, -1.0, 0.0]);
                // w x (R up): the centre moves downhill by -R per unit angle
                p.base_v[0] = G::cross_wv(
                    p.base_w[0],
                    G::scale_v(G::unit_v(G::LIN - 1), T::cst(radius)),
                );
            }
            BaseKind::RollingDisk { radius, .. } => {
                // heading psi about z, bank phi about x', pitch theta about -y''
                let rz = G::turn(&G::identity(), &[0.0, 0.0, 1.0], sv[0]);
                let rzx = G::turn(&rz, &[1.0, 0.0, 0.0], sv[1]);
                p.rot[0] = G::turn(&rzx, &[0.0, -1.0, 0.0], sv[2]);
                let axes = [
                    G::rotate_w(&G::identity(), &[0.0, 0.0, 1.0]),
                    G::rotate_w(&rz, &[1.0, 0.0, 0.0]),
                    G::rotate_w(&rzx, &[0.0, -1.0, 0.0]),
                ];
                let up = G::scale_v(G::rotate_v(&rzx, &[0.0, 0.0, 1.0]), T::cst(radius));
                for k in 0..3 {
                    p.base_w[k] = axes[k];
                    p.base_v[k] = G::cross_wv(axes[k], up);
                }
                p.disk = Some(DiskFrame { axes, up });
            }
            BaseKind::Free { .. } => {
                // velocity level only: orientation and positions come from
                // the pose of a rolling tree (see `extended`)
                set_free_subspace::<G, T>(&mut p.base_w, &mut p.base_v);
            }
        }
        p.origin[0] = base_origin;
        let b0 = &tree.bodies[0];
        p.com[0] = G::rotate_v(&p.rot[0], &b0.com);
        p.iw[0] = G::world_inertia(&p.rot[0], &b0.inertia);
        let nbase = p.nbase;
        for i in 1..nb {
            let b = &tree.bodies[i];
            let pa = b.parent;
            let j = b.joint.as_ref().expect("non-root bodies have a joint");
            let angle = p.s[nbase + i - 1];
            p.parent[i] = pa;
            p.rel[i] = G::rotate_v(&p.rot[pa], &j.origin);
            p.origin[i] = G::add_v(p.origin[pa], p.rel[i]);
            p.axis[i] = G::rotate_w(&p.rot[pa], &j.axis);
            p.rot[i] = G::turn(&p.rot[pa], &j.axis, angle);
            p.com[i] = G::rotate_v(&p.rot[i], &b.com);
            p.iw[i] = G::world_inertia(&p.rot[i], &b.inertia);
        }
        p
    }

    /// The same configuration seen by `free`, the same bodies on a free
    /// base: extended coordinates (root origin velocity, root angular
    /// velocity, joint rates) for impacts.
    pub fn extended<'b>(&self, free: &'b Tree) -> Pose<'b, G, T> {
        debug_assert!(matches!(free.base, BaseKind::Free { .. }));
        debug_assert_eq!(free.bodies.len(), self.tree.bodies.len());
        let nbase = free.nbase();
        let mut s = [T::cst(0.0); MAX_VARS];
        let nj = self.tree.bodies.len() - 1;
        s[nbase..nbase + nj].copy_from_slice(&self.s[self.nbase..self.nbase + nj]);
        let mut base_w = [G::zero_w(); 6];
        let mut base_v = [G::zero_v(); 6];
        set_free_subspace::<G, T>(&mut base_w, &mut base_v);
        Pose {
            tree: free,
            s,
            rot: self.rot,
            origin: self.origin,
            com: self.com,
            axis: self.axis,
            iw: self.iw,
            rel: self.rel,
            parent: self.parent,
            base_w,
            base_v,
            nbase,
            kind: free.base,
            disk: None,
        }
    }

    /// Extended velocities (root origin velocity, root angular velocity,
    /// joint rates) of this pose's motion at rates `sd`.
    pub fn extended_velocity(&self, sd: &[T], out: &mut [T]) {
        let m = self.motion(sd);
        for i in 0..G::LIN {
            out[i] = G::comp_v(m.v[0], i);
        }
        for i in 0..G::ANG {
            out[G::LIN + i] = G::dot_w(G::unit_w(i), m.w[0]);
        }
        let nj = self.tree.bodies.len() - 1;
        out[G::LIN + G::ANG..G::LIN + G::ANG + nj]
            .copy_from_slice(&sd[self.nbase..self.nbase + nj]);
    }

    /// World position of a point at `local` (body-frame) on body `i`.
    pub fn point(&self, i: usize, local: &super::algebra::C3) -> G::V {
        G::add_v(self.origin[i], G::rotate_v(&self.rot[i], local))
    }

    /// World position of body `i`'s centre of mass.
    pub fn com_position(&self, i: usize) -> G::V {
        G::add_v(self.origin[i], self.com[i])
    }

    /// Velocities of all bodies for joint rates `sd`.
    pub fn motion(&self, sd: &[T]) -> Motion<G, T> {
        let tree = self.tree;
        let mut w = [G::zero_w(); MAX_BODIES];
        let mut v = [G::zero_v(); MAX_BODIES];
        for k in 0..self.nbase {
            w[0] = G::add_w(w[0], G::scale_w(self.base_w[k], sd[k]));
            v[0] = G::add_v(v[0], G::scale_v(self.base_v[k], sd[k]));
        }
        for i in 1..tree.bodies.len() {
            let p = self.parent[i];
            w[i] = G::add_w(w[p], G::scale_w(self.axis[i], sd[self.nbase + i - 1]));
            v[i] = G::add_v(v[p], G::cross_wv(w[p], self.rel[i]));
        }
        Motion { w, v }
    }

    /// Velocity of a world point `at` moving with body `i`.
    pub fn point_velocity(&self, m: &Motion<G, T>, i: usize, at: G::V) -> G::V {
        G::add_v(m.v[i], G::cross_wv(m.w[i], G::sub_v(at, self.origin[i])))
    }

    /// Jacobian of the velocity of the material point of body `i` at world
    /// point `at` with respect to the joint rates: one column per variable.
    pub fn point_jacobian(&self, i: usize, at: G::V, cols: &mut [G::V]) {
        let nv = self.tree.nvars();
        let zero = T::cst(0.0);
        for (k, col) in cols.iter_mut().enumerate().take(nv) {
            let mut e = [zero; MAX_VARS];
            e[k] = T::cst(1.0);
            let m = self.motion(&e[..nv]);
            *col = self.point_velocity(&m, i, at);
        }
    }

    /// Recursive Newton-Euler: generalised forces on the joint variables that
    /// produce accelerations `sdd` at rates `sd` (None: at rest, and no
    /// velocity-product terms), with gravity `gravity` (world vector, None:
    /// none) entering as an upward acceleration of the base.
    #[inline(always)]
    pub fn inverse_dynamics(&self, sd: Option<&[T]>, sdd: &[T], gravity: Option<G::V>) -> Loads<T> {
        self.inverse_dynamics_opt(sd, Some(sdd), gravity)
    }

    /// [`Self::inverse_dynamics`] with `sdd = None` for zero accelerations
    /// (the bias forces), skipping their terms.
    #[inline(always)]
    pub fn inverse_dynamics_opt(
        &self,
        sd: Option<&[T]>,
        sdd: Option<&[T]>,
        gravity: Option<G::V>,
    ) -> Loads<T> {
        self.inverse_dynamics_n::<0>(sd, sdd, gravity)
    }

    /// [`Self::inverse_dynamics_opt`] for a tree of exactly `NB` bodies (0: any).
    #[inline(always)]
    pub fn inverse_dynamics_n<const NB: usize>(
        &self,
        sd: Option<&[T]>,
        sdd: Option<&[T]>,
        gravity: Option<G::V>,
    ) -> Loads<T> {
        let tree = self.tree;
        let nb = bodies::<NB>(tree);
        let nbase = self.nbase;
        let mut w = [G::zero_w(); MAX_BODIES];
        let mut al = [G::zero_w(); MAX_BODIES];
        let mut acc = [G::zero_v(); MAX_BODIES];
        // the base
        if let Some(sdd) = sdd {
            for k in 0..nbase {
                al[0] = G::add_w(al[0], G::scale_w(self.base_w[k], sdd[k]));
                acc[0] = G::add_v(acc[0], G::scale_v(self.base_v[k], sdd[k]));
            }
        }
        if let Some(sd) = sd {
            for k in 0..nbase {
                w[0] = G::add_w(w[0], G::scale_w(self.base_w[k], sd[k]));
            }
            if let (BaseKind::RollingDisk { .. }, Some(d)) = (self.kind, &self.disk) {
                // d/dt of the motion subspace times the rates: the frame after
                // heading and bank turns at w_hb = psi' z + phi' x'
                let w_hb = G::add_w(G::scale_w(d.axes[0], sd[0]), G::scale_w(d.axes[1], sd[1]));
                let w_h = G::scale_w(d.axes[0], sd[0]);
                // angular: phi' (w_h x x') + theta' (w_hb x pitch axis)
                let c_w = G::add_w(
                    G::scale_w(G::cross_ww(w_h, d.axes[1]), sd[1]),
                    G::scale_w(G::cross_ww(w_hb, d.axes[2]), sd[2]),
                );
                // linear (centre): c_w x up + w x (w_hb x up)
                let c_v = G::add_v(
                    G::cross_wv(c_w, d.up),
                    G::cross_wv(w[0], G::cross_wv(w_hb, d.up)),
                );
                al[0] = G::add_w(al[0], c_w);
                acc[0] = G::add_v(acc[0], c_v);
            }
        }
        if let Some(g) = gravity {
            acc[0] = G::sub_v(acc[0], g);
        }
        for i in 1..nb {
            let p = self.parent[i];
            let k = nbase + i - 1;
            let r = self.rel[i];
            al[i] = match sdd {
                Some(sdd) => G::add_w(al[p], G::scale_w(self.axis[i], sdd[k])),
                None => al[p],
            };
            acc[i] = G::add_v(acc[p], G::cross_wv(al[p], r));
            if let Some(sd) = sd {
                let rel = G::scale_w(self.axis[i], sd[k]);
                w[i] = G::add_w(w[p], rel);
                al[i] = G::add_w(al[i], G::cross_ww(w[p], rel));
                acc[i] = G::add_v(acc[i], G::cross_wv(w[p], G::cross_wv(w[p], r)));
            }
        }
        // backward pass
        let mut moment = [G::zero_w(); MAX_BODIES];
        let mut force = [G::zero_v(); MAX_BODIES];
        for i in (0..nb).rev() {
            let b = &tree.bodies[i];
            let rc = self.com[i];
            let mut ac = G::add_v(acc[i], G::cross_wv(al[i], rc));
            let mut n = G::j_times(self.iw[i], al[i]);
            if sd.is_some() {
                ac = G::add_v(ac, G::cross_wv(w[i], G::cross_wv(w[i], rc)));
                let iw = G::j_times(self.iw[i], w[i]);
                n = G::add_w(n, G::cross_ww(w[i], iw));
            }
            let f = G::scale_v(ac, T::cst(b.mass));
            n = G::add_w(n, G::cross_vv(rc, f));
            force[i] = G::add_v(force[i], f);
            moment[i] = G::add_w(moment[i], n);
            if i > 0 {
                let p = self.parent[i];
                let r = self.rel[i];
                force[p] = G::add_v(force[p], force[i]);
                moment[p] = G::add_w(moment[p], G::add_w(moment[i], G::cross_vv(r, force[i])));
            }
        }
        let mut tau = [T::cst(0.0); MAX_VARS];
        for k in 0..nbase {
            tau[k] = G::dot_w(self.base_w[k], moment[0]) + G::dot_v(self.base_v[k], force[0]);
        }
        for i in 1..nb {
            tau[nbase + i - 1] = G::dot_w(self.axis[i], moment[i]);
        }
        Loads { tau }
    }

    /// Kinetic energy at joint rates `sd`.
    pub fn kinetic_energy(&self, sd: &[T]) -> T {
        let m = self.motion(sd);
        let mut ke = T::cst(0.0);
        for (i, b) in self.tree.bodies.iter().enumerate() {
            let vc = G::add_v(m.v[i], G::cross_wv(m.w[i], self.com[i]));
            let iw = G::j_times(self.iw[i], m.w[i]);
            ke = ke + (G::dot_v(vc, vc) * b.mass + G::dot_w(m.w[i], iw)) * 0.5;
        }
        ke
    }

    /// Potential energy -sum m g . r_com, positions as in the pose.
    pub fn potential_energy(&self, gravity: G::V) -> T {
        let mut pe = T::cst(0.0);
        for (i, b) in self.tree.bodies.iter().enumerate() {
            pe = pe - G::dot_v(gravity, self.com_position(i)) * b.mass;
        }
        pe
    }

    /// Angular momentum about world point `about` of the bodies in `which`.
    pub fn angular_momentum(&self, sd: &[T], about: G::V, which: &[usize]) -> G::W {
        let m = self.motion(sd);
        let mut h = G::zero_w();
        for &i in which {
            let b = &self.tree.bodies[i];
            let vc = G::add_v(m.v[i], G::cross_wv(m.w[i], self.com[i]));
            let r = G::sub_v(self.com_position(i), about);
            let spin = G::j_times(self.iw[i], m.w[i]);
            h = G::add_w(
                h,
                G::add_w(spin, G::cross_vv(r, G::scale_v(vc, T::cst(b.mass)))),
            );
        }
        h
    }
}

/// World position of the point `local` on body `body` at joint variables
/// `s`, the root's origin at `base_origin`: only the chain from the root to
/// that body is walked (guards evaluate this many times per step). Rolling
/// bases (arc or disk); a free base has no configuration of its own.
pub fn chain_point<G: Geometry<T>, T: Real>(
    tree: &Tree,
    s: &[T],
    base_origin: G::V,
    body: usize,
    local: &super::algebra::C3,
) -> G::V {
    let nbase = tree.nbase();
    let mut path = [0usize; MAX_BODIES];
    let mut len = 0;
    let mut i = body;
    while i != 0 {
        path[len] = i;
        len += 1;
        i = tree.bodies[i].parent;
    }
    let mut rot = match tree.base {
        BaseKind::RollingDisk { .. } => {
            let rz = G::turn(&G::identity(), &[0.0, 0.0, 1.0], s[0]);
            let rzx = G::turn(&rz, &[1.0, 0.0, 0.0], s[1]);
            G::turn(&rzx, &[0.0, -1.0, 0.0], s[2])
        }
        _ => G::turn(&G::identity(), &[0.0, -1.0, 0.0], s[0]),
    };
    let mut at = base_origin;
    for k in (0..len).rev() {
        let i = path[k];
        let j = tree.bodies[i].joint.as_ref().expect("joint");
        at = G::add_v(at, G::rotate_v(&rot, &j.origin));
        rot = G::turn(&rot, &j.axis, s[nbase + i - 1]);
    }
    G::add_v(at, G::rotate_v(&rot, local))
}

fn set_free_subspace<G: Geometry<T>, T: Real>(base_w: &mut [G::W; 6], base_v: &mut [G::V; 6]) {
    for i in 0..G::LIN {
        base_v[i] = G::unit_v(i);
    }
    for i in 0..G::ANG {
        base_w[G::LIN + i] = G::unit_w(i);
    }
}

/// The mass matrix in a model's coordinates (map `map`): M = A^T M_s A with
/// M_s the joint-space mass matrix by the composite-rigid-body algorithm:
/// composite second moments accumulated from the leaves in, then for each
/// joint variable the momentum its unit rate gives its subtree, projected on
/// its own and every ancestor's motion. `m` is ncoords x ncoords, row-major.
#[inline(always)]
pub fn mass_matrix<G: Geometry<T>, T: Real>(pose: &Pose<G, T>, map: &CoordinateMap, m: &mut [T]) {
    mass_matrix_n::<0, G, T>(pose, map, m)
}

/// [`mass_matrix`] for a tree of exactly `NB` bodies (0: any).
#[inline(always)]
pub fn mass_matrix_n<const NB: usize, G: Geometry<T>, T: Real>(
    pose: &Pose<G, T>,
    map: &CoordinateMap,
    m: &mut [T],
) {
    let tree = pose.tree;
    let nb = bodies::<NB>(tree);
    let nbase = pose.nbase;
    let n = map.ncoords;
    let zero = T::cst(0.0);
    for v in m[..n * n].iter_mut() {
        *v = zero;
    }
    let mut cm = [zero; MAX_BODIES];
    let mut ch = [G::zero_v(); MAX_BODIES];
    let mut cj = [G::zero_j(); MAX_BODIES];
    for (i, b) in tree.bodies.iter().enumerate() {
        cm[i] = T::cst(b.mass);
        ch[i] = G::scale_v(pose.com[i], T::cst(b.mass));
        cj[i] = G::about_origin(pose.iw[i], b.mass, pose.com[i]);
    }
    for i in (1..nb).rev() {
        let p = pose.parent[i];
        let d = pose.rel[i];
        cj[p] = G::add_j(cj[p], G::shift_j(cj[i], cm[i], ch[i], d));
        ch[p] = G::add_v(ch[p], G::add_v(ch[i], G::scale_v(d, cm[i])));
        cm[p] = cm[p] + cm[i];
    }
    let mut emit = |a: usize, b: usize, val: T| {
        for &(ca, fa) in map.terms(a) {
            for &(cb, fb) in map.terms(b) {
                m[ca * n + cb] = m[ca * n + cb] + val * (fa * fb);
            }
        }
    };
    for i in 1..nb {
        let k = nbase + i - 1;
        if map.terms(k).is_empty() {
            continue;
        }
        // momentum of subtree i for a unit rate of its joint, about origin i
        let mut l = G::j_times(cj[i], pose.axis[i]);
        let p = G::cross_wv(pose.axis[i], ch[i]);
        emit(k, k, G::dot_w(pose.axis[i], l));
        let mut j = i;
        while j != 0 {
            l = G::add_w(l, G::cross_vv(pose.rel[j], p));
            j = pose.parent[j];
            if j != 0 {
                let kj = nbase + j - 1;
                let val = G::dot_w(pose.axis[j], l);
                emit(k, kj, val);
                emit(kj, k, val);
            }
        }
        for b in 0..nbase {
            let val = G::dot_w(pose.base_w[b], l) + G::dot_v(pose.base_v[b], p);
            emit(k, b, val);
            emit(b, k, val);
        }
    }
    for a in 0..nbase {
        let l = G::add_w(
            G::j_times(cj[0], pose.base_w[a]),
            G::cross_vv(ch[0], pose.base_v[a]),
        );
        let p = G::add_v(
            G::scale_v(pose.base_v[a], cm[0]),
            G::cross_wv(pose.base_w[a], ch[0]),
        );
        for b in 0..nbase {
            emit(
                a,
                b,
                G::dot_w(pose.base_w[b], l) + G::dot_v(pose.base_v[b], p),
            );
        }
    }
}

/// The equations of motion in a model's coordinates q (map `map`, s = A q + b):
/// M (ncoords x ncoords, row-major) and h with M q'' + h = 0. h holds gravity,
/// velocity products and the joints' springs and dampers (and the base's
/// steering damper), from one Newton-Euler pass.
#[inline(always)]
pub fn equations_of_motion<G: Geometry<T>, T: Real>(
    pose: &Pose<G, T>,
    map: &CoordinateMap,
    qd: &[T],
    gravity: G::V,
    m: &mut [T],
    h: &mut [T],
) {
    equations_of_motion_n::<0, G, T>(pose, map, qd, gravity, m, h)
}

/// [`equations_of_motion`] for a tree of exactly `NB` bodies (0: any).
#[inline(always)]
pub fn equations_of_motion_n<const NB: usize, G: Geometry<T>, T: Real>(
    pose: &Pose<G, T>,
    map: &CoordinateMap,
    qd: &[T],
    gravity: G::V,
    m: &mut [T],
    h: &mut [T],
) {
    let nv = map.nvars;
    let sd = map.apply(qd, false);
    let bias = pose.inverse_dynamics_n::<NB>(Some(&sd[..nv]), None, Some(gravity));
    let mut tau = bias.tau;
    add_applied(pose, &sd, &mut tau);
    map.project(&tau[..nv], h);
    mass_matrix_n::<NB, G, T>(pose, map, m);
}

/// The number of bodies: `NB` when given (checked in debug builds), else the tree's.
#[inline(always)]
fn bodies<const NB: usize>(tree: &Tree) -> usize {
    if NB == 0 {
        tree.bodies.len()
    } else {
        debug_assert_eq!(tree.bodies.len(), NB);
        NB
    }
}

/// Add the joints' spring and damper forces and the steering damper to the
/// generalised forces `tau` that M s'' + tau = 0 is written with.
pub fn add_applied<G: Geometry<T>, T: Real>(pose: &Pose<G, T>, sd: &[T], tau: &mut [T]) {
    let tree = pose.tree;
    let nbase = pose.nbase;
    if let BaseKind::RollingDisk {
        steering_damping, ..
    } = tree.base
        && steering_damping != 0.0
    {
        tau[0] = tau[0] + sd[0] * steering_damping;
    }
    for (i, b) in tree.bodies.iter().enumerate().skip(1) {
        let j = b.joint.as_ref().expect("joint");
        if j.stiffness != 0.0 || j.damping != 0.0 {
            let k = nbase + i - 1;
            tau[k] = tau[k] + pose.s[k] * j.stiffness + sd[k] * j.damping;
        }
    }
}

/// Potential energy of the joints' springs.
pub fn spring_energy<G: Geometry<T>, T: Real>(pose: &Pose<G, T>) -> T {
    let mut e = T::cst(0.0);
    for (i, b) in pose.tree.bodies.iter().enumerate().skip(1) {
        let j = b.joint.as_ref().expect("joint");
        if j.stiffness != 0.0 {
            let s = pose.s[pose.nbase + i - 1];
            e = e + s * s * (0.5 * j.stiffness);
        }
    }
    e
}
