"""The 3-D rimless wheel (Coleman, Chatterjee and Ruina 1997) as a description
(``examples/walkers/rimless_3d.toml``, ``pw.rimless_wheel_3d``): straight
downhill it rolls as the planar ``pw.RimlessWheel`` with the same gyration
(closed form, to 1e-12); its steady rolling is one of a family (an eigenvalue
1: it rolls steadily across the slope too), and its stability follows the
paper's findings: stable above a least slope that falls as spokes are added,
neutral (|lambda| -> 1) as the spokes become a disk."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

import passivewalk as pw

FILE = Path(__file__).resolve().parents[1] / "examples" / "walkers" / "rimless_3d.toml"
TIGHT = {"rtol": 1e-13, "atol": 1e-13, "tol": 1e-13}


def lateral(gait: pw.Gait) -> float:
    """The largest |eigenvalue| but the heading family's 1."""
    ev = np.asarray(gait.eigenvalues)
    i = int(np.argmin(np.abs(ev - 1.0)))
    return float(np.max(np.abs(np.delete(ev, i))))


def test_the_example_file_rolls_as_the_planar_wheel() -> None:
    wheel = pw.load_model(FILE)
    assert wheel.reference_gait is None, "the file gives no gait: the search finds it"
    gait = pw.find_gait(wheel, **TIGHT)
    planar = pw.RimlessWheel(slope=0.2, half_angle=math.pi / 8, gyration=0.6)
    heading, bank, heading_rate, bank_rate, rate = wheel.project(gait.state)
    assert abs(rate - planar.rolling_rate()) < 1e-12
    assert max(abs(heading), abs(bank), abs(heading_rate), abs(bank_rate)) < 1e-14
    # the pitch just after the impact: the two tips on the slope
    assert abs(gait.state[2] - math.pi / 8) < 1e-14
    ev = np.asarray(gait.eigenvalues)
    # the pitch rate's eigenvalue is the planar map's slope, eta^2 ...
    assert np.min(np.abs(ev - planar.map_slope())) < 1e-8
    # ... and the heading's is 1: the wheel rolls steadily at any heading
    assert np.min(np.abs(ev - 1.0)) < 1e-8
    assert lateral(gait) < 1.0, "stable at this slope (the paper: above a least slope)"
    # the file is the function's wheel, written out
    made = pw.rimless_wheel_3d(8, 0.2, 0.6)
    assert wheel.description == made.description


@pytest.mark.parametrize("spokes", [5, 12])
def test_the_planar_wheel_is_the_3d_wheel_at_other_sizes(spokes: int) -> None:
    for slope, r in [(0.05, 1.0), (0.3, 0.4)]:
        wheel = pw.rimless_wheel_3d(spokes, slope, r)
        planar = pw.RimlessWheel(slope=slope, half_angle=math.pi / spokes, gyration=r)
        z = np.array([0.0, 0.0, 0.0, 0.0, 1.2 * planar.rolling_rate()])
        step = wheel.stride(wheel.lift(z), rtol=1e-13, atol=1e-13)
        flat = planar.stride(planar.lift(z[4:]), rtol=1e-13, atol=1e-13)
        if flat.status != "ok":
            assert step.status == flat.status
            continue
        assert step.status == "ok"
        assert abs(wheel.project(step.state)[4] - flat.state[1]) < 1e-12
        assert abs(step.period - flat.period) < 1e-10


@pytest.mark.parametrize("guess", [[0.3, 0.0, 0.0, 0.0, -0.6], [0.05, 0.02, 0.0, 0.0, -0.5]])
def test_steady_rolling_across_the_slope(guess: list[float]) -> None:
    """The family the paper names: from a guess turned across the slope the
    search finds a steady rolling at a heading: the wheel's plane vertical
    (tan bank = -tan(slope) sin(heading)), it rolls as the planar wheel on
    the line of the slope along its heading, sin(slope') = sin(slope)
    cos(heading)."""
    wheel = pw.rimless_wheel_3d(8, 0.2, 0.6)
    gait = pw.find_gait(wheel, guess=guess, **TIGHT)
    heading, bank, heading_rate, bank_rate, rate = wheel.project(gait.state)
    assert abs(heading) > 0.05 and abs(bank) > 1e-3
    assert abs(heading_rate) < 1e-10 and abs(bank_rate) < 1e-10
    assert abs(bank + math.atan(math.tan(0.2) * math.sin(heading))) < 1e-10
    along = math.asin(math.sin(0.2) * math.cos(heading))
    planar = pw.RimlessWheel(slope=along, half_angle=math.pi / 8, gyration=0.6)
    assert abs(rate - planar.rolling_rate()) < 1e-10
    # a fixed point: one more stride returns to it
    again = wheel.stride(gait.state, rtol=1e-13, atol=1e-13)
    assert np.max(np.abs(wheel.project(again.state) - wheel.project(gait.state))) < 1e-11
    assert np.min(np.abs(np.asarray(gait.eigenvalues) - 1.0)) < 1e-7
    # it rolls slower than straight downhill: less of the slope along it
    straight = pw.find_gait(wheel, **TIGHT)
    assert abs(rate) < abs(wheel.project(straight.state)[4])


