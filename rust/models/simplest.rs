//! The simplest walking model (Garcia, Chatterjee, Ruina & Coleman 1998):
//! a point mass at the hip, infinitesimal point masses at the feet, rigid
//! massless legs of unit length, in units with l = g = M = 1.
//!
//! State `(theta, theta_dot, phi, phi_dot)`: stance-leg angle from the slope
//! normal and the angle between the legs (swing leg at `theta - phi`).

use crate::error::{CoreError, slope};
use crate::hybrid::{Direction, Guard, HybridModel, Transition};

pub const HEELSTRIKE: usize = 0;
pub const FALL: usize = 1;

static GUARDS: [Guard; 2] = [
    Guard {
        id: HEELSTRIKE,
        direction: Direction::Rising,
        kind: "heelstrike",
    },
    Guard {
        id: FALL,
        direction: Direction::Falling,
        kind: "fall",
    },
];

#[derive(Clone, Debug)]
pub struct Simplest {
    pub slope: f64,
}

impl Simplest {
    pub fn new(slope_angle: f64) -> Result<Self, CoreError> {
        Ok(Simplest {
            slope: slope(slope_angle)?,
        })
    }
}

impl HybridModel for Simplest {
    fn dim(&self) -> usize {
        4
    }
    fn section_dim(&self) -> usize {
        2
    }
    #[inline]
    fn rhs(&self, _mode: usize, x: &[f64], dx: &mut [f64]) {
        let (s, c) = (x[0] - self.slope).sin_cos();
        let sp = x[2].sin();
        dx[0] = x[1];
        dx[1] = s;
        dx[2] = x[3];
        dx[3] = s + sp * (x[1] * x[1] - c);
    }
    fn rhs_jacobian(&self, _mode: usize, x: &[f64], j: &mut [f64]) {
        let (s, c) = (x[0] - self.slope).sin_cos();
        let (sp, cp) = x[2].sin_cos();
        j.fill(0.0);
        j[1] = 1.0;
        j[4] = c;
        j[11] = 1.0;
        j[12] = c + sp * s;
        j[13] = 2.0 * sp * x[1];
        j[14] = cp * (x[1] * x[1] - c);
    }
    fn guards(&self, _mode: usize) -> &'static [Guard] {
        &GUARDS
    }
    fn guard(&self, _mode: usize, id: usize, x: &[f64]) -> f64 {
        match id {
            HEELSTRIKE => x[2] - 2.0 * x[0],
            _ => x[0].cos(), // hip height above the slope
        }
    }
    fn guard_gradient(&self, _mode: usize, id: usize, x: &[f64], g: &mut [f64]) {
        g.fill(0.0);
        match id {
            HEELSTRIKE => {
                g[0] = -2.0;
                g[2] = 1.0;
            }
            _ => g[0] = -x[0].sin(),
        }
    }
    fn guard_accepts(&self, _mode: usize, id: usize, x: &[f64]) -> bool {
        // heelstrike only past mid-stance: the crossing near mid-stance is scuffing
        id != HEELSTRIKE || x[0] < 0.0
    }
    fn transition(&self, _mode: usize, id: usize) -> Transition {
        match id {
            HEELSTRIKE => Transition::EndStride,
            _ => Transition::Fall("stance leg reached the slope"),
        }
    }
    fn reset(&self, _mode: usize, _id: usize, x: &[f64], out: &mut [f64]) {
        let c = (2.0 * x[0]).cos();
        out[0] = -x[0];
        out[1] = c * x[1];
        out[2] = -2.0 * x[0];
        out[3] = c * (1.0 - c) * x[1];
    }
    fn reset_jacobian(&self, _mode: usize, _id: usize, x: &[f64], j: &mut [f64]) {
        let (s2, c) = (2.0 * x[0]).sin_cos();
        j.fill(0.0);
        j[0] = -1.0;
        j[4] = -2.0 * s2 * x[1];
        j[5] = c;
        j[8] = -2.0;
        j[12] = -2.0 * s2 * (1.0 - 2.0 * c) * x[1];
        j[13] = c * (1.0 - c);
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x[0] = z[0];
        x[1] = z[1];
        x[2] = 2.0 * z[0];
        x[3] = (1.0 - (2.0 * z[0]).cos()) * z[1];
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z[0] = x[0];
        z[1] = x[1];
    }
    fn lift_jacobian(&self, z: &[f64], j: &mut [f64]) {
        j.fill(0.0);
        j[0] = 1.0;
        j[3] = 1.0;
        j[4] = 2.0;
        j[6] = 2.0 * (2.0 * z[0]).sin() * z[1];
        j[7] = 1.0 - (2.0 * z[0]).cos();
    }
    fn project_jacobian(&self, _x: &[f64], j: &mut [f64]) {
        j.fill(0.0);
        j[0] = 1.0;
        j[5] = 1.0;
    }
    /// Energy of the hip mass (the feet are infinitesimal).
    fn energy(&self, _mode: usize, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + (x[0] - self.slope).cos()
    }
    fn kinetic_energy(&self, _mode: usize, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1]
    }
    fn default_t_max(&self) -> f64 {
        20.0
    }
}
