"""Scaling of gait characteristics with slope: power-law fits on log-log axes
(step length, speed and stance angle against slope, power against speed,
cost of transport against slope)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ._common import check_param, model_at
from ._validate import FloatArray
from .gait import Gait, find_gait
from .models import Model


@dataclass(frozen=True)
class PowerLaw:
    """y ~ prefactor * x^exponent, fitted by least squares on log-log axes."""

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
    """Fit y = c x^p to positive data (ValueError naming x or y otherwise)."""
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
class GaitScaling:
    """Gaits along a range of slopes and the power laws of their characteristics.

    ``power`` is the mean mechanical power dissipated (= collision loss per
    step / step period, equal to the rate of gravitational work on a cycle).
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
        if name not in self.fits:
            raise ValueError(f"name: one of {sorted(self.fits)}, got {name!r}")
        return self.fits[name].exponent

    def __repr__(self) -> str:
        ex = ", ".join(f"{k}={f.exponent:.4f}" for k, f in self.fits.items())
        return f"GaitScaling(slopes {self.slopes[0]:.3g}..{self.slopes[-1]:.3g}: {ex})"


def gait_scaling(
    model: Model, gait: str = "long", slopes: Any = None, param: str = "slope"
) -> GaitScaling:
    """Find the gait ``gait`` (a guess name, or a state) at each slope and fit
    power laws: "step_length", "speed", "stance_angle" and
    "cost_of_transport" against slope, "power" against speed. Each gait
    starts from the previous one. Default slopes: 8 between 1e-5 and 1e-3,
    where the simplest walker's small-slope laws hold (step length ~
    slope^(1/3), power ~ speed^4)."""
    param = check_param(model, param)
    s = np.geomspace(1e-5, 1e-3, 8) if slopes is None else np.asarray(slopes, dtype=float)
    if s.ndim != 1 or s.size < 2 or not np.all(np.isfinite(s)) or np.any(s <= 0):
        raise ValueError("slopes: must be at least two positive finite values")
    gaits: list[Gait] = []
    guess: Any = gait
    for val in s:
        m = model_at(model, param, float(val))
        g = find_gait(m, guess)
        gaits.append(g)
        guess = g.state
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


__all__ = ["GaitScaling", "PowerLaw", "gait_scaling", "power_law_fit"]
