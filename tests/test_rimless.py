"""The rimless wheel against its closed-form return map."""

import math

import numpy as np
import pytest

import passivewalk as pw


@pytest.mark.parametrize("slope,half", [(0.05, 0.3), (0.1, math.pi / 8), (0.2, 0.5)])
def test_fixed_point_and_map_slope_match_the_closed_form(slope, half):
    w = pw.RimlessWheel(slope=slope, half_angle=half)
    g = pw.find_gait(w, "rolling", rtol=1e-13, atol=1e-13)
    assert abs(g.state[1] - w.rolling_rate()) < 1e-12
    assert abs(g.state[0] - half) < 1e-15
    # the variational equations take the state's steps (their own error is
    # not controlled): the eigenvalue is good to a few 1e-12 at rtol 1e-13
    assert abs(g.section_eigenvalues[0] - w.map_slope()) < 5e-12
    # full 2x2 map: the section eigenvalue and a zero
    assert abs(g.eigenvalues[1]) < 1e-12
    # step period from the closed form integral is not needed: energy is
    e_loss = 0.5 * (g.state[1] / math.cos(2 * half)) ** 2 - 0.5 * g.state[1] ** 2
    assert g.collision_loss == pytest.approx(e_loss, rel=1e-10)
    assert g.collision_loss == pytest.approx(2 * math.sin(half) * math.sin(slope), rel=1e-10)


def test_return_map_away_from_the_fixed_point():
    w = pw.RimlessWheel(slope=0.07, half_angle=0.35)
    for w0 in (-0.4, -0.6, -1.3):
        s = w.stride(w.lift([w0]), rtol=1e-12, atol=1e-12)
        assert s.ok
        expected = -math.cos(0.7) * math.sqrt(w0**2 + 4 * math.sin(0.35) * math.sin(0.07))
        assert abs(s.state[1] - expected) < 1e-12


def test_fd_and_variational_jacobians_agree():
    w = pw.RimlessWheel(slope=0.1, half_angle=0.3)
    a = pw.find_gait(w, "rolling", method="variational")
    b = pw.find_gait(w, "rolling", method="fd")
    np.testing.assert_allclose(a.section_jacobian, b.section_jacobian, atol=1e-7)


def test_a_slow_wheel_stops_and_rolls_back():
    w = pw.RimlessWheel(slope=0.01, half_angle=0.3)
    s = w.stride([0.3, -0.05])
    assert s.status == "fell" and "rolled back" in s.reason
