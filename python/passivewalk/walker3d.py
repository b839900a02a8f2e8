"""McGeer's three-dimensional straight-legged walker with disk feet (Garcia
thesis chapter 5).

Two identical rigid straight legs hang from a rigid hip axle; their hips are
``hip_spacing`` apart. A point mass ``hip_mass`` sits at the hip centre. Each
foot is a disk of radius ``foot_radius`` in its leg's sagittal plane, centred
on the leg axis. The stance disk rolls without slipping, which is a
nonholonomic constraint. A torsional hip spring and damper between the legs'
pitches, and a steering damper on the heading, are optional.

Frames and signs (ground frame: x downhill along the slope, y to the
walker's left, z the slope normal, up):

- heading ``psi``: rotation about z, positive turning left;
- bank ``phi``: rotation about the turned x axis, positive leaning the walker
  to its right (the axle's left end rises);
- pitch ``theta``: rotation of a leg about the axle, planar convention: from
  the slope normal, positive with the foot ahead of (downhill of) the hip.

On the Poincare section (just after heelstrike) the stance leg is always
the RIGHT leg. One step ends with a left-right mirror (psi, phi and their
rates change sign), so a symmetric gait is a fixed point of the one-step map.
The heading's mode then shows an eigenvalue near -1.

Section state, 8 numbers: ``(heading, bank, pitch_stance, pitch_swing,
heading_rate, bank_rate, pitch_stance_rate, pitch_swing_rate)``. With zero
hip spacing, the planar gait ``(q, -q, w1, w2)`` of the same straight-legged
walker is the 3-D state ``(0, 0, q, -q, 0, 0, w1, w2)``. The independent
section coordinates are the state without ``pitch_swing``, which the two
feet on the ground fix: ``(l - R) cos(phi) (cos pitch_stance - cos pitch_swing)
+ h sin(phi) = 0``.

Units: nondimensional by default (leg length 1, g = 1); any consistent units
work, and time is in whatever sqrt(length / gravity) makes it.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core
from . import _validate as v
from ._validate import FloatArray
from .described import DescribedWalker, parameters
from .gait import find_gait
from .models import Model
from .params import Parameter, checked, slope_parameter, split_path
from .planar import Segment, Walker2D
from .preset_files import read_preset
from .results import HeelstrikeReport

STATE_NAMES = (
    "heading",
    "bank",
    "pitch_stance",
    "pitch_swing",
    "heading_rate",
    "bank_rate",
    "pitch_stance_rate",
    "pitch_swing_rate",
)


MCGEER_GAIT = tuple(read_preset("mcgeer_3d")["gait"]["guess"])
"""The gait of ``Walker3D.mcgeer()`` at its default parameters (h = 0.15,
slope 0.032, R = 0.3), found by continuation in hip spacing from h = 0: a
section state, shape ``(8,)``, rad and rad per ``sqrt(l/g)``; period
2.6248061626, largest eigenvalue modulus 4.3627 (unstable)."""

MCGEER_INERTIA_PARAMETERS = {
    "d": (0.562244, 0.072705, 0.070994),
    "alpha": (-1.521920, -0.044393, 0.159859),
}
"""The inertia parameters of the thesis's fig. 5.10 leg (``d`` and ``alpha`` of
:meth:`Leg3D.from_inertia_parameters`); ``presets/mcgeer_3d.toml`` holds the
inertia matrix they give, which the tests check."""


#: a leg's fields (the registry, ``passivewalk.params``): five numbers, then
#: the radii of gyration or the inertia matrix
LEG_FIELDS = (
    Parameter("mass", "mass", "", "non-negative", 1.0),
    Parameter("length", "length", "", "positive", 1.0),
    Parameter("com", "length", "centre of mass down the leg from its hip end", default=0.37),
    Parameter("com_forward", "length", "centre of mass ahead of the leg axis", default=0.0),
    Parameter("com_outward", "length", "centre of mass away from the midline", default=0.0),
    Parameter("radii", "length", "radii of gyration: fore-aft, pitch, twist"),
    Parameter("inertia", "inertia", "about the centre of mass, right leg's frame"),
)


def _rotation(axis: int, a: float) -> FloatArray:
    c, s = math.cos(a), math.sin(a)
    r = np.eye(3)
    i, j = [(1, 2), (2, 0), (0, 1)][axis]
    r[i, i], r[i, j], r[j, i], r[j, j] = c, -s, s, c
    return r


@dataclass(frozen=True)
class Leg3D:
    """One straight leg of the 3-D walker.

    Lengths in the walker's length unit (leg lengths by default), mass in its
    mass unit. Frames and the leg's description: [3-D walker](models/walker3d.md#the-walker).

    Parameters
    ----------
    mass : float, optional
        Mass of the leg (non-negative).
    length : float, optional
        Length from the hip end to the foot's end (positive).
    com : float, optional
        Distance of the centre of mass down the leg from its hip end.
    com_forward : float, optional
        Offset of the centre of mass ahead of the leg axis.
    com_outward : float, optional
        Offset of the centre of mass away from the walker's midline.
    radii : tuple of float, shape ``(3,)``, optional
        Principal radii of gyration about the centre of mass (non-negative):
        about the leg's fore-aft axis, about the hip axis (pitch), about the
        leg's long axis (twist). The defaults are those of the thesis's
        fig. 5.10 leg (``sqrt((d1^2 + d3^2)/3)`` and ``sqrt((d2^2 + d3^2)/3)``).
    inertia : 3 x 3 nested tuple of float, optional
        The full inertia about the centre of mass in the RIGHT leg's frame (x
        forward, y along the axle to the left, z up the leg), mass times length
        squared. When given, ``radii`` are ignored. The left leg is built as its
        mirror image.

    Raises
    ------
    ValueError
        Naming the field: not finite, a negative ``mass`` or radius, a
        non-positive ``length``, ``radii`` without 3 entries, an ``inertia``
        that is not a finite, symmetric, positive semi-definite 3 x 3 matrix.
    """

    mass: float = 1.0
    length: float = 1.0
    com: float = 0.37
    com_forward: float = 0.0
    com_outward: float = 0.0
    radii: tuple[float, float, float] = (0.327, 0.327, 0.059)
    inertia: tuple[tuple[float, float, float], ...] | None = None  # 3 rows

    def __post_init__(self) -> None:
        for field in LEG_FIELDS[:5]:
            object.__setattr__(self, field.name, field.check(getattr(self, field.name)))
        r = tuple(v.finite(x, "radii") for x in self.radii)
        if len(r) != 3:
            raise ValueError(f"radii: must have 3 entries, got {len(r)}")
        for x in r:
            v.non_negative(x, "radii")
        object.__setattr__(self, "radii", r)
        if self.inertia is not None:
            i = np.asarray(self.inertia, dtype=float)
            if i.shape != (3, 3) or not np.all(np.isfinite(i)):
                raise ValueError("inertia: must be a finite 3x3 matrix")
            if not np.allclose(i, i.T, rtol=0, atol=1e-12 * max(1.0, np.abs(i).max())):
                raise ValueError("inertia: must be symmetric")
            if np.linalg.eigvalsh(i).min() < -1e-12 * max(1.0, np.abs(i).max()):
                raise ValueError("inertia: must be positive semi-definite")
            object.__setattr__(self, "inertia", tuple(tuple(float(x) for x in row) for row in i))

    def __repr__(self) -> str:
        parts = [
            f"mass={self.mass!r}",
            f"length={self.length!r}",
            f"com={self.com!r}",
            f"com_forward={self.com_forward!r}",
            f"com_outward={self.com_outward!r}",
        ]
        if self.inertia is None:
            parts.append(f"radii={self.radii!r}")
        else:
            rows = ", ".join("(" + ", ".join(f"{x:.6g}" for x in r) + ")" for r in self.inertia)
            parts.append(f"inertia=({rows})")
        return f"Leg3D({', '.join(parts)})"

    def inertia_matrix(self) -> FloatArray:
        """Inertia about the centre of mass in the right leg's frame.

        Returns
        -------
        numpy.ndarray, shape ``(3, 3)``
            ``inertia`` if given, else ``mass * diag(radii**2)``; mass times length
            squared.
        """
        if self.inertia is not None:
            return np.array(self.inertia, dtype=float)
        return self.mass * np.diag(np.square(self.radii))

    @classmethod
    def from_inertia_parameters(
        cls,
        mass: float,
        length: float,
        com: float,
        com_forward: float,
        com_outward: float,
        d: tuple[float, float, float],
        alpha: tuple[float, float, float],
    ) -> Leg3D:
        """A leg from the thesis's six-point-mass inertia parameterisation.

        Six point masses ``mass/6`` at ``+-d_i`` along the axes of a frame turned
        from the leg frame by ``alpha``: any positive ``d_i`` give a realisable
        inertia. The formula and the frame assumptions:
        [the mcgeer() preset and the inertia parameters](models/walker3d.md#the-mcgeer-preset-and-the-inertia-parameters).

        Parameters
        ----------
        mass, length, com, com_forward, com_outward : float
            As for :class:`Leg3D`.
        d : tuple of float, shape ``(3,)``
            Distances of the point masses along the turned axes (positive), length
            unit.
        alpha : tuple of float, shape ``(3,)``
            Angles ``(ax, ay, az)`` of the turned frame, rad.

        Returns
        -------
        Leg3D
            The leg with its ``inertia`` set.

        Raises
        ------
        ValueError
            ``d`` (not positive, not 3 entries), ``alpha`` (not finite, not 3
            entries), ``mass`` (negative), or a :class:`Leg3D` field.
        """
        dd = [v.positive(float(x), "d") for x in d]
        if len(dd) != 3:
            raise ValueError("d: must have 3 entries")
        a = [v.finite(float(x), "alpha") for x in alpha]
        if len(a) != 3:
            raise ValueError("alpha: must have 3 entries")
        turned = _rotation(0, a[0]) @ _rotation(1, a[1]) @ _rotation(2, a[2])
        it = np.zeros((3, 3))
        for i in range(3):
            e = turned[:, i]
            it += dd[i] ** 2 * (np.eye(3) - np.outer(e, e))
        it *= v.non_negative(mass, "mass") / 3.0
        # thesis axes (down the leg, forward, -y) as columns in our leg frame
        p = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, -1.0], [-1.0, 0.0, 0.0]])
        ours = p @ it @ p.T
        return cls(
            mass=mass,
            length=length,
            com=com,
            com_forward=com_forward,
            com_outward=com_outward,
            inertia=tuple((float(r[0]), float(r[1]), float(r[2])) for r in ours),
        )


class Walker3D(Model):
    """McGeer's 3-D straight-legged walker with disk feet (thesis chapter 5).

    Frames, signs and the section state are in the module docstring and on the
    [3-D walker](models/walker3d.md) page. Nondimensional by default (leg
    length 1, ``gravity=1``); any consistent units work, time is in
    ``sqrt(length / gravity)``. Continuation and sweeps take any of the
    parameters, and the leg's fields as ``"leg.com"``, ``"leg.com_forward"``,
    ``"leg.mass"``, ...

    Parameters
    ----------
    slope : float
        Slope angle, rad, in ``(-pi/2, pi/2)``.
    leg : Leg3D, optional
        The leg; ``None``: ``Leg3D()``.
    hip_mass : float, optional
        Point mass at the hip centre (non-negative).
    hip_spacing : float, optional
        Distance between the legs' hips along the axle, length unit; a negative
        value is the mirror image (legs crossed), allowed so that continuation
        can pass through the planar walker at 0.
    foot_radius : float, optional
        Radius of the disk feet (non-negative).
    hip_stiffness, hip_damping : float, optional
        Torsional spring and damper between the legs' pitches (non-negative):
        torque per rad, torque per rad per time unit.
    steering_damping : float, optional
        A generalised force ``-c psi'`` on the heading (non-negative).
    gravity : float, optional
        Acceleration of gravity (positive).
    reference_gait : sequence of float, shape ``(8,)``, optional
        A known gait, the ``"reference"`` guess.
    source : str, optional
        Where the parameters come from.

    Raises
    ------
    ValueError
        Naming the argument: ``leg`` not a :class:`Leg3D`, ``slope`` out of
        range, a negative mass, radius, stiffness or damping, a non-positive
        ``gravity``, a non-finite value, a ``source`` that is not a string.
    """

    state_names = STATE_NAMES
    _extras = ("reference_gait", "source")
    section_names = tuple(n for n in STATE_NAMES if n != "pitch_swing")

    @property
    def internal_names(self) -> tuple[str, ...]:
        """The section state, then the stance disk centre's position along
        the slope (x downhill, y to the left), integrated for drawing."""
        return STATE_NAMES + ("stance_disk_x", "stance_disk_y")

    def angle_names(self) -> tuple[str, ...]:
        """The angles of the internal state.

        Returns
        -------
        tuple of str
            ``("heading", "bank", "pitch_stance", "pitch_swing")``.
        """
        return STATE_NAMES[:4]

    PARAMETERS = (
        slope_parameter(gaits=(0.0, 0.3), title_format=".4g"),
        Parameter("hip_mass", "mass", "point mass at the hip centre", "non-negative", 0.0),
        Parameter(
            "hip_spacing",
            "length",
            "between the legs' hips along the axle",
            default=0.0,
            title="hip spacing {}",
            title_format=".3g",
            always_shown=True,
        ),
        Parameter(
            "foot_radius",
            "length",
            "disk feet",
            "non-negative",
            0.0,
            title="foot radius {}",
            title_format=".3g",
            always_shown=True,
        ),
        Parameter("hip_stiffness", "stiffness", "between the legs' pitches", "non-negative", 0.0),
        Parameter("hip_damping", "damping", "between the legs' pitches", "non-negative", 0.0),
        Parameter("steering_damping", "damping", "on the heading", "non-negative", 0.0),
        Parameter("gravity", "acceleration", "", "positive", 1.0),
    )
    PARAMETER_TABLES = {"leg": LEG_FIELDS}
    KIND_TITLE = "3-D walker"

    def __init__(
        self,
        slope: float,
        leg: Leg3D | None = None,
        hip_mass: float = 0.0,
        hip_spacing: float = 0.0,
        foot_radius: float = 0.0,
        hip_stiffness: float = 0.0,
        hip_damping: float = 0.0,
        steering_damping: float = 0.0,
        gravity: float = 1.0,
        reference_gait: tuple[float, ...] | None = None,
        source: str = "",
    ) -> None:
        leg = Leg3D() if leg is None else leg
        if not isinstance(leg, Leg3D):
            raise ValueError(f"leg: must be a passivewalk.Leg3D, got {type(leg).__name__}")
        checks = checked(
            self.PARAMETERS,
            {
                "slope": slope,
                "hip_mass": hip_mass,
                "hip_spacing": hip_spacing,
                "foot_radius": foot_radius,
                "hip_stiffness": hip_stiffness,
                "hip_damping": hip_damping,
                "steering_damping": steering_damping,
                "gravity": gravity,
            },
        )
        s = checks["slope"]
        self._params = {"slope": s, "leg": leg, **checks}
        self.reference_gait = (
            None
            if reference_gait is None
            else tuple(v.finite(x, "reference_gait") for x in reference_gait)
        )
        if not isinstance(source, str):
            raise ValueError(f"source: must be a string, got {source!r}")
        self.source = source
        inertia = leg.inertia_matrix().reshape(-1)
        self._engine = _core.Engine.walker3d(
            s,
            (
                float(leg.mass),
                float(leg.length),
                float(leg.com),
                float(leg.com_forward),
                float(leg.com_outward),
            ),
            [float(x) for x in inertia],
            self._params["hip_mass"],
            self._params["hip_spacing"],
            self._params["foot_radius"],
            self._params["hip_stiffness"],
            self._params["hip_damping"],
            self._params["steering_damping"],
            self._params["gravity"],
        )

    # ----- construction ------------------------------------------------
    def describe(self) -> DescribedWalker:
        """This walker as a description (data, ``space = 3``).

        Returns
        -------
        DescribedWalker
            The same walker (bit for bit the same strides), with this
            walker's reference gait and source, and the named parameters
            ``foot_radius`` and ``leg.mass`` (both legs).
        """
        description = json.loads(self._engine.description())
        fields = parameters(description)
        links = {
            "foot_radius": ["contacts.stance_foot.radius", "contacts.swing_foot.radius"],
            "leg.mass": ["bodies.stance_leg.mass", "bodies.swing_leg.mass"],
        }
        description["parameters"] = {k: p for k, p in links.items() if all(x in fields for x in p)}
        ref = None if self.reference_gait is None else self.guess("reference")
        return DescribedWalker(description, ref, self.source)

    def replace(self, **changes: Any) -> Walker3D:
        """A copy with parameters changed.

        Parameters
        ----------
        **changes
            New values by parameter name; the leg's fields as ``"leg.com"`` etc.

        Returns
        -------
        Walker3D
            The new walker (same ``reference_gait`` and ``source``).

        Raises
        ------
        ValueError
            ``param``: an unknown parameter or leg field; otherwise as
            :class:`Walker3D`.
        """
        p = dict(self._params)
        for key, val in changes.items():
            part, field = split_path(key)
            if field is not None:
                if part != "leg" or field not in {f.name for f in dataclasses.fields(Leg3D)}:
                    raise ValueError(f"param: unknown parameter {key!r} for Walker3D")
                p["leg"] = dataclasses.replace(p["leg"], **{field: val})
            elif key in p:
                p[key] = val
            else:
                raise ValueError(
                    f"param: unknown parameter {key!r} for Walker3D; known: {sorted(p)}"
                )
        return Walker3D(**p, reference_gait=self.reference_gait, source=self.source)

    @classmethod
    def from_planar(
        cls,
        walker: Walker2D,
        hip_spacing: float = 0.0,
        radii: tuple[float, float] | None = None,
        **kw: Any,
    ) -> Walker3D:
        """A straight-legged planar walker in 3-D.

        The same leg (mass, length, centre of mass, radius of gyration about the
        hip axis), hip mass, foot radius, springs, gravity and slope; a planar
        reference gait ``(q, qs, w1, w2)`` becomes ``(0, 0, q, qs, 0, 0, w1, w2)``.

        Parameters
        ----------
        walker : Walker2D
            A straight-legged walker whose feet are centred on the leg axis
            (``foot_offset`` 0).
        hip_spacing : float, optional
            Distance between the hips along the axle, length unit.
        radii : tuple of float, shape ``(2,)``, optional
            ``(fore_aft, twist)``: the radii of gyration the planar model does not
            have (default: the pitch radius, and a tenth of it).
        **kw
            Other :class:`Walker3D` arguments, overriding those taken over.

        Returns
        -------
        Walker3D
            The 3-D walker.

        Raises
        ------
        ValueError
            ``walker``: not a straight-legged Walker2D, or a nonzero foot offset.
        """
        if not isinstance(walker, Walker2D) or walker.kneed:
            raise ValueError("walker: must be a straight-legged passivewalk.Walker2D")
        p = walker.params
        if p["foot_offset"] != 0.0:
            raise ValueError(
                "walker: the 3-D walker's disk is centred on the leg axis; foot_offset must be 0"
            )
        seg = p["thigh"]
        fore_aft, twist = radii if radii is not None else (seg.gyration, 0.1 * seg.gyration)
        leg = Leg3D(
            mass=seg.mass,
            length=seg.length,
            com=seg.com,
            com_forward=seg.com_offset,
            radii=(fore_aft, seg.gyration, twist),
        )
        ref = None
        if walker.reference_gait is not None:
            q, qs, w1, w2 = walker.reference_gait
            ref = (0.0, 0.0, q, qs, 0.0, 0.0, w1, w2)
        args: dict[str, Any] = {
            "hip_mass": p["hip_mass"],
            "hip_spacing": hip_spacing,
            "foot_radius": p["foot_radius"],
            "hip_stiffness": p["hip_stiffness"],
            "hip_damping": p["hip_damping"],
            "gravity": p["gravity"],
            "reference_gait": ref,
            "source": f"3-D version of {walker.source or 'a planar walker'}",
        }
        args.update(kw)
        return cls(p["slope"], leg, **args)

    @classmethod
    def mcgeer(
        cls,
        slope: float = 0.032,
        hip_spacing: float = 0.15,
        foot_radius: float = 0.3,
        hip_mass: float = 0.0,
        hip_stiffness: float = 0.0,
        **kw: Any,
    ) -> Walker3D:
        """McGeer's 3-D walker as in the thesis's fig. 5.10, nondimensional.

        Legs 15% of the leg length apart, slope 0.032, feet of radius 0.3, the leg
        the thesis's gradient search reached; its ``"reference"`` gait (unstable,
        largest eigenvalue modulus 4.36) was reached by continuation in
        ``hip_spacing``. Leg parameters and the assumptions none of the thesis
        material prints: [the mcgeer() preset](models/walker3d.md#the-mcgeer-preset-and-the-inertia-parameters).

        Parameters
        ----------
        slope : float, optional
            Slope angle, rad.
        hip_spacing : float, optional
            Distance between the hips, leg lengths.
        foot_radius : float, optional
            Radius of the disk feet, leg lengths.
        hip_mass : float, optional
            Point mass at the hip, leg masses (the caption gives none).
        hip_stiffness : float, optional
            Hip spring, nondimensional torque per rad (its value is cut off in the
            seed).
        **kw
            Other :class:`Walker3D` arguments (``reference_gait`` defaults to
            ``MCGEER_GAIT``).

        Returns
        -------
        Walker3D
            The walker.

        Raises
        ------
        ValueError
            As :class:`Walker3D`, naming the argument.
        """
        doc = read_preset("mcgeer_3d")
        params = doc["params"]
        params.update(
            slope=slope,
            hip_spacing=hip_spacing,
            foot_radius=foot_radius,
            hip_mass=hip_mass,
            hip_stiffness=hip_stiffness,
        )
        params.update(kw)
        guess = params.pop("reference_gait", doc["gait"]["guess"])
        return cls.from_params(params, guess, params.pop("source", doc["source"]))

    @classmethod
    def from_params(
        cls,
        params: dict[str, Any],
        reference_gait: Any = None,
        source: str = "",
    ) -> Walker3D:
        """A walker from a model file's ``[params]`` table.

        Parameters
        ----------
        params : dict
            The parameters by name; the leg as a table (``mass``, ``length``,
            ``com``, ``com_forward``, ``com_outward`` and ``radii`` or
            ``inertia``).
        reference_gait : sequence of float, optional
            The ``"reference"`` guess (a model file's ``[gait] guess``).
        source : str, optional
            Where the parameters come from.

        Returns
        -------
        Walker3D
            The walker.

        Raises
        ------
        ValueError
            Naming the parameter (``leg``, ...); a ``TypeError`` for an
            unknown parameter name.
        """
        params = dict(params)
        if isinstance(params.get("leg"), dict):
            leg = dict(params["leg"])
            if "radii" in leg:
                leg["radii"] = tuple(float(x) for x in leg["radii"])
            if "inertia" in leg:
                leg["inertia"] = tuple(tuple(float(x) for x in row) for row in leg["inertia"])
            try:
                params["leg"] = Leg3D(**leg)
            except TypeError as exc:
                raise ValueError(f"leg: {exc}") from None
        if reference_gait is not None:
            params["reference_gait"] = tuple(float(x) for x in reference_gait)
        return cls(**params, source=source)

    # ----- properties --------------------------------------------------
    @property
    def leg(self) -> Leg3D:
        return self._params["leg"]

    @property
    def leg_length(self) -> float:
        return float(self.leg.length)

    def total_mass(self) -> float:
        """Total mass: both legs and the hip mass.

        Returns
        -------
        float
            In the parameters' mass unit.
        """
        return float(self._engine.total_mass())

    def gravity(self) -> float:
        """The ``gravity`` parameter.

        Returns
        -------
        float
            Acceleration of gravity (1 nondimensional).
        """
        return float(self._params["gravity"])

    def __repr__(self) -> str:
        p = self._params
        parts = [f"slope={p['slope']!r}", f"leg={p['leg']!r}"]
        for k in (
            "hip_mass",
            "hip_spacing",
            "foot_radius",
            "hip_stiffness",
            "hip_damping",
            "steering_damping",
        ):
            if p[k]:
                parts.append(f"{k}={p[k]!r}")
        if p["gravity"] != 1.0:
            parts.append(f"gravity={p['gravity']!r}")
        return f"Walker3D({', '.join(parts)})"

    def planar_equivalent(self) -> Walker2D:
        """The straight-legged planar walker with the same leg in its sagittal plane.

        What the 3-D walker reduces to with zero hip spacing and no lateral
        offsets (the steering damper is dropped).

        Returns
        -------
        Walker2D
            Leg radius of gyration from the inertia about the hip axis.
        """
        leg = self.leg
        pitch_inertia = float(leg.inertia_matrix()[1, 1])
        gyr = math.sqrt(pitch_inertia / leg.mass) if leg.mass > 0 else 0.0
        p = self._params
        return Walker2D.straight(
            p["slope"],
            Segment(leg.mass, gyr, leg.length, leg.com, leg.com_forward),
            hip_mass=p["hip_mass"],
            foot_radius=p["foot_radius"],
            gravity=p["gravity"],
            hip_stiffness=p["hip_stiffness"],
            hip_damping=p["hip_damping"],
        )

    # ----- gaits -------------------------------------------------------
    def guess(self, gait: str = "long") -> FloatArray:
        """A section state to start a gait search from.

        Parameters
        ----------
        gait : {"long", "short", "reference"}, optional
            ``"reference"``: the preset's reference gait; ``"long"``, ``"short"``:
            the gait of :meth:`planar_equivalent` found by a Newton search and
            placed in the sagittal plane.

        Returns
        -------
        numpy.ndarray, shape ``(8,)``
            Section state ``state_names``: rad and rad per time unit.

        Raises
        ------
        ValueError
            ``gait``: ``"reference"`` for a walker with no reference gait, or an
            unknown name.
        GaitNotFound
            The planar gait was not found.
        """
        if gait == "reference":
            if self.reference_gait is None:
                raise ValueError("gait: this walker has no reference gait")
            return np.array(self.reference_gait, dtype=float)
        g = find_gait(self.planar_equivalent(), gait)
        q, qs, w1, w2 = g.state
        x = np.array([0.0, 0.0, q, qs, 0.0, 0.0, w1, w2])
        return self.lift(self.project(x))

    # ----- geometry ----------------------------------------------------
    def points(self, x: Any) -> FloatArray:
        """The walker's key points in the ground frame.

        Parameters
        ----------
        x : array_like, shape ``(8,)`` or ``(10,)``
            A section or internal state; a section state puts the stance disk
            centre at x = y = 0.

        Returns
        -------
        numpy.ndarray, shape ``(5, 3)``
            Hip centre, stance disk centre, swing disk centre, stance contact,
            swing foot's lowest point; (x downhill, y left, z normal), length unit.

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

    def heelstrike_report(self, before_impact: Any) -> HeelstrikeReport:
        """What the heelstrike from a pre-impact state does.

        Parameters
        ----------
        before_impact : array_like, shape ``(8,)`` or ``(10,)``
            State just before heelstrike.

        Returns
        -------
        HeelstrikeReport
            Impulse on the new stance foot ``(x, y, z)`` in the ground frame
            (momentum unit), the old stance foot's takeoff speed and the kinetic
            energy before and after.

        Raises
        ------
        ValueError
            ``x``: of neither size or not finite.
        """
        return HeelstrikeReport.from_engine(
            self._engine.impact_report(self.internal_state(before_impact), "heelstrike")
        )

    def angular_momenta(self, x: Any, about: Any) -> tuple[FloatArray, float]:
        """Angular momenta about a point and about the hip axle.

        Parameters
        ----------
        x : array_like, shape ``(8,)`` or ``(10,)``
            A section or internal state.
        about : array_like, shape ``(3,)``
            The point, ground frame, length unit.

        Returns
        -------
        whole : numpy.ndarray, shape ``(3,)``
            The whole walker's angular momentum about ``about``.
        swing : float
            The swing leg's about the hip axle, along the hip joint's axis
            (pointing to the walker's right: positive swings the foot forward).

        Raises
        ------
        ValueError
            ``about``: not 3 finite numbers; ``x``: of neither size.
        """
        a = v.as_vector(about, "about", 3)
        xi = self.internal_state(x)
        e = self._engine
        whole = e.angular_momentum(xi, [float(c) for c in a])
        # about the hip centre, on the axle: the part along it is the same
        # about any point of the axle
        swing = np.dot(e.angular_momentum(xi, "hip", ["swing_leg"]), e.joint_axis(xi, "swing_leg"))
        return np.asarray(whole, dtype=float), float(swing)

    def step_length(self, before_impact: FloatArray, start: FloatArray | None = None) -> float:
        """Advance downhill of the contact point over a step, rolling included.

        From the stance contact at the start of the step (``start``) to the new
        contact just after heelstrike. Without ``start``: the downhill distance
        between the two contacts at heelstrike.

        Parameters
        ----------
        before_impact : numpy.ndarray, shape ``(8,)`` or ``(10,)``
            State just before the heelstrike.
        start : numpy.ndarray, shape ``(8,)``, optional
            Section state at the start of the step (the step is simulated).

        Returns
        -------
        float
            Step length, length unit.

        Raises
        ------
        ValueError
            ``start``: of the wrong size, or its step does not end in a heelstrike.
        """
        if start is None:
            p = self.points(before_impact)
            return float(p[4, 0] - p[3, 0])
        x0 = v.as_vector(start, "start", self.dim)
        traj = self.simulate(x0, steps=1)
        if traj.status != "ok" or not traj.event_indices("heelstrike").size:
            raise ValueError("start: the step from this state does not end in a heelstrike")
        # the last row is just after the impact: the new stance disk centre
        # (mirrored left-right, which leaves its downhill position alone)
        after = np.asarray(traj.states[-1])
        return float(self.points(after)[3, 0] - self.points(x0)[3, 0])
