"""The model registry: every model kind by name, and a model to and from a
plain ``{"kind", "params"}`` description (what files and model files hold)."""

from __future__ import annotations

import dataclasses
from typing import Any

import numpy as np

from .described import DescribedWalker
from .models import Model, RimlessWheel, Simplest
from .planar import Segment, Walker2D
from .walker3d import Leg3D, Walker3D

MODEL_KINDS: dict[str, type[Model]] = {
    "Simplest": Simplest,
    "RimlessWheel": RimlessWheel,
    "Walker2D": Walker2D,
    "Walker3D": Walker3D,
    "DescribedWalker": DescribedWalker,
}


def model_to_dict(model: Model) -> dict[str, Any]:
    """A model as a plain ``{"kind", "params"}`` description.

    Parameters
    ----------
    model : Model
        A walker of one of the ``MODEL_KINDS``.

    Returns
    -------
    dict
        ``{"kind", "params"}`` (plus ``reference_gait`` and ``source`` for a
        preset) from which :func:`model_from_dict` rebuilds the model.

    Raises
    ------
    ValueError
        ``model``: not one of the known kinds.
    """
    kind = type(model).__name__
    if kind not in MODEL_KINDS:
        raise ValueError(f"model: cannot describe a {kind} (known: {sorted(MODEL_KINDS)})")
    if isinstance(model, DescribedWalker):
        out: dict[str, Any] = {"kind": kind, "description": model.description}
        if model.reference_gait is not None:
            out["reference_gait"] = [float(x) for x in model.reference_gait]
        if model.source:
            out["source"] = model.source
        return out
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
    """The model a description holds.

    Parameters
    ----------
    d : dict
        From :func:`model_to_dict` or a model file: ``kind``, ``params`` and
        optionally ``reference_gait`` and ``source``.

    Returns
    -------
    Model
        The walker.

    Raises
    ------
    ValueError
        ``model``: no kind, an unknown kind, missing or bad parameters; or
        naming the parameter (``leg``, ``thigh``, ``source``, ...).
    """
    if not isinstance(d, dict) or "kind" not in d:
        raise ValueError("model: a model description needs a 'kind'")
    kind = d["kind"]
    cls = MODEL_KINDS.get(kind) if isinstance(kind, str) else None
    if cls is None:
        raise ValueError(f"model: unknown kind {kind!r}; known: {sorted(MODEL_KINDS)}")
    if cls is DescribedWalker:
        if not isinstance(d.get("description"), dict):
            raise ValueError("model: a DescribedWalker needs its description (a table)")
        source = d.get("source", "")
        if not isinstance(source, str):
            raise ValueError(f"model: source: must be a string, got {source!r}")
        return DescribedWalker(d["description"], d.get("reference_gait"), source)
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
    if cls in (Walker2D, Walker3D):
        source = d.get("source", "")
        if not isinstance(source, str):
            raise ValueError(f"source: must be a string, got {source!r}")
        try:
            return cls.from_params(params, d.get("reference_gait"), source)  # type: ignore[attr-defined]
        except TypeError as exc:
            raise ValueError(f"model: bad parameters for {kind}: {exc}") from None
    try:
        return cls(**params)
    except TypeError as exc:
        raise ValueError(f"model: bad parameters for {kind}: {exc}") from None
