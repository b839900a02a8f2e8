//! One generic hybrid walker that runs any [`Description`].
//!
//! [`DescribedWalker::new`] validates the description and compiles it once:
//! the body tree into a multibody [`Tree`] on a rolling arc (the stance
//! contact), the coordinates (absolute body angles) into a
//! [`CoordinateMap`] for poses and one per mode (its held joints fixed at
//! their angles, the independent coordinates the bodies not held), each
//! mode's equations of motion into a planar closed form when they compile
//! to one, guards and impacts into indices. Then every quantity of
//! [`HybridModel`] comes from the multibody core:
//!
//! - vector field: the mode's closed form, or recursive Newton-Euler and the
//!   composite-rigid-body mass matrix on the mode's map; a held body turns
//!   with its parent (the state keeps every angle and rate);
//! - guards: a contact's lowest point or a named point, walking its chain;
//!   a joint's relative angle less its stop; the constraint torque holding
//!   a held joint, from the backward Newton-Euler pass at the mode's
//!   accelerations;
//! - impacts: the plastic contact in extended (free-base) coordinates by one
//!   KKT solve, with rows holding the listed joints (a second solve without
//!   the released one when its impulse has the releasing sign), the bodies'
//!   angles and angular velocities read off, then the leg swap (a signed
//!   permutation); a joint lock (kneestrike) by one KKT solve in the mode's
//!   coordinates;
//! - the start: the initial mode, or the mode an unlocking guard already
//!   past its zero leads to; a section free rate turning into its stop locks
//!   on entry;
//! - lift: Newton on the section contact's height for the removed angle,
//!   the joints held on the section following; project: those left out;
//! - every Jacobian from one pass on dual numbers (the lift's by the
//!   implicit function theorem at the root), but the variational equations'
//!   right-hand side in a mode with a closed form: the closed form's
//!   residual partials times the inverse mass matrix, applied to the
//!   sensitivities through the vector field's structure (see
//!   `tangent_closed`; `tests/rust_described_reference.rs` checks it
//!   against the dual numbers).
//!
//! Speed: everything that depends only on the description is compiled at
//! construction (index tables of the independent coordinates and of each
//! body's acceleration, the joints' points, the closed forms), the vector
//! field runs monomorphised over its numbers of coordinates and bodies
//! with no scratch beyond fixed arrays, and a fixed point is found from the
//! bodies' own angles. `benches/stride.rs` (`described/<preset>`) and
//! `benches/stride_instructions.sh` compare it with [`Walker2D`] (the same
//! walkers in Walker2D's coordinates).
//!
//! [`straight_legged`] writes the straight-legged planar walker (compass
//! gait, round feet, foot offset, hip mass, hip spring and damper) as a
//! description, [`kneed`] the kneed one (knee stop, `lock_knees`,
//! `release_swing_knee`); `tests/rust_described.rs` and
//! `tests/rust_described_kneed.rs` check that they agree.
//!
//! [`Walker2D`]: super::walker2d::Walker2D

use crate::description::{
    Ahead, BodySpec, ContactSpec, Description, GuardKind, GuardOutcome, GuardSpec, HeldJoint,
    ImpactSpec, JointSpec, MAX_DESCRIBED_BODIES, MAX_PLANAR_STATE, ModeSpec, PointMass, PointSpec,
    Release, SectionSpec, SwapEntry,
};
use crate::dual::{self, Dual, Real, solve, solve2, solve3, solve3_symmetric, tangent};
use crate::error::CoreError;
use crate::hybrid::{Direction, Guard, HybridModel, Name, Transition};
use crate::models::planar::PlanarParams;
use crate::multibody::closed_form::{MAX_PLANAR_COORDS, PlanarClosedForm};
use crate::multibody::dynamics::{Pose, spring_energy};
use crate::multibody::impact::{contact_rows, extended_mass, free_tree, quadratic, solve_impact};
use crate::multibody::tree::{BaseKind, Body, CoordinateMap, Joint, MAX_VARS, Tree};
use crate::multibody::{C3, Plane, equations_of_motion};

/// A point fixed on a body: (body, body-frame position).
type Fixed = (usize, C3);

/// What a compiled guard measures.
#[derive(Clone, Debug)]
enum GuardFn {
    /// The height of a fixed point, less a radius.
    Height { point: Fixed, radius: f64 },
    /// A joint's relative angle less its stop.
    Stop {
        joint: usize,
        parent: usize,
        stop: f64,
    },
    /// `sign` times the torque holding a joint (its spring and damper out).
    Torque {
        joint: usize,
        sign: f64,
        stiffness: f64,
        damping: f64,
    },
}

/// The reset of a compiled guard.
#[derive(Clone, Copy, Debug)]
enum Reset {
    /// None (a fall, or a mode change without impact).
    Identity,
    /// A contact impact (by index).
    Impact(usize),
    /// A plastic lock of the joint of this body.
    Lock(usize),
}

/// A compiled guard.
#[derive(Clone, Debug)]
struct CompiledGuard {
    f: GuardFn,
    /// Acceptance: each first point ahead of the second.
    accept: Vec<(Fixed, Fixed)>,
    transition: Transition,
    reset: Reset,
}

/// A compiled impact.
#[derive(Clone, Debug)]
struct CompiledImpact {
    /// The new pivot: its body, centre, radius.
    centre: Fixed,
    radius: f64,
    swap: bool,
    /// Bodies whose joints are held through it.
    held: Vec<usize>,
    /// The held joint released (its index in `held`) when its impulse has this sign.
    release: Option<(usize, f64)>,
}

/// A solved plastic impact (see `DescribedWalker::impact_solve`).
struct ImpactSolve<T> {
    me: [T; MAX_VARS * MAX_VARS],
    u: [T; MAX_VARS],
    up: [T; MAX_VARS],
    mu: [T; 2 + MAX_VARS],
    released: bool,
}

/// What a planar impact did, in the slope frame of the step it ends
/// (before the leg swap). NaN everywhere when the impact's system is
/// singular.
#[derive(Clone, Debug, PartialEq)]
pub struct ImpactReport2D {
    /// Impulse on the new stance contact (along the slope, normal to it).
    pub impulse: [f64; 2],
    /// Per joint held through the impact (by its body's name): the impulse
    /// holding it, on its variable (the body's angle less its parent's);
    /// a released joint's is zero.
    pub held_impulses: Vec<(String, f64)>,
    /// The held joint the release rule freed, if it did.
    pub released: Option<String>,
    /// Normal velocity of the old stance contact's lowest point just after
    /// (> 0: the foot leaves the ground).
    pub takeoff_speed: f64,
    pub kinetic_before: f64,
    pub kinetic_after: f64,
    /// Angular momentum of the whole walker about the new contact point
    /// just before and just after: a plastic impact at one point with no
    /// other impulse keeps it.
    pub momentum_before: f64,
    pub momentum_after: f64,
}

#[derive(Clone, Debug)]
struct CompiledMode {
    guards: Vec<Guard>,
    specs: Vec<CompiledGuard>,
    /// Per body: the relative angle its joint is held at (None: free).
    held: Vec<Option<f64>>,
    /// The independent coordinates (bodies not held), in body order.
    ind: Vec<usize>,
    /// The same in a fixed array (the vector field's gathers).
    ind_at: [usize; MAX_DESCRIBED_BODIES],
    /// Per body: the independent coordinate whose acceleration it has (its
    /// own, or a held body's nearest free ancestor's).
    acc_of: [usize; MAX_DESCRIBED_BODIES],
    /// Joint variables from the independent coordinates.
    map: CoordinateMap,
    /// The mode's equations of motion in closed form (None: the recursive passes).
    closed: Option<PlanarClosedForm>,
    /// The (coordinates, bodies) pair of [`HybridModel::rhs`]'s compiled
    /// closed forms: (1, 2), (2, 2), (1, 3), ..., (4, 5) numbered from 0.
    size_index: usize,
}

/// The index of (k coordinates, n bodies) among the closed forms compiled
/// per size (k <= 4, k <= n, 2 <= n <= 5), else past them.
fn size_index(k: usize, n: usize) -> usize {
    const FIRST: [usize; 6] = [usize::MAX, usize::MAX, 0, 2, 5, 9];
    if (2..=5).contains(&n) && (1..=4).contains(&k) && k <= n {
        FIRST[n] + k - 1
    } else {
        usize::MAX
    }
}

