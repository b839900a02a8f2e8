"""Result types: a Step of the stride map, a batch of strides, a Trajectory."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from . import _core, _hooks
from ._validate import FloatArray

if TYPE_CHECKING:
    from .models import Model


def same(a: Any, b: Any) -> bool:
    """Exact equality of result fields: arrays element by element (shapes
    equal, NaN equal to NaN), numbers with NaN equal to NaN, sequences and
    dicts entry by entry, anything else by ``==``."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        x, y = np.asarray(a), np.asarray(b)
        if x.shape != y.shape:
            return False
        if x.dtype.kind in "biufc" and y.dtype.kind in "biufc":
            return bool(
                np.array_equal(x, y, equal_nan=x.dtype.kind in "fc" or y.dtype.kind in "fc")
            )
        return all(same(p, q) for p, q in zip(x.ravel().tolist(), y.ravel().tolist(), strict=True))
    if isinstance(a, (float, complex, np.floating, np.complexfloating)) and isinstance(
        b, (float, complex, np.floating, np.complexfloating)
    ):
        return bool(a == b or (np.isnan(a) and np.isnan(b)))
    if isinstance(a, (list, tuple)) and isinstance(b, (list, tuple)):
        return len(a) == len(b) and all(same(p, q) for p, q in zip(a, b, strict=True))
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(same(a[k], b[k]) for k in a)
    return bool(a == b)


class Result:
    """Saving, tabulating and comparing, shared by every result type (the
    work is in ``passivewalk.io``).

    ``==`` compares two results of the same type field by field with
    :func:`same` (arrays exactly, NaN equal to NaN); fields declared with
    ``compare=False`` (the model, tolerances) are ignored.
    """

    def __init_subclass__(cls, **kw: Any) -> None:
        super().__init_subclass__(**kw)
        # @dataclass writes its own __eq__ only when the class has none in its
        # own namespace, so this one is kept by every result type
        if "__eq__" not in cls.__dict__:
            setattr(cls, "__eq__", Result.__eq__)  # noqa: B010

    def __eq__(self, other: object) -> bool:
        if other.__class__ is not self.__class__:
            return NotImplemented
        if not dataclasses.is_dataclass(self):
            return self is other
        return all(
            same(getattr(self, f.name), getattr(other, f.name))
            for f in dataclasses.fields(self)
            if f.compare
        )

    def save(self, path: Any) -> Any:
        """Write this result to a file; read it back with ``passivewalk.load``.

        Parameters
        ----------
        path : str or path
            ``.json`` (standard JSON, NaN as null, complex numbers as labelled real
            and imaginary parts) or ``.npz`` (arrays as NumPy arrays, the
            description as JSON).

        Returns
        -------
        pathlib.Path
            The path written.

        Raises
        ------
        ValueError
            ``path``: not ending in ``.json`` or ``.npz``.
        """
        return _hooks.call("save", self, path)

    def to_dataframe(self) -> Any:
        """The result as a pandas DataFrame (needs pandas), one row per point.

        Returns
        -------
        pandas.DataFrame
            See ``passivewalk.io.to_dataframe``.
        """
        return _hooks.call("to_dataframe", self)

    def _repr_html_(self) -> str:
        result: str = _hooks.call("html_summary", self)
        return result


def _fmt(a: FloatArray) -> str:
    return np.array2string(np.asarray(a), precision=6, separator=", ", suppress_small=False)


@dataclass(frozen=True)
class Step(Result):
    """One application of the stride map (from ``Model.stride``).

    Units as the model's: rad and rad per time unit (``sqrt(l/g)``, or s).

    Attributes
    ----------
    state : numpy.ndarray, shape ``(dim,)``
        The section state just after the next heelstrike (or where the walker
        fell).
    before_impact : numpy.ndarray, shape ``(internal_dim,)``
        The state just before it.
    period : float
        The step time, time unit.
    status : str
        "ok" or "fell".
    reason : str
        How it fell.
    events : tuple of (float, str)
        The events of the step: time and kind ("heelstrike", "kneestrike",
        ...).
    jacobian : numpy.ndarray, shape ``(dim, dim)``, or None
        d state / d start state (with ``jacobian=True``).
    period_gradient : numpy.ndarray, shape ``(dim,)``, or None
        d period / d start state.
    rhs_evaluations : int
        Vector-field evaluations the integrator used.
    event_ids : tuple of int
        Each event's id: its kind's index in ``model.event_names``.
    """

    state: FloatArray
    before_impact: FloatArray
    period: float
    status: str
    reason: str = ""
    events: tuple[tuple[float, str], ...] = ()
    jacobian: FloatArray | None = None
    period_gradient: FloatArray | None = None
    rhs_evaluations: int = 0
    event_ids: tuple[int, ...] = ()

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def fell(self) -> bool:
        return self.status == "fell"

    def __repr__(self) -> str:
        extra = f", reason={self.reason!r}" if self.reason else ""
        return f"Step(status={self.status!r}{extra}, period={self.period:.10g}, state={_fmt(self.state)})"


