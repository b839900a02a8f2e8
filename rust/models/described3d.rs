//! A 3-D walker run from its [`Description`] (`space = 3`).
//!
//! [`DescribedWalker3D::new`] validates the description and compiles it
//! once: the bodies (one, a wheel, up to four, a kneed walker) into a
//! multibody [`Tree`] on a
//! rolling disk (the stance contact: heading psi, bank phi, the root's
//! pitch; a point pivot is a disk of radius 0, a ball joint with the slope),
//! the coordinates into a
//! [`CoordinateMap`] (the heading, the bank, the root's pitch, then each
//! joint's angle as a body's coordinate less its parent's), and, when the
//! tree is a leg pair hinged on the root's axle, its equations of motion
//! into the [`BankedForm`] (chosen automatically; otherwise the recursive
//! passes). Then every quantity of [`HybridModel`] comes from the
//! multibody core:
//!
//! - vector field: the banked form, or recursive Newton-Euler and the
//!   composite-rigid-body mass matrix in the ground frame; the stance disk
//!   centre's (x, y) from its rolling velocity;
//! - guards: a disk contact's lowest point over the slope (its centre's
//!   height less R times the horizontal part of the disk's normal), a named
//!   point's height, a joint's relative angle less its stop, the cosine of
//!   the heading ("turned");
//! - acceptance: a point ahead of another along the walker's heading;
//! - impacts: the plastic no-slip contact of a disk in extended (free-base)
//!   coordinates by one KKT solve; the new stance body's heading, bank and
//!   pitch rates from its angular velocity; the leg swap (a signed
//!   permutation of the bodies' coordinates), then the left-right mirror
//!   (heading, bank, the named coordinates, their rates and the centre's y
//!   change sign); a swap's shift relabels the root's frame (a rimless
//!   wheel's next spoke becomes the stance spoke);
//! - held joints: a mode holding joints runs in its own coordinates (the
//!   heading, the bank and the free bodies' pitches; each held joint's
//!   relative angle fixed; the state keeps every angle and rate, a held
//!   body's its parent's) by the recursive passes; a joint lock
//!   (kneestrike, `Continue { lock }`) is plastic, the joint's impulse the
//!   only one in the mode's coordinates (one KKT solve); heelstrike holds
//!   the listed joints through the impact (one row each in the extended
//!   KKT solve); a holding-torque guard is the held joint's load from the
//!   backward pass at the mode's accelerations. No release rule or section
//!   free rates in 3-D (yet);
//! - lift: Newton on the section contact's lowest point for the removed
//!   coordinate (the joints held on the section following their parents);
//!   project: the rest (the held joints' angles and rates left out);
//! - every Jacobian from dual numbers (the vector field's, with the banked
//!   form, with the accelerations held: one plain factorisation of M and
//!   one dual pass of the residual M a + h; the lift's by the implicit
//!   function theorem).
//!
//! The state: the coordinates (heading, bank, one per body), their rates,
//! then the stance disk centre's position (x, y) along the slope (for
//! energies and drawing; the dynamics do not depend on it). The section
//! state (the stride's input and output) leaves the position out.
//!
//! [`walker3d`] writes McGeer's 3-D walker ([`Walker3DParams`]) as a
//! description; `tests/rust_described3d_reference.rs` checks it against
//! values recorded from the hand-written walker it replaced.
//! [`kneed_walker3d`] writes the kneed 3-D walker (four bodies, knees with
//! stops); `tests/rust_described3d_kneed.rs` checks it against the
//! straight-legged one with its knees held.

#![allow(clippy::needless_range_loop)]

pub mod reports;

use crate::description::{
    Ahead, BodySpec, ContactKind, ContactSpec, Description, GuardKind, GuardOutcome, GuardSpec,
    ImpactSpec, JointSpec, MirrorSpec, ModeSpec, PLANAR_AXIS, PointMass, PointSpec, SectionSpec,
    SwapEntry,
};
use crate::dual::{
    Dual, Real, factor_spd, factor_spd_n, solve_spd, solve3, substitute_spd, substitute_spd_n,
    tangent,
};
use crate::error::CoreError;
use crate::hybrid::{Direction, Guard, HybridModel, Name, Transition};
use crate::models::described::{knee_modes, section_root, settled_mode};
use crate::models::walker3d::{Leg3D, Walker3DParams};
use crate::multibody::banked_form::BankedForm;
use crate::multibody::banked_tree::BankedTree;
use crate::multibody::dynamics::{Pose, chain_point, equations_of_motion, spring_energy};
use crate::multibody::impact::{contact_rows, extended_mass, free_tree, solve_impact};
use crate::multibody::tree::{BaseKind, Body, CoordinateMap, Joint, MAX_VARS, Tree};
use crate::multibody::{C3, Geometry, Space};

/// Most coordinates of a 3-D description: heading, bank and one per body;
/// the state must fit `MAX_DIM` (see
/// [`crate::description::MAX_DESCRIBED_BODIES_3D`]).
const NC: usize = 2 + crate::description::MAX_DESCRIBED_BODIES_3D;
/// Most entries of the state on the section (coordinates and rates).
const NS: usize = 2 * NC;
/// Most entries of the internal state (with the disk centre's position).
const NX: usize = NS + 2;
/// Most extended (free-base) velocities: the root's linear and angular, one
/// per joint.
const NE: usize = 6 + NC - 3;

/// Run `$body` with the const `$K` equal to the section state's size `$ns`
/// (2 nc: 6, 8, 10 or 12; validated at construction).
macro_rules! with_ns {
    ($ns:expr, $K:ident => $body:expr) => {
        with_const!($ns, $K in [6, 8, 10, 12] => $body)
    };
}

/// A point fixed on a body: (body, body-frame position).
type Fixed = (usize, C3);

#[derive(Clone, Debug)]
enum GuardFn {
    /// The lowest point of a disk contact (centre, radius) over the slope.
    Disk { centre: Fixed, radius: f64 },
    /// A named point's height.
    Point(Fixed),
    /// A joint's relative angle (coordinates) less its stop.
    Stop {
        joint: usize,
        parent: usize,
        stop: f64,
    },
    /// cos(heading).
    Turned,
    /// The signed torque holding a held joint (the mode's, by body), its
    /// spring and damper taken out.
    Torque {
        joint: usize,
        sign: f64,
        stiffness: f64,
        damping: f64,
    },
}

#[derive(Clone, Debug)]
struct CompiledGuard {
    f: GuardFn,
    accept: Vec<(Fixed, Fixed)>,
    transition: Transition,
    /// The impact it applies (by index), if any.
    impact: Option<usize>,
    /// The body whose joint it locks (kneestrike), if any.
    lock: Option<usize>,
}

#[derive(Clone, Debug)]
struct CompiledMode {
    guards: Vec<Guard>,
    specs: Vec<CompiledGuard>,
    /// The joints the mode holds and its own coordinates (None: it holds
    /// none, the walker's coordinates).
    held: Option<HeldMode>,
}

/// A mode holding joints: each held joint's relative angle fixed, the
/// mode's coordinates the heading, the bank and the free bodies' pitches.
#[derive(Clone, Debug)]
struct HeldMode {
    /// Per body: the relative angle its joint is held at (None: free).
    held: Vec<Option<f64>>,
    /// The state coordinates that are the mode's (0, 1, then 2 + each free
    /// body), in order.
    ind: Vec<usize>,
    /// Joint variables from the mode's coordinates.
    map: CoordinateMap,
    /// The mode's vector field in the banked frame (None: the recursive
    /// passes).
    form: Option<BankedTree>,
    /// (held body, its parent), parents first.
    follows: Vec<(usize, usize)>,
}

/// A compiled impact: the new stance disk (centre, radius) and the bodies
/// whose joints it holds.
#[derive(Clone, Debug)]
struct CompiledImpact {
    centre: Fixed,
    radius: f64,
    held: Vec<usize>,
}

/// A 3-D walker run from its [`Description`] (see the module doc).
#[derive(Clone, Debug)]
pub struct DescribedWalker3D {
    description: Description,
    tree: Tree,
    free: Tree,
    map: CoordinateMap,
    /// The vector field's fast path (None: the banked tree or the
    /// recursive passes).
    form: Option<BankedForm>,
    /// The general fast path when the two-body one does not apply (None:
    /// the recursive passes).
    tree_form: Option<BankedTree>,
    /// Every joint turns about its parent's y axis: all bodies share the
    /// heading and bank, and a disk's normal is the banked y axis.
    shared_bank: bool,
    gravity: C3,
    /// Radius of the stance disk (0: a point pivot).
    radius: f64,
    /// Coordinates (heading, bank, one per body), the section state's
    /// entries (`2 nc`), the internal state's (`2 nc + 2`) and the extended
    /// velocities (`nc + 3`).
    nc: usize,
    ns: usize,
    nx: usize,
    ne: usize,
    parents: Vec<usize>,
    modes: Vec<CompiledMode>,
    initial_mode: usize,
    impacts: Vec<CompiledImpact>,
    /// (old body, sign) per new body.
    swap: Vec<(usize, f64)>,
    /// The shift added to each new body's angle by the swap.
    shift: Vec<f64>,
    /// The bodies whose coordinates the mirror turns (None: no mirror).
    mirror: Option<Vec<usize>>,
    section_centre: Fixed,
    section_radius: f64,
    /// The state entry the section removes.
    removed: usize,
    /// The joints held on the section (the initial mode's), per body.
    section_held: Vec<Option<f64>>,
    /// The state entries the section keeps.
    kept: Vec<usize>,
}

