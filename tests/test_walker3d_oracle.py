"""The engine's 3-D walker against an independent model of the same physics.

The oracle is tests/oracles/walker3d_numpy.py (swing equations derived with SymPy by
Kane's method, tests/oracles/derive_walker3d.py, generated as plain math / NumPy
code) and tests/oracles/walker3d_reference.py (the heelstrike by hand, in extended
coordinates, and a SciPy DOP853 stride). It shares no code with the engine:
only the parameters are read from the engine's walker. Two derivations that
agree to rounding are what makes a wrong term in either show.
"""

from __future__ import annotations

import numpy as np
import pytest
from oracles import walker3d_numpy as gen
from oracles.walker3d_reference import Walker3DReference, parameters_of

import passivewalk as pw


def reference_of(walker: pw.Walker3D) -> Walker3DReference:
    return Walker3DReference(parameters_of(walker))


# a symmetric positive definite inertia with every product of inertia nonzero
FULL_INERTIA = (
    (0.11, -0.004, 0.007),
    (-0.004, 0.095, 0.012),
    (0.007, 0.012, 0.009),
)

WALKERS = {
    # thesis fig. 5.10 leg: off-diagonal inertia, com offsets; h, R
    "mcgeer": lambda: pw.Walker3D.mcgeer(),
    # hip mass, hip spring and damper, steering damper
    "mcgeer-springs": lambda: pw.Walker3D.mcgeer(
        hip_mass=0.5, hip_stiffness=0.1, hip_damping=0.05, steering_damping=0.03
    ),
    # principal radii, larger offsets, another gravity and leg length
    "radii": lambda: pw.Walker3D(
        0.02,
        pw.Leg3D(
            mass=1.3,
            length=1.1,
            com=0.42,
            com_forward=0.03,
            com_outward=0.02,
            radii=(0.3, 0.31, 0.07),
        ),
        hip_mass=0.8,
        hip_spacing=0.1,
        foot_radius=0.2,
        hip_stiffness=0.2,
        gravity=2.0,
    ),
    # a full 3x3 inertia given directly, negative hip spacing (legs crossed)
    "full-inertia": lambda: pw.Walker3D(
        0.03,
        pw.Leg3D(com=0.35, com_forward=-0.01, com_outward=0.04, inertia=FULL_INERTIA),
        hip_mass=0.3,
        hip_spacing=-0.02,
        foot_radius=0.25,
        hip_damping=0.1,
        steering_damping=0.05,
    ),
}


def states(n: int, seed: int) -> np.ndarray:
    """Internal states (10) away from any special configuration."""
    rng = np.random.default_rng(seed)
    x = np.empty((n, 10))
    x[:, :4] = rng.uniform(-0.5, 0.5, (n, 4))
    x[:, 4:8] = rng.uniform(-1.0, 1.0, (n, 4))
    x[:, 8:] = rng.uniform(-2.0, 2.0, (n, 2))
    return x


@pytest.mark.parametrize("name", sorted(WALKERS))
def test_rhs_and_energy_match_the_kane_derivation(name):
    walker = WALKERS[name]()
    ref = reference_of(walker)
    for x in states(12, seed=len(name)):
        ours = np.asarray(walker._engine.rhs(x, 0))
        theirs = ref.f(0.0, x)
        assert np.max(np.abs(ours - theirs)) < 1e-11 * max(1.0, np.max(np.abs(theirs)))
        assert abs(walker._engine.energy(x, 0) - gen.energy(x, ref.p)) < 1e-12


def test_oracle_heelstrike_conserves_momenta():
    """The oracle's own impact: angular momentum of the whole walker about the
    new contact and of the trailing leg about the axle conserved, the new
    contact at rest, the mirrored new state's velocities those of the impact."""
    for name in ("mcgeer", "full-inertia"):
        ref = reference_of(WALKERS[name]())
        for x in states(5, seed=7):
            x[2], x[3] = -abs(x[2]), abs(x[3])  # foot behind, foot ahead
            _, res = ref.heelstrike(x, check=True)
            assert res["angular_momentum_P2"] < 1e-13 * max(1.0, res["angular_momentum_scale"])
            assert res["trailing_leg_axle"] < 1e-13
            assert res["contact_velocity"] < 1e-13
            assert res["new_state_velocities"] < 1e-13


