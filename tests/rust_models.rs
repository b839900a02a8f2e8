//! Engine-level checks of the simplest walker and the rimless wheel.
use _core::error::CoreError;
use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::rimless::RimlessWheel;
use _core::models::simplest::Simplest;

fn opts(jacobian: bool) -> StrideOptions {
    StrideOptions {
        rtol: 1e-12,
        atol: 1e-12,
        jacobian,
        ..Default::default()
    }
}

#[test]
fn rimless_wheel_fixed_point_and_map_slope_match_the_closed_form() {
    let m = RimlessWheel::new(0.08, 0.3).unwrap();
    let w = m.fixed_point_rate();
    let r = stride(&m, &[0.3, w], &opts(true)).unwrap();
    assert_eq!(r.status, Status::Ok);
    assert!((r.state[1] - w).abs() < 1e-12, "{} vs {}", r.state[1], w);
    assert!((r.state[0] - 0.3).abs() < 1e-15);
    let j = r.jacobian.unwrap();
    // d theta_dot+ / d theta_dot0 is the map slope
    assert!(
        (j[3] - m.map_slope()).abs() < 1e-11,
        "{} vs {}",
        j[3],
        m.map_slope()
    );
}

#[test]
fn rimless_wheel_return_map_off_the_fixed_point() {
    let m = RimlessWheel::new(0.05, 0.25).unwrap();
    let a = 0.25f64;
    for w0 in [-0.3, -0.5, -1.0] {
        let r = stride(&m, &[a, w0], &opts(false)).unwrap();
        let w1 = -(2.0 * a).cos() * (w0 * w0 + 4.0 * a.sin() * 0.05f64.sin()).sqrt();
        assert!((r.state[1] - w1).abs() < 1e-12);
    }
}

#[test]
fn rimless_wheel_too_slow_rolls_back() {
    let m = RimlessWheel::new(0.01, 0.3).unwrap();
    let r = stride(&m, &[0.3, -0.05], &opts(false)).unwrap();
    assert!(matches!(r.status, Status::Fell(_)));
}

#[test]
fn simplest_walker_long_gait_is_a_fixed_point() {
    let m = Simplest::new(0.009).unwrap();
    let mut x = [0.0; 4];
    m.lift(&[0.200310900544, -0.199832473004], &mut x);
    let r = stride(&m, &x, &opts(false)).unwrap();
    assert_eq!(r.status, Status::Ok);
    for (i, (a, b)) in r.state.iter().zip(&x).enumerate() {
        assert!((a - b).abs() < 1e-9, "{i}: {a} vs {b}");
    }
    assert!((r.period - 3.8824637).abs() < 1e-6);
}

#[test]
fn variational_jacobian_matches_central_differences() {
    let m = Simplest::new(0.009).unwrap();
    let x = [0.2003, -0.1998, 0.4006, -0.0158];
    let r = stride(&m, &x, &opts(true)).unwrap();
    let j = r.jacobian.unwrap();
    let pg = r.period_gradient.unwrap();
    let h = 1e-6;
    for c in 0..4 {
        let mut xp = x;
        let mut xm = x;
        xp[c] += h;
        xm[c] -= h;
        let rp = stride(&m, &xp, &opts(false)).unwrap();
        let rm = stride(&m, &xm, &opts(false)).unwrap();
        for i in 0..4 {
            let fd = (rp.state[i] - rm.state[i]) / (2.0 * h);
            assert!(
                (fd - j[i * 4 + c]).abs() < 1e-6,
                "J[{i},{c}] = {} vs fd {fd}",
                j[i * 4 + c]
            );
        }
        let fdp = (rp.period - rm.period) / (2.0 * h);
        assert!((fdp - pg[c]).abs() < 1e-6);
    }
}

// ----- the rimless wheel with a radius of gyration about the hub ----------

/// (spokes n, slope, gyration): half-angle pi/n; gyration 0 is the point-mass hub.
const GYRATION_CASES: [(u32, f64, f64); 9] = [
    (6, 0.2, 0.0),
    (8, 0.08, 0.0),
    (6, 0.3, 0.0),
    (6, 0.15, 0.5),
    (8, 0.05, 0.7),
    (10, 0.1, 1.0),
    (5, 0.1, 2.0),
    (12, 0.02, 0.25),
    (16, 0.3, 0.3),
];

