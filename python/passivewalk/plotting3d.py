"""Pictures of the 3-D walker: a strobe of the walker on the slope (legs, disk
feet, hip axle, footprints), its animation, and its angles over time; of a
described 3-D walker (``pw.DescribedWalker`` with ``space = 3``, a rimless
wheel, ``examples/walkers/*.toml``) the same drawn from its description:
each body a star from its centre of mass to its named points and joints,
disk contacts as circles, each physical body in its own colour through the
swaps.

Everything is drawn in the slope frame: x downhill, y to the walker's left,
z the slope normal. Each step of a trajectory is stored in its own frame: the
stance disk centre starts at the origin, and odd steps are mirrored, because
the stride map ends with a left-right mirror. The steps are put back end to
end here, with the mirror undone.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from .described import DescribedWalker
from .plotstyle import (
    _legend,
    _mark_events,
    _named,
    _step_indices,
    _style,
    _time_label,
    state_quantity,
    unit_of,
)
from .plotstyle import _title as title_2d
from .results import Trajectory
from .walker3d import Walker3D

_MIRROR = np.array([1.0, -1.0, 1.0])


def _leg_frame(psi: float, phi: float, theta: float) -> np.ndarray:
    """Rotation Rz(psi) Rx(phi) R(-y, theta): columns are the leg's axes."""
    cz, sz = math.cos(psi), math.sin(psi)
    cx, sx = math.cos(phi), math.sin(phi)
    cy, sy = math.cos(-theta), math.sin(-theta)
    rz = np.array([[cz, -sz, 0.0], [sz, cz, 0.0], [0.0, 0.0, 1.0]])
    rx = np.array([[1.0, 0.0, 0.0], [0.0, cx, -sx], [0.0, sx, cx]])
    ry = np.array([[cy, 0.0, sy], [0.0, 1.0, 0.0], [-sy, 0.0, cy]])
    return rz @ rx @ ry


class _Placement3D:
    """World positions of every sample's skeleton, steps laid end to end."""

    def __init__(self, traj: Trajectory) -> None:
        model = traj.model
        if not isinstance(model, Walker3D):
            raise ValueError(
                "traj: needs a trajectory of a passivewalk.Walker3D or a 3-D DescribedWalker"
            )
        if traj.times.size < 2:
            raise ValueError("traj: needs at least two samples")
        self.traj = traj
        self.model = model
        # steps end at their heelstrikes; of the samples at a heelstrike only
        # the first (before the impact) is the old step's (as in 2-D)
        self.step = _step_indices(traj)
        steps = int(self.step.max()) + 1
        # where each step's stance disk centre starts, in the world
        self.offset = np.zeros((steps + 1, 3))
        self.footprints: list[np.ndarray] = []
        for k in range(steps):
            rows = np.nonzero(self.step == k)[0]
            first = traj.states[rows[0]].copy()
            if k > 0:
                first[8:] = 0.0  # the post-impact row: the new step's own frame
            self.footprints.append(self.world(k, model.points(first)[3]))
            if k < len(traj.periods):
                last = traj.states[rows[-1]]
                c2 = model.points(last)[2]
                self.offset[k + 1] = self.offset[k] + self.sign(k) * np.array([c2[0], c2[1], 0.0])

    def sign(self, k: int) -> np.ndarray:
        return _MIRROR if k % 2 else np.ones(3)

    def world(self, k: int, p: np.ndarray) -> np.ndarray:
        return self.offset[k] + self.sign(k) * np.asarray(p)

    def skeleton(self, i: int) -> dict[str, np.ndarray]:
        """Legs (stance, swing: foot centre to hip end), axle, disks and the
        hip centre of sample ``i``, in the world."""
        k = int(self.step[i])
        x = self.traj.states[i].copy()
        if k > 0 and self.traj.states[i][8:].any() and i > 0 and self.step[i - 1] != k:
            x[8:] = 0.0
        m = self.model
        p = m.points(x)
        reach = m.leg.length - m.params["foot_radius"]
        r = m.params["foot_radius"]
        out: dict[str, np.ndarray] = {}
        ang = np.linspace(0.0, 2 * math.pi, 41)
        for name, centre, theta in (("stance", p[1], x[2]), ("swing", p[2], x[3])):
            frame = _leg_frame(x[0], x[1], theta)
            hip = centre + reach * frame[:, 2]
            out[name] = self.world(k, np.array([centre, hip]))
            if r > 0:
                disk = centre + r * (
                    np.outer(np.cos(ang), frame[:, 0]) + np.outer(np.sin(ang), frame[:, 2])
                )
                out[name + " disk"] = self.world(k, disk)
        out["axle"] = np.array([out["stance"][1], out["swing"][1]])
        out["hip"] = self.world(k, p[0])
        # which physical leg: the first step's stance leg keeps its colour
        out["swapped"] = np.array([k % 2])
        return out


