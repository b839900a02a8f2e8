//! The general planar walker: two identical legs of linked rigid bodies
//! (one segment, or thigh and shank joined by a knee with a hyperextension
//! stop), a hip point mass, round feet, an optional hip spring and damper.
//!
//! Equations of motion come from one recursive Newton-Euler pass over the
//! chain stance shank -> stance thigh -> (hip) -> swing thigh -> swing shank,
//! with the rolling contact of the stance foot as the base joint and gravity
//! as an upward acceleration of the base. Impacts (kneestrike, heelstrike) are
//! solved in the general impulse form with Lagrange multipliers. Everything
//! is generic over the scalar, so exact Jacobians come from dual numbers.
//!
//! Coordinates are absolute angles from the slope normal (MODELS.md section 1).
//! Internal state: kneed `(q_st, q_th, q_sh, rates)` (the stance knee is locked;
//! the stance thigh is at q_st, the stance shank at q_st + knee_stop), straight
//! `(q_st, q_sw, rates)`. Section state: `(q_st, q_sw, rate_st, rate_sw)`.

// `!(x > 0.0)` is meant: it rejects NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::dual::{Dual, Real, solve, solve2, solve3};
use crate::error::{CoreError, non_negative, positive, slope as check_slope};
use crate::hybrid::{Direction, Guard, HybridModel, Transition};

/// Modes of a step.
pub const LOCKED_PRE: usize = 0;
pub const FREE: usize = 1;
pub const LOCKED: usize = 2;

/// Guard ids.
pub const HEELSTRIKE: usize = 0;
pub const FALL: usize = 1;
pub const KNEE_UNLOCK: usize = 2;
pub const KNEESTRIKE: usize = 3;
pub const EARLY_HEELSTRIKE: usize = 4;

const HEELSTRIKE_GUARD: Guard = Guard {
    id: HEELSTRIKE,
    direction: Direction::Falling,
    kind: "heelstrike",
};
const FALL_GUARD: Guard = Guard {
    id: FALL,
    direction: Direction::Falling,
    kind: "fall",
};

static GUARDS_PRE: [Guard; 3] = [
    HEELSTRIKE_GUARD,
    FALL_GUARD,
    Guard {
        id: KNEE_UNLOCK,
        direction: Direction::Falling,
        kind: "knee unlock",
    },
];
static GUARDS_FREE: [Guard; 3] = [
    Guard {
        id: KNEESTRIKE,
        direction: Direction::Rising,
        kind: "kneestrike",
    },
    Guard {
        id: EARLY_HEELSTRIKE,
        direction: Direction::Falling,
        kind: "heelstrike before kneestrike",
    },
    FALL_GUARD,
];
static GUARDS_LOCKED: [Guard; 2] = [HEELSTRIKE_GUARD, FALL_GUARD];

/// One rigid segment of a leg.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Segment {
    pub mass: f64,
    /// Radius of gyration about the centre of mass.
    pub gyration: f64,
    pub length: f64,
    /// Distance of the centre of mass from the proximal joint, along the segment.
    pub com: f64,
    /// Fore-aft offset of the centre of mass (along the forward normal).
    pub com_offset: f64,
}

impl Segment {
    fn validate(&self, name: &str) -> Result<(), CoreError> {
        non_negative(&format!("{name}.mass"), self.mass)?;
        non_negative(&format!("{name}.gyration"), self.gyration)?;
        positive(&format!("{name}.length"), self.length)?;
        crate::error::finite(&format!("{name}.com"), self.com)?;
        crate::error::finite(&format!("{name}.com_offset"), self.com_offset)?;
        Ok(())
    }
    fn inertia(&self) -> f64 {
        self.mass * self.gyration * self.gyration
    }
}

/// Parameters of a planar walker.
#[derive(Clone, Debug, PartialEq)]
pub struct PlanarParams {
    pub slope: f64,
    pub gravity: f64,
    pub hip_mass: f64,
    pub thigh: Segment,
    /// None: straight (one-segment) legs, `thigh` is the whole leg.
    pub shank: Option<Segment>,
    pub foot_radius: f64,
    pub foot_offset: f64,
    /// Relative angle shank - thigh at which the knee stop engages.
    pub knee_stop: f64,
    pub hip_stiffness: f64,
    pub hip_damping: f64,
    /// Hold both knees locked all step (kneed walkers only).
    pub lock_knees: bool,
}

impl PlanarParams {
    /// McGeer's (1990) nominal kneed walker (l = g = 1); the foot-centre offset
    /// is not printed in the paper (the Python preset documents the choice).
    pub fn mcgeer_kneed(foot_offset: f64) -> Self {
        PlanarParams {
            slope: 0.0456,
            gravity: 1.0,
            hip_mass: 0.6885,
            thigh: Segment {
                mass: 0.1,
                gyration: 0.135,
                length: 0.46,
                com: 0.2,
                com_offset: 0.0,
            },
            shank: Some(Segment {
                mass: 0.062,
                gyration: 0.186,
                length: 0.54,
                com: 0.24,
                com_offset: 0.01,
            }),
            foot_radius: 0.2,
            foot_offset,
            knee_stop: 0.0,
            hip_stiffness: 0.0,
            hip_damping: 0.0,
            lock_knees: false,
        }
    }
}

/// What a heelstrike did.
#[derive(Clone, Copy, Debug, Default)]
pub struct ImpactReport {
    /// Impulse on the new stance foot (along the slope, normal to it).
    pub impulse: [f64; 2],
    /// Impulsive torque at the old swing (new stance) knee holding it locked.
    pub stance_knee_impulse: f64,
    /// Impulsive torque at the old stance (new swing) knee holding it locked.
    pub swing_knee_impulse: f64,
    /// Normal velocity of the trailing foot's contact point just after (> 0: leaves).
    pub takeoff_speed: f64,
    pub kinetic_before: f64,
    pub kinetic_after: f64,
}

