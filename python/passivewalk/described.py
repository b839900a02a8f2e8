"""Walkers from descriptions: any planar passive walker given as data.

A description is a plain dictionary (or the same layout in a TOML walker
file, see ``docs/describe-a-walker.md``): the body tree (``bodies``, each
with its mass, radius of gyration, centre of mass, point masses and the
revolute joint to its parent, possibly sprung and damped), named ``points``,
``contacts`` (round feet rolling on the slope; radius 0 for a point foot),
``modes`` (the joints each holds, its guards: a contact's or a point's
height, a joint at its stop, the sign of a holding torque, with acceptance
conditions and outcomes), ``impacts`` (plastic contact of a foot, joints held
or released), the leg ``swap`` and the Poincare ``section``. The engine
checks it and names the field at fault (``bodies[1].parent: no body named
'thigh'``).

``DescribedWalker(description)`` runs it: strides, their exact Jacobians,
gait search, continuation in any numeric field by its dotted path
(``"bodies.swing_leg.mass"``, ``"contacts.swing_foot.radius"``,
``"points.hip.local[2]"``), save and load, energy and momentum checks and the
plots, like every other model. ``Walker2D.describe()`` gives the description
of any planar walker the package builds, a place to start from.
"""

from __future__ import annotations

import copy
import json
import math
import re
from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from . import _core, asymptotics
from . import _validate as v
from ._validate import FloatArray
from .models import Model
from .params import Parameter, slope_parameter

#: keys of list items named by their ``name`` (paths use the name)
_NAMED_LISTS = ("bodies", "points", "contacts", "modes", "guards", "impacts")
#: numeric fields that are not parameters (signs of permutations and rules)
_NOT_PARAMETERS = ("sign",)
_INDICES = re.compile(r"\[(\d+)\]")


def _numeric_leaves(node: Any, prefix: str) -> Iterator[tuple[str, float]]:
    """(dotted path, value) of every real number in a description."""
    if isinstance(node, bool) or node is None or isinstance(node, str):
        return
    if isinstance(node, int | float):
        yield prefix, float(node)
        return
    if isinstance(node, Mapping):
        for k, val in node.items():
            if k in _NOT_PARAMETERS or k in ("swap", "parameters"):
                continue
            yield from _numeric_leaves(val, f"{prefix}.{k}" if prefix else k)
        return
    if isinstance(node, list):
        key = prefix.rsplit(".", 1)[-1]
        for i, item in enumerate(node):
            if key in _NAMED_LISTS and isinstance(item, Mapping) and "name" in item:
                yield from _numeric_leaves(item, f"{prefix}.{item['name']}")
            elif isinstance(item, Mapping) and key == "held" and "joint" in item:
                yield from _numeric_leaves(item, f"{prefix}.{item['joint']}")
            else:
                yield from _numeric_leaves(item, f"{prefix}[{i}]")


def _links(description: Mapping[str, Any]) -> dict[str, list[str]]:
    """The description's named parameters (``parameters = {foot_radius =
    ["contacts.stance_foot.radius", "contacts.swing_foot.radius"]}``):
    one value for several fields, checked."""
    links = description.get("parameters", {})
    if not isinstance(links, Mapping):
        raise ValueError("parameters: must be a table of name = [dotted paths]")
    fields = dict(_numeric_leaves({k: v for k, v in description.items() if k != "parameters"}, ""))
    out: dict[str, list[str]] = {}
    for name, paths in links.items():
        if isinstance(paths, str):
            paths = [paths]
        if not isinstance(paths, list) or not paths or not all(isinstance(p, str) for p in paths):
            raise ValueError(f"parameters.{name}: must be a list of dotted paths")
        if name in fields:
            raise ValueError(f"parameters.{name}: is already a field's path")
        for p in paths:
            if p not in fields:
                raise ValueError(
                    f"parameters.{name}: {p!r} is not a numeric field of the description"
                )
        out[str(name)] = list(paths)
    return out


