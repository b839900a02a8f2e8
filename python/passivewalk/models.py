"""Walker models: thin Python fronts over the Rust engine."""

from __future__ import annotations

import math
from typing import Any, ClassVar

import numpy as np

from . import _core, _hooks, asymptotics
from . import _validate as v
from ._validate import FloatArray
from .params import Parameter, checked, slope_parameter
from .results import Step, Strides, Trajectory, step_from_result
from .swings import multi_swing_guess


class Model:
    """A walker: the stride map and its Poincare section, computed by the engine.

    The base class of :class:`Simplest`, :class:`RimlessWheel`,
    :class:`Walker2D` and :class:`Walker3D`; not built directly. Subclasses set
    ``_engine`` and ``_params`` and name their state entries
    (``state_names``, ``section_names``). States, frames, angle signs and units
    are fixed in the [conventions](conventions.md).
    """

    state_names: tuple[str, ...] = ()
    section_names: tuple[str, ...] = ()
    #: the kind's parameters (``passivewalk.params``: the registry)
    PARAMETERS: ClassVar[tuple[Parameter, ...]] = ()
    #: the fields of its parameters that are tables (a segment, a leg)
    PARAMETER_TABLES: ClassVar[dict[str, tuple[Parameter, ...]]] = {}
    #: its parameters are fields found by the last part of their path
    #: (a described walker's ``bodies.swing_leg.mass`` is a ``mass``)
    FIELDS_BY_LAST_PART: ClassVar[bool] = False
    #: what figure titles call the kind
    KIND_TITLE: ClassVar[str] = ""
    _engine: Any
    _params: dict[str, Any]

    def title_name(self) -> str:
        """What figure titles call this walker (its kind, or its source).

        Returns
        -------
        str
            The name titles begin with.
        """
        return self.KIND_TITLE or type(self).__name__

    # ----- parameters -------------------------------------------------
    @property
    def params(self) -> dict[str, Any]:
        return dict(self._params)

    def __eq__(self, other: object) -> bool:
        """The same kind of walker with the same parameters (and the same
        reference gait and source label, where the kind has them)."""
        if type(other) is not type(self):
            return NotImplemented
        assert isinstance(other, Model)
        return bool(
            self._params == other._params
            and getattr(self, "reference_gait", None) == getattr(other, "reference_gait", None)
            and getattr(self, "source", "") == getattr(other, "source", "")
        )

    def __hash__(self) -> int:
        return hash((type(self).__name__, self.slope))

    #: Attributes ``__init__`` takes besides ``_params`` (kept by pickling).
    _extras: tuple[str, ...] = ()

    def __reduce__(self) -> tuple[Any, ...]:
        # the engine does not pickle; rebuild the model from its parameters
        # and every other argument __init__ took (reference gait, source)
        extras = {k: getattr(self, k) for k in self._extras}
        return (_rebuild, (type(self), self.params, extras))

    def to_toml(self) -> str:
        """This walker as a TOML model file.

        Returns
        -------
        str
            The model file's text; ``passivewalk.load_model`` reads it back.
        """
        text: str = _hooks.call("to_toml", self)
        return text

    def replace(self, **changes: Any) -> Model:
        """A copy with some parameters changed.

        Parameters
        ----------
        **changes
            New values of parameters, by the names in ``params``.

        Returns
        -------
        Model
            A new walker of the same kind.

        Raises
        ------
        ValueError
            ``param``: an unknown parameter name; or the argument's own name when a
            new value is invalid.
        """
        unknown = set(changes) - set(self._params)
        if unknown:
            raise ValueError(
                f"param: unknown parameter(s) {sorted(unknown)} for {type(self).__name__}; "
                f"known: {sorted(self._params)}"
            )
        p = self.params
        p.update(changes)
        return type(self)(**p)

    @property
    def slope(self) -> float:
        return float(self._params["slope"])

    @property
    def event_names(self) -> tuple[str, ...]:
        """The walker's kinds of event (its guards' names over its modes):
        an event's id (``Step.event_ids``, ``Trajectory.event_ids``) is its
        kind's index here."""
        return tuple(self._engine.event_names)

    def event_id(self, kind: str) -> int:
        """The id of a kind of event.

        Parameters
        ----------
        kind : str
            One of ``event_names``.

        Returns
        -------
        int
            Its index in ``event_names``.

        Raises
        ------
        ValueError
            ``kind``: not one of the walker's events.
        """
        names = self.event_names
        if kind not in names:
            raise ValueError(f"kind: {type(self).__name__} has no {kind!r} events; it has {names}")
        return names.index(kind)

    @property
    def dim(self) -> int:
        """Size of a state on the Poincare section (what strides take and return)."""
        return int(self._engine.state_dim)

    @property
    def internal_dim(self) -> int:
        """Size of the state the equations of motion use (trajectory rows)."""
        return int(self._engine.dim)

    def internal_state(self, x: Any) -> FloatArray:
        """A section state, or an internal state, as an internal state.

        Parameters
        ----------
        x : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            A section state (angles in rad, rates in rad per time unit) or an
            internal state, which is returned unchanged.

        Returns
        -------
        numpy.ndarray, shape ``(internal_dim,)``
            The state the equations of motion use (entries ``internal_names``).

        Raises
        ------
        ValueError
            ``x``: not 1-D, not finite, or of neither size.
        """
        a = v.as_vector(x, "x")
        if a.shape[0] == self.internal_dim:
            return a
        if a.shape[0] == self.dim:
            return np.asarray(self._engine.enter(a))
        raise ValueError(
            f"x: must have {self.dim} or {self.internal_dim} entries, got {a.shape[0]}"
        )

    @property
    def section_dim(self) -> int:
        return int(self._engine.section_dim)

    def __repr__(self) -> str:
        args = ", ".join(f"{k}={val!r}" for k, val in self._params.items())
        return f"{type(self).__name__}({args})"

    # ----- the stride map ---------------------------------------------
    def stride(
        self,
        x: Any,
        rtol: float = 1e-10,
        atol: float = 1e-10,
        *,
        t_max: float | None = None,
        method: str = "dop853",
        jacobian: bool = False,
    ) -> Step:
        """One step from section state ``x`` to just after the next heelstrike.

        Parameters
        ----------
        x : array_like, shape ``(dim,)``
            Section state just after a heelstrike (``state_names``): angles in rad,
            rates in rad per time unit.
            rtol, atol : float, optional
                Relative and absolute tolerances of the adaptive integrator (each in
                ``[1e-15, 1e-3]``; default ``1e-10``).
            t_max : float, optional
                Longest step to integrate, in the model's time unit (``sqrt(l/g)``
                when nondimensional, s in SI; see [conventions](conventions.md)). ``None``: the
                model's own bound. A step that reaches it ends as a fall.
            method : {"dop853", "dopri5"}, optional
                Runge-Kutta pair of the integrator (``"rk45"`` is an alias of
                ``"dopri5"``).
        jacobian : bool, optional
            Also integrate the variational equations and return the exact Jacobian
            of the stride map and the gradient of the step time.

        Returns
        -------
        Step
            The state just after the next heelstrike (or where the walker fell),
            the state just before it, the step time and ``status`` ("ok" or
            "fell", with a ``reason``). Falling is a result, not an exception.

        Raises
        ------
        ValueError
            Naming the argument: ``x`` of the wrong size or not finite, ``rtol``,
            ``atol`` or ``t_max`` out of range, an unknown ``method``, a
            ``jacobian`` that is not a bool.
        """
        # The engine checks the size and finiteness of x and the tolerances
        # (ValueError naming the argument). A float64 array and float
        # tolerances go straight to it; anything else is converted and
        # checked here first.
        if type(jacobian) is not bool:
            jacobian = v.boolean(jacobian, "jacobian")
        if t_max is not None and type(t_max) is not float:
            t_max = v.positive(t_max, "t_max")
        if not (type(x) is np.ndarray and type(rtol) is float and type(atol) is float):
            x = v.as_vector_unchecked(x, "x")
            rtol, atol = v.tolerance(rtol, "rtol"), v.tolerance(atol, "atol")
        try:
            r = self._engine.stride(x, rtol, atol, t_max, method, jacobian)
        except TypeError:
            # an array of another dtype or shape
            x = v.as_vector_unchecked(x, "x")
            r = self._engine.stride(x, rtol, atol, t_max, method, jacobian)
        return step_from_result(r)

    def strides(
        self,
        X: Any,
        rtol: float = 1e-10,
        atol: float = 1e-10,
        *,
        t_max: float | None = None,
        method: str = "dop853",
        threads: int | None = None,
    ) -> Strides:
        """One stride from every row of ``X``, in parallel with the GIL released.

        Identical, bit for bit, to calling ``stride`` row by row.

        Parameters
        ----------
        X : array_like, shape ``(n, dim)``
            One section state per row (see :meth:`stride`).
            rtol, atol : float, optional
                Relative and absolute tolerances of the adaptive integrator (each in
                ``[1e-15, 1e-3]``; default ``1e-10``).
            t_max : float, optional
                Longest step to integrate, in the model's time unit (``sqrt(l/g)``
                when nondimensional, s in SI; see [conventions](conventions.md)). ``None``: the
                model's own bound. A step that reaches it ends as a fall.
            method : {"dop853", "dopri5"}, optional
                Runge-Kutta pair of the integrator (``"rk45"`` is an alias of
                ``"dopri5"``).
        threads : int, optional
            Number of worker threads; ``None``: the engine's pool (all cores).

        Returns
        -------
        Strides
            ``states`` of shape ``(n, dim)`` (the state after each stride),
            ``periods`` of shape ``(n,)`` in the model's time unit, ``codes``
            (0 ok, 1 fell, 2 numerical failure) and ``reasons``.

        Raises
        ------
        ValueError
            Naming the argument: ``X`` not a finite ``(n, dim)`` matrix, ``rtol``,
            ``atol`` or ``t_max`` out of range, ``threads`` not a positive integer
            (or far more than the machine's cores).
        """
        X = v.as_matrix(X, "X", self.dim)
        if threads is not None:
            threads = v.positive_int(threads, "threads")
            if threads >= 2**32:  # the engine says how many it allows
                raise ValueError(f"threads: far more than this machine's cores, got {threads}")
        r = self._engine.strides(
            X,
            v.tolerance(rtol, "rtol"),
            v.tolerance(atol, "atol"),
            None if t_max is None else v.positive(t_max, "t_max"),
            method,
            threads,
        )
        return Strides(states=r.states, periods=r.periods, codes=r.codes, reasons=tuple(r.reasons))

    def simulate(
        self,
        x: Any,
        steps: int = 1,
        rtol: float = 1e-10,
        atol: float = 1e-10,
        *,
        t_max: float | None = None,
        method: str = "dop853",
        dt: float = 0.0,
    ) -> Trajectory:
        """``steps`` consecutive strides with the motion recorded.

        Parameters
        ----------
        x : array_like, shape ``(dim,)``
            Initial section state (see :meth:`stride`).
        steps : int, optional
            Number of strides (positive).
            rtol, atol : float, optional
                Relative and absolute tolerances of the adaptive integrator (each in
                ``[1e-15, 1e-3]``; default ``1e-10``).
            t_max : float, optional
                Longest step to integrate, in the model's time unit (``sqrt(l/g)``
                when nondimensional, s in SI; see [conventions](conventions.md)). ``None``: the
                model's own bound. A step that reaches it ends as a fall.
            method : {"dop853", "dopri5"}, optional
                Runge-Kutta pair of the integrator (``"rk45"`` is an alias of
                ``"dopri5"``).
        dt : float, optional
            Sampling interval in the model's time unit; ``0`` (default) records
            every accepted integrator step.

        Returns
        -------
        Trajectory
            ``times`` of shape ``(m,)``, ``states`` of shape
            ``(m, internal_dim)`` (the internal state, entries ``internal_names``),
            the events, ``section_states`` of shape ``(k + 1, dim)`` just after each
            heelstrike (the first is ``x``) and ``periods`` of shape ``(k,)``;
            ``status`` "fell" with a ``reason`` if the walker fell before ``steps``
            strides.

        Raises
        ------
        ValueError
            Naming the argument: ``x``, ``steps`` (not a positive integer, or a
            result too large for memory), ``rtol``, ``atol``, ``t_max``, ``dt``
            (negative) or ``method``.
        """
        x = v.as_vector(x, "x", self.dim)
        steps = v.positive_int(steps, "steps")
        v.check_size("steps", steps, self.internal_dim + 2)
        w = self._engine.simulate(
            x,
            steps,
            v.tolerance(rtol, "rtol"),
            v.tolerance(atol, "atol"),
            None if t_max is None else v.positive(t_max, "t_max"),
            method,
            v.non_negative(dt, "dt"),
        )
        return Trajectory(
            times=w.times,
            states=w.states,
            modes=w.modes,
            event_times=w.event_times,
            event_kinds=tuple(w.event_kinds),
            section_states=w.section_states,
            periods=w.periods,
            status=w.status,
            reason=w.reason,
            event_ids=w.event_ids,
            model=self,
        )

    # ----- the section ------------------------------------------------
    def lift(self, z: Any) -> FloatArray:
        """Independent section coordinates to the full state just after heelstrike.

        Parameters
        ----------
        z : array_like, shape ``(section_dim,)``
            Independent section coordinates (``section_names``): rad and rad per
            time unit.

        Returns
        -------
        numpy.ndarray, shape ``(dim,)``
            The section state with both feet on the ground.

        Raises
        ------
        ValueError
            ``z``: of the wrong size or not finite.
        """
        return np.asarray(self._engine.lift(v.as_vector(z, "z", self.section_dim)))

    def project(self, x: Any) -> FloatArray:
        """Full section state to its independent section coordinates.

        Parameters
        ----------
        x : array_like, shape ``(dim,)``
            A section state (``state_names``).

        Returns
        -------
        numpy.ndarray, shape ``(section_dim,)``
            Its independent coordinates (``section_names``); ``lift`` inverts it on
            the section.

        Raises
        ------
        ValueError
            ``x``: of the wrong size or not finite.
        """
        return np.asarray(self._engine.project(v.as_vector(x, "x", self.dim)))

    def lift_jacobian(self, z: Any) -> FloatArray:
        """Jacobian of :meth:`lift`.

        Parameters
        ----------
        z : array_like, shape ``(section_dim,)``
            Independent section coordinates.

        Returns
        -------
        numpy.ndarray, shape ``(dim, section_dim)``
            d section state / d independent coordinates.

        Raises
        ------
        ValueError
            ``z``: of the wrong size or not finite.
        """
        return np.asarray(self._engine.lift_jacobian(v.as_vector(z, "z", self.section_dim)))

    def project_jacobian(self, x: Any) -> FloatArray:
        """Jacobian of :meth:`project`.

        Parameters
        ----------
        x : array_like, shape ``(dim,)``
            A section state.

        Returns
        -------
        numpy.ndarray, shape ``(section_dim, dim)``
            d independent coordinates / d section state.

        Raises
        ------
        ValueError
            ``x``: of the wrong size or not finite.
        """
        return np.asarray(self._engine.project_jacobian(v.as_vector(x, "x", self.dim)))

    def energy(self, x: Any, mode: int = 0) -> float:
        """Total mechanical energy at a state.

        The potential energy is measured from the stance contact point.

        Parameters
        ----------
        x : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            A section state or an internal state.
        mode : int, optional
            The engine's phase (0: the first phase of a step; kneed walkers have
            more).

        Returns
        -------
        float
            Energy in the model's unit (``M g l`` nondimensional, J in SI).

        Raises
        ------
        ValueError
            ``x`` of neither size or not finite; ``mode`` that no model has.
        """
        return float(self._engine.energy(self.internal_state(x), v.mode(mode)))

    def kinetic_energy(self, x: Any, mode: int = 0) -> float:
        """Kinetic energy at a state.

        Parameters
        ----------
        x : array_like, shape ``(dim,)`` or ``(internal_dim,)``
            A section state or an internal state.
        mode : int, optional
            The engine's phase (see :meth:`energy`).

        Returns
        -------
        float
            Kinetic energy in the model's energy unit (``M g l``, or J).

        Raises
        ------
        ValueError
            ``x`` of neither size or not finite; an unknown ``mode``.
        """
        return float(self._engine.kinetic_energy(self.internal_state(x), v.mode(mode)))

    def rhs(self, x: Any, mode: int = 0) -> FloatArray:
        """The vector field at an internal state.

        Parameters
        ----------
        x : array_like, shape ``(internal_dim,)``
            Internal state (``internal_names``).
        mode : int, optional
            The engine's phase (see :meth:`energy`).

        Returns
        -------
        numpy.ndarray, shape ``(internal_dim,)``
            dx/dt: rates in rad per time unit, accelerations in rad per time unit
            squared.

        Raises
        ------
        ValueError
            ``x`` of the wrong size or not finite; an unknown ``mode``.
        """
        return np.asarray(self._engine.rhs(v.as_vector(x, "x", self.internal_dim), v.mode(mode)))

    def guess(self, gait: str = "long") -> FloatArray:
        """A section state to start a gait search from (each model defines it).

        Parameters
        ----------
        gait : str, optional
            Name of the gait family.

        Returns
        -------
        numpy.ndarray, shape ``(dim,)``
            A section state near a gait of that family.
        """
        raise NotImplementedError

    # ----- geometry for drawing and gait characteristics ---------------
    def total_mass(self) -> float:
        """Total mass of the walker.

        Returns
        -------
        float
            In the model's mass unit (1 for the nondimensional models).
        """
        return 1.0

    def gravity(self) -> float:
        """Acceleration of gravity of the model.

        Returns
        -------
        float
            1 for a nondimensional model; 9.81 (m/s^2) for the SI presets.
        """
        return 1.0

    def step_length(self, before_impact: FloatArray, start: FloatArray | None = None) -> float:
        """Advance of the contact point over one step.

        Parameters
        ----------
        before_impact : numpy.ndarray, shape ``(internal_dim,)``
            State just before the heelstrike that ends the step.
        start : numpy.ndarray, shape ``(dim,)``, optional
            Section state at the start of the step.

        Returns
        -------
        float
            Step length in the model's length unit (leg lengths, or m).
        """
        raise NotImplementedError

    def skeleton(self, x: FloatArray) -> list[FloatArray]:
        """Polylines drawing the walker.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(dim,)`` or ``(internal_dim,)``
            A section or internal state.

        Returns
        -------
        list of numpy.ndarray
            Arrays of points, each of shape ``(k, 2)``, in the slope frame (model
            length unit).
        """
        raise NotImplementedError

    @property
    def internal_names(self) -> tuple[str, ...]:
        """Names of the entries of the internal state (trajectory rows), in
        order: the section state's names where an entry is a section entry."""
        return self.state_names

    def angle_names(self) -> tuple[str, ...]:
        """Names of the angles of the internal state.

        Returns
        -------
        tuple of str
            Entries of ``internal_names``: by default its first half, the rates
            after them.
        """
        names = self.internal_names
        return names[: len(names) // 2]

    def contact_origin(self, start: FloatArray) -> float:
        """Where ``skeleton`` puts the stance contact at the start of a step.

        Parameters
        ----------
        start : numpy.ndarray, shape ``(dim,)``
            Section state at the start of the step.

        Returns
        -------
        float
            Position along the slope, model length unit (0 by default).
        """
        return 0.0


def _rebuild(
    cls: type[Model], params: dict[str, Any], extras: dict[str, Any] | None = None
) -> Model:
    return cls(**params, **(extras or {}))


class Simplest(Model):
    """The simplest walking model (Garcia, Chatterjee, Ruina & Coleman 1998).

    A point mass at the hip, infinitesimal point-mass feet, massless rigid
    legs of unit length (nondimensional: l = g = M = 1). State ``(theta,
    theta_rate, phi, phi_rate)``: stance-leg angle from the slope normal and the
    angle between the legs; independent section coordinates ``(theta,
    theta_rate)``. Equations: [simplest walker](models/simplest.md).

    Parameters
    ----------
    slope : float, optional
        Slope angle gamma, rad, in ``(-pi/2, pi/2)``.
    swings : int, optional
        Heelstrike only at the n-th accepted crossing of the heelstrike guard
        (multiple-swing gaits), 1 to 16; 1 is the plain model.
    impulse : float, optional
        Push-off impulse P along the trailing leg just before heelstrike,
        nondimensional (``M sqrt(g l)``): adds ``P sin(2 theta-)`` to the new
        stance rate (P > 0 speeds the walker up).
    hip_stiffness : float, optional
        Hip spring k, nondimensional (``M g l`` per rad): ``phi_ddot`` gets
        ``-k phi``.

    Raises
    ------
    ValueError
        Naming the argument: ``slope`` outside ``(-pi/2, pi/2)``, ``swings``
        not an integer in 1..16, ``impulse`` or ``hip_stiffness`` not finite.
    """

    state_names = ("theta", "theta_rate", "phi", "phi_rate")
    section_names = ("theta", "theta_rate")

    def angle_names(self) -> tuple[str, ...]:
        """The angles of the state.

        Returns
        -------
        tuple of str
            ``("theta", "phi")``.
        """
        return ("theta", "phi")

    PARAMETERS = (
        # the simplest walker falls beyond slope ~0.019 (chaos ends near 0.0192)
        slope_parameter(0.009, (0.0, 0.0195)),
        Parameter(
            "swings",
            "count",
            "heelstrike at the n-th crossing of the heelstrike surface",
            "count",
            1,
            title="{} swings",
            title_format="d",
        ),
        Parameter(
            "impulse",
            "momentum",
            "push-off impulse along the trailing leg",
            default=0.0,
            title="push-off {}",
        ),
        Parameter("hip_stiffness", "stiffness", "hip spring", default=0.0, title="hip spring {}"),
    )
    KIND_TITLE = "simplest walker"

    def __init__(
        self,
        slope: float = 0.009,
        swings: int = 1,
        impulse: float = 0.0,
        hip_stiffness: float = 0.0,
    ) -> None:
        self._params = checked(
            self.PARAMETERS,
            {"slope": slope, "swings": swings, "impulse": impulse, "hip_stiffness": hip_stiffness},
        )
        s, n, p, k = self._params.values()
        if n > 16:
            raise ValueError(f"swings: must be at most 16, got {n}")
        self._engine = _core.Engine.simplest(s, n, p, k)

    def guess(self, gait: str = "long") -> FloatArray:
        """A section state near a gait, from the small-slope formulas.

        Parameters
        ----------
        gait : {"long", "short"}, optional
            The long- or short-period gait. With ``swings > 1`` a grid search for
            a multiple-swing step.

        Returns
        -------
        numpy.ndarray, shape ``(4,)``
            Section state ``(theta, theta_rate, phi, phi_rate)``, rad and
            rad per ``sqrt(l/g)``.

        Raises
        ------
        ValueError
            ``slope``: the small-slope formulas need slope > 0; ``gait``: an
            unknown family.
        """
        if self._params["swings"] > 1:
            return multi_swing_guess(self, gait)
        s = self.slope
        if s <= 0:
            raise ValueError(f"slope: the small-slope formulas need slope > 0, got {s}")
        z = np.array([asymptotics.stance_angle(s, gait), asymptotics.stance_rate(s, gait)])
        return self.lift(z)

    def step_length(self, before_impact: FloatArray, start: FloatArray | None = None) -> float:
        """Step length: the distance between the feet at heelstrike.

        Parameters
        ----------
        before_impact : numpy.ndarray, shape ``(4,)``
            State just before the heelstrike.
        start : numpy.ndarray, optional
            Unused (point feet do not roll).

        Returns
        -------
        float
            ``2 |sin theta|``, in leg lengths.
        """
        return 2.0 * abs(math.sin(float(before_impact[0])))

    def skeleton(self, x: FloatArray) -> list[FloatArray]:
        """The two legs as polylines in the slope frame.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(4,)``
            A state.

        Returns
        -------
        list of numpy.ndarray
            Two arrays of shape ``(2, 2)``: stance leg (foot to hip), swing leg
            (hip to foot), in leg lengths.
        """
        th, ph = float(x[0]), float(x[2])
        hip = np.array([-math.sin(th), math.cos(th)])
        sw = th - ph
        foot = hip + np.array([math.sin(sw), -math.cos(sw)])
        return [np.array([[0.0, 0.0], hip]), np.array([hip, foot])]

    def skeleton_masses(self, x: FloatArray) -> FloatArray:
        """Where the walker's point masses are drawn.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(4,)``
            A state.

        Returns
        -------
        numpy.ndarray, shape ``(1, 2)``
            The hip, slope frame, leg lengths.
        """
        th = float(x[0])
        return np.array([[-math.sin(th), math.cos(th)]])


class RimlessWheel(Model):
    """The rimless wheel: spokes of unit length around a hub of mass 1.

    Half-angle ``half_angle`` between neighbours, radius of gyration
    ``gyration`` of the hub about its centre (in spoke lengths; 0, the
    default, is a point mass at the hub), l = g = 1. State ``(theta,
    theta_rate)`` of the stance spoke; section coordinate ``theta_rate``
    (theta = half_angle just after a spoke lands). Swing: ``(1 + r^2)
    theta_ddot = sin(theta - slope)``; a landing spoke multiplies the rate by
    ``eta = (cos 2a + r^2) / (1 + r^2)``. Equations:
    [rimless wheel](models/rimless-wheel.md).

    Parameters
    ----------
    slope : float, optional
        Slope angle, rad, in ``(-pi/2, pi/2)``.
    half_angle : float, optional
        Half the angle between neighbouring spokes, rad.
    gyration : float, optional
        The hub's radius of gyration over the spoke length (>= 0).

    Raises
    ------
    ValueError
        ``slope`` outside ``(-pi/2, pi/2)``; ``half_angle`` not finite;
        ``gyration`` negative or not finite.
    """

    state_names = ("theta", "theta_rate")
    section_names = ("theta_rate",)

    PARAMETERS = (
        slope_parameter(0.1, (0.0, math.pi / 2)),
        Parameter(
            "half_angle",
            "angle",
            "half the angle between spokes",
            default=math.pi / 8,
            title="half-angle {}",
            always_shown=True,
        ),
        Parameter(
            "gyration",
            "length",
            "the hub's radius of gyration (0: a point mass)",
            "non-negative",
            0.0,
            title="hub gyration {}",
        ),
    )
    KIND_TITLE = "rimless wheel"

    def __init__(
        self, slope: float = 0.1, half_angle: float = math.pi / 8, gyration: float = 0.0
    ) -> None:
        self._params = checked(
            self.PARAMETERS, {"slope": slope, "half_angle": half_angle, "gyration": gyration}
        )
        s, a, r = self._params.values()
        self._engine = _core.Engine.rimless(s, a, r)

    @property
    def half_angle(self) -> float:
        return float(self._params["half_angle"])

    @property
    def gyration(self) -> float:
        """The hub's radius of gyration over the spoke length."""
        return float(self._params["gyration"])

    def impact_ratio(self) -> float:
        """The rate ratio through a spoke's landing.

        Returns
        -------
        float
            ``theta_rate+ / theta_rate- = (cos 2a + r^2) / (1 + r^2)``
            (angular momentum about the new contact conserved).
        """
        return float(self._engine.rimless_closed_form()[2])

    def rolling_rate(self) -> float:
        """Closed-form fixed point of the return map.

        Returns
        -------
        float
            ``theta_rate* = -(cos 2a + r^2) sqrt(sin slope / ((1 + r^2) sin a
            (cos^2 a + r^2)))`` (r = 0: ``-cot(2a) sqrt(4 sin a sin
            slope)``), rad per ``sqrt(l/g)``; NaN for slope < 0.
        """
        return float(self._engine.rimless_closed_form()[0])

    def map_slope(self) -> float:
        """Closed-form slope of the return map at its fixed point.

        Returns
        -------
        float
            ``((cos 2a + r^2) / (1 + r^2))^2`` (r = 0: ``cos^2(2a)``),
            dimensionless.
        """
        return float(self._engine.rimless_closed_form()[1])

    def guess(self, gait: str = "rolling") -> FloatArray:
        """The steady rolling state.

        Parameters
        ----------
        gait : str, optional
            Ignored: the wheel has one gait ("rolling").

        Returns
        -------
        numpy.ndarray, shape ``(2,)``
            ``lift([rolling_rate()])``.

        Raises
        ------
        ValueError
            ``slope``: the wheel rolls steadily only for slope > 0.
        """
        if self.slope <= 0:
            raise ValueError(
                f"slope: the rimless wheel rolls steadily only for slope > 0, got {self.slope}"
            )
        return self.lift(np.array([self.rolling_rate()]))

    def step_length(self, before_impact: FloatArray, start: FloatArray | None = None) -> float:
        """Distance between neighbouring spoke tips.

        Parameters
        ----------
        before_impact : numpy.ndarray
            Unused.
        start : numpy.ndarray, optional
            Unused.

        Returns
        -------
        float
            ``2 sin(half_angle)``, in spoke lengths.
        """
        return 2.0 * math.sin(self.half_angle)

    def skeleton(self, x: FloatArray) -> list[FloatArray]:
        """The spokes as polylines in the slope frame.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(2,)``
            A state.

        Returns
        -------
        list of numpy.ndarray
            One ``(2, 2)`` array (hub to tip) per spoke, in spoke lengths.
        """
        th = float(x[0])
        hub = np.array([-math.sin(th), math.cos(th)])
        spokes = []
        k = int(round(math.pi / self.half_angle))
        for i in range(k):
            a = th + 2 * self.half_angle * i
            spokes.append(np.array([hub, hub + np.array([math.sin(a), -math.cos(a)])]))
        return spokes

    def skeleton_masses(self, x: FloatArray) -> FloatArray:
        """Where the hub mass is drawn.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(2,)``
            A state.

        Returns
        -------
        numpy.ndarray, shape ``(1, 2)``
            The hub, slope frame.
        """
        th = float(x[0])
        return np.array([[-math.sin(th), math.cos(th)]])


def orbit_sweep(
    models: list[Model],
    starts: Any,
    transient: int,
    keep: int,
    chunk_len: int,
    rtol: float,
    atol: float,
) -> tuple[FloatArray, np.ndarray, list[str]]:
    """Iterate the stride map of every model (one per row of ``starts``) in
    the Rust core: ``transient`` strides dropped, ``keep`` kept. Chunks of
    ``chunk_len`` consecutive models run in parallel; inside a chunk each model
    starts from the previous one's last state. Returns (points, shape
    (models, keep, dim), NaN after a fall; the stride index of each fall or -1;
    the reasons). The one place the analyses reach the engine's sweep."""
    engines = [m._engine for m in models]
    pts, fell, reasons = _core.bifurcation_sweep(
        engines,
        np.array(starts, dtype=np.float64, order="C", copy=True),
        int(transient),
        int(keep),
        int(chunk_len),
        float(rtol),
        float(atol),
    )
    return np.asarray(pts), np.asarray(fell), list(reasons)
