//! Python bindings (pyo3 + rust-numpy). Thin: argument checks, conversion,
//! GIL release around the engine, panics turned into exceptions.

use std::panic::{AssertUnwindSafe, catch_unwind};

use numpy::ndarray::Array2;
use numpy::{IntoPyArray, PyReadonlyArray1, PyReadonlyArray2};
use pyo3::create_exception;
use pyo3::exceptions::{PyException, PyKeyboardInterrupt, PyValueError};
use pyo3::prelude::*;

use crate::description::Description;
use crate::error::CoreError;
use crate::hybrid::{self, HybridModel, StrideOptions};
use crate::integrator::Method;
use crate::models::described::DescribedWalker;
use crate::models::described3d::{self, DescribedWalker3D};
use crate::models::planar::{PlanarParams, Segment};
use crate::models::rimless::RimlessWheel;
use crate::models::simplest::Simplest;
use crate::models::walker2d::{self, Walker2D};
use crate::models::walker3d::{Leg3D, Walker3DParams};

mod sweep;

create_exception!(
    _core,
    EngineError,
    PyException,
    "The engine failed numerically."
);

fn to_py(e: CoreError) -> PyErr {
    match e {
        CoreError::InvalidArgument { .. } => PyValueError::new_err(e.to_string()),
        CoreError::Numerical(_) => EngineError::new_err(e.to_string()),
        CoreError::Cancelled => PyKeyboardInterrupt::new_err("cancelled"),
    }
}

/// Run `work` with the GIL released on a worker thread while this thread
/// runs Python's signal handlers every 50 ms. When one raises (Ctrl-C:
/// KeyboardInterrupt), the engine is asked to stop ([`crate::cancel`]),
/// the worker is waited for (it stops within one integrator step) and the
/// handler's exception is raised. Panics become EngineError.
/// `quick` work (one stride bounded by the model's own t_max) runs on this
/// thread with the GIL released, saving the thread start.
pub(crate) fn cancellable<T: Send>(
    py: Python<'_>,
    quick: bool,
    work: impl FnOnce() -> Result<T, CoreError> + Send,
) -> PyResult<T> {
    use std::sync::{Condvar, Mutex};
    use std::time::Duration;
    if quick {
        return py.detach(|| shielded(work));
    }
    let done = (Mutex::new(false), Condvar::new());
    let sig = &done;
    std::thread::scope(|scope| {
        let handle = scope.spawn(move || {
            let r = shielded(work);
            *sig.0.lock().unwrap_or_else(|e| e.into_inner()) = true;
            sig.1.notify_all();
            r
        });
        loop {
            // wakes as soon as the worker is done
            let finished = py.detach(|| {
                let g = sig.0.lock().unwrap_or_else(|e| e.into_inner());
                let (g, _) = sig
                    .1
                    .wait_timeout_while(g, Duration::from_millis(50), |d| !*d)
                    .unwrap_or_else(|e| e.into_inner());
                *g
            });
            if finished || handle.is_finished() {
                break;
            }
            if let Err(e) = py.check_signals() {
                crate::cancel::request();
                let _ = py.detach(|| handle.join());
                crate::cancel::clear();
                return Err(e);
            }
        }
        match handle.join() {
            Ok(r) => r,
            Err(_) => Err(EngineError::new_err(
                "internal error in the engine: worker panicked",
            )),
        }
    })
}

/// Run `f`, turning a Rust panic into an EngineError instead of letting it cross.
fn shielded<T>(f: impl FnOnce() -> Result<T, CoreError>) -> PyResult<T> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(r) => r.map_err(to_py),
        Err(p) => {
            let msg = p
                .downcast_ref::<String>()
                .cloned()
                .or_else(|| p.downcast_ref::<&str>().map(|s| s.to_string()))
                .unwrap_or_else(|| "unknown".into());
            Err(EngineError::new_err(format!(
                "internal error in the engine: {msg}"
            )))
        }
    }
}

/// A finite 1-D state of exactly `n` entries.
fn state<'a>(a: &'a PyReadonlyArray1<'_, f64>, n: usize, name: &str) -> PyResult<&'a [f64]> {
    let x = vector(a, name)?;
    hybrid::check_sized(x, n, name).map_err(to_py)?;
    Ok(x)
}

fn vector<'a>(a: &'a PyReadonlyArray1<'_, f64>, name: &str) -> PyResult<&'a [f64]> {
    a.as_slice().map_err(|_| {
        PyValueError::new_err(format!("{name}: must be a contiguous 1-D float64 array"))
    })
}

