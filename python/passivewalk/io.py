"""Results that describe themselves: saving, loading and tabulating.

Every result type (``Gait``, ``Branch``, ``Diagram``, ``Basin``,
``PoincareSection``, ``Trajectory``, ``Step``, ``Strides``, ``BoxCounting``,
``Lyapunov``, ``GaitScaling``, ``Crossover``, ``Controller``, ...) has
``.save(path)``; ``load`` reads any of them back.

Two formats, chosen by the file's suffix:

- ``.json``: standard JSON (no NaN or Infinity: NaN is ``null``, an infinity
  the string ``"inf"`` or ``"-inf"``). An array is ``{"dtype", "shape",
  "data"}``; a complex array (eigenvalues) ``{"dtype": "complex128", "shape",
  "real", "imag"}``; a model ``{"kind", "params"}``.
- ``.npz``: the same description as JSON in the entry ``__meta__``, the
  arrays as NumPy arrays in their own entries (complex ones as ``KEY.real``
  and ``KEY.imag``), for large results (diagrams, basins, sections,
  trajectories).

The description carries the package version, the result type, the model
(kind, parameters, units, state names) from which the model is rebuilt on
loading, the tolerances the result was computed with, the units of every
field, and for coded arrays (basins, batches of strides) what each code
means.
"""

from __future__ import annotations

import contextlib
import dataclasses
import html
import json
import math
import os
import tempfile
import zipfile
import zlib
from collections.abc import Callable
from pathlib import Path
from typing import IO, Any

import numpy as np

from ._core import __version__
from .models import Model, RimlessWheel, Simplest
from .planar import Segment, Walker2D
from .walker3d import Leg3D, Walker3D

FORMAT = "passivewalk-result"
FORMAT_VERSION = 1

MODEL_KINDS: dict[str, type[Model]] = {
    "Simplest": Simplest,
    "RimlessWheel": RimlessWheel,
    "Walker2D": Walker2D,
    "Walker3D": Walker3D,
}

#: meanings of the integer codes of coded arrays, per result type and field
CODES: dict[str, dict[str, dict[str, str]]] = {
    "Basin": {"codes": {"0": "undecided", "1": "converged", "2": "fell"}},
    "Strides": {"codes": {"0": "ok", "1": "fell", "2": "numerical failure"}},
}


# ----- models ----------------------------------------------------------------


def model_to_dict(model: Model) -> dict[str, Any]:
    """``{"kind", "params"}`` (plus ``reference_gait`` and ``source`` for a
    planar preset) from which ``model_from_dict`` rebuilds the model."""
    kind = type(model).__name__
    if kind not in MODEL_KINDS:
        raise ValueError(f"model: cannot describe a {kind} (known: {sorted(MODEL_KINDS)})")
    params: dict[str, Any] = {}
    for k, val in model.params.items():
        if isinstance(val, Segment):
            params[k] = {f.name: float(getattr(val, f.name)) for f in dataclasses.fields(Segment)}
        elif isinstance(val, Leg3D):
            leg: dict[str, Any] = {
                n: float(getattr(val, n))
                for n in ("mass", "length", "com", "com_forward", "com_outward")
            }
            if val.inertia is None:
                leg["radii"] = [float(x) for x in val.radii]
            else:
                leg["inertia"] = [[float(x) for x in row] for row in val.inertia]
            params[k] = leg
        elif val is None:
            continue  # a straight walker's shank
        elif isinstance(val, (bool, np.bool_)):
            params[k] = bool(val)
        elif isinstance(val, (int, np.integer)):
            params[k] = int(val)
        else:
            params[k] = float(val)
    if isinstance(model, Walker2D) and model.params["shank"] is None:
        # a straight walker: one segment, the leg; no knee settings unless set
        params["leg"] = params.pop("thigh")
        for k, default in (
            ("knee_stop", 0.0),
            ("lock_knees", False),
            ("release_swing_knee", False),
        ):
            if params.get(k) == default:
                params.pop(k, None)
    d: dict[str, Any] = {"kind": kind, "params": params}
    if isinstance(model, (Walker2D, Walker3D)):
        if model.reference_gait is not None:
            d["reference_gait"] = [float(x) for x in model.reference_gait]
        if model.source:
            d["source"] = model.source
    return d


