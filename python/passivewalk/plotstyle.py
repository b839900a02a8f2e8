"""What every plot shares: quantities and their units, labels, titles,
legends, styles, event marks, and the steps of a trajectory. Like the plots,
it imports matplotlib only inside the functions that draw."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING, Any

import numpy as np

from .models import Model
from .names import current_name
from .params import parameter
from .results import Trajectory
from .units import model_units

if TYPE_CHECKING:
    from matplotlib.axes import Axes


#: the resolution every saved figure uses (the command line's too)
FIGURE_DPI = 120


#: What each state entry of each kind of walker is: its description and its
#: kind of quantity ("angle", "rate" or "length"), which with the model's
#: unit system (``passivewalk.io.model_units``) gives its unit. Keyed by the
#: names in ``Model.internal_names`` (a superset of ``state_names``).
STATE_QUANTITIES: dict[str, dict[str, tuple[str, str]]] = {
    "Simplest": {
        "theta": ("stance leg angle", "angle"),
        "theta_rate": ("stance leg rate", "rate"),
        "phi": ("angle between the legs", "angle"),
        "phi_rate": ("rate of the angle between the legs", "rate"),
    },
    "RimlessWheel": {
        "theta": ("stance spoke angle", "angle"),
        "theta_rate": ("stance spoke rate", "rate"),
    },
    "Walker2D": {
        "q_stance": ("stance leg angle", "angle"),
        "q_swing": ("swing leg (thigh) angle", "angle"),
        "q_swing_shank": ("swing shank angle", "angle"),
        "q_stance_rate": ("stance leg rate", "rate"),
        "q_swing_rate": ("swing leg (thigh) rate", "rate"),
        "q_swing_shank_rate": ("swing shank rate", "rate"),
    },
    "Walker3D": {
        "heading": ("heading", "angle"),
        "bank": ("bank", "angle"),
        "pitch_stance": ("stance leg pitch", "angle"),
        "pitch_swing": ("swing leg pitch", "angle"),
        "heading_rate": ("heading rate", "rate"),
        "bank_rate": ("bank rate", "rate"),
        "pitch_stance_rate": ("stance leg pitch rate", "rate"),
        "pitch_swing_rate": ("swing leg pitch rate", "rate"),
        "stance_disk_x": ("stance disk centre, downhill", "length"),
        "stance_disk_y": ("stance disk centre, to the left", "length"),
    },
}


_SQRT_LG = r"$\sqrt{l/g}$"


_UNITS = {
    "SI": {
        "angle": "rad",
        "rate": "rad / s",
        "time": "s",
        "length": "m",
        "mass": "kg",
        "acceleration": r"m / s$^2$",
        "stiffness": "N m / rad",
        "damping": "N m s / rad",
        "momentum": "N s",
        "inertia": r"kg m$^2$",
        "count": "1",
    },
    "nondimensional": {
        "angle": "rad",
        "rate": f"rad / {_SQRT_LG}",
        "time": _SQRT_LG,
        "length": "l",
        "mass": "M",
        "acceleration": "g",
        "stiffness": "M g l / rad",
        "damping": r"M l $\sqrt{g l}$ / rad",
        "momentum": r"M $\sqrt{g l}$",
        "inertia": r"M l$^2$",
        "count": "1",
    },
}


def _system(model: Any) -> str:
    return model_units(model)["system"]


def unit_of(model: Any, kind: str) -> str:
    """The unit of a kind of quantity ("angle", "rate", "time", "length", ...)
    in ``model``'s unit system, as figure text."""
    return _UNITS[_system(model)][kind]


def state_quantity(model: Any, name: str) -> tuple[str, str]:
    """(description, unit) of the state entry ``name`` of ``model``, from
    :data:`STATE_QUANTITIES`. ValueError for a name the model does not have;
    a name of the previous release (``theta_dot``) is taken with a
    DeprecationWarning naming the new one (``theta_rate``)."""
    name = current_name(model, name, "name")
    table = STATE_QUANTITIES.get(type(model).__name__, {})
    if type(model).__name__ == "DescribedWalker" and name in model.state_names:
        # a described walker's entries: each body's angle, then its rate
        if name.endswith("_rate"):
            return f"{name[:-5]} rate", unit_of(model, "rate")
        return f"{name} angle", unit_of(model, "angle")
    if name not in table:
        raise ValueError(f"name: {name!r} is not a state entry of {type(model).__name__}")
    what, kind = table[name]
    if name == "q_swing" and not getattr(model, "kneed", False):
        what = "swing leg angle"
    if name == "q_swing_rate" and not getattr(model, "kneed", False):
        what = "swing leg rate"
    return what, unit_of(model, kind)


