import json

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import cli


def test_gait_json(capsys):
    assert (
        cli.main(["gait", "--model", "simplest", "--slope", "0.01", "--gait", "long", "--json"])
        == 0
    )
    text = capsys.readouterr().out

    def refuse(name):
        raise AssertionError(f"non-standard JSON {name}")

    out = json.loads(text, parse_constant=refuse)  # standard JSON: NaN is null
    g = out["gaits"]["long"]
    assert g["min_foot_clearance"] is None  # no foot clearance for the simplest walker
    ref = pw.find_gait(pw.Simplest(0.01), "long")
    np.testing.assert_allclose(g["state"], ref.state, atol=1e-12)
    assert g["stable"] is True


def test_gait_table_and_bad_slope(capsys):
    assert cli.main(["gait", "--slope", "0.009"]) == 0
    text = capsys.readouterr().out
    assert "long" in text and "short" in text and "4.003864" in text
    assert cli.main(["gait", "--slope", "2.0"]) == 2
    assert "slope" in capsys.readouterr().err


def test_demo_writes_plots(tmp_path, capsys):
    assert cli.main(["demo", "--out", str(tmp_path)]) == 0
    text = capsys.readouterr().out
    assert "0.200310901" in text and "0.193937370" in text
    for name in ("angles_long", "angles_short", "strobe_long", "strobe_short"):
        p = tmp_path / f"{name}.png"
        assert p.exists() and p.stat().st_size > 5000


def test_animation_moves_the_walker_down_the_slope(tmp_path):
    import matplotlib

    matplotlib.use("Agg")
    from PIL import Image

    from passivewalk.plotting import _Placement, animate

    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    traj = m.simulate(g.state, steps=2, dt=0.05)
    path = tmp_path / "walk.gif"
    animate(traj, str(path), fps=10, frames=12)
    with Image.open(path) as im:
        assert im.n_frames == 12
    # the hip advances downhill: along the slope by two step lengths
    place = _Placement(traj)
    hips = np.array([place.lines(i)[1][0] for i in range(len(traj.times))])
    advance = np.hypot(*(hips[-1] - hips[0]))
    assert advance == pytest.approx(2 * g.step_length, rel=1e-6)
    assert hips[-1][0] > hips[0][0] and hips[-1][1] < hips[0][1]


def test_gait_command_on_planar_presets(capsys):
    assert cli.main(["gait", "--model", "compass", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    g = out["gaits"]["reference"]
    # Goswami's compass gait at 3 degrees: eigenvalues -0.19973 +- 0.54448i, 0.13157
    assert abs(g["max_abs_eigenvalue"] - abs(complex(-0.19973, 0.54448))) < 1e-4
    assert cli.main(["gait", "--model", "mcgeer-kneed"]) == 0
    text = capsys.readouterr().out
    assert "Walker2D" in text and "yes" in text