def model_from_dict(d: Any) -> Model:
    """The model described by ``d`` (from ``model_to_dict`` or a model file)."""
    if not isinstance(d, dict) or "kind" not in d:
        raise ValueError("model: a model description needs a 'kind'")
    kind = d["kind"]
    cls = MODEL_KINDS.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise ValueError(f"model: unknown kind {kind!r}; known: {sorted(MODEL_KINDS)}")
    if not isinstance(d.get("params"), dict):
        raise ValueError(f"model: a {kind} description needs its parameters (params)")
    if "source" in d and not isinstance(d["source"], str):
        raise ValueError(f"model: source: must be a string, got {d['source']!r}")
    try:
        return _model_from_dict(cls, kind, d)
    except (TypeError, KeyError, AttributeError, IndexError, OverflowError) as exc:
        raise ValueError(f"model: bad description of a {kind}: {exc}") from None


def _model_from_dict(cls: type[Model], kind: str, d: dict[str, Any]) -> Model:
    params = dict(d["params"])
    given_leg = cls is Walker2D and "leg" in params
    if given_leg:
        # a straight walker's one segment
        if "thigh" in params or "shank" in params:
            raise ValueError("leg: a straight walker has a leg, not a thigh or shank too")
        params["thigh"] = params.pop("leg")
        params["shank"] = None
    if cls is Walker2D:
        for seg in ("thigh", "shank"):
            if isinstance(params.get(seg), dict):
                try:
                    params[seg] = Segment(**params[seg])
                except TypeError as exc:
                    name = "leg" if given_leg else seg
                    raise ValueError(f"{name}: {exc}") from None
        params.setdefault("shank", None)
    if cls is Walker3D and isinstance(params.get("leg"), dict):
        leg = dict(params["leg"])
        if "radii" in leg:
            leg["radii"] = tuple(float(x) for x in leg["radii"])
        if "inertia" in leg:
            leg["inertia"] = tuple(tuple(float(x) for x in row) for row in leg["inertia"])
        try:
            params["leg"] = Leg3D(**leg)
        except TypeError as exc:
            raise ValueError(f"leg: {exc}") from None
    if cls in (Walker2D, Walker3D):
        if "reference_gait" in d:
            params["reference_gait"] = tuple(float(x) for x in d["reference_gait"])
        if "source" in d:
            if not isinstance(d["source"], str):
                raise ValueError(f"source: must be a string, got {d['source']!r}")
            params["source"] = d["source"]
    try:
        return cls(**params)
    except TypeError as exc:
        raise ValueError(f"model: bad parameters for {kind}: {exc}") from None


def model_units(model: Model | None) -> dict[str, str]:
    """The unit system of ``model``: time, length, energy, angle."""
    si = isinstance(model, (Walker2D, Walker3D)) and model.gravity() != 1.0
    if si:
        return {
            "system": "SI",
            "time": "s",
            "length": "m",
            "energy": "J",
            "angle": "rad",
            "torque": "N m",
            "momentum": "N s",
            "angular_impulse": "N m s",
        }
    # l: leg length (spoke length for the rimless wheel), M: hip (total) mass
    return {
        "system": "nondimensional",
        "time": "sqrt(l/g)",
        "length": "l",
        "energy": "M g l",
        "angle": "rad",
        "torque": "M g l",
        "momentum": "M sqrt(g l)",
        "angular_impulse": "M l sqrt(g l)",
    }


def _describe_model(model: Model) -> dict[str, Any]:
    d = model_to_dict(model)
    d["units"] = model_units(model)
    d["state_names"] = list(model.state_names)
    d["section_names"] = list(model.section_names)
    return d


# ----- field units -----------------------------------------------------------

