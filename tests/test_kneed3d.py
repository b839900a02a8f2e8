"""The kneed 3-D walker (``examples/walkers/kneed_3d.toml``, written from the
engine's ``described3d::kneed_walker3d`` with McGeer's kneed segments): with
hip spacing 0 and no lateral offsets it walks the planar kneed preset's gait
exactly (straight downhill, heading and bank 0), and the planar gait's
eigenvalues are among the 3-D ones."""

from __future__ import annotations

from pathlib import Path

import numpy as np

import passivewalk as pw
from passivewalk import homotopy

FILE = Path(__file__).resolve().parents[1] / "examples" / "walkers" / "kneed_3d.toml"
TIGHT = {"rtol": 1e-13, "atol": 1e-13, "tol": 1e-13}


def test_the_flat_kneed_3d_gait_is_the_planar_kneed_gait() -> None:
    kneed = pw.load_model(FILE)
    assert kneed.space == 3 and len(kneed.body_names) == 4
    flat = pw.DescribedWalker(homotopy._flat_3d(kneed.description))
    g2 = pw.find_gait(pw.Walker2D.mcgeer_kneed().describe(), **TIGHT)
    # the planar state placed in the plane: heading, bank and their rates 0
    x2 = np.asarray(g2.state)
    x3 = np.zeros(12)
    x3[2:6] = x2[:4]
    x3[8:] = x2[4:]
    step = flat.stride(x3, rtol=1e-13, atol=1e-13)
    assert step.status == "ok"
    assert np.max(np.abs(np.asarray(step.state) - x3)) < 1e-10, "a 3-D gait as it is"
    g3 = pw.find_gait(flat, guess=flat.project(x3), **TIGHT)
    assert np.max(np.abs(np.asarray(g3.state) - x3)) < 1e-10
    ev2, ev3 = np.asarray(g2.eigenvalues), np.asarray(g3.eigenvalues)
    assert len(ev3) == len(ev2) + 4, "the heading, the bank and their rates"
    for ev in ev2[np.abs(ev2) > 1e-6]:
        assert np.min(np.abs(ev3 - ev)) < 1e-8, f"planar eigenvalue {ev} among {ev3}"
