//! Walkers as hybrid dynamical systems, and the stride (walking) map.
//!
//! A walker model supplies, for each mode (phase of a step), a vector field,
//! its Jacobian, guard functions whose zero crossings are events, and the
//! reset (impact) maps with their Jacobians. [`stride`] integrates from the
//! Poincare section (just after heelstrike) to the next heelstrike and, when
//! asked, integrates the variational equations alongside and composes them
//! with the saltation matrix of every event: the exact stride-map Jacobian.

use std::fmt;
use std::ops::Deref;
use std::sync::Arc;

use crate::error::CoreError;
use crate::integrator::{Method, Stepper};

pub mod events;
pub mod record;
pub mod variational;
mod walk;

pub use walk::{Walk, simulate, strides};

/// Which zero crossings of a guard count.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Direction {
    /// From negative to positive.
    Rising,
    /// From positive to negative.
    Falling,
}

/// A guard's, an event's or a fall's name: static for the hand-written
/// models, the description's own (shared, owned) for described walkers;
/// cloning it never allocates.
#[derive(Clone, Debug)]
pub enum Name {
    Static(&'static str),
    Shared(Arc<str>),
}

impl From<&str> for Name {
    fn from(s: &str) -> Self {
        Name::Shared(Arc::from(s))
    }
}

impl Deref for Name {
    type Target = str;
    fn deref(&self) -> &str {
        match self {
            Name::Static(s) => s,
            Name::Shared(s) => s,
        }
    }
}

/// Names are equal by their text, however they are held.
impl PartialEq for Name {
    fn eq(&self, other: &Name) -> bool {
        **self == **other
    }
}

impl Eq for Name {}

impl PartialEq<str> for Name {
    fn eq(&self, other: &str) -> bool {
        **self == *other
    }
}

impl PartialEq<&str> for Name {
    fn eq(&self, other: &&str) -> bool {
        **self == **other
    }
}

impl PartialEq<Name> for String {
    fn eq(&self, other: &Name) -> bool {
        **self == **other
    }
}

impl fmt::Display for Name {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self)
    }
}

/// A guard of a mode: an event function, named by what its root means
/// (the hand-written models' names are static; a description's are its
/// own, owned by the model).
#[derive(Clone, Debug)]
pub struct Guard {
    /// The guard's index in its mode's table.
    pub id: usize,
    pub direction: Direction,
    pub kind: Name,
}

/// What happens at an accepted event.
#[derive(Clone, Debug, PartialEq)]
pub enum Transition {
    /// Apply the reset and continue the step in `mode`.
    Continue { mode: usize },
    /// Apply the reset: the step ends here, on the Poincare section.
    EndStride,
    /// The walker fell: the step ends with this reason.
    Fall(Name),
}

/// The model's kinds of event: the distinct guard names over its modes, in
/// order of first appearance. An event's id is its kind's index here
/// ([`EventRecord::id`]), so that "heelstrike" in a free-knee mode and in a
/// locked-knee mode is one kind.
pub fn event_names(model: &(impl HybridModel + ?Sized)) -> Vec<String> {
    let mut names: Vec<String> = Vec::new();
    for mode in 0..model.modes() {
        for g in model.guards(mode) {
            if !names.iter().any(|n| *n == g.kind) {
                names.push(g.kind.to_string());
            }
        }
    }
    names
}

/// How a stride ended.
#[derive(Clone, Debug, PartialEq)]
pub enum Status {
    Ok,
    Fell(String),
}

impl Status {
    /// Status codes of a stride in a batch: walked on, fell, or stopped by a
    /// numerical failure (exported to Python as `STRIDE_OK`, ...).
    pub const OK: u8 = 0;
    pub const FELL: u8 = 1;
    pub const FAILED: u8 = 2;

    pub fn code(&self) -> u8 {
        match self {
            Status::Ok => Self::OK,
            Status::Fell(_) => Self::FELL,
        }
    }
    pub fn label(&self) -> &'static str {
        match self {
            Status::Ok => "ok",
            Status::Fell(_) => "fell",
        }
    }
    pub fn reason(&self) -> &str {
        match self {
            Status::Ok => "",
            Status::Fell(r) => r,
        }
    }
}

