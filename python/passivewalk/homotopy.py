"""Gaits from parameters alone: homotopy from a walker whose gait is known.

A walker's gait is continued from one that is known, along straight lines in
parameter space:

- planar walkers start from a point-foot walker with the target's leg
  length, gravity and total mass (nearly all of it at the hip) at slope
  0.009, whose gait the simplest walker's small-slope formulas give; then
  the target's masses, lengths, centres of mass, feet, springs and knee stop
  (knees locked); then its slope; then its knees are freed (and, for the
  thesis's heelstrike, the swing knee released at heelstrike);
- 3-D walkers start from the planar gait of their planar equivalent, which
  is a 3-D gait when the hips are not spaced, the centre of mass has no
  outward offset and the inertia has no products; then hip spacing,
  outward offset and the full inertia;
- the simplest walker starts at slope 0.009 and continues in slope, push-off
  impulse and hip stiffness.

Each stretch is followed by natural-parameter continuation with a secant
predictor, the damped Newton of ``fixedpoint.newton`` as corrector and step
halving. When a stretch cannot be followed (the gait family folds back or
the walker falls), ``GaitNotFound`` says which stretch, how far along, and
why (``.where``).
"""

from __future__ import annotations

import copy
import dataclasses
import functools
import math
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import asymptotics
from ._validate import FloatArray
from .described import DescribedWalker, parameters, with_parameter
from .fixedpoint import GaitNotFound, NewtonResult, SectionMap, newton
from .models import Model, RimlessWheel, Simplest

#: the slope every planar and simplest-walker route starts from
START_SLOPE = 0.009
#: foot mass / hip mass of the point-foot walker a planar route starts from
START_FOOT_RATIO = 0.01

FAMILIES = asymptotics.GAITS  # ("long", "short")


@dataclass(frozen=True)
class Stretch:
    """One straight line in parameter space: ``at(t)`` is the walker at
    ``t`` in [0, 1] (``at(0)`` the walker the previous stretch ended on);
    ``lift(z)`` carries a section state of the previous stretch into this
    one's section (for a change of state layout, else the identity)."""

    name: str
    at: Callable[[float], Model]
    changes: tuple[str, ...]
    lift: Callable[[FloatArray], FloatArray] | None = None


@dataclass(frozen=True)
class Options:
    """Tolerances of the homotopy's corrector (looser than a final search:
    ``find_gait`` polishes the end point) and its step in t: the first, the
    smallest before it gives up (1/1024 of a stretch)."""

    rtol: float = 1e-11
    atol: float = 1e-11
    tol: float = 1e-9
    max_iter: int = 12
    first_step: float = 0.125
    min_step: float = 1.0 / 1024
    strides: int = 1


def _solve(model: Model, z: FloatArray, opt: Options) -> NewtonResult:
    fmap = SectionMap(model, opt.strides, opt.rtol, opt.atol)
    return newton(fmap, z, opt.tol, opt.max_iter)


def follow(
    stretch: Stretch, z0: FloatArray, opt: Options
) -> tuple[FloatArray, list[tuple[float, FloatArray]]]:
    """The gait at the end of ``stretch`` from the fixed point ``z0`` at its
    start, and the points (t, z) the walk passed."""
    z = np.array(z0, dtype=float)
    path = [(0.0, z)]
    t, dt = 0.0, opt.first_step
    last_error: GaitNotFound | None = None
    last_jz: FloatArray | None = None
    while t < 1.0:
        t_next = min(1.0, t + dt)
        if len(path) >= 2:
            (t0, z0_), (t1, z1_) = path[-2], path[-1]
            z_pred = z1_ + (z1_ - z0_) * (t_next - t1) / (t1 - t0)
        else:
            z_pred = z
        try:
            model = stretch.at(t_next)
            res = _solve(model, z_pred, opt)
        except GaitNotFound as exc:
            last_error = exc
            res = None
        except ValueError as exc:  # a walker that cannot be built there
            last_error = GaitNotFound("fell", str(exc), math.nan, None)
            res = None
        if res is None and len(path) >= 2:
            # the secant can overshoot near a turn: try the last point as it is
            try:
                res = _solve(stretch.at(t_next), z, opt)
            except (GaitNotFound, ValueError):
                res = None
        if res is None:
            dt /= 2
            if dt < opt.min_step:
                raise _stuck(stretch, t, z, last_error, last_jz)
            continue
        t, z, last_jz = t_next, res.z, res.jacobian
        path.append((t, z))
        if res.iterations <= 3:
            dt = min(0.5, dt * 1.5)
    return z, path


