"""Timings of the brute-force analyses beside the SciPy cost of the same strides.

    python benches/analysis_bench.py            # after `maturin develop --release`

1. Bifurcation diagram of the simplest walker: 2,000 slopes in [0.014, 0.0192],
   500 transient + 200 kept strides each (1.4 million strides).
2. Basin of attraction of the long-period gait at slope 0.009: 200 x 200
   grid, up to 30 strides per cell.

SciPy's cost is estimated by timing solve_ivp (DOP853, same tolerances, same
heelstrike event as benches/compare_scipy.py) on a sample of strides of each
workload and scaling to the number of strides the workload ran.
"""

from __future__ import annotations

import argparse
import math
import os
import time

import numpy as np
from scipy_reference import simplest_stride

import passivewalk as pw


def scipy_stride(x0: np.ndarray, slope: float, tol: float) -> bool:
    return simplest_stride(x0, slope, tol) is not None


def scipy_time_per_stride(states: np.ndarray, slopes: np.ndarray, tol: float) -> float:
    t0 = time.perf_counter()
    for x, s in zip(states, slopes, strict=True):
        scipy_stride(x, float(s), tol)
    return (time.perf_counter() - t0) / len(states)


def main() -> None:
    p = argparse.ArgumentParser()
    p.add_argument("--values", type=int, default=2000)
    p.add_argument("--transient", type=int, default=500)
    p.add_argument("--keep", type=int, default=200)
    p.add_argument("--grid", type=int, default=200)
    p.add_argument("--basin-strides", type=int, default=30)
    p.add_argument("--sample", type=int, default=40, help="strides timed with SciPy per workload")
    p.add_argument("--tol", type=float, default=1e-10, help="rtol = atol of every stride")
    args = p.parse_args()
    tol = args.tol
    rng = np.random.default_rng(0)
    print(f"cores: {os.cpu_count()}, rtol = atol = {tol:g}")
    cpu0 = time.process_time()

    vals = np.linspace(0.014, 0.0192, args.values)
    t0 = time.perf_counter()
    d = pw.bifurcation_diagram(
        pw.Simplest(0.014),
        "slope",
        vals,
        transient=args.transient,
        keep=args.keep,
        rtol=tol,
        atol=tol,
    )
    t_diag = time.perf_counter() - t0
    cpu_diag = time.process_time() - cpu0
    per = args.transient + args.keep
    ran = int(np.where(d.fell_at >= 0, d.fell_at + 1, per).sum())
    ok = np.nonzero(~d.fell)[0]
    pick = rng.choice(ok, size=min(args.sample, ok.size), replace=False)
    sp = scipy_time_per_stride(
        d.points[pick, rng.integers(0, args.keep, pick.size)], vals[pick], tol
    )
    print("\nbifurcation diagram")
    print(f"  {args.values} slopes x ({args.transient} + {args.keep}) strides; ran {ran} strides")
    print(
        f"  passivewalk (Rust, rayon):   {t_diag:8.2f} s   ({t_diag / ran * 1e6:.2f} us per stride)"
    )
    print(f"  SciPy estimate:              {sp * ran:8.0f} s   ({sp * 1e6:.0f} us per stride)")
    print(f"  ratio:                       {sp * ran / t_diag:8.0f}x")
    print(
        f"  CPU time {cpu_diag:.1f} s, {cpu_diag / t_diag:.2f} cores busy on average "
        "(fewer than the cores here: the machine is shared, the wall time is not all ours)"
    )
    print(
        f"  falls at {int(d.fell.sum())} slopes (first at {vals[d.fell][0] if d.fell.any() else math.nan:.5f})"
    )

    m = pw.Simplest(0.009)
    g = pw.find_gait(m, "long")
    t0 = time.perf_counter()
    b = pw.basin(
        m,
        g,
        (0, 1),
        ((0.17, 0.23), (-0.22, -0.18)),
        args.grid,
        args.basin_strides,
        rtol=tol,
        atol=tol,
    )
    t_basin = time.perf_counter() - t0
    ran_b = int(b.strides.sum())
    cells = rng.integers(0, args.grid, size=(args.sample, 2))
    starts = np.array([m.lift([b.x[i], b.y[j]]) for i, j in cells])
    sp_b = scipy_time_per_stride(starts, np.full(len(starts), 0.009), tol)
    print("\nbasin of attraction")
    print(
        f"  {args.grid} x {args.grid} cells, up to {args.basin_strides} strides; ran {ran_b} strides"
    )
    print(f"  {b!r}")
    print(
        f"  passivewalk (Rust, rayon):   {t_basin:8.2f} s   ({t_basin / ran_b * 1e6:.2f} us per stride)"
    )
    print(
        f"  SciPy estimate:              {sp_b * ran_b:8.0f} s   ({sp_b * 1e6:.0f} us per stride)"
    )
    print(f"  ratio:                       {sp_b * ran_b / t_basin:8.0f}x")


if __name__ == "__main__":
    main()