/// A walker model as a hybrid system. Matrices are row-major slices.
pub trait HybridModel: Send + Sync {
    /// Size of the internal state the equations of motion use.
    fn dim(&self) -> usize;
    /// Size of the state on the Poincare section, as users see it (a stride
    /// takes and returns these); by default the internal state.
    fn state_dim(&self) -> usize {
        self.dim()
    }
    /// Section state -> internal state at the start of a stride.
    fn enter(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
    }
    /// d enter / d x (dim x state_dim).
    fn enter_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        identity(jac, self.dim());
    }
    /// Internal state just after heelstrike -> section state.
    fn leave(&self, x: &[f64], out: &mut [f64]) {
        out.copy_from_slice(x);
    }
    /// d leave / d x (state_dim x dim).
    fn leave_jacobian(&self, _x: &[f64], jac: &mut [f64]) {
        identity(jac, self.dim());
    }
    /// Number of independent coordinates on the Poincare section.
    fn section_dim(&self) -> usize;
    /// Number of modes (continuous phases); modes are `0..modes()`.
    fn modes(&self) -> usize {
        1
    }
    /// Mode in which a stride starts from section state `x`.
    fn initial_mode(&self, _x: &[f64]) -> usize {
        0
    }
    fn rhs(&self, mode: usize, x: &[f64], dx: &mut [f64]);
    /// d rhs / d x, n x n.
    fn rhs_jacobian(&self, mode: usize, x: &[f64], jac: &mut [f64]);
    /// The vector field and its derivative along the `m` columns of `psi`
    /// (dim x m, row-major): dx = f(x), dpsi = (df/dx) psi, the right-hand
    /// side of the variational equations. By default from the Jacobian;
    /// models override it with one dual-number pass seeded by `psi`.
    fn rhs_tangent(
        &self,
        mode: usize,
        x: &[f64],
        psi: &[f64],
        m: usize,
        dx: &mut [f64],
        dpsi: &mut [f64],
    ) {
        tangent_from_jacobian(self, mode, x, psi, m, dx, dpsi);
    }
    fn guards(&self, mode: usize) -> &[Guard];
    fn guard(&self, mode: usize, id: usize, x: &[f64]) -> f64;
    fn guard_gradient(&self, mode: usize, id: usize, x: &[f64], grad: &mut [f64]);
    /// Extra condition at a root (e.g. the swing foot is ahead): a crossing
    /// that fails it is ignored (foot scuffing near mid-stance).
    fn guard_accepts(&self, _mode: usize, _id: usize, _x: &[f64]) -> bool {
        true
    }
    fn transition(&self, mode: usize, id: usize) -> Transition;
    /// Reset map of event `id` in `mode`: x- -> x+.
    fn reset(&self, mode: usize, id: usize, x: &[f64], out: &mut [f64]);
    /// d reset / d x, n x n.
    fn reset_jacobian(&self, mode: usize, id: usize, x: &[f64], jac: &mut [f64]);
    /// Independent section coordinates -> full section state.
    fn lift(&self, z: &[f64], x: &mut [f64]);
    /// Full state -> independent section coordinates.
    fn project(&self, x: &[f64], z: &mut [f64]);
    /// d lift / d z, n x k.
    fn lift_jacobian(&self, z: &[f64], jac: &mut [f64]);
    /// d project / d x, k x n.
    fn project_jacobian(&self, x: &[f64], jac: &mut [f64]);
    /// Total mechanical energy, potential measured from the stance contact
    /// point (for conservation checks and plots).
    fn energy(&self, mode: usize, x: &[f64]) -> f64;
    /// Kinetic energy (its drop across an impact is the collision loss).
    fn kinetic_energy(&self, mode: usize, x: &[f64]) -> f64;
    /// Integration time after which a stride without heelstrike is a fall.
    fn default_t_max(&self) -> f64;
}

