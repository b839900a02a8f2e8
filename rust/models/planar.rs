//! The general planar walker: two identical legs of linked rigid bodies
//! (one segment, or thigh and shank joined by a knee with a hyperextension
//! stop), a hip point mass, round feet, an optional hip spring and damper.
//!
//! The walker is a [`Tree`] of the multibody core, filled once in
//! [`PlanarWalker::new`]: the stance shank (or straight stance leg) is the
//! root on a rolling arc, then stance thigh, swing thigh and swing shank hang
//! from it by planar joints; the hip mass is lumped into the stance thigh.
//! Equations of motion, knee torques, energies, momenta and both impacts
//! (kneestrike in the rolling coordinates, heelstrike in extended
//! coordinates) come from the core's recursive algorithms on that tree.
//! Everything is generic over the scalar, so exact Jacobians come from dual
//! numbers.
//!
//! Coordinates are absolute angles from the slope normal (docs/conventions.md).
//! Internal state: kneed `(q_st, q_th, q_sh, rates)` (the stance knee is locked;
//! the stance thigh is at q_st, the stance shank at q_st + knee_stop), straight
//! `(q_st, q_sw, rates)`. Section state: `(q_st, q_sw, rate_st, rate_sw)`.

// `!(x > 0.0)` is meant: it rejects NaN as well.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

use crate::dual::{self, Real, solve2, solve3, tangent};
use crate::error::{CoreError, non_negative, positive, slope as check_slope};
use crate::hybrid::{Direction, Guard, HybridModel, Transition};
use crate::multibody::closed_form::PlanarClosedForm;
use crate::multibody::dynamics::{Pose, chain_point, equations_of_motion, spring_energy};
use crate::multibody::impact::{contact_rows, extended_mass, free_tree, quadratic, solve_impact};
use crate::multibody::tree::{BaseKind, Body, CoordinateMap, Joint, Tree};
use crate::multibody::{C3, Plane};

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
    /// Heelstrike of a kneed walker: false holds both knees at their stops
    /// through the impact; true is the thesis's rule (its fig. 2.12): the
    /// new swing knee is free during the impact unless its stop has to push,
    /// so the new swing shank's angular momentum about the knee is
    /// conserved and the next step can start with that knee already
    /// flexing. The section state then carries the swing shank's rate.
    pub release_swing_knee: bool,
}

