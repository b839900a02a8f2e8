"""Survey of the readings of Garcia's physical kneed walker (thesis fig. 4.1/4.3).

The caption of fig. 4.3 prints l_t, w_t, m_t, r_t, c_t, l_s, w_s, m_s, r_s,
c_s, R and epsilon_T but leaves open how some of them are measured. Each
reading below builds a :class:`passivewalk.Walker2D`; for each we search gait
cycles on a grid of slopes from many guesses, continue every distinct gait in
slope over 0.02-0.1, and report folds, the stable part, and along the branch
the minimum foot clearance, the minimum stance-knee locking torque and the
impulsive torque on the new stance knee at heelstrike.

Run (about 5-10 minutes on one core)::

    python docs/scripts/garcia_readings.py --out /tmp/garcia_readings.json > /tmp/garcia.log

The table in docs/kneed-walkers.md was made with it. ``--release-swing-knee``
runs the same survey with the thesis's heelstrike (the new swing knee free
through the impact unless its stop must push).
"""

from __future__ import annotations

import argparse
import itertools
import json
import sys
import time
from dataclasses import dataclass
from typing import Any

import numpy as np

import passivewalk as pw
from passivewalk.gait import GaitNotFound

# fig. 4.3: the printed |w_s| and epsilon_T (their signs are readings)
WS, EPS = 0.025, 0.097
# the heelstrike rule (set by --release-swing-knee)
RELEASE = {"swing_knee": False}

GEOMETRIES = {
    "offset": "straight knee stop; foot centre at the shank end, offset forward by "
    "(l_t + l_s - R) tan(eps)",
    "line": "straight knee stop; foot centre on the line at eps from the thigh, "
    "l_t + l_s - R from the hip",
    "knee-angle": "knee stop at angle k (shank turned by k at lock); foot centre on the "
    "shank axis, l_s - R from the knee; k makes the hip-foot-centre line eps from the thigh",
    "lowest-point": "knee stop at angle k; the shank's end on the line at eps from the "
    "thigh; foot centre R above it on that line (the foot's lowest point at the shank's end)",
}


@dataclass(frozen=True)
class Reading:
    com_from: str  # "proximal" (hip, knee) or "distal" (knee, shank end)
    ws_sign: int  # +1: shank centre of mass forward of its axis
    eps_sign: int  # +1: foot centre forward of the thigh line
    geometry: str
    hip_mass: float = 0.0

    @property
    def label(self) -> str:
        return (
            f"c from {self.com_from}, w_s {'+' if self.ws_sign > 0 else '-'}, "
            f"eps {'+' if self.eps_sign > 0 else '-'}, {self.geometry}, M_h {self.hip_mass:g}"
        )


def walker(r: Reading, slope: float) -> pw.Walker2D:
    """The walker of reading ``r``, built by the preset itself."""
    return pw.Walker2D.garcia_physical(
        slope,
        epsilon_t=r.eps_sign * EPS,
        shank_com_offset=r.ws_sign * WS,
        foot=r.geometry,
        com_from=r.com_from,
        hip_mass=r.hip_mass,
        release_swing_knee=RELEASE["swing_knee"],
    )


def guesses(w: pw.Walker2D) -> list[np.ndarray]:
    out = []
    for fam in ("long", "short"):
        try:
            out.append(w.project(w.guess(fam)))
        except ValueError:
            pass
    grid = [
        np.array([q - w.beta, rs, rs * ratio])
        for q, rs, ratio in itertools.product(
            (0.08, 0.13, 0.18, 0.24, 0.3), (-0.5, -0.9, -1.3, -1.7), (0.2, 0.5, 0.8)
        )
    ]
    if w.releases_swing_knee:
        # the swing shank's rate: with its thigh, or already flexing
        grid = [np.append(z, z[2] + d) for z in grid for d in (0.0, -1.0)]
    return out + grid


SCAN_SLOPES = (0.03, 0.04, 0.05, 0.06, 0.075, 0.09)
TOL = dict(rtol=1e-9, atol=1e-9)


