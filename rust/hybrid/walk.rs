//! The walk loop (consecutive strides with the motion recorded) and batches
//! of independent strides in parallel.

use super::{EventRecord, HybridModel, Status, StrideOptions, StrideOutcome, Workspace};
use super::{stride, stride_with};
use crate::error::CoreError;

/// A run of consecutive strides, stopped at the first fall.
#[derive(Clone, Debug)]
pub struct Walk {
    pub status: Status,
    pub times: Vec<f64>,
    pub states: Vec<f64>,
    pub modes: Vec<usize>,
    pub events: Vec<EventRecord>,
    /// State just after each completed heelstrike.
    pub section_states: Vec<f64>,
    pub periods: Vec<f64>,
}

/// Simulate `steps` consecutive strides from `x0`, recording the trajectory.
pub fn simulate(
    model: &dyn HybridModel,
    x0: &[f64],
    steps: usize,
    opts: &StrideOptions,
) -> Result<Walk, CoreError> {
    let mut o = *opts;
    o.record = true;
    o.jacobian = false;
    let n = model.state_dim();
    let mut walk = Walk {
        status: Status::Ok,
        times: Vec::new(),
        states: Vec::new(),
        modes: Vec::new(),
        events: Vec::new(),
        section_states: x0.to_vec(),
        periods: Vec::new(),
    };
    let mut x = x0.to_vec();
    let mut t0 = 0.0;
    for _ in 0..steps {
        let r = stride(model, &x, &o)?;
        walk.times.extend(r.times.iter().map(|t| t + t0));
        walk.states.extend_from_slice(&r.states);
        walk.modes.extend_from_slice(&r.modes);
        walk.events.extend(r.events.iter().map(|e| EventRecord {
            time: e.time + t0,
            kind: e.kind,
        }));
        t0 += r.period;
        if r.status != Status::Ok {
            walk.status = r.status;
            break;
        }
        walk.periods.push(r.period);
        walk.section_states.extend_from_slice(&r.state);
        x = r.state;
        debug_assert_eq!(x.len(), n);
    }
    Ok(walk)
}

/// Many strides in parallel (rayon), one per row of `xs` (row-major, n wide).
/// Each row runs the same code as [`stride`], so results are identical bit for bit.
pub fn strides(
    model: &dyn HybridModel,
    xs: &[f64],
    opts: &StrideOptions,
) -> Result<Vec<Result<StrideOutcome, CoreError>>, CoreError> {
    use rayon::prelude::*;
    opts.validate()?;
    let n = model.state_dim();
    if !xs.len().is_multiple_of(n) {
        return Err(CoreError::invalid("X", format!("must have {n} columns")));
    }
    let out: Vec<_> = xs
        .par_chunks(n)
        .map_init(
            || Workspace::new(model, opts),
            |ws, x| stride_with(ws, model, x, opts),
        )
        .collect();
    if crate::cancel::requested() {
        return Err(CoreError::Cancelled);
    }
    Ok(out)
}