def _stuck(
    stretch: Stretch,
    t: float,
    z: FloatArray,
    error: GaitNotFound | None,
    jz: FloatArray | None,
) -> GaitNotFound:
    where = f"{stretch.name}, {100 * t:.1f}% of the way ({', '.join(stretch.changes)})"
    model = stretch.at(t)
    near_fold = False
    if jz is not None:
        ev = np.linalg.eigvals(jz)
        near_fold = bool(np.any(np.abs(ev - 1.0) < 0.15))
    why = f"{error}" if error is not None else "no step converged"
    if near_fold:
        return GaitNotFound(
            "fold",
            f"the gait family folds back (an eigenvalue near +1) at {where}: {model!r}",
            math.nan,
            model.lift(z),
            where=where,
            model=model,
        )
    reason = error.reason if error is not None else "no convergence"
    return GaitNotFound(
        reason,
        f"the homotopy stopped at {where}: {model!r} ({why})",
        math.nan,
        model.lift(z),
        where=where,
        model=model,
    )


# ----- the routes ------------------------------------------------------------------


def _lerp(a: Any, b: Any, t: float) -> Any:
    """Straight line between two parameter values of the same kind (numbers,
    dataclasses of numbers field by field, tuples of numbers); others
    switch at the end."""
    if isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
        return b if t >= 1.0 else a
    if isinstance(a, int | float) and isinstance(b, int | float):
        return b if t >= 1.0 else (1.0 - t) * float(a) + t * float(b)
    if dataclasses.is_dataclass(a) and type(a) is type(b):
        changes = {
            f.name: _lerp(getattr(a, f.name), getattr(b, f.name), t)
            for f in dataclasses.fields(a)
            if getattr(a, f.name) != getattr(b, f.name)
        }
        return dataclasses.replace(a, **changes) if changes else a  # type: ignore[type-var]
    if isinstance(a, tuple) and isinstance(b, tuple) and len(a) == len(b):
        return tuple(_lerp(x, y, t) for x, y in zip(a, b, strict=True))
    return b if t >= 1.0 else a


def _between(make: Callable[..., Model], a: dict[str, Any], b: dict[str, Any]) -> Callable:
    changed = [k for k in a if a[k] != b[k]]

    def at(t: float) -> Model:
        return make(**{k: (_lerp(a[k], b[k], t) if k in changed else a[k]) for k in a})

    return at


def _changed(a: dict[str, Any], b: dict[str, Any]) -> tuple[str, ...]:
    out = []
    for k in a:
        if a[k] == b[k]:
            continue
        if dataclasses.is_dataclass(a[k]) and dataclasses.is_dataclass(b[k]):
            out += [
                f"{k}.{f.name}"
                for f in dataclasses.fields(a[k])
                if getattr(a[k], f.name) != getattr(b[k], f.name)
            ]
        else:
            out.append(k)
    return tuple(out)


def _stretch(name: str, make: Callable[..., Model], a: dict, b: dict, **kw: Any) -> Stretch:
    return Stretch(name, _between(make, a, b), _changed(a, b), **kw)


#: the planar walker's parameters by kind, for routes that change one kind at a time
PLANAR_GROUPS = {
    "feet": ("foot_radius", "foot_offset", "knee_stop"),
    "masses": ("thigh", "shank", "hip_mass", "hip_stiffness", "hip_damping"),
}
#: the planar routes: groups changed one after another ("slope" last or with them)
PLANAR_ORDERS: tuple[tuple[tuple[str, ...], ...], ...] = (
    (("feet", "masses"), ("slope",)),
    (("feet", "masses", "slope"),),
    (("feet",), ("masses",), ("slope",)),
    (("masses",), ("feet",), ("slope",)),
)


