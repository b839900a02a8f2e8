//! Plastic impacts in extended coordinates.
//!
//! At an impact the configuration is fixed and velocities jump. With the root
//! freed ([`super::tree::BaseKind::Free`]) the extended velocities u are the
//! root origin's velocity, the root's angular velocity and the joint rates,
//! and the mass matrix M_e of the free tree is regular. A plastic, no-slip,
//! no-bounce contact and any joints held locked through the impact are linear
//! constraints G u+ = 0; the impulses they carry are multipliers Lambda:
//!
//! ```text
//! M_e (u+ - u-) = G^T Lambda,    G u+ = 0,
//! ```
//!
//! one symmetric indefinite (KKT) solve. Whatever the constraints leave free
//! keeps its momentum: the angular momentum of the whole walker about the new
//! contact point, and of any subtree about a free joint's axis.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use super::algebra::Geometry;
use super::dynamics::Pose;
use super::tree::{MAX_VARS, Tree};
use crate::dual::{Real, solve};

/// Extended mass matrix (ne x ne, row-major) of a pose on a free base.
pub fn extended_mass<G: Geometry<T>, T: Real>(ext: &Pose<G, T>, me: &mut [T]) {
    let ne = ext.tree.nvars();
    let zero = T::cst(0.0);
    for j in 0..ne {
        let mut e = [zero; MAX_VARS];
        e[j] = T::cst(1.0);
        let col = ext.inverse_dynamics(None, &e[..ne], None);
        for i in 0..ne {
            me[i * ne + j] = col.tau[i];
        }
    }
}

/// The velocity Jacobian rows (LIN x ne) of the material point of body `body`
/// at world point `at`, in the extended coordinates of `ext`.
pub fn contact_rows<G: Geometry<T>, T: Real>(
    ext: &Pose<G, T>,
    body: usize,
    at: G::V,
    rows: &mut [T],
) {
    let ne = ext.tree.nvars();
    let mut cols = [G::zero_v(); MAX_VARS];
    ext.point_jacobian(body, at, &mut cols);
    for (k, col) in cols.iter().enumerate().take(ne) {
        for i in 0..G::LIN {
            rows[i * ne + k] = G::comp_v(*col, i);
        }
    }
}

/// Solve the plastic impact: u+ and the multipliers from u-, the
/// constraint rows `g` (nc x ne) and the extended mass matrix. Returns false
/// when the system is singular.
pub fn solve_impact<T: Real>(
    me: &[T],
    g: &[T],
    nc: usize,
    u_minus: &[T],
    u_plus: &mut [T],
    lambda: &mut [T],
) -> bool {
    let ne = u_minus.len();
    let n = ne + nc;
    let zero = T::cst(0.0);
    let mut kkt = vec![zero; n * n];
    let mut rhs = vec![zero; n];
    for i in 0..ne {
        for j in 0..ne {
            kkt[i * n + j] = me[i * ne + j];
            rhs[i] = rhs[i] + me[i * ne + j] * u_minus[j];
        }
    }
    for c in 0..nc {
        for j in 0..ne {
            kkt[j * n + ne + c] = -g[c * ne + j];
            kkt[(ne + c) * n + j] = g[c * ne + j];
        }
    }
    if !solve(&mut kkt, &mut rhs, n, 1) {
        return false;
    }
    u_plus[..ne].copy_from_slice(&rhs[..ne]);
    lambda[..nc].copy_from_slice(&rhs[ne..]);
    true
}

/// Kinetic energy 1/2 u^T M_e u.
pub fn quadratic<T: Real>(me: &[T], u: &[T]) -> T {
    let ne = u.len();
    let mut ke = T::cst(0.0);
    for i in 0..ne {
        for j in 0..ne {
            ke = ke + u[i] * me[i * ne + j] * u[j];
        }
    }
    ke * 0.5
}

/// A free-base copy of `tree` (its bodies, points and joints).
pub fn free_tree<G: Geometry<T>, T: Real>(tree: &Tree) -> Tree {
    tree.on_base(super::tree::BaseKind::Free {
        linear: G::LIN,
        angular: G::ANG,
    })
}