/// The index of the item called `name` (validated: it is there).
fn named<T>(items: &[T], name: &str, key: impl Fn(&T) -> &String, what: &str) -> usize {
    items
        .iter()
        .position(|item| key(item) == name)
        .unwrap_or_else(|| unreachable!("validated: a {what} called {name:?}"))
}

/// Solve the n x n symmetric positive definite system (n = 1 to [`NC`]) in
/// place; false if it is not positive definite.
fn solve_n<T: Real>(n: usize, m: &mut [T], b: &mut [T]) -> bool {
    match n {
        1 => solve_spd::<T, 1>(m, b),
        2 => solve_spd::<T, 2>(m, b),
        3 => solve_spd::<T, 3>(m, b),
        4 => solve_spd::<T, 4>(m, b),
        5 => solve_spd::<T, 5>(m, b),
        6 => solve_spd::<T, 6>(m, b),
        _ => unreachable!("validated: at most {NC} coordinates"),
    }
}

fn sub3<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

// ----- held joints (modes holding joints, the joint lock) -----------------

/// The held joints of mode `m` compiled (None: it holds none): the mode's
/// coordinates are the heading, the bank and the free bodies' pitches; a
/// held joint's variable is its angle, a free joint's its body's pitch less
/// its nearest free ancestor's less the held angles between.
fn held_mode(
    parents: &[usize],
    m: &ModeSpec,
    body_index: impl Fn(&str) -> usize,
) -> Option<HeldMode> {
    if m.held.is_empty() {
        return None;
    }
    let nb = parents.len();
    let mut held = vec![None; nb];
    for h in &m.held {
        held[body_index(&h.joint)] = Some(h.angle);
    }
    let ind: Vec<usize> = [0, 1]
        .into_iter()
        .chain((0..nb).filter(|&i| held[i].is_none()).map(|i| 2 + i))
        .collect();
    let pos = |c: usize| {
        ind.iter()
            .position(|&j| j == c)
            .unwrap_or_else(|| unreachable!("a free coordinate"))
    };
    let mut map = CoordinateMap::new(nb + 2, ind.len());
    map.set(0, &[(0, 1.0)], 0.0)
        .set(1, &[(1, 1.0)], 0.0)
        .set(2, &[(pos(2), 1.0)], 0.0);
    for i in 1..nb {
        match held[i] {
            Some(a) => {
                map.set(2 + i, &[], a);
            }
            None => {
                let mut p = parents[i];
                let mut off = 0.0;
                while let Some(a) = held[p] {
                    off += a;
                    p = parents[p];
                }
                map.set(2 + i, &[(pos(2 + i), 1.0), (pos(2 + p), -1.0)], -off);
            }
        }
    }
    let follows = (1..nb)
        .filter(|&i| held[i].is_some())
        .map(|i| (i, parents[i]))
        .collect();
    Some(HeldMode {
        held,
        ind,
        map,
        form: None,
        follows,
    })
}

impl DescribedWalker3D {
    /// Validate `description` (a 3-D one) and compile it, the banked form
    /// chosen when it applies.
    pub fn new(description: Description) -> Result<Self, CoreError> {
        Self::build(description, true)
    }

    /// [`Self::new`] without the banked form: the vector field and the
    /// heights by the recursive passes (for the agreement tests).
    pub fn recursive(description: Description) -> Result<Self, CoreError> {
        Self::build(description, false)
    }

