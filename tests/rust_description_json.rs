//! Walker descriptions as data: JSON (and TOML, the walker files' format)
//! round trips, and errors that name the field at fault.

use _core::description::Description;
use _core::hybrid::{self, HybridModel, StrideOptions};
use _core::models::described::{self, DescribedWalker};
use _core::models::planar::PlanarParams;

mod common;

fn presets() -> Vec<(&'static str, PlanarParams)> {
    let mut v: Vec<(&'static str, PlanarParams)> = common::straight_walkers()
        .into_iter()
        .map(|(n, p, _)| (n, p))
        .collect();
    v.push(("mcgeer_kneed", PlanarParams::mcgeer_kneed(0.0)));
    v.push(("mcgeer_kneed offset", PlanarParams::mcgeer_kneed(0.05)));
    v
}

#[test]
fn json_round_trips_every_builder_exactly() {
    for (name, p) in presets() {
        let d = described::planar(&p).unwrap();
        let text = d.to_json();
        let back = Description::from_json(&text).unwrap();
        assert_eq!(back, d, "{name}");
        assert_eq!(back.to_json(), text, "{name}: the text is stable");
    }
}

/// Numbers whose shortest decimal form a parser that is not correctly
/// rounded reads one unit in the last place off (0.9999999999999999,
/// 1.7071067811865475: `1 - cos(3 pi / 4)`, a spoke's tip) come back to the
/// last bit.
#[test]
fn json_round_trips_every_bit_of_awkward_numbers() {
    let awkward = [
        0.9999999999999999,
        1.7071067811865475,
        0.1 + 0.2,
        1.0000000000000002,
        5e-324,
        std::f64::consts::FRAC_1_SQRT_2 + f64::EPSILON / 2.0,
        1.0 - (3.0 * std::f64::consts::PI / 4.0).cos(),
    ];
    for a in awkward {
        let mut d = described::planar(&PlanarParams::mcgeer_kneed(0.04)).unwrap();
        d.slope = a * 0.01;
        // (the stance contact's centre stays the root's origin)
        for p in d.points.iter_mut().filter(|p| p.local != [0.0; 3]) {
            p.local[2] = a;
            p.local[0] = -a;
        }
        let back = Description::from_json(&d.to_json()).unwrap();
        for (x, y) in back.points.iter().zip(&d.points) {
            assert_eq!(
                x.local[2].to_bits(),
                y.local[2].to_bits(),
                "{a:e} read back as {:e}",
                x.local[2]
            );
        }
        assert_eq!(back, d, "{a:e}");
    }
}

#[test]
fn toml_reads_the_same_description() {
    // a walker file is the JSON layout written as TOML
    for (name, p) in presets() {
        let d = described::planar(&p).unwrap();
        let value: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
        let toml_text = toml::to_string(&value).unwrap();
        let parsed: serde_json::Value = toml::from_str(&toml_text).unwrap();
        let back = Description::from_json(&parsed.to_string()).unwrap();
        assert_eq!(back, d, "{name}");
    }
}

#[test]
fn a_read_walker_strides_like_the_built_one() {
    let (_, p, z) = common::straight_walkers().remove(0);
    let d = described::planar(&p).unwrap();
    let built = DescribedWalker::new(d.clone()).unwrap();
    let read = DescribedWalker::new(Description::from_json(&d.to_json()).unwrap()).unwrap();
    let mut x = vec![0.0; built.state_dim()];
    built.lift(&z, &mut x);
    let o = StrideOptions::default();
    let a = hybrid::stride(&built, &x, &o).unwrap();
    let b = hybrid::stride(&read, &x, &o).unwrap();
    assert_eq!(a.state, b.state);
    assert_eq!(a.period, b.period);
}

/// The JSON of the compass walker with `edit` applied to its value.
fn edited(edit: impl FnOnce(&mut serde_json::Value)) -> String {
    let d = described::planar(&PlanarParams::compass_goswami(0.05)).unwrap();
    let mut v: serde_json::Value = serde_json::from_str(&d.to_json()).unwrap();
    edit(&mut v);
    v.to_string()
}

fn error_of(text: &str) -> String {
    Description::from_json(text).unwrap_err().to_string()
}

#[test]
fn errors_name_the_field() {
    let cases: Vec<(String, &str)> = vec![
        (
            edited(|v| {
                v["bodies"][1].as_object_mut().unwrap().remove("mass");
            }),
            "bodies[1]: missing field `mass`",
        ),
        (
            edited(|v| v["bodies"][1]["masss"] = 1.0.into()),
            "bodies[1].masss: unknown field `masss`",
        ),
        (
            edited(|v| v["bodies"][1]["mass"] = "heavy".into()),
            "bodies[1].mass: invalid type",
        ),
        (
            edited(|v| v["bodies"][1]["parent"] = "nobody".into()),
            "bodies[1].parent: no body named \"nobody\"",
        ),
        (
            edited(|v| v["bodies"][1]["mass"] = (-1.0).into()),
            "bodies[1].mass: must be non-negative",
        ),
        (
            edited(|v| v["modes"][0]["guards"][0]["kind"]["type"] = "contact_hieght".into()),
            "modes[0].guards[0].kind.type: unknown variant `contact_hieght`",
        ),
        (
            edited(|v| v["modes"][0]["guards"][0]["direction"] = "down".into()),
            "modes[0].guards[0].direction: unknown variant `down`",
        ),
        (
            edited(|v| v["points"][0]["name"] = "a.b".into()),
            "points[0].name: \"a.b\" must not contain",
        ),
        (
            edited(|v| v["slope"] = 2.0.into()),
            "slope: must be an angle",
        ),
        ("3".to_string(), "description: invalid type"),
        ("{".to_string(), "description: EOF"),
    ];
    for (text, want) in cases {
        let got = error_of(&text);
        assert!(got.starts_with(want), "{got:?} should start with {want:?}");
    }
}

#[test]
fn defaults_fill_what_a_file_leaves_out() {
    // gravity, leg length, spring, damper, gyration, radius, swap signs
    let text = edited(|v| {
        for k in ["gravity", "leg_length"] {
            v.as_object_mut().unwrap().remove(k);
        }
        let joint = v["bodies"][1]["joint"].as_object_mut().unwrap();
        joint.remove("stiffness");
        joint.remove("damping");
        for s in v["swap"].as_array_mut().unwrap() {
            s.as_object_mut().unwrap().remove("sign");
        }
    });
    let d = Description::from_json(&text).unwrap();
    assert_eq!(d.gravity, 1.0);
    assert_eq!(d.leg_length, 1.0);
    assert_eq!(d.bodies[1].joint.as_ref().unwrap().stiffness, 0.0);
    assert!(d.swap.iter().all(|s| s.sign == 1.0));
}
