//! The stride driver's parts on a system with closed forms, a ball bouncing
//! on the ground: h' = v, v' = -1, the event h = 0 falling, the reset
//! v -> -e v. Event location, initial guard signs, the variational step
//! through an event (saltation and reset Jacobian), the section projection,
//! trajectory recording and the walk loop, each against its closed form.
use _core::hybrid::events::{crossings, first_accepted, initial_signs, locate};
use _core::hybrid::variational::{JumpScratch, jump, section_jacobian};
use _core::hybrid::{
    Direction, Guard, HybridModel, Name, Status, StrideOptions, Transition, simulate, stride,
};
use _core::integrator::{Method, Stepper};

const E: f64 = 0.8;

struct Ball;

static GUARDS: [Guard; 1] = [Guard {
    id: 0,
    direction: Direction::Falling,
    kind: Name::Static("bounce"),
}];

impl HybridModel for Ball {
    fn dim(&self) -> usize {
        2
    }
    fn section_dim(&self) -> usize {
        2
    }
    fn rhs(&self, _m: usize, x: &[f64], dx: &mut [f64]) {
        dx[0] = x[1];
        dx[1] = -1.0;
    }
    fn rhs_jacobian(&self, _m: usize, _x: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[0.0, 1.0, 0.0, 0.0]);
    }
    fn guards(&self, _m: usize) -> &[Guard] {
        &GUARDS
    }
    fn guard(&self, _m: usize, _id: usize, x: &[f64]) -> f64 {
        x[0]
    }
    fn guard_gradient(&self, _m: usize, _id: usize, _x: &[f64], g: &mut [f64]) {
        g.copy_from_slice(&[1.0, 0.0]);
    }
    fn guard_accepts(&self, _m: usize, _id: usize, x: &[f64]) -> bool {
        x[1] < 0.0
    }
    fn transition(&self, _m: usize, _id: usize) -> Transition {
        Transition::EndStride
    }
    fn reset(&self, _m: usize, _id: usize, x: &[f64], out: &mut [f64]) {
        out[0] = x[0];
        out[1] = -E * x[1];
    }
    fn reset_jacobian(&self, _m: usize, _id: usize, _x: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[1.0, 0.0, 0.0, -E]);
    }
    fn lift(&self, z: &[f64], x: &mut [f64]) {
        x.copy_from_slice(z);
    }
    fn project(&self, x: &[f64], z: &mut [f64]) {
        z.copy_from_slice(x);
    }
    fn lift_jacobian(&self, _z: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    }
    fn project_jacobian(&self, _x: &[f64], j: &mut [f64]) {
        j.copy_from_slice(&[1.0, 0.0, 0.0, 1.0]);
    }
    fn energy(&self, _m: usize, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1] + x[0]
    }
    fn kinetic_energy(&self, _m: usize, x: &[f64]) -> f64 {
        0.5 * x[1] * x[1]
    }
    fn default_t_max(&self) -> f64 {
        100.0
    }
}

/// Time to land from height h0 with upward speed v0.
fn landing(h0: f64, v0: f64) -> f64 {
    v0 + (v0 * v0 + 2.0 * h0).sqrt()
}

#[test]
fn events_are_located_on_the_dense_output_to_ulps() {
    let (h0, v0) = (0.5, 0.3);
    let mut st = Stepper::new(Method::Dop853, 2);
    let mut f = |x: &[f64], dx: &mut [f64]| Ball.rhs(0, x, dx);
    st.reset(&mut f, 0.0, &[h0, v0], 1e-10, 1e-10);
    let (mut grad, mut fx, mut g_prev, mut g_new, mut cands) =
        ([0.0; 2], [0.0; 2], Vec::new(), Vec::new(), Vec::new());
    initial_signs(
        &Ball,
        0,
        &GUARDS,
        &[h0, v0],
        &mut grad,
        &mut fx,
        &mut g_prev,
    );
    assert_eq!(g_prev, vec![h0]);
    let mut xr = [0.0; 2];
    let hit = loop {
        st.step(&mut f).unwrap();
        crossings(&Ball, 0, &GUARDS, &st.y, &g_prev, &mut g_new, &mut cands);
        if !cands.is_empty() {
            st.prepare_dense(&mut f);
            let mut buf = [0.0; 2];
            locate(
                &st, &Ball, 0, &GUARDS, &g_prev, &g_new, &mut cands, &mut buf,
            );
            if let Some(h) = first_accepted(&st, &Ball, 0, &GUARDS, &cands, &mut xr, 2) {
                break h;
            }
        }
        std::mem::swap(&mut g_prev, &mut g_new);
    };
    assert!((hit.0 - landing(h0, v0)).abs() < 1e-13);
    assert!(xr[0].abs() < 1e-13);
}

