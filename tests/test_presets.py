"""The presets are their files: ``passivewalk/presets/*.toml`` (which the
Rust crate embeds too) hold every preset's numbers; a preset is its file
with its arguments applied, and the presets computed from other published
numbers (a caption's reading, a tuning, a combination of segments, inertia
parameters) reproduce their files."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

import passivewalk as pw
from passivewalk.preset_files import PRESETS, preset_path, read_preset
from passivewalk.walker3d import MCGEER_INERTIA_PARAMETERS


def _build(call: str) -> pw.Model:
    cls, _, method = call.removesuffix("()").partition(".")
    return getattr(getattr(pw, cls), method)()


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_each_preset_is_its_file(name: str) -> None:
    model = _build(PRESETS[name])
    text = preset_path(name).read_text(encoding="utf-8")
    # what to_toml writes for the preset is the file, to the last digit
    assert model.to_toml() == text
    loaded = pw.load_model(preset_path(name))
    assert loaded.params == model.params
    assert loaded.reference_gait == model.reference_gait
    assert loaded.source == model.source


def test_a_presets_arguments_change_its_file() -> None:
    w = pw.Walker2D.compass_goswami(0.02)
    assert w.slope == 0.02
    assert w.params["thigh"] == pw.Segment(**read_preset("compass_goswami")["params"]["leg"])
    assert pw.Walker2D.point_foot(beta=0.05).params["thigh"].mass == 0.05
    k = pw.Walker2D.mcgeer_kneed(foot_offset=0.0, release_swing_knee=True)
    assert k.params["foot_offset"] == 0.0 and k.params["release_swing_knee"]
    # a foot reading moves the foot centre and the stop, and drops the gait
    r = pw.Walker2D.mcgeer_kneed(foot="lowest-point", epsilon_t=0.1)
    assert r.params["knee_stop"] > 0.0 and r.reference_gait is None
    m = pw.Walker3D.mcgeer(hip_spacing=0.1, steering_damping=0.2)
    assert m.params["hip_spacing"] == 0.1 and m.params["steering_damping"] == 0.2
    assert m.reference_gait == pw.walker3d.MCGEER_GAIT


def test_garcia_tuned_is_tune_kneed_of_the_lab_walker() -> None:
    # the file holds tune_kneed's result; tuning does not depend on the slope
    for slope in (0.01, 0.03):
        lab = pw.Walker2D.garcia_physical(slope).replace(
            **{
                "thigh.com": pw.Walker2D.GARCIA_TUNED_THIGH_COM,
                "shank.gyration": pw.Walker2D.GARCIA_TUNED_SHANK_GYRATION,
            }
        )
        tuned = pw.design.tune_kneed(lab)
        preset = pw.Walker2D.garcia_tuned(slope)
        for seg in ("thigh", "shank"):
            a, b = tuned.params[seg], preset.params[seg]
            for f in dataclasses.fields(pw.Segment):
                assert getattr(a, f.name) == pytest.approx(getattr(b, f.name), abs=1e-15)
        assert tuned.params["knee_stop"] == preset.params["knee_stop"]


def test_mcgeer_straight_is_the_kneed_legs_combined() -> None:
    k = pw.Walker2D.mcgeer_kneed()
    leg = pw.combine_segments(k.params["thigh"], k.params["shank"])
    s = pw.Walker2D.mcgeer_straight().params["thigh"]
    for f in dataclasses.fields(pw.Segment):
        assert getattr(leg, f.name) == pytest.approx(getattr(s, f.name), abs=1e-15)


def test_mcgeer_3d_leg_is_the_thesis_inertia_parameters() -> None:
    leg = pw.Walker3D.mcgeer().leg
    printed = pw.Leg3D.from_inertia_parameters(
        leg.mass, leg.length, leg.com, leg.com_forward, leg.com_outward, **MCGEER_INERTIA_PARAMETERS
    )
    np.testing.assert_allclose(printed.inertia_matrix(), leg.inertia_matrix(), atol=1e-15)


def test_garcia_physical_other_readings_start_from_the_file() -> None:
    # the distal reading measures the centres of mass from the other ends
    p = read_preset("garcia_physical")["params"]
    d = pw.Walker2D.garcia_physical(com_from="distal").params
    assert d["thigh"].com == pytest.approx(p["thigh"]["length"] - p["thigh"]["com"])
    assert d["shank"].com == pytest.approx(pw.Walker2D.GARCIA_SHANK_LENGTH - p["shank"]["com"])


def test_an_unknown_preset_is_a_value_error_naming_it() -> None:
    with pytest.raises(ValueError, match="name: no preset 'compass'"):
        preset_path("compass")
