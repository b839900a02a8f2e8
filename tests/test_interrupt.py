"""Ctrl-C stops long calls: the engine polls a cancel flag at every
integrator step, the bindings run Python's signal handlers while it works,
and the call raises KeyboardInterrupt within half a second of the signal."""

from __future__ import annotations

import signal
import subprocess
import sys
import textwrap
import time

import pytest

CHILD = textwrap.dedent(
    """
    import signal, sys, time
    import numpy as np
    import passivewalk as pw

    got = {}

    def on_sigint(signum, frame):
        got["t"] = time.monotonic()
        raise KeyboardInterrupt

    signal.signal(signal.SIGINT, on_sigint)
    walker = pw.Simplest(slope=0.009)
    gait = pw.find_gait(walker, "long")
    level = pw.Simplest(slope=0.0)
    swinging = [0.0, 0.0, 0.5, 0.0]
    calls = {
        "strides": lambda: walker.strides(np.tile(gait.state, (400_000, 1))),
        "bifurcation_diagram": lambda: pw.bifurcation_diagram(
            walker, "slope", np.linspace(0.014, 0.0192, 4000)
        ),
        "poincare_section": lambda: pw.poincare_section(
            walker, gait.state, 2_000_000, transient=10
        ),
        "continuation": lambda: pw.continuation(
            walker, gait, "slope", stop=1e-7, max_points=10**6, max_step=1e-7
        ),
        # on level ground, upright and still, the swing leg swings for ever:
        # a stride that lasts until t_max (calls with few strides once took
        # a path that never looked at signals)
        "simulate": lambda: level.simulate(swinging, steps=1, t_max=1e9, dt=1e3),
        "strides_few_rows": lambda: level.strides([swinging] * 3, t_max=1e9),
        "stride": lambda: level.stride(swinging, t_max=1e9),
    }
    print("started", flush=True)
    try:
        calls[sys.argv[1]]()
    except KeyboardInterrupt:
        print(f"interrupted {time.monotonic() - got['t']:.3f}", flush=True)
        sys.exit(0)
    print("finished", flush=True)
    """
)


@pytest.mark.parametrize(
    "call",
    [
        "strides",
        "bifurcation_diagram",
        "poincare_section",
        "continuation",
        "simulate",
        "strides_few_rows",
        "stride",
    ],
)
def test_ctrl_c_stops_a_long_call_within_half_a_second(call):
    p = subprocess.Popen(
        [sys.executable, "-c", CHILD, call],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    assert p.stdout is not None
    line = p.stdout.readline()
    assert line.strip() == "started", line + (p.stderr.read() if p.stderr else "")
    time.sleep(1.0)  # well inside the call (each takes tens of seconds)
    p.send_signal(signal.SIGINT)
    try:
        out, err = p.communicate(timeout=30)
    except subprocess.TimeoutExpired:
        p.kill()
        p.communicate()
        pytest.fail(f"{call} ignored Ctrl-C")
    assert p.returncode == 0, err
    words = out.split()
    assert words[0] == "interrupted", out + err
    assert float(words[1]) < 0.5, f"{call} took {words[1]} s to stop"
