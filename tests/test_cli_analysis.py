"""The analysis subcommands write their plots and machine-readable results."""

import json

import numpy as np

import passivewalk as pw
from passivewalk import cli


def test_continue_writes_branches_with_the_period_doubling(tmp_path, capsys):
    assert cli.main(["continue", "--stop", "0.0172", "--switch", "1", "--out", str(tmp_path)]) == 0
    out = capsys.readouterr().out
    assert "period 1: period doubling at slope 0.01508843" in out
    data = json.loads((tmp_path / "branch.json").read_text())
    b1, b2 = data["branches"]
    assert b1["strides"] == 1 and b2["strides"] == 2
    assert abs(b1["period_doublings"][0]["value"] - 0.0150884379) < 1e-9
    assert (tmp_path / "branch.png").stat().st_size > 5000


def test_bifurcate_and_basin(tmp_path, capsys):
    args = ["bifurcate", "--from", "0.013", "--to", "0.0195", "--values", "12"]
    args += ["--transient", "100", "--keep", "16", "--out", str(tmp_path)]
    assert cli.main(args) == 0
    d = np.load(tmp_path / "bifurcation.npz")
    assert d["points"].shape == (12, 16, 4)
    assert d["fell_at"][-1] >= 0 and d["fell_at"][0] == -1
    g = pw.find_gait(pw.Simplest(0.013), "long")
    np.testing.assert_allclose(d["points"][0, -1], g.state, atol=1e-6)
    assert (tmp_path / "bifurcation.png").stat().st_size > 5000
    args = ["basin", "--resolution", "20", "--strides", "20", "--out", str(tmp_path)]
    assert cli.main(args) == 0
    b = np.load(tmp_path / "basin.npz")
    assert b["codes"].shape == (20, 20) and set(np.unique(b["codes"])) <= {0, 1, 2}
    assert (b["codes"] == 1).any() and (b["codes"] == 2).any()
    assert (tmp_path / "basin.png").stat().st_size > 5000
    assert "100.0%" in capsys.readouterr().err
