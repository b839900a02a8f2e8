"""Step-to-step stabilisation of unstable gaits of the simplest walker."""

import numpy as np
import pytest

import passivewalk as pw

CASES = [(0.009, "short"), (0.016, "long")]


@pytest.mark.parametrize("slope,name", CASES)
@pytest.mark.parametrize("control", ["impulse", "hip_stiffness"])
def test_controlled_walker_stays_on_the_unstable_cycle(slope, name, control):
    m = pw.Simplest(slope)
    g = pw.find_gait(m, name)
    assert not g.stable
    ctl = pw.stabilize(m, g, control)
    # deadbeat: both closed-loop eigenvalues at 0 (to the finite-difference accuracy of B)
    assert np.max(np.abs(ctl.closed_loop_eigenvalues)) < 1e-5
    z = m.project(g.state) + np.array([1e-4, -1e-4])
    walk = ctl.simulate(m.lift(z), 100)
    assert walk.status == "ok" and walk.steps == 100
    assert np.max(np.abs(walk.points[-90:] - ctl.target)) < 1e-9
    # the inputs stay small and settle to the nominal value
    assert np.max(np.abs(walk.inputs)) < 1e-2 and abs(walk.inputs[-1]) < 1e-9
    # without control the same start leaves the cycle
    free = m.simulate(m.lift(z), 100)
    far = free.status == "fell" or np.max(np.abs(free.section_states[-1] - g.state)) > 1e-3
    assert far


def test_closed_loop_map_has_the_placed_eigenvalues():
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "short")
    ctl = pw.stabilize(m, g, "impulse", poles=[0.5, -0.3])
    np.testing.assert_allclose(np.sort(ctl.closed_loop_eigenvalues.real), [-0.3, 0.5], atol=1e-6)
    # central differences of the nonlinear controlled map
    z0 = ctl.target
    jac = np.empty((2, 2))
    h = 1e-6
    for i in range(2):
        e = np.zeros(2)
        e[i] = h
        fp, _ = ctl.step(m.lift(z0 + e))
        fm, _ = ctl.step(m.lift(z0 - e))
        jac[:, i] = (m.project(fp) - m.project(fm)) / (2 * h)
    np.testing.assert_allclose(np.sort(np.linalg.eigvals(jac).real), [-0.3, 0.5], atol=1e-4)


def test_push_off_speeds_the_walker_up():
    # physics of the new input: a push-off gait is faster than the passive one
    g0 = pw.find_gait(pw.Simplest(0.009), "long")
    g1 = pw.find_gait(pw.Simplest(0.009, impulse=0.01), "long")
    assert g1.speed > g0.speed


def test_bad_input(simplest, gaits):
    with pytest.raises(ValueError, match="control"):
        pw.stabilize(simplest, gaits["short"], "ankle")
    with pytest.raises(ValueError, match="control"):
        pw.stabilize(simplest, gaits["short"], "swings")
    with pytest.raises(ValueError, match="poles"):
        pw.stabilize(simplest, gaits["short"], poles=[1.5, 0.0])
    with pytest.raises(ValueError, match="gait: not a fixed point"):
        pw.stabilize(pw.Simplest(0.0095), gaits["short"])
