"""The command line starts every analysis from the parameters alone, from a
state (--state) or from a saved gait (--from, or --gait FILE.json), with
per-model defaults (bifurcate and continue around the model's own value)."""

from __future__ import annotations

import json

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import cli


def run(args: list[str], capsys: pytest.CaptureFixture[str]) -> tuple[int, str, str]:
    try:
        code = int(cli.main(args))
    except SystemExit as exc:
        code = int(exc.code or 0)
    out, err = capsys.readouterr()
    return code, out, err


GARCIA = ["--model", "garcia-physical", "--slope", "0.036"]


def test_garcia_physical_at_the_thesis_slope_with_no_state(tmp_path, capsys):
    code, out, err = run(["gait", *GARCIA, "--json"], capsys)
    assert code == 0, err
    (g,) = json.loads(out)["gaits"].values()
    np.testing.assert_allclose(g["state"], pw.Walker2D.GARCIA_GAIT_036, atol=1e-8)
    code, _, err = run(["continue", *GARCIA, "--out", str(tmp_path / "c")], capsys)
    assert code == 0, err
    b = pw.load(tmp_path / "c" / "branch_period1.json")
    assert b.values[0] == pytest.approx(0.036) and b.values[-1] > 0.036
    args = ["bifurcate", *GARCIA, "--values", "4", "--transient", "10", "--keep", "4"]
    code, _, err = run([*args, "--out", str(tmp_path / "b")], capsys)
    assert code == 0, err
    d = pw.load(tmp_path / "b" / "bifurcation.npz")
    # around the model's own slope, not the simplest walker's range
    assert d.values[0] == pytest.approx(0.75 * 0.036) and d.values[-1] == pytest.approx(0.045)
    args = ["basin", *GARCIA, "--resolution", "4", "--strides", "3"]
    code, _, err = run([*args, "--out", str(tmp_path / "a")], capsys)
    assert code == 0, err


def test_a_state_or_a_saved_gait_starts_the_search(tmp_path, capsys):
    code, _, err = run(["gait", *GARCIA, "--save", str(tmp_path)], capsys)
    assert code == 0, err
    (saved,) = tmp_path.glob("gait_*.json")
    for start in (["--from", str(saved)], ["--gait", str(saved)]):
        code, out, err = run(["gait", *GARCIA, *start, "--json"], capsys)
        assert code == 0, err
        (g,) = json.loads(out)["gaits"].values()
        np.testing.assert_allclose(g["state"], pw.load(saved).state, atol=1e-9)
    # independent coordinates or the full state
    for state in (["0.15", "-1.07", "-0.7"], ["0.15", "-0.35", "-1.07", "-0.7"]):
        code, out, err = run(["gait", *GARCIA, "--state", *state, "--json"], capsys)
        assert code == 0, err
        (g,) = json.loads(out)["gaits"].values()
        np.testing.assert_allclose(g["state"], pw.Walker2D.GARCIA_GAIT_036, atol=1e-8)
    code, _, err = run(
        ["continue", "--model", "simplest", "--state", "0.2", "-0.2", "--stop", "0.0095"]
        + ["--out", str(tmp_path / "s")],
        capsys,
    )
    assert code == 0, err


def test_list_guesses_offers_only_guesses_that_work(capsys):
    for name in ("hsu-chen", "mcgeer-3d", "garcia-physical", "compass"):
        code, out, _ = run(["gait", "--model", name, "--list-guesses"], capsys)
        assert code == 0
        offered = out.split("guesses ", 1)[1].splitlines()[0].split(", ")
        model = cli.model_from_args(cli.build_parser().parse_args(["gait", "--model", name]))
        for guess in offered:
            assert pw.find_gait(model, guess).residual < 1e-9


def test_errors_name_only_options_that_exist(tmp_path, capsys):
    # a slope with no gait: the search's failure names --gait or --state, never x0
    args = ["bifurcate", "--model", "garcia-physical", "--slope", "0.01", "--param", "hip_mass"]
    code, _, err = run([*args, "--values", "2", "--out", str(tmp_path)], capsys)
    assert code == 2
    assert "x0" not in err
