"""Rigid parts put together: the parallel-axis theorem, the one place it is
written. A part is (mass, position of its centre of mass, moment of inertia
about its centre of mass), in one plane or frame."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

#: a position: a sequence of coordinates or a NumPy vector
Point = Sequence[float] | np.ndarray[Any, Any]
#: a rigid part: mass, position of its centre of mass, inertia about it
Part = tuple[float, Point, float]


def combine(
    parts: Iterable[Part],
) -> tuple[float, tuple[float, ...], float]:
    """The parts as one body: total mass, centre of mass, and moment of
    inertia about that centre of mass (each part's own inertia plus its mass
    times its squared distance from the common centre of mass)."""
    parts = list(parts)
    mass = 0.0
    for m, _, _ in parts:
        mass += m
    dims = len(parts[0][1])
    com = []
    for k in range(dims):
        moment = 0.0
        for m, pos, _ in parts:
            moment += m * pos[k]
        com.append(moment / mass)
    return mass, tuple(com), about(parts, com)


def about(parts: Iterable[Part], point: Point) -> float:
    """The parts' moment of inertia about ``point`` (parallel axes)."""
    inertia = 0.0
    for m, pos, j in parts:
        d2 = 0.0
        for k, x in enumerate(pos):
            d2 += (x - point[k]) ** 2
        inertia += j + m * d2
    return inertia
