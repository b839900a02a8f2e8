"""Search for a version of McGeer's (1990) nominal kneed walker whose gait
has no flags, over what the paper does not print: the foot-centre offset
(as the angle epsilon_T between the thigh and the hip-to-foot-centre line),
where the foot centre and the knee stop sit (the readings of
Walker2D.GARCIA_FEET), the sign of the shank's w and where c is measured from.

For each version: every period-one gait found at slope 0.0456 from a grid of
guesses, its eigenvalues and characteristics, and its flags.

Run: python docs/scripts/mcgeer_readings.py > mcgeer.log  (a minute or two)
"""

from __future__ import annotations

import itertools
import sys

import numpy as np

import passivewalk as pw
from passivewalk.gait import GaitNotFound
from passivewalk.planar import kneed_foot

LT, LS, R = 0.46, 0.54, 0.2
SLOPE = 0.0456


def walker(eps: float, foot: str, ws: float, com_from: str) -> pw.Walker2D:
    ls_model, offset, stop = kneed_foot(LT, LS, R, eps, foot)
    ct = 0.20 if com_from == "proximal" else LT - 0.20
    cs = 0.24 if com_from == "proximal" else LS - 0.24
    return pw.Walker2D(
        SLOPE,
        pw.Segment(0.1, 0.135, LT, ct),
        pw.Segment(0.062, 0.186, ls_model, cs, ws),
        hip_mass=0.6885,
        foot_radius=R,
        foot_offset=offset,
        knee_stop=stop,
    )


def gaits(w: pw.Walker2D) -> list[pw.Gait]:
    found: list[pw.Gait] = []
    starts = [w.project(w.guess("long")), w.project(w.guess("short"))]
    for q, rs, ratio in itertools.product(
        (0.15, 0.22, 0.3, 0.38), (-0.2, -0.3, -0.4, -0.55), (0.2, 0.5, 0.8)
    ):
        starts.append(np.array([q - w.beta, rs, rs * ratio]))
    for z in starts:
        try:
            g = pw.find_gait(w, z, max_iter=25, tol=1e-10)
        except GaitNotFound:
            continue
        zz = w.project(g.state)
        if g.step_length < 1e-3 or any(
            np.max(np.abs(zz - w.project(h.state))) < 1e-6 for h in found
        ):
            continue
        found.append(g)
    return found


def main() -> int:
    print(
        "| foot | eps_T | w_s | c from | gait (q_stance, rates) | max eig | clearance | knee torque | hstr imp (new stance) | new swing knee | flags |"
    )
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for foot, eps, ws, cf in itertools.product(
        ("offset", "knee-angle", "lowest-point"),
        np.round(np.arange(0.0, 0.121, 0.01), 3),
        (0.01, -0.01),
        ("proximal", "distal"),
    ):
        try:
            w = walker(float(eps), foot, ws, cf)
        except ValueError as exc:
            print(f"| {foot} | {eps} | {ws} | {cf} | invalid: {exc} |")
            continue
        for g in gaits(w):
            c = pw.design.characteristics(w, g)
            short = [
                f.split(" (")[0].replace("the impulsive torque holding the ", "")
                for f in c["flags"]
            ]
            print(
                f"| {foot} | {eps:.2f} | {ws:+.2f} | {cf} | {g.state[0]:.4f}, {g.state[2]:.4f}, "
                f"{g.state[3]:.4f} | {c['max_eig']:.3f} | {c['min_foot_clearance']:.4f} "
                f"| {c['min_knee_torque']:.4f} | {c['heelstrike_knee_impulse']:.4f} "
                f"| {c['swing_knee_impulse']:.4f} | {'; '.join(short) or 'none'} |",
                flush=True,
            )
    return 0


if __name__ == "__main__":
    sys.exit(main())