def parameters(description: Mapping[str, Any]) -> dict[str, float]:
    """Every numeric field of a description, by its dotted path.

    Items of lists are named by their ``name`` (held joints by their joint),
    entries of vectors by ``[k]``; signs (leg swap, release and torque rules)
    are not parameters.

    Parameters
    ----------
    description : dict
        A description (the layout of a TOML walker file).

    Returns
    -------
    dict of str to float
        In the description's order, e.g. ``{"slope": 0.02,
        "bodies.stance_leg.mass": 0.1, "points.hip.local[2]": 1.0, ...}``
        (units: the field's own, see ``docs/describe-a-walker.md``).
    """
    fields = dict(_numeric_leaves(description, ""))
    named = {name: fields[paths[0]] for name, paths in _links(description).items()}
    return named | fields


def with_parameter(description: Mapping[str, Any], path: str, value: float) -> dict[str, Any]:
    """A copy of a description with one numeric field changed.

    Parameters
    ----------
    description : dict
        A description (the layout of a TOML walker file).
    path : str
        The field's dotted path, one of ``parameters(description)``.
    value : float
        Its new value (the field's unit).

    Returns
    -------
    dict
        The changed copy; ``description`` is untouched.

    Raises
    ------
    ValueError
        ``param``: ``path`` is not a numeric field of the description.
    """
    links = _links(description)
    if path in links:
        d = dict(description)
        for p in links[path]:
            d = with_parameter(d, p, value)
        return d
    known = parameters(description)
    if path not in known:
        close = [p for p in known if p.endswith(path.rsplit(".", 1)[-1])][:6]
        hint = f"; e.g. {close}" if close else ""
        raise ValueError(f"param: {path!r} is not a numeric field of the description{hint}")
    d = copy.deepcopy(dict(description))
    node: Any = d
    parts = path.split(".")
    for i, part in enumerate(parts):
        last = i == len(parts) - 1
        # a key, then its indices: "local[2]", "inertia[0][1]"
        key = part.split("[", 1)[0]
        indices = [int(k) for k in _INDICES.findall(part[len(key) :])]
        if isinstance(node, list):
            # an item named by its name (or a held joint by its joint)
            node = next(it for it in node if it.get("name", it.get("joint")) == key)
            continue
        if not indices:
            if last:
                node[key] = float(value)
            else:
                node = node[key]
            continue
        target = node[key]
        for k in indices[:-1]:
            target = target[k]
        if last:
            target[indices[-1]] = float(value)
        else:
            node = target[indices[-1]]
    return d


def _to_json(description: Any) -> str:
    if isinstance(description, str):
        return description
    if not isinstance(description, Mapping):
        raise ValueError(
            f"description: must be a mapping (a dict, or a walker file's tables), "
            f"got {type(description).__name__}"
        )
    try:
        return json.dumps(description, allow_nan=False)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"description: {exc}") from None


