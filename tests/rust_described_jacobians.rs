//! The exact stride Jacobian and period gradient of walkers built from a
//! description equal central differences of their own strides, at states
//! near their gaits and at the degenerate points where dual numbers can
//! lose derivatives on exact-value branches: point feet, no hip mass, no
//! gyration, slope 0, no foot offset, symmetric states on the guard.
//! (The same property that tests/test_exact_jacobians.py checks on every
//! preset from Python.)
mod common;
use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::described::{DescribedWalker, straight_legged};
use _core::models::planar::{PlanarParams, Segment};

const H: f64 = 1e-5;

fn options(jacobian: bool) -> StrideOptions {
    StrideOptions {
        jacobian,
        rtol: 1e-12,
        atol: 1e-12,
        ..Default::default()
    }
}

/// Compare the exact stride Jacobian and period gradient at section state
/// `x` with central differences; returns the worst scaled difference.
fn check_at(name: &str, d: &DescribedWalker, x: &[f64]) -> f64 {
    let n = d.state_dim();
    let exact = stride(d, x, &options(true)).unwrap();
    assert_eq!(exact.status, Status::Ok, "{name}: {:?}", exact.status);
    let jac = exact.jacobian.unwrap();
    let grad = exact.period_gradient.unwrap();
    let mut fd = vec![0.0; n * n];
    let mut fd_t = vec![0.0; n];
    for j in 0..n {
        let (mut xp, mut xm) = (x.to_vec(), x.to_vec());
        xp[j] += H;
        xm[j] -= H;
        let p = stride(d, &xp, &options(false)).unwrap();
        let m = stride(d, &xm, &options(false)).unwrap();
        assert!(p.status == Status::Ok && m.status == Status::Ok, "{name}");
        for i in 0..n {
            fd[i * n + j] = (p.state[i] - m.state[i]) / (2.0 * H);
        }
        fd_t[j] = (p.period - m.period) / (2.0 * H);
    }
    let scale = fd.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let scale_t = fd_t.iter().fold(1.0f64, |a, v| a.max(v.abs()));
    let mut worst = 0.0f64;
    for k in 0..n * n {
        let e = (jac[k] - fd[k]).abs() / scale;
        assert!(
            e < 1e-6,
            "{name}: J[{}, {}] = {} vs {}",
            k / n,
            k % n,
            jac[k],
            fd[k]
        );
        worst = worst.max(e);
    }
    for j in 0..n {
        let e = (grad[j] - fd_t[j]).abs() / scale_t;
        assert!(e < 1e-6, "{name}: dT/dx[{j}] = {} vs {}", grad[j], fd_t[j]);
        worst = worst.max(e);
    }
    worst
}

fn leg(gyration: f64, com_offset: f64) -> Segment {
    Segment {
        mass: 1.0,
        gyration,
        length: 1.0,
        com: 0.5,
        com_offset,
    }
}

#[test]
fn described_stride_jacobians_equal_differences_at_degenerate_points() {
    // (name, walker, section coordinates near its gait)
    let base = common::straight_walkers();
    let (goswami, goswami_z) = (base[0].1.clone(), base[0].2);
    let (round, round_z) = (base[1].1.clone(), base[1].2);
    let (massless_hip, massless_z) = (base[2].1.clone(), base[2].2);
    let cases: Vec<(&str, PlanarParams, [f64; 3])> = vec![
        ("point feet, no gyration", goswami.clone(), goswami_z),
        (
            "point feet at slope 0",
            PlanarParams {
                slope: 0.0,
                ..goswami
            },
            goswami_z,
        ),
        ("round feet, offset, spring, damper", round.clone(), round_z),
        (
            "round feet, no offset",
            PlanarParams {
                foot_offset: 0.0,
                thigh: leg(0.25, 0.0),
                ..round.clone()
            },
            round_z,
        ),
        (
            "round feet at slope 0",
            PlanarParams {
                slope: 0.0,
                ..round
            },
            round_z,
        ),
        ("no hip mass", massless_hip.clone(), massless_z),
        (
            "no hip mass, point feet",
            PlanarParams {
                foot_radius: 0.0,
                ..massless_hip
            },
            massless_z,
        ),
    ];
    let mut worst = 0.0f64;
    for (name, p, z) in cases {
        let d = DescribedWalker::new(straight_legged(&p).unwrap()).unwrap();
        // on the guard: both feet down; symmetric (q_swing = -q_stance) when
        // the leg has no offsets
        let mut x = vec![0.0; d.state_dim()];
        d.lift(&z, &mut x);
        worst = worst.max(check_at(name, &d, &x));
        // near it
        for (k, dz) in [[1e-3, -2e-3, 1.5e-3], [-2e-3, 1e-3, -1e-3]]
            .iter()
            .enumerate()
        {
            let zn = [z[0] + dz[0], z[1] + dz[1], z[2] + dz[2]];
            d.lift(&zn, &mut x);
            worst = worst.max(check_at(&format!("{name}, near {k}"), &d, &x));
        }
    }
    println!("worst scaled difference {worst:.3e}");
}
