"""The command line on every model: --model NAME|FILE.toml, --version, help
with defaults, one-line errors naming the option; progress reports; the
parameter checks of continuation and sweeps."""

from __future__ import annotations

import json
import socket

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import cli
from passivewalk.progress import LineProgress, resolve

COMMANDS = ["demo", "gait", "continue", "bifurcate", "basin"]


def run(args, capsys):
    """(exit status, stdout, stderr) of the command line, SystemExit included."""
    try:
        code = cli.main(args)
    except SystemExit as exc:
        code = exc.code
    out, err = capsys.readouterr()
    return code, out, err


def one_line_error(err, option):
    lines = [ln for ln in err.splitlines() if ln.strip()]
    assert len(lines) == 1, err
    assert option in lines[0] and "Traceback" not in err
    return lines[0]


@pytest.mark.parametrize("command", [None, *COMMANDS])
def test_version_and_help_with_defaults(command, capsys):
    args = [] if command is None else [command]
    code, out, _ = run([*args, "--version"], capsys)
    assert code == 0 and out.strip() == f"passivewalk {pw.__version__}"
    code, out, _ = run([*args, "--help"], capsys)
    assert code == 0
    if command is not None:
        flat = " ".join(out.split())  # argparse wraps the help to the terminal width
        assert "--model NAME|FILE.toml" in flat and "(default: simplest)" in flat


def test_gait_from_a_model_file_and_the_presets_guesses(tmp_path, capsys):
    f = tmp_path / "compass.toml"
    f.write_text(pw.Walker2D.compass_goswami().to_toml())
    code, out, _ = run(["gait", "--model", str(f), "--json"], capsys)
    assert code == 0
    g = json.loads(out)["gaits"]["reference"]
    assert g["period"] == pytest.approx(0.73435, abs=1e-5)  # Goswami et al.
    code, out, _ = run(["gait", "--model", "compass", "--list-guesses"], capsys)
    assert code == 0 and "guesses reference, long, short" in out
    code, out, _ = run(["gait", "--model", "rimless", "--list-guesses"], capsys)
    assert "guesses rolling" in out
    code, _, err = run(["gait", "--model", "compass", "--gait", "rolling"], capsys)
    assert code == 2 and "reference, long, short" in one_line_error(err, "--gait")


def test_gait_saves_results_that_load(tmp_path, capsys):
    code, _, _ = run(["gait", "--model", "simplest", "--save", str(tmp_path)], capsys)
    assert code == 0
    g = pw.load(tmp_path / "gait_long.json")
    assert g.stable and g.model.slope == 0.009


@pytest.mark.parametrize(
    ("args", "option"),
    [
        (["gait", "--model", "hexapod"], "--model"),
        (["gait", "--model", "missing.toml"], "--model"),
        (["gait", "--slope", "2.0"], "slope"),
        (["gait", "--slope", "steep"], "--slope"),
        (["bifurcate", "--values", "0"], "--values"),
        (["bifurcate", "--keep", "-3"], "--keep"),
        (["bifurcate", "--from", "0.02", "--to", "0.01"], "--to"),
        (["basin", "--resolution", "x"], "--resolution"),
        (["continue", "--param", "swings", "--stop", "3"], "swings"),
        (["continue", "--model", "compass", "--state", "0.2", "-0.2"], "--state"),
        (["gait", "--model", "compass", "--from", "missing.json"], "--from"),
        (["basin", "--model", "compass", "--state", "1", "--gait", "long"], "--gait"),
    ],
)
def test_errors_are_one_line_naming_the_option(args, option, capsys, tmp_path):
    code, _, err = run([*args, "--out", str(tmp_path)] if args[0] != "gait" else args, capsys)
    assert code == 2
    one_line_error(err, option)


def test_unwritable_output(tmp_path, capsys):
    blocker = tmp_path / "a-file"
    blocker.write_text("")
    for command in ("demo", "bifurcate", "basin", "continue"):
        code, _, err = run([command, "--out", str(blocker / "sub")], capsys)
        assert code == 2
        one_line_error(err, "--out")


