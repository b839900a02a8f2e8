"""Sampled global search for stable gaits (Garcia thesis section 5.4.3):
gaits continued from a reference to random parameter samples, in chunks on
any executor, resumable from a results file, the best ones refined by the
gradient search. In the section's independent coordinates."""

from __future__ import annotations

import json
import math
import os
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from . import _validate as v
from ._validate import FloatArray, finite_range
from .executors import run_chunks
from .gait import Gait, GaitNotFound, check_gait, find_gait
from .models import Model
from .optimize import StabilityOptimum, _Family, optimize_stability
from .params import check_param, param_value
from .progress import resolve as resolve_progress
from .results import Result, off_family_moduli, sort_eigenvalues
from .tables import _pandas

SAMPLERS = ("lhs", "sobol")


def _sample(n: int, k: int, seed: int, sampler: str) -> FloatArray:
    """n points in the unit cube [0, 1)^k, fixed by ``seed``."""
    if sampler == "lhs":
        # Latin hypercube: one point in each of n strata per coordinate
        rng = np.random.default_rng(seed)
        u = np.empty((n, k))
        for j in range(k):
            u[:, j] = (rng.permutation(n) + rng.random(n)) / n
        return u
    try:
        from scipy.stats import qmc
    except ImportError:
        raise ImportError("sampler='sobol' needs scipy: pip install scipy") from None
    return np.asarray(qmc.Sobol(k, scramble=True, seed=seed).random(n))


def _search_chunk(
    model: Model,
    names: list[str],
    p0: FloatArray,
    z0: FloatArray,
    samples: FloatArray,
    steps: int,
    tol: float,
    rtol: float,
    atol: float,
) -> tuple[np.ndarray, FloatArray]:
    """For each sample: the gait by natural-parameter continuation from the
    reference along the straight line p0 -> sample in ``steps`` steps (a
    failed step halved, down to a sixteenth); its
    section eigenvalues (sorted by modulus) and full state; NaN where any
    step fails."""
    fam = _Family(model, names, tol, rtol, atol)
    m = samples.shape[0]
    k = z0.shape[0]
    eig = np.full((m, k), np.nan + 0j)
    states = np.full((m, model.dim), np.nan)
    for i in range(m):
        z = np.array(z0, dtype=float)
        r = None
        t, dt = 0.0, 1.0 / steps
        while t < 1.0:
            tn = min(1.0, t + dt)
            r = fam.solve(p0 + tn * (samples[i] - p0), z)
            if r is None:
                dt /= 2  # a shorter step, down to a sixteenth of the first
                if dt < 1.0 / (16 * steps):
                    break
                continue
            t, z = tn, r[0]
        if r is None:
            continue
        eig[i] = sort_eigenvalues(np.linalg.eigvals(r[1]))
        states[i] = fam.at(samples[i]).lift(r[0])
    return eig, states


def _refine_one(
    model: Model,
    names: list[str],
    sample: FloatArray,
    state: FloatArray,
    bounds: dict[str, tuple[float, float]],
    max_iter: int,
    max_condition: float,
) -> StabilityOptimum | None:
    m = model.replace(**{n: float(x) for n, x in zip(names, sample, strict=True)})
    try:
        g = find_gait(m, state)
        return optimize_stability(
            m, g, names, bounds=bounds, max_iter=max_iter, max_condition=max_condition
        )
    except (GaitNotFound, ValueError):
        return None


