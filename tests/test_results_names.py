"""Results name and compare what they hold: trajectory columns in each
model's state layout, ``==`` on models and results, characteristics
consistent with their flags, units of every field."""

import dataclasses
import json
import math

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import design
from passivewalk.io import _units_for, describe


def _models():
    return [
        pw.Simplest(0.009),
        pw.RimlessWheel(0.1),
        pw.Walker2D.compass_goswami(),
        pw.Walker2D.mcgeer_kneed(),
        pw.Walker2D.garcia_tuned(release_swing_knee=True),
        pw.Walker3D.mcgeer(),
    ]


@pytest.mark.parametrize("model", _models(), ids=lambda m: getattr(m, "source", "") or repr(m))
def test_trajectory_columns_follow_the_state_layout(model):
    pytest.importorskip("pandas")
    has_reference = getattr(model, "reference_gait", None) is not None
    x0 = model.guess("reference") if has_reference else model.guess()
    traj = model.simulate(x0, steps=1, dt=0.05)
    names = model.internal_names
    assert len(names) == model.internal_dim == traj.states.shape[1]
    assert len(set(names)) == len(names)
    df = traj.to_dataframe()
    assert list(df.columns) == ["time", "mode", *names]
    # every section state entry is the internal entry of the same name
    first = model.internal_state(x0)
    for j, n in enumerate(model.state_names):
        assert n in names
        assert df[n].iloc[0] == first[names.index(n)] == x0[j], n
    # the angles are internal entries, one per degree of freedom, and no rates
    ang = model.angle_names()
    assert set(ang) <= set(names)
    assert not any(a.endswith(("_dot", "_rate")) or a.startswith("rate") for a in ang)
    assert (
        len(ang)
        == {
            "Simplest": 2,
            "RimlessWheel": 1,
            "Walker2D": 3 if getattr(model, "kneed", False) else 2,
            "Walker3D": 4,
        }[type(model).__name__]
    )
    assert not any(" rate" in c for c in df.columns)
    units = _units_for("Trajectory", model)["states"]
    assert ", ".join(names) in units


def test_models_compare_by_kind_and_parameters():
    assert pw.Simplest(0.009) == pw.Simplest(0.009)
    assert hash(pw.Simplest(0.009)) == hash(pw.Simplest(0.009))
    assert pw.Simplest(0.009) != pw.Simplest(0.0091)
    assert pw.Simplest(0.009) != pw.RimlessWheel(0.009)
    assert pw.Walker2D.mcgeer_kneed() == pw.Walker2D.mcgeer_kneed()
    assert pw.Walker2D.mcgeer_kneed() != pw.Walker2D.mcgeer_kneed().replace(slope=0.04)
    assert pw.Walker3D.mcgeer() == pw.Walker3D.mcgeer()
    assert len({pw.Simplest(0.009), pw.Simplest(0.009)}) == 1


@pytest.mark.parametrize("suffix", [".json", ".npz"])
def test_results_compare_exactly_after_a_round_trip(tmp_path, suffix):
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    back = pw.load(g.save(tmp_path / f"g{suffix}"))
    assert g == back and not (g != back)
    assert back.model == m
    # an array entry one ulp off is a different result
    state = g.state.copy()
    state[0] = np.nextafter(state[0], 1.0)
    assert g != dataclasses.replace(g, state=state)
    assert g != dataclasses.replace(g, period=np.nextafter(g.period, 10.0))
    # fields declared compare=False stay out of it
    assert g == dataclasses.replace(g, tolerances={"rtol": 1.0}, model=pw.Simplest(0.01))
    # NaN equals NaN: a diagram whose walker fell
    d = pw.bifurcation_diagram(pw.Simplest(0.016), "slope", [0.016, 0.0196, 0.03], 30, 4)
    assert np.isnan(d.points).any()
    assert d == pw.load(d.save(tmp_path / f"d{suffix}"))
    t = m.simulate(g.state, steps=1)
    assert t == pw.load(t.save(tmp_path / f"t{suffix}"))
    assert t != m.simulate(g.state, steps=2)
    assert g != t


#: Garcia's kneed walker's gait at slope 0.036 (tests/test_kneed.py)
GARCIA_036 = (0.153383231, -0.347383231, -1.0725167686, -0.7058003661)


