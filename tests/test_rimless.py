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


# ----- a hub with a radius of gyration --------------------------------------
#
# Mass 1 at the hub with moment of inertia r^2 about it (r = gyration, in
# spoke lengths). The expected values below come from the closed form,
# written here through eta independently of the package's own expression.


def closed_form(half: float, slope: float, r: float) -> tuple[float, float, float]:
    """(eta, k, w*): the impact's rate ratio, the step's gain in theta_dot^2
    and the rolling fixed point."""
    inertia = 1 + r * r  # about a spoke tip
    eta = (math.cos(2 * half) + r * r) / inertia  # momentum about the new contact
    # energy: inertia/2 (w_end^2 - w_start^2) = cos(a - slope) - cos(a + slope)
    k = 2 * (math.cos(half - slope) - math.cos(half + slope)) / inertia
    return eta, k, -eta * math.sqrt(k / (1 - eta * eta))


# (spokes, slope, gyration): each rolls over the top at its fixed point
GYRATION_CASES = [
    (6, 0.2, 0.0),
    (8, 0.08, 0.0),
    (6, 0.15, 0.5),
    (8, 0.05, 0.7),
    (10, 0.1, 1.0),
    (5, 0.1, 2.0),
    (12, 0.02, 0.25),
    (16, 0.3, 0.3),
]
TIGHT = 1e-14  # integrator tolerances at which the map slope is good to 1e-12


def wheel(n: int, slope: float, r: float) -> pw.RimlessWheel:
    return pw.RimlessWheel(slope=slope, half_angle=math.pi / n, gyration=r)


@pytest.mark.parametrize("n,slope,r", GYRATION_CASES)
def test_gyration_return_map_equals_the_closed_form(n, slope, r):
    w = wheel(n, slope, r)
    a = w.half_angle
    eta, k, w_star = closed_form(a, slope, r)
    assert w.rolling_rate() == pytest.approx(w_star, rel=0, abs=1e-14)
    assert w.map_slope() == pytest.approx(eta * eta, rel=0, abs=1e-15)
    assert w.impact_ratio() == pytest.approx(eta, rel=0, abs=1e-15)
    # the engine's stride from the closed-form fixed point returns to it,
    # and its exact Jacobian's rate entry is the map slope
    s = w.stride(w.lift([w_star]), TIGHT, TIGHT, jacobian=True)
    assert s.ok, s.reason
    assert abs(s.state[1] - w_star) < 1e-12
    assert abs(s.jacobian[1, 1] - eta * eta) < 1e-12
    # Newton on the numerical map lands on it too
    g = pw.find_gait(w, "rolling", rtol=TIGHT, atol=TIGHT, tol=1e-13)
    assert abs(g.state[1] - w_star) < 1e-12
    assert abs(g.section_eigenvalues[0] - eta * eta) < 1e-12
    # away from the fixed point: w1 = -eta sqrt(w0^2 + k)
    for w0 in (1.5 * w_star, 3 * w_star):
        s = w.stride(w.lift([w0]), TIGHT, TIGHT)
        assert abs(s.state[1] + eta * math.sqrt(w0 * w0 + k)) < 1e-12
    # at the cycle the landing takes what the slope gave
    assert g.collision_loss == pytest.approx(2 * math.sin(a) * math.sin(slope), rel=1e-10)


def test_gyration_zero_is_the_point_mass_wheel():
    old, zero = pw.RimlessWheel(0.08, 0.3), pw.RimlessWheel(0.08, 0.3, gyration=0.0)
    assert old == zero and old.gyration == 0.0
    point_mass = -math.sqrt(4 * math.sin(0.3) * math.sin(0.08)) / math.tan(0.6)
    assert zero.rolling_rate() == pytest.approx(point_mass, rel=0, abs=1e-15)
    assert zero.map_slope() == math.cos(0.6) ** 2
    s = zero.stride(zero.lift([point_mass]), TIGHT, TIGHT, jacobian=True)
    assert abs(s.state[1] - point_mass) < 1e-12
    assert abs(s.jacobian[1, 1] - math.cos(0.6) ** 2) < 1e-12


