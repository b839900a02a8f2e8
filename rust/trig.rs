//! Sine and cosine together, inlined: the walkers' vector fields take a
//! handful of them per call, and the system library's `sincos` is an opaque
//! call of about 120 instructions. Here the common case, |x| <= pi/4 (every
//! walker angle near a gait), is two short polynomials; larger arguments are
//! reduced by multiples of pi/2 in three parts (Cody and Waite), and huge or
//! non-finite ones go to the library.
//!
//! The polynomials and the reduction constants are the classic ones of
//! Sun's fdlibm (kernel sine and cosine on [-pi/4, pi/4], error below one
//! ulp); the test at the end compares with the library over a grid that
//! includes points next to multiples of pi/2.

const S1: f64 = f64::from_bits(0xbfc5_5555_5555_5549);
const S2: f64 = f64::from_bits(0x3f81_1111_1110_f8a6);
const S3: f64 = f64::from_bits(0xbf2a_01a0_19c1_61d5);
const S4: f64 = f64::from_bits(0x3ec7_1de3_57b1_fe7d);
const S5: f64 = f64::from_bits(0xbe5a_e5e6_8a2b_9ceb);
const S6: f64 = f64::from_bits(0x3de5_d93a_5acf_d57c);

const C1: f64 = f64::from_bits(0x3fa5_5555_5555_554c);
const C2: f64 = f64::from_bits(0xbf56_c16c_16c1_5177);
const C3: f64 = f64::from_bits(0x3efa_01a0_19cb_1590);
const C4: f64 = f64::from_bits(0xbe92_7e4f_809c_52ad);
const C5: f64 = f64::from_bits(0x3e21_ee9e_bdb4_b1c4);
const C6: f64 = f64::from_bits(0xbda8_fae9_be88_38d4);

const FRAC_2_PI: f64 = f64::from_bits(0x3fe4_5f30_6dc9_c883);
/// pi/2 = PIO2_1 + PIO2_1T (the first 33 bits, the rest), and the second
/// and third 33 bits for the rounds that cancellation needs.
const PIO2_1: f64 = f64::from_bits(0x3ff9_21fb_5440_0000);
const PIO2_1T: f64 = f64::from_bits(0x3dd0_b461_1a62_6331);
const PIO2_2: f64 = f64::from_bits(0x3dd0_b461_1a60_0000);
const PIO2_2T: f64 = f64::from_bits(0x3ba3_198a_2e03_7073);
const PIO2_3: f64 = f64::from_bits(0x3ba3_198a_2e00_0000);
const PIO2_3T: f64 = f64::from_bits(0x397b_839a_2520_49c1);
/// 1.5 / epsilon: adding and subtracting it rounds to an integer.
const TO_INT: f64 = 6_755_399_441_055_744.0;
/// Beyond this the three-part reduction loses accuracy: the library's turn.
const REDUCE_LIMIT: f64 = 1.647_099_3e6; // 2^20 pi/2

/// sin and cos of x + y on [-pi/4, pi/4], y a small tail of the argument.
#[inline(always)]
fn kernel(x: f64, y: f64) -> (f64, f64) {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let v = z * x;
    let s = x - ((z * (0.5 * y - v * r) - y) - v * S1);
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let c = one_minus + (((1.0 - one_minus) - hz) + (z * rc - x * y));
    (s, c)
}

/// [`kernel`] with no tail.
#[inline(always)]
fn kernel0(x: f64) -> (f64, f64) {
    let z = x * x;
    let w = z * z;
    let r = S2 + z * (S3 + z * S4) + z * w * (S5 + z * S6);
    let s = x + z * x * (S1 + z * r);
    let rc = z * (C1 + z * (C2 + z * C3)) + w * w * (C4 + z * (C5 + z * C6));
    let hz = 0.5 * z;
    let one_minus = 1.0 - hz;
    let c = one_minus + (((1.0 - one_minus) - hz) + z * rc);
    (s, c)
}

/// One more round of the reduction: r - f (hi + lo) with the rounding error
/// carried, from the last round's r; returns (r, w, r - w).
#[inline(always)]
fn another_round(r: f64, f: f64, hi: f64, lo: f64) -> (f64, f64, f64) {
    let w = f * hi;
    let r2 = r - w;
    let w2 = f * lo - ((r - r2) - w);
    (r2, w2, r2 - w2)
}

/// The binary exponent field of x.
#[inline(always)]
fn exponent(x: f64) -> i64 {
    ((x.to_bits() >> 52) & 0x7ff) as i64
}

/// x - n pi/2 as a head and tail, and n, for |x| < [`REDUCE_LIMIT`].
#[inline(always)]
fn reduce(x: f64) -> (f64, f64, i64) {
    let f = x * FRAC_2_PI + TO_INT - TO_INT;
    let n = f as i64;
    let mut r = x - f * PIO2_1;
    let mut w = f * PIO2_1T;
    let mut y0 = r - w;
    // cancellation: x was close to a multiple of pi/2, take more bits
    let ex = exponent(x);
    if ex - exponent(y0) > 16 {
        (r, w, y0) = another_round(r, f, PIO2_2, PIO2_2T);
        if ex - exponent(y0) > 49 {
            (r, w, y0) = another_round(r, f, PIO2_3, PIO2_3T);
        }
    }
    let y1 = (r - y0) - w;
    (y0, y1, n)
}

/// (sin x, cos x).
#[inline(always)]
pub fn sin_cos(x: f64) -> (f64, f64) {
    let a = x.abs();
    if a <= std::f64::consts::FRAC_PI_4 {
        return kernel0(x);
    }
    if a.is_nan() || a >= REDUCE_LIMIT {
        return x.sin_cos();
    }
    let (y0, y1, n) = reduce(x);
    let (s, c) = kernel(y0, y1);
    match n & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sin_cos;

    /// Within one ulp (epsilon times the value) of the library's sine and
    /// cosine, next to the multiples of pi/2 too, where the reduction must
    /// keep the bits that cancel.
    #[test]
    fn agrees_with_the_library() {
        let mut xs: Vec<f64> = (-20_000..=20_000).map(|i| i as f64 * 1.37e-3).collect();
        for k in -40..=40 {
            let m = k as f64 * std::f64::consts::FRAC_PI_2;
            for d in [0.0, 1e-300, 1e-12, -1e-12, 1e-6, -1e-6] {
                xs.push(m + d);
            }
            xs.push(f64::from_bits(m.to_bits() + 1));
            xs.push(f64::from_bits(m.to_bits().saturating_sub(1)));
        }
        xs.extend([
            1e3,
            -1234.5678,
            98_765.432_1,
            1.6e6,
            1e7,
            1e300,
            0.0,
            -0.0,
            1e-310,
        ]);
        for &x in &xs {
            let (s, c) = sin_cos(x);
            let (s0, c0) = x.sin_cos();
            for (v, v0) in [(s, s0), (c, c0)] {
                let e = (v - v0).abs();
                assert!(
                    e <= f64::EPSILON * v0.abs() || e < 1e-300,
                    "x = {x:e}: {v:e} vs {v0:e}"
                );
            }
        }
        let (s, c) = sin_cos(f64::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sin_cos(f64::INFINITY);
        assert!(s.is_nan() && c.is_nan());
    }
}
