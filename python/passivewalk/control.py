"""Step-to-step stabilisation of an unstable gait cycle: linear feedback on
one control input per step (a push-off impulse at heelstrike or a hip-spring
stiffness) placing the eigenvalues of the section map inside the unit circle."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray
from .fixedpoint import GaitNotFound, SectionMap
from .gait import Gait, check_gait
from .models import Model
from .params import model_at
from .results import Result, sort_eigenvalues

CONTROLS = ("impulse", "hip_stiffness")


@dataclass(frozen=True)
class ControlledWalk(Result):
    """A controlled walk (from :meth:`Controller.simulate`).

    ``k`` is the number of steps taken.

    Attributes
    ----------
    points : numpy.ndarray, shape ``(k + 1, section_dim)``
        Independent section coordinates just after each heelstrike, the start
        first.
    states : numpy.ndarray, shape ``(k + 1, dim)``
        The same as full section states.
    inputs : numpy.ndarray, shape ``(k,)``
        The input used on each step, in the control parameter's unit.
    status : str
        "ok", or "fell".
    reason : str
        Why it fell.
    """

    points: FloatArray
    states: FloatArray
    inputs: FloatArray
    status: str
    reason: str = ""

    @property
    def steps(self) -> int:
        return int(self.inputs.shape[0])

    def __repr__(self) -> str:
        extra = f", reason={self.reason!r}" if self.reason else ""
        return f"ControlledWalk(steps={self.steps}, status={self.status!r}{extra})"


@dataclass(frozen=True)
class Controller(Result):
    """Step-to-step feedback on one model parameter (from :func:`stabilize`).

    ``u_k = nominal - gain @ (z_k - z*)``, where z are the section's
    independent coordinates just after heelstrike and u the model parameter
    ``control`` used during step k.

    Attributes
    ----------
    control : str
        The parameter used as the input.
    nominal : float
        Its value at the gait, the parameter's unit.
    gain : numpy.ndarray, shape ``(section_dim,)``
        Feedback gain, input unit per section coordinate unit.
    A : numpy.ndarray, shape ``(section_dim, section_dim)``
        d(next z)/dz at the cycle.
    B : numpy.ndarray, shape ``(section_dim,)``
        d(next z)/du at the cycle.
    target : numpy.ndarray, shape ``(section_dim,)``
        z*, the gait's independent coordinates.
    open_loop_eigenvalues, closed_loop_eigenvalues : numpy.ndarray of complex
        Eigenvalues of A and of A - B gain.
    gait : Gait
        The stabilised gait.
    model : Model
        The walker.
    rtol, atol : float
        Integrator tolerances of the controlled strides.
    """

    control: str
    nominal: float
    gain: FloatArray
    A: FloatArray
    B: FloatArray
    target: FloatArray
    open_loop_eigenvalues: np.ndarray
    closed_loop_eigenvalues: np.ndarray
    gait: Gait = field(repr=False, compare=False)
    model: Model = field(repr=False, compare=False)
    rtol: float = 1e-12
    atol: float = 1e-12

    def __repr__(self) -> str:
        ev = ", ".join(f"{abs(e):.4g}" for e in self.closed_loop_eigenvalues)
        return (
            f"Controller(control={self.control!r}, nominal={self.nominal:.6g}, "
            f"closed-loop |eigenvalues|=[{ev}])"
        )

    def input(self, z: Any) -> float:
        """The input for one step.

        Parameters
        ----------
        z : array_like, shape ``(section_dim,)``
            Independent section coordinates just after heelstrike.

        Returns
        -------
        float
            ``nominal - gain @ (z - target)``, the control parameter's unit.
        """
        z = v.as_vector(z, "z", self.target.shape[0])
        return float(self.nominal - self.gain @ (z - self.target))

    def step(self, x: FloatArray) -> tuple[FloatArray | None, float]:
        """One controlled stride from a full section state.

        Parameters
        ----------
        x : numpy.ndarray, shape ``(dim,)``
            Section state just after heelstrike.

        Returns
        -------
        next_state : numpy.ndarray, shape ``(dim,)``, or None
            The state after the stride; None when the walker fell.
        input : float
            The input used.
        """
        u = self.input(self.model.project(x))
        m = model_at(self.model, self.control, u)
        s = m.stride(x, self.rtol, self.atol)
        return (s.state if s.ok else None), u

    def simulate(self, x0: Any, steps: int = 100) -> ControlledWalk:
        """``steps`` controlled strides from a full section state.

        Parameters
        ----------
        x0 : array_like, shape ``(dim,)``
            Initial section state.
        steps : int, optional
            Most strides (the walk ends early if the walker falls).

        Returns
        -------
        ControlledWalk
            The section points, states and inputs.

        Raises
        ------
        ValueError
            ``x0`` of the wrong size or not finite; ``steps`` not a positive
            integer.
        """
        x = v.as_vector(x0, "x0", self.model.dim)
        steps = v.positive_int(steps, "steps")
        states = [x]
        inputs = []
        status, reason = "ok", ""
        for _ in range(steps):
            nxt, u = self.step(x)
            inputs.append(u)
            if nxt is None:
                status, reason = "fell", "the walker fell"
                break
            x = nxt
            states.append(x)
        st = np.array(states)
        return ControlledWalk(
            points=np.array([self.model.project(s) for s in st]),
            states=st,
            inputs=np.array(inputs),
            status=status,
            reason=reason,
        )


def _ackermann(a: FloatArray, b: FloatArray, poles: np.ndarray) -> FloatArray:
    k = a.shape[0]
    c = np.column_stack([np.linalg.matrix_power(a, i) @ b for i in range(k)])
    if np.linalg.cond(c) > 1e12:
        raise ValueError(
            "control: this input cannot move every eigenvalue (the linearised map is not controllable)"
        )
    phi = np.eye(k, dtype=complex)
    for p in poles:
        phi = phi @ (a - p * np.eye(k))
    e = np.zeros(k)
    e[-1] = 1.0
    gain = e @ np.linalg.solve(c, np.real_if_close(phi, tol=1e6).real)
    return np.asarray(gain, dtype=np.float64)


def stabilize(
    model: Model,
    gait: Gait,
    control: str | None = None,
    poles: Any = None,
    *,
    fd_step: float = 1e-6,
    rtol: float = 1e-12,
    atol: float = 1e-12,
) -> Controller:
    """Linear step-to-step feedback that places the eigenvalues of a gait.

    Places the eigenvalues of the section map of ``gait`` at ``poles`` by
    Ackermann's formula, acting on the model parameter ``control``. A is the
    exact section Jacobian; B = d(next z)/du by central differences with step
    ``fd_step``. See [analyses](analyses.md).

    Parameters
    ----------
    model : Model
        The walker.
    gait : Gait
        A period-one gait of ``model``.
    control : str, optional
        The parameter used as the input: for the simplest walker "impulse" (a
        push-off impulse in the heelstrike reset) or "hip_stiffness" (a hip
        spring during the swing). Default: "impulse" where the model has it,
        else "hip_stiffness".
    poles : array_like, shape ``(section_dim,)``, optional
        Closed-loop eigenvalues, inside the unit circle, complex ones in
        conjugate pairs (default: all at 0, deadbeat).
    fd_step : float, optional
        Step of the central differences in the input, its unit.
    rtol, atol : float, optional
        Integrator tolerances.

    Returns
    -------
    Controller
        The gain, the linearisation and the open- and closed-loop eigenvalues.

    Raises
    ------
    ValueError
        ``control``: not a continuous parameter of the model, or at the bound
        of its range; ``gait``: not a period-one gait of the model; ``poles``:
        wrong number, not finite, outside the unit circle, or unpaired complex
        ones; ``fd_step``: the walker falls when the input changes by it.
    """
    if control is None:
        control = next((c for c in CONTROLS if c in model.params), "impulse")
    if not isinstance(control, str) or control not in model.params:
        raise ValueError(
            f"control: {control!r} is not a parameter of {type(model).__name__}; "
            f"use one of {[c for c in CONTROLS if c in model.params]}"
        )
    if isinstance(model.params[control], int):
        raise ValueError(f"control: {control!r} is an integer setting, not a continuous input")
    check_gait(model, gait)
    if gait.strides != 1:
        raise ValueError(f"gait: must be a period-one gait, got {gait.strides} strides")
    k = model.section_dim
    if poles is None:
        pl = np.zeros(k, dtype=complex)
    else:
        pl = np.atleast_1d(np.asarray(poles, dtype=complex))
        if pl.shape != (k,) or not np.all(np.isfinite(pl)):
            raise ValueError(f"poles: must be {k} finite numbers, got {poles!r}")
        if np.any(np.abs(pl) >= 1):
            raise ValueError(f"poles: must lie inside the unit circle, got {poles!r}")
        if not np.allclose(np.sort_complex(pl), np.sort_complex(pl.conj())):
            raise ValueError("poles: complex poles must come in conjugate pairs")
    h = v.tolerance(fd_step, "fd_step")
    u0 = float(model.params[control])
    z0 = model.project(gait.state)
    r = SectionMap(model, 1, rtol, atol)(z0, True)  # check_gait passed: no fall
    a = r[1]
    assert a is not None
    try:
        below, above = model_at(model, control, u0 - h), model_at(model, control, u0 + h)
    except ValueError as exc:
        raise ValueError(
            f"control: {control} = {u0:g} is at the bound of its range ({exc}), where a "
            f"linear feedback cannot act both ways; start from a walker with {control} "
            f"inside its range (e.g. model.replace({control}=0.1))"
        ) from None
    try:
        rp = SectionMap(above, 1, rtol, atol)(z0)
        rm = SectionMap(below, 1, rtol, atol)(z0)
    except GaitNotFound:
        raise ValueError(f"fd_step: the walker falls when {control} changes by {h}") from None
    b = (rp[0] - rm[0]) / (2 * h)
    gain = _ackermann(a, b, pl)
    closed = sort_eigenvalues(np.linalg.eigvals(a - np.outer(b, gain)))
    return Controller(
        control=control,
        nominal=u0,
        gain=gain,
        A=a,
        B=b,
        target=z0,
        open_loop_eigenvalues=sort_eigenvalues(np.linalg.eigvals(a)),
        closed_loop_eigenvalues=closed,
        gait=gait,
        model=model,
        rtol=rtol,
        atol=atol,
    )
