"""The section map: the n-fold stride map in the section's independent
coordinates, with its Jacobian. The one place the analyses (gait search,
continuation, control, residual checks) run strides from section
coordinates.

One failure convention: a fall (or a section point that no state has)
raises ``Fell``, whose message says why."""

from __future__ import annotations

from typing import Any

import numpy as np

from ._validate import FloatArray
from .models import Model


class Fell(Exception):
    """The walker fell (or no section state has the coordinates asked for)."""


class SectionMap:
    """The ``strides``-fold stride map of one model in section coordinates."""

    def __init__(
        self, model: Model, strides: int, rtol: float, atol: float, t_max: float | None = None
    ) -> None:
        self.model = model
        self.strides = strides
        self.rtol = rtol
        self.atol = atol
        self.t_max = t_max
        #: why the last run fell ("" if it did not)
        self.reason = ""

    def run(
        self, x0: FloatArray, jacobian: bool
    ) -> tuple[FloatArray, list[Any], FloatArray | None]:
        """(final full state, the steps, the full Jacobian or None) of the
        strides from full state ``x0``; raises ``Fell`` (also kept in
        ``reason``) if the walker fell."""
        m = self.model
        x = x0
        steps = []
        jac = np.eye(m.dim) if jacobian else None
        for _ in range(self.strides):
            s = m.stride(x, self.rtol, self.atol, t_max=self.t_max, jacobian=jacobian)
            if not s.ok:
                self.reason = s.reason
                raise Fell(s.reason)
            if jac is not None:
                assert s.jacobian is not None
                jac = s.jacobian @ jac
            steps.append(s)
            x = s.state
        self.reason = ""
        return x, steps, jac

    def __call__(
        self, z: FloatArray, jacobian: bool = False
    ) -> tuple[FloatArray, FloatArray | None, float, FloatArray]:
        """(next z, d next z / dz or None, total period, full end state);
        raises ``Fell`` if it fell or no state of the section has coordinates
        ``z``."""
        m = self.model
        x = m.lift(z)
        if not np.all(np.isfinite(x)):
            self.reason = "no state of the section has these coordinates (both feet cannot touch)"
            raise Fell(self.reason)
        x1, steps, jac = self.run(x, jacobian)
        period = float(sum(s.period for s in steps))
        jz = None
        if jac is not None:
            jz = m.project_jacobian(x1) @ jac @ m.lift_jacobian(z)
        return m.project(x1), jz, period, x1