    fn build(description: Description, fast: bool) -> Result<Self, CoreError> {
        let r = description.validate()?;
        let d = &description;
        if !d.is_3d() {
            return Err(CoreError::invalid(
                "space",
                "a planar description: DescribedWalker runs it",
            ));
        }
        let nb = d.bodies.len();
        let nc = nb + 2;
        let stance = &d.contacts[r.stance];
        let radius = stance.radius;
        let steering_damping = match stance.kind {
            ContactKind::RollingDisk { steering_damping } => steering_damping,
            // a ball joint: a disk of radius 0 whose centre cannot move
            ContactKind::PointPivot => 0.0,
            ContactKind::RollingArc => unreachable!("validated: 3-D contacts are disks"),
        };
        let body = |b: &BodySpec| {
            let mut body = Body::segment("described body", b.mass, b.gyration, b.com);
            if let Some(i) = b.inertia {
                body.inertia = i;
            }
            for pm in &b.point_masses {
                body.add_point_mass(pm.mass, pm.at);
            }
            body
        };
        let mut tree = Tree::new(
            BaseKind::RollingDisk {
                radius,
                steering_damping,
            },
            body(&d.bodies[0]),
        );
        let mut shared_bank = true;
        for (i, b) in d.bodies.iter().enumerate().skip(1) {
            let Some(j) = b.joint.as_ref() else {
                unreachable!("validated: a joint")
            };
            let axis = j.axis.unwrap_or(PLANAR_AXIS);
            shared_bank &= axis == PLANAR_AXIS;
            tree.add(
                r.parents[i],
                Joint::revolute(j.origin, axis).with_spring(j.stiffness, j.damping),
                body(b),
            );
        }
        // s = (psi, phi, theta_root, then each joint: q_i - q_parent(i))
        let mut map = CoordinateMap::new(nc, nc);
        map.set(0, &[(0, 1.0)], 0.0)
            .set(1, &[(1, 1.0)], 0.0)
            .set(2, &[(2, 1.0)], 0.0);
        for i in 1..nb {
            map.set(2 + i, &[(2 + i, 1.0), (2 + r.parents[i], -1.0)], 0.0);
        }
        let form = if fast {
            BankedForm::compile(&tree, &map)
        } else {
            None
        };
        let tree_form = if fast && form.is_none() {
            BankedTree::compile(&tree, &map)
        } else {
            None
        };
        let fixed = |point: usize| (r.point_bodies[point], d.points[point].local);
        let point_index = |name: &str| named(&d.points, name, |p| &p.name, "point");
        let contact_index = |name: &str| named(&d.contacts, name, |c| &c.name, "contact");
        let impact_index = |name: &str| named(&d.impacts, name, |m| &m.name, "impact");
        let body_index = |name: &str| named(&d.bodies, name, |b| &b.name, "body");
        let mode_index = |name: &str| named(&d.modes, name, |m| &m.name, "mode");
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
                        kind: Name::from(g.name.as_str()),
                    });
                    let f = match &g.kind {
                        GuardKind::ContactHeight { contact } => {
                            let c = contact_index(contact);
                            GuardFn::Disk {
                                centre: fixed(r.contacts[c].1),
                                radius: d.contacts[c].radius,
                            }
                        }
                        GuardKind::PointHeight { point } => {
                            GuardFn::Point(fixed(point_index(point)))
                        }
                        GuardKind::JointAtStop { joint, stop } => {
                            let j = body_index(joint);
                            GuardFn::Stop {
                                joint: j,
                                parent: r.parents[j],
                                stop: *stop,
                            }
                        }
                        GuardKind::Turned => GuardFn::Turned,
                        GuardKind::HoldingTorque { joint, sign } => {
                            let j = body_index(joint);
                            let spec = d.bodies[j]
                                .joint
                                .as_ref()
                                .unwrap_or_else(|| unreachable!("validated: a joint"));
                            GuardFn::Torque {
                                joint: j,
                                sign: *sign,
                                stiffness: spec.stiffness,
                                damping: spec.damping,
                            }
                        }
                    };
                    let (transition, impact, lock) = match &g.outcome {
                        GuardOutcome::Impact { impact } => {
                            (Transition::EndStride, Some(impact_index(impact)), None)
                        }
                        GuardOutcome::Fall { reason } => {
                            (Transition::Fall(Name::from(reason.as_str())), None, None)
                        }
                        GuardOutcome::Continue { mode, lock } => (
                            Transition::Continue {
                                mode: mode_index(mode),
                            },
                            None,
                            lock.as_deref().map(body_index),
                        ),
                    };
                    specs.push(CompiledGuard {
                        f,
                        accept: g
                            .accept
                            .iter()
                            .map(|a| (fixed(point_index(&a.point)), fixed(point_index(&a.of))))
                            .collect(),
                        transition,
                        impact,
                        lock,
                    });
                }
                let mut held = held_mode(&r.parents, m, body_index);
                if let Some(h) = held.as_mut().filter(|_| fast) {
                    h.form = BankedTree::compile(&tree, &h.map);
                }
                CompiledMode {
                    guards,
                    specs,
                    held,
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
                    held: m.held.iter().map(|h| body_index(h)).collect(),
                }
            })
            .collect();
        let (sc, removes) = r.section;
        let removed = 2 + removes;
        let ns = 2 * nc;
        let modes: Vec<CompiledMode> = modes;
        let section_held = match &modes[r.initial_mode].held {
            Some(h) => h.held.clone(),
            None => vec![None; nb],
        };
        // the section keeps every entry but the removed angle and the held
        // joints' angles and rates (they follow their parents)
        let kept = (0..ns)
            .filter(|&i| {
                let b = if i >= nc { i - nc } else { i };
                i != removed && (b < 2 || section_held[b - 2].is_none())
            })
            .collect();
        let (gs, gc) = d.slope.sin_cos();
        Ok(DescribedWalker3D {
            free: free_tree::<Space, f64>(&tree),
            tree,
            map,
            form,
            tree_form,
            shared_bank,
            gravity: [d.gravity * gs, 0.0, -d.gravity * gc],
            radius,
            nc,
            ns,
            nx: ns + 2,
            ne: nc + 3,
            parents: r.parents,
            modes,
            initial_mode: r.initial_mode,
            impacts,
            swap: r.swap,
            shift: r.swap_shift,
            mirror: r.mirror,
            section_centre: fixed(r.contacts[sc].1),
            section_radius: d.contacts[sc].radius,
            removed,
            section_held,
            kept,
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

    /// Whether the vector field runs on the banked form.
    pub fn has_banked_form(&self) -> bool {
        self.form.is_some()
    }

    /// The path the vector field of `mode` runs on: "banked form" (a leg
    /// pair on a disk), "banked tree" (any tree with one bank, held joints
    /// welded) or "recursive passes".
    pub fn vector_field_path(&self, mode: usize) -> &'static str {
        let tree = match &self.modes[mode].held {
            Some(h) => h.form.is_some(),
            None if self.form.is_some() => return "banked form",
            None => self.tree_form.is_some(),
        };
        if tree {
            "banked tree"
        } else {
            "recursive passes"
        }
    }

    // ----- the multibody core on this walker -------------------------------

    /// The pose at state `x` (the disk centre at (x[8], x[9]) when the
    /// state has them, else over the origin).
    fn pose<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> Pose<'_, Space, T> {
        let (nc, ns) = (self.nc, self.ns);
        let s = self.map.apply(&x[..nc], true);
        let (cx, cy) = if x.len() >= self.nx {
            (x[ns], x[ns + 1])
        } else {
            (T::cst(0.0), T::cst(0.0))
        };
        Pose::<Space, T>::new(&self.tree, &s, [cx, cy, x[1].cos() * self.radius])
    }

    /// A fixed point's world position, the disk centre over the origin.
    fn point_at<T: Real + Send + Sync + 'static>(&self, x: &[T], p: &Fixed) -> [T; 3] {
        let s = self.map.apply(&x[..self.nc], true);
        let zero = T::cst(0.0);
        chain_point::<Space, T>(
            &self.tree,
            &s,
            [zero, zero, x[1].cos() * self.radius],
            p.0,
            &p.1,
        )
    }

    /// The height of a fixed point over the slope.
    fn height<T: Real + Send + Sync + 'static>(&self, x: &[T], p: &Fixed) -> T {
        match &self.form {
            Some(f) => f.height(&x[..self.nc], p.0, &p.1),
            None => self.point_at(x, p)[2],
        }
    }

    /// R times the unit vector from a disk's lowest point to its centre (on
    /// body `body`): the banked normal when the bodies share the bank, else
    /// the slope normal less its part along the disk's axis, normalised.
    fn disk_up<T: Real + Send + Sync + 'static>(
        &self,
        pose: &Pose<'_, Space, T>,
        x: &[T],
        body: usize,
        radius: f64,
    ) -> [T; 3] {
        let r = T::cst(radius);
        if self.shared_bank {
            let (sp, cp) = x[0].sin_cos();
            let (sf, cf) = x[1].sin_cos();
            [sp * sf * r, -(cp * sf) * r, cf * r]
        } else {
            let n = Space::rotate_w(&pose.rot[body], &[0.0, 1.0, 0.0]);
            let k = n[2];
            let u = [-(k * n[0]), -(k * n[1]), T::cst(1.0) - k * n[2]];
            let norm = (u[0] * u[0] + u[1] * u[1] + u[2] * u[2]).sqrt();
            let f = r / norm;
            [u[0] * f, u[1] * f, u[2] * f]
        }
    }

    /// The height over the slope of a disk's lowest point (centre, radius).
    fn disk_height<T: Real + Send + Sync + 'static>(
        &self,
        x: &[T],
        centre: &Fixed,
        radius: f64,
    ) -> T {
        if self.shared_bank {
            // the disk's normal is the banked y axis: its lowest point is
            // R cos(phi) below its centre
            self.height(x, centre) - x[1].cos() * radius
        } else {
            let pose = self.pose(x);
            let c = pose.point(centre.0, &centre.1);
            let up = self.disk_up(&pose, x, centre.0, radius);
            c[2] - up[2]
        }
    }

    fn rhs_banked<T: Real + Send + Sync + 'static>(
        &self,
        form: &BankedForm,
        x: &[T],
        dx: &mut [T],
    ) {
        let zero = T::cst(0.0);
        let mut m = [zero; 16];
        let mut b = [zero; 4];
        let v = form.equations(&x[..4], &x[4..8], &self.gravity, &mut m, &mut b);
        for bi in b.iter_mut() {
            *bi = -*bi;
        }
        if !solve_spd::<T, 4>(&mut m, &mut b) {
            b = [T::cst(f64::NAN); 4];
        }
        dx[..4].copy_from_slice(&x[4..8]);
        dx[4..8].copy_from_slice(&b);
        dx[8] = v[0];
        dx[9] = v[1];
    }

    fn rhs_recursive<T: Real + Send + Sync + 'static>(&self, x: &[T], dx: &mut [T]) {
        let zero = T::cst(0.0);
        let (nc, ns) = (self.nc, self.ns);
        let pose = self.pose(x);
        let mut m = [zero; NC * NC];
        let mut h = [zero; NC];
        let g = [
            T::cst(self.gravity[0]),
            T::cst(self.gravity[1]),
            T::cst(self.gravity[2]),
        ];
        let (m, h) = (&mut m[..nc * nc], &mut h[..nc]);
        equations_of_motion(&pose, &self.map, &x[nc..ns], g, m, h);
        let mut b = [zero; NC];
        let b = &mut b[..nc];
        for (bi, hi) in b.iter_mut().zip(h.iter()) {
            *bi = -*hi;
        }
        if !solve_n(nc, m, b) {
            b.fill(T::cst(f64::NAN));
        }
        let sd = self.map.apply(&x[nc..ns], false);
        let mut v = [zero; 3];
        for k in 0..3 {
            for (i, vi) in v.iter_mut().enumerate() {
                *vi = *vi + pose.base_v[k][i] * sd[k];
            }
        }
        dx[..nc].copy_from_slice(&x[nc..ns]);
        dx[nc..ns].copy_from_slice(b);
        dx[ns] = v[0];
        dx[ns + 1] = v[1];
    }

    /// The vector field in the walker's own coordinates on the banked tree
    /// (as [`Self::rhs_recursive`]).
    fn rhs_tree<T: Real + Send + Sync + 'static>(&self, f: &BankedTree, x: &[T], dx: &mut [T]) {
        let zero = T::cst(0.0);
        let (nc, ns) = (self.nc, self.ns);
        let mut m = [zero; NC * NC];
        let mut b = [zero; NC];
        let v = f.equations(&x[..nc], &x[nc..ns], &self.gravity, &mut m, &mut b);
        let (m, b) = (&mut m[..nc * nc], &mut b[..nc]);
        for bi in b.iter_mut() {
            *bi = -*bi;
        }
        if !solve_n(nc, m, b) {
            b.fill(T::cst(f64::NAN));
        }
        dx[..nc].copy_from_slice(&x[nc..ns]);
        dx[nc..ns].copy_from_slice(b);
        dx[ns] = v[0];
        dx[ns + 1] = v[1];
    }

    fn rhs_generic<T: Real + Send + Sync + 'static>(&self, x: &[T], dx: &mut [T]) {
        match (&self.form, &self.tree_form) {
            (Some(f), _) => self.rhs_banked(f, x, dx),
            (None, Some(f)) => self.rhs_tree(f, x, dx),
            (None, None) => self.rhs_recursive(x, dx),
        }
    }

    /// The accelerations and the disk centre's velocity at internal state
    /// `x` by the recursive passes and from the banked form (None if the
    /// description compiles to none), for the agreement tests.
    pub fn accelerations_both(&self, x: &[f64]) -> (Vec<f64>, Option<Vec<f64>>) {
        let (nc, nx) = (self.nc, self.nx);
        let mut a = [0.0; NX];
        self.rhs_recursive(x, &mut a[..nx]);
        let b = self.form.as_ref().map(|f| {
            let mut b = [0.0; NX];
            self.rhs_banked(f, x, &mut b[..nx]);
            b[nc..nx].to_vec()
        });
        (a[nc..nx].to_vec(), b)
    }

    /// The banked form's tangent with the accelerations held: a = q'' from
    /// the plain M and h (M factored once), one dual pass of the residual
    /// M a + h with a fixed, seeded by `psi` (10 x 8): d a = -M^-1 d(M a + h).
    #[inline(always)]
    fn tangent_held(
        &self,
        form: &BankedForm,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        let mut m = [0.0; 16];
        let mut h = [0.0; 4];
        let trig = form.trig(&x[..4]);
        let v = form.equations_with(
            &x[..4],
            &x[4..8],
            &self.gravity,
            Some(&trig),
            &mut m,
            &mut h,
        );
        let mut a = [[-h[0]], [-h[1]], [-h[2]], [-h[3]]];
        let ok = factor_spd::<4>(&mut m);
        if ok {
            substitute_spd::<4, 1>(&m, &mut a);
        }
        let acc = [a[0][0], a[1][0], a[2][0], a[3][0]];
        let mut xd = [Dual::<8>::constant(0.0); 8];
        for i in 0..8 {
            xd[i].v = x[i];
            xd[i].d.copy_from_slice(&psi[i * 8..(i + 1) * 8]);
        }
        let (r, vd) = form.residual(&xd[..4], &xd[4..8], &acc, &self.gravity, &trig);
        let mut da = [[0.0; 8]; 4];
        for i in 0..4 {
            for (o, d) in da[i].iter_mut().zip(r[i].d) {
                *o = -d;
            }
        }
        if ok {
            substitute_spd::<4, 8>(&m, &mut da);
        } else {
            da = [[f64::NAN; 8]; 4];
        }
        dx[..4].copy_from_slice(&x[4..8]);
        dpsi[..32].copy_from_slice(&psi[32..64]);
        for i in 0..4 {
            dx[4 + i] = if ok { acc[i] } else { f64::NAN };
            dpsi[(4 + i) * 8..(5 + i) * 8].copy_from_slice(&da[i]);
        }
        dx[8] = v[0];
        dx[9] = v[1];
        dpsi[64..72].copy_from_slice(&vd[0].d);
        dpsi[72..80].copy_from_slice(&vd[1].d);
    }

    /// [`Self::tangent_held`] compiled for AVX where the processor has it
    /// (the same operations, so the same result).
    #[inline(always)]
    fn tangent_held_dispatch(
        &self,
        form: &BankedForm,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the processor has AVX (checked just above)
                unsafe { self.tangent_held_avx(form, x, psi, dx, dpsi) };
                return;
            }
        }
        self.tangent_held(form, x, psi, dx, dpsi);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn tangent_held_avx(
        &self,
        form: &BankedForm,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        self.tangent_held(form, x, psi, dx, dpsi);
    }

    /// The vector field and its derivative along the `ns` columns of `psi`
    /// (nx x ns): the held-accelerations pass with the banked form, else one
    /// dual pass through the field (the banked tree or the recursive passes).
    fn tangent_section(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        match &self.form {
            Some(f) => self.tangent_held_dispatch(f, x, psi, dx, dpsi),
            None => {
                with_ns!(self.ns, K => tangent::<K>(x, psi, dx, dpsi, |xd, o| self.rhs_generic(xd, o)))
            }
        }
    }

    /// The vector field's tangent by one dual pass through the whole field
    /// (solve included), whichever path it takes: the reference for
    /// [`HybridModel::rhs_tangent`].
    pub fn rhs_tangent_duals(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        with_ns!(self.ns, K => tangent::<K>(x, psi, dx, dpsi, |xd, o| self.rhs_generic(xd, o)))
    }

    fn guard_generic<T: Real + Send + Sync + 'static>(&self, mode: usize, id: usize, x: &[T]) -> T {
        match &self.modes[mode].specs[id].f {
            GuardFn::Disk { centre, radius } => self.disk_height(x, centre, *radius),
            GuardFn::Point(p) => self.height(x, p),
            GuardFn::Stop {
                joint,
                parent,
                stop,
            } => x[2 + *joint] - x[2 + *parent] - *stop,
            GuardFn::Turned => x[0].cos(),
            GuardFn::Torque {
                joint,
                sign,
                stiffness,
                damping,
            } => self.holding_torque(mode, *joint, (*stiffness, *damping), x) * *sign,
        }
    }

    /// The plastic impact `imp` at internal state `x`, the leg swap and the
    /// mirror into `out` (NaN if the impact is singular).
    fn impact_generic<T: Real + Send + Sync + 'static>(
        &self,
        imp: &CompiledImpact,
        x: &[T],
        out: &mut [T],
    ) {
        let zero = T::cst(0.0);
        let nan = |out: &mut [T]| {
            for o in out.iter_mut() {
                *o = T::cst(f64::NAN);
            }
        };
        let (nc, ns, ne) = (self.nc, self.ns, self.ne);
        let pose = self.pose(x);
        let ext = pose.extended(&self.free);
        let mut me = [zero; NE * NE];
        let me = &mut me[..ne * ne];
        extended_mass(&ext, me);
        let sd = self.map.apply(&x[nc..ns], false);
        let mut u = [zero; NE];
        let u = &mut u[..ne];
        pose.extended_velocity(&sd, u);
        let (cb, cl) = imp.centre;
        let centre = pose.point(cb, &cl);
        let up = self.disk_up(&pose, x, cb, imp.radius);
        // the contact's three rows, then one per joint held through it
        // (its relative rate stays zero)
        let rows = 3 + imp.held.len();
        let mut g = [zero; (3 + NC) * NE];
        let g = &mut g[..rows * ne];
        contact_rows(&ext, cb, sub3(centre, up), &mut g[..3 * ne]);
        for (r, &j) in imp.held.iter().enumerate() {
            g[(3 + r) * ne + 6 + j - 1] = T::cst(1.0);
        }
        let mut after_u = [zero; NE];
        let after_u = &mut after_u[..ne];
        let mut lam = [zero; 3 + NC];
        if !solve_impact(me, g, rows, u, after_u, &mut lam[..rows]) {
            nan(out);
            return;
        }
        let after = ext.motion(after_u);
        // the new stance body's rates: w = psi' z + phi' x' + theta' (pitch axis)
        let bw = &pose.base_w;
        let a = [
            bw[0][0], bw[1][0], bw[2][0], bw[0][1], bw[1][1], bw[2][1], bw[0][2], bw[1][2],
            bw[2][2],
        ];
        let mut rates = after.w[cb];
        if !solve3(&a, &mut rates) {
            nan(out);
            return;
        }
        // every body's coordinate rate: the new stance body's pitch rate,
        // the others along the chain by their joints' rates
        let nb = nc - 2;
        let joint_rate = |i: usize| after_u[6 + i - 1];
        let mut rate = [zero; MAX_VARS];
        let mut r0 = rates[2];
        let mut i = cb;
        while i != 0 {
            r0 = r0 - joint_rate(i);
            i = self.parents[i];
        }
        rate[0] = r0;
        for i in 1..nb {
            rate[i] = if i == cb {
                rates[2]
            } else {
                rate[self.parents[i]] + joint_rate(i)
            };
        }
        // the leg swap (heading and bank stay; a shift relabels a frame)
        out[0] = x[0];
        out[1] = x[1];
        out[nc] = rates[0];
        out[nc + 1] = rates[1];
        for i in 0..nb {
            let (from, sign) = self.swap[i];
            out[2 + i] = x[2 + from] * sign + self.shift[i];
            out[nc + 2 + i] = rate[from] * sign;
        }
        out[ns] = centre[0];
        out[ns + 1] = centre[1];
        // the left-right mirror
        if let Some(bodies) = &self.mirror {
            for k in [0, 1, nc, nc + 1, ns + 1] {
                out[k] = -out[k];
            }
            for &b in bodies {
                out[2 + b] = -out[2 + b];
                out[nc + 2 + b] = -out[nc + 2 + b];
            }
        }
    }

    // ----- held joints ------------------------------------------------------

    /// The vector field in a mode holding joints, by the recursive passes in
    /// the mode's coordinates: the mode's k x k equations M a + h = 0 for
    /// the free coordinates' accelerations; a held body's pitch follows its
    /// parent's (so does its acceleration); the disk centre as
    /// [`Self::rhs_recursive`].
    fn rhs_held<T: Real + Send + Sync + 'static>(&self, hm: &HeldMode, x: &[T], dx: &mut [T]) {
        if let Some(f) = &hm.form {
            self.rhs_held_tree(hm, f, x, dx);
            return;
        }
        let zero = T::cst(0.0);
        let (nc, ns) = (self.nc, self.ns);
        let k = hm.ind.len();
        let mut qd = [zero; NC];
        for (c, &i) in hm.ind.iter().enumerate() {
            qd[c] = x[nc + i];
        }
        let mut m = [zero; NC * NC];
        let mut h = [zero; NC];
        let pose = self.pose(x);
        let g = [
            T::cst(self.gravity[0]),
            T::cst(self.gravity[1]),
            T::cst(self.gravity[2]),
        ];
        equations_of_motion(&pose, &hm.map, &qd[..k], g, &mut m[..k * k], &mut h[..k]);
        let sd = hm.map.apply(&qd[..k], false);
        let mut v = [zero; 3];
        for kk in 0..3 {
            for (i, vi) in v.iter_mut().enumerate() {
                *vi = *vi + pose.base_v[kk][i] * sd[kk];
            }
        }
        let mut b = [zero; NC];
        for (bi, hi) in b.iter_mut().zip(&h[..k]) {
            *bi = -*hi;
        }
        if !solve_n(k, &mut m[..k * k], &mut b[..k]) {
            b.fill(T::cst(f64::NAN));
        }
        let mut acc = [zero; NC];
        for (c, &i) in hm.ind.iter().enumerate() {
            acc[i] = b[c];
        }
        for i in 1..nc - 2 {
            if hm.held[i].is_some() {
                acc[2 + i] = acc[2 + self.parents[i]];
            }
        }
        dx[..nc].copy_from_slice(&x[nc..ns]);
        dx[nc..ns].copy_from_slice(&acc[..nc]);
        dx[ns] = v[0];
        dx[ns + 1] = v[1];
    }

    /// [`Self::rhs_held`] on the mode's banked tree: a held joint at the
    /// mode's angle (the tree welds the bodies there), where the recursive
    /// passes read the held body's own angle in the state; the two agree on
    /// the states a stride visits (a held body's angle its parent's plus the
    /// held angle).
    fn rhs_held_tree<T: Real + Send + Sync + 'static>(
        &self,
        hm: &HeldMode,
        f: &BankedTree,
        x: &[T],
        dx: &mut [T],
    ) {
        let zero = T::cst(0.0);
        let (nc, ns) = (self.nc, self.ns);
        let k = hm.ind.len();
        let (mut q, mut qd) = ([zero; NC], [zero; NC]);
        for (c, &i) in hm.ind.iter().enumerate() {
            q[c] = x[i];
            qd[c] = x[nc + i];
        }
        // a held joint leaves at most NC - 1 coordinates
        let mut m = [zero; (NC - 1) * (NC - 1)];
        let mut h = [zero; NC];
        let v = f.equations(&q[..k], &qd[..k], &self.gravity, &mut m, &mut h);
        let h = &mut h[..k];
        for hi in h.iter_mut() {
            *hi = -*hi;
        }
        if !solve_n(k, &mut m[..k * k], h) {
            h.fill(T::cst(f64::NAN));
        }
        dx[..nc].copy_from_slice(&x[nc..ns]);
        for (c, &i) in hm.ind.iter().enumerate() {
            dx[nc + i] = h[c];
        }
        // a held body's pitch follows its parent's
        for &(i, p) in &hm.follows {
            dx[nc + 2 + i] = dx[nc + 2 + p];
        }
        dx[ns] = v[0];
        dx[ns + 1] = v[1];
    }

    /// The vector field of `mode`: [`Self::rhs_held`] when it holds joints.
    fn rhs_mode<T: Real + Send + Sync + 'static>(&self, mode: usize, x: &[T], dx: &mut [T]) {
        match &self.modes[mode].held {
            Some(hm) => self.rhs_held(hm, x, dx),
            None => self.rhs_generic(x, dx),
        }
    }

    /// The tangent of [`Self::rhs_held_tree`] along the K = ns columns of
    /// `psi` by the held-accelerations pass (as [`Self::tangent_held`]): the
    /// accelerations a from the plain M and h (M factored once), then
    /// M a + h on dual numbers with a held, d a = -M^-1 d(M a + h).
    #[inline(always)]
    fn tangent_held_tree<const K: usize>(
        &self,
        hm: &HeldMode,
        f: &BankedTree,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        let (nc, ns) = (self.nc, self.ns);
        let k = hm.ind.len();
        let (mut q, mut qd) = ([0.0; NC], [0.0; NC]);
        for (c, &i) in hm.ind.iter().enumerate() {
            q[c] = x[i];
            qd[c] = x[nc + i];
        }
        let mut m = [0.0; (NC - 1) * (NC - 1)];
        let mut h = [0.0; NC];
        let v = f.equations(&q[..k], &qd[..k], &self.gravity, &mut m, &mut h);
        let mut a = [[0.0]; NC];
        for c in 0..k {
            a[c][0] = -h[c];
        }
        let ok = factor_spd_n(k, &mut m);
        if ok {
            substitute_spd_n::<1>(k, &m, &mut a);
        }
        let acc: [f64; NC] = std::array::from_fn(|c| a[c][0]);
        let seeded = |i: usize| {
            let mut d = Dual::<K>::constant(x[i]);
            d.d.copy_from_slice(&psi[i * K..(i + 1) * K]);
            d
        };
        let (mut qn, mut un) = (
            [Dual::<K>::constant(0.0); NC],
            [Dual::<K>::constant(0.0); NC],
        );
        for (c, &i) in hm.ind.iter().enumerate() {
            qn[c] = seeded(i);
            un[c] = seeded(nc + i);
        }
        let mut r = [Dual::<K>::constant(0.0); NC];
        let vd = f.residual(&qn[..k], &un[..k], &acc[..k], &self.gravity, &mut r);
        let mut da = [[0.0; K]; NC];
        for c in 0..k {
            for (o, d) in da[c].iter_mut().zip(r[c].d) {
                *o = -d;
            }
        }
        if ok {
            substitute_spd_n::<K>(k, &m, &mut da);
        } else {
            da = [[f64::NAN; K]; NC];
        }
        dx[..nc].copy_from_slice(&x[nc..ns]);
        dpsi[..nc * K].copy_from_slice(&psi[nc * K..ns * K]);
        for (c, &i) in hm.ind.iter().enumerate() {
            dx[nc + i] = if ok { acc[c] } else { f64::NAN };
            dpsi[(nc + i) * K..(nc + i + 1) * K].copy_from_slice(&da[c]);
        }
        // a held body's pitch follows its parent's
        for &(i, p) in &hm.follows {
            dx[nc + 2 + i] = dx[nc + 2 + p];
            dpsi.copy_within((nc + 2 + p) * K..(nc + 3 + p) * K, (nc + 2 + i) * K);
        }
        dx[ns] = v[0];
        dx[ns + 1] = v[1];
        dpsi[ns * K..(ns + 1) * K].copy_from_slice(&vd[0].d);
        dpsi[(ns + 1) * K..(ns + 2) * K].copy_from_slice(&vd[1].d);
    }

    /// [`Self::tangent_held_tree`] compiled for AVX where the processor has
    /// it (the same operations, so the same result).
    #[inline(always)]
    fn tangent_held_tree_dispatch<const K: usize>(
        &self,
        hm: &HeldMode,
        f: &BankedTree,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx") {
                // SAFETY: the processor has AVX (checked just above)
                unsafe { self.tangent_held_tree_avx::<K>(hm, f, x, psi, dx, dpsi) };
                return;
            }
        }
        self.tangent_held_tree::<K>(hm, f, x, psi, dx, dpsi);
    }

    #[cfg(target_arch = "x86_64")]
    #[target_feature(enable = "avx")]
    fn tangent_held_tree_avx<const K: usize>(
        &self,
        hm: &HeldMode,
        f: &BankedTree,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        self.tangent_held_tree::<K>(hm, f, x, psi, dx, dpsi);
    }

    /// [`Self::tangent_section`] in `mode` (the held-accelerations pass on
    /// the mode's banked tree, else one dual pass through [`Self::rhs_held`],
    /// when it holds joints).
    fn tangent_mode(&self, mode: usize, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        match &self.modes[mode].held {
            Some(hm) if hm.form.is_some() => {
                let f = hm
                    .form
                    .as_ref()
                    .unwrap_or_else(|| unreachable!("just checked"));
                with_ns!(self.ns, K => self.tangent_held_tree_dispatch::<K>(hm, f, x, psi, dx, dpsi))
            }
            Some(hm) => {
                with_ns!(self.ns, K => tangent::<K>(x, psi, dx, dpsi, |xd, o| self.rhs_held(hm, xd, o)))
            }
            None => self.tangent_section(x, psi, dx, dpsi),
        }
    }

    /// [`Self::rhs_tangent_duals`] in `mode`.
    pub fn rhs_tangent_duals_in(
        &self,
        mode: usize,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        with_ns!(self.ns, K => tangent::<K>(x, psi, dx, dpsi, |xd, o| self.rhs_mode(mode, xd, o)))
    }

    /// A plastic lock of the joint of body `j` in `mode` (kneestrike): the
    /// joint's relative rate stops, its impulse the only one in the mode's
    /// coordinates (the rolling contact ideal: M du = row' mu, row u' = 0,
    /// one KKT solve). Angles and the disk centre stay; a held body's rate
    /// (and the locked one's) is its parent's.
    fn lock_generic<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        j: usize,
        x: &[T],
        out: &mut [T],
    ) {
        let (nc, ns, nx) = (self.nc, self.ns, self.nx);
        let zero = T::cst(0.0);
        out[..nx].copy_from_slice(&x[..nx]);
        let own;
        let hm = match &self.modes[mode].held {
            Some(hm) => hm,
            None => {
                let all: Vec<usize> = (0..nc).collect();
                own = HeldMode {
                    held: vec![None; nc - 2],
                    ind: all,
                    map: self.map.clone(),
                    form: None,
                    follows: Vec::new(),
                };
                &own
            }
        };
        let k = hm.ind.len();
        let pose = self.pose(x);
        let mut m = [zero; NC * NC];
        let mut h = [zero; NC];
        equations_of_motion(
            &pose,
            &hm.map,
            &[zero; NC][..k],
            [zero; 3],
            &mut m[..k * k],
            &mut h[..k],
        );
        let mut row = [zero; NC];
        for &(c, f) in hm.map.terms(2 + j) {
            row[c] = T::cst(f);
        }
        let mut qd = [zero; NC];
        for (c, &i) in hm.ind.iter().enumerate() {
            qd[c] = x[nc + i];
        }
        let mut up = [zero; NC];
        let mut mu = [zero; 1];
        if solve_impact(&m[..k * k], &row[..k], 1, &qd[..k], &mut up[..k], &mut mu) {
            for (c, &i) in hm.ind.iter().enumerate() {
                out[nc + i] = up[c];
            }
            for i in 1..nc - 2 {
                if hm.held[i].is_some() || i == j {
                    out[nc + 2 + i] = out[nc + 2 + self.parents[i]];
                }
            }
        } else {
            for o in out[nc..ns].iter_mut() {
                *o = T::cst(f64::NAN);
            }
        }
    }

    /// The Jacobian of the lock of body `j` in `mode` (nx x nx; the disk
    /// centre carried along).
    fn lock_jacobian(&self, mode: usize, j: usize, x: &[f64], jac: &mut [f64]) {
        let (ns, nx) = (self.ns, self.nx);
        with_ns!(ns, K => self.jacobian_k::<K>(x, jac, |xd, o| self.lock_generic(mode, j, xd, o)));
        jac[ns * nx + ns] = 1.0;
        jac[(ns + 1) * nx + ns + 1] = 1.0;
    }

    /// The constraint torque (on the child) holding the joint of body `j` in
    /// `mode` (validated: the mode holds it): the joint's load from the
    /// backward Newton-Euler pass at the mode's accelerations, its spring and
    /// damper taken out (as the planar walker's).
    fn holding_torque<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        j: usize,
        (stiffness, damping): (f64, f64),
        x: &[T],
    ) -> T {
        let (nc, ns, nx) = (self.nc, self.ns, self.nx);
        let zero = T::cst(0.0);
        let mut dx = [zero; NX];
        match &self.modes[mode].held {
            Some(hm) => self.rhs_held(hm, &x[..nx], &mut dx[..nx]),
            None => unreachable!("validated: the mode holds the joint"),
        }
        let pose = self.pose(x);
        let sd = self.map.apply(&x[nc..ns], false);
        let sdd = self.map.apply(&dx[nc..ns], false);
        let g = [
            T::cst(self.gravity[0]),
            T::cst(self.gravity[1]),
            T::cst(self.gravity[2]),
        ];
        let loads = pose.inverse_dynamics(Some(&sd[..nc]), &sdd[..nc], Some(g));
        let v = 2 + j;
        let mut tau = loads.tau[v];
        if stiffness != 0.0 || damping != 0.0 {
            tau = tau + pose.s[v] * stiffness + sd[v] * damping;
        }
        tau
    }

    /// Fill the angles and rates of the bodies held on the section from
    /// their parents' (in body order, so a chain of held joints fills).
    fn fill_held<T: Real>(&self, x: &mut [T]) {
        let nc = self.nc;
        for (i, held) in self.section_held.iter().enumerate().skip(1) {
            if let Some(a) = *held {
                let p = self.parents[i];
                x[2 + i] = x[2 + p] + a;
                x[nc + 2 + i] = x[nc + 2 + p];
            }
        }
    }

    /// The mode called `name`.
    pub fn mode_index(&self, name: &str) -> Option<usize> {
        self.description.modes.iter().position(|m| m.name == name)
    }

    /// The section contact's lowest point over the slope.
    fn section_height<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> T {
        self.disk_height(x, &self.section_centre, self.section_radius)
    }

    /// Angular momentum (ground frame) of the whole walker about world
    /// point `about` at internal state `x`.
    pub fn angular_momentum(&self, x: &[f64], about: C3) -> C3 {
        let pose = self.pose(x);
        let sd = self.map.apply(&x[self.nc..self.ns], false);
        let all: Vec<usize> = (0..self.tree.bodies.len()).collect();
        pose.angular_momentum(&sd[..self.nc], about, &all)
    }

    /// A named point's world position at internal state `x`.
    pub fn point(&self, x: &[f64], name: &str) -> Option<C3> {
        let d = &self.description;
        let p = d.points.iter().find(|p| p.name == name)?;
        let b = d.bodies.iter().position(|b| b.name == p.body)?;
        Some(self.pose(x).point(b, &p.local))
    }

    /// The lowest point of a contact (by name) at internal state `x`.
    pub fn contact_point(&self, x: &[f64], contact: &str) -> Option<C3> {
        let d = &self.description;
        let c = d.contacts.iter().find(|c| c.name == contact)?;
        let p = d.points.iter().find(|p| p.name == c.centre)?;
        let b = d.bodies.iter().position(|b| b.name == p.body)?;
        let pose = self.pose(x);
        let centre = pose.point(b, &p.local);
        Some(sub3(centre, self.disk_up(&pose, x, b, c.radius)))
    }

    /// The internal state `x` on `K` = `ns` dual inputs (the position
    /// entries constant).
    fn seeded<const K: usize>(&self, x: &[f64]) -> [Dual<K>; NX] {
        let mut xd = [Dual::<K>::constant(0.0); NX];
        for i in 0..self.nx {
            xd[i] = if i < self.ns {
                Dual::variable(x[i], i)
            } else {
                Dual::constant(x[i])
            };
        }
        xd
    }

    /// A `K` = `ns`-input dual Jacobian (nx x nx, the position columns
    /// left 0).
    fn jacobian_k<const K: usize>(
        &self,
        x: &[f64],
        jac: &mut [f64],
        f: impl Fn(&[Dual<K>], &mut [Dual<K>]),
    ) {
        let (ns, nx) = (self.ns, self.nx);
        let xd = self.seeded::<K>(x);
        let mut out = [Dual::<K>::constant(0.0); NX];
        f(&xd[..nx], &mut out[..nx]);
        jac.fill(0.0);
        for i in 0..nx {
            jac[i * nx..i * nx + ns].copy_from_slice(&out[i].d[..ns]);
        }
    }

    /// The Jacobian of the impact `imp` (nx x nx, the position columns 0).
    fn impact_jacobian(&self, imp: &CompiledImpact, x: &[f64], jac: &mut [f64]) {
        with_ns!(self.ns, K => self.jacobian_k::<K>(x, jac, |xd, o| self.impact_generic(imp, xd, o)))
    }

    /// The gradient of guard `id` of `mode` (the position entries 0).
    fn guard_gradient_k<const K: usize>(
        &self,
        mode: usize,
        id: usize,
        x: &[f64],
        grad: &mut [f64],
    ) {
        let xd = self.seeded::<K>(x);
        let g = self.guard_generic(mode, id, &xd[..self.nx]);
        grad.fill(0.0);
        grad[..self.ns].copy_from_slice(&g.d[..self.ns]);
    }

    /// The lift's Jacobian by the implicit function theorem on `K` = `ns`
    /// dual inputs.
    fn lift_jacobian_k<const K: usize>(&self, z: &[f64], jac: &mut [f64]) {
        // the kept entries copied; the removed one by the implicit function
        // theorem, d q_r / d z_c = -(dh/dz_c) / (dh/dq_r), q_r seeded last
        let (ns, r) = (self.ns, self.removed);
        let k = self.kept.len();
        let mut x = [0.0; NS];
        self.lift(z, &mut x[..ns]);
        let mut xd = [Dual::<K>::constant(0.0); NS];
        for (d, &v) in xd.iter_mut().zip(&x) {
            d.v = v;
        }
        for (c, &i) in self.kept.iter().enumerate() {
            xd[i] = Dual::variable(x[i], c);
        }
        xd[r] = Dual::variable(x[r], k);
        self.fill_held(&mut xd[..ns]);
        let h = self.section_height(&xd[..ns]);
        for i in 0..ns {
            for c in 0..k {
                jac[i * k + c] = xd[i].d[c] + xd[i].d[k] * (-h.d[c] / h.d[k]);
            }
        }
    }
}

