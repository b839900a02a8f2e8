"""Results as tables: pandas DataFrames and HTML summaries (for notebooks)."""

from __future__ import annotations

import functools
import html
from typing import Any

import numpy as np

from . import _hooks
from .models import Model
from .names import renamed, warn_renamed
from .units import model_units


def _pandas() -> Any:
    try:
        import pandas as pd
    except ImportError:
        raise ImportError(
            "to_dataframe needs pandas: pip install pandas (or passivewalk[pandas])"
        ) from None
    return pd


@functools.cache
def _state_frame() -> type:
    """The DataFrame of the tables: columns named after state entries also
    answer to the previous release's names, for one release (with a
    DeprecationWarning naming the new one)."""
    pd = _pandas()

    class StateFrame(pd.DataFrame):  # type: ignore[misc, name-defined]
        """A pandas DataFrame whose state columns (``theta_rate``) answer to
        their previous names (``theta_dot``) with a DeprecationWarning."""

        _metadata = ["_renamed"]

        @property
        def _constructor(self) -> type:
            return StateFrame

        def _current(self, key: Any, level: int = 3) -> Any:
            ren = self.__dict__.get("_renamed") or {}
            if isinstance(key, str):
                new = ren.get(key)
                if new is not None and key not in self.columns and new in self.columns:
                    warn_renamed(key, new, "column", level)
                    return new
                return key
            if isinstance(key, list):
                return [self._current(k, level + 2) for k in key]
            return key

        def __reduce__(self) -> Any:
            # pickled as a plain frame and the names (the class is made on demand)
            return (_rebuild_state_frame, (pd.DataFrame(self), self.__dict__.get("_renamed")))

        def __getitem__(self, key: Any) -> Any:
            return super().__getitem__(self._current(key))

        def __getattr__(self, name: str) -> Any:
            if not name.startswith("_"):
                new = (self.__dict__.get("_renamed") or {}).get(name)
                if new is not None and new in self.columns:
                    warn_renamed(name, new, "column", 2)
                    return self[new]
            return super().__getattr__(name)

    return StateFrame


def _rebuild_state_frame(df: Any, ren: dict[str, str] | None) -> Any:
    out = _state_frame()(df)
    out._renamed = dict(ren or {})
    return out


def state_frame(df: Any, model: Any) -> Any:
    """``df`` as a table whose state columns also answer to the previous
    release's names of ``model``'s state entries (see ``passivewalk.names``)."""
    ren = renamed(model) if model is not None else {}
    return _rebuild_state_frame(df, ren) if ren else df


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
    """A pandas DataFrame of a result (needs pandas).

    Parameters
    ----------
    obj : Result
        A result.

    Returns
    -------
    pandas.DataFrame
        One row per point (per branch point, parameter value and kept stride,
        grid cell, sample, ...). Columns named after state entries
        (``theta_rate``) also answer, for one release, to the previous
        release's names (``theta_dot``) with a DeprecationWarning.

    Raises
    ------
    ValueError
        ``to_dataframe``: not available for this kind of result.
    """
    return state_frame(_to_dataframe(obj), _find_model(obj))


def _to_dataframe(obj: Any) -> Any:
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
    """A small HTML table for Jupyter.

    Parameters
    ----------
    obj : Result
        A result.

    Returns
    -------
    str
        The repr's summary, the model, the units, as an HTML table.
    """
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


_hooks.provide("to_dataframe", to_dataframe)
_hooks.provide("html_summary", html_summary)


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
