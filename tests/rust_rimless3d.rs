//! The 3-D rimless wheel (Coleman, Chatterjee and Ruina 1997) as a
//! description (`rimless::rimless_wheel3d`): one body on a point pivot, a
//! swap that shifts the pitch by the angle between spokes. Rolling straight
//! downhill it is the planar rimless wheel (closed form of its step map);
//! energy is conserved between impacts and angular momentum about the new
//! contact through them; the exact Jacobians match central differences at
//! a generic state and at the symmetric (straight-rolling) one.
mod common;
use common::{check, fd_hybrid};

use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::described3d::DescribedWalker3D;
use _core::models::rimless::{RimlessWheel, rimless_wheel3d};
use std::f64::consts::PI;

const ROLLING: usize = 0;
const STRIKE: usize = 0;

fn wheel(spokes: usize, slope: f64, gyration: f64) -> DescribedWalker3D {
    DescribedWalker3D::new(rimless_wheel3d(spokes, slope, gyration).unwrap()).unwrap()
}

fn tight() -> StrideOptions {
    StrideOptions {
        rtol: 1e-14,
        atol: 1e-14,
        ..StrideOptions::default()
    }
}

/// The planar wheel's step map in closed form: energy over the step
/// (w_end^2 = w^2 + 4 sin(alpha) sin(slope) / (1 + r^2), rolling forward,
/// w < 0), then the impact w_next = eta w_end.
fn planar_step(p: &RimlessWheel, w: f64) -> f64 {
    let k = 4.0 * p.half_angle.sin() * p.slope.sin() / (1.0 + p.gyration * p.gyration);
    -p.impact_ratio() * (w * w + k).sqrt()
}

#[test]
fn straight_rolling_is_the_planar_rimless_wheel() {
    let mut worst: f64 = 0.0;
    for spokes in [5, 8, 20] {
        for slope in [0.02, 0.1, 0.3] {
            for r in [0.3, 0.6, 1.0] {
                let w = wheel(spokes, slope, r);
                let p = RimlessWheel::with_gyration(slope, PI / spokes as f64, r).unwrap();
                let star = p.fixed_point_rate();
                for rate in [star, 1.3 * star, 0.7 * star] {
                    let mut x = [0.0; 6];
                    w.lift(&[0.0, 0.0, 0.0, 0.0, rate], &mut x);
                    // the last spoke's tip and the stance tip on the slope:
                    // the pitch is the half-angle plus the slope's share
                    assert!((x[2] - PI / spokes as f64).abs() < 1e-14, "pitch {}", x[2]);
                    let out = stride(&w, &x, &tight()).unwrap();
                    // over the top (the hub above the tip) only with the
                    // energy to lift the hub there
                    let lift = 1.0 - (PI / spokes as f64 - slope).cos();
                    if 0.5 * (1.0 + r * r) * rate * rate < lift {
                        let why = "stopped and rolled back".to_string();
                        assert_eq!(out.status, Status::Fell(why), "{spokes} {slope} {r}");
                        continue;
                    }
                    assert_eq!(out.status, Status::Ok, "{spokes} {slope} {r}");
                    let mut z = [0.0; 5];
                    w.project(&out.state, &mut z);
                    let what = format!("{spokes} spokes, slope {slope}, r {r}, rate {rate}");
                    for (k, v) in z[..4].iter().enumerate() {
                        assert!(v.abs() < 1e-14, "{what}: lateral entry {k} = {v}");
                    }
                    let e = (z[4] - planar_step(&p, rate)).abs();
                    worst = worst.max(e);
                    assert!(
                        e < 1e-12,
                        "{what}: pitch rate {} vs {}",
                        z[4],
                        planar_step(&p, rate)
                    );
                }
                // the closed-form fixed point is the 3-D wheel's fixed point
                assert!((planar_step(&p, star) - star).abs() < 1e-14);
            }
        }
    }
    println!("worst difference from the closed form: {worst:.2e}");
}