/// What one stride returned: the state just after the next heelstrike (or
/// where the walker fell), the state just before it, the step time, the
/// status ("ok" or "fell") and its reason, the events (time, kind), the
/// section Jacobian and period gradient when asked for, the right-hand-side
/// evaluations.
#[pyclass(module = "passivewalk._core", frozen, get_all)]
pub struct StrideResult {
    state: Py<numpy::PyArray1<f64>>,
    before_impact: Py<numpy::PyArray1<f64>>,
    period: f64,
    status: &'static str,
    reason: String,
    /// A tuple of (time, kind), built once.
    events: Py<pyo3::types::PyTuple>,
    /// Each event's id: its kind's index in `Engine.event_names`.
    event_ids: Vec<usize>,
    jacobian: Option<Py<numpy::PyArray2<f64>>>,
    period_gradient: Option<Py<numpy::PyArray1<f64>>>,
    rhs_evaluations: usize,
}

/// A recorded walk: sample times, internal states (rows), modes, the events
/// (times and kinds), the section state at the start and after each
/// completed step, the step periods, and how the walk ended.
#[pyclass(module = "passivewalk._core", frozen, get_all)]
pub struct WalkResult {
    times: Py<numpy::PyArray1<f64>>,
    states: Py<numpy::PyArray2<f64>>,
    modes: Py<numpy::PyArray1<usize>>,
    event_times: Py<numpy::PyArray1<f64>>,
    event_kinds: Vec<String>,
    /// Each event's id: its kind's index in `Engine.event_names`.
    event_ids: Py<numpy::PyArray1<usize>>,
    section_states: Py<numpy::PyArray2<f64>>,
    periods: Py<numpy::PyArray1<f64>>,
    status: &'static str,
    reason: String,
}

/// What a heelstrike did: the impulse on the new stance foot (planar: along
/// and normal to the slope; 3-D: ground frame), the impulsive knee torques
/// holding the new stance and swing knees (planar kneed walkers; None
/// otherwise), the old stance foot's takeoff speed, the kinetic energy
/// just before and just after, and (3-D described walkers; None otherwise)
/// the whole walker's angular momentum about the new contact point just
/// before and just after (ground frame of the step the impact ends).
#[pyclass(module = "passivewalk._core", frozen, get_all)]
pub struct ImpactReport {
    impulse: Vec<f64>,
    /// The impulsive torque at each joint held through the impact, by the
    /// joint's body (planar described walkers and Walker2D; empty in 3-D).
    held_impulses: Vec<(String, f64)>,
    takeoff_speed: f64,
    kinetic_before: f64,
    kinetic_after: f64,
    momentum_before: Option<Vec<f64>>,
    momentum_after: Option<Vec<f64>>,
}

/// A batch of strides: the end states (rows), step periods, status codes
/// (`STRIDE_OK`, `STRIDE_FELL`, `STRIDE_FAILED`) and reasons, row by row.
#[pyclass(module = "passivewalk._core", frozen, get_all)]
pub struct BatchResult {
    states: Py<numpy::PyArray2<f64>>,
    periods: Py<numpy::PyArray1<f64>>,
    codes: Py<numpy::PyArray1<u8>>,
    reasons: Vec<String>,
}

/// The point a momentum is about, from Python: a point's or contact's
/// name, or its coordinates.
enum About {
    Name(String),
    At(Vec<f64>),
}

impl About {
    fn from_py(a: &Bound<'_, PyAny>) -> PyResult<Self> {
        if let Ok(name) = a.extract::<String>() {
            return Ok(About::Name(name));
        }
        if let Ok(v) = a.extract::<PyReadonlyArray1<'_, f64>>() {
            return Ok(About::At(v.as_array().to_vec()));
        }
        a.extract::<Vec<f64>>().map(About::At).map_err(|_| {
            PyValueError::new_err(
                "about: must be a point's or contact's name or a sequence of coordinates",
            )
        })
    }

    fn missing(name: &str) -> PyErr {
        PyValueError::new_err(format!("about: no point or contact named {name:?}"))
    }
}

/// The model families the engine holds, each with its own extras.
enum Family {
    Simplest(Simplest),
    Rimless(RimlessWheel),
    Planar(Box<Walker2D>),
    Described(Box<DescribedWalker>),
    Described3D(Box<DescribedWalker3D>),
}

/// A walker model held by the engine.
#[pyclass(module = "passivewalk._core", frozen)]
pub struct Engine {
    family: Family,
    name: &'static str,
    /// The model's kinds of event (`hybrid::event_names`), once.
    event_names: Vec<String>,
}

fn segment(t: (f64, f64, f64, f64, f64)) -> Segment {
    Segment {
        mass: t.0,
        gyration: t.1,
        length: t.2,
        com: t.3,
        com_offset: t.4,
    }
}

impl Engine {
    fn new(family: Family, name: &'static str) -> Self {
        let mut e = Engine {
            family,
            name,
            event_names: Vec::new(),
        };
        e.event_names = hybrid::event_names(e.model());
        e
    }

    /// A checked mode of this model.
    fn mode(&self, mode: usize) -> PyResult<usize> {
        let m = self.model().modes();
        if mode >= m {
            let allowed = if m == 1 {
                "0".to_string()
            } else {
                format!("one of 0..={}", m - 1)
            };
            return Err(PyValueError::new_err(format!(
                "mode: must be {allowed} for the {} model, got {mode}",
                self.name
            )));
        }
        Ok(mode)
    }