def planar_route(
    model: Any, family: str, order: tuple[tuple[str, ...], ...] = PLANAR_ORDERS[0]
) -> tuple[Model, FloatArray, list[Stretch]]:
    """(start walker, its gait's section coordinates, the stretches) to the
    planar walker ``model`` (a ``Walker2D``), changing the parameter groups
    of ``order`` stretch by stretch."""
    p = model.params
    kneed = p["shank"] is not None
    make = type(model)
    mass = model.total_mass()
    hip = mass / (1.0 + 2.0 * START_FOOT_RATIO)
    foot = START_FOOT_RATIO * hip
    thigh = p["thigh"]
    seg = type(thigh)
    if kneed:
        shank = p["shank"]
        start_thigh = seg(0.0, 0.0, thigh.length, thigh.length, 0.0)
        start_shank = seg(foot, 0.0, shank.length, shank.length, 0.0)
    else:
        start_thigh = seg(foot, 0.0, thigh.length, thigh.length, 0.0)
        start_shank = None
    locked = dict(p, lock_knees=kneed, release_swing_knee=False)
    start = dict(
        locked,
        slope=START_SLOPE,
        thigh=start_thigh,
        shank=start_shank,
        hip_mass=hip,
        foot_radius=0.0,
        foot_offset=0.0,
        knee_stop=0.0,
        hip_stiffness=0.0,
        hip_damping=0.0,
    )
    w0 = make(**start)
    z0 = w0.project(w0.guess(family))
    stretches = []
    here = start
    for groups in order:
        keys = [k for g in groups for k in PLANAR_GROUPS.get(g, (g,))]
        there = dict(here, **{k: locked[k] for k in keys})
        if there != here:
            name = "the walker's " + ", ".join(groups)
            stretches.append(_stretch(name, make, here, there))
        here = there
    if kneed and not p["lock_knees"]:
        free = dict(locked, lock_knees=False)
        stretches.append(Stretch("freeing the knees", _fixed(make, free), ("lock_knees",)))
        if p["release_swing_knee"]:
            stretches.append(
                Stretch(
                    "releasing the swing knee at heelstrike",
                    _fixed(make, p),
                    ("release_swing_knee",),
                    lift=lambda z: np.append(z, z[-1]),  # the shank turning with the thigh
                )
            )
    return w0, z0, stretches


def _fixed(make: Callable[..., Model], params: dict[str, Any]) -> Callable[[float], Model]:
    model = make(**params)
    return lambda t: model


#: the 3-D routes out of the plane: which parameters change in each stretch
WALKER3D_ORDERS: tuple[tuple[tuple[str, ...], ...], ...] = (
    (("hip_spacing", "leg"),),
    (("hip_spacing",), ("leg",)),
    (("leg",), ("hip_spacing",)),
)


def walker3d_route(
    model: Any,
    family: str,
    order: tuple[tuple[str, ...], ...] = WALKER3D_ORDERS[0],
    planar_state: Callable[[], FloatArray] | None = None,
) -> tuple[Model, FloatArray, list[Stretch]]:
    """The planar equivalent's gait, placed in the plane, then hip spacing
    and the leg's outward offset and products of inertia ("leg"), together
    or one after the other as ``order`` says, to the 3-D walker ``model``.
    ``planar_state`` gives the planar gait (computed once for all orders)."""
    p = model.params
    leg = p["leg"]
    inertia = np.array(leg.inertia_matrix(), dtype=float)
    flat_leg = dataclasses.replace(
        leg,
        com_outward=0.0,
        inertia=tuple(tuple(float(x) for x in row) for row in np.diag(np.diag(inertia))),
    )
    full_leg = dataclasses.replace(leg, inertia=tuple(tuple(float(x) for x in r) for r in inertia))
    flat = dict(p, leg=flat_leg, hip_spacing=0.0)
    target = dict(p, leg=full_leg)
    make = type(model)
    w_flat = make(**flat)
    planar = model.planar_equivalent()
    z2 = planar_state() if planar_state is not None else gait_state(planar, family)
    q, qs, w1, w2 = planar.lift(z2)
    z0 = w_flat.project(np.array([0.0, 0.0, q, qs, 0.0, 0.0, w1, w2]))
    stretches = []
    here = flat
    for keys in order:
        there = dict(here, **{k: target[k] for k in keys})
        if there != here:
            stretches.append(_stretch("out of the plane: " + ", ".join(keys), make, here, there))
        here = there
    return w_flat, z0, stretches


