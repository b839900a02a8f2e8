//! A walker described as data: a tree of rigid bodies, the revolute joints
//! between them, the rolling contact that carries the root (the stance foot)
//! and named points, plus the linear map from a model's coordinates to the
//! joint variables.
//!
//! Body 0 is the root. Its frame's origin is the base reference point (the
//! centre of a rolling foot). Every other body hangs from a parent with a
//! lower index by a revolute joint at a point fixed in the parent frame,
//! turning about an axis fixed in the parent frame; the body's frame origin is
//! that joint point and its orientation is the parent's turned by the joint
//! angle. Masses, centres of mass (body frame, from the origin) and inertias
//! about the centre of mass (body frame) are constants.
//!
//! Joint variables s: the base's variables first, then one angle per joint in
//! body order. A model's generalised coordinates q map to them linearly,
//! s = A q + b ([`CoordinateMap`]): absolute segment angles, a knee held at its
//! stop (a row of A that is zero, b the stop angle), or the joint angles
//! themselves.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::algebra::C3;

/// Bodies in one tree, at most.
pub const MAX_BODIES: usize = 6;
/// Joint variables, at most (a free 3-D base and 4 joints).
pub const MAX_VARS: usize = 10;
/// Generalised coordinates of a model, at most.
pub const MAX_COORDS: usize = 8;

/// A revolute joint: where it sits on the parent and what it turns about.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Joint {
    /// Joint point in the parent frame.
    pub origin: C3,
    /// Unit axis in the parent frame (planar trees: -y, counter-clockwise).
    pub axis: C3,
    /// Torsional spring stiffness and damping acting on the joint angle
    /// (torque -k s - c s'); zero for a free joint.
    pub stiffness: f64,
    pub damping: f64,
}

impl Joint {
    /// A free planar joint at `origin`.
    pub fn planar(origin: C3) -> Self {
        Joint {
            origin,
            axis: [0.0, -1.0, 0.0],
            stiffness: 0.0,
            damping: 0.0,
        }
    }
    /// A free joint about `axis` at `origin`.
    pub fn revolute(origin: C3, axis: C3) -> Self {
        Joint {
            origin,
            axis,
            stiffness: 0.0,
            damping: 0.0,
        }
    }
    /// The same joint driven by a torsional spring and damper.
    pub fn with_spring(mut self, stiffness: f64, damping: f64) -> Self {
        self.stiffness = stiffness;
        self.damping = damping;
        self
    }
}

/// A rigid body.
#[derive(Clone, Debug, PartialEq)]
pub struct Body {
    pub name: String,
    pub mass: f64,
    /// Centre of mass in the body frame, from the frame origin.
    pub com: C3,
    /// Inertia about the centre of mass, body frame.
    pub inertia: [C3; 3],
    /// Parent body (ignored for the root).
    pub parent: usize,
    /// Joint to the parent (None for the root).
    pub joint: Option<Joint>,
}

impl Body {
    /// A planar segment: mass, radius of gyration about its centre of mass
    /// (about the joint axis y), centre of mass at `com`.
    pub fn segment(name: impl Into<String>, mass: f64, gyration: f64, com: C3) -> Self {
        let i = mass * gyration * gyration;
        Body {
            name: name.into(),
            mass,
            com,
            inertia: [[i, 0.0, 0.0], [0.0, i, 0.0], [0.0, 0.0, i]],
            parent: 0,
            joint: None,
        }
    }

    /// A body with principal radii of gyration (rx, ry, rz) about its
    /// centre of mass along the body axes.
    pub fn with_radii(name: impl Into<String>, mass: f64, radii: C3, com: C3) -> Self {
        Body {
            name: name.into(),
            mass,
            com,
            inertia: [
                [mass * radii[0] * radii[0], 0.0, 0.0],
                [0.0, mass * radii[1] * radii[1], 0.0],
                [0.0, 0.0, mass * radii[2] * radii[2]],
            ],
            parent: 0,
            joint: None,
        }
    }

    /// Add a point mass rigidly attached at `at` (body frame): the body
    /// becomes the composite, with the centre of mass and inertia moved by the
    /// parallel-axis theorem.
    pub fn add_point_mass(&mut self, mass: f64, at: C3) {
        let total = self.mass + mass;
        if total <= 0.0 {
            return;
        }
        let c: C3 = std::array::from_fn(|k| (self.com[k] * self.mass + at[k] * mass) / total);
        let d1: C3 = std::array::from_fn(|k| self.com[k] - c[k]);
        let d2: C3 = std::array::from_fn(|k| at[k] - c[k]);
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { 1.0 } else { 0.0 };
                let s1 = d1.iter().map(|x| x * x).sum::<f64>() * e - d1[i] * d1[j];
                let s2 = d2.iter().map(|x| x * x).sum::<f64>() * e - d2[i] * d2[j];
                self.inertia[i][j] += self.mass * s1 + mass * s2;
            }
        }
        self.mass = total;
        self.com = c;
    }
}

/// The joint that carries the root.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BaseKind {
    /// Planar rolling without slip of a circular arc of radius R centred at
    /// the root's origin: one variable, the root's angle; the centre stays at
    /// height R and moves by -R per unit angle. R = 0: a point foot.
    RollingArc { radius: f64 },
    /// 3-D rolling without slip of a disk of radius R centred at the root's
    /// origin, in the root's x-z plane: three variables, heading psi (about
    /// the slope normal z), bank phi (about the turned x), pitch theta (about
    /// the banked -y, the planar sign). Nonholonomic: the centre's velocity is
    /// w x (R z''), z'' the banked normal; its position is not a function of
    /// the angles. `steering_damping` resists the heading rate.
    RollingDisk { radius: f64, steering_damping: f64 },
    /// A free root, for impacts in extended coordinates: the linear velocity
    /// of the root's origin (2 or 3 components), then its angular velocity
    /// (1 or 3). Velocity level only.
    Free { linear: usize, angular: usize },
}

