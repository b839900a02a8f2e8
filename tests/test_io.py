"""Results that describe themselves: save, load, tabulate.

The core path (save and load) must work without pandas; to_dataframe is
tested where pandas is installed (tests/requirements.txt installs it)."""

from __future__ import annotations

import json
import math
import sys

import numpy as np
import pytest

import passivewalk as pw


def strict_json(path):
    """Parse as standard JSON: NaN, Infinity and -Infinity are refused."""

    def refuse(name):
        raise AssertionError(f"non-standard JSON constant {name}")

    return json.loads(path.read_text(), parse_constant=refuse)


def assert_fixed_point(model, gait, tol=1e-9):
    """The physics survived the round trip: the loaded state is a cycle of
    the rebuilt model's stride map."""
    x = gait.state
    for _ in range(gait.strides):
        x = model.stride(x, 1e-12, 1e-12).state
    assert np.max(np.abs(x - gait.state)) < tol


@pytest.fixture(scope="module")
def long_gait():
    return pw.find_gait(pw.Simplest(0.009), "long")


def test_gait_json_round_trip_is_standard_json_and_rebuilds_the_model(long_gait, tmp_path):
    path = long_gait.save(tmp_path / "gait.json")
    doc = strict_json(path)
    assert doc["type"] == "Gait" and doc["passivewalk_version"] == pw.__version__
    assert doc["model"]["kind"] == "Simplest" and doc["model"]["params"]["slope"] == 0.009
    assert doc["model"]["state_names"] == ["theta", "theta_rate", "phi", "phi_rate"]
    assert doc["model"]["units"]["system"] == "nondimensional"
    assert doc["tolerances"] == {"rtol": 1e-12, "atol": 1e-12, "tol": 1e-11}
    assert "period" in doc["units"] and "state" in doc["fields"]
    # eigenvalues as labelled real and imaginary parts
    ev = doc["data"]["section_eigenvalues"]
    assert ev["real"][0] == pytest.approx(-0.19010, abs=1e-5)
    assert abs(ev["imag"][0]) == pytest.approx(0.55760, abs=1e-5)
    # this simplest-walker gait has no foot clearance: NaN is saved as null
    assert doc["data"]["min_foot_clearance"] is None

    g = pw.load(path)
    assert isinstance(g, pw.Gait) and isinstance(g.model, pw.Simplest)
    assert g.model.params == long_gait.model.params
    np.testing.assert_array_equal(g.state, long_gait.state)
    np.testing.assert_array_equal(g.section_eigenvalues, long_gait.section_eigenvalues)
    np.testing.assert_array_equal(g.jacobian, long_gait.jacobian)
    assert g.period == long_gait.period and g.stable and math.isnan(g.min_foot_clearance)
    assert g.flags == () and g.tolerances == long_gait.tolerances
    assert_fixed_point(g.model, g)


def test_planar_preset_round_trips_with_segments_units_and_reference_gait(tmp_path):
    w = pw.Walker2D.compass_goswami()
    g = pw.find_gait(w, "reference")
    for suffix in ("json", "npz"):
        h = pw.load(g.save(tmp_path / f"compass.{suffix}"))
        assert isinstance(h.model, pw.Walker2D)
        assert h.model.params == w.params and h.model.reference_gait == w.reference_gait
        assert h.heelstrike_impulse == g.heelstrike_impulse and h.flags == g.flags
        np.testing.assert_array_equal(h.section_eigenvalues, g.section_eigenvalues)
        assert_fixed_point(h.model, h)
    doc = strict_json(tmp_path / "compass.json")
    assert doc["model"]["units"]["system"] == "SI" and doc["units"]["period"] == "s"
    assert doc["model"]["params"]["leg"]["mass"] == 5.0  # a straight walker: one leg


