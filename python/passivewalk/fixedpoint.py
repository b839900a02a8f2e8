"""Fixed points of the stride map: the section map (the n-fold stride map in
the section's independent coordinates, Jacobians by the variational
equations or central differences, one failure convention) and the one
damped Newton search, shared by the gait search, the homotopy, the
continuation and the stability studies."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from ._core import EngineError
from ._validate import FloatArray
from .models import Model

METHODS = ("variational", "fd")

#: a residual this many times the integration tolerance (times the state's
#: size) is the precision floor: strides are not computed more exactly, so
#: Newton cannot reduce the residual below it
FLOOR_FACTOR = 100.0


class GaitNotFound(RuntimeError):
    """The Newton search for a gait cycle failed.

    Raised by :func:`find_gait`, the continuation and the analyses that search
    gaits (a ``RuntimeError``), and by every evaluation of the section map
    that falls (``fixedpoint.SectionMap``).

    Attributes
    ----------
    reason : str
        One of "fell", "numerical failure" (the engine's integrator failed),
        "singular", "no convergence", "fold".
    message : str
        What happened.
    residual : float
        The last residual norm (``inf`` if the first stride fell; NaN from
        one evaluation of the section map).
    state : numpy.ndarray, shape ``(dim,)``, or None
        The last iterate, a full section state.
    where : str
        Where a homotopy stopped ("" otherwise).
    model : Model or None
        The walker the homotopy stopped on (its gait there is ``state``;
        None otherwise): on a fold, where the gait family ends.
    """

    def __init__(
        self,
        reason: str,
        message: str,
        residual: float,
        state: FloatArray | None,
        where: str = "",
        model: Any = None,
    ) -> None:
        tail = f"; last residual {residual:.3e}" if not math.isnan(residual) else ""
        super().__init__(f"gait not found ({reason}): {message}{tail}")
        self.reason = reason
        self.message = message
        self.residual = residual
        self.state = state
        self.where = where
        self.model = model

    def __reduce__(self) -> tuple[Any, ...]:
        # pickled whole (a process pool sends it back from a worker)
        return (
            type(self),
            (self.reason, self.message, self.residual, self.state, self.where, self.model),
        )


class SectionMap:
    """The ``strides``-fold stride map of one model in section coordinates.

    The map in the section's independent coordinates, with its Jacobian: the
    one place the analyses
    (gait search, homotopy, continuation, control, residual checks) run
    strides from section coordinates.

    Parameters
    ----------
    model : Model
        The walker.
    strides : int, optional
        Strides per map (a period-``strides`` gait is a fixed point).
    rtol, atol : float, optional
        Tolerances of the strides.
    method : {"variational", "fd"}, optional
        How the Jacobian is computed: the variational equations (exact) or
        central differences of step ``fd_step``.
    fd_step : float, optional
        The step of the central differences (relative above 1).
    t_max : float, optional
        Longest step to integrate (``None``: the model's own bound).

    Notes
    -----
    One failure convention: an evaluation returns, or raises
    :class:`GaitNotFound` with ``reason`` "fell" (the walker fell, or no
    section state has the coordinates asked for; ``message`` says why) or
    "numerical failure" (the engine's integrator failed: its ``EngineError``
    is the cause), ``state`` the full section state it started from (or
    None) and ``residual`` NaN. The Newton search halves a step that fails
    this way; the callers that must go on (continuation, residual checks)
    catch it.
    """

    def __init__(
        self,
        model: Model,
        strides: int = 1,
        rtol: float = 1e-12,
        atol: float = 1e-12,
        method: str = "variational",
        fd_step: float = 1e-6,
        t_max: float | None = None,
    ) -> None:
        self.model = model
        self.strides = strides
        self.rtol = rtol
        self.atol = atol
        self.method = method
        self.fd_step = fd_step
        self.t_max = t_max
        #: the period of the strides of the last evaluation at section coordinates
        self.period = math.nan

    def run(
        self, x0: FloatArray, jacobian: bool
    ) -> tuple[FloatArray, list[Any], FloatArray | None]:
        """The strides from a full section state.

        Parameters
        ----------
        x0 : numpy.ndarray, shape ``(dim,)``
            A full section state (``model.state_names``).
        jacobian : bool
            Also integrate the variational equations.

        Returns
        -------
        tuple
            (the full state after the strides, the ``Step`` of each stride,
            the Jacobian of the strides in the full state, shape ``(dim,
            dim)``, or None when not asked for).

        Raises
        ------
        GaitNotFound
            The walker fell or the engine failed (see the class).
        """
        m = self.model
        x = x0
        steps = []
        jac = np.eye(m.dim) if jacobian else None
        for _ in range(self.strides):
            try:
                s = m.stride(x, self.rtol, self.atol, t_max=self.t_max, jacobian=jacobian)
            except EngineError as exc:
                raise GaitNotFound("numerical failure", str(exc), math.nan, x0) from exc
            if not s.ok:
                raise GaitNotFound("fell", s.reason, math.nan, x0)
            if jac is not None:
                assert s.jacobian is not None
                jac = s.jacobian @ jac
            steps.append(s)
            x = s.state
        return x, steps, jac

    def __call__(
        self, z: FloatArray, jacobian: bool = False
    ) -> tuple[FloatArray, FloatArray | None, float, FloatArray]:
        """The map at section coordinates ``z``.

        Parameters
        ----------
        z : numpy.ndarray, shape ``(section_dim,)``
            Independent section coordinates (``model.section_names``).
        jacobian : bool, optional
            Also the Jacobian, by the chosen ``method``.

        Returns
        -------
        tuple
            (the next ``z``; ``d next z / dz``, shape ``(section_dim,
            section_dim)``, or None; the time of the strides; the full
            section state after them).

        Raises
        ------
        GaitNotFound
            The walker fell, no section state has coordinates ``z``, or the
            engine failed (see the class).
        """
        m = self.model
        x0 = m.lift(z)
        if not np.all(np.isfinite(x0)):
            raise GaitNotFound(
                "fell",
                "no state of the section has these coordinates (both feet cannot touch)",
                math.nan,
                None,
            )
        use_var = jacobian and self.method == "variational"
        x1, steps, jx = self.run(x0, use_var)
        period = float(sum(s.period for s in steps))
        z1 = m.project(x1)
        jz = None
        if use_var:
            assert jx is not None
            jz = m.project_jacobian(x1) @ jx @ m.lift_jacobian(z)
        elif jacobian:
            jz = self._differences(lambda y: self(y)[0], z)
        self.period = period  # the differences' strides overwrote it
        return z1, jz, period, x1

    def section(self, z: FloatArray, jacobian: bool) -> tuple[FloatArray, FloatArray | None]:
        """The map without its period and end state.

        The period is kept in ``period``.

        Parameters
        ----------
        z : numpy.ndarray, shape ``(section_dim,)``
            Independent section coordinates.
        jacobian : bool
            Also the Jacobian, by the chosen ``method``.

        Returns
        -------
        tuple
            (the next ``z``, ``d next z / dz`` or None).

        Raises
        ------
        GaitNotFound
            As the map itself.
        """
        z1, jz, _, _ = self(z, jacobian)
        return z1, jz

    def full_jacobian(self, x0: FloatArray) -> FloatArray:
        """The Jacobian of the strides in the full section state.

        By the chosen ``method``.

        Parameters
        ----------
        x0 : numpy.ndarray, shape ``(dim,)``
            A full section state.

        Returns
        -------
        numpy.ndarray, shape ``(dim, dim)``
            ``d x_after / d x0``.

        Raises
        ------
        GaitNotFound
            As the map itself.
        """
        if self.method == "variational":
            _, _, j = self.run(x0, True)
            assert j is not None
            return j
        return self._differences(lambda y: self.run(y, False)[0], x0)

    def _differences(self, f: Any, x: FloatArray) -> FloatArray:
        """df/dx by central differences of step ``fd_step`` (relative above 1)."""
        n = x.shape[0]
        j = np.empty((n, n))
        for i in range(n):
            h = self.fd_step * max(1.0, abs(x[i]))
            xp, xm = x.copy(), x.copy()
            xp[i] += h
            xm[i] -= h
            j[:, i] = (f(xp) - f(xm)) / (2 * h)
        return j

    def floor(self, z: FloatArray) -> float:
        """The residual below which the strides' own error hides any progress.

        Parameters
        ----------
        z : numpy.ndarray, shape ``(section_dim,)``
            Where the residual is taken.

        Returns
        -------
        float
            ``FLOOR_FACTOR`` times the larger tolerance, times the size of
            ``z`` (at least 1).
        """
        scale = max(1.0, float(np.max(np.abs(z)))) if z.size else 1.0
        return FLOOR_FACTOR * max(self.rtol, self.atol) * scale


@dataclass(frozen=True)
class NewtonResult:
    z: FloatArray
    residual: float
    iterations: int
    jacobian: FloatArray
    #: True when the residual is above ``tol`` but at the precision floor
    at_floor: bool = False


def newton(fmap: SectionMap, z0: FloatArray, tol: float, max_iter: int) -> NewtonResult:
    """Damped Newton on g(z) = f(z) - z from ``z0``.

    Halves the step while the residual (max norm) grows. A residual that no
    step reduces is a success when it is at the precision floor of the strides
    (``fmap.floor``). Where J - I is singular (a family of gaits, an
    eigenvalue 1: a rimless wheel rolls steadily at any heading) the step is
    the least-squares one of least norm, towards the nearest gait of the
    family.

    Parameters
    ----------
    fmap : SectionMap
        The n-fold stride map in independent section coordinates.
    z0 : numpy.ndarray, shape ``(section_dim,)``
        Starting point, rad and rad per time unit.
    tol : float
        Tolerance on the max-norm residual.
    max_iter : int
        Most iterations.

    Returns
    -------
    NewtonResult
        ``z`` (shape ``(section_dim,)``), ``residual``, ``iterations``, the
        map's ``jacobian`` at ``z`` (shape ``(section_dim, section_dim)``) and
        ``at_floor`` (accepted at the precision floor, above ``tol``).

    Raises
    ------
    GaitNotFound
        The walker fell (or the engine failed) from the guess or on every
        damped step, J - I was not finite, or no convergence.
    """
    z = np.array(z0, dtype=float)
    model = fmap.model
    k = z.shape[0]
    try:
        fz, jz = fmap.section(z, True)
    except GaitNotFound as exc:
        what = "the walker fell" if exc.reason == "fell" else "the integrator failed"
        raise GaitNotFound(
            exc.reason, f"{what} from the guess ({exc.message})", math.inf, _lift(model, z)
        ) from exc.__cause__
    r = fz - z
    rn = float(np.max(np.abs(r)))
    it = 0
    while rn > tol:
        if it >= max_iter:
            if rn <= fmap.floor(z):
                break
            raise GaitNotFound("no convergence", f"{max_iter} Newton iterations", rn, model.lift(z))
        it += 1
        assert jz is not None
        a = jz - np.eye(k)
        if not np.all(np.isfinite(a)):
            raise GaitNotFound("singular", "the Newton matrix J - I is singular", rn, model.lift(z))
        if np.linalg.cond(a) > 1e14:
            # a family of gaits (an eigenvalue 1, e.g. a wheel's heading
            # across the slope): the least-squares step of least norm, to
            # the nearest gait of the family
            dz = np.linalg.lstsq(a, -r, rcond=1e-12)[0]
        else:
            dz = np.linalg.solve(a, -r)
        lam = 1.0
        accepted = False
        last_fall = ""
        while lam > 1e-4:
            zt = z + lam * dz
            try:
                ft, _ = fmap.section(zt, False)
            except GaitNotFound as exc:  # a fall or an engine failure: a shorter step
                last_fall = exc.message
                lam *= 0.5
                continue
            rt = float(np.max(np.abs(ft - zt)))
            if rt < rn or rt <= tol:
                accepted = True
                break
            lam *= 0.5
        if not accepted:
            if rn <= fmap.floor(z):
                # the strides' own error: this is as fixed as the point gets
                break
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
        except GaitNotFound as exc:  # pragma: no cover - the step above just succeeded
            raise GaitNotFound(exc.reason, exc.message, rn, model.lift(z)) from None
        r = fz - z
        rn = float(np.max(np.abs(r)))
    assert jz is not None
    return NewtonResult(z, rn, it, jz, at_floor=rn > tol)


def fixed_point(
    model: Model,
    z0: FloatArray,
    tol: float = 1e-11,
    max_iter: int = 25,
    rtol: float = 1e-12,
    atol: float = 1e-12,
) -> tuple[FloatArray, FloatArray, float] | None:
    """``newton`` on the one-stride map of ``model`` from ``z0`` (section
    coordinates), for the stability studies: (z, exact section Jacobian at z,
    period), or None when it fails (the walker falls, J - I is singular, no
    convergence) or stops at the precision floor short of ``tol`` (the
    studies difference and continue these gaits, so they are converged to
    ``tol`` or not at all)."""
    fmap = SectionMap(model, 1, rtol, atol)
    try:
        r = newton(fmap, z0, tol, max_iter)
    except GaitNotFound:
        return None
    if r.at_floor:
        return None
    return r.z, r.jacobian, fmap.period


def _lift(model: Model, z: FloatArray) -> FloatArray | None:
    try:
        return model.lift(z)
    except ValueError:
        return None
