"""Design helpers for building physical walkers.

``equivalent_legs`` (thesis section 2.14.2): a physical planar walker's
two legs (say an outer pair and an inner pair) rarely come out of the shop
with the same mass distribution. The model needs identical legs, so we add
point masses to each so that both end with the same mass, centre of mass and
moment of inertia about it.

:func:`characteristics` and :func:`redesign` (thesis section 2.13): every gait
characteristic of a candidate walker, and a gait followed through a sequence
of changes of mass distribution, as in the design story of Table 2.1.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray
from .gait import Gait, GaitNotFound, find_gait
from .inertia import about, combine
from .params import check_param, param_value
from .planar import Walker2D


@dataclass(frozen=True)
class Body:
    """A rigid body in its leg frame.

    Lengths in the walker's length unit (m for the thesis's walkers), mass in
    its mass unit.

    Parameters
    ----------
    mass : float
        Mass.
    com : tuple of float, shape ``(2,)``
        Centre of mass (fore-aft w, along the leg c from the hip).
    inertia : float
        Moment of inertia about the centre of mass, mass times length squared.
    """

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
    """A point mass to add to a body.

    Parameters
    ----------
    mass : float
        Mass.
    position : tuple of float, shape ``(2,)``
        (fore-aft, along the leg from the hip), in the leg frame.
    """

    mass: float
    position: tuple[float, float]


@dataclass(frozen=True)
class EquivalentLegs:
    """The common target of :func:`equivalent_legs` and the point masses to add.

    Attributes
    ----------
    mass : float
        The target mass.
    com : tuple of float, shape ``(2,)``
        The target centre of mass (fore-aft, along the leg).
    inertia : float
        The target moment of inertia about the centre of mass.
    additions : tuple of two tuples of PointMass
        For each body, the two point masses to add.
    """

    mass: float
    com: tuple[float, float]
    inertia: float
    additions: tuple[tuple[PointMass, ...], tuple[PointMass, ...]]


def combined(body: Body, additions: tuple[PointMass, ...]) -> Body:
    """A body with point masses added.

    Parameters
    ----------
    body : Body
        The body.
    additions : tuple of PointMass
        The point masses.

    Returns
    -------
    Body
        Its mass, centre of mass and inertia about it.
    """
    m, c, inertia = combine(
        [(body.mass, body.com, body.inertia)] + [(p.mass, p.position, 0.0) for p in additions]
    )
    return Body(float(m), (float(c[0]), float(c[1])), float(inertia))


def equivalent_legs(
    a: Body,
    b: Body,
    mass: float | None = None,
    com: tuple[float, float] | None = None,
    inertia: float | None = None,
    axis: tuple[float, float] = (0.0, 1.0),
) -> EquivalentLegs:
    """Point masses that give two bodies the same mass, centre of mass and inertia.

    Each body gets two equal point masses placed symmetrically along ``axis``
    about the point that moves its centre of mass to ``com``; their spacing sets
    the inertia (the equivalent-legs procedure of thesis section 2.14.2).

    Parameters
    ----------
    a, b : Body
        The two bodies.
    mass : float, optional
        Target mass (default: 5% more than the heavier body).
    com : tuple of float, shape ``(2,)``, optional
        Target centre of mass (default: the mass-weighted mean).
    inertia : float, optional
        Target inertia about it (default: the smallest both bodies can reach).
    axis : tuple of float, shape ``(2,)``, optional
        Direction along which the point masses are placed (default: along the
        leg).

    Returns
    -------
    EquivalentLegs
        The target and the point masses for each body.

    Raises
    ------
    ValueError
        ``mass``: not above both bodies' masses; ``axis``: zero; ``inertia``:
        below what both bodies can reach.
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
        base.append(about([(body.mass, body.com, body.inertia), (mu, p, 0.0)], c_target))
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


# ----- gait characteristics of a candidate design (thesis section 2.13) -----

#: The characteristics Table 2.1 of the thesis lists for each design stage.
TABLE_2_1 = ("max_eig", "min_foot_clearance", "min_knee_torque", "heelstrike_knee_impulse")