/// The closed form written independently of the model's (through eta):
/// (eta, energy gain k per step in w^2, fixed point w*).
fn closed_form(a: f64, slope: f64, r: f64) -> (f64, f64, f64) {
    let i = 1.0 + r * r;
    let eta = ((2.0 * a).cos() + r * r) / i;
    // (1 + r^2)/2 (w_end^2 - w_start^2) = cos(a - slope) - cos(a + slope)
    let k = 2.0 * ((a - slope).cos() - (a + slope).cos()) / i;
    (eta, k, -eta * (k / (1.0 - eta * eta)).sqrt())
}

/// Tolerances at which the variational equations (which take the state's
/// steps, their own error uncontrolled) carry the map slope to 1e-12.
fn tight() -> StrideOptions {
    StrideOptions {
        rtol: 1e-14,
        atol: 1e-14,
        jacobian: true,
        ..Default::default()
    }
}

fn wheel(n: u32, slope: f64, r: f64) -> (RimlessWheel, f64) {
    let a = std::f64::consts::PI / n as f64;
    (RimlessWheel::with_gyration(slope, a, r).unwrap(), a)
}

#[test]
fn rimless_gyration_stride_equals_the_closed_form_fixed_point_and_slope() {
    let mut worst = (0.0f64, 0.0f64);
    for (n, slope, r) in GYRATION_CASES {
        let (m, a) = wheel(n, slope, r);
        let (eta, k, w) = closed_form(a, slope, r);
        assert!((m.fixed_point_rate() - w).abs() < 1e-14, "{n} {slope} {r}");
        assert!((m.map_slope() - eta * eta).abs() < 1e-15);
        assert!((m.impact_ratio() - eta).abs() < 1e-15);
        // the hub gets over the top of the stance spoke at the fixed point
        assert!(0.5 * (1.0 + r * r) * w * w > 1.0 - (a - slope).cos());
        let s = stride(&m, &[a, w], &tight()).unwrap();
        assert_eq!(s.status, Status::Ok, "{n} {slope} {r}");
        let j = s.jacobian.unwrap();
        let (e_w, e_j) = ((s.state[1] - w).abs(), (j[3] - eta * eta).abs());
        assert!(e_w < 1e-12, "{n} {slope} {r}: {} vs {w}", s.state[1]);
        assert!(e_j < 1e-12, "{n} {slope} {r}: {} vs {}", j[3], eta * eta);
        assert!((s.state[0] - a).abs() < 1e-15, "{} vs {a}", s.state[0]);
        worst = (worst.0.max(e_w), worst.1.max(e_j));
        // off the fixed point: w1 = eta * (-sqrt(w0^2 + k))
        for w0 in [1.5 * w, 3.0 * w] {
            let s = stride(&m, &[a, w0], &tight()).unwrap();
            let w1 = -eta * (w0 * w0 + k).sqrt();
            let e = (s.state[1] - w1).abs();
            assert!(e < 1e-12, "{n} {slope} {r}: {} vs {w1}", s.state[1]);
            worst.0 = worst.0.max(e);
        }
    }
    eprintln!(
        "worst |w - w*| {:.2e}, |lambda - eta^2| {:.2e}",
        worst.0, worst.1
    );
}

#[test]
fn rimless_gyration_zero_is_the_point_mass_wheel() {
    let old = RimlessWheel::new(0.08, 0.3).unwrap();
    let zero = RimlessWheel::with_gyration(0.08, 0.3, 0.0).unwrap();
    let point_mass = -(4.0 * 0.3f64.sin() * 0.08f64.sin()).sqrt() / 0.6f64.tan();
    assert!((zero.fixed_point_rate() - point_mass).abs() < 1e-15);
    assert_eq!(zero.map_slope(), 0.6f64.cos().powi(2));
    let a = stride(&old, &[0.3, -0.7], &opts(true)).unwrap();
    let b = stride(&zero, &[0.3, -0.7], &opts(true)).unwrap();
    assert_eq!(a.state, b.state);
    assert_eq!(a.period, b.period);
    assert_eq!(a.jacobian, b.jacobian);
}

