//! Helpers shared by the cargo integration tests.
#![allow(dead_code)]

/// Check the first `nin` columns of the n x n Jacobian `jac` of `f` at `x`
/// against central differences (step 1e-6) to `tol`.
pub fn fd_check(f: impl Fn(&[f64], &mut [f64]), jac: &[f64], x: &[f64], nin: usize, tol: f64) {
    let n = x.len();
    let h = 1e-6;
    for j in 0..nin {
        let mut xp = x.to_vec();
        let mut xm = x.to_vec();
        xp[j] += h;
        xm[j] -= h;
        let mut fp = vec![0.0; n];
        let mut fm = vec![0.0; n];
        f(&xp, &mut fp);
        f(&xm, &mut fm);
        for i in 0..n {
            let d = (fp[i] - fm[i]) / (2.0 * h);
            assert!(
                (d - jac[i * n + j]).abs() < tol,
                "J[{i},{j}] = {} vs fd {d}",
                jac[i * n + j]
            );
        }
    }
}

/// |a - b| <= tol * max(1, |a|), with a message naming the quantity.
pub fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!(
        (a - b).abs() <= tol * 1f64.max(a.abs()),
        "{what}: {a} vs {b}"
    );
}