def simplest_route(model: Simplest, family: str) -> tuple[Model, FloatArray, list[Stretch]]:
    p = model.params
    start = dict(p, slope=START_SLOPE, impulse=0.0, hip_stiffness=0.0)
    w0 = Simplest(**start)
    z0 = w0.project(w0.guess(family))
    return w0, z0, [_stretch("slope, impulse and hip stiffness", Simplest, start, p)]


Route = tuple[Model, FloatArray, list[Stretch]]

#: a described walker's numeric fields by kind (the end of their dotted path)
DESCRIBED_GROUPS = {
    "feet": (".radius",),
    "masses": (".mass", ".gyration", ".stiffness", ".damping"),
    "slope": ("slope",),
}


def _in_group(path: str, groups: tuple[str, ...]) -> bool:
    return any(path == e or path.endswith(e) for g in groups for e in DESCRIBED_GROUPS[g])


def _described_stretch(
    name: str, a: dict[str, Any], b: dict[str, Any], groups: tuple[str, ...], source: Model
) -> tuple[Stretch, dict[str, Any]]:
    """The stretch from description ``a`` to ``a`` with the fields of
    ``groups`` taken from ``b``, and the description it ends on."""
    pa, pb = parameters(a), parameters(b)
    changed = [k for k in pa if _in_group(k, groups) and pa[k] != pb[k]]

    def at(t: float) -> Model:
        d = a
        for k in changed:
            d = with_parameter(d, k, pb[k] if t >= 1.0 else (1.0 - t) * pa[k] + t * pb[k])
        return DescribedWalker(d, source=getattr(source, "source", ""))

    end = a
    for k in changed:
        end = with_parameter(end, k, pb[k])
    return Stretch(name, at, tuple(changed)), end


def locked_description(d: dict[str, Any]) -> dict[str, Any]:
    """``d`` staying in its initial mode all stride: the initial mode's
    changes of mode without impact (a knee unlocking) dropped, the section's
    free rates and the impacts' releases with them (the knees locked)."""
    out = copy.deepcopy(d)
    for m in out["modes"]:
        if m["name"] == out["initial_mode"]:
            m["guards"] = [
                g
                for g in m["guards"]
                if not (g["outcome"]["type"] == "continue" and "lock" not in g["outcome"])
            ]
    out["section"].pop("free_rates", None)
    for imp in out["impacts"]:
        imp.pop("release", None)
    return out


#: the described walkers' routes: groups changed one after another
DESCRIBED_ORDERS: tuple[tuple[tuple[str, ...], ...], ...] = (
    (("feet", "masses"), ("slope",)),
    (("feet", "masses", "slope"),),
    (("masses",), ("feet",), ("slope",)),
)


