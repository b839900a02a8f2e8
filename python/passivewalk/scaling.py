"""Scaling of gait characteristics with slope: power-law fits on log-log axes
(step length, speed and stance angle against slope, power against speed,
cost of transport against slope)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import asymptotics
from ._validate import FloatArray
from .continuation import continuation
from .gait import Gait, find_gait
from .models import Model
from .params import check_param, model_at
from .planar import Walker2D
from .progress import resolve as resolve_progress
from .results import Result


@dataclass(frozen=True)
class PowerLaw(Result):
    """A power law ``y ~ prefactor * x^exponent``, fitted on log-log axes.

    From :func:`power_law_fit`; ``m`` is the number of data points.

    Attributes
    ----------
    exponent : float
        The fitted exponent p.
    prefactor : float
        The fitted c, in y's unit per x's unit to the p.
    x, y : numpy.ndarray, shape ``(m,)``
        The data fitted.
    rms : float
        Root-mean-square residual of the fit in log y.
    """

    exponent: float
    prefactor: float
    x: FloatArray
    y: FloatArray
    rms: float

    def __call__(self, x: Any) -> FloatArray:
        return np.asarray(self.prefactor * np.asarray(x, dtype=float) ** self.exponent)

    def __repr__(self) -> str:
        return f"PowerLaw(exponent={self.exponent:.5f}, prefactor={self.prefactor:.5g}, rms={self.rms:.2g})"


def power_law_fit(x: Any, y: Any) -> PowerLaw:
    """Fit ``y = c x^p`` to positive data by least squares on log-log axes.

    Parameters
    ----------
    x, y : array_like, shape ``(m,)``
        Positive, finite data; ``m >= 2``.

    Returns
    -------
    PowerLaw
        The exponent, the prefactor and the fit's residual.

    Raises
    ------
    ValueError
        ``x``: x and y not 1-D of the same length >= 2; ``x`` or ``y``: not
        positive and finite.
    """
    xa = np.asarray(x, dtype=float)
    ya = np.asarray(y, dtype=float)
    if xa.ndim != 1 or xa.shape != ya.shape or xa.size < 2:
        raise ValueError(
            f"x: x and y must be 1-D of the same length >= 2, got {xa.shape}, {ya.shape}"
        )
    for name, a in (("x", xa), ("y", ya)):
        if not np.all(np.isfinite(a)) or np.any(a <= 0):
            raise ValueError(f"{name}: must be positive and finite for a log-log fit")
    lx, ly = np.log(xa), np.log(ya)
    p, c = np.polyfit(lx, ly, 1)
    rms = float(np.sqrt(np.mean((ly - (p * lx + c)) ** 2)))
    return PowerLaw(exponent=float(p), prefactor=float(math.exp(c)), x=xa, y=ya, rms=rms)


@dataclass(frozen=True)
class GaitScaling(Result):
    """Gaits along a range of slopes and the power laws of their characteristics.

    From :func:`gait_scaling`; ``m`` is the number of slopes. Units as the
    model's ([conventions](conventions.md#units)).

    Attributes
    ----------
    slopes : numpy.ndarray, shape ``(m,)``
        The slopes (or values of the swept parameter), rad.
    step_length : numpy.ndarray, shape ``(m,)``
        Length unit.
    speed : numpy.ndarray, shape ``(m,)``
        Length unit per time unit.
    stance_angle : numpy.ndarray, shape ``(m,)``
        ``|state[0]|`` at each gait, rad.
    power : numpy.ndarray, shape ``(m,)``
        The mean mechanical power dissipated (collision loss per step / step
        period, equal to the rate of gravitational work on a cycle), energy
        unit per time unit.
    cost_of_transport : numpy.ndarray, shape ``(m,)``
        Dimensionless.
    fits : dict of str to PowerLaw
        "step_length", "speed", "stance_angle", "cost_of_transport" against
        slope, "power" against speed.
    gaits : list of Gait
        The gaits.
    """

    slopes: FloatArray
    step_length: FloatArray
    speed: FloatArray
    stance_angle: FloatArray
    power: FloatArray
    cost_of_transport: FloatArray
    fits: dict[str, PowerLaw]
    gaits: list[Gait] = field(repr=False, compare=False)

    def exponent(self, name: str) -> float:
        """The fitted exponent of one characteristic.

        Parameters
        ----------
        name : str
            A key of ``fits``.

        Returns
        -------
        float
            The exponent.

        Raises
        ------
        ValueError
            ``name``: not a key of ``fits``.
        """
        if name not in self.fits:
            raise ValueError(f"name: one of {sorted(self.fits)}, got {name!r}")
        return self.fits[name].exponent

    def __repr__(self) -> str:
        ex = ", ".join(f"{k}={f.exponent:.4f}" for k, f in self.fits.items())
        return (
            f"GaitScaling(slopes {self.slopes[0]:.3g}..{self.slopes[-1]:.3g}, "
            f"power-law exponents: {ex})"
        )


def gait_scaling(
    model: Model,
    gait: str = "long",
    slopes: Any = None,
    param: str = "slope",
    *,
    progress: Any = None,
) -> GaitScaling:
    """Find a gait at each slope and fit power laws to its characteristics.

    "step_length", "speed", "stance_angle" and "cost_of_transport" against
    slope, "power" against speed. Each gait starts from the previous one. See
    [analyses](analyses.md).

    Parameters
    ----------
    model : Model
        The walker.
    gait : str or array_like, optional
        A guess name, or a section state, for the first gait.
    slopes : array_like, shape ``(m,)``, optional
        Values of ``param``, rad for slopes; at least two positive finite ones.
        Default: for the simplest walker 8 between 1e-5 and 1e-3, where its
        small-slope laws hold (step length ~ slope^(1/3), power ~ speed^4);
        for other walkers 8 from the model's own slope down to a thirtieth
        of it, or to just above where the gait family folds or the walker
        falls (followed by ``continuation``).
    param : str, optional
        The parameter swept (default the slope).
    progress : bool or callable, optional
        True or a callable ``progress(done, total)`` in slopes (see
        ``passivewalk.progress``).

    Returns
    -------
    GaitScaling
        The characteristics and their fits.

    Raises
    ------
    ValueError
        ``slopes``: fewer than two positive finite values; an unknown
        ``param``.
    GaitNotFound
        A gait was not found at one of the slopes.
    """
    report = resolve_progress(progress, "gait scaling")
    param = check_param(model, param)
    downward = False
    if slopes is not None:
        s = np.asarray(slopes, dtype=float)
    elif type(model).__name__ == "Simplest" or param != "slope":
        s = np.geomspace(1e-5, 1e-3, 8)
    else:
        # other walkers: the gait family followed down in slope from the
        # model's own (pseudo-arclength continuation), to a thirtieth of it
        # or to where the family folds or falls; 8 slopes on that stretch,
        # each gait started from the branch's nearest point
        if not model.slope > 0:
            raise ValueError(
                f"slopes: the default needs the model on a downhill slope, got {model.slope}"
            )
        branch = continuation(
            model, find_gait(model, gait), "slope", stop=model.slope / 30, progress=False
        )
        values = np.asarray(branch.values, dtype=float)
        upper = np.concatenate([[True], np.diff(values) < 0])  # before any turn
        upper = np.logical_and.accumulate(upper)
        lo = max(model.slope / 30, 1.05 * float(values[upper].min()))
        s = np.geomspace(lo, model.slope, 8)
        near = [int(np.argmin(np.abs(values[upper] - x))) for x in s]
        starts = [branch.states[i] for i in near]
        downward = True
    if s.ndim != 1 or s.size < 2 or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError("slopes: must be at least two positive finite values")
    gaits: list[Gait] = []
    guess: Any = gait
    for k, val in enumerate(s[::-1] if downward else s):
        m = model_at(model, param, float(val))
        if downward:
            guess = starts[len(s) - 1 - k]
        g = find_gait(m, guess)
        gaits.append(g)
        guess = g.state
        if report is not None:
            report(len(gaits), s.size)
    if downward:
        gaits.reverse()
    length = np.array([g.step_length for g in gaits])
    speed = np.array([g.speed for g in gaits])
    stance = np.array([abs(float(g.state[0])) for g in gaits])
    power = np.array([g.collision_loss / g.period for g in gaits])
    cot = np.array([g.cost_of_transport for g in gaits])
    fits = {
        "step_length": power_law_fit(s, length),
        "speed": power_law_fit(s, speed),
        "stance_angle": power_law_fit(s, stance),
        "power": power_law_fit(speed, power),
        "cost_of_transport": power_law_fit(s, cot),
    }
    return GaitScaling(
        slopes=s,
        step_length=length,
        speed=speed,
        stance_angle=stance,
        power=power,
        cost_of_transport=cot,
        fits=fits,
        gaits=gaits,
    )


__all__ = [
    "Crossover",
    "GaitScaling",
    "PowerLaw",
    "foot_mass_crossover",
    "gait_family",
    "gait_scaling",
    "power_law_fit",
]


@dataclass(frozen=True)
class Crossover(Result):
    """Where a point-foot walker with foot mass ratio ``beta`` changes scaling.

    With feet of mass beta > 0 the short-step gait has step length ~ slope at
    the smallest slopes and ~ slope^(1/3) (the simplest walker's law) above a
    critical slope (thesis figs. 4.5, 4.11). ``estimate`` balances the two
    laws, a * slope = b * slope^(1/3) -> slope = (b / a)^(3/2), with ``a`` from
    the computed family at its smallest slopes and ``b = 2 C1`` from the
    simplest walker's asymptotics; ``computed`` is where the family's local
    log-log slope of step length passes 2/3. ``m`` is the number of slopes.

    Attributes
    ----------
    beta : float
        Foot-to-hip mass ratio.
    family : str
        The gait family followed ("short" or "long").
    slopes : numpy.ndarray, shape ``(m,)``
        Slopes, rad.
    step_length : numpy.ndarray, shape ``(m,)``
        Step length at each slope, leg lengths.
    local_exponent : numpy.ndarray, shape ``(m,)``
        d log step length / d log slope.
    linear_prefactor : float
        a, leg lengths per rad.
    cube_root_prefactor : float
        b, leg lengths per rad^(1/3).
    estimate, computed : float
        The critical slope, rad.
    """

    beta: float
    family: str
    slopes: FloatArray
    step_length: FloatArray
    local_exponent: FloatArray
    linear_prefactor: float
    cube_root_prefactor: float
    estimate: float
    computed: float

    def __repr__(self) -> str:
        return (
            f"Crossover(beta={self.beta:g}, family={self.family!r}, estimate={self.estimate:.4g}, "
            f"computed={self.computed:.4g})"
        )


def gait_family(make: Any, family: Any, slopes: Any) -> list[Gait]:
    """A gait family followed along slopes.

    Each search starts from a linear extrapolation of the previous two
    section states.

    Parameters
    ----------
    make : callable
        ``make(slope)`` returns the model at that slope.
    family : str or array_like
        A guess name, or a section state, for the first gait.
    slopes : array_like, shape ``(m,)``
        Slopes in the order followed, rad; at least two positive finite ones.

    Returns
    -------
    list of Gait
        One gait per slope.

    Raises
    ------
    ValueError
        ``slopes``: fewer than two positive finite values.
    GaitNotFound
        The family was lost at a slope.
    """
    s = np.asarray(slopes, dtype=float)
    if s.ndim != 1 or s.size < 2 or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError("slopes: must be at least two positive finite values")
    gaits: list[Gait] = []
    zs: list[FloatArray] = []
    for val in s:
        m = make(float(val))
        if not zs:
            guess: Any = family
        elif len(zs) == 1:
            guess = zs[-1]
        else:
            guess = 2 * zs[-1] - zs[-2]
        g = find_gait(m, guess)
        gaits.append(g)
        zs.append(m.project(g.state))
    return gaits


def foot_mass_crossover(beta: float, family: str = "short", slopes: Any = None) -> Crossover:
    """Critical slope of the point-foot walker with foot mass ratio ``beta``.

    Estimated and computed (``Walker2D.point_foot``); see :class:`Crossover`
    and [analyses](analyses.md).

    Parameters
    ----------
    beta : float
        Foot-to-hip mass ratio (positive).
    family : {"short", "long"}, optional
        The gait family followed.
    slopes : array_like, shape ``(m,)``, optional
        Slopes to follow the family along, rad (default 31 from 0.009 down to
        1e-5).

    Returns
    -------
    Crossover
        The step lengths, their local exponent and the critical slope.

    Raises
    ------
    ValueError
        ``family``: not "long" or "short"; ``beta`` not positive; ``slopes``.
    """
    if family not in asymptotics.GAITS:
        raise ValueError(f"family: must be 'long' or 'short', got {family!r}")
    s = np.geomspace(0.009, 1e-5, 31) if slopes is None else np.asarray(slopes, dtype=float)
    gaits = gait_family(lambda x: Walker2D.point_foot(beta, x), family, s)
    d = np.array([g.step_length for g in gaits])
    ls, ld = np.log(s), np.log(d)
    local = np.diff(ld) / np.diff(ls)
    mids = np.exp(0.5 * (ls[1:] + ls[:-1]))
    smallest = np.argsort(s)[:3]
    a = float(np.exp(np.mean(ld[smallest] - ls[smallest])))
    b = 2.0 * asymptotics.COEFFICIENTS[family].C1
    estimate = (b / a) ** 1.5
    order = np.argsort(mids)
    m_sorted, e_sorted = mids[order], local[order]
    crossing = math.nan
    for i in range(len(e_sorted) - 1):
        if (e_sorted[i] - 2 / 3) * (e_sorted[i + 1] - 2 / 3) <= 0 and e_sorted[i] != e_sorted[
            i + 1
        ]:
            t = (2 / 3 - e_sorted[i]) / (e_sorted[i + 1] - e_sorted[i])
            crossing = float(
                np.exp(np.log(m_sorted[i]) + t * (np.log(m_sorted[i + 1]) - np.log(m_sorted[i])))
            )
            break
    return Crossover(
        beta=float(beta),
        family=family,
        slopes=s,
        step_length=d,
        local_exponent=local,
        linear_prefactor=a,
        cube_root_prefactor=b,
        estimate=float(estimate),
        computed=crossing,
    )