/// The coordinate map of a mode holding `held`: s_0 = q_0; a held joint at
/// its angle; a free joint's variable q_i - q_a - (the held angles between),
/// a the nearest free ancestor. Returns it and the independent coordinates.
fn mode_map(parents: &[usize], held: &[Option<f64>]) -> (CoordinateMap, Vec<usize>) {
    let n = parents.len();
    let ind: Vec<usize> = (0..n).filter(|&i| held[i].is_none()).collect();
    let pos = |i: usize| ind.iter().position(|&j| j == i).expect("a free body");
    let mut map = CoordinateMap::new(n, ind.len());
    map.set(0, &[(0, 1.0)], 0.0);
    for i in 1..n {
        match held[i] {
            Some(a) => {
                map.set(i, &[], a);
            }
            None => {
                let mut p = parents[i];
                let mut off = 0.0;
                while let Some(a) = held[p] {
                    off += a;
                    p = parents[p];
                }
                map.set(i, &[(pos(i), 1.0), (pos(p), -1.0)], -off);
            }
        }
    }
    (map, ind)
}

/// The inverse of a K x K matrix (K <= 3 by its adjugate, else by
/// elimination); None if it is singular.
// the adjugate's index loops read like its formula
#[allow(clippy::needless_range_loop)]
#[inline(always)]
fn inverse<const K: usize>(a: &[[f64; K]; K]) -> Option<[[f64; K]; K]> {
    let mut inv = [[0.0; K]; K];
    match K {
        1 => {
            if a[0][0] == 0.0 || !a[0][0].is_finite() {
                return None;
            }
            inv[0][0] = 1.0 / a[0][0];
        }
        2 => {
            let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            inv[0][0] = a[1][1] / det;
            inv[0][1] = -a[0][1] / det;
            inv[1][0] = -a[1][0] / det;
            inv[1][1] = a[0][0] / det;
        }
        3 => {
            let c = |i: usize, j: usize| {
                let (i1, i2) = ((i + 1) % 3, (i + 2) % 3);
                let (j1, j2) = ((j + 1) % 3, (j + 2) % 3);
                a[i1][j1] * a[i2][j2] - a[i1][j2] * a[i2][j1]
            };
            let det = a[0][0] * c(0, 0) + a[0][1] * c(0, 1) + a[0][2] * c(0, 2);
            if det == 0.0 || !det.is_finite() {
                return None;
            }
            for i in 0..3 {
                for j in 0..3 {
                    inv[i][j] = c(j, i) / det;
                }
            }
        }
        _ => {
            let mut m = *a;
            let mut id = [[0.0; K]; K];
            for (i, row) in id.iter_mut().enumerate() {
                row[i] = 1.0;
            }
            if !solve(m.as_flattened_mut(), id.as_flattened_mut(), K, K) {
                return None;
            }
            inv = id;
        }
    }
    Some(inv)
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
    /// Joint variables from the absolute angles (every joint free: poses).
    map: CoordinateMap,
    /// Parent of each body (the root: itself).
    parents: Vec<usize>,
    /// Each body's joint point in its parent's frame, (x, z) (the root: 0).
    joint_at: [(f64, f64); MAX_DESCRIBED_BODIES],
    /// Radius of the stance contact (the rolling base).
    radius: f64,
    g_vec: (f64, f64),
    modes: Vec<CompiledMode>,
    initial_mode: usize,
    impacts: Vec<CompiledImpact>,
    /// (old coordinate, sign) per new coordinate.
    swap: Vec<(usize, f64)>,
    /// The shift added to each new angle by the swap.
    shift: Vec<f64>,
    /// The section contact (centre, radius) and the coordinate it removes.
    section_centre: Fixed,
    section_radius: f64,
    removed: usize,
    /// The joints held on the section (the initial mode's), per body.
    section_held: Vec<Option<f64>>,
    /// The state entries the section's independent coordinates keep.
    kept: Vec<usize>,
    /// Joints held on the section whose rate is a section coordinate:
    /// (body, the mode it is free in, that mode's stop guard direction).
    free_rates: Vec<(usize, usize, Direction)>,
}

/// Run `$body` with the const `$N` equal to the state size `$n` (even, at
/// most [`MAX_PLANAR_STATE`] = 10; validated at construction).
macro_rules! with_size {
    ($n:expr, $N:ident => $body:expr) => {
        with_const!($n, $N in [2, 4, 6, 8, 10] => $body)
    };
}

/// The mode a stride from `x` starts in: from `initial`, through every
/// mode change without a reset (`plain(mode, guard)`: no impact, no lock)
/// whose guard is already past its zero (at or below it for a falling
/// guard, at or above for a rising one) and accepted.
pub(crate) fn settled_mode<M: HybridModel + ?Sized>(
    model: &M,
    initial: usize,
    x: &[f64],
    plain: impl Fn(usize, usize) -> bool,
) -> usize {
    let mut mode = initial;
    for _ in 0..model.modes() {
        let next = model
            .guards(mode)
            .iter()
            .find_map(|g| match model.transition(mode, g.id) {
                Transition::Continue { mode: m } if plain(mode, g.id) => {
                    let v = model.guard(mode, g.id, x);
                    let past = match g.direction {
                        Direction::Falling => v <= 0.0,
                        Direction::Rising => v >= 0.0,
                    };
                    (past && model.guard_accepts(mode, g.id, x)).then_some(m)
                }
                _ => None,
            });
        match next {
            Some(m) => mode = m,
            None => break,
        }
    }
    mode
}

/// The index of the item called `name` (a validated description names only
/// items it has; `what` says which kind, should that ever fail).
/// The removed angle that puts the section contact on the slope: Newton
/// on `height(q) -> (h, dh/dq)` from `start`. At most a quarter radian a
/// step: near the leg's lowest position the height is flat, and a full
/// step would leap to another root (the leg a turn away). Converged at a
/// step at rounding, or when steps near it stop shrinking (a shallow
/// height's rounding).
///
/// `together`: with the legs alike, the removed body turned to its
/// counterpart's angle puts the section contact on the stance one, a root
/// that is no step, and near mid-stance the step closes in on it. When
/// the plain search lands there or fails, the search runs again on the
/// height over (q - together), which has the height's other roots only
/// (from `start`, else from either side of the trivial root), and is
/// polished on the height itself. None if no search converges.
pub(crate) fn section_root(
    start: f64,
    together: Option<f64>,
    mut height: impl FnMut(f64) -> (f64, f64),
) -> Option<f64> {
    let mut newton = |q0: f64, deflate: Option<f64>| -> Option<f64> {
        let (mut q, mut last) = (q0, f64::INFINITY);
        for _ in 0..50 {
            let (h, dh) = height(q);
            let (f, df) = match deflate {
                None => (h, dh),
                Some(c) => (h / (q - c), (dh * (q - c) - h) / ((q - c) * (q - c))),
            };
            if !(df.is_finite() && df != 0.0 && f.is_finite()) {
                return None;
            }
            let step = (f / df).clamp(-0.25, 0.25);
            q -= step;
            let scale = 1.0 + q.abs();
            let stalled = step.abs() <= 1e-10 * scale && step.abs() >= 0.5 * last.abs();
            if step.abs() <= 1e-15 * scale || stalled {
                return Some(q);
            }
            last = step;
        }
        None
    };
    let apart = |q: f64| together.is_none_or(|c| (q - c).abs() > 1e-9 * (1.0 + c.abs()));
    if let Some(q) = newton(start, None).filter(|&q| apart(q)) {
        return Some(q);
    }
    let c = together?;
    let side = if start >= c { 0.25 } else { -0.25 };
    [start, c + side, c - side]
        .into_iter()
        .filter(|&s0| (s0 - c).abs() > 1e-6)
        .find_map(|s0| {
            let q = newton(s0, Some(c))?;
            newton(q, None).filter(|&q| apart(q))
        })
}

fn named<T>(items: &[T], name: &str, key: impl Fn(&T) -> &String, what: &str) -> usize {
    items
        .iter()
        .position(|item| key(item) == name)
        .unwrap_or_else(|| unreachable!("validated: a {what} called {name:?}"))
}

