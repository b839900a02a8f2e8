//! Any tree on a rolling disk whose joints all turn about their parent's y
//! axis, compiled for its banked frame: the 3-D walkers' general fast path
//! (the kneed 3-D walker, a leg pair with feet, a rimless hub with a
//! body ...), beside the two-body [`super::banked_form`].
//!
//! Every body then heads and banks with the frame B = Rz(psi) Rx(phi) and
//! is B turned by its own pitch theta_i about -y; the pitch is linear in the
//! coordinates, theta_i = kappa_i . q + kappa0_i (a held joint: the parent's
//! pitch plus a constant, whose sine and cosine follow from the parent's by
//! one turn). Written in B (see [`super::banked_form`] for the derivation
//! on two bodies), Kane's equations M u' + h = 0 take, per body,
//!
//! - its centre of mass d_i from the disk centre, a sum of body-fixed
//!   segments each one turn about y of a constant;
//! - partial velocities: heading `v_C0 + (0, sin phi, cos phi) x d_i`, bank
//!   `e_x x d_i - R e_y`, and per pitch coordinate k the sum over the
//!   bodies j from the root to i of `kappa_jk (-e_y x segment_j)` (plus
//!   `-R e_x` for the root's pitch): these lie in B's x-z plane;
//! - the accelerations at u' = 0, carried from the disk centre outwards
//!   segment by segment (`a + alpha x r + w x (w x r)`);
//! - the rotation terms in the body's frame, as the two-body form's.
//!
//! One sine and cosine per free pitch (Pinocchio's local-frame idea: the
//! inertias stay constant in their frames), no 6-vectors, no rotation
//! matrices. `tests/rust_banked_tree.rs` checks M and h against the
//! recursive passes ([`super::dynamics`]) to 1e-13 on trees of one to four
//! bodies, in every mode of the kneed 3-D walker.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::C3;
use super::banked_form::{
    V, add, carried, dot, heading_cross, rotation_rows, rotation_torques, to_banked,
};
use super::tree::{BaseKind, CoordinateMap, MAX_BODIES, MAX_COORDS, Tree};
use crate::dual::Real;

const NB: usize = MAX_BODIES;
const NQ: usize = MAX_COORDS;

/// One body of the compiled tree.
#[derive(Clone, Debug, PartialEq)]
struct Link {
    parent: usize,
    mass: f64,
    /// Centre of mass from the body frame's origin.
    com: C3,
    /// Inertia about the centre of mass, body frame.
    inertia: [C3; 3],
    /// The joint's origin in the parent's frame (the root: the disk centre).
    origin: C3,
    /// The pitch about -y of B: kappa . q + kappa0.
    kappa: [f64; NQ],
    kappa0: f64,
    /// A held joint: the constant angle its pitch adds to the parent's
    /// (compiled away: the body joins its parent's).
    held: Option<f64>,
    /// Some(k): the pitch is coordinate k itself (kappa = e_k, kappa0 = 0:
    /// absolute pitches, the usual case), computed without the sums.
    unit: Option<usize>,
    /// The joint variable = joint . q + joint0, its spring and damper.
    joint: [f64; NQ],
    joint0: f64,
    stiffness: f64,
    damping: f64,
}

/// The constants of a tree on a rolling disk with one bank (see the module
/// doc).
#[derive(Clone, Debug, PartialEq)]
pub struct BankedTree {
    radius: f64,
    steering_damping: f64,
    /// The number of coordinates (heading, bank, then pitches).
    n: usize,
    links: Vec<Link>,
}

