//! Planar trees compiled to closed form: the equations of motion of a planar
//! tree on a rolling arc, in coordinates that are absolute body angles,
//! reduced once (at model construction) to a handful of constants.
//!
//! Why. The recursive passes in [`super::dynamics`] are general but they walk
//! the tree body by body at every right-hand-side call. In a planar tree
//! whose every body angle is one coordinate plus a constant (absolute segment
//! angles, knees held at a stop), the configuration enters the equations only
//! through the sines and cosines of the coordinates, and everything else is
//! constant sums over the bodies. Collecting those sums once gives the same
//! equations at a fraction of the cost per call; nothing is written per
//! model, the constants come from the same [`Tree`] and [`CoordinateMap`].
//!
//! The reduction. Let body i's angle be q_c(i) + b_i. The position of its
//! centre of mass is `r_i = base + sum_a R(q_a) u_ia`, where `u_ia` sums, over
//! the bodies k on the chain from the root to i that turn with coordinate a,
//! the constant vectors `R(b_k) (joint-to-joint or joint-to-centre-of-mass
//! vector in k)`, and the base (the arc's centre) moves by `beta = (-R, 0)`
//! per unit angle of the root. With J the quarter turn, its velocity is
//! `sum_a qd_a (J R(q_a) u_ia + beta [a = root])`. With the constants
//!
//! - `C_ab = sum_i m_i u_ia . u_ib`, `S_ab = sum_i m_i u_ia x u_ib`,
//! - `F_a = sum_i m_i u_ia`, `I_a` = the bodies' own inertias turning with a,
//! - the total mass m,
//!
//! and `D_ab = q_b - q_a`, d'Alembert's principle gives M qdd + h = 0 with
//!
//! - `M_ab = C_ab cos D_ab - S_ab sin D_ab + [a = root] beta . J R(q_b) F_b
//!   + [b = root] beta . J R(q_a) F_a + [a = b = root] m |beta|^2 + [a = b] I_a`,
//! - `h_a = -sum_b qd_b^2 (S_ab cos D_ab + C_ab sin D_ab + [a = root] beta . R(q_b) F_b)
//!   - (J R(q_a) F_a + [a = root] m beta) . g` plus the joints' springs and dampers.
//!
//! `tests/rust_multibody.rs` checks M and h against the recursive passes to
//! 1e-13 on every planar walker.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::tree::{BaseKind, CoordinateMap, MAX_BODIES, MAX_VARS, Tree};
use crate::dual::Real;

/// Coordinates of a planar closed form, at most.
pub const MAX_PLANAR_COORDS: usize = 4;
const NC: usize = MAX_PLANAR_COORDS;

/// A joint driven by a spring and damper, in the model's coordinates.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Sprung {
    stiffness: f64,
    damping: f64,
    /// Joint variable = sum of factor * coordinate + offset.
    terms: [(usize, f64); NC],
    nterms: usize,
    offset: f64,
}

/// The constants of one planar tree in one coordinate map (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarClosedForm {
    n: usize,
    /// The coordinate the root body turns with.
    root: usize,
    /// beta: the base's velocity per unit root rate (x component; z is 0).
    beta: f64,
    c: [[f64; NC]; NC],
    s: [[f64; NC]; NC],
    f: [(f64, f64); NC],
    inertia: [f64; NC],
    /// The mass matrix's constant diagonal, c_aa + inertia_a.
    diag: [f64; NC],
    mass: f64,
    sprung: [Sprung; MAX_BODIES],
    nsprung: usize,
}

/// (x, z) components of a description vector.
fn xz(v: &[f64; 3]) -> (f64, f64) {
    (v[0], v[2])
}

fn rot(a: f64, v: (f64, f64)) -> (f64, f64) {
    let (s, c) = a.sin_cos();
    (c * v.0 - s * v.1, s * v.0 + c * v.1)
}

