//! The described walkers' strides of the planar presets (benches/common)
//! against reference values written by the walker before its speed work
//! (`tests/data/described_strides.txt`): plain strides and strides with the
//! Jacobian must give the same state, period, stride Jacobian and period
//! gradient to 1e-13. `PASSIVEWALK_BLESS=1 cargo test --test
//! rust_described_reference` rewrites the file (only for a deliberate change).
mod common;
#[path = "../benches/common/planar_presets.rs"]
mod planar_presets;

use _core::hybrid::{Status, StrideOptions, stride};

const FILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/described_strides.txt"
);

/// One line per (preset, quantity): `name quantity v1 v2 ...`.
fn lines() -> Vec<(String, Vec<f64>)> {
    let mut out = Vec::new();
    for p in planar_presets::presets() {
        for jacobian in [false, true] {
            let o = StrideOptions {
                jacobian,
                ..Default::default()
            };
            let r = stride(&p.described, &p.described_gait, &o).unwrap();
            assert_eq!(r.status, Status::Ok, "{}", p.name);
            let tag =
                |q: &str| format!("{} {} {q}", p.name, if jacobian { "jac" } else { "plain" });
            out.push((tag("state"), r.state.clone()));
            out.push((tag("period"), vec![r.period]));
            let times: Vec<f64> = r.events.iter().map(|e| e.time).collect();
            out.push((tag("events"), times));
            if jacobian {
                out.push((tag("jacobian"), r.jacobian.clone().unwrap()));
                out.push((tag("period_gradient"), r.period_gradient.clone().unwrap()));
            }
        }
    }
    out
}

#[test]
fn described_strides_match_the_reference() {
    let now = lines();
    if std::env::var_os("PASSIVEWALK_BLESS").is_some() {
        common::write_reference(FILE, &now);
        return;
    }
    let text = std::fs::read_to_string(FILE).unwrap();
    let reference: Vec<&str> = text.lines().collect();
    assert_eq!(reference.len(), now.len());
    let mut worst = 0.0f64;
    for (line, (tag, v)) in reference.iter().zip(&now) {
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words[..3].join(" "), *tag);
        let r: Vec<f64> = words[3..].iter().map(|w| w.parse().unwrap()).collect();
        assert_eq!(r.len(), v.len(), "{tag}");
        for (a, b) in r.iter().zip(v) {
            let d = (a - b).abs() / a.abs().max(1.0);
            worst = worst.max(d);
            assert!(d <= 1e-13, "{tag}: {a:e} vs {b:e} (difference {d:e})");
        }
    }
    println!("worst scaled difference from the reference: {worst:.3e}");
}

/// The variational right-hand side from the closed form's partials
/// (`rhs_tangent`) against the dual-number Jacobian times the seed, in every
/// mode of every preset, at states off the section.
#[test]
fn the_closed_form_tangent_equals_the_dual_jacobian() {
    use _core::hybrid::{HybridModel, tangent_from_jacobian};
    for p in planar_presets::presets() {
        let d = &p.described;
        let n = d.dim();
        let mut worst = 0.0f64;
        for mode in 0..d.modes() {
            for (k, x) in [
                p.described_gait.clone(),
                (0..n).map(|i| 0.3 * (i as f64 * 1.7).sin()).collect(),
                (0..n)
                    .map(|i| -0.4 * (i as f64 * 0.9 + 0.3).cos())
                    .collect(),
            ]
            .iter()
            .enumerate()
            {
                for m in [n, 4] {
                    let psi: Vec<f64> = (0..n * m)
                        .map(|i| 0.1 * (i as f64 * (1.3 + k as f64)).sin() - 0.05)
                        .collect();
                    let (mut dx1, mut dp1) = (vec![0.0; n], vec![0.0; n * m]);
                    let (mut dx2, mut dp2) = (vec![0.0; n], vec![0.0; n * m]);
                    d.rhs_tangent(mode, x, &psi, m, &mut dx1, &mut dp1);
                    tangent_from_jacobian(d, mode, x, &psi, m, &mut dx2, &mut dp2);
                    for (a, b) in dx1.iter().zip(&dx2).chain(dp1.iter().zip(&dp2)) {
                        let e = (a - b).abs() / a.abs().max(1.0);
                        worst = worst.max(e);
                        assert!(e < 1e-12, "{}, mode {mode}: {a} vs {b}", p.name);
                    }
                }
            }
        }
        println!("{}: worst {worst:.2e}", p.name);
    }
}
