"""Gradient search on a gait's largest eigenvalue modulus (Garcia thesis
section 5.4.2): the exact gradient of max |lambda| over the walker's
parameters, and a projected quasi-Newton search that keeps the gait's Newton
problem well conditioned. In the section's independent coordinates."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray
from .fixedpoint import fixed_point
from .gait import Gait, check_gait, find_gait
from .models import Model
from .params import check_param, param_value
from .progress import resolve as resolve_progress
from .results import Result, family_size, off_family_moduli
from .tables import _pandas


def _off_family(lam: np.ndarray) -> np.ndarray:
    """Indices of the eigenvalues but a gait family's (those 1 along it: a
    wheel's heading), which no parameter moves."""
    m = family_size(lam)
    return np.sort(np.argsort(np.abs(lam - 1.0))[m:])


def _objective(jz: FloatArray) -> float:
    """The largest eigenvalue modulus, a gait family's eigenvalues 1 left out."""
    return float(off_family_moduli(np.linalg.eigvals(jz))[0])


def _dominant(jz: FloatArray) -> tuple[complex, np.ndarray, np.ndarray]:
    """(lambda of largest modulus but a family's, right eigenvector v, left
    eigenvector w: w^H J = lambda w^H)."""
    lam, vr = np.linalg.eig(jz)
    keep = _off_family(lam)
    i = int(keep[np.argmax(np.abs(lam[keep]))])
    # among a complex pair, the one with positive imaginary part (either gives
    # the same derivative of the modulus)
    pair = keep[np.isclose(np.abs(lam[keep]), abs(lam[i]), rtol=1e-12, atol=0)]
    i = int(pair[np.argmax(lam[pair].imag)])
    lt, vl = np.linalg.eig(jz.T)  # J^T w = conj(lambda) w for a real J
    j = int(np.argmin(np.abs(lt - np.conj(lam[i]))))
    return complex(lam[i]), vr[:, i], vl[:, j]


def _cond(jz: FloatArray) -> float:
    """The condition number of J - I, a gait family's null directions (its
    eigenvalues 1) left out."""
    sv = np.linalg.svd(jz - np.eye(jz.shape[0]), compute_uv=False)
    m = family_size(np.linalg.eigvals(jz))
    return float(sv[0] / sv[-1 - m]) if sv[-1 - m] > 0 else math.inf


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
        return fixed_point(m, z, self.tol, rtol=self.rtol, atol=self.atol)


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
    """The largest eigenvalue modulus at a gait and its gradient in parameters.

    The objective of :func:`optimize_stability` and its gradient by the same
    method: left and right eigenvectors of the dominant eigenvalue and central
    differences, step ``fd_step * max(|p|, 0.1)``, of exact Jacobians at the
    gaits re-converged at p +- h.

    Parameters
    ----------
    model : Model
        The walker.
    gait : Gait
        A gait of ``model``.
    params : str or sequence of str, shape ``(k,)``
        The parameter names.
    fd_step : float, optional
        Relative step of the central differences.
    newton_tol : float, optional
        Newton's tolerance for the re-converged gaits.
    rtol, atol : float, optional
        Integrator tolerances.

    Returns
    -------
    max_abs_eigenvalue : float
        max |lambda| of the section Jacobian, dimensionless.
    gradient : numpy.ndarray, shape ``(k,)``
        d max|lambda| / d p, per the parameters' units.

    Raises
    ------
    ValueError
        ``gait``: not a gait of the model, or Newton fails on it; ``params``:
        not parameter names, or the family cannot be followed around the gait;
        ``fd_step``: not positive.
    """
    check_gait(model, gait)
    names, _, _ = _names_and_bounds(model, params, None)
    fd_step = v.positive(fd_step, "fd_step")
    p = np.array([param_value(model, n) for n in names])
    fam = _Family(model, names, newton_tol, rtol, atol)
    r = fixed_point(model, model.project(gait.state), newton_tol, rtol=rtol, atol=atol)
    if r is None:
        raise ValueError("gait: Newton on the given gait failed")
    z, jz, _ = r
    g = _gradient(fam, p, z, jz, fd_step * np.maximum(np.abs(p), 0.1))
    if g is None:
        raise ValueError("params: the gait family cannot be followed around this gait")
    return _objective(jz), g


