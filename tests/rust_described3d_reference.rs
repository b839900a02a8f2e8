//! McGeer's 3-D walker run from its description (`DescribedWalker3D`, on
//! the banked form and by the recursive passes) against reference values
//! recorded from the hand-written `Walker3D` it replaced (its own model of
//! the same walker, since deleted; `tests/data/walker3d_reference.txt`):
//! for four parameter sets (McGeer's; hip spacing 0 with the centre of mass
//! outward and a hip mass; a hip spring and damper with steering damping;
//! the legs crossed), at generic states and one on the heelstrike surface,
//! the vector field, energies, guards and their gradients and acceptance,
//! the heelstrike's new state and its report (impulse, takeoff speed,
//! kinetic energies), the key points, the angular momenta (whole walker
//! about a point, swing leg about the hip axle); the vector field's and
//! the heelstrike's Jacobians; the lift and its Jacobian; strides from
//! McGeer's gait, plain and with the stride Jacobian and period gradient
//! (the crossed legs fall from it: a stride that ends in a fall too);
//! the total mass. Each line: `set quantity v1 v2 ...`.
//!
//! `PASSIVEWALK_BLESS=1 cargo test --test rust_described3d_reference`
//! rewrites the file from the described walker on the banked form (only for
//! a deliberate change: the file was written by the hand-written walker).

mod common;

use _core::hybrid::{HybridModel, Status, StrideOptions, stride};
use _core::models::described3d::{DescribedWalker3D, walker3d};
use _core::models::walker3d::{Walker3DParams, mcgeer_gait};
use _core::multibody::C3;

const FILE: &str = concat!(
    env!("CARGO_MANIFEST_DIR"),
    "/tests/data/walker3d_reference.txt"
);

const SWING: usize = 0;
const HEELSTRIKE: usize = 0;

/// The point the whole walker's angular momentum is taken about.
const ABOUT: C3 = [0.1, -0.2, 0.05];

/// The parameter sets (as tests/rust_described3d.rs).
fn params() -> Vec<(&'static str, Walker3DParams)> {
    let names = ["mcgeer", "flat", "sprung", "crossed"];
    names.into_iter().zip(common::walker3d_variants()).collect()
}

/// What the reference holds beyond the hybrid system, per model.
trait Extras {
    /// (impulse, takeoff speed, kinetic energy before, after) of the heelstrike.
    fn report(&self, x: &[f64]) -> Vec<f64>;
    /// Hip centre, stance disk centre, swing disk centre, stance contact,
    /// swing contact (15 numbers).
    fn points(&self, x: &[f64]) -> Vec<f64>;
    /// The whole walker's angular momentum about `ABOUT`, the swing leg's
    /// about the hip axle.
    fn momenta(&self, x: &[f64]) -> Vec<f64>;
    fn mass(&self) -> f64;
}

impl Extras for DescribedWalker3D {
    fn report(&self, x: &[f64]) -> Vec<f64> {
        let r = self.impact_report(x, "heelstrike").unwrap();
        let mut v = r.impulse.to_vec();
        v.extend([r.takeoff_speed, r.kinetic_before, r.kinetic_after]);
        v
    }
    fn points(&self, x: &[f64]) -> Vec<f64> {
        let p = |n: &str| self.point(x, n).unwrap();
        let c = |n: &str| self.contact_point(x, n).unwrap();
        [
            p("hip"),
            p("stance_foot_centre"),
            p("swing_foot_centre"),
            c("stance_foot"),
            c("swing_foot"),
        ]
        .iter()
        .flatten()
        .copied()
        .collect()
    }
    fn momenta(&self, x: &[f64]) -> Vec<f64> {
        let h = self.angular_momentum(x, ABOUT);
        let hip = self.point(x, "hip").unwrap();
        let sw = self.angular_momentum_of(x, hip, &["swing_leg"]).unwrap();
        let a = self.joint_axis(x, "swing_leg").unwrap();
        vec![h[0], h[1], h[2], sw[0] * a[0] + sw[1] * a[1] + sw[2] * a[2]]
    }
    fn mass(&self) -> f64 {
        self.total_mass()
    }
}