impl BankedTree {
    /// Compile `tree` in coordinates `map`, or None if it is not a tree on a
    /// rolling disk with one bank: the base's three angles the first three
    /// coordinates, every joint about its parent's y axis, every joint
    /// variable moving with the pitch coordinates only (or held).
    pub fn compile(tree: &Tree, map: &CoordinateMap) -> Option<Self> {
        let BaseKind::RollingDisk {
            radius,
            steering_damping,
        } = tree.base
        else {
            return None;
        };
        let nb = tree.bodies.len();
        let n = map.ncoords;
        if nb == 0 || nb > NB || map.nvars != nb + 2 || !(3..=NQ).contains(&n) {
            return None;
        }
        for k in 0..3 {
            if map.terms(k) != [(k, 1.0)] || map.b[k] != 0.0 {
                return None;
            }
        }
        let mut links: Vec<Link> = Vec::with_capacity(nb);
        for (i, b) in tree.bodies.iter().enumerate() {
            let mut link = Link {
                parent: 0,
                mass: b.mass,
                com: b.com,
                inertia: b.inertia,
                origin: [0.0; 3],
                kappa: [0.0; NQ],
                kappa0: 0.0,
                held: None,
                unit: Some(2),
                joint: [0.0; NQ],
                joint0: 0.0,
                stiffness: 0.0,
                damping: 0.0,
            };
            link.kappa[2] = 1.0;
            if i > 0 {
                let j = b.joint.as_ref()?;
                if b.parent >= i || j.axis[0] != 0.0 || j.axis[2] != 0.0 || j.axis[1].abs() != 1.0 {
                    return None;
                }
                let p = &links[b.parent];
                // a turn s about axis (0, a, 0) is a pitch of -a s about -y
                let sign = -j.axis[1];
                let terms = map.terms(2 + i);
                link.parent = b.parent;
                link.origin = j.origin;
                link.kappa = p.kappa;
                link.kappa0 = p.kappa0 + sign * map.b[2 + i];
                for &(c, f) in terms {
                    if c < 2 {
                        return None;
                    }
                    link.kappa[c] += sign * f;
                    link.joint[c] += f;
                }
                link.joint0 = map.b[2 + i];
                if terms.is_empty() {
                    link.held = Some(sign * map.b[2 + i]);
                }
                link.unit = (2..n).find(|&k| {
                    link.kappa0 == 0.0
                        && (0..NQ).all(|c| link.kappa[c] == if c == k { 1.0 } else { 0.0 })
                });
                link.stiffness = j.stiffness;
                link.damping = j.damping;
            }
            links.push(link);
        }
        Some(BankedTree {
            radius,
            steering_damping,
            n,
            links: weld_held(links),
        })
    }

    /// The number of coordinates.
    pub fn coordinates(&self) -> usize {
        self.n
    }

    /// M (n x n, row-major, in `m[..n * n]`) and h (`h[..n]`) with
    /// M q'' + h = 0 at coordinates `q`, rates `u`, under ground-frame
    /// gravity `g`; returns the disk centre's ground velocity (x, y).
    pub fn equations<T: Real>(&self, q: &[T], u: &[T], g: &C3, m: &mut [T], h: &mut [T]) -> [T; 2] {
        match self.n {
            3 => self.equations_n::<T, 3>(q, u, g, None, m, h),
            4 => self.equations_n::<T, 4>(q, u, g, None, m, h),
            5 => self.equations_n::<T, 5>(q, u, g, None, m, h),
            6 => self.equations_n::<T, 6>(q, u, g, None, m, h),
            _ => self.equations_n::<T, NQ>(q, u, g, None, m, h),
        }
    }

    /// M q'' + h (in `r[..n]`) at coordinates `q`, rates `u` and the given
    /// accelerations `acc` = q'' (plain numbers), without forming M: the
    /// accelerations' terms join the bodies' accelerations (inverse dynamics
    /// in Kane's form, as [`super::banked_form::BankedForm::residual`]).
    /// Returns the disk centre's ground velocity. On dual numbers, at the
    /// solution of M q'' + h = 0, d q'' = -M^-1 d(M q'' + h) with q'' held.
    #[inline(always)]
    pub fn residual<T: Real>(&self, q: &[T], u: &[T], acc: &[f64], g: &C3, r: &mut [T]) -> [T; 2] {
        let acc = Some(acc);
        match self.n {
            3 => self.equations_n::<T, 3>(q, u, g, acc, &mut [], r),
            4 => self.equations_n::<T, 4>(q, u, g, acc, &mut [], r),
            5 => self.equations_n::<T, 5>(q, u, g, acc, &mut [], r),
            6 => self.equations_n::<T, 6>(q, u, g, acc, &mut [], r),
            _ => self.equations_n::<T, NQ>(q, u, g, acc, &mut [], r),
        }
    }

