"""The presets' files: every preset's numbers in one place.

Each preset (``Walker2D.compass_goswami()``, ``Walker2D.mcgeer_kneed()``,
``Walker3D.mcgeer()``, ...) is a model file in ``passivewalk/presets/``,
the format ``model.to_toml()`` writes and ``pw.load_model`` reads: its
parameters with their units, its source and its reference gait. The Python
presets and the Rust crate (``presets`` module, which embeds the same files)
both read these files, so a preset's numbers are written once. A preset's
arguments (its slope, a foot-centre reading, ...) change the file's
parameters after it is read.
"""

from __future__ import annotations

import copy
import sys
from functools import cache
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - Python 3.10
    import tomli as tomllib

#: the folder of the preset files (shipped in the package)
PRESET_DIR = Path(__file__).parent / "presets"

#: every preset file by name, and the call that builds it
PRESETS: dict[str, str] = {
    "compass_goswami": "Walker2D.compass_goswami()",
    "point_foot": "Walker2D.point_foot()",
    "mcgeer_kneed": "Walker2D.mcgeer_kneed()",
    "mcgeer_straight": "Walker2D.mcgeer_straight()",
    "hsu_chen_kneed": "Walker2D.hsu_chen_kneed()",
    "garcia_physical": "Walker2D.garcia_physical()",
    "garcia_tuned": "Walker2D.garcia_tuned()",
    "mcgeer_3d": "Walker3D.mcgeer()",
}


def preset_path(name: str) -> Path:
    """The file of a preset.

    Parameters
    ----------
    name : str
        One of ``PRESETS`` (``"compass_goswami"``, ``"mcgeer_3d"``, ...).

    Returns
    -------
    pathlib.Path
        Its model file, which ``pw.load_model`` reads.

    Raises
    ------
    ValueError
        ``name``: not a preset.
    """
    if name not in PRESETS:
        raise ValueError(f"name: no preset {name!r}; presets: {sorted(PRESETS)}")
    return PRESET_DIR / f"{name}.toml"


@cache
def _document(name: str) -> dict[str, Any]:
    with preset_path(name).open("rb") as f:
        return tomllib.load(f)


def read_preset(name: str) -> dict[str, Any]:
    """A preset's file as a table (read once, a fresh copy each call).

    Parameters
    ----------
    name : str
        One of ``PRESETS``.

    Returns
    -------
    dict
        ``kind``, ``units``, ``source``, ``params`` and (when the preset has
        one) ``gait = {"guess": [...]}``.

    Raises
    ------
    ValueError
        ``name``: not a preset.
    """
    return copy.deepcopy(_document(name))