type V2<T> = (T, T);

#[inline(always)]
fn dvec<T: Real>(s: T, c: T) -> V2<T> {
    (s, -c)
}
#[inline(always)]
fn fvec<T: Real>(s: T, c: T) -> V2<T> {
    (c, s)
}
#[inline(always)]
fn add<T: Real>(a: V2<T>, b: V2<T>) -> V2<T> {
    (a.0 + b.0, a.1 + b.1)
}
#[inline(always)]
fn sub<T: Real>(a: V2<T>, b: V2<T>) -> V2<T> {
    (a.0 - b.0, a.1 - b.1)
}
#[inline(always)]
fn scalef<T: Real>(a: V2<T>, k: f64) -> V2<T> {
    (a.0 * k, a.1 * k)
}
#[inline(always)]
fn cross<T: Real>(a: V2<T>, b: V2<T>) -> T {
    a.0 * b.1 - a.1 * b.0
}
/// Point on a segment at (w, c) in its frame: c d + w f.
#[inline(always)]
fn local<T: Real>(sc: V2<T>, c: f64, w: f64) -> V2<T> {
    let d = dvec(sc.0, sc.1);
    let f = fvec(sc.0, sc.1);
    add(scalef(d, c), scalef(f, w))
}
/// d/da of `local`: c f - w d.
#[inline(always)]
fn local_da<T: Real>(sc: V2<T>, c: f64, w: f64) -> V2<T> {
    let d = dvec(sc.0, sc.1);
    let f = fvec(sc.0, sc.1);
    sub(scalef(f, c), scalef(d, w))
}
/// Acceleration of a point at r from a reference point with acceleration acc
/// on a body with angular velocity w and acceleration al.
#[inline(always)]
fn point_acc<T: Real>(acc: V2<T>, al: T, w: T, r: V2<T>) -> V2<T> {
    (
        acc.0 - al * r.1 - w * w * r.0,
        acc.1 + al * r.0 - w * w * r.1,
    )
}

/// A segment of the walker as the impact and momentum code sees it.
#[derive(Clone, Copy)]
struct Body {
    seg: Segment,
    /// Index of its angle among (stance thigh, stance shank, swing thigh, swing shank).
    angle: usize,
    /// Its angle's column among the extended coordinates' angles.
    col: usize,
    /// (angle, column) of the thigh it hangs from (shanks), or None (thighs hang from the hip).
    parent: Option<(usize, usize)>,
    swing: bool,
}

/// Results of one Newton-Euler pass.
struct Rnea<T> {
    /// Generalised forces on the absolute angles.
    q: [T; 3],
    /// Moment the stance shank must transmit to the stance thigh at the knee.
    stance_knee: T,
    /// Moment the swing thigh must transmit to the swing shank at the knee.
    swing_knee: T,
}

#[derive(Clone, Debug)]
pub struct PlanarWalker {
    pub p: PlanarParams,
    kneed: bool,
    /// Distance from the last segment's proximal joint to the foot centre.
    lf: f64,
    /// Angle of the hip-to-foot-centre line from the thigh axis.
    beta: f64,
    g_vec: V2<f64>,
    leg_length: f64,
}