    /// The model as a hybrid system.
    pub(crate) fn model(&self) -> &dyn HybridModel {
        match &self.family {
            Family::Simplest(m) => m,
            Family::Rimless(m) => m,
            Family::Planar(m) => &**m,
            Family::Described(m) => &**m,
            Family::Described3D(m) => &**m,
        }
    }

    fn described_model(&self) -> PyResult<&DescribedWalker> {
        match &self.family {
            Family::Described(w) => Ok(w),
            Family::Planar(w) => Ok(w.described()),
            _ => Err(PyValueError::new_err(format!(
                "model: {} is not a described walker",
                self.name
            ))),
        }
    }

    /// The planar described walker and its state from the checked internal
    /// state `x` (Walker2D's: in the described walker's coordinates).
    fn described_state<'a>(
        &'a self,
        x: &PyReadonlyArray1<'_, f64>,
    ) -> PyResult<(&'a DescribedWalker, Vec<f64>)> {
        if let Family::Planar(w) = &self.family {
            return Ok((w.described(), w.described_state(state(x, w.dim(), "x")?)));
        }
        let w = self.described_model()?;
        Ok((w, state(x, w.dim(), "x")?.to_vec()))
    }

    /// The 3-D described walker and a checked internal state from `x`.
    fn described3d_state<'a>(
        &'a self,
        x: &'a PyReadonlyArray1<'_, f64>,
    ) -> PyResult<(&'a DescribedWalker3D, &'a [f64])> {
        match &self.family {
            Family::Described3D(w) => Ok((w, state(x, w.dim(), "x")?)),
            _ => Err(PyValueError::new_err(format!(
                "model: {} is not a 3-D described walker",
                self.name
            ))),
        }
    }
}

#[allow(clippy::too_many_arguments)]
fn options(
    rtol: f64,
    atol: f64,
    t_max: Option<f64>,
    method: &str,
    jacobian: bool,
    dt: f64,
) -> PyResult<StrideOptions> {
    let o = StrideOptions {
        rtol,
        atol,
        t_max,
        method: Method::parse(method).map_err(to_py)?,
        jacobian,
        sample_dt: dt,
        record: false,
    };
    o.validate().map_err(to_py)?;
    Ok(o)
}

#[pymethods]
impl Engine {
    /// The simplest walker on slope `slope` (radians); heelstrike at the
    /// `swings`-th guard crossing, a push-off `impulse` in the heelstrike
    /// reset, a hip spring of stiffness `hip_stiffness`.
    #[staticmethod]
    #[pyo3(signature = (slope, swings=1, impulse=0.0, hip_stiffness=0.0))]
    fn simplest(slope: f64, swings: usize, impulse: f64, hip_stiffness: f64) -> PyResult<Self> {
        Ok(Engine::new(
            Family::Simplest(
                Simplest::with_options(slope, swings, impulse, hip_stiffness).map_err(to_py)?,
            ),
            "simplest",
        ))
    }

    /// The rimless wheel on slope `slope` with spoke half-angle `half_angle`
    /// and the hub's radius of gyration `gyration` (spoke lengths).
    #[staticmethod]
    #[pyo3(signature = (slope, half_angle, gyration=0.0))]
    fn rimless(slope: f64, half_angle: f64, gyration: f64) -> PyResult<Self> {
        Ok(Engine::new(
            Family::Rimless(
                RimlessWheel::with_gyration(slope, half_angle, gyration).map_err(to_py)?,
            ),
            "rimless",
        ))
    }

    /// The rimless wheel's closed forms: (rolling fixed point theta_rate*,
    /// return-map slope there, impact rate ratio).
    fn rimless_closed_form(&self) -> PyResult<(f64, f64, f64)> {
        match &self.family {
            Family::Rimless(m) => Ok((m.fixed_point_rate(), m.map_slope(), m.impact_ratio())),
            _ => Err(PyValueError::new_err(format!(
                "model: {} is not the rimless wheel",
                self.name
            ))),
        }
    }

    /// A planar walker of linked rigid bodies. Segments are tuples
    /// (mass, gyration, length, com, com_offset); `shank=None` for straight legs.
    #[staticmethod]
    #[pyo3(signature = (slope, thigh, shank=None, hip_mass=0.0, foot_radius=0.0, foot_offset=0.0, knee_stop=0.0, gravity=1.0, hip_stiffness=0.0, hip_damping=0.0, lock_knees=false, release_swing_knee=false))]
    #[allow(clippy::too_many_arguments)]
    fn planar(
        slope: f64,
        thigh: (f64, f64, f64, f64, f64),
        shank: Option<(f64, f64, f64, f64, f64)>,
        hip_mass: f64,
        foot_radius: f64,
        foot_offset: f64,
        knee_stop: f64,
        gravity: f64,
        hip_stiffness: f64,
        hip_damping: f64,
        lock_knees: bool,
        release_swing_knee: bool,
    ) -> PyResult<Self> {
        let w = Walker2D::new(PlanarParams {
            slope,
            gravity,
            hip_mass,
            thigh: segment(thigh),
            shank: shank.map(segment),
            foot_radius,
            foot_offset,
            knee_stop,
            hip_stiffness,
            hip_damping,
            lock_knees,
            release_swing_knee,
        })
        .map_err(to_py)?;
        Ok(Engine::new(Family::Planar(Box::new(w)), "planar"))
    }

