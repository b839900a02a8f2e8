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

/// Carry the flow's Jacobian `phi` (d x- / d x0 at the event, n x n) through
/// the event of guard `id` at state `xm`: the saltation matrix
/// `I - f g^T / (g . f)` (the event time moves with the start), then the
/// reset's Jacobian. The result goes to `out` (n x n); `s.dt` holds
/// d(event time)/d x0, `-g^T phi / (g . f)`. A grazing crossing
/// (g . f = 0) is a numerical failure.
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
    model.rhs(mode, xm, &mut s.fx);
    model.guard_gradient(mode, id, xm, &mut s.grad);
    let denom: f64 = s.grad.iter().zip(s.fx.iter()).map(|(a, b)| a * b).sum();
    if denom.abs() < 1e-300 || !denom.is_finite() {
        return Err(CoreError::Numerical(format!(
            "{kind} is grazing (zero crossing speed)"
        )));
    }
    for (j, d) in s.dt.iter_mut().enumerate() {
        let mut acc = 0.0;
        for k in 0..n {
            acc += s.grad[k] * phi[k * n + j];
        }
        *d = -acc / denom;
    }
    for i in 0..n {
        for j in 0..n {
            s.tmp[i * n + j] = phi[i * n + j] + s.fx[i] * s.dt[j];
        }
    }
    model.reset_jacobian(mode, id, xm, &mut s.dr);
    matmul(&s.dr, &s.tmp, out, n);
    Ok(())
}

/// The stride map's Jacobian in section states: leave' * phi * enter'
/// (state_dim x state_dim), and the period gradient `pg` (d period / d x,
/// internal) carried to section states the same way.
pub fn section_jacobian(
    model: &dyn HybridModel,
    x0: &[f64],
    xn: &[f64],
    phi: &[f64],
    pg: Option<&mut Vec<f64>>,
) -> Vec<f64> {
    let n = model.dim();
    let ns = model.state_dim();
    let mut e = vec![0.0; n * ns];
    let mut l = vec![0.0; ns * n];
    model.enter_jacobian(x0, &mut e);
    model.leave_jacobian(xn, &mut l);
    let mut pe = vec![0.0; n * ns];
    for i in 0..n {
        for j in 0..ns {
            pe[i * ns + j] = (0..n).map(|k| phi[i * n + k] * e[k * ns + j]).sum();
        }
    }
    let mut jac = vec![0.0; ns * ns];
    for i in 0..ns {
        for j in 0..ns {
            jac[i * ns + j] = (0..n).map(|k| l[i * n + k] * pe[k * ns + j]).sum();
        }
    }
    if let Some(pg) = pg {
        let g: Vec<f64> = (0..ns)
            .map(|j| (0..n).map(|k| pg[k] * e[k * ns + j]).sum())
            .collect();
        *pg = g;
    }
    jac
}

/// out = a b for n x n row-major matrices.
pub fn matmul(a: &[f64], b: &[f64], out: &mut [f64], n: usize) {
    for i in 0..n {
        for j in 0..n {
            let mut s = 0.0;
            for k in 0..n {
                s += a[i * n + k] * b[k * n + j];
            }
            out[i * n + j] = s;
        }
    }
}

/// The variational equations' right-hand side: d phi / dt = A phi, A the
/// vector field's Jacobian (n x n), phi the flow's Jacobian (n x n).
/// The exact zeros of A are skipped: a mechanical system's A is
/// [[0, I], [A21, A22]], half of it zeros and ones.
pub fn propagate(a: &[f64], phi: &[f64], dphi: &mut [f64], n: usize) {
    for i in 0..n {
        let out = &mut dphi[i * n..(i + 1) * n];
        out.fill(0.0);
        for (k, &aik) in a[i * n..(i + 1) * n].iter().enumerate() {
            if aik != 0.0 {
                for (o, p) in out.iter_mut().zip(&phi[k * n..(k + 1) * n]) {
                    *o += aik * p;
                }
            }
        }
    }
}