impl PlanarWalker {
    pub fn new(p: PlanarParams) -> Result<Self, CoreError> {
        check_slope(p.slope)?;
        positive("gravity", p.gravity)?;
        non_negative("hip_mass", p.hip_mass)?;
        non_negative("foot_radius", p.foot_radius)?;
        crate::error::finite("foot_offset", p.foot_offset)?;
        crate::error::finite("knee_stop", p.knee_stop)?;
        non_negative("hip_stiffness", p.hip_stiffness)?;
        non_negative("hip_damping", p.hip_damping)?;
        if p.knee_stop.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(CoreError::invalid(
                "knee_stop",
                format!("must lie in (-pi/2, pi/2), got {}", p.knee_stop),
            ));
        }
        let kneed = p.shank.is_some();
        p.thigh.validate(if kneed { "thigh" } else { "leg" })?;
        if let Some(s) = &p.shank {
            s.validate("shank")?;
        }
        let last = p.shank.unwrap_or(p.thigh);
        let lf = last.length - p.foot_radius;
        if lf < -1e-12 * last.length {
            return Err(CoreError::invalid(
                "foot_radius",
                format!(
                    "{} is longer than the {} ({}) that carries the foot",
                    p.foot_radius,
                    if kneed { "shank" } else { "leg" },
                    last.length
                ),
            ));
        }
        let (leg_d, leg_f) = if kneed {
            let (s0s, s0c) = p.knee_stop.sin_cos();
            (
                p.thigh.length + lf * s0c - p.foot_offset * s0s,
                lf * s0s + p.foot_offset * s0c,
            )
        } else {
            (lf, p.foot_offset)
        };
        if leg_d <= 0.0 {
            return Err(CoreError::invalid(
                "foot_offset",
                "the foot centre must lie below the hip along the leg (the hip would be below the ground)",
            ));
        }
        // the hip must stand above the ground when the leg is along the normal
        let hip_height = p.foot_radius + (leg_d * leg_d + leg_f * leg_f).sqrt();
        if !(hip_height > 0.0) {
            return Err(CoreError::invalid(
                "foot_offset",
                "puts the hip below the ground",
            ));
        }
        let total = p.hip_mass + 2.0 * (p.thigh.mass + p.shank.map(|s| s.mass).unwrap_or(0.0));
        if !(total > 0.0) {
            return Err(CoreError::invalid("mass", "the walker has no mass"));
        }
        // the swing leg must have inertia about the hip, the swing shank about the knee
        let swing_inertia = |s: &Segment, offset: f64| {
            s.inertia() + s.mass * ((offset + s.com).powi(2) + s.com_offset.powi(2))
        };
        if !(swing_inertia(&p.thigh, 0.0)
            + p.shank
                .map(|s| swing_inertia(&s, p.thigh.length))
                .unwrap_or(0.0)
            > 0.0)
        {
            return Err(CoreError::invalid(
                "inertia",
                "the swing leg has no inertia about the hip (not positive)",
            ));
        }
        if let Some(s) = &p.shank
            && !p.lock_knees
            && !(swing_inertia(s, 0.0) > 0.0)
        {
            return Err(CoreError::invalid(
                "shank",
                "the shank has no inertia about the knee (not positive)",
            ));
        }
        let (gs, gc) = p.slope.sin_cos();
        let leg_length = p.thigh.length + p.shank.map(|s| s.length).unwrap_or(0.0);
        Ok(PlanarWalker {
            kneed,
            lf,
            beta: leg_f.atan2(leg_d),
            g_vec: (p.gravity * gs, -p.gravity * gc),
            leg_length,
            p,
        })
    }

    pub fn kneed(&self) -> bool {
        self.kneed
    }

    /// For each internal state entry, the section state entry it copies (the
    /// swing shank follows the locked swing thigh; kneed walkers add the stop).
    fn enter_map(&self) -> &'static [usize] {
        if self.kneed {
            &[0, 1, 1, 2, 3, 3]
        } else {
            &[0, 1, 2, 3]
        }
    }

    /// For each section state entry, the internal state entry it is.
    fn leave_map(&self) -> &'static [usize] {
        if self.kneed {
            &[0, 1, 3, 4]
        } else {
            &[0, 1, 2, 3]
        }
    }

    /// Number of angles of the internal state.
    fn ndof(&self) -> usize {
        if self.kneed { 3 } else { 2 }
    }

    pub fn total_mass(&self) -> f64 {
        self.p.hip_mass + 2.0 * (self.p.thigh.mass + self.p.shank.map(|s| s.mass).unwrap_or(0.0))
    }

    pub fn leg_length(&self) -> f64 {
        self.leg_length
    }

    /// Angle of the hip-to-foot-centre line from the (locked) leg's thigh axis.
    pub fn beta(&self) -> f64 {
        self.beta
    }

    /// Angles (stance thigh, stance shank, swing thigh, swing shank) from the
    /// internal state; for straight legs the "shank" angles equal the thigh's.
    fn angles<T: Real>(&self, x: &[T]) -> [T; 4] {
        if self.kneed {
            [x[0], x[0] + self.p.knee_stop, x[1], x[2]]
        } else {
            [x[0], x[0], x[1], x[1]]
        }
    }

    /// Foot centre relative to the hip for a leg at thigh angle / shank angle.
    fn foot_rel<T: Real>(&self, th: V2<T>, sh: V2<T>) -> V2<T> {
        if self.kneed {
            add(
                local(th, self.p.thigh.length, 0.0),
                local(sh, self.lf, self.p.foot_offset),
            )
        } else {
            local(th, self.lf, self.p.foot_offset)
        }
    }

    // ----- the Newton-Euler pass -----------------------------------------

    fn rnea<T: Real>(&self, q: &[T], qd: &[T], qdd: &[T], gravity: bool) -> Rnea<T> {
        let a = self.angles(q);
        self.rnea_sc(&a.map(|v| v.sin_cos()), qd, qdd, gravity)
    }

    /// The pass with the sines and cosines of the four segment angles given.
    fn rnea_sc<T: Real>(&self, sc: &[V2<T>; 4], qd: &[T], qdd: &[T], gravity: bool) -> Rnea<T> {
        let p = &self.p;
        let r = p.foot_radius;
        let zero = T::cst(0.0);
        let base = if gravity {
            (T::cst(-self.g_vec.0), T::cst(-self.g_vec.1))
        } else {
            (zero, zero)
        };
        let th = p.thigh;
        if self.kneed {
            let sh = p.shank.expect("kneed walker has a shank");
            let (w1, al1) = (qd[0], qdd[0]);
            let (w2, al2) = (qd[1], qdd[1]);
            let (w3, al3) = (qd[2], qdd[2]);
            // B0 stance shank, reference: foot centre C
            let acc_c = (base.0 - al1 * r, base.1);
            let r_k0 = scalef(local(sc[1], self.lf, p.foot_offset), -1.0);
            let r_c0 = add(r_k0, local(sc[1], sh.com, sh.com_offset));
            let acc_k = point_acc(acc_c, al1, w1, r_k0);
            let acc_c0 = point_acc(acc_c, al1, w1, r_c0);
            // B1 stance thigh, reference: stance knee K
            let r_h1 = scalef(local(sc[0], th.length, 0.0), -1.0);
            let r_c1 = add(r_h1, local(sc[0], th.com, th.com_offset));
            let acc_h = point_acc(acc_k, al1, w1, r_h1);
            let acc_c1 = point_acc(acc_k, al1, w1, r_c1);
            // B2 swing thigh, reference: hip H
            let r_k2 = local(sc[2], th.length, 0.0);
            let r_c2 = local(sc[2], th.com, th.com_offset);
            let acc_k2 = point_acc(acc_h, al2, w2, r_k2);
            let acc_c2 = point_acc(acc_h, al2, w2, r_c2);
            // B3 swing shank, reference: swing knee
            let r_c3 = local(sc[3], sh.com, sh.com_offset);
            let acc_c3 = point_acc(acc_k2, al3, w3, r_c3);
            // backward pass
            let f3 = scalef(acc_c3, sh.mass);
            let n3 = al3 * sh.inertia() + cross(r_c3, f3);
            let fi2 = scalef(acc_c2, th.mass);
            let f2 = add(fi2, f3);
            let n2 = al2 * th.inertia() + cross(r_c2, fi2) + n3 + cross(r_k2, f3);
            let fi1 = scalef(acc_c1, th.mass);
            let fh = scalef(acc_h, p.hip_mass);
            let f1 = add(add(fi1, fh), f2);
            let n1 = al1 * th.inertia() + cross(r_c1, fi1) + cross(r_h1, add(fh, f2)) + n2;
            let fi0 = scalef(acc_c0, sh.mass);
            let f0 = add(fi0, f1);
            let n0 = al1 * sh.inertia() + cross(r_c0, fi0) + cross(r_k0, f1) + n1;
            let roll = n0 - f0.0 * r;
            Rnea {
                q: [roll - n2, n2 - n3, n3],
                stance_knee: n1,
                swing_knee: n3,
            }
        } else {
            let (s1, c1) = sc[0];
            let (s2, c2) = sc[2];
            let (w1, al1) = (qd[0], qdd[0]);
            let (w2, al2) = (qd[1], qdd[1]);
            let acc_c = (base.0 - al1 * r, base.1);
            let r_h0 = scalef(local((s1, c1), self.lf, p.foot_offset), -1.0);
            let r_c0 = add(r_h0, local((s1, c1), th.com, th.com_offset));
            let acc_h = point_acc(acc_c, al1, w1, r_h0);
            let acc_c0 = point_acc(acc_c, al1, w1, r_c0);
            let r_c1 = local((s2, c2), th.com, th.com_offset);
            let acc_c1 = point_acc(acc_h, al2, w2, r_c1);
            let f1 = scalef(acc_c1, th.mass);
            let n1 = al2 * th.inertia() + cross(r_c1, f1);
            let fi0 = scalef(acc_c0, th.mass);
            let fh = scalef(acc_h, p.hip_mass);
            let f0 = add(add(fi0, fh), f1);
            let n0 = al1 * th.inertia() + cross(r_c0, fi0) + cross(r_h0, add(fh, f1)) + n1;
            let roll = n0 - f0.0 * r;
            Rnea {
                q: [roll - n1, n1, zero],
                stance_knee: zero,
                swing_knee: zero,
            }
        }
    }

    /// Mass matrix (k x k, k = ndof) and bias h (gravity, velocity products,
    /// minus the hip spring and damper), so that M q'' + h = 0.
    fn mass_and_bias<T: Real>(&self, q: &[T], qd: &[T], m: &mut [T; 9], h: &mut [T; 3]) {
        let k = self.ndof();
        let zero = T::cst(0.0);
        let zeros = [zero; 3];
        let sc = self.angles(q).map(|v| v.sin_cos());
        let b = self.rnea_sc(&sc, qd, &zeros[..k], true);
        h[..k].copy_from_slice(&b.q[..k]);
        // hip spring and damper: internal torque on the hip's relative angle
        if self.p.hip_stiffness != 0.0 || self.p.hip_damping != 0.0 {
            let tau =
                -((q[1] - q[0]) * self.p.hip_stiffness) - (qd[1] - qd[0]) * self.p.hip_damping;
            h[0] = h[0] + tau;
            h[1] = h[1] - tau;
        }
        for j in 0..k {
            let mut e = [zero; 3];
            e[j] = T::cst(1.0);
            let c = self.rnea_sc(&sc, &zeros[..k], &e[..k], false);
            for i in 0..k {
                m[i * k + j] = c.q[i];
            }
        }
    }

    /// Accelerations in `mode`; returns false if the mass matrix is singular.
    fn accelerations<T: Real>(&self, mode: usize, x: &[T], qdd: &mut [T; 3]) -> bool {
        let k = self.ndof();
        let (q, qd) = x.split_at(k);
        let mut m = [T::cst(0.0); 9];
        let mut h = [T::cst(0.0); 3];
        self.mass_and_bias(q, qd, &mut m, &mut h);
        if k == 3 && mode != FREE {
            // knee locked: q3 = q2 + stop, reduce with T = [[1,0],[0,1],[0,1]]
            let mr = [m[0], m[1] + m[2], m[3] + m[6], m[4] + m[5] + m[7] + m[8]];
            let mut br = [-h[0], -(h[1] + h[2])];
            if !solve2(&mr, &mut br) {
                return false;
            }
            qdd[0] = br[0];
            qdd[1] = br[1];
            qdd[2] = br[1];
            true
        } else {
            let mut b = [-h[0], -h[1], -h[2]];
            let ok = if k == 3 {
                solve3(&m, &mut b)
            } else {
                let mut b2 = [b[0], b[1]];
                let r = solve2(&[m[0], m[1], m[2], m[3]], &mut b2);
                b[..2].copy_from_slice(&b2);
                r
            };
            if !ok {
                return false;
            }
            qdd[..k].copy_from_slice(&b[..k]);
            true
        }
    }

    fn rhs_generic<T: Real>(&self, mode: usize, x: &[T], dx: &mut [T]) {
        let k = self.ndof();
        let mut qdd = [T::cst(f64::NAN); 3];
        if !self.accelerations(mode, x, &mut qdd) {
            qdd = [T::cst(f64::NAN); 3];
        }
        dx[..k].copy_from_slice(&x[k..2 * k]);
        dx[k..2 * k].copy_from_slice(&qdd[..k]);
    }

    /// (stance knee locking torque, swing knee stop torque) in `mode`:
    /// positive means the stop pushes (holds); negative, it would have to pull.
    pub fn knee_torques<T: Real>(&self, mode: usize, x: &[T]) -> (T, T) {
        if !self.kneed {
            return (T::cst(0.0), T::cst(0.0));
        }
        let k = 3;
        let mut qdd = [T::cst(0.0); 3];
        self.accelerations(mode, x, &mut qdd);
        let r = self.rnea(&x[..k], &x[k..], &qdd, true);
        // the hip spring acts across the hip only; knee moments are unaffected
        (r.stance_knee, -r.swing_knee)
    }

    // ----- geometry ------------------------------------------------------

    /// Hip, stance foot centre, swing foot centre (slope frame, stance foot centre
    /// taken at x = -R * (stance shank angle), y = R).
    pub fn points<T: Real>(&self, x: &[T]) -> (V2<T>, V2<T>, V2<T>) {
        let a = self.angles(x);
        let sc: [V2<T>; 4] = a.map(|v| v.sin_cos());
        let r = self.p.foot_radius;
        let c1 = (a[1] * (-r), T::cst(r));
        let h = sub(c1, self.foot_rel(sc[0], sc[1]));
        let c2 = add(h, self.foot_rel(sc[2], sc[3]));
        (h, c1, c2)
    }

    /// Height of the swing foot's lowest point above the slope.
    fn swing_height<T: Real>(&self, x: &[T]) -> T {
        let a = self.angles(x);
        let sc: [V2<T>; 4] = a.map(|v| v.sin_cos());
        let st = self.foot_rel(sc[0], sc[1]);
        let sw = self.foot_rel(sc[2], sc[3]);
        sw.1 - st.1
    }

    fn hip_height<T: Real>(&self, x: &[T]) -> T {
        let a = self.angles(x);
        let sc: [V2<T>; 4] = a.map(|v| v.sin_cos());
        T::cst(self.p.foot_radius) - self.foot_rel(sc[0], sc[1]).1
    }

    fn guard_generic<T: Real>(&self, mode: usize, id: usize, x: &[T]) -> T {
        match id {
            HEELSTRIKE | EARLY_HEELSTRIKE => self.swing_height(x),
            FALL => self.hip_height(x),
            KNEE_UNLOCK => self.knee_torques(mode, x).1,
            _ => x[2] - x[1] - self.p.knee_stop, // KNEESTRIKE
        }
    }

    // ----- impacts -------------------------------------------------------

    /// Segment centres of mass, inertias and angle columns for the extended
    /// coordinates (x_H, y_H, angles...). Returns per body: (mass, inertia,
    /// angle column, com relative to H, d com / d angle for each angle).
    fn ext_dim(&self) -> usize {
        2 + if self.kneed { 4 } else { 2 }
    }

    /// The segments: four for kneed legs, two for straight ones.
    fn bodies(&self) -> Vec<Body> {
        let th = self.p.thigh;
        match self.p.shank {
            Some(sh) => vec![
                Body {
                    seg: th,
                    angle: 0,
                    col: 0,
                    parent: None,
                    swing: false,
                },
                Body {
                    seg: sh,
                    angle: 1,
                    col: 1,
                    parent: Some((0, 0)),
                    swing: false,
                },
                Body {
                    seg: th,
                    angle: 2,
                    col: 2,
                    parent: None,
                    swing: true,
                },
                Body {
                    seg: sh,
                    angle: 3,
                    col: 3,
                    parent: Some((2, 2)),
                    swing: true,
                },
            ],
            None => vec![
                Body {
                    seg: th,
                    angle: 0,
                    col: 0,
                    parent: None,
                    swing: false,
                },
                Body {
                    seg: th,
                    angle: 2,
                    col: 1,
                    parent: None,
                    swing: true,
                },
            ],
        }
    }

    /// Extended mass matrix (ne x ne) at angles a, row-major.
    fn ext_mass<T: Real>(&self, a: &[T; 4], me: &mut [T]) {
        let ne = self.ext_dim();
        for v in me.iter_mut() {
            *v = T::cst(0.0);
        }
        let sc: [V2<T>; 4] = a.map(|v| v.sin_cos());
        let th = self.p.thigh;
        let mut jc = [(T::cst(0.0), T::cst(0.0)); 6];
        for b in self.bodies() {
            let seg = b.seg;
            for v in jc.iter_mut() {
                *v = (T::cst(0.0), T::cst(0.0));
            }
            jc[0] = (T::cst(1.0), T::cst(0.0));
            jc[1] = (T::cst(0.0), T::cst(1.0));
            jc[2 + b.col] = local_da(sc[b.angle], seg.com, seg.com_offset);
            if let Some((pa, pc)) = b.parent {
                jc[2 + pc] = local_da(sc[pa], th.length, 0.0);
            }
            for i in 0..ne {
                for j in 0..ne {
                    me[i * ne + j] =
                        me[i * ne + j] + (jc[i].0 * jc[j].0 + jc[i].1 * jc[j].1) * seg.mass;
                }
            }
            let ii = 2 + b.col;
            me[ii * ne + ii] = me[ii * ne + ii] + T::cst(seg.inertia());
        }
        me[0] = me[0] + T::cst(self.p.hip_mass);
        me[ne + 1] = me[ne + 1] + T::cst(self.p.hip_mass);
    }

    /// Centre of mass of a body relative to the hip, and its velocity
    /// relative to the hip for extended angle rates `rates`.
    fn body_com(&self, b: &Body, sc: &[V2<f64>; 4], rates: &[f64]) -> (V2<f64>, V2<f64>) {
        let (seg, th) = (b.seg, self.p.thigh);
        let mut r = local(sc[b.angle], seg.com, seg.com_offset);
        let mut vel = scalef(local_da(sc[b.angle], seg.com, seg.com_offset), rates[b.col]);
        if let Some((pa, pc)) = b.parent {
            r = add(r, local(sc[pa], th.length, 0.0));
            vel = add(vel, scalef(local_da(sc[pa], th.length, 0.0), rates[pc]));
        }
        (r, vel)
    }

    /// d(foot centre - hip)/d(angle) columns for one leg: (thigh col, shank col).
    fn foot_rel_da<T: Real>(&self, th: V2<T>, sh: V2<T>) -> (V2<T>, V2<T>) {
        if self.kneed {
            (
                local_da(th, self.p.thigh.length, 0.0),
                local_da(sh, self.lf, self.p.foot_offset),
            )
        } else {
            (
                local_da(th, self.lf, self.p.foot_offset),
                (T::cst(0.0), T::cst(0.0)),
            )
        }
    }

    /// Extended velocities (x_H', y_H', angle rates) from the internal state,
    /// with the stance foot rolling.
    fn ext_velocity<T: Real>(&self, x: &[T]) -> Vec<T> {
        let k = self.ndof();
        let a = self.angles(x);
        let sc: [V2<T>; 4] = a.map(|v| v.sin_cos());
        let rates: [T; 4] = if self.kneed {
            [x[k], x[k], x[k + 1], x[k + 2]]
        } else {
            [x[k], x[k], x[k + 1], x[k + 1]]
        };
        let (dt, ds) = self.foot_rel_da(sc[0], sc[1]);
        let r = self.p.foot_radius;
        // H = C1 - rel, C1' = (-R a_sh', 0)
        let hx = rates[1] * (-r) - dt.0 * rates[0] - ds.0 * rates[1];
        let hy = -(dt.1 * rates[0]) - ds.1 * rates[1];
        if self.kneed {
            vec![hx, hy, rates[0], rates[1], rates[2], rates[3]]
        } else {
            vec![hx, hy, rates[0], rates[2]]
        }
    }

    fn kinetic_generic<T: Real>(&self, x: &[T]) -> T {
        let ne = self.ext_dim();
        let a = self.angles(x);
        let mut me = vec![T::cst(0.0); ne * ne];
        self.ext_mass(&a, &mut me);
        let v = self.ext_velocity(x);
        let mut ke = T::cst(0.0);
        for i in 0..ne {
            for j in 0..ne {
                ke = ke + v[i] * me[i * ne + j] * v[j];
            }
        }
        ke * 0.5
    }

    /// Velocity Jacobian (2 x ne) of the material point of a foot at its contact
    /// (lowest point), for the leg whose angle columns are (ct, cs).
    fn contact_jacobian<T: Real>(&self, a: &[T; 4], swing: bool, jac: &mut [T]) {
        let ne = self.ext_dim();
        let sc: [V2<T>; 4] = a.map(|v| v.sin_cos());
        let (it, is) = if swing { (2, 3) } else { (0, 1) };
        let (dt, ds) = self.foot_rel_da(sc[it], sc[is]);
        for v in jac.iter_mut() {
            *v = T::cst(0.0);
        }
        jac[0] = T::cst(1.0);
        jac[ne + 1] = T::cst(1.0);
        let r = self.p.foot_radius;
        if self.kneed {
            let (ct, cs) = (2 + it, 2 + is);
            jac[ct] = dt.0;
            jac[ne + ct] = dt.1;
            jac[cs] = ds.0 + r;
            jac[ne + cs] = ds.1;
        } else {
            let ct = 2 + if swing { 1 } else { 0 };
            jac[ct] = dt.0 + r;
            jac[ne + ct] = dt.1;
        }
    }

    /// Heelstrike: plastic impact at the swing foot, no slip, the trailing
    /// foot leaves, both knees held locked through the impact; legs swap.
    fn heelstrike_generic<T: Real>(&self, x: &[T], out: &mut [T]) -> ImpactReport {
        let ne = self.ext_dim();
        let a = self.angles(x);
        let mut me = vec![T::cst(0.0); ne * ne];
        self.ext_mass(&a, &mut me);
        let v = self.ext_velocity(x);
        let nc = if self.kneed { 4 } else { 2 };
        let mut g = vec![T::cst(0.0); nc * ne];
        self.contact_jacobian(&a, true, &mut g[..2 * ne]);
        if self.kneed {
            // old stance knee (shank - thigh) and old swing knee locked
            g[2 * ne + 2] = T::cst(-1.0);
            g[2 * ne + 3] = T::cst(1.0);
            g[3 * ne + 4] = T::cst(-1.0);
            g[3 * ne + 5] = T::cst(1.0);
        }
        let n = ne + nc;
        let mut kkt = vec![T::cst(0.0); n * n];
        let mut rhs = vec![T::cst(0.0); n];
        for i in 0..ne {
            for j in 0..ne {
                kkt[i * n + j] = me[i * ne + j];
                rhs[i] = rhs[i] + me[i * ne + j] * v[j];
            }
        }
        for c in 0..nc {
            for j in 0..ne {
                kkt[j * n + ne + c] = -g[c * ne + j];
                kkt[(ne + c) * n + j] = g[c * ne + j];
            }
        }
        let ok = solve(&mut kkt, &mut rhs, n, 1);
        if !ok {
            for o in out.iter_mut() {
                *o = T::cst(f64::NAN);
            }
            return ImpactReport::default();
        }
        let vp = &rhs[..ne];
        // old stance contact point velocity after the impact
        let mut j1 = vec![T::cst(0.0); 2 * ne];
        self.contact_jacobian(&a, false, &mut j1);
        let mut takeoff = T::cst(0.0);
        for j in 0..ne {
            takeoff = takeoff + j1[ne + j] * vp[j];
        }
        let k = self.ndof();
        if self.kneed {
            out[0] = a[2];
            out[1] = a[0];
            out[2] = a[1];
            out[k] = vp[4];
            out[k + 1] = vp[2];
            out[k + 2] = vp[3];
        } else {
            out[0] = a[2];
            out[1] = a[0];
            out[k] = vp[3];
            out[k + 1] = vp[2];
        }
        let mut ke_after = T::cst(0.0);
        for i in 0..ne {
            for j in 0..ne {
                ke_after = ke_after + vp[i] * me[i * ne + j] * vp[j];
            }
        }
        let mu = &rhs[ne..];
        ImpactReport {
            impulse: [mu[0].value(), mu[1].value()],
            stance_knee_impulse: if self.kneed { -mu[3].value() } else { 0.0 },
            swing_knee_impulse: if self.kneed { -mu[2].value() } else { 0.0 },
            takeoff_speed: takeoff.value(),
            kinetic_before: self.kinetic_generic(x).value(),
            kinetic_after: (ke_after * 0.5).value(),
        }
    }

    /// Kneestrike: plastic lock of the swing knee at its stop (ideal rolling
    /// contact, so the knee impulse is the only one in the generalised coordinates).
    fn kneestrike_generic<T: Real>(&self, x: &[T], out: &mut [T]) {
        let k = 3;
        let (q, qd) = x.split_at(k);
        let zero = T::cst(0.0);
        let mut m = [zero; 9];
        let zeros = [zero; 3];
        for j in 0..k {
            let mut e = [zero; 3];
            e[j] = T::cst(1.0);
            let c = self.rnea(q, &zeros, &e, false);
            for i in 0..k {
                m[i * k + j] = c.q[i];
            }
        }
        // [M -A^T; A 0] [qd+; lambda] = [M qd-; 0], A = (0, -1, 1)
        let a = [0.0, -1.0, 1.0];
        let mut kkt = [zero; 16];
        let mut rhs = [zero; 4];
        for i in 0..k {
            for j in 0..k {
                kkt[i * 4 + j] = m[i * k + j];
                rhs[i] = rhs[i] + m[i * k + j] * qd[j];
            }
            kkt[i * 4 + 3] = T::cst(-a[i]);
            kkt[12 + i] = T::cst(a[i]);
        }
        out[..k].copy_from_slice(q);
        if solve(&mut kkt, &mut rhs, 4, 1) {
            out[k..2 * k].copy_from_slice(&rhs[..3]);
            out[2 * k - 1] = rhs[1]; // exactly locked
        } else {
            for o in out[k..].iter_mut() {
                *o = T::cst(f64::NAN);
            }
        }
    }

    /// Details of the heelstrike from pre-impact state `x` (internal coordinates).
    pub fn heelstrike_report(&self, x: &[f64]) -> ImpactReport {
        let mut out = vec![0.0; x.len()];
        self.heelstrike_generic(x, &mut out)
    }

    /// Angular momentum about point `about` (slope frame, same origin as
    /// [`points`]) and about the hip, of the whole walker and of the swing leg
    /// about the hip: (whole about `about`, swing leg about hip, stance leg about hip).
    pub fn angular_momenta(&self, x: &[f64], about: (f64, f64)) -> (f64, f64, f64) {
        let a = self.angles(x);
        let v = self.ext_velocity(x);
        let (h, _, _) = self.points(x);
        let sc: [V2<f64>; 4] = a.map(|v| v.sin_cos());
        let hv = (v[0], v[1]);
        let mut whole = self.p.hip_mass * cross(sub(h, about), hv);
        let mut swing = 0.0;
        let mut stance = 0.0;
        for b in self.bodies() {
            let (r, vel) = self.body_com(&b, &sc, &v[2..]);
            let vabs = add(hv, vel);
            let spin = b.seg.inertia() * v[2 + b.col];
            whole += b.seg.mass * cross(sub(add(h, r), about), vabs) + spin;
            let about_hip = b.seg.mass * cross(r, vabs) + spin;
            if b.swing {
                swing += about_hip;
            } else {
                stance += about_hip;
            }
        }
        (whole, swing, stance)
    }

    /// The swing foot's contact point (lowest point of its arc).
    pub fn swing_contact(&self, x: &[f64]) -> (f64, f64) {
        let (_, _, c2) = self.points(x);
        (c2.0, c2.1 - self.p.foot_radius)
    }

    /// The stance foot's contact point.
    pub fn stance_contact(&self, x: &[f64]) -> (f64, f64) {
        let (_, c1, _) = self.points(x);
        (c1.0, 0.0)
    }

    /// Jacobian of `f` at `x` (n = N entries) by one pass on dual numbers;
    /// no heap allocation.
    fn jacobian_of<const N: usize>(
        &self,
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

    fn gradient_of<const N: usize>(
        &self,
        x: &[f64],
        grad: &mut [f64],
        f: impl Fn(&[Dual<N>]) -> Dual<N>,
    ) {
        let mut xd = [Dual::<N>::constant(0.0); N];
        for (i, d) in xd.iter_mut().enumerate() {
            *d = Dual::variable(x[i], i);
        }
        grad[..N].copy_from_slice(&f(&xd).d);
    }
}

