"""Command-line errors: one line naming the option, exit status 2, sizes
checked before anything is computed, options that do not apply refused."""

from __future__ import annotations

import json

import pytest

from passivewalk import cli


def _error(capsys, argv):
    try:
        status = cli.main(argv)
    except SystemExit as exc:  # argparse's own errors
        status = exc.code
    assert status == 2
    err = capsys.readouterr().err.strip()
    assert "\n" not in err, err
    assert "Traceback" not in err and "Error:" not in err.split("error:", 1)[-1], err
    return err


@pytest.mark.parametrize(
    "text",
    [
        'kind = "Walker3D"\n[params]\nslope = 0.01\n[params.leg]\nradii = 3\n',
        'kind = "Walker2D"\n[params]\nslope = 0.01\nthigh = 3\n',
        'kind = "Simplest"\n[params]\nslope = [0.01]\n',
        'kind = "Simplest"\nsource = 3\n[params]\n',
        'kind = "Simplest"\n',
    ],
)
def test_a_bad_model_file_names_model(capsys, tmp_path, text):
    f = tmp_path / "m.toml"
    f.write_text(text)
    err = _error(capsys, ["gait", "--model", str(f)])
    assert err.startswith("passivewalk: error: --model: "), err


def test_a_huge_keep_is_a_size_error_naming_keep(capsys, tmp_path):
    err = _error(
        capsys,
        ["bifurcate", "--keep", "1000000000000", "--values", "2", "--out", str(tmp_path)],
    )
    assert "--keep: " in err and "GB" in err


def test_a_huge_values_count_is_a_size_error_naming_values(capsys, tmp_path):
    err = _error(
        capsys,
        ["bifurcate", "--keep", "1000", "--values", "10000000000", "--out", str(tmp_path)],
    )
    assert "--values: " in err and "GB" in err


def test_a_huge_resolution_is_a_size_error_naming_resolution(capsys, tmp_path):
    err = _error(capsys, ["basin", "--resolution", "1000000", "--out", str(tmp_path)])
    assert "--resolution: " in err and "GB" in err


def test_a_huge_strides_count_names_strides(capsys, tmp_path):
    err = _error(capsys, ["basin", "--strides", "1000000000000", "--out", str(tmp_path)])
    assert "--strides: " in err


@pytest.mark.parametrize("timeout", ["-1", "0", "nan"])
def test_the_dask_timeout_must_be_positive(capsys, tmp_path, timeout):
    err = _error(capsys, ["basin", "--dask-timeout", timeout, "--out", str(tmp_path)])
    assert "--dask-timeout" in err


@pytest.mark.parametrize("model", ["simplest", "compass", "mcgeer-3d"])
def test_half_angle_is_refused_for_a_model_without_spokes(capsys, model):
    err = _error(capsys, ["gait", "--model", model, "--half-angle", "0.3"])
    assert "--half-angle: " in err


def test_half_angle_still_sets_the_rimless_wheel(capsys):
    assert cli.main(["gait", "--model", "rimless", "--half-angle", "0.3", "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    assert doc["model"]["params"]["half_angle"] == 0.3