def test_unreachable_dask_scheduler_after_a_short_timeout(capsys, tmp_path):
    pytest.importorskip("dask.distributed")  # in tests/requirements.txt
    with socket.socket() as s:  # a port nobody listens on
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    args = ["bifurcate", "--values", "4", "--dask", f"tcp://127.0.0.1:{port}"]
    code, _, err = run([*args, "--dask-timeout", "1", "--out", str(tmp_path)], capsys)
    assert code == 2
    assert "within 1 s" in one_line_error(err, "--dask")


def test_analyses_on_a_planar_preset(tmp_path, capsys):
    code, out, _ = run(
        ["continue", "--model", "compass", "--stop", "0.06", "--out", str(tmp_path)], capsys
    )
    assert code == 0
    b = pw.load(tmp_path / "branch_period1.json")
    assert isinstance(b.model, pw.Walker2D) and b.values[-1] == pytest.approx(0.06)
    code, _, err = run(
        ["basin", "--model", "compass", "--resolution", "7", "--strides", "40"]
        + ["--out", str(tmp_path)],
        capsys,
    )
    assert code == 0 and "basin: 49/49 cells (100.0%)" in err
    basin = pw.load(tmp_path / "basin.npz")
    assert basin.codes.shape == (7, 7) and (basin.codes == 1).any()


def test_progress_fallback_and_hook(capsys):
    seen = []
    w = pw.Simplest(0.009)
    d = pw.bifurcation_diagram(
        w, "slope", np.linspace(0.01, 0.012, 40), 20, 5, progress=lambda a, b: seen.append((a, b))
    )
    assert seen[-1] == (40, 40) and all(b == 40 for _, b in seen) and len(d.values) == 40
    assert [a for a, _ in seen] == sorted(a for a, _ in seen)
    pw.bifurcation_diagram(w, "slope", np.linspace(0.01, 0.012, 40), 20, 5, progress=True)
    err = capsys.readouterr().err  # stderr is not a terminal here: plain lines
    assert err.splitlines()[-1].startswith("bifurcation diagram: 40/40 (100.0%)")
    assert "\r" not in err
    assert isinstance(resolve(True, "x"), LineProgress) and resolve(None, "x") is None
    with pytest.raises(ValueError, match="progress"):
        pw.bifurcation_diagram(w, "slope", [0.01, 0.011], 5, 5, progress="fast")


def test_continuation_reports_progress_to_the_stop():
    w = pw.Simplest(0.009)
    seen = []
    b = pw.continuation(
        w, pw.find_gait(w), "slope", stop=0.012, progress=lambda a, n: seen.append((a, n))
    )
    assert seen[-1] == (100, 100) and len(seen) == len(b)
    assert [a for a, _ in seen] == sorted(a for a, _ in seen)
    steps = []
    pw.gait_scaling(w, "long", np.geomspace(1e-5, 1e-4, 3), progress=lambda a, n: steps.append(a))
    assert steps == [1, 2, 3]


def test_continuation_and_sweeps_take_only_continuous_parameters():
    w = pw.Simplest(0.009)
    g = pw.find_gait(w, "long")
    with pytest.raises(ValueError, match="'swings' is a count"):
        pw.continuation(w, g, "swings", stop=2)
    with pytest.raises(ValueError, match="'swings' is a count"):
        pw.bifurcation_diagram(w, "swings", [1, 2])
    k = pw.Walker2D.compass_goswami()
    kg = pw.find_gait(k, "reference")
    with pytest.raises(ValueError, match="'lock_knees' is a switch"):
        pw.continuation(k, kg, "lock_knees", stop=1)
    with pytest.raises(ValueError, match="'thigh' is a Segment object.*thigh.mass"):
        pw.continuation(k, kg, "thigh", stop=1)
    # a segment's field is continuous: the leg mass family through the preset
    b = pw.continuation(k, kg, "thigh.mass", stop=5.2, step=0.05)
    assert b.values[-1] == pytest.approx(5.2)
    np.testing.assert_allclose(b.states[0], kg.state, atol=1e-9)


def test_a_stop_far_outside_the_gaits_warns():
    w = pw.Simplest(0.009)
    g = pw.find_gait(w, "long")
    with pytest.warns(UserWarning, match="far outside"):
        pw.continuation(w, g, "slope", stop=0.2, max_points=3)
    with pytest.warns(UserWarning, match="far outside"):
        pw.bifurcation_diagram(w, "slope", [0.01, -0.01], 5, 5)
