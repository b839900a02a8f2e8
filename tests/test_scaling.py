"""Small-slope scaling laws of the simplest walker."""

import math

import numpy as np
import pytest

import passivewalk as pw
from passivewalk.scaling import gait_scaling, power_law_fit


@pytest.mark.parametrize("name", ["long", "short"])
def test_step_length_goes_as_slope_to_the_third_and_power_as_speed_to_the_fourth(name):
    sc = gait_scaling(pw.Simplest(0.009), name)
    assert sc.exponent("step_length") == pytest.approx(1 / 3, abs=0.003)
    assert sc.exponent("stance_angle") == pytest.approx(1 / 3, abs=0.003)
    assert sc.exponent("speed") == pytest.approx(1 / 3, abs=0.003)
    assert sc.exponent("power") == pytest.approx(4.0, abs=0.03)
    # on a cycle the collision loss is the work of gravity: COT = sin(slope)
    np.testing.assert_allclose(sc.cost_of_transport, np.sin(sc.slopes), rtol=1e-8)
    # step length prefactor: 2 sin(theta*) with theta* ~ C1 gamma^(1/3)
    c1 = {"long": 0.970956, "short": 0.943976}[name]
    assert sc.fits["step_length"].prefactor == pytest.approx(2 * c1, rel=0.01)


def test_power_law_fit_recovers_a_known_law_and_rejects_bad_data():
    x = np.geomspace(1, 100, 9)
    f = power_law_fit(x, 3.0 * x**-1.5)
    assert f.exponent == pytest.approx(-1.5, abs=1e-12)
    assert f.prefactor == pytest.approx(3.0, rel=1e-12)
    assert f(4.0) == pytest.approx(3.0 * 4.0**-1.5)
    with pytest.raises(ValueError, match="y"):
        power_law_fit(x, -x)
    with pytest.raises(ValueError, match="slopes"):
        gait_scaling(pw.Simplest(0.009), "long", slopes=[0.001, math.nan])


def test_default_slopes_work_beyond_the_simplest_walker():
    """gait_scaling(model) with default arguments on walkers other than the
    simplest: the gait family is followed down from the model's own slope,
    above any fold. A point-foot compass walker keeps the simplest walker's
    small-slope laws (step length ~ slope^(1/3), power ~ speed^4); the kneed
    and 3-D presets, whose families fold at small slopes, get slopes above
    the fold."""
    compass = pw.gait_scaling(pw.Walker2D.compass_goswami())
    assert compass.exponent("step_length") == pytest.approx(1 / 3, abs=0.01)
    assert compass.exponent("power") == pytest.approx(4.0, abs=0.3)
    for model in (pw.Walker2D.mcgeer_kneed(), pw.Walker3D.mcgeer()):
        s = pw.gait_scaling(model)
        assert s.slopes[-1] == pytest.approx(model.slope)
        assert s.slopes[0] < model.slope / 4
        assert np.all(np.isfinite([s.exponent(k) for k in ("step_length", "speed", "power")]))