impl PlanarParams {
    /// Check the parameters (an error names the one at fault) and return
    /// the leg's shape: (the foot centre's distance down the last segment
    /// from its proximal joint, beta: the angle of the hip-to-foot-centre
    /// line from the thigh axis with the knee at its stop, the leg length).
    pub fn validate(&self) -> Result<(f64, f64, f64), CoreError> {
        check_slope(self.slope)?;
        positive("gravity", self.gravity)?;
        non_negative("hip_mass", self.hip_mass)?;
        non_negative("foot_radius", self.foot_radius)?;
        crate::error::finite("foot_offset", self.foot_offset)?;
        crate::error::finite("knee_stop", self.knee_stop)?;
        non_negative("hip_stiffness", self.hip_stiffness)?;
        non_negative("hip_damping", self.hip_damping)?;
        if self.knee_stop.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(CoreError::invalid(
                "knee_stop",
                format!("must lie in (-pi/2, pi/2), got {}", self.knee_stop),
            ));
        }
        let kneed = self.shank.is_some();
        self.thigh.validate(if kneed { "thigh" } else { "leg" })?;
        if let Some(s) = &self.shank {
            s.validate("shank")?;
        }
        let last = self.shank.unwrap_or(self.thigh);
        let lf = last.length - self.foot_radius;
        if lf < -1e-12 * last.length {
            return Err(CoreError::invalid(
                "foot_radius",
                format!(
                    "{} is longer than the {} ({}) that carries the foot",
                    self.foot_radius,
                    if kneed { "shank" } else { "leg" },
                    last.length
                ),
            ));
        }
        let (leg_d, leg_f) = if kneed {
            let (s0s, s0c) = self.knee_stop.sin_cos();
            (
                self.thigh.length + lf * s0c - self.foot_offset * s0s,
                lf * s0s + self.foot_offset * s0c,
            )
        } else {
            (lf, self.foot_offset)
        };
        if leg_d <= 0.0 {
            return Err(CoreError::invalid(
                "foot_offset",
                "the foot centre must lie below the hip along the leg (the hip would be below the ground)",
            ));
        }
        // the hip must stand above the ground when the leg is along the normal
        let hip_height = self.foot_radius + (leg_d * leg_d + leg_f * leg_f).sqrt();
        if !(hip_height > 0.0) {
            return Err(CoreError::invalid(
                "foot_offset",
                "puts the hip below the ground",
            ));
        }
        let total =
            self.hip_mass + 2.0 * (self.thigh.mass + self.shank.map(|s| s.mass).unwrap_or(0.0));
        if !(total > 0.0) {
            return Err(CoreError::invalid("mass", "the walker has no mass"));
        }
        // the swing leg must have inertia about the hip, the swing shank about the knee
        let swing_inertia = |s: &Segment, offset: f64| {
            s.inertia() + s.mass * ((offset + s.com).powi(2) + s.com_offset.powi(2))
        };
        if !(swing_inertia(&self.thigh, 0.0)
            + self
                .shank
                .map(|s| swing_inertia(&s, self.thigh.length))
                .unwrap_or(0.0)
            > 0.0)
        {
            return Err(CoreError::invalid(
                "inertia",
                "the swing leg has no inertia about the hip (not positive)",
            ));
        }
        if let Some(s) = &self.shank
            && !self.lock_knees
            && !(swing_inertia(s, 0.0) > 0.0)
        {
            return Err(CoreError::invalid(
                "shank",
                "the shank has no inertia about the knee (not positive)",
            ));
        }
        let leg_length = self.thigh.length + self.shank.map(|s| s.length).unwrap_or(0.0);
        Ok((lf, leg_f.atan2(leg_d), leg_length))
    }

    /// Goswami, Thuilot & Espiau's (1998) compass gait walker (SI units): legs
    /// of mass 5 with the centre of mass 0.5 from the hip and no inertia
    /// about it, hip mass 10, leg length 1, point feet, on slope `slope`.
    pub fn compass_goswami(slope: f64) -> Self {
        PlanarParams {
            slope,
            gravity: 9.81,
            hip_mass: 10.0,
            thigh: Segment {
                mass: 5.0,
                gyration: 0.0,
                length: 1.0,
                com: 0.5,
                com_offset: 0.0,
            },
            shank: None,
            foot_radius: 0.0,
            foot_offset: 0.0,
            knee_stop: 0.0,
            hip_stiffness: 0.0,
            hip_damping: 0.0,
            lock_knees: false,
            release_swing_knee: false,
        }
    }

    /// Garcia's physical kneed walker as `Walker2D.garcia_physical()` builds
    /// it (the "lowest-point" reading: bent knee stop k = 0.1708 rad, the
    /// foot centre offset forward; SI units, no hip mass). For the Rust
    /// tests and benchmarks.
    pub fn garcia_physical() -> Self {
        let (lt, ls, r, eps): (f64, f64, f64, f64) = (0.35, 0.46, 0.2, 0.097);
        let k = eps + (lt * eps.sin() / ls).asin();
        PlanarParams {
            slope: 0.036,
            gravity: 9.81,
            hip_mass: 0.0,
            thigh: Segment {
                mass: 2.345,
                gyration: 0.099,
                length: lt,
                com: 0.091,
                com_offset: 0.0,
            },
            shank: Some(Segment {
                mass: 1.013,
                gyration: 0.197,
                length: ls - r * (k - eps).cos() + r,
                com: 0.17,
                com_offset: -0.025,
            }),
            foot_radius: r,
            foot_offset: r * (k - eps).sin(),
            knee_stop: k,
            hip_stiffness: 0.0,
            hip_damping: 0.0,
            lock_knees: false,
            release_swing_knee: false,
        }
    }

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
            release_swing_knee: false,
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

/// Coordinate maps of the modes: joint variables (stance-foot angle,
/// stance knee, hip, swing knee) from the absolute angles.
#[derive(Clone, Debug)]
struct Maps {
    /// Every angle free (positions always use this map).
    free: CoordinateMap,
    /// Swing knee held at its stop (kneed walkers); `free` otherwise.
    locked: CoordinateMap,
}