impl PlanarClosedForm {
    /// Compile `tree` (planar, on a rolling arc) in the coordinates of
    /// `map`. None if the tree is not of that kind or some body's angle is
    /// not one coordinate plus a constant: the caller keeps the recursive
    /// passes then.
    pub fn compile(tree: &Tree, map: &CoordinateMap) -> Option<Self> {
        let BaseKind::RollingArc { radius } = tree.base else {
            return None;
        };
        let nb = tree.bodies.len();
        let n = map.ncoords;
        if n > NC || map.nvars != tree.nvars() || map.nvars > MAX_VARS {
            return None;
        }
        // each body's absolute angle as coefficients over the coordinates + offset
        let mut coef = [[0.0; NC]; MAX_BODIES];
        let mut off = [0.0; MAX_BODIES];
        let var_angle = |var: usize, sign: f64, coef: &mut [f64; NC], off: &mut f64| {
            for &(c, f) in map.terms(var) {
                coef[c] += sign * f;
            }
            *off += sign * map.b[var];
        };
        // the arc turns about -y: positive root angle is counter-clockwise
        var_angle(0, 1.0, &mut coef[0], &mut off[0]);
        for i in 1..nb {
            let b = &tree.bodies[i];
            let j = b.joint.as_ref()?;
            if j.axis[0] != 0.0 || j.axis[2] != 0.0 || j.axis[1].abs() != 1.0 {
                return None;
            }
            let (mut ci, mut oi) = (coef[b.parent], off[b.parent]);
            var_angle(i, -j.axis[1], &mut ci, &mut oi);
            coef[i] = ci;
            off[i] = oi;
        }
        let mut turns = [0usize; MAX_BODIES];
        for i in 0..nb {
            let ones: Vec<usize> = (0..n).filter(|&a| coef[i][a] != 0.0).collect();
            if ones.len() != 1 || (coef[i][ones[0]] - 1.0).abs() > 1e-15 {
                return None;
            }
            turns[i] = ones[0];
        }
        let mut cf = PlanarClosedForm {
            n,
            root: turns[0],
            beta: -radius,
            c: [[0.0; NC]; NC],
            s: [[0.0; NC]; NC],
            f: [(0.0, 0.0); NC],
            inertia: [0.0; NC],
            diag: [0.0; NC],
            mass: 0.0,
            sprung: [Sprung {
                stiffness: 0.0,
                damping: 0.0,
                terms: [(0, 0.0); NC],
                nterms: 0,
                offset: 0.0,
            }; MAX_BODIES],
            nsprung: 0,
        };
        for i in 0..nb {
            let b = &tree.bodies[i];
            // the chain root .. i
            let mut path = [0usize; MAX_BODIES];
            let mut len = 0;
            let mut k = i;
            loop {
                path[len] = k;
                len += 1;
                if k == 0 {
                    break;
                }
                k = tree.bodies[k].parent;
            }
            path[..len].reverse();
            let mut u = [(0.0, 0.0); NC];
            for (step, &k) in path[..len].iter().enumerate() {
                let local = if k == i {
                    xz(&b.com)
                } else {
                    let next = path[step + 1];
                    xz(&tree.bodies[next].joint.as_ref()?.origin)
                };
                let w = rot(off[k], local);
                let a = turns[k];
                u[a] = (u[a].0 + w.0, u[a].1 + w.1);
            }
            let m = b.mass;
            for a in 0..n {
                cf.f[a] = (cf.f[a].0 + m * u[a].0, cf.f[a].1 + m * u[a].1);
                for bb in 0..n {
                    cf.c[a][bb] += m * (u[a].0 * u[bb].0 + u[a].1 * u[bb].1);
                    cf.s[a][bb] += m * (u[a].0 * u[bb].1 - u[a].1 * u[bb].0);
                }
            }
            cf.inertia[turns[i]] += b.inertia[1][1];
            cf.mass += m;
        }
        for i in 1..nb {
            let j = tree.bodies[i].joint.as_ref()?;
            if j.stiffness != 0.0 || j.damping != 0.0 {
                let var = tree.nbase() + i - 1;
                let t = map.terms(var);
                let mut sp = Sprung {
                    stiffness: j.stiffness,
                    damping: j.damping,
                    terms: [(0, 0.0); NC],
                    nterms: t.len(),
                    offset: map.b[var],
                };
                if t.len() > NC {
                    return None;
                }
                sp.terms[..t.len()].copy_from_slice(t);
                cf.sprung[cf.nsprung] = sp;
                cf.nsprung += 1;
            }
        }
        for a in 0..NC {
            cf.diag[a] = cf.c[a][a] + cf.inertia[a];
        }
        Some(cf)
    }

