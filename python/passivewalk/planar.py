"""The general planar walker: linked rigid bodies with round feet and knees.

One description covers McGeer's straight-legged and kneed walkers, the
point-foot compass gait and Garcia's physical kneed walker. The equations of
motion come from the engine's recursive Newton-Euler pass (docs/models/planar.md).

Section state (just after heelstrike, both knees locked):
``(q_stance, q_swing, q_stance_rate, q_swing_rate)``, absolute angles from the
slope normal; independent coordinates ``(q_stance, q_stance_rate, q_swing_rate)``.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core, asymptotics
from . import _validate as v
from ._validate import FloatArray
from .described import DescribedWalker, parameters
from .inertia import combine
from .models import Model
from .params import Parameter, checked, slope_parameter, split_path
from .preset_files import read_preset
from .results import HeelstrikeReport

DEG = math.pi / 180.0
"""One degree in radians (``pi / 180``), for presets given in degrees."""

#: a segment's fields (the registry, ``passivewalk.params``)
SEGMENT_FIELDS = (
    Parameter("mass", "mass", "", "non-negative"),
    Parameter("gyration", "length", "radius of gyration about the centre of mass", "non-negative"),
    Parameter("length", "length", "", "positive"),
    Parameter("com", "length", "centre of mass from the upper joint, along the segment"),
    Parameter("com_offset", "length", "centre of mass forward of the segment's axis", default=0.0),
)


@dataclass(frozen=True)
class Segment:
    """One rigid segment of a leg (a thigh, a shank, or a whole straight leg).

    Lengths are in the walker's length unit (leg lengths, or m) and masses in
    its mass unit (or kg): see [conventions](conventions.md#units).

    Parameters
    ----------
    mass : float
        Mass of the segment (non-negative).
    gyration : float
        Radius of gyration about the centre of mass (non-negative).
    length : float
        Length from the proximal joint to the distal end (positive).
    com : float
        Distance of the centre of mass from the proximal joint, along the
        segment.
    com_offset : float, optional
        Fore-aft offset of the centre of mass (w, along the forward normal,
        forward positive).

    Raises
    ------
    ValueError
        Naming the field: not finite, a negative ``mass`` or ``gyration``, a
        ``length`` that is not positive.
    """

    mass: float
    gyration: float
    length: float
    com: float
    com_offset: float = 0.0

    def __post_init__(self) -> None:
        for field in SEGMENT_FIELDS:
            object.__setattr__(self, field.name, field.check(getattr(self, field.name)))

    def as_tuple(self) -> tuple[float, float, float, float, float]:
        """The fields as plain floats, in the engine's order.

        Returns
        -------
        tuple of float
            ``(mass, gyration, length, com, com_offset)``.
        """
        return (
            float(self.mass),
            float(self.gyration),
            float(self.length),
            float(self.com),
            float(self.com_offset),
        )

    @property
    def inertia(self) -> float:
        """Moment of inertia about the centre of mass."""
        return self.mass * self.gyration**2


def combine_segments(thigh: Segment, shank: Segment, knee_stop: float = 0.0) -> Segment:
    """The one rigid segment equal to a thigh and shank locked straight.

    Same mass, centre of mass and moment of inertia, in the thigh's frame.

    Parameters
    ----------
    thigh, shank : Segment
        The two segments (the shank hangs from the thigh's distal end).
    knee_stop : float, optional
        Relative knee angle, rad; must be 0 (a straight knee).

    Returns
    -------
    Segment
        Length ``thigh.length + shank.length``, the combined mass, centre of
        mass and radius of gyration.

    Raises
    ------
    ValueError
        ``knee_stop``: not 0; ``mass``: the two segments have no mass.
    """
    if abs(knee_stop) > 0.0:
        raise ValueError("knee_stop: combining segments needs a straight knee (knee_stop = 0)")
    m = thigh.mass + shank.mass
    if m <= 0:
        raise ValueError("mass: the combined segment has no mass")
    # positions (along the leg, fore-aft) in the thigh's frame
    m, (c, w), inertia = combine(
        [
            (thigh.mass, (thigh.com, thigh.com_offset), thigh.inertia),
            (shank.mass, (thigh.length + shank.com, shank.com_offset), shank.inertia),
        ]
    )
    return Segment(m, math.sqrt(inertia / m), thigh.length + shank.length, c, w)


class Walker2D(Model):
    """A planar walker: hip mass, two identical legs, round feet, optional knees.

    Two identical legs of one segment (straight) or two (thigh, shank, knee with
    a hyperextension stop at relative angle ``knee_stop``), round feet of radius
    ``foot_radius`` whose centre lies ``length - foot_radius`` along the last
    segment and ``foot_offset`` forward of its axis, optional hip spring and
    damper. Equations and presets: [planar walkers](models/planar.md).

    Units are whatever the parameters are in (``gravity=1`` and unit leg
    length for the dimensionless models, SI for the physical ones; see
    [conventions](conventions.md#units)). Angles are rad.

    Heelstrike holds both knees at their stops through the impact, unless
    ``release_swing_knee=True`` (kneed walkers): then the new swing knee is
    free during the impact whenever holding it would take an impulse of the
    unlocking sign (the thesis's heelstrike, its fig. 2.12: the new swing
    shank keeps its angular momentum about the knee), and the next step may
    start with that knee already flexing. The section state then has a fifth
    entry, the swing shank's rate (``q_swing_shank_rate``).

    Parameters
    ----------
    slope : float
        Slope angle, rad, in ``(-pi/2, pi/2)``.
    thigh : Segment
        The thigh, or the whole leg of a straight walker.
    shank : Segment or None
        The shank; ``None`` for straight legs (see :meth:`straight`).
    hip_mass : float, optional
        Point mass at the hip (non-negative), mass unit.
    foot_radius : float, optional
        Radius of the round feet (non-negative), length unit; 0: point feet.
    foot_offset : float, optional
        Foot centre forward of the last segment's axis, length unit.
    knee_stop : float, optional
        Relative knee angle at the stop, rad (kneed walkers).
    gravity : float, optional
        Acceleration of gravity (positive): 1 nondimensional, 9.81 m/s^2 SI.
    hip_stiffness : float, optional
        Torsional hip spring between the legs (non-negative), torque per rad.
    hip_damping : float, optional
        Torsional hip damper (non-negative), torque per rad per time unit.
    lock_knees : bool, optional
        Keep both knees locked all step (a kneed walker as a straight one).
    release_swing_knee : bool, optional
        Free the new swing knee at heelstrike (see above).
    reference_gait : sequence of float, optional
        A published or converged section state, the ``"reference"`` guess.
    source : str, optional
        Where the parameters come from (kept in files).

    Raises
    ------
    ValueError
        Naming the argument: ``thigh`` or ``shank`` not a :class:`Segment`,
        ``slope`` out of range, a negative mass, radius, stiffness or damping,
        a non-positive ``gravity``, a non-finite value, a flag that is not a
        bool, a ``source`` that is not a string.
    """

    _STATE_NAMES = ("q_stance", "q_swing", "q_stance_rate", "q_swing_rate")
    _extras = ("reference_gait", "source")
    PARAMETERS = (
        # passive planar walkers: downhill slopes, far below the legs' angle
        slope_parameter(gaits=(0.0, 0.3)),
        Parameter("hip_mass", "mass", "point mass at the hip", "non-negative", 0.0),
        Parameter(
            "foot_radius",
            "length",
            "radius of the round feet (0: point feet)",
            "non-negative",
            0.0,
            title="foot radius {}",
            title_format=".3g",
        ),
        Parameter(
            "foot_offset", "length", "foot centre forward of the last segment's axis", default=0.0
        ),
        Parameter("knee_stop", "angle", "shank minus thigh angle at the knee stop", default=0.0),
        Parameter("gravity", "acceleration", "", "positive", 1.0),
        Parameter("hip_stiffness", "stiffness", "hip spring", "non-negative", 0.0),
        Parameter("hip_damping", "damping", "hip damper", "non-negative", 0.0),
        Parameter("lock_knees", "switch", "hold both knees at the stop all step", "switch", False),
        Parameter(
            "release_swing_knee",
            "switch",
            "heelstrike frees the new swing knee unless its stop must push",
            "switch",
            False,
        ),
    )
    PARAMETER_TABLES = {"thigh": SEGMENT_FIELDS, "shank": SEGMENT_FIELDS, "leg": SEGMENT_FIELDS}
    _SECTION_NAMES = ("q_stance", "q_stance_rate", "q_swing_rate")

    def __init__(
        self,
        slope: float,
        thigh: Segment,
        shank: Segment | None,
        hip_mass: float = 0.0,
        foot_radius: float = 0.0,
        foot_offset: float = 0.0,
        knee_stop: float = 0.0,
        gravity: float = 1.0,
        hip_stiffness: float = 0.0,
        hip_damping: float = 0.0,
        lock_knees: bool = False,
        release_swing_knee: bool = False,
        reference_gait: tuple[float, ...] | None = None,
        source: str = "",
    ) -> None:
        if not isinstance(thigh, Segment):
            raise ValueError(f"thigh: must be a passivewalk.Segment, got {type(thigh).__name__}")
        if shank is not None and not isinstance(shank, Segment):
            raise ValueError(
                f"shank: must be a passivewalk.Segment or None, got {type(shank).__name__}"
            )
        given = {
            "slope": slope,
            "hip_mass": hip_mass,
            "foot_radius": foot_radius,
            "foot_offset": foot_offset,
            "knee_stop": knee_stop,
            "gravity": gravity,
            "hip_stiffness": hip_stiffness,
            "hip_damping": hip_damping,
            "lock_knees": lock_knees,
            "release_swing_knee": release_swing_knee,
        }
        checks = checked(self.PARAMETERS, given)
        s = checks["slope"]
        self._params = {"slope": s, "thigh": thigh, "shank": shank, **checks}
        self.reference_gait = (
            None
            if reference_gait is None
            else tuple(v.finite(x, "reference_gait") for x in reference_gait)
        )
        if not isinstance(source, str):
            raise ValueError(f"source: must be a string, got {source!r}")
        self.source = source
        self._engine = _core.Engine.planar(
            s,
            thigh.as_tuple(),
            None if shank is None else shank.as_tuple(),
            self._params["hip_mass"],
            self._params["foot_radius"],
            self._params["foot_offset"],
            self._params["knee_stop"],
            self._params["gravity"],
            self._params["hip_stiffness"],
            self._params["hip_damping"],
            self._params["lock_knees"],
            self._params["release_swing_knee"],
        )
        self._mass = self._engine.total_mass()
        self._leg_length = self._engine.leg_length
        self._beta = self._foot_line_angle()

    # the description's names of Walker2D's bodies, points and contacts
    # (``described.planar``): the root is the stance shank (the stance leg
    # of a straight walker); a body's joint is to its parent
    _STANCE_BODIES = {True: ("stance_shank", "stance_thigh"), False: ("stance_leg",)}
    _SWING_BODIES = {True: ("swing_thigh", "swing_shank"), False: ("swing_leg",)}

    def _foot_line_angle(self) -> float:
        """beta: the angle of the line from the hip to the foot centre from
        the thigh's axis, the knee at its stop (the leg's geometry)."""
        p = self._params
        last = p["shank"] if p["shank"] is not None else p["thigh"]
        lf = last.length - p["foot_radius"]
        if p["shank"] is None:
            return math.atan2(p["foot_offset"], lf)
        s0, c0 = math.sin(p["knee_stop"]), math.cos(p["knee_stop"])
        down = p["thigh"].length + lf * c0 - p["foot_offset"] * s0
        return math.atan2(lf * s0 + p["foot_offset"] * c0, down)

    def title_name(self) -> str:
        """What figure titles call this walker: its source, else its kind.

        Returns
        -------
        str
            ``source``, or "kneed planar walker" / "straight-legged planar walker".
        """
        if self.source:
            return self.source
        return "kneed planar walker" if self.kneed else "straight-legged planar walker"

    # ----- construction ------------------------------------------------
    @classmethod
    def from_params(
        cls,
        params: dict[str, Any],
        reference_gait: Any = None,
        source: str = "",
    ) -> Walker2D:
        """A walker from a model file's ``[params]`` table.

        Parameters
        ----------
        params : dict
            The parameters by name; the segments as tables (``thigh`` and
            ``shank`` for a kneed walker, ``leg`` for a straight one), each
            with ``mass``, ``gyration``, ``length``, ``com`` and optionally
            ``com_offset``.
        reference_gait : sequence of float, optional
            The ``"reference"`` guess (a model file's ``[gait] guess``).
        source : str, optional
            Where the parameters come from.

        Returns
        -------
        Walker2D
            The walker.

        Raises
        ------
        ValueError
            Naming the parameter (``leg``, ``thigh``, ``shank``, ...); a
            ``TypeError`` for an unknown parameter name.
        """
        params = dict(params)
        given_leg = "leg" in params
        if given_leg:
            # a straight walker's one segment
            if "thigh" in params or "shank" in params:
                raise ValueError("leg: a straight walker has a leg, not a thigh or shank too")
            params["thigh"] = params.pop("leg")
            params["shank"] = None
        for seg in ("thigh", "shank"):
            if isinstance(params.get(seg), dict):
                try:
                    params[seg] = Segment(**params[seg])
                except TypeError as exc:
                    raise ValueError(f"{'leg' if given_leg else seg}: {exc}") from None
        params.setdefault("shank", None)
        if reference_gait is not None:
            params["reference_gait"] = tuple(float(x) for x in reference_gait)
        return cls(**params, source=source)

    @classmethod
    def _preset(cls, name: str, changes: dict[str, Any], drop_gait: bool = False) -> Walker2D:
        """The preset file ``name`` (``passivewalk/presets/``) with ``changes``
        to its parameters (a segment's field by its dotted path,
        ``"shank.length"``); ``drop_gait`` drops its reference gait."""
        doc = read_preset(name)
        params = doc["params"]
        for key, val in changes.items():
            seg, _, field = key.partition(".")
            if field:
                params[seg][field] = val
            else:
                params[key] = val
        guess = None if drop_gait else doc.get("gait", {}).get("guess")
        return cls.from_params(params, guess, doc.get("source", ""))

    @classmethod
    def straight(
        cls,
        slope: float,
        leg: Segment,
        hip_mass: float = 0.0,
        foot_radius: float = 0.0,
        foot_offset: float = 0.0,
        gravity: float = 1.0,
        hip_stiffness: float = 0.0,
        hip_damping: float = 0.0,
        **kw: Any,
    ) -> Walker2D:
        """A walker with one-segment (straight) legs.

        Parameters
        ----------
        slope : float
            Slope angle, rad.
        leg : Segment
            The leg, hip to foot.
        hip_mass, foot_radius, foot_offset, gravity, hip_stiffness, hip_damping : float, optional
            As for :class:`Walker2D`.
        **kw
            Other :class:`Walker2D` arguments (``reference_gait``, ``source``, ...).

        Returns
        -------
        Walker2D
            The walker, with ``shank=None``.

        Raises
        ------
        ValueError
            As :class:`Walker2D`, naming the argument.
        """
        return cls(
            slope,
            leg,
            None,
            hip_mass=hip_mass,
            foot_radius=foot_radius,
            foot_offset=foot_offset,
            gravity=gravity,
            hip_stiffness=hip_stiffness,
            hip_damping=hip_damping,
            **kw,
        )

    def describe(self) -> DescribedWalker:
        """This walker as a description (data).

        A place to start describing a walker of one's own:
        ``walker.describe().description`` is a plain dict, and
        ``walker.describe().to_toml()`` its walker file.

        Returns
        -------
        DescribedWalker
            The same walker (the same gaits), with this walker's reference
            gait (in the description's state layout) and source.
        """
        description = json.loads(self._engine.description())
        description["parameters"] = _described_links(description, self.kneed)
        d = DescribedWalker(description, source=self.source)
        if self.reference_gait is None:
            return d
        x = self.internal_state(self.guess("reference"))
        full = _described_state(x, self.kneed, self._params["knee_stop"])
        return DescribedWalker(d.description, d.project(full), self.source)

    def replace(self, **changes: Any) -> Walker2D:
        """A copy with parameters changed.

        Parameters
        ----------
        **changes
            New values by parameter name; a segment's fields as ``"thigh.mass"``,
            ``"shank.com_offset"`` and so on (a straight walker's leg as
            ``"leg.mass"`` or ``"thigh.mass"``).

        Returns
        -------
        Walker2D
            The new walker (same ``source``; the reference gait is not kept).

        Raises
        ------
        ValueError
            ``param``: an unknown parameter or segment field (or a shank field of a
            straight walker); otherwise as :class:`Walker2D`.
        """
        p = dict(self._params)
        for key, val in changes.items():
            seg, field = split_path(key)
            if seg == "leg" and p["shank"] is None:
                seg = "thigh"  # a straight walker's one segment, as model files name it
            if field is not None:
                if seg not in ("thigh", "shank") or p.get(seg) is None:
                    raise ValueError(f"param: unknown parameter {key!r} for Walker2D")
                if field not in {f.name for f in dataclasses.fields(Segment)}:
                    raise ValueError(f"param: unknown parameter {key!r} for Walker2D")
                p[seg] = dataclasses.replace(p[seg], **{field: val})
            elif key in p:
                p[key] = val
            else:
                raise ValueError(
                    f"param: unknown parameter {key!r} for Walker2D; known: {sorted(p)}"
                )
        return Walker2D(**p, source=self.source)

    @property
    def kneed(self) -> bool:
        return self._params["shank"] is not None

    @property
    def releases_swing_knee(self) -> bool:
        """Whether heelstrike can release the new swing knee (then the section
        state carries the swing shank's rate)."""
        p = self._params
        return self.kneed and p["release_swing_knee"] and not p["lock_knees"]

    @property
    def state_names(self) -> tuple[str, ...]:  # type: ignore[override]
        extra = ("q_swing_shank_rate",) if self.releases_swing_knee else ()
        return self._STATE_NAMES + extra

    @property
    def section_names(self) -> tuple[str, ...]:  # type: ignore[override]
        extra = ("q_swing_shank_rate",) if self.releases_swing_knee else ()
        return self._SECTION_NAMES + extra

    @property
    def beta(self) -> float:
        """Angle of the hip-to-foot-centre line from the (locked) leg's thigh axis."""
        return float(self._beta)

    def total_mass(self) -> float:
        """Total mass: hip mass plus both legs.

        Returns
        -------
        float
            In the parameters' mass unit (kg for the SI presets).
        """
        return float(self._mass)

    def gravity(self) -> float:
        """The ``gravity`` parameter.

        Returns
        -------
        float
            Acceleration of gravity (1 nondimensional, m/s^2 in SI).
        """
        return float(self._params["gravity"])

    @property
    def leg_length(self) -> float:
        return float(self._leg_length)

    def __repr__(self) -> str:
        p = self._params
        parts = [f"slope={p['slope']!r}"]
        if self.kneed:
            parts += [f"thigh={p['thigh']!r}", f"shank={p['shank']!r}"]
        else:
            parts += [f"leg={p['thigh']!r}"]
        for k in (
            "hip_mass",
            "foot_radius",
            "foot_offset",
            "knee_stop",
            "gravity",
            "hip_stiffness",
            "hip_damping",
        ):
            if p[k]:
                parts.append(f"{k}={p[k]!r}")
        if p["lock_knees"]:
            parts.append("lock_knees=True")
        if p["release_swing_knee"]:
            parts.append("release_swing_knee=True")
        return f"Walker2D({', '.join(parts)})"

    # ----- presets -----------------------------------------------------
    @classmethod
    def compass_goswami(cls, slope: float = 3 * DEG) -> Walker2D:
        """Goswami, Thuilot & Espiau (1998) compass gait, SI, point feet.

        Legs of mass 5 kg (centre of mass 0.5 m from the hip, no inertia about it),
        hip mass 10 kg, l = 1 m, g = 9.81; their published gait at 3 degrees,
        converted from angles from the vertical, is the ``"reference"`` guess. Notes:
        [Goswami's compass gait](models/planar.md#goswamis-compass-gait).

        Parameters
        ----------
        slope : float, optional
            Slope angle, rad (default 3 degrees).

        Returns
        -------
        Walker2D
            The straight-legged walker.

        Raises
        ------
        ValueError
            ``slope``: out of range.
        """
        return cls._preset("compass_goswami", {"slope": slope})

    @classmethod
    def point_foot(cls, beta: float = 0.01, slope: float = 0.009) -> Walker2D:
        """Garcia's point-foot straight-legged walker, nondimensional.

        Hip mass 1, a point mass ``beta`` at each foot, massless legs of length 1,
        g = 1; it tends to the simplest walker as beta -> 0. Notes:
        [Garcia's point-foot walker](models/planar.md#garcias-point-foot-walker).

        Parameters
        ----------
        beta : float, optional
            Foot-to-hip mass ratio (positive).
        slope : float, optional
            Slope angle, rad.

        Returns
        -------
        Walker2D
            The straight-legged walker.

        Raises
        ------
        ValueError
            ``beta``: not positive; ``slope``: out of range.
        """
        b = v.positive(beta, "beta")
        return cls._preset("point_foot", {"slope": slope, "leg.mass": b})

    @classmethod
    def mcgeer_kneed(
        cls,
        slope: float = 0.0456,
        foot_offset: float = 0.04,
        foot: str | None = None,
        epsilon_t: float | None = None,
        release_swing_knee: bool = False,
    ) -> Walker2D:
        """McGeer (1990) "Passive walking with knees", nominal kneed walker.

        Nondimensional (l = g = 1), round feet of radius 0.2, 68% of the mass at the
        hip. The paper does not print the foot-centre offset; the default gait has
        flags, and the version without flags releases the swing knee. Parameters,
        readings and flags: [McGeer's kneed walker](models/planar.md#mcgeers-kneed-walker)
        and [kneed walkers, section 4](kneed-walkers.md#4-mcgeers-nominal-kneed-walker-can-the-flags-go).

        Parameters
        ----------
        slope : float, optional
            Slope angle, rad.
        foot_offset : float, optional
            Foot centre forward of the shank's end, leg lengths (with a straight
            knee stop); unused when ``foot`` is given.
        foot : {"lowest-point", "knee-angle", "offset", "line"}, optional
            Place the foot centre as in :meth:`garcia_physical` instead
            (``GARCIA_FEET``); needs ``epsilon_t``.
        epsilon_t : float, optional
            Angle of the hip-to-foot-centre line from the thigh, rad (with
            ``foot``).
        release_swing_knee : bool, optional
            The thesis's heelstrike (see :class:`Walker2D`).

        Returns
        -------
        Walker2D
            The kneed walker; at the default ``foot`` its ``reference_gait`` is our
            converged period-one gait.

        Raises
        ------
        ValueError
            ``epsilon_t``: missing with ``foot``, given without it, or unreachable;
            ``foot``: an unknown reading; ``slope``: out of range.
        """
        if foot is None:
            if epsilon_t is not None:
                raise ValueError("epsilon_t: needs foot (the reading it places the foot centre in)")
            return cls._preset(
                "mcgeer_kneed",
                {
                    "slope": slope,
                    "foot_offset": foot_offset,
                    "release_swing_knee": release_swing_knee,
                },
            )
        if epsilon_t is None:
            raise ValueError("epsilon_t: required with foot")
        eps = v.finite(epsilon_t, "epsilon_t")
        p = read_preset("mcgeer_kneed")["params"]
        shank_length, offset, stop = kneed_foot(
            p["thigh"]["length"], p["shank"]["length"], p["foot_radius"], eps, foot
        )
        return cls._preset(
            "mcgeer_kneed",
            {
                "slope": slope,
                "foot_offset": offset,
                "knee_stop": stop,
                "release_swing_knee": release_swing_knee,
                "shank.length": shank_length,
            },
            drop_gait=True,
        )

    @classmethod
    def mcgeer_straight(cls, slope: float = 0.0456, foot_offset: float = 0.04) -> Walker2D:
        """McGeer's nominal kneed walker with its knees locked, as one rigid leg.

        Same mass, centre of mass and inertia (see :func:`combine_segments`);
        nondimensional. Notes: [McGeer's kneed walker](models/planar.md#mcgeers-kneed-walker).

        Parameters
        ----------
        slope : float, optional
            Slope angle, rad.
        foot_offset : float, optional
            Foot centre forward of the leg's end, leg lengths.

        Returns
        -------
        Walker2D
            The straight-legged walker.

        Raises
        ------
        ValueError
            ``slope``: out of range.
        """
        return cls._preset("mcgeer_straight", {"slope": slope, "foot_offset": foot_offset})

    @classmethod
    def hsu_chen_kneed(cls, slope: float = 0.0504) -> Walker2D:
        """Hsu Chen (2007) point-foot kneed walker, SI.

        Point masses (no inertia), g = 9.81; their published gait, converted from
        angles from the vertical, is the ``"reference"`` guess. Parameters:
        [Hsu Chen's kneed walker](models/planar.md#hsu-chens-kneed-walker).

        Parameters
        ----------
        slope : float, optional
            Slope angle, rad.

        Returns
        -------
        Walker2D
            The kneed walker.

        Raises
        ------
        ValueError
            ``slope``: out of range.
        """
        return cls._preset("hsu_chen_kneed", {"slope": slope})

    #: Where the foot centre of Garcia's physical walker sits (thesis fig. 4.1
    #: leaves it open; docs/kneed-walkers.md compares them).
    GARCIA_FEET = ("lowest-point", "knee-angle", "offset", "line")

    @classmethod
    def garcia_physical(
        cls,
        slope: float = 0.036,
        epsilon_t: float = 0.097,
        shank_com_offset: float = -0.025,
        foot: str = "lowest-point",
        com_from: str = "proximal",
        hip_mass: float = 0.0,
        release_swing_knee: bool = False,
    ) -> Walker2D:
        """Garcia's physical kneed walker (thesis fig. 4.3), SI.

        In the reading of its caption chosen by computation: the options below are
        the questions the caption leaves open, their defaults the one reading that
        walks as the thesis says. The printed parameters, the assumptions and the
        survey: [the garcia_physical preset](kneed-walkers.md#the-garcia_physical-preset)
        and [kneed walkers, section 1](kneed-walkers.md#1-garcias-physical-walker-which-reading-of-fig-43).

        Parameters
        ----------
        slope : float, optional
            Slope angle, rad (0.036: the gait of fig. 4.3).
        epsilon_t : float, optional
            Angle between the stance thigh and the line from the hip to the foot
            centre, rad (positive: foot centre forward).
        shank_com_offset : float, optional
            w_s, the shank's centre of mass forward of its axis, m (the default
            -0.025 is behind).
        foot : {"lowest-point", "knee-angle", "offset", "line"}, optional
            Where the foot centre and the knee stop sit (``GARCIA_FEET``).
        com_from : {"proximal", "distal"}, optional
            Whether c_t, c_s are measured from the hip and knee or from the knee
            and the shank's end.
        hip_mass : float, optional
            Point mass at the hip, kg (the caption lists none).
        release_swing_knee : bool, optional
            The thesis's heelstrike (see :class:`Walker2D`).

        Returns
        -------
        Walker2D
            The kneed walker; ``reference_gait`` is ``GARCIA_GAIT_036``.

        Raises
        ------
        ValueError
            Naming the argument: an unknown ``foot`` or ``com_from``, a non-finite
            ``epsilon_t`` or ``shank_com_offset``, an ``epsilon_t`` this shank
            cannot reach.
        """
        eps = v.finite(epsilon_t, "epsilon_t")
        w_s = v.finite(shank_com_offset, "shank_com_offset")
        if foot not in cls.GARCIA_FEET:
            raise ValueError(f"foot: must be one of {cls.GARCIA_FEET}, got {foot!r}")
        if com_from not in ("proximal", "distal"):
            raise ValueError(f"com_from: must be 'proximal' or 'distal', got {com_from!r}")
        # the file holds the default reading; the caption's numbers are its
        # thigh, its shank's mass, gyration and centre of mass, the foot radius
        # and the printed shank length GARCIA_SHANK_LENGTH
        p = read_preset("garcia_physical")["params"]
        lt, ls, r = p["thigh"]["length"], cls.GARCIA_SHANK_LENGTH, p["foot_radius"]
        ct, cs = p["thigh"]["com"], p["shank"]["com"]
        if com_from == "distal":
            ct, cs = lt - ct, ls - cs
        ls_model, offset, stop = kneed_foot(lt, ls, r, eps, foot)
        # the gait of fig. 4.3 at slope 0.036 in the default reading (a guess
        # elsewhere; find_gait(model) also reaches it from the parameters alone)
        return cls._preset(
            "garcia_physical",
            {
                "slope": slope,
                "hip_mass": hip_mass,
                "foot_offset": offset,
                "knee_stop": stop,
                "release_swing_knee": release_swing_knee,
                "thigh.com": ct,
                "shank.com": cs,
                "shank.com_offset": w_s,
                "shank.length": ls_model,
            },
        )

    #: the shank's length in the caption of thesis fig. 4.3, m (knee to the
    #: foot's lowest point; the model's shank ends at the foot centre's level)
    GARCIA_SHANK_LENGTH = 0.46

    #: garcia_physical()'s gait at slope 0.036 (find_gait at rtol = atol = 1e-12)
    GARCIA_GAIT_036 = tuple(read_preset("garcia_physical")["gait"]["guess"])

    # the tuned kneed walker's changes to the lab walker (docs/kneed-walkers.md, section 3)
    GARCIA_TUNED_THIGH_COM = 0.0273
    GARCIA_TUNED_SHANK_GYRATION = 0.0985

    @classmethod
    def garcia_tuned(cls, slope: float = 0.01, release_swing_knee: bool = False) -> Walker2D:
        """A tuned kneed walker near Garcia's lab walker, with gaits to zero slope.

        ``garcia_physical()`` with the thigh's centre of mass nearer the hip and a
        smaller shank gyration, then tuned with ``pw.design.tune_kneed`` (the
        preset file holds the result, which the tests check against
        ``tune_kneed``); our construction, not the thesis's walker C. Notes:
        [the garcia_tuned preset](kneed-walkers.md#the-garcia_tuned-preset).

        Parameters
        ----------
        slope : float, optional
            Slope angle, rad.
        release_swing_knee : bool, optional
            The thesis's heelstrike (see :class:`Walker2D`).

        Returns
        -------
        Walker2D
            The tuned kneed walker (SI).

        Raises
        ------
        ValueError
            ``slope``: out of range.
        """
        return cls._preset(
            "garcia_tuned", {"slope": slope, "release_swing_knee": release_swing_knee}
        )

    @classmethod
    def tuned(
        cls,
        slope: float,
        thigh: Segment,
        shank: Segment | None = None,
        hip_mass: float = 0.0,
        foot_radius: float = 0.0,
        foot_offset: float = 0.0,
        gravity: float = 1.0,
        **kw: Any,
    ) -> Walker2D:
        """A tuned walker (thesis ch. 4): one that can stand still at zero slope.

        At zero slope it can stand with the stance leg locked, the swing leg free,
        legs parallel and the hip above the contact. The centre of mass of each leg
        (knee locked) is moved onto the line through the hip and the foot centre by
        setting the fore-aft offset of the last segment's centre of mass; the foot
        centre is on that line by construction. See
        [tuned walkers](models/planar.md#tuned-walkers).

        Parameters
        ----------
        slope : float
            Slope angle, rad.
        thigh : Segment
            The thigh, or the whole leg when ``shank`` is None.
        shank : Segment, optional
            The shank (its ``com_offset`` is replaced); ``None``: straight legs
            (the leg's ``com_offset`` is replaced).
        hip_mass, foot_radius, foot_offset, gravity : float, optional
            As for :class:`Walker2D`.
        **kw
            Other :class:`Walker2D` arguments.

        Returns
        -------
        Walker2D
            The tuned walker (``source="tuned"``; ``is_tuned()`` is True).

        Raises
        ------
        ValueError
            ``foot_radius``: the foot centre would not lie below the hip;
            ``shank.mass``: a massless shank cannot be moved; otherwise as
            :class:`Walker2D`.
        """
        last = shank if shank is not None else thigh
        lf = last.length - foot_radius
        along = (thigh.length + lf) if shank is not None else lf
        if along <= 0:
            raise ValueError("foot_radius: the foot centre must lie below the hip")
        slope_of_line = foot_offset / along  # fore-aft per unit distance down the leg
        if shank is None:
            leg = dataclasses.replace(thigh, com_offset=thigh.com * slope_of_line)
            return cls.straight(
                slope,
                leg,
                hip_mass=hip_mass,
                foot_radius=foot_radius,
                foot_offset=foot_offset,
                gravity=gravity,
                source="tuned",
                **kw,
            )
        # thigh + shank: put the combined centre of mass on the line
        mt, ms = thigh.mass, shank.mass
        if ms <= 0:
            raise ValueError("shank.mass: tuning moves the shank's centre of mass; it needs mass")
        c_total = (mt * thigh.com + ms * (thigh.length + shank.com)) / (mt + ms)
        w_needed = c_total * slope_of_line * (mt + ms)
        ws = (w_needed - mt * thigh.com_offset) / ms
        return cls(
            slope,
            thigh,
            dataclasses.replace(shank, com_offset=ws),
            hip_mass=hip_mass,
            foot_radius=foot_radius,
            foot_offset=foot_offset,
            gravity=gravity,
            source="tuned",
            **kw,
        )

    def is_tuned(self, tol: float = 1e-12) -> bool:
        """Whether the leg's centre of mass lies on the hip-to-foot-centre line.

        With the knee locked at its stop.

        Parameters
        ----------
        tol : float, optional
            Tolerance on the centre of mass's distance from the line, relative to
            ``max(1, leg_length)``.

        Returns
        -------
        bool
            True for a tuned walker.
        """
        th, sh = self._params["thigh"], self._params["shank"]
        # (forward, down) in the thigh frame
        x, y, m = th.mass * th.com_offset, th.mass * th.com, th.mass
        if sh is not None:
            k = float(self._params["knee_stop"])
            x += sh.mass * (sh.com * math.sin(k) + sh.com_offset * math.cos(k))
            y += sh.mass * (th.length + sh.com * math.cos(k) - sh.com_offset * math.sin(k))
            m += sh.mass
        off = (x * math.cos(self.beta) - y * math.sin(self.beta)) / m
        return abs(off) <= tol * max(1.0, self.leg_length)

    # ----- gaits -------------------------------------------------------
    def guess(self, gait: str = "long") -> FloatArray:
        """A section state to start a gait search from.

        Parameters
        ----------
        gait : {"long", "short", "reference"}, optional
            ``"reference"``: the preset's published (or converged) gait;
            ``"long"``, ``"short"``: the simplest walker's small-slope formulas,
            rates scaled by ``sqrt(gravity / leg_length)``.

        Returns
        -------
        numpy.ndarray, shape ``(dim,)``
            Section state ``state_names`` (4 entries, 5 with
            ``release_swing_knee``): rad and rad per time unit.

        Raises
        ------
        ValueError
            ``gait``: an unknown name, or ``"reference"`` for a walker with no
            reference gait; ``slope``: the formulas need slope > 0.
        """
        if gait == "reference":
            if self.reference_gait is None:
                raise ValueError("gait: this walker has no reference gait")
            ref = np.array(self.reference_gait, dtype=float)
            if self.releases_swing_knee and ref.size == 4:
                ref = np.append(ref, ref[3])  # the shank turning with the thigh
            return ref
        if gait not in asymptotics.GAITS:
            raise ValueError(f"gait: must be 'long', 'short' or 'reference', got {gait!r}")
        s = self.slope
        if s <= 0:
            raise ValueError(f"slope: the small-slope formulas need slope > 0, got {s}")
        th = asymptotics.stance_angle(s, gait)
        rate = asymptotics.stance_rate(s, gait) * math.sqrt(self.gravity() / self.leg_length)
        z = [th - self.beta, rate, rate * math.cos(2 * th)]
        if self.releases_swing_knee:
            z.append(z[-1])
        return self.lift(np.array(z))

    # ----- geometry and characteristics ---------------------------------
    def points(self, x: Any) -> FloatArray:
        """The walker's key points in the slope frame.

        Parameters
        ----------
        x : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            A section or internal state.

        Returns
        -------
        numpy.ndarray, shape ``(5, 2)``
            Hip, stance foot centre, swing foot centre, stance contact, swing
            contact; (along the slope, normal to it), length unit.

        Raises
        ------
        ValueError
            ``x``: of neither size or not finite.
        """
        xi = self.internal_state(x)
        e = self._engine
        return np.array(
            [
                e.point(xi, "hip"),
                e.point(xi, "stance_foot_centre"),
                e.point(xi, "swing_foot_centre"),
                e.contact_point(xi, "stance_foot"),
                e.contact_point(xi, "swing_foot"),
            ]
        )

    def step_length(self, before_impact: FloatArray, start: FloatArray | None = None) -> float:
        """Advance of the contact point over a step, rolling included.

        From the stance contact at the start of the step (``start``; at heelstrike
        when omitted) to the new contact at heelstrike.

        Parameters
        ----------
        before_impact : numpy.ndarray, shape ``(dim,)`` or ``(internal_dim,)``
            State just before the heelstrike.
        start : numpy.ndarray, shape ``(dim,)``, optional
            Section state at the start of the step; adds the rolling of the round
            stance foot.

        Returns
        -------
        float
            Step length, length unit (leg lengths, or m).

        Raises
        ------
        ValueError
            ``start`` or ``x``: not a finite vector of a state's size.
        """
        p = self.points(before_impact)
        length = float(p[4, 0] - p[3, 0])
        if start is not None:
            stop = self._params["knee_stop"] if self.kneed else 0.0
            s = v.as_vector(start, "start")
            length += self._params["foot_radius"] * (
                (float(s[0]) + stop) - (float(before_impact[0]) + stop)
            )
        return length

    def monitors(
        self, x: Any, mode: int = _core.PLANAR_KNEE_LOCKED
    ) -> tuple[float, float, float, float]:
        """What the guards and the flags watch, at one state.

        Parameters
        ----------
        x : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            A section or internal state.
        mode : int, optional
            The engine's phase (default: knee locked, ``_core.PLANAR_KNEE_LOCKED``).

        Returns
        -------
        tuple of float
            (swing foot height, length unit; swing foot ahead of the stance foot,
            length unit; stance knee locking torque; swing knee stop torque),
            torques in the model's torque unit (``M g l``, or N m).

        Raises
        ------
        ValueError
            ``x``: of neither size or not finite; an unknown ``mode``.
        """
        return self._monitors(self.internal_state(x), v.mode(mode))

    def _monitors(self, xi: FloatArray, mode: int) -> tuple[float, float, float, float]:
        e = self._engine
        height = e.contact_point(xi, "swing_foot")[1]
        ahead = e.point(xi, "swing_foot_centre")[0] - e.point(xi, "stance_foot_centre")[0]
        if not self.kneed:
            return (height, ahead, 0.0, 0.0)
        # the stance knee's locking torque; the swing knee's stop torque
        # (positive: the stop pushes)
        stance = e.joint_torque(xi, mode, "stance_thigh")
        swing = -e.joint_torque(xi, mode, "swing_shank")
        return (height, ahead, stance, swing)

    def heelstrike_report(self, before_impact: Any) -> HeelstrikeReport:
        """Impulses and energies of the heelstrike from a pre-impact state.

        Parameters
        ----------
        before_impact : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            State just before heelstrike (``Step.before_impact``).

        Returns
        -------
        HeelstrikeReport
            Impulse on the new stance foot (along the slope, normal to it),
            momentum unit; knee impulses; takeoff speed; kinetic energies.

        Raises
        ------
        ValueError
            ``x``: of neither size or not finite.
        """
        r = self._engine.impact_report(self.internal_state(before_impact), "heelstrike")
        if not self.kneed:
            return HeelstrikeReport.from_engine(r)
        held = dict(r.held_impulses)
        # the old swing knee (the swing shank's joint) holds the new stance
        # leg, the old stance knee (the stance thigh's) the new swing leg;
        # a released knee takes none
        return HeelstrikeReport.from_engine(
            r, (-held.get("swing_shank", 0.0), held.get("stance_thigh", 0.0))
        )

    def shank_momenta(self, x: Any) -> tuple[float, float]:
        """Angular momentum of each shank about its own knee (kneed walkers).

        Conserved through an impact that leaves that knee free.

        Parameters
        ----------
        x : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            A section or internal state.

        Returns
        -------
        tuple of float
            (stance shank about the stance knee, swing shank about the swing knee),
            in the model's angular-momentum unit (``M l sqrt(g l)``, or N m s).

        Raises
        ------
        ValueError
            ``model``: a straight-legged walker; ``x``: of neither size.
        """
        if not self.kneed:
            raise ValueError("model: shank momenta need a kneed walker")
        xi = self.internal_state(x)
        e = self._engine
        return (
            e.angular_momentum(xi, "stance_knee", ["stance_shank"])[0],
            e.angular_momentum(xi, "swing_knee", ["swing_shank"])[0],
        )

    def angular_momenta(self, x: Any, about: tuple[float, float]) -> tuple[float, float, float]:
        """Angular momenta about a point and about the hip.

        Parameters
        ----------
        x : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            A section or internal state.
        about : tuple of float, shape ``(2,)``
            The point, slope frame, length unit.

        Returns
        -------
        tuple of float
            (whole walker about ``about``, swing leg about the hip, stance leg
            about the hip), angular-momentum unit.

        Raises
        ------
        ValueError
            ``x``: of neither size or not finite.
        """
        xi = self.internal_state(x)
        e = self._engine
        at = (v.finite(about[0], "about"), v.finite(about[1], "about"))
        kneed = self.kneed
        return (
            e.angular_momentum(xi, at)[0],
            e.angular_momentum(xi, "hip", list(self._SWING_BODIES[kneed]))[0],
            e.angular_momentum(xi, "hip", list(self._STANCE_BODIES[kneed]))[0],
        )

    def skeleton(self, x: FloatArray) -> list[FloatArray]:
        """Polylines drawing the walker: legs (with knees) and the arcs of the feet.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(dim,)`` or ``(internal_dim,)``
            A section or internal state.

        Returns
        -------
        list of numpy.ndarray
            Arrays of shape ``(k, 2)`` in the slope frame, length unit.
        """
        xi = self.internal_state(x)
        p = self._params
        th = p["thigh"]
        pts = self.points(xi)
        hip = pts[0]

        def d(a: float) -> FloatArray:
            return np.array([math.sin(a), -math.cos(a)])

        lines = []
        if self.kneed:
            a_st, a_sw, a_sh = xi[0], xi[1], xi[2]
            k1 = hip + th.length * d(a_st)
            k2 = hip + th.length * d(a_sw)
            lines += [
                np.array([hip, k1, _foot_axis_end(k1, a_st + p["knee_stop"], p["shank"].length)]),
                np.array([hip, k2, _foot_axis_end(k2, a_sh, p["shank"].length)]),
            ]
            feet = [(pts[1], a_st + p["knee_stop"]), (pts[2], a_sh)]
        else:
            lines += [
                np.array([hip, hip + th.length * d(xi[0])]),
                np.array([hip, hip + th.length * d(xi[1])]),
            ]
            feet = [(pts[1], xi[0]), (pts[2], xi[1])]
        r = p["foot_radius"]
        if r > 0:
            for c, a in feet:
                ang = np.linspace(-0.9, 0.9, 25) + a - math.pi / 2
                lines.append(c + r * np.column_stack([np.cos(ang), np.sin(ang)]))
        return lines

    @property
    def internal_names(self) -> tuple[str, ...]:
        """Straight legs: the section state. Kneed: the stance leg, the swing
        thigh (``q_swing``) and the swing shank, then their rates."""
        if self.kneed:
            return (
                "q_stance",
                "q_swing",
                "q_swing_shank",
                "q_stance_rate",
                "q_swing_rate",
                "q_swing_shank_rate",
            )
        return self._STATE_NAMES

    def contact_origin(self, start: FloatArray) -> float:
        """Where ``skeleton`` puts the stance contact at the start of a step.

        Parameters
        ----------
        start : numpy.ndarray, shape ``(dim,)``
            Section state at the start of the step.

        Returns
        -------
        float
            ``-foot_radius * (stance angle + knee_stop)``, length unit (the
            rolling of a round foot).
        """
        stop = self._params["knee_stop"] if self.kneed else 0.0
        return -self._params["foot_radius"] * (float(start[0]) + stop)

    def skeleton_masses(self, x: FloatArray) -> FloatArray:
        """Where the hip mass is drawn.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(dim,)`` or ``(internal_dim,)``
            A state.

        Returns
        -------
        numpy.ndarray, shape ``(1, 2)``
            The hip, slope frame.
        """
        return self.points(x)[:1]

    def characteristics(
        self, gait_state: FloatArray, rtol: float = 1e-10, atol: float = 1e-10
    ) -> dict[str, Any]:
        """Foot clearance, knee torques, impulses and flags of one step.

        From a densely sampled simulation (every ``0.002 sqrt(leg_length/gravity)``)
        of the step from ``gait_state``; ``find_gait`` stores them on the Gait.

        Parameters
        ----------
        gait_state : numpy.ndarray, shape ``(dim,)``
            Section state at the start of the step.
        rtol, atol : float, optional
            Integrator tolerances.

        Returns
        -------
        dict
            ``min_foot_clearance`` (length unit), ``min_knee_torque`` (torque unit,
            NaN for straight legs), ``heelstrike_impulse`` (momentum unit, a pair),
            ``knee_impulse`` and ``stance_knee_impulse`` (angular impulse unit),
            ``takeoff_speed``, ``kneestrike_loss`` (energy unit) and ``flags``
            (tuple of str).
        """
        traj = self.simulate(
            gait_state, steps=1, rtol=rtol, atol=atol, dt=0.002 * self._time_unit()
        )
        out: dict[str, Any] = {}
        hs = traj.event_indices("heelstrike")
        t_hs = traj.event_times[hs[0]] if hs.size else traj.times[-1]
        rows = [i for i in range(len(traj.times)) if traj.times[i] < t_hs] or [0]
        mon = np.array([self._monitors(traj.states[i], int(traj.modes[i])) for i in rows])
        height, ahead, knee_st, _ = mon.T
        passed = np.nonzero(ahead > 0)[0]
        flags: list[str] = []
        if passed.size:
            i0 = int(passed[0])
            j = i0 + int(np.argmax(height[i0:]))
            out["min_foot_clearance"] = float(np.min(height[i0 : j + 1]))
        else:
            out["min_foot_clearance"] = math.nan
        if out["min_foot_clearance"] < -1e-9:
            flags.append(
                "scuffing: the swing foot dips below the slope after passing the stance foot"
            )
        if self.kneed:
            out["min_knee_torque"] = float(np.min(knee_st))
            if out["min_knee_torque"] < 0:
                flags.append("stance knee would buckle (negative locking torque)")
        else:
            out["min_knee_torque"] = math.nan
        before = traj.states[rows[-1] + 1] if hs.size else traj.states[-1]
        rep = self.heelstrike_report(before)
        swing_knee = rep.swing_knee_impulse if rep.swing_knee_impulse is not None else 0.0
        stance_knee = rep.stance_knee_impulse if rep.stance_knee_impulse is not None else 0.0
        out["heelstrike_impulse"] = rep.impulse
        out["knee_impulse"] = float(swing_knee)
        out["stance_knee_impulse"] = float(stance_knee)
        out["takeoff_speed"] = float(rep.takeoff_speed)
        if rep.impulse[1] <= 0:
            flags.append("heelstrike impulse pulls the foot into the ground")
        if rep.takeoff_speed <= 0:
            flags.append("the trailing foot does not leave the ground")
        if self.kneed and swing_knee < 0:
            flags.append(
                "the impulsive torque holding the new swing knee at heelstrike would unlock it"
            )
        if self.kneed and stance_knee < 0:
            flags.append(
                "the impulsive torque holding the new stance knee at heelstrike would unlock it"
            )
        knee = traj.event_indices("kneestrike")
        out["kneestrike_loss"] = 0.0
        if knee.size:
            tk = traj.event_times[knee[0]]
            ik = np.nonzero(traj.times == tk)[0]
            out["kneestrike_loss"] = self.kinetic_energy(traj.states[ik[0]]) - self.kinetic_energy(
                traj.states[ik[-1]]
            )
        out["flags"] = tuple(flags)
        return out

    def _time_unit(self) -> float:
        return math.sqrt(self.leg_length / self.gravity())


def _described_links(description: dict[str, Any], kneed: bool) -> dict[str, list[str]]:
    """A planar walker's parameters that set several fields of its
    description at once: both feet's radius, both legs' (segments') mass and
    radius of gyration, the hip mass."""
    from_fields = parameters(description)
    segments = (("thigh", "thigh"), ("shank", "shank")) if kneed else (("leg", "leg"),)
    links: dict[str, list[str]] = {
        "foot_radius": ["contacts.stance_foot.radius", "contacts.swing_foot.radius"]
    }
    for name, body in segments:
        for f in ("mass", "gyration"):
            links[f"{name}.{f}"] = [f"bodies.stance_{body}.{f}", f"bodies.swing_{body}.{f}"]
    hip = (
        "bodies.stance_thigh.point_masses[0].mass"
        if kneed
        else "bodies.stance_leg.point_masses[0].mass"
    )
    if hip in from_fields:
        links["hip_mass"] = [hip]
    return {k: p for k, p in links.items() if all(x in from_fields for x in p)}


def _described_state(x: FloatArray, kneed: bool, knee_stop: float) -> FloatArray:
    """A planar walker's internal state as its description's (one absolute
    angle per body: kneed, stance shank, stance thigh, swing thigh, swing shank)."""
    if not kneed:
        return np.asarray(x, dtype=float)
    q_st, q_sw, q_sh, w_st, w_sw, w_sh = x
    return np.array([q_st + knee_stop, q_st, q_sw, q_sh, w_st, w_st, w_sw, w_sh])


def kneed_foot(
    thigh: float, shank: float, radius: float, epsilon_t: float, foot: str
) -> tuple[float, float, float]:
    """Where a kneed leg's foot centre and knee stop sit when the line from the
    hip to the foot centre is at ``epsilon_t`` from the thigh (forward
    positive), in one of the readings of ``Walker2D.GARCIA_FEET`` (see
    :meth:`Walker2D.garcia_physical`). Returns ``(shank_length, foot_offset,
    knee_stop)`` for :class:`Walker2D`: the engine puts the foot centre
    ``shank_length - radius`` along the shank and ``foot_offset`` forward of it,
    so the returned shank length can differ from the physical ``shank``."""
    length = thigh + shank - radius
    if foot == "offset":
        return shank, length * math.tan(epsilon_t), 0.0
    if foot == "line":
        return length * math.cos(epsilon_t) - thigh + radius, length * math.sin(epsilon_t), 0.0
    if foot == "knee-angle":
        return shank, 0.0, _knee_angle_for(thigh, shank - radius, epsilon_t)
    if foot == "lowest-point":
        k = _knee_angle_for(thigh, shank, epsilon_t)
        return (
            shank - radius * math.cos(k - epsilon_t) + radius,
            radius * math.sin(k - epsilon_t),
            k,
        )
    raise ValueError(f"foot: must be one of {Walker2D.GARCIA_FEET}, got {foot!r}")


def _knee_angle_for(thigh: float, arm: float, eps: float) -> float:
    """The knee angle k at which a point ``arm`` along the shank from the knee
    lies on the line at ``eps`` from the thigh through the hip:
    atan2(arm sin k, thigh + arm cos k) = eps (closed form)."""
    if not abs(eps) < math.pi / 2:
        raise ValueError(f"epsilon_t: must lie in (-pi/2, pi/2), got {eps}")
    # arm sin(k - eps) = thigh sin(eps)
    x = thigh * math.sin(eps) / arm
    if abs(x) >= 1:
        raise ValueError(f"epsilon_t: {eps} cannot be reached with this shank")
    return eps + math.asin(x)


def _foot_axis_end(knee: FloatArray, angle: float, length: float) -> FloatArray:
    return knee + length * np.array([math.sin(angle), -math.cos(angle)])
