//! The presets, read from their files: `python/passivewalk/presets/*.toml`,
//! the model files the Python package ships and its presets read
//! (`Walker2D.compass_goswami()`, `Walker3D.mcgeer()`, ...). The files are
//! embedded at compile time, so a preset's numbers are written once, for
//! both languages.
//!
//! [`planar_from_toml`] and [`walker3d_from_toml`] read `Walker2D` and
//! `Walker3D` model files (what `model.to_toml()` writes): the parameters,
//! the source and the gait guess. Defaults are the Python constructors',
//! except a 3-D leg's: its mass, length, centre of mass and inertia (or
//! radii of gyration) must be given. A bad file is an error naming the field.

use serde::Deserialize;

use crate::error::CoreError;
use crate::models::planar::{PlanarParams, Segment};
use crate::models::walker3d::{Leg3D, Walker3DParams};

/// The preset files by name (the Python presets' names).
pub const PRESET_FILES: [(&str, &str); 8] = [
    (
        "compass_goswami",
        include_str!("../../python/passivewalk/presets/compass_goswami.toml"),
    ),
    (
        "point_foot",
        include_str!("../../python/passivewalk/presets/point_foot.toml"),
    ),
    (
        "mcgeer_kneed",
        include_str!("../../python/passivewalk/presets/mcgeer_kneed.toml"),
    ),
    (
        "mcgeer_straight",
        include_str!("../../python/passivewalk/presets/mcgeer_straight.toml"),
    ),
    (
        "hsu_chen_kneed",
        include_str!("../../python/passivewalk/presets/hsu_chen_kneed.toml"),
    ),
    (
        "garcia_physical",
        include_str!("../../python/passivewalk/presets/garcia_physical.toml"),
    ),
    (
        "garcia_tuned",
        include_str!("../../python/passivewalk/presets/garcia_tuned.toml"),
    ),
    (
        "mcgeer_3d",
        include_str!("../../python/passivewalk/presets/mcgeer_3d.toml"),
    ),
];

/// A walker read from a model file: its parameters, where they come from,
/// and its gait guess (a section state), if the file has one.
#[derive(Clone, Debug, PartialEq)]
pub struct Preset<P> {
    pub params: P,
    pub source: String,
    pub gait: Option<Vec<f64>>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelFile<P> {
    kind: String,
    #[allow(dead_code)]
    units: Option<String>,
    #[serde(default)]
    source: String,
    params: P,
    gait: Option<GaitTable>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct GaitTable {
    guess: Vec<f64>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct SegmentTable {
    mass: f64,
    gyration: f64,
    length: f64,
    com: f64,
    #[serde(default)]
    com_offset: f64,
}

impl From<SegmentTable> for Segment {
    fn from(s: SegmentTable) -> Self {
        Segment {
            mass: s.mass,
            gyration: s.gyration,
            length: s.length,
            com: s.com,
            com_offset: s.com_offset,
        }
    }
}

fn one() -> f64 {
    1.0
}

/// `Walker2D`'s parameters with its defaults.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct PlanarTable {
    slope: f64,
    #[serde(default)]
    hip_mass: f64,
    #[serde(default)]
    foot_radius: f64,
    #[serde(default)]
    foot_offset: f64,
    #[serde(default)]
    knee_stop: f64,
    #[serde(default = "one")]
    gravity: f64,
    #[serde(default)]
    hip_stiffness: f64,
    #[serde(default)]
    hip_damping: f64,
    #[serde(default)]
    lock_knees: bool,
    #[serde(default)]
    release_swing_knee: bool,
    leg: Option<SegmentTable>,
    thigh: Option<SegmentTable>,
    shank: Option<SegmentTable>,
}

/// `Walker3D`'s leg: the inertia matrix, or principal radii of gyration.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct LegTable {
    mass: f64,
    length: f64,
    com: f64,
    #[serde(default)]
    com_forward: f64,
    #[serde(default)]
    com_outward: f64,
    radii: Option<[f64; 3]>,
    inertia: Option<[[f64; 3]; 3]>,
}

/// `Walker3D`'s parameters with its defaults.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct Walker3DTable {
    slope: f64,
    leg: LegTable,
    #[serde(default)]
    hip_mass: f64,
    #[serde(default)]
    hip_spacing: f64,
    #[serde(default)]
    foot_radius: f64,
    #[serde(default)]
    hip_stiffness: f64,
    #[serde(default)]
    hip_damping: f64,
    #[serde(default)]
    steering_damping: f64,
    #[serde(default = "one")]
    gravity: f64,
}

