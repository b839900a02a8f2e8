//! A 3-D walker run from its [`Description`] (`space = 3`).
//!
//! [`DescribedWalker3D::new`] validates the description and compiles it
//! once: the bodies (one, a wheel, or two) into a multibody [`Tree`] on a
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
//! - lift: Newton on the section contact's lowest point for the removed
//!   coordinate; project: the rest;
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
//! [`walker3d`] writes McGeer's 3-D walker ([`Walker3D`]) as a description;
//! `tests/rust_described3d.rs` checks that the two agree.
//!
//! [`Walker3D`]: super::walker3d::Walker3D

#![allow(clippy::needless_range_loop)]

use crate::description::{
    Ahead, BodySpec, ContactKind, ContactSpec, Description, GuardKind, GuardOutcome, GuardSpec,
    ImpactSpec, JointSpec, MirrorSpec, ModeSpec, PLANAR_AXIS, PointMass, PointSpec, SectionSpec,
    SwapEntry,
};
use crate::dual::{Dual, Real, factor_spd, solve_spd, solve3, substitute_spd, tangent};
use crate::error::CoreError;
use crate::hybrid::{Direction, Guard, HybridModel, Transition};
use crate::models::described::{intern, intern_guards, settled_mode};
use crate::models::walker3d::{Walker3D, Walker3DParams};
use crate::multibody::banked_form::BankedForm;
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
        match $ns {
            6 => {
                const $K: usize = 6;
                $body
            }
            8 => {
                const $K: usize = 8;
                $body
            }
            10 => {
                const $K: usize = 10;
                $body
            }
            12 => {
                const $K: usize = 12;
                $body
            }
            _ => unreachable!("validated: at most {NC} coordinates"),
        }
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
}

#[derive(Clone, Debug)]
struct CompiledGuard {
    f: GuardFn,
    accept: Vec<(Fixed, Fixed)>,
    transition: Transition,
    /// The impact it applies (by index), if any.
    impact: Option<usize>,
}

#[derive(Clone, Debug)]
struct CompiledMode {
    guards: &'static [Guard],
    specs: Vec<CompiledGuard>,
}

/// A compiled impact: the new stance disk (centre, radius).
#[derive(Clone, Copy, Debug)]
struct CompiledImpact {
    centre: Fixed,
    radius: f64,
}

