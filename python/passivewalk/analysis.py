"""Brute-force sweeps of the stride map: bifurcation diagrams and basins of
attraction, run in parallel in the Rust core and, optionally, in chunks on
any ``concurrent.futures.Executor`` or a ``dask.distributed.Client``."""

from __future__ import annotations

import math
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import _core
from . import _validate as v
from ._validate import FloatArray, finite_range
from .executors import run_chunks
from .gait import Gait, GaitNotFound, check_gait, find_gait
from .models import Model, orbit_sweep
from .names import current_name
from .params import check_param, model_at, warn_outside_gaits
from .progress import Progress
from .progress import resolve as resolve_progress
from .results import Result

#: Values per chunk of a bifurcation diagram when not given: a fixed split
#: (not machine dependent), so every executor computes the same numbers.
DEFAULT_CHUNKS = 64

#: Relative offset of a chunk's start from the period-one gait found there.
START_OFFSET = 1e-3


@dataclass(frozen=True)
class Diagram(Result):
    """A brute-force bifurcation diagram (from :func:`bifurcation_diagram`).

    ``n`` is the number of parameter values, ``keep`` the strides kept at each.

    Attributes
    ----------
    param : str
        The swept parameter.
    values : numpy.ndarray, shape ``(n,)``
        The parameter values, in the parameter's unit.
    points : numpy.ndarray, shape ``(n, keep, dim)``
        The section states kept after the transient at each value (rad and rad
        per time unit); NaN after a fall.
    fell_at : numpy.ndarray of int, shape ``(n,)``
        The stride at which the walker fell at each value (-1: it did not).
    reasons : tuple of str
        Why it fell, per value ("" if it did not).
    transient : int
        Strides dropped before keeping.
    chunk_len : int
        Consecutive values run as one chunk (each starting from the last state
        of the previous one).
    model : Model
        The walker.
    tolerances : dict
        The integrator's ``rtol`` and ``atol``.
    """

    param: str
    values: FloatArray
    points: FloatArray
    fell_at: np.ndarray
    reasons: tuple[str, ...]
    transient: int
    chunk_len: int
    model: Model = field(repr=False, compare=False)
    tolerances: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    @property
    def fell(self) -> np.ndarray:
        return np.asarray(self.fell_at >= 0)

    def distinct(self, i: int, coordinate: int = 0, tol: float = 1e-6) -> int:
        """How many distinct values one coordinate takes among the kept points.

        Parameters
        ----------
        i : int
            Index of the parameter value.
        coordinate : int, optional
            Index of the section-state entry.
        tol : float, optional
            Values closer than this count as one, the entry's unit.

        Returns
        -------
        int
            1: a period-one gait, 2: period two, many: chaos; 0 if the walker fell
            there.
        """
        x = self.points[i, :, coordinate]
        x = np.sort(x[np.isfinite(x)])
        if x.size == 0:
            return 0
        return int(1 + np.count_nonzero(np.diff(x) > tol))

    def __repr__(self) -> str:
        return (
            f"Diagram({self.param} in [{self.values[0]:.6g}, {self.values[-1]:.6g}], "
            f"values={self.values.shape[0]}, keep={self.points.shape[1]}, fell={int(self.fell.sum())})"
        )


def _values(values: Any, name: str = "values") -> FloatArray:
    try:
        arr = np.ascontiguousarray(values, dtype=np.float64)
    except (TypeError, ValueError) as exc:
        raise ValueError(f"{name}: must be an array of numbers ({exc})") from None
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name}: must be a non-empty 1-D array, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name}: must be finite")
    return arr


