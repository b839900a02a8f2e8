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

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from ._common import SectionMap, check_gait, check_param, model_at, param_value
from ._validate import FloatArray
from .continuation import BifurcationPoint, continuation
from .gait import Gait
from .models import Model
from .progress import resolve as resolve_progress
from .results import Result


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
    z = np.array(z0, dtype=float)
    k = z.shape[0]
    r0 = fmap(z, True)
    if r0 is None:
        return None
    z1, jz, period, _ = r0
    assert jz is not None
    res = z1 - z
    rn = float(np.max(np.abs(res)))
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
        r1 = fmap(z, True)
        if r1 is None:
            return None
        z1, jz, period, _ = r1
        assert jz is not None
        res = z1 - z
        rn = float(np.max(np.abs(res)))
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
        from .io import _cols, _eig_cols, _pandas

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
    on (a fold there shows as the end of the family, ``end_reason``).

    Returns a :class:`ParameterStudy` (eigenvalues, z1, z2, stability ratio
    z1/z2, periods, states; see its docstring for the definitions).
    """
    param = check_param(model, param)
    check_gait(model, gait)
    tol = v.tolerance(tol, "tol")
    max_points = v.positive_int(max_points, "max_points")
    p0 = param_value(model, param)
    arr = (
        np.atleast_1d(np.asarray(values_or_stop, dtype=float))
        if not isinstance(values_or_stop, str)
        else None
    )
    if arr is None or arr.size == 0 or not np.all(np.isfinite(arr)):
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
    for side in (order_up, order_down):
        z = z_start
        for i in side:
            m = model_at(model, param, float(vals[i]))
            r = _fixed_point(m, z, tol, rtol=rtol, atol=atol)
            done += 1
            if report is not None:
                report(done, n)
            if r is None:
                ends.append(f"no gait at {param} = {vals[i]:.8g}")
                break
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
