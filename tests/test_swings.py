"""Multiple-swing gaits of the simplest walker (heelstrike at the n-th crossing)."""

import math

import numpy as np
import pytest

import passivewalk as pw


def test_two_swing_gait_at_a_small_slope():
    g = pw.find_gait(pw.Simplest(1e-5), "short", swings=2)
    m = g.model
    assert m is not None and m.params["swings"] == 2
    # one extra swing period (2 pi) on top of the short gait's pi
    assert g.period == pytest.approx(3 * math.pi, abs=1e-3)
    s = m.stride(g.state)
    kinds = [k for _, k in s.events]
    assert kinds == ["heelstrike", "heelstrike"]
    # the stride passes through the first crossing and ends at the second, the
    # swing leg having swung back and forth in between (about one swing period)
    assert s.period - s.events[0][0] > 3.0
    np.testing.assert_allclose(s.state, g.state, atol=1e-10)
    # the plain walker from the same state does not repeat it
    one = pw.Simplest(1e-5).stride(g.state)
    assert not one.ok or np.max(np.abs(one.state - g.state)) > 1e-3


def test_swings_option_checks():
    with pytest.raises(ValueError, match="swings"):
        pw.Simplest(0.01, swings=0)
    with pytest.raises(ValueError, match="swings"):
        pw.find_gait(pw.RimlessWheel(0.1), "rolling", swings=2)
    # swings=1 is the plain walker bit for bit
    x = pw.Simplest(0.009).guess()
    assert (
        pw.Simplest(0.009, swings=1).stride(x).state.tolist()
        == pw.Simplest(0.009).stride(x).state.tolist()
    )