def _is_described3d(model: Any) -> bool:
    return isinstance(model, DescribedWalker) and model.space == 3


class _DescribedPlacement3D:
    """World positions of a described 3-D walker's bodies at every sample,
    steps laid end to end (mirrored back where the description mirrors)."""

    def __init__(self, traj: Trajectory) -> None:
        model = traj.model
        if not _is_described3d(model):
            raise ValueError("traj: needs a trajectory of a 3-D DescribedWalker")
        assert isinstance(model, DescribedWalker)
        if traj.times.size < 2:
            raise ValueError("traj: needs at least two samples")
        d = model.description
        for b in d["bodies"]:
            axis = b.get("joint", {}).get("axis", [0.0, -1.0, 0.0])
            if not np.allclose(axis, [0.0, -1.0, 0.0], rtol=0.0, atol=1e-12):
                raise ValueError(
                    f"traj: body {b['name']!r} turns about {axis}: a 3-D strobe needs every "
                    "joint about the planar axis (0, -1, 0); plot_strobe draws its side view"
                )
        self.traj = traj
        self.model = model
        self.d = d
        self.ns = model.dim
        self.mirror = "mirror" in d
        self.step = _step_indices(traj)
        steps = int(self.step.max()) + 1
        ended = len(traj.periods)
        stance = d["stance"]
        land = next(c for c in d["contacts"] if c["name"] == model._impact_contact)
        # a step that ended keeps two samples at its impact: before it, and
        # after it (still about the old step's origin): that one is not drawn
        self.drawn = np.ones(traj.times.size, dtype=bool)
        self.offset = np.zeros((steps + 1, 3))
        self.footprints: list[np.ndarray] = []
        for k in range(steps):
            rows = np.nonzero(self.step == k)[0]
            self.footprints.append(self.world(k, model.contact_point(traj.states[rows[0]], stance)))
            if k < ended and rows.size >= 2:
                self.drawn[rows[-1]] = False
                c = model.point(traj.states[rows[-2]], land["centre"])
                self.offset[k + 1] = self.offset[k] + self.sign(k) * np.array([c[0], c[1], 0.0])
        # which physical body plays each role: role i of step k + 1 is the
        # body that played role ``from`` of step k
        names = [b["name"] for b in d["bodies"]]
        frm = [names.index(e["from"]) for e in d["swap"]]
        self.physical = [list(range(len(names)))]
        for _ in range(steps):
            prev = self.physical[-1]
            self.physical.append([prev[f] for f in frm])
        self.names = names

    def sign(self, k: int) -> np.ndarray:
        return _MIRROR if (self.mirror and k % 2) else np.ones(3)

    def world(self, k: int, p: np.ndarray) -> np.ndarray:
        return self.offset[k] + self.sign(k) * np.asarray(p)

    def frames(self, x: np.ndarray) -> tuple[list[np.ndarray], list[np.ndarray]]:
        """Each body's rotation and frame origin at internal state ``x``, in
        its step's frame (the root's origin the stance contact's centre)."""
        d, m = self.d, self.model
        rot = [
            _leg_frame(float(x[0]), float(x[1]), float(x[2 + i])) for i in range(len(d["bodies"]))
        ]
        centre = next(c for c in d["contacts"] if c["name"] == d["stance"])["centre"]
        origin = [m.point(x, centre)]
        for b in d["bodies"][1:]:
            p = self.names.index(b["parent"])
            origin.append(origin[p] + rot[p] @ np.asarray(b["joint"]["origin"]))
        return rot, origin

    def skeleton(self, i: int) -> dict[str, Any]:
        """Of sample ``i``: per role, its physical body's index, the star
        (centre of mass to its named points and joints) and its disks; the
        centres of mass; in the world."""
        k = int(self.step[i])
        x = self.traj.states[i]
        d = self.d
        rot, origin = self.frames(x)
        pts = self.model.points(x)
        bodies = []
        for j, b in enumerate(d["bodies"]):
            com = origin[j] + rot[j] @ np.asarray(b["com"])
            ends = [pts[p["name"]] for p in d["points"] if p["body"] == b["name"]]
            if "joint" in b:
                ends.append(origin[j])
            ends += [origin[c] for c, o in enumerate(d["bodies"]) if o.get("parent") == b["name"]]
            star = np.array([q for e in ends for q in (com, e)]) if ends else com[None, :]
            disks = []
            for c in d["contacts"]:
                if c["body"] == b["name"] and c["radius"] > 0:
                    a = np.linspace(0.0, 2 * math.pi, 41)
                    circle = pts[c["centre"]] + c["radius"] * (
                        np.outer(np.cos(a), rot[j][:, 0]) + np.outer(np.sin(a), rot[j][:, 2])
                    )
                    disks.append(self.world(k, circle))
            bodies.append(
                {
                    "body": self.physical[k][j],
                    "star": self.world(k, star),
                    "disks": disks,
                    "com": self.world(k, com),
                }
            )
        return {"bodies": bodies}


