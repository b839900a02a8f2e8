"""State-entry names: one convention, and the names of the previous release.

Every model names the entries of its states (``state_names``,
``section_names``, ``internal_names``, the columns of its tables, the labels
of its plots) by one rule: an angle by its own name, its rate by the angle's
name and ``_rate`` (``theta``, ``theta_rate``; ``q_stance``,
``q_stance_rate``; ``pitch_swing``, ``pitch_swing_rate``), so that the rate
of any angle is found by appending ``_rate`` and every rate ends in it.

The previous release named some rates otherwise (``theta_dot``,
``rate_stance``, ``pitch_rate_stance``, ...). For one release, wherever a
user gives a state entry by name (plot functions, ``state_quantity``,
``basin`` axes, a table's column, a saved file), the old name is accepted
with a ``DeprecationWarning`` naming the new one.
"""

from __future__ import annotations

import warnings
from typing import Any

#: the previous release's state-entry names, per kind of model: old -> new
RENAMED: dict[str, dict[str, str]] = {
    "Simplest": {"theta_dot": "theta_rate", "phi_dot": "phi_rate"},
    "RimlessWheel": {"theta_dot": "theta_rate"},
    "Walker2D": {
        "rate_stance": "q_stance_rate",
        "rate_swing": "q_swing_rate",
        "rate_swing_shank": "q_swing_shank_rate",
    },
    "Walker3D": {
        "pitch_rate_stance": "pitch_stance_rate",
        "pitch_rate_swing": "pitch_swing_rate",
    },
}


def renamed(model: Any) -> dict[str, str]:
    """The previous release's state-entry names of a kind of model.

    Parameters
    ----------
    model : Model, type or str
        A model, its class or its kind's name (``"Simplest"``).

    Returns
    -------
    dict of str to str
        Old name -> new name (``{}`` for a kind that kept its names).
    """
    if isinstance(model, str):
        return RENAMED.get(model, {})
    cls = model if isinstance(model, type) else type(model)
    for c in cls.__mro__:
        if c.__name__ in RENAMED:
            return RENAMED[c.__name__]
    return {}


def current_name(model: Any, name: Any, what: str = "name", stacklevel: int = 3) -> Any:
    """The current name of a state entry given by name.

    Parameters
    ----------
    model : Model, type or str
        The model the name is of.
    name : str or Any
        A state entry's name, new or old; anything else (an index) is
        returned as it is.
    what : str, optional
        The argument ``name`` came as, for the warning.
    stacklevel : int, optional
        Where the warning points, as ``warnings.warn``'s would if this
        function called it: 2 is the function that called this one, 3 its
        caller.

    Returns
    -------
    str or Any
        ``name``, or the new name of an entry the previous release named
        ``name`` (then with a ``DeprecationWarning`` naming both).
    """
    if not isinstance(name, str):
        return name
    new = renamed(model).get(name)
    if new is None:
        return name
    warn_renamed(name, new, what, stacklevel)
    return new


def warn_renamed(old: str, new: str, what: str, stacklevel: int = 2) -> None:
    """Warn that ``old`` is the previous name of the state entry ``new``.

    Parameters
    ----------
    old, new : str
        The previous and the current name.
    what : str
        Where the old name was given (an argument, a column, a file's field).
    stacklevel : int, optional
        As ``warnings.warn``'s, counted from the function that calls this one.
    """
    warnings.warn(
        f"{what}: {old!r} is the previous name of the state entry {new!r}; "
        f"use {new!r} (rates are named <angle>_rate; the old name goes in the next release)",
        DeprecationWarning,
        stacklevel=stacklevel + 1,
    )