/// A 3-D walker run from its [`Description`] (see the module doc).
#[derive(Clone, Debug)]
pub struct DescribedWalker3D {
    description: Description,
    tree: Tree,
    free: Tree,
    map: CoordinateMap,
    /// The vector field's fast path (None: the recursive passes).
    form: Option<BankedForm>,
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

fn sub3<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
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
                        kind: intern(&g.name),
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
                        GuardKind::HoldingTorque { .. } => {
                            unreachable!("validated: 3-D descriptions hold no joints")
                        }
                    };
                    let (transition, impact) = match &g.outcome {
                        GuardOutcome::Impact { impact } => {
                            (Transition::EndStride, Some(impact_index(impact)))
                        }
                        GuardOutcome::Fall { reason } => (Transition::Fall(intern(reason)), None),
                        GuardOutcome::Continue { mode, .. } => (
                            Transition::Continue {
                                mode: mode_index(mode),
                            },
                            None,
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
                }
            })
            .collect();
        let (sc, removes) = r.section;
        let removed = 2 + removes;
        let ns = 2 * nc;
        let kept = (0..ns).filter(|&i| i != removed).collect();
        let (gs, gc) = d.slope.sin_cos();
        Ok(DescribedWalker3D {
            free: free_tree::<Space, f64>(&tree),
            tree,
            map,
            form,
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
        let solved = match nc {
            3 => solve_spd::<T, 3>(m, b),
            4 => solve_spd::<T, 4>(m, b),
            5 => solve_spd::<T, 5>(m, b),
            6 => solve_spd::<T, 6>(m, b),
            _ => unreachable!("validated: at most {NC} coordinates"),
        };
        if !solved {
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

    fn rhs_generic<T: Real + Send + Sync + 'static>(&self, x: &[T], dx: &mut [T]) {
        match &self.form {
            Some(f) => self.rhs_banked(f, x, dx),
            None => self.rhs_recursive(x, dx),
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

    /// The banked form's tangent with the accelerations held (as
    /// `Walker3D`'s): a = q'' from the plain M and h (M factored once), one
    /// dual pass of the residual M a + h with a fixed, seeded by `psi`
    /// (10 x 8): d a = -M^-1 d(M a + h).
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
    /// dual pass through the recursive field.
    fn tangent_section(&self, x: &[f64], psi: &[f64], dx: &mut [f64], dpsi: &mut [f64]) {
        match &self.form {
            Some(f) => self.tangent_held_dispatch(f, x, psi, dx, dpsi),
            None => {
                with_ns!(self.ns, K => tangent::<K>(x, psi, dx, dpsi, |xd, o| self.rhs_recursive(xd, o)))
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
        let mut g = [zero; 3 * NE];
        let g = &mut g[..3 * ne];
        contact_rows(&ext, cb, sub3(centre, up), g);
        let mut after_u = [zero; NE];
        let after_u = &mut after_u[..ne];
        let mut lam = [zero; 3];
        if !solve_impact(me, g, 3, u, after_u, &mut lam) {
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
        let k = ns - 1;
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
        self.ns - 1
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
            self.modes[mode].specs[id].impact.is_none()
        })
    }
    fn rhs(&self, _mode: usize, x: &[f64], dx: &mut [f64]) {
        self.rhs_generic(x, dx);
    }
    fn rhs_jacobian(&self, _mode: usize, x: &[f64], jac: &mut [f64]) {
        // nothing depends on the centre's position: the tangent along the
        // first ns unit vectors, the last two columns zero
        let (ns, nx) = (self.ns, self.nx);
        let mut eye = [0.0; NX * NS];
        for i in 0..ns {
            eye[i * ns + i] = 1.0;
        }
        let mut dx = [0.0; NX];
        let mut d = [0.0; NX * NS];
        self.tangent_section(x, &eye[..nx * ns], &mut dx[..nx], &mut d[..nx * ns]);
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
        self.tangent_section(x, psi, dx, dpsi);
    }
    fn guards(&self, mode: usize) -> &'static [Guard] {
        self.modes[mode].guards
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
        self.modes[mode].specs[id].transition
    }
    fn reset(&self, mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        match self.modes[mode].specs[id].impact {
            Some(k) => self.impact_generic(&self.impacts[k], x, out),
            None => out.copy_from_slice(x),
        }
    }
    fn reset_jacobian(&self, mode: usize, id: usize, x: &[f64], jac: &mut [f64]) {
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
        let (from, sign) = self.swap[r - 2];
        x[r] = -sign * x[2 + from] + 0.5 * self.shift[r - 2];
        let mut ok = false;
        for _ in 0..50 {
            let mut xd = [Dual::<1>::constant(0.0); NS];
            for (d, &v) in xd.iter_mut().zip(x.iter()) {
                d.v = v;
            }
            xd[r] = Dual::variable(x[r], 0);
            let h = self.section_height(&xd[..ns]);
            if !(h.d[0].is_finite() && h.d[0] != 0.0 && h.v.is_finite()) {
                break;
            }
            // at most a quarter radian a step (the height is flat near the
            // leg's lowest position)
            let step = (h.v / h.d[0]).clamp(-0.25, 0.25);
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

/// The mirror image diag(1, -1, 1) I diag(1, -1, 1) of an inertia matrix.
fn mirror_inertia(i: &[C3; 3]) -> [C3; 3] {
    let s = [1.0, -1.0, 1.0];
    std::array::from_fn(|r| std::array::from_fn(|c| i[r][c] * s[r] * s[c]))
}

/// McGeer's 3-D walker of `p` (as [`Walker3D`] builds it; the parameters
/// checked as [`Walker3D::new`] checks them) written as a description: the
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
    Walker3D::new(p.clone())?;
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
    let fall = |name: &str, kind: GuardKind, reason: &str| GuardSpec {
        name: s(name),
        kind,
        direction: Direction::Falling,
        accept: Vec::new(),
        outcome: GuardOutcome::Fall { reason: s(reason) },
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
            guards: vec![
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
                },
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
            ],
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
