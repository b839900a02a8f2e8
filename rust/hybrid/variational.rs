//! The variational step through events: the saltation matrix of a guard
//! crossing composed with the reset's Jacobian, and the projection of the
//! whole flow's Jacobian onto the section's coordinates.

use super::HybridModel;
use crate::error::CoreError;

/// Scratch for [`jump`].
pub struct JumpScratch {
    pub fx: Vec<f64>,
    pub grad: Vec<f64>,
    pub dt: Vec<f64>,
    pub tmp: Vec<f64>,
    pub dr: Vec<f64>,
}

impl JumpScratch {
    pub fn new(n: usize) -> Self {
        JumpScratch {
            fx: vec![0.0; n],
            grad: vec![0.0; n],
            dt: vec![0.0; n],
            tmp: vec![0.0; n * n],
            dr: vec![0.0; n * n],
        }
    }
}

/// Carry the sensitivities `phi` (d x- / d x0 at the event, n x m: the
/// internal state against the m section-state entries) through the event of
/// guard `id` at state `xm`: the saltation matrix `I - f g^T / (g . f)` (the
/// event time moves with the start), then the reset's Jacobian. The result
/// goes to `out` (n x m); `s.dt[..m]` holds d(event time)/d x0,
/// `-g^T phi / (g . f)`. A grazing crossing (g . f = 0) is a numerical failure.
#[allow(clippy::too_many_arguments)]
pub fn jump(
    model: &dyn HybridModel,
    mode: usize,
    id: usize,
    kind: &str,
    xm: &[f64],
    phi: &[f64],
    s: &mut JumpScratch,
    out: &mut [f64],
) -> Result<(), CoreError> {
    let n = xm.len();
    let m = phi.len() / n;
    model.rhs(mode, xm, &mut s.fx);
    model.guard_gradient(mode, id, xm, &mut s.grad);
    let denom: f64 = s.grad.iter().zip(s.fx.iter()).map(|(a, b)| a * b).sum();
    if denom.abs() < 1e-300 || !denom.is_finite() {
        return Err(CoreError::Numerical(format!(
            "{kind} is grazing (zero crossing speed)"
        )));
    }
    for (j, d) in s.dt[..m].iter_mut().enumerate() {
        let mut acc = 0.0;
        for k in 0..n {
            acc += s.grad[k] * phi[k * m + j];
        }
        *d = -acc / denom;
    }
    for i in 0..n {
        for j in 0..m {
            s.tmp[i * m + j] = phi[i * m + j] + s.fx[i] * s.dt[j];
        }
    }
    model.reset_jacobian(mode, id, xm, &mut s.dr);
    propagate(&s.dr, &s.tmp[..n * m], &mut out[..n * m], n, m);
    Ok(())
}

/// The stride map's Jacobian in section states: d leave / d x (state_dim x
/// dim) times the sensitivities `psi` after the final event (dim x
/// state_dim, already against the section state).
pub fn section_jacobian(model: &dyn HybridModel, xn: &[f64], psi: &[f64]) -> Vec<f64> {
    let n = model.dim();
    let ns = model.state_dim();
    let mut l = vec![0.0; ns * n];
    model.leave_jacobian(xn, &mut l);
    let mut jac = vec![0.0; ns * ns];
    for i in 0..ns {
        for j in 0..ns {
            jac[i * ns + j] = (0..n).map(|k| l[i * n + k] * psi[k * ns + j]).sum();
        }
    }
    jac
}

/// out = a b for n x n row-major matrices.
pub fn matmul(a: &[f64], b: &[f64], out: &mut [f64], n: usize) {
    propagate(a, b, out, n, n);
}

/// out = a b, a n x n and b n x m (row-major): the variational equations'
/// right-hand side d phi / dt = A phi, A the vector field's Jacobian. The
/// exact zeros of A are skipped: a mechanical system's A is
/// [[0, I], [A21, A22]], half of it zeros and ones.
pub fn propagate(a: &[f64], phi: &[f64], out: &mut [f64], n: usize, m: usize) {
    for i in 0..n {
        let row = &mut out[i * m..(i + 1) * m];
        row.fill(0.0);
        for (k, &aik) in a[i * n..(i + 1) * n].iter().enumerate() {
            if aik != 0.0 {
                for (o, p) in row.iter_mut().zip(&phi[k * m..(k + 1) * m]) {
                    *o += aik * p;
                }
            }
        }
    }
}
