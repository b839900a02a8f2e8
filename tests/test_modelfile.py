"""Walkers from files: every model and preset round-trips through TOML, and
the rebuilt walker walks the same gait."""

from __future__ import annotations

import math
import sys

import numpy as np
import pytest

import passivewalk as pw

if sys.version_info >= (3, 11):
    import tomllib
else:
    import tomli as tomllib

W = pw.Walker2D
WALKERS = {
    "simplest": lambda: pw.Simplest(0.009),
    "simplest-options": lambda: pw.Simplest(0.004, swings=2, impulse=0.01, hip_stiffness=0.1),
    "rimless": lambda: pw.RimlessWheel(0.1, math.pi / 8),
    "compass_goswami": W.compass_goswami,
    "point_foot": lambda: W.point_foot(0.01),
    "mcgeer_kneed": W.mcgeer_kneed,
    "mcgeer_straight": W.mcgeer_straight,
    "hsu_chen_kneed": W.hsu_chen_kneed,
    "garcia_physical": W.garcia_physical,
    "tuned": lambda: W.tuned(
        0.001, pw.Segment(0.01, 0.0, 1.0, 1.0), hip_mass=1.0, foot_radius=0.3, foot_offset=0.05
    ),
    "tuned-kneed": lambda: W.tuned(
        0.001,
        pw.Segment(0.1, 0.1, 0.5, 0.2),
        pw.Segment(0.05, 0.1, 0.5, 0.2),
        hip_mass=1.0,
        foot_radius=0.2,
        foot_offset=0.03,
    ),
    "springy-locked": lambda: W.mcgeer_kneed().replace(
        hip_stiffness=0.01, hip_damping=0.001, lock_knees=True, knee_stop=0.0
    ),
}


@pytest.mark.parametrize("name", sorted(WALKERS))
def test_every_model_and_preset_round_trips(name, tmp_path):
    m = WALKERS[name]()
    text = m.to_toml()
    doc = tomllib.loads(text)  # standard TOML
    assert doc["kind"] == type(m).__name__
    path = tmp_path / f"{name}.toml"
    path.write_text(text)
    back = pw.load_model(path)
    assert type(back) is type(m) and back.params == m.params
    assert getattr(back, "reference_gait", None) == getattr(m, "reference_gait", None)
    assert back.to_toml() == text
    # the same physics: one stride from the same state is bit for bit the same
    if isinstance(m, pw.Simplest):
        x = pw.Simplest(m.slope).guess("long")
    else:
        x = m.guess("rolling" if name == "rimless" else "long")
    np.testing.assert_array_equal(back.stride(x).state, m.stride(x).state)


def test_units_are_stated_and_checked(tmp_path):
    text = W.compass_goswami().to_toml()
    assert 'units = "SI"' in text and "# kg" in text and "# rad" in text
    assert "[gait]" in text and "guess = [" in text
    assert 'units = "nondimensional"' in W.mcgeer_kneed().to_toml()
    bad = text.replace('units = "SI"', 'units = "nondimensional"')
    with pytest.raises(ValueError, match="units"):
        pw.modelfile.model_from_toml(bad)


def test_a_hand_written_file_walks(tmp_path):
    path = tmp_path / "compass.toml"
    path.write_text(
        """
kind = "Walker2D"
[params]
slope = 0.0523598775598   # 3 degrees
hip_mass = 10.0
gravity = 9.81
[params.thigh]
mass = 5.0
gyration = 0.0
length = 1.0
com = 0.5
[gait]
guess = [0.27103, -0.27103, -1.09238, -0.37737]
"""
    )
    g = pw.find_gait(pw.load_model(path), "reference")
    assert g.period == pytest.approx(0.73435, abs=1e-5)  # Goswami et al.


def test_bad_files_say_what_is_wrong(tmp_path):
    f = tmp_path / "m.toml"
    for text, match in [
        ('kind = "Hexapod"', "kind"),
        ("slope = 0.01", "unknown keys|kind"),
        ('kind = "Simplest"\n[params]\nslope = "steep"', "slope"),
        ('kind = "Simplest"\n[params]\nlegs = 3', "legs|parameters"),
        ("kind = ", "TOML"),
        ('kind = "Walker2D"\n[params]\nslope = 0.01\n[params.thigh]\nmass = 1.0', "thigh"),
    ]:
        f.write_text(text)
        with pytest.raises(ValueError, match=match):
            pw.load_model(f)
    with pytest.raises(ValueError, match="path"):
        pw.load_model(tmp_path / "missing.toml")
