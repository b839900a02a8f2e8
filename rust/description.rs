//! A passive walker described as plain data, and its validation.
//!
//! A [`Description`] holds everything that makes a walker a hybrid system,
//! with owned names so that it can come from a file or a program:
//!
//! - the **body tree**: rigid bodies ([`BodySpec`]) with mass, radius of
//!   gyration, centre of mass and attached point masses, each (but the root)
//!   hanging from a named parent by a planar revolute joint, possibly sprung
//!   and damped. The root is the stance leg on the rolling base.
//! - the **coordinates**: one per body, its absolute angle from the slope
//!   normal, in body order; the state is (angles, rates).
//! - **named points** ([`PointSpec`]) fixed on bodies (hip, foot centres).
//! - **contacts** ([`ContactSpec`]): rolling arcs, a planar round foot of
//!   radius R (R = 0: a point foot) centred at a named point of a body.
//!   The [`Description::stance`] contact carries the root: its centre is the
//!   root's origin and it rolls without slip on the slope.
//! - **modes** ([`ModeSpec`]): phases of a step, each with the joints it
//!   holds at fixed relative angles ([`HeldJoint`]: knees at their stops;
//!   straight legs have one mode, "swing", holding none) and its guards
//!   ([`GuardSpec`]) from a small closed set ([`GuardKind`]: a contact's
//!   height above the slope, a point's height, a joint at its stop, the sign
//!   of the torque holding a joint) with acceptance conditions ([`Ahead`])
//!   and an outcome ([`GuardOutcome`]: an impact that ends the stride on the
//!   section, going on in another mode, possibly after a plastic joint lock
//!   (kneestrike), or a fall).
//! - **impacts** ([`ImpactSpec`]): plastic, no-slip, no-bounce contact of a
//!   contact with the slope; that contact becomes the new stance pivot,
//!   the old one leaves; joints listed as held keep zero relative rate
//!   through it (both knees), one of them possibly released by the
//!   thesis's rule ([`Release`]); then the **leg swap**, a signed permutation of the
//!   coordinates ([`Description::swap`]).
//! - the **section** ([`SectionSpec`]): both feet on the ground; the
//!   section contact's height constraint removes one coordinate, and the
//!   joints held in the initial mode their angles and rates (but the rates
//!   listed in [`SectionSpec::free_rates`]).
//!
//! - the **space** ([`Description::space`]): 2 (planar, the default) or 3.
//!   A 3-D description rolls its root on a [`ContactKind::RollingDisk`]
//!   (heading, bank, pitch: nonholonomic), its bodies may carry a full
//!   inertia matrix ([`BodySpec::inertia`]) and their joints an axis
//!   ([`JointSpec::axis`]); its coordinates are the heading and the bank,
//!   then one per body (the root's pitch, and for every other body its
//!   parent's coordinate plus its joint's angle: its absolute pitch when the
//!   joints turn about the planar axis); its state ends with the stance disk
//!   centre's position (x, y), integrated from its rolling velocity. The leg
//!   swap may be followed by a left-right mirror ([`Description::mirror`]),
//!   and a guard may watch the heading ([`GuardKind::Turned`]).
//!   [`crate::models::described3d::DescribedWalker3D`] runs it.
//!
//! Every 3-D field has a default that leaves a planar description as it
//! was (and is left out of its JSON), so planar descriptions read and
//! write exactly as before.
//!
//! [`Description::validate`] checks it and names the offending field in the
//! error (e.g. `bodies[1].parent`, `modes[0].guards[1].kind.point`); it never
//! panics. [`crate::models::described::DescribedWalker`] runs it.

use serde::{Deserialize, Serialize};

use crate::error::CoreError;
use crate::hybrid::{Direction, MAX_DIM};
use crate::multibody::C3;
use crate::multibody::tree::{MAX_BODIES, MAX_COORDS};

/// A point mass rigidly attached to a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointMass {
    pub mass: f64,
    /// Position in the body frame.
    pub at: C3,
}

/// A revolute joint to the parent (planar: about the plane's normal).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct JointSpec {
    /// Joint point in the parent frame.
    pub origin: C3,
    /// The joint's unit axis in the parent frame (3-D); None: the planar
    /// axis [`PLANAR_AXIS`], (0, -1, 0), counter-clockwise in the x-z plane.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub axis: Option<C3>,
    /// Torsional spring and damper on the joint angle (torque -k s - c s').
    #[serde(default)]
    pub stiffness: f64,
    #[serde(default)]
    pub damping: f64,
}

/// A rigid body. Local coordinates are (forward, 0, up along the body).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct BodySpec {
    pub name: String,
    /// None for the root (the first body), else a body listed before.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub parent: Option<String>,
    /// The joint to the parent (None for the root).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub joint: Option<JointSpec>,
    pub mass: f64,
    /// Radius of gyration about the centre of mass.
    #[serde(default)]
    pub gyration: f64,
    /// The full inertia matrix about the centre of mass in the body frame
    /// (3-D; symmetric, with `gyration` left 0). None: m gyration^2 about
    /// every axis.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub inertia: Option<[C3; 3]>,
    /// Centre of mass in the body frame.
    pub com: C3,
    /// Point masses lumped into the body (a hip mass).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub point_masses: Vec<PointMass>,
}

/// A named point fixed on a body.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct PointSpec {
    pub name: String,
    pub body: String,
    pub local: C3,
}

impl PointSpec {
    pub fn new(name: &str, body: &str, local: C3) -> Self {
        PointSpec {
            name: name.to_string(),
            body: body.to_string(),
            local,
        }
    }
}