    /// Number of coordinates.
    pub fn ncoords(&self) -> usize {
        self.n
    }

    /// M (N x N, row-major) and h with M qdd + h = 0 at coordinates `q` and
    /// rates `qd`, gravity `g` (world (x, z)).
    #[inline(always)]
    pub fn equations_of_motion<T: Real, const N: usize>(
        &self,
        q: &[T],
        qd: &[T],
        g: (f64, f64),
        m: &mut [T],
        h: &mut [T],
    ) {
        let zero = T::cst(0.0);
        let mut sn = [zero; N];
        let mut cs = [zero; N];
        for a in 0..N {
            let (s, c) = q[a].sin_cos();
            sn[a] = s;
            cs[a] = c;
        }
        self.equations_of_motion_trig::<T, N>(&sn, &cs, q, qd, g, m, h);
    }

    /// [`Self::equations_of_motion`] with the sines `sn` and cosines `cs`
    /// of the coordinates already known.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    pub fn equations_of_motion_trig<T: Real, const N: usize>(
        &self,
        sn: &[T; N],
        cs: &[T; N],
        q: &[T],
        qd: &[T],
        g: (f64, f64),
        m: &mut [T],
        h: &mut [T],
    ) {
        debug_assert_eq!(N, self.n);
        let zero = T::cst(0.0);
        // R(q_a) F_a and J R(q_a) F_a
        let mut rf = [(zero, zero); N];
        for a in 0..N {
            let (fx, fz) = self.f[a];
            rf[a] = (cs[a] * fx - sn[a] * fz, sn[a] * fx + cs[a] * fz);
        }
        let beta = self.beta;
        let r = self.root;
        let mut qd2 = [zero; N];
        for b in 0..N {
            qd2[b] = qd[b] * qd[b];
        }
        for a in 0..N {
            // gravity: -(J R_a F_a + [a = root] m beta) . g, J (x, z) = (-z, x)
            let mut ha = rf[a].1 * g.0 - rf[a].0 * g.1;
            if a == r {
                ha = ha - T::cst(self.mass * beta * g.0);
            }
            h[a] = ha;
            m[a * N + a] = T::cst(self.diag[a]);
        }
        // each pair once: cos(q_b - q_a) is the pair's, sin(q_a - q_b) is
        // -sin(q_b - q_a) exactly, and every h[a] takes its terms in the
        // order of b as before (the values are bit for bit the same)
        for a in 0..N {
            for b in a + 1..N {
                let cd = cs[b] * cs[a] + sn[b] * sn[a];
                let sd = sn[b] * cs[a] - cs[b] * sn[a];
                let v = cd * self.c[a][b] - sd * self.s[a][b];
                m[a * N + b] = v;
                m[b * N + a] = v;
                h[a] = h[a] - qd2[b] * (cd * self.s[a][b] + sd * self.c[a][b]);
                h[b] = h[b] - qd2[a] * (cd * self.s[b][a] - sd * self.c[b][a]);
            }
        }
        if beta != 0.0 {
            // the rolling base: beta = (beta, 0), so beta . v = beta v.x,
            // beta . J v = -beta v.z
            for b in 0..N {
                let v = rf[b].1 * (-beta);
                m[r * N + b] = m[r * N + b] + v;
                m[b * N + r] = m[b * N + r] + v;
                h[r] = h[r] - qd2[b] * (rf[b].0 * beta);
            }
            m[r * N + r] = m[r * N + r] + self.mass * beta * beta;
        }
        for sp in &self.sprung[..self.nsprung] {
            let mut s = T::cst(sp.offset);
            let mut sd = zero;
            for &(c, f) in &sp.terms[..sp.nterms] {
                s = s + q[c] * f;
                sd = sd + qd[c] * f;
            }
            let tau = s * sp.stiffness + sd * sp.damping;
            for &(c, f) in &sp.terms[..sp.nterms] {
                h[c] = h[c] + tau * f;
            }
        }
    }
}

