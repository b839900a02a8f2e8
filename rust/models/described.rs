//! One generic hybrid walker that runs any [`Description`].
//!
//! [`DescribedWalker::new`] validates the description and compiles it once:
//! the body tree into a multibody [`Tree`] on a rolling arc (the stance
//! contact), the coordinates (absolute body angles) into a
//! [`CoordinateMap`], the equations of motion into a planar closed form when
//! they compile to one, guards and impacts into indices. Then every quantity
//! of [`HybridModel`] comes from the multibody core:
//!
//! - vector field: the closed form, or recursive Newton-Euler and the
//!   composite-rigid-body mass matrix;
//! - guards: a contact's lowest point or a named point, walking its chain;
//! - impacts: the plastic contact in extended (free-base) coordinates by one
//!   KKT solve, the bodies' angles and angular velocities read off, then
//!   the leg swap (a signed permutation);
//! - lift: Newton on the section contact's height for the removed angle;
//!   project: that angle left out;
//! - every Jacobian from one pass on dual numbers (the lift's by the
//!   implicit function theorem at the root).
//!
//! [`straight_legged`] writes the straight-legged [`PlanarWalker`] (compass
//! gait, round feet, foot offset, hip mass, hip spring and damper) as a
//! description; `tests/rust_described.rs` checks that the two agree.
//!
//! [`PlanarWalker`]: super::planar::PlanarWalker

use std::sync::Mutex;

use crate::description::{
    Ahead, BodySpec, ContactSpec, Description, GuardKind, GuardOutcome, GuardSpec, ImpactSpec,
    JointSpec, ModeSpec, PointMass, PointSpec, SectionSpec, SwapEntry,
};
use crate::dual::{Dual, Real, solve, solve2, solve3, tangent};
use crate::error::CoreError;
use crate::hybrid::{Direction, Guard, HybridModel, Transition};
use crate::models::planar::PlanarParams;
use crate::multibody::closed_form::{MAX_PLANAR_COORDS, PlanarClosedForm};
use crate::multibody::dynamics::{Pose, chain_point, spring_energy};
use crate::multibody::impact::{contact_rows, extended_mass, free_tree, solve_impact};
use crate::multibody::tree::{BaseKind, Body, CoordinateMap, Joint, MAX_VARS, Tree};
use crate::multibody::{C3, Plane, equations_of_motion};

/// The driver's guard tables and event names are `&'static`; a
/// description's are interned once per distinct value (a few bytes for the
/// life of the process, however many walkers are built).
fn intern(s: &str) -> &'static str {
    static NAMES: Mutex<Vec<&'static str>> = Mutex::new(Vec::new());
    let mut names = NAMES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(n) = names.iter().find(|n| **n == s) {
        return n;
    }
    let n: &'static str = Box::leak(s.to_owned().into_boxed_str());
    names.push(n);
    n
}

fn intern_guards(guards: Vec<Guard>) -> &'static [Guard] {
    static TABLES: Mutex<Vec<&'static [Guard]>> = Mutex::new(Vec::new());
    let same = |a: &[Guard], b: &[Guard]| {
        a.len() == b.len()
            && a.iter()
                .zip(b)
                .all(|(x, y)| x.id == y.id && x.direction == y.direction && x.kind == y.kind)
    };
    let mut tables = TABLES.lock().unwrap_or_else(|e| e.into_inner());
    if let Some(t) = tables.iter().find(|t| same(t, &guards)) {
        return t;
    }
    let t: &'static [Guard] = Box::leak(guards.into_boxed_slice());
    tables.push(t);
    t
}

/// A point fixed on a body: (body, body-frame position).
type Fixed = (usize, C3);

/// A compiled guard.
#[derive(Clone, Debug)]
struct CompiledGuard {
    /// The point whose height is measured, and the radius taken off it.
    point: Fixed,
    radius: f64,
    /// Acceptance: each first point ahead of the second.
    accept: Vec<(Fixed, Fixed)>,
    transition: Transition,
    /// The impact applied (None for a fall).
    impact: Option<usize>,
}

/// A compiled impact.
#[derive(Clone, Debug)]
struct CompiledImpact {
    /// The new pivot: its body, centre, radius.
    centre: Fixed,
    radius: f64,
    swap: bool,
}