@dataclass(frozen=True)
class StableGaitSearch(Result):
    """A sampled search for stable gaits (from :func:`search_stable_gaits`).

    ``n`` is the number of samples and ``k`` of parameters.

    Attributes
    ----------
    names : tuple of str, shape ``(k,)``
        The sampled parameters.
    lows, highs : numpy.ndarray, shape ``(k,)``
        The sampled ranges, in the parameters' units.
    samples : numpy.ndarray, shape ``(n, k)``
        The parameter sets, in the order of ``names``.
    max_abs_eigenvalue : numpy.ndarray, shape ``(n,)``
        The largest section eigenvalue modulus of the gait found at each
        sample (but a gait family's eigenvalues 1; NaN: none found).
    eigenvalues : numpy.ndarray of complex, shape ``(n, section_dim)``
        All of them, sorted by modulus.
    states : numpy.ndarray, shape ``(n, dim)``
        The gait's full section state, rad and rad per time unit.
    best : list of StabilityOptimum
        The gradient-search optima started from the best samples.
    seed : int
        The sampler's seed.
    sampler : str
        "lhs" or "sobol".
    steps : int
        Continuation steps from the model to each sample.
    model : Model
        The walker the search started from.
    """

    names: tuple[str, ...]
    lows: FloatArray
    highs: FloatArray
    samples: FloatArray
    max_abs_eigenvalue: FloatArray
    eigenvalues: np.ndarray
    states: FloatArray
    best: list[StabilityOptimum]
    seed: int
    sampler: str
    steps: int
    model: Model = field(repr=False, compare=False)

    @property
    def found(self) -> np.ndarray:
        return np.asarray(np.isfinite(self.max_abs_eigenvalue))

    @property
    def stable(self) -> np.ndarray:
        """Samples whose gait has every section eigenvalue inside the unit circle."""
        with np.errstate(invalid="ignore"):
            return np.asarray(self.max_abs_eigenvalue < 1.0)

    def __repr__(self) -> str:
        f = self.max_abs_eigenvalue[self.found]
        lo = f"{np.min(f):.4g}" if f.size else "nan"
        b = min((o.max_abs_eigenvalue for o in self.best), default=math.nan)
        return (
            f"StableGaitSearch(samples={self.samples.shape[0]}, params={list(self.names)}, "
            f"gaits found={int(self.found.sum())}, least max|lambda| sampled={lo}, "
            f"refined={b:.4g}, stable={int(self.stable.sum())})"
        )

    def to_dataframe(self) -> Any:
        """The samples as a table, one row per sample (needs pandas).

        Returns
        -------
        pandas.DataFrame
            Each sample's parameters, max |lambda| and stable.
        """
        pd = _pandas()
        d: dict[str, Any] = {n: self.samples[:, i] for i, n in enumerate(self.names)}
        d["max_abs_eigenvalue"] = self.max_abs_eigenvalue
        d["stable"] = self.stable
        return pd.DataFrame(d)

    def report(self) -> str:
        """A text summary of the search.

        Returns
        -------
        str
            The sampled ranges, the distribution of the largest modulus, the best
            samples and refined optima, and whether any gait is stable.
        """
        n = self.samples.shape[0]
        f = self.max_abs_eigenvalue[self.found]
        lines = [
            f"Search for stable gaits of {self.model!r}",
            f"{n} parameter sets ({self.sampler}, seed {self.seed}) in:",
        ]
        for name, a, b in zip(self.names, self.lows, self.highs, strict=True):
            lines.append(f"  {name:18s} [{a:.6g}, {b:.6g}]")
        lines.append(
            f"gaits found (continuation from the reference in {self.steps} steps): "
            f"{f.size} of {n} ({100.0 * f.size / max(n, 1):.0f}%)"
        )
        if f.size:
            q = np.quantile(f, [0.0, 0.25, 0.5, 0.75, 1.0])
            lines.append(
                "largest |lambda|: min {:.4g}, quartiles {:.4g} / {:.4g} / {:.4g}, max {:.4g}".format(
                    *q
                )
            )
            edges = [0.0, 1.0, 2.0, 3.0, 5.0, 10.0, np.inf]
            counts = np.histogram(f, bins=edges)[0]
            hist = ", ".join(
                f"[{a:g}, {b:g}): {c}"
                for a, b, c in zip(edges[:-1], edges[1:], counts, strict=True)
            )
            lines.append(f"  counts: {hist}")
            order = np.argsort(np.where(self.found, self.max_abs_eigenvalue, np.inf))
            lines.append("best samples:")
            for i in order[: min(3, f.size)]:
                ps = ", ".join(
                    f"{nm}={x:.5g}" for nm, x in zip(self.names, self.samples[i], strict=True)
                )
                lines.append(f"  max|lambda| {self.max_abs_eigenvalue[i]:.4g}: {ps}")
        if self.best:
            lines.append("refined by optimize_stability:")
            for o in self.best:
                ps = ", ".join(f"{nm}={x:.5g}" for nm, x in o.params.items())
                lines.append(
                    f"  max|lambda| {o.history['objective'][0]:.4g} -> {o.max_abs_eigenvalue:.4g}"
                    f" ({o.reason}): {ps}"
                )
        stable = int(self.stable.sum()) + sum(1 for o in self.best if o.stable)
        lines.append(
            f"stable gaits: {stable}"
            + (" (none found)" if stable == 0 else "")
            + ". Stable means every eigenvalue of the section Jacobian in the section's"
            " independent coordinates has modulus < 1. Heading is one of those"
            " coordinates: the one-step map mirrors the walker left-right at heelstrike,"
            " so a symmetric gait is a fixed point and no eigenvalue is set aside."
        )
        return "\n".join(lines)


def _fingerprint(**kw: Any) -> str:
    return json.dumps(kw, sort_keys=True)


