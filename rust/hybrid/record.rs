//! Trajectory recording: the states of a stride at the integrator's
//! accepted steps, or sampled every `dt` from the dense output, plus the
//! states just before and after every event.

use super::StrideOutcome;
use crate::integrator::Stepper;

/// Append one recorded state at time `t` in `mode`.
pub fn push(out: &mut StrideOutcome, t: f64, x: &[f64], mode: usize) {
    out.times.push(t);
    out.states.extend_from_slice(x);
    out.modes.push(mode);
}

/// Record the samples due before segment time `t_end` (the next event or
/// the step's end) from the last step's dense output, which must be
/// prepared. `next` is the next sample's stride time and advances by `dt`;
/// `t_seg0` is the segment's start in stride time. `buf` is scratch of the
/// model's dimension.
#[allow(clippy::too_many_arguments)]
pub fn samples(
    out: &mut StrideOutcome,
    stepper: &Stepper,
    t_seg0: f64,
    t_end: f64,
    next: &mut f64,
    dt: f64,
    mode: usize,
    buf: &mut [f64],
) {
    let n = buf.len();
    while *next - t_seg0 < t_end {
        stepper.interpolate(*next - t_seg0, buf, n);
        push(out, *next, buf, mode);
        *next += dt;
    }
}
