"""Stability of gait families over a walker's parameters (Garcia thesis
chapter 5, sections 5.4.1-5.4.3): one-parameter eigenvalue studies, a
gradient search on the largest eigenvalue modulus that keeps the gait's
Newton problem well conditioned, and a sampled global search for stable
gaits that runs in chunks on any executor.

Every quantity here is computed in the section's independent coordinates
(``model.section_names``): for the 3-D walker the 7 coordinates without
``pitch_swing``. On our one-step map the walker is mirrored left-right at
every heelstrike, so a symmetric gait is a fixed point and heading is an
ordinary section coordinate: no eigenvalue is set aside.
"""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _validate as v
from ._common import (
    SectionMap,
    check_gait,
    check_param,
    finite_range,
    model_at,
    param_value,
    run_chunks,
)
from ._validate import FloatArray
from .continuation import BifurcationPoint, continuation
from .gait import Gait, GaitNotFound, find_gait
from .models import Model
from .progress import resolve as resolve_progress
from .results import Result
from .tables import _cols, _eig_cols, _pandas


def _sort(ev: np.ndarray) -> np.ndarray:
    ev = np.asarray(ev, dtype=complex)
    return ev[np.lexsort((-ev.imag, -ev.real, -np.abs(ev)))]


def _fixed_point(
    model: Model,
    z0: FloatArray,
    tol: float = 1e-11,
    max_iter: int = 25,
    rtol: float = 1e-12,
    atol: float = 1e-12,
) -> tuple[FloatArray, FloatArray, float] | None:
    """Damped Newton on f(z) - z = 0 from ``z0`` in section coordinates:
    (z, exact section Jacobian at z, period), or None when it fails (the
    walker falls, J - I is singular, no convergence)."""
    fmap = SectionMap(model, 1, rtol, atol)

    def residual(z: FloatArray) -> tuple[FloatArray, float, FloatArray, float] | None:
        # f(z) - z, its max norm, the section Jacobian and the period
        r = fmap(z, True)
        if r is None:
            return None
        z1, jz, period, _ = r
        assert jz is not None
        res = z1 - z
        return res, float(np.max(np.abs(res))), jz, period

    z = np.array(z0, dtype=float)
    k = z.shape[0]
    r0 = residual(z)
    if r0 is None:
        return None
    res, rn, jz, period = r0
    for _ in range(max_iter):
        if rn <= tol:
            return z, jz, period
        a = jz - np.eye(k)
        if not np.all(np.isfinite(a)) or np.linalg.cond(a) > 1e14:
            return None
        dz = np.linalg.solve(a, -res)
        lam = 1.0
        while lam > 1e-3:
            zt = z + lam * dz
            rt = fmap(zt, False)
            if rt is not None and float(np.max(np.abs(rt[0] - zt))) < rn:
                break
            lam *= 0.5
        else:
            return None
        z = zt
        r1 = residual(z)
        if r1 is None:
            return None
        res, rn, jz, period = r1
    return (z, jz, period) if rn <= tol else None


# ----- one-parameter studies ------------------------------------------------


@dataclass(frozen=True)
class ParameterStudy(Result):
    """Eigenvalues along a gait family in one parameter (thesis figs. 5.5-5.8).

    Per point ``i``: ``values[i]`` the parameter, ``periods[i]`` the step
    period, ``states[i]`` the full section state, ``eigenvalues[i]`` every
    eigenvalue of the section Jacobian (independent coordinates), sorted by
    modulus, largest first; ``z1[i]`` and ``z2[i]`` the largest and
    second-largest moduli; ``stability_ratio[i] = z1[i] / z2[i]``. NaN rows
    are values where no gait was found (values form only).

    The stability ratio: the thesis plots "eigenvalue modulus and stability
    ratio" but its definition is not in our sources; we define it as
    z1 / z2, the factor by which the dominant mode outgrows (or outlasts)
    the next one per step. It is 1 when the dominant eigenvalues are a
    complex pair, and large when one mode dominates.

    ``folds``: the folds located on the branch (continuation form);
    ``end_reason`` why the family ended.
    """

    param: str
    values: FloatArray
    periods: FloatArray
    states: FloatArray
    eigenvalues: np.ndarray
    z1: FloatArray
    z2: FloatArray
    stability_ratio: FloatArray
    folds: list[BifurcationPoint]
    end_reason: str
    model: Model = field(repr=False, compare=False)
    tolerances: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    def __len__(self) -> int:
        return int(self.values.shape[0])

    @property
    def stable(self) -> np.ndarray:
        return np.asarray(self.z1 < 1.0)

    def to_dataframe(self) -> Any:
        """One row per point: the parameter, period, state, z1, z2, the
        stability ratio, stable, and every eigenvalue (real and imaginary)."""
        pd = _pandas()
        d: dict[str, Any] = {self.param: self.values, "period": self.periods}
        d.update(_cols("x", self.model.state_names, self.states))
        d.update({"z1": self.z1, "z2": self.z2, "stability_ratio": self.stability_ratio})
        d["stable"] = self.stable
        d.update(_eig_cols(self.eigenvalues))
        return pd.DataFrame(d)

    def __repr__(self) -> str:
        ok = np.isfinite(self.z1)
        zr = f"[{np.min(self.z1[ok]):.4g}, {np.max(self.z1[ok]):.4g}]" if ok.any() else "none found"
        return (
            f"ParameterStudy({self.param} from {self.values[0]:.6g} to {self.values[-1]:.6g}, "
            f"points={len(self)}, z1 in {zr}, stable points={int(self.stable.sum())}, "
            f"folds={[round(f.value, 8) for f in self.folds]}, end={self.end_reason!r})"
        )