#[derive(Clone, Debug)]
struct CompiledMode {
    guards: &'static [Guard],
    specs: Vec<CompiledGuard>,
}

/// A walker run from its [`Description`].
#[derive(Clone, Debug)]
pub struct DescribedWalker {
    description: Description,
    /// Coordinates (one per body).
    n: usize,
    /// The bodies on the rolling stance contact, and on a free base (impacts).
    tree: Tree,
    free: Tree,
    /// Joint variables from the absolute angles.
    map: CoordinateMap,
    /// The equations of motion in closed form (None: the recursive passes).
    closed: Option<PlanarClosedForm>,
    /// Radius of the stance contact (the rolling base).
    radius: f64,
    g_vec: (f64, f64),
    modes: Vec<CompiledMode>,
    initial_mode: usize,
    impacts: Vec<CompiledImpact>,
    /// (old coordinate, sign) per new coordinate.
    swap: Vec<(usize, f64)>,
    /// The section contact (centre, radius) and the coordinate it removes.
    section_centre: Fixed,
    section_radius: f64,
    removed: usize,
}

/// Run `$body` with the const `$N` equal to the state size `$n` (even, at
/// most [`crate::hybrid::MAX_DIM`] = 10; validated at construction).
macro_rules! with_size {
    ($n:expr, $N:ident => $body:expr) => {
        match $n {
            2 => {
                const $N: usize = 2;
                $body
            }
            4 => {
                const $N: usize = 4;
                $body
            }
            6 => {
                const $N: usize = 6;
                $body
            }
            8 => {
                const $N: usize = 8;
                $body
            }
            _ => {
                const $N: usize = 10;
                $body
            }
        }
    };
}

impl DescribedWalker {
    /// Validate `description` and compile it (see the module doc).
    pub fn new(description: Description) -> Result<Self, CoreError> {
        let r = description.validate()?;
        let d = &description;
        let n = d.ncoords();
        let radius = d.contacts[r.stance].radius;
        // the tree: body 0 on the rolling stance contact, the rest by their joints
        let body = |b: &BodySpec| {
            let mut body = Body::segment("described body", b.mass, b.gyration, b.com);
            for pm in &b.point_masses {
                body.add_point_mass(pm.mass, pm.at);
            }
            body
        };
        let mut tree = Tree::new(BaseKind::RollingArc { radius }, body(&d.bodies[0]));
        for (i, b) in d.bodies.iter().enumerate().skip(1) {
            let j = b.joint.as_ref().expect("validated: a joint");
            tree.add(
                r.parents[i],
                Joint::planar(j.origin).with_spring(j.stiffness, j.damping),
                body(b),
            );
        }
        // s_0 = q_0 (the root's angle), s_i = q_i - q_parent(i)
        let mut map = CoordinateMap::new(n, n);
        map.set(0, &[(0, 1.0)], 0.0);
        for i in 1..n {
            map.set(i, &[(i, 1.0), (r.parents[i], -1.0)], 0.0);
        }
        let closed = if n <= MAX_PLANAR_COORDS {
            PlanarClosedForm::compile(&tree, &map)
        } else {
            None
        };
        let fixed = |point: usize| (r.point_bodies[point], d.points[point].local);
        let point_index = |name: &str| {
            d.points
                .iter()
                .position(|p| p.name == name)
                .expect("validated: a point")
        };
        let contact_index = |name: &str| {
            d.contacts
                .iter()
                .position(|c| c.name == name)
                .expect("validated: a contact")
        };
        let impact_index = |name: &str| {
            d.impacts
                .iter()
                .position(|m| m.name == name)
                .expect("validated: an impact")
        };
        let modes = d
            .modes
            .iter()
            .map(|m| {
                let mut guards = Vec::with_capacity(m.guards.len());
                let mut specs = Vec::with_capacity(m.guards.len());
                for (id, g) in m.guards.iter().enumerate() {
                    guards.push(Guard {
                        id,
                        direction: g.direction,
                        kind: intern(&g.name),
                    });
                    let (point, radius) = match &g.kind {
                        GuardKind::ContactHeight { contact } => {
                            let c = contact_index(contact);
                            (fixed(r.contacts[c].1), d.contacts[c].radius)
                        }
                        GuardKind::PointHeight { point } => (fixed(point_index(point)), 0.0),
                    };
                    let (transition, impact) = match &g.outcome {
                        GuardOutcome::Impact { impact } => {
                            (Transition::EndStride, Some(impact_index(impact)))
                        }
                        GuardOutcome::Fall { reason } => (Transition::Fall(intern(reason)), None),
                    };
                    specs.push(CompiledGuard {
                        point,
                        radius,
                        accept: g
                            .accept
                            .iter()
                            .map(|a| (fixed(point_index(&a.point)), fixed(point_index(&a.of))))
                            .collect(),
                        transition,
                        impact,
                    });
                }
                CompiledMode {
                    guards: intern_guards(guards),
                    specs,
                }
            })
            .collect();
        let impacts = d
            .impacts
            .iter()
            .map(|m| {
                let c = contact_index(&m.contact);
                CompiledImpact {
                    centre: fixed(r.contacts[c].1),
                    radius: d.contacts[c].radius,
                    swap: m.swap_legs,
                }
            })
            .collect();
        let (sc, removed) = r.section;
        let (gs, gc) = d.slope.sin_cos();
        Ok(DescribedWalker {
            n,
            free: free_tree::<Plane, f64>(&tree),
            tree,
            map,
            closed,
            radius,
            g_vec: (d.gravity * gs, -d.gravity * gc),
            modes,
            initial_mode: r.initial_mode,
            impacts,
            swap: r.swap,
            section_centre: fixed(r.contacts[sc].1),
            section_radius: d.contacts[sc].radius,
            removed,
            description,
        })
    }