    /// The 3-D straight-legged walker with disk feet. `leg` is (mass, length,
    /// com, com_forward, com_outward) and `inertia` the leg's 3x3 inertia about
    /// its centre of mass in the right leg's frame (9 numbers, row-major).
    /// It runs as a described walker: McGeer's walker written as a
    /// description (`described3d::walker3d`), its points, contacts, bodies
    /// and impact by the description's names.
    #[staticmethod]
    #[pyo3(signature = (slope, leg, inertia, hip_mass=0.0, hip_spacing=0.0, foot_radius=0.0, hip_stiffness=0.0, hip_damping=0.0, steering_damping=0.0, gravity=1.0))]
    #[allow(clippy::too_many_arguments)]
    fn walker3d(
        slope: f64,
        leg: (f64, f64, f64, f64, f64),
        inertia: [f64; 9],
        hip_mass: f64,
        hip_spacing: f64,
        foot_radius: f64,
        hip_stiffness: f64,
        hip_damping: f64,
        steering_damping: f64,
        gravity: f64,
    ) -> PyResult<Self> {
        let p = Walker3DParams {
            slope,
            gravity,
            leg: Leg3D {
                mass: leg.0,
                length: leg.1,
                com: leg.2,
                com_forward: leg.3,
                com_outward: leg.4,
                inertia: [
                    [inertia[0], inertia[1], inertia[2]],
                    [inertia[3], inertia[4], inertia[5]],
                    [inertia[6], inertia[7], inertia[8]],
                ],
            },
            hip_mass,
            hip_spacing,
            foot_radius,
            hip_stiffness,
            hip_damping,
            steering_damping,
        };
        let d = described3d::walker3d(&p).map_err(to_py)?;
        Ok(Engine::new(
            Family::Described3D(Box::new(DescribedWalker3D::new(d).map_err(to_py)?)),
            "walker3d",
        ))
    }

    /// A walker from its description, as JSON (the layout of a TOML walker
    /// file; see `Description`): planar, or 3-D with `space = 3`.
    /// ValueError naming the field at fault.
    #[staticmethod]
    fn described(description: &str) -> PyResult<Self> {
        let d = Description::from_json(description).map_err(to_py)?;
        let family = if d.space == 3 {
            Family::Described3D(Box::new(DescribedWalker3D::new(d).map_err(to_py)?))
        } else {
            Family::Described(Box::new(DescribedWalker::new(d).map_err(to_py)?))
        };
        Ok(Engine::new(family, "described"))
    }

    /// The walker's description as JSON: a described walker's own, a planar
    /// or 3-D walker's as the builders write it (every default filled in), a
    /// rimless wheel's in 3-D.
    fn description(&self) -> PyResult<String> {
        match &self.family {
            Family::Described(w) => Ok(w.description().to_json()),
            Family::Described3D(w) => Ok(w.description().to_json()),
            Family::Planar(w) => Ok(w.description().to_json()),
            Family::Rimless(w) => Ok(w.description3d().map_err(to_py)?.to_json()),
            _ => Err(PyValueError::new_err(format!(
                "model: {} has no description",
                self.name
            ))),
        }
    }

