"""Strobes and animations put the walker where it is: the stance foot moves
on only at heelstrikes, never at a kneestrike or at a guard crossing that a
multiple-swing step passes through."""

from pathlib import Path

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


def test_described_3d_bodies_drawn_where_the_engine_puts_them():
    """A described 3-D walker's strobe computes each body's frame from its
    angles: its named points there are the engine's (hip spacing, disk feet,
    mirrored steps), the stance contact stays put within a step and the next
    step starts where the landing foot touched down."""
    from passivewalk.plotting3d import _DescribedPlacement3D

    root = Path(__file__).resolve().parents[1]
    m = pw.load_model(root / "examples" / "walkers" / "mcgeer_3d.toml")
    g = pw.find_gait(m)
    traj = m.simulate(g.state, steps=3, dt=0.05)
    place = _DescribedPlacement3D(traj)
    d = m.description
    names = [b["name"] for b in d["bodies"]]
    for i in range(0, len(traj.times), 7):
        x = traj.states[i]
        rot, origin = place.frames(x)
        for p in d["points"]:
            j = names.index(p["body"])
            mine = origin[j] + rot[j] @ np.asarray(p["local"])
            np.testing.assert_allclose(mine, m.point(x, p["name"]), atol=1e-12)
    # the footprints: each the landing foot's contact of the step before
    hs = _heelstrike_rows(traj)
    for k, i in enumerate(hs[: len(place.footprints) - 1]):
        land = place.world(k, m.contact_point(traj.states[i], "swing_foot"))
        np.testing.assert_allclose(place.footprints[k + 1], land, atol=1e-9)
    # the legs keep their colours: the roles swap every step
    assert place.physical[1] == [1, 0] and place.physical[2] == [0, 1]


def test_rimless_wheel_3d_rolls_a_spoke_length_chord_a_step():
    from passivewalk.plotting3d import _DescribedPlacement3D, plot_strobe_3d

    w = pw.rimless_wheel_3d(8, 0.2, 0.6)
    g = pw.find_gait(w)
    traj = w.simulate(g.state, steps=3, dt=0.1)
    place = _DescribedPlacement3D(traj)
    f = np.array(place.footprints)
    np.testing.assert_allclose(np.diff(f[:, 0]), 2 * np.sin(np.pi / 8), atol=1e-9)
    np.testing.assert_allclose(f[:, 1:], 0.0, atol=1e-12)
    ax = plot_strobe_3d(traj, frames=8)
    assert ax.get_legend() is not None
    import matplotlib.pyplot as plt

    plt.close("all")