impl PlanarClosedForm {
    /// The partial derivatives of the residual `M(q) qdd + h(q, qd)` (see
    /// [`Self::equations_of_motion`]) at fixed `qdd`: `dq[c][a]` =
    /// d residual_a / d q_c and `dqd[c][a]` = d residual_a / d qd_c. At the
    /// accelerations (residual 0) the vector field's Jacobian is
    /// `d qdd / d q_c = -M^-1 dq[c]`, `d qdd / d qd_c = -M^-1 dqd[c]`: the
    /// derivatives dual numbers would carry, at a fraction of their cost.
    #[inline(always)]
    /// `sn` and `cs` are the sines and cosines of the coordinates.
    #[allow(clippy::too_many_arguments)]
    pub fn residual_partials<const N: usize>(
        &self,
        sn: &[f64; N],
        cs: &[f64; N],
        qd: &[f64],
        qdd: &[f64],
        g: (f64, f64),
        dq: &mut [[f64; N]; N],
        dqd: &mut [[f64; N]; N],
    ) {
        debug_assert_eq!(N, self.n);
        let mut rf = [(0.0, 0.0); N];
        for a in 0..N {
            let (fx, fz) = self.f[a];
            rf[a] = (cs[a] * fx - sn[a] * fz, sn[a] * fx + cs[a] * fz);
        }
        *dq = [[0.0; N]; N];
        *dqd = [[0.0; N]; N];
        for a in 0..N {
            // gravity: d (rf_a.1 g.0 - rf_a.0 g.1) / d q_a, d rf / d q = J rf
            dq[a][a] += rf[a].0 * g.0 + rf[a].1 * g.1;
            for b in 0..N {
                if b == a {
                    continue;
                }
                let cd = cs[b] * cs[a] + sn[b] * sn[a];
                let sd = sn[b] * cs[a] - cs[b] * sn[a];
                let (c, s) = (self.c[a][b], self.s[a][b]);
                // M_ab qdd_b, M_ab = cd C - sd S, d/dq_b = -(sd C + cd S) = -d/dq_a
                let p = -(sd * c + cd * s) * qdd[b];
                dq[b][a] += p;
                dq[a][a] -= p;
                // -qd_b^2 (cd S + sd C)
                let w = (cd * c - sd * s) * qd[b] * qd[b];
                dq[b][a] -= w;
                dq[a][a] += w;
                dqd[b][a] -= 2.0 * qd[b] * (cd * s + sd * c);
            }
        }
        let beta = self.beta;
        if beta != 0.0 {
            let r = self.root;
            for b in 0..N {
                // v_b = -beta rf_b.1 in M[r][b] and M[b][r]
                let dv = -beta * rf[b].0;
                dq[b][r] += dv * qdd[b];
                dq[b][b] += dv * qdd[r];
                // h_r -= qd_b^2 beta rf_b.0
                dq[b][r] += qd[b] * qd[b] * beta * rf[b].1;
                dqd[b][r] -= 2.0 * qd[b] * beta * rf[b].0;
            }
        }
        for sp in &self.sprung[..self.nsprung] {
            for &(c, f) in &sp.terms[..sp.nterms] {
                for &(e, fe) in &sp.terms[..sp.nterms] {
                    dq[e][c] += sp.stiffness * fe * f;
                    dqd[e][c] += sp.damping * fe * f;
                }
            }
        }
    }
}