def state_label(model: Any, name: str) -> str:
    """An axis label for a state entry: its name and unit, ``theta [rad]``
    (an old name is taken as in :func:`state_quantity`, the label has the new)."""
    name = current_name(model, name, "name")
    return f"{name} [{state_quantity(model, name)[1]}]"


def param_label(model: Any, param: str) -> str:
    """An axis label for a model parameter: its name and unit (``slope
    [rad]``), from the registry (``passivewalk.params``); the name alone for
    a parameter the kind does not list, a count or a switch."""
    entry = parameter(model, param) if model is not None else _any_kind(param)
    if entry is None or entry.quantity == "switch":
        return param
    return f"{param} [{unit_of(model, entry.quantity)}]"


def _any_kind(param: str) -> Any:
    """A parameter's entry in the first kind of walker that lists it (a
    result without its model: nondimensional units)."""
    kinds: list[type] = [Model]
    while kinds:
        cls = kinds.pop(0)
        entry = parameter(cls, param)
        if entry is not None:
            return entry
        kinds += cls.__subclasses__()
    return None


def describe_model(model: Any, swept: str | None = None, values: Any = None) -> str:
    """A short title for figures: the walker's name and the parameters its
    kind's registry shows (``Parameter.title``: always, or when they differ
    from the default). ``swept``: a parameter that varies over the figure;
    it is shown as the range of ``values`` (or as "swept") instead of the
    model's one value."""
    if model is None:
        return ""
    title_name = getattr(model, "title_name", None)
    if not callable(title_name):
        return repr(model)

    def span(fmt: str) -> str:
        if values is not None and len(values):
            v = np.asarray(values, dtype=float)
            return f"{format(float(v[0]), fmt)} to {format(float(v[-1]), fmt)}"
        return "swept"

    parts = [title_name()]
    shown = False
    p = model.params
    for entry in type(model).PARAMETERS:
        if entry.title is None or entry.name not in p:
            continue
        value = p[entry.name]
        if entry.name == swept:
            # a range reads after the name ("swings 1 to 3", not "1 to 3 swings")
            fmt = "g" if entry.title_format == "d" else entry.title_format
            title = f"{entry.name} {{}}" if entry.title.startswith("{}") else entry.title
            parts.append(title.format(span(fmt)))
            shown = True
        elif entry.always_shown or value != entry.default:
            parts.append(entry.title.format(format(value, entry.title_format)))
    if swept is not None and not shown:
        parts.append(f"{swept} {span('.4g')}")
    return ", ".join(parts)


def _time_label(model: Any) -> str:
    """The time axis label in the model's units."""
    return f"time [{unit_of(model, 'time')}]"


def _length_unit(model: Any) -> str:
    return unit_of(model, "length")


def wrap_title(title: str, width: int) -> str:
    """``title`` on lines of at most about ``width`` characters, broken only
    after a comma or a colon (so that "slope 0.009" stays together)."""
    if len(title) <= width:
        return title
    chunks = re.findall(r"[^,:]+(?:[,:]|$)", title)
    lines: list[str] = []
    line = ""
    for c in chunks:
        if line and len(line) + len(c) > width:
            lines.append(line.rstrip())
            line = c.lstrip()
        else:
            line += c
    if line:
        lines.append(line.rstrip())
    return "\n".join(lines)


def _title_width(ax: Any, fontsize: float) -> int:
    """How many characters of a title fit over ``ax``."""
    fig = ax.figure
    # a 3-D axes box is narrower than the title room above it
    share = 0.85 if getattr(ax, "name", "") == "3d" else ax.get_position().width
    width_in = fig.get_figwidth() * share
    return max(30, int(width_in * 72 / (0.52 * fontsize)))


TITLE_SIZE = 10


LEGEND_SIZE = 8


def _title(ax: Axes, title: str | None, model: Any, what: str = "", swept: Any = None) -> None:
    """Every figure says what it shows and for which model and parameters:
    ``title`` when given, else the model's description (and ``what``);
    wrapped to fit over the axes. ``swept``: (parameter, values) varied over
    the figure, shown as a range, not the model's value."""
    if title is None:
        desc = describe_model(model, *(swept or (None, None)))
        title = desc + (f": {what}" if what and desc else what)
    if title:
        ax.set_title(wrap_title(title, _title_width(ax, TITLE_SIZE)), fontsize=TITLE_SIZE)