/// The stride Jacobian's pitch-rate entry at straight rolling is the planar
/// map's slope eta^2 (d w_next / d w = eta w / w_end = eta^2 at the fixed
/// point), and the lateral block does not couple to the pitch rate.
#[test]
fn straight_rolling_jacobian_contains_the_planar_map_slope() {
    let (spokes, slope, r) = (10, 0.15, 0.7);
    let w = wheel(spokes, slope, r);
    let p = RimlessWheel::with_gyration(slope, PI / spokes as f64, r).unwrap();
    let mut x = [0.0; 6];
    w.lift(&[0.0, 0.0, 0.0, 0.0, p.fixed_point_rate()], &mut x);
    let opts = StrideOptions {
        jacobian: true,
        ..tight()
    };
    let out = stride(&w, &x, &opts).unwrap();
    let j = out.jacobian.unwrap();
    // section Jacobian 5 x 5: lift, then the internal one, then project
    let mut jl = [0.0; 30];
    w.lift_jacobian(&[0.0, 0.0, 0.0, 0.0, p.fixed_point_rate()], &mut jl);
    let mut jp = [0.0; 30];
    w.project_jacobian(&out.state, &mut jp);
    let mut js = [0.0; 25];
    for a in 0..5 {
        for b in 0..5 {
            let mut s = 0.0;
            for k in 0..6 {
                for l in 0..6 {
                    s += jp[a * 6 + k] * j[k * 6 + l] * jl[l * 5 + b];
                }
            }
            js[a * 5 + b] = s;
        }
    }
    assert!(
        (js[24] - p.map_slope()).abs() < 1e-9,
        "{} vs {}",
        js[24],
        p.map_slope()
    );
    for k in 0..4 {
        assert!(
            js[k * 5 + 4].abs() < 1e-12,
            "lateral row {k} couples to the pitch rate"
        );
        assert!(
            js[4 * 5 + k].abs() < 1e-12,
            "pitch rate couples to lateral {k}"
        );
    }
}

/// A generic state: leaning, turning, rolling.
fn generic(w: &DescribedWalker3D) -> [f64; 8] {
    let mut x = [0.0; 6];
    w.lift(&[0.12, -0.05, 0.08, 0.1, -0.6], &mut x);
    [x[0], x[1], x[2], x[3], x[4], x[5], 0.3, -0.1]
}

#[test]
fn energy_is_conserved_between_impacts() {
    let w = wheel(8, 0.1, 0.6);
    let x0 = generic(&w);
    let opts = StrideOptions {
        rtol: 1e-12,
        atol: 1e-12,
        record: true,
        ..StrideOptions::default()
    };
    let out = stride(&w, &x0[..6], &opts).unwrap();
    assert_eq!(out.status, Status::Ok);
    let n = w.dim();
    let mut x = vec![0.0; n];
    w.enter(&x0[..6], &mut x);
    let e0 = w.energy(ROLLING, &x);
    let rows: Vec<&[f64]> = out.states.chunks(n).collect();
    assert!(rows.len() > 5);
    let worst = rows[..rows.len() - 1]
        .iter()
        .map(|r| (w.energy(ROLLING, r) - e0).abs())
        .fold(0.0, f64::max);
    println!("energy drift over the step: {worst:.3e}");
    assert!(worst < 1e-10, "energy drift {worst}");
    // the pivot does not move
    for r in &rows[..rows.len() - 1] {
        assert_eq!((r[6], r[7]), (0.0, 0.0), "the pivot slid");
    }
}

/// Move the pitch until the next spoke's tip is on the slope.
fn on_strike(w: &DescribedWalker3D, mut x: [f64; 8]) -> [f64; 8] {
    x[2] = -x[2];
    for _ in 0..50 {
        let g = w.guard(ROLLING, STRIKE, &x);
        let mut grad = [0.0; 8];
        w.guard_gradient(ROLLING, STRIKE, &x, &mut grad);
        x[2] -= g / grad[2];
    }
    assert!(w.guard(ROLLING, STRIKE, &x).abs() < 1e-14);
    x
}

#[test]
fn the_spoke_strike_conserves_angular_momentum_about_the_new_contact() {
    for (spokes, r) in [(8, 0.6), (5, 0.3), (30, 1.2)] {
        let w = wheel(spokes, 0.1, r);
        let x = on_strike(&w, generic(&w));
        let contact = w.contact_point(&x, "next_spoke").unwrap();
        let before = w.angular_momentum(&x, contact);
        let mut after = [0.0; 8];
        w.reset(ROLLING, STRIKE, &x, &mut after);
        let new_contact = w.contact_point(&after, "stance_spoke").unwrap();
        check(
            "the new pivot is the struck tip",
            &new_contact,
            &contact,
            1e-14,
        );
        // the same body in the same place, its frame on the next spoke
        for name in ["hub", "last_tip"] {
            let p = w.point(&after, name).unwrap();
            let q = w
                .point(&x, if name == "hub" { "hub" } else { "stance_tip" })
                .unwrap();
            check(&format!("{name} after the relabelling"), &p, &q, 1e-13);
        }
        let h = w.angular_momentum(&after, new_contact);
        check(
            &format!("{spokes} spokes: angular momentum"),
            &h,
            &before,
            1e-13,
        );
        assert!(w.kinetic_energy(ROLLING, &after) < w.kinetic_energy(ROLLING, &x));
    }
}