/// A contact: a round foot of radius `radius` (0: a point foot) centred at
/// the named point `centre`, fixed on `body`, of kind `kind` (a planar
/// rolling arc by default).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ContactSpec {
    pub name: String,
    pub body: String,
    pub centre: String,
    #[serde(default)]
    pub radius: f64,
    #[serde(default, skip_serializing_if = "ContactKind::is_rolling_arc")]
    pub kind: ContactKind,
}

impl ContactSpec {
    /// A rolling arc (planar).
    pub fn new(name: &str, body: &str, centre: &str, radius: f64) -> Self {
        ContactSpec {
            name: name.to_string(),
            body: body.to_string(),
            centre: centre.to_string(),
            radius,
            kind: ContactKind::RollingArc,
        }
    }

    /// A rolling disk (3-D) with steering damping `steering_damping`.
    pub fn disk(name: &str, body: &str, centre: &str, radius: f64, steering_damping: f64) -> Self {
        ContactSpec {
            kind: ContactKind::RollingDisk { steering_damping },
            ..ContactSpec::new(name, body, centre, radius)
        }
    }
}

/// How a contact rolls on the slope.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum ContactKind {
    /// A planar round foot in the body's x-z plane rolling without slip
    /// (space 2).
    #[default]
    RollingArc,
    /// A disk in the body's x-z plane rolling on the slope without slip or
    /// spin about the normal being resisted but by `steering_damping`
    /// (torque -c psi' on the heading while it is the stance contact):
    /// the 3-D base (space 3), nonholonomic.
    RollingDisk {
        #[serde(default)]
        steering_damping: f64,
    },
    /// A point (a spoke's tip, a point foot) pivoting on the slope without
    /// slip: in space 3 a ball joint with the ground while it is the stance
    /// contact (heading, bank and pitch free), in the plane a rolling arc of
    /// radius 0. Its `radius` must be 0.
    PointPivot,
}

impl ContactKind {
    pub fn is_rolling_arc(&self) -> bool {
        matches!(self, ContactKind::RollingArc)
    }
}

/// A joint held at a fixed angle in a mode (a knee at its stop).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct HeldJoint {
    /// The body whose joint to its parent is held.
    pub joint: String,
    pub angle: f64,
}

/// What a guard measures (its zero is the event).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum GuardKind {
    /// Height of a contact's lowest point above the slope (heelstrike).
    ContactHeight { contact: String },
    /// Height of a named point above the slope (a fall: the hip on the ground).
    PointHeight { point: String },
    /// A joint's relative angle (the body's angle minus its parent's) minus
    /// `stop`: zero when the joint reaches its stop (kneestrike).
    JointAtStop { joint: String, stop: f64 },
    /// `sign` times the constraint torque (on the child body) that holds a
    /// joint held in this mode, from the backward Newton-Euler pass (the
    /// joint's spring and damper taken out). With `sign` -1 for a stop that
    /// bounds the joint's angle from above, it is positive while the stop
    /// pushes; its zero is the knee unlocking.
    HoldingTorque { joint: String, sign: f64 },
    /// The cosine of the heading (3-D): zero when the walker has turned
    /// through a right angle from downhill.
    Turned,
}

/// An acceptance condition: `point` is ahead of `of` along the slope
/// (downhill; in 3-D along the walker's heading, (cos psi, sin psi, 0)). Points are named points; a contact's centre is one.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Ahead {
    pub point: String,
    pub of: String,
}

impl Ahead {
    /// `point` ahead of (downhill of) the point `of`.
    pub fn new(point: &str, of: &str) -> Self {
        Ahead {
            point: point.to_string(),
            of: of.to_string(),
        }
    }
}

/// What an accepted event does.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum GuardOutcome {
    /// Apply the named impact: the stride ends on the section.
    Impact { impact: String },
    /// The walker fell, for this reason.
    Fall { reason: String },
    /// The step goes on in `mode`; if `lock` names a joint, it first locks
    /// plastically at its current angle (kneestrike: its relative rate stops,
    /// the joint's impulse the only one; `mode` must hold it).
    Continue {
        mode: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        lock: Option<String>,
    },
}

/// A guard of a mode.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct GuardSpec {
    /// The event's name (reported in a stride's events).
    pub name: String,
    pub kind: GuardKind,
    pub direction: Direction,
    /// All must hold at a root for it to count (else it is ignored, e.g. the
    /// swing foot scuffing near mid-stance).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub accept: Vec<Ahead>,
    pub outcome: GuardOutcome,
}

/// A phase of a step. A stride starts in [`Description::initial_mode`], or
/// where a guard of it that continues in another mode without a lock is
/// already past its zero at the start (at or below zero for a falling
/// guard, at or above for a rising one) and accepted: in that mode (the
/// knee already unlocking).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ModeSpec {
    pub name: String,
    /// Joints held in this mode: each joint's relative angle (the body's
    /// angle minus its parent's) stays at `angle` through the coordinate
    /// map; the state still keeps every angle and rate (a held body's rate
    /// is its parent's). The root has no joint and cannot be held.
    #[serde(default)]
    pub held: Vec<HeldJoint>,
    pub guards: Vec<GuardSpec>,
}

/// A plastic impact: `contact` hits the slope without slip or bounce and
/// becomes the new stance pivot; the old stance contact leaves. Whatever the
/// impact leaves free keeps its momentum (the whole walker's angular
/// momentum about the new contact). Then, if `swap_legs`, the leg swap.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct ImpactSpec {
    pub name: String,
    pub contact: String,
    #[serde(default = "yes")]
    pub swap_legs: bool,
    /// Joints (by body) held through the impact: their relative rate stays
    /// zero (a kneed walker's heelstrike holds both knees).
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub held: Vec<String>,
    /// A held joint released when holding it would take an impulse of the
    /// releasing sign (the thesis's rule for the new swing knee).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub release: Option<Release>,
}