_STATE = "section state ({names}): rad and rad/{time}"
_POINTS = "independent section coordinates ({section}): rad and rad/{time}"
_JACOBIAN = (
    "d state after / d state before ({names}): 1 for an angle by an angle or a rate by a "
    "rate, {time} for an angle by a rate, 1/{time} for a rate by an angle"
)
_SECTION_JACOBIAN = (
    "the same in the independent section coordinates ({section}): 1, {time} or 1/{time}"
)
FIELD_UNITS: dict[str, dict[str, str]] = {
    "Gait": {
        "state": _STATE,
        "period": "{time}",
        "step_periods": "{time}",
        "eigenvalues": "1 (complex, full stride-map Jacobian)",
        "section_eigenvalues": "1 (complex, in the independent coordinates)",
        "step_length": "{length}",
        "speed": "{length}/{time}",
        "collision_loss": "{energy} per step",
        "heelstrike_loss": "{energy} per step",
        "kneestrike_loss": "{energy} per step",
        "cost_of_transport": "1",
        "min_foot_clearance": "{length}",
        "min_knee_torque": "{torque} (torque)",
        "heelstrike_impulse": "{momentum} (along the slope, normal to it)",
        "knee_impulse": "{angular_impulse} (angular impulse)",
        "jacobian": _JACOBIAN,
        "section_jacobian": _SECTION_JACOBIAN,
        "residual": "the section state's units (norm of the fixed-point residual)",
        "cycle_states": _STATE,
    },
    "Branch": {
        "values": "the parameter's unit",
        "states": _STATE,
        "periods": "{time}",
        "eigenvalues": "1 (complex, section eigenvalues per point)",
    },
    "BifurcationPoint": {"value": "the parameter's unit", "state": _STATE},
    "Diagram": {"values": "the parameter's unit", "points": _STATE, "fell_at": "stride (-1: none)"},
    "Basin": {"x": "the first axis' unit", "y": "the second axis' unit", "strides": "stride"},
    "PoincareSection": {"states": _STATE, "points": _POINTS, "fell_at": "stride (-1: none)"},
    "Lyapunov": {"exponents": "1/stride"},
    "Trajectory": {
        "times": "{time}",
        "states": "internal state ({internal}): angles in rad, rates in rad/{time}{positions}",
        "event_times": "{time}",
        "section_states": _STATE,
        "periods": "{time}",
    },
    "Step": {
        "state": _STATE,
        "before_impact": _STATE,
        "period": "{time}",
        "jacobian": _JACOBIAN,
        "period_gradient": "d period / d state: {time}/rad by an angle, {time}^2/rad by a rate",
    },
    "Strides": {"states": _STATE, "periods": "{time}"},
    "HeelstrikeReport": {
        "impulse": "{momentum} (linear impulse)",
        "stance_knee_impulse": "{angular_impulse} (angular impulse)",
        "swing_knee_impulse": "{angular_impulse} (angular impulse)",
        "takeoff_speed": "{length}/{time}",
        "kinetic_before": "{energy}",
        "kinetic_after": "{energy}",
    },
    "GaitScaling": {
        "slopes": "rad",
        "step_length": "{length}",
        "speed": "{length}/{time}",
        "stance_angle": "rad",
        "power": "{energy}/{time}",
        "cost_of_transport": "1",
    },
    "Crossover": {
        "slopes": "rad",
        "step_length": "{length}",
        "local_exponent": "1 (d log step length / d log slope)",
        "linear_prefactor": "{length}/rad",
        "cube_root_prefactor": "{length}/rad^(1/3)",
        "estimate": "rad",
        "computed": "rad",
    },
    "BoxCounting": {
        "sizes": "the points' units",
        "counts": "boxes",
        "fit_range": "the points' units",
        "dimension": "1",
    },
    "ControlledWalk": {"points": _POINTS, "states": _STATE, "inputs": "the control's unit"},
    "ParameterStudy": {
        "values": "the parameter's unit",
        "periods": "{time}",
        "states": _STATE,
        "eigenvalues": "1 (complex, section eigenvalues per point)",
        "z1": "1",
        "z2": "1",
        "stability_ratio": "1",
    },
    "StableGaitSearch": {
        "lows": "the parameters' units",
        "highs": "the parameters' units",
        "samples": "the parameters' units",
        "max_abs_eigenvalue": "1",
        "eigenvalues": "1 (complex, section eigenvalues per sample)",
        "states": _STATE,
    },
    "StabilityOptimum": {
        "max_abs_eigenvalue": "1",
        "gradient": "1 per the parameters' units",
    },
}
FIELD_UNITS["BifurcationPoint"]["eigenvalues"] = "1 (complex, section eigenvalues)"


def _units_for(kind: str, model: Model | None) -> dict[str, str]:
    u = model_units(model)
    sub = {
        "time": u["time"],
        "length": u["length"],
        "energy": u["energy"],
        "torque": u["torque"],
        "momentum": u["momentum"],
        "angular_impulse": u["angular_impulse"],
        "names": ", ".join(model.state_names) if model is not None else "",
        "section": ", ".join(model.section_names) if model is not None else "",
        "internal": ", ".join(model.internal_names) if model is not None else "",
        "positions": (
            f", positions in {u['length']}"
            if model is not None and "stance_disk_x" in model.internal_names
            else ""
        ),
    }
    return {k: val.format(**sub) for k, val in FIELD_UNITS.get(kind, {}).items()}