impl HybridModel for PlanarWalker {
    fn dim(&self) -> usize {
        2 * self.ndof()
    }
    fn state_dim(&self) -> usize {
        4
    }
    fn section_dim(&self) -> usize {
        3
    }
    fn enter(&self, x: &[f64], out: &mut [f64]) {
        for (o, &j) in out.iter_mut().zip(self.enter_map()) {
            *o = x[j];
        }
        if self.kneed {
            out[2] += self.p.knee_stop;
        }
    }
    fn enter_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        for (i, &j) in self.enter_map().iter().enumerate() {
            jac[i * 4 + j] = 1.0;
        }
    }
    fn leave(&self, x: &[f64], out: &mut [f64]) {
        for (o, &j) in out.iter_mut().zip(self.leave_map()) {
            *o = x[j];
        }
    }
    fn leave_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        let n = self.dim();
        for (i, &j) in self.leave_map().iter().enumerate() {
            jac[i * n + j] = 1.0;
        }
    }
    fn initial_mode(&self, x: &[f64]) -> usize {
        if !self.kneed || self.p.lock_knees {
            return LOCKED;
        }
        // the swing knee stays at its stop only while the stop has to push
        if self.knee_torques(LOCKED_PRE, x).1 > 0.0 {
            LOCKED_PRE
        } else {
            FREE
        }
    }
    fn rhs(&self, mode: usize, x: &[f64], dx: &mut [f64]) {
        self.rhs_generic(mode, x, dx);
    }
    fn rhs_jacobian(&self, mode: usize, x: &[f64], jac: &mut [f64]) {
        if self.kneed {
            self.jacobian_of::<6>(x, jac, |xd, o| self.rhs_generic(mode, xd, o));
        } else {
            self.jacobian_of::<4>(x, jac, |xd, o| self.rhs_generic(mode, xd, o));
        }
    }
    fn guards(&self, mode: usize) -> &'static [Guard] {
        match mode {
            LOCKED_PRE => &GUARDS_PRE,
            FREE => &GUARDS_FREE,
            _ => &GUARDS_LOCKED,
        }
    }
    fn guard(&self, mode: usize, id: usize, x: &[f64]) -> f64 {
        self.guard_generic(mode, id, x)
    }
    fn guard_gradient(&self, mode: usize, id: usize, x: &[f64], grad: &mut [f64]) {
        if self.kneed {
            self.gradient_of::<6>(x, grad, |xd| self.guard_generic(mode, id, xd));
        } else {
            self.gradient_of::<4>(x, grad, |xd| self.guard_generic(mode, id, xd));
        }
    }
    fn guard_accepts(&self, _mode: usize, id: usize, x: &[f64]) -> bool {
        match id {
            // past mid-stance: the stance hip-to-foot-centre line behind the
            // normal and the swing one ahead; crossings near mid-stance are scuffing
            HEELSTRIKE => x[0] + self.beta < 0.0 && x[1] + self.beta > 0.0,
            EARLY_HEELSTRIKE => {
                let (_, c1, c2) = self.points(x);
                x[0] + self.beta < 0.0 && c2.0 > c1.0
            }
            _ => true,
        }
    }
    fn transition(&self, _mode: usize, id: usize) -> Transition {
        match id {
            HEELSTRIKE => Transition::EndStride,
            KNEE_UNLOCK => Transition::Continue { mode: FREE },
            KNEESTRIKE => Transition::Continue { mode: LOCKED },
            EARLY_HEELSTRIKE => {
                Transition::Fall("heelstrike before kneestrike (the knee never locked)")
            }
            _ => Transition::Fall("hip reached the ground"),
        }
    }
    fn reset(&self, _mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        match id {
            HEELSTRIKE => {
                self.heelstrike_generic(x, out);
            }
            KNEESTRIKE => self.kneestrike_generic(x, out),
            _ => out.copy_from_slice(x),
        }
    }
    fn reset_jacobian(&self, _mode: usize, id: usize, x: &[f64], jac: &mut [f64]) {
        let n = x.len();
        match id {
            HEELSTRIKE => {
                if self.kneed {
                    self.jacobian_of::<6>(x, jac, |xd, o| {
                        self.heelstrike_generic(xd, o);
                    });
                } else {
                    self.jacobian_of::<4>(x, jac, |xd, o| {
                        self.heelstrike_generic(xd, o);
                    });
                }
            }
            KNEESTRIKE => self.jacobian_of::<6>(x, jac, |xd, o| self.kneestrike_generic(xd, o)),
            _ => {
                jac.fill(0.0);
                for i in 0..n {
                    jac[i * n + i] = 1.0;
                }
            }
        }
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x[0] = z[0];
        x[1] = -z[0] - 2.0 * self.beta;
        x[2] = z[1];
        x[3] = z[2];
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z[0] = x[0];
        z[1] = x[2];
        z[2] = x[3];
    }
    fn lift_jacobian(&self, _z: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        jac[0] = 1.0;
        jac[3] = -1.0;
        jac[6 + 1] = 1.0;
        jac[9 + 2] = 1.0;
    }
    fn project_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        jac[0] = 1.0;
        jac[4 + 2] = 1.0;
        jac[8 + 3] = 1.0;
    }
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        // potential: -m g . r over the bodies and the hip, r absolute
        let sc: [V2<f64>; 4] = self.angles(x).map(|v| v.sin_cos());
        let (h, _, _) = self.points(x);
        let g = self.g_vec;
        let rates = [0.0; 4];
        let mut pe = -self.p.hip_mass * (g.0 * h.0 + g.1 * h.1);
        for b in self.bodies() {
            let r = add(h, self.body_com(&b, &sc, &rates).0);
            pe -= b.seg.mass * (g.0 * r.0 + g.1 * r.1);
        }
        let spring = 0.5 * self.p.hip_stiffness * (x[1] - x[0]).powi(2);
        self.kinetic_generic(x) + pe + spring
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        self.kinetic_generic(x)
    }
    fn default_t_max(&self) -> f64 {
        12.0 * (self.leg_length / self.p.gravity).sqrt() * std::f64::consts::PI
    }
}