@pytest.mark.parametrize("n,slope,r", GYRATION_CASES)
def test_gyration_swing_conserves_energy(n, slope, r):
    w = wheel(n, slope, r)
    a, w0 = w.half_angle, w.rolling_rate()
    tr = w.simulate(w.lift([w0]), steps=1, rtol=1e-12, atol=1e-12, dt=0.01)
    assert tr.status == "ok", tr.reason
    th, rate = tr.states[:, 0], tr.states[:, 1]
    # kinetic energy about the contact plus the hub's height
    energy = 0.5 * (1 + r * r) * rate**2 + np.cos(th - slope)
    swing = tr.times < tr.event_times[0]
    assert swing.sum() > 10
    last = np.flatnonzero(tr.times == tr.event_times[0])
    # the row just before the landing belongs to the swing; the one after does not
    swing[last[0]] = True
    assert th[last[0]] == pytest.approx(-a, abs=1e-12)
    drift = np.max(np.abs(energy[swing] - energy[0]))
    assert drift < 5e-11
    # the landing loses the kinetic energy the slope gave: 2 sin(a) sin(slope)
    before, after = last[0], last[-1]
    lost = 0.5 * (1 + r * r) * (rate[before] ** 2 - rate[after] ** 2)
    assert lost == pytest.approx(2 * math.sin(a) * math.sin(slope), rel=1e-10)


def momentum_about(theta, rate, contact, r, point):
    """Angular momentum of the wheel about ``point`` from the hub's position
    and velocity, the stance spoke's tip at ``contact``."""
    hub = np.asarray(contact) + np.array([-math.sin(theta), math.cos(theta)])
    v = np.array([-math.cos(theta), -math.sin(theta)]) * rate
    rel = hub - np.asarray(point)
    return rel[0] * v[1] - rel[1] * v[0] + r * r * rate


@pytest.mark.parametrize("n,slope,r", GYRATION_CASES)
def test_gyration_landing_conserves_momentum_about_the_new_contact(n, slope, r):
    w = wheel(n, slope, r)
    a = w.half_angle
    for w0 in (w.rolling_rate(), 2 * w.rolling_rate()):
        s = w.stride(w.lift([w0]), 1e-12, 1e-12)
        th, rate = s.before_impact
        assert th == pytest.approx(-a, abs=1e-12)
        hub = np.array([-math.sin(th), math.cos(th)])
        # the landing spoke, 2a ahead of the stance spoke, has its tip on the slope
        new = hub + np.array([math.sin(th + 2 * a), -math.cos(th + 2 * a)])
        assert abs(new[1]) < 1e-12 and new[0] == pytest.approx(2 * math.sin(a), abs=1e-12)
        before = momentum_about(th, rate, (0.0, 0.0), r, new)
        after = momentum_about(s.state[0], s.state[1], new, r, new)
        assert after == pytest.approx(before, rel=1e-14, abs=0)
        assert abs(s.state[1]) < abs(rate)


def test_large_gyration_map_slope_tends_to_one():
    gaps = []
    for r in (1.0, 10.0, 100.0, 1000.0):
        w = pw.RimlessWheel(0.1, math.pi / 8, gyration=r)
        g = pw.find_gait(w, "rolling", rtol=TIGHT, atol=TIGHT, tol=1e-13)
        lam = g.section_eigenvalues[0].real
        assert abs(lam - w.map_slope()) < 1e-12
        gaps.append(1 - lam)
        assert 0 < gaps[-1] < 4 / (1 + r * r)
    assert np.all(np.diff(gaps) < 0)
    assert gaps[-1] < 1e-5
    # and the closed forms stay finite for a huge one
    huge = pw.RimlessWheel(0.1, math.pi / 8, gyration=1e100)
    assert huge.map_slope() == 1.0
    assert huge.rolling_rate() == pytest.approx(-math.sqrt(math.sin(0.1) / math.sin(math.pi / 8)))


H = 1e-5


