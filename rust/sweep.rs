//! Brute-force sweeps of the stride map: bifurcation diagrams.
//!
//! One model per parameter value. The values are cut into chunks of
//! consecutive values; chunks run in parallel (rayon), each chunk runs its
//! values in order and starts each value from the last state of the one
//! before it (its attractor), so the diagram follows one attractor across the
//! parameter range. The first value of a chunk, and any value whose
//! predecessor fell, starts from its own row of `starts` (one start state per
//! value, e.g. the period-one gait there). The split depends only on
//! `chunk_len`, so a chunk run anywhere (another thread, another machine)
//! gives the same numbers bit for bit.

use crate::error::CoreError;
use crate::hybrid::{HybridModel, Status, StrideOptions, Workspace, check_state, stride_with};

/// The strides of one parameter value.
#[derive(Clone, Debug)]
pub struct Orbit {
    /// The kept section states, `keep` x n row-major; NaN after a fall.
    pub points: Vec<f64>,
    /// Index of the stride (0-based, transient included) at which the walker
    /// fell, if it did.
    pub fell_at: Option<usize>,
    /// Why it fell, or which numerical failure stopped it.
    pub reason: String,
    /// State after the last stride (the start of the next value).
    pub last: Vec<f64>,
}

/// Iterate the stride map of `model` from `x0`: `transient` strides thrown
/// away, then `keep` kept. A fall (or a numerical failure) stops the orbit.
pub fn orbit(
    ws: &mut Workspace,
    model: &dyn HybridModel,
    x0: &[f64],
    transient: usize,
    keep: usize,
    opts: &StrideOptions,
) -> Orbit {
    let n = model.state_dim();
    let mut points = vec![f64::NAN; keep * n];
    let mut x = x0.to_vec();
    for i in 0..transient + keep {
        match stride_with(ws, model, &x, opts) {
            Ok(r) if r.status == Status::Ok => {
                x = r.state;
                if i >= transient {
                    let k = i - transient;
                    points[k * n..(k + 1) * n].copy_from_slice(&x);
                }
            }
            Ok(r) => {
                return Orbit {
                    points,
                    fell_at: Some(i),
                    reason: r.status.reason().to_string(),
                    last: x,
                };
            }
            Err(e) => {
                return Orbit {
                    points,
                    fell_at: Some(i),
                    reason: e.to_string(),
                    last: x,
                };
            }
        }
    }
    Orbit {
        points,
        fell_at: None,
        reason: String::new(),
        last: x,
    }
}

/// Run the values of one chunk in order, each from the previous value's last
/// state (from its row of `starts` for the first one and after a fall).
pub fn chunk(
    models: &[&dyn HybridModel],
    starts: &[f64],
    transient: usize,
    keep: usize,
    opts: &StrideOptions,
) -> Vec<Orbit> {
    let mut out: Vec<Orbit> = Vec::with_capacity(models.len());
    let Some(first) = models.first() else {
        return out;
    };
    let n = first.state_dim();
    let mut ws = Workspace::new(*first, opts);
    for (i, m) in models.iter().enumerate() {
        if crate::cancel::requested() {
            break;
        }
        let start = match out.last() {
            Some(o) if o.fell_at.is_none() => o.last.clone(),
            _ => starts[i * n..(i + 1) * n].to_vec(),
        };
        out.push(orbit(&mut ws, *m, &start, transient, keep, opts));
    }
    out
}

/// Most f64 entries one result may hold (2 GiB).
pub const MAX_ENTRIES: usize = 1 << 28;

/// Check that a result of `dims` (multiplied) f64 entries fits in
/// [`MAX_ENTRIES`], before anything is allocated; the error names `name`
/// and the size it would need.
pub fn check_size(name: &str, dims: &[usize]) -> Result<usize, CoreError> {
    let shape = dims
        .iter()
        .map(|d| d.to_string())
        .collect::<Vec<_>>()
        .join(" x ");
    let entries = dims.iter().try_fold(1usize, |a, &d| a.checked_mul(d));
    match entries {
        Some(e) if e <= MAX_ENTRIES => Ok(e),
        _ => {
            let bytes = dims.iter().map(|&d| d as f64).product::<f64>() * 8.0;
            Err(CoreError::invalid(
                name,
                format!(
                    "the result ({shape} numbers) would need {:.3e} GB, more than the {:.3} GB limit",
                    bytes / 1e9,
                    MAX_ENTRIES as f64 * 8.0 / 1e9
                ),
            ))
        }
    }
}

