"""Stride-map speed: passivewalk's Rust engine beside SciPy's solve_ivp.

    python benches/compare_scipy.py            # after `pip install .` and `pip install scipy`

Runs the simplest walker's stride (slope 0.009, long-period gait) with
SciPy's DOP853 at the same tolerances and the same heelstrike event, checks
that both land on the same state to 1e-9, and prints the times side by side
with their ratio; then the batch throughput of ``strides`` on 1 and 2 cores.
"""

from __future__ import annotations

import argparse
import os

import numpy as np
from scipy_reference import best_of, simplest_stride

import passivewalk as pw

SLOPE = 0.009


def scipy_stride(x0: np.ndarray, tol: float) -> tuple[np.ndarray, float]:
    r = simplest_stride(x0, SLOPE, tol)
    assert r is not None, "SciPy found no heelstrike"
    return r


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