class DescribedWalker(Model):
    """A planar passive walker given as a description (see the module doc).

    Parameters
    ----------
    description : dict or str
        The description (the layout of a TOML walker file), or its JSON text.
    reference_gait : sequence of float, optional
        A section state near a gait (a walker file's ``[gait] guess``);
        ``find_gait(walker)`` starts there first.
    source : str, optional
        Where the walker comes from (kept in files).

    Raises
    ------
    ValueError
        A field of the description is missing, unknown, of the wrong type or
        out of range; the message names it.
    """

    _extras = ("reference_gait", "source")

    #: a description's numeric fields, by the last part of their paths
    #: (``bodies.swing_leg.mass`` is a ``mass``)
    PARAMETERS = (
        slope_parameter(),
        Parameter("gravity", "acceleration", "", "positive", 1.0),
        Parameter("leg_length", "length", "the length scale (a stride's time limit)", "positive"),
        Parameter("mass", "mass", "", "non-negative"),
        Parameter(
            "gyration", "length", "radius of gyration about the centre of mass", "non-negative"
        ),
        Parameter("com", "length", "body frame (forward, 0, up)"),
        Parameter("inertia", "inertia", "about the centre of mass, body frame"),
        Parameter("local", "length", "body frame (forward, 0, up)"),
        Parameter("origin", "length", "in the parent's frame"),
        Parameter("at", "length", "body frame (forward, 0, up)"),
        Parameter("radius", "length", "", "non-negative"),
        Parameter("stiffness", "stiffness", "joint spring", "non-negative"),
        Parameter("damping", "damping", "joint damper", "non-negative"),
        Parameter("angle", "angle", ""),
        Parameter("stop", "angle", "joint stop"),
        # the named parameters the builders write (one value for several fields)
        Parameter("hip_mass", "mass", "point mass at the hip", "non-negative"),
        Parameter("foot_radius", "length", "", "non-negative"),
        Parameter("hip_spacing", "length", "between the legs' hips along the axle"),
    )
    FIELDS_BY_LAST_PART = True

    def title_name(self) -> str:
        """What figure titles call this walker: its source, else its name.

        Returns
        -------
        str
            ``source``, or "described walker 'NAME'".
        """
        return self.source or f"described walker {self.name!r}"

    def __init__(
        self,
        description: Mapping[str, Any] | str,
        reference_gait: Any = None,
        source: str = "",
    ) -> None:
        if isinstance(description, str):
            try:
                description = json.loads(description)
            except json.JSONDecodeError as exc:
                raise ValueError(f"description: not JSON ({exc})") from None
        links = _links(description) if isinstance(description, Mapping) else {}
        engine_part = (
            {k: val for k, val in description.items() if k != "parameters"}
            if isinstance(description, Mapping)
            else description
        )
        self._engine = _core.Engine.described(_to_json(engine_part))
        #: the description with every default written out (and its named
        #: parameters, ``parameters``, when it has them)
        self.description: dict[str, Any] = json.loads(self._engine.description())
        if links:
            self.description["parameters"] = links
        self._params = parameters(self.description)
        if reference_gait is not None:
            g = v.as_vector(reference_gait, "reference_gait")
            if g.shape[0] not in (self.dim, self.section_dim):
                raise ValueError(
                    f"reference_gait: must have {self.dim} (full state) or "
                    f"{self.section_dim} (section) entries, got {g.shape[0]}"
                )
            reference_gait = tuple(float(x) for x in g)
        self.reference_gait: tuple[float, ...] | None = reference_gait
        if not isinstance(source, str):
            raise ValueError(f"source: must be a string, got {source!r}")
        self.source = source
        d = self.description
        #: 2 (planar) or 3; in 3-D the coordinates start with heading and bank
        self.space = int(d.get("space", 2))
        self._base = ("heading", "bank") if self.space == 3 else ()
        self._bodies = [b["name"] for b in d["bodies"]]
        self._parent = [
            self._bodies.index(b["parent"]) if "parent" in b else -1 for b in d["bodies"]
        ]
        self._points = {p["name"]: i for i, p in enumerate(d["points"])}
        self._contacts = {c["name"]: c for c in d["contacts"]}
        self._impact_contact = (
            d["impacts"][0]["contact"] if d["impacts"] else d["section"]["contact"]
        )

    def __reduce__(self) -> tuple[Any, ...]:
        return (DescribedWalker, (self.description, self.reference_gait, self.source))

    def __repr__(self) -> str:
        return (
            f"DescribedWalker({self.description['name']!r}, slope={self.slope!r}, "
            f"bodies={self._bodies!r})"
        )

    def __hash__(self) -> int:
        return hash(("DescribedWalker", self.description["name"], self.slope))

    @property
    def name(self) -> str:
        return str(self.description["name"])

    def replace(self, **changes: Any) -> DescribedWalker:
        """A copy with numeric fields changed, by dotted path.

        Parameters
        ----------
        **changes : float
            New values by dotted path (see ``parameters``):
            ``walker.replace(slope=0.02)``,
            ``walker.replace(**{"bodies.swing_leg.mass": 0.5})``.

        Returns
        -------
        DescribedWalker
            The changed walker, with this one's reference gait and source.

        Raises
        ------
        ValueError
            A path is not a numeric field, or the changed description is bad.
        """
        d: dict[str, Any] = self.description
        for path, value in changes.items():
            d = with_parameter(d, path, v.finite(value, path))
        return DescribedWalker(d, self.reference_gait, self.source)

    # ----- names --------------------------------------------------------
    @property
    def state_names(self) -> tuple[str, ...]:  # type: ignore[override]
        """Each body's absolute angle from the slope normal (by body name),
        then its rate (``<body>_rate``)."""
        coords = (*self._base, *self._bodies)
        return coords + tuple(f"{c}_rate" for c in coords)

    @property
    def internal_names(self) -> tuple[str, ...]:
        """The state; in 3-D then the stance disk centre's position (x
        downhill, y to the left), integrated for drawing."""
        extra = ("stance_disk_x", "stance_disk_y") if self.space == 3 else ()
        return self.state_names + extra

    def angle_names(self) -> tuple[str, ...]:
        """The angles of the state.

        Returns
        -------
        tuple of str
            Heading and bank (3-D), then one per body.
        """
        return (*self._base, *self._bodies)

    @property
    def section_names(self) -> tuple[str, ...]:  # type: ignore[override]
        z = self.project(np.arange(self.dim, dtype=float))
        return tuple(self.state_names[int(i)] for i in z)

    @property
    def body_names(self) -> tuple[str, ...]:
        return tuple(self._bodies)

    # ----- geometry -------------------------------------------------------
    def total_mass(self) -> float:
        """The walker's total mass.

        Returns
        -------
        float
            Bodies and point masses together (mass unit).
        """
        return float(
            sum(
                b["mass"] + sum(pm["mass"] for pm in b.get("point_masses", []))
                for b in self.description["bodies"]
            )
        )

    def gravity(self) -> float:
        """The description's gravitational acceleration.

        Returns
        -------
        float
            1 for a nondimensional walker, else m/s^2.
        """
        return float(self.description["gravity"])

    @property
    def leg_length(self) -> float:
        return float(self.description["leg_length"])

    def point(self, x: Any, name: str) -> FloatArray:
        """A named point of the walker.

        Parameters
        ----------
        x : array_like, shape (dim,)
            A state (rad, rad per time unit).
        name : str
            A point of the description's ``points``.

        Returns
        -------
        ndarray, shape (2,)
            Its position in the slope frame (along the slope, normal to it;
            length unit).

        Raises
        ------
        ValueError
            ``name``: no such point.
        """
        if name not in self._points:
            raise ValueError(f"name: no point named {name!r}; known: {sorted(self._points)}")
        return np.asarray(self._engine.named_points(self.internal_state(x)))[self._points[name]]

    def points(self, x: Any) -> dict[str, FloatArray]:
        """Every named point of the walker.

        Parameters
        ----------
        x : array_like, shape (dim,)
            A state (rad, rad per time unit).

        Returns
        -------
        dict of str to ndarray, shape (2,)
            Slope-frame positions by point name (length unit).
        """
        p = np.asarray(self._engine.named_points(self.internal_state(x)))
        return {n: p[i] for n, i in self._points.items()}

    def contact_point(self, x: Any, contact: str) -> FloatArray:
        """The lowest point of a contact (a foot's point on the ground).

        Parameters
        ----------
        x : array_like, shape (dim,)
            A state (rad, rad per time unit).
        contact : str
            A contact of the description's ``contacts``.

        Returns
        -------
        ndarray, shape (2,)
            Slope-frame position (length unit).

        Raises
        ------
        ValueError
            ``contact``: no such contact.
        """
        return np.asarray(self._engine.contact_point(self.internal_state(x), contact))

    def angular_momentum(self, x: Any, about: Any, bodies: list[str] | None = None) -> float:
        """Angular momentum of bodies of the walker about a point.

        Parameters
        ----------
        x : array_like, shape (dim,)
            A state (rad, rad per time unit).
        about : array_like, shape (2,)
            The point, slope frame (length unit).
        bodies : list of str, optional
            The bodies counted (all when None).

        Returns
        -------
        float
            Counter-clockwise angular momentum (mass length^2 per time unit).

        Raises
        ------
        ValueError
            ``bodies``: a name is not a body of the walker.
        """
        a = v.as_vector(about, "about", self.space)
        h = self._engine.angular_momentum(self.internal_state(x), [float(c) for c in a], bodies)
        return float(h[0]) if self.space == 2 else np.asarray(h)  # type: ignore[return-value]

    def body_origins(self, x: Any) -> FloatArray:
        """Each body's frame origin: its joint to the parent.

        The root's origin is the stance contact's centre.

        Parameters
        ----------
        x : array_like, shape (dim,)
            A state (rad, rad per time unit).

        Returns
        -------
        ndarray, shape (n_bodies, 2)
            Slope-frame positions in body order (length unit).
        """
        xi = self.internal_state(x)
        d = self.description
        if self.space == 3:
            raise ValueError("model: body origins are drawn for planar walkers only")
        stance = self._contacts[d["stance"]]
        out = np.zeros((len(self._bodies), 2))
        out[0] = self.point(xi, stance["centre"])
        for i, b in enumerate(d["bodies"][1:], start=1):
            p = self._parent[i]
            o = b["joint"]["origin"]
            out[i] = out[p] + _rotate(xi[p], o[0], o[2])
        return out

    def skeleton(self, x: FloatArray) -> list[FloatArray]:
        """Polylines drawing the walker.

        Parameters
        ----------
        x : ndarray, shape (dim,)
            A state (rad, rad per time unit).

        Returns
        -------
        list of ndarray, shape (k, 2)
            Each body from its origin through its joints to children and its
            named points (in order along the body), then an arc for each
            round foot; slope frame (length unit). In 3-D the side view
            (along the slope and normal to it) of each body through its
            named points.
        """
        xi = self.internal_state(x)
        d = self.description
        if self.space == 3:
            # the side view (along the slope, normal to it): each body
            # through its named points, in order along the body
            named = {k: p[[0, 2]] for k, p in self.points(xi).items()}
            lines3: list[FloatArray] = []
            for b in d["bodies"]:
                on = sorted(
                    (p for p in d["points"] if p["body"] == b["name"]), key=lambda p: p["local"][2]
                )
                line = [named[p["name"]] for p in on]
                if "joint" in b:
                    # the joint, seen from the side: a named point of the
                    # parent there (the hip, whatever the spacing)
                    o = b["joint"]["origin"]
                    at = [
                        p["name"]
                        for p in d["points"]
                        if p["body"] == b["parent"]
                        and abs(p["local"][0] - o[0]) < 1e-12
                        and abs(p["local"][2] - o[2]) < 1e-12
                    ]
                    if at:
                        line.append(named[at[0]])
                if len(line) > 1:
                    lines3.append(np.array(line))
            return lines3
        origins = self.body_origins(xi)
        lines = []
        for i, b in enumerate(d["bodies"]):
            local = [(0.0, 0.0)]
            local += [
                (c["joint"]["origin"][0], c["joint"]["origin"][2])
                for c in d["bodies"]
                if c.get("parent") == b["name"]
            ]
            local += [(p["local"][0], p["local"][2]) for p in d["points"] if p["body"] == b["name"]]
            local.sort(key=lambda fu: fu[1])
            pts = np.array([origins[i] + _rotate(xi[i], f, u) for f, u in local])
            if len(pts) > 1:
                lines.append(pts)
        for c in d["contacts"]:
            if c["radius"] > 0:
                i = self._bodies.index(c["body"])
                centre = self.point(xi, c["centre"])
                ang = np.linspace(-0.9, 0.9, 25) + xi[i] - math.pi / 2
                lines.append(centre + c["radius"] * np.column_stack([np.cos(ang), np.sin(ang)]))
        return lines

    def skeleton_masses(self, x: FloatArray) -> FloatArray:
        """Where the point masses sit (drawn as dots).

        Parameters
        ----------
        x : ndarray, shape (dim,)
            A state (rad, rad per time unit).

        Returns
        -------
        ndarray, shape (k, 2)
            Slope-frame positions of the point masses with mass (length unit).
        """
        xi = self.internal_state(x)
        if self.space == 3:
            return np.zeros((0, 2))
        origins = self.body_origins(xi)
        out = [
            origins[i] + _rotate(xi[i], pm["at"][0], pm["at"][2])
            for i, b in enumerate(self.description["bodies"])
            for pm in b.get("point_masses", [])
            if pm["mass"] > 0
        ]
        return np.array(out).reshape(-1, 2)

    def step_length(self, before_impact: FloatArray, start: FloatArray | None = None) -> float:
        """Advance of the contact point over a step, rolling included.

        Parameters
        ----------
        before_impact : ndarray, shape (dim,)
            The state just before heelstrike.
        start : ndarray, shape (dim,), optional
            The state the step started from (at heelstrike when omitted).

        Returns
        -------
        float
            From the stance contact at ``start`` to the landing foot's
            contact at heelstrike (length unit).
        """
        if self.space == 3 and start is not None:
            # rolling in 3-D is not a function of the angles: simulate the
            # step; the last row is just after the impact (the new stance
            # contact, mirrored left-right, its downhill position unchanged)
            x0 = v.as_vector(start, "start", self.dim)
            traj = self.simulate(x0, steps=1)
            if traj.status != "ok" or not len(traj.periods):
                raise ValueError("start: the step from this state does not end in an impact")
            after = np.asarray(traj.states[-1])
            stance = self.description["stance"]
            return float(self.contact_point(after, stance)[0] - self.contact_point(x0, stance)[0])
        s = before_impact if start is None else start
        land = self.contact_point(before_impact, self._impact_contact)
        return float(land[0] - self.contact_point(s, self.description["stance"])[0])

    def contact_origin(self, start: FloatArray) -> float:
        """Where the stance contact is at the start of a step.

        Parameters
        ----------
        start : ndarray, shape (dim,)
            The state at the start of the step.

        Returns
        -------
        float
            Its slope-frame coordinate along the slope (length unit).
        """
        return float(self.contact_point(start, self.description["stance"])[0])

    # ----- gaits ------------------------------------------------------------
    def guess(self, gait: str = "long") -> FloatArray:
        """A state to start a gait search from.

        Parameters
        ----------
        gait : {"long", "short", "reference"}
            "reference": the walker file's gait; "long", "short": the
            simplest walker's small-slope formulas for the hip's angle about
            the stance contact and its rate (scaled by sqrt(g / leg), leg
            from the hip to the ground), every other body turning at
            ``rate cos(2 theta)`` (the swing leg just after heelstrike).

        Returns
        -------
        ndarray, shape (dim,)
            A state on the section (rad, rad per time unit).

        Raises
        ------
        ValueError
            ``gait``: an unknown name, or no reference gait; ``slope``: not
            positive (the formulas need a downhill slope).
        """
        if gait == "reference":
            if self.reference_gait is None:
                raise ValueError("gait: this walker has no reference gait")
            g = np.array(self.reference_gait)
            return g if g.shape[0] == self.dim else self.lift(g)
        if gait not in asymptotics.GAITS:
            raise ValueError(f"gait: must be 'long', 'short' or 'reference', got {gait!r}")
        s = self.slope
        if s <= 0:
            raise ValueError(f"slope: the small-slope formulas need slope > 0, got {s}")
        th = asymptotics.stance_angle(s, gait)
        if self.space == 3:
            return self._guess3d(th, asymptotics.stance_rate(s, gait))
        n = len(self._bodies)
        x = np.zeros(2 * n)
        x[0] = 0.2  # legs apart: with both upright a point foot's height is flat
        x = self._on_section(x)
        # the stance angle is the hip's, about the stance contact's centre;
        # the leg's length from the hip to the ground
        removes = self._bodies.index(self.description["section"]["removes"])
        hip, centre = self.body_origins(x)[[removes, 0]]
        leg = (
            float(np.hypot(*(hip - centre))) + self._contacts[self.description["stance"]]["radius"]
        )
        rate = asymptotics.stance_rate(s, gait) * math.sqrt(self.gravity() / leg)
        hip_angle = math.atan2(-(hip[0] - centre[0]), hip[1] - centre[1])
        x = np.zeros(2 * n)
        x[0] = th - (hip_angle - 0.2)
        x[n] = rate
        x[n + 1 :] = rate * math.cos(2 * th)
        return self._on_section(x)

    def _guess3d(self, th: float, rate: float) -> FloatArray:
        """The small-slope guess in 3-D: no heading or bank, the stance pitch
        and rates as in the plane (scaled by sqrt(g / leg_length))."""
        nc = 2 + len(self._bodies)
        x = np.zeros(2 * nc)
        w = rate * math.sqrt(self.gravity() / self.leg_length)
        x[2] = th
        x[nc + 2] = w
        x[nc + 3 :] = w * math.cos(2 * th)
        return self._on_section(x)

    def _on_section(self, x: FloatArray) -> FloatArray:
        """``x`` with the section's removed angle solved for, or ValueError."""
        out = self.lift(self.project(x))
        if not np.all(np.isfinite(out)):
            sec = self.description["section"]
            raise ValueError(
                f"gait: contact {sec['contact']!r} does not reach the ground by turning "
                f"{sec['removes']!r} from the guess's angles {x[: len(self.angle_names())].round(4).tolist()} "
                "(check the legs' geometry, or give a guess)"
            )
        return out

    def _time_unit(self) -> float:
        return math.sqrt(self.leg_length / self.gravity())


