"""Walkers from files: TOML model files.

A model file names the model's kind and lists its parameters, with their
units in comments, and optionally a gait guess::

    # passivewalk model file
    kind = "Simplest"
    units = "nondimensional"

    [params]
    slope = 0.009       # rad
    swings = 1          # heelstrike at the n-th crossing
    impulse = 0.0       # push-off impulse, sqrt(g l) per unit hip mass
    hip_stiffness = 0.0 # M g l / rad

A planar walker's segments are sub-tables ``[params.thigh]`` and
``[params.shank]`` for a kneed walker, ``[params.leg]`` for a straight one
(``mass``, ``gyration``, ``length``, ``com``, ``com_offset``; a straight
walker has no knee settings); ``[gait] guess = [...]`` is a section state that
``find_gait(model, "reference")`` starts from. ``load_model(path)`` reads a
file, ``model.to_toml()`` writes one; the two round-trip every model and
preset. Reading uses ``tomllib`` (``tomli`` on Python 3.10); writing is
done here (the files are flat enough not to need a TOML library).
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

from . import _hooks
from .models import Model
from .params import Parameter, parameter
from .preset_files import tomllib
from .registry import MODEL_KINDS, model_from_dict, model_to_dict
from .units import model_units, quantity_unit

_TOP_KEYS = {"kind", "units", "source", "params", "gait"}

#: the comment beside a described walker's joint table (its fields inline)
_JOINT_NOTE = (
    "origin in the parent's frame ({length}); spring {torque}/rad, damper {torque} {time}/rad"
)


def _note(entry: Parameter | None, model: Model) -> str:
    """The comment beside a parameter: its unit, then its meaning (the
    registry, ``passivewalk.params``)."""
    if entry is None:
        return ""
    return ", ".join(x for x in (quantity_unit(entry.quantity, model), entry.meaning) if x)


#: lists of tables written as [[...]] (others inline)
_TABLE_LISTS = {"bodies", "points", "contacts", "modes", "guards", "impacts"}


def _inline(x: Any) -> str:
    """A value as TOML, dictionaries as inline tables."""
    if isinstance(x, dict):
        return "{" + ", ".join(f"{_key(k)} = {_inline(val)}" for k, val in x.items()) + "}"
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(_inline(i) for i in x) + "]"
    return _value(x)


def _key(k: str) -> str:
    return k if k.replace("_", "").isalnum() else json.dumps(k)


def _table(
    lines: list[str], prefix: str, table: dict[str, Any], model: Model, sub: dict[str, str]
) -> None:
    subtables = []
    named: dict[str, Any] = {}
    for k, val in table.items():
        if k in _TABLE_LISTS and isinstance(val, list) and val:
            subtables.append((k, val))
            continue
        if not prefix and k == "parameters" and isinstance(val, dict):
            named = val  # a table of its own: one name = [paths] a line
            continue
        text = f"{_key(k)} = {_inline(val)}"
        note = _JOINT_NOTE.format(**sub) if k == "joint" else _note(parameter(model, k), model)
        lines.append(f"{text:<36} # {note}" if note else text)
    if named:
        lines += ["", "# named parameters: one value for several fields", "[parameters]"]
        lines += [f"{_key(k)} = {_inline(paths)}" for k, paths in named.items()]
    for k, items in subtables:
        for item in items:
            lines += ["", f"[[{prefix}{k}]]"]
            _table(lines, f"{prefix}{k}.", item, model, sub)


def _description_toml(model: Model, d: dict[str, Any], sub: dict[str, str]) -> list[str]:
    lines = [
        "# passivewalk walker description (load with passivewalk.load_model)",
        'kind = "DescribedWalker"',
        f'units = "{model_units(model)["system"]}"',
    ]
    if "source" in d:
        lines.append(f"source = {_value(d['source'])}")
    _table(lines, "", d["description"], model, sub)
    if "reference_gait" in d:
        lines += _gait_lines(model, d["reference_gait"])
    return lines


def _value(x: Any) -> str:
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, int):
        return str(x)
    if isinstance(x, float):
        if math.isnan(x):
            return "nan"
        if math.isinf(x):
            return "inf" if x > 0 else "-inf"
        r = repr(x)
        return r if any(c in r for c in ".en") else r + ".0"
    if isinstance(x, str):
        return json.dumps(x)  # a TOML basic string
    if isinstance(x, (list, tuple)):
        return "[" + ", ".join(_value(i) for i in x) + "]"
    raise ValueError(f"model: cannot write a {type(x).__name__} to TOML")


def _line(key: str, val: Any, note: str) -> str:
    text = f"{key} = {_value(val)}"
    return f"{text:<28} # {note}" if note else text


def _gait_lines(model: Model, guess: Any) -> list[str]:
    """The ``[gait]`` table: the guess, its entries named (a full state's or
    the section's independent coordinates)."""
    names = model.state_names if len(guess) == model.dim else model.section_names
    return ["", "[gait]", _line("guess", guess, f"({', '.join(names)})")]


def to_toml(model: Model) -> str:
    """The TOML model file of ``model`` (see the module docstring)."""
    d = model_to_dict(model)
    kind = d["kind"]
    u = model_units(model)
    si = u["system"] == "SI"
    # the units a described walker's joint note names
    sub = {
        "length": "m" if si else "l",
        "time": "s" if si else "sqrt(l/g)",
        "torque": "N m" if si else "M g l",
    }
    if kind == "DescribedWalker":
        return "\n".join(_description_toml(model, d, sub)) + "\n"
    lines = ["# passivewalk model file (load with passivewalk.load_model)", f'kind = "{kind}"']
    lines.append(f'units = "{u["system"]}"')
    if "source" in d:
        lines.append(f"source = {_value(d['source'])}")
    lines += ["", "[params]"]
    tables = []
    for k, val in d["params"].items():
        if isinstance(val, dict):
            tables.append((k, val))
        else:
            lines.append(_line(k, val, _note(parameter(model, k), model)))
    for name, seg in tables:
        lines += ["", f"[params.{name}]"]
        for k, val in seg.items():
            lines.append(_line(k, val, _note(parameter(model, f"{name}.{k}"), model)))
    if "reference_gait" in d:
        lines += _gait_lines(model, d["reference_gait"])
    return "\n".join(lines) + "\n"


def model_from_toml(text: str, where: str = "model file") -> Model:
    """The model a TOML text describes (ValueError naming what is wrong)."""
    try:
        doc = tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ValueError(f"{where}: not valid TOML ({exc})") from None
    if doc.get("kind") == "DescribedWalker" or ("bodies" in doc and "kind" not in doc):
        return _described_from_doc(doc, where)
    unknown = set(doc) - _TOP_KEYS
    if unknown:
        raise ValueError(f"{where}: unknown keys {sorted(unknown)}; known: {sorted(_TOP_KEYS)}")
    if "kind" not in doc:
        raise ValueError(
            f'{where}: needs kind = "Simplest", "RimlessWheel", "Walker2D" or "Walker3D"'
        )
    if (
        isinstance(doc["kind"], str)
        and doc["kind"] in MODEL_KINDS
        and not isinstance(doc.get("params"), dict)
    ):
        raise ValueError(
            f"{where}: needs a [params] table (the model's parameters; "
            "an empty one means the defaults)"
        )
    params = doc.get("params")
    d: dict[str, Any] = {"kind": doc["kind"], "params": params}
    if "source" in doc:
        d["source"] = doc["source"]
    gait = doc.get("gait", {})
    if not isinstance(gait, dict) or set(gait) - {"guess"}:
        raise ValueError(f"{where}: [gait] takes only guess = [...]")
    if "guess" in gait:
        if doc["kind"] not in ("Walker2D", "Walker3D"):
            raise ValueError(
                f"{where}: a gait guess is supported for Walker2D and Walker3D files only"
            )
        d["reference_gait"] = gait["guess"]
    model = model_from_dict(d)
    declared = doc.get("units")
    if declared is not None and declared != model_units(model)["system"]:
        raise ValueError(
            f"{where}: units = {declared!r}, but these parameters are "
            f"{model_units(model)['system']} (gravity = 1 means nondimensional)"
        )
    return model


def _described_from_doc(doc: dict[str, Any], where: str) -> Model:
    """A described walker from a walker file's tables: the description at the
    top level, besides kind, units, source and [gait]."""
    description = {k: val for k, val in doc.items() if k not in _TOP_KEYS - {"params"}}
    gait = doc.get("gait", {})
    if not isinstance(gait, dict) or set(gait) - {"guess"}:
        raise ValueError(f"{where}: [gait] takes only guess = [...]")
    d: dict[str, Any] = {"kind": "DescribedWalker", "description": description}
    if "guess" in gait:
        d["reference_gait"] = gait["guess"]
    if "source" in doc:
        d["source"] = doc["source"]
    try:
        model = model_from_dict(d)
    except ValueError as exc:
        raise ValueError(f"{where}: {exc}") from None
    declared = doc.get("units")
    if declared is not None and declared != model_units(model)["system"]:
        raise ValueError(
            f"{where}: units = {declared!r}, but this description is "
            f"{model_units(model)['system']} (gravity = 1 means nondimensional)"
        )
    return model


def load_model(path: Any) -> Model:
    """Read a walker from a TOML model file (written by ``model.to_toml()``).

    See [results and files](results.md).

    Parameters
    ----------
    path : str or path
        The model file.

    Returns
    -------
    Model
        The walker it describes.

    Raises
    ------
    ValueError
        ``path``: the file cannot be read; or naming what is wrong in it (not
        valid TOML, an unknown kind, a bad parameter).
    """
    p = Path(path)
    try:
        text = p.read_text(encoding="utf-8")
    except OSError as exc:
        raise ValueError(f"path: cannot read {str(path)!r} ({exc.strerror})") from None
    return model_from_toml(text, str(path))


_hooks.provide("to_toml", to_toml)