    /// [`Self::equations`] for N coordinates (N = [`NQ`]: any number up to
    /// it), the sizes known to the compiler; with `qdd` given,
    /// [`Self::residual`] (M not formed, `m` not touched).
    #[inline(always)]
    fn equations_n<T: Real, const N: usize>(
        &self,
        q: &[T],
        u: &[T],
        g: &C3,
        qdd: Option<&[f64]>,
        m: &mut [T],
        h: &mut [T],
    ) -> [T; 2] {
        let n = if N == NQ { self.n } else { N };
        let form_m = qdd.is_none();
        let qdd = qdd.map(|a| &a[..n]);
        let m = if form_m { &mut m[..n * n] } else { m };
        let (q, u, h) = (&q[..n], &u[..n], &mut h[..n]);
        let zero = T::cst(0.0);
        let rr = self.radius;
        let (sp, cp) = q[0].sin_cos();
        let (sf, cf) = q[1].sin_cos();
        let (pd, fd) = (u[0], u[1]);
        let wb = [fd, pd * sf, pd * cf];
        let pfc = pd * fd * cf;
        let pfs = pd * fd * sf;
        // gravity in B: Rx(-phi) Rz(-psi) g
        let ga = cp * g[0] + sp * g[1];
        let gb = cp * g[1] - sp * g[0];
        let gz = T::cst(g[2]);
        let gbk = [ga, cf * gb + sf * gz, cf * gz - sf * gb];
        for v in m.iter_mut() {
            *v = zero;
        }
        for v in h[..n].iter_mut() {
            *v = zero;
        }

        // per body: pitch trig, angular velocity and acceleration (u' = 0),
        // |w|^2, its origin from the disk centre, the origin's acceleration
        // and its pitch partial velocities (x, z in B)
        let mut sc = [(zero, zero); NB];
        let mut om = [[zero; 3]; NB];
        let mut al = [[zero; 3]; NB];
        let mut ww = [zero; NB];
        let mut o = [[zero; 3]; NB];
        let mut ao = [[zero; 3]; NB];
        let mut po = [[[zero; 2]; N]; NB];
        let mut ground_velocity = [zero; 2];
        for (i, l) in self.links.iter().enumerate() {
            let p = l.parent;
            let (th, thd) = match l.unit {
                Some(k) => (q[k], u[k]),
                None => {
                    let (mut th, mut thd) = (T::cst(l.kappa0), zero);
                    for k in 2..n {
                        th = th + q[k] * l.kappa[k];
                        thd = thd + u[k] * l.kappa[k];
                    }
                    (th, thd)
                }
            };
            let (s, c) = th.sin_cos();
            sc[i] = (s, c);
            let w = [wb[0], wb[1] - thd, wb[2]];
            let a = [thd * wb[2], pfc, -pfs - thd * fd];
            ww[i] = dot(&w, &w);
            om[i] = w;
            al[i] = a;
            if i == 0 {
                // the disk centre: v_C = w x R e_z; a_C = alpha x R e_z + w x (w_B x R e_z)
                let e = [wb[1] * rr, -wb[0] * rr];
                let we = [-w[2] * e[1], w[2] * e[0], w[0] * e[1] - w[1] * e[0]];
                ao[0] = [a[1] * rr + we[0], we[1] - a[0] * rr, we[2]];
                po[0][2] = [T::cst(-rr), zero];
                let vx = w[1] * rr;
                let vy = -fd * rr * cf;
                ground_velocity = [cp * vx - sp * vy, sp * vx + cp * vy];
            } else {
                let (ps, pc) = sc[p];
                let seg = to_banked(ps, pc, &l.origin);
                o[i] = add(&o[p], &seg);
                ao[i] = carried(&ao[p], &al[p], &om[p], ww[p], &seg);
                let pl = &self.links[p];
                po[i] = po[p];
                // -e_y x seg = (-seg_z, 0, seg_x), for each of the parent's pitches
                match pl.unit {
                    Some(k) => po[i][k] = [po[i][k][0] - seg[2], po[i][k][1] + seg[0]],
                    None => {
                        for k in 2..n {
                            let f = pl.kappa[k];
                            po[i][k] = [po[i][k][0] - seg[2] * f, po[i][k][1] + seg[0] * f];
                        }
                    }
                }
            }

            // the centre of mass: position, acceleration, partial velocities
            let r = to_banked(s, c, &l.com);
            let d = add(&o[i], &r);
            let hx = heading_cross(sf, cf, &d);
            let vh = [hx[0] + sf * rr, hx[1], hx[2]];
            let vb = [zero, -d[2] - T::cst(rr), d[1]];
            let mut vp = po[i];
            match l.unit {
                Some(k) => vp[k] = [vp[k][0] - r[2], vp[k][1] + r[0]],
                None => {
                    for k in 2..n {
                        let kk = l.kappa[k];
                        vp[k] = [vp[k][0] - r[2] * kk, vp[k][1] + r[0] * kk];
                    }
                }
            }
            let mut acc = carried(&ao[i], &al[i], &w, ww[i], &r);
            if let Some(qdd) = qdd {
                for j in 0..3 {
                    acc[j] = acc[j] + vh[j] * qdd[0] + vb[j] * qdd[1];
                }
                for k in 2..n {
                    acc[0] = acc[0] + vp[k][0] * qdd[k];
                    acc[2] = acc[2] + vp[k][1] * qdd[k];
                }
            }
            let f: V<T> = [
                (acc[0] - gbk[0]) * l.mass,
                (acc[1] - gbk[1]) * l.mass,
                (acc[2] - gbk[2]) * l.mass,
            ];
            let mm = l.mass;
            h[0] = h[0] + dot(&vh, &f);
            h[1] = h[1] + dot(&vb, &f);
            for k in 2..n {
                let v = vp[k];
                h[k] = h[k] + v[0] * f[0] + v[1] * f[2];
            }
            if !form_m {
                // rotation with the accelerations: heading'', bank'', pitch''
                let pitch = match l.unit {
                    Some(k) => qdd_at(qdd, k),
                    None => (2..n).map(|k| l.kappa[k] * qdd_at(qdd, k)).sum(),
                };
                let hn = rotation_torques(
                    s,
                    c,
                    sf,
                    cf,
                    &l.inertia,
                    &w,
                    &a,
                    [qdd_at(qdd, 0), qdd_at(qdd, 1), pitch],
                );
                h[0] = h[0] + hn[0];
                h[1] = h[1] + hn[1];
                for k in 2..n {
                    h[k] = h[k] + hn[2] * l.kappa[k];
                }
                continue;
            }
            m[0] = m[0] + dot(&vh, &vh) * mm;
            m[1] = m[1] + dot(&vh, &vb) * mm;
            m[n + 1] = m[n + 1] + dot(&vb, &vb) * mm;
            for k in 2..n {
                let v = vp[k];
                m[k] = m[k] + (vh[0] * v[0] + vh[2] * v[1]) * mm;
                m[n + k] = m[n + k] + (vb[0] * v[0] + vb[2] * v[1]) * mm;
                for k2 in k..n {
                    let v2 = vp[k2];
                    m[k * n + k2] = m[k * n + k2] + (v[0] * v2[0] + v[1] * v2[1]) * mm;
                }
            }

            // rotation: heading, bank, then the pitch coordinates through kappa
            let (rot, hn) = rotation_rows(s, c, sf, cf, &l.inertia, &w, &a);
            m[0] = m[0] + rot[0];
            m[1] = m[1] + rot[1];
            m[n + 1] = m[n + 1] + rot[3];
            h[0] = h[0] + hn[0];
            h[1] = h[1] + hn[1];
            match l.unit {
                Some(k) => {
                    m[k] = m[k] + rot[2];
                    m[n + k] = m[n + k] + rot[4];
                    m[k * n + k] = m[k * n + k] + rot[5];
                    h[k] = h[k] + hn[2];
                }
                None => {
                    for k in 2..n {
                        let kk = l.kappa[k];
                        m[k] = m[k] + rot[2] * kk;
                        m[n + k] = m[n + k] + rot[4] * kk;
                        for k2 in k..n {
                            m[k * n + k2] = m[k * n + k2] + rot[5] * (kk * l.kappa[k2]);
                        }
                        h[k] = h[k] + hn[2] * kk;
                    }
                }
            }
        }

        // springs and dampers, steering damping
        if self.steering_damping != 0.0 {
            h[0] = h[0] + u[0] * self.steering_damping;
        }
        for l in &self.links[1..] {
            if l.stiffness == 0.0 && l.damping == 0.0 {
                continue;
            }
            let mut s = T::cst(l.joint0);
            let mut sd = zero;
            for k in 2..n {
                if l.joint[k] != 0.0 {
                    s = s + q[k] * l.joint[k];
                    sd = sd + u[k] * l.joint[k];
                }
            }
            let tau = s * l.stiffness + sd * l.damping;
            for k in 2..n {
                if l.joint[k] != 0.0 {
                    h[k] = h[k] + tau * l.joint[k];
                }
            }
        }
        if form_m {
            for k in 0..n {
                for l in 0..k {
                    m[k * n + l] = m[l * n + k];
                }
            }
        }
        ground_velocity
    }
}