# ----- encoding ----------------------------------------------------------------


def _float(x: float) -> Any:
    if math.isnan(x):
        return None
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def json_safe(obj: Any) -> Any:
    """Plain data with NaN as None and infinities as "inf"/"-inf", so that
    ``json.dumps(..., allow_nan=False)`` writes standard JSON."""
    if isinstance(obj, dict):
        return {k: json_safe(v) for k, v in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [json_safe(v) for v in obj]
    if isinstance(obj, (float, np.floating)):
        return _float(float(obj))
    return obj


def _unfloat(x: Any) -> float:
    if x is None:
        return math.nan
    if isinstance(x, str):
        return float(x)
    return float(x)


def _list(a: np.ndarray) -> Any:
    if a.ndim == 0:
        return _float(float(a))
    return [_list(r) for r in a] if a.ndim > 1 else [_float(float(x)) for x in a]


def _encode(obj: Any, arrays: dict[str, np.ndarray] | None, key: str) -> Any:
    if isinstance(obj, Model):
        return {"__model__": model_to_dict(obj)}
    if dataclasses.is_dataclass(obj) and not isinstance(obj, type):
        out: dict[str, Any] = {"__type__": type(obj).__name__}
        for f in dataclasses.fields(obj):
            out[f.name] = _encode(
                getattr(obj, f.name), arrays, f"{key}.{f.name}" if key else f.name
            )
        return out
    if isinstance(obj, np.ndarray):
        a = obj
        if a.dtype == object:
            raise ValueError(f"{key}: cannot save an object array")
        if arrays is not None:  # NPZ: every array in its own entry
            if np.iscomplexobj(a):
                arrays[key + ".real"] = np.ascontiguousarray(a.real)
                arrays[key + ".imag"] = np.ascontiguousarray(a.imag)
            else:
                arrays[key] = a
            return {"dtype": str(a.dtype), "shape": list(a.shape), "npz": key}
        if np.iscomplexobj(a):
            return {
                "dtype": str(a.dtype),
                "shape": list(a.shape),
                "real": _list(a.real),
                "imag": _list(a.imag),
            }
        if a.dtype.kind == "b":
            return {"dtype": "bool", "shape": list(a.shape), "data": a.tolist()}
        if a.dtype.kind in "iu":
            return {"dtype": str(a.dtype), "shape": list(a.shape), "data": a.tolist()}
        return {"dtype": str(a.dtype), "shape": list(a.shape), "data": _list(a.astype(float))}
    if isinstance(obj, (bool, np.bool_)):
        return bool(obj)
    if isinstance(obj, (int, np.integer)):
        return int(obj)
    if isinstance(obj, (float, np.floating)):
        return _float(float(obj))
    if isinstance(obj, (complex, np.complexfloating)):
        return {"real": _float(float(obj.real)), "imag": _float(float(obj.imag))}
    if isinstance(obj, str) or obj is None:
        return obj
    if isinstance(obj, dict):
        return {str(k): _encode(val, arrays, f"{key}.{k}") for k, val in obj.items()}
    if isinstance(obj, (list, tuple)):
        return [_encode(x, arrays, f"{key}.{i}") for i, x in enumerate(obj)]
    raise ValueError(f"{key}: cannot save a {type(obj).__name__}")


def _result_types() -> dict[str, type]:
    import importlib

    from . import results

    types: dict[str, type] = {}
    # (by module name: ``passivewalk.continuation`` is also a function's name)
    for name in (
        "analysis",
        "chaos",
        "continuation",
        "control",
        "gait",
        "results",
        "scaling",
        "stability",
    ):
        mod = importlib.import_module(f"passivewalk.{name}")
        for name in dir(mod):
            t = getattr(mod, name)
            if isinstance(t, type) and issubclass(t, results.Result) and t is not results.Result:
                types[t.__name__] = t
    return types


def _tuplify(x: Any) -> Any:
    return tuple(_tuplify(i) for i in x) if isinstance(x, list) else x


_DTYPE_KINDS = "biufc"


def _decode(obj: Any, arrays: Any, types: dict[str, type], where: str = "data") -> Any:
    if isinstance(obj, list):
        # inside lists (tuples of numbers) null stands for NaN
        return [
            math.nan if x is None else _decode(x, arrays, types, f"{where}.{i}")
            for i, x in enumerate(obj)
        ]
    if not isinstance(obj, dict):
        return obj
    if "__model__" in obj:
        try:
            return model_from_dict(obj["__model__"])
        except ValueError as exc:
            raise _Malformed(where, str(exc)) from None
    if "__type__" in obj:
        cls = types.get(obj["__type__"]) if isinstance(obj["__type__"], str) else None
        if cls is None:
            raise _Malformed(where, f"unknown result type {obj['__type__']!r}")
        kw = {}
        for f in dataclasses.fields(cls):
            if f.name not in obj:
                required = (
                    f.default is dataclasses.MISSING and f.default_factory is dataclasses.MISSING
                )
                if required and f.init:
                    raise _Malformed(f.name, f"missing (a {cls.__name__} needs it)")
                continue
            val = _decode(obj[f.name], arrays, types, f.name)
            ann = str(f.type)
            if ann.startswith("tuple") and isinstance(val, list):
                val = _tuplify(val)
            elif ann.startswith("float") and (val is None or isinstance(val, str)):
                try:
                    val = _unfloat(val)  # NaN was saved as null, infinities as strings
                except ValueError:
                    raise _Malformed(f.name, f"must be a number, got {val!r}") from None
            _check_field(f, val)
            kw[f.name] = val
        try:
            return cls(**kw)
        except (TypeError, ValueError) as exc:
            raise _Malformed(where, f"cannot rebuild a {cls.__name__} ({exc})") from None
    if "dtype" in obj and "shape" in obj:
        return _decode_array(obj, arrays, where)
    if set(obj) == {"real", "imag"}:
        try:
            return complex(_unfloat(obj["real"]), _unfloat(obj["imag"]))
        except (TypeError, ValueError):
            raise _Malformed(where, f"must be a complex number, got {obj!r}") from None
    return {k: _decode(val, arrays, types, f"{where}.{k}") for k, val in obj.items()}


def _check_field(f: dataclasses.Field, val: Any) -> None:  # type: ignore[type-arg]
    """A decoded value of the plain type its field's annotation names."""
    ann = str(f.type).replace(" ", "")
    plain = {"float": (int, float), "int": (int,), "bool": (bool,), "str": (str,)}
    if ann in plain:
        ok = isinstance(val, plain[ann]) and (ann == "bool" or not isinstance(val, bool))
        if not ok:
            raise _Malformed(f.name, f"must be a {ann}, got {val!r}")
    elif ann.startswith(("np.ndarray", "FloatArray", "NDArray")) and not isinstance(
        val, np.ndarray
    ):
        raise _Malformed(f.name, f"must be an array, got {type(val).__name__}")


def _decode_array(obj: dict[str, Any], arrays: Any, where: str) -> np.ndarray:
    """An array from its description, its dtype and shape checked."""
    try:
        dtype = np.dtype(obj["dtype"])
    except (TypeError, ValueError):
        raise _Malformed(where, f"unknown dtype {obj['dtype']!r}") from None
    if dtype.kind not in _DTYPE_KINDS:
        raise _Malformed(where, f"dtype must be a number type, got {dtype}")
    shape = obj["shape"]
    if not (
        isinstance(shape, list)
        and all(type(n) is int and 0 <= n for n in shape)
        and len(shape) <= 8
    ):
        raise _Malformed(where, f"shape must be a list of sizes, got {shape!r}")
    shape_t = tuple(shape)
    if "npz" in obj:
        if arrays is None:
            raise _Malformed(where, f"the array {obj['npz']!r} is missing (not an NPZ file)")
        k = obj["npz"]
        parts = [k + ".real", k + ".imag"] if dtype.kind == "c" else [k]
        for part in parts:
            if not isinstance(part, str) or part not in arrays:
                raise _Malformed(where, f"the array entry {part!r} is missing")
            a = arrays[part]
            if a.dtype.kind not in _DTYPE_KINDS or a.shape != shape_t:
                raise _Malformed(
                    where, f"entry {part!r} is {a.dtype} {a.shape}, described as {dtype} {shape_t}"
                )
        if dtype.kind == "c":
            return (arrays[k + ".real"] + 1j * arrays[k + ".imag"]).astype(dtype)
        return np.asarray(arrays[k], dtype=dtype)
    try:
        if dtype.kind == "c":
            re = np.array(_nan(obj["real"]), dtype=float)
            im = np.array(_nan(obj["imag"]), dtype=float)
            return (re + 1j * im).astype(dtype).reshape(shape_t)
        if dtype.kind == "f":
            return np.array(_nan(obj["data"]), dtype=dtype).reshape(shape_t)
        return np.array(obj["data"], dtype=dtype).reshape(shape_t)
    except (KeyError, TypeError, ValueError, OverflowError) as exc:
        raise _Malformed(
            where, f"does not hold a {dtype} array of shape {shape_t} ({exc})"
        ) from None


def _nan(x: Any) -> Any:
    if isinstance(x, list):
        return [_nan(i) for i in x]
    return _unfloat(x)


def _find_model(obj: Any) -> Model | None:
    m = getattr(obj, "model", None)
    if isinstance(m, Model):
        return m
    g = getattr(obj, "gait", None)
    if g is not None and isinstance(getattr(g, "model", None), Model):
        return g.model
    gaits = getattr(obj, "gaits", None)
    if gaits:
        return _find_model(gaits[0])
    return None


def _tolerances(obj: Any) -> dict[str, Any]:
    tol = getattr(obj, "tolerances", None)
    if isinstance(tol, dict) and tol:
        return dict(tol)
    opts = getattr(obj, "options", None)
    if isinstance(opts, dict):
        return {k: opts[k] for k in ("rtol", "atol", "tol") if k in opts}
    out = {k: getattr(obj, k) for k in ("rtol", "atol") if isinstance(getattr(obj, k, None), float)}
    return out


def header(model: Model | None) -> dict[str, Any]:
    """What every self-describing document starts with: the format, its
    version, the package's version and the model (kind, parameters, units,
    state names)."""
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "passivewalk_version": __version__,
        "model": _describe_model(model) if model is not None else None,
    }