impl DescribedWalker {
    /// Validate `description` and compile it (see the module doc).
    pub fn new(description: Description) -> Result<Self, CoreError> {
        let r = description.validate()?;
        if description.is_3d() {
            return Err(CoreError::invalid(
                "space",
                "a 3-D description: DescribedWalker3D runs it",
            ));
        }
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
        let fixed = |point: usize| (r.point_bodies[point], d.points[point].local);
        // names were checked by `Description::validate`: each one is found
        let point_index = |name: &str| named(&d.points, name, |p| &p.name, "point");
        let contact_index = |name: &str| named(&d.contacts, name, |c| &c.name, "contact");
        let impact_index = |name: &str| named(&d.impacts, name, |m| &m.name, "impact");
        let body_index = |name: &str| named(&d.bodies, name, |b| &b.name, "body");
        let mode_index = |name: &str| named(&d.modes, name, |m| &m.name, "mode");
        let modes = d
            .modes
            .iter()
            .map(|m| {
                let mut held = vec![None; n];
                for h in &m.held {
                    held[body_index(&h.joint)] = Some(h.angle);
                }
                let (mmap, ind) = mode_map(&r.parents, &held);
                let closed = if ind.len() <= MAX_PLANAR_COORDS {
                    PlanarClosedForm::compile(&tree, &mmap)
                } else {
                    None
                };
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
                            GuardFn::Height {
                                point: fixed(r.contacts[c].1),
                                radius: d.contacts[c].radius,
                            }
                        }
                        GuardKind::PointHeight { point } => GuardFn::Height {
                            point: fixed(point_index(point)),
                            radius: 0.0,
                        },
                        GuardKind::JointAtStop { joint, stop } => {
                            let j = body_index(joint);
                            GuardFn::Stop {
                                joint: j,
                                parent: r.parents[j],
                                stop: *stop,
                            }
                        }
                        GuardKind::HoldingTorque { joint, sign } => {
                            let j = body_index(joint);
                            let spec = d.bodies[j].joint.as_ref().expect("validated: a joint");
                            GuardFn::Torque {
                                joint: j,
                                sign: *sign,
                                stiffness: spec.stiffness,
                                damping: spec.damping,
                            }
                        }
                        GuardKind::Turned => unreachable!("validated: a planar description"),
                    };
                    let (transition, reset) = match &g.outcome {
                        GuardOutcome::Impact { impact } => {
                            (Transition::EndStride, Reset::Impact(impact_index(impact)))
                        }
                        GuardOutcome::Fall { reason } => (
                            Transition::Fall(Name::from(reason.as_str())),
                            Reset::Identity,
                        ),
                        GuardOutcome::Continue { mode, lock } => (
                            Transition::Continue {
                                mode: mode_index(mode),
                            },
                            match lock {
                                Some(j) => Reset::Lock(body_index(j)),
                                None => Reset::Identity,
                            },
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
                        reset,
                    });
                }
                let k = ind.len();
                let mut ind_at = [0; MAX_DESCRIBED_BODIES];
                ind_at[..ind.len()].copy_from_slice(&ind);
                let mut acc_of = [0; MAX_DESCRIBED_BODIES];
                for (i, acc) in acc_of.iter_mut().enumerate().take(n) {
                    let mut a = i;
                    while held[a].is_some() {
                        a = r.parents[a];
                    }
                    *acc = ind.iter().position(|&j| j == a).expect("a free body");
                }
                CompiledMode {
                    guards,
                    specs,
                    held,
                    ind,
                    ind_at,
                    acc_of,
                    map: mmap,
                    size_index: size_index(k, n),
                    closed,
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
                    held: m.held.iter().map(|h| body_index(h)).collect(),
                    release: m.release.as_ref().map(|rel| {
                        (
                            m.held
                                .iter()
                                .position(|h| *h == rel.joint)
                                .expect("validated"),
                            rel.sign,
                        )
                    }),
                }
            })
            .collect::<Vec<_>>();
        let (sc, removed) = r.section;
        let section_held: Vec<Option<f64>> = {
            let m: &Vec<CompiledMode> = &modes;
            m[r.initial_mode].held.clone()
        };
        let free_rate = |i: usize| r.free_rates.iter().any(|f| f.0 == i);
        let kept: Vec<usize> = (0..2 * n)
            .filter(|&i| {
                i != removed && (section_held[i % n].is_none() || (i >= n && free_rate(i - n)))
            })
            .collect();
        let (gs, gc) = d.slope.sin_cos();
        let mut joint_at = [(0.0, 0.0); MAX_DESCRIBED_BODIES];
        for (i, b) in tree.bodies.iter().enumerate().skip(1) {
            let o = b.joint.as_ref().expect("a joint").origin;
            joint_at[i] = (o[0], o[2]);
        }
        Ok(DescribedWalker {
            joint_at,
            n,
            free: free_tree::<Plane, f64>(&tree),
            tree,
            map,
            parents: r.parents,
            radius,
            g_vec: (d.gravity * gs, -d.gravity * gc),
            modes,
            initial_mode: r.initial_mode,
            impacts,
            swap: r.swap,
            shift: r.swap_shift,
            section_centre: fixed(r.contacts[sc].1),
            section_radius: d.contacts[sc].radius,
            removed,
            section_held,
            kept,
            free_rates: r.free_rates.clone(),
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

    /// Whether the vector field runs on the compiled closed form (in every mode).
    pub fn has_closed_form(&self) -> bool {
        self.modes.iter().all(|m| m.closed.is_some())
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

    /// World position of a fixed point at state `x`, walking its chain only:
    /// the stance contact's centre plus, body by body from the root, the
    /// vector to the next joint (then to the point) turned by the body's
    /// angle, which is its coordinate (one sine and cosine per body).
    #[inline]
    fn point_at<T: Real + Send + Sync + 'static>(&self, x: &[T], p: &Fixed) -> (T, T) {
        let mut path = [0usize; MAX_DESCRIBED_BODIES];
        let mut len = 0;
        let mut i = p.0;
        while i != 0 {
            path[len] = i;
            len += 1;
            i = self.parents[i];
        }
        let r = self.radius;
        let mut at = (x[0] * (-r), T::cst(r));
        let turned = |b: usize, v: (f64, f64), at: (T, T)| {
            let (s, c) = x[b].sin_cos();
            (at.0 + (c * v.0 - s * v.1), at.1 + (s * v.0 + c * v.1))
        };
        let mut b = 0;
        for &next in path[..len].iter().rev() {
            at = turned(b, self.joint_at[next], at);
            b = next;
        }
        turned(b, (p.1[0], p.1[2]), at)
    }

    /// Accelerations (of every angle) in `mode` at state `x`; false if the
    /// mass matrix is singular.
    fn accelerations<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        x: &[T],
        qdd: &mut [T],
    ) -> bool {
        self.accelerations_by(mode, true, x, qdd)
    }

    /// Accelerations in `mode` from its closed form (if `closed` and it has
    /// one), else from the recursive passes. A held body moves with its parent.
    fn accelerations_by<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        closed: bool,
        x: &[T],
        qdd: &mut [T],
    ) -> bool {
        let md = &self.modes[mode];
        let zero = T::cst(0.0);
        // the closed form in fixed sizes (the mass matrix kept for nothing here)
        macro_rules! closed {
            ($cf:expr, $K:literal) => {{
                let mut m = [[zero; $K]; $K];
                let (mut a, mut sn, mut cs) = ([zero; $K], [zero; $K], [zero; $K]);
                let ok = self
                    .closed_accelerations::<T, $K>($cf, md, x, &mut m, &mut a, &mut sn, &mut cs);
                for (j, &i) in md.ind.iter().enumerate() {
                    qdd[i] = a[j];
                }
                ok
            }};
        }
        let ok = match md.closed.as_ref().filter(|_| closed) {
            Some(cf) => match md.ind.len() {
                1 => closed!(cf, 1),
                2 => closed!(cf, 2),
                3 => closed!(cf, 3),
                _ => closed!(cf, 4),
            },
            None => self.recursive_accelerations(md, x, qdd),
        };
        self.follow_held(md, qdd);
        ok
    }

    /// A held body's acceleration (or rate) is its parent's (in body order,
    /// so a chain of held joints follows).
    #[inline(always)]
    fn follow_held<T: Copy>(&self, md: &CompiledMode, a: &mut [T]) {
        for i in 1..self.n {
            if md.held[i].is_some() {
                a[i] = a[self.parents[i]];
            }
        }
    }

    /// The independent coordinates' accelerations `a` in mode `md` from its
    /// closed form `cf` (K coordinates), the mass matrix `m` and the sines
    /// `sn` and cosines `cs` of the coordinates; false if it is singular.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn closed_accelerations<T: Real + Send + Sync + 'static, const K: usize>(
        &self,
        cf: &PlanarClosedForm,
        md: &CompiledMode,
        x: &[T],
        m: &mut [[T; K]; K],
        a: &mut [T; K],
        sn: &mut [T; K],
        cs: &mut [T; K],
    ) -> bool {
        let n = self.n;
        let zero = T::cst(0.0);
        let mut q = [zero; K];
        let mut qd = [zero; K];
        for j in 0..K {
            let i = md.ind_at[j];
            q[j] = x[i];
            qd[j] = x[n + i];
            (sn[j], cs[j]) = q[j].sin_cos();
        }
        let mut h = [zero; K];
        cf.equations_of_motion_trig::<T, K>(
            sn,
            cs,
            &q,
            &qd,
            self.g_vec,
            m.as_flattened_mut(),
            &mut h,
        );
        for (aj, hj) in a.iter_mut().zip(&h) {
            *aj = -*hj;
        }
        match K {
            2 => {
                let mut b2 = [a[0], a[1]];
                let ok = solve2(&[m[0][0], m[0][1], m[1][0], m[1][1]], &mut b2);
                a[..2].copy_from_slice(&b2);
                ok
            }
            // the closed form's mass matrix is symmetric to the bit
            3 => solve3_symmetric(m.as_flattened(), a),
            _ => {
                let mut mc = *m;
                solve(mc.as_flattened_mut(), a, K, 1)
            }
        }
    }

    /// The independent coordinates' accelerations by the recursive passes
    /// (written to their entries of `qdd`); false if the mass matrix is singular.
    fn recursive_accelerations<T: Real + Send + Sync + 'static>(
        &self,
        md: &CompiledMode,
        x: &[T],
        qdd: &mut [T],
    ) -> bool {
        let pose = self.pose_only(x);
        self.recursive_accelerations_at(&pose, md, x, qdd)
    }

    /// [`Self::recursive_accelerations`] at the pose of `x`.
    fn recursive_accelerations_at<T: Real + Send + Sync + 'static>(
        &self,
        pose: &Pose<'_, Plane, T>,
        md: &CompiledMode,
        x: &[T],
        qdd: &mut [T],
    ) -> bool {
        const B: usize = MAX_DESCRIBED_BODIES;
        let n = self.n;
        let k = md.ind.len();
        let zero = T::cst(0.0);
        let mut m = [zero; B * B];
        let mut h = [zero; B];
        let mut qd = [zero; B];
        for (j, &i) in md.ind.iter().enumerate() {
            qd[j] = x[n + i];
        }
        let g = (T::cst(self.g_vec.0), T::cst(self.g_vec.1));
        equations_of_motion(pose, &md.map, &qd[..k], g, &mut m[..k * k], &mut h[..k]);
        let mut b = [zero; B];
        for (bi, hi) in b.iter_mut().zip(&h[..k]) {
            *bi = -*hi;
        }
        let ok = match k {
            2 => {
                let mut b2 = [b[0], b[1]];
                let ok = solve2(&[m[0], m[1], m[2], m[3]], &mut b2);
                b[..2].copy_from_slice(&b2);
                ok
            }
            3 => solve3(&m[..9], &mut b[..3]),
            _ => solve(&mut m[..k * k], &mut b[..k], k, 1),
        };
        for (j, &i) in md.ind.iter().enumerate() {
            qdd[i] = b[j];
        }
        ok
    }

    /// The vector field and its derivative along the `M` columns of `psi`
    /// in a mode with a closed form of K coordinates: the accelerations as
    /// [`Self::rhs`] computes them, their Jacobian from the closed form's
    /// residual partials and the inverse mass matrix, then `dpsi = A psi`
    /// with A's structure (rates copied, an acceleration depending on the
    /// independent entries only, a held body's row its parent's).
    #[inline(always)]
    fn tangent_closed<const K: usize, const M: usize>(
        &self,
        cf: &PlanarClosedForm,
        md: &CompiledMode,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        let n = self.n;
        // the accelerations on dual numbers without derivative parts: the
        // same values as the dual-number pass through the whole vector
        // field gives (a quotient by the reciprocal, not f64 division)
        type V = Dual<0>;
        let mut xv = [V::constant(0.0); MAX_PLANAR_STATE];
        for (v, &xi) in xv.iter_mut().zip(x) {
            v.v = xi;
        }
        let z = V::constant(0.0);
        let mut mv = [[z; K]; K];
        let (mut av, mut sv, mut cv) = ([z; K], [z; K], [z; K]);
        let ok = self.closed_accelerations::<V, K>(
            cf,
            md,
            &xv[..2 * n],
            &mut mv,
            &mut av,
            &mut sv,
            &mut cv,
        );
        let mm: [[f64; K]; K] = mv.map(|row| row.map(|v| v.v));
        let (a, sn, cs) = (av.map(|v| v.v), sv.map(|v| v.v), cv.map(|v| v.v));
        let (psi_rows, _) = psi[..2 * n * M].as_chunks::<M>();
        let (out_rows, _) = dpsi[..2 * n * M].as_chunks_mut::<M>();
        dx[..n].copy_from_slice(&x[n..2 * n]);
        out_rows[..n].copy_from_slice(&psi_rows[n..2 * n]);
        let inv = if ok { inverse::<K>(&mm) } else { None };
        let Some(inv) = inv else {
            dx[n..2 * n].fill(f64::NAN);
            for r in &mut out_rows[n..2 * n] {
                *r = [if ok { f64::NAN } else { 0.0 }; M];
            }
            return;
        };
        for i in 0..n {
            dx[n + i] = a[md.acc_of[i]];
        }
        // d a / d (q, qd) = -M^-1 [d res / d q, d res / d qd]
        let mut qd = [0.0; K];
        for j in 0..K {
            qd[j] = x[n + md.ind_at[j]];
        }
        let mut pq = [[0.0; K]; K];
        let mut pqd = [[0.0; K]; K];
        cf.residual_partials::<K>(&sn, &cs, &qd, &a, self.g_vec, &mut pq, &mut pqd);
        // the independent bodies' rows: sum over the coordinates c of
        // (d a_j / d q_c) psi[q_c] + (d a_j / d qd_c) psi[qd_c]
        let mut rows = [[0.0; M]; K];
        for (j, acc) in rows.iter_mut().enumerate() {
            for c in 0..K {
                let ic = md.ind_at[c];
                let mut fq = 0.0;
                let mut fqd = 0.0;
                for l in 0..K {
                    fq -= inv[j][l] * pq[c][l];
                    fqd -= inv[j][l] * pqd[c][l];
                }
                let (p1, p2) = (&psi_rows[ic], &psi_rows[n + ic]);
                for e in 0..M {
                    acc[e] += fq * p1[e] + fqd * p2[e];
                }
            }
        }
        for i in 0..n {
            out_rows[n + i] = rows[md.acc_of[i]];
        }
    }
    /// Accelerations at state `x` in the initial mode by the recursive
    /// passes and from the closed form (None if the description compiles to
    /// none), for the agreement test.
    pub fn accelerations_both(&self, x: &[f64]) -> (Vec<f64>, Option<Vec<f64>>) {
        self.accelerations_both_in(self.initial_mode, x)
    }

    /// [`Self::accelerations_both`] in `mode`.
    pub fn accelerations_both_in(&self, mode: usize, x: &[f64]) -> (Vec<f64>, Option<Vec<f64>>) {
        let n = self.n;
        let mut a = vec![f64::NAN; n];
        if !self.accelerations_by(mode, false, x, &mut a) {
            a.fill(f64::NAN);
        }
        let b = self.modes[mode].closed.as_ref().map(|_| {
            let mut b = vec![f64::NAN; n];
            if !self.accelerations_by(mode, true, x, &mut b) {
                b.fill(f64::NAN);
            }
            b
        });
        (a, b)
    }

    /// The index of a mode by name.
    pub fn mode_index(&self, name: &str) -> Option<usize> {
        self.description.modes.iter().position(|m| m.name == name)
    }

    fn rhs_generic<T: Real + Send + Sync + 'static>(&self, mode: usize, x: &[T], dx: &mut [T]) {
        let n = self.n;
        let mut qdd = [T::cst(0.0); MAX_DESCRIBED_BODIES];
        if !self.accelerations(mode, x, &mut qdd[..n]) {
            qdd = [T::cst(f64::NAN); MAX_DESCRIBED_BODIES];
        }
        dx[..n].copy_from_slice(&x[n..2 * n]);
        dx[n..2 * n].copy_from_slice(&qdd[..n]);
    }

    /// [`HybridModel::rhs`] in a mode with a closed form of K coordinates
    /// (the values of [`Self::rhs_generic`], without its scratch).
    #[inline(always)]
    fn rhs_closed<const K: usize, const N: usize>(
        &self,
        cf: &PlanarClosedForm,
        md: &CompiledMode,
        x: &[f64],
        dx: &mut [f64],
    ) {
        let n = N;
        let (x, dx) = (&x[..2 * N], &mut dx[..2 * N]);
        let mut m = [[0.0; K]; K];
        let (mut a, mut sn, mut cs) = ([0.0; K], [0.0; K], [0.0; K]);
        if !self.closed_accelerations::<f64, K>(cf, md, x, &mut m, &mut a, &mut sn, &mut cs) {
            a = [f64::NAN; K];
        }
        dx[..n].copy_from_slice(&x[n..2 * n]);
        if K == N {
            // nothing held: the accelerations are the coordinates'
            dx[n..].copy_from_slice(&a[..N.min(K)]);
        } else {
            for i in 0..n {
                dx[n + i] = a[md.acc_of[i]];
            }
        }
    }

    /// The constraint torque (on the child) holding the joint of body `j` in
    /// `mode`: the joint's load from the backward Newton-Euler pass at the
    /// mode's accelerations, its spring and damper taken out.
    fn holding_torque<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        j: usize,
        (stiffness, damping): (f64, f64),
        x: &[T],
    ) -> T {
        let n = self.n;
        let md = &self.modes[mode];
        let mut qdd = [T::cst(0.0); MAX_DESCRIBED_BODIES];
        let (pose, sd) = self.pose(x);
        self.recursive_accelerations_at(&pose, md, x, &mut qdd[..n]);
        self.follow_held(md, &mut qdd[..n]);
        let sdd = self.map.apply(&qdd[..n], false);
        let g = (T::cst(self.g_vec.0), T::cst(self.g_vec.1));
        let loads = pose.inverse_dynamics(Some(&sd[..n]), &sdd[..n], Some(g));
        let v = self.tree.nbase() + j - 1;
        let mut tau = loads.tau[v];
        if stiffness != 0.0 || damping != 0.0 {
            tau = tau + pose.s[v] * stiffness + sd[v] * damping;
        }
        tau
    }

    fn guard_generic<T: Real + Send + Sync + 'static>(&self, mode: usize, id: usize, x: &[T]) -> T {
        match &self.modes[mode].specs[id].f {
            GuardFn::Height { point, radius } => self.point_at(x, point).1 - *radius,
            GuardFn::Stop {
                joint,
                parent,
                stop,
            } => x[*joint] - x[*parent] - *stop,
            GuardFn::Torque {
                joint,
                sign,
                stiffness,
                damping,
            } => self.holding_torque(mode, *joint, (*stiffness, *damping), x) * *sign,
        }
    }

    /// A plastic lock of the joint of body `j` in `mode` (kneestrike): the
    /// joint's relative rate stops; with the rolling contact ideal, the
    /// joint's impulse is the only one in the mode's coordinates. Angles
    /// stay; a held body's rate (and the locked one's) is its parent's.
    fn lock_generic<T: Real + Send + Sync + 'static>(
        &self,
        mode: usize,
        j: usize,
        x: &[T],
        out: &mut [T],
    ) {
        let n = self.n;
        let md = &self.modes[mode];
        let k = md.ind.len();
        let zero = T::cst(0.0);
        let pose = self.pose_only(x);
        let mut m = [zero; MAX_VARS * MAX_VARS];
        let mut h = [zero; MAX_VARS];
        equations_of_motion(
            &pose,
            &md.map,
            &[zero; MAX_VARS][..k],
            (zero, zero),
            &mut m[..k * k],
            &mut h[..k],
        );
        let mut row = [zero; MAX_VARS];
        for &(c, f) in md.map.terms(j) {
            row[c] = T::cst(f);
        }
        let mut qd = [zero; MAX_VARS];
        for (c, &i) in md.ind.iter().enumerate() {
            qd[c] = x[n + i];
        }
        let mut up = [zero; MAX_VARS];
        let mut mu = [zero; 1];
        out[..n].copy_from_slice(&x[..n]);
        if solve_impact(&m[..k * k], &row[..k], 1, &qd[..k], &mut up[..k], &mut mu) {
            for (c, &i) in md.ind.iter().enumerate() {
                out[n + i] = up[c];
            }
            for i in 1..n {
                if md.held[i].is_some() || i == j {
                    out[n + i] = out[n + self.parents[i]];
                }
            }
        } else {
            for o in out[n..2 * n].iter_mut() {
                *o = T::cst(f64::NAN);
            }
        }
    }

    /// The plastic impact `imp` at pre-impact pose `pose` and joint rates
    /// `sd`: the extended mass matrix, velocity before and after, the
    /// multipliers (two for the contact, one per held joint in `imp.held`
    /// order, a released joint's zero) and whether the release rule freed
    /// its joint. None if the impact's KKT system is singular.
    fn impact_solve<T: Real + Send + Sync + 'static>(
        &self,
        imp: &CompiledImpact,
        pose: &Pose<'_, Plane, T>,
        sd: &[T],
    ) -> Option<ImpactSolve<T>> {
        let zero = T::cst(0.0);
        let ext = pose.extended(&self.free);
        let ne = self.free.nvars();
        let mut me = [zero; MAX_VARS * MAX_VARS];
        extended_mass(&ext, &mut me[..ne * ne]);
        let mut u = [zero; MAX_VARS];
        pose.extended_velocity(sd, &mut u[..ne]);
        // the new pivot's contact point stops (no slip, no bounce)
        let c = pose.point(imp.centre.0, &imp.centre.1);
        // and the joints held through it keep zero relative rate
        let nc = 2 + imp.held.len();
        let mut g = [zero; (2 + MAX_VARS) * MAX_VARS];
        contact_rows(
            &ext,
            imp.centre.0,
            (c.0, c.1 - imp.radius),
            &mut g[..2 * ne],
        );
        let nbase = self.free.nbase();
        for (r, &j) in imp.held.iter().enumerate() {
            g[(2 + r) * ne + nbase + j - 1] = T::cst(1.0);
        }
        let mut up = [zero; MAX_VARS];
        let mut mu = [zero; 2 + MAX_VARS];
        let mut solved = solve_impact(
            &me[..ne * ne],
            &g[..nc * ne],
            nc,
            &u[..ne],
            &mut up[..ne],
            &mut mu[..nc],
        );
        let mut released = false;
        // the release rule: a joint whose holding impulse has the releasing
        // sign is free through the impact instead
        if let Some((k, sign)) = imp.release
            && solved
            && mu[2 + k].value() * sign > 0.0
        {
            let mut g2 = [zero; (2 + MAX_VARS) * MAX_VARS];
            let mut row = 0;
            for c in 0..nc {
                if c != 2 + k {
                    g2[row * ne..(row + 1) * ne].copy_from_slice(&g[c * ne..(c + 1) * ne]);
                    row += 1;
                }
            }
            let mut mu2 = [zero; 2 + MAX_VARS];
            solved = solve_impact(
                &me[..ne * ne],
                &g2[..(nc - 1) * ne],
                nc - 1,
                &u[..ne],
                &mut up[..ne],
                &mut mu2[..nc - 1],
            );
            // the released joint's multiplier is zero; the others shift back
            mu = [zero; 2 + MAX_VARS];
            let mut row = 0;
            for (c, m) in mu[..nc].iter_mut().enumerate() {
                if c != 2 + k {
                    *m = mu2[row];
                    row += 1;
                }
            }
            released = true;
        }
        solved.then_some(ImpactSolve {
            me,
            u,
            up,
            mu,
            released,
        })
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
        let (pose, sd) = self.pose(x);
        let Some(sol) = self.impact_solve(imp, &pose, &sd) else {
            for o in out.iter_mut() {
                *o = T::cst(f64::NAN);
            }
            return;
        };
        let ne = self.free.nvars();
        let ext = pose.extended(&self.free);
        // each body's absolute angle (the joint variables summed along its
        // chain) and angular velocity after the impact
        let after = ext.motion(&sol.up[..ne]);
        let mut angle = [T::cst(0.0); MAX_VARS];
        angle[0] = pose.s[0];
        for i in 1..n {
            angle[i] = angle[self.tree.bodies[i].parent] + pose.s[i];
        }
        for i in 0..n {
            let (from, sign, shift) = if imp.swap {
                (self.swap[i].0, self.swap[i].1, self.shift[i])
            } else {
                (i, 1.0, 0.0)
            };
            out[i] = angle[from] * sign + shift;
            out[n + i] = after.w[from] * sign;
        }
    }

    /// What the impact called `impact` does from pre-impact state `x` (see
    /// [`ImpactReport2D`]); None: no impact has that name.
    pub fn impact_report(&self, x: &[f64], impact: &str) -> Option<ImpactReport2D> {
        let d = &self.description;
        let k = d.impacts.iter().position(|m| m.name == impact)?;
        let imp = &self.impacts[k];
        let spec = &d.impacts[k];
        let (pose, sd) = self.pose(x);
        let all: Vec<usize> = (0..self.n).collect();
        let c = pose.point(imp.centre.0, &imp.centre.1);
        let at = (c.0, c.1 - imp.radius);
        let Some(sol) = self.impact_solve(imp, &pose, &sd) else {
            let nan = f64::NAN;
            return Some(ImpactReport2D {
                impulse: [nan; 2],
                held_impulses: spec.held.iter().map(|h| (h.clone(), nan)).collect(),
                released: None,
                takeoff_speed: nan,
                kinetic_before: nan,
                kinetic_after: nan,
                momentum_before: nan,
                momentum_after: nan,
            });
        };
        let ne = self.free.nvars();
        let ext = pose.extended(&self.free);
        let after = ext.motion(&sol.up[..ne]);
        // the old stance contact's lowest point: the rolling base's centre
        // less its radius
        let stance = (pose.origin[0].0, pose.origin[0].1 - self.radius);
        let released = match (imp.release, sol.released) {
            (Some((j, _)), true) => Some(spec.held[j].clone()),
            _ => None,
        };
        Some(ImpactReport2D {
            impulse: [sol.mu[0], sol.mu[1]],
            held_impulses: spec
                .held
                .iter()
                .enumerate()
                .map(|(r, h)| (h.clone(), sol.mu[2 + r]))
                .collect(),
            released,
            takeoff_speed: ext.point_velocity(&after, 0, stance).1,
            kinetic_before: quadratic(&sol.me[..ne * ne], &sol.u[..ne]),
            kinetic_after: quadratic(&sol.me[..ne * ne], &sol.up[..ne]),
            momentum_before: pose.angular_momentum(&sd[..self.n], at, &all),
            momentum_after: ext.angular_momentum(&sol.up[..ne], at, &all),
        })
    }

    /// The torque the joint of body `joint` transmits in `mode` at state
    /// `x` (its spring and damper out), from the backward Newton-Euler pass
    /// at the mode's accelerations: a held joint's holding torque (positive
    /// turns the body ahead of its parent), a free one's zero. None if no
    /// body has that name or it is the root.
    pub fn joint_torque(&self, mode: usize, joint: &str, x: &[f64]) -> Option<f64> {
        let j = self
            .description
            .bodies
            .iter()
            .position(|b| b.name == joint)
            .filter(|&j| j > 0)?;
        Some(self.holding_torque(mode, j, (0.0, 0.0), x))
    }

    /// The relative rate of a section free-rate joint, signed so that
    /// positive turns it into its stop.
    fn stop_rate(&self, x: &[f64], &(j, _, direction): &(usize, usize, Direction)) -> f64 {
        let n = self.n;
        let v = x[n + j] - x[n + self.parents[j]];
        match direction {
            Direction::Rising => v,
            Direction::Falling => -v,
        }
    }

    fn rate_tolerance(&self, x: &[f64], j: usize) -> f64 {
        1e-12 * (1.0 + x[self.n + self.parents[j]].abs())
    }

    /// A section free-rate joint turning into its stop at the start (it
    /// locks at once): (its body, the mode whose lock applies).
    fn turning_into_stop(&self, x: &[f64]) -> Option<(usize, usize)> {
        self.free_rates
            .iter()
            .find(|f| self.stop_rate(x, f) > self.rate_tolerance(x, f.0))
            .map(|&(j, mode, _)| (j, mode))
    }

    /// Fill the angles and rates of the bodies held on the section from
    /// their parents' (in body order, so a chain of held joints fills).
    fn fill_held<T: Real>(&self, x: &mut [T]) {
        let n = self.n;
        for i in 1..n {
            if let Some(a) = self.section_held[i] {
                let p = self.parents[i];
                x[i] = x[p] + a;
                if !self.free_rates.iter().any(|f| f.0 == i) {
                    x[n + i] = x[n + p];
                }
            }
        }
    }

    /// The section contact's height and its derivative with the removed
    /// angle set to `q` (held bodies following; the rest of `x` as it is).
    fn height_at(&self, x: &mut [f64], q: f64) -> (f64, f64) {
        let (n, r) = (self.n, self.removed);
        x[r] = q;
        self.fill_held(x);
        let mut xd = [Dual::<1>::constant(0.0); MAX_PLANAR_STATE];
        for (d, &v) in xd.iter_mut().zip(x.iter()) {
            d.v = v;
        }
        xd[r] = Dual::variable(q, 0);
        self.fill_held(&mut xd[..2 * n]);
        let h = self.section_height(&xd[..2 * n]);
        (h.v, h.d[0])
    }

    /// The section contact's height at angles `q` (rates unused).
    fn section_height<T: Real + Send + Sync + 'static>(&self, x: &[T]) -> T {
        self.point_at(x, &self.section_centre).1 - self.section_radius
    }

    // ----- physics for checks ---------------------------------------------

    /// Angular momentum of the whole walker about world point `about`
    /// (slope frame, the stance contact's centre at (-R a, R)).
    pub fn angular_momentum(&self, x: &[f64], about: (f64, f64)) -> f64 {
        let (pose, sd) = self.pose(x);
        let all: Vec<usize> = (0..self.n).collect();
        pose.angular_momentum(&sd, about, &all)
    }

    /// Angular momentum about world point `about` of the bodies named
    /// (None if a name is not a body).
    pub fn angular_momentum_of(
        &self,
        x: &[f64],
        about: (f64, f64),
        bodies: &[&str],
    ) -> Option<f64> {
        let d = &self.description;
        let idx: Option<Vec<usize>> = bodies
            .iter()
            .map(|b| d.bodies.iter().position(|s| s.name == *b))
            .collect();
        let (pose, sd) = self.pose(x);
        Some(pose.angular_momentum(&sd, about, &idx?))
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
        self.kept.len()
    }
    fn enter(&self, x: &[f64], out: &mut [f64]) {
        match self.turning_into_stop(x) {
            Some((j, mode)) => self.lock_generic(mode, j, x, out),
            None => out.copy_from_slice(x),
        }
    }
    fn enter_jacobian(&self, x: &[f64], jac: &mut [f64]) {
        let n = x.len();
        match self.turning_into_stop(x) {
            Some((j, mode)) => {
                with_size!(n, N => dual::jacobian::<N>(x, jac, |xd, o| self.lock_generic(mode, j, xd, o)))
            }
            None => {
                jac.fill(0.0);
                for i in 0..n {
                    jac[i * n + i] = 1.0;
                }
            }
        }
    }
    fn modes(&self) -> usize {
        self.modes.len()
    }
    fn initial_mode(&self, x: &[f64]) -> usize {
        // a joint released at heelstrike turning away from its stop
        if let Some(&(_, mode, _)) = self
            .free_rates
            .iter()
            .find(|f| self.stop_rate(x, f) < -self.rate_tolerance(x, f.0))
        {
            return mode;
        }
        // the initial mode, or where a mode change without impact is
        // already past its zero (the knee already unlocking)
        settled_mode(self, self.initial_mode, x, |mode, id| {
            matches!(self.modes[mode].specs[id].reset, Reset::Identity)
        })
    }
    fn rhs(&self, mode: usize, x: &[f64], dx: &mut [f64]) {
        let md = &self.modes[mode];
        let Some(cf) = &md.closed else {
            return self.rhs_generic(mode, x, dx);
        };
        // K independent coordinates of N bodies, both known at compile time
        // (one dense index, one jump)
        macro_rules! sized {
            ($(($I:literal, $K:literal, $N:literal)),*) => {
                match md.size_index {
                    $($I => self.rhs_closed::<$K, $N>(cf, md, x, dx),)*
                    _ => self.rhs_generic(mode, x, dx),
                }
            };
        }
        sized!(
            (0, 1, 2),
            (1, 2, 2),
            (2, 1, 3),
            (3, 2, 3),
            (4, 3, 3),
            (5, 1, 4),
            (6, 2, 4),
            (7, 3, 4),
            (8, 4, 4),
            (9, 1, 5),
            (10, 2, 5),
            (11, 3, 5),
            (12, 4, 5)
        )
    }
    fn rhs_jacobian(&self, mode: usize, x: &[f64], jac: &mut [f64]) {
        with_size!(2 * self.n, N => dual::jacobian::<N>(x, jac, |xd, o| self.rhs_generic(mode, xd, o)))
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
        let md = &self.modes[mode];
        if let Some(cf) = &md.closed {
            // the closed form's tangent, for the driver's sizes (M = the state's)
            macro_rules! closed {
                ($M:literal) => {
                    match md.ind.len() {
                        1 => return self.tangent_closed::<1, $M>(cf, md, x, psi, dx, dpsi),
                        2 => return self.tangent_closed::<2, $M>(cf, md, x, psi, dx, dpsi),
                        3 => return self.tangent_closed::<3, $M>(cf, md, x, psi, dx, dpsi),
                        _ => return self.tangent_closed::<4, $M>(cf, md, x, psi, dx, dpsi),
                    }
                };
            }
            match m {
                4 => closed!(4),
                5 => closed!(5),
                6 => closed!(6),
                8 => closed!(8),
                10 => closed!(10),
                _ => {}
            }
        }
        // one pass on duals seeded with the sensitivities' rows
        if m == self.dim() {
            with_size!(m, M => tangent::<M>(x, psi, dx, dpsi, |xd, o| self.rhs_generic(mode, xd, o)))
        } else {
            crate::hybrid::tangent_from_jacobian(self, mode, x, psi, m, dx, dpsi)
        }
    }
    fn guards(&self, mode: usize) -> &[Guard] {
        &self.modes[mode].guards
    }
    fn guard(&self, mode: usize, id: usize, x: &[f64]) -> f64 {
        self.guard_generic(mode, id, x)
    }
    fn guard_gradient(&self, mode: usize, id: usize, x: &[f64], grad: &mut [f64]) {
        with_size!(2 * self.n, N => dual::gradient::<N>(x, grad, |xd| self.guard_generic(mode, id, xd)))
    }
    fn guard_accepts(&self, mode: usize, id: usize, x: &[f64]) -> bool {
        self.modes[mode].specs[id]
            .accept
            .iter()
            .all(|(a, b)| self.point_at(x, a).0 > self.point_at(x, b).0)
    }
    fn transition(&self, mode: usize, id: usize) -> Transition {
        self.modes[mode].specs[id].transition.clone()
    }
    fn reset(&self, mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        match self.modes[mode].specs[id].reset {
            Reset::Impact(k) => self.impact_generic(&self.impacts[k], x, out),
            Reset::Lock(j) => self.lock_generic(mode, j, x, out),
            Reset::Identity => out.copy_from_slice(x),
        }
    }
    fn reset_jacobian(&self, mode: usize, id: usize, x: &[f64], jac: &mut [f64]) {
        let n = x.len();
        match self.modes[mode].specs[id].reset {
            Reset::Impact(k) => {
                let imp = &self.impacts[k];
                with_size!(n, N => dual::jacobian::<N>(x, jac, |xd, o| self.impact_generic(imp, xd, o)))
            }
            Reset::Lock(j) => {
                with_size!(n, N => dual::jacobian::<N>(x, jac, |xd, o| self.lock_generic(mode, j, xd, o)))
            }
            Reset::Identity => {
                jac.fill(0.0);
                for i in 0..n {
                    jac[i * n + i] = 1.0;
                }
            }
        }
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        // z: the kept entries (the angles but the removed and the held ones,
        // the rates but the held ones); the held ones follow their parents
        let (n, r) = (self.n, self.removed);
        x[..2 * n].fill(0.0);
        for (&i, &v) in self.kept.iter().zip(z) {
            x[i] = v;
        }
        self.fill_held(x);
        // the section contact's height zero, from the mirror image (about
        // the slope normal) of the angle the leg swap brings in
        let (from, sign) = self.swap[r];
        let start = -sign * x[from] + 0.5 * self.shift[r];
        let together = (sign > 0.0 && self.shift[r] == 0.0).then_some(x[from]);
        let q = section_root(start, together, |q| self.height_at(x, q));
        x[r] = q.unwrap_or(f64::NAN);
        self.fill_held(x);
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        for (zi, &i) in z.iter_mut().zip(&self.kept) {
            *zi = x[i];
        }
    }
    fn lift_jacobian(&self, z: &[f64], jac: &mut [f64]) {
        // ns x k: the kept entries copied, the held ones following; the
        // removed angle from the implicit function theorem,
        // d q_r / d z_c = -(dh/dz_c) / (dh/dq_r), q_r seeded last
        let (ns, k, r) = (self.dim(), self.section_dim(), self.removed);
        let mut x = [0.0; MAX_PLANAR_STATE];
        self.lift(z, &mut x[..ns]);
        let mut xd = [Dual::<MAX_PLANAR_STATE>::constant(0.0); MAX_PLANAR_STATE];
        for (d, &v) in xd.iter_mut().zip(&x[..ns]) {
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
    fn project_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        let ns = self.dim();
        jac.fill(0.0);
        for (c, &i) in self.kept.iter().enumerate() {
            jac[c * ns + i] = 1.0;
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

/// An owned name.
fn s(v: &str) -> String {
    v.to_string()
}

/// The planar walkers' heelstrike: the swing foot reaching the slope with
/// the swing foot ahead of the hip and the hip ahead of the stance foot.
fn heelstrike_guard() -> GuardSpec {
    GuardSpec {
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
    }
}

/// The planar walkers' fall: the hip reaching the ground.
fn hip_fall_guard() -> GuardSpec {
    GuardSpec {
        name: s("fall"),
        kind: GuardKind::PointHeight { point: s("hip") },
        direction: Direction::Falling,
        accept: Vec::new(),
        outcome: GuardOutcome::Fall {
            reason: s("hip reached the ground"),
        },
    }
}

/// The straight-legged planar walker of `p` (as
/// the hand-written planar walker built it, and [`Walker2D`](super::walker2d::Walker2D) runs it, with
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
            "a kneed walker (shank: Some): its description is `kneed`",
        ));
    }
    crate::error::non_negative("foot_radius", p.foot_radius)?;
    crate::error::finite("foot_offset", p.foot_offset)?;
    let leg = p.thigh;
    // the foot centre lies lf down the leg from the hip, wf ahead of it
    let lf = leg.length - p.foot_radius;
    let wf = p.foot_offset;
    let hip: C3 = [-wf, 0.0, lf];
    let spec = |name: &str, parent: Option<&str>, joint: Option<JointSpec>, com: C3| BodySpec {
        name: s(name),
        parent: parent.map(s),
        joint,
        mass: leg.mass,
        gyration: leg.gyration,
        inertia: None,
        com,
        point_masses: Vec::new(),
    };
    let mut stance = spec(
        "stance_leg",
        None,
        None,
        [leg.com_offset - wf, 0.0, lf - leg.com],
    );
    stance.point_masses.push(PointMass {
        mass: p.hip_mass,
        at: hip,
    });
    let swing = spec(
        "swing_leg",
        Some("stance_leg"),
        Some(JointSpec {
            origin: hip,
            axis: None,
            stiffness: p.hip_stiffness,
            damping: p.hip_damping,
        }),
        [leg.com_offset, 0.0, -leg.com],
    );
    let point = PointSpec::new;
    let contact =
        |name: &str, body: &str, centre: &str| ContactSpec::new(name, body, centre, p.foot_radius);
    Ok(Description {
        name: s("straight_legged"),
        space: 2,
        slope: p.slope,
        gravity: p.gravity,
        leg_length: leg.length,
        bodies: vec![stance, swing],
        points: vec![
            point("stance_foot_centre", "stance_leg", [0.0; 3]),
            point("hip", "stance_leg", hip),
            point("swing_foot_centre", "swing_leg", [wf, 0.0, -lf]),
        ],
        contacts: vec![
            contact("stance_foot", "stance_leg", "stance_foot_centre"),
            contact("swing_foot", "swing_leg", "swing_foot_centre"),
        ],
        stance: s("stance_foot"),
        modes: vec![ModeSpec {
            name: s("swing"),
            held: Vec::new(),
            guards: vec![heelstrike_guard(), hip_fall_guard()],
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
        mirror: None,
        section: SectionSpec {
            contact: s("swing_foot"),
            removes: s("swing_leg"),
            free_rates: Vec::new(),
        },
    })
}

/// The kneed planar walker of `p` (as
/// the hand-written planar walker built it with a shank)
/// written as a description: four bodies, the stance shank the root with
/// its frame at the foot centre, the stance thigh on it (the hip mass lumped
/// in), the swing thigh at the hip (spring and damper), the swing shank at
/// the swing knee; round feet of radius R whose centres sit `foot_offset`
/// ahead of the shank. The stance knee is held at its stop (thigh - shank =
/// -knee_stop) in every mode. Modes: "knee_locked" (the swing knee held at
/// its stop too) until the stop's torque on the swing shank would pull
/// ("knee unlock", to "knee_free"), "knee_free" until the swing knee
/// reaches its stop ("kneestrike": a plastic lock, to "knee_relocked"; a
/// heelstrike first is a fall), "knee_relocked" until heelstrike; with
/// `lock_knees`, one mode "knees_locked". Heelstrike holds both knees and
/// swaps the legs; on the section both feet touch, which fixes the swing
/// thigh's angle. With `release_swing_knee` (and knees not locked), the
/// thesis's rule: heelstrike releases the new swing knee (the old stance
/// knee, `stance thigh`'s joint) when holding it would take an impulse that
/// pulls, and the section keeps the swing shank's rate.
pub fn kneed(p: &PlanarParams) -> Result<Description, CoreError> {
    let Some(sh) = p.shank else {
        return Err(CoreError::invalid(
            "shank",
            "a straight-legged walker (shank: None): its description is `straight_legged`",
        ));
    };
    let release = p.release_swing_knee && !p.lock_knees;
    crate::error::non_negative("foot_radius", p.foot_radius)?;
    crate::error::finite("foot_offset", p.foot_offset)?;
    crate::error::finite("knee_stop", p.knee_stop)?;
    let th = p.thigh;
    let lf = sh.length - p.foot_radius;
    let wf = p.foot_offset;
    let stop = p.knee_stop;
    let body = |name: &str,
                parent: Option<&str>,
                joint: Option<JointSpec>,
                seg: &crate::models::planar::Segment,
                com: C3| BodySpec {
        name: s(name),
        parent: parent.map(s),
        joint,
        mass: seg.mass,
        gyration: seg.gyration,
        inertia: None,
        com,
        point_masses: Vec::new(),
    };
    let plain = |origin: C3| JointSpec {
        origin,
        axis: None,
        stiffness: 0.0,
        damping: 0.0,
    };
    let stance_shank = body(
        "stance_shank",
        None,
        None,
        &sh,
        [sh.com_offset - wf, 0.0, lf - sh.com],
    );
    let mut stance_thigh = body(
        "stance_thigh",
        Some("stance_shank"),
        Some(plain([-wf, 0.0, lf])),
        &th,
        [th.com_offset, 0.0, th.length - th.com],
    );
    stance_thigh.point_masses.push(PointMass {
        mass: p.hip_mass,
        at: [0.0, 0.0, th.length],
    });
    let swing_thigh = body(
        "swing_thigh",
        Some("stance_thigh"),
        Some(JointSpec {
            origin: [0.0, 0.0, th.length],
            axis: None,
            stiffness: p.hip_stiffness,
            damping: p.hip_damping,
        }),
        &th,
        [th.com_offset, 0.0, -th.com],
    );
    let swing_shank = body(
        "swing_shank",
        Some("swing_thigh"),
        Some(plain([0.0, 0.0, -th.length])),
        &sh,
        [sh.com_offset, 0.0, -sh.com],
    );
    let point = PointSpec::new;
    let contact =
        |name: &str, body: &str, centre: &str| ContactSpec::new(name, body, centre, p.foot_radius);
    let early = GuardSpec {
        name: s("heelstrike before kneestrike"),
        accept: vec![
            Ahead::new("hip", "stance_foot_centre"),
            Ahead::new("swing_foot_centre", "stance_foot_centre"),
        ],
        ..heelstrike_guard()
    };
    let (modes, initial) = knee_modes(
        stop,
        p.lock_knees,
        heelstrike_guard(),
        early,
        vec![hip_fall_guard()],
    );
    let swap = |from: &str| SwapEntry {
        from: s(from),
        sign: 1.0,
        shift: 0.0,
    };
    Ok(Description {
        name: s("kneed"),
        space: 2,
        slope: p.slope,
        gravity: p.gravity,
        leg_length: th.length + sh.length,
        bodies: vec![stance_shank, stance_thigh, swing_thigh, swing_shank],
        points: vec![
            point("stance_foot_centre", "stance_shank", [0.0; 3]),
            point("stance_knee", "stance_thigh", [0.0; 3]),
            point("hip", "stance_thigh", [0.0, 0.0, th.length]),
            point("swing_knee", "swing_shank", [0.0; 3]),
            point("swing_foot_centre", "swing_shank", [wf, 0.0, -lf]),
        ],
        contacts: vec![
            contact("stance_foot", "stance_shank", "stance_foot_centre"),
            contact("swing_foot", "swing_shank", "swing_foot_centre"),
        ],
        stance: s("stance_foot"),
        modes,
        initial_mode: s(initial),
        impacts: vec![ImpactSpec {
            name: s("heelstrike"),
            contact: s("swing_foot"),
            swap_legs: true,
            held: vec![s("stance_thigh"), s("swing_shank")],
            release: release.then(|| Release {
                joint: s("stance_thigh"),
                sign: -1.0,
            }),
        }],
        swap: vec![
            swap("swing_shank"),
            swap("swing_thigh"),
            swap("stance_thigh"),
            swap("stance_shank"),
        ],
        mirror: None,
        section: SectionSpec {
            contact: s("swing_foot"),
            removes: s("swing_thigh"),
            free_rates: if release {
                vec![s("swing_shank")]
            } else {
                Vec::new()
            },
        },
    })
}

/// The kneed walkers' modes (planar and 3-D alike), the stance knee held
/// at its stop (thigh - shank = -`stop`) in every one: "knee_locked" (the
/// swing knee held at its stop too) until the stop's torque on the swing
/// shank would pull ("knee unlock", to "knee_free"), "knee_free" until the
/// swing knee reaches its stop ("kneestrike": a plastic lock, to
/// "knee_relocked"; `early`, a heelstrike first, is turned into a fall),
/// "knee_relocked" until `heelstrike`; with `lock_knees` one mode,
/// "knees_locked". Each mode's guards end with `falls`. Returns the modes
/// and the initial one's name.
pub(crate) fn knee_modes(
    stop: f64,
    lock_knees: bool,
    heelstrike: GuardSpec,
    early: GuardSpec,
    falls: Vec<GuardSpec>,
) -> (Vec<ModeSpec>, &'static str) {
    let stance_knee = HeldJoint {
        joint: s("stance_thigh"),
        angle: -stop,
    };
    let swing_knee = HeldJoint {
        joint: s("swing_shank"),
        angle: stop,
    };
    let both = vec![stance_knee.clone(), swing_knee];
    let mode = |name: &str, held: Vec<HeldJoint>, own: Vec<GuardSpec>| ModeSpec {
        name: s(name),
        held,
        guards: own.into_iter().chain(falls.iter().cloned()).collect(),
    };
    if lock_knees {
        return (
            vec![mode("knees_locked", both, vec![heelstrike])],
            "knees_locked",
        );
    }
    let unlock = GuardSpec {
        name: s("knee unlock"),
        kind: GuardKind::HoldingTorque {
            joint: s("swing_shank"),
            sign: -1.0,
        },
        direction: Direction::Falling,
        accept: Vec::new(),
        outcome: GuardOutcome::Continue {
            mode: s("knee_free"),
            lock: None,
        },
    };
    let kneestrike = GuardSpec {
        name: s("kneestrike"),
        kind: GuardKind::JointAtStop {
            joint: s("swing_shank"),
            stop,
        },
        direction: Direction::Rising,
        accept: Vec::new(),
        outcome: GuardOutcome::Continue {
            mode: s("knee_relocked"),
            lock: Some(s("swing_shank")),
        },
    };
    let early = GuardSpec {
        outcome: GuardOutcome::Fall {
            reason: s("heelstrike before kneestrike (the knee never locked)"),
        },
        ..early
    };
    (
        vec![
            mode(
                "knee_locked",
                both.clone(),
                vec![heelstrike.clone(), unlock],
            ),
            mode("knee_free", vec![stance_knee], vec![kneestrike, early]),
            mode("knee_relocked", both, vec![heelstrike]),
        ],
        "knee_locked",
    )
}

/// The planar walker of `p` as a description: [`kneed`] with a shank, else
/// [`straight_legged`].
pub fn planar(p: &PlanarParams) -> Result<Description, CoreError> {
    if p.shank.is_some() {
        kneed(p)
    } else {
        straight_legged(p)
    }
}
