//! Events by owned names and ids: a description's guard and fall names are
//! its own (no shared or interned tables), every event says which mode and
//! guard it came from, and an event's id is its kind's index in the
//! model's `event_names` (one kind across modes).
#[path = "../benches/common/planar_presets.rs"]
mod planar_presets;

use _core::description::GuardOutcome;
use _core::hybrid::{HybridModel, Status, StrideOptions, event_names, stride};
use _core::models::described::{DescribedWalker, planar};
use _core::models::planar::PlanarParams;
use _core::models::presets::planar_preset;

/// McGeer's kneed walker's description with every guard and fall renamed.
fn renamed(suffix: &str) -> DescribedWalker {
    let mut d = planar(&PlanarParams::mcgeer_kneed(0.04)).unwrap();
    for m in &mut d.modes {
        for g in &mut m.guards {
            g.name = format!("{}{suffix}", g.name);
            if let GuardOutcome::Fall { reason } = &mut g.outcome {
                *reason = format!("{reason}{suffix}");
            }
        }
    }
    DescribedWalker::new(d).unwrap()
}

#[test]
fn events_carry_their_modes_guards_and_ids() {
    let gait = planar_preset("mcgeer_kneed").unwrap().gait.unwrap();
    let plain = DescribedWalker::new(planar(&PlanarParams::mcgeer_kneed(0.04)).unwrap()).unwrap();
    // the described walker's section state of Walker2D's gait
    let x0 = planar_presets::described_state(&PlanarParams::mcgeer_kneed(0.04), &gait);
    let r = stride(&plain, &x0, &StrideOptions::default()).unwrap();
    assert_eq!(r.status, Status::Ok);
    let names = event_names(&plain);
    let kinds: Vec<&str> = r.events.iter().map(|e| &*e.kind).collect();
    assert_eq!(kinds, ["kneestrike", "heelstrike"]);
    for e in &r.events {
        // the guard it came from, by mode and index, and its id by name
        assert_eq!(plain.guards(e.mode)[e.guard].kind, e.kind);
        assert_eq!(names[e.id(&names)], e.kind);
    }
    // one kind for the heelstrikes of every mode, each name once
    assert_eq!(names.iter().filter(|n| *n == "heelstrike").count(), 1);
    let modes_with_heelstrike = (0..plain.modes())
        .filter(|&m| plain.guards(m).iter().any(|g| g.kind == "heelstrike"))
        .count();
    assert!(modes_with_heelstrike >= 2, "{modes_with_heelstrike}");

    // renamed guards: the walker reports its own names, the other keeps its
    let a = renamed(" (a)");
    let b = renamed(" (b)");
    let ra = stride(&a, &x0, &StrideOptions::default()).unwrap();
    let rb = stride(&b, &x0, &StrideOptions::default()).unwrap();
    let ka: Vec<&str> = ra.events.iter().map(|e| &*e.kind).collect();
    let kb: Vec<&str> = rb.events.iter().map(|e| &*e.kind).collect();
    assert_eq!(ka, ["kneestrike (a)", "heelstrike (a)"]);
    assert_eq!(kb, ["kneestrike (b)", "heelstrike (b)"]);
    // the same physics, the same ids
    assert_eq!(ra.state, r.state);
    let ids = |w: &DescribedWalker, r: &_core::hybrid::StrideOutcome| -> Vec<usize> {
        let n = event_names(w);
        r.events.iter().map(|e| e.id(&n)).collect()
    };
    assert_eq!(ids(&a, &ra), ids(&plain, &r));
    assert!(event_names(&a).iter().all(|n| n.ends_with(" (a)")));
}

#[test]
fn a_fall_reason_is_the_descriptions_own() {
    let a = renamed(" mine");
    let gait = planar_preset("mcgeer_kneed").unwrap().gait.unwrap();
    let mut x0 = planar_presets::described_state(&PlanarParams::mcgeer_kneed(0.04), &gait);
    // far too slow a start: the walker falls back
    let n = x0.len() / 2;
    for v in &mut x0[n..] {
        *v *= 0.1;
    }
    let r = stride(&a, &x0, &StrideOptions::default()).unwrap();
    match r.status {
        Status::Fell(reason) => assert!(reason.ends_with(" mine"), "{reason}"),
        Status::Ok => panic!("a start this slow should fall"),
    }
}