def gait_units(model: Model | None) -> dict[str, str]:
    """The units of a Gait's fields (as ``save`` writes them)."""
    return _units_for("Gait", model)


def describe(obj: Any, arrays: dict[str, np.ndarray] | None = None) -> dict[str, Any]:
    """The self-describing document of a result (what ``save`` writes)."""
    kind = type(obj).__name__
    model = _find_model(obj)
    doc: dict[str, Any] = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "passivewalk_version": __version__,
        "type": kind,
        "doc": (type(obj).__doc__ or "").strip().split("\n\n")[0],
        "model": _describe_model(model) if model is not None else None,
        "tolerances": _encode(_tolerances(obj), None, "tolerances"),
        "units": _units_for(kind, model),
        "codes": CODES.get(kind, {}),
        "fields": [f.name for f in dataclasses.fields(obj)],
        "data": _encode(obj, arrays, ""),
    }
    return doc


def save(obj: Any, path: Any) -> Path:
    """Write result ``obj`` to ``path`` (``.json`` or ``.npz``); returns the path."""
    p = Path(path)
    suffix = p.suffix.lower()
    if suffix not in (".json", ".npz"):
        raise ValueError(f"path: must end in .json or .npz, got {str(path)!r}")
    if suffix == ".json":
        doc = describe(obj)
        text = json.dumps(doc, indent=1, allow_nan=False) + "\n"
        _write_atomically(p, lambda fh: fh.write(text.encode("utf-8")))
        return p
    arrays: dict[str, np.ndarray] = {}
    doc = describe(obj, arrays)
    meta = json.dumps(doc, allow_nan=False)
    _write_atomically(
        p,
        lambda fh: np.savez_compressed(fh, __meta__=np.array(meta), **arrays),  # type: ignore[arg-type]
    )
    return p