def _rotate(angle: float, forward: float, up: float) -> FloatArray:
    """A body-frame vector (forward, up) of a body at ``angle`` from the slope
    normal, in the slope frame (along, normal)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([forward * c - up * s, forward * s + up * c])


def rimless_wheel_3d(spokes: int = 8, slope: float = 0.1, gyration: float = 0.6) -> DescribedWalker:
    """The 3-D rimless wheel (Coleman, Chatterjee and Ruina 1997) as a description.

    One rigid body: ``spokes`` spokes of unit length in its plane, mass 1 at
    the hub with moment of inertia ``gyration**2`` about the axle and half
    that about the two axes in its plane (a flat wheel), l = g = 1. The
    stance spoke's tip pivots on the slope without slip (a ball joint:
    heading, bank and pitch free); the next spoke's tip landing is a plastic
    impact after which it is the stance spoke. Section state: heading, bank,
    their rates and the pitch rate (the last spoke's tip on the slope fixes
    the pitch). Rolling straight downhill it is
    ``RimlessWheel(slope, pi / spokes, gyration)``.

    Parameters
    ----------
    spokes : int, optional
        Number of spokes, 5 to 1000.
    slope : float, optional
        Slope angle, rad, in ``(-pi/2, pi/2)``.
    gyration : float, optional
        The wheel's radius of gyration about its axle over the spoke length,
        in ``(0, 1e3]``.

    Returns
    -------
    DescribedWalker
        The wheel, its reference gait the planar wheel's steady rolling
        (no heading or bank), when the slope is positive.

    Raises
    ------
    ValueError
        ``spokes`` not a whole number in range; ``slope`` or ``gyration`` out
        of range.
    """
    n = v.positive_int(spokes, "spokes")
    if not 5 <= n <= 1000:
        # (the planar wheel's half-angle pi / n must be below pi / 4)
        raise ValueError(f"spokes: must be 5 to 1000, got {n}")
    wheel = _core.Engine.rimless(v.slope(slope), math.pi / n, v.finite(gyration, "gyration"))
    d = json.loads(wheel.description())
    rate = wheel.rimless_closed_form()[0]
    gait = [0.0, 0.0, 0.0, 0.0, rate] if math.isfinite(rate) else None
    return DescribedWalker(
        d, gait, source=f"3-D rimless wheel, {n} spokes (Coleman, Chatterjee and Ruina 1997)"
    )
