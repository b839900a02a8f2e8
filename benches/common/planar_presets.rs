//! The planar presets timed side by side as `Walker2D` and as the
//! `DescribedWalker` of their description (`described::planar`), each with
//! its reference gait in both walkers' section states. Shared by
//! `benches/stride.rs` and `examples/stride_count.rs` (by `#[path]`).
#![allow(dead_code)]

use _core::models::described::{DescribedWalker, planar};
use _core::models::planar::{PlanarParams, Segment};
use _core::models::presets::planar_preset;
use _core::models::walker2d::Walker2D;

/// A preset: its name, Walker2D and DescribedWalker, and the gait as
/// each one's section state.
pub struct Preset {
    pub name: &'static str,
    pub planar: Walker2D,
    pub described: DescribedWalker,
    pub planar_gait: Vec<f64>,
    pub described_gait: Vec<f64>,
}

/// Garcia's physical walker (`Walker2D.garcia_physical()`).
pub fn garcia_physical() -> PlanarParams {
    PlanarParams::garcia_physical()
}

/// The gait guess of the preset file `name` (Walker2D's section state).
fn file_gait(name: &str) -> Vec<f64> {
    planar_preset(name)
        .ok()
        .and_then(|p| p.gait)
        .unwrap_or_else(|| unreachable!("the preset {name} has a gait"))
}

/// A straight-legged walker with round feet, a foot offset, a hip spring
/// and damper (`tests/common`'s).
pub fn round_feet() -> PlanarParams {
    PlanarParams {
        slope: 0.03,
        gravity: 9.81,
        hip_mass: 2.0,
        thigh: Segment {
            mass: 1.0,
            gyration: 0.25,
            length: 1.0,
            com: 0.6,
            com_offset: 0.01,
        },
        shank: None,
        foot_radius: 0.3,
        foot_offset: 0.02,
        hip_stiffness: 0.8,
        hip_damping: 0.05,
        ..PlanarParams::compass_goswami(0.03)
    }
}

/// Walker2D's section state -> the described walker's: straight legs
/// alike; kneed (stance thigh, swing thigh, rates, [swing shank rate]) ->
/// (stance shank, stance thigh, swing thigh, swing shank, rates), the
/// shanks at their stops turning with their thighs (the swing shank's rate
/// its own when released).
pub fn described_state(p: &PlanarParams, x: &[f64]) -> Vec<f64> {
    if p.shank.is_none() {
        return x.to_vec();
    }
    let k = p.knee_stop;
    let swing_shank_rate = if x.len() == 5 { x[4] } else { x[3] };
    vec![
        x[0] + k,
        x[0],
        x[1],
        x[1] + k,
        x[2],
        x[2],
        x[3],
        swing_shank_rate,
    ]
}

fn preset(name: &'static str, p: PlanarParams, gait: Gait) -> Preset {
    let planar_walker = Walker2D::new(p.clone()).unwrap();
    let planar_gait = match gait {
        Gait::File(name) => file_gait(name),
        Gait::Independent(z) => {
            // both feet on the slope, the legs symmetric about the normal
            let mut x = vec![z[0], -z[0] - 2.0 * planar_walker.beta()];
            x.extend_from_slice(&z[1..]);
            x
        }
    };
    Preset {
        name,
        described: DescribedWalker::new(planar(&p).unwrap()).unwrap(),
        described_gait: described_state(&p, &planar_gait),
        planar: planar_walker,
        planar_gait,
    }
}

enum Gait<'a> {
    /// The preset file's gait guess (Walker2D's section state).
    File(&'a str),
    /// Its independent section coordinates (lifted).
    Independent(&'a [f64]),
}

/// The presets: the compass gait, round feet, McGeer's kneed walker (knees
/// held through heelstrike, released, locked), Garcia's physical walker.
pub fn presets() -> Vec<Preset> {
    let deg = std::f64::consts::PI / 180.0;
    vec![
        preset(
            "compass",
            PlanarParams::compass_goswami(3.0 * deg),
            Gait::File("compass_goswami"),
        ),
        preset(
            "round_feet",
            round_feet(),
            Gait::Independent(&[0.286598, -1.163443, -0.852343]),
        ),
        preset(
            "mcgeer_kneed",
            PlanarParams::mcgeer_kneed(0.04),
            Gait::File("mcgeer_kneed"),
        ),
        preset(
            "mcgeer_released",
            PlanarParams {
                release_swing_knee: true,
                ..PlanarParams::mcgeer_kneed(0.04)
            },
            Gait::Independent(&[
                0.306535921175152,
                -0.3654501775849736,
                0.039450789026096646,
                -0.6265354936283932,
            ]),
        ),
        preset(
            "mcgeer_locked",
            PlanarParams {
                lock_knees: true,
                ..PlanarParams::mcgeer_kneed(0.04)
            },
            Gait::Independent(&[
                0.3188368171024227,
                -0.3653174182188103,
                -0.16278541136585098,
            ]),
        ),
        preset(
            "garcia_physical",
            garcia_physical(),
            Gait::File("garcia_physical"),
        ),
    ]
}

/// The preset called `name`.
pub fn preset_named(name: &str) -> Option<Preset> {
    presets().into_iter().find(|p| p.name == name)
}