_BODY_MAPS = ("Blues", "Oranges", "Greens", "Purples", "Reds", "Greys")


def _draw_described(ax: Any, s: dict[str, Any], shade: float, disks: float = 1.0) -> list[Any]:
    """The bodies of one sample of a described 3-D walker: each physical body
    in its own colour, its centre of mass a dot."""
    import matplotlib

    arts = []
    for b in s["bodies"]:
        color = matplotlib.colormaps[_BODY_MAPS[b["body"] % len(_BODY_MAPS)]](shade)
        w = b["star"]
        arts += ax.plot(w[:, 0], w[:, 1], w[:, 2], color=color, lw=2)
        if disks > 0:
            for dk in b["disks"]:
                arts += ax.plot(dk[:, 0], dk[:, 1], dk[:, 2], color=color, lw=0.8, alpha=disks)
        c = b["com"]
        arts += ax.plot([c[0]], [c[1]], [c[2]], "o", color=color, ms=4)
    return arts


def _described_points(s: dict[str, Any]) -> np.ndarray:
    return np.vstack([b["star"] for b in s["bodies"]])


def _described_key(place: _DescribedPlacement3D) -> list[Any]:
    import matplotlib
    from matplotlib.lines import Line2D

    key = [
        Line2D(
            [],
            [],
            color=matplotlib.colormaps[_BODY_MAPS[i % len(_BODY_MAPS)]](0.8),
            lw=2,
            label=f"{name} (first step)" if len(place.names) > 1 else name,
        )
        for i, name in enumerate(place.names)
    ]
    key.append(Line2D([], [], ls="", marker="s", color="k", ms=5, label="footprints"))
    return key


def _axes3d(ax: Any) -> Any:
    import matplotlib.pyplot as plt

    if ax is None:
        fig = plt.figure(figsize=(8, 5))
        ax = fig.add_subplot(projection="3d")
    return ax