def _moduli(eig: np.ndarray) -> tuple[FloatArray, FloatArray]:
    m = np.sort(np.abs(eig), axis=1)[:, ::-1]
    z2 = m[:, 1] if m.shape[1] > 1 else np.full(m.shape[0], np.nan)
    return np.ascontiguousarray(m[:, 0]), np.ascontiguousarray(z2)


def parameter_study(
    model: Model,
    gait: Gait,
    param: str,
    values_or_stop: Any,
    *,
    step: float | None = None,
    max_points: int = 200,
    tol: float = 1e-11,
    rtol: float = 1e-12,
    atol: float = 1e-12,
    progress: Any = None,
) -> ParameterStudy:
    """Eigenvalues of the gait family of ``gait`` in the model parameter
    ``param`` (any continuous parameter, ``"leg.com"`` for a leg field).

    ``values_or_stop`` a number: pseudo-arclength continuation
    (``passivewalk.continuation``) from the model's value to that one, with
    arclength ``step`` (default 2% of the distance) and at most
    ``max_points`` points; it passes folds and marks them (``folds``).
    An array of values: natural-parameter continuation through them, each
    gait found by Newton from the neighbouring value's state, outward from
    the model's value on both sides; NaN from a value where no gait is found
    on (a fold there shows as the end of the family, ``end_reason``). No
    Newton step is longer than the grid's smallest spacing: the way from the
    model's value to the grid is cut into such steps.

    Returns a :class:`ParameterStudy` (eigenvalues, z1, z2, stability ratio
    z1/z2, periods, states; see its docstring for the definitions).
    """
    param = check_param(model, param)
    check_gait(model, gait)
    tol = v.tolerance(tol, "tol")
    max_points = v.positive_int(max_points, "max_points")
    p0 = param_value(model, param)
    try:
        arr = (
            None
            if isinstance(values_or_stop, str)
            else np.atleast_1d(np.asarray(values_or_stop, dtype=float))
        )
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.ndim != 1 or arr.size == 0 or not np.all(np.isfinite(arr)):
        raise ValueError(
            f"values_or_stop: must be a number or an array of finite numbers, got {values_or_stop!r}"
        )
    if np.ndim(values_or_stop) == 0:
        stop = float(arr[0])
        if stop == p0:
            raise ValueError(f"values_or_stop: the stop equals the model's {param} = {p0}")
        h = v.positive(step, "step") if step is not None else 0.02 * abs(stop - p0)
        branch = continuation(
            model,
            gait,
            param,
            stop=stop,
            step=h,
            max_step=5 * h,
            max_points=max_points,
            tol=tol,
            rtol=rtol,
            atol=atol,
            progress=progress,
        )
        eig = np.asarray(branch.eigenvalues)
        z1, z2 = _moduli(eig)
        return ParameterStudy(
            param=param,
            values=np.asarray(branch.values),
            periods=np.asarray(branch.periods),
            states=np.asarray(branch.states),
            eigenvalues=eig,
            z1=z1,
            z2=z2,
            stability_ratio=z1 / z2,
            folds=list(branch.folds),
            end_reason=branch.end_reason,
            model=model,
            tolerances={"tol": tol, "rtol": rtol, "atol": atol},
        )
    vals = np.asarray(arr, dtype=float)
    report = resolve_progress(progress, f"parameter study in {param}")
    n = vals.size
    k = model.section_dim
    states = np.full((n, model.dim), np.nan)
    periods = np.full(n, np.nan)
    eig = np.full((n, k), np.nan + 0j)
    z_start = model.project(gait.state)
    order_up = [i for i in np.argsort(vals, kind="stable") if vals[i] >= p0]
    order_down = [i for i in np.argsort(-vals, kind="stable") if vals[i] < p0]
    ends = []
    done = 0
    # no jump longer than the grid's spacing (from the model's value to the
    # first value, too): Newton must stay on this gait's family
    spacing = np.diff(np.unique(np.append(vals, p0)))
    jump = float(np.min(spacing)) if spacing.size else 1.0
    for side in (order_up, order_down):
        z = z_start
        at = p0
        for i in side:
            r = None
            subs = max(1, math.ceil(abs(vals[i] - at) / jump - 1e-9))
            for pv in np.linspace(at, vals[i], subs + 1)[1:]:
                r = _fixed_point(model_at(model, param, float(pv)), z, tol, rtol=rtol, atol=atol)
                if r is None:
                    break
                z = r[0]
            done += 1
            if report is not None:
                report(done, n)
            if r is None:
                ends.append(f"no gait at {param} = {vals[i]:.8g}")
                break
            m = model_at(model, param, float(vals[i]))
            at = float(vals[i])
            z, jz, period = r
            states[i] = m.lift(z)
            periods[i] = period
            eig[i] = _sort(np.linalg.eigvals(jz))
    if report is not None:
        report(n, n)
    z1, z2 = _moduli(eig)
    return ParameterStudy(
        param=param,
        values=vals,
        periods=periods,
        states=states,
        eigenvalues=eig,
        z1=z1,
        z2=z2,
        stability_ratio=z1 / z2,
        folds=[],
        end_reason="; ".join(ends) if ends else "reached every value",
        model=model,
        tolerances={"tol": tol, "rtol": rtol, "atol": atol},
    )


