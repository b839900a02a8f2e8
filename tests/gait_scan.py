"""A slow, independent gait search the tests hold ``find_gait``'s default
against: the stride map's residual on a grid of section states (stance angle,
stance rate, swing/stance rate ratio), then Newton from the grid points of
least residual. It knows nothing of the homotopy."""

from __future__ import annotations

import math

import numpy as np

import passivewalk as pw


def distinct(gaits: list[pw.Gait], g: pw.Gait, tol: float = 1e-6) -> bool:
    return all(np.max(np.abs(g.state - f.state)) >= tol for f in gaits)


def scan_gaits(model: pw.Walker2D, starts: int = 8) -> list[pw.Gait]:
    """The distinct period-one gaits the grid finds (maybe none)."""
    rate = math.sqrt(model.gravity() / model.leg_length)
    grid = np.array(
        [
            (q - model.beta, -r * rate, -f * r * rate)
            for q in np.linspace(0.08, 0.5, 12)
            for r in np.linspace(0.1, 1.6, 10)
            for f in (0.2, 0.5, 0.8, 1.1)
        ]
    )
    states = np.array([model.lift(z) for z in grid])
    keep = np.all(np.isfinite(states), axis=1)
    grid, states = grid[keep], states[keep]
    batch = model.strides(states)
    residual = np.full(len(grid), np.inf)
    ok = batch.codes == 0
    if np.any(ok):
        after = np.array([model.project(x) for x in batch.states[ok]])
        residual[ok] = np.max(np.abs(after - grid[ok]), axis=1)
    found: list[pw.Gait] = []
    for i in np.argsort(residual)[:starts]:
        if not np.isfinite(residual[i]):
            break
        try:
            g = pw.find_gait(model, grid[i], max_iter=30)
        except pw.GaitNotFound:
            continue
        if distinct(found, g):
            found.append(g)
    return found


def random_walker(rng: np.random.Generator, kneed: bool) -> pw.Walker2D:
    """A planar walker of unit leg length and g = 1 with masses, centres of
    mass, gyrations, feet and slope drawn from physical ranges."""
    slope = rng.uniform(0.005, 0.04)
    hip = rng.uniform(0.0, 2.0)
    radius = rng.uniform(0.0, 0.4) if rng.random() < 0.8 else 0.0
    offset = rng.uniform(-0.02, 0.02)
    if not kneed:
        leg = pw.Segment(
            1.0, rng.uniform(0.05, 0.35), 1.0, rng.uniform(0.2, 0.7), rng.uniform(-0.02, 0.02)
        )
        return pw.Walker2D.straight(
            slope, leg, hip_mass=hip, foot_radius=radius, foot_offset=offset
        )
    lt = rng.uniform(0.4, 0.55)
    ls = 1.0 - lt
    thigh = pw.Segment(
        rng.uniform(0.5, 1.5), rng.uniform(0.05, 0.2), lt, rng.uniform(0.2, 0.6) * lt
    )
    shank = pw.Segment(
        rng.uniform(0.2, 0.8),
        rng.uniform(0.05, 0.2),
        ls,
        rng.uniform(0.2, 0.6) * ls,
        rng.uniform(-0.02, 0.02),
    )
    return pw.Walker2D(
        slope, thigh, shank, hip_mass=hip, foot_radius=min(radius, 0.8 * ls), foot_offset=offset
    )