@dataclass(frozen=True)
class Strides(Result):
    """A batch of strides, one per input row (from ``Model.strides``).

    Attributes
    ----------
    states : numpy.ndarray, shape ``(n, dim)``
        The section state after each stride.
    periods : numpy.ndarray, shape ``(n,)``
        The step times, time unit.
    codes : numpy.ndarray of int, shape ``(n,)``
        0 ok, 1 fell, 2 numerical failure.
    reasons : tuple of str
        Why each stride failed ("" if it did not).
    """

    states: FloatArray
    periods: FloatArray
    codes: np.ndarray
    reasons: tuple[str, ...]

    @property
    def status(self) -> list[str]:
        names = {0: "ok", 1: "fell", 2: "failed"}
        return [names[int(c)] for c in self.codes]

    @property
    def ok(self) -> np.ndarray:
        return np.asarray(self.codes == _core.STRIDE_OK)

    def __len__(self) -> int:
        return int(self.periods.shape[0])

    def __repr__(self) -> str:
        return f"Strides(n={len(self)}, ok={int(self.ok.sum())}, fell={int((self.codes == _core.STRIDE_FELL).sum())})"


@dataclass(frozen=True)
class HeelstrikeReport(Result):
    """What one heelstrike did (``Walker2D.heelstrike_report``, ``Walker3D.heelstrike_report``).

    Units as the model's: momentum ``M sqrt(g l)`` (or N s), angular impulse
    ``M l sqrt(g l)`` (or N m s), energy ``M g l`` (or J).

    Attributes
    ----------
    impulse : tuple of float
        The impulse on the new stance foot: (along the slope, normal to it) for
        planar walkers, (x, y, z) in the ground frame for the 3-D walker.
    takeoff_speed : float
        The old stance foot's speed away from the ground just after (positive:
        it lifts off), length unit per time unit.
    kinetic_before, kinetic_after : float
        The kinetic energies.
    stance_knee_impulse, swing_knee_impulse : float or None
        The impulsive torques the knee stops exert on the new stance and new
        swing knee (kneed walkers; positive holds the knee at its stop,
        negative would unlock it); None for straight legs.
    """

    impulse: tuple[float, ...]
    takeoff_speed: float
    kinetic_before: float
    kinetic_after: float
    stance_knee_impulse: float | None = None
    swing_knee_impulse: float | None = None

    @property
    def collision_loss(self) -> float:
        """Kinetic energy lost in the collision."""
        return self.kinetic_before - self.kinetic_after

    @classmethod
    def from_engine(cls, r: Any, knees: tuple[float, float] | None = None) -> HeelstrikeReport:
        """The report from the engine's impact report.

        Parameters
        ----------
        r : object
            The engine's impact report (``impulse``, ``takeoff_speed``, the
            kinetic energies).
        knees : tuple of float, optional
            A kneed walker's (stance, swing) knee impulses.

        Returns
        -------
        HeelstrikeReport
            The report.
        """
        return cls(
            impulse=tuple(r.impulse),
            takeoff_speed=r.takeoff_speed,
            kinetic_before=r.kinetic_before,
            kinetic_after=r.kinetic_after,
            stance_knee_impulse=None if knees is None else knees[0],
            swing_knee_impulse=None if knees is None else knees[1],
        )