# ----- gradient search on the largest eigenvalue modulus ---------------------


def _dominant(jz: FloatArray) -> tuple[complex, np.ndarray, np.ndarray]:
    """(lambda of largest modulus, right eigenvector v, left eigenvector w:
    w^H J = lambda w^H)."""
    lam, vr = np.linalg.eig(jz)
    i = int(np.argmax(np.abs(lam)))
    # among a complex pair, the one with positive imaginary part (either gives
    # the same derivative of the modulus)
    pair = np.nonzero(np.isclose(np.abs(lam), abs(lam[i]), rtol=1e-12, atol=0))[0]
    i = int(pair[np.argmax(lam[pair].imag)])
    lt, vl = np.linalg.eig(jz.T)  # J^T w = conj(lambda) w for a real J
    j = int(np.argmin(np.abs(lt - np.conj(lam[i]))))
    return complex(lam[i]), vr[:, i], vl[:, j]


def _cond(jz: FloatArray) -> float:
    return float(np.linalg.cond(jz - np.eye(jz.shape[0])))


class _Family:
    """The gait family over several parameters: the model at a parameter
    vector, its fixed point re-converged from a nearby state."""

    def __init__(
        self, model: Model, names: list[str], tol: float, rtol: float, atol: float
    ) -> None:
        self.model = model
        self.names = names
        self.tol = tol
        self.rtol = rtol
        self.atol = atol

    def at(self, p: FloatArray) -> Model:
        return self.model.replace(**{n: float(x) for n, x in zip(self.names, p, strict=True)})

    def solve(self, p: FloatArray, z: FloatArray) -> tuple[FloatArray, FloatArray, float] | None:
        try:
            m = self.at(p)
        except ValueError:  # outside the parameter's valid range
            return None
        return _fixed_point(m, z, self.tol, rtol=self.rtol, atol=self.atol)


def _gradient(
    fam: _Family, p: FloatArray, z: FloatArray, jz: FloatArray, h: FloatArray
) -> FloatArray | None:
    """d max|lambda| / dp by the left/right eigenvector formula, dJ/dp by
    central differences of exact Jacobians at the re-converged gaits."""
    lam, vr, vl = _dominant(jz)
    mod = abs(lam)
    denom = np.vdot(vl, vr)  # w^H v
    g = np.empty(p.size)
    for i in range(p.size):
        e = np.zeros(p.size)
        e[i] = h[i]
        a = fam.solve(p + e, z)
        b = fam.solve(p - e, z)
        if a is not None and b is not None:
            dj = (a[1] - b[1]) / (2 * h[i])
        elif a is not None:  # at the lower edge of the parameter's range: one-sided
            a2 = fam.solve(p + 2 * e, z)
            if a2 is None:
                return None
            dj = (-3 * jz + 4 * a[1] - a2[1]) / (2 * h[i])
        elif b is not None:  # at the upper edge
            b2 = fam.solve(p - 2 * e, z)
            if b2 is None:
                return None
            dj = (3 * jz - 4 * b[1] + b2[1]) / (2 * h[i])
        else:
            return None
        dlam = np.vdot(vl, dj @ vr) / denom
        g[i] = float(np.real(np.conj(lam) / mod * dlam))
    return g


def stability_gradient(
    model: Model,
    gait: Gait,
    params: Any,
    *,
    fd_step: float = 1e-4,
    newton_tol: float = 1e-11,
    rtol: float = 1e-12,
    atol: float = 1e-12,
) -> tuple[float, FloatArray]:
    """(max |lambda|, its gradient in ``params``) at ``gait``: the objective
    of :func:`optimize_stability` and its gradient by the same method (left
    and right eigenvectors of the dominant eigenvalue and central differences,
    step ``fd_step * max(|p|, 0.1)``, of exact Jacobians at the gaits
    re-converged at p +- h)."""
    check_gait(model, gait)
    names, _, _ = _names_and_bounds(model, params, None)
    fd_step = v.positive(fd_step, "fd_step")
    p = np.array([param_value(model, n) for n in names])
    fam = _Family(model, names, newton_tol, rtol, atol)
    r = _fixed_point(model, model.project(gait.state), newton_tol, rtol=rtol, atol=atol)
    if r is None:
        raise ValueError("gait: Newton on the given gait failed")
    z, jz, _ = r
    g = _gradient(fam, p, z, jz, fd_step * np.maximum(np.abs(p), 0.1))
    if g is None:
        raise ValueError("params: the gait family cannot be followed around this gait")
    return float(np.max(np.abs(np.linalg.eigvals(jz)))), g


