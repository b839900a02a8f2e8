"""Solution families of a kneed walker as it is de-tuned step by step from a
tuned walker toward the lab walker (thesis fig. 4.8), and the period-doubling
route of its stable gaits (fig. 4.10).

For ``garcia`` and ``mcgeer`` the tuned walker is ``pw.design.tune_kneed`` of
the lab walker (same masses, inertias, lengths, foot and knee stop; the
thigh's and shank's fore-aft centre-of-mass offsets moved so that it can
stand still on level ground). For ``garcia-tuned`` it is
``Walker2D.garcia_tuned()``, which also moves the thigh's centre of mass up
and shrinks the shank's gyration. ``detuned(lab, tuned, f)`` moves every
segment field in which the two differ linearly from the tuned values (f = 0)
to the lab's (f = 1). For each f, period-one gaits are searched on a grid of
slopes from many guesses and every one is continued in slope; stable parts
are drawn thick.

Run: python docs/scripts/detuning.py --walker garcia --png docs/img/detuning_garcia.png
     python docs/scripts/detuning.py --walker garcia-tuned --png docs/img/detuning_garcia_tuned.png
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
from typing import Any

import numpy as np

import passivewalk as pw
from passivewalk.gait import GaitNotFound

# (the lab walker, its tuned walker): de-tuning moves every segment field in
# which they differ linearly from the tuned walker's (f = 0) to the lab's (f = 1)
WALKERS = {
    "garcia": lambda: _tuned_pair(pw.Walker2D.garcia_physical()),
    "mcgeer": lambda: _tuned_pair(pw.Walker2D.mcgeer_kneed(foot="lowest-point", epsilon_t=0.10)),
    "garcia-tuned": lambda: (pw.Walker2D.garcia_physical(), pw.Walker2D.garcia_tuned()),
}
TOL = dict(rtol=1e-9, atol=1e-9)
FIELDS = ("com", "gyration", "com_offset")


def _tuned_pair(lab: pw.Walker2D) -> tuple[pw.Walker2D, pw.Walker2D]:
    return lab, pw.design.tune_kneed(lab)


def detuned(lab: pw.Walker2D, tuned: pw.Walker2D, f: float) -> pw.Walker2D:
    ch = {}
    for seg, field in itertools.product(("thigh", "shank"), FIELDS):
        a = getattr(tuned.params[seg], field)
        b = getattr(lab.params[seg], field)
        if a != b:
            ch[f"{seg}.{field}"] = a + f * (b - a)
    return lab.replace(**ch)


# the guesses' (leg-line angle, stance rate / sqrt(g), swing / stance rate);
# "wide" adds small steps and legs leaving heelstrike together (garcia-tuned)
GUESSES = ((0.03, 0.08, 0.13, 0.2, 0.28), (-0.15, -0.4, -0.8, -1.3), (0.2, 0.5, 0.8))
WIDE = ((0.01, 0.02, 0.05), (-0.03, -0.08), (1.0,))
WIDE_WALKERS = ("garcia-tuned",)


def guesses(w: pw.Walker2D, wide: bool = False) -> list[np.ndarray]:
    out = []
    grid = [tuple(a + b) for a, b in zip(GUESSES, WIDE, strict=True)] if wide else GUESSES
    for q, rs, ratio in itertools.product(*grid):
        out.append(
            np.array([q - w.beta, rs * np.sqrt(w.gravity()), rs * ratio * np.sqrt(w.gravity())])
        )
    return out


def family(
    w0: pw.Walker2D, slopes: tuple[float, ...], lo: float, hi: float, wide: bool = False
) -> list[pw.Branch]:
    branches: list[pw.Branch] = []
    for s in slopes:
        w = w0.replace(slope=s)
        for z in guesses(w, wide):
            try:
                g = pw.find_gait(w, z, tol=1e-9, max_iter=25, **TOL)
            except GaitNotFound:
                continue
            if g.step_length < 1e-3 or _known(branches, s, w.project(g.state)):
                continue
            for stop in (lo, hi):
                try:
                    branches.append(
                        pw.continuation(
                            w,
                            g,
                            "slope",
                            stop=stop,
                            step=2e-3,
                            max_step=4e-3,
                            max_points=300,
                            tol=1e-8,
                            **TOL,
                        )
                    )
                except ValueError:
                    pass
    return branches


def _known(branches: list[pw.Branch], s: float, z: np.ndarray) -> bool:
    for b in branches:
        near = np.nonzero(np.abs(b.values - s) < 2e-3)[0]
        for i in near:
            zb = b.model.replace(slope=float(b.values[i])).project(b.states[i])
            if np.max(np.abs(zb - z)) < 2e-2:
                return True
    return False


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--walker", choices=sorted(WALKERS), default="garcia")
    ap.add_argument("--fractions", type=float, nargs="*", default=[0.0, 0.2, 0.4, 0.6, 0.8, 1.0])
    ap.add_argument("--png")
    ap.add_argument("--json")
    a = ap.parse_args(argv)
    lab, tuned = WALKERS[a.walker]()
    slopes = (0.002, 0.005, 0.01, 0.02, 0.035, 0.05, 0.07, 0.09)
    out: dict[str, Any] = {}
    for f in a.fractions:
        w = detuned(lab, tuned, f)
        bs = family(w, slopes, 1e-4, 0.1, a.walker in WIDE_WALKERS)
        folds = sorted({round(p.value, 5) for b in bs for p in b.folds})
        pds = sorted({round(p.value, 5) for b in bs for p in b.period_doublings})
        lowest = min((float(b.values.min()) for b in bs), default=float("nan"))
        print(
            f"detuned {f:.0%}: tuned={w.is_tuned()} branches={len(bs)} lowest slope {lowest:.5f} "
            f"folds {folds} period doublings {pds}",
            flush=True,
        )
        out[f"{f:g}"] = [
            dict(
                slope=b.values.tolist(),
                q=(b.states[:, 0] + w.beta).tolist(),
                stable=b.stable.tolist(),
            )
            for b in bs
        ]
    if a.json:
        with open(a.json, "w") as fh:
            json.dump(out, fh)
    if a.png:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        n = len(a.fractions)
        fig, axes = plt.subplots(2, (n + 1) // 2, figsize=(9, 5.2), sharex=True, sharey=True)
        for ax, f in zip(axes.flat, a.fractions, strict=False):
            for b in out[f"{f:g}"]:
                s, q, st = map(np.asarray, (b["slope"], b["q"], b["stable"]))
                ax.plot(s, q, "-", color="0.4", lw=0.8)
                qs = np.where(st, q, np.nan)
                ax.plot(s, qs, "-", color="k", lw=2.5)
            ax.set_title(f"{f:.0%} de-tuned", fontsize=9)
            ax.set_xlim(0, 0.1)
        for ax in axes[-1]:
            ax.set_xlabel("slope (rad)")
        for ax in axes[:, 0]:
            ax.set_ylabel("stance leg angle (rad)")
        fig.tight_layout()
        fig.savefig(a.png, dpi=80)
    return 0


if __name__ == "__main__":
    sys.exit(main())