    /// The description the walker runs.
    pub fn description(&self) -> &Description {
        &self.description
    }

    /// The multibody tree it compiled to.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// Whether the vector field runs on the compiled closed form.
    pub fn has_closed_form(&self) -> bool {
        self.closed.is_some()
    }

    // ----- the multibody core on this walker -------------------------------

    /// The pose at state `x`; the stance contact's centre at (-R a, R), a the
    /// root's angle.
    fn pose_only<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> Pose<'_, Plane, T> {
        let s = self.map.apply(&x[..self.n], true);
        let r = self.radius;
        Pose::<Plane, T>::new(&self.tree, &s, (s[0] * (-r), T::cst(r)))
    }

    fn pose<T: Real + Send + Sync + 'static>(
        &self,
        x: &[T],
    ) -> (Pose<'_, Plane, T>, [T; MAX_VARS]) {
        let n = self.n;
        (self.pose_only(x), self.map.apply(&x[n..2 * n], false))
    }

    /// World position of a fixed point at state `x` (walking its chain only).
    fn point_at<T: Real + Send + Sync + 'static>(&self, x: &[T], p: &Fixed) -> (T, T) {
        let s = self.map.apply(&x[..self.n], true);
        let r = self.radius;
        chain_point::<Plane, T>(&self.tree, &s, (s[0] * (-r), T::cst(r)), p.0, &p.1)
    }

    /// Accelerations at state `x`; false if the mass matrix is singular.
    fn accelerations<T: Real + Send + Sync + 'static>(&self, x: &[T], qdd: &mut [T]) -> bool {
        self.accelerations_by(self.closed.as_ref(), x, qdd)
    }

    /// Accelerations from the closed form `closed`, or (None) from the
    /// recursive passes.
    fn accelerations_by<T: Real + Send + Sync + 'static>(
        &self,
        closed: Option<&PlanarClosedForm>,
        x: &[T],
        qdd: &mut [T],
    ) -> bool {
        let n = self.n;
        let zero = T::cst(0.0);
        let mut m = [zero; MAX_VARS * MAX_VARS];
        let mut h = [zero; MAX_VARS];
        let (q, qd) = (&x[..n], &x[n..2 * n]);
        match closed {
            Some(cf) => match n {
                2 => cf.equations_of_motion::<T, 2>(q, qd, self.g_vec, &mut m, &mut h),
                3 => cf.equations_of_motion::<T, 3>(q, qd, self.g_vec, &mut m, &mut h),
                _ => cf.equations_of_motion::<T, 4>(q, qd, self.g_vec, &mut m, &mut h),
            },
            None => {
                let pose = self.pose_only(x);
                let g = (T::cst(self.g_vec.0), T::cst(self.g_vec.1));
                equations_of_motion(&pose, &self.map, qd, g, &mut m[..n * n], &mut h[..n]);
            }
        }
        for (b, hi) in qdd.iter_mut().zip(&h[..n]) {
            *b = -*hi;
        }
        match n {
            2 => {
                let mut b = [qdd[0], qdd[1]];
                let ok = solve2(&[m[0], m[1], m[2], m[3]], &mut b);
                qdd[..2].copy_from_slice(&b);
                ok
            }
            3 => solve3(&m[..9], qdd),
            _ => solve(&mut m[..n * n], qdd, n, 1),
        }
    }

    /// Accelerations at state `x` by the recursive passes and from the
    /// closed form (None if the description compiles to none), for the
    /// agreement test.
    pub fn accelerations_both(&self, x: &[f64]) -> (Vec<f64>, Option<Vec<f64>>) {
        let n = self.n;
        let mut a = vec![f64::NAN; n];
        if !self.accelerations_by(None, x, &mut a) {
            a.fill(f64::NAN);
        }
        let b = self.closed.as_ref().map(|cf| {
            let mut b = vec![f64::NAN; n];
            if !self.accelerations_by(Some(cf), x, &mut b) {
                b.fill(f64::NAN);
            }
            b
        });
        (a, b)
    }

    fn rhs_generic<T: Real + Send + Sync + 'static>(&self, x: &[T], dx: &mut [T]) {
        let n = self.n;
        let mut qdd = [T::cst(0.0); MAX_VARS];
        if !self.accelerations(x, &mut qdd[..n]) {
            qdd = [T::cst(f64::NAN); MAX_VARS];
        }
        dx[..n].copy_from_slice(&x[n..2 * n]);
        dx[n..2 * n].copy_from_slice(&qdd[..n]);
    }

    fn guard_generic<T: Real + Send + Sync + 'static>(&self, mode: usize, id: usize, x: &[T]) -> T {
        let g = &self.modes[mode].specs[id];
        self.point_at(x, &g.point).1 - g.radius
    }

    /// The plastic impact `imp` at pre-impact state `x`, then the leg swap
    /// (a NaN state if the impact's KKT system is singular).
    fn impact_generic<T: Real + Send + Sync + 'static>(
        &self,
        imp: &CompiledImpact,
        x: &[T],
        out: &mut [T],
    ) {
        let n = self.n;
        let zero = T::cst(0.0);
        let (pose, sd) = self.pose(x);
        let ext = pose.extended(&self.free);
        let ne = self.free.nvars();
        let mut me = [zero; MAX_VARS * MAX_VARS];
        extended_mass(&ext, &mut me[..ne * ne]);
        let mut u = [zero; MAX_VARS];
        pose.extended_velocity(&sd, &mut u[..ne]);
        // the new pivot's contact point stops (no slip, no bounce)
        let c = pose.point(imp.centre.0, &imp.centre.1);
        let mut g = [zero; 2 * MAX_VARS];
        contact_rows(
            &ext,
            imp.centre.0,
            (c.0, c.1 - imp.radius),
            &mut g[..2 * ne],
        );
        let mut up = [zero; MAX_VARS];
        let mut mu = [zero; 2];
        if !solve_impact(
            &me[..ne * ne],
            &g[..2 * ne],
            2,
            &u[..ne],
            &mut up[..ne],
            &mut mu,
        ) {
            for o in out.iter_mut() {
                *o = T::cst(f64::NAN);
            }
            return;
        }
        // each body's absolute angle (the joint variables summed along its
        // chain) and angular velocity after the impact
        let after = ext.motion(&up[..ne]);
        let mut angle = [zero; MAX_VARS];
        angle[0] = pose.s[0];
        for i in 1..n {
            angle[i] = angle[self.tree.bodies[i].parent] + pose.s[i];
        }
        for i in 0..n {
            let (from, sign) = if imp.swap { self.swap[i] } else { (i, 1.0) };
            out[i] = angle[from] * sign;
            out[n + i] = after.w[from] * sign;
        }
    }

    /// The section contact's height at angles `q` (rates unused).
    fn section_height<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> T {
        self.point_at(x, &self.section_centre).1 - self.section_radius
    }

    /// Jacobian (N x N) of `f` at `x` by one pass on dual numbers.
    fn jacobian_of<const N: usize>(
        x: &[f64],
        jac: &mut [f64],
        f: impl Fn(&[Dual<N>], &mut [Dual<N>]),
    ) {
        let mut xd = [Dual::<N>::constant(0.0); N];
        for (i, d) in xd.iter_mut().enumerate() {
            *d = Dual::variable(x[i], i);
        }
        let mut out = [Dual::<N>::constant(0.0); N];
        f(&xd, &mut out);
        for i in 0..N {
            jac[i * N..(i + 1) * N].copy_from_slice(&out[i].d);
        }
    }

    fn gradient_of<const N: usize>(x: &[f64], grad: &mut [f64], f: impl Fn(&[Dual<N>]) -> Dual<N>) {
        let mut xd = [Dual::<N>::constant(0.0); N];
        for (i, d) in xd.iter_mut().enumerate() {
            *d = Dual::variable(x[i], i);
        }
        grad[..N].copy_from_slice(&f(&xd).d);
    }

    // ----- physics for checks ---------------------------------------------

    /// Angular momentum of the whole walker about world point `about`
    /// (slope frame, the stance contact's centre at (-R a, R)).
    pub fn angular_momentum(&self, x: &[f64], about: (f64, f64)) -> f64 {
        let (pose, sd) = self.pose(x);
        let all: Vec<usize> = (0..self.n).collect();
        pose.angular_momentum(&sd, about, &all)
    }

    /// The lowest point of a contact (by name) at state `x`, same frame.
    pub fn contact_point(&self, x: &[f64], contact: &str) -> Option<(f64, f64)> {
        let d = &self.description;
        let c = d.contacts.iter().find(|c| c.name == contact)?;
        let p = d.points.iter().find(|p| p.name == c.centre)?;
        let b = d.bodies.iter().position(|b| b.name == p.body)?;
        let at = self.point_at(x, &(b, p.local));
        Some((at.0, at.1 - c.radius))
    }

    /// A named point at state `x`, same frame.
    pub fn point(&self, x: &[f64], name: &str) -> Option<(f64, f64)> {
        let d = &self.description;
        let p = d.points.iter().find(|p| p.name == name)?;
        let b = d.bodies.iter().position(|b| b.name == p.body)?;
        Some(self.point_at(x, &(b, p.local)))
    }
}

