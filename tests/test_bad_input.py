"""Bad input gives a ValueError naming the argument; nothing panics."""

import numpy as np
import pytest

import passivewalk as pw


@pytest.mark.parametrize("slope", [float("nan"), float("inf"), 1.6, -2.0, "steep"])
def test_bad_slope(slope):
    with pytest.raises(ValueError, match="slope"):
        pw.Simplest(slope=slope)
    with pytest.raises(ValueError, match="slope"):
        pw.RimlessWheel(slope=slope, half_angle=0.3)


@pytest.mark.parametrize("half", [0.0, -0.1, 1.0, float("nan")])
def test_bad_half_angle(half):
    with pytest.raises(ValueError, match="half_angle"):
        pw.RimlessWheel(slope=0.1, half_angle=half)


@pytest.mark.parametrize(
    "x",
    [[0.2, -0.2, 0.4], [0.2, np.nan, 0.4, 0.0], [[0.2, -0.2, 0.4, 0.0]], [0.2, np.inf, 0.4, 0.0]],
)
def test_bad_state(simplest, x):
    with pytest.raises(ValueError, match="x"):
        simplest.stride(x)
    with pytest.raises(ValueError, match="x"):
        simplest.simulate(x)


@pytest.mark.parametrize(
    "kw",
    [
        dict(rtol=0.0),
        dict(atol=-1e-9),
        dict(rtol=float("nan")),
        dict(t_max=-1.0),
        dict(method="euler"),
    ],
)
def test_bad_options(simplest, kw):
    name = next(iter(kw))
    with pytest.raises(ValueError, match=name):
        simplest.stride(simplest.guess("long"), **kw)


def test_bad_batch(simplest):
    with pytest.raises(ValueError, match="X"):
        simplest.strides(np.zeros((3, 2)))
    with pytest.raises(ValueError, match="X"):
        simplest.strides(np.zeros(4))
    with pytest.raises(ValueError, match="X"):
        simplest.strides(np.full((2, 4), np.nan))
    with pytest.raises(ValueError, match="threads"):
        simplest.strides(np.zeros((2, 4)), threads=0)


def test_bad_gait_search_arguments(simplest):
    with pytest.raises(ValueError, match="method"):
        pw.find_gait(simplest, "long", method="newton")
    with pytest.raises(ValueError, match="period"):
        pw.find_gait(simplest, "long", period=0)
    with pytest.raises(ValueError, match="gait"):
        pw.find_gait(simplest, "medium")
    with pytest.raises(ValueError, match="guess"):
        pw.find_gait(simplest, [0.1, 0.2, 0.3])
    with pytest.raises(ValueError, match="steps"):
        simplest.simulate(simplest.guess(), steps=0)


def test_unknown_parameter(simplest):
    with pytest.raises(ValueError, match="param"):
        simplest.replace(leg_length=2.0)
    assert simplest.replace(slope=0.01).slope == 0.01


def test_wild_states_return_a_status_not_a_crash(simplest):
    for x in (
        [1.5, 3.0, -2.0, 5.0],
        [0.0, 0.0, 0.0, 0.0],
        [-1.0, 10.0, 3.0, -10.0],
        [1e3, -1e3, 1e3, 1e3],
    ):
        try:
            s = simplest.stride(x)
        except pw.EngineError:
            continue
        assert s.status in ("ok", "fell")
        assert np.all(np.isfinite(s.state))