@dataclass(frozen=True)
class StabilityOptimum(Result):
    """The end of a gradient search on the largest eigenvalue modulus.

    ``model`` is the walker at the parameters reached (``params``, a dict),
    ``gait`` its gait, ``max_abs_eigenvalue`` its largest section eigenvalue
    modulus, ``gradient`` its gradient in the named parameters there.
    ``history`` holds one entry per iteration: ``params`` (iterations x k),
    ``objective`` (max |lambda|), ``condition`` (cond(J - I) of the Newton
    problem), ``step`` (the parameter step that led there; 0 at the start)
    and ``gradient_norm`` (of the projected, scaled gradient). ``reason``:
    "local minimum", "bound", "conditioning wall", "max_iter" or "no
    descent" (see ``optimize_stability``).
    """

    model: Model
    gait: Gait
    params: dict[str, float]
    max_abs_eigenvalue: float
    gradient: FloatArray
    history: dict[str, FloatArray]
    reason: str
    bounds: dict[str, tuple[float, float]] = field(default_factory=dict)
    tolerances: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    def __post_init__(self) -> None:
        # (a loaded result has lists where tuples were saved)
        b = {str(k): (float(x[0]), float(x[1])) for k, x in self.bounds.items()}
        object.__setattr__(self, "bounds", b)

    @property
    def iterations(self) -> int:
        return int(len(self.history["objective"])) - 1

    @property
    def stable(self) -> bool:
        return self.max_abs_eigenvalue < 1.0

    def to_dataframe(self) -> Any:
        """One row per iteration: the parameters, objective, condition number,
        step and gradient norm."""
        pd = _pandas()
        h = self.history
        d: dict[str, Any] = {"iteration": np.arange(len(h["objective"]))}
        for i, n in enumerate(self.params):
            d[n] = h["params"][:, i]
        for k in ("objective", "condition", "step", "gradient_norm"):
            d[k] = h[k]
        return pd.DataFrame(d)

    def __repr__(self) -> str:
        ps = ", ".join(f"{k}={val:.6g}" for k, val in self.params.items())
        h = self.history["objective"]
        return (
            f"StabilityOptimum(max|lambda| {h[0]:.6g} -> {self.max_abs_eigenvalue:.6g}, "
            f"iterations={self.iterations}, reason={self.reason!r}, {ps})"
        )


def _names_and_bounds(
    model: Model, params: Any, bounds: Any
) -> tuple[list[str], FloatArray, FloatArray]:
    if isinstance(params, str):
        params = [params]
    try:
        names = [check_param(model, p) for p in params]
    except TypeError:
        raise ValueError(f"params: must be parameter names, got {params!r}") from None
    if not names:
        raise ValueError("params: name at least one parameter")
    if len(set(names)) != len(names):
        raise ValueError(f"params: a parameter is named twice in {names}")
    lo = np.full(len(names), -np.inf)
    hi = np.full(len(names), np.inf)
    if bounds is not None:
        if not isinstance(bounds, dict):
            if len(bounds) != len(names):
                raise ValueError(f"bounds: one (low, high) pair per parameter, got {bounds!r}")
            bounds = dict(zip(names, bounds, strict=True))
        for k, pair in bounds.items():
            if k not in names:
                raise ValueError(f"bounds: {k!r} is not one of the params {names}")
            if pair is None:
                continue
            a = -np.inf if pair[0] is None else float(pair[0])
            b = np.inf if pair[1] is None else float(pair[1])
            if not a < b or math.isnan(a) or math.isnan(b):
                raise ValueError(f"bounds: needs low < high for {k}, got {pair!r}")
            lo[names.index(k)], hi[names.index(k)] = a, b
    return names, lo, hi


