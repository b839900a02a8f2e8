"""Stride-map speed: passivewalk's Rust engine beside SciPy's solve_ivp.

    python benches/compare_scipy.py            # after `pip install .` and `pip install scipy`

Runs the simplest walker's stride (slope 0.009, long-period gait) with
SciPy's DOP853 at the same tolerances and the same heelstrike event, checks
that both land on the same state to 1e-9, and prints the times side by side
with their ratio; then the batch throughput of ``strides`` on 1 and 2 cores.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np
from scipy.integrate import solve_ivp

import passivewalk as pw

SLOPE = 0.009


def simplest_rhs(t: float, y: np.ndarray) -> list[float]:
    th, thd, ph, _ = y
    s = math.sin(th - SLOPE)
    return [thd, s, y[3], s + math.sin(ph) * (thd * thd - math.cos(th - SLOPE))]


def heelstrike(t: float, y: np.ndarray) -> float:
    # only past mid-stance: the crossing near mid-stance is scuffing, and the
    # state starts on the surface (a naive event would report t = 0)
    return y[2] - 2.0 * y[0] if y[0] < 0.0 else -1.0


heelstrike.terminal = True  # type: ignore[attr-defined]
heelstrike.direction = 1  # type: ignore[attr-defined]


def scipy_stride(x0: np.ndarray, tol: float) -> tuple[np.ndarray, float]:
    sol = solve_ivp(
        simplest_rhs, (0.0, 20.0), x0, method="DOP853", rtol=tol, atol=tol, events=heelstrike
    )
    t = float(sol.t_events[0][0])
    th, thd, _, _ = sol.y_events[0][0]
    c = math.cos(2 * th)
    return np.array([-th, c * thd, -2 * th, c * (1 - c) * thd]), t


def best_of(fn, repeats: int) -> float:
    best = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        best = min(best, time.perf_counter() - t0)
    return best


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--tol", type=float, default=1e-10)
    p.add_argument("--scipy-strides", type=int, default=30)
    p.add_argument("--batch", type=int, default=10_000)
    args = p.parse_args()
    tol = args.tol
    model = pw.Simplest(SLOPE)
    x0 = pw.find_gait(model, "long").state

    ours = model.stride(x0, tol, tol)
    ref, t_ref = scipy_stride(x0, tol)
    gap = float(np.max(np.abs(ours.state - ref)))
    print(f"simplest walker, slope {SLOPE}, long-period gait, rtol = atol = {tol:g}")
    print(f"  agreement with SciPy: state {gap:.2e}, step period {abs(ours.period - t_ref):.2e}")
    assert gap < 1e-9 and abs(ours.period - t_ref) < 1e-9, "the two integrations disagree"

    n_sp = args.scipy_strides
    t_scipy = best_of(lambda: [scipy_stride(x0, tol) for _ in range(n_sp)], 3) / n_sp
    n_py = 2000
    t_call = best_of(lambda: [model.stride(x0, tol, tol) for _ in range(n_py)], 3) / n_py
    X = np.tile(x0, (args.batch, 1))
    t1 = best_of(lambda: model.strides(X, tol, tol, threads=1), 3) / args.batch
    t2 = best_of(lambda: model.strides(X, tol, tol, threads=2), 3) / args.batch
    print(f"  rhs evaluations per stride: {ours.rhs_evaluations}")
    print(f"  {'':34}{'time per stride':>18}{'vs SciPy':>12}")
    print(f"  {'SciPy solve_ivp DOP853':34}{t_scipy * 1e6:>15.1f} us{1.0:>11.0f}x")
    print(
        f"  {'passivewalk stride() from Python':34}{t_call * 1e6:>15.2f} us{t_scipy / t_call:>11.0f}x"
    )
    print(f"  {'passivewalk strides(), 1 core':34}{t1 * 1e6:>15.2f} us{t_scipy / t1:>11.0f}x")
    print(f"  {'passivewalk strides(), 2 cores':34}{t2 * 1e6:>15.2f} us{t_scipy / t2:>11.0f}x")
    print(
        f"  batch of {args.batch}: 2-core throughput / 1-core = {t1 / t2:.2f} (cores here: {os.cpu_count()})"
    )


if __name__ == "__main__":
    main()