/// A joint of an impact's `held` that is free through the impact when the
/// impulse holding it (the torque impulse on the child body, from the KKT
/// solve with it held) has the sign `sign`: then its subtree keeps its
/// angular momentum about the joint.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Release {
    pub joint: String,
    pub sign: f64,
}

/// One entry of the leg swap: the new coordinate is `sign` times the old
/// coordinate of body `from` plus `shift` (rates: `sign` times the old
/// rate). A shift relabels a body's frame: a rimless wheel's next spoke
/// becomes the stance spoke, its pitch the old one plus the angle between
/// spokes.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SwapEntry {
    pub from: String,
    #[serde(default = "one")]
    pub sign: f64,
    #[serde(default, skip_serializing_if = "is_zero")]
    pub shift: f64,
}

/// The left-right mirror that follows a 3-D leg swap (y -> -y): the heading
/// and the bank and their rates change sign, and so do the coordinates of
/// the bodies named in `coordinates` (a pitch does not: a mirror keeps the
/// x-z plane); the disk centre's y too. A symmetric gait is then a fixed
/// point of one step.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct MirrorSpec {
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub coordinates: Vec<String>,
}

/// The Poincare section: `contact` on the ground (with the stance contact)
/// determines the angle of body `removes`, which the section's independent
/// coordinates leave out.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct SectionSpec {
    pub contact: String,
    pub removes: String,
    /// Joints held in the initial mode whose relative rate stays a section
    /// coordinate (a knee released at heelstrike: the section state gains
    /// the shank's rate). At the start such a joint turning into its stop
    /// locks plastically at once; turning away, the stride starts in the
    /// mode the initial mode's unlocking guard leads to. The stop's side is
    /// read off that mode's guard of the joint at its stop, whose lock it uses.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub free_rates: Vec<String>,
}

/// A passive walker as data (see the module doc).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Description {
    pub name: String,
    /// 2 (planar) or 3 (see the module doc).
    #[serde(default = "planar_space", skip_serializing_if = "is_planar_space")]
    pub space: u8,
    pub slope: f64,
    #[serde(default = "one")]
    pub gravity: f64,
    /// Length scale: a stride without heelstrike within
    /// 12 pi sqrt(leg_length / gravity) is a fall.
    #[serde(default = "one")]
    pub leg_length: f64,
    pub bodies: Vec<BodySpec>,
    pub points: Vec<PointSpec>,
    pub contacts: Vec<ContactSpec>,
    /// The contact the root rolls on.
    pub stance: String,
    pub modes: Vec<ModeSpec>,
    /// The mode a stride starts in.
    pub initial_mode: String,
    #[serde(default)]
    pub impacts: Vec<ImpactSpec>,
    /// The leg swap: one entry per body (body order; in 3-D the heading
    /// and the bank stay).
    pub swap: Vec<SwapEntry>,
    /// 3-D: the left-right mirror after the leg swap (None: no mirror).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub mirror: Option<MirrorSpec>,
    pub section: SectionSpec,
}

/// Most bodies a 3-D description may have: its state (heading, bank, one
/// coordinate per body, their rates, the disk centre's (x, y)) must fit the
/// hybrid driver's [`MAX_DIM`].
pub const MAX_DESCRIBED_BODIES_3D: usize = (MAX_DIM - 2) / 2 - 2;

/// Most entries of a planar description's state (angles and rates): the
/// planar described walker's scratch is sized by it (at most the hybrid
/// driver's [`MAX_DIM`]).
pub const MAX_PLANAR_STATE: usize = 10;
const _: () = assert!(MAX_PLANAR_STATE <= MAX_DIM);

/// Most bodies a planar description may have: one coordinate per body, and
/// the state (angles and rates) must fit [`MAX_PLANAR_STATE`].
pub const MAX_DESCRIBED_BODIES: usize = {
    let by_state = MAX_PLANAR_STATE / 2;
    let by_tree = if MAX_BODIES < MAX_COORDS {
        MAX_BODIES
    } else {
        MAX_COORDS
    };
    if by_state < by_tree {
        by_state
    } else {
        by_tree
    }
};

fn yes() -> bool {
    true
}

/// The joint axis of a planar description (and the default in 3-D).
pub const PLANAR_AXIS: C3 = [0.0, -1.0, 0.0];

fn planar_space() -> u8 {
    2
}

fn is_planar_space(s: &u8) -> bool {
    *s == 2
}

fn is_zero(v: &f64) -> bool {
    *v == 0.0
}

fn one() -> f64 {
    1.0
}

/// The field path of a serde error (`bodies[1].joint`), or "description".
fn serde_error(path: &serde_path_to_error::Path, e: &serde_json::Error) -> CoreError {
    let field = match path.to_string() {
        p if p.is_empty() || p == "." || p == "?" => "description".to_string(),
        p => p,
    };
    let msg = e.to_string();
    let msg = match msg.rsplit_once(" at line ") {
        Some((m, _)) => m.to_string(),
        None => msg,
    };
    CoreError::invalid(field, msg)
}

