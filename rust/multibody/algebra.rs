//! The vector algebra the recursive dynamics runs on, for motion in 3-D and
//! for motion in a plane.
//!
//! A body's motion is the pair (angular velocity w, velocity v of a reference
//! point) and the loads on it the pair (moment n about that point, force f):
//! spatial motion and force vectors in their "two 3-vectors at a point" form,
//! which is what Newton-Euler needs and what stays cheap with dual numbers.
//! The algorithms in [`super::dynamics`] are written once against the
//! [`Geometry`] trait; [`Space`] implements it with 3-vectors and rotation
//! matrices, [`Plane`] with the planar specialisation of the same algebra.
//!
//! Frames. Model descriptions use 3-D body-frame coordinates: x forward
//! (downhill), y to the walker's left, z up along the slope normal. A planar
//! model lives in the x-z plane and every joint turns about -y (so that a
//! positive angle is counter-clockwise seen with the walker moving to the
//! right, the planar convention: a segment at angle a points along
//! (sin a, -cos a) in (x, z)). [`Plane`] reads the x and z components of a
//! description and its angular vectors are the component along -y.

// Index loops over small fixed-size arrays read like the formulas they implement.
#![allow(clippy::needless_range_loop)]

use crate::dual::Real;

/// A 3-vector of constants (model description data).
pub type C3 = [f64; 3];

/// The operations the recursive dynamics needs from its space.
pub trait Geometry<T: Real>: Copy + Send + Sync + 'static {
    /// Linear vectors: positions, velocities, forces.
    type V: Copy;
    /// Angular vectors: angular velocities, moments.
    type W: Copy;
    /// Orientation of a body frame in the world.
    type R: Copy;
    /// Number of linear components (2 or 3).
    const LIN: usize;
    /// Number of angular components (1 or 3).
    const ANG: usize;

    fn zero_v() -> Self::V;
    fn zero_w() -> Self::W;
    fn identity() -> Self::R;
    fn add_v(a: Self::V, b: Self::V) -> Self::V;
    fn sub_v(a: Self::V, b: Self::V) -> Self::V;
    fn scale_v(a: Self::V, k: T) -> Self::V;
    fn add_w(a: Self::W, b: Self::W) -> Self::W;
    fn sub_w(a: Self::W, b: Self::W) -> Self::W;
    fn scale_w(a: Self::W, k: T) -> Self::W;
    /// w x r.
    fn cross_wv(w: Self::W, r: Self::V) -> Self::V;
    /// r x f.
    fn cross_vv(r: Self::V, f: Self::V) -> Self::W;
    /// a x b for angular vectors (zero in the plane).
    fn cross_ww(a: Self::W, b: Self::W) -> Self::W;
    fn dot_v(a: Self::V, b: Self::V) -> T;
    fn dot_w(a: Self::W, b: Self::W) -> T;
    /// A body-frame constant vector, in the world.
    fn rotate_v(r: &Self::R, local: &C3) -> Self::V;
    /// A body-frame constant axis, in the world.
    fn rotate_w(r: &Self::R, local: &C3) -> Self::W;
    /// r * Rot(axis, angle): a child frame turned about `axis` (parent frame).
    fn turn(r: &Self::R, axis: &C3, angle: T) -> Self::R;
    /// World inertia times w: R I R^T w, I the body-frame inertia about the
    /// centre of mass.
    fn inertia_times(r: &Self::R, inertia: &[C3; 3], w: Self::W) -> Self::W;
    /// The i-th world unit vector (linear, i < LIN) and (angular, i < ANG).
    fn unit_v(i: usize) -> Self::V;
    fn unit_w(i: usize) -> Self::W;
    /// Component i of a linear vector.
    fn comp_v(a: Self::V, i: usize) -> T;
    /// The world vector from description components (x, y, z) (the plane takes x, z).
    fn from_c3(c: &C3) -> Self::V;

    /// Second moment of mass about a point (rotational inertia about it:
    /// 3x3 in space, the polar moment in the plane).
    type J: Copy;
    fn zero_j() -> Self::J;
    /// A body's inertia about its centre of mass in the world: R I R^T.
    fn world_inertia(r: &Self::R, inertia: &[C3; 3]) -> Self::J;
    /// A body's second moment about its frame origin from its world inertia
    /// about the centre of mass: iw + m (|c|^2 E - c c^T), c the centre of
    /// mass relative to the origin (world).
    fn about_origin(iw: Self::J, mass: f64, c: Self::V) -> Self::J;
    fn add_j(a: Self::J, b: Self::J) -> Self::J;
    /// The second moment about a point displaced by -d (the old point minus
    /// the new one is d), of a body of mass m with first moment h about the old point.
    fn shift_j(j: Self::J, m: T, h: Self::V, d: Self::V) -> Self::J;
    fn j_times(j: Self::J, w: Self::W) -> Self::W;
}