impl HybridModel for DescribedWalker {
    fn dim(&self) -> usize {
        2 * self.n
    }
    fn section_dim(&self) -> usize {
        2 * self.n - 1
    }
    fn initial_mode(&self, _x: &[f64]) -> usize {
        self.initial_mode
    }
    fn rhs(&self, _mode: usize, x: &[f64], dx: &mut [f64]) {
        self.rhs_generic(x, dx);
    }
    fn rhs_jacobian(&self, _mode: usize, x: &[f64], jac: &mut [f64]) {
        with_size!(2 * self.n, N => Self::jacobian_of::<N>(x, jac, |xd, o| self.rhs_generic(xd, o)))
    }
    fn rhs_tangent(
        &self,
        mode: usize,
        x: &[f64],
        psi: &[f64],
        m: usize,
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        // one pass on duals seeded with the sensitivities' rows
        if m == self.dim() {
            with_size!(m, M => tangent::<M>(x, psi, dx, dpsi, |xd, o| self.rhs_generic(xd, o)))
        } else {
            crate::hybrid::tangent_from_jacobian(self, mode, x, psi, m, dx, dpsi)
        }
    }
    fn guards(&self, mode: usize) -> &'static [Guard] {
        self.modes[mode].guards
    }
    fn guard(&self, mode: usize, id: usize, x: &[f64]) -> f64 {
        self.guard_generic(mode, id, x)
    }
    fn guard_gradient(&self, mode: usize, id: usize, x: &[f64], grad: &mut [f64]) {
        with_size!(2 * self.n, N => Self::gradient_of::<N>(x, grad, |xd| self.guard_generic(mode, id, xd)))
    }
    fn guard_accepts(&self, mode: usize, id: usize, x: &[f64]) -> bool {
        self.modes[mode].specs[id]
            .accept
            .iter()
            .all(|(a, b)| self.point_at(x, a).0 > self.point_at(x, b).0)
    }
    fn transition(&self, mode: usize, id: usize) -> Transition {
        self.modes[mode].specs[id].transition
    }
    fn reset(&self, mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        match self.modes[mode].specs[id].impact {
            Some(k) => self.impact_generic(&self.impacts[k], x, out),
            None => out.copy_from_slice(x),
        }
    }
    fn reset_jacobian(&self, mode: usize, id: usize, x: &[f64], jac: &mut [f64]) {
        let n = x.len();
        match self.modes[mode].specs[id].impact {
            Some(k) => {
                let imp = &self.impacts[k];
                with_size!(n, N => Self::jacobian_of::<N>(x, jac, |xd, o| self.impact_generic(imp, xd, o)))
            }
            None => {
                jac.fill(0.0);
                for i in 0..n {
                    jac[i * n + i] = 1.0;
                }
            }
        }
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        // z: the angles but the removed one, then every rate
        let (n, r) = (self.n, self.removed);
        let mut k = 0;
        for (i, xi) in x.iter_mut().enumerate().take(2 * n) {
            if i != r {
                *xi = z[k];
                k += 1;
            }
        }
        // Newton on the section contact's height, from the mirror image
        // (about the slope normal) of the angle the leg swap brings in
        let (from, sign) = self.swap[r];
        x[r] = -sign * x[from];
        let mut ok = false;
        for _ in 0..50 {
            let mut xd = [Dual::<1>::constant(0.0); 10];
            for (d, &v) in xd.iter_mut().zip(x.iter()) {
                d.v = v;
            }
            xd[r] = Dual::variable(x[r], 0);
            let h = self.section_height(&xd[..2 * n]);
            if !(h.d[0].is_finite() && h.d[0] != 0.0 && h.v.is_finite()) {
                break;
            }
            let step = h.v / h.d[0];
            x[r] -= step;
            if step.abs() <= 1e-15 * (1.0 + x[r].abs()) {
                ok = true;
                break;
            }
        }
        if !ok {
            x[r] = f64::NAN;
        }
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        let r = self.removed;
        let mut k = 0;
        for (i, &xi) in x.iter().enumerate().take(2 * self.n) {
            if i != r {
                z[k] = xi;
                k += 1;
            }
        }
    }
    fn lift_jacobian(&self, z: &[f64], jac: &mut [f64]) {
        // ns x (ns - 1): the kept entries copied; the removed angle from the
        // implicit function theorem, d q_r / d q_j = -(dh/dq_j) / (dh/dq_r)
        let (ns, k, r) = (self.dim(), self.section_dim(), self.removed);
        let mut x = [0.0; 10];
        self.lift(z, &mut x[..ns]);
        let mut grad = [0.0; 10];
        with_size!(ns, N => Self::gradient_of::<N>(&x[..ns], &mut grad, |xd| self.section_height(xd)));
        jac.fill(0.0);
        let mut c = 0;
        for i in 0..ns {
            if i == r {
                continue;
            }
            jac[i * k + c] = 1.0;
            jac[r * k + c] = -grad[i] / grad[r];
            c += 1;
        }
    }
    fn project_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        let (ns, r) = (self.dim(), self.removed);
        jac.fill(0.0);
        let mut c = 0;
        for i in 0..ns {
            if i != r {
                jac[c * ns + i] = 1.0;
                c += 1;
            }
        }
    }
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        let (pose, sd) = self.pose(x);
        pose.kinetic_energy(&sd) + pose.potential_energy(self.g_vec) + spring_energy(&pose)
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        let (pose, sd) = self.pose(x);
        pose.kinetic_energy(&sd)
    }
    fn default_t_max(&self) -> f64 {
        let d = &self.description;
        12.0 * (d.leg_length / d.gravity).sqrt() * std::f64::consts::PI
    }
}

