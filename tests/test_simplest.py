"""The simplest walker against the published gait cycles and the physics."""

import math

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import asymptotics

# Garcia et al. 1998 (docs/models/simplest.md), slope 0.009
PUBLISHED = {
    "long": dict(
        theta=0.200310900544,
        theta_rate=-0.199832473004,
        phi_rate=-0.0158229999,
        period=3.8824637,
        eig=[-0.19010 + 0.55760j, -0.19010 - 0.55760j],
    ),
    "short": dict(
        theta=0.193937369810,
        theta_rate=-0.203866927442,
        phi_rate=-0.0151442609,
        period=3.0961059,
        eig=[4.00386, 0.45959],
    ),
}


@pytest.mark.parametrize("name", ["long", "short"])
def test_gait_cycles_match_the_published_values(gaits, name):
    g, p = gaits[name], PUBLISHED[name]
    assert abs(g.state[0] - p["theta"]) < 1e-9
    assert abs(g.state[1] - p["theta_rate"]) < 1e-9
    assert abs(g.state[2] - 2 * p["theta"]) < 2e-9
    assert abs(g.state[3] - p["phi_rate"]) < 1e-9
    # the published period is printed to 7 decimals
    assert abs(g.period - p["period"]) < 1e-7
    # the published eigenvalues carry five decimals
    np.testing.assert_allclose(g.section_eigenvalues, p["eig"], atol=6e-6)
    # full set: the two non-trivial ones and two zeros from the section constraint
    assert g.eigenvalues.shape == (4,)
    np.testing.assert_allclose(g.eigenvalues[:2], g.section_eigenvalues, atol=1e-9)
    assert np.all(np.abs(g.eigenvalues[2:]) < 1e-9)
    assert g.residual < 1e-11


def test_stability_verdicts(gaits):
    assert gaits["long"].stable and gaits["long"].max_abs_eigenvalue == pytest.approx(
        0.589113, abs=1e-6
    )
    assert not gaits["short"].stable and gaits["short"].max_abs_eigenvalue == pytest.approx(
        4.00386, abs=1e-5
    )


@pytest.mark.parametrize("name", ["long", "short"])
def test_converged_digits_agree_between_methods_and_tolerances(simplest, gaits, name):
    g = gaits[name]
    fd = pw.find_gait(simplest, name, method="fd")
    tight = pw.find_gait(simplest, name, rtol=1e-13, atol=1e-13, tol=1e-13)
    np.testing.assert_allclose(fd.section_eigenvalues, g.section_eigenvalues, atol=1e-7)
    np.testing.assert_allclose(tight.section_eigenvalues, g.section_eigenvalues, atol=1e-8)
    np.testing.assert_allclose(tight.state, g.state, atol=1e-10)
    assert abs(tight.period - g.period) < 1e-8


def test_variational_jacobian_matches_central_differences(simplest):
    x = np.array([0.205, -0.2, 0.405, -0.016])  # off the section and off the cycle
    s = simplest.stride(x, rtol=1e-12, atol=1e-12, jacobian=True)
    assert s.ok
    h = 1e-6
    fd = np.empty((4, 4))
    dT = np.empty(4)
    for i in range(4):
        e = np.zeros(4)
        e[i] = h
        p = simplest.stride(x + e, rtol=1e-12, atol=1e-12)
        m = simplest.stride(x - e, rtol=1e-12, atol=1e-12)
        fd[:, i] = (p.state - m.state) / (2 * h)
        dT[i] = (p.period - m.period) / (2 * h)
    np.testing.assert_allclose(s.jacobian, fd, atol=1e-6)
    np.testing.assert_allclose(s.period_gradient, dT, atol=1e-6)
    # the heelstrike map lands on the section: rank 2
    assert np.linalg.matrix_rank(s.jacobian, tol=1e-8) == 2


def test_stance_energy_is_conserved_through_the_swing(simplest, gaits):
    traj = simplest.simulate(gaits["long"].state, steps=1, rtol=1e-12, atol=1e-12, dt=0.01)
    t_hs = traj.event_times[0]
    swing = traj.states[traj.times < t_hs]
    energy = 0.5 * swing[:, 1] ** 2 + np.cos(swing[:, 0] - simplest.slope)
    assert swing.shape[0] > 300
    assert np.max(np.abs(energy - energy[0])) < 1e-10
    # the model's own energy function says the same
    assert simplest.energy(swing[-1]) == pytest.approx(energy[0], abs=1e-10)


@pytest.mark.parametrize("name", ["long", "short"])
def test_collision_loss_equals_the_work_of_gravity(gaits, name):
    g = gaits[name]
    # M g d sin(slope), with M = g = 1 and d = 2 sin(theta*)
    d = 2 * math.sin(g.state[0])
    assert g.step_length == pytest.approx(d, abs=1e-10)
    assert g.collision_loss == pytest.approx(d * math.sin(0.009), abs=1e-10)
    assert g.cost_of_transport == pytest.approx(math.sin(0.009), rel=1e-8)
    assert g.speed == pytest.approx(d / g.period, rel=1e-12)