#: the flag of ``Walker2D.characteristics`` that is a note here, not a failure
_SWING_KNEE_NOTE = "holding the new swing knee"


def characteristics(model: Any, gait: Any) -> dict[str, Any]:
    """Every characteristic of a candidate walker's gait, in one flat dict.

    ``flags`` are the failures: any flag makes ``works`` False. ``notes`` are
    remarks outside Table 2.1's test: the new swing knee's impulse would unlock
    it (the thesis releases that knee at heelstrike, see
    ``Walker2D(release_swing_knee=True)``; the engine holds it by default).
    See [kneed walkers, section 2](kneed-walkers.md#2-the-design-story-thesis-section-213-table-21).

    Parameters
    ----------
    model : Walker2D
        The walker.
    gait : Gait
        Its gait, from ``find_gait``.

    Returns
    -------
    dict
        ``max_eig`` (largest section eigenvalue modulus), ``stable``,
        ``eigenvalues``, ``period`` (time unit), ``step_length``, ``speed``,
        ``min_foot_clearance`` (lowest swing-foot height between passing the
        stance foot and the top of the swing, length unit),
        ``min_knee_torque`` (lowest torque the stop exerts to hold the stance
        knee locked; < 0 would buckle it), ``heelstrike_knee_impulse``
        (impulsive torque on the new stance knee at heelstrike, "hstr imp" of
        Table 2.1; < 0 would unlock it), ``swing_knee_impulse`` (the same on
        the new swing knee), ``heelstrike_impulse`` (along and normal to the
        slope), ``takeoff_speed``, the collision losses, ``cost_of_transport``,
        ``flags``, ``notes`` and ``works`` (stable, clears the ground, the
        stance knee locked with a positive torque and kept locked at
        heelstrike: the "final" test of Table 2.1, and no flag raised).

    Raises
    ------
    ValueError
        ``model``: not a Walker2D; ``gait``: not a Gait.
    """

    if not isinstance(model, Walker2D):
        raise ValueError(f"model: must be a Walker2D, got {type(model).__name__}")
    if not isinstance(gait, Gait):
        raise ValueError(f"gait: must be a Gait from find_gait, got {type(gait).__name__}")
    per_step = [model.characteristics(x) for x in _cycle(gait)]
    first = per_step[0]
    every = sorted({f for c in per_step for f in c["flags"]})
    notes = tuple(f for f in every if _SWING_KNEE_NOTE in f)
    flags = tuple(f for f in every if f not in notes)
    out: dict[str, Any] = {
        "max_eig": gait.max_abs_eigenvalue,
        "stable": gait.stable,
        "eigenvalues": np.asarray(gait.section_eigenvalues),
        "period": gait.period,
        "step_length": gait.step_length,
        "speed": gait.speed,
        "min_foot_clearance": min(c["min_foot_clearance"] for c in per_step),
        "min_knee_torque": min(c["min_knee_torque"] for c in per_step),
        "heelstrike_knee_impulse": min(c["stance_knee_impulse"] for c in per_step),
        "swing_knee_impulse": min(c["knee_impulse"] for c in per_step),
        "heelstrike_impulse": first["heelstrike_impulse"],
        "takeoff_speed": min(c["takeoff_speed"] for c in per_step),
        "heelstrike_loss": gait.heelstrike_loss,
        "kneestrike_loss": gait.kneestrike_loss,
        "collision_loss": gait.collision_loss,
        "cost_of_transport": gait.cost_of_transport,
        "flags": flags,
        "notes": notes,
    }
    # Table 2.1's test: the stance knee locked all step and at heelstrike. The
    # new swing knee is not part of it: the thesis releases it at heelstrike
    # (its fig. 2.12), while our engine holds it and only flags the sign.
    knees = not model.kneed or (out["min_knee_torque"] > 0 and out["heelstrike_knee_impulse"] >= 0)
    out["works"] = bool(gait.stable and out["min_foot_clearance"] > 0 and knees and not flags)
    return out


def _cycle(gait: Any) -> list[FloatArray]:
    if gait.cycle_states is not None:
        return [np.asarray(x) for x in gait.cycle_states]
    return [np.asarray(gait.state)]