impl HybridModel for DescribedWalker3D {
    fn dim(&self) -> usize {
        self.nx
    }
    fn state_dim(&self) -> usize {
        self.ns
    }
    fn section_dim(&self) -> usize {
        self.kept.len()
    }
    fn enter(&self, x: &[f64], out: &mut [f64]) {
        let ns = self.ns;
        out[..ns].copy_from_slice(&x[..ns]);
        out[ns] = 0.0;
        out[ns + 1] = 0.0;
    }
    fn enter_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        for i in 0..self.ns {
            jac[i * self.ns + i] = 1.0;
        }
    }
    fn leave(&self, x: &[f64], out: &mut [f64]) {
        out[..self.ns].copy_from_slice(&x[..self.ns]);
    }
    fn leave_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        for i in 0..self.ns {
            jac[i * self.nx + i] = 1.0;
        }
    }
    fn modes(&self) -> usize {
        self.modes.len()
    }
    fn initial_mode(&self, x: &[f64]) -> usize {
        // the initial mode, or where a mode change is already past its zero
        settled_mode(self, self.initial_mode, x, |mode, id| {
            let g = &self.modes[mode].specs[id];
            g.impact.is_none() && g.lock.is_none()
        })
    }
    fn rhs(&self, mode: usize, x: &[f64], dx: &mut [f64]) {
        self.rhs_mode(mode, x, dx);
    }
    fn rhs_jacobian(&self, mode: usize, x: &[f64], jac: &mut [f64]) {
        // nothing depends on the centre's position: the tangent along the
        // first ns unit vectors, the last two columns zero
        let (ns, nx) = (self.ns, self.nx);
        let mut eye = [0.0; NX * NS];
        for i in 0..ns {
            eye[i * ns + i] = 1.0;
        }
        let mut dx = [0.0; NX];
        let mut d = [0.0; NX * NS];
        self.tangent_mode(mode, x, &eye[..nx * ns], &mut dx[..nx], &mut d[..nx * ns]);
        for i in 0..nx {
            jac[i * nx..i * nx + ns].copy_from_slice(&d[i * ns..(i + 1) * ns]);
            jac[i * nx + ns] = 0.0;
            jac[i * nx + ns + 1] = 0.0;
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
        if m != self.ns {
            crate::hybrid::tangent_from_jacobian(self, mode, x, psi, m, dx, dpsi);
            return;
        }
        self.tangent_mode(mode, x, psi, dx, dpsi);
    }
    fn guards(&self, mode: usize) -> &[Guard] {
        &self.modes[mode].guards
    }
    fn guard(&self, mode: usize, id: usize, x: &[f64]) -> f64 {
        self.guard_generic(mode, id, x)
    }
    fn guard_gradient(&self, mode: usize, id: usize, x: &[f64], grad: &mut [f64]) {
        with_ns!(self.ns, K => self.guard_gradient_k::<K>(mode, id, x, grad))
    }
    fn guard_accepts(&self, mode: usize, id: usize, x: &[f64]) -> bool {
        // ahead along the heading (cos psi, sin psi, 0)
        let (sp, cp) = x[0].sin_cos();
        self.modes[mode].specs[id].accept.iter().all(|(a, b)| {
            let d = sub3(self.point_at(x, a), self.point_at(x, b));
            d[0] * cp + d[1] * sp > 0.0
        })
    }
    fn transition(&self, mode: usize, id: usize) -> Transition {
        self.modes[mode].specs[id].transition.clone()
    }
    fn reset(&self, mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        let g = &self.modes[mode].specs[id];
        match (g.impact, g.lock) {
            (Some(k), _) => self.impact_generic(&self.impacts[k], x, out),
            (None, Some(j)) => self.lock_generic(mode, j, x, out),
            (None, None) => out.copy_from_slice(x),
        }
    }
    fn reset_jacobian(&self, mode: usize, id: usize, x: &[f64], jac: &mut [f64]) {
        if let (None, Some(j)) = (
            self.modes[mode].specs[id].impact,
            self.modes[mode].specs[id].lock,
        ) {
            self.lock_jacobian(mode, j, x, jac);
            return;
        }
        match self.modes[mode].specs[id].impact {
            Some(k) => {
                // the disk centre's position only translates the walker:
                // the new centre moves with it (mirrored: y -> -y)
                let (ns, nx) = (self.ns, self.nx);
                self.impact_jacobian(&self.impacts[k], x, jac);
                jac[ns * nx + ns] = 1.0;
                jac[(ns + 1) * nx + ns + 1] = if self.mirror.is_some() { -1.0 } else { 1.0 };
            }
            None => {
                jac.fill(0.0);
                for i in 0..self.nx {
                    jac[i * self.nx + i] = 1.0;
                }
            }
        }
    }
    /// Newton on the section contact's lowest point for the removed
    /// coordinate, from the mirror image of the one the leg swap brings in
    /// (about half its shift: a wheel's spokes either side of the normal).
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        let (ns, r) = (self.ns, self.removed);
        x[..ns].fill(0.0);
        for (&i, &v) in self.kept.iter().zip(z) {
            x[i] = v;
        }
        self.fill_held(x);
        // the section contact's height zero, from the mirror image of the
        // angle the leg swap brings in (`described::section_root`)
        let (from, sign) = self.swap[r - 2];
        let start = -sign * x[2 + from] + 0.5 * self.shift[r - 2];
        let together = (sign > 0.0 && self.shift[r - 2] == 0.0).then_some(x[2 + from]);
        let q = section_root(start, together, |q| {
            x[r] = q;
            self.fill_held(x);
            let mut xd = [Dual::<1>::constant(0.0); NS];
            for (d, &v) in xd.iter_mut().zip(x.iter()) {
                d.v = v;
            }
            xd[r] = Dual::variable(q, 0);
            self.fill_held(&mut xd[..ns]);
            let h = self.section_height(&xd[..ns]);
            (h.v, h.d[0])
        });
        x[r] = q.unwrap_or(f64::NAN);
        self.fill_held(x);
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        for (zi, &i) in z.iter_mut().zip(&self.kept) {
            *zi = x[i];
        }
    }
    fn lift_jacobian(&self, z: &[f64], jac: &mut [f64]) {
        with_ns!(self.ns, K => self.lift_jacobian_k::<K>(z, jac))
    }
    fn project_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        jac.fill(0.0);
        for (c, &i) in self.kept.iter().enumerate() {
            jac[c * self.ns + i] = 1.0;
        }
    }
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        let pose = self.pose(x);
        let sd = self.map.apply(&x[self.nc..self.ns], false);
        pose.kinetic_energy(&sd[..self.nc])
            + pose.potential_energy(self.gravity)
            + spring_energy(&pose)
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        let pose = self.pose(x);
        let sd = self.map.apply(&x[self.nc..self.ns], false);
        pose.kinetic_energy(&sd[..self.nc])
    }
    fn default_t_max(&self) -> f64 {
        let d = &self.description;
        12.0 * (d.leg_length / d.gravity).sqrt() * std::f64::consts::PI
    }
}