def test_stability_against_spokes_and_slope() -> None:
    """The paper's findings: at a slope too small the lean grows (unstable);
    more spokes lower the least stable slope; and as the spokes become a
    disk the steady rolling becomes neutral (|lambda| -> 1)."""
    found = {
        (n, s): lateral(pw.find_gait(pw.rimless_wheel_3d(n, s, 0.6)))
        for n in (8, 12, 20, 40)
        for s in (0.1, 0.3)
    }
    assert found[8, 0.1] > 1.0 and found[8, 0.3] < 1.0
    assert found[12, 0.1] > 1.0 and found[20, 0.1] < 1.0
    at_03 = [found[n, 0.3] for n in (8, 12, 20, 40)]
    assert all(a < b < 1.0 for a, b in zip(at_03, at_03[1:], strict=False)), at_03
    assert 1.0 - at_03[-1] < 2e-3


def test_bad_wheels_name_the_argument() -> None:
    for kwargs, name in [
        ({"spokes": 4}, "spokes"),
        ({"spokes": 2.5}, "spokes"),
        ({"gyration": 0.0}, "gyration"),
        ({"slope": math.nan}, "slope"),
    ]:
        with pytest.raises(ValueError, match=name):
            pw.rimless_wheel_3d(**kwargs)


def test_continuation_holds_the_family_and_follows_the_closed_form() -> None:
    """Continuation in the slope on a family (J - I singular all along) keeps
    rolling straight downhill: every point is the planar closed form, no
    spurious folds; stability leaves the heading's eigenvalue 1 out."""
    wheel = pw.rimless_wheel_3d(8, 0.15, 0.6)
    gait = pw.find_gait(wheel)
    assert gait.family == 1
    branch = pw.continuation(wheel, gait, "slope", stop=0.3)
    assert branch.end_reason == "reached stop"
    # the lean mode turns stable through +1 while the branch goes on: a
    # branch point (symmetry breaking), not a fold
    assert branch.period_doublings == []
    assert [f.kind for f in branch.folds] == ["branch point"]
    at = branch.folds[0]
    assert 0.15 < at.value < 0.3
    lam = np.sort(np.abs(np.asarray(at.eigenvalues) - 1.0))
    # (a double eigenvalue 1 there: the family's and the lean mode's)
    assert lam[1] < 1e-6
    for value, state, stable in zip(branch.values, branch.states, branch.stable, strict=True):
        z = wheel.replace(slope=float(value)).project(state)
        assert np.max(np.abs(z[:4])) < 1e-12
        planar = pw.RimlessWheel(slope=float(value), half_angle=math.pi / 8, gyration=0.6)
        assert abs(z[4] - planar.rolling_rate()) < 1e-9
        lam = lateral(pw.find_gait(wheel.replace(slope=float(value)), state))
        assert stable == (lam < 1.0)
    # it crosses into stable rolling on the way (0.224 rad for 8 spokes)
    assert not branch.stable[0] and branch.stable[-1]


def test_optimize_stability_leaves_the_family_out() -> None:
    """Minimizing the largest eigenvalue modulus: the heading's 1 (no
    parameter moves it) is left out, so the slope climbs into stable rolling."""
    wheel = pw.rimless_wheel_3d(8, 0.1, 0.6)
    gait = pw.find_gait(wheel)
    best = pw.optimize_stability(wheel, gait, ["slope"], bounds={"slope": (0.05, 0.4)}, max_iter=8)
    assert best.params["slope"] > 0.2
    assert best.max_abs_eigenvalue < 1.0 and best.stable
    assert abs(best.max_abs_eigenvalue - lateral(best.gait)) < 1e-9
    value, grad = pw.stability_gradient(wheel, gait, ["slope"])
    assert abs(value - lateral(gait)) < 1e-9 and grad[0] < 0


def test_parameter_study_and_search_leave_the_family_out() -> None:
    """z1 of a parameter study and the search's moduli are the lean and
    pitch modes', not the heading's 1."""
    wheel = pw.rimless_wheel_3d(8, 0.2, 0.6)
    gait = pw.find_gait(wheel)
    # (linspace gives 0.19999999999999998 for the model's 0.2: not a spacing)
    study = pw.parameter_study(wheel, gait, "slope", np.linspace(0.15, 0.3, 4))
    for value, z1 in zip(study.values, study.z1, strict=True):
        assert abs(z1 - lateral(pw.find_gait(wheel.replace(slope=float(value))))) < 1e-8
    assert study.z1[0] > 1.0 > study.z1[-1]
    found = pw.search_stable_gaits(wheel, gait, {"slope": (0.15, 0.35)}, 4, refine=0)
    ok = np.nonzero(np.isfinite(found.max_abs_eigenvalue))[0]
    assert ok.size
    for i in ok:
        here = pw.find_gait(wheel.replace(slope=float(found.samples[i, 0])))
        assert abs(found.max_abs_eigenvalue[i] - lateral(here)) < 1e-7


def test_basin_of_a_family_counts_any_gait_of_it() -> None:
    """Started turned (heading) and with a bank rate, the wheel settles on a
    steady rolling at another heading: converged, a gait of the family."""
    wheel = pw.rimless_wheel_3d(8, 0.3, 0.6)
    gait = pw.find_gait(wheel)
    b = pw.basin(wheel, gait, ("heading", "bank_rate"), ((-0.01, 0.01), (-0.01, 0.01)), 4, 300)
    assert b.fraction("converged") == 1.0
    # a turned start ends rolling steadily at another heading, not downhill
    start = wheel.project(gait.state)
    start[0] = 0.01
    x = wheel.lift(start)
    for _ in range(400):
        x = wheel.stride(x).state
    heading, bank = wheel.project(x)[:2]
    assert np.max(np.abs(wheel.project(wheel.stride(x).state) - wheel.project(x))) < 1e-8
    assert abs(heading) > 1e-3
    assert abs(bank + math.atan(math.tan(0.3) * math.sin(heading))) < 1e-8