/// 3-D: 3-vectors and rotation matrices.
#[derive(Clone, Copy, Debug)]
pub struct Space;

/// Motion in the x-z plane, turning about -y.
#[derive(Clone, Copy, Debug)]
pub struct Plane;

#[inline(always)]
fn c<T: Real>(v: f64) -> T {
    T::cst(v)
}

impl<T: Real + Send + Sync + 'static> Geometry<T> for Space {
    type V = [T; 3];
    type W = [T; 3];
    /// Row-major rotation matrix: columns are the body axes in the world.
    type R = [[T; 3]; 3];
    const LIN: usize = 3;
    const ANG: usize = 3;

    #[inline(always)]
    fn zero_v() -> [T; 3] {
        [c(0.0); 3]
    }
    #[inline(always)]
    fn zero_w() -> [T; 3] {
        [c(0.0); 3]
    }
    #[inline(always)]
    fn identity() -> [[T; 3]; 3] {
        [
            [c(1.0), c(0.0), c(0.0)],
            [c(0.0), c(1.0), c(0.0)],
            [c(0.0), c(0.0), c(1.0)],
        ]
    }
    #[inline(always)]
    fn add_v(a: [T; 3], b: [T; 3]) -> [T; 3] {
        [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
    }
    #[inline(always)]
    fn sub_v(a: [T; 3], b: [T; 3]) -> [T; 3] {
        [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
    }
    #[inline(always)]
    fn scale_v(a: [T; 3], k: T) -> [T; 3] {
        [a[0] * k, a[1] * k, a[2] * k]
    }
    #[inline(always)]
    fn add_w(a: [T; 3], b: [T; 3]) -> [T; 3] {
        Self::add_v(a, b)
    }
    #[inline(always)]
    fn sub_w(a: [T; 3], b: [T; 3]) -> [T; 3] {
        Self::sub_v(a, b)
    }
    #[inline(always)]
    fn scale_w(a: [T; 3], k: T) -> [T; 3] {
        Self::scale_v(a, k)
    }
    #[inline(always)]
    fn cross_wv(a: [T; 3], b: [T; 3]) -> [T; 3] {
        cross3(a, b)
    }
    #[inline(always)]
    fn cross_vv(a: [T; 3], b: [T; 3]) -> [T; 3] {
        cross3(a, b)
    }
    #[inline(always)]
    fn cross_ww(a: [T; 3], b: [T; 3]) -> [T; 3] {
        cross3(a, b)
    }
    #[inline(always)]
    fn dot_v(a: [T; 3], b: [T; 3]) -> T {
        a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
    }
    #[inline(always)]
    fn dot_w(a: [T; 3], b: [T; 3]) -> T {
        Self::dot_v(a, b)
    }
    #[inline(always)]
    fn rotate_v(r: &[[T; 3]; 3], l: &C3) -> [T; 3] {
        [
            r[0][0] * l[0] + r[0][1] * l[1] + r[0][2] * l[2],
            r[1][0] * l[0] + r[1][1] * l[1] + r[1][2] * l[2],
            r[2][0] * l[0] + r[2][1] * l[1] + r[2][2] * l[2],
        ]
    }
    #[inline(always)]
    fn rotate_w(r: &[[T; 3]; 3], l: &C3) -> [T; 3] {
        Self::rotate_v(r, l)
    }
    #[inline(always)]
    fn turn(r: &[[T; 3]; 3], axis: &C3, angle: T) -> [[T; 3]; 3] {
        let (s, co) = angle.sin_cos();
        // about a coordinate axis (every joint of the walkers): only two of
        // the frame's columns turn
        for k in 0..3 {
            let (i, j) = ((k + 1) % 3, (k + 2) % 3);
            if axis[i] == 0.0 && axis[j] == 0.0 && axis[k].abs() == 1.0 {
                let s = s * axis[k];
                let mut m = *r;
                for row in m.iter_mut() {
                    let (ci, cj) = (row[i], row[j]);
                    row[i] = ci * co + cj * s;
                    row[j] = cj * co - ci * s;
                }
                return m;
            }
        }
        let k = c::<T>(1.0) - co;
        let [x, y, z] = *axis;
        // Rodrigues: Rot = cos I + sin [u]x + (1 - cos) u u^T
        let m = [
            [co + k * (x * x), k * (x * y) - s * z, k * (x * z) + s * y],
            [k * (x * y) + s * z, co + k * (y * y), k * (y * z) - s * x],
            [k * (x * z) - s * y, k * (y * z) + s * x, co + k * (z * z)],
        ];
        matmul3(r, &m)
    }
    #[inline(always)]
    fn inertia_times(r: &[[T; 3]; 3], inertia: &[C3; 3], w: [T; 3]) -> [T; 3] {
        // R I R^T w
        let wl = [
            r[0][0] * w[0] + r[1][0] * w[1] + r[2][0] * w[2],
            r[0][1] * w[0] + r[1][1] * w[1] + r[2][1] * w[2],
            r[0][2] * w[0] + r[1][2] * w[1] + r[2][2] * w[2],
        ];
        let il = [
            wl[0] * inertia[0][0] + wl[1] * inertia[0][1] + wl[2] * inertia[0][2],
            wl[0] * inertia[1][0] + wl[1] * inertia[1][1] + wl[2] * inertia[1][2],
            wl[0] * inertia[2][0] + wl[1] * inertia[2][1] + wl[2] * inertia[2][2],
        ];
        [
            r[0][0] * il[0] + r[0][1] * il[1] + r[0][2] * il[2],
            r[1][0] * il[0] + r[1][1] * il[1] + r[1][2] * il[2],
            r[2][0] * il[0] + r[2][1] * il[1] + r[2][2] * il[2],
        ]
    }
    #[inline(always)]
    fn unit_v(i: usize) -> [T; 3] {
        let mut u = [c(0.0); 3];
        u[i] = c(1.0);
        u
    }
    #[inline(always)]
    fn unit_w(i: usize) -> [T; 3] {
        Self::unit_v(i)
    }
    #[inline(always)]
    fn comp_v(a: [T; 3], i: usize) -> T {
        a[i]
    }
    #[inline(always)]
    fn from_c3(v: &C3) -> [T; 3] {
        [c(v[0]), c(v[1]), c(v[2])]
    }

    type J = [[T; 3]; 3];
    #[inline(always)]
    fn zero_j() -> [[T; 3]; 3] {
        [[c(0.0); 3]; 3]
    }
    #[inline(always)]
    fn world_inertia(r: &[[T; 3]; 3], inertia: &[C3; 3]) -> [[T; 3]; 3] {
        let mut ri = [[c::<T>(0.0); 3]; 3];
        for i in 0..3 {
            for j in 0..3 {
                ri[i][j] =
                    r[i][0] * inertia[0][j] + r[i][1] * inertia[1][j] + r[i][2] * inertia[2][j];
            }
        }
        let mut out = [[c::<T>(0.0); 3]; 3];
        for i in 0..3 {
            for j in i..3 {
                let v = ri[i][0] * r[j][0] + ri[i][1] * r[j][1] + ri[i][2] * r[j][2];
                out[i][j] = v;
                out[j][i] = v;
            }
        }
        out
    }
    #[inline(always)]
    fn about_origin(iw: [[T; 3]; 3], mass: f64, cv: [T; 3]) -> [[T; 3]; 3] {
        let cc = Self::dot_v(cv, cv);
        let mut out = iw;
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { cc } else { c(0.0) };
                out[i][j] = iw[i][j] + (e - cv[i] * cv[j]) * mass;
            }
        }
        out
    }
    #[inline(always)]
    fn add_j(a: [[T; 3]; 3], b: [[T; 3]; 3]) -> [[T; 3]; 3] {
        let mut o = a;
        for i in 0..3 {
            for j in 0..3 {
                o[i][j] = a[i][j] + b[i][j];
            }
        }
        o
    }
    #[inline(always)]
    fn shift_j(jm: [[T; 3]; 3], m: T, h: [T; 3], d: [T; 3]) -> [[T; 3]; 3] {
        // J + m (|d|^2 E - d d^T) + 2 (d.h) E - d h^T - h d^T
        let dd = Self::dot_v(d, d);
        let dh = Self::dot_v(d, h);
        let mut o = jm;
        for i in 0..3 {
            for j in 0..3 {
                let e = if i == j { m * dd + dh * 2.0 } else { c(0.0) };
                o[i][j] = jm[i][j] + e - m * d[i] * d[j] - d[i] * h[j] - h[i] * d[j];
            }
        }
        o
    }
    #[inline(always)]
    fn j_times(jm: [[T; 3]; 3], w: [T; 3]) -> [T; 3] {
        [
            jm[0][0] * w[0] + jm[0][1] * w[1] + jm[0][2] * w[2],
            jm[1][0] * w[0] + jm[1][1] * w[1] + jm[1][2] * w[2],
            jm[2][0] * w[0] + jm[2][1] * w[1] + jm[2][2] * w[2],
        ]
    }
}