/// An owned name.
fn s(v: &str) -> String {
    v.to_string()
}

/// A 3-D walker's falls: the hip on the ground, turned back uphill.
fn walker_falls() -> Vec<GuardSpec> {
    vec![
        fall(
            "fall",
            GuardKind::PointHeight { point: s("hip") },
            "hip reached the ground",
        ),
        fall(
            "turned",
            GuardKind::Turned,
            "turned back uphill (heading past a right angle)",
        ),
    ]
}

/// A guard whose zero (falling) is a fall, for `reason`.
fn fall(name: &str, kind: GuardKind, reason: &str) -> GuardSpec {
    GuardSpec {
        name: s(name),
        kind,
        direction: Direction::Falling,
        accept: Vec::new(),
        outcome: GuardOutcome::Fall { reason: s(reason) },
    }
}

/// The mirror image diag(1, -1, 1) I diag(1, -1, 1) of an inertia matrix.
fn mirror_inertia(i: &[C3; 3]) -> [C3; 3] {
    let s = [1.0, -1.0, 1.0];
    std::array::from_fn(|r| std::array::from_fn(|c| i[r][c] * s[r] * s[c]))
}

/// McGeer's 3-D walker of `p` (the parameters checked by
/// [`Walker3DParams::validate`]) written as a description: the
/// stance (right) leg the root with its frame at its disk's centre and the
/// hip mass lumped in at the hip centre, the swing (left) leg hung on the
/// axle `hip_spacing` to the left (spring and damper, the planar axis), its
/// inertia the mirror image; disk feet of radius R (steering damping on the
/// stance disk); one mode "swing" guarded by heelstrike (the swing disk's
/// lowest point reaching the slope, accepted with the swing foot ahead of
/// the hip and the hip ahead of the stance foot, along the heading), the hip
/// reaching the ground and the heading passing a right angle; heelstrike
/// swaps the legs and mirrors left-right; on the section both disks touch,
/// which fixes the swing pitch.
pub fn walker3d(p: &Walker3DParams) -> Result<Description, CoreError> {
    p.validate()?;
    let leg = p.leg;
    let reach = leg.length - p.foot_radius;
    let h = p.hip_spacing;
    let hip: C3 = [0.0, 0.5 * h, reach];
    let stance = BodySpec {
        name: s("stance_leg"),
        parent: None,
        joint: None,
        mass: leg.mass,
        gyration: 0.0,
        inertia: Some(leg.inertia),
        com: [leg.com_forward, -leg.com_outward, reach - leg.com],
        point_masses: vec![PointMass {
            mass: p.hip_mass,
            at: hip,
        }],
    };
    let swing = BodySpec {
        name: s("swing_leg"),
        parent: Some(s("stance_leg")),
        joint: Some(JointSpec {
            origin: [0.0, h, reach],
            axis: None,
            stiffness: p.hip_stiffness,
            damping: p.hip_damping,
        }),
        mass: leg.mass,
        gyration: 0.0,
        inertia: Some(mirror_inertia(&leg.inertia)),
        com: [leg.com_forward, leg.com_outward, -leg.com],
        point_masses: Vec::new(),
    };
    let disk = |name: &str, body: &str, centre: &str| {
        ContactSpec::disk(name, body, centre, p.foot_radius, p.steering_damping)
    };
    Ok(Description {
        name: s("walker3d"),
        space: 3,
        slope: p.slope,
        gravity: p.gravity,
        leg_length: leg.length,
        bodies: vec![stance, swing],
        points: vec![
            PointSpec::new("stance_foot_centre", "stance_leg", [0.0; 3]),
            PointSpec::new("hip", "stance_leg", hip),
            PointSpec::new("swing_foot_centre", "swing_leg", [0.0, 0.0, -reach]),
        ],
        contacts: vec![
            disk("stance_foot", "stance_leg", "stance_foot_centre"),
            disk("swing_foot", "swing_leg", "swing_foot_centre"),
        ],
        stance: s("stance_foot"),
        modes: vec![ModeSpec {
            name: s("swing"),
            held: Vec::new(),
            guards: std::iter::once(GuardSpec {
                name: s("heelstrike"),
                kind: GuardKind::ContactHeight {
                    contact: s("swing_foot"),
                },
                direction: Direction::Falling,
                accept: vec![
                    Ahead::new("swing_foot_centre", "hip"),
                    Ahead::new("hip", "stance_foot_centre"),
                ],
                outcome: GuardOutcome::Impact {
                    impact: s("heelstrike"),
                },
            })
            .chain(walker_falls())
            .collect(),
        }],
        initial_mode: s("swing"),
        impacts: vec![ImpactSpec {
            name: s("heelstrike"),
            contact: s("swing_foot"),
            swap_legs: true,
            held: Vec::new(),
            release: None,
        }],
        swap: vec![
            SwapEntry {
                from: s("swing_leg"),
                sign: 1.0,
                shift: 0.0,
            },
            SwapEntry {
                from: s("stance_leg"),
                sign: 1.0,
                shift: 0.0,
            },
        ],
        mirror: Some(MirrorSpec::default()),
        section: SectionSpec {
            contact: s("swing_foot"),
            removes: s("swing_leg"),
            free_rates: Vec::new(),
        },
    })
}

