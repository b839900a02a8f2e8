"""The one section map (``fixedpoint.SectionMap``) and its one failure
convention: an evaluation returns, or raises GaitNotFound."""

import math
import pickle

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import fixedpoint


def test_there_is_one_section_map():
    # the gait search, the homotopy and continuation share one class
    assert not hasattr(fixedpoint, "StrideMapZ")
    assert not hasattr(pw, "sectionmap")


def test_an_evaluation_gives_the_next_point_its_jacobian_and_period(simplest, gaits):
    g = gaits["long"]
    z = simplest.project(g.state)
    fmap = fixedpoint.SectionMap(simplest)
    z1, jz, period, x1 = fmap(z, True)
    assert np.max(np.abs(z1 - z)) < 1e-9 and period == pytest.approx(g.period, rel=1e-9)
    assert fmap.period == period and np.allclose(x1, g.state, atol=1e-9)
    # the two Jacobian methods agree, and section() is the same map
    fd = fixedpoint.SectionMap(simplest, method="fd")
    _, jfd = fd.section(z, True)
    assert jz is not None and jfd is not None
    assert np.max(np.abs(jz - jfd)) < 1e-5
    assert fd.period == pytest.approx(period, rel=1e-12)


def test_a_fall_raises_gait_not_found_with_the_start(simplest):
    z = np.array([0.2, -0.01])
    with pytest.raises(pw.GaitNotFound) as info:
        fixedpoint.SectionMap(simplest)(z)
    e = info.value
    assert e.reason == "fell" and "slope" in e.message and math.isnan(e.residual)
    assert e.state is not None and np.allclose(simplest.project(e.state), z)
    # it survives a process pool
    assert pickle.loads(pickle.dumps(e)).reason == "fell"


def test_no_section_state_raises_gait_not_found(simplest, monkeypatch):
    # coordinates that no state of the section has lift to NaN
    monkeypatch.setattr(type(simplest), "lift", lambda self, z: np.full(self.dim, np.nan))
    with pytest.raises(pw.GaitNotFound) as info:
        fixedpoint.SectionMap(simplest)(np.array([3.0, 0.0]))
    assert info.value.reason == "fell" and "coordinates" in info.value.message
    assert info.value.state is None


def test_an_engine_failure_raises_gait_not_found_with_its_cause(simplest, gaits, monkeypatch):
    def broken(self, *args, **kwargs):
        raise pw.EngineError("step size underflow")

    monkeypatch.setattr(type(simplest), "stride", broken)
    with pytest.raises(pw.GaitNotFound) as info:
        fixedpoint.SectionMap(simplest)(simplest.project(gaits["long"].state))
    e = info.value
    assert e.reason == "numerical failure" and "underflow" in e.message
    assert isinstance(e.__cause__, pw.EngineError)
    # the Newton search says so too
    with pytest.raises(pw.GaitNotFound) as info:
        fixedpoint.newton(
            fixedpoint.SectionMap(simplest), simplest.project(gaits["long"].state), 1e-10, 5
        )
    assert info.value.reason == "numerical failure"
    assert "integrator failed" in info.value.message


def test_newton_halves_a_step_that_fails(simplest, gaits, monkeypatch):
    """A damped step whose strides fail (a fall or the engine) is halved,
    not the end of the search."""
    g = gaits["long"]
    z_star = simplest.project(g.state)
    z0 = z_star + np.array([2e-3, -1e-3])
    real = type(simplest).stride
    calls = {"n": 0}

    def flaky(self, x, *args, **kwargs):
        calls["n"] += 1
        if calls["n"] == 2:  # the first trial step of the first iteration
            raise pw.EngineError("step size underflow")
        return real(self, x, *args, **kwargs)

    monkeypatch.setattr(type(simplest), "stride", flaky)
    r = fixedpoint.newton(fixedpoint.SectionMap(simplest), z0, 1e-10, 25)
    assert np.max(np.abs(r.z - z_star)) < 1e-8 and calls["n"] > 3
