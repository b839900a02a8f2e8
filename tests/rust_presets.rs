//! The preset files (`python/passivewalk/presets/*.toml`, the files the
//! Python presets read) as the Rust crate reads them: every file reads, its
//! gait guess is a gait of its walker (a fixed point of the stride map),
//! the Rust presets are the files' walkers, and a bad model file is an
//! error naming the field.
use _core::hybrid::{StrideOptions, stride};
use _core::models::described3d::{DescribedWalker3D, walker3d};
use _core::models::planar::PlanarParams;
use _core::models::presets::{
    PRESET_FILES, planar_from_toml, planar_preset, preset_file, walker3d_from_toml, walker3d_preset,
};
use _core::models::walker2d::Walker2D;
use _core::models::walker3d::{Walker3DParams, mcgeer_gait};

/// The largest change of a section state over one stride.
fn residual(before: &[f64], after: &[f64]) -> f64 {
    before
        .iter()
        .zip(after)
        .map(|(a, b)| (a - b).abs())
        .fold(0.0, f64::max)
}

#[test]
fn every_preset_file_reads_and_its_gait_is_a_fixed_point() {
    // the published gaits are fixed points to about their printed digits
    // (compass: 5; Hsu Chen's 4-digit gait is 0.02 from the one its walker
    // has, tests/test_planar.py), ours (9 to 12 digits) to theirs
    let tolerance = |name: &str| match name {
        "compass_goswami" => 2e-4,
        "hsu_chen_kneed" => 0.03,
        _ => 1e-7,
    };
    let mut gaits = 0;
    for (name, text) in PRESET_FILES {
        let kind_3d = text.contains("kind = \"Walker3D\"");
        let (gait, after) = if kind_3d {
            let p = walker3d_from_toml(text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!p.source.is_empty(), "{name}: a source");
            let Some(gait) = p.gait else { continue };
            let w = DescribedWalker3D::new(walker3d(&p.params).unwrap()).unwrap();
            let out = stride(&w, &gait, &StrideOptions::default()).unwrap();
            (gait, out.state)
        } else {
            let p = planar_from_toml(text).unwrap_or_else(|e| panic!("{name}: {e}"));
            assert!(!p.source.is_empty(), "{name}: a source");
            let Some(gait) = p.gait else { continue };
            let w = Walker2D::new(p.params).unwrap();
            let out = stride(&w, &gait, &StrideOptions::default()).unwrap();
            (gait, out.state)
        };
        let r = residual(&gait, &after);
        assert!(r < tolerance(name), "{name}: the gait moves by {r:e}");
        gaits += 1;
    }
    assert_eq!(gaits, 5, "the presets with gaits");
}

#[test]
fn the_rust_presets_are_the_files_walkers() {
    let deg = std::f64::consts::PI / 180.0;
    let compass = planar_preset("compass_goswami").unwrap().params;
    assert_eq!(PlanarParams::compass_goswami(3.0 * deg), compass);
    assert_eq!(PlanarParams::compass_goswami(0.02).slope, 0.02);
    assert_eq!(
        PlanarParams::mcgeer_kneed(0.04),
        planar_preset("mcgeer_kneed").unwrap().params
    );
    let garcia = PlanarParams::garcia_physical();
    assert_eq!(garcia, planar_preset("garcia_physical").unwrap().params);
    // the file's shank, foot offset and stop are the caption's lowest-point
    // reading: the stop k = eps + asin(l_t sin eps / l_s), the foot centre
    // r sin(k - eps) ahead, the shank shortened by r (1 - cos(k - eps))
    let (lt, ls, r, eps): (f64, f64, f64, f64) = (0.35, 0.46, 0.2, 0.097);
    let k = eps + (lt * eps.sin() / ls).asin();
    assert!((garcia.knee_stop - k).abs() < 1e-15);
    assert!((garcia.foot_offset - r * (k - eps).sin()).abs() < 1e-15);
    let shank = garcia.shank.unwrap();
    assert!((shank.length - (ls - r * (k - eps).cos() + r)).abs() < 1e-15);
    let m3 = walker3d_preset("mcgeer_3d").unwrap();
    assert_eq!(Walker3DParams::mcgeer(), m3.params);
    assert_eq!(mcgeer_gait().to_vec(), m3.gait.unwrap());
}

const GOOD: &str = r#"
kind = "Walker2D"
[params]
slope = 0.01
[params.leg]
mass = 1.0
gyration = 0.1
length = 1.0
com = 0.5
"#;

#[test]
fn a_model_file_with_defaults_reads() {
    let p = planar_from_toml(GOOD).unwrap();
    assert_eq!(p.params.gravity, 1.0);
    assert_eq!(p.params.hip_mass, 0.0);
    assert!(p.params.shank.is_none());
    assert!(p.gait.is_none());
}

#[test]
fn a_bad_model_file_is_an_error_naming_the_field() {
    let err = |text: &str| planar_from_toml(text).unwrap_err().to_string();
    let e = err(&GOOD.replace("slope = 0.01", "slope = 0.01\nhip_mas = 1.0"));
    assert!(e.contains("hip_mas"), "{e}");
    let e = err(&GOOD.replace("slope = 0.01", ""));
    assert!(e.contains("slope"), "{e}");
    let e = err(&GOOD.replace("mass = 1.0", "mass = \"heavy\""));
    assert!(e.contains("params.leg.mass"), "{e}");
    let e = err(&GOOD.replace("mass = 1.0", "mass = -1.0"));
    assert!(e.contains("mass"), "{e}");
    let e = err(&GOOD.replace("Walker2D", "Walker3D"));
    assert!(e.contains("kind"), "{e}");
    let e = err(&GOOD.replace(
        "[params.leg]",
        "[params.thigh]\nmass = 1.0\ngyration = 0.0\nlength = 0.5\ncom = 0.1\n[params.leg]",
    ));
    assert!(e.contains("params.leg"), "{e}");
    let e = err("kind = [");
    assert!(e.contains("TOML"), "{e}");
    let e = walker3d_from_toml(
        "kind = \"Walker3D\"\n[params]\nslope = 0.01\n[params.leg]\nmass = 1.0\nlength = 1.0\ncom = 0.4\n",
    )
    .unwrap_err()
    .to_string();
    assert!(e.contains("params.leg.inertia"), "{e}");
    let e = preset_file("compass").unwrap_err().to_string();
    assert!(e.contains("name") && e.contains("compass_goswami"), "{e}");
}