@dataclass(frozen=True)
class Trajectory(Result):
    """Consecutive strides with the motion recorded, for plotting.

    From ``Model.simulate``; ``m`` is the number of samples and ``k`` of
    completed steps. At each event several rows share its time: the first just
    before it, the others just after.

    Attributes
    ----------
    times : numpy.ndarray, shape ``(m,)``
        Time unit.
    states : numpy.ndarray, shape ``(m, internal_dim)``
        The internal state (entries ``model.internal_names``): angles in rad,
        rates in rad per time unit (positions of the 3-D walker's disk in the
        length unit).
    modes : numpy.ndarray of int, shape ``(m,)``
        The engine's phase at each sample.
    event_times : numpy.ndarray, shape ``(e,)``
        Time unit.
    event_kinds : tuple of str, shape ``(e,)``
        "heelstrike", "kneestrike", ...
    event_ids : numpy.ndarray of int, shape ``(e,)``
        Each event's id: its kind's index in ``model.event_names`` (what
        :meth:`event_indices` compares; empty in a file of an earlier
        release).
    section_states : numpy.ndarray, shape ``(k + 1, dim)``
        The states just after each heelstrike, starting with the initial state.
    periods : numpy.ndarray, shape ``(k,)``
        Step times, time unit.
    status : str
        "ok" or "fell".
    reason : str
        How it fell.
    model : Model or None
        The walker.
    """

    times: FloatArray
    states: FloatArray
    modes: np.ndarray
    event_times: FloatArray
    event_kinds: tuple[str, ...]
    section_states: FloatArray
    periods: FloatArray
    status: str
    reason: str = ""
    event_ids: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    model: Model | None = field(default=None, repr=False, compare=False)

    @property
    def steps(self) -> int:
        return int(self.periods.shape[0])

    def event_indices(self, kind: str) -> np.ndarray:
        """Which events are of one kind.

        Parameters
        ----------
        kind : str
            One of ``model.event_names`` (``"heelstrike"``, ...).

        Returns
        -------
        numpy.ndarray of int
            Indices into ``event_times``: the events whose id is the kind's
            (by name only for a file without ids); empty for a kind the
            model does not have.
        """
        names = getattr(self.model, "event_names", None)
        if names is not None and len(self.event_ids) == len(self.event_times):
            if kind not in names:
                return np.zeros(0, dtype=np.int64)
            return np.flatnonzero(np.asarray(self.event_ids) == names.index(kind))
        return np.flatnonzero(np.asarray(self.event_kinds, dtype=object) == kind)

    def __repr__(self) -> str:
        extra = f", reason={self.reason!r}" if self.reason else ""
        return (
            f"Trajectory(steps={self.steps}, samples={self.times.shape[0]}, "
            f"duration={float(self.times[-1]) if self.times.size else 0.0:.6g}, status={self.status!r}{extra})"
        )


def step_from_result(r: Any) -> Step:
    """A Step from the engine's typed stride result.

    The fields are the engine's, already typed, so the frozen dataclass's
    field-by-field ``__init__`` (about 1.5 us, most of a fast stride's Python
    cost) is bypassed: the instance dictionary is filled in one update.
    """
    step = object.__new__(Step)
    step.__dict__.update(
        state=r.state,
        before_impact=r.before_impact,
        period=r.period,
        status=r.status,
        reason=r.reason,
        events=r.events,
        event_ids=tuple(r.event_ids),
        jacobian=r.jacobian,
        period_gradient=r.period_gradient,
        rhs_evaluations=r.rhs_evaluations,
    )
    return step


#: How near 1 an eigenvalue of a family of gaits is (a symmetry, such as a
#: wheel's heading across the slope: 1 to about 1e-14 from the variational
#: equations).
FAMILY_TOL = 1e-9


def family_size(ev: Any) -> int:
    """How many directions of a family of gaits a gait's eigenvalues show.

    Parameters
    ----------
    ev : array_like of complex
        The eigenvalues of a stride Jacobian on the section.

    Returns
    -------
    int
        The number within ``FAMILY_TOL`` of 1 (0: an isolated gait).
    """
    return int(np.sum(np.abs(np.asarray(ev, dtype=complex) - 1.0) < FAMILY_TOL))


def off_family_moduli(ev: Any) -> FloatArray:
    """The eigenvalue moduli that decide stability, largest first.

    Parameters
    ----------
    ev : array_like of complex
        The eigenvalues of a stride Jacobian on the section.

    Returns
    -------
    numpy.ndarray
        Every modulus but those of a gait family's eigenvalues 1
        (``family_size``: a wheel's heading, which no perturbation or
        parameter moves off 1), sorted largest first.
    """
    ev = np.asarray(ev, dtype=complex)
    rest = ev[np.argsort(np.abs(ev - 1.0))[family_size(ev) :]]
    return np.sort(np.abs(rest))[::-1]


def asymptotically_stable(ev: Any) -> bool:
    """Whether a gait attracts (within its family, when it is one of a family).

    Parameters
    ----------
    ev : array_like of complex
        The eigenvalues of a stride Jacobian on the section.

    Returns
    -------
    bool
        Every modulus below 1 but the eigenvalues 1 of a family's directions
        (``family_size``), along which a nearby start stays on a neighbour.
    """
    rest = off_family_moduli(ev)
    return bool(rest.size == 0 or rest[0] < 1.0)


def sort_eigenvalues(ev: Any) -> np.ndarray:
    """Eigenvalues in the one order every result uses: by modulus, largest
    first; ties by real part, then imaginary part, largest first (so a
    complex pair reads +i before -i)."""
    ev = np.asarray(ev, dtype=complex)
    return ev[np.lexsort((-ev.imag, -ev.real, -np.abs(ev)))]
