"""Small-slope asymptotics of the simplest walker's two gait cycles.

Garcia, Chatterjee, Ruina & Coleman (1998), appendix: as slope -> 0,

    theta*     ~ C1 slope^(1/3) + C2 slope
    theta_rate* ~ alpha C1 slope^(1/3) + (alpha C2 + c1) slope
    tau        ~ tau0 + tau1 slope^(2/3) + tau2 slope^(4/3)

with alpha = (1 + e^tau0) / (1 - e^tau0) and tau0 a root of
(1 + e^t) sin t + 3 (e^t - 1)(1 + cos t) = 0 (pi for the short-period gait).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

GAITS = ("long", "short")


@dataclass(frozen=True)
class SmallSlopeCoefficients:
    """The coefficients of one gait's small-slope expansions (see the module docstring).

    Attributes
    ----------
    C1, C2 : float
        Of the stance angle, rad per slope^(1/3) and rad per rad.
    tau0, tau1, tau2 : float
        Of the step period, in ``sqrt(l/g)``.
    alpha : float
        ``(1 + e^tau0) / (1 - e^tau0)``.
    c1 : float
        Of the stance rate's linear term.
    """

    C1: float
    C2: float
    tau0: float
    tau1: float
    tau2: float
    alpha: float
    c1: float


COEFFICIENTS: dict[str, SmallSlopeCoefficients] = {
    "short": SmallSlopeCoefficients(
        0.943976, -0.264561, math.pi, -0.907496, -4.562254, -1.090331, 0.866610
    ),
    "long": SmallSlopeCoefficients(
        0.970956, -0.270837, 3.812092, 1.579129, 0.932019, -1.045203, 1.062895
    ),
}


def _coefficients(gait: str) -> SmallSlopeCoefficients:
    if gait not in COEFFICIENTS:
        raise ValueError(f"gait: must be 'long' or 'short', got {gait!r}")
    return COEFFICIENTS[gait]


def stance_angle(slope: float, gait: str = "long") -> float:
    """The gait's stance angle at small slope: theta* ~ C1 slope^(1/3) + C2 slope.

    Parameters
    ----------
    slope : float
        Slope angle, rad (small and positive).
    gait : {"long", "short"}, optional
        The long- or short-period gait.

    Returns
    -------
    float
        theta*, rad.

    Raises
    ------
    ValueError
        ``gait``: not "long" or "short".
    """
    c = _coefficients(gait)
    return c.C1 * slope ** (1 / 3) + c.C2 * slope


def stance_rate(slope: float, gait: str = "long") -> float:
    """The gait's stance rate at small slope.

    theta_rate* ~ alpha C1 slope^(1/3) + (alpha C2 + c1) slope.

    Parameters
    ----------
    slope : float
        Slope angle, rad (small and positive).
    gait : {"long", "short"}, optional
        The long- or short-period gait.

    Returns
    -------
    float
        theta_rate*, rad per ``sqrt(l/g)``.

    Raises
    ------
    ValueError
        ``gait``: not "long" or "short".
    """
    c = _coefficients(gait)
    return c.alpha * c.C1 * slope ** (1 / 3) + (c.alpha * c.C2 + c.c1) * slope


def step_period(slope: float, gait: str = "long") -> float:
    """The gait's step period at small slope: tau ~ tau0 + tau1 slope^(2/3) + tau2 slope^(4/3).

    Parameters
    ----------
    slope : float
        Slope angle, rad (small and positive).
    gait : {"long", "short"}, optional
        The long- or short-period gait.

    Returns
    -------
    float
        tau, in ``sqrt(l/g)``.

    Raises
    ------
    ValueError
        ``gait``: not "long" or "short".
    """
    c = _coefficients(gait)
    return c.tau0 + c.tau1 * slope ** (2 / 3) + c.tau2 * slope ** (4 / 3)


def tau0_equation(t: float) -> float:
    """The zero-slope step-period condition.

    Parameters
    ----------
    t : float
        A step period, in ``sqrt(l/g)``.

    Returns
    -------
    float
        ``(1 + e^t) sin t + 3 (e^t - 1)(1 + cos t)``, zero at tau0.
    """
    return (1 + math.exp(t)) * math.sin(t) + 3 * (math.exp(t) - 1) * (1 + math.cos(t))


def long_tau0(lo: float = 3.5, hi: float = 4.0) -> float:
    """The non-trivial root of ``tau0_equation`` (the long-period gait), by bisection.

    Parameters
    ----------
    lo, hi : float, optional
        A bracket of the root, in ``sqrt(l/g)``.

    Returns
    -------
    float
        tau0 of the long-period gait.
    """
    flo = tau0_equation(lo)
    for _ in range(200):
        mid = 0.5 * (lo + hi)
        fm = tau0_equation(mid)
        if (fm > 0) == (flo > 0):
            lo, flo = mid, fm
        else:
            hi = mid
    return 0.5 * (lo + hi)


def alpha(tau0: float) -> float:
    """alpha = (1 + e^tau0) / (1 - e^tau0).

    Parameters
    ----------
    tau0 : float
        The zero-slope step period, in ``sqrt(l/g)``.

    Returns
    -------
    float
        alpha, dimensionless.
    """
    return (1 + math.exp(tau0)) / (1 - math.exp(tau0))
