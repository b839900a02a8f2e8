"""Argument checks shared by the Python layer: clear ValueErrors naming the argument."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


def as_vector_unchecked(value: Any, name: str) -> FloatArray:
    """A contiguous float64 1-D array (ValueError naming ``name`` otherwise),
    for calls whose engine checks the size and finiteness itself."""
    try:
        arr = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: must be an array of numbers ({exc})") from None
    if arr.ndim != 1:
        raise ValueError(f"{name}: must be 1-D, got shape {arr.shape}")
    return arr


def as_vector(value: Any, name: str, size: int | None = None) -> FloatArray:
    """A finite, contiguous float64 1-D array, or ValueError naming ``name``."""
    arr = as_vector_unchecked(value, name)
    if size is not None and arr.shape[0] != size:
        raise ValueError(f"{name}: must have {size} entries, got {arr.shape[0]}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite, got {arr.tolist()}")
    return arr


def as_matrix(value: Any, name: str, columns: int) -> FloatArray:
    """A finite, C-contiguous float64 2-D array with ``columns`` columns."""
    try:
        arr = np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: must be an array of numbers ({exc})") from None
    if arr.ndim != 2 or arr.shape[1] != columns:
        raise ValueError(
            f"{name}: must be a 2-D array with {columns} columns, got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite")
    return arr


def finite(value: Any, name: str) -> float:
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: must be a number, got {value!r}") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}: must be finite, got {v}")
    return v


def positive(value: Any, name: str) -> float:
    v = finite(value, name)
    if v <= 0.0:
        raise ValueError(f"{name}: must be positive, got {v}")
    return v


def non_negative(value: Any, name: str) -> float:
    v = finite(value, name)
    if v < 0.0:
        raise ValueError(f"{name}: must be non-negative, got {v}")
    return v


def slope(value: Any) -> float:
    v = finite(value, "slope")
    if not abs(v) < math.pi / 2:
        raise ValueError(f"slope: must be an angle in (-pi/2, pi/2) radians, got {v}")
    return v


def tolerance(value: Any, name: str) -> float:
    v = finite(value, name)
    if v <= 0.0:
        raise ValueError(f"{name}: must be positive, got {v}")
    return v


def positive_int(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name}: must be a positive integer, got {value!r}")
    if value < 1:
        raise ValueError(f"{name}: must be a positive integer, got {value}")
    return int(value)