#[test]
fn rimless_gyration_conserves_energy_in_the_swing() {
    let mut worst = 0.0f64;
    for (n, slope, r) in GYRATION_CASES {
        let (m, a) = wheel(n, slope, r);
        let w = m.fixed_point_rate();
        let o = StrideOptions {
            record: true,
            sample_dt: 0.01,
            ..opts(false)
        };
        let s = stride(&m, &[a, w], &o).unwrap();
        assert_eq!(s.status, Status::Ok);
        // energy from the state, written here: kinetic (1 + r^2)/2 w^2 about
        // the contact, potential height cos(theta - slope) of the hub
        let energy = |x: &[f64]| 0.5 * (1.0 + r * r) * x[1] * x[1] + (x[0] - slope).cos();
        let e0 = energy(&[a, w]);
        // the swing's rows: everything before the landing's reset (the last row)
        let rows: Vec<&[f64]> = s.states.chunks(2).collect();
        assert_eq!(rows.last().unwrap(), &s.state.as_slice());
        assert!(rows.len() > 10);
        let drift = rows[..rows.len() - 1]
            .iter()
            .map(|x| (energy(x) - e0).abs())
            .fold(0.0, f64::max);
        assert!(drift < 5e-11, "{n} {slope} {r}: drift {drift:e}");
        worst = worst.max(drift);
        assert!((energy(&s.before_impact) - e0).abs() < 5e-11);
        // the swing gains 2 sin(a) sin(slope), the landing loses it again
        let gain = 0.5 * (1.0 + r * r) * (s.before_impact[1].powi(2) - w * w);
        assert!((gain - 2.0 * a.sin() * slope.sin()).abs() < 1e-12);
    }
    eprintln!("worst energy drift in the swing {worst:.2e}");
}

/// Angular momentum of the wheel (mass 1, inertia r^2 about the hub) about
/// the point `c`, from the hub's position and velocity with the stance
/// contact at `contact`.
fn momentum_about(x: &[f64], contact: [f64; 2], r: f64, c: [f64; 2]) -> f64 {
    let (th, w) = (x[0], x[1]);
    // hub = contact - d(theta), d(a) = (sin a, -cos a)
    let hub = [contact[0] - th.sin(), contact[1] + th.cos()];
    let v = [-th.cos() * w, -th.sin() * w];
    let rel = [hub[0] - c[0], hub[1] - c[1]];
    rel[0] * v[1] - rel[1] * v[0] + r * r * w
}

#[test]
fn rimless_gyration_impact_conserves_momentum_about_the_new_contact() {
    let mut worst = 0.0f64;
    for (n, slope, r) in GYRATION_CASES {
        let (m, a) = wheel(n, slope, r);
        let w = m.fixed_point_rate();
        for w0 in [w, 2.0 * w] {
            let s = stride(&m, &[a, w0], &opts(false)).unwrap();
            let before = &s.before_impact;
            assert!((before[0] + a).abs() < 1e-12);
            // old contact at the origin; the landing spoke is 2a ahead of the
            // stance spoke: its tip on the slope, downhill of the old one
            let old = [0.0, 0.0];
            let th = before[0];
            let hub = [-th.sin(), th.cos()];
            let new = [hub[0] + (th + 2.0 * a).sin(), hub[1] - (th + 2.0 * a).cos()];
            assert!(new[1].abs() < 1e-12 && new[0] > 0.0);
            let h_before = momentum_about(before, old, r, new);
            let h_after = momentum_about(&s.state, new, r, new);
            let e = (h_after - h_before).abs() / h_before.abs();
            assert!(e < 1e-14, "{n} {slope} {r}: {h_before} vs {h_after}");
            worst = worst.max(e);
            // and the landing loses speed (energy) for every gyration
            assert!(s.state[1].abs() < before[1].abs());
        }
    }
    eprintln!("worst relative momentum change {worst:.2e}");
}