def test_period_two_search_returns_the_period_one_cycle_with_squared_eigenvalues(simplest, gaits):
    g2 = pw.find_gait(simplest, gaits["long"].state, period=2)
    np.testing.assert_allclose(g2.state, gaits["long"].state, atol=1e-9)
    np.testing.assert_allclose(
        np.sort_complex(g2.section_eigenvalues),
        np.sort_complex(gaits["long"].section_eigenvalues ** 2),
        atol=1e-8,
    )
    assert g2.period == pytest.approx(2 * gaits["long"].period, abs=1e-9)


def _order(slopes, errors):
    return np.polyfit(np.log(slopes), np.log(errors), 1)[0]


SLOPES = np.array([1e-5, 3e-5, 1e-4, 3e-4, 1e-3])


@pytest.fixture(scope="module")
def small_slope_gaits():
    return {
        name: [pw.find_gait(pw.Simplest(s), name) for s in SLOPES] for name in ("long", "short")
    }


@pytest.mark.parametrize("name", ["long", "short"])
def test_small_slope_formulas_converge_at_the_predicted_order(small_slope_gaits, name):
    c = asymptotics.COEFFICIENTS[name]
    gs = small_slope_gaits[name]
    theta = np.array([g.state[0] for g in gs])
    rate = np.array([g.state[1] for g in gs])
    tau = np.array([g.period for g in gs])
    # leading terms: the remainder is O(slope)
    assert 0.9 < _order(SLOPES, np.abs(theta - c.C1 * SLOPES ** (1 / 3))) < 1.1
    assert 0.9 < _order(SLOPES, np.abs(rate - c.alpha * c.C1 * SLOPES ** (1 / 3))) < 1.1
    # step period: tau0 leaves O(slope^(2/3)), tau0 + tau1 slope^(2/3) leaves O(slope^(4/3))
    assert 0.6 < _order(SLOPES, np.abs(tau - c.tau0)) < 0.75
    assert 1.15 < _order(SLOPES, np.abs(tau - c.tau0 - c.tau1 * SLOPES ** (2 / 3))) < 1.7
    # the full formulas are closer than the leading terms at every slope
    assert np.all(
        np.abs(theta - asymptotics.stance_angle(SLOPES, name))
        < np.abs(theta - c.C1 * SLOPES ** (1 / 3))
    )
    assert np.all(np.abs(tau - asymptotics.step_period(SLOPES, name)) < 0.2 * np.abs(tau - c.tau0))


def test_short_gait_two_term_formula_is_order_five_thirds(small_slope_gaits):
    theta = np.array([g.state[0] for g in small_slope_gaits["short"]])
    err = np.abs(theta - asymptotics.stance_angle(SLOPES, "short"))
    assert 1.45 < _order(SLOPES, err) < 1.85


def test_zero_slope_step_period_conditions():
    assert asymptotics.long_tau0() == pytest.approx(3.812092, abs=2e-6)
    assert abs(asymptotics.tau0_equation(math.pi)) < 1e-12
    assert asymptotics.alpha(math.pi) == pytest.approx(-1.090331, abs=1e-6)
    assert asymptotics.alpha(asymptotics.long_tau0()) == pytest.approx(-1.045203, abs=1e-6)


def test_strides_batch_is_identical_to_row_by_row(simplest, gaits):
    rng = np.random.default_rng(1)
    base = gaits["long"].state
    X = base + rng.normal(scale=0.01, size=(64, 4))
    X[5] = [0.2, -0.01, 0.4, 0.0]  # too slow: falls back
    batch = simplest.strides(X)
    one = simplest.strides(X, threads=1)
    assert np.array_equal(batch.states, one.states, equal_nan=True)
    for i, x in enumerate(X):
        s = simplest.stride(x)
        assert batch.status[i] == s.status
        assert np.array_equal(batch.states[i], s.state)
        assert batch.periods[i] == s.period
    assert batch.status[5] == "fell"


def test_a_walker_that_is_too_slow_falls_with_a_status(simplest):
    s = simplest.stride([0.2, -0.01, 0.4, 0.0])
    assert s.status == "fell" and s.fell and "slope" in s.reason


def test_guess_that_falls_raises_gait_not_found(simplest):
    with pytest.raises(pw.GaitNotFound) as info:
        pw.find_gait(simplest, [0.2, -0.01])
    assert info.value.reason == "fell"


def test_no_root_at_the_start_of_the_step(simplest, gaits):
    # the state starts on the heelstrike surface; the only event is the next heelstrike
    s = simplest.stride(gaits["long"].state)
    assert [k for _, k in s.events] == ["heelstrike"]
    assert s.period > 3.0
