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

# every module that defines result types, so that ``load`` knows them all
from . import _hooks, analysis, chaos, control, gait, optimize, scaling, search, study  # noqa: F401
from ._core import __version__
from .continuation import Branch  # noqa: F401
from .models import Model
from .names import renamed, warn_renamed
from .registry import model_from_dict, model_to_dict
from .results import Result
from .tables import _find_model, _tolerances
from .units import _POINTS, _STATE, FIELD_UNITS, _units_for, model_units

FORMAT = "passivewalk-result"
FORMAT_VERSION = 1


#: meanings of the integer codes of coded arrays, per result type and field
CODES: dict[str, dict[str, dict[str, str]]] = {
    "Basin": {"codes": {"0": "undecided", "1": "converged", "2": "fell"}},
    "Strides": {"codes": {"0": "ok", "1": "fell", "2": "numerical failure"}},
}


# ----- models ----------------------------------------------------------------


def _describe_model(model: Model) -> dict[str, Any]:
    d = model_to_dict(model)
    d["units"] = model_units(model)
    d["state_names"] = list(model.state_names)
    d["section_names"] = list(model.section_names)
    return d


# ----- field units -----------------------------------------------------------


# ----- encoding ----------------------------------------------------------------


def _float(x: float) -> Any:
    if math.isnan(x):
        return None
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return x


def json_safe(obj: Any) -> Any:
    """Plain data that standard JSON can hold.

    Parameters
    ----------
    obj : Any
        Nested dicts, lists, tuples and numbers.

    Returns
    -------
    Any
        The same with NaN as None and infinities as "inf"/"-inf", so that
        ``json.dumps(..., allow_nan=False)`` writes standard JSON.
    """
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
    """Every result type of the package by name (the modules that define them
    are imported above)."""
    types: dict[str, type] = {}
    todo: list[type] = [Result]
    while todo:
        t: type
        for t in todo.pop().__subclasses__():
            todo.append(t)
            if t.__module__.startswith("passivewalk."):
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


def header(model: Model | None) -> dict[str, Any]:
    """What every self-describing document starts with.

    Parameters
    ----------
    model : Model or None
        The walker the result belongs to.

    Returns
    -------
    dict
        The format, its version, the package's version and the model (kind,
        parameters, units, state names).
    """
    return {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "passivewalk_version": __version__,
        "model": _describe_model(model) if model is not None else None,
    }


def describe(obj: Any, arrays: dict[str, np.ndarray] | None = None) -> dict[str, Any]:
    """The self-describing document of a result (what :func:`save` writes).

    Parameters
    ----------
    obj : Result
        A result (Gait, Branch, Diagram, ...).
    arrays : dict, optional
        Where to put the arrays (for NPZ); ``None``: inline them as lists.

    Returns
    -------
    dict
        The header, the result's type, its fields and their units.
    """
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
    """Write a result to a file (see [results and files](results.md)).

    Parameters
    ----------
    obj : Result
        A result (Gait, Branch, Diagram, Basin, ...).
    path : str or path
        ``.json`` (standard JSON, NaN as null, complex numbers as labelled real
        and imaginary parts) or ``.npz`` (arrays as NumPy arrays, the
        description as JSON). Written atomically.

    Returns
    -------
    pathlib.Path
        The path written.

    Raises
    ------
    ValueError
        ``path``: not ending in ``.json`` or ``.npz``.
    """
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
    """The JSON description in a saved result.

    Parameters
    ----------
    path : str or path
        A file written by :func:`save`.

    Returns
    -------
    dict
        The description (for NPZ, without the arrays).

    Raises
    ------
    ValueError
        ``path``: unreadable or malformed.
    """
    doc, _ = _read(Path(path), path)
    return doc


def load(path: Any) -> Any:
    """Read a result written by ``.save(path)``.

    Nothing is unpickled or evaluated.

    Parameters
    ----------
    path : str or path
        A ``.json`` or ``.npz`` file written by ``save``.

    Returns
    -------
    Result
        The same type as was saved, with its model rebuilt from the saved
        parameters.

    Raises
    ------
    ValueError
        Anything malformed (not a result, another format version, a missing or
        mistyped field, an array of the wrong shape or dtype), naming the file
        and the field.
    """
    p = Path(path)
    doc, arrays = _read(p, path)
    types = _result_types()
    try:
        obj = _decode(doc["data"], arrays, types, "data")
        if type(obj).__name__ != doc["type"]:
            raise _Malformed("type", f"says {doc['type']!r}, the data is a {type(obj).__name__}")
        _check_shapes(obj)
        _current_names(obj, path)
    except _Malformed as exc:
        raise ValueError(f"path: {str(path)!r}: {exc}") from None
    except RecursionError:
        raise ValueError(f"path: {str(path)!r}: data: nested too deeply") from None
    except (ValueError, TypeError, KeyError, IndexError, AttributeError, OverflowError) as exc:
        raise ValueError(f"path: {str(path)!r}: malformed ({exc})") from None
    return obj


#: fields that hold names of state entries
_NAME_FIELDS = ("axes",)


def _current_names(obj: Any, path: Any) -> None:
    """A file of the previous release names some state entries by their old
    names (``theta_dot``): they are read as the new ones (``theta_rate``),
    with a DeprecationWarning, for one release."""
    model = _find_model(obj)
    if model is None or not dataclasses.is_dataclass(obj):
        return
    ren = renamed(model)
    for name in _NAME_FIELDS:
        val = getattr(obj, name, None)
        if not ren or not isinstance(val, tuple):
            continue
        new = tuple(ren.get(x, x) if isinstance(x, str) else x for x in val)
        for old, cur in zip(val, new, strict=True):
            if old != cur:
                warn_renamed(old, cur, f"path: {str(path)!r}: {name}", 3)
        if new != val:
            object.__setattr__(obj, name, new)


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


_hooks.provide("save", save)
