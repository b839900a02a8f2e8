"""Gait cycles: fixed points of the stride map by damped Newton search, and
their stability from the eigenvalues of the stride-map Jacobian."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray
from .models import Model
from .results import Result, sort_eigenvalues
from .sectionmap import SectionMap

METHODS = ("variational", "fd")


class GaitNotFound(RuntimeError):
    """The Newton search for a gait cycle failed.

    ``reason`` is one of "fell", "singular", "no convergence"; ``residual`` the
    last residual norm; ``state`` the last iterate (full section state).
    """

    def __init__(
        self, reason: str, message: str, residual: float, state: FloatArray | None
    ) -> None:
        super().__init__(f"gait not found ({reason}): {message}; last residual {residual:.3e}")
        self.reason = reason
        self.residual = residual
        self.state = state


@dataclass(frozen=True)
class Gait(Result):
    """A gait cycle: a fixed point of the stride map (of its ``strides``-th iterate).

    ``state`` is the full state just after heelstrike; ``period`` the time of
    the whole cycle (the step period for a period-one gait); ``eigenvalues``
    the full set of the n x n stride-map Jacobian (``jacobian``), sorted by
    modulus, largest first; ``section_eigenvalues`` those of the Jacobian in
    the section's independent coordinates (``section_jacobian``), the
    non-trivial set.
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
        return self.max_abs_eigenvalue < 1.0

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
        """Plain JSON-ready numbers."""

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


class _Map(SectionMap):
    """The n-fold stride map in section coordinates, with Jacobians by the
    variational method or central differences; a fall raises ``_Fell``."""

    def __init__(
        self,
        model: Model,
        strides: int,
        rtol: float,
        atol: float,
        method: str,
        fd_step: float,
        t_max: float | None,
    ) -> None:
        super().__init__(model, strides, rtol, atol, t_max)
        self.method = method
        self.fd_step = fd_step

    def run(  # type: ignore[override]
        self, x0: FloatArray, jacobian: bool
    ) -> tuple[FloatArray, list[Any], FloatArray | None]:
        """(final state, steps, full Jacobian or None); raises _Fell."""
        r = super().run(x0, jacobian)
        if r is None:
            raise _Fell(self.reason)
        return r

    def section(self, z: FloatArray, jacobian: bool) -> tuple[FloatArray, FloatArray | None]:
        """z -> next z, and d(next z)/dz when asked (by the chosen method)."""
        x0 = self.model.lift(z)
        if not np.all(np.isfinite(x0)):
            raise _Fell("no state of the section has these coordinates (both feet cannot touch)")
        use_var = jacobian and self.method == "variational"
        x1, _, jx = self.run(x0, use_var)
        z1 = self.model.project(x1)
        if not jacobian:
            return z1, None
        if use_var:
            assert jx is not None
            return z1, self.model.project_jacobian(x1) @ jx @ self.model.lift_jacobian(z)
        k = z.shape[0]
        jz = np.empty((k, k))
        for i in range(k):
            h = self.fd_step * max(1.0, abs(z[i]))
            zp, zm = z.copy(), z.copy()
            zp[i] += h
            zm[i] -= h
            fp, _ = self.section(zp, False)
            fm, _ = self.section(zm, False)
            jz[:, i] = (fp - fm) / (2 * h)
        return z1, jz

    def full_jacobian(self, x0: FloatArray) -> FloatArray:
        if self.method == "variational":
            _, _, j = self.run(x0, True)
            assert j is not None
            return j
        n = x0.shape[0]
        j = np.empty((n, n))
        for i in range(n):
            h = self.fd_step * max(1.0, abs(x0[i]))
            xp, xm = x0.copy(), x0.copy()
            xp[i] += h
            xm[i] -= h
            fp, _, _ = self.run(xp, False)
            fm, _, _ = self.run(xm, False)
            j[:, i] = (fp - fm) / (2 * h)
        return j


class _Fell(Exception):
    pass


def find_gait(
    model: Model,
    guess: Any = "long",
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

    ``guess`` is a full section state, the section's independent coordinates,
    or a name the model's ``Model.guess`` understands ("long", "short").
    Newton's method on g(z) = f(z) - z in the independent coordinates, with
    step halving while the residual grows; the Jacobian is the exact
    variational one (``method="variational"``) or central differences
    (``method="fd"``). Raises ``GaitNotFound`` saying why it failed.

    ``swings = n`` searches a multiple-swing gait of a model with a ``swings``
    parameter (heelstrike at the n-th crossing of the heelstrike guard).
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
    if isinstance(guess, str):
        x_guess = model.guess(guess)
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
    fmap = _Map(model, period, rtol, atol, method, fd_step, t_max)
    z = model.project(x_guess)
    k = z.shape[0]
    try:
        fz, jz = fmap.section(z, True)
    except _Fell as exc:
        raise GaitNotFound(
            "fell", f"the walker fell from the guess ({exc})", math.inf, x_guess
        ) from None
    r = fz - z
    rn = float(np.max(np.abs(r)))
    it = 0
    while rn > tol:
        if it >= max_iter:
            raise GaitNotFound("no convergence", f"{max_iter} Newton iterations", rn, model.lift(z))
        it += 1
        assert jz is not None
        a = jz - np.eye(k)
        if not np.all(np.isfinite(a)) or np.linalg.cond(a) > 1e14:
            raise GaitNotFound("singular", "the Newton matrix J - I is singular", rn, model.lift(z))
        dz = np.linalg.solve(a, -r)
        lam = 1.0
        accepted = False
        last_fall = ""
        while lam > 1e-4:
            zt = z + lam * dz
            try:
                ft, _ = fmap.section(zt, False)
            except _Fell as exc:
                last_fall = str(exc)
                lam *= 0.5
                continue
            rt = float(np.max(np.abs(ft - zt)))
            if rt < rn or rt <= tol:
                accepted = True
                break
            lam *= 0.5
        if not accepted:
            if last_fall:
                raise GaitNotFound(
                    "fell", f"every damped Newton step fell ({last_fall})", rn, model.lift(z)
                )
            raise GaitNotFound(
                "no convergence", "no damped Newton step reduced the residual", rn, model.lift(z)
            )
        z = zt
        try:
            fz, jz = fmap.section(z, True)
        except _Fell as exc:  # pragma: no cover - the step above just succeeded
            raise GaitNotFound("fell", str(exc), rn, model.lift(z)) from None
        r = fz - z
        rn = float(np.max(np.abs(r)))
    found = _gait_at(model, fmap, z, rn, it, jz)
    object.__setattr__(found, "tolerances", {"rtol": rtol, "atol": atol, "tol": tol})
    return found


def _gait_at(
    model: Model, fmap: _Map, z: FloatArray, residual: float, iterations: int, jz: FloatArray | None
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
