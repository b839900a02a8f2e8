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
    o.validate()?;
    let n = model.state_dim();
    // a recorded row: the internal state, its time and its mode
    let width = model.dim() + 2;
    crate::sweep::check_size("steps", &[steps, width])?;
    if o.sample_dt > 0.0 {
        // at most t_max / dt samples a stride, plus the events' and the
        // modes' own rows: the bound is checked before anything is recorded
        let t_max = o.t_max.unwrap_or_else(|| model.default_t_max());
        let samples = steps as f64 * (t_max / o.sample_dt + 64.0);
        let limit = (crate::sweep::MAX_ENTRIES / width) as f64;
        if samples > limit {
            return Err(CoreError::invalid(
                "dt",
                format!(
                    "{steps} stride(s) of up to t_max = {t_max} sampled every dt = {} could \
                     record {samples:.3e} samples ({:.1} GB), more than the limit of {limit:.3e} \
                     samples; use a larger dt, fewer steps or a smaller t_max",
                    o.sample_dt,
                    samples * width as f64 * 8.0 / 1e9
                ),
            ));
        }
    }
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
        if walk.times.len() > super::MAX_SAMPLES / width {
            return Err(too_many_samples(walk.times.len()));
        }
        walk.events.extend(r.events.iter().map(|e| EventRecord {
            time: e.time + t0,
            ..e.clone()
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

/// The error of a recording that passed [`super::MAX_SAMPLES`].
pub(super) fn too_many_samples(samples: usize) -> CoreError {
    CoreError::invalid(
        "steps",
        format!(
            "the recorded trajectory passed {samples} samples, the most a recording may hold; \
             use fewer steps or a larger dt"
        ),
    )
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
    let out: Vec<_> = crate::pool::install(|| {
        xs.par_chunks(n)
            .map_init(
                || Workspace::new(model, opts),
                |ws, x| {
                    // once a stop is asked for, the rows left are not started
                    if crate::cancel::requested() {
                        return Err(CoreError::Cancelled);
                    }
                    stride_with(ws, model, x, opts)
                },
            )
            .collect()
    })
    .map_err(CoreError::Numerical)?;
    if crate::cancel::requested() {
        return Err(CoreError::Cancelled);
    }
    Ok(out)
}