def test_branch_with_bifurcation_points_round_trips(long_gait, tmp_path):
    b = pw.continuation(long_gait.model, long_gait, "slope", stop=0.0155)
    assert b.period_doublings
    for suffix in ("json", "npz"):
        c = pw.load(b.save(tmp_path / f"branch.{suffix}"))
        assert isinstance(c, pw.Branch) and c.param == "slope" and len(c) == len(b)
        np.testing.assert_array_equal(c.states, b.states)
        np.testing.assert_array_equal(c.eigenvalues, b.eigenvalues)
        np.testing.assert_array_equal(c.stable, b.stable)
        assert c.period_doublings[0].value == b.period_doublings[0].value
        assert c.period_doublings[0].kind == "period doubling"
        # the loaded branch still works: switch onto the period-2 branch
    limp = c.switch(c.period_doublings[0], stop=0.0158)
    assert limp.strides == 2 and len(limp) > 2
    assert strict_json(tmp_path / "branch.json")["tolerances"]["rtol"] == 1e-12


def test_diagram_with_falls_saves_nan_and_reloads(tmp_path):
    d = pw.bifurcation_diagram(
        pw.Simplest(0.009), "slope", np.linspace(0.0185, 0.0195, 12), transient=100, keep=20
    )
    assert d.fell.any()  # beyond ~0.019 the walker falls: NaN rows
    for suffix in ("json", "npz"):
        e = pw.load(d.save(tmp_path / f"diagram.{suffix}"))
        np.testing.assert_array_equal(e.points, d.points)  # NaN in the same places
        np.testing.assert_array_equal(e.fell_at, d.fell_at)
        assert e.reasons == d.reasons and e.tolerances == {"rtol": 1e-10, "atol": 1e-10}
    strict_json(tmp_path / "diagram.json")
    with np.load(tmp_path / "diagram.npz") as f:
        assert f["points"].shape == d.points.shape  # a real array another tool can read


def test_basin_carries_the_meaning_of_its_codes(long_gait, tmp_path):
    b = pw.basin(long_gait.model, long_gait, (0, 1), ((0.17, 0.23), (-0.22, -0.18)), 12, 30)
    doc_path = b.save(tmp_path / "basin.npz")
    doc = pw.io.read_description(doc_path)
    assert doc["codes"]["codes"] == {"0": "undecided", "1": "converged", "2": "fell"}
    c = pw.load(doc_path)
    np.testing.assert_array_equal(c.codes, b.codes)
    assert c.axes == b.axes and c.fraction("converged") == b.fraction("converged")
    assert isinstance(c.gait, pw.Gait) and isinstance(c.model, pw.Simplest)
    assert_fixed_point(c.model, c.gait)


def test_section_trajectory_and_small_results_round_trip(long_gait, tmp_path):
    m = pw.Simplest(0.0189)
    sec = pw.poincare_section(m, pw.find_gait(pw.Simplest(0.0185), "long").state, 3000)
    s2 = pw.load(sec.save(tmp_path / "sec.npz"))
    np.testing.assert_array_equal(s2.points, sec.points)
    # results compose: box counting takes the section itself
    assert (
        pw.box_counting_dimension(s2).dimension == pw.box_counting_dimension(sec.points).dimension
    )

    traj = long_gait.model.simulate(long_gait.state, steps=2, dt=0.05)
    t2 = pw.load(traj.save(tmp_path / "traj.npz"))
    np.testing.assert_array_equal(t2.states, traj.states)
    assert t2.event_kinds == traj.event_kinds and isinstance(t2.model, pw.Simplest)

    step = long_gait.model.stride(long_gait.state, jacobian=True)
    s3 = pw.load(step.save(tmp_path / "step.json"))
    np.testing.assert_array_equal(s3.jacobian, step.jacobian)
    assert s3.events == step.events

    batch = long_gait.model.strides(np.tile(long_gait.state, (3, 1)))
    b3 = pw.load(batch.save(tmp_path / "strides.json"))
    assert b3.status == batch.status
    assert strict_json(tmp_path / "strides.json")["codes"]["codes"]["1"] == "fell"

    ly = pw.lyapunov_exponent(pw.Simplest(0.012), pw.find_gait(pw.Simplest(0.012)).state, 50)
    np.testing.assert_array_equal(pw.load(ly.save(tmp_path / "ly.json")).exponents, ly.exponents)


