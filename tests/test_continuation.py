"""Continuation of the simplest walker's gaits in slope: period doubling,
branch switching, and agreement with find_gait."""

import numpy as np
import pytest

import passivewalk as pw

# converged value of the long-period gait's first period doubling (Garcia 1998 / thesis ch. 3: ~0.0151)
PD1 = 0.0150884379


@pytest.fixture(scope="module")
def long_up():
    m = pw.Simplest(0.009)
    return pw.continuation(m, pw.find_gait(m, "long"), "slope", stop=0.0165, step=2e-3)


def test_first_period_doubling_of_the_long_gait(long_up):
    b = long_up
    assert b.end_reason == "reached stop" and b.values[-1] == pytest.approx(0.0165, abs=1e-15)
    assert len(b.period_doublings) == 1 and b.folds == []
    pd = b.period_doublings[0]
    assert abs(pd.value - 0.0151) < 5e-4
    assert abs(pd.value - PD1) < 1e-5
    # an eigenvalue of -1 there, and the branch is stable before and unstable after
    assert np.min(np.abs(pd.eigenvalues + 1)) < 1e-7
    assert np.all(b.stable[b.values < pd.value]) and not np.any(b.stable[b.values > pd.value])
    # located independently of the step size
    m = pw.Simplest(0.009)
    fine = pw.continuation(m, pw.find_gait(m, "long"), "slope", stop=0.016, step=5e-4)
    assert abs(fine.period_doublings[0].value - pd.value) < 1e-9