def _load_chunks(path: Path, fingerprint: str) -> dict[int, tuple[np.ndarray, FloatArray]]:
    if not path.exists():
        return {}
    try:
        with np.load(path, allow_pickle=False) as f:
            meta = str(f["__search__"])
            done = {}
            for key in f.files:
                if key.endswith(".states"):
                    i = int(key.split(".")[0][1:])
                    eig = f[f"c{i}.eig_real"] + 1j * f[f"c{i}.eig_imag"]
                    done[i] = (eig, np.asarray(f[key]))
    except (OSError, ValueError, KeyError) as exc:
        raise ValueError(
            f"results_file: {str(path)!r} is not a search results file ({exc})"
        ) from None
    if meta != fingerprint:
        raise ValueError(
            f"results_file: {str(path)!r} holds a different search (model, ranges, n, seed, "
            "sampler, chunk or steps differ); give another file or delete it"
        )
    return done


def _save_chunks(
    path: Path, fingerprint: str, done: dict[int, tuple[np.ndarray, FloatArray]]
) -> None:
    arrays: dict[str, Any] = {"__search__": np.array(fingerprint)}
    for i, (eig, states) in done.items():
        arrays[f"c{i}.eig_real"] = np.ascontiguousarray(eig.real)
        arrays[f"c{i}.eig_imag"] = np.ascontiguousarray(eig.imag)
        arrays[f"c{i}.states"] = states
    tmp = path.with_name(path.name + ".partial")
    try:
        with tmp.open("wb") as fh:
            np.savez(fh, **arrays)
        os.replace(tmp, path)
    except OSError as exc:
        raise ValueError(f"results_file: cannot write {str(path)!r} ({exc.strerror})") from None