#[test]
fn rimless_large_gyration_map_slope_tends_to_one() {
    let (slope, a) = (0.1, std::f64::consts::PI / 8.0);
    let mut last = f64::INFINITY;
    for r in [1.0, 10.0, 100.0, 1000.0] {
        let m = RimlessWheel::with_gyration(slope, a, r).unwrap();
        let w = m.fixed_point_rate();
        let s = stride(&m, &[a, w], &tight()).unwrap();
        assert_eq!(s.status, Status::Ok);
        let lambda = s.jacobian.unwrap()[3];
        assert!(
            (lambda - m.map_slope()).abs() < 1e-12,
            "{r}: {lambda} vs {} ({:e})",
            m.map_slope(),
            lambda - m.map_slope()
        );
        // 1 - eta^2 = 4 sin^2(a) (cos^2 a + r^2) / (1 + r^2)^2 < 4 / (1 + r^2)
        let gap = 1.0 - lambda;
        assert!(
            gap > 0.0 && gap < 4.0 / (1.0 + r * r) && gap < last,
            "{r}: {gap}"
        );
        last = gap;
        eprintln!(
            "r = {r}: lambda {lambda}, 1 - lambda {gap:.3e}, |lambda - eta^2| {:.1e}",
            (lambda - m.map_slope()).abs()
        );
        // the rolling rate tends to -sqrt(sin slope / sin a)
        let limit = -(slope.sin() / a.sin()).sqrt();
        assert!((w - limit).abs() < 2.0 / (r * r), "{r}: {w} vs {limit}");
    }
    assert!(last < 1e-5);
    // the closed forms do not overflow for a huge gyration
    let m = RimlessWheel::with_gyration(slope, a, 1e100).unwrap();
    assert_eq!(m.map_slope(), 1.0);
    let limit = -(slope.sin() / a.sin()).sqrt();
    assert!((m.fixed_point_rate() - limit).abs() < 1e-15);
}

#[test]
fn rimless_gyration_stride_jacobian_equals_central_differences() {
    let h = 1e-5;
    // (half-angle, slope, gyration, rate): at lifted section states (theta =
    // alpha exactly: both spokes down, symmetric about the slope normal),
    // gyration exactly 0, slope 0, and a start exactly at the top of the
    // stance spoke (half-angle = slope: sin(theta - slope) = 0)
    let cases = [
        (0.3, 0.1, 0.0, -0.8),
        (0.3, 0.1, 0.5, -0.8),
        (std::f64::consts::PI / 6.0, 0.2, 1.5, -0.6),
        (0.4, 0.0, 0.0, -1.0),
        (0.4, 0.0, 0.8, -1.0),
        (0.25, 0.25, 0.0, -0.5),
        (0.25, 0.25, 0.6, -0.5),
    ];
    let mut worst = 0.0f64;
    for (a, slope, r, w) in cases {
        let m = RimlessWheel::with_gyration(slope, a, r).unwrap();
        let mut x = [0.0; 2];
        m.lift(&[w], &mut x);
        assert_eq!(x[0], a);
        let s = stride(&m, &x, &opts(true)).unwrap();
        assert_eq!(s.status, Status::Ok, "{a} {slope} {r}");
        let j = s.jacobian.unwrap();
        let g = s.period_gradient.unwrap();
        for c in 0..2 {
            let (mut xp, mut xm) = (x, x);
            xp[c] += h;
            xm[c] -= h;
            let p = stride(&m, &xp, &opts(false)).unwrap();
            let q = stride(&m, &xm, &opts(false)).unwrap();
            for i in 0..2 {
                let fd = (p.state[i] - q.state[i]) / (2.0 * h);
                let e = (fd - j[i * 2 + c]).abs();
                assert!(
                    e < 1e-6,
                    "{a} {slope} {r}: J[{i},{c}] {} vs {fd}",
                    j[i * 2 + c]
                );
                worst = worst.max(e);
            }
            let fd_t = (p.period - q.period) / (2.0 * h);
            assert!(
                (fd_t - g[c]).abs() < 1e-6 * fd_t.abs().max(1.0),
                "{a} {slope} {r}: dT"
            );
        }
    }
    eprintln!("worst |J - fd| {worst:.2e}");
}

#[test]
fn rimless_gyration_is_validated() {
    for bad in [-0.1, f64::NAN, f64::INFINITY, -f64::INFINITY, 1e200] {
        match RimlessWheel::with_gyration(0.1, 0.3, bad) {
            Err(CoreError::InvalidArgument { name, .. }) => assert_eq!(name, "gyration"),
            other => panic!("{bad}: {other:?}"),
        }
    }
    assert!(RimlessWheel::with_gyration(0.1, 0.3, 0.0).is_ok());
}
