"""Hooks: what a low layer offers but a higher layer does.

Imports run one way only, from a layer to the layers below it. Some
methods of the low layers are done by a higher one: ``Result.save``,
``Result.to_dataframe`` and ``Result._repr_html_`` by the files and tables
modules (which know every result type); ``Model.to_toml`` by the model files
(which know every model kind). The low layer calls ``call(NAME, ...)``; the higher
module ``provide``s NAME when it is imported, and ``passivewalk/__init__``
imports them all, so a hook is always there once the package is imported.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

_PROVIDED: dict[str, Callable[..., Any]] = {}


def provide(name: str, fn: Callable[..., Any]) -> None:
    """Register ``fn`` as what ``call(name, ...)`` runs."""
    _PROVIDED[name] = fn


def call(name: str, *args: Any, **kwargs: Any) -> Any:
    """Run the function provided for ``name``."""
    try:
        fn = _PROVIDED[name]
    except KeyError:
        raise RuntimeError(f"passivewalk: {name} is not provided (import passivewalk)") from None
    return fn(*args, **kwargs)
