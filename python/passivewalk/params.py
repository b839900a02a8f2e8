"""Parameters: the registry of every model kind's parameters, and their
paths.

Each kind of model lists its parameters once, as :class:`Parameter` entries
(``Model.PARAMETERS``, a segment's or a leg's fields in
``Model.PARAMETER_TABLES``): the meaning, the kind of quantity (its unit
follows from the model's unit system), the values it takes, the default, how
figure titles show it and where the kind is known to walk. The model files'
comments, the constructors' checks, plot labels and titles, the command
line's parameter listing (``passivewalk params``) and ``--set`` all read it,
so a new kind of walker declares its parameters in its own file.

A segment's or a leg's field is a dotted path (``"thigh.mass"``,
``"leg.com"``): ``split_path`` parses them; what is continuous, values,
checks, and the ranges where each model is known to walk.
"""

from __future__ import annotations

import dataclasses
import re
import warnings
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

from . import _validate as v

if TYPE_CHECKING:
    from .models import Model

#: the kinds of quantity of a parameter; its unit follows from the model's
#: unit system (``units.quantity_unit``)
QUANTITIES = (
    "angle",
    "length",
    "mass",
    "acceleration",
    "stiffness",
    "damping",
    "momentum",
    "inertia",
    "count",
    "switch",
)

_CHECKS: dict[str, Callable[[Any, str], Any]] = {
    "finite": v.finite,
    "positive": v.positive,
    "non-negative": v.non_negative,
    "slope": lambda x, name: v.slope(x),
    "switch": v.boolean,
    "count": v.positive_int,
}

#: the values each kind of check admits, as the parameter listing says it
VALID_TEXT = {
    "finite": "any",
    "positive": "> 0",
    "non-negative": ">= 0",
    "slope": "(-pi/2, pi/2)",
    "switch": "true or false",
    "count": "1, 2, ...",
}


@dataclass(frozen=True)
class Parameter:
    """One parameter of a kind of walker.

    Parameters
    ----------
    name : str
        Its name in ``model.params`` (a field's own name in a table).
    quantity : str
        What kind of quantity it is (one of ``QUANTITIES``).
    meaning : str, optional
        What it is, in a few words (model files' comments, the listing).
    valid : str, optional
        Which values it takes: ``"finite"``, ``"positive"``,
        ``"non-negative"``, ``"slope"``, ``"switch"`` or ``"count"``.
    default : object, optional
        The constructor's default (``None``: it must be given).
    title : str, optional
        How figure titles show it, ``{}`` for the value (``"slope {}"``);
        ``None``: titles leave it out unless it is swept.
    title_format : str, optional
        The value's format in titles.
    always_shown : bool, optional
        Titles show it at any value (else only when it differs from the
        default).
    gaits : tuple of float, optional
        The range where gaits of the kind are known (a continuation or sweep
        far outside warns).
    """

    name: str
    quantity: str
    meaning: str = ""
    valid: str = "finite"
    default: Any = None
    title: str | None = None
    title_format: str = ".4g"
    always_shown: bool = False
    gaits: tuple[float, float] | None = None

    def __post_init__(self) -> None:
        if self.quantity not in QUANTITIES:
            raise ValueError(f"quantity: must be one of {QUANTITIES}, got {self.quantity!r}")
        if self.valid not in _CHECKS:
            raise ValueError(f"valid: must be one of {sorted(_CHECKS)}, got {self.valid!r}")

    def check(self, value: Any, name: str | None = None) -> Any:
        """A value of the parameter, checked.

        Parameters
        ----------
        value : object
            The value given.
        name : str, optional
            The name errors give (default: the parameter's own).

        Returns
        -------
        float, int or bool
            The value as the parameter holds it.

        Raises
        ------
        ValueError
            Naming ``name``: not one of the values the parameter takes.
        """
        return _CHECKS[self.valid](value, name or self.name)

    @property
    def valid_text(self) -> str:
        """The values it takes, in words (``"> 0"``)."""
        return VALID_TEXT[self.valid]


def slope_parameter(
    default: float | None = None,
    gaits: tuple[float, float] | None = None,
    title_format: str = ".6g",
) -> Parameter:
    """The slope's entry, which every kind has (always in titles).

    Parameters
    ----------
    default : float, optional
        The constructor's default (None: it must be given).
    gaits : tuple of float, optional
        Where the kind is known to walk.
    title_format : str, optional
        The value's format in titles.

    Returns
    -------
    Parameter
        The entry.
    """
    return Parameter(
        "slope",
        "angle",
        "slope of the ground",
        "slope",
        default,
        title="slope {}",
        title_format=title_format,
        always_shown=True,
        gaits=gaits,
    )


def checked(parameters: Sequence[Parameter], values: Mapping[str, Any]) -> dict[str, Any]:
    """Each of ``parameters`` checked from ``values`` (in the registry's
    order; a parameter missing from ``values`` is left out)."""
    return {p.name: p.check(values[p.name]) for p in parameters if p.name in values}


def parameter(model: Any, path: str) -> Parameter | None:
    """The registry entry of a parameter.

    Parameters
    ----------
    model : Model or type
        A walker or its class.
    path : str
        The parameter's name or dotted path (``"thigh.mass"``; a described
        walker's field by the last part of its path,
        ``"bodies.swing_leg.mass"`` is a ``mass``).

    Returns
    -------
    Parameter or None
        Its entry; ``None`` when the kind does not list it.
    """
    cls = model if isinstance(model, type) else type(model)
    own = {p.name: p for p in getattr(cls, "PARAMETERS", ())}
    if path in own:
        return own[path]
    part, field = split_path(path)
    tables = getattr(cls, "PARAMETER_TABLES", {})
    if field is not None and part in tables:
        return {p.name: p for p in tables[part]}.get(field)
    if getattr(cls, "FIELDS_BY_LAST_PART", False):
        return own.get(re.sub(r"(\[\d+\])+$", "", path.rsplit(".", 1)[-1]))
    return None


def gait_range(model: Any, param: str) -> tuple[float, float] | None:
    """Where gaits of a kind of walker are known, in one parameter.

    Parameters
    ----------
    model : Model or type
        A walker or its class.
    param : str
        The parameter's name or path.

    Returns
    -------
    tuple of float or None
        ``(low, high)``, or ``None`` when no range is known.
    """
    entry = parameter(model, param)
    return None if entry is None else entry.gaits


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


def warn_outside_gaits(
    model: Model, param: str, values: Sequence[float], what: str, follows_unstable: bool = False
) -> None:
    """A UserWarning when ``values`` go far (by more than the range's width)
    outside the range where the model is known to walk. A sweep iterating
    the stride map (an attractor) expects falls there; a continuation
    (``follows_unstable``) may follow unstable gaits there, or end early."""
    rng = gait_range(model, param)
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
