//! Engine-level checks of the simplest walker's extensions (multiple swings,
//! push-off impulse, hip spring) used by the gait analyses.
use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::simplest::Simplest;

fn opts(jacobian: bool) -> StrideOptions {
    StrideOptions {
        rtol: 1e-12,
        atol: 1e-12,
        jacobian,
        ..Default::default()
    }
}

fn check_jacobian(m: &Simplest, x: [f64; 4]) {
    let r = stride(m, &x, &opts(true)).unwrap();
    assert_eq!(r.status, Status::Ok);
    let j = r.jacobian.unwrap();
    let h = 1e-6;
    for c in 0..4 {
        let (mut xp, mut xm) = (x, x);
        xp[c] += h;
        xm[c] -= h;
        let rp = stride(m, &xp, &opts(false)).unwrap();
        let rm = stride(m, &xm, &opts(false)).unwrap();
        for i in 0..4 {
            let fd = (rp.state[i] - rm.state[i]) / (2.0 * h);
            let tol = 1e-6 * (1.0 + fd.abs());
            assert!(
                (fd - j[i * 4 + c]).abs() < tol,
                "J[{i},{c}] = {} vs fd {fd}",
                j[i * 4 + c]
            );
        }
    }
}

#[test]
fn defaults_are_the_plain_walker_bit_for_bit() {
    let a = Simplest::new(0.009).unwrap();
    let b = Simplest::with_options(0.009, 1, 0.0, 0.0).unwrap();
    let x = [0.2003, -0.1998, 0.4006, -0.0158];
    let (ra, rb) = (
        stride(&a, &x, &opts(true)).unwrap(),
        stride(&b, &x, &opts(true)).unwrap(),
    );
    assert_eq!(ra.state, rb.state);
    assert_eq!(ra.jacobian, rb.jacobian);
    assert_eq!(ra.period, rb.period);
}

#[test]
fn impulse_and_hip_spring_jacobians_match_central_differences() {
    let x = [0.2003, -0.1998, 0.4006, -0.0158];
    check_jacobian(&Simplest::with_options(0.009, 1, 0.01, 0.0).unwrap(), x);
    check_jacobian(&Simplest::with_options(0.009, 1, 0.0, 0.05).unwrap(), x);
}

#[test]
fn push_off_adds_p_sin_2theta_to_the_stance_rate_and_keeps_the_section() {
    let x = [0.2003, -0.1998, 0.4006, -0.0158];
    let p = 0.02;
    let plain = stride(&Simplest::new(0.009).unwrap(), &x, &opts(false)).unwrap();
    let m = Simplest::with_options(0.009, 1, p, 0.0).unwrap();
    let pushed = stride(&m, &x, &opts(false)).unwrap();
    // the swing phase is the same; only the reset differs
    assert_eq!(plain.before_impact, pushed.before_impact);
    let th = plain.before_impact[0];
    let expect = plain.state[1] + p * (2.0 * th).sin();
    assert!((pushed.state[1] - expect).abs() < 1e-15);
    // still on the section: phi = 2 theta, phi_dot = (1 - cos 2 theta) theta_dot
    let mut lifted = [0.0; 4];
    m.lift(&[pushed.state[0], pushed.state[1]], &mut lifted);
    for (a, b) in lifted.iter().zip(&pushed.state) {
        assert!((a - b).abs() < 1e-15);
    }
}

#[test]
fn a_second_swing_ends_the_stride_at_the_second_accepted_crossing() {
    let x = [0.2003, -0.1998, 0.4006, -0.0158];
    let one = stride(&Simplest::new(0.009).unwrap(), &x, &opts(false)).unwrap();
    let two = stride(
        &Simplest::with_options(0.009, 2, 0.0, 0.0).unwrap(),
        &x,
        &opts(false),
    )
    .unwrap();
    // the first crossing is where the one-swing walker's heelstrike was; the
    // stride goes on through it (from this state the stance leg then falls
    // before the swing leg comes forward again)
    assert_eq!(one.events.len(), 1);
    assert!(two.events.len() >= 2, "{:?}", two.events);
    assert_eq!(two.events[0].kind, "heelstrike");
    assert!((two.events[0].time - one.period).abs() < 1e-9);
    assert!(two.period > one.period + 1.0);
    assert!(Simplest::with_options(0.009, 0, 0.0, 0.0).is_err());
    assert!(Simplest::with_options(0.009, 1, f64::NAN, 0.0).is_err());
}
