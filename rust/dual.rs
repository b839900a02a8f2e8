//! Forward-mode automatic differentiation: a dual number carrying N partial
//! derivatives, and the small real-number trait the generic model code uses.
//! Evaluating a function on duals seeded with the identity gives its value and
//! its exact Jacobian in one pass.

#![allow(clippy::needless_range_loop)]

use std::ops::{Add, Div, Mul, Neg, Sub};

/// What model code needs from a scalar: arithmetic, sin/cos, sqrt, and the
/// plain value for branching (pivoting, comparisons).
pub trait Real:
    Copy
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    fn cst(v: f64) -> Self;
    fn value(self) -> f64;
    fn sin(self) -> Self;
    fn cos(self) -> Self;
    fn sin_cos(self) -> (Self, Self) {
        (self.sin(), self.cos())
    }
    /// (sin, cos) of the number when the sine `s` and cosine `c` of its
    /// value are known (computed once for several passes).
    fn sin_cos_known(self, s: f64, c: f64) -> (Self, Self);
    fn sqrt(self) -> Self;
    /// True when the number is exactly zero: its value and, for a dual
    /// number, every derivative part. Code that skips work on a zero (a
    /// multiplier in an elimination, say) must ask this, not `value() == 0.0`:
    /// a value of exactly 0 can carry a derivative that is not 0 (at a
    /// symmetric state, a lateral term vanishes but its sensitivity does not).
    fn is_zero(self) -> bool;
}

impl Real for f64 {
    #[inline(always)]
    fn cst(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn value(self) -> f64 {
        self
    }
    #[inline(always)]
    fn sin(self) -> Self {
        crate::trig::sin_cos(self).0
    }
    #[inline(always)]
    fn cos(self) -> Self {
        crate::trig::sin_cos(self).1
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        crate::trig::sin_cos(self)
    }
    #[inline(always)]
    fn sin_cos_known(self, s: f64, c: f64) -> (Self, Self) {
        (s, c)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn is_zero(self) -> bool {
        self == 0.0
    }
}

/// f at `x` and its derivative along the M columns of `psi` (x.len() x M,
/// row-major), from one pass on duals whose derivative parts are the rows of
/// `psi`: dx = f(x), dpsi = (df/dx) psi. At most
/// [`MAX_DIM`](crate::hybrid::MAX_DIM) inputs and outputs (the scratch of
/// ten for the states that fit it: every planar walker's, on their hot path).
pub fn tangent<const M: usize>(
    x: &[f64],
    psi: &[f64],
    dx: &mut [f64],
    dpsi: &mut [f64],
    f: impl Fn(&[Dual<M>], &mut [Dual<M>]),
) {
    if x.len() <= 10 {
        tangent_in::<M, 10>(x, psi, dx, dpsi, f);
    } else {
        tangent_in::<M, { crate::hybrid::MAX_DIM }>(x, psi, dx, dpsi, f);
    }
}

#[inline(always)]
fn tangent_in<const M: usize, const N: usize>(
    x: &[f64],
    psi: &[f64],
    dx: &mut [f64],
    dpsi: &mut [f64],
    f: impl Fn(&[Dual<M>], &mut [Dual<M>]),
) {
    let n = x.len();
    let mut xd = [Dual::<M>::constant(0.0); N];
    for i in 0..n {
        xd[i].v = x[i];
        xd[i].d.copy_from_slice(&psi[i * M..(i + 1) * M]);
    }
    let mut out = [Dual::<M>::constant(0.0); N];
    f(&xd[..n], &mut out[..n]);
    for i in 0..n {
        dx[i] = out[i].v;
        dpsi[i * M..(i + 1) * M].copy_from_slice(&out[i].d);
    }
}

/// The N x N Jacobian of `f` at `x` (row-major), from one pass on duals
/// seeded with the identity; no heap allocation.
pub fn jacobian<const N: usize>(
    x: &[f64],
    jac: &mut [f64],
    f: impl Fn(&[Dual<N>], &mut [Dual<N>]),
) {
    let mut xd = [Dual::<N>::constant(0.0); N];
    for (i, d) in xd.iter_mut().enumerate() {
        *d = Dual::variable(x[i], i);
    }
    let mut out = [Dual::<N>::constant(0.0); N];
    f(&xd, &mut out);
    for i in 0..N {
        jac[i * N..(i + 1) * N].copy_from_slice(&out[i].d);
    }
}

/// The gradient of the scalar `f` at `x` (N entries), from one dual pass.
pub fn gradient<const N: usize>(x: &[f64], grad: &mut [f64], f: impl Fn(&[Dual<N>]) -> Dual<N>) {
    let mut xd = [Dual::<N>::constant(0.0); N];
    for (i, d) in xd.iter_mut().enumerate() {
        *d = Dual::variable(x[i], i);
    }
    grad[..N].copy_from_slice(&f(&xd).d);
}

/// A value with N partial derivatives.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dual<const N: usize> {
    pub v: f64,
    pub d: [f64; N],
}

impl<const N: usize> Dual<N> {
    pub fn constant(v: f64) -> Self {
        Dual { v, d: [0.0; N] }
    }
    /// The i-th independent variable with value v.
    pub fn variable(v: f64, i: usize) -> Self {
        let mut d = [0.0; N];
        d[i] = 1.0;
        Dual { v, d }
    }
    #[inline(always)]
    fn chain(self, v: f64, dv: f64) -> Self {
        let mut d = self.d;
        for x in d.iter_mut() {
            *x *= dv;
        }
        Dual { v, d }
    }
}

impl<const N: usize> Add for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        let mut d = self.d;
        for i in 0..N {
            d[i] += o.d[i];
        }
        Dual { v: self.v + o.v, d }
    }
}