def optimize_stability(
    model: Model,
    gait: Gait,
    params: Any,
    bounds: Any = None,
    max_condition: float = 1e6,
    max_iter: int = 30,
    tol: float = 1e-6,
    *,
    scales: Any = None,
    step: float = 0.05,
    min_step: float = 1e-6,
    fd_step: float = 1e-4,
    newton_tol: float = 1e-11,
    rtol: float = 1e-12,
    atol: float = 1e-12,
    progress: Any = None,
) -> StabilityOptimum:
    """Minimise the largest eigenvalue modulus max |lambda| of the gait over
    the named model parameters ``params``, following the gait as they change
    (thesis 5.4.3, figs. 5.9-5.10).

    Method:

    - every iterate is a converged fixed point: Newton (exact variational
      Jacobians) from the previous iterate's state, to ``newton_tol``;
    - the gradient of the modulus of the dominant eigenvalue lambda, with
      right and left eigenvectors ``J v = lambda v``, ``w^H J = lambda w^H``:
      ``d|lambda|/dp = Re(conj(lambda)/|lambda| * (w^H dJ/dp v) / (w^H v))``,
      where dJ/dp is the derivative of the section Jacobian along the gait
      family, taken by central differences (step ``fd_step`` times the
      parameter's scale) of exact Jacobians at the fixed points re-converged
      at p +- h. It is therefore a total derivative: it includes the
      fixed point's motion with p. (Where a dominant complex pair meets
      a real eigenvalue, max |lambda| has a kink and this is a one-sided
      gradient.)
    - projected quasi-Newton (BFGS) steps in scaled parameters
      ``(p - p0) / scales`` (default scale: the bound width when finite, else
      max(|p0|, 0.1)), the first of length ``step``, clipped to ``bounds``
      (a dict name -> (low, high), or one pair per parameter; None for
      none), with backtracking: a trial step is halved when the walker has
      no gait there, when it does not lower the objective, or when the
      Newton problem's condition number cond(J - I) exceeds
      ``max_condition``: the thesis's conditioning wall (fig. 5.9), where the
      gait family is near a fold and its continuation becomes unreliable.

    Stops (``reason``): "local minimum" when the norm of the projected scaled
    gradient is below ``tol`` and no bound is active; "bound" when it is
    below ``tol`` with some parameter on its bound (a constrained minimum),
    or when every parameter is pinned to a bound; "conditioning wall" when
    the step fell below ``min_step`` because of refused ill-conditioned
    steps; "no descent" when it fell below ``min_step`` with no step lowering
    the objective (the gradient is too inaccurate there, or the objective
    has a kink); "max_iter" after ``max_iter`` iterations.

    Returns a :class:`StabilityOptimum`.
    """
    check_gait(model, gait)
    names, lo, hi = _names_and_bounds(model, params, bounds)
    max_condition = v.positive(max_condition, "max_condition")
    max_iter = v.positive_int(max_iter, "max_iter")
    tol = v.tolerance(tol, "tol")
    step = v.positive(step, "step")
    min_step = v.positive(min_step, "min_step")
    fd_step = v.positive(fd_step, "fd_step")
    report = resolve_progress(progress, "optimize_stability")
    p = np.array([param_value(model, n) for n in names])
    if np.any(p < lo) or np.any(p > hi):
        raise ValueError(f"bounds: the start {dict(zip(names, p, strict=True))} is outside them")
    if scales is None:
        width = hi - lo
        sc = np.where(np.isfinite(width), width, np.maximum(np.abs(p), 0.1))
    else:
        sc = np.array([v.positive(x, "scales") for x in np.atleast_1d(scales)], dtype=float)
        if sc.size != p.size:
            raise ValueError(f"scales: one per parameter ({p.size}), got {sc.size}")
    fam = _Family(model, names, newton_tol, rtol, atol)
    h = fd_step * sc
    z = model.project(gait.state)
    first = _fixed_point(model, z, newton_tol, rtol=rtol, atol=atol)
    if first is None:
        raise ValueError("gait: Newton on the given gait failed")
    z, jz, _ = first
    f = float(np.max(np.abs(np.linalg.eigvals(jz))))
    g = _gradient(fam, p, z, jz, h)
    if g is None:
        raise ValueError("params: the gait family cannot be followed around the start")
    hist: dict[str, list[Any]] = {
        "params": [],
        "objective": [],
        "condition": [],
        "step": [],
        "gradient_norm": [],
    }

    def projected(gu: FloatArray, pp: FloatArray) -> tuple[FloatArray, np.ndarray]:
        active = ((pp <= lo) & (gu > 0)) | ((pp >= hi) & (gu < 0))
        return np.where(active, 0.0, gu), active

    def record(pp: FloatArray, ff: float, cc: float, ss: float, gn: float) -> None:
        hist["params"].append(pp.copy())
        hist["objective"].append(ff)
        hist["condition"].append(cc)
        hist["step"].append(ss)
        hist["gradient_norm"].append(gn)

    gu = g * sc  # gradient in scaled parameters
    pg, active = projected(gu, p)
    record(p, f, _cond(jz), 0.0, float(np.linalg.norm(pg)))
    hinv = np.eye(p.size) * (step / max(float(np.linalg.norm(pg)), 1e-300))
    reason = "max_iter"
    for it in range(max_iter):
        if report is not None:
            report(it, max_iter)
        if np.linalg.norm(pg) < tol:
            reason = "bound" if active.any() else "local minimum"
            break
        free = ~active
        d = np.zeros(p.size)
        hf = hinv[np.ix_(free, free)]
        d[free] = -hf @ pg[free]
        if float(d @ pg) >= 0:  # not a descent direction: restart BFGS
            hinv = np.eye(p.size) * (step / float(np.linalg.norm(pg)))
            d = -hinv @ pg
        lam = 1.0
        accepted = None
        refused_by_condition = False
        while True:
            du = lam * d
            pt = np.clip(p + du * sc, lo, hi)
            if np.array_equal(pt, p):
                break
            r = fam.solve(pt, z)
            if r is None:
                refused_by_condition = False
            else:
                zt, jt, _ = r
                ct = _cond(jt)
                ft = float(np.max(np.abs(np.linalg.eigvals(jt))))
                if ct > max_condition:
                    refused_by_condition = True
                elif ft < f:
                    accepted = (pt, zt, jt, ft, ct)
                    break
                else:
                    refused_by_condition = False
            lam *= 0.5
            if float(np.linalg.norm(lam * d)) < min_step:
                break
        if accepted is None:
            if np.all(active | (np.clip(p + d * sc, lo, hi) == p)):
                reason = "bound"
            else:
                reason = "conditioning wall" if refused_by_condition else "no descent"
            break
        pt, zt, jt, ft, ct = accepted
        gt = _gradient(fam, pt, zt, jt, h)
        if gt is None:
            reason = "no descent"
            break
        s_u = (pt - p) / sc
        gut = gt * sc
        y_u = gut - gu
        sy = float(s_u @ y_u)
        if sy > 1e-12 * float(np.linalg.norm(s_u) * np.linalg.norm(y_u)):
            rho = 1.0 / sy
            eye = np.eye(p.size)
            hinv = (eye - rho * np.outer(s_u, y_u)) @ hinv @ (
                eye - rho * np.outer(y_u, s_u)
            ) + rho * np.outer(s_u, s_u)
        p, z, jz, f, g, gu = pt, zt, jt, ft, gt, gut
        pg, active = projected(gu, p)
        record(p, f, ct, float(np.linalg.norm(s_u * sc)), float(np.linalg.norm(pg)))
    else:
        if np.linalg.norm(pg) < tol:
            reason = "bound" if active.any() else "local minimum"
    if report is not None:
        report(max_iter, max_iter)
    m = fam.at(p)
    final = find_gait(m, m.lift(z), rtol=rtol, atol=atol, tol=newton_tol)
    return StabilityOptimum(
        model=m,
        gait=final,
        params={n: float(x) for n, x in zip(names, p, strict=True)},
        max_abs_eigenvalue=final.max_abs_eigenvalue,
        gradient=g,
        history={k: np.array(val, dtype=float) for k, val in hist.items()},
        reason=reason,
        bounds={
            n: (float(a), float(b))
            for n, a, b in zip(names, lo, hi, strict=True)
            if np.isfinite(a) or np.isfinite(b)
        },
        tolerances={"tol": tol, "newton_tol": newton_tol, "rtol": rtol, "atol": atol},
    )


