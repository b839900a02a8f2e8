"""The period-doubling route to chaos of Garcia's physical walker (our
reading, garcia_physical()): the doublings located by continuation and
branch switching, and a brute-force bifurcation diagram.

Run: python docs/scripts/garcia_chaos.py --png docs/img/garcia_chaos.png  (about 10 s)
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import passivewalk as pw

GAIT_036 = [0.153383231, -0.347383231, -1.0725167686, -0.7058003661]
OPTS = dict(rtol=1e-10, atol=1e-10, tol=1e-9)


def doublings(stop: float = 0.09) -> list[float]:
    """Slopes of the period doublings 1 -> 2 -> 4 -> 8 located on the branches."""
    w = pw.Walker2D.garcia_physical()
    g = pw.find_gait(w, GAIT_036)
    b = pw.continuation(w, g, "slope", stop=0.06, step=2e-3, max_step=4e-3, **OPTS)
    out = []
    while b.period_doublings and len(out) < 3:
        pd = b.period_doublings[0]
        out.append(pd.value)
        b = b.switch(pd, stop=stop)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--png")
    a = ap.parse_args(argv)
    pds = doublings()
    print("period doublings at slopes", [f"{p:.6f}" for p in pds])
    print("ratios of successive intervals", (pds[1] - pds[0]) / (pds[2] - pds[1]))
    w = pw.Walker2D.garcia_physical()
    g = pw.find_gait(w, GAIT_036)
    vals = np.linspace(0.04, 0.1, 301)
    d = pw.bifurcation_diagram(w, "slope", vals, transient=600, keep=64, x0=g.state, chunk_len=301)
    for i in range(0, vals.size, 20):
        print(
            f"slope {vals[i]:.4f}: {d.distinct(i, tol=1e-5)} distinct stance angles, fell at {d.fell_at[i]}"
        )
    if a.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(6.5, 3.6))
        for i, s in enumerate(vals):
            q = d.points[i, :, 0]
            ax.plot(np.full(q.shape, s), q, ",", color="k")
        for p in pds:
            ax.axvline(p, color="tab:red", lw=0.6, ls="--")
        ax.set_xlabel("slope (rad)")
        ax.set_ylabel("stance thigh angle after heelstrike (rad)")
        ax.set_title(
            "garcia_physical(): period doublings (dashed: located by continuation)", fontsize=9
        )
        fig.tight_layout()
        fig.savefig(a.png, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
