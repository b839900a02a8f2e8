"""Counts and sizes are checked before anything is allocated: a ValueError
naming the argument and the memory it would need, never an abort
("memory allocation of ... bytes failed"), an overflow or a run-away
recording. Threads are bounded."""

from __future__ import annotations

import os

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import _core


@pytest.fixture(scope="module")
def walker():
    return pw.Simplest(0.009)


@pytest.fixture(scope="module")
def gait(walker):
    return pw.find_gait(walker, "long")


@pytest.mark.parametrize("keep", [10**12, 2**62, 2**64 - 1])
def test_a_huge_keep_is_a_value_error_saying_the_size(walker, keep):
    with pytest.raises(ValueError, match=r"^keep: .* GB"):
        pw.bifurcation_diagram(walker, "slope", [0.01], transient=5, keep=keep)


@pytest.mark.parametrize("n", [10**12, 2**62])
def test_a_huge_poincare_section_is_a_value_error(walker, gait, n):
    with pytest.raises(ValueError, match=r"^n: .* GB"):
        pw.poincare_section(walker, gait.state, n)


@pytest.mark.parametrize("keep", [10**12, 2**62, 2**64 - 1])
def test_the_engine_checks_the_size_itself(walker, gait, keep):
    # past the Python checks, straight to the core: no abort, no overflow
    with pytest.raises(ValueError, match=r"^keep: .* GB"):
        _core.bifurcation_sweep([walker._engine], gait.state[None, :], 0, keep, 1)


def test_a_huge_basin_grid_is_a_value_error(walker, gait):
    with pytest.raises(ValueError, match=r"^resolution: .* GB"):
        pw.basin(walker, gait, ranges=((0.1, 0.2), (-0.3, -0.1)), resolution=10**6)


@pytest.mark.parametrize("resolution", [(4, 4, 4), (4,), (), (4.5, 4), (True, 4), "44"])
def test_a_resolution_of_the_wrong_form_is_refused(walker, gait, resolution):
    with pytest.raises(ValueError, match=r"^resolution: "):
        pw.basin(walker, gait, ranges=((0.1, 0.2), (-0.3, -0.1)), resolution=resolution)


def test_basin_strides_are_bounded(walker, gait):
    with pytest.raises(ValueError, match=r"^max_strides: "):
        pw.basin(walker, gait, ranges=((0.1, 0.2), (-0.3, -0.1)), resolution=2, max_strides=10**12)


def test_threads_are_bounded(walker, gait):
    X = np.tile(gait.state, (4, 1))
    for t in (0, 10_000, 2**40):
        with pytest.raises(ValueError, match=r"^threads: "):
            walker.strides(X, threads=t)
    with pytest.raises(ValueError, match=r"^threads: "):
        walker._engine.strides(X, threads=10_000)
    cores = os.cpu_count() or 1
    r = walker.strides(X, threads=min(4 * cores, 16))
    assert (r.codes == 0).all()


@pytest.mark.parametrize("dt", [1e-9, 1e-12, 5e-324])
def test_simulate_with_a_tiny_dt_is_refused_up_front(walker, gait, dt):
    with pytest.raises(ValueError, match=r"^dt: .*samples"):
        walker.simulate(gait.state, steps=1, dt=dt)


def test_simulate_with_too_many_steps_is_refused_up_front(walker, gait):
    with pytest.raises(ValueError, match=r"^steps: .* GB"):
        walker.simulate(gait.state, steps=2**62)
    with pytest.raises(ValueError, match=r"^steps: "):
        walker._engine.simulate(gait.state, 2**62)


def test_simulate_with_an_ordinary_dt_still_works(walker, gait):
    t = walker.simulate(gait.state, steps=3, dt=1e-3)
    assert t.status == "ok" and t.times.size > 3000
