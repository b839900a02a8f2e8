"""Progress reports and messages that agree with what the call does: the
default bar only on a terminal and only for long calls, totals in named
units, the end reported once; warnings that say what then happens; a basin
around an unstable gait says so; --help gives each default once."""

from __future__ import annotations

import re

import pytest

import passivewalk as pw
from passivewalk import cli, progress


def test_the_default_is_a_delayed_bar_on_a_terminal_and_quiet_elsewhere(monkeypatch):
    assert progress.resolve(None, "x") is None  # tests do not run on a terminal
    monkeypatch.setattr(progress, "_tty", lambda: True)
    bar = progress.resolve(None, "x", unit="cells")
    assert isinstance(bar, progress.TqdmProgress)
    assert bar.delay == progress.AUTO_DELAY and bar.unit == "cells"
    assert progress.resolve(False, "x") is None


def test_continuation_reports_percent_of_the_way_and_the_end_once(capsys):
    w = pw.Simplest(0.009)
    pw.continuation(w, pw.find_gait(w), stop=0.012, progress=True)
    lines = capsys.readouterr().err.splitlines()
    assert lines and all(ln.startswith("continuation in slope to 0.012:") for ln in lines)
    assert all("/100 % (" in ln for ln in lines)
    assert sum("(100.0%)" in ln for ln in lines) == 1


def test_a_far_stop_warns_of_what_a_continuation_then_does():
    w = pw.Simplest(0.009)
    with pytest.warns(UserWarning, match="unstable gaits, or end early"):
        b = pw.continuation(w, pw.find_gait(w), stop=0.05, max_points=40)
    # and indeed: past 0.0195 the branch's gaits are unstable
    assert not any(s for v, s in zip(b.values, b.stable, strict=True) if v > 0.0195)


def test_a_basin_around_an_unstable_gait_says_so():
    w = pw.Simplest(0.009)
    short = pw.find_gait(w, "short")
    assert not short.stable
    with pytest.warns(UserWarning, match="the gait is unstable"):
        b = pw.basin(w, short, resolution=3, max_strides=3)
    assert "gait unstable" in repr(b)


@pytest.mark.parametrize("command", ["demo", "gait", "continue", "bifurcate", "basin"])
def test_help_gives_each_default_once(command, capsys):
    with pytest.raises(SystemExit):
        cli.main([command, "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "(default: None)" not in text
    for option in re.split(r" (?=--)", text):
        assert option.count("default") <= 1, option