def test_branch_points_are_find_gait_fixed_points(long_up):
    b = long_up
    for i in (1, len(b) // 2, len(b) - 1):
        g = pw.find_gait(pw.Simplest(float(b.values[i])), "long")
        np.testing.assert_allclose(b.states[i], g.state, atol=1e-9)
        assert b.periods[i] == pytest.approx(g.period, abs=1e-9)
        np.testing.assert_allclose(b.eigenvalues[i], g.section_eigenvalues, atol=1e-7)


def test_period_two_branch_is_born_at_the_period_doubling_and_stable_at_0_017(long_up):
    b2 = long_up.switch(long_up.period_doublings[0], stop=0.0172)
    assert b2.strides == 2 and b2.end_reason == "reached stop"
    assert b2.values[0] > PD1
    i = int(np.argmin(np.abs(b2.values - 0.017)))
    g = pw.find_gait(pw.Simplest(0.017), b2.states[i], period=2)
    assert g.stable and g.strides == 2
    # a genuine limp: the two steps differ (not the period-one gait twice)
    assert g.cycle_states is not None
    assert abs(g.cycle_states[0][0] - g.cycle_states[1][0]) > 1e-3
    assert abs(g.step_periods[0] - g.step_periods[1]) > 1e-3
    # and the period-one gait there is unstable
    assert not pw.find_gait(pw.Simplest(0.017), "long").stable


@pytest.mark.parametrize("name", ["long", "short"])
def test_both_families_continue_down_to_slope_1e_5(name):
    m = pw.Simplest(0.009)
    b = pw.continuation(m, pw.find_gait(m, name), "slope", stop=1e-5, step=2e-3)
    assert b.end_reason == "reached stop" and b.values[-1] == pytest.approx(1e-5, rel=1e-12)
    assert b.folds == [] and b.period_doublings == []
    # small-slope asymptotics: theta* ~ C1 gamma^(1/3) + C2 gamma
    c1, c2 = {"long": (0.970956, -0.270837), "short": (0.943976, -0.264561)}[name]
    g = 1e-5
    assert b.states[-1][0] == pytest.approx(c1 * g ** (1 / 3) + c2 * g, rel=2e-3)
    ref = pw.find_gait(pw.Simplest(1e-5), b.states[-1])
    np.testing.assert_allclose(b.states[-1], ref.state, atol=1e-9)
    # eigenvalues tend to {1, 0.486...} (long) and {2, 1} (short) as the slope -> 0
    limit = {"long": [1.0, 0.486], "short": [2.0, 1.0]}[name]
    np.testing.assert_allclose(b.eigenvalues[-1].real, limit, atol=0.04)
    if name == "long":
        # the long-period pair turns from complex to real near slope 0.00014
        cx = np.abs(b.eigenvalues[:, 0].imag) > 0
        assert np.all(cx[b.values > 2e-4]) and not np.any(cx[b.values < 1e-4])


def test_bad_input():
    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    with pytest.raises(ValueError, match="param"):
        pw.continuation(m, g, "mass", stop=0.01)
    with pytest.raises(ValueError, match="stop"):
        pw.continuation(m, g, "slope", stop=float("nan"))
    with pytest.raises(ValueError, match="step"):
        pw.continuation(m, g, "slope", stop=0.01, step=-1.0)
    # a gait of another slope is not a fixed point here
    with pytest.raises(ValueError, match="gait: not a fixed point"):
        pw.continuation(pw.Simplest(0.01), g, "slope", stop=0.011)


class FoldMap(pw.Model):
    """A one-dimensional map with a fold: z -> z + p - z^2 (fixed points
    z = +-sqrt(p), meeting at p = 0 where the eigenvalue is +1)."""

    state_names = ("z",)
    section_names = ("z",)

    def __init__(self, p: float = 0.04) -> None:
        self._params = {"p": float(p)}
        self._engine = None

    @property
    def dim(self) -> int:
        return 1

    @property
    def section_dim(self) -> int:
        return 1

    def stride(self, x, rtol=1e-10, atol=1e-10, *, t_max=None, method="dop853", jacobian=False):
        z = float(np.asarray(x)[0])
        p = self._params["p"]
        nxt = np.array([z + p - z * z])
        jac = np.array([[1.0 - 2.0 * z]]) if jacobian else None
        return pw.Step(state=nxt, before_impact=nxt, period=1.0, status="ok", jacobian=jac)

    def lift(self, z):
        return np.asarray(z, dtype=float).copy()

    def project(self, x):
        return np.asarray(x, dtype=float).copy()

    def lift_jacobian(self, z):
        return np.eye(1)

    def project_jacobian(self, x):
        return np.eye(1)

    def kinetic_energy(self, x, mode=0):
        return 0.0

    def step_length(self, before_impact, start=None):
        return 1.0


def test_a_fold_is_located_where_the_eigenvalue_is_plus_one():
    m = FoldMap(0.04)
    g = pw.find_gait(m, np.array([0.19]))
    assert g.state[0] == pytest.approx(0.2, abs=1e-12)
    b = pw.continuation(m, g, "p", stop=-0.01, step=0.02, max_points=40)
    assert b.period_doublings == [] and len(b.folds) == 1
    f = b.folds[0]
    assert abs(f.value) < 1e-10 and abs(f.state[0]) < 1e-5
    assert abs(f.eigenvalues[0] - 1.0) < 1e-5
    # past the fold the branch comes back on the other (unstable) side
    assert b.states[-1][0] < 0 and b.values[-1] > 0 and not b.stable[-1]
    assert np.all(b.stable[b.states[:, 0] > 0.01])


def test_continuation_starts_at_and_stops_at_a_parameter_bound():
    # a hip spring of stiffness 0 is a bound: the parameter derivative is
    # one-sided there, and a branch walking into the bound says so
    walker = pw.Simplest(0.009)
    gait = pw.find_gait(walker, "long")
    up = pw.continuation(walker, gait, "hip_stiffness", stop=0.01, max_points=20)
    assert up.values[-1] >= 0.01 - 1e-12
    # each point is a fixed point of its model
    k = float(up.values[-1])
    g = pw.find_gait(walker.replace(hip_stiffness=k), up.states[-1])
    np.testing.assert_allclose(g.state, up.states[-1], atol=1e-8)
    # the planar walkers' springs cannot be negative
    start = pw.Walker2D.compass_goswami().replace(hip_stiffness=0.5)
    g0 = pw.find_gait(start, pw.find_gait(pw.Walker2D.compass_goswami(), "reference").state)
    down = pw.continuation(start, g0, "hip_stiffness", stop=-1.0, max_points=80)
    assert "bound of hip_stiffness" in down.end_reason
    assert 0.0 <= down.values[-1] < 1e-4