def _write_atomically(p: Path, write: Callable[[IO[bytes]], Any]) -> None:
    """Write ``p`` through ``write`` into a temporary file beside it, then
    rename it over ``p`` (os.replace): an interrupted or failed save leaves
    the old file as it was."""
    directory = p.parent if str(p.parent) else Path(".")
    try:
        fd, tmp = tempfile.mkstemp(prefix=f".{p.name}.", suffix=".part", dir=directory)
    except OSError as exc:
        raise ValueError(f"path: cannot write {str(p)!r} ({exc.strerror})") from None
    try:
        with os.fdopen(fd, "wb") as fh:
            write(fh)
            fh.flush()
            os.fsync(fh.fileno())
        if p.exists():
            # keep the old file's permissions (mkstemp makes it 0600)
            os.chmod(tmp, p.stat().st_mode & 0o7777)
        else:
            umask = os.umask(0)
            os.umask(umask)
            os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, p)
    except BaseException as exc:
        with contextlib.suppress(OSError):
            os.unlink(tmp)
        if isinstance(exc, OSError):
            raise ValueError(f"path: cannot write {str(p)!r} ({exc.strerror})") from None
        raise


class _Malformed(Exception):
    """A malformed field while decoding (becomes the ValueError naming the file)."""

    def __init__(self, field: str, why: str) -> None:
        super().__init__(f"{field}: {why}")