impl<const N: usize> Sub for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        let mut d = self.d;
        for i in 0..N {
            d[i] -= o.d[i];
        }
        Dual { v: self.v - o.v, d }
    }
}

impl<const N: usize> Mul for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: Self) -> Self {
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = self.d[i] * o.v + self.v * o.d[i];
        }
        Dual { v: self.v * o.v, d }
    }
}

impl<const N: usize> Div for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: Self) -> Self {
        let inv = 1.0 / o.v;
        let v = self.v * inv;
        let mut d = [0.0; N];
        for i in 0..N {
            d[i] = (self.d[i] - v * o.d[i]) * inv;
        }
        Dual { v, d }
    }
}

impl<const N: usize> Neg for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        let mut d = self.d;
        for x in d.iter_mut() {
            *x = -*x;
        }
        Dual { v: -self.v, d }
    }
}

impl<const N: usize> Add<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: f64) -> Self {
        Dual {
            v: self.v + o,
            d: self.d,
        }
    }
}

impl<const N: usize> Sub<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: f64) -> Self {
        Dual {
            v: self.v - o,
            d: self.d,
        }
    }
}

impl<const N: usize> Mul<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn mul(self, o: f64) -> Self {
        let mut d = self.d;
        for x in d.iter_mut() {
            *x *= o;
        }
        Dual { v: self.v * o, d }
    }
}

impl<const N: usize> Div<f64> for Dual<N> {
    type Output = Self;
    #[inline(always)]
    fn div(self, o: f64) -> Self {
        self * (1.0 / o)
    }
}