/// Largest internal state a model may have (a four-body 3-D walker: the
/// heading, the bank, four pitches, their rates and the disk centre's
/// (x, y)). Hot-path scratch stays sized by the model where it can (see
/// [`tangent_from_jacobian`], [`crate::dual::tangent`]).
pub const MAX_DIM: usize = 14;

/// [`HybridModel::rhs_tangent`] from the model's Jacobian.
pub fn tangent_from_jacobian<M: HybridModel + ?Sized>(
    model: &M,
    mode: usize,
    x: &[f64],
    psi: &[f64],
    m: usize,
    dx: &mut [f64],
    dpsi: &mut [f64],
) {
    let n = x.len();
    assert!(n <= MAX_DIM, "state of {n} > MAX_DIM");
    // scratch of 10 x 10 for the states that fit it (every planar walker,
    // the two-legged 3-D one): no zeroing of the larger array on their path
    if n <= 10 {
        tangent_from_jacobian_in::<_, 100>(model, mode, x, psi, m, dx, dpsi);
    } else {
        tangent_from_jacobian_in::<_, { MAX_DIM * MAX_DIM }>(model, mode, x, psi, m, dx, dpsi);
    }
}

#[inline(always)]
fn tangent_from_jacobian_in<M: HybridModel + ?Sized, const A: usize>(
    model: &M,
    mode: usize,
    x: &[f64],
    psi: &[f64],
    m: usize,
    dx: &mut [f64],
    dpsi: &mut [f64],
) {
    let n = x.len();
    let mut a = [0.0; A];
    model.rhs(mode, x, dx);
    model.rhs_jacobian(mode, x, &mut a[..n * n]);
    variational::propagate(&a[..n * n], psi, dpsi, n, m);
}

fn identity(jac: &mut [f64], n: usize) {
    jac.fill(0.0);
    for i in 0..n {
        jac[i * n + i] = 1.0;
    }
}

/// Most f64 entries a recorded trajectory may hold (rows of the state, its
/// time and mode); [`simulate`] checks its bound before it starts.
pub const MAX_SAMPLES: usize = crate::sweep::MAX_ENTRIES;

/// The range the integration tolerances must lie in.
pub const TOL_MIN: f64 = 1e-15;
/// At 1e-2 the simplest walker's stable gait already scuffs (a "fell").
pub const TOL_MAX: f64 = 1e-3;

/// Options of one stride.
#[derive(Clone, Copy, Debug)]
pub struct StrideOptions {
    pub rtol: f64,
    pub atol: f64,
    pub t_max: Option<f64>,
    pub method: Method,
    pub jacobian: bool,
    /// Sample spacing of a recorded trajectory (0: record accepted steps only).
    pub sample_dt: f64,
    pub record: bool,
}

impl Default for StrideOptions {
    fn default() -> Self {
        StrideOptions {
            rtol: 1e-10,
            atol: 1e-10,
            t_max: None,
            method: Method::Dop853,
            jacobian: false,
            sample_dt: 0.0,
            record: false,
        }
    }
}

impl StrideOptions {
    pub fn validate(&self) -> Result<(), CoreError> {
        for (name, v) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CoreError::invalid(
                    name,
                    format!("must be positive and finite, got {v}"),
                ));
            }
        }
        // tighter than double precision cannot be met; looser than 1e-3
        // makes a stride (and so "stable" or "fell") meaningless
        for (name, v) in [("rtol", self.rtol), ("atol", self.atol)] {
            if !(TOL_MIN..=TOL_MAX).contains(&v) {
                return Err(CoreError::invalid(
                    name,
                    format!("must be between {TOL_MIN:e} and {TOL_MAX:e}, got {v:e}"),
                ));
            }
        }
        if let Some(t) = self.t_max
            && !(t.is_finite() && t > 0.0)
        {
            return Err(CoreError::invalid(
                "t_max",
                format!("must be positive and finite, got {t}"),
            ));
        }
        if !(self.sample_dt.is_finite() && self.sample_dt >= 0.0) {
            return Err(CoreError::invalid(
                "dt",
                format!("must be non-negative and finite, got {}", self.sample_dt),
            ));
        }
        Ok(())
    }
}

