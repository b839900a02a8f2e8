"""The general planar walker: linked rigid bodies with round feet and knees.

One description covers McGeer's straight-legged and kneed walkers, the
point-foot compass gait and Garcia's physical kneed walker. The equations of
motion come from the engine's recursive Newton-Euler pass (docs/models/planar.md).

Section state (just after heelstrike, both knees locked):
``(q_stance, q_swing, rate_stance, rate_swing)``, absolute angles from the
slope normal; independent coordinates ``(q_stance, rate_stance, rate_swing)``.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from typing import Any

import numpy as np

from . import _core, _hooks, asymptotics
from . import _validate as v
from ._validate import FloatArray
from .described import DescribedWalker
from .inertia import combine
from .models import Model
from .params import split_path
from .results import HeelstrikeReport

DEG = math.pi / 180.0


@dataclass(frozen=True)
class Segment:
    """One rigid segment of a leg.

    ``com`` is the distance of the centre of mass from the segment's proximal
    joint along the segment, ``com_offset`` its fore-aft offset (w, along the
    forward normal), ``gyration`` the radius of gyration about the centre of mass.
    """

    mass: float
    gyration: float
    length: float
    com: float
    com_offset: float = 0.0

    def __post_init__(self) -> None:
        for name in ("mass", "gyration", "length", "com", "com_offset"):
            object.__setattr__(self, name, v.finite(getattr(self, name), name))
        v.non_negative(self.mass, "mass")
        v.non_negative(self.gyration, "gyration")
        v.positive(self.length, "length")

    def as_tuple(self) -> tuple[float, float, float, float, float]:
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
    """The one rigid segment equal to thigh and shank locked at ``knee_stop``
    (same mass, centre of mass and moment of inertia), in the thigh's frame."""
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
    """A planar walker: hip point mass, two identical legs of one segment
    (straight) or two (thigh, shank, knee with a hyperextension stop at
    relative angle ``knee_stop``), round feet of radius ``foot_radius`` whose
    centre lies ``length - foot_radius`` along the last segment and
    ``foot_offset`` forward of its axis, optional hip spring and damper.

    Units are whatever the parameters are in (``gravity=1`` and unit leg
    length for the dimensionless models, SI for the physical ones).

    Heelstrike holds both knees at their stops through the impact, unless
    ``release_swing_knee=True`` (kneed walkers): then the new swing knee is
    free during the impact whenever holding it would take an impulse of the
    unlocking sign (the thesis's heelstrike, its fig. 2.12: the new swing
    shank keeps its angular momentum about the knee), and the next step may
    start with that knee already flexing. The section state then has a fifth
    entry, the swing shank's rate (``rate_swing_shank``).
    """

    _STATE_NAMES = ("q_stance", "q_swing", "rate_stance", "rate_swing")
    _extras = ("reference_gait", "source")
    _SECTION_NAMES = ("q_stance", "rate_stance", "rate_swing")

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
        s = v.slope(slope)
        self._params = {
            "slope": s,
            "thigh": thigh,
            "shank": shank,
            "hip_mass": v.non_negative(hip_mass, "hip_mass"),
            "foot_radius": v.non_negative(foot_radius, "foot_radius"),
            "foot_offset": v.finite(foot_offset, "foot_offset"),
            "knee_stop": v.finite(knee_stop, "knee_stop"),
            "gravity": v.positive(gravity, "gravity"),
            "hip_stiffness": v.non_negative(hip_stiffness, "hip_stiffness"),
            "hip_damping": v.non_negative(hip_damping, "hip_damping"),
            "lock_knees": v.boolean(lock_knees, "lock_knees"),
            "release_swing_knee": v.boolean(release_swing_knee, "release_swing_knee"),
        }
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
        self._mass, self._leg_length, self._beta = self._engine.planar_constants()

    # ----- construction ------------------------------------------------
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
        """A walker with one-segment (straight) legs."""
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
        """This walker as a description (data): a ``DescribedWalker`` that
        walks the same gaits, with this walker's reference gait (in its own
        section layout) and source. A place to start describing a walker of
        one's own: ``walker.describe().description`` is a plain dict, and
        ``walker.describe().to_toml()`` its walker file."""
        d = DescribedWalker(json.loads(self._engine.description()), source=self.source)
        if self.reference_gait is None:
            return d
        x = self.internal_state(self.guess("reference"))
        full = _described_state(x, self.kneed, self._params["knee_stop"])
        return DescribedWalker(d.description, d.project(full), self.source)

    def replace(self, **changes: Any) -> Walker2D:
        """A copy with parameters changed; segment fields as ``"thigh.mass"`` etc."""
        p = dict(self._params)
        for key, val in changes.items():
            seg, field = split_path(key)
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
        extra = ("rate_swing_shank",) if self.releases_swing_knee else ()
        return self._STATE_NAMES + extra

    @property
    def section_names(self) -> tuple[str, ...]:  # type: ignore[override]
        extra = ("rate_swing_shank",) if self.releases_swing_knee else ()
        return self._SECTION_NAMES + extra

    @property
    def beta(self) -> float:
        """Angle of the hip-to-foot-centre line from the (locked) leg's thigh axis."""
        return float(self._beta)

    def total_mass(self) -> float:
        return float(self._mass)

    def gravity(self) -> float:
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
        """Goswami, Thuilot & Espiau (1998) compass gait: legs of mass 5 with
        the centre of mass 0.5 from the hip, no inertia about it, hip mass 10,
        l = 1, g = 9.81 (SI), point feet. Their angles are from the vertical;
        ours from the slope normal: ours = theirs + slope. Their period-one gait
        at 3 degrees, [swing, stance, swing rate, stance rate] =
        [-0.32339, 0.21867, -0.37737, -1.09238], is the reference guess."""
        ref = (0.21867 + 3 * DEG, -0.32339 + 3 * DEG, -1.09238, -0.37737)
        return cls.straight(
            slope,
            Segment(5.0, 0.0, 1.0, 0.5),
            hip_mass=10.0,
            gravity=9.81,
            reference_gait=ref,
            source="Goswami, Thuilot & Espiau 1998",
        )

    @classmethod
    def point_foot(cls, beta: float = 0.01, slope: float = 0.009) -> Walker2D:
        """Garcia's point-foot straight-legged walker: hip mass 1, a point mass
        ``beta`` at each foot, massless legs of length 1, g = 1. It tends to the
        simplest walker as beta -> 0 (the mass ratio must be > 0 here)."""
        b = v.positive(beta, "beta")
        return cls.straight(
            slope,
            Segment(b, 0.0, 1.0, 1.0),
            hip_mass=1.0,
            gravity=1.0,
            source="Garcia et al. 1998, foot mass ratio beta",
        )

    @classmethod
    def mcgeer_kneed(
        cls,
        slope: float = 0.0456,
        foot_offset: float = 0.04,
        foot: str | None = None,
        epsilon_t: float | None = None,
        release_swing_knee: bool = False,
    ) -> Walker2D:
        """McGeer (1990) "Passive walking with knees", nominal walker: thigh
        m = 0.1, r = 0.135, l = 0.46, c = 0.20; shank m = 0.062, r = 0.186,
        l = 0.54, c = 0.24, w = 0.01; foot radius 0.2; 68% of the mass at the
        hip (0.6885); slope 0.0456; l = g = 1. The foot-centre offset is not
        printed in the paper: ``foot_offset`` (default 0.04, see
        docs/planar-walkers.md), with a straight knee stop and the foot centre
        that far forward of the shank's end. At the default slope and offset
        the reference guess is our converged period-one gait.

        ``foot`` and ``epsilon_t`` place the foot centre instead as in
        :meth:`garcia_physical` (one of ``GARCIA_FEET``, the hip-to-foot-centre
        line at ``epsilon_t`` from the thigh; ``foot_offset`` is then unused).

        Flags. The default gait flags a slightly buckling stance knee (-0.007)
        and heelstrike impulses of the unlocking sign on both knees. A search
        over the unprinted offset and the conventions (docs/kneed-walkers.md,
        section 4: 3 foot readings x epsilon_T 0-0.12 x the sign of w x where c
        is measured from; 122 gaits) found that with the knees held through
        heelstrike every gait has an impulse of the unlocking sign on the new
        *swing* knee. McGeer and Garcia release that knee at heelstrike:
        ``release_swing_knee=True``. With it,
        ``mcgeer_kneed(foot="lowest-point", epsilon_t=0.1305,
        release_swing_knee=True)`` walks with no flag at all: stable, its
        dominant eigenvalues a complex pair of modulus 0.447 at +-0.92 rad
        (McGeer prints 0.447 at +-0.947), stance knee torque 0.022, new
        stance knee impulse 0.0046, clearance 0.0081.
        """
        shank_length, offset, stop = 0.54, foot_offset, 0.0
        if foot is not None:
            if epsilon_t is None:
                raise ValueError("epsilon_t: required with foot")
            eps = v.finite(epsilon_t, "epsilon_t")
            shank_length, offset, stop = kneed_foot(0.46, 0.54, 0.2, eps, foot)
        elif epsilon_t is not None:
            raise ValueError("epsilon_t: needs foot (the reading it places the foot centre in)")
        return cls(
            slope,
            Segment(0.1, 0.135, 0.46, 0.20),
            Segment(0.062, 0.186, shank_length, 0.24, 0.01),
            hip_mass=0.6885,
            foot_radius=0.2,
            foot_offset=offset,
            knee_stop=stop,
            gravity=1.0,
            reference_gait=(0.311762341, -0.411679133, -0.367128844, -0.174536353)
            if foot is None
            else None,
            release_swing_knee=release_swing_knee,
            source="McGeer 1990, passive walking with knees",
        )

    @classmethod
    def mcgeer_straight(cls, slope: float = 0.0456, foot_offset: float = 0.04) -> Walker2D:
        """McGeer's nominal kneed walker with its knees locked, as one rigid
        straight leg (same mass, centre of mass and inertia; see
        ``combine_segments``)."""
        k = cls.mcgeer_kneed(slope, foot_offset)
        leg = combine_segments(k._params["thigh"], k._params["shank"])
        return cls.straight(
            slope,
            leg,
            hip_mass=0.6885,
            foot_radius=0.2,
            foot_offset=foot_offset,
            gravity=1.0,
            source="McGeer 1990 nominal walker, knees locked",
        )

    @classmethod
    def hsu_chen_kneed(cls, slope: float = 0.0504) -> Walker2D:
        """Hsu Chen (2007) point-foot kneed walker: hip mass 0.5; thigh mass 0.5,
        length 0.5, centre of mass 0.325 below the hip; shank mass 0.05, length
        0.5, centre of mass 0.125 below the knee; point masses (no inertia),
        g = 9.81, slope 0.0504. Their angles are from the vertical: ours =
        theirs + slope. Published gait: stance 0.1877, swing -0.2884, rates
        -1.1014 and -0.0399 (the reference guess)."""
        ref = (0.1877 + 0.0504, -0.2884 + 0.0504, -1.1014, -0.0399)
        return cls(
            slope,
            Segment(0.5, 0.0, 0.5, 0.325),
            Segment(0.05, 0.0, 0.5, 0.125),
            hip_mass=0.5,
            gravity=9.81,
            reference_gait=ref,
            source="Hsu Chen 2007",
        )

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
        """Garcia's physical kneed walker (thesis fig. 4.3, SI), in the reading
        of its caption chosen by computation (docs/kneed-walkers.md).
        ``release_swing_knee=True`` uses the thesis's heelstrike (the new swing
        knee free through the impact unless its stop must push).

        Printed: thigh l_t = 0.35, m_t = 2.345, r_t = 0.099, c_t = 0.091,
        w_t = 0; shank l_s = 0.46, m_s = 1.013, r_s = 0.197, c_s = 0.17,
        w_s = 0.025; foot radius R = 0.2; epsilon_T = 0.097, the angle between
        the stance thigh and the line from the hip to the foot centre;
        g = 9.81; slope 0.036 (the gait of fig. 4.3).

        What the caption leaves open, and what we assume by default (the one
        reading of the 4 x 2 x 2 x 2 x 5 surveyed that gives, with no hip
        mass, a stable band of slopes containing 0.036 whose gaits clear the
        ground, lock the stance knee with a positive torque and keep it locked
        at heelstrike, and whose branch ends in scuffing at low slope):

        - ``com_from="proximal"``: c_t from the hip, c_s from the knee
          (``"distal"``: from the knee and from the shank's end);
        - ``shank_com_offset=-0.025``: the shank's centre of mass 0.025
          *behind* the shank axis (w_s measured backward; forward is
          positive everywhere in this package);
        - ``epsilon_t=+0.097``: the foot centre forward of the thigh line
          (negative: behind; no reading with it walks);
        - ``foot="lowest-point"``: the knee stop holds the locked shank turned
          forward from the thigh by the angle k that puts the shank's end on the
          line at epsilon_T from the thigh (k = 0.1708 rad); the foot centre is
          on that line R above the shank's end, so standing on a level floor
          the foot's lowest point is the shank's end. Other readings:
          ``"knee-angle"`` (the same kind of stop, foot centre on the shank axis
          l_s - R from the knee), ``"offset"`` (straight knee stop, foot centre
          (l_t + l_s - R) tan(epsilon_T) forward of the shank's end, the
          preset before this reading was chosen), ``"line"`` (straight stop,
          foot centre on the epsilon_T line l_t + l_s - R from the hip);
        - ``hip_mass=0``: the caption lists no hip mass; the hip pieces of the
          double leg set are counted in the thigh, as the equivalent-legs
          procedure of section 2.14.2 does with everything bolted to a leg;
        - r_t, r_s are radii of gyration about each segment's centre of mass.

        The thesis's own angles are measured from lines offset by epsilon_T from
        the segments; ours are the thigh's absolute angle from the slope normal
        (the leg line is at ``beta`` from it). The offset only shifts the angles
        and does not change the motion. The segment "length" of the shank is set
        so that the engine's foot centre (length - R along the shank,
        ``foot_offset`` forward) is where the reading puts it; the shank's mass
        distribution is measured from the knee and does not depend on it.
        """
        lt, ls, r = 0.35, 0.46, 0.2
        eps = v.finite(epsilon_t, "epsilon_t")
        w_s = v.finite(shank_com_offset, "shank_com_offset")
        if foot not in cls.GARCIA_FEET:
            raise ValueError(f"foot: must be one of {cls.GARCIA_FEET}, got {foot!r}")
        if com_from not in ("proximal", "distal"):
            raise ValueError(f"com_from: must be 'proximal' or 'distal', got {com_from!r}")
        ct = 0.091 if com_from == "proximal" else lt - 0.091
        cs = 0.17 if com_from == "proximal" else ls - 0.17
        ls_model, offset, stop = kneed_foot(lt, ls, r, eps, foot)
        return cls(
            slope,
            Segment(2.345, 0.099, lt, ct, 0.0),
            Segment(1.013, 0.197, ls_model, cs, w_s),
            hip_mass=hip_mass,
            foot_radius=r,
            foot_offset=offset,
            knee_stop=stop,
            gravity=9.81,
            release_swing_knee=release_swing_knee,
            # the gait of fig. 4.3 at slope 0.036 in the default reading (a guess
            # elsewhere; find_gait(model) also reaches it from the parameters alone)
            reference_gait=cls.GARCIA_GAIT_036,
            source="Garcia 1999 thesis, fig. 4.3",
        )

    #: garcia_physical()'s gait at slope 0.036 (find_gait at rtol = atol = 1e-12)
    GARCIA_GAIT_036 = (0.153383231, -0.347383231, -1.0725167686, -0.7058003661)

    # the tuned kneed walker's changes to the lab walker (docs/kneed-walkers.md, section 3)
    GARCIA_TUNED_THIGH_COM = 0.0273
    GARCIA_TUNED_SHANK_GYRATION = 0.0985

    @classmethod
    def garcia_tuned(cls, slope: float = 0.01, release_swing_knee: bool = False) -> Walker2D:
        """A tuned kneed walker near the lab walker, with gaits down to zero
        slope (thesis ch. 4, figs. 4.8-4.10; docs/kneed-walkers.md, section 3).

        It is ``garcia_physical()`` with two changes and then tuned:

        - the thigh's centre of mass 0.0273 m below the hip (lab: 0.091);
        - the shank's radius of gyration 0.0985 m (lab: 0.197);
        - ``pw.design.tune_kneed``: the fore-aft centre-of-mass offsets set so
          that it stands still on level ground (thigh +0.01737 m, shank
          -0.01256 m).

        It is not the thesis's tuned walker C: Table 4.1's parameters are not
        in our notes. Tuning the lab walker itself gives no gaits at any slope
        we searched; this one came from a search over the segments' mass
        distributions for tuned walkers with gaits at slope 0.002. It has the
        thesis's two families to zero slope: a short-step gait, always
        unstable, with step length proportional to the slope, and a long-step
        gait, stable from zero slope to a period doubling at slope 0.0720.
        """
        lab = cls.garcia_physical(slope, release_swing_knee=release_swing_knee)
        w = _hooks.call(
            "tune_kneed",
            lab.replace(
                **{
                    "thigh.com": cls.GARCIA_TUNED_THIGH_COM,
                    "shank.gyration": cls.GARCIA_TUNED_SHANK_GYRATION,
                }
            ),
        )
        return Walker2D(**w._params, source="tuned kneed walker near Garcia's lab walker")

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
        """A tuned walker (thesis ch. 4): at zero slope it can stand with the
        stance leg locked, the swing leg free, legs parallel and the hip above
        the contact. The centre of mass of each leg (knee locked) is moved onto
        the line through the hip and the foot centre by setting the fore-aft
        offset of the last segment's centre of mass; the foot centre is on that
        line by construction."""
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
        """Whether the leg's centre of mass (knee locked, at its stop) lies on
        the hip-to-foot-centre line."""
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
        """A section state to start a gait search from: the preset's published
        gait when it has one at this slope ("reference"), otherwise the
        simplest walker's small-slope formulas scaled by sqrt(g / leg length)."""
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
        """(hip, stance foot centre, swing foot centre, stance contact, swing
        contact) in the slope frame, for a section or internal state."""
        return np.asarray(self._engine.points(self.internal_state(x)))

    def step_length(self, before_impact: FloatArray, start: FloatArray | None = None) -> float:
        """Advance of the contact point over a step: from the stance contact at
        the start of the step (``start``; at heelstrike when omitted) to the new
        contact at heelstrike. With round feet this includes the rolling."""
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
        """(swing foot height, swing foot ahead of the stance foot, stance knee
        locking torque, swing knee stop torque) at an internal state in ``mode``."""
        return tuple(self._engine.monitors(self.internal_state(x), v.mode(mode)))  # type: ignore[return-value]

    def heelstrike_report(self, before_impact: Any) -> HeelstrikeReport:
        """Impulses and energies of the heelstrike from a pre-impact state."""
        return HeelstrikeReport.from_engine(
            self._engine.heelstrike_report(self.internal_state(before_impact))
        )

    def shank_momenta(self, x: Any) -> tuple[float, float]:
        """Angular momentum of each shank about its own knee: (stance shank
        about the stance knee, swing shank about the swing knee), kneed
        walkers. Conserved through an impact that leaves that knee free."""
        if not self.kneed:
            raise ValueError("model: shank momenta need a kneed walker")
        return tuple(self._engine.shank_momenta(self.internal_state(x)))  # type: ignore[return-value]

    def angular_momenta(self, x: Any, about: tuple[float, float]) -> tuple[float, float, float]:
        """(whole walker about ``about``, swing leg about the hip, stance leg about the hip)."""
        return tuple(
            self._engine.angular_momenta(self.internal_state(x), (float(about[0]), float(about[1])))
        )  # type: ignore[return-value]

    def skeleton(self, x: FloatArray) -> list[FloatArray]:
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
                "rate_stance",
                "rate_swing",
                "rate_swing_shank",
            )
        return self._STATE_NAMES

    def contact_origin(self, start: FloatArray) -> float:
        stop = self._params["knee_stop"] if self.kneed else 0.0
        return -self._params["foot_radius"] * (float(start[0]) + stop)

    def skeleton_masses(self, x: FloatArray) -> FloatArray:
        return self.points(x)[:1]

    def characteristics(
        self, gait_state: FloatArray, rtol: float = 1e-10, atol: float = 1e-10
    ) -> dict[str, Any]:
        """Foot clearance, knee torques, impulses and flags of the step from
        ``gait_state``, from a densely sampled simulation of one step."""
        traj = self.simulate(
            gait_state, steps=1, rtol=rtol, atol=atol, dt=0.002 * self._time_unit()
        )
        out: dict[str, Any] = {}
        hs = [i for i, k in enumerate(traj.event_kinds) if k == "heelstrike"]
        t_hs = traj.event_times[hs[0]] if hs else traj.times[-1]
        rows = [i for i in range(len(traj.times)) if traj.times[i] < t_hs] or [0]
        mon = np.array([self._engine.monitors(traj.states[i], int(traj.modes[i])) for i in rows])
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
        before = traj.states[rows[-1] + 1] if hs else traj.states[-1]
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
        kinds = list(traj.event_kinds)
        out["kneestrike_loss"] = 0.0
        if "kneestrike" in kinds:
            tk = traj.event_times[kinds.index("kneestrike")]
            ik = np.nonzero(traj.times == tk)[0]
            out["kneestrike_loss"] = self.kinetic_energy(traj.states[ik[0]]) - self.kinetic_energy(
                traj.states[ik[-1]]
            )
        out["flags"] = tuple(flags)
        return out

    def _time_unit(self) -> float:
        return math.sqrt(self.leg_length / self.gravity())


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