def seeds(r: Reading) -> list[tuple[float, pw.Gait]]:
    found: list[tuple[float, pw.Gait]] = []
    for s in SCAN_SLOPES:
        w = walker(r, s)
        here: list[np.ndarray] = []
        for z in guesses(w):
            try:
                g = pw.find_gait(w, z, tol=1e-9, max_iter=25, **TOL)
            except GaitNotFound:
                continue
            zz = w.project(g.state)
            # standing still (no rates) is a fixed point too, not a gait
            if g.step_length < 1e-3 or any(np.max(np.abs(zz - h)) < 1e-5 for h in here):
                continue
            here.append(zz)
            found.append((s, g))
    return found


def on_branches(branches: list[pw.Branch], s: float, z: np.ndarray) -> bool:
    for b in branches:
        for i in range(len(b)):
            if abs(b.values[i] - s) < 2e-3:
                zb = b.model.replace(slope=float(b.values[i])).project(b.states[i])
                if np.max(np.abs(zb - z)) < 2e-2:
                    return True
    return False


def branch_rows(b: pw.Branch) -> list[dict[str, Any]]:
    rows = []
    for i in range(len(b)):
        s = float(b.values[i])
        w = b.model.replace(slope=s)
        c = w.characteristics(b.states[i], **TOL)
        rows.append(
            dict(
                slope=s,
                q_stance=float(b.states[i][0]),
                max_eig=float(b.max_abs_eigenvalue[i]),
                stable=bool(b.stable[i]),
                clearance=c["min_foot_clearance"],
                knee_torque=c["min_knee_torque"],
                stance_knee_impulse=c["stance_knee_impulse"],
                swing_knee_impulse=c["knee_impulse"],
            )
        )
    return rows


def survey(r: Reading, lo: float = 0.02, hi: float = 0.1) -> dict[str, Any]:
    branches: list[pw.Branch] = []
    for s, g in seeds(r):
        z = walker(r, s).project(g.state)
        if on_branches(branches, s, z):
            continue
        w = walker(r, s)
        parts = []
        for stop in (lo, hi):
            try:
                parts.append(
                    pw.continuation(
                        w,
                        g,
                        "slope",
                        stop=stop,
                        step=2e-3,
                        max_step=4e-3,
                        max_points=150,
                        tol=1e-8,
                        **TOL,
                    )
                )
            except ValueError:
                continue
        branches.extend(parts)
    rows: list[dict[str, Any]] = []
    folds: list[float] = []
    pds: list[float] = []
    for b in branches:
        rows.extend(branch_rows(b))
        folds.extend(f.value for f in b.folds)
        pds.extend(p.value for p in b.period_doublings)
    return dict(
        reading=r.label,
        rows=rows,
        folds=sorted({round(f, 5) for f in folds}),
        period_doublings=sorted({round(p, 5) for p in pds}),
    )


def pieces(rows: list[dict[str, Any]]) -> list[dict[str, Any]]:
    """Runs of consecutive branch points with the same stability."""
    out: list[dict[str, Any]] = []
    for x in rows:
        if out and out[-1]["stable"] == x["stable"] and abs(out[-1]["_last"] - x["slope"]) < 0.01:
            p = out[-1]
        else:
            p = dict(stable=x["stable"], pts=[])
            out.append(p)
        p["pts"].append(x)
        p["_last"] = x["slope"]
    res = []
    for p in out:
        pts = p["pts"]
        sl = [x["slope"] for x in pts]

        def rng(key: str, pts: list[dict[str, Any]] = pts) -> tuple[float, float]:
            v = [x[key] for x in pts]
            return (round(min(v), 4), round(max(v), 4))

        res.append(
            dict(
                slopes=(round(min(sl), 4), round(max(sl), 4)),
                stable=p["stable"],
                q_stance=rng("q_stance"),
                max_eig=rng("max_eig"),
                clearance=rng("clearance"),
                knee_torque=rng("knee_torque"),
                stance_knee_impulse=rng("stance_knee_impulse"),
            )
        )
    return res


