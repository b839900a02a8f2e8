"""Brute-force bifurcation diagrams of the simplest walker: the period-doubling
cascade, falls, and the chaining of attractors across a chunk."""

import numpy as np
import pytest

import passivewalk as pw

SLOPES = [0.012, 0.016, 0.0178, 0.0189, 0.0196]


@pytest.fixture(scope="module")
def diagram():
    return pw.bifurcation_diagram(pw.Simplest(0.012), "slope", SLOPES, transient=400, keep=64)


def test_period_doubling_cascade_to_chaos_and_falls(diagram):
    d = diagram
    assert d.points.shape == (5, 64, 4)
    # period one, two, four, chaos (many distinct states), then the walker falls
    assert [d.distinct(i) for i in range(4)][:3] == [1, 2, 4]
    assert d.distinct(3) > 30
    assert list(d.fell[:4]) == [False] * 4
    assert d.fell[4] and np.all(np.isnan(d.points[4])) and "slope" in d.reasons[4]


def test_periodic_points_are_the_gait_cycles(diagram):
    d = diagram
    g1 = pw.find_gait(pw.Simplest(0.012), "long")
    np.testing.assert_allclose(d.points[0], np.tile(g1.state, (64, 1)), atol=1e-8)
    # the period-2 points are the two states of the limping gait at 0.016
    g2 = pw.find_gait(pw.Simplest(0.016), d.points[1, -1], period=2)
    assert g2.stable
    got = np.unique(np.round(d.points[1, :, 0], 7))
    np.testing.assert_allclose(got, np.sort(g2.cycle_states[:, 0]), atol=1e-7)


def test_values_in_one_chunk_follow_the_attractor():
    # one chunk: each value starts from the previous value's last state
    m = pw.Simplest(0.012)
    vals = [0.012, 0.0121]
    x0 = pw.find_gait(m, "long").state
    d = pw.bifurcation_diagram(m, "slope", vals, transient=0, keep=3, x0=x0, chunk_len=2)
    start = d.points[0, -1]
    step = pw.Simplest(0.0121).stride(start, 1e-10, 1e-10)
    np.testing.assert_array_equal(d.points[1, 0], step.state)
    # two chunks: the second value starts from x0 again
    d2 = pw.bifurcation_diagram(m, "slope", vals, transient=0, keep=3, x0=x0, chunk_len=1)
    np.testing.assert_array_equal(
        d2.points[1, 0], pw.Simplest(0.0121).stride(x0, 1e-10, 1e-10).state
    )


def test_bad_input():
    m = pw.Simplest(0.012)
    with pytest.raises(ValueError, match="param"):
        pw.bifurcation_diagram(m, "length", [0.01])
    with pytest.raises(ValueError, match="values"):
        pw.bifurcation_diagram(m, "slope", [])
    with pytest.raises(ValueError, match="values"):
        pw.bifurcation_diagram(m, "slope", [0.01, float("inf")])
    with pytest.raises(ValueError, match="values"):
        pw.bifurcation_diagram(m, "slope", [0.01, 3.0])
    with pytest.raises(ValueError, match="keep"):
        pw.bifurcation_diagram(m, "slope", [0.01], keep=0)
    with pytest.raises(ValueError, match="x0"):
        pw.bifurcation_diagram(m, "slope", [0.01, 0.011], x0=np.zeros((3, 4)))


def test_engine_sweep_rejects_mixed_models_and_bad_starts():
    from passivewalk import _core

    e = pw.Simplest(0.01)._engine
    with pytest.raises(ValueError, match="models"):
        _core.bifurcation_sweep([e, pw.RimlessWheel(0.1)._engine], np.zeros((2, 4)), 1, 1, 1)
    with pytest.raises(ValueError, match="x0"):
        _core.bifurcation_sweep([e], np.zeros((1, 3)), 1, 1, 1)
    with pytest.raises(ValueError, match="chunk_len"):
        _core.bifurcation_sweep([e], np.zeros((1, 4)), 1, 1, 0)
