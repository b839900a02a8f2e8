//! One recursive multibody core for every walker.
//!
//! Layers, each in its own file:
//! - [`algebra`]: motion and force vectors and orientations, for 3-D
//!   ([`algebra::Space`]) and for the planar specialisation
//!   ([`algebra::Plane`]) of the same algebra;
//! - [`tree`]: the model description: rigid bodies, revolute joints (free,
//!   held at a stop through the coordinate map, or sprung and damped), the
//!   rolling base (planar arc, 3-D disk, or free for impacts), named points,
//!   and the linear map from a model's coordinates to joint variables;
//! - [`dynamics`]: kinematics, recursive Newton-Euler inverse dynamics, the
//!   mass matrix, point velocities and Jacobians, energy, angular momentum;
//! - [`impact`]: plastic impacts in extended coordinates;
//! - [`closed_form`]: a planar tree's equations of motion compiled once into
//!   constants (the fast path of the planar walkers' vector field);
//! - [`banked_form`]: a leg pair on a rolling disk written in its banked
//!   frame (the fast path of the 3-D walker's vector field);
//! - [`banked_tree`]: any tree on a rolling disk whose joints all turn
//!   about their parents' y axes, in the same frame (the general 3-D fast
//!   path: the kneed 3-D walker, held joints included).
//!
//! A walker model (see `models::planar`, `models::described3d`) fills a
//! [`tree::Tree`] once, at construction; every right-hand side, guard and
//! impact runs these algorithms on it. See `docs/multibody.md` for a worked
//! example (the compass gait in a dozen lines of description).

pub mod algebra;
pub mod banked_form;
pub mod banked_tree;
pub mod closed_form;
pub mod dynamics;
pub mod impact;
pub mod tree;

pub use algebra::{C3, Geometry, Plane, Space};
pub use dynamics::{Pose, equations_of_motion};
pub use tree::{BaseKind, Body, CoordinateMap, Joint, Tree};
