"""Stability studies: one-parameter eigenvalue studies along gait families,
the gradient search on the largest eigenvalue modulus, the sampled search."""

from __future__ import annotations

import matplotlib
import numpy as np
import pytest

import passivewalk as pw

matplotlib.use("Agg")

# the simplest walker's long gait: first period doubling (tests/test_continuation.py)
PD1 = 0.0150884379


@pytest.fixture(scope="module")
def mcgeer() -> pw.Walker3D:
    return pw.Walker3D.mcgeer()


@pytest.fixture(scope="module")
def mcgeer_gait(mcgeer) -> pw.Gait:
    return pw.find_gait(mcgeer, "reference")


# ----- parameter studies -------------------------------------------------------


def test_study_in_slope_loses_stability_at_the_period_doubling():
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    values = np.linspace(0.009, 0.0165, 61)
    s = pw.parameter_study(m, g, "slope", values)
    assert s.end_reason == "reached every value" and np.all(np.isfinite(s.z1))
    # z1 crosses 1 where the continuation locates the period doubling
    i = int(np.nonzero(s.z1 > 1.0)[0][0])
    assert s.stable[:i].all() and not s.stable[i:].any()
    a, b = s.values[i - 1], s.values[i]
    assert a < PD1 < b
    # the definitions
    mods = np.sort(np.abs(s.eigenvalues), axis=1)[:, ::-1]
    np.testing.assert_array_equal(s.z1, mods[:, 0])
    np.testing.assert_array_equal(s.z2, mods[:, 1])
    np.testing.assert_allclose(s.stability_ratio, s.z1 / s.z2, rtol=1e-15)
    # the rows are find_gait's gaits
    for k in (0, 30, 60):
        ref = pw.find_gait(pw.Simplest(float(values[k])), "long")
        np.testing.assert_allclose(s.states[k], ref.state, atol=1e-9)
        np.testing.assert_allclose(s.eigenvalues[k], ref.section_eigenvalues, atol=1e-7)
        assert s.periods[k] == pytest.approx(ref.period, abs=1e-9)


def test_study_by_continuation_agrees_with_find_gait_and_the_values_form(mcgeer, mcgeer_gait):
    s = pw.parameter_study(mcgeer, mcgeer_gait, "hip_stiffness", 0.2, max_points=60)
    assert s.end_reason == "reached stop" and s.values[-1] == pytest.approx(0.2, abs=1e-12)
    assert s.eigenvalues.shape == (len(s), 7)
    # the hip spring improves stability somewhat: z1 falls from 4.36, stays above 1
    assert s.z1[0] == pytest.approx(mcgeer_gait.max_abs_eigenvalue, rel=1e-9)
    assert np.all(np.diff(s.z1) < 0) and s.z1[-1] > 1.0
    ref = pw.find_gait(mcgeer.replace(hip_stiffness=0.2), mcgeer_gait.state)
    np.testing.assert_allclose(s.eigenvalues[-1], ref.section_eigenvalues, atol=1e-7)
    np.testing.assert_allclose(s.states[-1], ref.state, atol=1e-9)
    grid = pw.parameter_study(mcgeer, mcgeer_gait, "hip_stiffness", [0.0, 0.1, 0.2])
    np.testing.assert_allclose(grid.z1[[0, 2]], s.z1[[0, -1]], rtol=1e-8)


def test_a_fold_in_hip_damping_has_an_eigenvalue_one(mcgeer, mcgeer_gait):
    s = pw.parameter_study(mcgeer, mcgeer_gait, "hip_damping", 0.05, step=0.002, max_points=60)
    assert len(s.folds) == 1
    f = s.folds[0]
    assert 0.0 < f.value < 0.05
    assert np.min(np.abs(f.eigenvalues - 1.0)) < 1e-6
    # the family turns back at the fold: no point lies beyond it
    assert s.values.max() <= f.value + 1e-9


def test_study_saves_loads_tabulates_and_plots(mcgeer, mcgeer_gait, tmp_path):
    s = pw.parameter_study(mcgeer, mcgeer_gait, "leg.com", [0.38, 0.37, 0.39])
    assert "leg.com" in repr(s) and len(repr(s)) < 300
    for name in ("s.json", "s.npz"):
        s.save(tmp_path / name)
        back = pw.load(tmp_path / name)
        assert isinstance(back, pw.ParameterStudy)
        np.testing.assert_array_equal(back.eigenvalues, s.eigenvalues)
        np.testing.assert_array_equal(back.stability_ratio, s.stability_ratio)
        assert back.model.params == mcgeer.params
    df = s.to_dataframe()
    assert list(df["leg.com"]) == [0.38, 0.37, 0.39] and "stability_ratio" in df
    from passivewalk.plotting import plot_parameter_study

    top, bottom = plot_parameter_study(s)
    assert "3-D walker" in top.get_title()
    assert bottom.get_xlabel() == "leg.com"


def test_study_bad_input(mcgeer, mcgeer_gait):
    with pytest.raises(ValueError, match="param"):
        pw.parameter_study(mcgeer, mcgeer_gait, "knee", 0.1)
    with pytest.raises(ValueError, match="values_or_stop"):
        pw.parameter_study(mcgeer, mcgeer_gait, "slope", [0.03, float("nan")])
    with pytest.raises(ValueError, match="values_or_stop"):
        pw.parameter_study(mcgeer, mcgeer_gait, "slope", 0.032)
    with pytest.raises(ValueError, match="gait"):
        pw.parameter_study(mcgeer.replace(slope=0.05), mcgeer_gait, "slope", 0.06)
