"""Events by id: a walker lists its kinds of event (``event_names``), each
event of a step or a walk carries its kind's index there, and the package
finds heelstrikes and kneestrikes by id, so that a described walker whose
guards have other names still has its heelstrikes found."""

from __future__ import annotations

import copy

import numpy as np
import pytest

import passivewalk as pw


def test_event_ids_name_the_events() -> None:
    m = pw.Walker2D.mcgeer_kneed()
    g = pw.find_gait(m, "reference")
    names = m.event_names
    assert len(set(names)) == len(names) and "heelstrike" in names and "kneestrike" in names
    traj = m.simulate(g.state, steps=2)
    assert [names[i] for i in traj.event_ids] == list(traj.event_kinds)
    hs = traj.event_indices("heelstrike")
    assert len(hs) == 2 and all(traj.event_kinds[i] == "heelstrike" for i in hs)
    # a straight walker has no kneestrikes: none found, no error
    c = pw.Walker2D.compass_goswami()
    tc = c.simulate(pw.find_gait(c, "reference").state, steps=1)
    assert tc.event_indices("kneestrike").size == 0
    step = m.stride(g.state)
    assert [names[i] for i in step.event_ids] == [k for _, k in step.events]
    assert m.event_id("heelstrike") == names.index("heelstrike")
    with pytest.raises(ValueError, match="kind: Walker2D has no 'toestrike' events"):
        m.event_id("toestrike")


def test_ids_survive_a_file_and_fall_back_to_names_without_them(tmp_path) -> None:
    m = pw.Walker2D.mcgeer_kneed()
    traj = m.simulate(pw.find_gait(m, "reference").state, steps=1)
    traj.save(tmp_path / "walk.npz")
    back = pw.load(tmp_path / "walk.npz")
    np.testing.assert_array_equal(back.event_ids, traj.event_ids)
    np.testing.assert_array_equal(
        back.event_indices("kneestrike"), traj.event_indices("kneestrike")
    )
    # a file of an earlier release has no ids: the kinds by name
    old = pw.results.Trajectory(**{**traj.__dict__, "event_ids": np.zeros(0, dtype=np.int64)})
    np.testing.assert_array_equal(old.event_indices("heelstrike"), traj.event_indices("heelstrike"))


def test_a_described_walker_reports_its_own_event_names() -> None:
    d = pw.Walker2D.mcgeer_kneed().describe()
    desc = copy.deepcopy(d.description)
    for mode in desc["modes"]:
        for guard in mode["guards"]:
            guard["name"] = guard["name"].replace("heelstrike", "touchdown")
    w = pw.DescribedWalker(desc)
    assert "touchdown" in w.event_names and "heelstrike" not in w.event_names
    g = pw.find_gait(w, d.reference_gait)
    traj = w.simulate(g.state, steps=1)
    (i,) = traj.event_indices("touchdown")
    assert traj.event_kinds[i] == "touchdown" and traj.event_ids[i] == w.event_id("touchdown")
    # the same walker as the original, event for event
    t0 = d.simulate(pw.find_gait(d, d.reference_gait).state, steps=1)
    np.testing.assert_allclose(traj.event_times, t0.event_times, rtol=1e-12)
    np.testing.assert_array_equal(traj.event_ids, t0.event_ids)