def described_route(
    model: DescribedWalker, family: str, order: tuple[tuple[str, ...], ...] = DESCRIBED_ORDERS[0]
) -> Route:
    """(start walker, its gait, the stretches) to the described walker
    ``model``: from the same geometry with nearly all the mass at the hip
    (a point mass where the swing leg hangs; every body START_FOOT_RATIO of
    it), point feet, no springs or dampers, slope START_SLOPE and the joints
    held in the initial mode locked all stride, whose gait the simplest
    walker's formulas give; then the groups of ``order``; then the joints
    freed."""
    d = model.description
    target = copy.deepcopy(d)
    bodies = {b["name"]: b for b in target["bodies"]}
    points = {p["name"]: p for p in target["points"]}
    # where the start's masses sit: the hip, and each contact's centre (the
    # feet); massless in the target, so that it is the same walker
    body = bodies[d["section"]["removes"]]
    sites = [(body["parent"], list(body["joint"]["origin"]))]
    sites += [(c["body"], list(points[c["centre"]]["local"])) for c in target["contacts"]]
    slots = []  # (body, index of the added point mass)
    for name, at in sites:
        pms = bodies[name].setdefault("point_masses", [])
        pms.append({"mass": 0.0, "at": at})
        slots.append((name, len(pms) - 1))
    locked = locked_description(target)
    mass = model.total_mass()
    hip = mass * (1.0 - START_FOOT_RATIO) / (1.0 + (len(sites) - 1) * START_FOOT_RATIO)
    start = copy.deepcopy(locked)
    start["slope"] = START_SLOPE
    for c in start["contacts"]:
        c["radius"] = 0.0
    for b in start["bodies"]:
        # light, but with their inertia's shape: a body free to turn keeps
        # a mass matrix that can be inverted
        b["mass"] *= START_FOOT_RATIO
        if b["name"] == d["section"]["removes"]:
            # the hip's spring and damper (others hold up what they carry)
            b["joint"]["stiffness"] = b["joint"]["damping"] = 0.0
        for pm in b.get("point_masses", []):
            pm["mass"] *= START_FOOT_RATIO
    start_bodies = {b["name"]: b for b in start["bodies"]}
    for k, (name, j) in enumerate(slots):
        start_bodies[name]["point_masses"][j]["mass"] = hip if k == 0 else START_FOOT_RATIO * hip
    w0 = DescribedWalker(start)
    z0 = _settled(w0, w0.guess(family))
    stretches = []
    here = start
    for groups in order:
        s, here = _described_stretch(
            "the walker's " + ", ".join(groups), here, locked, groups, model
        )
        if s.changes:
            stretches.append(s)
    if locked != target:
        full = DescribedWalker(target, source=model.source)
        lifted = functools.partial(_relift, DescribedWalker(locked), full)
        stretches.append(
            Stretch("freeing the joints", lambda t: full, ("lock_knees",), lift=lifted)
        )
    return w0, z0, stretches


def planar_description(d: dict[str, Any]) -> dict[str, Any]:
    """The planar walker a 3-D description is when seen from the side: the
    lateral (y) offsets dropped, each body's radius of gyration from its
    inertia about the pitch axis, disks as round feet, no heading guard or
    mirror. A 3-D walker with no lateral offsets and no products of inertia
    walks its gaits straight downhill."""
    out = copy.deepcopy(d)
    out["space"] = 2
    out.pop("mirror", None)
    out.pop("parameters", None)
    flat = lambda v: [float(v[0]), 0.0, float(v[2])]  # noqa: E731
    for b in out["bodies"]:
        inertia = b.pop("inertia", None)
        if inertia is not None and b["mass"] > 0:
            b["gyration"] = math.sqrt(max(float(inertia[1][1]), 0.0) / b["mass"])
        b["com"] = flat(b["com"])
        for pm in b.get("point_masses", []):
            pm["at"] = flat(pm["at"])
        if "joint" in b:
            b["joint"]["origin"] = flat(b["joint"]["origin"])
            b["joint"].pop("axis", None)
    for p in out["points"]:
        p["local"] = flat(p["local"])
    for c in out["contacts"]:
        c.pop("kind", None)
    for m in out["modes"]:
        m["guards"] = [g for g in m["guards"] if g["kind"]["type"] != "turned"]
    return out


def _flat_3d(d: dict[str, Any]) -> dict[str, Any]:
    """``d`` (3-D) with no lateral offsets and a diagonal inertia: the walker
    whose straight gait is its planar description's."""
    out = copy.deepcopy(d)
    for b in out["bodies"]:
        b["com"][1] = 0.0
        for pm in b.get("point_masses", []):
            pm["at"][1] = 0.0
        if "joint" in b:
            b["joint"]["origin"][1] = 0.0
        if b.get("inertia") is not None:
            b["inertia"] = [
                [float(b["inertia"][i][j]) if i == j else 0.0 for j in range(3)] for i in range(3)
            ]
    for p in out["points"]:
        p["local"][1] = 0.0
    return out