def _title(ax: Any, title: str | None, traj: Trajectory, what: str) -> None:
    title_2d(ax, title, traj.model, what)


def _units(traj: Trajectory) -> tuple[str, str]:
    """(length, time) units of the trajectory's model, as figure text."""
    return unit_of(traj.model, "length"), unit_of(traj.model, "time")


def _ground(ax: Any, place: Any, pts: np.ndarray) -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    pad = 0.2
    xs = np.linspace(lo[0] - pad, hi[0] + pad, 2)
    ys = np.linspace(lo[1] - pad, hi[1] + pad, 2)
    gx, gy = np.meshgrid(xs, ys)
    ax.plot_surface(gx, gy, 0 * gx, color="0.85", alpha=0.4, linewidth=0)
    f = np.array(place.footprints)
    ax.scatter(
        f[:, 0], f[:, 1], f[:, 2], color="k", marker="s", s=18, label="footprints (contacts)"
    )


def _equal(ax: Any, pts: np.ndarray, length: str = "l") -> None:
    lo, hi = pts.min(axis=0), pts.max(axis=0)
    mid = (lo + hi) / 2
    half = max(float(np.max(hi - lo)) / 2, 0.3)
    ax.set_xlim(mid[0] - half, mid[0] + half)
    ax.set_ylim(mid[1] - half, mid[1] + half)
    ax.set_zlim(0, 2 * half)
    ax.set_xlabel(f"x, downhill [{length}]", fontsize=9)
    ax.set_ylabel(f"y, to the left [{length}]", fontsize=9)
    ax.set_zlabel(f"z, slope normal [{length}]", fontsize=9)
    ax.tick_params(labelsize=8)


def _draw(ax: Any, s: dict[str, np.ndarray], shade: float, disks: float = 1.0) -> list[Any]:
    """The legs (and, drawn with opacity ``disks``, their disk feet), the
    axle and the hip of one sample."""
    import matplotlib

    maps = (matplotlib.colormaps["Blues"], matplotlib.colormaps["Oranges"])
    swapped = int(s["swapped"][0])
    arts = []
    for role, name in enumerate(("stance", "swing")):
        color = maps[(role + swapped) % 2](shade)
        w = s[name]
        arts += ax.plot(w[:, 0], w[:, 1], w[:, 2], color=color, lw=2)
        if name + " disk" in s and disks > 0:
            d = s[name + " disk"]
            arts += ax.plot(d[:, 0], d[:, 1], d[:, 2], color=color, lw=0.8, alpha=disks)
    a = s["axle"]
    arts += ax.plot(a[:, 0], a[:, 1], a[:, 2], color="0.3", lw=2)
    h = s["hip"]
    arts += ax.plot([h[0]], [h[1]], [h[2]], "o", color="C3", ms=5)
    return arts


