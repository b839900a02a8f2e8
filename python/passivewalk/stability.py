"""Stability of gait families over a walker's parameters (Garcia thesis
chapter 5, sections 5.4.1-5.4.3): one name for three modules,
``passivewalk.study`` (one-parameter eigenvalue studies),
``passivewalk.optimize`` (a gradient search on the largest eigenvalue modulus
that keeps the gait's Newton problem well conditioned) and
``passivewalk.search`` (a sampled global search for stable gaits that runs in
chunks on any executor). Their gaits are found by the one damped Newton,
``passivewalk.fixedpoint.newton``.

Every quantity here is computed in the section's independent coordinates
(``model.section_names``): for the 3-D walker the 7 coordinates without
``pitch_swing``. On our one-step map the walker is mirrored left-right at
every heelstrike, so a symmetric gait is a fixed point and heading is an
ordinary section coordinate: no eigenvalue is set aside.
"""

from __future__ import annotations

from .fixedpoint import fixed_point as _fixed_point  # noqa: F401 (the old private name)
from .optimize import StabilityOptimum as StabilityOptimum
from .optimize import optimize_stability as optimize_stability
from .optimize import stability_gradient as stability_gradient
from .search import SAMPLERS as SAMPLERS
from .search import StableGaitSearch as StableGaitSearch
from .search import search_stable_gaits as search_stable_gaits
from .study import ParameterStudy as ParameterStudy
from .study import parameter_study as parameter_study

__all__ = [
    "SAMPLERS",
    "ParameterStudy",
    "StabilityOptimum",
    "StableGaitSearch",
    "optimize_stability",
    "parameter_study",
    "search_stable_gaits",
    "stability_gradient",
]
