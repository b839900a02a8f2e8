"""The exact stride Jacobian and period gradient (dual numbers through the
variational equations, events and impacts) equal central differences of the
package's own strides, for every model family and preset, at random states
near their gaits and at the degenerate points where dual numbers can lose
derivatives on exact-value branches: zero hip spacing, zero offsets, a
diagonal inertia, symmetric states, slope 0, point feet, no hip mass, knees
at their stops, and states on the heelstrike guard (every section state).

With the old elimination (a zero multiplier skipped by its value alone) the
3-D cases at symmetric states fail: their heading and bank rows were wrong.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

import numpy as np
import pytest

import passivewalk as pw

RTOL = ATOL = 1e-12
H = 1e-5  # central-difference step: truncation ~H^2, rounding ~1e-12 / H


def compare(model: pw.Model, x: np.ndarray) -> None:
    s = model.stride(x, RTOL, ATOL, jacobian=True)
    assert s.ok, s.reason
    n = model.dim
    fd = np.empty((n, n))
    fd_t = np.empty(n)
    for j in range(n):
        e = np.zeros(n)
        e[j] = H
        sp, sm = model.stride(x + e, RTOL, ATOL), model.stride(x - e, RTOL, ATOL)
        assert sp.ok and sm.ok, (sp.reason, sm.reason)
        fd[:, j] = (sp.state - sm.state) / (2 * H)
        fd_t[j] = (sp.period - sm.period) / (2 * H)
    scale = max(1.0, float(np.max(np.abs(fd))))
    np.testing.assert_allclose(s.jacobian, fd, rtol=0, atol=1e-6 * scale)
    scale_t = max(1.0, float(np.max(np.abs(fd_t))))
    np.testing.assert_allclose(s.period_gradient, fd_t, rtol=0, atol=1e-6 * scale_t)


def near(model: pw.Model, x: np.ndarray, seed: int, size: float = 1e-3) -> np.ndarray:
    """A section state near ``x``: its independent coordinates perturbed."""
    z = model.project(x)
    z = z + size * np.random.default_rng(seed).standard_normal(z.shape)
    return model.lift(z)


@cache
def gait_state(key: str) -> tuple[pw.Model, np.ndarray]:
    m = MODELS[key]()
    return m, pw.find_gait(m, rtol=RTOL, atol=ATOL).state


def planar_leg_walker(slope: float = 0.032, **kw: float) -> pw.Walker2D:
    # no hip mass, centre of mass on the leg axis, round feet
    return pw.Walker2D.straight(
        slope, pw.Segment(1.0, 0.326, 1.0, 0.37, 0.0), foot_radius=0.3, **kw
    )


def planar_in_3d(hip_spacing: float = 0.0, **kw: float) -> pw.Walker3D:
    # a diagonal inertia, no outward or forward offset: symmetric when h = 0
    leg = pw.Leg3D(mass=1, length=1, com=0.37, radii=(0.32, 0.32, 0.05))
    return pw.Walker3D(0.030, leg, foot_radius=0.3, gravity=9.81, hip_spacing=hip_spacing, **kw)


MODELS: dict[str, Callable[[], pw.Model]] = {
    "simplest": lambda: pw.Simplest(0.009),
    "simplest-spring-impulse": lambda: pw.Simplest(0.009, impulse=0.002, hip_stiffness=0.05),
    "rimless": lambda: pw.RimlessWheel(0.1, 0.3),
    "rimless-gyration": lambda: pw.RimlessWheel(0.1, 0.3, gyration=0.5),
    "compass-point-feet": pw.Walker2D.compass_goswami,
    "point-foot": pw.Walker2D.point_foot,
    "round-feet-no-hip-mass": planar_leg_walker,
    "round-feet-hip-spring-damper": lambda: planar_leg_walker(hip_stiffness=0.1, hip_damping=0.005),
    "mcgeer-straight-foot-offset": pw.Walker2D.mcgeer_straight,
    "mcgeer-kneed": pw.Walker2D.mcgeer_kneed,
    "mcgeer-kneed-released": lambda: pw.Walker2D.mcgeer_kneed(release_swing_knee=True),
    "hsu-chen-kneed-straight-stop": pw.Walker2D.hsu_chen_kneed,
    "garcia-physical-bent-stop": pw.Walker2D.garcia_physical,
    "garcia-physical-released": lambda: pw.Walker2D.garcia_physical(release_swing_knee=True),
    "3d-symmetric-h0": planar_in_3d,
    "3d-diagonal-inertia-h": lambda: planar_in_3d(0.1),
    "3d-mcgeer": pw.Walker3D.mcgeer,
    "3d-mcgeer-h0": lambda: pw.Walker3D.mcgeer(hip_spacing=0.0),
    "3d-mcgeer-hip-spring": lambda: pw.Walker3D.mcgeer(hip_stiffness=0.1),
}


@pytest.mark.parametrize("key", sorted(MODELS))
def test_at_the_gait_and_near_it(key: str) -> None:
    m, x = gait_state(key)
    compare(m, x)  # on the guard, and symmetric where the walker is
    for seed in range(2):
        compare(m, near(m, x, seed))


@pytest.mark.parametrize(
    "key, changes",
    [
        ("compass-point-feet", {"slope": 0.0}),
        ("round-feet-no-hip-mass", {"slope": 0.0}),
        ("mcgeer-kneed", {"slope": 0.0}),
        ("3d-symmetric-h0", {"slope": 0.0}),
        ("3d-mcgeer", {"slope": 0.0}),
        ("3d-mcgeer", {"hip_spacing": 0.0}),
        ("mcgeer-straight-foot-offset", {"foot_offset": 0.0}),
        ("round-feet-no-hip-mass", {"foot_radius": 0.0}),
        ("round-feet-no-hip-mass", {"hip_stiffness": 0.0}),
        ("rimless-gyration", {"gyration": 0.0}),
        ("rimless-gyration", {"slope": 0.0}),
    ],
)
def test_at_degenerate_parameters(key: str, changes: dict[str, float]) -> None:
    # the gait's state of the walker before the change: one step still completes
    m, x = gait_state(key)
    changed = m.replace(**changes)
    compare(changed, changed.lift(changed.project(x)))


def test_3d_symmetric_state_with_every_lateral_term_zero() -> None:
    # the case: hip spacing 0, no offsets, diagonal inertia, and a
    # state with zero heading, bank and lateral rates
    w = planar_in_3d()
    x = np.array([0, 0, 0.30843544, -0.30843544, 0, 0, -1.26255915, -0.87914151])
    x = w.lift(w.project(x))
    compare(w, x)
    g = pw.find_gait(w, x)
    # the moduli from the package's own central differences (steps 1e-4 to 1e-7)
    expected = [22.3636, 1.0, 0.4316, 0.3858, 0.3355, 0.3355, 0.0516]
    np.testing.assert_allclose(np.abs(g.section_eigenvalues), expected, atol=6e-5)
    assert np.min(np.abs(g.eigenvalues)) < 1e-9  # the section's exact zero