def plot_strobe_3d(
    traj: Trajectory, ax: Any = None, frames: int = 10, title: str | None = None
) -> Any:
    """A strobe of the 3-D walker on the slope.

    The two legs have their own colours (blue: the first step's stance leg,
    orange: the other), shaded from light (early) to dark (late). The disk feet
    are drawn faintly, the footprints (where each step's stance disk touched
    down) as black squares; the hip axle grey, the hip centre red. A described
    3-D walker: each body a star from its centre of mass (a dot) to its named
    points and joints, in its own colour (kept through the swaps), disk
    contacts as faint circles. Axes in the model's length unit.

    Parameters
    ----------
    traj : Trajectory
        From ``Walker3D.simulate`` or a 3-D ``DescribedWalker``'s, at least
        two samples.
    ax : mpl_toolkits.mplot3d.axes3d.Axes3D, optional
        3-D axes to draw on; ``None``: a new figure.
    frames : int, optional
        Number of stick figures, spread over the trajectory.
    title : str, optional
        The title (default: one naming the model).

    Returns
    -------
    mpl_toolkits.mplot3d.axes3d.Axes3D
        The 3-D axes.

    Raises
    ------
    ValueError
        ``traj``: not a trajectory of a Walker3D or a 3-D DescribedWalker
        (whose joints all turn about the planar axis), or fewer than two
        samples.
    """
    import matplotlib
    from matplotlib.lines import Line2D

    if _is_described3d(traj.model):
        return _strobe_described(traj, ax, frames, title)
    ax = _axes3d(ax)
    place = _Placement3D(traj)
    n = len(traj.times)
    picks = np.unique(np.linspace(0, n - 1, max(frames, 2)).round().astype(int))
    pts = []
    t0, t1 = float(traj.times[0]), float(traj.times[-1])
    for i in picks:
        s = place.skeleton(int(i))
        shade = 0.35 + 0.65 * (float(traj.times[i]) - t0) / ((t1 - t0) or 1.0)
        _draw(ax, s, shade, disks=0.25)
        pts += [s["stance"], s["swing"]]
    allp = np.vstack(pts)
    length, time = _units(traj)
    _ground(ax, place, allp)
    _equal(ax, allp, length)
    maps = (matplotlib.colormaps["Blues"], matplotlib.colormaps["Oranges"])
    key = [
        Line2D([], [], color=maps[0](0.8), lw=2, label="leg 1 (stance first)"),
        Line2D([], [], color=maps[1](0.8), lw=2, label="leg 2 (swing first)"),
        Line2D([], [], color="0.3", lw=2, label="hip axle"),
        Line2D([], [], ls="", marker="o", color="C3", ms=5, label="hip centre"),
        Line2D([], [], ls="", marker="s", color="k", ms=5, label="footprints"),
    ]
    ax.legend(handles=key, loc="upper left", fontsize=8, framealpha=0.85)
    _title(
        ax,
        title,
        traj,
        f"strobe, t = {t0:.2f} to {t1:.2f} {time} (light to dark)",
    )
    return ax


def _strobe_described(traj: Trajectory, ax: Any, frames: int, title: str | None) -> Any:
    """:func:`plot_strobe_3d` of a described 3-D walker."""
    place = _DescribedPlacement3D(traj)
    ax = _axes3d(ax)
    drawable = np.nonzero(place.drawn)[0]
    picks = drawable[
        np.unique(np.linspace(0, drawable.size - 1, max(frames, 2)).round().astype(int))
    ]
    t0, t1 = float(traj.times[0]), float(traj.times[-1])
    pts = []
    for i in picks:
        s = place.skeleton(int(i))
        shade = 0.35 + 0.65 * (float(traj.times[i]) - t0) / ((t1 - t0) or 1.0)
        _draw_described(ax, s, shade, disks=0.25)
        pts.append(_described_points(s))
    allp = np.vstack(pts)
    length, time = _units(traj)
    _ground(ax, place, allp)
    _equal(ax, allp, length)
    ax.legend(handles=_described_key(place), loc="upper left", fontsize=8, framealpha=0.85)
    _title(ax, title, traj, f"strobe, t = {t0:.2f} to {t1:.2f} {time} (light to dark)")
    return ax


def plot_angles_3d(traj: Trajectory, ax: Any = None, title: str | None = None) -> Any:
    """Heading, bank and the two pitch angles over time, heelstrikes marked.

    Angles in rad, time in the model's unit (``sqrt(l/g)``, or s).

    Parameters
    ----------
    traj : Trajectory
        From ``Walker3D.simulate``.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; ``None``: a new figure.
    title : str, optional
        The title.

    Returns
    -------
    matplotlib.axes.Axes
        The axes drawn on.

    Raises
    ------
    ValueError
        ``traj``: without the model that made it.
    """
    import matplotlib.pyplot as plt

    if ax is None:
        _, ax = plt.subplots(figsize=(7, 3.5))
    model = traj.model
    if model is None:
        raise ValueError("traj: needs the model that made it (Model.simulate sets it)")
    names = model.internal_names
    for a in model.angle_names():
        what = state_quantity(model, a)[0]
        ax.plot(traj.times, traj.states[:, names.index(a)], label=_named(what, a))
    _mark_events(ax, traj)
    ax.set_xlabel(_time_label(model))
    ax.set_ylabel("angle [rad]")
    _style(ax)
    _legend(ax, loc="upper center", bbox_to_anchor=(0.5, -0.25), ncol=3)
    _title(ax, title, traj, "heading, bank and pitches")
    return ax