impl<const N: usize> Real for Dual<N> {
    fn cst(v: f64) -> Self {
        Dual::constant(v)
    }
    fn value(self) -> f64 {
        self.v
    }
    fn sin(self) -> Self {
        let (s, c) = crate::trig::sin_cos(self.v);
        self.chain(s, c)
    }
    fn cos(self) -> Self {
        let (s, c) = crate::trig::sin_cos(self.v);
        self.chain(c, -s)
    }
    fn sin_cos(self) -> (Self, Self) {
        let (s, c) = crate::trig::sin_cos(self.v);
        (self.chain(s, c), self.chain(c, -s))
    }
    #[inline(always)]
    fn sin_cos_known(self, s: f64, c: f64) -> (Self, Self) {
        (self.chain(s, c), self.chain(c, -s))
    }
    fn sqrt(self) -> Self {
        let r = self.v.sqrt();
        self.chain(r, 0.5 / r)
    }
    #[inline(always)]
    fn is_zero(self) -> bool {
        self.v == 0.0 && self.d.iter().all(|&x| x == 0.0)
    }
}

/// Solve the 2 x 2 system A x = b (row-major A) by Cramer's rule; false if singular.
#[inline]
pub fn solve2<T: Real>(a: &[T; 4], b: &mut [T; 2]) -> bool {
    let det = a[0] * a[3] - a[1] * a[2];
    if det.value() == 0.0 || !det.value().is_finite() {
        return false;
    }
    let x0 = (b[0] * a[3] - a[1] * b[1]) / det;
    let x1 = (a[0] * b[1] - b[0] * a[2]) / det;
    b[0] = x0;
    b[1] = x1;
    true
}

/// Solve the 3 x 3 system A x = b (row-major A) with the adjugate; false if singular.
#[inline(always)]
pub fn solve3<T: Real>(a: &[T], b: &mut [T]) -> bool {
    let c00 = a[4] * a[8] - a[5] * a[7];
    let c01 = a[5] * a[6] - a[3] * a[8];
    let c02 = a[3] * a[7] - a[4] * a[6];
    let det = a[0] * c00 + a[1] * c01 + a[2] * c02;
    if det.value() == 0.0 || !det.value().is_finite() {
        return false;
    }
    let c10 = a[2] * a[7] - a[1] * a[8];
    let c11 = a[0] * a[8] - a[2] * a[6];
    let c12 = a[1] * a[6] - a[0] * a[7];
    let c20 = a[1] * a[5] - a[2] * a[4];
    let c21 = a[2] * a[3] - a[0] * a[5];
    let c22 = a[0] * a[4] - a[1] * a[3];
    let x0 = (c00 * b[0] + c10 * b[1] + c20 * b[2]) / det;
    let x1 = (c01 * b[0] + c11 * b[1] + c21 * b[2]) / det;
    let x2 = (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det;
    b[0] = x0;
    b[1] = x1;
    b[2] = x2;
    true
}

/// [`solve3`] for a symmetric A (a mass matrix): the same cofactors from
/// the upper triangle, bit for bit (a symmetric A's cofactor matrix is
/// symmetric), three fewer.
#[inline(always)]
pub fn solve3_symmetric<T: Real>(a: &[T], b: &mut [T]) -> bool {
    debug_assert!(
        a[1].value() == a[3].value()
            && a[2].value() == a[6].value()
            && a[5].value() == a[7].value()
    );
    let c00 = a[4] * a[8] - a[5] * a[7];
    let c01 = a[5] * a[6] - a[3] * a[8];
    let c02 = a[3] * a[7] - a[4] * a[6];
    let det = a[0] * c00 + a[1] * c01 + a[2] * c02;
    if det.value() == 0.0 || !det.value().is_finite() {
        return false;
    }
    let c11 = a[0] * a[8] - a[2] * a[6];
    let c12 = a[1] * a[6] - a[0] * a[7];
    let c22 = a[0] * a[4] - a[1] * a[3];
    let x0 = (c00 * b[0] + c01 * b[1] + c02 * b[2]) / det;
    let x1 = (c01 * b[0] + c11 * b[1] + c12 * b[2]) / det;
    let x2 = (c02 * b[0] + c12 * b[1] + c22 * b[2]) / det;
    b[0] = x0;
    b[1] = x1;
    b[2] = x2;
    true
}

/// Solve A x = b in place for a symmetric positive definite N x N matrix A
/// (row-major; a mass matrix) by an LDL^T factorisation without pivoting.
/// Returns false when a pivot is not positive (A is not positive definite).
#[inline(always)]
pub fn solve_spd<T: Real, const N: usize>(a: &mut [T], b: &mut [T]) -> bool {
    // exact lengths: the indices below are then known in range
    let (a, b) = (&mut a[..N * N], &mut b[..N]);
    // factor in place: L below the diagonal (unit diagonal implied), D on it
    for j in 0..N {
        let mut d = a[j * N + j];
        for k in 0..j {
            d = d - a[j * N + k] * a[j * N + k] * a[k * N + k];
        }
        if d.value().is_nan() || d.value() <= 0.0 || !d.value().is_finite() {
            return false;
        }
        a[j * N + j] = d;
        for i in j + 1..N {
            let mut v = a[i * N + j];
            for k in 0..j {
                v = v - a[i * N + k] * a[j * N + k] * a[k * N + k];
            }
            a[i * N + j] = v / d;
        }
    }
    // L y = b, D z = y, L^T x = z
    for i in 0..N {
        let mut v = b[i];
        for k in 0..i {
            v = v - a[i * N + k] * b[k];
        }
        b[i] = v;
    }
    for i in 0..N {
        b[i] = b[i] / a[i * N + i];
    }
    for i in (0..N).rev() {
        let mut v = b[i];
        for k in i + 1..N {
            v = v - a[k * N + i] * b[k];
        }
        b[i] = v;
    }
    true
}

/// Factor the symmetric positive definite N x N matrix A (row-major, plain
/// numbers) in place as [`solve_spd`] does: L below the diagonal, D on it.
/// False when a pivot is not positive.
#[inline(always)]
pub fn factor_spd<const N: usize>(a: &mut [f64]) -> bool {
    for j in 0..N {
        let mut d = a[j * N + j];
        for k in 0..j {
            d -= a[j * N + k] * a[j * N + k] * a[k * N + k];
        }
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return false;
        }
        a[j * N + j] = d;
        for i in j + 1..N {
            let mut v = a[i * N + j];
            for k in 0..j {
                v -= a[i * N + k] * a[j * N + k] * a[k * N + k];
            }
            a[i * N + j] = v / d;
        }
    }
    true
}

