"""Throughput of the sampled search for stable 3-D gaits
(``search_stable_gaits``): parameter sets per second on this machine, one
process, then two worker processes (ProcessPoolExecutor). Each parameter set
is a gait found by continuation from the reference gait in 4 steps (about
10 Newton iterations with exact Jacobians) and its 7 eigenvalues. No
refinement.

    python benches/search_bench.py [--n 64]
"""

from __future__ import annotations

import argparse
import time
from concurrent.futures import ProcessPoolExecutor

import passivewalk as pw

RANGES = {
    "leg.com": (0.3, 0.45),
    "leg.com_forward": (-0.01, 0.01),
    "leg.com_outward": (-0.01, 0.04),
    "hip_stiffness": (0.0, 0.5),
    "hip_mass": (0.0, 1.0),
    "leg.mass": (0.7, 1.5),
}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--n", type=int, default=64, help="parameter sets")
    n = ap.parse_args().n
    walker = pw.Walker3D.mcgeer(hip_stiffness=0.1)
    gait = pw.find_gait(walker, "reference")
    t = time.perf_counter()
    s = pw.search_stable_gaits(walker, gait, RANGES, n, refine=0)
    dt = time.perf_counter() - t
    print(
        f"search_stable_gaits, 3-D walker, 6 parameters, {n} sets, one process: "
        f"{n / dt:.1f} sets/s ({dt:.2f} s, {int(s.found.sum())} gaits found)"
    )
    with ProcessPoolExecutor(2) as ex:
        pw.search_stable_gaits(walker, gait, RANGES, 4, refine=0, executor=ex)  # warm up
        t = time.perf_counter()
        s2 = pw.search_stable_gaits(walker, gait, RANGES, n, refine=0, executor=ex, chunk=8)
        dt2 = time.perf_counter() - t
    assert (s2.max_abs_eigenvalue[s.found] == s.max_abs_eigenvalue[s.found]).all()
    print(
        f"search_stable_gaits, 3-D walker, 6 parameters, {n} sets, 2 worker processes: "
        f"{n / dt2:.1f} sets/s ({dt2:.2f} s)"
    )


if __name__ == "__main__":
    main()
