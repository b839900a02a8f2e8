//! The simplest walking model (Garcia, Chatterjee, Ruina & Coleman 1998):
//! a point mass at the hip, infinitesimal point masses at the feet, rigid
//! massless legs of unit length, in units with l = g = M = 1.
//!
//! State `(theta, theta_dot, phi, phi_dot)`: stance-leg angle from the slope
//! normal and the angle between the legs (swing leg at `theta - phi`).
//!
//! Optional extensions (all off by default, and then bit-for-bit the plain
//! model):
//! - `swings = n`: heelstrike counts only at the n-th accepted crossing of
//!   the guard, so the swing leg swings back and forth n - 1 extra times
//!   (multiple-swing gaits, Garcia thesis figs. 3.8, 3.9). Mode `m` of a
//!   stride is the number of crossings passed so far.
//! - `impulse = P`: a push-off impulse along the trailing leg just before
//!   heelstrike (per unit hip mass, in units of sqrt(g l)). It adds
//!   `P sin(2 theta-)` to the new stance rate (`theta- < 0`, so P > 0 speeds
//!   the walker up); the trailing foot leaves at rest, so the section
//!   relation `phi_dot+ = (1 - cos 2 theta+) theta_dot+` still holds.
//! - `hip_stiffness = k`: a torsional hip spring; `phi_ddot` gets `-k phi`.

use crate::error::{CoreError, finite, slope};
use crate::hybrid::{Direction, Guard, HybridModel, Name, Transition};

pub const HEELSTRIKE: usize = 0;
pub const FALL: usize = 1;

static GUARDS: [Guard; 2] = [
    Guard {
        id: HEELSTRIKE,
        direction: Direction::Rising,
        kind: Name::Static("heelstrike"),
    },
    Guard {
        id: FALL,
        direction: Direction::Falling,
        kind: Name::Static("fall"),
    },
];

#[derive(Clone, Debug)]
pub struct Simplest {
    pub slope: f64,
    /// Heelstrike at the `swings`-th accepted guard crossing (1: the usual walker).
    pub swings: usize,
    /// Push-off impulse applied in the heelstrike reset.
    pub impulse: f64,
    /// Hip spring stiffness in the swing equation.
    pub hip_stiffness: f64,
}

impl Simplest {
    pub fn new(slope_angle: f64) -> Result<Self, CoreError> {
        Ok(Simplest {
            slope: slope(slope_angle)?,
            swings: 1,
            impulse: 0.0,
            hip_stiffness: 0.0,
        })
    }

    /// The walker with the optional extensions (see the module docs).
    pub fn with_options(
        slope_angle: f64,
        swings: usize,
        impulse: f64,
        hip_stiffness: f64,
    ) -> Result<Self, CoreError> {
        if !(1..=16).contains(&swings) {
            return Err(CoreError::invalid(
                "swings",
                format!("must be an integer in 1..=16, got {swings}"),
            ));
        }
        Ok(Simplest {
            slope: slope(slope_angle)?,
            swings,
            impulse: finite("impulse", impulse)?,
            hip_stiffness: finite("hip_stiffness", hip_stiffness)?,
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
        if self.hip_stiffness != 0.0 {
            dx[3] -= self.hip_stiffness * x[2];
        }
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
        j[14] = cp * (x[1] * x[1] - c) - self.hip_stiffness;
    }
    fn guards(&self, _mode: usize) -> &[Guard] {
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
    fn transition(&self, mode: usize, id: usize) -> Transition {
        match id {
            HEELSTRIKE if mode + 1 < self.swings => Transition::Continue { mode: mode + 1 },
            HEELSTRIKE => Transition::EndStride,
            _ => Transition::Fall(Name::Static("stance leg reached the slope")),
        }
    }
    fn reset(&self, mode: usize, id: usize, x: &[f64], out: &mut [f64]) {
        if id == HEELSTRIKE && mode + 1 < self.swings {
            // an intermediate crossing: the swing leg passes, nothing happens
            out.copy_from_slice(x);
            return;
        }
        let (s2, c) = (2.0 * x[0]).sin_cos();
        out[0] = -x[0];
        out[2] = -2.0 * x[0];
        if self.impulse == 0.0 {
            out[1] = c * x[1];
            out[3] = c * (1.0 - c) * x[1];
        } else {
            out[1] = c * x[1] + self.impulse * s2;
            out[3] = (1.0 - c) * out[1];
        }
    }
    fn reset_jacobian(&self, mode: usize, id: usize, x: &[f64], j: &mut [f64]) {
        j.fill(0.0);
        if id == HEELSTRIKE && mode + 1 < self.swings {
            for i in 0..4 {
                j[i * 5] = 1.0;
            }
            return;
        }
        let (s2, c) = (2.0 * x[0]).sin_cos();
        j[0] = -1.0;
        j[4] = -2.0 * s2 * x[1];
        j[5] = c;
        j[8] = -2.0;
        j[12] = -2.0 * s2 * (1.0 - 2.0 * c) * x[1];
        j[13] = c * (1.0 - c);
        if self.impulse != 0.0 {
            // theta_dot+ = c w + P s2; phi_dot+ = (1 - c) theta_dot+
            let td = c * x[1] + self.impulse * s2;
            let dtd = -2.0 * s2 * x[1] + 2.0 * self.impulse * c;
            j[4] = dtd;
            j[12] = 2.0 * s2 * td + (1.0 - c) * dtd;
        }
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
        20.0 * self.swings as f64
    }
}