@pytest.mark.parametrize("name", ["mcgeer", "mcgeer-springs", "full-inertia"])
def test_stride_and_heelstrike_match(name):
    """From McGeer's reference gait: the engine's heelstrike map applied to its
    own pre-impact state equals the oracle's, and the two whole strides (each
    integrator to its own event) agree."""
    walker = WALKERS[name]()
    ref = reference_of(walker)
    x0 = pw.Walker3D.mcgeer().guess("reference")
    step = walker.stride(x0, 1e-12, 1e-12)
    assert step.ok, step.reason
    before = np.asarray(step.before_impact, dtype=float)
    before = before if before.size == 10 else np.concatenate([before, [0.0, 0.0]])
    assert abs(ref.swing_height(before)) < 1e-10
    assert np.max(np.abs(ref.heelstrike(before)[:8] - step.state)) < 1e-12
    y, period, _ = ref.stride(x0, 1e-12)
    assert np.max(np.abs(y - step.state)) < 1e-8
    assert abs(period - step.period) < 1e-8


def test_oracle_swing_obeys_momentum_balance():
    """The oracle's swing equations against Newton-Euler, with no reference to
    the engine: along a solve_ivp trajectory the whole walker's angular
    momentum about the (moving) stance contact point P changes at the moment
    of gravity about P minus v_P x (linear momentum), and the swing leg's
    about its hip, along the axle, at the moment of gravity and of the hip
    spring and damper minus v_H x (its linear momentum) (time derivatives by
    a fourth-order central difference)."""
    from scipy.integrate import solve_ivp

    walker = WALKERS["mcgeer-springs"]()
    ref = reference_of(walker)
    p, g = ref.p, ref.g_vec
    m, mh = p["m"], p["m_h"]
    x0 = np.array([0.05, 0.03, 0.2, -0.2, 0.04, -0.1, -0.3, -0.25, 0.0, 0.0])
    sol = solve_ivp(
        ref.f, (0.0, 1.5), x0, method="DOP853", rtol=1e-13, atol=1e-13, dense_output=True
    )

    def momenta(x):
        pts, vel = ref.points(x), ref.velocities(x)
        i_st, i_sw = ref.world_inertias(x)
        whole = ref.angular_momentum(pts["P"], pts, vel, i_st, i_sw)
        swing = m * np.cross(pts["com_sw"] - pts["H_sw"], vel["com_sw"]) + i_sw @ vel["w_sw"]
        return np.concatenate([whole, swing])

    dt = 1e-3
    for t in np.linspace(0.1, 1.4, 6):
        rate = (
            -momenta(sol.sol(t + 2 * dt))
            + 8 * momenta(sol.sol(t + dt))
            - 8 * momenta(sol.sol(t - dt))
            + momenta(sol.sol(t - 2 * dt))
        ) / (12 * dt)
        x = sol.sol(t)
        pts, vel, fr = ref.points(x), ref.velocities(x), ref.frames(x)
        v_p = vel["C"] - p["R"] * np.cross(
            x[4] * np.array([0.0, 0.0, 1.0]) + x[5] * fr["x1"], fr["n"]
        )
        lin = m * vel["com_st"] + m * vel["com_sw"] + mh * vel["hip"]
        moment = sum(
            mass * np.cross(pts[k] - pts["P"], g)
            for mass, k in ((m, "com_st"), (m, "com_sw"), (mh, "hip"))
        )
        # the steering damper, a generalised force on psi only: the torque on
        # the stance leg with no component along x' or the axle
        basis = np.column_stack([[0.0, 0.0, 1.0], fr["x1"], -fr["a"]])
        moment += np.linalg.solve(basis.T, [-p["c_s"] * x[4], 0.0, 0.0])
        assert np.max(np.abs(rate[:3] - (moment - np.cross(v_p, lin)))) < 1e-9
        hip_torque = p["k"] * (x[3] - x[2]) + p["c"] * (x[7] - x[6])  # about +a on the swing leg
        swing = fr["a"] @ (
            m * np.cross(pts["com_sw"] - pts["H_sw"], g) - np.cross(vel["H_sw"], m * vel["com_sw"])
        )
        assert abs(fr["a"] @ rate[3:] - (swing + hip_torque)) < 1e-9