@dataclass(frozen=True)
class StabilityOptimum(Result):
    """The end of a gradient search on the largest eigenvalue modulus.

    From :func:`optimize_stability`; ``k`` is the number of parameters and
    ``m`` the number of iterations plus one.

    Attributes
    ----------
    model : Model
        The walker at the parameters reached.
    gait : Gait
        Its gait.
    params : dict of str to float
        The parameters reached, in their units.
    max_abs_eigenvalue : float
        The gait's largest section eigenvalue modulus (but a gait family's
        eigenvalues 1, which no parameter moves: a wheel's heading).
    gradient : numpy.ndarray, shape ``(k,)``
        Its gradient in the named parameters there, per the parameters' units.
    history : dict of str to numpy.ndarray
        One entry per iteration: ``params`` (shape ``(m, k)``), ``objective``
        (max |lambda|), ``condition`` (cond(J - I) of the Newton problem),
        ``step`` (the parameter step that led there; 0 at the start) and
        ``gradient_norm`` (of the projected, scaled gradient), each of shape
        ``(m,)``.
    reason : str
        "local minimum", "bound", "conditioning wall", "max_iter" or "no
        descent" (see :func:`optimize_stability`).
    bounds : dict of str to (float, float)
        The bounds used.
    tolerances : dict
        The search's tolerances.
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
        """The search history as a table, one row per iteration (needs pandas).

        Returns
        -------
        pandas.DataFrame
            The parameters, objective, condition number, step and gradient norm.
        """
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
    """Minimise the largest eigenvalue modulus of a gait over model parameters.

    Follows the gait as the parameters change (thesis 5.4.3, figs. 5.9-5.10;
    [3-D stability](stability-3d.md)).

    Parameters
    ----------
    model : Model
        The walker.
    gait : Gait
        A gait of ``model``, the start.
    params : str or sequence of str, shape ``(k,)``
        The parameter names (``"leg.com"`` for a leg field).
    bounds : dict or sequence of (float, float), optional
        A dict name -> (low, high), or one pair per parameter, in the
        parameters' units; None for none. The start must lie inside.
    max_condition : float, optional
        Largest cond(J - I) of the Newton problem accepted (the conditioning
        wall).
    max_iter : int, optional
        Most iterations.
    tol : float, optional
        Tolerance on the norm of the projected scaled gradient.
    scales : array_like, shape ``(k,)``, optional
        Parameter scales (positive; default: the bound width when finite, else
        max(|p0|, 0.1)).
    step : float, optional
        Length of the first step, in scaled parameters.
    min_step : float, optional
        Smallest step before the search stops.
    fd_step : float, optional
        Relative step of the central differences of the Jacobian.
    newton_tol : float, optional
        Newton's tolerance at every iterate.
    rtol, atol : float, optional
        Integrator tolerances.
    progress : bool or callable, optional
        True or a callable ``progress(done, total)`` in iterations.

    Returns
    -------
    StabilityOptimum
        The parameters reached, the gait there, the history and why it stopped.

    Raises
    ------
    ValueError
        Naming the argument: ``params`` (not names, none, repeated, or the
        family cannot be followed around the start), ``bounds`` (malformed,
        naming another parameter, low >= high, or the start outside them),
        ``scales`` (not one positive value per parameter), ``gait`` (not a gait
        of the model), ``max_condition``, ``max_iter``, ``tol``, ``step``,
        ``min_step``, ``fd_step``.

    Notes
    -----
    Method:

    - every iterate is a converged fixed point: Newton (exact variational
      Jacobians) from the previous iterate's state, to ``newton_tol``;
    - the gradient of the modulus of the dominant eigenvalue lambda, with
      right and left eigenvectors ``J v = lambda v``, ``w^H J = lambda w^H``:
      ``d|lambda|/dp = Re(conj(lambda)/|lambda| * (w^H dJ/dp v) / (w^H v))``,
      where dJ/dp is the derivative of the section Jacobian along the gait
      family, taken by central differences (step ``fd_step`` times the
      parameter's scale) of exact Jacobians at the fixed points re-converged
      at p +- h. It is therefore a total derivative: it includes the fixed
      point's motion with p. (Where a dominant complex pair meets a real
      eigenvalue, max |lambda| has a kink and this is a one-sided gradient.)
    - projected quasi-Newton (BFGS) steps in scaled parameters
      ``(p - p0) / scales``, the first of length ``step``, clipped to
      ``bounds``, with backtracking: a trial step is halved when the walker has
      no gait there, when it does not lower the objective, or when the Newton
      problem's condition number cond(J - I) exceeds ``max_condition``: the
      thesis's conditioning wall (fig. 5.9), where the gait family is near a
      fold and its continuation becomes unreliable.

    Stops (``reason``): "local minimum" when the norm of the projected scaled
    gradient is below ``tol`` and no bound is active; "bound" when it is below
    ``tol`` with some parameter on its bound (a constrained minimum), or when
    every parameter is pinned to a bound; "conditioning wall" when the step
    fell below ``min_step`` because of refused ill-conditioned steps; "no
    descent" when it fell below ``min_step`` with no step lowering the
    objective (the gradient is too inaccurate there, or the objective has a
    kink); "max_iter" after ``max_iter`` iterations.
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
    first = fixed_point(model, z, newton_tol, rtol=rtol, atol=atol)
    if first is None:
        raise ValueError("gait: Newton on the given gait failed")
    z, jz, _ = first
    f = _objective(jz)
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
                ft = _objective(jt)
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
        max_abs_eigenvalue=_objective(final.section_jacobian),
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