def _non_negative_int(value: Any, name: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 0:
        raise ValueError(f"{name}: must be a non-negative integer, got {value!r}")
    return int(value)


def _starts(model: Model, param: str, values: FloatArray, chunk_len: int, x0: Any) -> FloatArray:
    """One start state per value: ``x0`` (one state or one per value), or the
    period-one gait at each chunk's first value (the model's default guess,
    then the previous chunk's gait), displaced by START_OFFSET (relative)."""
    n = model.dim
    if x0 is not None:
        a = np.asarray(x0, dtype=np.float64)
        if a.ndim == 1:
            return np.ascontiguousarray(np.tile(v.as_vector(a, "x0", n), (values.size, 1)))
        return v.as_matrix(a, "x0", n) if a.shape[0] == values.size else _bad_x0(a, values.size)
    out = np.empty((values.size, n))
    prev: FloatArray | None = None
    for s in range(0, values.size, chunk_len):
        m = model_at(model, param, float(values[s]))
        state: FloatArray | None = None
        for guess in ([prev] if prev is not None else []) + [None]:
            try:
                g = find_gait(m, guess)
                state = g.state
                break
            except (GaitNotFound, ValueError, NotImplementedError):
                continue
        if state is None:
            if prev is None:
                raise ValueError(
                    f"x0: no gait found at {param} = {values[s]:.8g} to start from; give a starting state"
                )
            state = prev
        prev = state
        # start a little off the cycle: an unstable one (past a period doubling)
        # would otherwise hold the orbit for longer than the transient
        z = m.project(state)
        out[s : s + chunk_len] = m.lift(z + START_OFFSET * np.maximum(np.abs(z), 1e-3))
    return out


def _bad_x0(a: np.ndarray, rows: int) -> FloatArray:
    raise ValueError(f"x0: must be one state or one state per value ({rows} rows), got {a.shape}")


def _diagram_chunk(
    model: Model,
    param: str,
    values: FloatArray,
    starts: FloatArray,
    transient: int,
    keep: int,
    chunk_len: int,
    rtol: float,
    atol: float,
) -> tuple[FloatArray, np.ndarray, list[str]]:
    models = [model_at(model, param, float(p)) for p in values]
    return orbit_sweep(models, starts, transient, keep, chunk_len, rtol, atol)


def bifurcation_diagram(
    model: Model,
    param: str,
    values: Any,
    transient: int = 500,
    keep: int = 200,
    x0: Any = None,
    executor: Any = None,
    *,
    chunk_len: int | None = None,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    progress: Progress | bool | None = None,
) -> Diagram:
    """Iterate the stride map at every parameter value (a bifurcation diagram).

    ``transient`` strides dropped, ``keep`` kept. Values run in chunks of
    ``chunk_len`` consecutive values; inside a chunk each value starts from the
    last state of the previous one, so the diagram follows an attractor. Chunks
    run in parallel in the Rust core with the GIL released, or on
    ``executor``, with identical results. A fall is marked (``fell_at``), not
    raised. See [analyses](analyses.md).

    Parameters
    ----------
    model : Model
        The walker.
    param : str
        The parameter to sweep (a name in ``model.params`` or ``"thigh.mass"``
        and the like).
    values : array_like, shape ``(n,)``
        The parameter values, in the parameter's unit.
    transient : int, optional
        Strides dropped at each value (non-negative).
    keep : int, optional
        Strides kept at each value (positive).
    x0 : array_like, shape ``(dim,)`` or ``(n, dim)``, optional
        Start of the first value of each chunk (and of any value after a fall):
        one state, or one per value. Default: near the period-one gait found at
        the chunk's first value, 0.1% off it so that an unstable cycle is left.
    executor : concurrent.futures.Executor or dask Client, optional
        Run the chunks on its workers.
    chunk_len : int, optional
        Values per chunk (default: the range cut into 64 chunks).
    rtol, atol : float, optional
        Integrator tolerances.
    progress : bool or callable, optional
        True for a progress bar (tqdm on a terminal, plain lines otherwise) or
        a callable ``progress(done, total)``; see ``passivewalk.progress``.
        Counted in parameter values.

    Returns
    -------
    Diagram
        The kept points, shape ``(n, keep, dim)``, and the falls.

    Raises
    ------
    ValueError
        Naming the argument: an unknown ``param``, ``values`` not a finite 1-D
        array or holding an invalid value of the parameter, ``transient``,
        ``keep`` (or a result too large for memory), ``chunk_len``, ``x0``,
        ``rtol``, ``atol``.
    """
    progress = resolve_progress(progress, "bifurcation diagram")
    param = check_param(model, param)
    vals = _values(values)
    transient = _non_negative_int(transient, "transient")
    keep = v.positive_int(keep, "keep")
    rtol = v.tolerance(rtol, "rtol")
    atol = v.tolerance(atol, "atol")
    if chunk_len is None:
        chunk_len = max(1, math.ceil(vals.size / DEFAULT_CHUNKS))
    chunk_len = v.positive_int(chunk_len, "chunk_len")
    v.check_size("keep", vals.size, keep, model.dim)
    for p in vals:
        try:
            model_at(model, param, float(p))
        except ValueError as exc:
            raise ValueError(f"values: {param} = {p!r} is not a valid value ({exc})") from None
    warn_outside_gaits(model, param, [float(vals.min()), float(vals.max())], "values")
    starts = _starts(model, param, vals, chunk_len, x0)
    bounds = [(s, min(s + chunk_len, vals.size)) for s in range(0, vals.size, chunk_len)]
    if executor is None and progress is None:
        parts = [_diagram_chunk(model, param, vals, starts, transient, keep, chunk_len, rtol, atol)]
    elif executor is None:
        assert progress is not None
        # groups of chunks, so progress can be reported; the split is the same
        group = max(1, len(bounds) // 20)
        parts = []
        for gi in range(0, len(bounds), group):
            a, b = bounds[gi][0], bounds[min(gi + group, len(bounds)) - 1][1]
            parts.append(
                _diagram_chunk(
                    model, param, vals[a:b], starts[a:b], transient, keep, chunk_len, rtol, atol
                )
            )
            progress(b, vals.size)
    else:
        args = [
            (model, param, vals[a:b], starts[a:b], transient, keep, b - a, rtol, atol)
            for a, b in bounds
        ]
        parts = run_chunks(
            executor,
            _diagram_chunk,
            args,
            lambda i: f"{param} values {vals[bounds[i][0]]:.10g} .. {vals[bounds[i][1] - 1]:.10g}",
            None if progress is None else (lambda i: progress(bounds[i][1], vals.size)),
        )
    points = np.concatenate([p[0] for p in parts], axis=0)
    fell = np.concatenate([p[1] for p in parts])
    reasons = tuple(r for p in parts for r in p[2])
    return Diagram(
        param=param,
        values=vals,
        points=points,
        fell_at=fell,
        reasons=reasons,
        transient=transient,
        chunk_len=chunk_len,
        model=model,
        tolerances={"rtol": rtol, "atol": atol},
    )


# ----- basins of attraction ------------------------------------------------

UNDECIDED, CONVERGED, FELL = 0, 1, 2


@dataclass(frozen=True)
class Basin(Result):
    """The basin of attraction of a gait on a grid of section states.

    From :func:`basin`; ``nx``, ``ny`` are the grid's sizes.

    Attributes
    ----------
    axes : tuple of str, shape ``(2,)``
        The two section coordinates of the grid (``model.section_names``).
    x : numpy.ndarray, shape ``(nx,)``
        Values of the first coordinate, its unit (rad or rad per time unit).
    y : numpy.ndarray, shape ``(ny,)``
        Values of the second coordinate.
    codes : numpy.ndarray of int, shape ``(ny, nx)``
        ``codes[iy, ix]`` classifies the start ``(x[ix], y[iy])`` (the other
        coordinates at the gait's values): 1 converged to the gait cycle, 2
        fell, 0 undecided after ``max_strides``.
    strides : numpy.ndarray of int, shape ``(ny, nx)``
        The stride at which that was decided.
    max_strides : int
        Most strides iterated.
    gait : Gait
        The gait whose basin it is.
    model : Model
        The walker.
    tolerances : dict
        ``tol``, ``rtol`` and ``atol``.
    """

    axes: tuple[str, str]
    x: FloatArray
    y: FloatArray
    codes: np.ndarray
    strides: np.ndarray
    max_strides: int
    gait: Gait = field(repr=False, compare=False)
    model: Model = field(repr=False, compare=False)
    tolerances: dict[str, float] = field(default_factory=dict, repr=False, compare=False)

    def fraction(self, what: str = "converged") -> float:
        """The fraction of grid cells of one class.

        Parameters
        ----------
        what : {"converged", "fell", "undecided"}, optional
            The class.

        Returns
        -------
        float
            Between 0 and 1.

        Raises
        ------
        ValueError
            ``what``: an unknown class.
        """
        code = {"converged": CONVERGED, "fell": FELL, "undecided": UNDECIDED}.get(what)
        if code is None:
            raise ValueError(f"what: one of converged, fell, undecided; got {what!r}")
        return float(np.mean(self.codes == code))

    def __repr__(self) -> str:
        unstable = (
            ""
            if self.gait.stable
            else f", gait unstable (max|lambda| {self.gait.max_abs_eigenvalue:.4g})"
        )
        return (
            f"Basin({self.axes[0]} x {self.axes[1]}, grid={self.codes.shape[1]}x{self.codes.shape[0]}, "
            f"converged={self.fraction('converged'):.3f}, fell={self.fraction('fell'):.3f}, "
            f"undecided={self.fraction('undecided'):.3f}{unstable})"
        )


#: Most strides a basin cell may take (its stride counts are int32).
MAX_BASIN_STRIDES = 10**6


def _basin_chunk(
    model: Model,
    states: FloatArray,
    cycle: FloatArray,
    max_strides: int,
    tol: float,
    rtol: float,
    atol: float,
    family: bool = False,
) -> tuple[np.ndarray, np.ndarray]:
    """Iterate every row of ``states`` stride by stride (one parallel batch per
    stride over the rows still undecided); on a gait ``family`` a row has
    converged when its stride returns it (a gait of the family)."""
    rows = states.shape[0]
    codes = np.zeros(rows, dtype=np.int8)
    when = np.full(rows, max_strides, dtype=np.int32)
    active = np.arange(rows)
    # a fresh, aligned copy (arrays unpickled on a worker may be unaligned views)
    x = np.array(states, dtype=np.float64, order="C", copy=True)

    def near(xx: FloatArray) -> np.ndarray:
        d = np.min(np.max(np.abs(xx[:, None, :] - cycle[None, :, :]), axis=2), axis=1)
        return np.asarray(d < tol)

    for k in range(1, max_strides + 1):
        if active.size == 0:
            break
        r = model.strides(x, rtol, atol)
        ok = r.codes == _core.STRIDE_OK
        fell = ~ok
        codes[active[fell]] = FELL
        when[active[fell]] = k
        before = x[ok]
        x = r.states[ok]
        active = active[ok]
        if family:
            done = np.max(np.abs(x - before), axis=1) < tol
        else:
            done = near(x)
        codes[active[done]] = CONVERGED
        when[active[done]] = k
        x = np.ascontiguousarray(x[~done])
        active = active[~done]
    return codes, when


def _axis(model: Model, a: Any) -> int:
    a = current_name(model, a, "axes", stacklevel=4)
    if isinstance(a, str):
        if a not in model.section_names:
            raise ValueError(
                f"axes: {a!r} is not a section coordinate; known {model.section_names}"
            )
        return model.section_names.index(a)
    if (
        isinstance(a, bool)
        or not isinstance(a, (int, np.integer))
        or not 0 <= a < model.section_dim
    ):
        raise ValueError(f"axes: must name or index section coordinates, got {a!r}")
    return int(a)


def basin(
    model: Model,
    gait: Gait,
    axes: Sequence[Any] = (0, 1),
    ranges: Any = None,
    resolution: Any = 100,
    max_strides: int = 30,
    executor: Any = None,
    *,
    tol: float = 1e-6,
    rtol: float = 1e-10,
    atol: float = 1e-10,
    chunks: int = 16,
    progress: Progress | bool | None = None,
) -> Basin:
    """Classify a grid of section states by where the stride map takes them.

    Each start is iterated up to ``max_strides`` times: converged (within
    ``tol`` of a state of the gait cycle; for a gait of a family, such as a
    rimless wheel's steady rolling at any heading, when a stride returns it
    within ``tol``: on a gait of the family), fell, or undecided. All cells advance
    together one stride at a time, in parallel in the Rust core; with
    ``executor`` the grid rows run in ``chunks`` pieces on its workers, with
    identical results. An unstable gait warns (``UserWarning``): its basin has
    no area.

    Parameters
    ----------
    model : Model
        The walker.
    gait : Gait
        A gait of ``model`` (from :func:`find_gait`).
    axes : sequence of two int or str, optional
        The two section coordinates of the grid, by index or by name in
        ``model.section_names``; the others stay at the gait's values, and
        each grid point is lifted to a full state by ``model.lift``.
    ranges : sequence of two (low, high) pairs, optional
        Range of each axis in its unit (default: the gait's value +- 10% and
        0.01).
    resolution : int or (int, int), optional
        Points per axis, or ``(nx, ny)``.
    max_strides : int, optional
        Most strides per start.
    executor : concurrent.futures.Executor or dask Client, optional
        Run the grid rows on its workers.
    tol : float, optional
        Distance from the gait cycle that counts as converged, max norm.
    rtol, atol : float, optional
        Integrator tolerances.
    chunks : int, optional
        Pieces the grid rows are cut into with ``executor``.
    progress : bool or callable, optional
        True for a progress bar (tqdm on a terminal, plain lines otherwise) or
        a callable ``progress(done, total)``; see ``passivewalk.progress``.
        Counted in grid cells.

    Returns
    -------
    Basin
        ``codes`` and ``strides`` of shape ``(ny, nx)``.

    Raises
    ------
    ValueError
        Naming the argument: ``gait`` not a fixed point of ``model``, ``axes``
        not two different section coordinates, ``ranges`` not two finite
        increasing pairs, ``resolution`` not a positive integer or pair (or too
        large for memory), ``max_strides``, ``tol``, ``chunks``, ``rtol``,
        ``atol``.
    """
    progress = resolve_progress(progress, "basin", unit="cells")
    check_gait(model, gait)
    if not gait.stable:
        warnings.warn(
            f"gait: the gait is unstable (max |lambda| = {gait.max_abs_eigenvalue:.4g}): "
            "only states on its stable manifold converge to it, so its basin has no area "
            "and nearly every cell falls or stays undecided",
            UserWarning,
            stacklevel=2,
        )
    if len(axes) != 2:
        raise ValueError(f"axes: must name two section coordinates, got {axes!r}")
    ia, ib = _axis(model, axes[0]), _axis(model, axes[1])
    if ia == ib:
        raise ValueError(f"axes: must be two different coordinates, got {axes!r}")
    if ranges is None:
        z = model.project(gait.state)
        ranges = [(z[i] - 0.1 * abs(z[i]) - 0.01, z[i] + 0.1 * abs(z[i]) + 0.01) for i in (ia, ib)]
    if len(ranges) != 2:
        raise ValueError(f"ranges: must be two (low, high) pairs, got {ranges!r}")
    (xa, xb), (ya, yb) = finite_range(ranges[0], "ranges"), finite_range(ranges[1], "ranges")
    if isinstance(resolution, (int, np.integer)) and not isinstance(resolution, (bool, np.bool_)):
        nx = ny = int(resolution)
    else:
        try:
            pair = tuple(resolution)
        except TypeError:
            pair = ()
        if len(pair) != 2 or not all(
            isinstance(n, (int, np.integer)) and not isinstance(n, (bool, np.bool_)) for n in pair
        ):
            raise ValueError(
                f"resolution: must be an integer or a pair of integers (nx, ny), got {resolution!r}"
            )
        nx, ny = int(pair[0]), int(pair[1])
    if nx < 1 or ny < 1:
        raise ValueError(f"resolution: the grid is empty ({nx} x {ny})")
    v.check_size("resolution", ny, nx, model.dim)
    max_strides = v.positive_int(max_strides, "max_strides")
    if max_strides > MAX_BASIN_STRIDES:
        raise ValueError(f"max_strides: must be at most {MAX_BASIN_STRIDES}, got {max_strides}")
    tol = v.tolerance(tol, "tol")
    chunks = v.positive_int(chunks, "chunks")
    xs = np.linspace(xa, xb, nx)
    ys = np.linspace(ya, yb, ny)
    z0 = model.project(gait.state)
    starts = np.empty((ny * nx, model.dim))
    z = z0.copy()
    for iy, yv in enumerate(ys):
        for ix, xv in enumerate(xs):
            z[ia], z[ib] = xv, yv
            starts[iy * nx + ix] = model.lift(z)
    cycle = gait.cycle_states if gait.cycle_states is not None else gait.state[None, :]
    cycle = np.asarray(cycle)
    rows = ny * nx
    family = gait.family > 0 and gait.strides == 1
    if executor is None and progress is None:
        codes, when = _basin_chunk(model, starts, cycle, max_strides, tol, rtol, atol, family)
    else:
        size = math.ceil(rows / chunks)
        bounds = [(a, min(a + size, rows)) for a in range(0, rows, size)]
        args = [
            (model, starts[a:b], cycle, max_strides, tol, rtol, atol, family) for a, b in bounds
        ]
        if executor is None:
            parts = []
            for i, a in enumerate(args):
                parts.append(_basin_chunk(*a))
                assert progress is not None
                progress(bounds[i][1], rows)
        else:
            parts = run_chunks(
                executor,
                _basin_chunk,
                args,
                lambda i: f"grid cells {bounds[i][0]} .. {bounds[i][1] - 1}",
                None if progress is None else (lambda i: progress(bounds[i][1], rows)),
            )
        codes = np.concatenate([p[0] for p in parts])
        when = np.concatenate([p[1] for p in parts])
    names = model.section_names or tuple(f"z{i}" for i in range(model.section_dim))
    return Basin(
        axes=(names[ia], names[ib]),
        x=xs,
        y=ys,
        codes=codes.reshape(ny, nx),
        strides=when.reshape(ny, nx),
        max_strides=max_strides,
        gait=gait,
        model=model,
        tolerances={"tol": tol, "rtol": rtol, "atol": atol},
    )
