"""Strobes and animations put the walker where it is: the stance foot moves
on only at heelstrikes, never at a kneestrike or at a guard crossing that a
multiple-swing step passes through."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import pytest  # noqa: E402

import passivewalk as pw  # noqa: E402
from passivewalk import plotting  # noqa: E402


def _world(place: plotting._Placement, i: int, p: np.ndarray) -> np.ndarray:
    return plotting._rotate(np.asarray(p) + place.origin(i), place.model.slope)


def _heelstrike_rows(traj: pw.Trajectory) -> list[int]:
    """The sample just before each step's heelstrike: the first sample at the
    event time that ends the step (the cumulative step period)."""
    ends = traj.times[0] + np.cumsum(traj.periods)
    ev = np.asarray(traj.event_times)
    te = [ev[np.argmin(np.abs(ev - e))] for e in ends]
    return [int(np.nonzero(traj.times == x)[0][0]) for x in te]


@pytest.fixture(scope="module")
def kneed_walk():
    m = pw.Walker2D.mcgeer_kneed()
    g = pw.find_gait(m, "reference")
    traj = m.simulate(g.state, steps=3, dt=0.01)
    assert "kneestrike" in traj.event_kinds
    return m, g, traj


def test_kneed_stance_contact_moves_only_at_heelstrikes(kneed_walk):
    m, g, traj = kneed_walk
    place = plotting._Placement(traj)
    n = len(traj.times)
    stance = np.array([_world(place, i, m.points(traj.states[i])[3]) for i in range(n)])
    swing = np.array([_world(place, i, m.points(traj.states[i])[4]) for i in range(n)])
    hs = _heelstrike_rows(traj)
    assert len(hs) == 3
    jumps = np.hypot(*np.diff(stance, axis=0).T)
    # within a step the round foot only rolls: a few thousandths per sample
    # (the placement that counted kneestrikes as steps jumped 0.3 leg lengths)
    within = np.ones(n - 1, dtype=bool)
    within[hs] = False
    assert jumps[within].max() < 0.01
    # at a heelstrike the new stance contact is where the swing foot landed
    for i in hs[:-1] + ([hs[-1]] if hs[-1] + 1 < n else []):
        np.testing.assert_allclose(stance[i + 1], swing[i], atol=1e-9)
    # over three steps the walker advances by three step lengths
    advance = stance[-1] - stance[0]
    assert np.hypot(*advance) == pytest.approx(3 * g.step_length, rel=1e-3)


def test_kneed_step_index_counts_heelstrikes_not_kneestrikes(kneed_walk):
    _, _, traj = kneed_walk
    place = plotting._Placement(traj)
    knee = traj.event_times[list(traj.event_kinds).index("kneestrike")]
    rows = np.nonzero(traj.times == knee)[0]
    assert len(rows) >= 2 and {place.step_index(int(i)) for i in rows} == {0}
    # of the samples at a heelstrike only the first (before the impact) is
    # the old step's; the legs have swapped in the others
    hs = _heelstrike_rows(traj)
    at = np.nonzero(traj.times == traj.times[hs[0]])[0]
    assert len(at) == 3
    assert [place.step_index(int(i)) for i in at] == [0, 1, 1]


def test_multiple_swing_step_is_one_step():
    two = pw.find_gait(pw.Simplest(1e-5), "short", swings=2)
    traj = two.model.simulate(two.state, steps=2, dt=0.05)
    # the first guard crossing is recorded as an event but does not end the step
    assert len(traj.event_times) == 4 and traj.steps == 2
    place = plotting._Placement(traj)
    n = len(traj.times)
    feet = np.array([place.lines(i)[0][0][0] for i in range(n)])  # stance foot
    moved = np.nonzero(np.hypot(*np.diff(feet, axis=0).T) > 1e-12)[0]
    assert list(moved) == _heelstrike_rows(traj)


def test_3d_stance_disk_moves_only_at_heelstrikes():
    from passivewalk.plotting3d import _Placement3D

    m = pw.Walker3D.mcgeer()
    g = pw.find_gait(m, "reference")
    traj = m.simulate(g.state, steps=3, dt=0.05)
    place = _Placement3D(traj)
    n = len(traj.times)
    stance = np.array([place.skeleton(i)["stance"][0] for i in range(n)])
    swing = np.array([place.skeleton(i)["swing"][0] for i in range(n)])
    hs = _heelstrike_rows(traj)
    jumps = np.linalg.norm(np.diff(stance, axis=0), axis=1)
    within = np.ones(n - 1, dtype=bool)
    within[hs] = False
    assert jumps[within].max() < 0.02
    for i in hs:
        if i + 1 < n:
            # the sample after the impact is drawn in the new step, on the new foot
            np.testing.assert_allclose(stance[i + 1], swing[i], atol=1e-9)
            assert place.step[i + 1] == place.step[i] + 1