/// Fill the multibody description of the walker: bodies, joints, named
/// points, coordinate maps. Local coordinates are (forward, 0, up along the
/// segment): a point c down a segment and w ahead of it is (w, 0, -c).
fn describe(p: &PlanarParams, lf: f64) -> (Tree, Maps) {
    let r = p.foot_radius;
    let wf = p.foot_offset;
    let th = p.thigh;
    let base = BaseKind::RollingArc { radius: r };
    let seg = |name, s: &Segment, com: C3| Body::segment(name, s.mass, s.gyration, com);
    let hip_joint = |at: C3| Joint::planar(at).with_spring(p.hip_stiffness, p.hip_damping);
    let foot: C3 = [wf, 0.0, -lf];
    match p.shank {
        Some(sh) => {
            // root: stance shank, origin at its foot centre
            let knee_on_shank: C3 = [-wf, 0.0, lf];
            let mut tree = Tree::new(
                base,
                seg("stance shank", &sh, [sh.com_offset - wf, 0.0, lf - sh.com]),
            );
            let mut st_thigh = seg(
                "stance thigh",
                &th,
                [th.com_offset, 0.0, th.length - th.com],
            );
            st_thigh.add_point_mass(p.hip_mass, [0.0, 0.0, th.length]);
            let b1 = tree.add(0, Joint::planar(knee_on_shank), st_thigh);
            let b2 = tree.add(
                b1,
                hip_joint([0.0, 0.0, th.length]),
                seg("swing thigh", &th, [th.com_offset, 0.0, -th.com]),
            );
            let b3 = tree.add(
                b2,
                Joint::planar([0.0, 0.0, -th.length]),
                seg("swing shank", &sh, [sh.com_offset, 0.0, -sh.com]),
            );
            tree.name_point("stance foot centre", 0, [0.0; 3]);
            tree.name_point("stance knee", b1, [0.0; 3]);
            tree.name_point("hip", b1, [0.0, 0.0, th.length]);
            tree.name_point("swing knee", b3, [0.0; 3]);
            tree.name_point("swing foot centre", b3, foot);
            let stop = p.knee_stop;
            // q = (stance thigh, swing thigh, swing shank) absolute angles
            let mut free = CoordinateMap::new(4, 3);
            free.set(0, &[(0, 1.0)], stop)
                .set(1, &[], -stop)
                .set(2, &[(1, 1.0), (0, -1.0)], 0.0)
                .set(3, &[(2, 1.0), (1, -1.0)], 0.0);
            let mut locked = CoordinateMap::new(4, 2);
            locked
                .set(0, &[(0, 1.0)], stop)
                .set(1, &[], -stop)
                .set(2, &[(1, 1.0), (0, -1.0)], 0.0)
                .set(3, &[], stop);
            (tree, Maps { free, locked })
        }
        None => {
            let hip_on_leg: C3 = [-wf, 0.0, lf];
            let mut stance = seg("stance leg", &th, [th.com_offset - wf, 0.0, lf - th.com]);
            stance.add_point_mass(p.hip_mass, hip_on_leg);
            let mut tree = Tree::new(base, stance);
            let b1 = tree.add(
                0,
                hip_joint(hip_on_leg),
                seg("swing leg", &th, [th.com_offset, 0.0, -th.com]),
            );
            tree.name_point("stance foot centre", 0, [0.0; 3]);
            tree.name_point("hip", 0, hip_on_leg);
            tree.name_point("swing foot centre", b1, foot);
            let mut free = CoordinateMap::new(2, 2);
            free.set(0, &[(0, 1.0)], 0.0)
                .set(1, &[(1, 1.0), (0, -1.0)], 0.0);
            (
                tree,
                Maps {
                    locked: free.clone(),
                    free,
                },
            )
        }
    }
}

#[derive(Clone, Debug)]
pub struct PlanarWalker {
    pub p: PlanarParams,
    kneed: bool,
    /// Angle of the hip-to-foot-centre line from the thigh axis.
    beta: f64,
    g_vec: V2<f64>,
    leg_length: f64,
    /// The walker on its rolling stance foot, and on a free base (impacts).
    tree: Tree,
    free: Tree,
    maps: Maps,
    /// The same equations compiled to closed form, per map (free, locked):
    /// the vector field's fast path (None: the recursive passes).
    closed: Option<(PlanarClosedForm, PlanarClosedForm)>,
    /// Indices of the named points the guards use.
    hip: usize,
    swing_foot: usize,
}