def search_stable_gaits(
    model: Model,
    gait: Gait,
    ranges: dict[str, Any],
    n: int,
    executor: Any = None,
    seed: int = 0,
    chunk: int = 8,
    results_file: Any = None,
    progress: Any = None,
    *,
    steps: int = 4,
    refine: int = 3,
    refine_iter: int = 5,
    sampler: str = "lhs",
    max_condition: float = 1e6,
    tol: float = 1e-11,
    rtol: float = 1e-12,
    atol: float = 1e-12,
) -> StableGaitSearch:
    """Sample parameter sets, find each one's gait, refine the best few.

    See [3-D stability](stability-3d.md#beyond-the-thesis-a-sampled-search-for-stable-gaits).

    - Sampling: a Latin hypercube (``sampler="lhs"``, NumPy, no extra
      dependency) or a scrambled Sobol sequence (``"sobol"``, scipy), fixed by
      ``seed``.
    - Each gait: natural-parameter continuation from ``gait`` along the
      straight line from the model's parameters to the sample, in ``steps``
      equal steps, each a Newton search from the previous step's state; a
      failed step is halved, down to a sixteenth. NaN where it still fails (the
      walker falls, no convergence): the family does not reach that sample
      this way.
    - Kept: every section eigenvalue and the largest modulus.
    - Refinement: :func:`optimize_stability` (``refine_iter`` iterations, the
      ranges as bounds) from the ``refine`` best samples.

    Samples run in chunks of ``chunk`` on ``executor``; the refinements run
    there too. Results are identical for a fixed seed on any executor: a
    sample's gait depends only on the sample.

    Parameters
    ----------
    model : Model
        The walker.
    gait : Gait
        A gait of ``model``, the start of every continuation.
    ranges : dict of str to (float, float)
        Parameter name to (low, high), in the parameter's unit.
    n : int
        Number of samples.
    executor : concurrent.futures.Executor or dask.distributed.Client, optional
        Where the chunks run (here when None).
    seed : int, optional
        Seed of the sampler.
    chunk : int, optional
        Samples per chunk.
    results_file : str or path, optional
        A ``.npz`` file: completed chunks are saved as they finish, and a rerun
        with the same file (and the same search) skips them, so an interrupted
        search resumes.
    progress : bool or callable, optional
        As for :func:`bifurcation_diagram`, in samples.
    steps : int, optional
        Continuation steps from the model to each sample.
    refine : int, optional
        How many of the best samples to refine (non-negative).
    refine_iter : int, optional
        Iterations of each refinement.
    sampler : {"lhs", "sobol"}, optional
        The sampling design.
    max_condition : float, optional
        The refinements' conditioning wall (see :func:`optimize_stability`).
    tol : float, optional
        Newton's tolerance.
    rtol, atol : float, optional
        Integrator tolerances.

    Returns
    -------
    StableGaitSearch
        The samples, their eigenvalues and gaits, and the refined optima.

    Raises
    ------
    ValueError
        Naming the argument: ``ranges`` not a dict of name to (low, high) (or
        an unknown parameter), ``refine``, ``seed``, ``sampler``, ``executor``
        of another kind, ``results_file`` not ending in ``.npz``, ``gait`` not
        a gait of the model.
    RuntimeError
        A chunk failed on a worker.
    """
    check_gait(model, gait)
    if not isinstance(ranges, dict) or not ranges:
        raise ValueError(f"ranges: must be a dict of parameter name to (low, high), got {ranges!r}")
    names = [check_param(model, p) for p in ranges]
    pairs = [finite_range(ranges[k], "ranges") for k in ranges]
    lows = np.array([a for a, _ in pairs])
    highs = np.array([b for _, b in pairs])
    n = v.positive_int(n, "n")
    chunk = v.positive_int(chunk, "chunk")
    steps = v.positive_int(steps, "steps")
    refine_iter = v.positive_int(refine_iter, "refine_iter")
    if isinstance(refine, bool) or not isinstance(refine, (int, np.integer)) or refine < 0:
        raise ValueError(f"refine: must be a non-negative integer, got {refine!r}")
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)):
        raise ValueError(f"seed: must be an integer, got {seed!r}")
    if sampler not in SAMPLERS:
        raise ValueError(f"sampler: one of {SAMPLERS}, got {sampler!r}")
    if executor is not None and not hasattr(executor, "submit"):
        raise ValueError(
            f"executor: must be a concurrent.futures.Executor or a dask Client, got {type(executor).__name__}"
        )
    report = resolve_progress(progress, "search for stable gaits")
    samples = lows + _sample(n, len(names), int(seed), sampler) * (highs - lows)
    p0 = np.array([param_value(model, k) for k in names])
    z0 = model.project(gait.state)
    bounds_list = [(a, min(a + chunk, n)) for a in range(0, n, chunk)]
    fp = _fingerprint(
        model=repr(model),
        gait=[float(x) for x in gait.state],
        names=names,
        lows=lows.tolist(),
        highs=highs.tolist(),
        n=n,
        seed=int(seed),
        sampler=sampler,
        chunk=chunk,
        steps=steps,
    )
    path = None
    if results_file is not None:
        path = Path(results_file)
        if path.suffix.lower() != ".npz":
            raise ValueError(f"results_file: must end in .npz, got {str(results_file)!r}")
    done = _load_chunks(path, fp) if path is not None else {}
    pending = [i for i in range(len(bounds_list)) if i not in done]
    args = [
        (model, names, p0, z0, samples[a:b], steps, tol, rtol, atol)
        for a, b in (bounds_list[i] for i in pending)
    ]
    count = sum(bounds_list[i][1] - bounds_list[i][0] for i in done)

    def finished(i: int, part: tuple[np.ndarray, FloatArray]) -> None:
        nonlocal count
        done[i] = part
        if path is not None:
            _save_chunks(path, fp, done)
        count += bounds_list[i][1] - bounds_list[i][0]
        if report is not None:
            report(count, n)

    if executor is None:
        for i, a in zip(pending, args, strict=True):
            finished(i, _search_chunk(*a))
    else:
        futures = [executor.submit(_search_chunk, *a) for a in args]
        for j, (i, f) in enumerate(zip(pending, futures, strict=True)):
            try:
                part = f.result()
            except Exception as exc:
                for g in futures[j + 1 :]:
                    cancel = getattr(g, "cancel", None)
                    if cancel is not None:
                        cancel()
                lo_i, hi_i = bounds_list[i]
                raise RuntimeError(
                    f"a chunk failed on a worker (samples {lo_i} .. {hi_i - 1}): {exc!r}"
                ) from exc
            finished(i, part)
    eig = np.concatenate([done[i][0] for i in range(len(bounds_list))], axis=0)
    states = np.concatenate([done[i][1] for i in range(len(bounds_list))], axis=0)
    mods = np.array(
        [off_family_moduli(e)[0] if np.all(np.isfinite(e)) and e.size else np.nan for e in eig]
    )
    order = [int(i) for i in np.argsort(np.where(np.isfinite(mods), mods, np.inf))]
    picks = [i for i in order if np.isfinite(mods[i])][:refine]
    bdict = {k: (float(a), float(b)) for k, a, b in zip(names, lows, highs, strict=True)}
    jobs = [(model, names, samples[i], states[i], bdict, refine_iter, max_condition) for i in picks]
    refined = run_chunks(
        executor, _refine_one, jobs, lambda j: f"refinement from sample {picks[j]}"
    )
    if report is not None:
        report(n, n)
    return StableGaitSearch(
        names=tuple(names),
        lows=lows,
        highs=highs,
        samples=samples,
        max_abs_eigenvalue=mods,
        eigenvalues=eig,
        states=states,
        best=[o for o in refined if o is not None],
        seed=int(seed),
        sampler=sampler,
        steps=steps,
        model=model,
    )