def animate_3d(
    traj: Trajectory,
    path: str | None = None,
    fps: int = 20,
    frames: int | None = None,
    title: str | None = None,
) -> Any:
    """An animation of the 3-D walker (drawn as in :func:`plot_strobe_3d`).

    Parameters
    ----------
    traj : Trajectory
        From ``Walker3D.simulate`` or a 3-D ``DescribedWalker``'s, at least
        two samples.
    path : str, optional
        Save to this file (.gif with Pillow).
    fps : int, optional
        Frames per second of simulated time.
    frames : int, optional
        Number of frames instead (at least 2).
    title : str, optional
        The title.

    Returns
    -------
    matplotlib.animation.FuncAnimation
        The animation.

    Raises
    ------
    ValueError
        ``traj``: not of a Walker3D or a 3-D DescribedWalker, or too short;
        ``frames``: fewer than 2.
    """
    import matplotlib.pyplot as plt
    from matplotlib import animation

    described = _is_described3d(traj.model)
    place: Any = _DescribedPlacement3D(traj) if described else _Placement3D(traj)
    t = traj.times
    n = frames if frames is not None else max(2, int(round((t[-1] - t[0]) * fps)) + 1)
    if n < 2:
        raise ValueError(f"frames: must be at least 2, got {n}")
    # (a described walker's sample after an impact, about the old origin, is
    # not drawn: the one at the same time about the new origin is)
    ok = np.nonzero(place.drawn)[0] if described else np.arange(len(t))
    at = np.searchsorted(t[ok], np.linspace(t[0], t[-1], n)).clip(0, ok.size - 1)
    picks = [int(ok[i]) for i in at]
    fig = plt.figure(figsize=(7, 5))
    ax = fig.add_subplot(projection="3d")
    sk = [place.skeleton(i) for i in picks]
    if described:
        allp = np.vstack([_described_points(s) for s in sk])
    else:
        allp = np.vstack([np.vstack([s["stance"], s["swing"]]) for s in sk])
    length, time = _units(traj)
    _ground(ax, place, allp)
    _equal(ax, allp, length)
    _title(ax, title, traj, "walking")
    import matplotlib
    from matplotlib.lines import Line2D

    maps = (matplotlib.colormaps["Blues"], matplotlib.colormaps["Oranges"])
    key = [
        Line2D([], [], color=maps[0](0.8), lw=2, label="leg 1 (stance first)"),
        Line2D([], [], color=maps[1](0.8), lw=2, label="leg 2 (swing first)"),
        Line2D([], [], ls="", marker="s", color="k", ms=5, label="footprints"),
    ]
    if described:
        key = _described_key(place)
    draw = _draw_described if described else _draw
    ax.legend(handles=key, loc="upper left", fontsize=8, framealpha=0.85)
    clock = ax.text2D(0.99, 0.97, "", transform=ax.transAxes, ha="right", va="top", fontsize=9)
    drawn: list[Any] = []

    def update(j: int) -> list[Any]:
        for a in drawn:
            a.remove()
        drawn.clear()
        drawn.extend(draw(ax, sk[j], 0.8, disks=0.6))
        clock.set_text(f"t = {t[picks[j]]:.2f} {time}")
        return [*drawn, clock]

    anim = animation.FuncAnimation(fig, update, frames=len(picks), interval=1000 / fps, blit=False)
    if path is not None:
        writer = animation.PillowWriter(fps=fps) if str(path).lower().endswith(".gif") else None
        anim.save(path, writer=writer)
    return anim
