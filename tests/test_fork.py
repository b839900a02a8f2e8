"""Fork safety: the engine's thread pool belongs to one process. A child
made by fork (ProcessPoolExecutor's default start method on Linux) after the
parent used the pool builds its own instead of waiting for the parent's
threads, which the child does not have. Every start method works.

Each case runs in a fresh interpreter with a timeout, so a regression fails
instead of hanging the suite."""

from __future__ import annotations

import multiprocessing
import os
import signal
import subprocess
import sys
import textwrap

import pytest

CHILD = textwrap.dedent(
    """
    import multiprocessing, sys
    from concurrent.futures import ProcessPoolExecutor
    import numpy as np
    import passivewalk as pw

    s = pw.Simplest(0.009)
    g = pw.find_gait(s, "long")
    X = np.tile(g.state, (10, 1))
    VALUES = np.linspace(0.012, 0.0125, 4)

    def strides():
        return s.strides(X).states

    def diagram():
        return pw.bifurcation_diagram(s, "slope", VALUES, transient=5, keep=3).points

    def basin():
        b = pw.basin(s, g, ranges=((0.19, 0.2), (-0.2, -0.19)), resolution=3, max_strides=3)
        return b.codes

    if __name__ == "__main__":
        # the parent uses the engine's pool first
        here = {"strides": strides(), "diagram": diagram(), "basin": basin()}
        ctx = multiprocessing.get_context(sys.argv[1])
        with ProcessPoolExecutor(2, mp_context=ctx) as ex:
            futures = {k: ex.submit(f) for k, f in
                       (("strides", strides), ("diagram", diagram), ("basin", basin))}
            for k, fut in futures.items():
                there = fut.result(timeout=90)
                assert np.array_equal(there, here[k], equal_nan=True), k
        print("ok", flush=True)
    """
)


@pytest.mark.parametrize(
    "method",
    [m for m in ("fork", "forkserver", "spawn") if m in multiprocessing.get_all_start_methods()],
)
def test_strides_diagram_and_basin_run_in_a_process_pool_after_the_parent_used_the_engine(
    method, tmp_path
):
    script = tmp_path / "child.py"
    script.write_text(CHILD)
    # its own session, so that a hung pool (the parent and its workers) can be killed
    p = subprocess.Popen(
        [sys.executable, str(script), method],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
        start_new_session=True,
    )
    try:
        out, err = p.communicate(timeout=240)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        p.communicate()
        pytest.fail(f"a {method} worker hung in the engine")
    assert p.returncode == 0, err[-2000:]
    assert out.strip() == "ok"
