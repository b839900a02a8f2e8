"""One-parameter stability studies (Garcia thesis section 5.4.1): a gait
family followed over a grid of one parameter, with its section eigenvalues.

Every quantity here is computed in the section's independent coordinates
(``model.section_names``): for the 3-D walker the 7 coordinates without
``pitch_swing``. On our one-step map the walker is mirrored left-right at
every heelstrike, so a symmetric gait is a fixed point and heading is an
ordinary section coordinate: no eigenvalue is set aside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray
from .continuation import BifurcationPoint, continuation
from .fixedpoint import fixed_point
from .gait import Gait, check_gait
from .models import Model
from .params import check_param, model_at, param_value
from .progress import resolve as resolve_progress
from .results import Result, off_family_moduli, sort_eigenvalues
from .tables import _cols, _eig_cols, _pandas, state_frame


@dataclass(frozen=True)
class ParameterStudy(Result):
    """Eigenvalues along a gait family in one parameter (thesis figs. 5.5-5.8).

    From :func:`parameter_study`; ``n`` is the number of points. Every quantity
    is in the section's independent coordinates. NaN rows are values where no
    gait was found (values form only).

    The stability ratio: the thesis plots "eigenvalue modulus and stability
    ratio" but its definition is not in our sources; we define it as z1 / z2,
    the factor by which the dominant mode outgrows (or outlasts) the next one
    per step. It is 1 when the dominant eigenvalues are a complex pair, and
    large when one mode dominates. See [3-D stability](stability-3d.md).

    Attributes
    ----------
    param : str
        The parameter studied.
    values : numpy.ndarray, shape ``(n,)``
        The parameter at each point, in its unit.
    periods : numpy.ndarray, shape ``(n,)``
        The step period, time unit.
    states : numpy.ndarray, shape ``(n, dim)``
        The full section state, rad and rad per time unit.
    eigenvalues : numpy.ndarray of complex, shape ``(n, section_dim)``
        Every eigenvalue of the section Jacobian, sorted by modulus, largest
        first.
    z1, z2 : numpy.ndarray, shape ``(n,)``
        The largest and second-largest moduli (but a gait family's
        eigenvalues 1: a wheel's heading).
    stability_ratio : numpy.ndarray, shape ``(n,)``
        ``z1 / z2``.
    folds : list of BifurcationPoint
        The folds located on the branch (continuation form).
    end_reason : str
        Why the family ended.
    model : Model
        The walker.
    tolerances : dict
        ``tol``, ``rtol`` and ``atol``.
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
        """The study as a table, one row per point (needs pandas).

        Returns
        -------
        pandas.DataFrame
            The parameter, period, state, z1, z2, the stability ratio, stable, and
            every eigenvalue (real and imaginary parts).
        """
        pd = _pandas()
        d: dict[str, Any] = {self.param: self.values, "period": self.periods}
        d.update(_cols("x", self.model.state_names, self.states))
        d.update({"z1": self.z1, "z2": self.z2, "stability_ratio": self.stability_ratio})
        d["stable"] = self.stable
        d.update(_eig_cols(self.eigenvalues))
        return state_frame(pd.DataFrame(d), self.model)

    def __repr__(self) -> str:
        ok = np.isfinite(self.z1)
        zr = f"[{np.min(self.z1[ok]):.4g}, {np.max(self.z1[ok]):.4g}]" if ok.any() else "none found"
        return (
            f"ParameterStudy({self.param} from {self.values[0]:.6g} to {self.values[-1]:.6g}, "
            f"points={len(self)}, z1 in {zr}, stable points={int(self.stable.sum())}, "
            f"folds={[round(f.value, 8) for f in self.folds]}, end={self.end_reason!r})"
        )


def _moduli(eig: np.ndarray) -> tuple[FloatArray, FloatArray]:
    """z1, z2 of each row (a gait family's eigenvalues 1 left out); NaN
    where missing."""
    z1 = np.full(eig.shape[0], np.nan)
    z2 = np.full(eig.shape[0], np.nan)
    for i, row in enumerate(eig):
        if not np.all(np.isfinite(row)):
            continue
        m = off_family_moduli(row)
        if m.size:
            z1[i] = m[0]
        if m.size > 1:
            z2[i] = m[1]
    return z1, z2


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
    """Eigenvalues of the gait family of ``gait`` along one model parameter.

    Two forms. ``values_or_stop`` a number: pseudo-arclength continuation
    (:func:`continuation`) from the model's value to that one, with arclength
    ``step`` and at most ``max_points`` points; it passes folds and marks them
    (``folds``). An array of values: natural-parameter continuation through
    them, each gait found by Newton from the neighbouring value's state, outward
    from the model's value on both sides; NaN from a value where no gait is
    found on (a fold there shows as the end of the family, ``end_reason``). No
    Newton step is longer than the grid's smallest spacing: the way from the
    model's value to the grid is cut into such steps.

    Parameters
    ----------
    model : Model
        The walker.
    gait : Gait
        A gait of ``model``.
    param : str
        Any continuous parameter, ``"leg.com"`` for a leg field.
    values_or_stop : float or array_like, shape ``(n,)``
        The value to continue to, or the values to visit, in the parameter's
        unit.
    step : float, optional
        Arclength step of the continuation form (default 2% of the distance).
    max_points : int, optional
        Most points of the continuation form.
    tol : float, optional
        Newton's tolerance.
    rtol, atol : float, optional
        Integrator tolerances.
    progress : bool or callable, optional
        As for :func:`continuation`.

    Returns
    -------
    ParameterStudy
        Eigenvalues, z1, z2, stability ratio z1/z2, periods, states.

    Raises
    ------
    ValueError
        ``values_or_stop``: not a number or finite array, or a stop equal to
        the model's value; an unknown ``param``; ``gait`` not a gait of
        ``model``.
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
    # (a value that is the model's but for rounding, 0.2 against
    # linspace's 0.19999999999999998, is no spacing)
    spacing = np.diff(np.unique(np.append(vals, p0)))
    spacing = spacing[spacing > 1e-12 * max(1.0, float(np.max(np.abs(vals))), abs(p0))]
    jump = float(np.min(spacing)) if spacing.size else 1.0
    for side in (order_up, order_down):
        z = z_start
        at = p0
        for i in side:
            r = None
            subs = max(1, math.ceil(abs(vals[i] - at) / jump - 1e-9))
            for pv in np.linspace(at, vals[i], subs + 1)[1:]:
                r = fixed_point(model_at(model, param, float(pv)), z, tol, rtol=rtol, atol=atol)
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
            eig[i] = sort_eigenvalues(np.linalg.eigvals(jz))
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
