"""Chaotic walking: box counting on sets of known dimension, the strange
attractor of the simplest walker at slope 0.0189 and its Lyapunov exponent."""

import math

import numpy as np
import pytest

import passivewalk as pw


def cantor(levels: int) -> np.ndarray:
    pts = np.array([0.0])
    for _ in range(levels):
        pts = np.concatenate([pts / 3, pts / 3 + 2 / 3])
    return pts


def test_box_counting_on_a_line_and_a_cantor_set():
    t = np.random.default_rng(0).random(20000)
    line = pw.box_counting_dimension(np.c_[t, 0.3 * t - 0.1])
    assert abs(line.dimension - 1.0) < 0.03
    c = pw.box_counting_dimension(cantor(14)[:, None])
    assert abs(c.dimension - math.log(2) / math.log(3)) < 0.03
    square = pw.box_counting_dimension(np.random.default_rng(1).random((30000, 2)))
    assert abs(square.dimension - 2.0) < 0.05
    lo, hi = c.fit_range
    assert 0 < lo < hi <= 0.5


@pytest.fixture(scope="module")
def attractor():
    x0 = pw.find_gait(pw.Simplest(0.0185), "long").state
    return pw.poincare_section(pw.Simplest(0.0189), x0, 12000, transient=500)


def test_strange_attractor_at_slope_0_0189(attractor):
    ps = attractor
    assert not ps.fell and ps.points.shape == (12000, 2)
    # consecutive points: the stride map itself
    m = pw.Simplest(0.0189)
    np.testing.assert_array_equal(ps.states[1], m.stride(ps.states[0], 1e-10, 1e-10).state)
    # aperiodic: no repeated states
    assert np.unique(np.round(ps.points[:, 0], 9)).size > 11000
    bc = pw.box_counting_dimension(ps.points)
    assert 1.0 < bc.dimension < 1.5


def test_largest_lyapunov_exponent_is_positive_on_the_attractor_and_negative_on_a_stable_gait(
    attractor,
):
    m = pw.Simplest(0.0189)
    ly = pw.lyapunov_exponent(m, attractor.states[-1], 2000)
    assert ly.largest > 0.1 and ly.fell_at == -1
    # a stable gait: the exponents are the logs of its eigenvalue moduli
    g = pw.find_gait(pw.Simplest(0.012), "long")
    ly2 = pw.lyapunov_exponent(pw.Simplest(0.012), g.state, 1000)
    ref = np.sort(np.log(np.abs(g.section_eigenvalues)))[::-1]
    # (a complex pair: the individual estimates converge like 1/n, their sum exactly)
    np.testing.assert_allclose(ly2.exponents, ref, atol=5e-3)
    assert ly2.exponents.sum() == pytest.approx(ref.sum(), abs=1e-8)


def test_bad_input():
    with pytest.raises(ValueError, match="points"):
        pw.box_counting_dimension(np.zeros((5, 2)))
    with pytest.raises(ValueError, match="n"):
        pw.poincare_section(pw.Simplest(0.01), np.zeros(4), 0)
    with pytest.raises(ValueError, match="x0"):
        pw.lyapunov_exponent(pw.Simplest(0.01), np.full(4, np.nan), 10)