@pytest.mark.parametrize(
    "half,slope,r,rate",
    [
        (0.3, 0.1, 0.0, -0.8),
        (0.3, 0.1, 0.5, -0.8),
        (math.pi / 6, 0.2, 1.5, -0.6),
        (0.4, 0.0, 0.0, -1.0),  # slope 0
        (0.4, 0.0, 0.8, -1.0),
        (0.25, 0.25, 0.0, -0.5),  # starts at the top: sin(theta - slope) = 0
        (0.25, 0.25, 0.6, -0.5),
    ],
)
def test_gyration_stride_jacobian_equals_central_differences(half, slope, r, rate):
    # at the lifted section state: theta = alpha exactly, both spokes on the
    # ground, symmetric about the slope normal (the landing guard's mirror)
    w = pw.RimlessWheel(slope, half, gyration=r)
    x = w.lift([rate])
    assert x[0] == half
    s = w.stride(x, 1e-12, 1e-12, jacobian=True)
    assert s.ok
    fd = np.empty((2, 2))
    fd_t = np.empty(2)
    for j in range(2):
        e = np.zeros(2)
        e[j] = H
        p, m = w.stride(x + e, 1e-12, 1e-12), w.stride(x - e, 1e-12, 1e-12)
        fd[:, j] = (p.state - m.state) / (2 * H)
        fd_t[j] = (p.period - m.period) / (2 * H)
    np.testing.assert_allclose(s.jacobian, fd, rtol=0, atol=1e-6)
    np.testing.assert_allclose(
        s.period_gradient, fd_t, rtol=0, atol=1e-6 * max(1, np.max(np.abs(fd_t)))
    )
    # theta+ = alpha whatever the start: the first row is zero
    assert np.all(np.abs(s.jacobian[0]) < 1e-9)


def test_find_gait_with_default_arguments_and_gyration():
    w = pw.RimlessWheel(gyration=0.5)
    g = pw.find_gait(w)
    _, _, w_star = closed_form(w.half_angle, w.slope, 0.5)
    assert g.state[1] == pytest.approx(w_star, abs=1e-10)
    assert g.section_eigenvalues[0].real == pytest.approx(w.map_slope(), abs=1e-9)
    assert g.stable


@pytest.mark.parametrize(
    "bad", [-0.1, -1e-300, math.nan, math.inf, -math.inf, 1e200, "x", True, None]
)
def test_bad_gyration_is_refused_naming_it(bad):
    with pytest.raises(ValueError, match="gyration"):
        pw.RimlessWheel(0.1, 0.3, gyration=bad)
    with pytest.raises(ValueError, match="gyration"):
        pw.RimlessWheel(0.1, 0.3).replace(gyration=bad)


@pytest.mark.parametrize("bad", [-0.1, math.nan, math.inf, 1e200])
def test_the_engine_refuses_bad_gyration_itself(bad):
    from passivewalk import _core

    with pytest.raises(ValueError, match="gyration"):
        _core.Engine.rimless(0.1, 0.3, bad)


def test_gyration_round_trips_through_files(tmp_path):
    import pickle

    w = pw.RimlessWheel(0.1, math.pi / 8, gyration=0.5)
    assert w.replace(gyration=0.75).gyration == 0.75
    assert w.replace(gyration=0.75).rolling_rate() == pytest.approx(
        closed_form(math.pi / 8, 0.1, 0.75)[2], abs=1e-14
    )
    text = w.to_toml()
    assert "gyration = 0.5" in text and "radius of gyration" in text
    path = tmp_path / "wheel.toml"
    path.write_text(text)
    back = pw.load_model(path)
    assert back == w and back.gyration == 0.5
    assert pickle.loads(pickle.dumps(w)) == w
    g = pw.find_gait(w)
    h = pw.load(g.save(tmp_path / "gait.json"))
    assert h.model == w and h.model.params["gyration"] == 0.5
    # a model file from before the parameter existed is a point-mass hub
    path.write_text("\n".join(line for line in text.splitlines() if "gyration" not in line))
    assert pw.load_model(path).gyration == 0.0
    path.write_text(text.replace("gyration = 0.5", "gyration = -0.5"))
    with pytest.raises(ValueError, match="gyration"):
        pw.load_model(path)


def test_gyration_has_a_unit_and_is_a_continuous_parameter():
    from passivewalk.params import continuous_params
    from passivewalk.plotstyle import describe_model, param_label

    w = pw.RimlessWheel(gyration=0.5)
    assert param_label(w, "gyration") == "gyration [l]"
    assert "gyration" in continuous_params(w)
    assert "gyration 0.5" in describe_model(w)
    assert "gyration" not in describe_model(pw.RimlessWheel())
