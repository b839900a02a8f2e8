"""Helpers shared by the analyses: parameter checks, the n-fold section map,
fixed-point checks of a given gait, and running chunks on an executor."""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from ._validate import FloatArray
from .gait import Gait
from .models import Model

#: A gait handed to an analysis must be a fixed point to this residual.
GAIT_RESIDUAL = 1e-7


def _dotted(model: Model, param: str) -> Any:
    """The sub-parameter object named by the part of ``param`` before the dot
    (a dataclass such as a Walker2D's ``thigh`` Segment), or None."""
    head, _, tail = param.partition(".")
    obj = model.params.get(head) if tail else None
    if obj is None or not dataclasses.is_dataclass(obj) or "." in tail:
        return None
    if tail not in {f.name for f in dataclasses.fields(obj)}:
        return None
    return obj


def check_param(model: Model, param: Any) -> str:
    """The name of a model parameter, or ValueError naming ``param``.

    Besides the model's own parameters, a field of a sub-parameter is named
    with a dot: ``"thigh.mass"``, ``"shank.com_offset"`` for a Walker2D."""
    if isinstance(param, str) and (param in model.params or _dotted(model, param) is not None):
        return param
    raise ValueError(
        f"param: unknown parameter {param!r} for {type(model).__name__}; known: "
        f"{sorted(model.params)} (segment fields as 'thigh.mass', 'shank.com', ...)"
    )


def param_value(model: Model, param: str) -> Any:
    """The value of parameter ``param`` (checked by :func:`check_param`)."""
    if param in model.params:
        return model.params[param]
    return getattr(_dotted(model, param), param.partition(".")[2])


def model_at(model: Model, param: str, value: float) -> Model:
    return model.replace(**{param: float(value)})


class SectionMap:
    """The ``strides``-fold stride map of one model in section coordinates."""

    def __init__(self, model: Model, strides: int, rtol: float, atol: float) -> None:
        self.model = model
        self.strides = strides
        self.rtol = rtol
        self.atol = atol

    def __call__(
        self, z: FloatArray, jacobian: bool = False
    ) -> tuple[FloatArray, FloatArray | None, float, FloatArray] | None:
        """(next z, d next z / dz or None, total period, full end state), None if it fell."""
        m = self.model
        x = m.lift(z)
        if not np.all(np.isfinite(x)):
            return None  # no state of the section has these coordinates
        jac = np.eye(m.dim) if jacobian else None
        period = 0.0
        for _ in range(self.strides):
            s = m.stride(x, self.rtol, self.atol, jacobian=jacobian)
            if not s.ok:
                return None
            if jac is not None:
                assert s.jacobian is not None
                jac = s.jacobian @ jac
            period += s.period
            x = s.state
        z1 = m.project(x)
        jz = None
        if jac is not None:
            jz = m.project_jacobian(x) @ jac @ m.lift_jacobian(z)
        return z1, jz, period, x


def gait_residual(model: Model, gait: Gait, rtol: float = 1e-12, atol: float = 1e-12) -> float:
    z = model.project(gait.state)
    r = SectionMap(model, gait.strides, rtol, atol)(z)
    if r is None:
        return math.inf
    return float(np.max(np.abs(r[0] - z)))


def check_gait(model: Model, gait: Any) -> Gait:
    """ValueError unless ``gait`` is a Gait that is a fixed point of ``model``'s map."""
    if not isinstance(gait, Gait):
        raise ValueError(f"gait: must be a Gait from find_gait, got {type(gait).__name__}")
    res = gait_residual(model, gait)
    if not res <= GAIT_RESIDUAL:
        raise ValueError(
            f"gait: not a fixed point of the {gait.strides}-stride map of {model!r} "
            f"(residual {res:.3e} > {GAIT_RESIDUAL:g}); find it with find_gait on this model"
        )
    return gait


def run_chunks(
    executor: Any,
    fn: Callable[..., Any],
    chunks: Sequence[tuple[Any, ...]],
    describe: Callable[[int], str],
) -> list[Any]:
    """``fn(*args)`` for every chunk, on ``executor`` (a concurrent.futures
    Executor or a dask.distributed Client) or here when it is None; results in
    order. A chunk that fails raises RuntimeError saying what it held."""
    if executor is None:
        return [fn(*args) for args in chunks]
    if not hasattr(executor, "submit"):
        raise ValueError(
            f"executor: must be a concurrent.futures.Executor or a dask Client, got {type(executor).__name__}"
        )
    futures = [executor.submit(fn, *args) for args in chunks]
    out = []
    for i, f in enumerate(futures):
        try:
            out.append(f.result())
        except Exception as exc:
            for g in futures[i + 1 :]:
                cancel = getattr(g, "cancel", None)
                if cancel is not None:
                    cancel()
            raise RuntimeError(f"a chunk failed on a worker ({describe(i)}): {exc!r}") from exc
    return out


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
