"""Plots a researcher would otherwise make by hand. Takes results; the
computing modules never import matplotlib."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .models import Simplest
from .plotstyle import _SQRT_LG as _SQRT_LG
from .plotstyle import _UNITS as _UNITS
from .plotstyle import EVENT_STYLES as EVENT_STYLES
from .plotstyle import FIGURE_DPI as FIGURE_DPI
from .plotstyle import LEGEND_SIZE as LEGEND_SIZE
from .plotstyle import STATE_QUANTITIES as STATE_QUANTITIES
from .plotstyle import TITLE_SIZE as TITLE_SIZE
from .plotstyle import _axes as _axes
from .plotstyle import _legend as _legend
from .plotstyle import _length_unit as _length_unit
from .plotstyle import _mark_events as _mark_events
from .plotstyle import _named as _named
from .plotstyle import _once as _once
from .plotstyle import _step_ends as _step_ends
from .plotstyle import _step_indices as _step_indices
from .plotstyle import _style as _style
from .plotstyle import _system as _system
from .plotstyle import _time_label as _time_label
from .plotstyle import _title as _title
from .plotstyle import _title_width as _title_width
from .plotstyle import describe_model as describe_model
from .plotstyle import param_label as param_label
from .plotstyle import state_label as state_label
from .plotstyle import state_quantity as state_quantity
from .plotstyle import unit_of as unit_of
from .plotstyle import wrap_title as wrap_title
from .plotting3d import animate_3d as animate_3d
from .plotting3d import plot_angles_3d as plot_angles_3d
from .plotting3d import plot_strobe_3d as plot_strobe_3d
from .results import Trajectory
from .walker3d import Walker3D

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def plot_angles(traj: Trajectory, ax: Axes | None = None, title: str | None = None) -> Axes:
    """Leg angles (from the slope normal) against time.

    Stance and swing leg, with the events marked (heelstrikes, kneestrikes) and
    named in the legend; the axes carry the model's units (rad against
    ``sqrt(l/g)`` or s).

    Parameters
    ----------
    traj : Trajectory
        From ``Model.simulate``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    model = traj.model
    t = traj.times
    x = traj.states
    if model is None:
        n = x.shape[1] // 2
        for i in range(n):
            ax.plot(t, x[:, i], label=f"q{i}")
        ax.set_xlabel("time")
        ax.set_ylabel("angle [rad]")
    else:
        names = model.internal_names
        if isinstance(model, _simplest_type()):
            ax.plot(t, x[:, 0], label=r"stance leg $\theta$")
            ax.plot(t, x[:, 0] - x[:, 2], label=r"swing leg $\theta-\phi$")
            ylabel = "leg angle from the slope normal"
        else:
            angles = model.angle_names()
            for a in angles:
                what = state_quantity(model, a)[0]
                ax.plot(t, x[:, names.index(a)], label=_named(what, a))
            planar = type(model).__name__ in ("Walker2D", "RimlessWheel")
            ylabel = "angle from the slope normal" if planar else "angle"
        ax.set_xlabel(_time_label(model))
        ax.set_ylabel(f"{ylabel} [{unit_of(model, 'angle')}]")
        _mark_events(ax, traj)
    _style(ax)
    # below the axes: the curves fill them
    _legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.25), ncol=3)
    _title(ax, title, model, "leg angles")
    return ax


def _simplest_type() -> type:
    return Simplest


def _rotate(points: np.ndarray, slope: float) -> np.ndarray:
    """Slope frame (x downhill along the slope, y normal) -> world frame."""
    c, s = math.cos(slope), math.sin(slope)
    r = np.array([[c, s], [-s, c]])
    return np.asarray(points @ r.T)


