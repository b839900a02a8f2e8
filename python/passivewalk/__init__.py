"""passivewalk: passive-dynamic walking models with a Rust core.

Walkers with no motors and no control that walk down a slope on gravity
alone: their stride maps, gait cycles, stability and more.
"""

from __future__ import annotations

from . import design as design
from ._core import EngineError
from ._core import __version__ as __version__
from .analysis import Basin, Diagram, basin, bifurcation_diagram
from .chaos import (
    BoxCounting,
    Lyapunov,
    PoincareSection,
    box_counting_dimension,
    lyapunov_exponent,
    poincare_section,
)
from .continuation import BifurcationPoint, Branch, continuation
from .control import ControlledWalk, Controller, stabilize
from .described import DescribedWalker, rimless_wheel_3d
from .gait import Gait, GaitNotFound, find_gait
from .io import load
from .modelfile import load_model
from .models import Model, RimlessWheel, Simplest
from .planar import Segment, Walker2D, combine_segments
from .results import HeelstrikeReport, Step, Strides, Trajectory
from .scaling import (
    Crossover,
    GaitScaling,
    PowerLaw,
    foot_mass_crossover,
    gait_family,
    gait_scaling,
    power_law_fit,
)
from .stability import (
    ParameterStudy,
    StabilityOptimum,
    StableGaitSearch,
    optimize_stability,
    parameter_study,
    search_stable_gaits,
    stability_gradient,
)
from .walker3d import Leg3D, Walker3D

__all__ = [
    "StabilityOptimum",
    "optimize_stability",
    "StableGaitSearch",
    "search_stable_gaits",
    "stability_gradient",
    "ParameterStudy",
    "parameter_study",
    "HeelstrikeReport",
    "Leg3D",
    "Walker3D",
    "GaitScaling",
    "PowerLaw",
    "gait_scaling",
    "foot_mass_crossover",
    "gait_family",
    "Crossover",
    "power_law_fit",
    "ControlledWalk",
    "Controller",
    "stabilize",
    "Basin",
    "BoxCounting",
    "Diagram",
    "Lyapunov",
    "PoincareSection",
    "basin",
    "bifurcation_diagram",
    "box_counting_dimension",
    "lyapunov_exponent",
    "poincare_section",
    "BifurcationPoint",
    "Branch",
    "continuation",
    "EngineError",
    "Gait",
    "GaitNotFound",
    "Model",
    "RimlessWheel",
    "Segment",
    "Simplest",
    "Step",
    "Strides",
    "Trajectory",
    "Walker2D",
    "DescribedWalker",
    "rimless_wheel_3d",
    "combine_segments",
    "find_gait",
    "load",
    "load_model",
]