/// Indices of a description's names, resolved by [`Description::validate`].
#[derive(Clone, Debug, PartialEq)]
pub struct Resolved {
    /// Parent body of each body (the root: itself).
    pub parents: Vec<usize>,
    /// Body of each named point.
    pub point_bodies: Vec<usize>,
    /// (body, centre point) of each contact.
    pub contacts: Vec<(usize, usize)>,
    pub stance: usize,
    pub initial_mode: usize,
    /// Swap: (old coordinate, sign) per new coordinate.
    pub swap: Vec<(usize, f64)>,
    /// Swap: the shift added to each new angle.
    pub swap_shift: Vec<f64>,
    /// Section: (contact, removed coordinate).
    pub section: (usize, usize),
    /// Section: the free rates' (body, the mode where it is free, the
    /// direction of that mode's guard at its stop).
    pub free_rates: Vec<(usize, usize, Direction)>,
    /// 3-D: the bodies whose coordinates the mirror turns (None: no mirror).
    pub mirror: Option<Vec<usize>>,
}

/// How far, in leg lengths, a description's lengths may reach: beyond it
/// the integrator's steps underflow (a centre of mass 1e16 leg lengths
/// away), which is bad input, not a numerical failure.
pub const MAX_REACH: f64 = 1e6;
/// The largest mass a body or point mass may have.
pub const MAX_MASS: f64 = 1e12;

/// A finite vector within [`MAX_REACH`] leg lengths.
fn length3(name: &str, v: &C3, leg: f64) -> Result<(), CoreError> {
    finite3(name, v)?;
    if v.iter().any(|x| x.abs() > MAX_REACH * leg) {
        return Err(CoreError::invalid(
            name,
            format!("must lie within {MAX_REACH:e} leg lengths ({leg}), got {v:?}"),
        ));
    }
    Ok(())
}

/// A non-negative length within [`MAX_REACH`] leg lengths.
fn length(name: &str, v: f64, leg: f64) -> Result<(), CoreError> {
    crate::error::non_negative(name, v)?;
    length3(name, &[v, 0.0, 0.0], leg)
}

/// A non-negative mass of at most [`MAX_MASS`].
fn mass(name: &str, v: f64) -> Result<(), CoreError> {
    crate::error::non_negative(name, v)?;
    if v > MAX_MASS {
        return Err(CoreError::invalid(
            name,
            format!("must be at most {MAX_MASS:e}, got {v}"),
        ));
    }
    Ok(())
}

fn finite3(name: &str, v: &C3) -> Result<(), CoreError> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(CoreError::invalid(
            name,
            format!("must be finite, got {v:?}"),
        ))
    }
}

fn unique<'a>(
    field: &str,
    names: impl Iterator<Item = &'a String>,
) -> Result<Vec<&'a String>, CoreError> {
    let mut seen: Vec<&String> = Vec::new();
    for (i, n) in names.enumerate() {
        if n.is_empty() {
            return Err(CoreError::invalid(
                format!("{field}[{i}].name"),
                "must not be empty",
            ));
        }
        if n.contains(['.', '[', ']']) {
            return Err(CoreError::invalid(
                format!("{field}[{i}].name"),
                format!("{n:?} must not contain '.', '[' or ']' (parameter paths use them)"),
            ));
        }
        if seen.contains(&n) {
            return Err(CoreError::invalid(
                format!("{field}[{i}].name"),
                format!("{n:?} is used twice"),
            ));
        }
        seen.push(n);
    }
    Ok(seen)
}

/// Index of `name` among `names`, or an error naming `field`.
fn find(names: &[&String], name: &str, field: &str, what: &str) -> Result<usize, CoreError> {
    names
        .iter()
        .position(|n| n.as_str() == name)
        .ok_or_else(|| CoreError::invalid(field, format!("no {what} named {name:?}")))
}

impl Description {
    /// Number of coordinates (one absolute angle per body; in 3-D the
    /// heading and the bank first).
    pub fn ncoords(&self) -> usize {
        self.bodies.len() + if self.space == 3 { 2 } else { 0 }
    }

    /// Whether the description is three-dimensional.
    pub fn is_3d(&self) -> bool {
        self.space == 3
    }

    /// A description from JSON (the layout of a TOML walker file), checked
    /// by [`Description::validate`]. A missing, unknown or mistyped field is
    /// an error naming it (`bodies[1]: missing field `mass``).
    pub fn from_json(text: &str) -> Result<Self, CoreError> {
        let mut de = serde_json::Deserializer::from_str(text);
        let d: Description = serde_path_to_error::deserialize(&mut de)
            .map_err(|e| serde_error(e.path(), e.inner()))?;
        de.end()
            .map_err(|e| CoreError::invalid("description", e.to_string()))?;
        d.validate()?;
        Ok(d)
    }

    /// This description as JSON (every default written out, `None` left out);
    /// [`Description::from_json`] reads it back exactly (floats round-trip).
    pub fn to_json(&self) -> String {
        // plain data of strings, finite floats, vectors and options: cannot fail
        serde_json::to_string(self).unwrap_or_else(|e| unreachable!("description to JSON: {e}"))
    }