def described3d_route(model: DescribedWalker, family: str) -> Route:
    """(start walker, its gait, the stretch) to a 3-D described walker: its
    planar description's gait (by the planar route), placed in the plane on
    the flat 3-D walker (no lateral offsets, no products of inertia), then
    the lateral offsets and the full inertia together."""
    planar = DescribedWalker(planar_description(model.description))
    z2 = gait_state(planar, family)
    x2 = planar.lift(z2)
    n = len(model.body_names)
    x3 = np.zeros(2 * (n + 2))
    x3[2 : 2 + n] = x2[:n]
    x3[n + 4 :] = x2[n:]
    target = copy.deepcopy(model.description)
    flat = _flat_3d(target)
    w_flat = DescribedWalker(flat, source=model.source)
    z0 = w_flat.project(x3)
    pa, pb = parameters(flat), parameters(target)
    changed = tuple(k for k in pa if pa[k] != pb[k])

    def at(t: float) -> Model:
        d = flat
        for k in changed:
            d = with_parameter(d, k, pb[k] if t >= 1.0 else (1.0 - t) * pa[k] + t * pb[k])
        return DescribedWalker(d, source=model.source)

    stretches = [Stretch("out of the plane", at, changed)] if changed else []
    return w_flat, z0, stretches


def _settled(model: Model, x: FloatArray, strides: int = 10) -> FloatArray:
    """Section coordinates after letting ``model`` walk up to ``strides``
    steps from ``x`` (towards a stable gait; the last state that walked)."""
    for _ in range(strides):
        step = model.stride(x)
        if step.status != "ok":
            break
        x = step.state
    return model.project(x)


def _relift(a: Model, b: Model, z: FloatArray) -> FloatArray:
    """Section coordinates of walker ``a`` as ``b``'s (the same state)."""
    return b.project(a.lift(z))


def routes(model: Model, family: str) -> list[Callable[[], Route]]:
    """The routes to ``model``'s gait, in the order they are tried."""
    if family not in FAMILIES:
        raise ValueError(f"gait: must be one of {FAMILIES}, got {family!r}")
    if isinstance(model, Simplest):
        return [lambda: simplest_route(model, family)]
    if hasattr(model, "planar_equivalent"):
        memo: list[FloatArray | GaitNotFound] = []

        def planar_state() -> FloatArray:
            # once for every order: the planar gait, or why there is none
            if not memo:
                try:
                    memo.append(gait_state(model.planar_equivalent(), family))  # type: ignore[attr-defined]
                except GaitNotFound as exc:
                    memo.append(exc)
            if isinstance(memo[0], GaitNotFound):
                raise memo[0]
            return memo[0]

        return [
            functools.partial(walker3d_route, model, family, o, planar_state)
            for o in WALKER3D_ORDERS
        ]
    if isinstance(model, DescribedWalker) and model.space == 3:
        return [functools.partial(described3d_route, model, family)]
    if isinstance(model, DescribedWalker):
        return [functools.partial(described_route, model, family, o) for o in DESCRIBED_ORDERS]
    if hasattr(model, "kneed") and "thigh" in model.params:
        return [functools.partial(planar_route, model, family, o) for o in PLANAR_ORDERS]
    raise ValueError(f"model: no homotopy route to a {type(model).__name__}")


def gait_state(model: Model, family: str = "long", opt: Options | None = None) -> FloatArray:
    """Section coordinates of a model's gait of one family, by homotopy.

    Continued from the simplest walker's gait of ``family`` along a route of
    walkers, to a fixed point to ``opt.tol``.

    Parameters
    ----------
    model : Model
        The walker.
    family : {"long", "short"}, optional
        The simplest walker's gait it is continued from.
    opt : Options, optional
        Corrector tolerances and step sizes (default ``Options()``).

    Returns
    -------
    numpy.ndarray, shape ``(section_dim,)``
        Independent section coordinates of the gait, rad and rad per time unit.

    Raises
    ------
    GaitNotFound
        With ``where`` set, when the route meets a fold or a fall.
    """
    opt = opt or Options()
    if isinstance(model, RimlessWheel):
        return model.project(model.guess("rolling"))
    first: GaitNotFound | None = None
    for make_route in routes(model, family):
        try:
            return _walk(*make_route(), family, opt)
        except GaitNotFound as exc:
            first = first or exc
    assert first is not None
    raise first


