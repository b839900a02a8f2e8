"""Chaotic walking: Poincare sections, box-counting dimension of an
attractor, and Lyapunov exponents of the stride map."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray
from .models import Model, orbit_sweep
from .results import Result


@dataclass(frozen=True)
class PoincareSection(Result):
    """Consecutive section states of one orbit of the stride map.

    From :func:`poincare_section`; ``n`` is the number of strides asked for.

    Attributes
    ----------
    states : numpy.ndarray, shape ``(n, dim)``
        Full states just after heelstrike (rad and rad per time unit), NaN
        after a fall.
    points : numpy.ndarray, shape ``(n, section_dim)``
        The independent section coordinates of the same states.
    fell_at : int
        The stride at which the walker fell (-1: it did not).
    reason : str
        Why it fell.
    transient : int
        Strides dropped before the first kept one.
    model : Model
        The walker.
    tolerances : dict
        The integrator's ``rtol`` and ``atol``.
    """

    states: FloatArray
    points: FloatArray
    fell_at: int
    reason: str
    transient: int
    model: Model = field(repr=False, compare=False)
    tolerances: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    @property
    def fell(self) -> bool:
        return self.fell_at >= 0

    def __repr__(self) -> str:
        finite = int(np.all(np.isfinite(self.points), axis=1).sum())
        fell = f", fell_at={self.fell_at} ({self.reason})" if self.fell else ""
        return f"PoincareSection(points={finite}, transient={self.transient}{fell})"


def poincare_section(
    model: Model,
    x0: Any,
    n: int,
    *,
    transient: int = 0,
    rtol: float = 1e-10,
    atol: float = 1e-10,
) -> PoincareSection:
    """``n`` consecutive strides from ``x0``, run in the Rust core.

    After ``transient`` dropped ones. A fall ends the orbit (``fell_at``), the
    rest is NaN.

    Parameters
    ----------
    model : Model
        The walker.
    x0 : array_like, shape ``(dim,)``
        Initial section state, rad and rad per time unit.
    n : int
        Strides to keep (positive).
    transient : int, optional
        Strides dropped first (non-negative).
    rtol, atol : float, optional
        Integrator tolerances.

    Returns
    -------
    PoincareSection
        ``states`` of shape ``(n, dim)`` and ``points`` of shape
        ``(n, section_dim)``.

    Raises
    ------
    ValueError
        Naming the argument: ``x0`` of the wrong size or not finite, ``n`` not
        a positive integer (or a result too large for memory), ``transient``
        negative, ``rtol`` or ``atol`` out of range.
    """
    x0 = v.as_vector(x0, "x0", model.dim)
    n = v.positive_int(n, "n")
    if isinstance(transient, bool) or not isinstance(transient, (int, np.integer)) or transient < 0:
        raise ValueError(f"transient: must be a non-negative integer, got {transient!r}")
    v.check_size("n", n, model.dim)
    pts, fell, reasons = orbit_sweep(
        [model],
        x0[None, :],
        int(transient),
        n,
        1,
        v.tolerance(rtol, "rtol"),
        v.tolerance(atol, "atol"),
    )
    states = np.asarray(pts[0])
    ok = np.all(np.isfinite(states), axis=1)
    points = np.full((n, model.section_dim), np.nan)
    for i in np.nonzero(ok)[0]:
        points[i] = model.project(states[i])
    return PoincareSection(
        states=states,
        points=points,
        fell_at=int(fell[0]),
        reason=str(reasons[0]),
        transient=int(transient),
        model=model,
        tolerances={"rtol": rtol, "atol": atol},
    )


@dataclass(frozen=True)
class BoxCounting(Result):
    """A box-counting dimension and the counts it was fitted to.

    From :func:`box_counting_dimension`; ``k`` is the number of box sizes.

    Attributes
    ----------
    dimension : float
        The fitted slope of log N against log(1/size), dimensionless.
    sizes : numpy.ndarray, shape ``(k,)``
        Box sides, relative to the set's largest extent.
    counts : numpy.ndarray of int, shape ``(k,)``
        Occupied boxes at each size.
    fit_range : tuple of float, shape ``(2,)``
        The scaling range used: smallest and largest box size in the fit.
    intercept : float
        Intercept of the fitted line (log N at size 1).
    fit_error : float
        Root-mean-square residual of the fit in log N.
    """

    dimension: float
    sizes: FloatArray
    counts: np.ndarray
    fit_range: tuple[float, float]
    intercept: float
    fit_error: float

    def __repr__(self) -> str:
        return (
            f"BoxCounting(dimension={self.dimension:.4f}, fit over box sizes "
            f"{self.fit_range[0]:.3g} .. {self.fit_range[1]:.3g}, rms {self.fit_error:.2g})"
        )


def box_counting_dimension(
    points: Any,
    sizes: Any = None,
    fit_range: tuple[float, float] | None = None,
    *,
    min_boxes: int = 32,
    points_per_box: float = 5.0,
) -> BoxCounting:
    """Box-counting dimension of a set of points (rows; NaN rows dropped).

    The points are scaled by the largest extent of the set (one scale for
    every coordinate) and counted in grids of box sizes ``sizes``. The
    dimension is the least-squares slope of log N(s) against log(1/s) over
    ``fit_range``; by default the scaling range is where the grid is neither
    too coarse (N >= ``min_boxes``) nor undersampled (on average at least
    ``points_per_box`` points per occupied box).

    Parameters
    ----------
    points : array_like, shape ``(m, d)``, or PoincareSection
        The points, one per row (a PoincareSection: its ``points``); at least
        10 finite ones.
    sizes : array_like, shape ``(k,)``, optional
        Box sizes relative to the set's extent (default 2^-1 .. 2^-16).
    fit_range : tuple of float, shape ``(2,)``, optional
        The box sizes (smallest, largest) to fit over.
    min_boxes : int, optional
        Fewest occupied boxes of a size in the default scaling range.
    points_per_box : float, optional
        Fewest points per occupied box, on average, in the default range.

    Returns
    -------
    BoxCounting
        The dimension, the counts and the fit.

    Raises
    ------
    ValueError
        ``points``: not 2-D, fewer than 10 finite points, all coincident, or
        too few box sizes in the scaling range; ``sizes``: fewer than two
        positive finite sizes; ``fit_range``: not two positive finite sizes.
    """
    if isinstance(points, PoincareSection):
        points = points.points
    p = np.asarray(points, dtype=np.float64)
    if p.ndim == 1:
        p = p[:, None]
    if p.ndim != 2:
        raise ValueError(f"points: must be a 2-D array (one point per row), got shape {p.shape}")
    p = p[np.all(np.isfinite(p), axis=1)]
    if p.shape[0] < 10:
        raise ValueError(f"points: need at least 10 finite points, got {p.shape[0]}")
    lo = p.min(axis=0)
    extent = float(np.max(p.max(axis=0) - lo))
    if not extent > 0:
        raise ValueError("points: all points coincide")
    u = (p - lo) / extent
    if sizes is None:
        s = np.asarray(2.0 ** -np.arange(1, 17), dtype=np.float64)
    else:
        s = np.asarray(sizes, dtype=np.float64)
        if s.ndim != 1 or s.size < 2 or not np.all(np.isfinite(s)) or np.any(s <= 0):
            raise ValueError("sizes: must be at least two positive finite box sizes")
    counts = np.array([np.unique(np.floor(u / si).astype(np.int64), axis=0).shape[0] for si in s])
    if fit_range is None:
        use = (counts >= min_boxes) & (counts * points_per_box <= p.shape[0])
    else:
        a, b = sorted((float(fit_range[0]), float(fit_range[1])))
        if not (math.isfinite(a) and math.isfinite(b) and a > 0):
            raise ValueError(f"fit_range: must be two positive finite box sizes, got {fit_range!r}")
        use = (s >= a * (1 - 1e-12)) & (s <= b * (1 + 1e-12))
    if int(use.sum()) < 2:
        raise ValueError(
            "points: too few box sizes in the scaling range; give more points or a fit_range"
        )
    x = np.log(1.0 / s[use])
    y = np.log(counts[use].astype(float))
    slope, icpt = np.polyfit(x, y, 1)
    err = float(np.sqrt(np.mean((y - (slope * x + icpt)) ** 2)))
    return BoxCounting(
        dimension=float(slope),
        sizes=s,
        counts=counts,
        fit_range=(float(s[use].min()), float(s[use].max())),
        intercept=float(icpt),
        fit_error=err,
    )


@dataclass(frozen=True)
class Lyapunov(Result):
    """Lyapunov exponents of the stride map, largest first.

    Per stride, in the section's independent coordinates (from
    :func:`lyapunov_exponent`).

    Attributes
    ----------
    exponents : numpy.ndarray, shape ``(section_dim,)``
        The exponents, largest first, 1/stride.
    strides : int
        Strides averaged over.
    history : numpy.ndarray, shape ``(strides, section_dim)``
        ``history[i]``: the running estimate of the exponents after ``i + 1``
        strides (in the QR factorisation's order, not sorted).
    fell_at : int
        The stride at which the walker fell (-1: it did not).
    """

    exponents: FloatArray
    strides: int
    history: FloatArray
    fell_at: int

    @property
    def largest(self) -> float:
        return float(self.exponents[0])

    def __repr__(self) -> str:
        return f"Lyapunov(exponents={np.array2string(self.exponents, precision=5)}, strides={self.strides})"


def lyapunov_exponent(
    model: Model,
    x0: Any,
    n: int,
    *,
    transient: int = 0,
    rtol: float = 1e-10,
    atol: float = 1e-10,
) -> Lyapunov:
    """Lyapunov exponents of the stride map along the orbit from ``x0``.

    The exact (variational) stride Jacobians, reduced to the section's
    independent coordinates, multiplied along the orbit with QR
    re-orthonormalisation at every stride. A fall ends the estimate
    (``fell_at``).

    Parameters
    ----------
    model : Model
        The walker.
    x0 : array_like, shape ``(dim,)``
        Initial section state.
    n : int
        Strides to average over (positive).
    transient : int, optional
        Strides dropped first (non-negative).
    rtol, atol : float, optional
        Integrator tolerances.

    Returns
    -------
    Lyapunov
        ``exponents`` of shape ``(section_dim,)``, 1/stride.

    Raises
    ------
    ValueError
        ``x0``: of the wrong size, or the walker falls during the transient or
        on the first stride; ``n``, ``transient``, ``rtol``, ``atol`` out of
        range.
    """
    x = v.as_vector(x0, "x0", model.dim)
    n = v.positive_int(n, "n")
    if isinstance(transient, bool) or not isinstance(transient, (int, np.integer)) or transient < 0:
        raise ValueError(f"transient: must be a non-negative integer, got {transient!r}")
    for _ in range(int(transient)):
        s = model.stride(x, rtol, atol)
        if not s.ok:
            raise ValueError(f"x0: the walker falls during the transient ({s.reason})")
        x = s.state
    k = model.section_dim
    q = np.eye(k)
    sums = np.zeros(k)
    hist = []
    fell = -1
    z = model.project(x)
    for i in range(n):
        s = model.stride(x, rtol, atol, jacobian=True)
        if not s.ok:
            fell = i
            break
        assert s.jacobian is not None
        jz = model.project_jacobian(s.state) @ s.jacobian @ model.lift_jacobian(z)
        q, r = np.linalg.qr(jz @ q)
        sums += np.log(np.abs(np.diag(r)))
        hist.append(sums / (i + 1))
        x = s.state
        z = model.project(x)
    if not hist:
        raise ValueError("x0: the walker falls on the first stride")
    h = np.array(hist)
    return Lyapunov(
        exponents=np.sort(h[-1])[::-1].copy(), strides=len(hist), history=h, fell_at=fell
    )
