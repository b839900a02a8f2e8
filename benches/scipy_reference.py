"""What the benchmark scripts share: the simplest walker's stride with SciPy's
solve_ivp (DOP853, the same heelstrike event as the engine), and a timer."""

from __future__ import annotations

import argparse
import math
import time
from collections.abc import Callable

import numpy as np
from scipy.integrate import solve_ivp


def simplest_stride(x0: np.ndarray, slope: float, tol: float) -> tuple[np.ndarray, float] | None:
    """One stride of the simplest walker with solve_ivp: (state just after the
    next heelstrike, step period), or None when no heelstrike came (a fall)."""

    def rhs(t: float, y: np.ndarray) -> list[float]:
        th, thd, ph, _ = y
        s = math.sin(th - slope)
        return [thd, s, y[3], s + math.sin(ph) * (thd * thd - math.cos(th - slope))]

    def heelstrike(t: float, y: np.ndarray) -> float:
        # only past mid-stance: the crossing near mid-stance is scuffing, and the
        # state starts on the surface (a naive event would report t = 0)
        return y[2] - 2.0 * y[0] if y[0] < 0.0 else -1.0

    heelstrike.terminal = True  # type: ignore[attr-defined]
    heelstrike.direction = 1  # type: ignore[attr-defined]
    sol = solve_ivp(rhs, (0.0, 20.0), x0, method="DOP853", rtol=tol, atol=tol, events=heelstrike)
    if not sol.t_events[0].size:
        return None
    th, thd, _, _ = sol.y_events[0][0]
    c = math.cos(2 * th)
    return np.array([-th, c * thd, -2 * th, c * (1 - c) * thd]), float(sol.t_events[0][0])


def best_of(fn: Callable[[], object], repeats: int) -> float:
    """The shortest wall time of ``repeats`` calls of ``fn``."""
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def stride_bench_arguments() -> argparse.Namespace:
    """The options every stride comparison takes: the tolerance, how many
    SciPy strides to time, the batch size and the repeats."""
    p = argparse.ArgumentParser()
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--scipy-strides", type=int, default=5)
    p.add_argument("--batch", type=int, default=2000)
    p.add_argument("--repeats", type=int, default=5)
    return p.parse_args()