#[test]
fn a_guard_starting_on_its_surface_takes_its_sign_from_the_crossing_speed() {
    let (mut grad, mut fx, mut s) = ([0.0; 2], [0.0; 2], Vec::new());
    // on the ground going up: just positive, so t = 0 is no event
    initial_signs(&Ball, 0, &GUARDS, &[0.0, 1.0], &mut grad, &mut fx, &mut s);
    assert!(s[0] > 0.0 && s[0] < 1e-300);
    // and the stride ends at the next landing, t = 2 v0
    let r = stride(&Ball, &[0.0, 1.0], &StrideOptions::default()).unwrap();
    assert!((r.period - 2.0).abs() < 1e-13);
}

#[test]
fn the_variational_step_through_an_event_is_the_saltation_then_the_reset_jacobian() {
    let vm = -1.3;
    let mut s = JumpScratch::new(2);
    let mut out = [0.0; 4];
    let phi = [1.0, 0.0, 0.0, 1.0];
    jump(&Ball, 0, 0, "bounce", &[0.0, vm], &phi, &mut s, &mut out).unwrap();
    // I - f g^T / (g.f) with f = (vm, -1), g = (1, 0); then diag(1, -e)
    let expect = [0.0, 0.0, -E / vm, -E];
    for (a, b) in out.iter().zip(expect) {
        assert!((a - b).abs() < 1e-15, "{out:?}");
    }
    assert!((s.dt[0] + 1.0 / vm).abs() < 1e-15 && s.dt[1] == 0.0);
    // a grazing landing (zero speed) is a numerical failure
    assert!(jump(&Ball, 0, 0, "bounce", &[0.0, 0.0], &phi, &mut s, &mut out).is_err());
}

#[test]
fn the_stride_jacobian_and_period_gradient_match_the_closed_form() {
    let (h0, v0) = (0.5, 0.3);
    let opts = StrideOptions {
        jacobian: true,
        ..StrideOptions::default()
    };
    let r = stride(&Ball, &[h0, v0], &opts).unwrap();
    let d = (v0 * v0 + 2.0 * h0).sqrt();
    let t = landing(h0, v0);
    assert!((r.state[1] + E * (v0 - t)).abs() < 1e-12);
    let j = r.jacobian.unwrap();
    // h+ = 0 whatever the start; v+ = -e (v0 - t*)
    let expect = [0.0, 0.0, E / d, E * v0 / d];
    for (a, b) in j.iter().zip(expect) {
        assert!((a - b).abs() < 1e-10, "{j:?} vs {expect:?}");
    }
    let pg = r.period_gradient.unwrap();
    assert!((pg[0] - 1.0 / d).abs() < 1e-10 && (pg[1] - (1.0 + v0 / d)).abs() < 1e-10);
    // with identity enter and leave maps the section Jacobian is the flow's
    let phi = [0.3, -0.2, 1.5, 0.7];
    let sj = section_jacobian(&Ball, &r.state, &phi);
    assert_eq!(sj, phi.to_vec());
}

#[test]
fn recorded_samples_are_evenly_spaced_and_the_event_is_recorded_on_both_sides() {
    let opts = StrideOptions {
        record: true,
        sample_dt: 0.05,
        ..StrideOptions::default()
    };
    let (h0, v0) = (0.5, 0.3);
    let r = stride(&Ball, &[h0, v0], &opts).unwrap();
    let t = landing(h0, v0);
    let n = r.times.len();
    assert_eq!(r.states.len(), 2 * n);
    assert_eq!(r.modes.len(), n);
    // samples every 0.05 from 0, then the states just before and after the event
    for (k, w) in r.times[..n - 2].iter().enumerate() {
        assert!((w - 0.05 * k as f64).abs() < 1e-12);
        let x = &r.states[2 * k..2 * k + 2];
        assert!((x[0] - (h0 + v0 * w - 0.5 * w * w)).abs() < 1e-10);
    }
    assert!((r.times[n - 2] - t).abs() < 1e-13 && r.times[n - 1] == r.times[n - 2]);
    assert!((r.states[2 * (n - 1) + 1] + E * (v0 - t)).abs() < 1e-12);
}

#[test]
fn the_walk_loop_chains_strides() {
    let w = simulate(&Ball, &[0.0, 1.0], 4, &StrideOptions::default()).unwrap();
    assert_eq!(w.status, Status::Ok);
    // each bounce keeps a fraction e of the launch speed: periods 2 e^k
    for (k, p) in w.periods.iter().enumerate() {
        assert!(
            (p - 2.0 * E.powi(k as i32)).abs() < 1e-12,
            "{:?}",
            w.periods
        );
    }
    assert_eq!(w.section_states.len(), 2 * 5);
}