#[inline(always)]
pub fn cross3<T: Real>(a: [T; 3], b: [T; 3]) -> [T; 3] {
    [
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    ]
}

#[inline(always)]
pub fn matmul3<T: Real>(a: &[[T; 3]; 3], b: &[[T; 3]; 3]) -> [[T; 3]; 3] {
    let mut m = [[c(0.0); 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i][0] * b[0][j] + a[i][1] * b[1][j] + a[i][2] * b[2][j];
        }
    }
    m
}

/// The sign of a planar axis: +1 for -y (counter-clockwise), -1 for +y.
#[inline(always)]
fn planar_sign(axis: &C3) -> f64 {
    debug_assert!(
        axis[0] == 0.0 && axis[2] == 0.0 && axis[1].abs() == 1.0,
        "planar joints turn about the y axis"
    );
    -axis[1]
}

impl<T: Real + Send + Sync + 'static> Geometry<T> for Plane {
    /// (x, z) components.
    type V = (T, T);
    /// Component along -y (counter-clockwise in the x-z plane seen from -y).
    type W = T;
    /// (sin a, cos a) of the frame's angle a.
    type R = (T, T);
    const LIN: usize = 2;
    const ANG: usize = 1;

    #[inline(always)]
    fn zero_v() -> (T, T) {
        (c(0.0), c(0.0))
    }
    #[inline(always)]
    fn zero_w() -> T {
        c(0.0)
    }
    #[inline(always)]
    fn identity() -> (T, T) {
        (c(0.0), c(1.0))
    }
    #[inline(always)]
    fn add_v(a: (T, T), b: (T, T)) -> (T, T) {
        (a.0 + b.0, a.1 + b.1)
    }
    #[inline(always)]
    fn sub_v(a: (T, T), b: (T, T)) -> (T, T) {
        (a.0 - b.0, a.1 - b.1)
    }
    #[inline(always)]
    fn scale_v(a: (T, T), k: T) -> (T, T) {
        (a.0 * k, a.1 * k)
    }
    #[inline(always)]
    fn add_w(a: T, b: T) -> T {
        a + b
    }
    #[inline(always)]
    fn sub_w(a: T, b: T) -> T {
        a - b
    }
    #[inline(always)]
    fn scale_w(a: T, k: T) -> T {
        a * k
    }
    #[inline(always)]
    fn cross_wv(w: T, r: (T, T)) -> (T, T) {
        (-(w * r.1), w * r.0)
    }
    #[inline(always)]
    fn cross_vv(r: (T, T), f: (T, T)) -> T {
        r.0 * f.1 - r.1 * f.0
    }
    #[inline(always)]
    fn cross_ww(_a: T, _b: T) -> T {
        c(0.0)
    }
    #[inline(always)]
    fn dot_v(a: (T, T), b: (T, T)) -> T {
        a.0 * b.0 + a.1 * b.1
    }
    #[inline(always)]
    fn dot_w(a: T, b: T) -> T {
        a * b
    }
    #[inline(always)]
    fn rotate_v(r: &(T, T), l: &C3) -> (T, T) {
        let (s, co) = *r;
        (co * l[0] - s * l[2], s * l[0] + co * l[2])
    }
    #[inline(always)]
    fn rotate_w(_r: &(T, T), l: &C3) -> T {
        c(planar_sign(l))
    }
    #[inline(always)]
    fn turn(r: &(T, T), axis: &C3, angle: T) -> (T, T) {
        let (s2, c2) = (angle * planar_sign(axis)).sin_cos();
        let (s1, c1) = *r;
        (s1 * c2 + c1 * s2, c1 * c2 - s1 * s2)
    }
    #[inline(always)]
    fn inertia_times(_r: &(T, T), inertia: &[C3; 3], w: T) -> T {
        w * inertia[1][1]
    }
    #[inline(always)]
    fn unit_v(i: usize) -> (T, T) {
        if i == 0 {
            (c(1.0), c(0.0))
        } else {
            (c(0.0), c(1.0))
        }
    }
    #[inline(always)]
    fn unit_w(_i: usize) -> T {
        c(1.0)
    }
    #[inline(always)]
    fn comp_v(a: (T, T), i: usize) -> T {
        if i == 0 { a.0 } else { a.1 }
    }
    #[inline(always)]
    fn from_c3(v: &C3) -> (T, T) {
        (c(v[0]), c(v[2]))
    }

    type J = T;
    #[inline(always)]
    fn zero_j() -> T {
        c(0.0)
    }
    #[inline(always)]
    fn world_inertia(_r: &(T, T), inertia: &[C3; 3]) -> T {
        c(inertia[1][1])
    }
    #[inline(always)]
    fn about_origin(iw: T, mass: f64, cv: (T, T)) -> T {
        (cv.0 * cv.0 + cv.1 * cv.1) * mass + iw
    }
    #[inline(always)]
    fn add_j(a: T, b: T) -> T {
        a + b
    }
    #[inline(always)]
    fn shift_j(j: T, m: T, h: (T, T), d: (T, T)) -> T {
        j + m * (d.0 * d.0 + d.1 * d.1) + (d.0 * h.0 + d.1 * h.1) * 2.0
    }
    #[inline(always)]
    fn j_times(j: T, w: T) -> T {
        j * w
    }
}