// ----- the kneed 3-D walker -------------------------------------------------

/// The kneed 3-D walker's parameters: McGeer's 3-D walker's
/// ([`Walker3DParams`]: hip spacing, disk feet, hip spring and damper,
/// steering damping) with each leg split at a knee into a thigh and a shank
/// (each a [`Leg3D`] segment: `length`, `com` down from its upper end, the
/// offsets and the inertia in the right leg's frame).
#[derive(Clone, Debug, PartialEq)]
pub struct KneedWalker3DParams {
    pub slope: f64,
    pub gravity: f64,
    pub thigh: Leg3D,
    /// The shank, its length down to the foot's lowest point (the disk's
    /// centre `foot_radius` above it).
    pub shank: Leg3D,
    pub hip_mass: f64,
    pub hip_spacing: f64,
    pub foot_radius: f64,
    /// The foot disk's centre ahead of the shank's axis (as the planar
    /// kneed walker's `foot_offset`).
    pub foot_offset: f64,
    /// The knee's stop: the swing knee held at shank - thigh = knee_stop,
    /// the stance knee at thigh - shank = -knee_stop (as the planar kneed
    /// walker's).
    pub knee_stop: f64,
    pub hip_stiffness: f64,
    pub hip_damping: f64,
    pub steering_damping: f64,
    /// Both knees held at their stops in every mode (one mode): the
    /// straight-legged 3-D walker with the two segments as one leg.
    pub lock_knees: bool,
}

