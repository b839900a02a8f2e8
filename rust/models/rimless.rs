//! The rimless wheel: a rigid wheel of mass 1 with spokes of unit length at
//! half-angle `alpha` between neighbours, its mass at the hub with a radius
//! of gyration `r` about the hub (`gyration`, in spoke lengths; 0 is a point
//! mass at the hub), l = g = 1. State `(theta, theta_dot)`, the stance
//! spoke's angle from the slope normal. Pivoting on the stance spoke's tip,
//! `(1 + r^2) theta_ddot = sin(theta - slope)`. A step runs from
//! theta = +alpha to theta = -alpha, where the next spoke lands plastically,
//! conserving angular momentum about the new contact:
//! `theta_dot+ = eta theta_dot-`, `eta = (cos 2 alpha + r^2) / (1 + r^2)`.

use crate::error::{CoreError, non_negative, slope};
use crate::hybrid::{Direction, Guard, HybridModel, Transition};

pub const SPOKE_STRIKE: usize = 0;
pub const ROLL_BACK: usize = 1;

static GUARDS: [Guard; 2] = [
    Guard {
        id: SPOKE_STRIKE,
        direction: Direction::Falling,
        kind: "heelstrike",
    },
    Guard {
        id: ROLL_BACK,
        direction: Direction::Rising,
        kind: "stopped",
    },
];

#[derive(Clone, Debug)]
pub struct RimlessWheel {
    pub slope: f64,
    pub half_angle: f64,
    /// Radius of gyration about the hub over the spoke length (>= 0).
    pub gyration: f64,
    /// 1 + gyration^2: the moment of inertia about a spoke tip.
    inertia: f64,
    /// The impact's rate ratio, (cos 2 alpha + r^2) / (1 + r^2).
    restitution: f64,
}

impl RimlessWheel {
    /// A wheel with a point mass at the hub (`gyration = 0`).
    pub fn new(slope_angle: f64, half_angle: f64) -> Result<Self, CoreError> {
        Self::with_gyration(slope_angle, half_angle, 0.0)
    }

    /// A wheel whose moment of inertia about the hub is `gyration^2` (mass 1,
    /// spoke length 1).
    pub fn with_gyration(
        slope_angle: f64,
        half_angle: f64,
        gyration: f64,
    ) -> Result<Self, CoreError> {
        let slope = slope(slope_angle)?;
        if !(half_angle.is_finite() && half_angle > 0.0 && half_angle < std::f64::consts::FRAC_PI_4)
        {
            return Err(CoreError::invalid(
                "half_angle",
                format!(
                    "must lie in (0, pi/4) radians (at least four spokes... and a cos(2 alpha) > 0), got {half_angle}"
                ),
            ));
        }
        let gyration = non_negative("gyration", gyration)?;
        let r2 = gyration * gyration;
        if !r2.is_finite() {
            return Err(CoreError::invalid(
                "gyration",
                format!("must be small enough to square (below about 1e154), got {gyration:e}"),
            ));
        }
        let inertia = 1.0 + r2;
        let restitution = ((2.0 * half_angle).cos() + r2) / inertia;
        Ok(RimlessWheel {
            slope,
            half_angle,
            gyration,
            inertia,
            restitution,
        })
    }

    /// The rate ratio of the impact, theta_dot+ / theta_dot- =
    /// (cos 2 alpha + r^2) / (1 + r^2).
    pub fn impact_ratio(&self) -> f64 {
        self.restitution
    }

    /// The closed-form rolling fixed point of the return map (theta_dot just
    /// after impact). Energy over a step gives
    /// `w_end^2 = w_start^2 + k`, `k = 4 sin(alpha) sin(slope) / (1 + r^2)`,
    /// and the impact `w_next = eta w_end`, so `w*^2 = eta^2 k / (1 - eta^2)`
    /// with `1 - eta^2 = 4 sin^2(alpha) (cos^2(alpha) + r^2) / (1 + r^2)^2`:
    /// `w* = -sqrt(eta (cos 2 alpha + r^2) / (cos^2 alpha + r^2) sin(slope) / sin(alpha))`
    /// (r = 0: `-cot(2 alpha) sqrt(4 sin(alpha) sin(slope))`), written without
    /// the cancellation in `1 - eta^2` or an overflow for large r. NaN for a
    /// slope < 0, where the wheel has no steady rolling.
    pub fn fixed_point_rate(&self) -> f64 {
        let a = self.half_angle;
        let r2 = self.gyration * self.gyration;
        let c = a.cos();
        let ratio = ((2.0 * a).cos() + r2) / (c * c + r2);
        -(self.restitution * ratio * self.slope.sin() / a.sin()).sqrt()
    }

    /// The slope of the return map at its fixed point, eta^2 =
    /// ((cos 2 alpha + r^2) / (1 + r^2))^2 (cos^2(2 alpha) for r = 0; it
    /// tends to 1 as r grows).
    pub fn map_slope(&self) -> f64 {
        self.restitution * self.restitution
    }
}

impl HybridModel for RimlessWheel {
    fn dim(&self) -> usize {
        2
    }
    fn section_dim(&self) -> usize {
        1
    }
    fn rhs(&self, _mode: usize, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = (x[0] - self.slope).sin() / self.inertia;
    }
    fn rhs_jacobian(&self, _mode: usize, x: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = (x[0] - self.slope).cos() / self.inertia;
        j[3] = 0.0;
    }
    fn guards(&self, _mode: usize) -> &'static [Guard] {
        &GUARDS
    }
    fn guard(&self, _mode: usize, id: usize, x: &[f64]) -> f64 {
        match id {
            SPOKE_STRIKE => x[0] + self.half_angle,
            _ => x[1],
        }
    }
    fn guard_gradient(&self, _mode: usize, id: usize, _x: &[f64], g: &mut [f64]) {
        match id {
            SPOKE_STRIKE => {
                g[0] = 1.0;
                g[1] = 0.0;
            }
            _ => {
                g[0] = 0.0;
                g[1] = 1.0;
            }
        }
    }
    fn transition(&self, _mode: usize, id: usize) -> Transition {
        match id {
            SPOKE_STRIKE => Transition::EndStride,
            _ => Transition::Fall("stopped and rolled back"),
        }
    }
    fn reset(&self, _mode: usize, _id: usize, x: &[f64], out: &mut [f64]) {
        out[0] = -x[0];
        out[1] = self.restitution * x[1];
    }
    fn reset_jacobian(&self, _mode: usize, _id: usize, _x: &[f64], j: &mut [f64]) {
        j[0] = -1.0;
        j[1] = 0.0;
        j[2] = 0.0;
        j[3] = self.restitution;
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x[0] = self.half_angle;
        x[1] = z[0];
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z[0] = x[1];
    }
    fn lift_jacobian(&self, _z: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
    }
    fn project_jacobian(&self, _x: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
    }
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        0.5 * self.inertia * x[1] * x[1] + (x[0] - self.slope).cos()
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        0.5 * self.inertia * x[1] * x[1]
    }
    fn default_t_max(&self) -> f64 {
        50.0
    }
}