/// qdd[k] (0 when there are none).
#[inline(always)]
fn qdd_at(qdd: Option<&[f64]>, k: usize) -> f64 {
    qdd.map_or(0.0, |a| a[k])
}

/// Ry(-d) v: a vector of a frame turned by the pitch d, in the unturned one.
fn turned(d: f64, v: &C3) -> C3 {
    let (s, c) = d.sin_cos();
    [c * v[0] - s * v[2], v[1], s * v[0] + c * v[2]]
}

/// The links with every held body welded to its nearest free ancestor (a
/// held joint's angle is a constant: the two bodies move as one, whose mass,
/// centre of mass and inertia are the sums of theirs in the ancestor's
/// frame), and the held bodies' children hinged on that ancestor.
fn weld_held(links: Vec<Link>) -> Vec<Link> {
    let nb = links.len();
    // per body: the free body it moves with, its frame's pitch from that
    // body's and its origin there
    let mut host = vec![0; nb];
    let mut pitch = vec![0.0; nb];
    let mut at = vec![[0.0; 3]; nb];
    let mut index = vec![0; nb];
    // per kept body: mass, first moment and inertia about its frame's origin
    let mut kept: Vec<(Link, f64, C3, [C3; 3])> = Vec::with_capacity(nb);
    for (i, l) in links.into_iter().enumerate() {
        let p = l.parent;
        let (h, d, o) = match l.held {
            Some(a) if i > 0 => {
                let o = turned(pitch[p], &l.origin);
                (
                    host[p],
                    pitch[p] + a,
                    [at[p][0] + o[0], o[1] + at[p][1], at[p][2] + o[2]],
                )
            }
            _ => (i, 0.0, [0.0; 3]),
        };
        (host[i], pitch[i], at[i]) = (h, d, o);
        // this body's mass properties in its host's frame
        let c = turned(d, &l.com);
        let c = [o[0] + c[0], o[1] + c[1], o[2] + c[2]];
        let (sd, cd) = d.sin_cos();
        let r = [[cd, 0.0, -sd], [0.0, 1.0, 0.0], [sd, 0.0, cd]];
        let mut j = [[0.0; 3]; 3];
        let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
        for a in 0..3 {
            for b in 0..3 {
                let mut rir = 0.0;
                for x in 0..3 {
                    for y in 0..3 {
                        rir += r[a][x] * l.inertia[x][y] * r[b][y];
                    }
                }
                let delta = if a == b { cc } else { 0.0 };
                j[a][b] = rir + l.mass * (delta - c[a] * c[b]);
            }
        }
        let first = [l.mass * c[0], l.mass * c[1], l.mass * c[2]];
        if h == i {
            index[i] = kept.len();
            let mut l = l;
            if i > 0 {
                // hinged on the parent's host, at the origin seen from there
                let o = turned(pitch[p], &l.origin);
                l.origin = [at[p][0] + o[0], at[p][1] + o[1], at[p][2] + o[2]];
                l.parent = index[host[p]];
            }
            let m = l.mass;
            kept.push((l, m, first, j));
        } else {
            let k = &mut kept[index[h]];
            k.1 += l.mass;
            for a in 0..3 {
                k.2[a] += first[a];
                for b in 0..3 {
                    k.3[a][b] += j[a][b];
                }
            }
        }
    }
    kept.into_iter()
        .map(|(mut l, m, first, j)| {
            // back to the centre of mass (parallel axes)
            let c = if m > 0.0 {
                [first[0] / m, first[1] / m, first[2] / m]
            } else {
                [0.0; 3]
            };
            let cc = c[0] * c[0] + c[1] * c[1] + c[2] * c[2];
            for a in 0..3 {
                for b in 0..3 {
                    let delta = if a == b { cc } else { 0.0 };
                    l.inertia[a][b] = j[a][b] - m * (delta - c[a] * c[b]);
                }
            }
            l.mass = m;
            l.com = c;
            l.held = None;
            l
        })
        .collect()
}
