//! A leg pair on a rolling disk, compiled for its banked frame: the
//! equations of motion of the 3-D walker's tree (a root body on a rolling
//! disk and one body hinged on the root's axle) written in the frame that
//! heads and banks with the walker.
//!
//! Why. The recursive passes in [`super::dynamics`] work in the ground frame
//! and rotate every vector and inertia there at each call. In this tree both
//! bodies turn about one axle: the frame B = Rz(psi) Rx(phi) (heading, then
//! bank) carries the axle as its y axis and the disk's normal as its z axis,
//! and each body is B turned by its pitch about -y. Written in B,
//!
//! - the partial angular velocities are constants and (0, sin phi, cos phi);
//! - each body-fixed vector is one turn about y of a constant;
//! - heading enters only through gravity and the disk centre's ground velocity;
//!
//! so the call costs four sines and cosines and a few hundred products.
//!
//! The equations. With speeds u = q' (heading, bank, stance pitch, swing
//! coordinate), B's angular velocity is w_B = (phi', psi' sin phi, psi' cos phi)
//! and body i's is w_i = w_B - theta_i' e_y. Kane's equations give
//! M u' + h = 0 with
//!
//! - `M_kl = sum_i m_i V_ik . V_il + W_ik . I_i W_il`,
//! - `h_k = sum_i V_ik . m_i (a_i - g) + W_ik . (I_i alpha_i + w_i x I_i w_i)`
//!   plus the springs and dampers,
//!
//! where V_ik and W_ik are body i's partial velocities (of its centre of
//! mass) and partial angular velocities, and a_i and alpha_i its accelerations
//! at u' = 0. In B those are (d/dt of B components, plus w_B x):
//!
//! - `alpha_i = (theta_i' psi' cos phi, psi' phi' cos phi, -psi' phi' sin phi - theta_i' phi')`;
//! - the disk centre, `v_C = w_1 x R e_z`: `a_C = alpha_1 x R e_z + w_1 x (w_B x R e_z)`;
//! - a body-fixed point r of body i beyond a point P of it: `a = a_P + alpha_i x r + w_i x (w_i x r)`.
//!
//! `tests/rust_walker3d.rs` checks M and h against the recursive passes to
//! 1e-13 on walkers with hip mass, centre-of-mass offsets, a full inertia
//! matrix, springs and dampers.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::C3;
use super::tree::{BaseKind, CoordinateMap, Tree};
use crate::dual::Real;

/// Mass properties of one body in its own frame.
#[derive(Clone, Copy, Debug, PartialEq)]
struct Mass {
    mass: f64,
    /// Centre of mass from the body frame's origin.
    com: C3,
    /// Inertia about the centre of mass.
    inertia: [C3; 3],
}

/// The constants of a leg pair on a rolling disk (see the module doc).
#[derive(Clone, Debug, PartialEq)]
pub struct BankedForm {
    radius: f64,
    steering_damping: f64,
    /// The root (stance) body, frame origin at the disk centre.
    root: Mass,
    /// The hinged (swing) body, frame origin at the hinge.
    hinged: Mass,
    /// The hinge in the root frame.
    hinge: C3,
    /// The hinged body's pitch (about -y of B) = kappa . q + kappa0.
    kappa: [f64; 4],
    kappa0: f64,
    /// The joint variable = joint . q + joint0, and its spring and damper.
    joint: [f64; 4],
    joint0: f64,
    stiffness: f64,
    damping: f64,
}

pub(super) type V<T> = [T; 3];

/// `[e(0), e(1), e(2)]` for an expression `e` of index `i`, written out: a
/// closure returning a dual number (`std::array::from_fn`) is not always
/// inlined, and its calls copy the result through memory.
macro_rules! vec3 {
    (|$i:ident| $e:expr) => {
        [
            {
                let $i = 0;
                $e
            },
            {
                let $i = 1;
                $e
            },
            {
                let $i = 2;
                $e
            },
        ]
    };
}

