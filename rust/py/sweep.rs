//! Bindings of the sweeps (bifurcation diagrams) in `crate::sweep`.

use numpy::ndarray::Array3;
use numpy::{IntoPyArray, PyArray1, PyArray3, PyReadonlyArray2};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

use super::{Engine, EngineError, options, shielded};
use crate::hybrid::HybridModel;
use crate::sweep;

/// Iterate the stride map of every engine (one per parameter value):
/// `transient` strides dropped, `keep` kept. Chunks of `chunk_len`
/// consecutive values run in parallel with the GIL released; inside a chunk
/// each value starts from the last state of the previous one (from its row
/// of `x0`, shape (values, n), at the chunk's start and after a fall). Returns (points of shape
/// (values, keep, n) with NaN after a fall, the stride index of each fall or
/// -1, the reasons).
#[pyfunction]
#[pyo3(signature = (engines, x0, transient, keep, chunk_len, rtol=1e-10, atol=1e-10, t_max=None, method="dop853"))]
#[allow(clippy::too_many_arguments, clippy::type_complexity)]
pub fn bifurcation_sweep<'py>(
    py: Python<'py>,
    engines: Vec<PyRef<'py, Engine>>,
    x0: PyReadonlyArray2<'py, f64>,
    transient: usize,
    keep: usize,
    chunk_len: usize,
    rtol: f64,
    atol: f64,
    t_max: Option<f64>,
    method: &str,
) -> PyResult<(
    Bound<'py, PyArray3<f64>>,
    Bound<'py, PyArray1<i64>>,
    Vec<String>,
)> {
    let opts = options(rtol, atol, t_max, method, false, 0.0)?;
    if engines.is_empty() {
        return Err(PyValueError::new_err("values: must not be empty"));
    }
    let x0 = x0
        .as_slice()
        .map_err(|_| PyValueError::new_err("x0: must be a C-contiguous 2-D float64 array"))?
        .to_vec();
    let models: Vec<&dyn HybridModel> = engines.iter().map(|e| e.model()).collect();
    let n = models[0].state_dim();
    let rows = models.len();
    let orbits = py.detach(|| {
        shielded(|| sweep::bifurcation_sweep(&models, &x0, transient, keep, chunk_len, &opts))
    })?;
    let mut points = Vec::with_capacity(rows * keep * n);
    let mut fell = Vec::with_capacity(rows);
    let mut reasons = Vec::with_capacity(rows);
    for o in orbits {
        points.extend_from_slice(&o.points);
        fell.push(o.fell_at.map(|i| i as i64).unwrap_or(-1));
        reasons.push(o.reason);
    }
    let a = Array3::from_shape_vec((rows, keep, n), points)
        .map_err(|e| EngineError::new_err(e.to_string()))?;
    Ok((a.into_pyarray(py), fell.into_pyarray(py), reasons))
}

pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(bifurcation_sweep, m)?)?;
    Ok(())
}
