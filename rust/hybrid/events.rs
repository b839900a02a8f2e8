//! Event location: the guards' signs at the start of a segment, their
//! crossings in the last integrator step, and the roots located on the
//! step's dense output.

use super::{Direction, Guard, HybridModel};
use crate::integrator::{Stepper, bracketed_root};

/// Threshold under which a guard at the start of a segment counts as zero.
pub const START_ZERO: f64 = 1e-9;

/// The signs of `guards` at state `x`, the start of a segment. A guard that
/// starts on its surface (the heelstrike surface is where every step starts)
/// takes the sign it has just after the start, from the crossing speed
/// grad(g) . f, so its root at t = 0 is not an event.
pub fn initial_signs(
    model: &dyn HybridModel,
    mode: usize,
    guards: &[Guard],
    x: &[f64],
    grad: &mut [f64],
    fx: &mut [f64],
    out: &mut Vec<f64>,
) {
    out.clear();
    for g in guards {
        let v = model.guard(mode, g.id, x);
        out.push(if v.abs() > START_ZERO {
            v
        } else {
            model.guard_gradient(mode, g.id, x, grad);
            model.rhs(mode, x, fx);
            let d: f64 = grad.iter().zip(fx.iter()).map(|(a, b)| a * b).sum();
            if d == 0.0 {
                0.0
            } else {
                d.signum() * f64::MIN_POSITIVE
            }
        });
    }
}

/// The guards that crossed zero in their direction during the last step:
/// their values at the step's end go to `g_new`, the crossings to
/// `candidates` as (NaN, guard index).
pub fn crossings(
    model: &dyn HybridModel,
    mode: usize,
    guards: &[Guard],
    y: &[f64],
    g_prev: &[f64],
    g_new: &mut Vec<f64>,
    candidates: &mut Vec<(f64, usize)>,
) {
    candidates.clear();
    g_new.clear();
    for (gi, g) in guards.iter().enumerate() {
        let v = model.guard(mode, g.id, y);
        g_new.push(v);
        let crossed = match g.direction {
            Direction::Rising => g_prev[gi] < 0.0 && v >= 0.0,
            Direction::Falling => g_prev[gi] > 0.0 && v <= 0.0,
        };
        if crossed {
            candidates.push((f64::NAN, gi));
        }
    }
}

/// Locate each candidate's root on the dense output of the last step (the
/// dense output must be prepared) to a few ulps, and sort them in time.
/// `buf` is scratch of the model's dimension.
#[allow(clippy::too_many_arguments)]
pub fn locate(
    stepper: &Stepper,
    model: &dyn HybridModel,
    mode: usize,
    guards: &[Guard],
    g_prev: &[f64],
    g_new: &[f64],
    candidates: &mut [(f64, usize)],
    buf: &mut [f64],
) {
    let n = buf.len();
    for c in candidates.iter_mut() {
        let g = &guards[c.1];
        let root = bracketed_root(
            |t| {
                stepper.interpolate(t, buf, n);
                model.guard(mode, g.id, buf)
            },
            stepper.t_old,
            stepper.t,
            g_prev[c.1],
            g_new[c.1],
        );
        c.0 = root;
    }
    candidates.sort_by(|a, b| a.0.total_cmp(&b.0));
}

/// The first located root the model accepts (`guard_accepts`: e.g. the swing
/// foot is ahead, not scuffing), with the full augmented state there left in
/// `xr` (its first `n` entries are the model's state).
pub fn first_accepted(
    stepper: &Stepper,
    model: &dyn HybridModel,
    mode: usize,
    guards: &[Guard],
    candidates: &[(f64, usize)],
    xr: &mut [f64],
    n: usize,
) -> Option<(f64, usize)> {
    let aug = xr.len();
    for &(tr, gi) in candidates {
        stepper.interpolate(tr, xr, aug);
        if model.guard_accepts(mode, guards[gi].id, &xr[..n]) {
            return Some((tr, gi));
        }
    }
    None
}
