"""Design helpers for building physical walkers.

``equivalent_legs`` (thesis section 2.14.2): a physical planar walker's
two legs (say an outer pair and an inner pair) rarely come out of the shop
with the same mass distribution. The model needs identical legs, so we add
point masses to each so that both end with the same mass, centre of mass and
moment of inertia about it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from . import _validate as v


@dataclass(frozen=True)
class Body:
    """A rigid body in its leg frame: mass, centre of mass (fore-aft w, along
    the leg c from the hip) and moment of inertia about the centre of mass."""

    mass: float
    com: tuple[float, float]
    inertia: float

    def __post_init__(self) -> None:
        v.positive(self.mass, "mass")
        v.non_negative(self.inertia, "inertia")
        for x in self.com:
            v.finite(x, "com")


@dataclass(frozen=True)
class PointMass:
    mass: float
    position: tuple[float, float]


@dataclass(frozen=True)
class EquivalentLegs:
    """The common target and, for each body, the two point masses to add."""

    mass: float
    com: tuple[float, float]
    inertia: float
    additions: tuple[tuple[PointMass, ...], tuple[PointMass, ...]]


def combined(body: Body, additions: tuple[PointMass, ...]) -> Body:
    """The body with point masses added: its mass, centre of mass and inertia."""
    m = body.mass + sum(p.mass for p in additions)
    c = (body.mass * np.array(body.com) + sum(p.mass * np.array(p.position) for p in additions)) / m
    inertia = body.inertia + body.mass * float(np.sum((np.array(body.com) - c) ** 2))
    inertia += sum(p.mass * float(np.sum((np.array(p.position) - c) ** 2)) for p in additions)
    return Body(float(m), (float(c[0]), float(c[1])), float(inertia))


def equivalent_legs(
    a: Body,
    b: Body,
    mass: float | None = None,
    com: tuple[float, float] | None = None,
    inertia: float | None = None,
    axis: tuple[float, float] = (0.0, 1.0),
) -> EquivalentLegs:
    """Point masses to add to bodies ``a`` and ``b`` so that both have mass
    ``mass``, centre of mass ``com`` and inertia ``inertia`` about it.

    Each body gets two equal point masses placed symmetrically along ``axis``
    (default: along the leg) about the point that moves its centre of mass to
    ``com``; their spacing sets the inertia. Defaults: 5% more mass than the
    heavier body, the mass-weighted mean centre of mass, and the smallest
    inertia both bodies can reach. ValueError names what cannot be reached.
    """
    m_target = 1.05 * max(a.mass, b.mass) if mass is None else v.positive(mass, "mass")
    if m_target <= max(a.mass, b.mass):
        raise ValueError(
            f"mass: the target {m_target} must exceed both bodies' masses ({a.mass}, {b.mass})"
        )
    if com is None:
        c_target = (a.mass * np.array(a.com) + b.mass * np.array(b.com)) / (a.mass + b.mass)
    else:
        c_target = np.array([v.finite(com[0], "com"), v.finite(com[1], "com")])
    u = np.array([v.finite(axis[0], "axis"), v.finite(axis[1], "axis")])
    if not np.linalg.norm(u) > 0:
        raise ValueError("axis: must be a non-zero direction")
    u = u / np.linalg.norm(u)
    mids = []
    base = []
    for body in (a, b):
        mu = m_target - body.mass
        p = (m_target * c_target - body.mass * np.array(body.com)) / mu
        mids.append((mu, p))
        base.append(
            body.inertia
            + body.mass * float(np.sum((np.array(body.com) - c_target) ** 2))
            + mu * float(np.sum((p - c_target) ** 2))
        )
    j_target = max(base) if inertia is None else v.non_negative(inertia, "inertia")
    if j_target < max(base) - 1e-15 * max(1.0, abs(max(base))):
        raise ValueError(
            f"inertia: at least {max(base):.6g} is needed with this mass and centre of mass"
        )
    additions = []
    for (mu, p), jb in zip(mids, base, strict=True):
        d = math.sqrt(max(j_target - jb, 0.0) / mu)
        additions.append(
            tuple(PointMass(mu / 2, (float(q[0]), float(q[1]))) for q in (p + d * u, p - d * u))
        )
    return EquivalentLegs(
        float(m_target),
        (float(c_target[0]), float(c_target[1])),
        float(j_target),
        (additions[0], additions[1]),
    )