@dataclass(frozen=True)
class Stage:
    """One design stage (from :func:`redesign`).

    Attributes
    ----------
    label : str
        The stage's name ("start" for the first).
    model : Walker2D
        The walker at that stage.
    gait : Gait
        Its gait.
    characteristics : dict
        From :func:`characteristics`.
    """

    label: str
    model: Any
    gait: Any
    characteristics: dict[str, Any]


def redesign(
    model: Any,
    gait: Any,
    stages: list[tuple[str, dict[str, float]]],
    substeps: int = 8,
) -> list[Stage]:
    """Walk a gait through a sequence of design changes.

    Between stages every changed parameter moves linearly in ``substeps`` steps
    and the gait is followed by Newton's method from the previous one (a
    continuation in the design).

    Parameters
    ----------
    model : Walker2D
        The starting walker.
    gait : Gait
        Its gait.
    stages : list of (str, dict)
        ``(label, changes)``, ``changes`` a dict of Walker2D parameters
        (segment fields as ``"thigh.mass"``) to set at that stage.
    substeps : int, optional
        Steps between consecutive stages.

    Returns
    -------
    list of Stage
        The starting stage ("start") and every stage with its
        characteristics.

    Raises
    ------
    ValueError
        ``stages``: a stage that changes nothing.
    GaitNotFound
        The gait is lost on the way (naming the stage).
    """

    substeps = v.positive_int(substeps, "substeps")
    out = [Stage("start", model, gait, characteristics(model, gait))]
    m, g = model, gait
    for label, changes in stages:
        if not isinstance(changes, dict) or not changes:
            raise ValueError(f"stages: stage {label!r} must change at least one parameter")
        start = {k: float(param_value(m, check_param(m, k))) for k in changes}
        for k in range(1, substeps + 1):
            f = k / substeps
            step = {p: (1 - f) * start[p] + f * float(val) for p, val in changes.items()}
            mk = m.replace(**step)
            try:
                g = find_gait(mk, g.state, period=g.strides)
            except GaitNotFound as exc:
                raise GaitNotFound(
                    exc.reason,
                    f"gait lost in stage {label!r} at {f:.0%} of the way ({exc})",
                    exc.residual,
                    exc.state,
                ) from None
        m = mk
        out.append(Stage(label, m, g, characteristics(m, g)))
    return out


def tune_kneed(model: Any) -> Any:
    """A kneed walker with its centre-of-mass offsets set so that it is tuned.

    Thesis ch. 4, fig. 4.7 (b): standing on level ground with the hip above the
    contact, the legs parallel, the stance knee locked and the swing knee free,
    it is in equilibrium. With the leg line (hip to foot centre, at ``beta``
    from the thigh axis) vertical, the contact is below the foot centre and so
    below the hip; the swing shank hangs still at its stop when its centre of
    mass is below the knee, w_s = c_s tan(beta - knee_stop); the whole leg
    hangs still from the hip when the leg's centre of mass is on the leg line,
    which sets w_t = (c_t + l_t m_s / m_t) tan(beta). Masses, inertias, lengths
    and the foot are unchanged.

    Parameters
    ----------
    model : Walker2D
        A kneed walker.

    Returns
    -------
    Walker2D
        The same walker with ``thigh.com_offset`` and ``shank.com_offset`` set.

    Raises
    ------
    ValueError
        ``model``: not a kneed Walker2D; ``thigh.mass``: a massless thigh.
    """

    if not isinstance(model, Walker2D) or not model.kneed:
        raise ValueError("model: must be a kneed Walker2D")
    th, sh = model.params["thigh"], model.params["shank"]
    if not th.mass > 0:
        raise ValueError("thigh.mass: tuning moves the thigh's centre of mass; it needs mass")
    beta, stop = model.beta, float(model.params["knee_stop"])
    w_s = sh.com * math.tan(beta - stop)
    w_t = (th.com + th.length * sh.mass / th.mass) * math.tan(beta)
    return model.replace(**{"thigh.com_offset": w_t, "shank.com_offset": w_s})