impl PlanarWalker {
    pub fn new(p: PlanarParams) -> Result<Self, CoreError> {
        let (lf, beta, leg_length) = p.validate()?;
        let kneed = p.shank.is_some();
        let (gs, gc) = p.slope.sin_cos();
        let (tree, maps) = describe(&p, lf);
        let closed = PlanarClosedForm::compile(&tree, &maps.free)
            .zip(PlanarClosedForm::compile(&tree, &maps.locked));
        Ok(PlanarWalker {
            closed,
            kneed,
            beta,
            g_vec: (p.gravity * gs, -p.gravity * gc),
            leg_length,
            free: free_tree::<Plane, f64>(&tree),
            hip: tree
                .points
                .iter()
                .position(|p| p.name == "hip")
                .expect("hip"),
            swing_foot: tree
                .points
                .iter()
                .position(|p| p.name == "swing foot centre")
                .expect("swing foot"),
            tree,
            maps,
            p,
        })
    }

    pub fn kneed(&self) -> bool {
        self.kneed
    }

    /// The multibody description the walker runs on.
    pub fn tree(&self) -> &Tree {
        &self.tree
    }

    /// For each internal state entry, the section state entry it copies (the
    /// swing shank follows the locked swing thigh; kneed walkers add the stop).
    fn enter_map(&self) -> &'static [usize] {
        if self.released() {
            &[0, 1, 1, 2, 3, 4]
        } else if self.kneed {
            &[0, 1, 1, 2, 3, 3]
        } else {
            &[0, 1, 2, 3]
        }
    }

    /// Section state -> internal state before any knee lock: each entry
    /// copied, the swing shank at its stop (the first `dim` entries count).
    fn copied_in(&self, x: &[f64]) -> [f64; 6] {
        let mut y = [0.0; 6];
        for (o, &j) in y.iter_mut().zip(self.enter_map()) {
            *o = x[j];
        }
        if self.kneed {
            y[2] += self.p.knee_stop;
        }
        y
    }

    /// A released walker's internal state whose swing shank turns into its
    /// knee stop (shank rate above the thigh's): not a state the knee allows.
    fn shank_into_stop(&self, x: &[f64]) -> bool {
        self.released() && x[5] - x[4] > 1e-12 * (1.0 + x[4].abs())
    }

    /// Whether the new swing knee is released at heelstrike (then the section
    /// state has a fifth entry, the swing shank's rate).
    pub fn released(&self) -> bool {
        self.kneed && self.p.release_swing_knee && !self.p.lock_knees
    }

    /// For each section state entry, the internal state entry it is.
    fn leave_map(&self) -> &'static [usize] {
        if self.released() {
            &[0, 1, 3, 4, 5]
        } else if self.kneed {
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

    // ----- the multibody core on this walker -------------------------------

    /// The pose at internal state `x` and its joint rates. The stance foot
    /// centre is at (-R a, R), a the stance foot's angle (rolling from the
    /// origin at a = 0).
    #[inline(always)]
    fn pose_only<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> Pose<'_, Plane, T> {
        let k = self.ndof();
        let s = self.maps.free.apply(&x[..k], true);
        let r = self.p.foot_radius;
        Pose::<Plane, T>::new(&self.tree, &s, (s[0] * (-r), T::cst(r)))
    }

    /// The pose and the joint rates at internal state `x`.
    #[inline(always)]
    fn pose<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> (Pose<'_, Plane, T>, [T; 10]) {
        let k = self.ndof();
        (self.pose_only(x), self.maps.free.apply(&x[k..2 * k], false))
    }

    /// Accelerations in `mode`; returns false if the mass matrix is singular.
    fn accelerations<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        x: &[T],
        qdd: &mut [T; 3],
    ) -> bool {
        if let Some(cf) = &self.closed {
            return self.accelerations_closed(cf, mode, x, qdd);
        }
        self.accelerations_recursive(mode, x, qdd)
    }

    /// [`Self::accelerations`] by the recursive passes.
    fn accelerations_recursive<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        x: &[T],
        qdd: &mut [T; 3],
    ) -> bool {
        let pose = self.pose_only(x);
        self.accelerations_at(&pose, mode, x, qdd)
    }

    /// [`Self::accelerations`] from the closed form.
    #[inline(always)]
    fn accelerations_closed<T: Real + Send + Sync + 'static>(
        &self,
        cf: &(PlanarClosedForm, PlanarClosedForm),
        mode: usize,
        x: &[T],
        qdd: &mut [T; 3],
    ) -> bool {
        let zero = T::cst(0.0);
        if self.kneed {
            if mode != FREE {
                // swing knee held at its stop: two coordinates
                let mut m = [zero; 4];
                let mut h = [zero; 2];
                cf.1.equations_of_motion::<T, 2>(&x[..2], &x[3..5], self.g_vec, &mut m, &mut h);
                let mut b = [-h[0], -h[1]];
                if !solve2(&m, &mut b) {
                    return false;
                }
                *qdd = [b[0], b[1], b[1]];
                return true;
            }
            let mut m = [zero; 9];
            let mut h = [zero; 3];
            cf.0.equations_of_motion::<T, 3>(&x[..3], &x[3..6], self.g_vec, &mut m, &mut h);
            let mut b = [-h[0], -h[1], -h[2]];
            if !solve3(&m, &mut b) {
                return false;
            }
            *qdd = b;
            return true;
        }
        let mut m = [zero; 4];
        let mut h = [zero; 2];
        cf.0.equations_of_motion::<T, 2>(&x[..2], &x[2..4], self.g_vec, &mut m, &mut h);
        let mut b = [-h[0], -h[1]];
        if !solve2(&m, &mut b) {
            return false;
        }
        qdd[0] = b[0];
        qdd[1] = b[1];
        true
    }

    /// Accelerations in `mode` at internal state `x` by the recursive passes
    /// and from the closed form (None if the walker has none), for the
    /// agreement test.
    pub fn accelerations_both(&self, mode: usize, x: &[f64]) -> ([f64; 3], Option<[f64; 3]>) {
        let mut a = [0.0; 3];
        self.accelerations_recursive(mode, x, &mut a);
        let b = self.closed.as_ref().map(|cf| {
            let mut b = [0.0; 3];
            self.accelerations_closed(cf, mode, x, &mut b);
            b
        });
        (a, b)
    }

    /// Accelerations in `mode` at the pose of `x`.
    fn accelerations_at<T: Real + Send + Sync + 'static>(
        &self,
        pose: &Pose<'_, Plane, T>,
        mode: usize,
        x: &[T],
        qdd: &mut [T; 3],
    ) -> bool {
        let k = self.ndof();
        let zero = T::cst(0.0);
        let g = (T::cst(self.g_vec.0), T::cst(self.g_vec.1));
        let mut m = [zero; 9];
        let mut h = [zero; 3];
        if k == 3 && mode != FREE {
            // swing knee held at its stop: two coordinates
            equations_of_motion(pose, &self.maps.locked, &x[k..k + 2], g, &mut m, &mut h);
            let mut b = [-h[0], -h[1]];
            if !solve2(&[m[0], m[1], m[2], m[3]], &mut b) {
                return false;
            }
            qdd[0] = b[0];
            qdd[1] = b[1];
            qdd[2] = b[1];
            return true;
        }
        equations_of_motion(pose, &self.maps.free, &x[k..2 * k], g, &mut m, &mut h);
        let mut b = [-h[0], -h[1], -h[2]];
        let ok = if k == 3 {
            solve3(&m, &mut b)
        } else {
            let mut b2 = [b[0], b[1]];
            let r = solve2(&[m[0], m[1], m[2], m[3]], &mut b2);
            b[..2].copy_from_slice(&b2);
            r
        };
        if ok {
            qdd[..k].copy_from_slice(&b[..k]);
        }
        ok
    }

    fn rhs_generic<T: Real + Send + Sync + 'static>(&self, mode: usize, x: &[T], dx: &mut [T]) {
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
    pub fn knee_torques<T: Real + Send + Sync + 'static>(&self, mode: usize, x: &[T]) -> (T, T) {
        if !self.kneed {
            return (T::cst(0.0), T::cst(0.0));
        }
        let mut qdd = [T::cst(0.0); 3];
        let (pose, sd) = self.pose(x);
        self.accelerations_at(&pose, mode, x, &mut qdd);
        let sdd = self.maps.free.apply(&qdd, false);
        let g = (T::cst(self.g_vec.0), T::cst(self.g_vec.1));
        // the transmitted moments at the knees (the hip spring acts across
        // the hip only and does not enter them)
        let loads = pose.inverse_dynamics(Some(&sd[..4]), &sdd[..4], Some(g));
        (loads.tau[1], -loads.tau[3])
    }

    // ----- geometry ------------------------------------------------------

    fn named<T: Real + Send + Sync + 'static>(
        &self,
        pose: &Pose<'_, Plane, T>,
        name: &str,
    ) -> V2<T> {
        let (b, l) = self.tree.point(name);
        pose.point(b, &l)
    }

    /// Hip, stance foot centre, swing foot centre (slope frame, stance foot centre
    /// taken at x = -R * (stance shank angle), y = R).
    pub fn points<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> (V2<T>, V2<T>, V2<T>) {
        let (pose, _) = self.pose(x);
        (
            self.named(&pose, "hip"),
            pose.origin[0],
            self.named(&pose, "swing foot centre"),
        )
    }

    /// A named point at internal state `x`, walking only its chain.
    fn point_at<T: Real + Send + Sync + 'static>(&self, x: &[T], point: usize) -> V2<T> {
        let k = self.ndof();
        let s = self.maps.free.apply(&x[..k], true);
        let r = self.p.foot_radius;
        let p = &self.tree.points[point];
        chain_point::<Plane, T>(&self.tree, &s, (s[0] * (-r), T::cst(r)), p.body, &p.local)
    }

    /// Height of the swing foot's lowest point above the slope.
    fn swing_height<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> T {
        self.point_at(x, self.swing_foot).1 - self.p.foot_radius
    }

    fn hip_height<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> T {
        self.point_at(x, self.hip).1
    }

    fn guard_generic<T: Real + Send + Sync + 'static>(&self, mode: usize, id: usize, x: &[T]) -> T {
        match id {
            HEELSTRIKE | EARLY_HEELSTRIKE => self.swing_height(x),
            FALL => self.hip_height(x),
            KNEE_UNLOCK => self.knee_torques(mode, x).1,
            _ => x[2] - x[1] - self.p.knee_stop, // KNEESTRIKE
        }
    }

    // ----- impacts -------------------------------------------------------

    /// Heelstrike: plastic impact at the swing foot, no slip, the trailing
    /// foot leaves, both knees held locked through the impact; legs swap.
    fn heelstrike_generic<T: Real + Send + Sync + 'static>(
        &self,
        x: &[T],
        out: &mut [T],
    ) -> ImpactReport {
        let (pose, sd) = self.pose(x);
        let ext = pose.extended(&self.free);
        let ne = self.free.nvars();
        let nb = self.tree.bodies.len();
        let zero = T::cst(0.0);
        let mut me = [zero; 36];
        extended_mass(&ext, &mut me[..ne * ne]);
        let mut u = [zero; 6];
        pose.extended_velocity(&sd, &mut u[..ne]);
        let r = self.p.foot_radius;
        // constraints: the swing foot's contact point stops; both knees stay
        // locked (old stance knee as shank - thigh, old swing knee)
        let nc = if self.kneed { 4 } else { 2 };
        let mut g = [zero; 24];
        let c2 = self.named(&pose, "swing foot centre");
        contact_rows(&ext, nb - 1, (c2.0, c2.1 - r), &mut g[..2 * ne]);
        if self.kneed {
            g[2 * ne + 3] = T::cst(-1.0);
            g[3 * ne + 5] = T::cst(1.0);
        }
        let mut up = [zero; 6];
        let mut mu = [zero; 4];
        let mut solved = solve_impact(
            &me[..ne * ne],
            &g[..nc * ne],
            nc,
            &u[..ne],
            &mut up[..ne],
            &mut mu[..nc],
        );
        // the thesis's rule: the new swing knee (the old stance knee, row 2)
        // is held only if its stop has to push; otherwise it is free during
        // the impact (its shank keeps its angular momentum about the knee)
        let mut swing_knee_free = false;
        if solved && self.released() && mu[2].value() > 0.0 {
            swing_knee_free = true;
            let mut g3 = [zero; 18];
            g3[..2 * ne].copy_from_slice(&g[..2 * ne]);
            g3[2 * ne..3 * ne].copy_from_slice(&g[3 * ne..4 * ne]);
            let mut mu3 = [zero; 3];
            solved = solve_impact(&me[..ne * ne], &g3, 3, &u[..ne], &mut up[..ne], &mut mu3);
            mu = [mu3[0], mu3[1], zero, mu3[2]];
        }
        if !solved {
            for o in out.iter_mut() {
                *o = T::cst(f64::NAN);
            }
            return ImpactReport::default();
        }
        // absolute angles and rates of the bodies after the impact
        let k = self.ndof();
        let m_after = ext.motion(&up[..ne]);
        let c1 = pose.origin[0];
        let takeoff = ext.point_velocity(&m_after, 0, (c1.0, c1.1 - r)).1;
        let s = &pose.s;
        if self.kneed {
            // (stance thigh, stance shank, swing thigh, swing shank)
            let a = [
                s[0] + s[1],
                s[0],
                s[0] + s[1] + s[2],
                s[0] + s[1] + s[2] + s[3],
            ];
            out[0] = a[2];
            out[1] = a[0];
            out[2] = a[1];
            out[k] = m_after.w[2];
            out[k + 1] = m_after.w[1];
            out[k + 2] = m_after.w[0];
        } else {
            out[0] = s[0] + s[1];
            out[1] = s[0];
            out[k] = m_after.w[1];
            out[k + 1] = m_after.w[0];
        }
        ImpactReport {
            impulse: [mu[0].value(), mu[1].value()],
            stance_knee_impulse: if self.kneed { -mu[3].value() } else { 0.0 },
            swing_knee_impulse: if self.kneed && !swing_knee_free {
                -mu[2].value()
            } else {
                0.0
            },
            takeoff_speed: takeoff.value(),
            kinetic_before: quadratic(&me[..ne * ne], &u[..ne]).value(),
            kinetic_after: quadratic(&me[..ne * ne], &up[..ne]).value(),
        }
    }

    /// Kneestrike: plastic lock of the swing knee at its stop (ideal rolling
    /// contact, so the knee impulse is the only one in the generalised coordinates).
    fn kneestrike_generic<T: Real + Send + Sync + 'static>(&self, x: &[T], out: &mut [T]) {
        let k = 3;
        let pose = self.pose_only(x);
        let zero = T::cst(0.0);
        let mut m = [zero; 9];
        let mut h = [zero; 3];
        let g = (zero, zero);
        equations_of_motion(&pose, &self.maps.free, &[zero; 3], g, &mut m, &mut h);
        // the swing knee's rate (shank - thigh) stops
        let row = [zero, T::cst(-1.0), T::cst(1.0)];
        let mut up = [zero; 3];
        let mut mu = [zero; 1];
        out[..k].copy_from_slice(&x[..k]);
        if solve_impact(&m, &row, 1, &x[k..2 * k], &mut up, &mut mu) {
            out[k..2 * k].copy_from_slice(&up);
            out[2 * k - 1] = up[1]; // exactly locked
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
    /// [`Self::points`]) of the whole walker, and about the hip of the swing
    /// leg and of the stance leg: (whole, swing leg, stance leg).
    pub fn angular_momenta(&self, x: &[f64], about: (f64, f64)) -> (f64, f64, f64) {
        let (pose, sd) = self.pose(x);
        let hip = self.named(&pose, "hip");
        let all: &[usize] = if self.kneed { &[0, 1, 2, 3] } else { &[0, 1] };
        let (stance, swing): (&[usize], &[usize]) = if self.kneed {
            (&[0, 1], &[2, 3])
        } else {
            (&[0], &[1])
        };
        (
            pose.angular_momentum(&sd, about, all),
            pose.angular_momentum(&sd, hip, swing),
            pose.angular_momentum(&sd, hip, stance),
        )
    }

    /// Angular momentum of each shank about its own knee: (stance shank
    /// about the stance knee, swing shank about the swing knee); kneed
    /// walkers (zeros otherwise). A knee free during an impact takes no
    /// impulsive torque, so its shank's value is conserved through it.
    pub fn shank_momenta(&self, x: &[f64]) -> (f64, f64) {
        if !self.kneed {
            return (0.0, 0.0);
        }
        let (pose, sd) = self.pose(x);
        let k_st = self.named(&pose, "stance knee");
        let k_sw = self.named(&pose, "swing knee");
        (
            pose.angular_momentum(&sd, k_st, &[0]),
            pose.angular_momentum(&sd, k_sw, &[3]),
        )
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

    fn kinetic_generic(&self, x: &[f64]) -> f64 {
        let (pose, sd) = self.pose(x);
        pose.kinetic_energy(&sd)
    }
}

impl HybridModel for PlanarWalker {
    fn dim(&self) -> usize {
        2 * self.ndof()
    }
    fn state_dim(&self) -> usize {
        if self.released() { 5 } else { 4 }
    }
    fn section_dim(&self) -> usize {
        self.state_dim() - 1
    }
    fn enter(&self, x: &[f64], out: &mut [f64]) {
        let y = self.copied_in(x);
        if self.shank_into_stop(&y) {
            // the swing shank turns into its stop: it locks at once (plastic)
            self.kneestrike_generic(&y, out);
        } else {
            out.copy_from_slice(&y[..out.len()]);
        }
    }
    fn enter_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        let ns = self.state_dim();
        for (i, &j) in self.enter_map().iter().enumerate() {
            jac[i * ns + j] = 1.0;
        }
        let y = self.copied_in(x);
        if self.shank_into_stop(&y) {
            // chain rule through the lock: d lock / d y times the copy
            let mut dk = [0.0; 36];
            dual::jacobian::<6>(&y, &mut dk, |yd, o| self.kneestrike_generic(yd, o));
            let e: Vec<f64> = jac[..6 * ns].to_vec();
            for i in 0..6 {
                for j in 0..ns {
                    jac[i * ns + j] = (0..6).map(|k| dk[i * 6 + k] * e[k * ns + j]).sum();
                }
            }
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
    fn modes(&self) -> usize {
        3
    }
    fn initial_mode(&self, x: &[f64]) -> usize {
        if !self.kneed || self.p.lock_knees {
            return LOCKED;
        }
        // a swing knee released at heelstrike may start flexing
        if self.released() && x[5] - x[4] < -1e-12 * (1.0 + x[4].abs()) {
            return FREE;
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
            dual::jacobian::<6>(x, jac, |xd, o| self.rhs_generic(mode, xd, o));
        } else {
            dual::jacobian::<4>(x, jac, |xd, o| self.rhs_generic(mode, xd, o));
        }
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
        // one pass on duals seeded with the sensitivities' rows (one column
        // per section-state entry)
        match m {
            4 => tangent::<4>(x, psi, dx, dpsi, |xd, o| self.rhs_generic(mode, xd, o)),
            5 => tangent::<5>(x, psi, dx, dpsi, |xd, o| self.rhs_generic(mode, xd, o)),
            _ => crate::hybrid::tangent_from_jacobian(self, mode, x, psi, m, dx, dpsi),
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
            dual::gradient::<6>(x, grad, |xd| self.guard_generic(mode, id, xd));
        } else {
            dual::gradient::<4>(x, grad, |xd| self.guard_generic(mode, id, xd));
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
                    dual::jacobian::<6>(x, jac, |xd, o| {
                        self.heelstrike_generic(xd, o);
                    });
                } else {
                    dual::jacobian::<4>(x, jac, |xd, o| {
                        self.heelstrike_generic(xd, o);
                    });
                }
            }
            KNEESTRIKE => dual::jacobian::<6>(x, jac, |xd, o| self.kneestrike_generic(xd, o)),
            _ => {
                jac.fill(0.0);
                for i in 0..n {
                    jac[i * n + i] = 1.0;
                }
            }
        }
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        // the legs symmetric about the normal; the rates as they are
        let ns = self.state_dim();
        x[0] = z[0];
        x[1] = -z[0] - 2.0 * self.beta;
        x[2..ns].copy_from_slice(&z[1..ns - 1]);
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        let ns = self.state_dim();
        z[0] = x[0];
        z[1..ns - 1].copy_from_slice(&x[2..ns]);
    }
    fn lift_jacobian(&self, _z: &[f64], jac: &mut [f64]) {
        // ns x (ns - 1)
        let (ns, k) = (self.state_dim(), self.section_dim());
        jac.fill(0.0);
        jac[0] = 1.0;
        jac[k] = -1.0;
        for i in 2..ns {
            jac[i * k + i - 1] = 1.0;
        }
    }
    fn project_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        // (ns - 1) x ns
        let ns = self.state_dim();
        jac.fill(0.0);
        jac[0] = 1.0;
        for i in 1..ns - 1 {
            jac[i * ns + i + 1] = 1.0;
        }
    }
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        let (pose, sd) = self.pose(x);
        let g = self.g_vec;
        pose.kinetic_energy(&sd) + pose.potential_energy(g) + spring_energy(&pose)
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        self.kinetic_generic(x)
    }
    fn default_t_max(&self) -> f64 {
        12.0 * (self.leg_length / self.p.gravity).sqrt() * std::f64::consts::PI
    }
}