#[inline(always)]
pub(super) fn cross<T: Real>(a: &V<T>, b: &V<T>) -> V<T> {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub(super) fn dot<T: Real>(a: &V<T>, b: &V<T>) -> T {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
pub(super) fn add<T: Real>(a: &V<T>, b: &V<T>) -> V<T> {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

/// (0, sin phi, cos phi) x r, (sf, cf) = sin_cos(phi).
#[inline(always)]
pub(super) fn heading_cross<T: Real>(sf: T, cf: T, r: &V<T>) -> V<T> {
    [sf * r[2] - cf * r[1], cf * r[0], -(sf * r[0])]
}

/// Ry(-theta) v with (s, c) = sin_cos(theta): a body vector in B.
#[inline(always)]
pub(super) fn to_banked<T: Real>(s: T, c: T, v: &C3) -> V<T> {
    [c * v[0] - s * v[2], T::cst(v[1]), s * v[0] + c * v[2]]
}

/// Ry(theta) v: a B vector in the body's frame.
#[inline(always)]
pub(super) fn to_body<T: Real>(s: T, c: T, v: &V<T>) -> V<T> {
    [c * v[0] + s * v[2], v[1], c * v[2] - s * v[0]]
}

#[inline(always)]
pub(super) fn times<T: Real>(i: &[C3; 3], v: &V<T>) -> V<T> {
    vec3!(|r| v[0] * i[r][0] + v[1] * i[r][1] + v[2] * i[r][2])
}

/// a + alpha x r + w x (w x r), |w|^2 = ww
#[inline(always)]
pub(super) fn carried<T: Real>(a: &V<T>, alpha: &V<T>, w: &V<T>, ww: T, r: &V<T>) -> V<T> {
    // w x (w x r) = w (w . r) - r |w|^2
    let wr = dot(w, r);
    let ar = cross(alpha, r);
    vec3!(|i| a[i] + ar[i] + w[i] * wr - r[i] * ww)
}

/// One body's rotation terms, in its frame (pitch (s, c) = sin_cos(theta)
/// from B; bank (sf, cf)): the products W_k . I W_l of its partial angular
/// velocities for (heading, bank, pitch), as rows (hh, hb, hp, bb, bp, pp),
/// and W_k . (I alpha + w x I w) for the same three. In the body frame the
/// heading axis is (s cos phi, sin phi, c cos phi), the bank axis (c, 0, -s)
/// and a pitch turns about -e_y.
#[inline(always)]
pub(super) fn rotation_rows<T: Real>(
    s: T,
    c: T,
    sf: T,
    cf: T,
    i: &[C3; 3],
    om: &V<T>,
    al: &V<T>,
) -> ([T; 6], [T; 3]) {
    let omb = to_body(s, c, om);
    let alb = to_body(s, c, al);
    let n = add(&times(i, &alb), &cross(&omb, &times(i, &omb)));
    let hb = [s * cf, sf, c * cf];
    let (b0, b2) = (c, -s);
    let bank_dot = |v: &V<T>| b0 * v[0] + b2 * v[2];
    let y = [T::cst(i[0][1]), T::cst(i[1][1]), T::cst(i[2][1])]; // I e_y
    let lh = times(i, &hb);
    let lb: V<T> = vec3!(|r| b0 * i[r][0] + b2 * i[r][2]);
    let rows = [
        dot(&hb, &lh),
        dot(&hb, &lb),
        -dot(&hb, &y),
        bank_dot(&lb),
        -bank_dot(&y),
        T::cst(i[1][1]),
    ];
    (rows, [dot(&hb, &n), bank_dot(&n), -n[1]])
}

/// The sines and cosines [s, c] of heading, bank, stance and swing pitch.
pub type Trig = [[f64; 2]; 4];

/// x.sin_cos(), from `trig[k]` when given (the plain values, computed once).
#[inline(always)]
fn sin_cos_of<T: Real>(x: T, trig: Option<&Trig>, k: usize) -> (T, T) {
    match trig {
        Some(t) => x.sin_cos_known(t[k][0], t[k][1]),
        None => x.sin_cos(),
    }
}

/// What [`BankedForm::kinematics`] computes, in B: trig of the bank and the
/// pitches, the bodies' partial velocities v1 (heading, bank, stance pitch)
/// and v2 (the four speeds), angular velocities, the angular and centre of
/// mass accelerations at u' = 0, gravity, and the disk centre's ground
/// velocity.
struct Kinematics<T> {
    sf: T,
    cf: T,
    s1: T,
    c1: T,
    s2: T,
    c2: T,
    v1: [V<T>; 3],
    v2: [V<T>; 4],
    om1: V<T>,
    om2: V<T>,
    al1: V<T>,
    al2: V<T>,
    a1: V<T>,
    a2: V<T>,
    gbk: V<T>,
    ground_velocity: [T; 2],
}

/// One body's rotation terms W_k . (I alpha + w x I w) for (heading, bank,
/// pitch), in its frame (as [`rotation_rows`]), with the accelerations
/// `acc` (heading'', bank'', the body's pitch'') added to alpha: the
/// rotation part of M q'' + h.
#[inline(always)]
#[allow(clippy::too_many_arguments)]
pub(super) fn rotation_torques<T: Real>(
    s: T,
    c: T,
    sf: T,
    cf: T,
    i: &[C3; 3],
    om: &V<T>,
    al: &V<T>,
    acc: [f64; 3],
) -> [T; 3] {
    let omb = to_body(s, c, om);
    let alb = to_body(s, c, al);
    let hb = [s * cf, sf, c * cf];
    let (b0, b2) = (c, -s);
    // alpha + heading'' W_heading + bank'' W_bank + pitch'' (-e_y)
    let alf = [
        alb[0] + hb[0] * acc[0] + b0 * acc[1],
        alb[1] + hb[1] * acc[0] - acc[2],
        alb[2] + hb[2] * acc[0] + b2 * acc[1],
    ];
    let n = add(&times(i, &alf), &cross(&omb, &times(i, &omb)));
    [dot(&hb, &n), b0 * n[0] + b2 * n[2], -n[1]]
}

impl BankedForm {
    /// Compile `tree` in coordinates `map`, or None if it is not a leg pair on
    /// a rolling disk: two bodies, the base's three angles the first three
    /// coordinates, the second body hinged about the root's y axis.
    pub fn compile(tree: &Tree, map: &CoordinateMap) -> Option<Self> {
        let BaseKind::RollingDisk {
            radius,
            steering_damping,
        } = tree.base
        else {
            return None;
        };
        if tree.bodies.len() != 2 || map.nvars != 4 || map.ncoords != 4 {
            return None;
        }
        for k in 0..3 {
            if map.terms(k) != [(k, 1.0)] || map.b[k] != 0.0 {
                return None;
            }
        }
        let b = &tree.bodies[1];
        let j = b.joint.as_ref()?;
        if b.parent != 0 || j.axis[0] != 0.0 || j.axis[2] != 0.0 || j.axis[1].abs() != 1.0 {
            return None;
        }
        // a turn s about axis (0, a, 0) is a pitch of -a s about -y
        let sign = -j.axis[1];
        let mut kappa = [0.0; 4];
        let mut joint = [0.0; 4];
        kappa[2] = 1.0;
        for &(c, f) in map.terms(3) {
            // the hinge turns with the pitches only
            if c < 2 {
                return None;
            }
            kappa[c] += sign * f;
            joint[c] += f;
        }
        let mass = |i: usize| Mass {
            mass: tree.bodies[i].mass,
            com: tree.bodies[i].com,
            inertia: tree.bodies[i].inertia,
        };
        Some(BankedForm {
            radius,
            steering_damping,
            root: mass(0),
            hinged: mass(1),
            hinge: j.origin,
            kappa,
            kappa0: sign * map.b[3],
            joint,
            joint0: map.b[3],
            stiffness: j.stiffness,
            damping: j.damping,
        })
    }

    /// Height over the ground plane of the point `local` of body `body`
    /// (0: the root, 1: the hinged body) at coordinates `q`: the disk
    /// centre's height R cos(phi) plus the point's offset from it in B,
    /// whose height is its (y, z) in B turned by the bank.
    #[inline(always)]
    pub fn height<T: Real>(&self, q: &[T], body: usize, local: &C3) -> T {
        let (sf, cf) = q[1].sin_cos();
        let (s1, c1) = q[2].sin_cos();
        let v = if body == 0 {
            to_banked(s1, c1, local)
        } else {
            let th2 = q[2] * self.kappa[2] + q[3] * self.kappa[3] + self.kappa0;
            let (s2, c2) = th2.sin_cos();
            add(&to_banked(s1, c1, &self.hinge), &to_banked(s2, c2, local))
        };
        cf * self.radius + sf * v[1] + cf * v[2]
    }

    /// The sines and cosines of heading, bank and the two pitches at
    /// coordinates `q`, computed once for [`Self::equations_with`] and
    /// [`Self::residual`].
    #[inline(always)]
    pub fn trig(&self, q: &[f64]) -> Trig {
        let th2 = q[2] * self.kappa[2] + q[3] * self.kappa[3] + self.kappa0;
        let sc = |x: f64| {
            let (s, c) = Real::sin_cos(x);
            [s, c]
        };
        [sc(q[0]), sc(q[1]), sc(q[2]), sc(th2)]
    }

    /// The kinematics both [`Self::equations`] and [`Self::residual`] start
    /// from: trig, partial velocities, velocities, the accelerations at
    /// u' = 0 and gravity, all in B.
    #[inline(always)]
    fn kinematics<T: Real>(&self, q: &[T], u: &[T], g: &C3, trig: Option<&Trig>) -> Kinematics<T> {
        let zero = T::cst(0.0);
        let rr = self.radius;
        let (sp, cp) = sin_cos_of(q[0], trig, 0);
        let (sf, cf) = sin_cos_of(q[1], trig, 1);
        let (s1, c1) = sin_cos_of(q[2], trig, 2);
        let (k2, k3) = (self.kappa[2], self.kappa[3]);
        let th2 = q[2] * k2 + q[3] * k3 + self.kappa0;
        let th2d = u[2] * k2 + u[3] * k3;
        let (s2, c2) = sin_cos_of(th2, trig, 3);
        let (pd, fd, t1d) = (u[0], u[1], u[2]);

        // Partial angular velocities in B, per speed: heading (0, sin phi,
        // cos phi), bank e_x, a pitch -e_y; the swing leg's pitch is
        // k2 q2 + k3 q3. Their cross products with a vector r:
        let heading_x = |r: &V<T>| heading_cross(sf, cf, r);
        let bank_x = |r: &V<T>| [zero, -r[2], r[1]];
        let pitch_x = |r: &V<T>| [-r[2], zero, r[0]];
        // body-fixed vectors in B: the stance centre of mass and hinge from
        // the disk centre, the swing centre of mass from the hinge
        let r1 = to_banked(s1, c1, &self.root.com);
        let rh = to_banked(s1, c1, &self.hinge);
        let r2 = to_banked(s2, c2, &self.hinged.com);
        let d2 = add(&rh, &r2);
        // the disk centre's partial velocities R (w_y, -w_x, 0)
        let vc0 = [sf * rr, zero, zero];
        let (vc1, vc2) = (-rr, -rr); // along e_y and e_x
        let v1 = [
            add(&vc0, &heading_x(&r1)),
            {
                let c = bank_x(&r1);
                [c[0], c[1] + vc1, c[2]]
            },
            {
                let c = pitch_x(&r1);
                [c[0] + vc2, c[1], c[2]]
            },
        ];
        let p2 = pitch_x(&r2);
        let v2 = [
            add(&vc0, &heading_x(&d2)),
            {
                let c = bank_x(&d2);
                [c[0], c[1] + vc1, c[2]]
            },
            {
                let c = pitch_x(&rh);
                [c[0] + vc2 + p2[0] * k2, c[1], c[2] + p2[2] * k2]
            },
            [p2[0] * k3, zero, p2[2] * k3],
        ];

        // velocities and the accelerations at u' = 0
        let wb = [fd, pd * sf, pd * cf];
        let om1 = [wb[0], wb[1] - t1d, wb[2]];
        let om2 = [wb[0], wb[1] - th2d, wb[2]];
        let pfc = pd * fd * cf;
        let pfs = pd * fd * sf;
        let al1 = [t1d * wb[2], pfc, -pfs - t1d * fd];
        let al2 = [th2d * wb[2], pfc, -pfs - th2d * fd];
        // a_C = alpha_1 x R e_z + w_1 x (w_B x R e_z)
        let e = [wb[1] * rr, -wb[0] * rr, zero];
        let we = cross(&om1, &e);
        let ac = [al1[1] * rr + we[0], we[1] - al1[0] * rr, we[2]];
        let ww1 = dot(&om1, &om1);
        let ww2 = dot(&om2, &om2);
        let a1 = carried(&ac, &al1, &om1, ww1, &r1);
        let ah = carried(&ac, &al1, &om1, ww1, &rh);
        let a2 = carried(&ah, &al2, &om2, ww2, &r2);

        // gravity in B: Rx(-phi) Rz(-psi) g
        let ga = cp * g[0] + sp * g[1];
        let gb = cp * g[1] - sp * g[0];
        let gz = T::cst(g[2]);
        let gbk = [ga, cf * gb + sf * gz, cf * gz - sf * gb];
        // the disk centre's ground velocity: Rz(psi) Rx(phi) v_C
        let vx = (wb[1] - t1d) * rr;
        let vy = -fd * rr * cf;
        Kinematics {
            sf,
            cf,
            s1,
            c1,
            s2,
            c2,
            v1,
            v2,
            om1,
            om2,
            al1,
            al2,
            a1,
            a2,
            gbk,
            ground_velocity: [cp * vx - sp * vy, sp * vx + cp * vy],
        }
    }

    /// M q'' + h at coordinates `q`, rates `u` and the given accelerations
    /// `acc` = q'' (plain numbers), under ground-frame gravity `g`, without
    /// forming M: the accelerations' terms join the bodies' accelerations
    /// (inverse dynamics in Kane's form). Returns it and the disk centre's
    /// ground velocity (x, y). Its derivative at the solution of
    /// M q'' + h = 0 gives the accelerations' derivative,
    /// d q'' = -M^-1 d(M q'' + h) with q'' held: on dual numbers this costs
    /// h's pass and a few products, and M's factorisation stays plain.
    /// `trig`: [`Self::trig`] at q's values.
    #[inline(always)]
    pub fn residual<T: Real>(
        &self,
        q: &[T],
        u: &[T],
        acc: &[f64; 4],
        g: &C3,
        trig: &Trig,
    ) -> ([T; 4], [T; 2]) {
        let kin = self.kinematics(q, u, g, Some(trig));
        let (v1, v2) = (&kin.v1, &kin.v2);
        let (k2, k3) = (self.kappa[2], self.kappa[3]);
        let (m1, m2) = (self.root.mass, self.hinged.mass);
        let a1: V<T> =
            vec3!(|i| kin.a1[i] + v1[0][i] * acc[0] + v1[1][i] * acc[1] + v1[2][i] * acc[2]);
        let a2: V<T> = vec3!(|i| kin.a2[i]
            + v2[0][i] * acc[0]
            + v2[1][i] * acc[1]
            + v2[2][i] * acc[2]
            + v2[3][i] * acc[3]);
        let f1: V<T> = vec3!(|i| (a1[i] - kin.gbk[i]) * m1);
        let f2: V<T> = vec3!(|i| (a2[i] - kin.gbk[i]) * m2);
        let (i1, i2) = (&self.root.inertia, &self.hinged.inertia);
        let (sf, cf) = (kin.sf, kin.cf);
        let hn1 = rotation_torques(
            kin.s1,
            kin.c1,
            sf,
            cf,
            i1,
            &kin.om1,
            &kin.al1,
            [acc[0], acc[1], acc[2]],
        );
        let hn2 = rotation_torques(
            kin.s2,
            kin.c2,
            sf,
            cf,
            i2,
            &kin.om2,
            &kin.al2,
            [acc[0], acc[1], k2 * acc[2] + k3 * acc[3]],
        );
        let mut r = [T::cst(0.0); 4];
        self.assemble_h(&kin, &f1, &f2, &hn1, &hn2, q, u, &mut r);
        (r, kin.ground_velocity)
    }

    /// The springs' and dampers' generalized forces, added to `h`.
    #[inline(always)]
    fn add_springs<T: Real>(&self, q: &[T], u: &[T], h: &mut [T; 4]) {
        if self.steering_damping != 0.0 {
            h[0] = h[0] + u[0] * self.steering_damping;
        }
        if self.stiffness != 0.0 || self.damping != 0.0 {
            let mut s = T::cst(self.joint0);
            let mut sd = T::cst(0.0);
            for k in 0..4 {
                if self.joint[k] != 0.0 {
                    s = s + q[k] * self.joint[k];
                    sd = sd + u[k] * self.joint[k];
                }
            }
            let tau = s * self.stiffness + sd * self.damping;
            for k in 0..4 {
                if self.joint[k] != 0.0 {
                    h[k] = h[k] + tau * self.joint[k];
                }
            }
        }
    }

    /// h from the bodies' translational terms f_i = m_i (a_i - g) and their
    /// rotation terms hn_i (heading, bank, pitch), plus the springs.
    #[inline(always)]
    #[allow(clippy::too_many_arguments)]
    fn assemble_h<T: Real>(
        &self,
        kin: &Kinematics<T>,
        f1: &V<T>,
        f2: &V<T>,
        hn1: &[T; 3],
        hn2: &[T; 3],
        q: &[T],
        u: &[T],
        h: &mut [T; 4],
    ) {
        let (v1, v2) = (&kin.v1, &kin.v2);
        let (k2, k3) = (self.kappa[2], self.kappa[3]);
        for k in 0..3 {
            h[k] = dot(&v1[k], f1) + hn1[k];
        }
        h[0] = h[0] + dot(&v2[0], f2) + hn2[0];
        h[1] = h[1] + dot(&v2[1], f2) + hn2[1];
        h[2] = h[2] + dot(&v2[2], f2) + hn2[2] * k2;
        h[3] = dot(&v2[3], f2) + hn2[2] * k3;
        self.add_springs(q, u, h);
    }

    /// M (4 x 4, row-major) and h with M q'' + h = 0 at coordinates `q`,
    /// rates `u`, under ground-frame gravity `g`; returns the disk centre's
    /// ground velocity (x, y).
    #[inline(always)]
    pub fn equations<T: Real>(
        &self,
        q: &[T],
        u: &[T],
        g: &C3,
        m: &mut [T; 16],
        h: &mut [T; 4],
    ) -> [T; 2] {
        self.equations_with(q, u, g, None, m, h)
    }

    /// [`Self::equations`] with the sines and cosines `trig` of q's values
    /// ([`Self::trig`]) when known.
    #[inline(always)]
    pub fn equations_with<T: Real>(
        &self,
        q: &[T],
        u: &[T],
        g: &C3,
        trig: Option<&Trig>,
        m: &mut [T; 16],
        h: &mut [T; 4],
    ) -> [T; 2] {
        let kin = self.kinematics(q, u, g, trig);
        let Kinematics {
            sf,
            cf,
            s1,
            c1,
            s2,
            c2,
            ref v1,
            ref v2,
            ref om1,
            ref om2,
            ref al1,
            ref al2,
            ref a1,
            ref a2,
            ref gbk,
            ..
        } = kin;
        let (k2, k3) = (self.kappa[2], self.kappa[3]);
        let (m1, m2) = (self.root.mass, self.hinged.mass);
        let f1: V<T> = vec3!(|i| (a1[i] - gbk[i]) * m1);
        let f2: V<T> = vec3!(|i| (a2[i] - gbk[i]) * m2);

        // rotation, in the bodies' frames (a pitch turns about y, so -e_y is
        // the pitches' partial angular velocity there too)
        let (i1, i2) = (&self.root.inertia, &self.hinged.inertia);
        let (rot1, hn1) = rotation_rows(s1, c1, sf, cf, i1, om1, al1);
        let (rot2, hn2) = rotation_rows(s2, c2, sf, cf, i2, om2, al2);
        let kk = [k2, k3];
        self.assemble_h(&kin, &f1, &f2, &hn1, &hn2, q, u, h);

        // M: translation, then rotation
        for k in 0..4 {
            for l in k..4 {
                let mut mkl = dot(&v2[k], &v2[l]) * m2;
                if l < 3 {
                    mkl = mkl + dot(&v1[k], &v1[l]) * m1;
                }
                m[k * 4 + l] = mkl;
            }
        }
        // stance: (heading, bank, pitch) = speeds 0, 1, 2
        m[0] = m[0] + rot1[0] + rot2[0];
        m[1] = m[1] + rot1[1] + rot2[1];
        m[5] = m[5] + rot1[3] + rot2[3];
        m[2] = m[2] + rot1[2];
        m[6] = m[6] + rot1[4];
        m[10] = m[10] + rot1[5];
        // swing pitch = k2 q2 + k3 q3
        for (a, &ka) in kk.iter().enumerate() {
            if ka != 0.0 {
                let c = 2 + a;
                m[c] = m[c] + rot2[2] * ka;
                m[4 + c] = m[4 + c] + rot2[4] * ka;
                for (b, &kb) in kk.iter().enumerate().skip(a) {
                    if kb != 0.0 {
                        let r = 2 + b;
                        m[c * 4 + r] = m[c * 4 + r] + rot2[5] * (ka * kb);
                    }
                }
            }
        }
        for k in 0..4 {
            for l in 0..k {
                m[k * 4 + l] = m[l * 4 + k];
            }
        }

        kin.ground_velocity
    }
}
