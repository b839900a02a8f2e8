//! The rimless wheel: spokes of unit length at half-angle `alpha` between
//! neighbours around a point mass at the hub (l = g = 1). State
//! `(theta, theta_dot)`, the stance spoke's angle from the slope normal.
//! A step runs from theta = +alpha to theta = -alpha, where the next spoke
//! lands plastically: theta_dot+ = cos(2 alpha) theta_dot-.

use crate::error::{CoreError, slope};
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
}

impl RimlessWheel {
    pub fn new(slope_angle: f64, half_angle: f64) -> Result<Self, CoreError> {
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
        Ok(RimlessWheel { slope, half_angle })
    }

    /// The closed-form rolling fixed point of the return map (theta_dot just after impact).
    pub fn fixed_point_rate(&self) -> f64 {
        let a = self.half_angle;
        -(1.0 / (2.0 * a).tan()) * (4.0 * a.sin() * self.slope.sin()).sqrt()
    }

    /// The slope of the return map at its fixed point, cos^2(2 alpha).
    pub fn map_slope(&self) -> f64 {
        (2.0 * self.half_angle).cos().powi(2)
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
        dx[1] = (x[0] - self.slope).sin();
    }
    fn rhs_jacobian(&self, _mode: usize, x: &[f64], j: &mut [f64]) {
        j[0] = 0.0;
        j[1] = 1.0;
        j[2] = (x[0] - self.slope).cos();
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
        out[1] = (2.0 * self.half_angle).cos() * x[1];
    }
    fn reset_jacobian(&self, _mode: usize, _id: usize, _x: &[f64], j: &mut [f64]) {
        j[0] = -1.0;
        j[1] = 0.0;
        j[2] = 0.0;
        j[3] = (2.0 * self.half_angle).cos();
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
        0.5 * x[1] * x[1] + (x[0] - self.slope).cos()
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1]
    }
    fn default_t_max(&self) -> f64 {
        50.0
    }
}