    /// Described walkers and Walker2D (its internal state): the named points (in the description's order) at
    /// internal state `x`, as an (n, 2) array (planar: along the slope,
    /// normal) or (n, 3) (3-D: ground frame).
    fn named_points<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let (v, cols) = match &self.family {
            Family::Described3D(w) => {
                let x = state(&x, w.dim(), "x")?;
                let v: Vec<f64> = w
                    .description()
                    .points
                    .iter()
                    .flat_map(|p| w.point(x, &p.name).unwrap_or([f64::NAN; 3]))
                    .collect();
                (v, 3)
            }
            _ => {
                let (w, x) = self.described_state(&x)?;
                let x = x.as_slice();
                let v: Vec<f64> = w
                    .description()
                    .points
                    .iter()
                    .flat_map(|p| {
                        let (a, b) = w.point(x, &p.name).unwrap_or((f64::NAN, f64::NAN));
                        [a, b]
                    })
                    .collect();
                (v, 2)
            }
        };
        let n = v.len() / cols;
        Ok(Array2::from_shape_vec((n, cols), v)
            .map_err(|e| EngineError::new_err(e.to_string()))?
            .into_pyarray(py))
    }

    /// Described walkers and Walker2D (its internal state): the lowest point of the contact `contact` at
    /// internal state `x` (2 or 3 coordinates, as `named_points`).
    fn contact_point(&self, x: PyReadonlyArray1<'_, f64>, contact: &str) -> PyResult<Vec<f64>> {
        let missing = || PyValueError::new_err(format!("contact: no contact named {contact:?}"));
        match &self.family {
            Family::Described3D(w) => {
                let x = state(&x, w.dim(), "x")?;
                Ok(w.contact_point(x, contact).ok_or_else(missing)?.to_vec())
            }
            _ => {
                let (w, x) = self.described_state(&x)?;
                let x = x.as_slice();
                let (a, b) = w.contact_point(x, contact).ok_or_else(missing)?;
                Ok(vec![a, b])
            }
        }
    }

    /// Described walkers and Walker2D (its internal state): a named point's position at internal state `x`
    /// (2 or 3 coordinates, as `named_points`).
    fn point(&self, x: PyReadonlyArray1<'_, f64>, name: &str) -> PyResult<Vec<f64>> {
        let missing = |d: &Description| {
            let known: Vec<&str> = d.points.iter().map(|p| p.name.as_str()).collect();
            PyValueError::new_err(format!("name: no point named {name:?}; known: {known:?}"))
        };
        match &self.family {
            Family::Described3D(w) => {
                let x = state(&x, w.dim(), "x")?;
                Ok(w.point(x, name)
                    .ok_or_else(|| missing(w.description()))?
                    .to_vec())
            }
            _ => {
                let (w, x) = self.described_state(&x)?;
                let x = x.as_slice();
                let (a, b) = w.point(x, name).ok_or_else(|| missing(w.description()))?;
                Ok(vec![a, b])
            }
        }
    }

    /// Described walkers and Walker2D (its internal state): the total mass (every body and point mass).
    fn total_mass(&self) -> PyResult<f64> {
        match &self.family {
            Family::Described3D(w) => Ok(w.total_mass()),
            _ => Ok(self
                .described_model()?
                .description()
                .bodies
                .iter()
                .map(|b| b.mass + b.point_masses.iter().map(|p| p.mass).sum::<f64>())
                .sum()),
        }
    }

    /// Described walkers and Walker2D (its internal state): angular momentum of the bodies named (all of them
    /// when None) about `about`: a point's or contact's name (a named point
    /// first, else the contact's lowest point) or its 2 (planar) or 3 (3-D)
    /// coordinates. One entry planar, three in 3-D (ground frame).
    #[pyo3(signature = (x, about, bodies=None))]
    fn angular_momentum(
        &self,
        x: PyReadonlyArray1<'_, f64>,
        about: &Bound<'_, PyAny>,
        bodies: Option<Vec<String>>,
    ) -> PyResult<Vec<f64>> {
        let about = About::from_py(about)?;
        let not_bodies = |b: &[String]| {
            PyValueError::new_err(format!("bodies: not all bodies of the walker: {b:?}"))
        };
        if let Family::Described3D(w) = &self.family {
            let x = state(&x, w.dim(), "x")?;
            let a: [f64; 3] = match about {
                About::Name(n) => w
                    .point_or_contact(x, &n)
                    .ok_or_else(|| About::missing(&n))?,
                About::At(v) => v.as_slice().try_into().map_err(|_| {
                    PyValueError::new_err(format!("about: must have 3 entries, got {}", v.len()))
                })?,
            };
            return match bodies {
                None => Ok(w.angular_momentum(x, a).to_vec()),
                Some(b) => {
                    let names: Vec<&str> = b.iter().map(String::as_str).collect();
                    let h = w
                        .angular_momentum_of(x, a, &names)
                        .ok_or_else(|| not_bodies(&b))?;
                    Ok(h.to_vec())
                }
            };
        }
        let (w, x) = self.described_state(&x)?;
        let x = x.as_slice();
        let about = match about {
            About::Name(n) => w
                .point(x, &n)
                .or_else(|| w.contact_point(x, &n))
                .ok_or_else(|| About::missing(&n))?,
            About::At(v) => match v.as_slice() {
                [a0, a1] => (*a0, *a1),
                _ => {
                    return Err(PyValueError::new_err(format!(
                        "about: must have 2 entries, got {}",
                        v.len()
                    )));
                }
            },
        };
        match bodies {
            None => Ok(vec![w.angular_momentum(x, about)]),
            Some(b) => {
                let names: Vec<&str> = b.iter().map(String::as_str).collect();
                let h = w
                    .angular_momentum_of(x, about, &names)
                    .ok_or_else(|| not_bodies(&b))?;
                Ok(vec![h])
            }
        }
    }

    /// 3-D described walkers: the world direction (unit, ground frame) of
    /// the named body's joint axis at internal state `x`.
    fn joint_axis(&self, x: PyReadonlyArray1<'_, f64>, body: &str) -> PyResult<Vec<f64>> {
        let (w, x) = self.described3d_state(&x)?;
        w.joint_axis(x, body).map(|a| a.to_vec()).ok_or_else(|| {
            let bodies = &w.description().bodies;
            if bodies.first().is_some_and(|b| b.name == body) {
                PyValueError::new_err(format!("body: {body:?} is the root: it has no joint"))
            } else {
                let known: Vec<&str> = bodies.iter().map(|b| b.name.as_str()).collect();
                PyValueError::new_err(format!("body: no body named {body:?}; known: {known:?}"))
            }
        })
    }

    /// Described walkers and Walker2D: what the impact called `impact` does
    /// from the pre-impact internal state `x`: the impulse on the new stance
    /// contact (planar: along the slope and normal; 3-D: ground frame), the old stance contact's takeoff speed, the kinetic
    /// energy and the angular momentum about the new contact point just
    /// before and just after (NaN if the impact is singular).
    fn impact_report(&self, x: PyReadonlyArray1<'_, f64>, impact: &str) -> PyResult<ImpactReport> {
        let unknown = |d: &Description| {
            let known: Vec<&str> = d.impacts.iter().map(|m| m.name.as_str()).collect();
            PyValueError::new_err(format!(
                "impact: no impact named {impact:?}; known: {known:?}"
            ))
        };
        if !matches!(self.family, Family::Described3D(_)) {
            let (w, x) = self.described_state(&x)?;
            let r = w
                .impact_report(&x, impact)
                .ok_or_else(|| unknown(w.description()))?;
            return Ok(ImpactReport {
                impulse: r.impulse.to_vec(),
                held_impulses: r.held_impulses,
                takeoff_speed: r.takeoff_speed,
                kinetic_before: r.kinetic_before,
                kinetic_after: r.kinetic_after,
                momentum_before: Some(vec![r.momentum_before]),
                momentum_after: Some(vec![r.momentum_after]),
            });
        }
        let (w, x) = self.described3d_state(&x)?;
        let r = w
            .impact_report(x, impact)
            .ok_or_else(|| unknown(w.description()))?;
        Ok(ImpactReport {
            impulse: r.impulse.to_vec(),
            held_impulses: Vec::new(),
            takeoff_speed: r.takeoff_speed,
            kinetic_before: r.kinetic_before,
            kinetic_after: r.kinetic_after,
            momentum_before: Some(r.momentum_before.to_vec()),
            momentum_after: Some(r.momentum_after.to_vec()),
        })
    }

    #[getter]
    fn state_dim(&self) -> usize {
        self.model().state_dim()
    }

    /// The model's kinds of event, the distinct guard names over its modes:
    /// an event's id (`event_ids`) is its kind's index here.
    #[getter]
    fn event_names(&self) -> Vec<String> {
        self.event_names.clone()
    }

    /// Section state -> internal state.
    fn enter<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let x = state(&x, self.model().state_dim(), "x")?;
        let mut out = vec![0.0; self.model().dim()];
        self.model().enter(x, &mut out);
        Ok(out.into_pyarray(py))
    }

    /// Described walkers and Walker2D (its internal state and modes): the
    /// torque the joint of body `joint` carries in `mode` at internal state
    /// `x` (a held joint's holding torque, from the mode's accelerations;
    /// positive: the parent pushes the body's angle up).
    fn joint_torque(
        &self,
        x: PyReadonlyArray1<'_, f64>,
        mode: usize,
        joint: &str,
    ) -> PyResult<f64> {
        let mode = self.mode(mode)?;
        let (w, y) = self.described_state(&x)?;
        let mode = match &self.family {
            Family::Planar(p) => p.described_mode(mode),
            _ => mode,
        };
        w.joint_torque(mode, joint, &y).ok_or_else(|| {
            let d = w.description();
            let known: Vec<&str> = d.bodies[1..].iter().map(|b| b.name.as_str()).collect();
            PyValueError::new_err(format!(
                "joint: no joint on a body named {joint:?}; joints: {known:?}"
            ))
        })
    }

    /// Described walkers and Walker2D: the description's length scale.
    #[getter]
    fn leg_length(&self) -> PyResult<f64> {
        match &self.family {
            Family::Described3D(w) => Ok(w.description().leg_length),
            _ => Ok(self.described_model()?.description().leg_length),
        }
    }

    #[getter]
    fn name(&self) -> &'static str {
        self.name
    }

    #[getter]
    fn dim(&self) -> usize {
        self.model().dim()
    }

    #[getter]
    fn section_dim(&self) -> usize {
        self.model().section_dim()
    }

    /// One stride, as a [`StrideResult`].
    #[pyo3(signature = (x, rtol=1e-10, atol=1e-10, t_max=None, method="dop853", jacobian=false))]
    #[allow(clippy::too_many_arguments)]
    fn stride<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        rtol: f64,
        atol: f64,
        t_max: Option<f64>,
        method: &str,
        jacobian: bool,
    ) -> PyResult<StrideResult> {
        let opts = options(rtol, atol, t_max, method, jacobian, 0.0)?;
        // any float64 1-D array, contiguous or not
        let x0 = x.as_array().to_vec();
        let model = self.model();
        // a stride stops at the model's t_max; a longer one answers Ctrl-C
        let quick = t_max.is_none_or(|t| t <= model.default_t_max());
        let r = cancellable(py, quick, || hybrid::stride(model, &x0, &opts))?;
        let n = model.state_dim();
        let jacobian = match r.jacobian {
            Some(j) => Some(
                Array2::from_shape_vec((n, n), j)
                    .map_err(|e| EngineError::new_err(e.to_string()))?
                    .into_pyarray(py)
                    .unbind(),
            ),
            None => None,
        };
        let period_gradient = match r.period_gradient {
            Some(g) if r.status == hybrid::Status::Ok => Some(g.into_pyarray(py).unbind()),
            _ => None,
        };
        Ok(StrideResult {
            state: r.state.into_pyarray(py).unbind(),
            before_impact: r.before_impact.into_pyarray(py).unbind(),
            period: r.period,
            status: r.status.label(),
            reason: r.status.reason().to_string(),
            events: pyo3::types::PyTuple::new(py, r.events.iter().map(|e| (e.time, &*e.kind)))?
                .unbind(),
            event_ids: r.events.iter().map(|e| e.id(&self.event_names)).collect(),
            jacobian,
            period_gradient,
            rhs_evaluations: r.rhs_evaluations,
        })
    }

    /// Strides from every row of `X` in parallel with the GIL released;
    /// returns (states, periods, status codes, reasons). Status 0 = ok, 1 = fell,
    /// 2 = numerical failure (reason says why).
    #[pyo3(signature = (xs, rtol=1e-10, atol=1e-10, t_max=None, method="dop853", threads=None))]
    #[allow(clippy::too_many_arguments)]
    fn strides<'py>(
        &self,
        py: Python<'py>,
        xs: PyReadonlyArray2<'py, f64>,
        rtol: f64,
        atol: f64,
        t_max: Option<f64>,
        method: &str,
        threads: Option<usize>,
    ) -> PyResult<BatchResult> {
        let opts = options(rtol, atol, t_max, method, false, 0.0)?;
        let n = self.model().state_dim();
        let shape = xs.as_array().shape().to_vec();
        if shape.len() != 2 || shape[1] != n {
            return Err(PyValueError::new_err(format!(
                "X: must be a 2-D array with {n} columns, got shape {shape:?}"
            )));
        }
        let rows = shape[0];
        let flat = xs
            .as_slice()
            .map_err(|_| PyValueError::new_err("X: must be a C-contiguous float64 array"))?
            .to_vec();
        let pool = match threads {
            Some(t) => Some(crate::pool::sized(t).map_err(to_py)?),
            None => None,
        };
        let model = self.model();
        let results = cancellable(py, false, || {
            let run = || hybrid::strides(model, &flat, &opts);
            match &pool {
                Some(p) => p.install(run),
                None => run(),
            }
        })?;
        let mut states = vec![f64::NAN; rows * n];
        let mut periods = vec![f64::NAN; rows];
        let mut codes = vec![0u8; rows];
        let mut reasons = vec![String::new(); rows];
        for (i, r) in results.into_iter().enumerate() {
            match r {
                Ok(o) => {
                    states[i * n..(i + 1) * n].copy_from_slice(&o.state);
                    periods[i] = o.period;
                    codes[i] = o.status.code();
                    reasons[i] = o.status.reason().to_string();
                }
                Err(CoreError::InvalidArgument { name, reason }) => {
                    return Err(PyValueError::new_err(format!(
                        "X row {i}: {name}: {reason}"
                    )));
                }
                Err(e) => {
                    codes[i] = hybrid::Status::FAILED;
                    reasons[i] = e.to_string();
                }
            }
        }
        let s = Array2::from_shape_vec((rows, n), states)
            .map_err(|e| EngineError::new_err(e.to_string()))?;
        Ok(BatchResult {
            states: s.into_pyarray(py).unbind(),
            periods: periods.into_pyarray(py).unbind(),
            codes: codes.into_pyarray(py).unbind(),
            reasons,
        })
    }

    /// Consecutive strides with the trajectory recorded (every accepted
    /// integrator step, or samples every `dt` when dt > 0).
    #[pyo3(signature = (x, steps=1, rtol=1e-10, atol=1e-10, t_max=None, method="dop853", dt=0.0))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        steps: usize,
        rtol: f64,
        atol: f64,
        t_max: Option<f64>,
        method: &str,
        dt: f64,
    ) -> PyResult<WalkResult> {
        let opts = options(rtol, atol, t_max, method, false, dt)?;
        let x0 = vector(&x, "x")?.to_vec();
        let model = self.model();
        let w = cancellable(py, false, || hybrid::simulate(model, &x0, steps, &opts))?;
        let n = model.dim();
        let m = w.times.len();
        let ns = model.state_dim();
        let k = w.section_states.len() / ns;
        let shape = |e: numpy::ndarray::ShapeError| EngineError::new_err(e.to_string());
        Ok(WalkResult {
            times: w.times.into_pyarray(py).unbind(),
            states: Array2::from_shape_vec((m, n), w.states)
                .map_err(shape)?
                .into_pyarray(py)
                .unbind(),
            modes: w.modes.into_pyarray(py).unbind(),
            event_times: w
                .events
                .iter()
                .map(|e| e.time)
                .collect::<Vec<_>>()
                .into_pyarray(py)
                .unbind(),
            event_kinds: w.events.iter().map(|e| e.kind.to_string()).collect(),
            event_ids: {
                w.events
                    .iter()
                    .map(|e| e.id(&self.event_names))
                    .collect::<Vec<_>>()
                    .into_pyarray(py)
                    .unbind()
            },
            section_states: Array2::from_shape_vec((k, ns), w.section_states)
                .map_err(shape)?
                .into_pyarray(py)
                .unbind(),
            periods: w.periods.into_pyarray(py).unbind(),
            status: w.status.label(),
            reason: w.status.reason().to_string(),
        })
    }

    /// Independent section coordinates -> full section state.
    fn lift<'py>(
        &self,
        py: Python<'py>,
        z: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let z = vector(&z, "z")?;
        let k = self.model().section_dim();
        if z.len() != k {
            return Err(PyValueError::new_err(format!(
                "z: must have {k} entries, got {}",
                z.len()
            )));
        }
        let mut x = vec![0.0; self.model().state_dim()];
        self.model().lift(z, &mut x);
        Ok(x.into_pyarray(py))
    }

    /// Full state -> independent section coordinates.
    fn project<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let x = state(&x, self.model().state_dim(), "x")?;
        let mut z = vec![0.0; self.model().section_dim()];
        self.model().project(x, &mut z);
        Ok(z.into_pyarray(py))
    }

    /// d lift / d z (n x k).
    fn lift_jacobian<'py>(
        &self,
        py: Python<'py>,
        z: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let z = vector(&z, "z")?;
        let (n, k) = (self.model().state_dim(), self.model().section_dim());
        if z.len() != k {
            return Err(PyValueError::new_err(format!(
                "z: must have {k} entries, got {}",
                z.len()
            )));
        }
        let mut j = vec![0.0; n * k];
        self.model().lift_jacobian(z, &mut j);
        let a =
            Array2::from_shape_vec((n, k), j).map_err(|e| EngineError::new_err(e.to_string()))?;
        Ok(a.into_pyarray(py))
    }

    /// d project / d x (k x n).
    fn project_jacobian<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
    ) -> PyResult<Bound<'py, numpy::PyArray2<f64>>> {
        let x = state(&x, self.model().state_dim(), "x")?;
        let (n, k) = (self.model().state_dim(), self.model().section_dim());
        let mut j = vec![0.0; n * k];
        self.model().project_jacobian(x, &mut j);
        let a =
            Array2::from_shape_vec((k, n), j).map_err(|e| EngineError::new_err(e.to_string()))?;
        Ok(a.into_pyarray(py))
    }

    /// The vector field at `x` in `mode`.
    #[pyo3(signature = (x, mode=0))]
    fn rhs<'py>(
        &self,
        py: Python<'py>,
        x: PyReadonlyArray1<'py, f64>,
        mode: usize,
    ) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let mode = self.mode(mode)?;
        let x = state(&x, self.model().dim(), "x")?;
        let mut dx = vec![0.0; self.model().dim()];
        self.model().rhs(mode, x, &mut dx);
        Ok(dx.into_pyarray(py))
    }

    /// Total mechanical energy at `x`.
    #[pyo3(signature = (x, mode=0))]
    fn energy(&self, x: PyReadonlyArray1<'_, f64>, mode: usize) -> PyResult<f64> {
        let mode = self.mode(mode)?;
        let x = state(&x, self.model().dim(), "x")?;
        Ok(self.model().energy(mode, x))
    }

    /// Kinetic energy at `x`.
    #[pyo3(signature = (x, mode=0))]
    fn kinetic_energy(&self, x: PyReadonlyArray1<'_, f64>, mode: usize) -> PyResult<f64> {
        let mode = self.mode(mode)?;
        let x = state(&x, self.model().dim(), "x")?;
        Ok(self.model().kinetic_energy(mode, x))
    }
}

#[pymodule]
fn _core(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<Engine>()?;
    m.add_class::<StrideResult>()?;
    m.add_class::<WalkResult>()?;
    m.add_class::<ImpactReport>()?;
    m.add_class::<BatchResult>()?;
    m.add("EngineError", m.py().get_type::<EngineError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    // codes the core returns, so Python never matches magic numbers
    m.add("STRIDE_OK", hybrid::Status::OK)?;
    m.add("STRIDE_FELL", hybrid::Status::FELL)?;
    m.add("STRIDE_FAILED", hybrid::Status::FAILED)?;
    m.add("PLANAR_KNEE_HELD", walker2d::LOCKED_PRE)?;
    m.add("PLANAR_KNEE_FREE", walker2d::FREE)?;
    m.add("PLANAR_KNEE_LOCKED", walker2d::LOCKED)?;
    sweep::register(m)?;
    Ok(())
}
