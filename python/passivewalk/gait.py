"""Gait cycles: fixed points of the stride map by damped Newton search, and
their stability from the eigenvalues of the stride-map Jacobian."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from . import homotopy
from ._validate import FloatArray
from .fixedpoint import METHODS, GaitNotFound, NewtonResult, SectionMap, newton
from .models import Model, RimlessWheel
from .results import Result, asymptotically_stable, family_size, sort_eigenvalues

__all__ = ["METHODS", "Gait", "GaitNotFound", "find_gait"]


@dataclass(frozen=True)
class Gait(Result):
    """A gait cycle: a fixed point of the stride map (of its ``strides``-th iterate).

    Returned by :func:`find_gait`; not built directly. Units follow the model
    ([conventions](conventions.md#units)): "time unit" is ``sqrt(l/g)`` for a
    nondimensional model and s in SI, "length unit" leg lengths or m, "energy
    unit" ``M g l`` or J. ``passivewalk.units.gait_units(model)`` gives each
    field's unit as files record it.

    Attributes
    ----------
    state : numpy.ndarray, shape ``(dim,)``
        The full section state just after heelstrike (``model.state_names``):
        rad and rad per time unit.
    period : float
        Time of the whole cycle (the step period for a period-one gait), time
        unit.
    eigenvalues : numpy.ndarray of complex, shape ``(dim,)``
        Eigenvalues of the full ``dim x dim`` stride-map Jacobian
        (``jacobian``), sorted by modulus, largest first; some are exactly 0.
    section_eigenvalues : numpy.ndarray of complex, shape ``(section_dim,)``
        Those of the Jacobian in the section's independent coordinates
        (``section_jacobian``), the non-trivial set.
    jacobian : numpy.ndarray, shape ``(dim, dim)``
        d state after / d state before over the cycle.
    section_jacobian : numpy.ndarray, shape ``(section_dim, section_dim)``
        The same in the independent coordinates.
    residual : float
        Max-norm of the fixed-point residual, the section state's units.
    iterations : int
        Newton iterations taken.
    strides : int
        Steps in the cycle (1: period-one gait).
    method : str
        How the Jacobian was computed: "variational" or "fd".
    step_periods : tuple of float
        The time of each step, time unit.
    step_length, speed : float
        Length unit; length unit per time unit.
    collision_loss, heelstrike_loss, kneestrike_loss : float
        Energy lost per step in the collisions, energy unit.
    cost_of_transport : float
        Energy lost per step / (weight x step length), dimensionless.
    min_foot_clearance : float
        Length unit (NaN where not computed).
    min_knee_torque : float
        Stance knee locking torque, torque unit (kneed walkers).
    heelstrike_impulse : tuple of float, shape ``(2,)``
        Impulse on the new stance foot (along the slope, normal to it),
        momentum unit.
    knee_impulse : float
        Impulsive torque on the new swing knee, angular impulse unit.
    flags : tuple of str
        What is physically doubtful about the gait (scuffing, a buckling knee,
        ...).
    cycle_states : numpy.ndarray or None
        Section states of every step of a multi-stride cycle, shape
        ``(strides, dim)``.
    model : Model or None
        The walker the gait belongs to.
    tolerances : dict
        The ``rtol``, ``atol`` and ``tol`` of the search.
    """

    state: FloatArray
    period: float
    eigenvalues: np.ndarray
    section_eigenvalues: np.ndarray
    jacobian: FloatArray
    section_jacobian: FloatArray
    residual: float
    iterations: int
    strides: int = 1
    method: str = "variational"
    step_periods: tuple[float, ...] = ()
    step_length: float = math.nan
    speed: float = math.nan
    collision_loss: float = math.nan
    heelstrike_loss: float = math.nan
    kneestrike_loss: float = 0.0
    cost_of_transport: float = math.nan
    min_foot_clearance: float = math.nan
    min_knee_torque: float = math.nan
    heelstrike_impulse: tuple[float, float] = (math.nan, math.nan)
    knee_impulse: float = math.nan
    flags: tuple[str, ...] = ()
    cycle_states: FloatArray | None = field(default=None, repr=False)
    model: Model | None = field(default=None, repr=False, compare=False)
    #: the search's integration and residual tolerances (saved with the gait)
    tolerances: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    @property
    def max_abs_eigenvalue(self) -> float:
        return float(np.max(np.abs(self.section_eigenvalues)))

    @property
    def stable(self) -> bool:
        """Every eigenvalue modulus below 1; for one of a family of gaits
        (``family`` > 0) every one but the family's eigenvalues 1."""
        return asymptotically_stable(self.section_eigenvalues)

    @property
    def family(self) -> int:
        """The dimension of the family of gaits this gait is one of (its
        eigenvalues 1: a rimless wheel rolls steadily at any heading); 0 for
        an isolated gait."""
        return family_size(self.section_eigenvalues)

    @property
    def section_state(self) -> FloatArray:
        assert self.model is not None
        return self.model.project(self.state)

    def __repr__(self) -> str:
        ev = ", ".join(
            f"{e.real:.6g}{e.imag:+.6g}j" if abs(e.imag) > 0 else f"{e.real:.6g}"
            for e in self.section_eigenvalues
        )
        return (
            f"Gait(state={np.array2string(self.state, precision=9, separator=', ')}, "
            f"period={self.period:.10g}, strides={self.strides}, eigenvalues=[{ev}], "
            f"max|lambda|={self.max_abs_eigenvalue:.6g}, stable={self.stable})"
        )

    def as_dict(self) -> dict[str, Any]:
        """The gait as plain JSON-ready numbers.

        Returns
        -------
        dict
            The state, period, strides and step periods, the eigenvalues as
            ``[real, imaginary]`` pairs, ``max_abs_eigenvalue``, ``stable``, the
            residual, the characteristics and the flags (not the Jacobians).
        """

        def cplx(e: np.ndarray) -> list[list[float]]:
            return [[float(x.real), float(x.imag)] for x in e]

        return {
            "state": [float(x) for x in self.state],
            "period": self.period,
            "strides": self.strides,
            "step_periods": list(self.step_periods),
            "eigenvalues": cplx(self.eigenvalues),
            "section_eigenvalues": cplx(self.section_eigenvalues),
            "max_abs_eigenvalue": self.max_abs_eigenvalue,
            "stable": self.stable,
            "residual": self.residual,
            "step_length": self.step_length,
            "speed": self.speed,
            "collision_loss": self.collision_loss,
            "heelstrike_loss": self.heelstrike_loss,
            "kneestrike_loss": self.kneestrike_loss,
            "cost_of_transport": self.cost_of_transport,
            "min_foot_clearance": self.min_foot_clearance,
            "min_knee_torque": self.min_knee_torque,
            "heelstrike_impulse": list(self.heelstrike_impulse),
            "knee_impulse": self.knee_impulse,
            "flags": list(self.flags),
        }


def find_gait(
    model: Model,
    guess: Any = None,
    period: int = 1,
    method: str = "variational",
    *,
    rtol: float = 1e-12,
    atol: float = 1e-12,
    tol: float = 1e-11,
    max_iter: int = 50,
    fd_step: float = 1e-6,
    t_max: float | None = None,
    swings: int | None = None,
) -> Gait:
    """Find a gait cycle: a fixed point of the ``period``-fold stride map.

    Newton's method on g(z) = f(z) - z in the independent coordinates, with
    step halving while the residual grows; the Jacobian is the exact
    variational one (``method="variational"``) or central differences
    (``method="fd"``). A residual that no step reduces but that is at the
    precision floor of the strides (100 times the integration tolerance) is
    a success; ``Gait.residual`` reports it. See
    [conventions](conventions.md#the-stride-map-and-the-section).

    Parameters
    ----------
    model : Model
        The walker.
    guess : array_like or str or None, optional
        A full section state, shape ``(dim,)``, or the section's independent
        coordinates, shape ``(section_dim,)`` (rad and rad per time unit); or a
        name the model's ``Model.guess`` understands ("long", "short",
        "reference" for presets with a published gait, "rolling" for the
        rimless wheel). A name of a gait family ("long", "short") that does not
        converge from the model's own guess is continued from a walker whose
        gait is known (``passivewalk.homotopy``). ``None``: the search tries the
        preset's reference gait, the long gait by homotopy, the long gait from
        the model's own guess, then the short gait by homotopy; it finds a gait
        from the parameters alone whenever a homotopy's path reaches one.
    period : int, optional
        Number of strides in the cycle (positive).
    method : {"variational", "fd"}, optional
        How the Jacobian is computed.
    rtol, atol : float, optional
        Integrator tolerances (each in ``[1e-15, 1e-3]``).
    tol : float, optional
        Newton's tolerance on the max-norm residual, the section state's units.
    max_iter : int, optional
        Most Newton iterations (positive).
    fd_step : float, optional
        Step of the central differences (``method="fd"``).
    t_max : float, optional
        Longest step to integrate, time unit (``None``: the model's bound).
    swings : int, optional
        Search a multiple-swing gait of a model with a ``swings`` parameter
        (heelstrike at the n-th crossing of the heelstrike guard).

    Returns
    -------
    Gait
        The gait, its eigenvalues and characteristics.

    Raises
    ------
    GaitNotFound
        The search failed: ``reason`` says why, and after a homotopy ``where``
        says where.
    ValueError
        Naming the argument: ``guess`` of neither size or not finite, an
        unknown guess name, ``method``, ``period``, ``max_iter``, a tolerance
        out of range, ``swings`` for a model without the option.
    """
    if swings is not None:
        if "swings" not in model.params:
            raise ValueError(f"swings: {type(model).__name__} has no multiple-swing option")
        model = model.replace(swings=v.positive_int(swings, "swings"))
    if method not in METHODS:
        raise ValueError(f"method: must be one of {METHODS}, got {method!r}")
    period = v.positive_int(period, "period")
    max_iter = v.positive_int(max_iter, "max_iter")
    rtol = v.tolerance(rtol, "rtol")
    atol = v.tolerance(atol, "atol")
    tol = v.tolerance(tol, "tol")
    fd_step = v.tolerance(fd_step, "fd_step")
    fmap = SectionMap(model, period, rtol, atol, method, fd_step, t_max)
    if guess is None or isinstance(guess, str):
        res = _search_named(model, fmap, guess, tol, max_iter)
    else:
        g = v.as_vector(guess, "guess")
        if g.shape[0] == model.dim:
            x_guess = g
        elif g.shape[0] == model.section_dim:
            x_guess = model.lift(g)
        else:
            raise ValueError(
                f"guess: must have {model.dim} (full state) or {model.section_dim} (section) entries, got {g.shape[0]}"
            )
        res = newton(fmap, model.project(x_guess), tol, max_iter)
    found = _gait_at(model, fmap, res.z, res.residual, res.iterations, res.jacobian)
    object.__setattr__(found, "tolerances", {"rtol": rtol, "atol": atol, "tol": tol})
    return found


def _search_named(
    model: Model, fmap: SectionMap, name: str | None, tol: float, max_iter: int
) -> NewtonResult:
    """Newton from each start a guess name stands for, in turn (see find_gait)."""
    if name is None:
        if isinstance(model, RimlessWheel):
            tries: list[tuple[str, str]] = [("guess", "rolling")]
        else:
            tries = []
            if getattr(model, "reference_gait", None) is not None:
                tries.append(("guess", "reference"))
            tries += [("homotopy", "long"), ("guess", "long"), ("homotopy", "short")]
    elif name in homotopy.FAMILIES and not isinstance(model, RimlessWheel):
        tries = [("guess", name), ("homotopy", name)]
    else:
        tries = [("guess", name)]
    errors: list[GaitNotFound] = []
    for how, family in tries:
        try:
            if how == "guess":
                x = model.guess(family)
                z = model.project(x)
            else:
                z = homotopy.gait_state(model, family, homotopy.Options(strides=1))
            return newton(fmap, z, tol, max_iter)
        except GaitNotFound as exc:
            errors.append(exc)
        except ValueError:
            if len(tries) == 1:
                raise  # a bad name, or a guess this model has not: the caller's error
    # the most telling failure: a homotopy's (it says where), else the first
    told = [e for e in errors if e.where]
    raise told[0] if told else errors[0]


def _gait_at(
    model: Model,
    fmap: SectionMap,
    z: FloatArray,
    residual: float,
    iterations: int,
    jz: FloatArray | None,
) -> Gait:
    x0 = model.lift(z)
    _, steps, _ = fmap.run(x0, False)
    jfull = fmap.full_jacobian(x0)
    if jz is None:
        _, jz = fmap.section(z, True)
    assert jz is not None
    step_periods = tuple(float(s.period) for s in steps)
    total = float(sum(step_periods))
    if not total > 0:
        raise GaitNotFound(
            "no convergence",
            "converged to a step of zero duration (heelstrike at once), not a gait",
            residual,
            x0,
        )
    starts = [x0] + [s.state for s in steps[:-1]]
    lengths = [
        model.step_length(s.before_impact, start) for s, start in zip(steps, starts, strict=True)
    ]
    heel = [model.kinetic_energy(s.before_impact) - model.kinetic_energy(s.state) for s in steps]
    extra: dict[str, Any] = {}
    knee_loss = 0.0
    characteristics = getattr(model, "characteristics", None)
    if characteristics is not None:
        per_step = [characteristics(x) for x in starts]
        knee_loss = float(np.mean([c["kneestrike_loss"] for c in per_step]))
        extra = {
            "min_foot_clearance": min(c["min_foot_clearance"] for c in per_step),
            "min_knee_torque": min(c["min_knee_torque"] for c in per_step),
            "heelstrike_impulse": per_step[0]["heelstrike_impulse"],
            "knee_impulse": per_step[0]["knee_impulse"],
            "flags": tuple(sorted({f for c in per_step for f in c["flags"]})),
        }
    dist = float(sum(lengths))
    weight = model.total_mass() * model.gravity()
    heel_loss = float(sum(heel)) / len(steps)
    loss = heel_loss + knee_loss
    return Gait(
        state=x0,
        period=total,
        eigenvalues=sort_eigenvalues(np.linalg.eigvals(jfull)),
        section_eigenvalues=sort_eigenvalues(np.linalg.eigvals(jz)),
        jacobian=jfull,
        section_jacobian=jz,
        residual=residual,
        iterations=iterations,
        strides=fmap.strides,
        method=fmap.method,
        step_periods=step_periods,
        step_length=dist / len(steps),
        speed=dist / total,
        collision_loss=loss,
        heelstrike_loss=heel_loss,
        kneestrike_loss=knee_loss,
        cost_of_transport=loss * len(steps) / (weight * dist) if dist > 0 else math.nan,
        cycle_states=np.array([x0] + [s.state for s in steps[:-1]]),
        model=model,
        **extra,
    )


#: A gait handed to an analysis must be a fixed point to this residual.
GAIT_RESIDUAL = 1e-7


def gait_residual(model: Model, gait: Gait, rtol: float = 1e-12, atol: float = 1e-12) -> float:
    z = model.project(gait.state)
    try:
        r = SectionMap(model, gait.strides, rtol, atol)(z)
    except GaitNotFound:
        return math.inf
    return float(np.max(np.abs(r[0] - z)))


def check_gait(model: Model, gait: Any) -> Gait:
    """ValueError unless ``gait`` is a Gait that is a fixed point of ``model``'s map."""
    if not isinstance(gait, Gait):
        raise ValueError(f"gait: must be a Gait from find_gait, got {type(gait).__name__}")
    res = gait_residual(model, gait)
    if not res <= GAIT_RESIDUAL:
        raise ValueError(
            f"gait: not a fixed point of the {gait.strides}-stride map of {model!r} "
            f"(residual {res:.3e} > {GAIT_RESIDUAL:g}); find it with find_gait on this model"
        )
    return gait
