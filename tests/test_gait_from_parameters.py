"""A gait from parameters alone: ``find_gait(model)`` with no guess, on every
preset at its published slope, on walkers users build, and on random walkers
whose gaits a slow independent scan finds; named guesses that work; Newton at
the precision floor; a homotopy that stops says where."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gait_scan import distinct, random_walker, scan_gaits

import passivewalk as pw

PRESETS = {
    "simplest": lambda: pw.Simplest(0.009),
    "rimless": lambda: pw.RimlessWheel(0.1, math.pi / 8),
    "compass_goswami": pw.Walker2D.compass_goswami,
    "drake-compass": lambda: pw.Walker2D.straight(
        0.0525, pw.Segment(5, 0, 1, 0.5, 0), hip_mass=10, foot_radius=0, gravity=9.81
    ),
    "point_foot": pw.Walker2D.point_foot,
    "mcgeer_straight": pw.Walker2D.mcgeer_straight,
    "mcgeer_kneed": pw.Walker2D.mcgeer_kneed,
    "mcgeer_kneed-released": lambda: pw.Walker2D.mcgeer_kneed(release_swing_knee=True),
    "hsu_chen_kneed": pw.Walker2D.hsu_chen_kneed,
    "garcia_physical-0.036": pw.Walker2D.garcia_physical,
    "garcia_physical-released": lambda: pw.Walker2D.garcia_physical(release_swing_knee=True),
    "garcia_tuned": pw.Walker2D.garcia_tuned,
    "walker3d-mcgeer": pw.Walker3D.mcgeer,
}


@pytest.mark.parametrize("key", sorted(PRESETS))
def test_every_preset_has_a_gait_from_its_parameters_alone(key: str) -> None:
    m = PRESETS[key]()
    g = pw.find_gait(m)
    assert g.residual <= 1e-9
    # a fixed point of the package's own stride, at the search's tolerances
    s = m.stride(g.state, 1e-12, 1e-12)
    assert s.ok and np.max(np.abs(m.project(s.state) - m.project(g.state))) < 1e-9


def test_garcia_physical_at_the_thesis_slope_is_its_pinned_gait() -> None:
    # the state pinned in test_kneed.py (the chosen reading at 0.036); the
    # released heelstrike's largest modulus 0.78434
    g = pw.find_gait(pw.Walker2D.garcia_physical())
    assert g.max_abs_eigenvalue == pytest.approx(0.95816, abs=1e-4)
    r = pw.find_gait(pw.Walker2D.garcia_physical(release_swing_knee=True))
    assert r.max_abs_eigenvalue == pytest.approx(0.78434, abs=1e-4)


@pytest.mark.parametrize(
    "key, slopes",
    [
        ("garcia_physical-0.036", (0.03, 0.05)),
        ("compass_goswami", (0.02, 0.08)),
        ("mcgeer_kneed", (0.03, 0.06)),
        ("simplest", (0.004, 0.015)),
    ],
)
def test_presets_at_other_slopes_of_their_family(key: str, slopes: tuple[float, ...]) -> None:
    for slope in slopes:
        m = PRESETS[key]().replace(slope=slope)
        g = pw.find_gait(m)
        assert g.residual <= 1e-9 and g.period > 0


@pytest.mark.parametrize("key", sorted(PRESETS))
def test_every_named_guess_works(key: str) -> None:
    m = PRESETS[key]()
    names = ["rolling"] if isinstance(m, pw.RimlessWheel) else ["long", "short"]
    if getattr(m, "reference_gait", None) is not None:
        names.append("reference")
    for name in names:
        assert pw.find_gait(m, name).residual <= 1e-9, name


def test_newton_at_the_precision_floor_is_a_success() -> None:
    # the residual cannot be reduced below ~2e-11 at these integration
    # tolerances; tol 1e-11 asks for less, which the strides cannot give
    m = pw.Walker2D.point_foot(beta=1e-7, slope=0.009)
    g = pw.find_gait(m, m.guess())
    assert g.residual < 1e-9
    # but a residual that is not small is still a failure
    with pytest.raises(pw.GaitNotFound):
        pw.find_gait(m, m.guess(), max_iter=1)


def test_a_homotopy_that_stops_says_where() -> None:
    # the lab walker's gaits end in a fold near slope 0.0214 (thesis fig. 4.3
    # walker, docs/kneed-walkers.md): at 0.01 it has none, and every route folds
    m = pw.Walker2D.garcia_physical(slope=0.01)
    with pytest.raises(pw.GaitNotFound) as info:
        pw.find_gait(m)
    assert info.value.reason == "fold"
    assert "% of the way" in info.value.where
    assert "last residual" not in str(info.value)


@pytest.mark.parametrize("kneed", [False, True], ids=["straight", "kneed"])
def test_random_walkers_default_finds_the_scans_gait(kneed: bool) -> None:
    rng = np.random.default_rng(1)
    with_gait = same = 0
    tries = 0
    while with_gait < 50:
        tries += 1
        assert tries < 250, "too few random walkers with gaits"
        m = random_walker(rng, kneed)
        found = scan_gaits(m)
        if not found:
            continue
        with_gait += 1
        try:
            g = pw.find_gait(m)
        except pw.GaitNotFound:
            continue
        same += not distinct(found, g)
    assert same >= 48, f"{same} of {with_gait}"


def test_analyses_with_default_arguments_on_a_walker_a_user_builds() -> None:
    w = pw.Walker2D.straight(0.03, pw.Segment(1, 0.3, 1, 0.4), hip_mass=0.5, foot_radius=0.2)
    g = pw.find_gait(w)
    # continuation with no stop heads for the end of the family's slope range
    b = pw.continuation(w, g, max_points=5)
    assert len(b) == 5 and b.values[-1] > b.values[0]
    # a basin with no ranges: around the gait
    basin = pw.basin(w, g, resolution=4, max_strides=3)
    z = w.project(g.state)
    assert basin.x[0] < z[0] < basin.x[-1] and basin.y[0] < z[1] < basin.y[-1]
    # a controller on an input at its bound says so, naming the argument
    with pytest.raises(ValueError, match="control: hip_stiffness = 0 is at the bound"):
        pw.stabilize(w, g)
    sprung = w.replace(hip_stiffness=0.1)
    ctl = pw.stabilize(sprung, pw.find_gait(sprung))
    assert np.max(np.abs(ctl.closed_loop_eigenvalues)) < 1e-3


def test_a_kneed_walker_without_free_knee_gaits_is_told_where_they_end():
    """A user's kneed walker whose knees cannot be freed at its slope: the
    search frees them on a steeper slope and follows that gait back down;
    the error names the walker where the free-knee family ends (a fold),
    and above that slope the default search finds the gait."""
    seg = pw.Segment
    m = pw.Walker2D(0.02, seg(1.0, 0.15, 0.5, 0.2), seg(0.5, 0.15, 0.5, 0.25), 3.0, 0.1)
    with pytest.raises(pw.GaitNotFound) as info:
        pw.find_gait(m)
    err = info.value
    assert "after freeing the knees (made at slope" in err.where
    end = err.model.slope
    assert m.slope < end < 0.3
    assert err.model.replace(slope=m.slope) == m  # the same walker, steeper
    # on the family's steeper side the search finds the free-knee gait
    g = pw.find_gait(m.replace(slope=end + 0.004))
    assert g.max_abs_eigenvalue < 1.0 and g.step_periods
    # and the locked-knee walker has its gait at the user's slope
    pw.find_gait(m.replace(lock_knees=True))


def test_a_released_knee_detour_is_a_gait_not_found_not_a_value_error():
    """The steeper-slope detour starts from the gait before the change (not
    the state lifted for the released walker): the search ends in a
    GaitNotFound naming where, and the other routes are tried."""
    seg = pw.Segment
    m = pw.Walker2D(
        0.058,
        seg(1.0, 0.15, 0.5, 0.2),
        seg(0.5, 0.15, 0.5, 0.25),
        3.0,
        0.1,
        release_swing_knee=True,
    )
    with pytest.raises(pw.GaitNotFound) as info:
        pw.homotopy.gait_state(m)
    assert info.value.where and info.value.model is not None