/// Solve A X = B in place for the L columns of B (N rows of L lanes) with
/// A factored by [`factor_spd`]: the same substitutions as [`solve_spd`],
/// lane by lane.
#[inline(always)]
pub fn substitute_spd<const N: usize, const L: usize>(a: &[f64], b: &mut [[f64; L]; N]) {
    for i in 0..N {
        for k in 0..i {
            let l = a[i * N + k];
            let bk = b[k];
            for (x, y) in b[i].iter_mut().zip(bk) {
                *x -= l * y;
            }
        }
    }
    for i in 0..N {
        let d = a[i * N + i];
        for x in b[i].iter_mut() {
            *x /= d;
        }
    }
    for i in (0..N).rev() {
        for k in i + 1..N {
            let l = a[k * N + i];
            let bk = b[k];
            for (x, y) in b[i].iter_mut().zip(bk) {
                *x -= l * y;
            }
        }
    }
}

/// [`factor_spd`] for an n x n matrix, n known at run time.
pub fn factor_spd_n(n: usize, a: &mut [f64]) -> bool {
    let a = &mut a[..n * n];
    for j in 0..n {
        let mut d = a[j * n + j];
        for k in 0..j {
            d -= a[j * n + k] * a[j * n + k] * a[k * n + k];
        }
        if d.is_nan() || d <= 0.0 || !d.is_finite() {
            return false;
        }
        a[j * n + j] = d;
        for i in j + 1..n {
            let mut v = a[i * n + j];
            for k in 0..j {
                v -= a[i * n + k] * a[j * n + k] * a[k * n + k];
            }
            a[i * n + j] = v / d;
        }
    }
    true
}