    /// The checks of the space (2 or 3) and of the 3-D fields, after the
    /// rest: the mirror's bodies when there is a mirror. A 3-D description
    /// holds joints in modes and through impacts and locks them (see
    /// [`crate::models::described3d`]); it has no release rule and no
    /// section free rates (yet).
    fn check_space(
        &self,
        body_names: &[&String],
        stance: usize,
    ) -> Result<Option<Vec<usize>>, CoreError> {
        let space3 = self.space == 3;
        let swaps = self.impacts.iter().any(|m| m.swap_legs);
        for (i, b) in self.bodies.iter().enumerate() {
            let f = |s: &str| format!("bodies[{i}].{s}");
            if let Some(inertia) = &b.inertia {
                if !space3 {
                    return Err(CoreError::invalid(
                        f("inertia"),
                        "a full inertia matrix needs space 3 (planar bodies give gyration)",
                    ));
                }
                if b.gyration != 0.0 {
                    return Err(CoreError::invalid(
                        f("gyration"),
                        "give either gyration or inertia, not both",
                    ));
                }
                for (r, row) in inertia.iter().enumerate() {
                    finite3(&f("inertia"), row)?;
                    for (c, v) in row.iter().enumerate() {
                        if (v - inertia[c][r]).abs() > 1e-12 * (1.0 + v.abs()) {
                            return Err(CoreError::invalid(f("inertia"), "must be symmetric"));
                        }
                    }
                    if row[r] < 0.0 {
                        return Err(CoreError::invalid(
                            f("inertia"),
                            "moments of inertia must not be negative",
                        ));
                    }
                }
            }
            let Some(j) = &b.joint else { continue };
            let axis = j.axis.unwrap_or(PLANAR_AXIS);
            finite3(&f("joint.axis"), &axis)?;
            if !space3 && axis != PLANAR_AXIS {
                return Err(CoreError::invalid(
                    f("joint.axis"),
                    format!(
                        "a planar joint turns about {PLANAR_AXIS:?}; other axes need space 3, got {axis:?}"
                    ),
                ));
            }
            let norm = axis.iter().map(|a| a * a).sum::<f64>().sqrt();
            if (norm - 1.0).abs() > 1e-12 {
                return Err(CoreError::invalid(
                    f("joint.axis"),
                    format!("must be a unit vector, got {axis:?} (length {norm})"),
                ));
            }
            if space3 && swaps && axis != PLANAR_AXIS {
                return Err(CoreError::invalid(
                    f("joint.axis"),
                    format!(
                        "a 3-D leg swap needs the joints about {PLANAR_AXIS:?} (the legs then \
                         share heading and bank), got {axis:?}"
                    ),
                ));
            }
        }
        for (i, c) in self.contacts.iter().enumerate() {
            let f = format!("contacts[{i}].kind");
            match (&c.kind, space3) {
                (ContactKind::RollingArc, true) => {
                    return Err(CoreError::invalid(
                        f,
                        "in space 3 contacts are rolling disks (type \"rolling_disk\") or point \
                         pivots (type \"point_pivot\")",
                    ));
                }
                (ContactKind::RollingDisk { .. }, false) => {
                    return Err(CoreError::invalid(f, "a rolling disk needs space 3"));
                }
                (ContactKind::RollingDisk { steering_damping }, true) => {
                    crate::error::non_negative(
                        &format!("{f}.steering_damping"),
                        *steering_damping,
                    )?;
                }
                (ContactKind::RollingArc, false) => {}
                (ContactKind::PointPivot, _) => {
                    if c.radius != 0.0 {
                        return Err(CoreError::invalid(
                            format!("contacts[{i}].radius"),
                            format!("a point pivot has radius 0, got {}", c.radius),
                        ));
                    }
                }
            }
        }
        for (i, m) in self.impacts.iter().enumerate() {
            let c = self.contacts.iter().position(|c| c.name == m.contact);
            if let Some(c) = c
                && m.swap_legs
                && self.contacts[c].kind != self.contacts[stance].kind
            {
                return Err(CoreError::invalid(
                    format!("impacts[{i}].contact"),
                    format!(
                        "kind {:?} differs from the stance contact's {:?}: after the leg swap \
                         it rolls as the stance foot",
                        self.contacts[c].kind, self.contacts[stance].kind
                    ),
                ));
            }
            if space3 && !m.swap_legs {
                return Err(CoreError::invalid(
                    format!("impacts[{i}].swap_legs"),
                    "a 3-D impact swaps the legs (its contact becomes the rolling base)",
                ));
            }
            if space3 && m.release.is_some() {
                return Err(CoreError::invalid(
                    format!("impacts[{i}].release"),
                    "3-D impacts hold their joints throughout: a release rule is planar only \
                     (yet)",
                ));
            }
        }
        for (i, m) in self.modes.iter().enumerate() {
            for (j, g) in m.guards.iter().enumerate() {
                if !space3 && g.kind == GuardKind::Turned {
                    return Err(CoreError::invalid(
                        format!("modes[{i}].guards[{j}].kind"),
                        "the heading needs space 3",
                    ));
                }
            }
        }
        if space3 && !self.section.free_rates.is_empty() {
            return Err(CoreError::invalid(
                "section.free_rates",
                "3-D sections keep no held joint's rate (yet): leave it empty",
            ));
        }
        let Some(mirror) = &self.mirror else {
            return Ok(None);
        };
        if !space3 {
            return Err(CoreError::invalid(
                "mirror",
                "a left-right mirror needs space 3",
            ));
        }
        let mut bodies = Vec::with_capacity(mirror.coordinates.len());
        for (k, name) in mirror.coordinates.iter().enumerate() {
            let f = format!("mirror.coordinates[{k}]");
            let b = find(body_names, name, &f, "body")?;
            if bodies.contains(&b) {
                return Err(CoreError::invalid(f, format!("{name:?} is named twice")));
            }
            bodies.push(b);
        }
        Ok(Some(bodies))
    }