/// `x` with the swing pitch moved onto the heelstrike surface.
fn on_heelstrike(m: &dyn HybridModel, mut x: [f64; 10]) -> [f64; 10] {
    for _ in 0..50 {
        let g = m.guard(SWING, HEELSTRIKE, &x);
        let mut grad = [0.0; 10];
        m.guard_gradient(SWING, HEELSTRIKE, &x, &mut grad);
        x[3] -= g / grad[3];
    }
    x
}

/// Internal states: generic ones, the gait entered, and the first on the
/// heelstrike surface.
fn states(m: &dyn HybridModel) -> Vec<[f64; 10]> {
    let mut g = [0.0; 10];
    g[..8].copy_from_slice(&mcgeer_gait());
    let first = [0.05, 0.04, -0.2, 0.22, 0.1, -0.2, -0.9, -0.5, 0.1, -0.02];
    vec![
        first,
        [-0.3, -0.07, 0.25, -0.1, 0.3, 0.1, -0.4, 0.6, -0.5, 0.3],
        [0.0, 0.0, 0.1, -0.1, 0.0, 0.0, -0.5, 0.5, 0.0, 0.0],
        g,
        on_heelstrike(m, first),
    ]
}

/// Every recorded quantity of one model: (tag, values).
fn lines<M: HybridModel + Extras>(set: &str, m: &M) -> Vec<(String, Vec<f64>)> {
    let mut out = Vec::new();
    let mut push = |q: String, v: Vec<f64>| out.push((format!("{set} {q}"), v));
    let xs = states(m);
    for (k, x) in xs.iter().enumerate() {
        let mut dx = vec![0.0; 10];
        m.rhs(SWING, x, &mut dx);
        push(format!("x{k}.rhs"), dx);
        push(
            format!("x{k}.energy"),
            vec![m.energy(SWING, x), m.kinetic_energy(SWING, x)],
        );
        let mut guards = Vec::new();
        let mut gradients = Vec::new();
        let mut accepts = Vec::new();
        for id in 0..m.guards(SWING).len() {
            guards.push(m.guard(SWING, id, x));
            let mut g = [0.0; 10];
            m.guard_gradient(SWING, id, x, &mut g);
            gradients.extend(g);
            accepts.push(if m.guard_accepts(SWING, id, x) {
                1.0
            } else {
                0.0
            });
        }
        push(format!("x{k}.guards"), guards);
        push(format!("x{k}.guard_gradients"), gradients);
        push(format!("x{k}.guard_accepts"), accepts);
        let mut after = vec![0.0; 10];
        m.reset(SWING, HEELSTRIKE, x, &mut after);
        push(format!("x{k}.heelstrike"), after);
        push(format!("x{k}.report"), m.report(x));
        push(format!("x{k}.points"), m.points(x));
        push(format!("x{k}.momenta"), m.momenta(x));
    }
    // the Jacobians at the gait and on the heelstrike surface
    for k in [3, 4] {
        let mut j = vec![0.0; 100];
        m.rhs_jacobian(SWING, &xs[k], &mut j);
        push(format!("x{k}.rhs_jacobian"), j.clone());
        m.reset_jacobian(SWING, HEELSTRIKE, &xs[k], &mut j);
        push(format!("x{k}.heelstrike_jacobian"), j);
    }
    let mut z0 = [0.0; 7];
    m.project(&mcgeer_gait(), &mut z0);
    for (k, z) in [z0, [0.1, -0.03, 0.25, 0.05, 0.02, -0.4, -0.2]]
        .iter()
        .enumerate()
    {
        let mut x = vec![0.0; 8];
        m.lift(z, &mut x);
        push(format!("z{k}.lift"), x);
        let mut j = vec![0.0; 56];
        m.lift_jacobian(z, &mut j);
        push(format!("z{k}.lift_jacobian"), j);
    }
    let mut lifted = [0.0; 8];
    m.lift(&z0, &mut lifted);
    for (k, x0) in [mcgeer_gait(), lifted].iter().enumerate() {
        for jacobian in [false, true] {
            let o = StrideOptions {
                jacobian,
                ..Default::default()
            };
            let r = stride(m, x0, &o).unwrap();
            if set == "mcgeer" {
                assert_eq!(r.status, Status::Ok, "{set}: stride from start {k}");
            }
            let tag = |q: &str| format!("s{k}.{}.{q}", if jacobian { "jac" } else { "plain" });
            push(tag("status"), vec![f64::from(r.status.code())]);
            push(tag("state"), r.state.clone());
            push(tag("period"), vec![r.period]);
            push(tag("events"), r.events.iter().map(|e| e.time).collect());
            if let Some(j) = &r.jacobian {
                push(tag("jacobian"), j.clone());
            }
            if let (true, Some(g)) = (r.status == Status::Ok, &r.period_gradient) {
                push(tag("period_gradient"), g.clone());
            }
        }
    }
    push("mass".into(), vec![m.mass()]);
    out
}