def summary(res: dict[str, Any]) -> dict[str, Any]:
    rows = res["rows"]
    if not rows:
        return dict(reading=res["reading"], gaits="none")

    def span(xs: list[dict[str, Any]]) -> str:
        if not xs:
            return "-"
        v = [x["slope"] for x in xs]
        return f"{min(v):.4f}-{max(v):.4f}"

    good = [
        x
        for x in rows
        if x["stable"]
        and x["clearance"] > 0
        and x["knee_torque"] > 0
        and x["stance_knee_impulse"] > 0
    ]
    return dict(
        reading=res["reading"],
        gaits=span(rows),
        folds=res["folds"],
        period_doublings=res["period_doublings"],
        stable=span([x for x in rows if x["stable"]]),
        scuffing=span([x for x in rows if x["clearance"] < 0]),
        knee_buckles=span([x for x in rows if x["knee_torque"] < 0]),
        unlocking_impulse=span([x for x in rows if x["stance_knee_impulse"] < 0]),
        all_good=span(good),
        pieces=pieces(rows),
    )


def intervals(slopes: list[float], gap: float = 0.0025) -> str:
    """Sorted slopes as intervals ("0.027-0.053 0.069-0.100"), "-" if none."""
    out: list[list[float]] = []
    for x in sorted(slopes):
        if out and x - out[-1][1] <= gap:
            out[-1][1] = x
        else:
            out.append([x, x])
    return " ".join(f"{a:.3f}-{b:.3f}" for a, b in out) or "-"


def works(x: dict[str, Any]) -> bool:
    """Table 2.1's test: stable, clears the ground, stance knee locked all
    step and kept locked at heelstrike."""
    return bool(
        x["stable"]
        and x["clearance"] > 0
        and x["knee_torque"] > 0
        and x["stance_knee_impulse"] >= 0
    )


def table(results: list[dict[str, Any]]) -> str:
    """The markdown table of docs/kneed-walkers.md."""
    lines = [
        "| c from | w_s | eps_T | foot | M_h | gaits | folds | period doublings | stable "
        "| scuffing | works |",
        "|---|---|---|---|---|---|---|---|---|---|---|",
    ]
    for r in results:
        rows = r["rows"]
        parts = r["reading"].split(", ")
        head = [
            parts[0].removeprefix("c from "),
            parts[1].removeprefix("w_s "),
            parts[2].removeprefix("eps "),
            parts[3],
            parts[4].removeprefix("M_h "),
        ]
        if not rows:
            lines.append("| " + " | ".join(head + ["none", "", "", "", "", ""]) + " |")
            continue
        cells = [
            intervals([x["slope"] for x in rows]),
            " ".join(f"{f:.4f}" for f in r["folds"]) or "-",
            " ".join(f"{f:.4f}" for f in r["period_doublings"]) or "-",
            intervals([x["slope"] for x in rows if x["stable"]]),
            intervals([x["slope"] for x in rows if x["clearance"] <= 0]),
            intervals([x["slope"] for x in rows if works(x)]),
        ]
        lines.append("| " + " | ".join(head + cells) + " |")
    return "\n".join(lines)


def readings(hip_masses: tuple[float, ...]) -> list[Reading]:
    return [
        Reading(c, ws, e, geo, mh)
        for mh in hip_masses
        for c in ("proximal", "distal")
        for ws in (1, -1)
        for e in (1, -1)
        for geo in GEOMETRIES
    ]


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--out", default="garcia_readings.json")
    ap.add_argument("--hip-mass", type=float, nargs="*", default=[0.0])
    ap.add_argument("--only", type=int, nargs="*", help="indices of readings to run")
    ap.add_argument("--table", help="print the markdown table of a results file and stop")
    ap.add_argument(
        "--release-swing-knee", action="store_true", help="the thesis's heelstrike rule"
    )
    a = ap.parse_args(argv)
    RELEASE["swing_knee"] = a.release_swing_knee
    if a.table:
        with open(a.table) as f:
            print(table(json.load(f)))
        return 0
    todo = readings(tuple(a.hip_mass))
    results = []
    for i, r in enumerate(todo):
        if a.only and i not in a.only:
            continue
        t0 = time.time()
        res = survey(r)
        res["summary"] = summary(res)
        results.append(res)
        print(i, json.dumps(res["summary"]), f"{time.time() - t0:.0f}s", flush=True)
        with open(a.out, "w") as f:
            json.dump(results, f)
    return 0


if __name__ == "__main__":
    sys.exit(main())