    /// Check the description and resolve its names to indices. The error
    /// names the field at fault.
    pub fn validate(&self) -> Result<Resolved, CoreError> {
        crate::error::slope(self.slope)?;
        crate::error::positive("gravity", self.gravity)?;
        if self.gravity > 1e6 {
            return Err(CoreError::invalid(
                "gravity",
                format!("must be at most 1e6 (a million g), got {}", self.gravity),
            ));
        }
        crate::error::positive("leg_length", self.leg_length)?;
        if self.space != 2 && self.space != 3 {
            return Err(CoreError::invalid(
                "space",
                format!("must be 2 (planar) or 3, got {}", self.space),
            ));
        }
        // capacity
        let nb = self.bodies.len();
        if self.space == 3 && nb > MAX_DESCRIBED_BODIES_3D {
            return Err(CoreError::invalid(
                "bodies",
                format!(
                    "a 3-D walker has at most {MAX_DESCRIBED_BODIES_3D} bodies (its state, the \
                     heading, the bank, one coordinate per body, their rates and the disk \
                     centre's (x, y), must fit MAX_DIM = {MAX_DIM}), got {nb}"
                ),
            ));
        }
        if nb < 2 && !(self.space == 3 && nb == 1) {
            return Err(CoreError::invalid(
                "bodies",
                format!(
                    "a planar walker needs at least 2 bodies (two legs), a 3-D one at least 1 \
                     (a wheel), got {nb}"
                ),
            ));
        }
        if nb > MAX_DESCRIBED_BODIES {
            return Err(CoreError::invalid(
                "bodies",
                format!(
                    "at most {MAX_DESCRIBED_BODIES} bodies (one coordinate each; the state of \
                     {} entries must fit MAX_PLANAR_STATE = {MAX_PLANAR_STATE}, the tree \
                     MAX_BODIES = {MAX_BODIES}), got {nb}",
                    2 * nb
                ),
            ));
        }
        // bodies
        let body_names = unique("bodies", self.bodies.iter().map(|b| &b.name))?;
        let mut parents = Vec::with_capacity(nb);
        let mut total_mass = 0.0;
        for (i, b) in self.bodies.iter().enumerate() {
            let f = |s: &str| format!("bodies[{i}].{s}");
            mass(&f("mass"), b.mass)?;
            length(&f("gyration"), b.gyration, self.leg_length)?;
            length3(&f("com"), &b.com, self.leg_length)?;
            total_mass += b.mass;
            for (k, pm) in b.point_masses.iter().enumerate() {
                mass(&f(&format!("point_masses[{k}].mass")), pm.mass)?;
                length3(
                    &f(&format!("point_masses[{k}].at")),
                    &pm.at,
                    self.leg_length,
                )?;
                total_mass += pm.mass;
            }
            match (i, &b.parent, &b.joint) {
                (0, None, None) => parents.push(0),
                (0, Some(_), _) => {
                    return Err(CoreError::invalid(
                        f("parent"),
                        "the first body is the root (the stance leg) and has no parent",
                    ));
                }
                (0, None, Some(_)) => {
                    return Err(CoreError::invalid(
                        f("joint"),
                        "the root rolls on the stance contact and has no joint",
                    ));
                }
                (_, None, _) => {
                    return Err(CoreError::invalid(
                        f("parent"),
                        "only the first body (the root) may have no parent",
                    ));
                }
                (_, Some(_), None) => {
                    return Err(CoreError::invalid(
                        f("joint"),
                        "a joint to the parent is needed",
                    ));
                }
                (_, Some(p), Some(j)) => {
                    let k = find(&body_names, p, &f("parent"), "body")?;
                    if k >= i {
                        return Err(CoreError::invalid(
                            f("parent"),
                            format!("{p:?} must be listed before {:?}", b.name),
                        ));
                    }
                    length3(&f("joint.origin"), &j.origin, self.leg_length)?;
                    crate::error::non_negative(&f("joint.stiffness"), j.stiffness)?;
                    crate::error::non_negative(&f("joint.damping"), j.damping)?;
                    parents.push(k);
                }
            }
        }
        if total_mass <= 0.0 {
            return Err(CoreError::invalid("bodies", "the walker has no mass"));
        }
        // points
        let point_names = unique("points", self.points.iter().map(|p| &p.name))?;
        let mut point_bodies = Vec::with_capacity(self.points.len());
        for (i, p) in self.points.iter().enumerate() {
            point_bodies.push(find(
                &body_names,
                &p.body,
                &format!("points[{i}].body"),
                "body",
            )?);
            length3(&format!("points[{i}].local"), &p.local, self.leg_length)?;
        }
        // contacts
        let contact_names = unique("contacts", self.contacts.iter().map(|c| &c.name))?;
        let mut contacts = Vec::with_capacity(self.contacts.len());
        for (i, c) in self.contacts.iter().enumerate() {
            let body = find(&body_names, &c.body, &format!("contacts[{i}].body"), "body")?;
            let centre = find(
                &point_names,
                &c.centre,
                &format!("contacts[{i}].centre"),
                "point",
            )?;
            if point_bodies[centre] != body {
                return Err(CoreError::invalid(
                    format!("contacts[{i}].centre"),
                    format!("point {:?} is not on body {:?}", c.centre, c.body),
                ));
            }
            length(&format!("contacts[{i}].radius"), c.radius, self.leg_length)?;
            contacts.push((body, centre));
        }
        let stance = find(&contact_names, &self.stance, "stance", "contact")?;
        let (sb, sc) = contacts[stance];
        if sb != 0 {
            return Err(CoreError::invalid(
                "stance",
                format!(
                    "contact {:?} must be on the root body {:?}",
                    self.stance, self.bodies[0].name
                ),
            ));
        }
        if self.points[sc].local != [0.0; 3] {
            return Err(CoreError::invalid(
                "stance",
                format!(
                    "the centre of contact {:?} must be the root's origin (0, 0, 0)",
                    self.stance
                ),
            ));
        }
        let stance_radius = self.contacts[stance].radius;
        let held_in = |m: &ModeSpec, joint: &str| m.held.iter().any(|h| h.joint == joint);
        let joint_body = |name: &str, field: &str| -> Result<usize, CoreError> {
            let b = find(&body_names, name, field, "body")?;
            if b == 0 {
                return Err(CoreError::invalid(
                    field,
                    format!("{name:?} is the root: it has no joint"),
                ));
            }
            Ok(b)
        };
        // impacts
        let impact_names = unique("impacts", self.impacts.iter().map(|m| &m.name))?;
        for (i, m) in self.impacts.iter().enumerate() {
            let field = format!("impacts[{i}].contact");
            let c = find(&contact_names, &m.contact, &field, "contact")?;
            if c == stance {
                return Err(CoreError::invalid(
                    field,
                    "the stance contact is already on the ground",
                ));
            }
            for (k, h) in m.held.iter().enumerate() {
                joint_body(h, &format!("impacts[{i}].held[{k}]"))?;
                if m.held[..k].contains(h) {
                    return Err(CoreError::invalid(
                        format!("impacts[{i}].held[{k}]"),
                        format!("{h:?} is held twice"),
                    ));
                }
            }
            if let Some(rel) = &m.release {
                if !m.held.contains(&rel.joint) {
                    return Err(CoreError::invalid(
                        format!("impacts[{i}].release.joint"),
                        format!("{:?} is not held through the impact", rel.joint),
                    ));
                }
                if rel.sign != 1.0 && rel.sign != -1.0 {
                    return Err(CoreError::invalid(
                        format!("impacts[{i}].release.sign"),
                        format!("must be 1 or -1, got {}", rel.sign),
                    ));
                }
            }
            if m.swap_legs && self.contacts[c].radius != stance_radius {
                return Err(CoreError::invalid(
                    field,
                    format!(
                        "radius {} differs from the stance contact's {stance_radius}: after the \
                         leg swap it rolls as the stance foot",
                        self.contacts[c].radius
                    ),
                ));
            }
        }
        // modes
        let mode_names = unique("modes", self.modes.iter().map(|m| &m.name))?;
        if mode_names.is_empty() {
            return Err(CoreError::invalid("modes", "at least one mode is needed"));
        }
        for (i, m) in self.modes.iter().enumerate() {
            for (k, h) in m.held.iter().enumerate() {
                let f = format!("modes[{i}].held[{k}]");
                joint_body(&h.joint, &format!("{f}.joint"))?;
                if m.held[..k].iter().any(|o| o.joint == h.joint) {
                    return Err(CoreError::invalid(
                        format!("{f}.joint"),
                        format!("{:?} is held twice", h.joint),
                    ));
                }
                crate::error::finite(&format!("{f}.angle"), h.angle)?;
            }
            unique(
                &format!("modes[{i}].guards"),
                m.guards.iter().map(|g| &g.name),
            )?;
            for (j, g) in m.guards.iter().enumerate() {
                let f = |s: &str| format!("modes[{i}].guards[{j}].{s}");
                match &g.kind {
                    GuardKind::ContactHeight { contact } => {
                        find(&contact_names, contact, &f("kind.contact"), "contact")?;
                    }
                    GuardKind::PointHeight { point } => {
                        find(&point_names, point, &f("kind.point"), "point")?;
                    }
                    GuardKind::JointAtStop { joint, stop } => {
                        joint_body(joint, &f("kind.joint"))?;
                        if held_in(m, joint) {
                            return Err(CoreError::invalid(
                                f("kind.joint"),
                                format!("{joint:?} is held in this mode: it cannot reach a stop"),
                            ));
                        }
                        crate::error::finite(&f("kind.stop"), *stop)?;
                    }
                    GuardKind::HoldingTorque { joint, sign } => {
                        joint_body(joint, &f("kind.joint"))?;
                        if !held_in(m, joint) {
                            return Err(CoreError::invalid(
                                f("kind.joint"),
                                format!("{joint:?} is not held in this mode: nothing holds it"),
                            ));
                        }
                        if *sign != 1.0 && *sign != -1.0 {
                            return Err(CoreError::invalid(
                                f("kind.sign"),
                                format!("must be 1 or -1, got {sign}"),
                            ));
                        }
                    }
                    GuardKind::Turned => {}
                }
                for (k, a) in g.accept.iter().enumerate() {
                    find(
                        &point_names,
                        &a.point,
                        &f(&format!("accept[{k}].point")),
                        "point",
                    )?;
                    find(&point_names, &a.of, &f(&format!("accept[{k}].of")), "point")?;
                }
                match &g.outcome {
                    GuardOutcome::Impact { impact } => {
                        find(&impact_names, impact, &f("outcome.impact"), "impact")?;
                    }
                    GuardOutcome::Fall { reason } => {
                        if reason.is_empty() {
                            return Err(CoreError::invalid(
                                f("outcome.reason"),
                                "must not be empty",
                            ));
                        }
                    }
                    GuardOutcome::Continue { mode, lock } => {
                        let t = find(&mode_names, mode, &f("outcome.mode"), "mode")?;
                        if t == i {
                            return Err(CoreError::invalid(
                                f("outcome.mode"),
                                format!("{mode:?} is this mode: name the mode the step goes on in"),
                            ));
                        }
                        let target = &self.modes[t];
                        match lock {
                            Some(joint) => {
                                joint_body(joint, &f("outcome.lock"))?;
                                if held_in(m, joint) {
                                    return Err(CoreError::invalid(
                                        f("outcome.lock"),
                                        format!("{joint:?} is already held in this mode"),
                                    ));
                                }
                                if !held_in(target, joint) {
                                    return Err(CoreError::invalid(
                                        f("outcome.lock"),
                                        format!("mode {mode:?} does not hold {joint:?}"),
                                    ));
                                }
                                // the rest held alike in both modes
                                let same = m.held.iter().all(|h| target.held.contains(h))
                                    && target.held.len() == m.held.len() + 1;
                                if !same {
                                    return Err(CoreError::invalid(
                                        f("outcome.mode"),
                                        format!(
                                            "mode {mode:?} must hold what this mode holds, and {joint:?}"
                                        ),
                                    ));
                                }
                            }
                            None => {
                                // no impact: every joint the target holds is held here too
                                if !target.held.iter().all(|h| m.held.contains(h)) {
                                    return Err(CoreError::invalid(
                                        f("outcome.mode"),
                                        format!(
                                            "mode {mode:?} holds a joint this mode leaves free \
                                             (without a lock the state may not satisfy it)"
                                        ),
                                    ));
                                }
                            }
                        }
                    }
                }
            }
        }
        let initial_mode = find(&mode_names, &self.initial_mode, "initial_mode", "mode")?;
        // leg swap: a signed permutation of the coordinates
        if self.swap.len() != nb {
            return Err(CoreError::invalid(
                "swap",
                format!(
                    "must have one entry per body ({nb}), got {}",
                    self.swap.len()
                ),
            ));
        }
        let mut swap = Vec::with_capacity(nb);
        for (i, e) in self.swap.iter().enumerate() {
            let from = find(&body_names, &e.from, &format!("swap[{i}].from"), "body")?;
            if swap.iter().any(|&(k, _)| k == from) {
                return Err(CoreError::invalid(
                    format!("swap[{i}].from"),
                    format!(
                        "{:?} is used twice (the swap must be a permutation)",
                        e.from
                    ),
                ));
            }
            if e.sign != 1.0 && e.sign != -1.0 {
                return Err(CoreError::invalid(
                    format!("swap[{i}].sign"),
                    format!("must be 1 or -1, got {}", e.sign),
                ));
            }
            crate::error::finite(&format!("swap[{i}].shift"), e.shift)?;
            swap.push((from, e.sign));
        }
        // an impact that swaps the legs pivots on the body the swap makes the root
        for (i, m) in self.impacts.iter().enumerate() {
            let c = find(&contact_names, &m.contact, "impacts", "contact")?;
            if m.swap_legs && contacts[c].0 != swap[0].0 {
                return Err(CoreError::invalid(
                    format!("impacts[{i}].contact"),
                    format!(
                        "{:?} is on {:?}, but the leg swap makes {:?} the new stance body",
                        m.contact, self.contacts[c].body, self.swap[0].from
                    ),
                ));
            }
        }
        // section
        let sc = find(
            &contact_names,
            &self.section.contact,
            "section.contact",
            "contact",
        )?;
        if sc == stance {
            return Err(CoreError::invalid(
                "section.contact",
                "the stance contact is always on the ground; name the other foot",
            ));
        }
        let removes = find(
            &body_names,
            &self.section.removes,
            "section.removes",
            "body",
        )?;
        // (a 3-D section contact on the root itself, a wheel's last spoke,
        // fixes the root's pitch)
        if removes == 0 && !(self.space == 3 && contacts[sc].0 == 0) {
            return Err(CoreError::invalid(
                "section.removes",
                "the stance angle stays a section coordinate; name the swing body",
            ));
        }
        if self.modes[initial_mode]
            .held
            .iter()
            .any(|h| h.joint == self.section.removes)
        {
            return Err(CoreError::invalid(
                "section.removes",
                format!(
                    "{:?} is held in the initial mode: its angle is not free to meet the ground",
                    self.section.removes
                ),
            ));
        }
        let mut free_rates = Vec::with_capacity(self.section.free_rates.len());
        for (k, j) in self.section.free_rates.iter().enumerate() {
            let f = format!("section.free_rates[{k}]");
            let b = joint_body(j, &f)?;
            let init = &self.modes[initial_mode];
            if !held_in(init, j) {
                return Err(CoreError::invalid(
                    f,
                    format!("{j:?} is not held in the initial mode (its rate is free anyway)"),
                ));
            }
            // the unlocking guard and, in the mode it leads to, the stop's guard
            let found = init.guards.iter().find_map(|g| match &g.outcome {
                GuardOutcome::Continue { mode, lock: None } => {
                    let t = mode_names
                        .iter()
                        .position(|n| n.as_str() == mode.as_str())?;
                    let target = &self.modes[t];
                    if held_in(target, j) {
                        return None;
                    }
                    target
                        .guards
                        .iter()
                        .find_map(|h| match (&h.kind, &h.outcome) {
                            (
                                GuardKind::JointAtStop { joint, .. },
                                GuardOutcome::Continue { lock: Some(l), .. },
                            ) if joint == j && l == j => Some((t, h.direction)),
                            _ => None,
                        })
                }
                _ => None,
            });
            let Some((t, direction)) = found else {
                return Err(CoreError::invalid(
                    f,
                    format!(
                        "the initial mode needs a guard unlocking {j:?} (a mode change without \
                         lock) to a mode whose guard at its stop locks it"
                    ),
                ));
            };
            free_rates.push((b, t, direction));
        }
        // the section contact must move with the removed angle
        let mut b = contacts[sc].0;
        while b != removes && b != 0 {
            b = parents[b];
        }
        if b != removes {
            return Err(CoreError::invalid(
                "section.removes",
                format!(
                    "contact {:?} is not carried by body {:?}: its height does not fix that angle",
                    self.section.contact, self.section.removes
                ),
            ));
        }
        let mirror = self.check_space(&body_names, stance)?;
        Ok(Resolved {
            parents,
            point_bodies,
            contacts,
            stance,
            initial_mode,
            swap,
            swap_shift: self.swap.iter().map(|e| e.shift).collect(),
            section: (sc, removes),
            free_rates,
            mirror,
        })
    }
}
