"""Analyses on the planar walkers: the compass gait's period doublings and the
foot-mass crossover of the point-foot walker's scaling."""

import numpy as np
import pytest

import passivewalk as pw
from passivewalk.planar import DEG


@pytest.fixture(scope="module")
def compass_branch():
    w = pw.Walker2D.compass_goswami(3 * DEG)
    g = pw.find_gait(w, "reference")
    return pw.continuation(w, g, "slope", stop=4.6 * DEG, step=0.002)


def test_compass_gait_first_period_doubling_near_goswami(compass_branch):
    pds = compass_branch.period_doublings
    assert len(pds) == 1
    pd = pds[0]
    # Goswami, Thuilot & Espiau report the first period doubling at 4.37 degrees
    assert abs(pd.value / DEG - 4.37) < 0.05
    assert pd.value / DEG == pytest.approx(4.390898, abs=1e-4)  # ours, converged
    ev = pd.eigenvalues
    assert np.min(np.abs(ev + 1)) < 1e-6
    # stable before it, unstable after
    before = compass_branch.values < pd.value
    assert np.all(compass_branch.stable[before]) and not np.any(compass_branch.stable[~before])


def test_compass_gait_second_period_doubling_on_the_period_two_branch(compass_branch):
    b2 = compass_branch.switch(compass_branch.period_doublings[0], stop=5.0 * DEG)
    assert b2.strides == 2
    assert len(b2.period_doublings) >= 1
    # Goswami: second period doubling near 4.9 degrees
    assert abs(b2.period_doublings[0].value / DEG - 4.9) < 0.05


def test_foot_mass_crossover_estimate_matches_the_computed_family():
    cs = [pw.foot_mass_crossover(b) for b in (0.005, 0.01, 0.02)]
    for c in cs:
        # small slopes: step length ~ slope; large: ~ slope^(1/3)
        mids = np.sqrt(c.slopes[1:] * c.slopes[:-1])
        small, large = mids < 0.3 * c.computed, mids > 20 * c.computed
        assert small.any() and large.any()
        assert np.all(c.local_exponent[small] > 0.75)
        assert np.all(c.local_exponent[large] < 0.45)
        assert np.all(np.diff(c.local_exponent) > 0)  # one smooth change of law
        # the two-law estimate and the computed crossover agree within a factor 2
        assert 1.0 < c.estimate / c.computed < 2.0
    # heavier feet push the crossover to steeper slopes, as beta^(3/2)
    order = np.polyfit(np.log([c.beta for c in cs]), np.log([c.computed for c in cs]), 1)[0]
    assert 1.3 < order < 1.7
