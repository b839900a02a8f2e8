import json

import numpy as np

import passivewalk as pw
from passivewalk import cli


def test_gait_json(capsys):
    assert (
        cli.main(["gait", "--model", "simplest", "--slope", "0.01", "--gait", "long", "--json"])
        == 0
    )
    out = json.loads(capsys.readouterr().out)
    g = out["gaits"]["long"]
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