def _legend(ax: Axes, **kw: Any) -> None:
    kw.setdefault("loc", "best")
    ax.legend(fontsize=LEGEND_SIZE, framealpha=0.85, **kw)


def _once(ax: Axes, label: str) -> str | None:
    """``label`` the first time a kind of mark is drawn on ``ax``, else None
    (one legend entry per kind)."""
    seen = getattr(ax, "_passivewalk_labels", None)
    if seen is None:
        seen = set()
        ax._passivewalk_labels = seen  # type: ignore[attr-defined]
    if label in seen:
        return None
    seen.add(label)
    return label


def _style(ax: Axes) -> None:
    """The look every 2-D plot shares: a light grid behind the data."""
    ax.grid(True, color="0.92", lw=0.6)
    ax.set_axisbelow(True)
    ax.tick_params(labelsize=9)


def _axes(ax: Axes | None, figsize: tuple[float, float] = (7, 4)) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=figsize)
    return ax


#: how the events of a trajectory are marked on time axes
EVENT_STYLES: dict[str, dict[str, Any]] = {
    "heelstrike": {"color": "0.45", "ls": "--", "lw": 0.9},
    "kneestrike": {"color": "C2", "ls": ":", "lw": 1.1},
    "knee unlock": {"color": "C4", "ls": "-.", "lw": 0.9},
}


def _mark_events(ax: Axes, traj: Trajectory) -> None:
    """Vertical lines at the events, one legend entry per kind. Heelstrikes
    are the ends of the steps; other events (kneestrikes, a guard crossing a
    multiple-swing step passes through) keep their own kind."""
    ends = set(_step_ends(traj).tolist()) if traj.times.size else set()
    heelstrikes = set(traj.event_indices("heelstrike").tolist())
    for i, (te, kind) in enumerate(zip(traj.event_times, traj.event_kinds, strict=False)):
        if i in heelstrikes and float(te) not in ends:
            kind = "swing crossing (no heelstrike)"
        style = EVENT_STYLES.get(kind, {"color": "0.7", "ls": ":", "lw": 0.8})
        ax.axvline(float(te), label=_once(ax, kind), **style)


def _named(what: str, name: str) -> str:
    """A legend entry: the description, and the state name when it differs."""
    return what if what.replace(" ", "_") == name else f"{what} ({name})"


def _step_ends(traj: Trajectory) -> np.ndarray:
    """The time of each completed step's heelstrike: the recorded event at
    the cumulative step period. Other events (kneestrikes, a knee unlocking,
    the guard crossings a multiple-swing step passes through) are not steps."""
    t0 = float(traj.times[0]) if traj.times.size else 0.0
    ends = t0 + np.cumsum(np.asarray(traj.periods, dtype=float))
    ev = np.asarray(traj.event_times, dtype=float)
    if ev.size == 0:
        return ends
    # the engine's own event times, so that samples at a heelstrike match exactly
    near = np.abs(ev[None, :] - ends[:, None]).argmin(axis=1)
    return np.asarray(ev[near])


def _step_indices(traj: Trajectory, ends: np.ndarray | None = None) -> np.ndarray:
    """The step each sample belongs to. Steps end at their heelstrikes
    (``ends``, from :func:`_step_ends`); several samples share a heelstrike's
    time: the first, just before the impact, belongs to the old step, the
    others, after it, to the new one; but for a described 3-D walker, whose
    sample just after the impact is still in the old step's frame (the new
    stance disk where it landed), only the last (the new step's start), and
    none at the end of the walk."""
    t = np.asarray(traj.times)
    ends = _step_ends(traj) if ends is None else ends
    k = np.searchsorted(ends, t, side="right")
    if t.size:
        first = np.r_[True, t[1:] != t[:-1]]
        repeated = np.r_[t[1:] == t[:-1], False]  # a later sample shares the time
        at_end = (k > 0) & (t == ends[np.maximum(k - 1, 0)]) if ends.size else np.zeros_like(first)
        if getattr(traj.model, "space", 2) == 3:
            # after the impact still in the old frame; the last sample of a
            # walk that ends at a heelstrike has no new step
            old_frame = repeated.copy()
            old_frame[-1] = True
        else:
            old_frame = first & repeated
        k = k - (at_end & old_frame)
    return np.asarray(k, dtype=int)
