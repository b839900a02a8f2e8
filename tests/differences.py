"""Finite-difference references the tests compare exact Jacobians with."""

from __future__ import annotations

from typing import Any

import numpy as np


def stride_jacobian(model: Any, x: np.ndarray, h: float = 1e-6, **kw: Any) -> np.ndarray:
    """d(stride state)/d x by central differences of step ``h``; ``kw`` go to
    ``model.stride`` (the tolerances)."""
    n = len(x)
    fd = np.empty((n, n))
    for j in range(n):
        e = np.zeros(n)
        e[j] = h
        fd[:, j] = (model.stride(x + e, **kw).state - model.stride(x - e, **kw).state) / (2 * h)
    return fd
