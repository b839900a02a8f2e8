//! Engine-level checks of the simplest walker and the rimless wheel.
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