class _Placement:
    """Puts each sample of a trajectory in the world frame: steps laid end to
    end along the slope, the slope rotated to its angle. The stance contact
    moves on only at heelstrikes (the ends of the steps)."""

    def __init__(self, traj: Trajectory) -> None:
        model = traj.model
        if model is None:
            raise ValueError("traj: needs the model that made it (Model.simulate sets it)")
        self.traj = traj
        self.model = model
        self.ends = _step_ends(traj)
        self.steps_of_samples = _step_indices(traj, self.ends)
        self.contacts = [0.0]
        for k, te in enumerate(self.ends):
            # the first of the two samples at the heelstrike: just before it
            before = traj.states[int(np.nonzero(traj.times == te)[0][0])]
            self.contacts.append(
                self.contacts[-1] + model.step_length(before, traj.section_states[k])
            )

    def step_index(self, i: int) -> int:
        """The step sample ``i`` belongs to (see :func:`_step_indices`)."""
        return int(self.steps_of_samples[i])

    def origin(self, i: int) -> np.ndarray:
        k = min(self.step_index(i), len(self.contacts) - 1)
        kk = min(k, self.traj.section_states.shape[0] - 1)
        shift = self.model.contact_origin(self.traj.section_states[kk])
        return np.array([self.contacts[k] - shift, 0.0])

    def lines(self, i: int) -> tuple[list[np.ndarray], np.ndarray | None]:
        """Polylines and point masses of sample ``i``, world frame."""
        o = self.origin(i)
        x = self.traj.states[i]
        slope = self.model.slope
        lines = [_rotate(line + o, slope) for line in self.model.skeleton(x)]
        masses: Any = getattr(self.model, "skeleton_masses", None)
        dots = _rotate(masses(x) + o, slope) if masses is not None else None
        return lines, dots

    def ground(self) -> np.ndarray:
        return _rotate(np.array([[-1.0, 0.0], [self.contacts[-1] + 1.0, 0.0]]), self.model.slope)


def _leg_of_line(model: Any, j: int, nlines: int) -> int | None:
    """Which role line ``j`` of ``model.skeleton`` draws: 0 the stance leg
    (and its foot), 1 the swing leg; None for other parts (rimless spokes)."""
    if type(model).__name__ == "RimlessWheel":
        return 0 if j == 0 else None
    return j % 2


def plot_strobe(
    traj: Trajectory, ax: Axes | None = None, frames: int = 12, title: str | None = None
) -> Axes:
    """A stick-figure strobe of the walker going down the slope.

    The two legs have their own colours (blue: the leg that starts as the
    stance leg, orange: the other; they keep them through heelstrikes), shaded
    from light (early) to dark (late), with a time key. Lengths in the model's
    length unit.

    Parameters
    ----------
    traj : Trajectory
        From ``Model.simulate`` (it carries the model).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    frames : int, optional
        Number of stick figures, spread over the trajectory (at least 2).
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        ``traj``: without the model that made it.
    """
    import matplotlib
    from matplotlib.lines import Line2D

    ax = _axes(ax)
    place = _Placement(traj)
    picks = np.unique(np.linspace(0, len(traj.times) - 1, max(frames, 2)).round().astype(int))
    maps = (matplotlib.colormaps["Blues"], matplotlib.colormaps["Oranges"])
    t0, t1 = float(traj.times[0]), float(traj.times[-1])
    span = (t1 - t0) or 1.0
    for i in picks:
        shade = 0.35 + 0.65 * (float(traj.times[i]) - t0) / span
        lines, dots = place.lines(int(i))
        swapped = place.step_index(int(i)) % 2
        for j, w in enumerate(lines):
            role = _leg_of_line(place.model, j, len(lines))
            if role is None:
                color: Any = matplotlib.colormaps["Greys"](shade)
            else:
                color = maps[(role + swapped) % 2](shade)
            ax.plot(w[:, 0], w[:, 1], color=color, lw=1.5, solid_capstyle="round")
        if dots is not None:
            ax.plot(dots[:, 0], dots[:, 1], "o", color=matplotlib.colormaps["Greys"](shade), ms=5)
    g = place.ground()
    ax.plot(g[:, 0], g[:, 1], color="k", lw=1)
    ax.set_aspect("equal")
    length = _length_unit(place.model)
    ax.set_xlabel(f"x, horizontal [{length}]")
    ax.set_ylabel(f"y, vertical [{length}]")
    names = _leg_names(place.model)
    key = [
        Line2D([], [], color=maps[0](0.8), lw=2, label=names[0]),
        Line2D([], [], color=maps[1](0.8), lw=2, label=names[1]),
    ]
    other = [Line2D([], [], color="k", lw=1, label="slope")]
    if type(place.model).__name__ == "RimlessWheel":
        other.append(Line2D([], [], color="0.5", lw=1.5, label="the other spokes"))
    if getattr(place.model, "skeleton_masses", None) is not None:
        other.insert(
            0, Line2D([], [], ls="", marker="o", color="0.4", ms=5, label=_hip_name(place.model))
        )
    _style(ax)
    # the other marks in a second legend, so that the legs' key stays the axes' legend
    ax.add_artist(ax.legend(handles=other, loc="lower left", fontsize=LEGEND_SIZE))
    _legend(ax, handles=key, loc="upper right")
    norm = matplotlib.colors.Normalize(t0, t1)
    grey = matplotlib.colors.LinearSegmentedColormap.from_list(
        "strobe_time", [matplotlib.colormaps["Greys"](0.35), matplotlib.colormaps["Greys"](1.0)]
    )
    sm = matplotlib.cm.ScalarMappable(norm=norm, cmap=grey)
    ax.figure.colorbar(sm, ax=ax, label=_time_label(place.model), fraction=0.03, pad=0.02)
    _title(ax, title, place.model, "strobe")
    return ax


