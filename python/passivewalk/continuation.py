"""Pseudo-arclength continuation of gait cycles in any model parameter, with
stability tracked along the branch, folds and period doublings located, and
switching onto the period-2 branch born at a period doubling."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray
from .fixedpoint import SectionMap
from .gait import Gait, GaitNotFound, check_gait, find_gait
from .models import Model
from .params import check_param, gait_range, model_at, param_value, warn_outside_gaits
from .progress import resolve as resolve_progress
from .results import FAMILY_TOL, Result, asymptotically_stable, sort_eigenvalues


@dataclass(frozen=True)
class BifurcationPoint(Result):
    """A fold or a period doubling located on a branch.

    A fold ("fold": an eigenvalue through +1, the branch turns back) or a
    period doubling ("period doubling": an eigenvalue through -1).

    Attributes
    ----------
    kind : {"fold", "period doubling"}
        What happens there.
    value : float
        The parameter there, in the parameter's unit.
    state : numpy.ndarray, shape ``(dim,)``
        The full section state, rad and rad per time unit.
    eigenvalues : numpy.ndarray of complex, shape ``(section_dim,)``
        The section eigenvalues.
    eigenvector : numpy.ndarray, shape ``(section_dim,)``
        The section eigenvector of the critical eigenvalue.
    index : int
        The branch point just before it.
    """

    kind: str
    value: float
    state: FloatArray
    eigenvalues: np.ndarray
    eigenvector: FloatArray
    index: int

    def __repr__(self) -> str:
        return f"BifurcationPoint({self.kind!r}, value={self.value:.10g})"


@dataclass(frozen=True)
class Branch(Result):
    """A branch of gait cycles (fixed points of the ``strides``-fold map).

    Returned by :func:`continuation` and :meth:`Branch.switch`. ``n`` below is
    the number of branch points.

    Attributes
    ----------
    param : str
        The continued parameter (``"slope"``, ``"thigh.mass"``, ...).
    values : numpy.ndarray, shape ``(n,)``
        The parameter at each point, in its unit (slope in rad).
    states : numpy.ndarray, shape ``(n, dim)``
        The full section state at each point, rad and rad per time unit.
    periods : numpy.ndarray, shape ``(n,)``
        The cycle time, time unit.
    eigenvalues : numpy.ndarray of complex, shape ``(n, section_dim)``
        The section eigenvalues, sorted by modulus.
    stable : numpy.ndarray of bool, shape ``(n,)``
        Whether every section eigenvalue is inside the unit circle (but a
        gait family's eigenvalues 1, see :func:`continuation`).
    folds, period_doublings : list of BifurcationPoint
        The bifurcations located on the branch. ``folds``: where a real
        eigenvalue crosses +1, a fold (kind "fold", the branch turns back in
        the parameter) or, where the branch goes on, a branch point (kind
        "branch point": a symmetry-breaking pitchfork, e.g. a wheel's lean
        mode turning stable).
    strides : int
        Steps per cycle.
    end_reason : str
        Why the branch ended (reached ``stop``, the walker fell, ...).
    model : Model
        The walker at the branch's start.
    options : dict
        The continuation's settings (``stop``, ``step``, tolerances).
    """

    param: str
    values: FloatArray
    states: FloatArray
    periods: FloatArray
    eigenvalues: np.ndarray
    stable: np.ndarray
    folds: list[BifurcationPoint]
    period_doublings: list[BifurcationPoint]
    strides: int
    end_reason: str
    model: Model = field(repr=False, compare=False)
    options: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    def __len__(self) -> int:
        return int(self.values.shape[0])

    @property
    def max_abs_eigenvalue(self) -> FloatArray:
        return np.asarray(np.max(np.abs(self.eigenvalues), axis=1))

    def __repr__(self) -> str:
        return (
            f"Branch({self.param} from {self.values[0]:.6g} to {self.values[-1]:.6g}, "
            f"points={len(self)}, strides={self.strides}, folds={[f.value for f in self.folds]}, "
            f"period_doublings={[p.value for p in self.period_doublings]}, end={self.end_reason!r})"
        )

    def gait(self, i: int) -> Gait:
        """The gait at one branch point, recomputed by :func:`find_gait`.

        Parameters
        ----------
        i : int
            Index of the branch point.

        Returns
        -------
        Gait
            The gait of the model at ``values[i]``.

        Raises
        ------
        GaitNotFound
            Newton fails from the stored state.
        """
        m = model_at(self.model, self.param, float(self.values[i]))
        return find_gait(m, self.states[i], period=self.strides)

    def switch(
        self,
        point: BifurcationPoint,
        stop: float | None = None,
        step: float | None = None,
        offset: float | None = None,
    ) -> Branch:
        """The period-2 branch born at a period doubling, continued.

        Finds a period-2 gait just past the bifurcation (parameter ``point.value
        +- offset``) from states displaced along the -1 eigenvector, then
        continues it.

        Parameters
        ----------
        point : BifurcationPoint
            A period doubling of this branch (``period_doublings``).
        stop : float, optional
            Where the new branch ends, parameter unit. Default: this branch's stop
            when it lies on the side the new branch exists, else back across the
            start of this branch.
        step : float, optional
            First arclength step (default: this branch's, or smaller against the
            orbit's split).
        offset : float, optional
            How far past ``point.value`` to look for the period-2 gait, parameter
            unit (default ``0.01 |value| + 1e-6``).

        Returns
        -------
        Branch
            The branch of ``2 * strides``-fold gaits.

        Raises
        ------
        ValueError
            ``point``: not a period doubling.
        GaitNotFound
            No period-2 gait near the period doubling.
        """
        if point.kind != "period doubling":
            raise ValueError(f"point: must be a period doubling, got a {point.kind}")
        opts = self.options
        off = float(offset) if offset is not None else 0.01 * abs(point.value) + 1e-6
        vec = point.eigenvector / np.linalg.norm(point.eigenvector)
        base = self.model
        last: Exception | None = None
        for side in (+1.0, -1.0):
            p = point.value + side * off
            m = model_at(base, self.param, p)
            try:
                g1 = find_gait(m, point.state, period=self.strides)
            except GaitNotFound as exc:
                last = exc
                continue
            z1 = m.project(g1.state)
            for amp in (1e-3, 3e-3, 1e-2, 3e-2, 6e-2):
                for sgn in (1.0, -1.0):
                    try:
                        g2 = find_gait(m, z1 + sgn * amp * vec, period=2 * self.strides)
                    except GaitNotFound as exc:
                        last = exc
                        continue
                    assert g2.cycle_states is not None
                    split = float(
                        np.max(np.abs(g2.cycle_states[0] - g2.cycle_states[self.strides]))
                    )
                    if split > 1e-7:
                        target = stop
                        if target is None:
                            own = float(opts["stop"])
                            target = (
                                own
                                if (own - point.value) * side > 0
                                else point.value + side * 10 * off
                            )
                        # start with steps small against the orbit's split, so the
                        # corrector cannot fall back onto the period-1 branch
                        h = step if step is not None else min(float(opts["step"]), split / 4)
                        return continuation(
                            base,
                            g2,
                            self.param,
                            stop=target,
                            step=h,
                            max_step=20 * h,
                            max_points=int(opts["max_points"]),
                            _start_value=p,
                        )
        raise GaitNotFound(
            "no convergence",
            f"no period-2 gait found near the period doubling at {self.param} = {point.value:.8g} ({last})",
            math.nan,
            point.state,
        )


class _Problem:
    """F(z, p) = f^n(z; p) - z and its Jacobian in u = (z, p)."""

    def __init__(self, model: Model, param: str, strides: int, rtol: float, atol: float) -> None:
        self.model = model
        self.param = param
        #: why the last parameter value asked for had no model ("" if none)
        self.outside = ""
        self.strides = strides
        self.rtol = rtol
        self.atol = atol
        #: phase conditions (m x k) holding a gait family's position
        #: (``neutral``): rows e with e.(z - anchor) = 0
        self.phase = np.zeros((0, 0))
        self.anchor = np.zeros(0)

    def hold_families(self, z: FloatArray, jz: FloatArray) -> None:
        """Where the start gait is one of a family (eigenvalues 1 of J: a
        wheel rolls steadily at any heading), hold its place in the family:
        a phase condition along each neutral direction."""
        self.phase = neutral_directions(jz)
        self.anchor = np.array(z, dtype=float)

    def phase_rows(self, k: int) -> FloatArray:
        """The phase conditions' rows in u = (z, p)."""
        return np.hstack([self.phase, np.zeros((self.phase.shape[0], 1))]).reshape(-1, k + 1)

    def phase_residual(self, u: FloatArray) -> FloatArray:
        if not self.phase.size:
            return np.zeros(0)
        return np.asarray(self.phase @ (u[:-1] - self.anchor))

    def map(self, p: float) -> SectionMap | None:
        """The section map at parameter value ``p``; None where the model
        does not exist (e.g. a negative stiffness: the branch's bound)."""
        try:
            model = model_at(self.model, self.param, p)
        except ValueError as exc:
            self.outside = str(exc)
            return None
        return SectionMap(model, self.strides, self.rtol, self.atol)

    def _apply(self, p: float, z: FloatArray, jacobian: bool = False) -> Any:
        m = self.map(p)
        if m is None:
            return None
        try:
            return m(z, jacobian)
        except GaitNotFound:
            return None  # the corrector's convention: None where it cannot go

    def residual(self, u: FloatArray) -> FloatArray | None:
        r = self._apply(float(u[-1]), u[:-1])
        return None if r is None else r[0] - u[:-1]

    def jacobian(self, u: FloatArray) -> tuple[FloatArray, FloatArray, FloatArray, float] | None:
        """(F, dF/du (k x k+1), J_z, period), None when the walker fell."""
        z, p = u[:-1], float(u[-1])
        r = self._apply(p, z, True)
        if r is None:
            return None
        z1, jz, period, _ = r
        assert jz is not None
        h = 1e-6 * max(abs(p), 1e-3)
        rp = self._apply(p + h, z)
        rm = self._apply(p - h, z)
        if rp is not None and rm is not None:
            fp = (rp[0] - rm[0]) / (2 * h)
        else:
            # at a bound of the parameter (a stiffness of 0): a second-order
            # one-sided difference into the side where the model exists
            side = 1.0 if rm is None else -1.0
            r1 = self._apply(p + side * h, z)
            r2 = self._apply(p + 2 * side * h, z)
            if r1 is None or r2 is None:
                return None
            fp = side * (-3 * z1 + 4 * r1[0] - r2[0]) / (2 * h)
        k = z.shape[0]
        d = np.hstack([jz - np.eye(k), fp[:, None]])
        return z1 - z, d, jz, period


@dataclass
class _Point:
    u: FloatArray
    jz: FloatArray
    period: float
    tangent: FloatArray


def neutral_directions(jz: FloatArray, tol: float = FAMILY_TOL) -> FloatArray:
    """The directions of the family of gaits through a gait.

    Real right eigenvectors of the stride Jacobian ``jz`` for eigenvalues
    within ``tol`` of 1.

    Parameters
    ----------
    jz : numpy.ndarray, shape (k, k)
        The stride Jacobian on the section.
    tol : float, optional
        How near 1 an eigenvalue is a family's.

    Returns
    -------
    numpy.ndarray, shape (m, k)
        One unit row per neutral direction (m = 0 for an isolated gait).
    """
    w, vecs = np.linalg.eig(jz)
    near = [i for i in range(w.shape[0]) if abs(w[i] - 1.0) < tol]
    rows = np.real(vecs[:, near]).T
    return np.asarray(rows / np.linalg.norm(rows, axis=1, keepdims=True)) if near else rows


def _tangent(d: FloatArray, previous: FloatArray | None, direction: float) -> FloatArray:
    """Unit null vector of the k x (k+1) matrix d (with any phase rows),
    oriented along ``previous`` (or with sign(dp) = direction for the first
    point)."""
    _, _, vh = np.linalg.svd(d)
    t = vh[-1]
    if previous is not None:
        if float(t @ previous) < 0:
            t = -t
    elif t[-1] * direction < 0:
        t = -t
    return np.asarray(t / np.linalg.norm(t))


def _correct(
    prob: _Problem, u_pred: FloatArray, t: FloatArray | None, tol: float, max_iter: int = 10
) -> tuple[FloatArray, tuple[FloatArray, FloatArray, FloatArray, float], int] | None:
    """Newton on F = 0 with the arclength condition t.(u - u_pred) = 0 (or
    with the parameter held when t is None); on a gait family with its phase
    conditions too, by least squares (F's rows are then dependent)."""
    u = u_pred.copy()
    for it in range(max_iter + 1):
        j = prob.jacobian(u)
        if j is None:
            return None
        f, d, _, _ = j
        g = prob.phase_residual(u)
        if float(np.max(np.abs(f))) <= tol and (not g.size or float(np.max(np.abs(g))) <= tol):
            return u, j, it
        if it == max_iter:
            return None
        k = f.shape[0]
        if g.size:
            rows = [d, prob.phase_rows(k)]
            rhs = [-f, -g]
            if t is None:
                rows.append(np.eye(1, k + 1, k))  # the parameter held
            else:
                rows.append(t[None, :])
            rhs.append(np.zeros(1))
            a = np.vstack(rows)
            if not np.all(np.isfinite(a)):
                return None
            du = np.linalg.lstsq(a, np.concatenate(rhs), rcond=1e-12)[0]
        elif t is None:
            a = d[:, :k]
            if np.linalg.cond(a) > 1e14:
                return None
            du = np.append(np.linalg.solve(a, -f), 0.0)
        else:
            a = np.vstack([d, t[None, :]])
            if not np.all(np.isfinite(a)) or np.linalg.cond(a) > 1e14:
                return None
            du = np.linalg.solve(a, np.append(-f, 0.0))
        u = u + du
        if not np.all(np.isfinite(u)):
            return None
    return None


def _tests(jz: FloatArray, families: int = 0) -> tuple[float, float]:
    """Test functions: det(J - I) (fold) and det(J + I) (period doubling); on
    a gait family of ``families`` neutral directions, the fold's is the
    product of (lambda - 1) over the eigenvalues but those nearest 1."""
    k = jz.shape[0]
    doubling = float(np.linalg.det(jz + np.eye(k)))
    if not families:
        return float(np.linalg.det(jz - np.eye(k))), doubling
    w = np.linalg.eigvals(jz)
    rest = w[np.argsort(np.abs(w - 1.0))[families:]]
    return float(np.real(np.prod(rest - 1.0))), doubling


def _locate(
    prob: _Problem,
    a: _Point,
    b: _Point,
    which: int,
    tol: float,
) -> tuple[FloatArray, FloatArray] | None:
    """The point between a and b where test function ``which`` (0 fold, 1 period
    doubling) vanishes: Illinois regula falsi on the arclength from a."""
    s_b = float(a.tangent @ (b.u - a.u))
    if s_b == 0.0:
        return None

    def at(s: float) -> tuple[float, FloatArray, FloatArray] | None:
        u_pred = a.u + s * a.tangent
        r = _correct(prob, u_pred, a.tangent, tol)
        if r is None:
            return None
        u, j, _ = r
        return _tests(j[2], m)[which], u, j[2]

    m = prob.phase.shape[0]
    lo, hi = 0.0, s_b
    f_lo = _tests(a.jz, m)[which]
    f_hi = _tests(b.jz, m)[which]
    best = (b.u, b.jz)
    side = 0
    for _ in range(60):
        s = (lo * f_hi - hi * f_lo) / (f_hi - f_lo)
        r = at(s)
        if r is None:
            return None
        f, u, jz = r
        best = (u, jz)
        if abs(hi - lo) < 1e-13 * (1 + abs(s_b)) or f == 0.0:
            break
        if (f > 0) == (f_hi > 0):
            hi, f_hi = s, f
            if side == -1:
                f_lo /= 2
            side = -1
        else:
            lo, f_lo = s, f
            if side == 1:
                f_hi /= 2
            side = 1
        if abs(f) < 1e-13:
            break
    return best


def continuation(
    model: Model,
    gait: Gait,
    param: str = "slope",
    stop: float | None = None,
    step: float = 2e-3,
    *,
    max_step: float | None = None,
    min_step: float = 1e-7,
    max_points: int = 2000,
    tol: float = 1e-11,
    rtol: float = 1e-12,
    atol: float = 1e-12,
    progress: Any = None,
    _start_value: float | None = None,
) -> Branch:
    """Continue a gait along a model parameter (pseudo-arclength continuation).

    Arclength ``step`` in the space of section coordinates and parameter,
    adapted between ``min_step`` and ``max_step``. Every point is a fixed point
    to ``tol``, with its eigenvalues and stability; folds and period doublings
    are located on the branch by regula falsi on det(J - I) and det(J + I).
    See [analyses](analyses.md). When the gait is one of a family (eigenvalues 1
    of its stride Jacobian: a rimless wheel rolls steadily at any heading) the
    branch holds its place in the family by a phase condition along each
    neutral direction (the equations solved by least squares), and the fold
    test leaves those eigenvalues out.

    Parameters
    ----------
    model : Model
        The walker.
    gait : Gait
        A fixed point of ``model``'s stride map, from :func:`find_gait`.
    param : str, optional
        The model parameter to continue in: a name in ``model.params``, or a
        segment's or leg's field as ``"thigh.mass"``, ``"leg.com"``.
    stop : float, optional
        Where the branch ends, in the parameter's unit (slope in rad). With no
        ``stop``, the branch goes up to the end of the range where the model's
        family has gaits (a slope of 0.0195 for the simplest walker, 0.3 for
        the planar and 3-D walkers), or to twice the parameter's value (1 when
        it is 0) for other parameters; it ends earlier where the walker falls
        (``Branch.end_reason``).
    step : float, optional
        First arclength step (positive).
    max_step : float, optional
        Largest step (default ``5 * step``).
    min_step : float, optional
        Smallest step before the continuation gives up.
    max_points : int, optional
        Most branch points.
    tol : float, optional
        Newton's tolerance at each point.
    rtol, atol : float, optional
        Integrator tolerances.
    progress : None, bool or callable, optional
        None (a bar on a terminal for calls over two seconds), False, True for
        a progress bar, or a callable ``progress(done, total)`` called at each
        branch point with the percentage of the way to ``stop`` covered (total
        100; see ``passivewalk.progress``).

    Returns
    -------
    Branch
        The branch, its stability and its folds and period doublings.

    Raises
    ------
    ValueError
        Naming the argument: an unknown or non-continuous ``param``, a
        non-finite ``stop``, a non-positive ``step``, ``max_step`` or
        ``min_step``, ``max_points``, ``tol``; ``gait`` not a fixed point of
        ``model``'s map (or Newton fails on it).
    """
    param = check_param(model, param)
    if stop is None:
        stop = default_stop(model, param)
    stop = v.finite(stop, "stop")
    report = resolve_progress(progress, f"continuation in {param} to {stop:.6g}", unit="%")
    step = v.positive(step, "step")
    max_step = v.positive(max_step, "max_step") if max_step is not None else 5 * step
    min_step = v.positive(min_step, "min_step")
    max_points = v.positive_int(max_points, "max_points")
    tol = v.tolerance(tol, "tol")
    warn_outside_gaits(model, param, [stop], "stop", follows_unstable=True)
    p0 = float(param_value(model, param)) if _start_value is None else float(_start_value)
    start_model = model_at(model, param, p0)
    check_gait(start_model, gait)
    # the branch may start from an unpacked Gait of another model instance
    base = model
    prob = _Problem(base, param, gait.strides, rtol, atol)
    direction = 1.0 if stop >= p0 else -1.0
    z0 = start_model.project(gait.state)
    prob.hold_families(z0, np.asarray(gait.section_jacobian))
    first = _correct(prob, np.append(z0, p0), None, tol)
    if first is None:
        raise ValueError(f"gait: Newton on the given gait failed at {param} = {p0}")
    u, j, _ = first
    prob.hold_families(u[:-1], j[2])
    k0 = u.shape[0] - 1
    t = _tangent(np.vstack([j[1], prob.phase_rows(k0)]), None, direction)
    points = [_Point(u, j[2], j[3], t)]
    folds: list[BifurcationPoint] = []
    doublings: list[BifurcationPoint] = []
    h = step
    end = "reached stop"
    while True:
        if len(points) >= max_points:
            end = "max_points"
            break
        a = points[-1]
        if (a.u[-1] - stop) * direction >= 0:
            break
        pred = a.u + h * a.tangent
        r = _correct(prob, pred, a.tangent, tol)
        # a corrector that moves far from the predictor may have jumped branches
        if r is not None and float(np.linalg.norm(r[0] - pred)) > 0.5 * h:
            r = None
        if r is None:
            h /= 2
            if h < min_step:
                end = f"step below min_step at {param} = {a.u[-1]:.10g} (the walker falls or the corrector fails)"
                if prob.outside:
                    end = f"reached the bound of {param} at {a.u[-1]:.10g} ({prob.outside})"
                break
            continue
        u, j, its = r
        # crossed the stop: land exactly on it with the parameter held
        if (u[-1] - stop) * direction > 0 and a.tangent[-1] * direction > 0:
            w = (stop - a.u[-1]) / (u[-1] - a.u[-1])
            guess = a.u + w * (u - a.u)
            guess[-1] = stop
            rs = _correct(prob, guess, None, tol)
            if rs is not None:
                u, j, its = rs
        tn = _tangent(np.vstack([j[1], prob.phase_rows(k0)]), a.tangent, direction)
        b = _Point(u, j[2], j[3], tn)
        fa, fb = _tests(a.jz, prob.phase.shape[0]), _tests(b.jz, prob.phase.shape[0])
        # a real eigenvalue through +1 where the branch goes on (its parameter
        # does not turn back) is a branch point: a symmetry-breaking pitchfork
        turned = a.tangent[-1] * tn[-1] < 0
        fold = "fold" if turned else "branch point"
        for which, kind, store in ((0, fold, folds), (1, "period doubling", doublings)):
            if fa[which] * fb[which] < 0:
                loc = _locate(prob, a, b, which, tol)
                if loc is not None:
                    store.append(_point(base, param, kind, loc, len(points) - 1))
        points.append(b)
        if report is not None and stop != p0:
            report(int(100 * min(1.0, max(0.0, (u[-1] - p0) / (stop - p0)))), 100)
        if its <= 3:
            h = min(h * 1.5, max_step)
        elif its >= 6:
            h = max(h / 2, min_step)
    if report is not None:
        report(100, 100)
    us = np.array([pt.u for pt in points])
    states = np.array([model_at(base, param, float(uu[-1])).lift(uu[:-1]) for uu in us])
    eig = np.array([sort_eigenvalues(np.linalg.eigvals(pt.jz)) for pt in points])
    return Branch(
        param=param,
        values=us[:, -1].copy(),
        states=states,
        periods=np.array([pt.period for pt in points]),
        eigenvalues=eig,
        stable=np.array([asymptotically_stable(e) for e in eig], dtype=bool),
        folds=folds,
        period_doublings=doublings,
        strides=gait.strides,
        end_reason=end,
        model=base,
        options={
            "step": step,
            "stop": stop,
            "max_points": max_points,
            "tol": tol,
            "rtol": rtol,
            "atol": atol,
        },
    )


def default_stop(model: Model, param: str) -> float:
    """Where a continuation with no ``stop`` goes (see :func:`continuation`).

    Parameters
    ----------
    model : Model
        The walker.
    param : str
        The continued parameter.

    Returns
    -------
    float
        The end of the model family's gait range in that parameter where one
        is known (the registry's ``Parameter.gaits``, e.g. the slope), else twice the parameter's
        value (1 when it is 0); parameter unit.
    """
    family = gait_range(model, param)
    if family is not None:
        return float(family[1])
    p0 = float(param_value(model, param))
    return 2.0 * p0 if p0 != 0 else 1.0


def _point(
    model: Model, param: str, kind: str, loc: tuple[FloatArray, FloatArray], index: int
) -> BifurcationPoint:
    u, jz = loc
    w, vecs = np.linalg.eig(jz)
    target = 1.0 if kind == "fold" else -1.0
    i = int(np.argmin(np.abs(w - target)))
    vec = np.real(vecs[:, i])
    m = model_at(model, param, float(u[-1]))
    return BifurcationPoint(
        kind=kind,
        value=float(u[-1]),
        state=m.lift(u[:-1]),
        eigenvalues=sort_eigenvalues(w),
        eigenvector=vec,
        index=index,
    )