impl KneedWalker3DParams {
    /// McGeer's kneed walker in 3-D: the segments of
    /// [`PlanarParams::mcgeer_kneed`](crate::models::planar::PlanarParams::mcgeer_kneed)
    /// (mass, length, centre of mass; the inertia isotropic, m k^2 about
    /// every axis, as a description's `gyration` gives) with its slope, hip
    /// mass, knee stop and feet (disks of radius 0.2, their centres 0.04
    /// ahead of the shank, as `Walker2D.mcgeer_kneed()`), on the hip spacing
    /// of [`Walker3DParams::mcgeer`] (0.15); no springs, no steering damping.
    pub fn mcgeer() -> Self {
        let planar = crate::models::planar::PlanarParams::mcgeer_kneed(0.04);
        let m3 = Walker3DParams::mcgeer();
        let seg = |s: &crate::models::planar::Segment| {
            let i = s.mass * s.gyration * s.gyration;
            Leg3D {
                mass: s.mass,
                length: s.length,
                com: s.com,
                com_forward: s.com_offset,
                com_outward: 0.0,
                inertia: [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]],
            }
        };
        let shank = planar
            .shank
            .as_ref()
            .unwrap_or_else(|| unreachable!("McGeer's kneed walker has shanks"));
        KneedWalker3DParams {
            slope: planar.slope,
            gravity: planar.gravity,
            thigh: seg(&planar.thigh),
            shank: seg(shank),
            hip_mass: planar.hip_mass,
            hip_spacing: m3.hip_spacing,
            foot_radius: planar.foot_radius,
            foot_offset: planar.foot_offset,
            knee_stop: planar.knee_stop,
            hip_stiffness: 0.0,
            hip_damping: 0.0,
            steering_damping: 0.0,
            lock_knees: false,
        }
    }
}

