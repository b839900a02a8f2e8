//! One generic adaptive explicit Runge-Kutta stepper driven by a [`Tableau`].
//!
//! Error control and step-size selection follow Hairer, Norsett & Wanner
//! (safety 0.9, step factor in [0.2, 10], mixed absolute/relative RMS norm).
//! Each accepted step keeps what the dense output needs; the continuous
//! extension is built lazily, only for steps where an event is searched for
//! or samples are requested.

use crate::error::CoreError;
use crate::tableau::{DenseOutput, ErrorEstimate, Tableau};

const SAFETY: f64 = 0.9;
const MIN_FACTOR: f64 = 0.2;
const MAX_FACTOR: f64 = 10.0;
/// Rejections in a row before giving up on a step.
const MAX_REJECTIONS: usize = 60;

/// The two pairs on offer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Method {
    Dopri5,
    Dop853,
}

impl Method {
    pub fn tableau(self) -> &'static Tableau {
        match self {
            Method::Dopri5 => &crate::tableau::DOPRI5,
            Method::Dop853 => &crate::tableau::DOP853,
        }
    }

    pub fn parse(name: &str) -> Result<Self, CoreError> {
        match name.to_ascii_lowercase().as_str() {
            "dopri5" | "rk45" => Ok(Method::Dopri5),
            "dop853" => Ok(Method::Dop853),
            _ => Err(CoreError::invalid(
                "method",
                format!("unknown integrator {name:?}; expected \"dop853\" or \"dopri5\""),
            )),
        }
    }
}

/// An adaptive stepper with a preallocated workspace for states of size `n`.
pub struct Stepper {
    tab: &'static Tableau,
    n: usize,
    /// The leading components the step-size control watches (`n` unless
    /// set by [`Stepper::control_leading`]).
    err_dim: usize,
    rtol: f64,
    atol: f64,
    pub t: f64,
    pub y: Vec<f64>,
    pub t_old: f64,
    pub y_old: Vec<f64>,
    h: f64,
    h_prev: f64,
    /// Stages, row-major: (stages + 1 + 3) x n; row 0 is f(t, y).
    k: Vec<f64>,
    y_new: Vec<f64>,
    tmp: Vec<f64>,
    tmp2: Vec<f64>,
    /// Dense-output coefficients of the last accepted step (7 x n at most).
    dense: Vec<f64>,
    dense_ready: bool,
    step_rejected: bool,
    /// Number of right-hand-side evaluations so far.
    pub nfev: usize,
}

/// out = base + scale * sum_j coeffs[j] * k_j  (k row-major, rows of n).
#[inline(always)]
fn combine(out: &mut [f64], base: &[f64], scale: f64, coeffs: &[f64], k: &[f64], n: usize) {
    match n {
        2 => combine_fixed::<2>(out, base, scale, coeffs, k),
        4 => combine_fixed::<4>(out, base, scale, coeffs, k),
        6 => combine_fixed::<6>(out, base, scale, coeffs, k),
        8 => combine_fixed::<8>(out, base, scale, coeffs, k),
        10 => combine_fixed::<10>(out, base, scale, coeffs, k),
        _ => combine_wide(out, Some(base), scale, coeffs, k, n),
    }
}