/// Read a model file of kind `kind`, naming the field at fault.
fn read<P: for<'de> Deserialize<'de>>(text: &str, kind: &str) -> Result<ModelFile<P>, CoreError> {
    let de = toml::de::Deserializer::parse(text)
        .map_err(|e| CoreError::invalid("model file", format!("not valid TOML ({e})")))?;
    let file: ModelFile<P> = serde_path_to_error::deserialize(de).map_err(|e| {
        let path = e.path().to_string();
        let name = if path == "." {
            "model file".to_string()
        } else {
            path
        };
        CoreError::invalid(name, e.into_inner().message().to_string())
    })?;
    if file.kind != kind {
        return Err(CoreError::invalid(
            "kind",
            format!("expected {kind:?}, the file holds {:?}", file.kind),
        ));
    }
    Ok(file)
}

/// A `Walker2D` model file: its parameters (checked), source and gait guess.
pub fn planar_from_toml(text: &str) -> Result<Preset<PlanarParams>, CoreError> {
    let file: ModelFile<PlanarTable> = read(text, "Walker2D")?;
    let p = file.params;
    let (thigh, shank) = match (p.leg, p.thigh, p.shank) {
        (Some(leg), None, None) => (leg.into(), None),
        (None, Some(thigh), shank) => (thigh.into(), shank.map(Segment::from)),
        (Some(_), _, _) => {
            return Err(CoreError::invalid(
                "params.leg",
                "a straight walker has a leg, not a thigh or shank too",
            ));
        }
        (None, None, _) => {
            return Err(CoreError::invalid(
                "params.thigh",
                "needs [params.leg] (straight legs) or [params.thigh] and [params.shank]",
            ));
        }
    };
    let params = PlanarParams {
        slope: p.slope,
        gravity: p.gravity,
        hip_mass: p.hip_mass,
        thigh,
        shank,
        foot_radius: p.foot_radius,
        foot_offset: p.foot_offset,
        knee_stop: p.knee_stop,
        hip_stiffness: p.hip_stiffness,
        hip_damping: p.hip_damping,
        lock_knees: p.lock_knees,
        release_swing_knee: p.release_swing_knee,
    };
    params.validate()?;
    Ok(Preset {
        params,
        source: file.source,
        gait: file.gait.map(|g| g.guess),
    })
}

/// A `Walker3D` model file: its parameters (checked), source and gait guess.
/// The leg gives its inertia about its centre of mass (right leg's frame),
/// or its principal radii of gyration (fore-aft, pitch, twist).
pub fn walker3d_from_toml(text: &str) -> Result<Preset<Walker3DParams>, CoreError> {
    let file: ModelFile<Walker3DTable> = read(text, "Walker3D")?;
    let p = file.params;
    let leg = &p.leg;
    let inertia = match (leg.inertia, leg.radii) {
        (Some(i), _) => i,
        (None, Some(r)) => {
            let m = leg.mass;
            [
                [m * r[0] * r[0], 0.0, 0.0],
                [0.0, m * r[1] * r[1], 0.0],
                [0.0, 0.0, m * r[2] * r[2]],
            ]
        }
        (None, None) => {
            return Err(CoreError::invalid(
                "params.leg.inertia",
                "the leg needs its inertia (or radii of gyration)",
            ));
        }
    };
    let params = Walker3DParams {
        slope: p.slope,
        gravity: p.gravity,
        leg: Leg3D {
            mass: leg.mass,
            length: leg.length,
            com: leg.com,
            com_forward: leg.com_forward,
            com_outward: leg.com_outward,
            inertia,
        },
        hip_mass: p.hip_mass,
        hip_spacing: p.hip_spacing,
        foot_radius: p.foot_radius,
        hip_stiffness: p.hip_stiffness,
        hip_damping: p.hip_damping,
        steering_damping: p.steering_damping,
    };
    params.validate()?;
    Ok(Preset {
        params,
        source: file.source,
        gait: file.gait.map(|g| g.guess),
    })
}

/// The text of the preset file `name`.
pub fn preset_file(name: &str) -> Result<&'static str, CoreError> {
    PRESET_FILES
        .iter()
        .find(|(n, _)| *n == name)
        .map(|(_, text)| *text)
        .ok_or_else(|| {
            let names: Vec<&str> = PRESET_FILES.iter().map(|(n, _)| *n).collect();
            CoreError::invalid("name", format!("no preset {name:?}; presets: {names:?}"))
        })
}

/// The planar preset `name` (`"compass_goswami"`, `"mcgeer_kneed"`, ...).
pub fn planar_preset(name: &str) -> Result<Preset<PlanarParams>, CoreError> {
    planar_from_toml(preset_file(name)?)
}

/// The 3-D preset `name` (`"mcgeer_3d"`).
pub fn walker3d_preset(name: &str) -> Result<Preset<Walker3DParams>, CoreError> {
    walker3d_from_toml(preset_file(name)?)
}

/// An embedded preset, known to read (the tests read every file): for the
/// presets' constructors.
pub(crate) fn embedded<P>(name: &str, read: fn(&str) -> Result<Preset<P>, CoreError>) -> Preset<P> {
    preset_file(name)
        .and_then(read)
        .unwrap_or_else(|e| unreachable!("the preset file {name}.toml does not read: {e}"))
}