/// An event that happened during a stride: when, its guard's name, and
/// where its guard is (the mode and the guard's index in it).
#[derive(Clone, Debug)]
pub struct EventRecord {
    pub time: f64,
    pub kind: Name,
    pub mode: usize,
    pub guard: usize,
}

impl EventRecord {
    /// The event's id: the index of its kind in [`event_names`]`(model)`.
    pub fn id(&self, names: &[String]) -> usize {
        names
            .iter()
            .position(|n| *n == self.kind)
            .unwrap_or_else(|| unreachable!("an event of a guard the model lists"))
    }
}

/// The outcome of one stride.
#[derive(Clone, Debug)]
pub struct StrideOutcome {
    pub status: Status,
    /// State just after the final event (the next heelstrike), or at the fall.
    pub state: Vec<f64>,
    /// State just before the final event.
    pub before_impact: Vec<f64>,
    pub period: f64,
    pub events: Vec<EventRecord>,
    /// d state / d x0 (state_dim x state_dim), when requested and the stride ended on the section.
    pub jacobian: Option<Vec<f64>>,
    /// d period / d x0, when requested.
    pub period_gradient: Option<Vec<f64>>,
    pub times: Vec<f64>,
    /// Recorded states, row-major (times.len() x n).
    pub states: Vec<f64>,
    pub modes: Vec<usize>,
    pub rhs_evaluations: usize,
}

/// Check a section state: right size, finite.
pub fn check_state(model: &dyn HybridModel, x: &[f64], name: &str) -> Result<(), CoreError> {
    check_sized(x, model.state_dim(), name)
}

/// Check a state of size `n`: right size, finite.
pub fn check_sized(x: &[f64], n: usize, name: &str) -> Result<(), CoreError> {
    if x.len() != n {
        return Err(CoreError::invalid(
            name,
            format!("must have {n} entries, got {}", x.len()),
        ));
    }
    if let Some(v) = x.iter().find(|v| !v.is_finite()) {
        return Err(CoreError::invalid(
            name,
            format!("must be finite, found {v}"),
        ));
    }
    Ok(())
}

/// Preallocated buffers of a stride; reusable across strides of one model
/// with the same method and Jacobian flag (one per thread in a batch).
pub struct Workspace {
    n: usize,
    aug: usize,
    method: Method,
    stepper: Stepper,
    y: Vec<f64>,
    y_next: Vec<f64>,
    grad: Vec<f64>,
    fx: Vec<f64>,
    xr: Vec<f64>,
    xn: Vec<f64>,
    buf: Vec<f64>,
    jump: variational::JumpScratch,
    g_prev: Vec<f64>,
    g_new: Vec<f64>,
    candidates: Vec<(f64, usize)>,
}

impl Workspace {
    pub fn new(model: &dyn HybridModel, opts: &StrideOptions) -> Self {
        let n = model.dim();
        let aug = augmented_dim(model, opts);
        Workspace {
            n,
            aug,
            method: opts.method,
            stepper: {
                let mut st = Stepper::new(opts.method, aug);
                // the variational equations take the state's steps
                st.control_leading(n);
                st
            },
            y: vec![0.0; aug],
            y_next: vec![0.0; aug],
            grad: vec![0.0; n],
            fx: vec![0.0; n],
            xr: vec![0.0; aug],
            xn: vec![0.0; n],
            buf: vec![0.0; n],
            jump: variational::JumpScratch::new(n),
            g_prev: Vec::with_capacity(4),
            g_new: Vec::with_capacity(4),
            candidates: Vec::with_capacity(4),
        }
    }

    fn fits(&self, model: &dyn HybridModel, opts: &StrideOptions) -> bool {
        let n = model.dim();
        self.n == n && self.method == opts.method && self.aug == augmented_dim(model, opts)
    }
}