def test_characteristics_work_only_without_flags():
    w = pw.Walker2D.garcia_physical()
    g = pw.find_gait(w, np.array(GARCIA_036))
    c = design.characteristics(w, g)
    # the thesis's walker at 0.036 works (Table 2.1); that holding the new
    # swing knee would unlock it is a note, not a flag beside works = True
    assert c["works"] and c["flags"] == ()
    assert any("swing knee" in n and "would unlock it" in n for n in c["notes"])
    # McGeer's nominal walker: its stance knee buckles slightly, a flag
    m = pw.Walker2D.mcgeer_kneed()
    c = design.characteristics(m, pw.find_gait(m, "reference"))
    assert c["flags"] and not c["works"]
    assert all("swing knee" in n for n in c["notes"])


def test_units_name_torques_impulses_and_jacobians():
    si = pw.Walker2D.garcia_physical()
    nd = pw.Walker2D.mcgeer_kneed()
    assert _units_for("Gait", si)["min_knee_torque"].startswith("N m")
    assert _units_for("Gait", nd)["min_knee_torque"].startswith("M g l")
    assert "J" not in _units_for("Gait", si)["min_knee_torque"]
    assert _units_for("HeelstrikeReport", si)["impulse"].startswith("N s")
    assert _units_for("HeelstrikeReport", si)["stance_knee_impulse"].startswith("N m s")
    for kind, field in (("Gait", "jacobian"), ("Gait", "section_jacobian"), ("Step", "jacobian")):
        assert (
            "/ d state" in _units_for(kind, si)["jacobian"]
            or "section" in _units_for(kind, si)[field]
        )
        assert "s" in _units_for(kind, si)[field]
    # every numeric field of a gait and a step has a unit
    g = pw.find_gait(si, np.array(GARCIA_036))
    doc = describe(g)
    for f in dataclasses.fields(g):
        v = getattr(g, f.name)
        if (
            f.compare
            and isinstance(v, (float, np.ndarray, tuple))
            and f.name
            not in (
                "step_periods",
                "flags",
            )
        ):
            assert f.name in doc["units"], f.name
    step = si.stride(g.state, jacobian=True)
    sdoc = describe(step)
    for name in ("state", "before_impact", "period", "jacobian", "period_gradient"):
        assert name in sdoc["units"], name
    assert math.isfinite(step.period)


def test_gait_scaling_repr_says_exponents():
    s = pw.gait_scaling(pw.Simplest(0.009), "long", np.geomspace(0.002, 0.008, 4))
    assert "exponents" in repr(s)


def test_field_units_name_real_fields():
    from passivewalk.io import FIELD_UNITS, _result_types

    types = _result_types()
    for kind, units in FIELD_UNITS.items():
        names = {f.name for f in dataclasses.fields(types[kind])}
        assert set(units) <= names, (kind, set(units) - names)
    study = {"values", "periods", "states", "eigenvalues", "z1", "z2", "stability_ratio"}
    assert study <= set(FIELD_UNITS["ParameterStudy"])


def test_straight_walkers_are_saved_with_a_leg_and_no_knee_fields(tmp_path):
    w = pw.Walker2D.compass_goswami()
    text = w.to_toml()
    assert "[params.leg]" in text and "thigh" not in text and "knee" not in text
    path = tmp_path / "compass.toml"
    path.write_text(text)
    assert pw.load_model(path) == w
    kneed = pw.Walker2D.mcgeer_kneed()
    assert "[params.thigh]" in kneed.to_toml() and "[params.shank]" in kneed.to_toml()
    # a leg and a thigh at once is refused, naming the field
    bad = text.replace("[params.leg]", "[params.thigh]\nmass = 1.0\n[params.leg]")
    path.write_text(bad)
    with pytest.raises(ValueError, match="leg"):
        pw.load_model(path)


def test_gait_json_on_the_command_line_is_self_describing(capsys):
    from passivewalk import cli

    assert cli.main(["gait", "--model", "compass", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    saved = describe(pw.find_gait(pw.Walker2D.compass_goswami()))
    for key in ("format", "format_version", "passivewalk_version"):
        assert doc[key] == saved[key]
    assert doc["model"] == saved["model"]  # kind, parameters, units, state names
    assert doc["units"] == saved["units"]
    (g,) = doc["gaits"].values()
    assert g["tolerances"] == {"rtol": 1e-12, "atol": 1e-12, "tol": 1e-11}
