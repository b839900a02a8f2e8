//! `Walker2D` (the described planar walker in Walker2D's coordinates)
//! against the hand-written planar walker it replaced, through reference
//! values that walker wrote before its deletion
//! (`tests/data/planar_strides.txt`; until then `every part` of the two
//! hybrid systems agreed, the vector fields bit for bit): strides plain
//! and with their Jacobians, heelstrike reports, momenta and knee torques
//! on every planar preset and a sprung, bent-stop walker; and the lift
//! against the legs' symmetric placement across the stance angle.
mod common;
#[path = "../benches/common/planar_presets.rs"]
mod planar_presets;

use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::planar::PlanarParams;
use _core::models::walker2d::{FREE, LOCKED, LOCKED_PRE, Walker2D};
use common::check;

/// Every preset and its gait (PlanarWalker's section state), and sprung
/// walkers with a bent stop (their gaits are the presets' nearby states).
fn walkers() -> Vec<(String, PlanarParams, Vec<f64>)> {
    let mut out: Vec<(String, PlanarParams, Vec<f64>)> = planar_presets::presets()
        .into_iter()
        .map(|p| (p.name.to_string(), p.planar.p.clone(), p.planar_gait))
        .collect();
    let kneed = out
        .iter()
        .find(|w| w.0 == "mcgeer_kneed")
        .unwrap()
        .2
        .clone();
    let released = out
        .iter()
        .find(|w| w.0 == "mcgeer_released")
        .unwrap()
        .2
        .clone();
    let sprung = PlanarParams {
        knee_stop: 0.08,
        hip_stiffness: 0.3,
        hip_damping: 0.05,
        ..PlanarParams::mcgeer_kneed(-0.02)
    };
    out.push(("sprung, bent stop".into(), sprung.clone(), kneed));
    out.push((
        "sprung, bent stop, released".into(),
        PlanarParams {
            release_swing_knee: true,
            ..sprung
        },
        released,
    ));
    out
}

/// The modes a walker runs in.
fn modes(p: &PlanarParams) -> Vec<usize> {
    if p.shank.is_some() && !p.lock_knees {
        vec![LOCKED_PRE, FREE, LOCKED]
    } else {
        vec![LOCKED]
    }
}

/// The lift's Newton search on the swing foot's height has a trivial root
/// besides the step: the swing leg turned onto the stance leg (both feet on
/// one spot). Near mid-stance the two roots close in on each other and the
/// search from the mirror image used to land on the trivial one or fail
/// (NaN); it must find the step, the legs symmetric about the normal, as
/// the symmetric closed form (q_sw = -q_st - 2 beta) has it, right down to
/// the stance leg at beta from mid-stance (the roots 2e-3 apart).
#[test]
fn the_lift_finds_the_step_not_the_legs_together() {
    for (name, p, gait) in walkers() {
        let new = Walker2D::new(p).unwrap();
        let (ns, k) = (new.state_dim(), new.section_dim());
        let mut z = vec![0.0; k];
        new.project(&gait, &mut z);
        let beta = new.beta();
        let mut worst = 0.0f64;
        for i in 0..60 {
            // the stance leg's hip-to-foot line from 0.6 rad ahead of the
            // normal to 0.6 behind, through the degenerate mid-stance
            let line = 0.6 - 1.2 * i as f64 / 59.0;
            z[0] = line - beta;
            // the legs symmetric about the normal: q_sw = -q_st - 2 beta
            let a = [z[0], -z[0] - 2.0 * beta];
            let mut b = vec![0.0; ns];
            new.lift(&z, &mut b);
            if line.abs() < 1e-3 {
                continue; // the two roots one (legs together at mid-stance)
            }
            assert!(b[1].is_finite(), "{name}: lift at {line}: {b:?}");
            // the exact lift Jacobian (implicit function theorem at the
            // root the search found) against central differences, down to
            // the roots' closing in near mid-stance
            let mut jac = vec![0.0; ns * k];
            new.lift_jacobian(&z, &mut jac);
            for c in 0..k {
                let h = 1e-7;
                let (mut zp, mut zm) = (z.clone(), z.clone());
                zp[c] += h;
                zm[c] -= h;
                let (mut xp, mut xm) = (vec![0.0; ns], vec![0.0; ns]);
                new.lift(&zp, &mut xp);
                new.lift(&zm, &mut xm);
                for i in 0..ns {
                    let fd = (xp[i] - xm[i]) / (2.0 * h);
                    assert!(
                        (fd - jac[i * k + c]).abs() < 1e-6,
                        "{name}: lift jacobian [{i},{c}] at line {line}: {} vs fd {fd}",
                        jac[i * k + c]
                    );
                }
            }
            worst = worst.max((a[1] - b[1]).abs());
            assert!(
                (a[1] - b[1]).abs() < 1e-12,
                "{name}: lift at line {line}: {} vs the symmetric {}",
                b[1],
                a[1]
            );
        }
        println!("{name}: lift worst {worst:.2e}");
    }
}

