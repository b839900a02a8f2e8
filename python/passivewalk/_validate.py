"""Argument checks shared by the Python layer: clear ValueErrors naming the argument."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from numpy.typing import NDArray

FloatArray = NDArray[np.float64]


#: The range a tolerance (rtol, atol, a Newton tol, a finite-difference
#: step) must lie in: tighter than 1e-15 is below double precision, looser
#: than 1e-2 makes "converged" and "stable" meaningless.
TOL_MIN, TOL_MAX = 1e-15, 1e-2
#: The integrator's tolerances (rtol, atol) stop earlier: at 1e-2 the
#: simplest walker's stable gait already scuffs ("fell"). As in the engine.
INTEGRATION_TOL_MAX = 1e-3


def _refuse_non_real(value: Any, name: str) -> None:
    """ValueError naming ``name`` for a bool, complex number or string (or an
    array of them) where real numbers go: numpy would convert them silently."""
    if isinstance(value, (str, bytes)):
        raise ValueError(f"{name}: must be a number, got the string {value!r}")
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"{name}: must be a real number, not a bool ({value!r})")
    if isinstance(value, (complex, np.complexfloating)):
        raise ValueError(f"{name}: must be a real number, got the complex {value!r}")
    kind = getattr(getattr(value, "dtype", None), "kind", None)
    if kind in ("b", "c", "U", "S", "V", "M", "m"):
        raise ValueError(f"{name}: must hold real numbers, got an array of dtype {value.dtype}")


def _as_float_array(value: Any, name: str) -> FloatArray:
    _refuse_non_real(value, name)
    if isinstance(value, (list, tuple)):
        # a nested list: look at what numpy makes of it before converting
        try:
            raw = np.asarray(value)
        except (TypeError, ValueError) as exc:
            raise ValueError(f"{name}: must be an array of numbers ({exc})") from None
        _refuse_non_real(raw, name)
        if raw.dtype == object and any(
            isinstance(x, (str, bytes, bool, np.bool_, complex, np.complexfloating))
            for x in raw.reshape(-1)
        ):
            raise ValueError(f"{name}: must be an array of real numbers, got {value!r}")
    try:
        return np.ascontiguousarray(value, dtype=np.float64)
    except (TypeError, ValueError, OverflowError) as exc:
        raise ValueError(f"{name}: must be an array of numbers ({exc})") from None


def as_vector_unchecked(value: Any, name: str) -> FloatArray:
    """A contiguous float64 1-D array (ValueError naming ``name`` otherwise),
    for calls whose engine checks the size and finiteness itself."""
    arr = _as_float_array(value, name)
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
    arr = _as_float_array(value, name)
    if arr.ndim != 2 or arr.shape[1] != columns:
        raise ValueError(
            f"{name}: must be a 2-D array with {columns} columns, got shape {arr.shape}"
        )
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite")
    return arr


def finite(value: Any, name: str) -> float:
    """A finite real number (not a bool, complex number or string)."""
    _refuse_non_real(value, name)
    try:
        v = float(value)
    except (TypeError, ValueError, OverflowError):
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
    """A tolerance in [TOL_MIN, TOL_MAX] (the integrator's rtol and atol: at
    most INTEGRATION_TOL_MAX)."""
    v = finite(value, name)
    high = INTEGRATION_TOL_MAX if name in ("rtol", "atol") else TOL_MAX
    if not TOL_MIN <= v <= high:
        raise ValueError(f"{name}: must be between {TOL_MIN:g} and {high:g}, got {v!r}")
    return v


def boolean(value: Any, name: str) -> bool:
    """A bool (or numpy bool), not a string or number that happens to be truthy."""
    if isinstance(value, (bool, np.bool_)):
        return bool(value)
    raise ValueError(f"{name}: must be True or False, got {value!r}")


def non_negative_int(value: Any, name: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name}: must be a non-negative integer, got {value!r}")
    if value < 0:
        raise ValueError(f"{name}: must be a non-negative integer, got {value}")
    return int(value)


def positive_int(value: Any, name: str) -> int:
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name}: must be a positive integer, got {value!r}")
    if value < 1:
        raise ValueError(f"{name}: must be a positive integer, got {value}")
    return int(value)


#: Most float64 entries one result may hold (2 GiB), as in the engine.
MAX_ENTRIES = 1 << 28


def check_size(name: str, *dims: int) -> int:
    """The product of ``dims`` (the entries of a result), or ValueError naming
    ``name`` and the memory it would need when that is more than MAX_ENTRIES."""
    entries = math.prod(int(d) for d in dims)
    if entries > MAX_ENTRIES:
        shape = " x ".join(str(int(d)) for d in dims)
        raise ValueError(
            f"{name}: the result ({shape} numbers) would need {entries * 8 / 1e9:.3g} GB, "
            f"more than the {MAX_ENTRIES * 8 / 1e9:.3g} GB limit"
        )
    return entries


def mode(value: Any) -> int:
    """A mode number: a non-negative integer (the engine checks it against
    the model's modes)."""
    m = non_negative_int(value, "mode")
    if m >= 2**32:
        raise ValueError(f"mode: no model has mode {m}")
    return m


def finite_range(value: Any, name: str) -> tuple[float, float]:
    try:
        lo, hi = (float(value[0]), float(value[1]))
        if len(value) != 2:
            raise ValueError
    except (TypeError, ValueError, IndexError):
        raise ValueError(f"{name}: must be a pair (low, high), got {value!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)):
        raise ValueError(f"{name}: must be finite, got {value!r}")
    if not lo < hi:
        raise ValueError(f"{name}: needs low < high, got {value!r}")
    return lo, hi