/// [`substitute_spd`] for an n x n factor (`b`: its first n rows), n known
/// at run time.
pub fn substitute_spd_n<const L: usize>(n: usize, a: &[f64], b: &mut [[f64; L]]) {
    let (a, b) = (&a[..n * n], &mut b[..n]);
    for i in 0..n {
        for k in 0..i {
            let l = a[i * n + k];
            let bk = b[k];
            for (x, y) in b[i].iter_mut().zip(bk) {
                *x -= l * y;
            }
        }
    }
    for i in 0..n {
        let d = a[i * n + i];
        for x in b[i].iter_mut() {
            *x /= d;
        }
    }
    for i in (0..n).rev() {
        for k in i + 1..n {
            let l = a[k * n + i];
            let bk = b[k];
            for (x, y) in b[i].iter_mut().zip(bk) {
                *x -= l * y;
            }
        }
    }
}

/// Solve A X = B in place by Gaussian elimination with partial pivoting
/// (A: n x n row-major, B: n x m row-major). Returns false when A is singular.
pub fn solve<T: Real>(a: &mut [T], b: &mut [T], n: usize, m: usize) -> bool {
    for col in 0..n {
        let mut piv = col;
        let mut best = a[col * n + col].value().abs();
        for r in col + 1..n {
            let v = a[r * n + col].value().abs();
            if v > best {
                best = v;
                piv = r;
            }
        }
        if best.is_nan() || best <= 1e-300 || !best.is_finite() {
            return false;
        }
        if piv != col {
            for k in 0..n {
                a.swap(col * n + k, piv * n + k);
            }
            for k in 0..m {
                b.swap(col * m + k, piv * m + k);
            }
        }
        let p = a[col * n + col];
        for r in col + 1..n {
            let f = a[r * n + col] / p;
            if f.is_zero() {
                continue;
            }
            for k in col..n {
                a[r * n + k] = a[r * n + k] - f * a[col * n + k];
            }
            for k in 0..m {
                b[r * m + k] = b[r * m + k] - f * b[col * m + k];
            }
        }
    }
    for col in (0..n).rev() {
        let p = a[col * n + col];
        for k in 0..m {
            let mut s = b[col * m + k];
            for j in col + 1..n {
                s = s - a[col * n + j] * b[j * m + k];
            }
            b[col * m + k] = s / p;
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn derivatives_of_a_composite_function() {
        // f(x, y) = sin(x y) / sqrt(x) + cos(y)
        let (x0, y0) = (0.7, 1.3);
        let x = Dual::<2>::variable(x0, 0);
        let y = Dual::<2>::variable(y0, 1);
        let f = (x * y).sin() / x.sqrt() + y.cos();
        let fx = y0 * (x0 * y0).cos() / x0.sqrt() - 0.5 * (x0 * y0).sin() * x0.powf(-1.5);
        let fy = x0 * (x0 * y0).cos() / x0.sqrt() - y0.sin();
        assert!((f.v - ((x0 * y0).sin() / x0.sqrt() + y0.cos())).abs() < 1e-15);
        assert!((f.d[0] - fx).abs() < 1e-14);
        assert!((f.d[1] - fy).abs() < 1e-14);
    }

    #[test]
    fn small_closed_form_solves() {
        let a = [4.0, 1.0, 0.5, 1.0, 3.0, 0.2, 0.5, 0.2, 2.0];
        let mut b = [1.0, 2.0, 3.0];
        let (mut g, mut gb) = (a, b);
        assert!(solve3(&a, &mut b));
        assert!(solve(&mut g, &mut gb, 3, 1));
        for (x, y) in b.iter().zip(gb) {
            assert!((x - y).abs() < 1e-14);
        }
        let a2 = [2.0, 1.0, 1.0, 3.0];
        let mut b2 = [1.0, 2.0];
        assert!(solve2(&a2, &mut b2));
        assert!(
            (2.0 * b2[0] + b2[1] - 1.0).abs() < 1e-15 && (b2[0] + 3.0 * b2[1] - 2.0).abs() < 1e-15
        );
    }

    #[test]
    fn symmetric_positive_definite_solve() {
        let a = [
            4.0, 1.0, 0.5, 0.2, 1.0, 3.0, 0.2, 0.1, 0.5, 0.2, 2.0, 0.3, 0.2, 0.1, 0.3, 1.5,
        ];
        let b = [1.0, 2.0, 3.0, 4.0];
        let (mut a1, mut b1) = (a, b);
        let (mut a2, mut b2) = (a, b);
        assert!(solve_spd::<f64, 4>(&mut a1, &mut b1));
        assert!(solve(&mut a2, &mut b2, 4, 1));
        for (x, y) in b1.iter().zip(b2) {
            assert!((x - y).abs() < 1e-14);
        }
        // not positive definite
        let mut n = [1.0, 2.0, 2.0, 1.0];
        let mut r = [1.0, 1.0];
        assert!(!solve_spd::<f64, 2>(&mut n, &mut r));
    }

    #[test]
    fn linear_solve_with_pivoting() {
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let mut b = [3.0, 2.0, 4.0];
        assert!(solve(&mut a, &mut b, 3, 1));
        for (v, e) in b.iter().zip([1.0, 1.0, 1.0]) {
            assert!((v - e).abs() < 1e-14);
        }
        let mut s = [1.0, 2.0, 2.0, 4.0];
        let mut r = [1.0, 1.0];
        assert!(!solve(&mut s, &mut r, 2, 1));
    }

    /// A(t) x(t) = b with an entry of A that is exactly 0 at t = 0 but whose
    /// derivative is not: the elimination must still carry it (a symmetric
    /// state of the 3-D walker has such lateral terms). dx/dt from the dual
    /// solve against central differences of the plain solve.
    #[test]
    fn linear_solve_keeps_derivatives_of_exact_zeros() {
        // A(t) = [[2, 3t, 1], [0.5 + t, 4, t^2 + t], [t, 1, 3]], b(t) = (1, 2t, 0.3)
        let solve_at = |t: Dual<1>| {
            let c = Dual::<1>::constant;
            let mut a = [
                c(2.0),
                t * 3.0,
                c(1.0),
                t + 0.5,
                c(4.0),
                t * t + t,
                t,
                c(1.0),
                c(3.0),
            ];
            let mut b = [c(1.0), t * 2.0, c(0.3)];
            assert!(solve(&mut a, &mut b, 3, 1));
            b
        };
        let x = solve_at(Dual::variable(0.0, 0));
        let h = 1e-6;
        let xp = solve_at(Dual::constant(h));
        let xm = solve_at(Dual::constant(-h));
        for i in 0..3 {
            let fd = (xp[i].v - xm[i].v) / (2.0 * h);
            assert!((x[i].d[0] - fd).abs() < 1e-8, "x{i}: {} vs {fd}", x[i].d[0]);
        }
        // a zero entry with a derivative below the pivot, the case that was skipped
        let mut a = [
            Dual::<1>::constant(1.0),
            Dual::constant(0.0),
            Dual::variable(0.0, 0),
            Dual::constant(1.0),
        ];
        let mut b = [Dual::<1>::constant(1.0), Dual::constant(1.0)];
        assert!(solve(&mut a, &mut b, 2, 1));
        // [[1, 0], [t, 1]] x = [1, 1]: x = (1, 1 - t), dx/dt = (0, -1)
        assert_eq!(b[1].v, 1.0);
        assert_eq!(b[1].d[0], -1.0);
        assert!(!Dual::<1>::variable(0.0, 0).is_zero());
        assert!(Dual::<1>::constant(0.0).is_zero());
    }
}