def _walk(
    start: Model, z: FloatArray, stretches: list[Stretch], family: str, opt: Options
) -> FloatArray:
    try:
        z = _solve(start, z, opt).z
    except GaitNotFound as exc:
        raise GaitNotFound(
            exc.reason,
            f"the start of the homotopy, {start!r}, has no {family} gait ({exc})",
            exc.residual,
            exc.state,
            where="start",
        ) from None
    branch: list[tuple[float, FloatArray]] = []
    for k, s in enumerate(stretches):
        if s.lift is not None:
            z = s.lift(z)
        if s.changes and s.changes[0] in ("lock_knees", "release_swing_knee"):
            z = _switch(s, z, branch, stretches[k - 1] if k else None, opt)
            continue
        z, branch = follow(s, z, opt)
    return z


def _slope_between(model: Model, a: float, b: float, t: float) -> Model:
    return model.replace(slope=(1 - t) * a + t * b)


def _switch(
    s: Stretch,
    z: FloatArray,
    branch: list[tuple[float, FloatArray]],
    previous: Stretch | None,
    opt: Options,
) -> FloatArray:
    """A discrete change (knees freed or released): Newton from the gait
    before it; failing that, from the points the previous stretch (the slope)
    passed, then the slope continued on the changed walker back to the end."""
    target = s.at(1.0)
    try:
        return _solve(target, z, opt).z
    except GaitNotFound as exc:
        first = exc
    if previous is None or len(branch) < 2:
        raise _stuck(s, 0.0, z, first, None)
    slope_end = float(target.params["slope"])
    for t, zb in reversed(branch[:-1]):
        m_prev = previous.at(t)
        slope_t = float(m_prev.params["slope"])
        changed = target.replace(slope=slope_t)
        zt = s.lift(zb) if s.lift is not None else zb
        try:
            zt = _solve(changed, zt, opt).z
        except GaitNotFound:
            continue
        back = Stretch(
            f"the slope after {s.name}",
            functools.partial(_slope_between, target, slope_t, slope_end),
            ("slope",),
        )
        try:
            return follow(back, zt, opt)[0]
        except GaitNotFound:
            continue
    # the changed walker's gaits may begin only on steeper slopes: the
    # unchanged gait up the slope, the change there, the slope back down
    # from the gait before the change (z is already lifted for it)
    detour = _steeper_switch(s, branch[-1][1], previous.at(1.0), slope_end, opt)
    if isinstance(detour, np.ndarray):
        return detour
    raise detour or _stuck(s, 0.0, z, first, None)


#: how much steeper than the walker's slope a discrete change is tried, when
#: it fails on the slopes the route passed (kneed walkers' free-knee gaits
#: often begin only on steeper slopes than their locked-knee ones)
STEEPER = (1.5, 2.5, 4.0)


def _steeper_switch(
    s: Stretch, z: FloatArray, before: Model, slope_end: float, opt: Options
) -> FloatArray | GaitNotFound | None:
    """The discrete change ``s`` made on a steeper slope (the gait ``z``
    before it, unlifted, followed up there), then the slope followed back
    to ``slope_end``: the
    gait, or why the way back stopped (it says how far down the changed
    walker's gaits go), or None when no steeper slope had a changed gait."""
    target = s.at(1.0)
    if not slope_end > 0.0:
        return None
    stopped: GaitNotFound | None = None
    z_up, slope_up = z, slope_end
    for factor in STEEPER:
        steeper = min(factor * slope_end, 0.3)
        if steeper <= slope_up:
            continue
        up = Stretch(
            f"the slope before {s.name}",
            functools.partial(_slope_between, before, slope_up, steeper),
            ("slope",),
        )
        try:
            z_up = follow(up, z_up, opt)[0]
        except GaitNotFound:
            return stopped
        slope_up = steeper
        zt = s.lift(z_up) if s.lift is not None else z_up
        try:
            zt = _solve(target.replace(slope=steeper), zt, opt).z
        except GaitNotFound:
            continue
        back = Stretch(
            f"the slope after {s.name} (made at slope {steeper:.4g})",
            functools.partial(_slope_between, target, steeper, slope_end),
            ("slope",),
        )
        try:
            return follow(back, zt, opt)[0]
        except GaitNotFound as exc:
            stopped = stopped or exc
    return stopped