def test_rimless_wheel_and_scaling_round_trip(tmp_path):
    wheel = pw.RimlessWheel(0.1, math.pi / 8)
    g = pw.find_gait(wheel, "rolling")
    h = pw.load(g.save(tmp_path / "wheel.json"))
    assert h.model.params == wheel.params
    assert h.section_eigenvalues[0].real == pytest.approx(wheel.map_slope(), abs=1e-10)
    sc = pw.gait_scaling(pw.Simplest(0.001), "long", slopes=np.geomspace(1e-5, 1e-4, 3))
    sc2 = pw.load(sc.save(tmp_path / "scaling.json"))
    assert sc2.exponent("step_length") == sc.exponent("step_length")
    assert len(sc2.gaits) == 3 and isinstance(sc2.fits["power"], pw.PowerLaw)


def test_save_and_load_work_without_pandas(long_gait, tmp_path, monkeypatch):
    monkeypatch.setitem(sys.modules, "pandas", None)  # import pandas now fails
    g = pw.load(long_gait.save(tmp_path / "g.json"))
    assert g.period == long_gait.period
    with pytest.raises(ImportError, match="pandas"):
        long_gait.to_dataframe()


def test_bad_paths_name_the_argument(long_gait, tmp_path):
    with pytest.raises(ValueError, match="path"):
        long_gait.save(tmp_path / "gait.txt")
    with pytest.raises(ValueError, match="path"):
        long_gait.save(tmp_path / "no-such-dir" / "gait.json")
    with pytest.raises(ValueError, match="path"):
        pw.load(tmp_path / "missing.json")
    (tmp_path / "other.json").write_text('{"a": 1}')
    with pytest.raises(ValueError, match="path"):
        pw.load(tmp_path / "other.json")


def test_reprs_are_short_and_count_only_real_points(tmp_path):
    m = pw.Simplest(0.0195)  # past the last gaits: the walker falls
    sec = pw.poincare_section(m, pw.find_gait(pw.Simplest(0.0185), "long").state, 2000)
    assert sec.fell
    finite = int(np.all(np.isfinite(sec.points), axis=1).sum())
    assert finite < 2000 and f"points={finite}" in repr(sec) and "nan" not in repr(sec)
    assert len(repr(sec)) < 200
    assert "<table>" in sec._repr_html_()


def test_to_dataframe():
    pd = pytest.importorskip("pandas")  # an optional extra; save/load do not need it
    w = pw.Simplest(0.009)
    g = pw.find_gait(w, "long")
    df = g.to_dataframe()
    assert list(df["theta"]) == [g.state[0]] and bool(df["stable"][0])
    b = pw.basin(w, g, (0, 1), ((0.17, 0.23), (-0.22, -0.18)), 6, 20)
    bdf = b.to_dataframe()
    assert len(bdf) == 36 and set(bdf["outcome"]) <= {"converged", "fell", "undecided"}
    assert (bdf["outcome"] == "converged").mean() == b.fraction("converged")
    br = pw.continuation(w, g, "slope", stop=0.01)
    assert isinstance(br.to_dataframe(), pd.DataFrame) and len(br.to_dataframe()) == len(br)


def test_no_repr_dumps_an_array(long_gait):
    w = long_gait.model
    results = [
        long_gait,
        w.stride(long_gait.state, jacobian=True),
        w.strides(np.tile(long_gait.state, (500, 1))),
        w.simulate(long_gait.state, steps=3, dt=0.01),
        pw.continuation(w, long_gait, "slope", stop=0.012),
        pw.bifurcation_diagram(w, "slope", np.linspace(0.01, 0.012, 50), 20, 50),
        pw.basin(w, long_gait, (0, 1), ((0.17, 0.23), (-0.22, -0.18)), 30, 10),
        pw.stabilize(w, pw.find_gait(w, "short"), control="impulse"),
        pw.gait_scaling(w, "long", np.geomspace(1e-5, 1e-4, 3)),
    ]
    results.append(results[-2].simulate(pw.find_gait(w, "short").state, 30))
    for r in results:
        text = repr(r)
        assert len(text) < 400 and "array(" not in text and "..." not in text, text
        assert "<table>" in r._repr_html_()