# ----- a sampled global search ------------------------------------------------

SAMPLERS = ("lhs", "sobol")


def _sample(n: int, k: int, seed: int, sampler: str) -> FloatArray:
    """n points in the unit cube [0, 1)^k, fixed by ``seed``."""
    if sampler == "lhs":
        # Latin hypercube: one point in each of n strata per coordinate
        rng = np.random.default_rng(seed)
        u = np.empty((n, k))
        for j in range(k):
            u[:, j] = (rng.permutation(n) + rng.random(n)) / n
        return u
    try:
        from scipy.stats import qmc
    except ImportError:
        raise ImportError("sampler='sobol' needs scipy: pip install scipy") from None
    return np.asarray(qmc.Sobol(k, scramble=True, seed=seed).random(n))


def _search_chunk(
    model: Model,
    names: list[str],
    p0: FloatArray,
    z0: FloatArray,
    samples: FloatArray,
    steps: int,
    tol: float,
    rtol: float,
    atol: float,
) -> tuple[np.ndarray, FloatArray]:
    """For each sample: the gait by natural-parameter continuation from the
    reference along the straight line p0 -> sample in ``steps`` steps (a
    failed step halved, down to a sixteenth); its
    section eigenvalues (sorted by modulus) and full state; NaN where any
    step fails."""
    fam = _Family(model, names, tol, rtol, atol)
    m = samples.shape[0]
    k = z0.shape[0]
    eig = np.full((m, k), np.nan + 0j)
    states = np.full((m, model.dim), np.nan)
    for i in range(m):
        z = np.array(z0, dtype=float)
        r = None
        t, dt = 0.0, 1.0 / steps
        while t < 1.0:
            tn = min(1.0, t + dt)
            r = fam.solve(p0 + tn * (samples[i] - p0), z)
            if r is None:
                dt /= 2  # a shorter step, down to a sixteenth of the first
                if dt < 1.0 / (16 * steps):
                    break
                continue
            t, z = tn, r[0]
        if r is None:
            continue
        eig[i] = _sort(np.linalg.eigvals(r[1]))
        states[i] = fam.at(samples[i]).lift(r[0])
    return eig, states


def _refine_one(
    model: Model,
    names: list[str],
    sample: FloatArray,
    state: FloatArray,
    bounds: dict[str, tuple[float, float]],
    max_iter: int,
    max_condition: float,
) -> StabilityOptimum | None:
    m = model.replace(**{n: float(x) for n, x in zip(names, sample, strict=True)})
    try:
        g = find_gait(m, state)
        return optimize_stability(
            m, g, names, bounds=bounds, max_iter=max_iter, max_condition=max_condition
        )
    except (GaitNotFound, ValueError):
        return None


