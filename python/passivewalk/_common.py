"""Helpers shared by the analyses: parameter checks, the n-fold section map,
fixed-point checks of a given gait, and running chunks on an executor."""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np

from .gait import Gait
from .models import Model
from .sectionmap import SectionMap as SectionMap

#: A gait handed to an analysis must be a fixed point to this residual.
GAIT_RESIDUAL = 1e-7


def continuous_params(model: Model) -> list[str]:
    """The parameters of ``model`` that take any real value (what continuation
    and sweeps can vary): not counts, switches or segment objects; a planar
    walker's segment fields as ``"thigh.mass"`` etc."""
    out = []
    for k, val in model.params.items():
        if isinstance(val, float):
            out.append(k)
        elif dataclasses.is_dataclass(val) and not isinstance(val, type):
            out += [
                f"{k}.{f.name}"
                for f in dataclasses.fields(val)
                if isinstance(getattr(val, f.name), float | int)
                and not isinstance(getattr(val, f.name), bool)
            ]
    return out


def param_value(model: Model, param: str) -> float:
    """The current value of a continuous parameter (``"thigh.mass"`` allowed)."""
    if "." in param:
        seg, name = param.split(".", 1)
        return float(getattr(model.params[seg], name))
    return float(model.params[param])


def check_param(model: Model, param: Any) -> str:
    """The name of a continuous model parameter, or ValueError naming ``param``."""
    known = continuous_params(model)
    if not isinstance(param, str) or param not in known:
        if isinstance(param, str) and param in model.params:
            val = model.params[param]
            what = (
                "a switch"
                if isinstance(val, bool)
                else "a count"
                if isinstance(val, int)
                else f"a {type(val).__name__} object"
            )
            raise ValueError(
                f"param: {param!r} is {what}, not a continuous parameter; "
                f"continuation and sweeps vary one of {known}"
            )
        raise ValueError(
            f"param: unknown parameter {param!r} for {type(model).__name__}; known: {known}"
        )
    return param


#: Parameter ranges beyond which no gait of the model is known; a
#: continuation or sweep asked to go much further gets a warning.
GAIT_RANGES: dict[tuple[str, str], tuple[float, float]] = {
    # the simplest walker falls beyond slope ~0.019 (chaos ends near 0.0192)
    ("Simplest", "slope"): (0.0, 0.0195),
    # passive planar walkers: downhill slopes, far below the angle of the legs
    ("Walker2D", "slope"): (0.0, 0.3),
    ("RimlessWheel", "slope"): (0.0, math.pi / 2),
    ("Walker3D", "slope"): (0.0, 0.3),
}


def warn_outside_gaits(
    model: Model, param: str, values: Sequence[float], what: str, follows_unstable: bool = False
) -> None:
    """A UserWarning when ``values`` go far (by more than the range's width)
    outside the range where the model is known to walk. A sweep iterating
    the stride map (an attractor) expects falls there; a continuation
    (``follows_unstable``) may follow unstable gaits there, or end early."""
    rng = GAIT_RANGES.get((type(model).__name__, param))
    if rng is None:
        return
    lo, hi = rng
    width = hi - lo
    bad = [x for x in values if x <= lo or x > hi + width]
    if bad:
        then = (
            "the branch may go on through unstable gaits, or end early"
            if follows_unstable
            else "expect falls"
        )
        warnings.warn(
            f"{what}: {param} = {bad[0]:.6g} is far outside the range where "
            f"{type(model).__name__} walks ({param} in ({lo:g}, {hi:g})); {then}",
            UserWarning,
            stacklevel=3,
        )


def model_at(model: Model, param: str, value: float) -> Model:
    return model.replace(**{param: float(value)})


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
    done: Callable[[int], None] | None = None,
) -> list[Any]:
    """``fn(*args)`` for every chunk, on ``executor`` (a concurrent.futures
    Executor or a dask.distributed Client) or here when it is None; results in
    order. A chunk that fails raises RuntimeError saying what it held."""
    if executor is None:
        out = []
        for i, args in enumerate(chunks):
            out.append(fn(*args))
            if done is not None:
                done(i)
        return out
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
        if done is not None:
            done(i)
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
