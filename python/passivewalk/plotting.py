"""Plots a researcher would otherwise make by hand. Takes results; the
computing modules never import matplotlib."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

from .results import Trajectory

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def _axes(ax: Axes | None) -> Axes:
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt

    _, ax = plt.subplots(figsize=(7, 4))
    return ax


def plot_angles(traj: Trajectory, ax: Axes | None = None, title: str | None = None) -> Axes:
    """Leg angles (from the slope normal) against time: stance and swing leg."""
    ax = _axes(ax)
    model = traj.model
    names = model.state_names if model is not None else ()
    t = traj.times
    x = traj.states
    if names[:1] == ("theta",) and len(names) >= 3 and names[2] == "phi":
        ax.plot(t, x[:, 0], label=r"stance leg $\theta$")
        ax.plot(t, x[:, 0] - x[:, 2], label=r"swing leg $\theta-\phi$")
    else:
        n = x.shape[1] // 2
        labels = model.angle_names() if model is not None else tuple(f"q{i}" for i in range(n))
        for i in range(n):
            ax.plot(t, x[:, i], label=labels[i] if i < len(labels) else f"q{i}")
    for te in traj.event_times:
        ax.axvline(te, color="0.7", lw=0.8, ls=":")
    ax.set_xlabel(r"time $[\sqrt{l/g}]$")
    ax.set_ylabel("angle [rad]")
    ax.legend(loc="best", fontsize=8)
    if title:
        ax.set_title(title)
    return ax


def _rotate(points: np.ndarray, slope: float) -> np.ndarray:
    """Slope frame (x downhill along the slope, y normal) -> world frame."""
    c, s = math.cos(slope), math.sin(slope)
    r = np.array([[c, s], [-s, c]])
    return np.asarray(points @ r.T)


def plot_strobe(
    traj: Trajectory, ax: Axes | None = None, frames: int = 12, title: str | None = None
) -> Axes:
    """A stick-figure strobe of the walker going down the slope."""
    ax = _axes(ax)
    model = traj.model
    if model is None:
        raise ValueError("traj: needs the model that made it (Model.simulate sets it)")
    slope = model.slope
    contacts = [0.0]
    for k in range(traj.steps):
        before = _state_before_event(traj, k)
        contacts.append(contacts[-1] + model.step_length(before, traj.section_states[k]))
    t = traj.times
    picks = np.unique(np.linspace(0, len(t) - 1, max(frames, 2)).round().astype(int))
    events = list(traj.event_times)
    cmap = _cmap()
    for j, i in enumerate(picks):
        k = int(np.searchsorted(events, t[i], side="right")) if events else 0
        # the sample just before an event belongs to the old step
        if k > 0 and i + 1 < len(t) and t[i] == events[k - 1] and (i == 0 or t[i - 1] != t[i]):
            k -= 1
        kk = min(k, len(contacts) - 1, traj.section_states.shape[0] - 1)
        shift = model.contact_origin(traj.section_states[kk])
        origin = np.array([contacts[min(k, len(contacts) - 1)] - shift, 0.0])
        color = cmap(j / max(len(picks) - 1, 1))
        for line in model.skeleton(traj.states[i]):
            w = _rotate(line + origin, slope)
            ax.plot(w[:, 0], w[:, 1], color=color, lw=1.5, solid_capstyle="round")
        masses: Any = getattr(model, "skeleton_masses", None)
        if masses is not None:
            w = _rotate(masses(traj.states[i]) + origin, slope)
            ax.plot(w[:, 0], w[:, 1], "o", color=color, ms=5)
    span = np.array([[-1.0, 0.0], [contacts[-1] + 1.0, 0.0]])
    g = _rotate(span, slope)
    ax.plot(g[:, 0], g[:, 1], color="k", lw=1)
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    if title:
        ax.set_title(title)
    return ax


def _cmap() -> Any:
    import matplotlib

    return matplotlib.colormaps["viridis"]


def _state_before_event(traj: Trajectory, k: int) -> np.ndarray:
    te = traj.event_times[k]
    idx = np.nonzero(traj.times == te)[0]
    return np.asarray(traj.states[idx[0]])