/// The straight-legged planar walker of `p` (as
/// [`PlanarWalker`](super::planar::PlanarWalker) builds it with
/// `shank: None`) written as a description: the stance leg the root with its
/// frame at the foot centre and the hip mass lumped in, the swing leg hung
/// at the hip (spring and damper), round feet of radius R (0: point feet)
/// whose centres sit `foot_offset` ahead of the leg, one mode "swing"
/// guarded by heelstrike (accepted past mid-stance: the swing foot centre
/// ahead of the hip, the hip ahead of the stance foot centre) and by the
/// hip reaching the ground; heelstrike swaps the legs; on the section both
/// feet touch, which fixes the swing leg's angle.
pub fn straight_legged(p: &PlanarParams) -> Result<Description, CoreError> {
    if p.shank.is_some() {
        return Err(CoreError::invalid(
            "shank",
            "kneed walkers are not described yet: straight legs only (shank: None)",
        ));
    }
    crate::error::non_negative("foot_radius", p.foot_radius)?;
    crate::error::finite("foot_offset", p.foot_offset)?;
    let leg = p.thigh;
    // the foot centre lies lf down the leg from the hip, wf ahead of it
    let lf = leg.length - p.foot_radius;
    let wf = p.foot_offset;
    fn s(v: &str) -> String {
        v.to_owned()
    }
    let hip: C3 = [-wf, 0.0, lf];
    let spec = |name: &str, parent: Option<&str>, joint: Option<JointSpec>, com: C3| BodySpec {
        name: s(name),
        parent: parent.map(s),
        joint,
        mass: leg.mass,
        gyration: leg.gyration,
        com,
        point_masses: Vec::new(),
    };
    let mut stance = spec(
        "stance leg",
        None,
        None,
        [leg.com_offset - wf, 0.0, lf - leg.com],
    );
    stance.point_masses.push(PointMass {
        mass: p.hip_mass,
        at: hip,
    });
    let swing = spec(
        "swing leg",
        Some("stance leg"),
        Some(JointSpec {
            origin: hip,
            stiffness: p.hip_stiffness,
            damping: p.hip_damping,
        }),
        [leg.com_offset, 0.0, -leg.com],
    );
    let point = |name: &str, body: &str, local: C3| PointSpec {
        name: s(name),
        body: s(body),
        local,
    };
    let contact = |name: &str, body: &str, centre: &str| ContactSpec {
        name: s(name),
        body: s(body),
        centre: s(centre),
        radius: p.foot_radius,
    };
    let ahead = |point: &str, of: &str| Ahead {
        point: s(point),
        of: s(of),
    };
    Ok(Description {
        name: s("straight-legged planar walker"),
        slope: p.slope,
        gravity: p.gravity,
        leg_length: leg.length,
        bodies: vec![stance, swing],
        points: vec![
            point("stance foot centre", "stance leg", [0.0; 3]),
            point("hip", "stance leg", hip),
            point("swing foot centre", "swing leg", [wf, 0.0, -lf]),
        ],
        contacts: vec![
            contact("stance foot", "stance leg", "stance foot centre"),
            contact("swing foot", "swing leg", "swing foot centre"),
        ],
        stance: s("stance foot"),
        modes: vec![ModeSpec {
            name: s("swing"),
            held: Vec::new(),
            guards: vec![
                GuardSpec {
                    name: s("heelstrike"),
                    kind: GuardKind::ContactHeight {
                        contact: s("swing foot"),
                    },
                    direction: Direction::Falling,
                    accept: vec![
                        ahead("swing foot centre", "hip"),
                        ahead("hip", "stance foot centre"),
                    ],
                    outcome: GuardOutcome::Impact {
                        impact: s("heelstrike"),
                    },
                },
                GuardSpec {
                    name: s("fall"),
                    kind: GuardKind::PointHeight { point: s("hip") },
                    direction: Direction::Falling,
                    accept: Vec::new(),
                    outcome: GuardOutcome::Fall {
                        reason: s("hip reached the ground"),
                    },
                },
            ],
        }],
        initial_mode: s("swing"),
        impacts: vec![ImpactSpec {
            name: s("heelstrike"),
            contact: s("swing foot"),
            swap_legs: true,
        }],
        swap: vec![
            SwapEntry {
                from: s("swing leg"),
                sign: 1.0,
            },
            SwapEntry {
                from: s("stance leg"),
                sign: 1.0,
            },
        ],
        section: SectionSpec {
            contact: s("swing foot"),
            removes: s("swing leg"),
        },
    })
}