def _read(p: Path, path: Any) -> tuple[dict[str, Any], dict[str, np.ndarray] | None]:
    """The description and (NPZ) the arrays of a saved result; ValueError
    naming the file for anything that is not one. Never unpickles."""
    where = f"path: {str(path)!r}"
    if not p.is_file():
        raise ValueError(f"path: no such file {str(path)!r}")
    try:
        if p.suffix.lower() == ".npz":
            with np.load(p, allow_pickle=False) as f:
                if "__meta__" not in f.files:
                    raise ValueError("the entry __meta__ is missing")
                doc = json.loads(str(f["__meta__"]))
                arrays = {k: f[k] for k in f.files if k != "__meta__"}
        else:
            doc = json.loads(p.read_text(encoding="utf-8"))
            arrays = None
    except (
        OSError,
        ValueError,
        KeyError,
        TypeError,
        EOFError,
        RecursionError,
        zipfile.BadZipFile,
        zlib.error,
    ) as exc:
        msg = exc.strerror if isinstance(exc, OSError) and exc.strerror else exc
        raise ValueError(f"{where} is not a saved passivewalk result ({msg})") from None
    if not isinstance(doc, dict) or doc.get("format") != FORMAT:
        raise ValueError(f"{where} is not a saved passivewalk result")
    version = doc.get("format_version")
    if type(version) is not int:
        raise ValueError(f"{where}: format_version: must be an integer, got {version!r}")
    if version != FORMAT_VERSION:
        newer = " (written by a newer passivewalk)" if version > FORMAT_VERSION else ""
        raise ValueError(
            f"{where}: format_version: this passivewalk reads version {FORMAT_VERSION}, "
            f"the file is version {version}{newer}"
        )
    for key in ("type", "data"):
        if key not in doc:
            raise ValueError(f"{where}: {key}: missing")
    return doc, arrays


def read_description(path: Any) -> dict[str, Any]:
    """The JSON description in a saved result (for NPZ, without the arrays)."""
    doc, _ = _read(Path(path), path)
    return doc


def load(path: Any) -> Any:
    """Read a result written by ``.save(path)``: the same type, with its
    model rebuilt from the saved parameters.

    Anything malformed (not a result, another format version, a missing or
    mistyped field, an array of the wrong shape or dtype) raises ValueError
    naming the file and the field. Nothing is unpickled or evaluated.
    """
    p = Path(path)
    doc, arrays = _read(p, path)
    types = _result_types()
    try:
        obj = _decode(doc["data"], arrays, types, "data")
        if type(obj).__name__ != doc["type"]:
            raise _Malformed("type", f"says {doc['type']!r}, the data is a {type(obj).__name__}")
        _check_shapes(obj)
    except _Malformed as exc:
        raise ValueError(f"path: {str(path)!r}: {exc}") from None
    except RecursionError:
        raise ValueError(f"path: {str(path)!r}: data: nested too deeply") from None
    except (ValueError, TypeError, KeyError, IndexError, AttributeError, OverflowError) as exc:
        raise ValueError(f"path: {str(path)!r}: malformed ({exc})") from None
    return obj


#: fields whose last axis is a section state, an independent section
#: coordinate vector, an internal state
_SECTION_FIELDS = {
    "state",
    "states",
    "cycle_states",
    "section_states",
    "before_impact",
    "points",
}


def _check_shapes(obj: Any) -> None:
    """Every state-valued array of ``obj`` has the size its model says."""
    model = _find_model(obj)
    if model is None or not dataclasses.is_dataclass(obj):
        return
    kind = type(obj).__name__
    units = FIELD_UNITS.get(kind, {})
    for f in dataclasses.fields(obj):
        val = getattr(obj, f.name)
        if not isinstance(val, np.ndarray) or f.name not in units:
            continue
        if units[f.name] == _STATE:
            n = model.dim
        elif units[f.name] == _POINTS:
            n = model.section_dim
        elif kind == "Trajectory" and f.name == "states":
            n = model.internal_dim
        else:
            continue
        if val.ndim == 0 or (val.size and val.shape[-1] != n):
            raise _Malformed(
                f.name, f"must have {n} entries per state for this model, got shape {val.shape}"
            )