/// The whole sweep: chunks of `chunk_len` consecutive values run in parallel.
pub fn bifurcation_sweep(
    models: &[&dyn HybridModel],
    starts: &[f64],
    transient: usize,
    keep: usize,
    chunk_len: usize,
    opts: &StrideOptions,
) -> Result<Vec<Orbit>, CoreError> {
    use rayon::prelude::*;
    opts.validate()?;
    if chunk_len == 0 {
        return Err(CoreError::invalid("chunk_len", "must be at least 1"));
    }
    if keep == 0 {
        return Err(CoreError::invalid("keep", "must be at least 1"));
    }
    let Some(first) = models.first() else {
        return Err(CoreError::invalid("values", "must not be empty"));
    };
    let n = first.state_dim();
    if models.iter().any(|m| m.state_dim() != n) {
        return Err(CoreError::invalid(
            "models",
            "must all have the same state size",
        ));
    }
    if starts.len() != models.len() * n {
        return Err(CoreError::invalid(
            "x0",
            format!("must hold one state of {n} entries per value"),
        ));
    }
    for row in starts.chunks(n) {
        check_state(*first, row, "x0")?;
    }
    check_size("keep", &[models.len(), keep, n])?;
    let chunks: Vec<Vec<Orbit>> = crate::pool::install(|| {
        models
            .par_chunks(chunk_len)
            .zip(starts.par_chunks(chunk_len * n))
            .map(|(c, s)| chunk(c, s, transient, keep, opts))
            .collect()
    })
    .map_err(CoreError::Numerical)?;
    if crate::cancel::requested() {
        return Err(CoreError::Cancelled);
    }
    Ok(chunks.into_iter().flatten().collect())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::models::rimless::RimlessWheel;

    #[test]
    fn rimless_wheel_sweep_lands_on_the_closed_form_and_chunks_do_not_matter() {
        let slopes = [0.05, 0.06, 0.07, 0.08, 0.09];
        let models: Vec<RimlessWheel> = slopes
            .iter()
            .map(|&s| RimlessWheel::new(s, 0.3).unwrap())
            .collect();
        let refs: Vec<&dyn HybridModel> = models.iter().map(|m| m as &dyn HybridModel).collect();
        let opts = StrideOptions::default();
        let starts = [0.3, -1.0].repeat(slopes.len());
        let a = bifurcation_sweep(&refs, &starts, 200, 3, 2, &opts).unwrap();
        let b = bifurcation_sweep(&refs, &starts, 200, 3, 5, &opts).unwrap();
        for (i, m) in models.iter().enumerate() {
            assert!(a[i].fell_at.is_none());
            let w = a[i].points[5];
            assert!((w - m.fixed_point_rate()).abs() < 1e-9, "{w}");
        }
        // every value reaches the same (unique) attractor, so the split only
        // changes digits below the convergence level
        for (p, q) in a.iter().zip(b.iter()) {
            for (x, y) in p.points.iter().zip(q.points.iter()) {
                assert!((x - y).abs() < 1e-9);
            }
        }
    }

    #[test]
    fn a_result_too_big_is_refused_before_allocating() {
        let m = RimlessWheel::new(0.05, 0.3).unwrap();
        let refs: Vec<&dyn HybridModel> = vec![&m];
        let opts = StrideOptions::default();
        for keep in [1usize << 40, 1 << 62, usize::MAX] {
            match bifurcation_sweep(&refs, &[0.3, -1.0], 0, keep, 1, &opts) {
                Err(CoreError::InvalidArgument { name, reason }) => {
                    assert_eq!(name, "keep");
                    assert!(reason.contains("GB"), "{reason}");
                }
                other => panic!("{other:?}"),
            }
        }
    }

    #[test]
    fn a_fall_is_marked_and_the_rest_is_nan() {
        // rolling backwards uphill: the wheel cannot get over the next spoke
        let m = RimlessWheel::new(0.01, 0.3).unwrap();
        let refs: Vec<&dyn HybridModel> = vec![&m];
        let o =
            bifurcation_sweep(&refs, &[0.3, -0.05], 0, 4, 1, &StrideOptions::default()).unwrap();
        assert_eq!(o[0].fell_at, Some(0));
        assert!(o[0].points.iter().all(|v| v.is_nan()));
    }
}