/// Check a segment's numbers (finite, mass and length positive, inertia
/// symmetric with non-negative moments), naming the field.
fn check_segment(name: &str, s: &Leg3D) -> Result<(), CoreError> {
    let f = |k: &str| format!("{name}.{k}");
    crate::error::positive(&f("mass"), s.mass)?;
    crate::error::positive(&f("length"), s.length)?;
    crate::error::finite(&f("com"), s.com)?;
    crate::error::finite(&f("com_forward"), s.com_forward)?;
    crate::error::finite(&f("com_outward"), s.com_outward)?;
    for (r, row) in s.inertia.iter().enumerate() {
        for (c, v) in row.iter().enumerate() {
            crate::error::finite(&f("inertia"), *v)?;
            if (v - s.inertia[c][r]).abs() > 1e-12 * (1.0 + v.abs()) {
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
    Ok(())
}

/// The kneed 3-D walker of `p` as a description (the kind Collins, Wisse
/// and Ruina built in 2001): four bodies, the stance shank the root with
/// its frame at its disk's centre, the stance thigh on it at the knee (the
/// hip mass lumped in at the hip centre), the swing thigh on the hip axle
/// `hip_spacing` to the left (spring and damper), the swing shank at the
/// swing knee; every joint about the planar axis, the left leg's inertias
/// the mirror images. The stance knee is held at its stop in every mode.
/// Modes (the planar kneed walker's): "knee_locked" (the swing knee held at
/// its stop too) until the stop's torque on the swing shank would pull
/// ("knee unlock", to "knee_free"), "knee_free" until the swing knee
/// reaches its stop ("kneestrike": a plastic lock, to "knee_relocked"; a
/// heelstrike first is a fall), "knee_relocked" until heelstrike; with
/// `lock_knees`, one mode "knees_locked". Heelstrike holds both knees,
/// swaps the legs and mirrors left-right; on the section both disks touch,
/// which fixes the swing thigh's pitch.
pub fn kneed_walker3d(p: &KneedWalker3DParams) -> Result<Description, CoreError> {
    crate::error::finite("slope", p.slope)?;
    crate::error::positive("gravity", p.gravity)?;
    check_segment("thigh", &p.thigh)?;
    check_segment("shank", &p.shank)?;
    crate::error::non_negative("hip_mass", p.hip_mass)?;
    crate::error::finite("hip_spacing", p.hip_spacing)?;
    crate::error::non_negative("foot_radius", p.foot_radius)?;
    crate::error::finite("foot_offset", p.foot_offset)?;
    crate::error::finite("knee_stop", p.knee_stop)?;
    crate::error::non_negative("hip_stiffness", p.hip_stiffness)?;
    crate::error::non_negative("hip_damping", p.hip_damping)?;
    crate::error::non_negative("steering_damping", p.steering_damping)?;
    if p.foot_radius >= p.shank.length {
        return Err(CoreError::invalid(
            "foot_radius",
            format!(
                "must be less than the shank's length {}, got {}",
                p.shank.length, p.foot_radius
            ),
        ));
    }
    let (th, sh) = (&p.thigh, &p.shank);
    let ls = sh.length - p.foot_radius;
    let lt = th.length;
    let wf = p.foot_offset;
    let h = p.hip_spacing;
    let hip: C3 = [0.0, 0.5 * h, lt];
    let plain = |origin: C3| JointSpec {
        origin,
        axis: None,
        stiffness: 0.0,
        damping: 0.0,
    };
    let body = |name: &str,
                parent: Option<&str>,
                joint: Option<JointSpec>,
                seg: &Leg3D,
                com: C3,
                left: bool| BodySpec {
        name: s(name),
        parent: parent.map(s),
        joint,
        mass: seg.mass,
        gyration: 0.0,
        inertia: Some(if left {
            mirror_inertia(&seg.inertia)
        } else {
            seg.inertia
        }),
        com,
        point_masses: Vec::new(),
    };
    let stance_shank = body(
        "stance_shank",
        None,
        None,
        sh,
        [sh.com_forward - wf, -sh.com_outward, ls - sh.com],
        false,
    );
    let mut stance_thigh = body(
        "stance_thigh",
        Some("stance_shank"),
        Some(plain([-wf, 0.0, ls])),
        th,
        [th.com_forward, -th.com_outward, lt - th.com],
        false,
    );
    stance_thigh.point_masses.push(PointMass {
        mass: p.hip_mass,
        at: hip,
    });
    let swing_thigh = body(
        "swing_thigh",
        Some("stance_thigh"),
        Some(JointSpec {
            origin: [0.0, h, lt],
            axis: None,
            stiffness: p.hip_stiffness,
            damping: p.hip_damping,
        }),
        th,
        [th.com_forward, th.com_outward, -th.com],
        true,
    );
    let swing_shank = body(
        "swing_shank",
        Some("swing_thigh"),
        Some(plain([0.0, 0.0, -lt])),
        sh,
        [sh.com_forward, sh.com_outward, -sh.com],
        true,
    );
    let disk = |name: &str, body: &str, centre: &str| {
        ContactSpec::disk(name, body, centre, p.foot_radius, p.steering_damping)
    };
    let heelstrike_kind = || GuardKind::ContactHeight {
        contact: s("swing_foot"),
    };
    let ahead = || {
        vec![
            Ahead::new("swing_foot_centre", "hip"),
            Ahead::new("hip", "stance_foot_centre"),
        ]
    };
    let heelstrike = GuardSpec {
        name: s("heelstrike"),
        kind: heelstrike_kind(),
        direction: Direction::Falling,
        accept: ahead(),
        outcome: GuardOutcome::Impact {
            impact: s("heelstrike"),
        },
    };
    let early = GuardSpec {
        name: s("heelstrike before kneestrike"),
        ..heelstrike.clone()
    };
    let (modes, initial) = knee_modes(p.knee_stop, p.lock_knees, heelstrike, early, walker_falls());
    let swap = |from: &str| SwapEntry {
        from: s(from),
        sign: 1.0,
        shift: 0.0,
    };
    Ok(Description {
        name: s("kneed_walker3d"),
        space: 3,
        slope: p.slope,
        gravity: p.gravity,
        leg_length: th.length + sh.length,
        bodies: vec![stance_shank, stance_thigh, swing_thigh, swing_shank],
        points: vec![
            PointSpec::new("stance_foot_centre", "stance_shank", [0.0; 3]),
            PointSpec::new("stance_knee", "stance_thigh", [0.0; 3]),
            PointSpec::new("hip", "stance_thigh", hip),
            PointSpec::new("swing_knee", "swing_shank", [0.0; 3]),
            PointSpec::new("swing_foot_centre", "swing_shank", [wf, 0.0, -ls]),
        ],
        contacts: vec![
            disk("stance_foot", "stance_shank", "stance_foot_centre"),
            disk("swing_foot", "swing_shank", "swing_foot_centre"),
        ],
        stance: s("stance_foot"),
        modes,
        initial_mode: s(initial),
        impacts: vec![ImpactSpec {
            name: s("heelstrike"),
            contact: s("swing_foot"),
            swap_legs: true,
            held: vec![s("stance_thigh"), s("swing_shank")],
            release: None,
        }],
        swap: vec![
            swap("swing_shank"),
            swap("swing_thigh"),
            swap("stance_thigh"),
            swap("stance_shank"),
        ],
        mirror: Some(MirrorSpec::default()),
        section: SectionSpec {
            contact: s("swing_foot"),
            removes: s("swing_thigh"),
            free_rates: Vec::new(),
        },
    })
}