fn fd_all(name: &str, w: &DescribedWalker3D, x: &[f64; 8], tol: f64) {
    fd_hybrid(name, w, ROLLING, STRIKE, x, tol);
    let mut z = [0.0; 5];
    w.project(&x[..6], &mut z);
    // the whole stride's Jacobian (from the section state)
    let opts = StrideOptions {
        jacobian: true,
        ..tight()
    };
    let mut x0 = [0.0; 6];
    w.lift(&z, &mut x0);
    let out = stride(w, &x0, &opts).unwrap();
    let jac = out.jacobian.unwrap();
    for c in 0..6 {
        let (mut xp, mut xm) = (x0, x0);
        xp[c] += 1e-6;
        xm[c] -= 1e-6;
        let a = stride(w, &xp, &tight()).unwrap().state;
        let b = stride(w, &xm, &tight()).unwrap().state;
        for i in 0..6 {
            let d = (a[i] - b[i]) / 2e-6;
            assert!(
                (d - jac[i * 6 + c]).abs() < 1e-6,
                "{name}: stride J[{i},{c}] = {} vs fd {d}",
                jac[i * 6 + c]
            );
        }
    }
}

#[test]
fn exact_jacobians_match_finite_differences() {
    let w = wheel(8, 0.1, 0.6);
    fd_all("generic", &w, &on_strike(&w, generic(&w)), 1e-7);
}

/// Straight rolling (heading = bank = 0, no lateral rates): every lateral
/// term is exactly zero there, its derivatives are not; the dual numbers
/// must keep them through the exact-value branches.
#[test]
fn exact_jacobians_at_the_symmetric_state() {
    let w = wheel(8, 0.1, 0.6);
    let mut x = [0.0; 6];
    w.lift(&[0.0, 0.0, 0.0, 0.0, -0.5], &mut x);
    let x = on_strike(&w, [x[0], x[1], x[2], x[3], x[4], x[5], 0.0, 0.0]);
    assert_eq!((x[0], x[1], x[3], x[4]), (0.0, 0.0, 0.0, 0.0));
    fd_all("symmetric", &w, &x, 1e-7);
    // the lateral rows of the vector field's Jacobian are not all zero
    let mut j = vec![0.0; 64];
    w.rhs_jacobian(ROLLING, &x, &mut j);
    let lateral: f64 = (0..8).map(|c| j[4 * 8 + c].abs()).sum();
    assert!(lateral > 1e-3, "bank acceleration depends on the bank");
}

#[test]
fn bad_wheels_name_the_argument() {
    for (spokes, slope, r, field) in [
        (4, 0.1, 0.5, "spokes"),
        (8, f64::NAN, 0.5, "slope"),
        (8, 0.1, 0.0, "gyration"),
        (8, 0.1, -1.0, "gyration"),
    ] {
        let e = rimless_wheel3d(spokes, slope, r).unwrap_err();
        assert!(e.to_string().contains(field), "{field}: {e}");
    }
}

/// A bad wheel description is an error naming the field.
#[test]
fn bad_wheel_descriptions_name_the_field() {
    use _core::description::Description;
    let good = rimless_wheel3d(8, 0.1, 0.6).unwrap();
    let back = Description::from_json(&good.to_json()).unwrap();
    assert_eq!(back, good, "reads back");
    let expect = |d: Description, field: &str| {
        let e = DescribedWalker3D::new(d).unwrap_err().to_string();
        assert!(e.contains(field), "{field}: {e}");
    };
    let mut d = good.clone();
    d.contacts[2].radius = 0.1;
    expect(d, "contacts[2].radius");
    let mut d = good.clone();
    d.swap[0].shift = f64::NAN;
    expect(d, "swap[0].shift");
    // a planar wheel of one body is not (yet) a walker
    let mut d = good.clone();
    d.space = 2;
    d.bodies[0].inertia = None;
    d.bodies[0].gyration = 0.6;
    let e = _core::models::described::DescribedWalker::new(d)
        .unwrap_err()
        .to_string();
    assert!(e.contains("bodies"), "{e}");
}