const REFERENCE: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/data/planar_strides.txt");

/// Reference lines of a walker (`tag v0 v1 ...`): per walker, the stride
/// plain and with its Jacobian (state, period, event times, Jacobian,
/// period gradient) and at the state just before heelstrike the points,
/// the heelstrike report, the angular momenta about the swing contact, the
/// shanks' momenta, and in each mode the knee torques at the entered gait.
macro_rules! reference_lines {
    ($make:expr) => {{
        let mut out: Vec<(String, Vec<f64>)> = Vec::new();
        for (name, p, gait) in walkers() {
            let w = $make(p.clone());
            let name = name.replace(' ', "_").replace(',', "");
            for jacobian in [false, true] {
                let o = StrideOptions {
                    jacobian,
                    ..Default::default()
                };
                let r = stride(&w, &gait, &o).unwrap();
                let tag =
                    |q: &str| format!("{name} {} {q}", if jacobian { "jac" } else { "plain" });
                out.push((tag("status"), vec![r.status.code() as f64]));
                out.push((tag("state"), r.state.clone()));
                out.push((tag("period"), vec![r.period]));
                out.push((tag("events"), r.events.iter().map(|e| e.time).collect()));
                if r.status != Status::Ok {
                    continue;
                }
                if jacobian {
                    out.push((tag("jacobian"), r.jacobian.clone().unwrap()));
                    out.push((tag("period_gradient"), r.period_gradient.clone().unwrap()));
                } else {
                    let mut x = vec![0.0; w.dim()];
                    w.enter(&r.before_impact, &mut x);
                    let (h, c1, c2) = w.points(&x);
                    out.push((tag("points"), vec![h.0, h.1, c1.0, c1.1, c2.0, c2.1]));
                    let i = w.heelstrike_report(&x);
                    out.push((
                        tag("heelstrike"),
                        vec![
                            i.impulse[0],
                            i.impulse[1],
                            i.stance_knee_impulse,
                            i.swing_knee_impulse,
                            i.takeoff_speed,
                            i.kinetic_before,
                            i.kinetic_after,
                        ],
                    ));
                    let m = w.angular_momenta(&x, w.swing_contact(&x));
                    out.push((tag("momenta"), vec![m.0, m.1, m.2]));
                    let s = w.shank_momenta(&x);
                    out.push((tag("shank_momenta"), vec![s.0, s.1]));
                    let mut x0 = vec![0.0; w.dim()];
                    w.enter(&gait, &mut x0);
                    for mode in modes(&p) {
                        let k = w.knee_torques(mode, &x0);
                        out.push((tag(&format!("knee_torques_{mode}")), vec![k.0, k.1]));
                    }
                }
            }
        }
        out
    }};
}

/// The reference was written by the hand-written planar walker before its
/// deletion (`PASSIVEWALK_BLESS=1` rewrites it from Walker2D: only for a
/// deliberate change).
#[test]
fn walker2d_matches_the_planar_walker_reference() {
    if std::env::var_os("PASSIVEWALK_BLESS").is_some() {
        common::write_reference(REFERENCE, &reference_lines!(|p| Walker2D::new(p).unwrap()));
        return;
    }
    let now = reference_lines!(|p| Walker2D::new(p).unwrap());
    let text = std::fs::read_to_string(REFERENCE).unwrap();
    let reference: Vec<&str> = text.lines().collect();
    assert_eq!(reference.len(), now.len());
    for (line, (tag, v)) in reference.iter().zip(&now) {
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words[..3].join(" "), *tag);
        let r: Vec<f64> = words[3..].iter().map(|w| w.parse().unwrap()).collect();
        let tol = if tag.ends_with("jacobian") || tag.ends_with("gradient") {
            1e-12
        } else {
            1e-13
        };
        check(tag, &r, v, tol * 10.0);
    }
}
