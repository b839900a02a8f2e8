"""The period-doubling route to chaos of Garcia's physical walker (our
reading, garcia_physical()) or of the tuned kneed walker near it
(garcia_tuned(), thesis fig. 4.10): the doublings located by continuation
and branch switching, and a brute-force bifurcation diagram.

Run: python docs/scripts/garcia_chaos.py --png docs/img/garcia_chaos.png  (about 10 s)
     python docs/scripts/garcia_chaos.py --walker tuned --png docs/img/tuned_chaos.png
"""

from __future__ import annotations

import argparse
import sys

import numpy as np

import passivewalk as pw

GAIT_036 = [0.153383231, -0.347383231, -1.0725167686, -0.7058003661]
# garcia_tuned(0.002)'s long-step (stable) gait, tests/test_kneed.py
TUNED_GAIT_0002 = [0.02934338, -0.22334338, -0.5502925313, -0.5226442617]
OPTS = dict(rtol=1e-10, atol=1e-10, tol=1e-9)

# walker, its gait, where continuation looks for the first doubling, the
# branch switches' stop, the diagram's slopes and where it starts
WALKERS = {
    "garcia": (pw.Walker2D.garcia_physical, 0.036, GAIT_036, 0.06, 0.09, (0.04, 0.1), 0.04),
    "tuned": (pw.Walker2D.garcia_tuned, 0.002, TUNED_GAIT_0002, 0.08, 0.12, (0.06, 0.1), 0.06),
}


def start(name: str) -> tuple[pw.Walker2D, pw.Gait]:
    make, slope, gait = WALKERS[name][:3]
    w = make(slope)
    return w, pw.find_gait(w, gait)


def doublings(name: str = "garcia") -> list[float]:
    """Slopes of the period doublings 1 -> 2 -> 4 -> 8 located on the branches."""
    first, stop = WALKERS[name][3:5]
    w, g = start(name)
    b = pw.continuation(w, g, "slope", stop=first, step=2e-3, max_step=4e-3, **OPTS)
    out = []
    while b.period_doublings and len(out) < 3:
        pd = b.period_doublings[0]
        out.append(pd.value)
        b = b.switch(pd, stop=stop)
    return out


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--walker", choices=sorted(WALKERS), default="garcia")
    ap.add_argument("--png")
    a = ap.parse_args(argv)
    pds = doublings(a.walker)
    print("period doublings at slopes", [f"{p:.6f}" for p in pds])
    print("ratios of successive intervals", (pds[1] - pds[0]) / (pds[2] - pds[1]))
    w, g = start(a.walker)
    (lo, hi), x_at = WALKERS[a.walker][5:7]
    # the diagram starts from the gait continued to its first slope
    b = pw.continuation(w, g, "slope", stop=x_at, step=2e-3, max_step=4e-3, **OPTS)
    x0 = b.states[int(np.argmin(np.abs(b.values - x_at)))]
    vals = np.linspace(lo, hi, 301)
    d = pw.bifurcation_diagram(w, "slope", vals, transient=600, keep=64, x0=x0, chunk_len=301)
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
        name = "garcia_physical()" if a.walker == "garcia" else "garcia_tuned()"
        ax.set_title(f"{name}: period doublings (dashed: located by continuation)", fontsize=9)
        fig.tight_layout()
        fig.savefig(a.png, dpi=90)
    return 0


if __name__ == "__main__":
    sys.exit(main())
