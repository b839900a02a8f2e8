"""Parameter paths: a model's parameters by name, a segment's or a leg's
field as a dotted path (``"thigh.mass"``, ``"leg.com"``). The one parser of
those paths (``split_path``), what is continuous, values, checks, and the
ranges where each model is known to walk."""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

if TYPE_CHECKING:
    from .models import Model


def split_path(path: str) -> tuple[str, str | None]:
    """A parameter path's parts: ``"thigh.mass"`` -> ``("thigh", "mass")``,
    ``"slope"`` -> ``("slope", None)``."""
    part, dot, field = path.partition(".")
    return (part, field) if dot else (path, None)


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
    """The current value of a continuous parameter (``"thigh.mass"`` allowed;
    a described walker's parameters are its dotted paths themselves)."""
    if param in model.params:
        return float(model.params[param])
    part, field = split_path(param)
    if field is not None:
        return float(getattr(model.params[part], field))
    return float(model.params[part])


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