/// Size of the integrated state: the model's state, and with a Jacobian the
/// sensitivities d x(t) / d x0 to the section state (dim x state_dim).
fn augmented_dim(model: &dyn HybridModel, opts: &StrideOptions) -> usize {
    let n = model.dim();
    if opts.jacobian {
        n + n * model.state_dim()
    } else {
        n
    }
}

/// One stride of `model` from section state `x0`.
pub fn stride(
    model: &dyn HybridModel,
    x0: &[f64],
    opts: &StrideOptions,
) -> Result<StrideOutcome, CoreError> {
    // one workspace per thread, reused from call to call (it is rebuilt when
    // the model's size or the options change)
    thread_local! {
        static WORKSPACE: std::cell::RefCell<Option<Workspace>> =
            const { std::cell::RefCell::new(None) };
    }
    WORKSPACE.with(|cell| match cell.try_borrow_mut() {
        Ok(mut slot) => {
            let ws = slot.get_or_insert_with(|| Workspace::new(model, opts));
            stride_with(ws, model, x0, opts)
        }
        // re-entered (a model that strides inside a stride): a fresh one
        Err(_) => stride_with(&mut Workspace::new(model, opts), model, x0, opts),
    })
}

/// One stride using the buffers of `ws` (see [`Workspace`]): integrate from
/// the section mode by mode, locate the events on the dense output, apply
/// the resets, carry the variational equations through each event, and
/// project the result onto the section's coordinates.
pub fn stride_with(
    ws: &mut Workspace,
    model: &dyn HybridModel,
    x0: &[f64],
    opts: &StrideOptions,
) -> Result<StrideOutcome, CoreError> {
    opts.validate()?;
    check_state(model, x0, "x")?;
    if !ws.fits(model, opts) {
        *ws = Workspace::new(model, opts);
    }
    let n = model.dim();
    let aug = ws.aug;
    let t_max = opts.t_max.unwrap_or_else(|| model.default_t_max());
    let Workspace {
        stepper,
        y,
        y_next,
        grad,
        fx,
        xr,
        xn,
        buf,
        jump: js,
        g_prev,
        g_new,
        candidates,
        ..
    } = ws;
    stepper.nfev = 0;
    let ns = model.state_dim();
    y.fill(0.0);
    model.enter(x0, &mut y[..n]);
    if opts.jacobian {
        // the sensitivities start as d enter / d x0
        model.enter_jacobian(x0, &mut y[n..n + n * ns]);
    }
    let leave = |x: &[f64]| {
        let mut o = vec![0.0; ns];
        model.leave(x, &mut o);
        o
    };
    let mut mode = model.initial_mode(&y[..n]);
    let mut t_seg0 = 0.0; // stride time at the start of the current segment
    let mut out = StrideOutcome {
        status: Status::Ok,
        state: Vec::new(),
        before_impact: Vec::new(),
        period: 0.0,
        events: Vec::new(),
        jacobian: None,
        period_gradient: if opts.jacobian {
            Some(vec![0.0; ns])
        } else {
            None
        },
        times: Vec::new(),
        states: Vec::new(),
        modes: Vec::new(),
        rhs_evaluations: 0,
    };
    let mut next_sample = 0.0;

    loop {
        // the vector field of this mode, plain or with the variational equations
        let mut f = |s: &[f64], ds: &mut [f64]| {
            if aug > n {
                let (dx, dpsi) = ds.split_at_mut(n);
                model.rhs_tangent(mode, &s[..n], &s[n..], ns, dx, dpsi);
            } else {
                model.rhs(mode, &s[..n], &mut ds[..n]);
            }
        };
        stepper.reset(&mut f, 0.0, y, opts.rtol, opts.atol);
        let guards = model.guards(mode);
        events::initial_signs(model, mode, guards, &y[..n], grad, fx, g_prev);
        if opts.record {
            record::push(&mut out, t_seg0, &y[..n], mode);
            next_sample = t_seg0 + opts.sample_dt;
        }
        let event = loop {
            if crate::cancel::requested() {
                return Err(CoreError::Cancelled);
            }
            if opts.record && out.times.len() > MAX_SAMPLES / (n + 2) {
                return Err(walk::too_many_samples(out.times.len()));
            }
            stepper.step(&mut f)?;
            events::crossings(
                model,
                mode,
                guards,
                &stepper.y[..n],
                g_prev,
                g_new,
                candidates,
            );
            if !candidates.is_empty() {
                stepper.prepare_dense(&mut f);
                events::locate(stepper, model, mode, guards, g_prev, g_new, candidates, buf);
            }
            let hit = events::first_accepted(stepper, model, mode, guards, candidates, xr, n);
            let t_end = hit.map(|h| h.0).unwrap_or(stepper.t);
            if opts.record {
                if opts.sample_dt > 0.0 {
                    stepper.prepare_dense(&mut f);
                    record::samples(
                        &mut out,
                        stepper,
                        t_seg0,
                        t_end,
                        &mut next_sample,
                        opts.sample_dt,
                        mode,
                        buf,
                    );
                } else if hit.is_none() {
                    record::push(&mut out, t_seg0 + stepper.t, &stepper.y[..n], mode);
                }
            }
            if let Some(h) = hit {
                break Some(h);
            }
            std::mem::swap(g_prev, g_new);
            if t_seg0 + stepper.t > t_max {
                break None;
            }
        };
        out.rhs_evaluations = stepper.nfev;
        let Some((t_ev, gi)) = event else {
            // no heelstrike in time
            out.status = Status::Fell(format!("no heelstrike before t_max = {t_max}"));
            out.period = t_seg0 + stepper.t;
            out.state = leave(&stepper.y[..n]);
            out.before_impact = out.state.clone();
            return Ok(out);
        };
        let guard = &guards[gi];
        let t_abs = t_seg0 + t_ev;
        out.events.push(EventRecord {
            time: t_abs,
            kind: guard.kind.clone(),
            mode,
            guard: guard.id,
        });
        let xm = xr[..n].to_vec();
        if opts.record {
            record::push(&mut out, t_abs, &xm, mode);
        }
        let transition = model.transition(mode, guard.id);
        if let Transition::Fall(reason) = transition {
            out.status = Status::Fell(reason.to_string());
            out.period = t_abs;
            out.state = leave(&xm);
            out.before_impact = out.state.clone();
            return Ok(out);
        }
        model.reset(mode, guard.id, &xm, xn);
        if let Some(v) = xn.iter().find(|v| !v.is_finite()) {
            return Err(CoreError::Numerical(format!(
                "{} produced a non-finite state ({v})",
                guard.kind
            )));
        }
        y_next.fill(0.0);
        y_next[..n].copy_from_slice(xn);
        if opts.jacobian {
            let phi = &xr[n..];
            variational::jump(
                model,
                mode,
                guard.id,
                &guard.kind,
                &xm,
                phi,
                js,
                &mut y_next[n..],
            )?;
            if let Some(pg) = out.period_gradient.as_mut() {
                for (p, d) in pg.iter_mut().zip(js.dt.iter()) {
                    *p += d;
                }
            }
        }
        if opts.record {
            out.times.push(t_abs);
            out.states.extend_from_slice(xn);
        }
        match transition {
            Transition::EndStride => {
                if opts.record {
                    out.modes.push(mode);
                }
                out.period = t_abs;
                out.state = leave(xn);
                out.before_impact = leave(&xm);
                if opts.jacobian {
                    let jac = variational::section_jacobian(model, xn, &y_next[n..]);
                    out.jacobian = Some(jac);
                }
                return Ok(out);
            }
            Transition::Continue { mode: m } => {
                mode = m;
                if opts.record {
                    out.modes.push(mode);
                }
                t_seg0 = t_abs;
                std::mem::swap(y, y_next);
            }
            Transition::Fall(_) => unreachable!(),
        }
    }
}