/// [`combine_chunked`], compiled for AVX where the processor has it (the
/// same operations, no fused multiply-add: the same result).
#[inline(never)]
fn combine_wide(
    out: &mut [f64],
    base: Option<&[f64]>,
    scale: f64,
    coeffs: &[f64],
    k: &[f64],
    n: usize,
) {
    #[cfg(target_arch = "x86_64")]
    {
        if std::arch::is_x86_feature_detected!("avx") {
            // SAFETY: the processor has AVX (checked just above)
            unsafe { combine_avx(out, base, scale, coeffs, k, n) };
            return;
        }
    }
    combine_chunked(out, base, scale, coeffs, k, n);
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx")]
fn combine_avx(
    out: &mut [f64],
    base: Option<&[f64]>,
    scale: f64,
    coeffs: &[f64],
    k: &[f64],
    n: usize,
) {
    combine_chunked(out, base, scale, coeffs, k, n);
}

/// `combine` for any size (an augmented state: the state and its
/// sensitivities), `CHUNK` components at a time with their sums held in
/// registers rather than stored back after every stage: per component the
/// same operations in the same order as a pass over all components per
/// stage (out = base, then out += (scale a_j) k_j), so the same result.
/// No base: zeros.
#[inline(always)]
fn combine_chunked(
    out: &mut [f64],
    base: Option<&[f64]>,
    scale: f64,
    coeffs: &[f64],
    k: &[f64],
    n: usize,
) {
    const CHUNK: usize = 16;
    let full = n - n % CHUNK;
    for c0 in (0..full).step_by(CHUNK) {
        let mut acc = [0.0; CHUNK];
        if let Some(b) = base {
            acc = b[c0..c0 + CHUNK].try_into().unwrap();
        }
        for (&a, krow) in coeffs.iter().zip(k.chunks_exact(n)) {
            if a != 0.0 {
                let c = scale * a;
                let row: &[f64; CHUNK] = krow[c0..c0 + CHUNK].try_into().unwrap();
                for i in 0..CHUNK {
                    acc[i] += c * row[i];
                }
            }
        }
        let o: &mut [f64; CHUNK] = (&mut out[c0..c0 + CHUNK]).try_into().unwrap();
        *o = acc;
    }
    let rest = &mut out[full..n];
    match base {
        Some(b) => rest.copy_from_slice(&b[full..n]),
        None => rest.fill(0.0),
    }
    for (j, &a) in coeffs.iter().enumerate() {
        if a != 0.0 {
            let c = scale * a;
            for (o, kv) in rest.iter_mut().zip(&k[j * n + full..(j + 1) * n]) {
                *o += c * kv;
            }
        }
    }
}

/// `combine` for a state size known at compile time: unrolled, no bounds checks inside.
#[inline(always)]
fn combine_fixed<const N: usize>(
    out: &mut [f64],
    base: &[f64],
    scale: f64,
    coeffs: &[f64],
    k: &[f64],
) {
    let mut acc = [0.0; N];
    let (rows, _) = k.as_chunks::<N>();
    for (&a, row) in coeffs.iter().zip(rows) {
        if a != 0.0 {
            for i in 0..N {
                acc[i] += a * row[i];
            }
        }
    }
    for i in 0..N {
        out[i] = base[i] + scale * acc[i];
    }
}

/// out = sum_j coeffs[j] * k_j.
#[inline(always)]
fn weighted(out: &mut [f64], coeffs: &[f64], k: &[f64], n: usize) {
    if n <= ZEROS.len() {
        combine(out, &ZEROS[..n], 1.0, coeffs, k, n);
        return;
    }
    // scale 1: (1 a) k_j = a k_j exactly
    combine_wide(out, None, 1.0, coeffs, k, n);
}

/// Zeros for [`weighted`] up to the largest size [`combine`] unrolls (10;
/// a larger state, up to [`crate::hybrid::MAX_DIM`], takes the wide path:
/// unrolling 12 and 14 too made the planar strides 0.6-2% longer in
/// instructions, the combine inlined into every step larger).
const ZEROS: [f64; 10] = [0.0; 10];

/// `weighted` for the first `m` components of rows of `n`.
#[inline(always)]
fn weighted_leading(out: &mut [f64], coeffs: &[f64], k: &[f64], n: usize, m: usize) {
    if m == n {
        weighted(out, coeffs, k, n);
        return;
    }
    out[..m].fill(0.0);
    for (j, &a) in coeffs.iter().enumerate() {
        if a != 0.0 {
            for (o, kv) in out[..m].iter_mut().zip(&k[j * n..j * n + m]) {
                *o += a * kv;
            }
        }
    }
}

impl Stepper {
    pub fn new(method: Method, n: usize) -> Self {
        let tab = method.tableau();
        let rows = tab.stages + 1 + 3;
        Stepper {
            tab,
            n,
            err_dim: n,
            rtol: 1e-10,
            atol: 1e-10,
            t: 0.0,
            y: vec![0.0; n],
            t_old: 0.0,
            y_old: vec![0.0; n],
            h: 0.0,
            h_prev: 0.0,
            k: vec![0.0; rows * n],
            y_new: vec![0.0; n],
            tmp: vec![0.0; n],
            tmp2: vec![0.0; n],
            dense: vec![0.0; 7 * n],
            dense_ready: false,
            step_rejected: false,
            nfev: 0,
        }
    }

    pub fn dim(&self) -> usize {
        self.n
    }

    /// Control the error of the first `m` components only. The variational
    /// equations ride along a state's integration this way: they take the
    /// state's steps and are integrated by the same method, without their
    /// own error estimate steering the steps (at rtol = atol = 1e-10 the
    /// stride Jacobians stay within about 1e-8 of those at 1e-13).
    pub fn control_leading(&mut self, m: usize) {
        self.err_dim = m.clamp(1, self.n);
    }

    /// Start at (t0, y0); chooses the first step size (Hairer's algorithm).
    pub fn reset<F: FnMut(&[f64], &mut [f64])>(
        &mut self,
        f: &mut F,
        t0: f64,
        y0: &[f64],
        rtol: f64,
        atol: f64,
    ) {
        let n = self.n;
        self.rtol = rtol;
        self.atol = atol;
        self.t = t0;
        self.t_old = t0;
        self.y.copy_from_slice(&y0[..n]);
        self.y_old.copy_from_slice(&y0[..n]);
        self.step_rejected = false;
        self.dense_ready = false;
        let (k0, _) = self.k.split_at_mut(n);
        f(&self.y, k0);
        self.nfev += 1;
        self.h = self.initial_step(f);
        self.h_prev = self.h;
    }

    fn initial_step<F: FnMut(&[f64], &mut [f64])>(&mut self, f: &mut F) -> f64 {
        let n = self.n;
        let ne = self.err_dim;
        let (rtol, atol) = (self.rtol, self.atol);
        let mut d0 = 0.0;
        let mut d1 = 0.0;
        for i in 0..ne {
            let sc = atol + rtol * self.y[i].abs();
            d0 += (self.y[i] / sc).powi(2);
            d1 += (self.k[i] / sc).powi(2);
        }
        d0 = (d0 / ne as f64).sqrt();
        d1 = (d1 / ne as f64).sqrt();
        let h0 = if d0 < 1e-5 || d1 < 1e-5 {
            1e-6
        } else {
            0.01 * d0 / d1
        };
        for i in 0..n {
            self.tmp[i] = self.y[i] + h0 * self.k[i];
        }
        f(&self.tmp, &mut self.y_new);
        self.nfev += 1;
        let mut d2 = 0.0;
        for i in 0..ne {
            let sc = atol + rtol * self.y[i].abs();
            d2 += ((self.y_new[i] - self.k[i]) / sc).powi(2);
        }
        d2 = (d2 / ne as f64).sqrt() / h0;
        let order = self.tab.order as f64;
        let h1 = if d1 <= 1e-15 && d2 <= 1e-15 {
            (h0 * 1e-3).max(1e-6)
        } else {
            (0.01 / d1.max(d2)).powf(1.0 / (order + 1.0))
        };
        (100.0 * h0).min(h1)
    }

    fn error_norm(&mut self, h: f64) -> f64 {
        let n = self.n;
        let ne = self.err_dim;
        let s = self.tab.stages;
        let (rtol, atol) = (self.rtol, self.atol);
        let scale =
            |i: usize, y: &[f64], y_new: &[f64]| atol + rtol * y[i].abs().max(y_new[i].abs());
        match self.tab.error {
            ErrorEstimate::Embedded(e) => {
                weighted_leading(&mut self.tmp, &e[..=s], &self.k, n, ne);
                let mut acc = 0.0;
                for i in 0..ne {
                    acc += (h * self.tmp[i] / scale(i, &self.y, &self.y_new)).powi(2);
                }
                (acc / ne as f64).sqrt()
            }
            ErrorEstimate::Dop853 { e5, e3 } => {
                weighted_leading(&mut self.tmp, &e5[..=s], &self.k, n, ne);
                weighted_leading(&mut self.tmp2, &e3[..=s], &self.k, n, ne);
                let mut n5 = 0.0;
                let mut n3 = 0.0;
                for i in 0..ne {
                    let sc = scale(i, &self.y, &self.y_new);
                    n5 += (self.tmp[i] / sc).powi(2);
                    n3 += (self.tmp2[i] / sc).powi(2);
                }
                if n5 == 0.0 && n3 == 0.0 {
                    return 0.0;
                }
                let denom = n5 + 0.01 * n3;
                h.abs() * n5 / (denom * ne as f64).sqrt()
            }
        }
    }

    /// err^exponent, the step-size factor's power: for the eighth-order pair
    /// (exponent -1/8) three square roots, which cost a fraction of `powf`.
    #[inline(always)]
    fn err_power(&self, err: f64, exponent: f64) -> f64 {
        if self.tab.error_order == 7 {
            1.0 / err.sqrt().sqrt().sqrt()
        } else {
            err.powf(exponent)
        }
    }

    /// Take one accepted step. On return `t_old, y_old` .. `t, y` is the step.
    pub fn step<F: FnMut(&[f64], &mut [f64])>(&mut self, f: &mut F) -> Result<(), CoreError> {
        let n = self.n;
        let s = self.tab.stages;
        let exponent = -1.0 / (self.tab.error_order as f64 + 1.0);
        let mut rejections = 0;
        loop {
            let h = self.h;
            let min_step = 10.0 * (self.t.abs().max(1.0) * f64::EPSILON);
            if !(h.is_finite()) || h < min_step {
                return Err(CoreError::Numerical(format!(
                    "step size {h:e} fell below the minimum at t = {}",
                    self.t
                )));
            }
            // stages 1..s
            for st in 1..s {
                combine(&mut self.tmp, &self.y, h, self.tab.a[st], &self.k, n);
                let (_, rest) = self.k.split_at_mut(st * n);
                f(&self.tmp, &mut rest[..n]);
            }
            combine(&mut self.y_new, &self.y, h, self.tab.b, &self.k, n);
            {
                let (_, rest) = self.k.split_at_mut(s * n);
                f(&self.y_new, &mut rest[..n]);
            }
            self.nfev += s;
            let err = self.error_norm(h);
            let finite = err.is_finite() && self.y_new.iter().all(|v| v.is_finite());
            if finite && err < 1.0 {
                let mut factor = if err == 0.0 {
                    MAX_FACTOR
                } else {
                    MAX_FACTOR.min(SAFETY * self.err_power(err, exponent))
                };
                if self.step_rejected {
                    factor = factor.min(1.0);
                }
                self.t_old = self.t;
                self.t += h;
                std::mem::swap(&mut self.y_old, &mut self.y);
                std::mem::swap(&mut self.y, &mut self.y_new);
                // y_new now holds the old y; keep f_old in row s+1 .. for dense output
                // Row 0 must become f(t, y): swap rows 0 and s (FSAL), keeping f_old at s.
                let (head, tail) = self.k.split_at_mut(s * n);
                head[..n].swap_with_slice(&mut tail[..n]);
                self.h_prev = h;
                self.h = h * factor;
                self.step_rejected = false;
                self.dense_ready = false;
                return Ok(());
            }
            rejections += 1;
            if rejections > MAX_REJECTIONS {
                return Err(CoreError::Numerical(format!(
                    "step rejected {MAX_REJECTIONS} times in a row at t = {}",
                    self.t
                )));
            }
            let factor = if finite {
                MIN_FACTOR.max(SAFETY * self.err_power(err, exponent))
            } else {
                MIN_FACTOR
            };
            self.h = h * factor;
            self.step_rejected = true;
        }
    }

    /// After a step the stage rows hold: row 0 = f(t, y) (new), row s = f(t_old, y_old).
    /// Build the continuous extension of the last accepted step.
    pub fn prepare_dense<F: FnMut(&[f64], &mut [f64])>(&mut self, f: &mut F) {
        if self.dense_ready {
            return;
        }
        let n = self.n;
        let s = self.tab.stages;
        let h = self.h_prev;
        // Restore the stage order of the step: k_0 = f_old, ..., k_s = f_new.
        {
            let (head, tail) = self.k.split_at_mut(s * n);
            head[..n].swap_with_slice(&mut tail[..n]);
        }
        match self.tab.dense {
            DenseOutput::Polynomial(p) => {
                for m in 0..4 {
                    for i in 0..n {
                        let mut acc = 0.0;
                        for (j, row) in p.iter().enumerate() {
                            if row[m] != 0.0 {
                                acc += row[m] * self.k[j * n + i];
                            }
                        }
                        self.dense[m * n + i] = h * acc;
                    }
                }
            }
            DenseOutput::Dop853 {
                a_extra,
                c_extra: _,
                d,
            } => {
                for (e, row) in a_extra.iter().enumerate() {
                    let st = s + 1 + e;
                    combine(&mut self.tmp, &self.y_old, h, &row[..st], &self.k, n);
                    let (_, rest) = self.k.split_at_mut(st * n);
                    f(&self.tmp, &mut rest[..n]);
                    self.nfev += 1;
                }
                for i in 0..n {
                    let dy = self.y[i] - self.y_old[i];
                    let f_old = self.k[i];
                    let f_new = self.k[s * n + i];
                    self.dense[i] = dy;
                    self.dense[n + i] = h * f_old - dy;
                    self.dense[2 * n + i] = 2.0 * dy - h * (f_new + f_old);
                }
                for (r, drow) in d.iter().enumerate() {
                    let out = &mut self.dense[(3 + r) * n..(4 + r) * n];
                    weighted(out, drow, &self.k, n);
                    out.iter_mut().for_each(|v| *v *= h);
                }
            }
        }
        // Put row 0 back to f(t, y) for the next step.
        {
            let (head, tail) = self.k.split_at_mut(s * n);
            head[..n].swap_with_slice(&mut tail[..n]);
        }
        self.dense_ready = true;
    }

    /// Evaluate the first `m` components of the dense output at time `t`
    /// inside the last step. `prepare_dense` must have been called.
    pub fn interpolate(&self, t: f64, out: &mut [f64], m: usize) {
        debug_assert!(self.dense_ready);
        let n = self.n;
        let h = self.t - self.t_old;
        let x = if h != 0.0 { (t - self.t_old) / h } else { 1.0 };
        match self.tab.dense {
            DenseOutput::Polynomial(_) => {
                for (i, o) in out.iter_mut().enumerate().take(m) {
                    let q = |r: usize| self.dense[r * n + i];
                    *o = self.y_old[i] + x * (q(0) + x * (q(1) + x * (q(2) + x * q(3))));
                }
            }
            DenseOutput::Dop853 { .. } => {
                for (i, o) in out.iter_mut().enumerate().take(m) {
                    let mut y = 0.0;
                    for r in (0..7).rev() {
                        y += self.dense[r * n + i];
                        if r % 2 == 0 {
                            y *= x;
                        } else {
                            y *= 1.0 - x;
                        }
                    }
                    *o = self.y_old[i] + y;
                }
            }
        }
    }
}

/// Locate a root of `g` in [a, b] given g(a) and g(b) of opposite signs
/// (Illinois-modified regula falsi with bisection safeguard) to a few ulps.
pub fn bracketed_root<G: FnMut(f64) -> f64>(
    mut g: G,
    mut a: f64,
    mut b: f64,
    mut ga: f64,
    mut gb: f64,
) -> f64 {
    if ga == 0.0 {
        return a;
    }
    if gb == 0.0 {
        return b;
    }
    let mut side = 0i32;
    for _ in 0..200 {
        let width = (b - a).abs();
        if width <= 4.0 * f64::EPSILON * a.abs().max(b.abs()).max(f64::MIN_POSITIVE) {
            break;
        }
        let mut c = (a * gb - b * ga) / (gb - ga);
        if !(c > a.min(b) && c < a.max(b)) {
            c = 0.5 * (a + b);
        }
        let gc = g(c);
        if gc == 0.0 {
            return c;
        }
        if (gc > 0.0) == (gb > 0.0) {
            b = c;
            gb = gc;
            if side == -1 {
                ga *= 0.5;
            }
            side = -1;
        } else {
            a = c;
            ga = gc;
            if side == 1 {
                gb *= 0.5;
            }
            side = 1;
        }
    }
    // return the end closest to the sign change from the side of b (after the crossing)
    if ga.abs() < gb.abs() { a } else { b }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The chunked combination of an augmented state's stages equals one
    /// pass per stage over all components, bit for bit (sizes with and
    /// without a remainder, zero coefficients skipped).
    #[test]
    fn chunked_combination_is_the_plain_one() {
        for n in [11, 16, 37, 90] {
            let coeffs = [0.3, 0.0, -1.7, 2.0 / 3.0, 1e-3];
            let k: Vec<f64> = (0..coeffs.len() * n)
                .map(|i| ((i * 7919 % 101) as f64 - 50.0) / 13.0)
                .collect();
            let base: Vec<f64> = (0..n).map(|i| i as f64 / 3.0 - 2.0).collect();
            let h = 0.0137;
            let mut plain = base.clone();
            let mut zero = vec![0.0; n];
            for (j, &a) in coeffs.iter().enumerate() {
                if a != 0.0 {
                    for i in 0..n {
                        plain[i] += (h * a) * k[j * n + i];
                        zero[i] += a * k[j * n + i];
                    }
                }
            }
            let mut out = vec![0.0; n];
            combine(&mut out, &base, h, &coeffs, &k, n);
            assert_eq!(out, plain);
            weighted(&mut out, &coeffs, &k, n);
            assert_eq!(out, zero);
        }
    }

    fn integrate(method: Method, tol: f64, t_end: f64) -> (Vec<f64>, usize) {
        // harmonic oscillator y'' = -y
        let mut f = |y: &[f64], dy: &mut [f64]| {
            dy[0] = y[1];
            dy[1] = -y[0];
        };
        let mut st = Stepper::new(method, 2);
        st.reset(&mut f, 0.0, &[1.0, 0.0], tol, tol);
        let mut steps = 0;
        while st.t < t_end {
            st.step(&mut f).unwrap();
            steps += 1;
        }
        st.prepare_dense(&mut f);
        let mut out = vec![0.0; 2];
        st.interpolate(t_end, &mut out, 2);
        (out, steps)
    }

    #[test]
    fn harmonic_oscillator_both_pairs() {
        for m in [Method::Dopri5, Method::Dop853] {
            let (y, _) = integrate(m, 1e-11, 10.0);
            assert!((y[0] - 10f64.cos()).abs() < 1e-8, "{m:?} {y:?}");
            assert!((y[1] + 10f64.sin()).abs() < 1e-8, "{m:?} {y:?}");
        }
    }

    #[test]
    fn dense_output_is_accurate_inside_steps() {
        for m in [Method::Dopri5, Method::Dop853] {
            let mut f = |y: &[f64], dy: &mut [f64]| {
                dy[0] = y[1];
                dy[1] = -y[0];
            };
            let mut st = Stepper::new(m, 2);
            st.reset(&mut f, 0.0, &[1.0, 0.0], 1e-12, 1e-12);
            let mut worst: f64 = 0.0;
            while st.t < 5.0 {
                st.step(&mut f).unwrap();
                st.prepare_dense(&mut f);
                let mut out = [0.0; 2];
                for k in 1..10 {
                    let t = st.t_old + (st.t - st.t_old) * k as f64 / 10.0;
                    st.interpolate(t, &mut out, 2);
                    worst = worst.max((out[0] - t.cos()).abs());
                }
                // both ends
                st.interpolate(st.t, &mut out, 2);
                assert!((out[0] - st.y[0]).abs() < 1e-14);
            }
            let bound = if m == Method::Dop853 { 1e-10 } else { 1e-8 };
            assert!(worst < bound, "{m:?} dense error {worst:e}");
        }
    }

    #[test]
    fn root_finder_reaches_ulps() {
        let r = bracketed_root(|t: f64| t.cos(), 1.0, 2.0, 1f64.cos(), 2f64.cos());
        assert!((r - std::f64::consts::FRAC_PI_2).abs() < 1e-15);
    }
}
