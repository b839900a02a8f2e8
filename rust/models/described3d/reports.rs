//! Name-keyed quantities of a [`DescribedWalker3D`] beyond its hybrid
//! system: the total mass, a body's joint axis, angular momenta of named
//! bodies about named points, and what a named impact does
//! ([`ImpactReport3D`]: the impulse, the old stance foot's takeoff speed,
//! the kinetic energy and the angular momentum about the new contact just
//! before and after).
//!
//! A child module of `described3d`, so that it reads the compiled walker
//! directly; every name is resolved through the walker's [`Description`]
//! (`None` when there is no such name).
//!
//! [`Description`]: crate::description::Description

use super::{DescribedWalker3D, NE, sub3};
use crate::multibody::C3;
use crate::multibody::impact::{contact_rows, extended_mass, quadratic, solve_impact};

/// What an impact did, in the ground frame of the step it ends (before the
/// leg swap and the left-right mirror). NaN everywhere when the impact's
/// system is singular.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImpactReport3D {
    /// Impulse on the new stance contact (ground frame).
    pub impulse: C3,
    /// Velocity of the old stance contact's lowest point along the slope
    /// normal just after (> 0: the foot leaves the ground).
    pub takeoff_speed: f64,
    /// Kinetic energy just before and just after.
    pub kinetic_before: f64,
    pub kinetic_after: f64,
    /// Angular momentum of the whole walker about the new contact point
    /// just before and just after (ground frame). A plastic impact at one
    /// point keeps it: the two agree to rounding.
    pub momentum_before: C3,
    pub momentum_after: C3,
}

impl ImpactReport3D {
    fn nan() -> Self {
        let n = f64::NAN;
        ImpactReport3D {
            impulse: [n; 3],
            takeoff_speed: n,
            kinetic_before: n,
            kinetic_after: n,
            momentum_before: [n; 3],
            momentum_after: [n; 3],
        }
    }
}

impl DescribedWalker3D {
    /// The walker's total mass: every body's and every point mass.
    pub fn total_mass(&self) -> f64 {
        self.description
            .bodies
            .iter()
            .map(|b| b.mass + b.point_masses.iter().map(|p| p.mass).sum::<f64>())
            .sum()
    }

    /// The index of the body called `name`.
    fn body_index(&self, name: &str) -> Option<usize> {
        self.description.bodies.iter().position(|b| b.name == name)
    }

    /// The world position of a named point or, when no point has the name,
    /// of a contact's lowest point, at internal state `x`.
    pub fn point_or_contact(&self, x: &[f64], name: &str) -> Option<C3> {
        self.point(x, name).or_else(|| self.contact_point(x, name))
    }

    /// The world direction (unit) of the named body's joint axis at
    /// internal state `x`; None for the root (it has no joint) or no such
    /// body.
    pub fn joint_axis(&self, x: &[f64], body: &str) -> Option<C3> {
        let b = self.body_index(body)?;
        if b == 0 {
            return None;
        }
        Some(self.pose(x).axis[b])
    }

    /// Angular momentum (ground frame) of the named bodies about world
    /// point `about` at internal state `x`; None if a name is not a body.
    pub fn angular_momentum_of(&self, x: &[f64], about: C3, bodies: &[&str]) -> Option<C3> {
        let which = bodies
            .iter()
            .map(|n| self.body_index(n))
            .collect::<Option<Vec<usize>>>()?;
        let pose = self.pose(x);
        let sd = self.map.apply(&x[self.nc..self.ns], false);
        Some(pose.angular_momentum(&sd[..self.nc], about, &which))
    }

    /// What the impact called `impact` does from pre-impact internal state
    /// `x` (see [`ImpactReport3D`]); None: no impact has that name.
    pub fn impact_report(&self, x: &[f64], impact: &str) -> Option<ImpactReport3D> {
        let d = &self.description;
        let spec = d.impacts.iter().find(|m| m.name == impact)?;
        let contact = |name: &str| {
            let c = d.contacts.iter().find(|c| c.name == name)?;
            let p = d.points.iter().find(|p| p.name == c.centre)?;
            Some((self.body_index(&p.body)?, p.local, c.radius))
        };
        let (cb, cl, radius) = contact(&spec.contact)?;
        let (sb, sl, stance_radius) = contact(&d.stance)?;
        let (nc, ns, ne) = (self.nc, self.ns, self.ne);
        let pose = self.pose(x);
        let ext = pose.extended(&self.free);
        let mut me = [0.0; NE * NE];
        let me = &mut me[..ne * ne];
        extended_mass(&ext, me);
        let sd = self.map.apply(&x[nc..ns], false);
        let mut u = [0.0; NE];
        let u = &mut u[..ne];
        pose.extended_velocity(&sd, u);
        // the new contact's lowest point, the impulse's point of action
        let at = sub3(pose.point(cb, &cl), self.disk_up(&pose, x, cb, radius));
        let mut g = [0.0; 3 * NE];
        let g = &mut g[..3 * ne];
        contact_rows(&ext, cb, at, g);
        let mut after = [0.0; NE];
        let after = &mut after[..ne];
        let mut lam = [0.0; 3];
        if !solve_impact(me, g, 3, u, after, &mut lam) {
            return Some(ImpactReport3D::nan());
        }
        let motion = ext.motion(after);
        let old = sub3(
            pose.point(sb, &sl),
            self.disk_up(&pose, x, sb, stance_radius),
        );
        let all: Vec<usize> = (0..self.tree.bodies.len()).collect();
        Some(ImpactReport3D {
            impulse: lam,
            takeoff_speed: ext.point_velocity(&motion, sb, old)[2],
            kinetic_before: quadratic(me, u),
            kinetic_after: quadratic(me, after),
            momentum_before: pose.angular_momentum(&sd[..nc], at, &all),
            momentum_after: ext.angular_momentum(after, at, &all),
        })
    }

    /// The banked form's held-accelerations tangent as compiled for any
    /// processor (no AVX dispatch), for tests: it must equal
    /// [`HybridModel::rhs_tangent`] bit for bit. None without the banked form.
    #[doc(hidden)]
    pub fn rhs_tangent_portable(
        &self,
        x: &[f64],
        psi: &[f64],
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) -> Option<()> {
        let form = self.form.as_ref()?;
        self.tangent_held(form, x, psi, dx, dpsi);
        Some(())
    }
}