impl BaseKind {
    pub fn nvars(&self) -> usize {
        match self {
            BaseKind::RollingArc { .. } => 1,
            BaseKind::RollingDisk { .. } => 3,
            BaseKind::Free { linear, angular } => linear + angular,
        }
    }
}

/// A named point fixed on a body (feet, knees, hip) for guards, clearance and
/// drawing.
#[derive(Clone, Debug, PartialEq)]
pub struct NamedPoint {
    pub name: String,
    pub body: usize,
    pub local: C3,
}

/// A tree of rigid bodies on a base.
#[derive(Clone, Debug, PartialEq)]
pub struct Tree {
    pub bodies: Vec<Body>,
    pub base: BaseKind,
    pub points: Vec<NamedPoint>,
}

impl Tree {
    /// A tree whose root is `root` on `base`.
    pub fn new(base: BaseKind, root: Body) -> Self {
        Tree {
            bodies: vec![root],
            base,
            points: Vec::new(),
        }
    }

    /// Hang `body` from `parent` by `joint`; returns its index.
    pub fn add(&mut self, parent: usize, joint: Joint, mut body: Body) -> usize {
        assert!(parent < self.bodies.len(), "parent must be added first");
        assert!(self.bodies.len() < MAX_BODIES, "too many bodies");
        body.parent = parent;
        body.joint = Some(joint);
        self.bodies.push(body);
        self.bodies.len() - 1
    }

    /// Name a point on a body.
    pub fn name_point(&mut self, name: impl Into<String>, body: usize, local: C3) {
        self.points.push(NamedPoint {
            name: name.into(),
            body,
            local,
        });
    }

    /// The named point (body, local position); panics on a name the model
    /// did not define (a programming error, not user input).
    pub fn point(&self, name: &str) -> (usize, C3) {
        let p = self
            .points
            .iter()
            .find(|p| p.name == name)
            .unwrap_or_else(|| panic!("no point named {name}"));
        (p.body, p.local)
    }

    /// Number of joint variables.
    pub fn nvars(&self) -> usize {
        self.base.nvars() + self.bodies.len() - 1
    }

    /// Number of base variables.
    pub fn nbase(&self) -> usize {
        self.base.nvars()
    }

    /// The same bodies on another base (extended coordinates for impacts).
    pub fn on_base(&self, base: BaseKind) -> Tree {
        Tree {
            base,
            ..self.clone()
        }
    }

    pub fn total_mass(&self) -> f64 {
        self.bodies.iter().map(|b| b.mass).sum()
    }
}

/// Most coordinates one joint variable depends on.
const MAX_TERMS: usize = 4;

/// s = A q + b: joint variables from a model's coordinates (constant A),
/// stored by rows as (coordinate, factor) terms.
#[derive(Clone, Debug, PartialEq)]
pub struct CoordinateMap {
    terms: [[(usize, f64); MAX_TERMS]; MAX_VARS],
    nterms: [usize; MAX_VARS],
    pub b: [f64; MAX_VARS],
    pub nvars: usize,
    pub ncoords: usize,
}

impl CoordinateMap {
    pub fn new(nvars: usize, ncoords: usize) -> Self {
        assert!(nvars <= MAX_VARS && ncoords <= MAX_COORDS);
        CoordinateMap {
            terms: [[(0, 0.0); MAX_TERMS]; MAX_VARS],
            nterms: [0; MAX_VARS],
            b: [0.0; MAX_VARS],
            nvars,
            ncoords,
        }
    }

    /// Joint variable `var` = sum of factor * coordinate over `terms`, plus
    /// `offset`. No terms: the joint is held at `offset` (a locked joint).
    pub fn set(&mut self, var: usize, terms: &[(usize, f64)], offset: f64) -> &mut Self {
        assert!(terms.len() <= MAX_TERMS && var < self.nvars);
        for (k, &(c, f)) in terms.iter().enumerate() {
            assert!(c < self.ncoords);
            self.terms[var][k] = (c, f);
        }
        self.nterms[var] = terms.len();
        self.b[var] = offset;
        self
    }

    /// The (coordinate, factor) terms of joint variable `var`.
    #[inline(always)]
    pub fn terms(&self, var: usize) -> &[(usize, f64)] {
        &self.terms[var][..self.nterms[var]]
    }

    /// s = A q (+ b).
    #[inline(always)]
    pub fn apply<T: crate::dual::Real>(&self, q: &[T], with_offset: bool) -> [T; MAX_VARS] {
        let mut s = [T::cst(0.0); MAX_VARS];
        for (i, si) in s.iter_mut().enumerate().take(self.nvars) {
            let mut v = T::cst(if with_offset { self.b[i] } else { 0.0 });
            for &(c, f) in self.terms(i) {
                v = v + q[c] * f;
            }
            *si = v;
        }
        s
    }

    /// A^T tau: generalised forces on the coordinates.
    #[inline(always)]
    pub fn project<T: crate::dual::Real>(&self, tau: &[T], out: &mut [T]) {
        for o in out.iter_mut().take(self.ncoords) {
            *o = T::cst(0.0);
        }
        for (i, &t) in tau.iter().enumerate().take(self.nvars) {
            for &(c, f) in self.terms(i) {
                out[c] = out[c] + t * f;
            }
        }
    }
}