@dataclass(frozen=True)
class StableGaitSearch(Result):
    """A sampled search for stable gaits (``search_stable_gaits``).

    ``samples`` (n x k) are the parameter sets, in the order of ``names``;
    ``max_abs_eigenvalue[i]`` the largest section eigenvalue modulus of the
    gait found there (NaN: none found), ``eigenvalues[i]`` all of them
    (sorted by modulus), ``states[i]`` the gait's full section state;
    ``best`` the gradient-search optima started from the best samples.
    """

    names: tuple[str, ...]
    lows: FloatArray
    highs: FloatArray
    samples: FloatArray
    max_abs_eigenvalue: FloatArray
    eigenvalues: np.ndarray
    states: FloatArray
    best: list[StabilityOptimum]
    seed: int
    sampler: str
    steps: int
    model: Model = field(repr=False, compare=False)

    @property
    def found(self) -> np.ndarray:
        return np.asarray(np.isfinite(self.max_abs_eigenvalue))

    @property
    def stable(self) -> np.ndarray:
        """Samples whose gait has every section eigenvalue inside the unit circle."""
        with np.errstate(invalid="ignore"):
            return np.asarray(self.max_abs_eigenvalue < 1.0)

    def __repr__(self) -> str:
        f = self.max_abs_eigenvalue[self.found]
        lo = f"{np.min(f):.4g}" if f.size else "nan"
        b = min((o.max_abs_eigenvalue for o in self.best), default=math.nan)
        return (
            f"StableGaitSearch(samples={self.samples.shape[0]}, params={list(self.names)}, "
            f"gaits found={int(self.found.sum())}, least max|lambda| sampled={lo}, "
            f"refined={b:.4g}, stable={int(self.stable.sum())})"
        )

    def to_dataframe(self) -> Any:
        """One row per sample: its parameters, max |lambda| and stable."""
        pd = _pandas()
        d: dict[str, Any] = {n: self.samples[:, i] for i, n in enumerate(self.names)}
        d["max_abs_eigenvalue"] = self.max_abs_eigenvalue
        d["stable"] = self.stable
        return pd.DataFrame(d)

    def report(self) -> str:
        """A text summary: the sampled ranges, the distribution of the
        largest modulus, the best samples and refined optima, and whether any
        gait is stable."""
        n = self.samples.shape[0]
        f = self.max_abs_eigenvalue[self.found]
        lines = [
            f"Search for stable gaits of {self.model!r}",
            f"{n} parameter sets ({self.sampler}, seed {self.seed}) in:",
        ]
        for name, a, b in zip(self.names, self.lows, self.highs, strict=True):
            lines.append(f"  {name:18s} [{a:.6g}, {b:.6g}]")
        lines.append(
            f"gaits found (continuation from the reference in {self.steps} steps): "
            f"{f.size} of {n} ({100.0 * f.size / max(n, 1):.0f}%)"
        )
        if f.size:
            q = np.quantile(f, [0.0, 0.25, 0.5, 0.75, 1.0])
            lines.append(
                "largest |lambda|: min {:.4g}, quartiles {:.4g} / {:.4g} / {:.4g}, max {:.4g}".format(
                    *q
                )
            )
            edges = [0.0, 1.0, 2.0, 3.0, 5.0, 10.0, np.inf]
            counts = np.histogram(f, bins=edges)[0]
            hist = ", ".join(
                f"[{a:g}, {b:g}): {c}"
                for a, b, c in zip(edges[:-1], edges[1:], counts, strict=True)
            )
            lines.append(f"  counts: {hist}")
            order = np.argsort(np.where(self.found, self.max_abs_eigenvalue, np.inf))
            lines.append("best samples:")
            for i in order[: min(3, f.size)]:
                ps = ", ".join(
                    f"{nm}={x:.5g}" for nm, x in zip(self.names, self.samples[i], strict=True)
                )
                lines.append(f"  max|lambda| {self.max_abs_eigenvalue[i]:.4g}: {ps}")
        if self.best:
            lines.append("refined by optimize_stability:")
            for o in self.best:
                ps = ", ".join(f"{nm}={x:.5g}" for nm, x in o.params.items())
                lines.append(
                    f"  max|lambda| {o.history['objective'][0]:.4g} -> {o.max_abs_eigenvalue:.4g}"
                    f" ({o.reason}): {ps}"
                )
        stable = int(self.stable.sum()) + sum(1 for o in self.best if o.stable)
        lines.append(
            f"stable gaits: {stable}"
            + (" (none found)" if stable == 0 else "")
            + ". Stable means every eigenvalue of the section Jacobian in the section's"
            " independent coordinates has modulus < 1. Heading is one of those"
            " coordinates: the one-step map mirrors the walker left-right at heelstrike,"
            " so a symmetric gait is a fixed point and no eigenvalue is set aside."
        )
        return "\n".join(lines)


def _fingerprint(**kw: Any) -> str:
    return json.dumps(kw, sort_keys=True)


def _load_chunks(path: Path, fingerprint: str) -> dict[int, tuple[np.ndarray, FloatArray]]:
    if not path.exists():
        return {}
    try:
        with np.load(path, allow_pickle=False) as f:
            meta = str(f["__search__"])
            done = {}
            for key in f.files:
                if key.endswith(".states"):
                    i = int(key.split(".")[0][1:])
                    eig = f[f"c{i}.eig_real"] + 1j * f[f"c{i}.eig_imag"]
                    done[i] = (eig, np.asarray(f[key]))
    except (OSError, ValueError, KeyError) as exc:
        raise ValueError(
            f"results_file: {str(path)!r} is not a search results file ({exc})"
        ) from None
    if meta != fingerprint:
        raise ValueError(
            f"results_file: {str(path)!r} holds a different search (model, ranges, n, seed, "
            "sampler, chunk or steps differ); give another file or delete it"
        )
    return done