impl Plane {
    /// The frame of a planar body at absolute angle `a`.
    #[inline(always)]
    pub fn frame<T: Real>(a: T) -> (T, T) {
        a.sin_cos()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-14
    }

    #[test]
    fn plane_is_space_turning_about_minus_y() {
        let axis = [0.0, -1.0, 0.0];
        let a = 0.37_f64;
        let r3 = <Space as Geometry<f64>>::turn(&<Space as Geometry<f64>>::identity(), &axis, a);
        let r2 = <Plane as Geometry<f64>>::turn(&<Plane as Geometry<f64>>::identity(), &axis, a);
        let l = [0.3, 0.0, -0.8];
        let v3 = <Space as Geometry<f64>>::rotate_v(&r3, &l);
        let v2 = <Plane as Geometry<f64>>::rotate_v(&r2, &l);
        assert!(close(v3[0], v2.0) && close(v3[2], v2.1) && close(v3[1], 0.0));
        // a segment at angle a points along (sin a, -cos a)
        let d = <Plane as Geometry<f64>>::rotate_v(&r2, &[0.0, 0.0, -1.0]);
        assert!(close(d.0, a.sin()) && close(d.1, -a.cos()));
        // w x r and r x f agree with their 3-D forms
        let (w, r, f) = (0.7, (0.2, -0.5), (1.1, 0.4));
        let w3 = [0.0, -w, 0.0];
        let r3v = [r.0, 0.0, r.1];
        let f3 = [f.0, 0.0, f.1];
        let x3 = cross3(w3, r3v);
        let x2 = <Plane as Geometry<f64>>::cross_wv(w, r);
        assert!(close(x3[0], x2.0) && close(x3[2], x2.1));
        let n3 = cross3(r3v, f3);
        assert!(close(-n3[1], <Plane as Geometry<f64>>::cross_vv(r, f)));
    }

    #[test]
    fn rodrigues_is_a_rotation() {
        let n = (0.2f64 * 0.2 + 0.5 * 0.5 + 0.3 * 0.3).sqrt();
        let axis = [0.2 / n, -0.5 / n, 0.3 / n];
        let r = <Space as Geometry<f64>>::turn(&<Space as Geometry<f64>>::identity(), &axis, 1.1);
        for i in 0..3 {
            for j in 0..3 {
                let d: f64 = (0..3).map(|k| r[k][i] * r[k][j]).sum();
                assert!(close(d, if i == j { 1.0 } else { 0.0 }));
            }
        }
        // the axis is fixed
        let v = <Space as Geometry<f64>>::rotate_v(&r, &axis);
        for k in 0..3 {
            assert!(close(v[k], axis[k]));
        }
    }
}