/// The tolerance (on |a - b| / max(1, |a|)) of a quantity for a path.
fn tolerance(tag: &str, recursive: bool) -> f64 {
    let stride_derivative = tag.ends_with("jac.jacobian") || tag.ends_with("period_gradient");
    match (recursive, stride_derivative) {
        (false, false) => 1e-13,
        (false, true) => 1e-12,
        (true, false) => 1e-12,
        (true, true) => 1e-10,
    }
}

fn write(now: &[(String, Vec<f64>)]) {
    common::write_reference(FILE, now);
}

/// `now` against the file; the worst scaled difference.
fn compare(what: &str, now: &[(String, Vec<f64>)], recursive: bool) -> f64 {
    let text = std::fs::read_to_string(FILE).unwrap();
    let reference: Vec<&str> = text.lines().collect();
    assert_eq!(reference.len(), now.len(), "{what}: lines");
    let mut worst = 0.0f64;
    for (line, (tag, v)) in reference.iter().zip(now) {
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words[..2].join(" "), *tag, "{what}");
        let r: Vec<f64> = words[2..].iter().map(|w| w.parse().unwrap()).collect();
        assert_eq!(r.len(), v.len(), "{what}: {tag}");
        let tol = tolerance(tag, recursive);
        for (a, b) in r.iter().zip(v) {
            let d = (a - b).abs() / a.abs().max(1.0);
            worst = worst.max(d);
            assert!(d <= tol, "{what}: {tag}: {a:e} vs {b:e} (difference {d:e})");
        }
    }
    println!("{what}: worst scaled difference from the reference {worst:.3e}");
    worst
}

fn all_lines<M: HybridModel + Extras>(
    make: impl Fn(&Walker3DParams) -> M,
) -> Vec<(String, Vec<f64>)> {
    params()
        .iter()
        .flat_map(|(set, p)| lines(set, &make(p)))
        .collect()
}

#[test]
fn the_described_walker_matches_the_reference() {
    let banked = all_lines(|p| {
        let m = DescribedWalker3D::new(walker3d(p).unwrap()).unwrap();
        assert!(m.has_banked_form());
        m
    });
    if std::env::var_os("PASSIVEWALK_BLESS").is_some() {
        write(&banked);
        return;
    }
    compare("described (banked form)", &banked, false);
    let recursive = all_lines(|p| {
        let m = DescribedWalker3D::recursive(walker3d(p).unwrap()).unwrap();
        assert!(!m.has_banked_form());
        m
    });
    compare("described (recursive passes)", &recursive, true);
}
