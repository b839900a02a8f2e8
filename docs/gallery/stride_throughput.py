"""Benchmark: stride throughput of the Rust core

Time per stride of ``Model.strides`` (one batch call, the GIL released)
against batch size, on one thread and on every core, for the simplest walker
(slope 0.009, near its long-period gait) and McGeer's kneed walker, measured
when these docs were built. The reference benchmarks with SciPy beside them
are ``python benches/compare_scipy.py``, ``python
benches/compare_scipy_planar.py`` and ``cargo bench --bench stride`` (see
the benchmarks page); this figure is their quick, machine-dependent cousin.
"""

import os
import time

import matplotlib.pyplot as plt
import numpy as np

import passivewalk as pw


def per_stride(model, x, n, threads):
    """Best of three: seconds per stride for a batch of n copies of x."""
    batch = np.tile(x, (n, 1))
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        model.strides(batch, threads=threads)
        best = min(best, time.perf_counter() - t0)
    return best / n


cores = os.cpu_count() or 1
fig, ax = plt.subplots(figsize=(7, 4))
for k, (name, model, sizes) in enumerate(
    [
        ("simplest walker", pw.Simplest(0.009), [1, 10, 100, 1000, 10000]),
        ("McGeer kneed walker", pw.Walker2D.mcgeer_kneed(), [1, 4, 16, 64, 256]),
    ]
):
    x = pw.find_gait(model, "long" if k == 0 else "reference").state
    for threads, style in ((1, "o--"), (cores, "o-")):
        us = [1e6 * per_stride(model, x, n, threads) for n in sizes]
        print(f"{name}, {threads} thread(s): {us[-1]:.1f} us per stride at batch {sizes[-1]}")
        ax.loglog(sizes, us, style, color=f"C{k}", ms=4, label=f"{name}, {threads} thread(s)")
ax.set_xlabel("batch size (states per strides() call)")
ax.set_ylabel("time per stride [us]")
ax.set_title(f"Model.strides at rtol = atol = 1e-10, {cores} cores, measured at build time")
ax.legend(fontsize=8)