def _leg_names(model: Any) -> tuple[str, str]:
    """The legend entries of the two leg colours."""
    if type(model).__name__ == "RimlessWheel":
        return ("stance spoke, odd steps", "stance spoke, even steps")
    return ("leg 1 (stance first)", "leg 2 (swing first)")


def _hip_name(model: Any) -> str:
    return "hub" if type(model).__name__ == "RimlessWheel" else "hip"


#: the two legs' colours in animations (the strobes shade them)
LEG_COLOURS = ("C0", "C1")


def animate(
    traj: Trajectory,
    path: str | None = None,
    fps: int = 25,
    frames: int | None = None,
    title: str | None = None,
) -> Any:
    """An animation of the walker going down the slope, in real time.

    At ``fps`` frames per second of simulated time (or ``frames`` frames spread
    over the trajectory). The legs keep their colours through heelstrikes
    (blue: the leg that starts as the stance leg, orange: the other); the axes
    carry the model's units, the title the model, a clock the time. Simulate
    with ``dt`` for smooth motion.

    Parameters
    ----------
    traj : Trajectory
        From ``Model.simulate``, at least two samples.
    path : str, optional
        Save to this file: .gif with Pillow, other suffixes with matplotlib's
        default movie writer.
    fps : int, optional
        Frames per second of simulated time (time unit).
    frames : int, optional
        Number of frames instead (at least 2).
    title : str, optional
        The title (default: the model).

    Returns
    -------
    matplotlib.animation.FuncAnimation
        The animation.

    Raises
    ------
    ValueError
        ``traj``: fewer than two samples or no model; ``frames``: fewer than 2.
    """
    if isinstance(traj.model, Walker3D) or getattr(traj.model, "space", 2) == 3:
        return animate_3d(traj, path, fps=fps, frames=frames, title=title)
    import matplotlib.pyplot as plt
    from matplotlib import animation
    from matplotlib.lines import Line2D

    place = _Placement(traj)
    model = place.model
    t = traj.times
    if t.size < 2:
        raise ValueError("traj: needs at least two samples")
    n = frames if frames is not None else max(2, int(round((t[-1] - t[0]) * fps)) + 1)
    if n < 2:
        raise ValueError(f"frames: must be at least 2, got {n}")
    picks = [int(i) for i in np.searchsorted(t, np.linspace(t[0], t[-1], n)).clip(0, len(t) - 1)]
    fig, ax = plt.subplots(figsize=(8, 3.8))
    g = place.ground()
    ax.plot(g[:, 0], g[:, 1], color="k", lw=1)
    first_lines, first_dots = place.lines(picks[0])
    artists = [ax.plot([], [], lw=2, solid_capstyle="round")[0] for _ in first_lines]
    dot_artist = None
    if first_dots is not None:
        dot_artist = ax.plot(first_dots[:, 0], first_dots[:, 1], "o", color="0.3", ms=7)[0]
    all_pts = np.vstack(
        [np.vstack(place.lines(i)[0]) for i in picks[:: max(1, len(picks) // 20)]] + [g]
    )
    pad = 0.2 * max(1.0, float(np.ptp(all_pts[:, 1])))
    ax.set_xlim(all_pts[:, 0].min() - pad, all_pts[:, 0].max() + pad)
    ax.set_ylim(all_pts[:, 1].min() - pad, all_pts[:, 1].max() + pad)
    ax.set_aspect("equal")
    length = _length_unit(model)
    ax.set_xlabel(f"x, horizontal [{length}]")
    ax.set_ylabel(f"y, vertical [{length}]")
    _style(ax)
    names = _leg_names(model)
    key = [
        Line2D([], [], color=LEG_COLOURS[0], lw=2, label=names[0]),
        Line2D([], [], color=LEG_COLOURS[1], lw=2, label=names[1]),
    ]
    if dot_artist is not None:
        key.append(Line2D([], [], ls="", marker="o", color="0.3", ms=6, label=_hip_name(model)))
    _legend(ax, handles=key, loc="upper right")
    _title(ax, title, model, "walking")
    time_unit = unit_of(model, "time")
    clock = ax.text(0.01, 0.95, "", transform=ax.transAxes, va="top", fontsize=9)
    fig.tight_layout()

    def update(j: int) -> list[Any]:
        i = picks[j]
        lines, dots = place.lines(i)
        swapped = place.step_index(i) % 2
        for k, (a, w) in enumerate(zip(artists, lines, strict=False)):
            a.set_data(w[:, 0], w[:, 1])
            role = _leg_of_line(model, k, len(lines))
            a.set_color("0.35" if role is None else LEG_COLOURS[(role + swapped) % 2])
        if dot_artist is not None and dots is not None:
            dot_artist.set_data(dots[:, 0], dots[:, 1])
        clock.set_text(f"t = {t[i]:.2f} {time_unit}, step {place.step_index(i) + 1}")
        return [*artists, clock]

    update(0)
    anim = animation.FuncAnimation(fig, update, frames=len(picks), interval=1000 / fps, blit=False)
    if path is not None:
        writer = animation.PillowWriter(fps=fps) if str(path).lower().endswith(".gif") else None
        anim.save(path, writer=writer, dpi=100)
    return anim


def _cmap() -> Any:
    import matplotlib

    return matplotlib.colormaps["viridis"]


# ----- gait analyses (continuation, bifurcations, chaos, basins) -------------


def plot_branch(
    branch: Any,
    ax: Axes | None = None,
    coordinate: int = 0,
    quantity: str = "state",
    title: str | None = None,
    color: str | None = None,
) -> Axes:
    """A continuation branch against its parameter.

    Stable parts solid, unstable dashed, folds and period doublings marked
    (dotted lines) and put on the curve where they were located.

    Parameters
    ----------
    branch : Branch or list of Branch
        A branch, or a list of branches (a period-doubling cascade from
        ``Branch.switch``): every one is drawn, coloured by its period.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    coordinate : int, optional
        Index of the section-state entry drawn (``quantity="state"``).
    quantity : {"state", "period", "max_eigenvalue"}, optional
        A state coordinate (rad or rad per time unit), the cycle period (time
        unit) or the largest eigenvalue modulus.
    title : str, optional
        The title (default: one naming the model and what is drawn).
    color : str, optional
        Colour of a single branch.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        ``branch``: an empty list; ``quantity``: an unknown name.
    """
    if isinstance(branch, (list, tuple)):
        if not branch:
            raise ValueError("branch: an empty list of branches")
        for b in branch:
            ax = plot_branch(b, ax=ax, coordinate=coordinate, quantity=quantity, title=title)
        assert ax is not None
        return ax
    ax = _axes(ax)
    x = np.asarray(branch.values, dtype=float)
    st = np.asarray(branch.stable, dtype=bool)
    marks = sorted(branch.period_doublings + branch.folds, key=lambda p: p.index)
    if quantity == "state":
        y = np.asarray(branch.states[:, coordinate], dtype=float)
        names = branch.model.state_names
        label = (
            f"{state_label(branch.model, names[coordinate])} after heelstrike"
            if coordinate < len(names)
            else f"x{coordinate}"
        )
        extra = [float(p.state[coordinate]) for p in marks]
    elif quantity == "period":
        y = np.asarray(branch.periods, dtype=float)
        label = f"cycle period [{unit_of(branch.model, 'time')}]"
        marks, extra = [], []
    elif quantity == "max_eigenvalue":
        y = np.asarray(branch.max_abs_eigenvalue, dtype=float)
        label = r"largest eigenvalue modulus max $|\lambda|$"
        extra = [float(np.max(np.abs(p.eigenvalues))) for p in marks]
    else:
        raise ValueError(f"quantity: one of state, period, max_eigenvalue; got {quantity!r}")
    # insert the located bifurcation points; they belong to both styles
    xs, ys, flags = list(x), list(y), [int(v) for v in st]
    for k, p in enumerate(reversed(marks)):
        at = p.index + 1
        xs.insert(at, p.value)
        ys.insert(at, extra[len(marks) - 1 - k])
        flags.insert(at, 2)
    xa, ya, fl = np.array(xs), np.array(ys), np.array(flags)
    solid = np.where(fl >= 1, ya, np.nan)
    dashed = np.where(fl != 1, ya, np.nan)
    for i in np.nonzero((fl[1:] != fl[:-1]) & (fl[1:] != 2) & (fl[:-1] != 2))[0]:
        dashed[i : i + 2] = ya[i : i + 2]
    c = color or f"C{int(round(math.log2(max(branch.strides, 1))))}"
    # the stable and unstable lines first (their legend entries lead), then the marks
    ax.plot(xa, solid, "-", color=c, lw=1.8, label=_once(ax, f"period {branch.strides}, stable"))
    ax.plot(
        xa, dashed, "--", color=c, lw=1.0, label=_once(ax, f"period {branch.strides}, unstable")
    )
    if quantity == "max_eigenvalue":
        ax.axhline(1.0, color="0.6", lw=0.8, label=_once(ax, r"$|\lambda| = 1$"))
    for p in branch.period_doublings:
        ax.axvline(p.value, color="C3", lw=0.8, ls=":", label=_once(ax, "period doubling"))
    for p in branch.folds:
        ax.axvline(p.value, color="C2", lw=0.8, ls="-.", label=_once(ax, p.kind))
    ax.set_xlabel(param_label(branch.model, branch.param))
    ax.set_ylabel(label)
    _style(ax)
    _legend(ax)
    _title(
        ax,
        title,
        branch.model,
        f"gait branches in {branch.param}",
        swept=(branch.param, _span_of(ax, branch)),
    )
    return ax


def _span_of(ax: Axes, branch: Any) -> list[float]:
    """The parameter range (lowest, highest) of every branch drawn on ``ax``
    so far."""
    v = [float(x) for x in np.asarray(branch.values, dtype=float)]
    seen = getattr(ax, "_passivewalk_span", None)
    if seen is not None and seen[0] == branch.param:
        v = [*seen[1], *v]
    if not v:
        return []
    span = [min(v), max(v)]
    ax._passivewalk_span = (branch.param, span)  # type: ignore[attr-defined]
    return span


def plot_eigenvalue_locus(branch: Any, ax: Axes | None = None, title: str | None = None) -> Axes:
    """The section eigenvalues along a branch in the complex plane.

    Coloured by the parameter, with the unit circle.

    Parameters
    ----------
    branch : Branch or list of Branch
        A branch, or a list of branches on one colour scale.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        ``branch``: an empty list.
    """
    branches = list(branch) if isinstance(branch, (list, tuple)) else [branch]
    if not branches:
        raise ValueError("branch: an empty list of branches")
    ax = _axes(ax)
    t = np.linspace(0, 2 * math.pi, 400)
    ax.plot(np.cos(t), np.sin(t), color="0.6", lw=0.8)
    ev = np.concatenate([b.eigenvalues.ravel() for b in branches])
    vals = np.concatenate(
        [np.repeat(b.values[:, None], b.eigenvalues.shape[1], axis=1).ravel() for b in branches]
    )
    sc = ax.scatter(ev.real, ev.imag, c=vals, s=8, cmap=_cmap(), label="section eigenvalues")
    ax.lines[-1].set_label(r"unit circle $|\lambda| = 1$")
    model = branches[0].model
    ax.figure.colorbar(sc, ax=ax, label=param_label(model, branches[0].param))
    ax.set_aspect("equal")
    ax.set_xlabel(r"Re $\lambda$")
    ax.set_ylabel(r"Im $\lambda$")
    _style(ax)
    _legend(ax, loc="lower left")
    lo = min(float(b.values[0]) for b in branches)
    hi = max(float(b.values[-1]) for b in branches)
    _title(ax, title, model, "eigenvalue locus", swept=(branches[0].param, [lo, hi]))
    return ax


def plot_bifurcation_diagram(
    diagram: Any, ax: Axes | None = None, coordinate: int = 0, title: str | None = None
) -> Axes:
    """Kept section states against the parameter (one dot per stride).

    Parameters
    ----------
    diagram : Diagram
        From ``bifurcation_diagram``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    coordinate : int, optional
        Index of the section-state entry drawn.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    keep = diagram.points.shape[1]
    x = np.repeat(diagram.values, keep)
    y = diagram.points[:, :, coordinate].ravel()
    ax.plot(x, y, ",", color="k", alpha=0.6)
    from matplotlib.lines import Line2D

    handles: list[Any] = [
        Line2D(
            [], [], ls="", marker=".", color="k", ms=4, label=f"the last {keep} strides per value"
        )
    ]
    if np.any(diagram.fell):
        (falls,) = ax.plot(
            diagram.values[diagram.fell],
            np.full(int(diagram.fell.sum()), np.nanmin(y) if np.isfinite(y).any() else 0.0),
            "|",
            color="C3",
            label="falls",
        )
        handles.append(falls)
    _legend(ax, handles=handles)
    model = diagram.model
    names = model.state_names
    ax.set_xlabel(param_label(model, diagram.param))
    ax.set_ylabel(
        f"{state_label(model, names[coordinate])} after heelstrike"
        if coordinate < len(names)
        else f"x{coordinate}"
    )
    _style(ax)
    _title(ax, title, model, "bifurcation diagram", swept=(diagram.param, diagram.values))
    return ax


def plot_poincare_section(section: Any, ax: Axes | None = None, title: str | None = None) -> Axes:
    """Section points: the first two independent coordinates.

    Parameters
    ----------
    section : PoincareSection
        From ``poincare_section``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    p = section.points
    ax.plot(p[:, 0], p[:, 1], ",", color="k")
    names = section.model.section_names
    ax.set_xlabel(state_label(section.model, names[0]) if names else "z0")
    ax.set_ylabel(state_label(section.model, names[1]) if len(names) > 1 else "z1")
    _style(ax)
    n = int(np.all(np.isfinite(p), axis=1).sum())
    _title(ax, title, section.model, f"Poincare section, {n} points")
    return ax


def plot_box_counting(result: Any, ax: Axes | None = None, title: str | None = None) -> Axes:
    """log N against log(1/box size), the scaling range and the fitted line.

    Parameters
    ----------
    result : BoxCounting
        From ``box_counting_dimension``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    s, n = result.sizes, result.counts
    ax.loglog(1 / s, n, "o", color="0.5", ms=4, label="box counts")
    lo, hi = result.fit_range
    use = (s >= lo) & (s <= hi)
    xs = 1 / s[use]
    ax.loglog(
        xs,
        np.exp(result.intercept) * xs**result.dimension,
        "-",
        color="C3",
        label=f"fit: dimension {result.dimension:.3f}",
    )
    ax.set_xlabel("1 / box size [1 / the points' units]")
    ax.set_ylabel("occupied boxes [count]")
    _style(ax)
    _legend(ax)
    _title(ax, title, None, f"box counting: dimension {result.dimension:.3f}")
    return ax


#: basin colours by code: undecided, converged, fell
BASIN_COLOURS = ("0.55", "C0", "#f3e6c8")


def plot_basin(basin: Any, ax: Axes | None = None, title: str | None = None) -> Axes:
    """The basin map with a legend, the gait cycle marked.

    Converged to the gait cycle (blue), fell (light), undecided after
    ``max_strides`` (grey).

    Parameters
    ----------
    basin : Basin
        From ``basin``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.
    """
    ax = _axes(ax)
    from matplotlib.colors import ListedColormap
    from matplotlib.patches import Patch

    cmap = ListedColormap(list(BASIN_COLOURS))
    ax.imshow(
        basin.codes,
        origin="lower",
        extent=(basin.x[0], basin.x[-1], basin.y[0], basin.y[-1]),
        aspect="auto",
        cmap=cmap,
        vmin=0,
        vmax=2,
        interpolation="nearest",
    )
    z = basin.model.project(basin.gait.state)
    names = basin.model.section_names
    ia = names.index(basin.axes[0]) if basin.axes[0] in names else 0
    ib = names.index(basin.axes[1]) if basin.axes[1] in names else 1
    (mark,) = ax.plot(z[ia], z[ib], "x", color="C3", ms=8, mew=2, label="gait cycle")
    ax.set_xlabel(state_label(basin.model, basin.axes[0]))
    ax.set_ylabel(state_label(basin.model, basin.axes[1]))
    frac = {k: basin.fraction(k) for k in ("converged", "fell", "undecided")}
    handles = [
        Patch(color=BASIN_COLOURS[1], label=f"converged ({100 * frac['converged']:.0f}%)"),
        Patch(
            facecolor=BASIN_COLOURS[2], edgecolor="0.5", label=f"fell ({100 * frac['fell']:.0f}%)"
        ),
        Patch(
            color=BASIN_COLOURS[0],
            label=f"undecided after {basin.max_strides} strides ({100 * frac['undecided']:.0f}%)",
        ),
        mark,
    ]
    _legend(ax, handles=handles)
    _title(ax, title, basin.model, "basin of attraction")
    return ax


# the 3-D walker's pictures, re-exported (plotting3d imports nothing from here)

# ----- stability studies (3-D walker, thesis ch. 5) ------------------------------


def plot_parameter_study(
    study: Any,
    axes: Any = None,
    title: str | None = None,
    all_moduli: bool = True,
    legend: bool = True,
) -> Any:
    """The thesis's layout for a one-parameter stability study (figs. 5.5-5.8).

    The eigenvalue moduli above (z1 and z2, the largest and second-largest,
    and every other modulus as faint dots when ``all_moduli``), with the unit
    line |lambda| = 1; the stability ratio z1 / z2 below. Folds are dotted
    vertical lines.

    Parameters
    ----------
    study : ParameterStudy
        From ``parameter_study``.
    axes : sequence of two matplotlib.axes.Axes, optional
        Where to draw; ``None``: a new figure with two axes.
        Give them to draw two studies (both sides of a value) on the same axes,
        the second with ``legend=False``.
    title : str, optional
        The title (default: one naming the model and what is drawn).
    all_moduli : bool, optional
        Also draw every other modulus.
    legend : bool, optional
        Draw the legend.

    Returns
    -------
    sequence of matplotlib.axes.Axes
        The two axes (top, bottom).
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, figsize=(7, 5.5), sharex=True)
    top, bottom = axes
    x = np.asarray(study.values, dtype=float)
    if all_moduli:
        mods = np.abs(np.asarray(study.eigenvalues))
        top.plot(
            np.repeat(x[:, None], mods.shape[1], axis=1).ravel(),
            mods.ravel(),
            ".",
            color="0.75",
            ms=3,
            label=r"every $|\lambda|$",
        )
    top.plot(x, study.z1, "-", color="C0", lw=1.8, label=r"$z_1$ (largest $|\lambda|$)")
    top.plot(x, study.z2, "--", color="C1", lw=1.2, label=r"$z_2$ (second largest)")
    top.axhline(1.0, color="k", lw=0.8, ls="-", label=r"$|\lambda| = 1$")
    top.set_ylabel(r"eigenvalue modulus $|\lambda|$")
    bottom.plot(x, study.stability_ratio, "-", color="C2", lw=1.5)
    bottom.axhline(1.0, color="k", lw=0.8)
    bottom.set_ylabel(r"stability ratio $z_1 / z_2$")
    bottom.set_xlabel(param_label(study.model, study.param))
    for a in (top, bottom):
        _style(a)
    for f in study.folds:
        for a in (top, bottom):
            a.axvline(f.value, color="C3", lw=0.8, ls=":")
    if study.folds:
        top.plot([], [], ":", color="C3", label="fold")
    if legend:
        _legend(top)
    _title(top, title, study.model, f"eigenvalues in {study.param}", swept=(study.param, x))
    return top, bottom


def plot_optimization(result: Any, axes: Any = None, title: str | None = None) -> Any:
    """The history of a gradient search (``optimize_stability``).

    The objective max |lambda| per iteration above, with the unit line, and
    the Newton problem's condition number cond(J - I) below, on a log scale.

    Parameters
    ----------
    result : StabilityOptimum
        From ``optimize_stability``.
    axes : sequence of two matplotlib.axes.Axes, optional
        Where to draw; ``None``: a new figure with two axes.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    sequence of matplotlib.axes.Axes
        The two axes (top, bottom).
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(2, 1, figsize=(7, 5), sharex=True)
    top, bottom = axes
    h = result.history
    it = np.arange(len(h["objective"]))
    top.plot(it, h["objective"], "o-", color="C0", label=r"max $|\lambda|$")
    top.axhline(1.0, color="k", lw=0.8, label=r"$|\lambda| = 1$")
    top.set_ylabel(r"largest eigenvalue modulus")
    _legend(top)
    bottom.semilogy(it, h["condition"], "s-", color="C1")
    bottom.set_ylabel(r"cond$(J - I)$")
    bottom.set_xlabel("iteration")
    for a in (top, bottom):
        _style(a)
    _title(top, title, result.model, f"gradient search, stopped: {result.reason}")
    return top, bottom


def plot_stable_gait_search(
    search: Any, axes: Any = None, params: tuple[int, int] = (0, 1), title: str | None = None
) -> Any:
    """A sampled search for stable gaits (``search_stable_gaits``).

    The distribution of the largest eigenvalue modulus over the samples (left,
    the unit line marked) and the samples in two of the searched parameters
    (right), coloured by log10 max |lambda|, with the samples where no gait was
    found as crosses and the refined optima as stars.

    Parameters
    ----------
    search : StableGaitSearch
        From ``search_stable_gaits``.
    axes : sequence of two matplotlib.axes.Axes, optional
        Where to draw; ``None``: a new figure with two axes.
    params : tuple of int, shape ``(2,)``, optional
        Indices (into ``search.names``) of the two parameters on the right.
    title : str, optional
        The title (default: one naming the model and what is drawn).

    Returns
    -------
    sequence of matplotlib.axes.Axes
        The two axes (left, right).
    """
    import matplotlib.pyplot as plt

    if axes is None:
        _, axes = plt.subplots(1, 2, figsize=(11, 4))
    left, right = axes
    f = np.asarray(search.max_abs_eigenvalue, dtype=float)
    ok = np.isfinite(f)
    if ok.any():
        lo, hi = float(np.min(f[ok])), float(np.max(f[ok]))
        left.hist(f[ok], bins=np.linspace(min(lo, 0.9), max(hi, 1.1), 30), color="C0")
    left.axvline(1.0, color="k", lw=0.8, label=r"$|\lambda| = 1$")
    left.set_xlabel(r"largest eigenvalue modulus max $|\lambda|$")
    left.set_ylabel("samples")
    _legend(left)
    names = search.names
    i, j = params if len(names) > 1 else (0, 0)
    x, y = search.samples[:, i], search.samples[:, j]
    sc = right.scatter(x[ok], y[ok], c=np.log10(f[ok]), s=18, cmap=_cmap())
    right.figure.colorbar(sc, ax=right, label=r"log$_{10}$ max $|\lambda|$")
    if (~ok).any():
        right.plot(x[~ok], y[~ok], "x", color="0.5", ms=5, label="no gait found")
    for k, o in enumerate(search.best):
        right.plot(
            o.params[names[i]],
            o.params[names[j]],
            "*",
            color="C3",
            ms=12,
            label="refined optima" if k == 0 else None,
        )
    right.set_xlabel(param_label(search.model, names[i]))
    right.set_ylabel(param_label(search.model, names[j]))
    for a in (left, right):
        _style(a)
    if (~ok).any() or search.best:
        _legend(right)
    _title(left, title, search.model, f"{search.samples.shape[0]} samples")
    return left, right


__all__ = [name for name in dir() if name.startswith(("plot_", "animate"))]