def _save_chunks(
    path: Path, fingerprint: str, done: dict[int, tuple[np.ndarray, FloatArray]]
) -> None:
    arrays: dict[str, Any] = {"__search__": np.array(fingerprint)}
    for i, (eig, states) in done.items():
        arrays[f"c{i}.eig_real"] = np.ascontiguousarray(eig.real)
        arrays[f"c{i}.eig_imag"] = np.ascontiguousarray(eig.imag)
        arrays[f"c{i}.states"] = states
    tmp = path.with_name(path.name + ".partial")
    try:
        with tmp.open("wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, path)
    except OSError as exc:
        raise ValueError(f"results_file: cannot write {str(path)!r} ({exc.strerror})") from None


def search_stable_gaits(
    model: Model,
    gait: Gait,
    ranges: dict[str, Any],
    n: int,
    executor: Any = None,
    seed: int = 0,
    chunk: int = 8,
    results_file: Any = None,
    progress: Any = None,
    *,
    steps: int = 4,
    refine: int = 3,
    refine_iter: int = 5,
    sampler: str = "lhs",
    max_condition: float = 1e6,
    tol: float = 1e-11,
    rtol: float = 1e-12,
    atol: float = 1e-12,
) -> StableGaitSearch:
    """Sample ``n`` parameter sets in ``ranges`` (a dict of parameter name to
    (low, high)) and find each one's gait; then refine the best few by
    :func:`optimize_stability`.

    - Sampling: a Latin hypercube (``sampler="lhs"``, NumPy, no extra
      dependency) or a scrambled Sobol sequence (``"sobol"``, scipy), fixed
      by ``seed``.
    - Each gait: natural-parameter continuation from ``gait`` (a gait of
      ``model``) along the straight line from the model's parameters to the
      sample, in ``steps`` equal steps, each a Newton search from the
      previous step's state; a failed step is halved, down to a sixteenth.
      NaN where it still fails (the walker falls, no convergence): the
      family does not reach that sample this way.
    - Kept: every section eigenvalue and the largest modulus.
    - Refinement: ``optimize_stability`` (``refine_iter`` iterations, the
      ranges as bounds) from the ``refine`` best samples.

    Samples run in chunks of ``chunk`` on ``executor`` (any
    ``concurrent.futures.Executor`` or a ``dask.distributed.Client``; here
    when None); the refinements run there too. Results are identical for a
    fixed seed on any executor: a sample's gait depends only on the sample.
    ``results_file`` (``.npz``): completed chunks are saved as they finish,
    and a rerun with the same file (and the same search) skips them, so an
    interrupted search resumes. ``progress``: as for ``bifurcation_diagram``,
    in samples.
    """
    check_gait(model, gait)
    if not isinstance(ranges, dict) or not ranges:
        raise ValueError(f"ranges: must be a dict of parameter name to (low, high), got {ranges!r}")
    names = [check_param(model, p) for p in ranges]
    pairs = [finite_range(ranges[k], "ranges") for k in ranges]
    lows = np.array([a for a, _ in pairs])
    highs = np.array([b for _, b in pairs])
    n = v.positive_int(n, "n")
    chunk = v.positive_int(chunk, "chunk")
    steps = v.positive_int(steps, "steps")
    refine_iter = v.positive_int(refine_iter, "refine_iter")
    if isinstance(refine, bool) or not isinstance(refine, (int, np.integer)) or refine < 0:
        raise ValueError(f"refine: must be a non-negative integer, got {refine!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed: must be an integer, got {seed!r}")
    if sampler not in SAMPLERS:
        raise ValueError(f"sampler: one of {SAMPLERS}, got {sampler!r}")
    if executor is not None and not hasattr(executor, "submit"):
        raise ValueError(
            f"executor: must be a concurrent.futures.Executor or a dask Client, got {type(executor).__name__}"
        )
    report = resolve_progress(progress, "search for stable gaits")
    samples = lows + _sample(n, len(names), int(seed), sampler) * (highs - lows)
    p0 = np.array([param_value(model, k) for k in names])
    z0 = model.project(gait.state)
    bounds_list = [(a, min(a + chunk, n)) for a in range(0, n, chunk)]
    fp = _fingerprint(
        model=repr(model),
        gait=[float(x) for x in gait.state],
        names=names,
        lows=lows.tolist(),
        highs=highs.tolist(),
        n=n,
        seed=int(seed),
        sampler=sampler,
        chunk=chunk,
        steps=steps,
    )
    path = None
    if results_file is not None:
        path = Path(results_file)
        if path.suffix.lower() != ".npz":
            raise ValueError(f"results_file: must end in .npz, got {str(results_file)!r}")
    done = _load_chunks(path, fp) if path is not None else {}
    pending = [i for i in range(len(bounds_list)) if i not in done]
    args = [
        (model, names, p0, z0, samples[a:b], steps, tol, rtol, atol)
        for a, b in (bounds_list[i] for i in pending)
    ]
    count = sum(bounds_list[i][1] - bounds_list[i][0] for i in done)

    def finished(i: int, part: tuple[np.ndarray, FloatArray]) -> None:
        nonlocal count
        done[i] = part
        if path is not None:
            _save_chunks(path, fp, done)
        count += bounds_list[i][1] - bounds_list[i][0]
        if report is not None:
            report(count, n)

    if executor is None:
        for i, a in zip(pending, args, strict=True):
            finished(i, _search_chunk(*a))
    else:
        futures = [executor.submit(_search_chunk, *a) for a in args]
        for j, (i, f) in enumerate(zip(pending, futures, strict=True)):
            try:
                part = f.result()
            except Exception as exc:
                for g in futures[j + 1 :]:
                    cancel = getattr(g, "cancel", None)
                    if cancel is not None:
                        cancel()
                lo_i, hi_i = bounds_list[i]
                raise RuntimeError(
                    f"a chunk failed on a worker (samples {lo_i} .. {hi_i - 1}): {exc!r}"
                ) from exc
            finished(i, part)
    eig = np.concatenate([done[i][0] for i in range(len(bounds_list))], axis=0)
    states = np.concatenate([done[i][1] for i in range(len(bounds_list))], axis=0)
    mods = np.max(np.abs(eig), axis=1)
    order = [int(i) for i in np.argsort(np.where(np.isfinite(mods), mods, np.inf))]
    picks = [i for i in order if np.isfinite(mods[i])][:refine]
    bdict = {k: (float(a), float(b)) for k, a, b in zip(names, lows, highs, strict=True)}
    jobs = [(model, names, samples[i], states[i], bdict, refine_iter, max_condition) for i in picks]
    refined = run_chunks(
        executor, _refine_one, jobs, lambda j: f"refinement from sample {picks[j]}"
    )
    if report is not None:
        report(n, n)
    return StableGaitSearch(
        names=tuple(names),
        lows=lows,
        highs=highs,
        samples=samples,
        max_abs_eigenvalue=mods,
        eigenvalues=eig,
        states=states,
        best=[o for o in refined if o is not None],
        seed=int(seed),
        sampler=sampler,
        steps=steps,
        model=model,
    )
