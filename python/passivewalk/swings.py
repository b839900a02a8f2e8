"""Multiple-swing gaits of the simplest walker: the swing leg swings back and
forth more than once before heelstrike (Garcia thesis figs. 3.8, 3.9). They
need a stance phase long enough for extra swing periods (about 2 pi each)
while the stance leg is past vertical, so they exist at small slopes."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from . import _core
from ._validate import FloatArray

if TYPE_CHECKING:
    from .models import Model


def multi_swing_guess(model: Model, gait: str = "short", grid: int = 120) -> FloatArray:
    """A start for the Newton search of a ``model.params["swings"]``-swing gait:
    the section state, on a grid around the small-slope scale gamma^(1/3),
    whose stride lands closest to itself. (``gait`` is accepted for the
    signature of ``Model.guess``; the search returns the best candidate.)"""
    s = float(model.params["slope"])
    if s <= 0:
        raise ValueError(f"slope: the search needs slope > 0, got {s}")
    scale = s ** (1 / 3)
    th, w = np.meshgrid(np.linspace(0.3, 3.0, grid) * scale, np.linspace(-3.0, -0.05, grid) * scale)
    z = np.c_[th.ravel(), w.ravel()]
    x = np.array([model.lift(zz) for zz in z])
    r = model.strides(x)
    ok = r.codes == _core.STRIDE_OK
    if not np.any(ok):
        raise ValueError(
            f"swings: no {model.params['swings']}-swing step found at slope {s}; try a smaller slope"
        )
    res = np.full(z.shape[0], np.inf)
    res[ok] = np.max(np.abs(r.states[ok][:, :2] - z[ok]), axis=1)
    return model.lift(z[int(np.argmin(res))])