# ----- tables and summaries ------------------------------------------------------


def _pandas() -> Any:
    try:
        import pandas as pd
    except ImportError:
        raise ImportError(
            "to_dataframe needs pandas: pip install pandas (or passivewalk[pandas])"
        ) from None
    return pd


def _cols(prefix: str, names: tuple[str, ...], a: np.ndarray) -> dict[str, Any]:
    names = (
        names if len(names) == a.shape[-1] else tuple(f"{prefix}{i}" for i in range(a.shape[-1]))
    )
    return {n: a[..., i] for i, n in enumerate(names)}


def _eig_cols(ev: np.ndarray) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for i in range(ev.shape[1]):
        out[f"eig{i}_real"] = ev[:, i].real
        out[f"eig{i}_imag"] = ev[:, i].imag
    return out


def to_dataframe(obj: Any) -> Any:
    """A pandas DataFrame of a result, one row per point (per branch point,
    parameter value and kept stride, grid cell, sample, ...)."""
    pd = _pandas()
    kind = type(obj).__name__
    model = _find_model(obj)
    names = model.state_names if model is not None else ()
    if kind == "Gait":
        row: dict[str, Any] = {n: [x] for n, x in zip(names, obj.state, strict=False)}
        row.update({"period": [obj.period], "strides": [obj.strides], "stable": [obj.stable]})
        row.update(_eig_cols(obj.section_eigenvalues[None, :]))
        for k in ("step_length", "speed", "collision_loss", "cost_of_transport"):
            row[k] = [getattr(obj, k)]
        return pd.DataFrame(row)
    if kind == "Branch":
        d = {obj.param: obj.values, **_cols("x", names, obj.states), "period": obj.periods}
        d.update({"stable": obj.stable, "max_abs_eigenvalue": obj.max_abs_eigenvalue})
        d.update(_eig_cols(obj.eigenvalues))
        return pd.DataFrame(d)
    if kind == "Diagram":
        nv, nk, _ = obj.points.shape
        d = {obj.param: np.repeat(obj.values, nk), "stride": np.tile(np.arange(nk), nv)}
        d.update(_cols("x", names, obj.points.reshape(nv * nk, -1)))
        return pd.DataFrame(d)
    if kind == "Basin":
        xx, yy = np.meshgrid(obj.x, obj.y)
        labels = np.array(["undecided", "converged", "fell"])
        return pd.DataFrame(
            {
                obj.axes[0]: xx.ravel(),
                obj.axes[1]: yy.ravel(),
                "code": obj.codes.ravel(),
                "outcome": labels[obj.codes.ravel()],
                "strides": obj.strides.ravel(),
            }
        )
    if kind == "PoincareSection":
        sec = model.section_names if model is not None else ()
        d = {"stride": np.arange(obj.points.shape[0]), **_cols("z", sec, obj.points)}
        return pd.DataFrame(d)
    if kind == "Trajectory":
        cols = model.internal_names if model is not None else ()
        return pd.DataFrame({"time": obj.times, "mode": obj.modes, **_cols("x", cols, obj.states)})
    if kind == "Strides":
        d = {**_cols("x", names, obj.states), "period": obj.periods, "code": obj.codes}
        d["status"] = obj.status
        return pd.DataFrame(d)
    if kind == "GaitScaling":
        return pd.DataFrame(
            {
                "slope": obj.slopes,
                "step_length": obj.step_length,
                "speed": obj.speed,
                "stance_angle": obj.stance_angle,
                "power": obj.power,
                "cost_of_transport": obj.cost_of_transport,
            }
        )
    if kind == "BoxCounting":
        return pd.DataFrame({"size": obj.sizes, "count": obj.counts})
    raise ValueError(f"to_dataframe: not available for a {kind}")


def html_summary(obj: Any) -> str:
    """A small HTML table for Jupyter: the repr's summary, the model, units."""
    model = _find_model(obj)
    rows = [("result", repr(obj))]
    if model is not None:
        rows.append(("model", repr(model)))
        rows.append(("units", model_units(model)["system"]))
    tol = _tolerances(obj)
    if tol:
        rows.append(("tolerances", ", ".join(f"{k}={val:g}" for k, val in tol.items())))
    body = "".join(
        f"<tr><th style='text-align:left'>{html.escape(k)}</th><td style='text-align:left'>"
        f"{html.escape(val)}</td></tr>"
        for k, val in rows
    )
    return f"<table>{body}</table>"
