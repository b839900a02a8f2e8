"""Command-line analyses: ``passivewalk continue``, ``bifurcate`` and ``basin``.
Each writes a PNG plot and a machine-readable file (JSON or NPZ)."""

from __future__ import annotations

import argparse
import contextlib
import json
import sys
import time
from collections.abc import Iterator
from typing import Any

import numpy as np

from .analysis import MAX_BASIN_STRIDES, basin, bifurcation_diagram
from .cli_options import (
    CliError,
    add_model_options,
    add_start_options,
    add_version,
    check_size,
    finite_float,
    model_from_args,
    non_negative_int,
    out_dir,
    positive_float,
    positive_int,
    start_of,
)
from .continuation import Branch, continuation
from .files import json_safe
from .gait import GaitNotFound, find_gait
from .models import Simplest
from .params import check_param, gait_range, param_value
from .plotting import (
    FIGURE_DPI,
    describe_model,
    plot_basin,
    plot_bifurcation_diagram,
    plot_branch,
)


class ProgressBar:
    """A textual progress bar on stderr: ``[#####.....]  50%  12.3 s`` (kept
    for scripts; the commands use ``passivewalk.progress.resolve``)."""

    def __init__(self, label: str, width: int = 30) -> None:
        self.label = label
        self.width = width
        self.t0 = time.perf_counter()

    def __call__(self, done: int, total: int) -> None:
        f = done / total if total else 1.0
        n = int(round(f * self.width))
        bar = "#" * n + "." * (self.width - n)
        dt = time.perf_counter() - self.t0
        end = "\n" if done >= total else ""
        print(f"\r{self.label} [{bar}] {100 * f:5.1f}%  {dt:6.1f} s", end=end, file=sys.stderr)
        sys.stderr.flush()


@contextlib.contextmanager
def _options_named(options: dict[str, str]) -> Iterator[None]:
    """Turn an analysis' ``ValueError("keep: ...")`` into the one-line error
    naming the command-line option (``--keep: ...``)."""
    try:
        yield
    except CliError:
        raise
    except ValueError as exc:
        name, sep, rest = str(exc).partition(": ")
        if sep and name in options:
            raise CliError(f"{options[name]}: {rest}") from None
        raise


def _executor(args: argparse.Namespace) -> Any:
    """A dask Client for ``--dask ADDRESS``, or a one-line error when no
    scheduler answers within ``--dask-timeout`` seconds."""
    if not args.dask:
        return None
    try:
        from dask.distributed import Client
    except ImportError:
        raise CliError("--dask: needs dask.distributed (pip install 'dask[distributed]')") from None
    try:
        return Client(args.dask, timeout=args.dask_timeout)
    except (OSError, TimeoutError) as exc:
        raise CliError(
            f"--dask: no dask scheduler reachable at {args.dask!r} within {args.dask_timeout:g} s "
            f"({type(exc).__name__})"
        ) from None
    except ValueError as exc:
        raise CliError(f"--dask: {exc}") from None


def _close(ex: Any) -> None:
    if ex is not None:
        ex.close()


def _figure() -> Any:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _cplx(a: np.ndarray) -> list[list[list[float]]]:
    return [[[float(e.real), float(e.imag)] for e in row] for row in a]


def branch_dict(b: Branch) -> dict[str, Any]:
    def pts(ps: list[Any]) -> list[dict[str, Any]]:
        return [{"value": p.value, "state": [float(x) for x in p.state]} for p in ps]

    return {
        "param": b.param,
        "strides": b.strides,
        "values": b.values.tolist(),
        "states": b.states.tolist(),
        "periods": b.periods.tolist(),
        "eigenvalues": _cplx(b.eigenvalues),
        "stable": [bool(s) for s in b.stable],
        "folds": pts(b.folds),
        "period_doublings": pts(b.period_doublings),
        "end_reason": b.end_reason,
    }


def _gait(model: Any, args: argparse.Namespace) -> Any:
    """(label, gait) from --state, --from, --gait or the model's default."""
    name, guess = start_of(model, args)
    try:
        return name, find_gait(model, guess)
    except GaitNotFound as exc:
        option = {"state": "--state", "saved": "--from"}.get(name, "--gait")
        raise CliError(f"{option}: no gait of {model!r} from the {name} start ({exc})") from None


def _around(model: Any, param: str, low: float = 0.75, high: float = 1.25) -> tuple[float, float]:
    """A default range for a parameter: around the model's own value, inside
    the range where the model's family has gaits."""
    value = param_value(model, param)
    lo, hi = (low * value, high * value) if value > 0 else (value, value + 0.01)
    if value < 0:
        lo, hi = high * value, low * value
    family = gait_range(model, param)
    if family is not None:
        lo, hi = max(lo, family[0]), min(hi, family[1])
    return lo, hi


def _param(model: Any, param: str) -> str:
    try:
        return check_param(model, param)
    except ValueError as exc:
        raise CliError(f"--{exc}") from None  # "param: ..." -> "--param: ..."


def cmd_continue(args: argparse.Namespace) -> int:
    out = out_dir(args.out)
    model = model_from_args(args)
    _param(model, args.param)
    name, gait = _gait(model, args)
    stop = args.stop
    if stop is None:
        if isinstance(model, Simplest) and args.param == "slope":
            stop = 0.0165
        else:
            stop = _around(model, args.param)[1]
            if stop == param_value(model, args.param):
                raise CliError(f"--stop: give the value of {args.param} to continue to")
    print(f"continuing the {name} gait in {args.param} to {stop}", file=sys.stderr)
    with _options_named({"step": "--step", "stop": "--stop", "param": "--param"}):
        branches = [continuation(model, gait, args.param, stop=stop, step=args.step, progress=True)]
    for _ in range(args.switch):
        b = branches[-1]
        if not b.period_doublings:
            break
        print(
            f"switching to period {2 * b.strides} at {args.param} {b.period_doublings[0].value:.8f}",
            file=sys.stderr,
        )
        branches.append(b.switch(b.period_doublings[0], stop=stop))
    for b in branches:
        for p in b.period_doublings:
            print(f"period {b.strides}: period doubling at {args.param} {p.value:.10f}")
        for p in b.folds:
            print(f"period {b.strides}: {p.kind} at {args.param} {p.value:.10f}")
    doc = {"model": repr(model), "branches": [branch_dict(b) for b in branches]}
    (out / "branch.json").write_text(json.dumps(json_safe(doc), indent=1, allow_nan=False))
    for i, b in enumerate(branches):
        b.save(out / f"branch_period{b.strides}.json")
        del i
    plt = _figure()
    fig, ax = plt.subplots(figsize=(7, 4))
    swept = np.concatenate([np.asarray(b.values, dtype=float) for b in branches])
    span = [swept.min(), swept.max()] if swept.size else []
    title = f"{describe_model(model, args.param, span)}: {name} gait family"
    for b in branches:
        plot_branch(b, ax=ax, title=title)
    fig.tight_layout()
    fig.savefig(out / "branch.png", dpi=FIGURE_DPI)
    plt.close(fig)
    print(f"wrote {out / 'branch.png'}, {out / 'branch.json'} and branch_period*.json")
    return 0


def cmd_bifurcate(args: argparse.Namespace) -> int:
    out = out_dir(args.out)
    model = model_from_args(args)
    _param(model, args.param)
    if isinstance(model, Simplest) and args.param == "slope":
        lo, hi = 0.014, 0.0192
    else:
        lo, hi = _around(model, args.param)
    lo = args.lo if args.lo is not None else lo
    hi = args.hi if args.hi is not None else hi
    if hi <= lo:
        raise CliError(f"--to: must exceed --from ({lo} >= {hi})")
    check_size("--keep", args.keep, model.dim)
    check_size("--values", args.values, args.keep, model.dim)
    values = np.linspace(lo, hi, args.values)
    x0 = None
    if args.state or args.gait:
        x0 = _gait(model, args)[1].state
    ex = _executor(args)
    t0 = time.perf_counter()
    try:
        with _options_named(
            {"values": "--values", "keep": "--keep", "transient": "--transient", "x0": "--state"}
        ):
            d = bifurcation_diagram(
                model,
                args.param,
                values,
                transient=args.transient,
                keep=args.keep,
                x0=x0,
                executor=ex,
                progress=True,
            )
    finally:
        _close(ex)
    dt = time.perf_counter() - t0
    n = values.size * (args.transient + args.keep)
    print(
        f"{n} strides in {dt:.2f} s; the walker fell at {int(d.fell.sum())} of {values.size} values"
    )
    d.save(out / "bifurcation.npz")
    plt = _figure()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    label = describe_model(model, args.param, values)
    plot_bifurcation_diagram(d, ax=ax, title=f"{label}: {model.state_names[0]} after heelstrike")
    fig.tight_layout()
    fig.savefig(out / "bifurcation.png", dpi=FIGURE_DPI)
    plt.close(fig)
    print(f"wrote {out / 'bifurcation.png'} and {out / 'bifurcation.npz'}")
    return 0


def cmd_basin(args: argparse.Namespace) -> int:
    out = out_dir(args.out)
    model = model_from_args(args)
    check_size("--resolution", args.resolution, args.resolution, model.dim)
    if args.strides > MAX_BASIN_STRIDES:
        raise CliError(f"--strides: must be at most {MAX_BASIN_STRIDES}, got {args.strides}")
    name, gait = _gait(model, args)
    z = model.project(gait.state)
    if len(z) < 2:
        raise CliError(f"--model: a basin needs two section coordinates; {model!r} has {len(z)}")
    simplest = isinstance(model, Simplest)
    xr = args.x_range or (
        [0.17, 0.23] if simplest else [z[0] - 0.1 * abs(z[0]) - 0.01, z[0] + 0.1 * abs(z[0]) + 0.01]
    )
    yr = args.y_range or (
        [-0.22, -0.18]
        if simplest
        else [z[1] - 0.1 * abs(z[1]) - 0.01, z[1] + 0.1 * abs(z[1]) + 0.01]
    )
    ex = _executor(args)
    t0 = time.perf_counter()
    try:
        with _options_named(
            {
                "ranges": "--x-range/--y-range",
                "resolution": "--resolution",
                "max_strides": "--strides",
            }
        ):
            b = basin(
                model,
                gait,
                (0, 1),
                (tuple(xr), tuple(yr)),
                args.resolution,
                args.strides,
                executor=ex,
                progress=True,
            )
    finally:
        _close(ex)
    print(f"{b!r} in {time.perf_counter() - t0:.2f} s")
    b.save(out / "basin.npz")
    plt = _figure()
    fig, ax = plt.subplots(figsize=(6, 5))
    plot_basin(b, ax=ax, title=f"{describe_model(model)}: basin of the {name} gait")
    fig.tight_layout()
    fig.savefig(out / "basin.png", dpi=FIGURE_DPI)
    plt.close(fig)
    print(f"wrote {out / 'basin.png'} and {out / 'basin.npz'}")
    return 0


def _dask_options(p: Any) -> None:
    p.add_argument("--dask", default=None, help="dask scheduler address, e.g. tcp://host:8786")
    p.add_argument(
        "--dask-timeout",
        type=positive_float,
        default=10.0,
        help="seconds to wait for the dask scheduler",
    )


def add_commands(sub: Any) -> None:
    c = sub.add_parser("continue", help="continue a gait in a parameter (pseudo-arclength)")
    add_model_options(c)
    c.add_argument("--param", default="slope", help="a continuous model parameter")
    c.add_argument(
        "--gait",
        default=None,
        help="gait guess to start from (see gait --list-guesses) or a saved gait FILE.json",
    )
    add_start_options(c)
    c.add_argument(
        "--stop",
        type=finite_float,
        default=None,
        help="value to continue to (simplest's slope: 0.0165; else 1.25 times the model's value)",
    )
    c.add_argument("--step", type=finite_float, default=2e-3, help="initial arclength step")
    c.add_argument(
        "--switch",
        type=non_negative_int,
        default=0,
        help="follow this many period doublings onto period 2^n",
    )
    c.add_argument("--out", default="passivewalk-continue", help="output folder")
    add_version(c)
    c.set_defaults(func=cmd_continue)
    b = sub.add_parser("bifurcate", help="brute-force bifurcation diagram")
    add_model_options(b, "the model's slope before the sweep (when --param is not slope)")
    b.add_argument("--param", default="slope", help="a continuous model parameter")
    b.add_argument(
        "--from",
        dest="lo",
        type=finite_float,
        default=None,
        help="first value (simplest's slope: 0.014; else 0.75 times the model's value)",
    )
    b.add_argument(
        "--to",
        dest="hi",
        type=finite_float,
        default=None,
        help="last value (simplest's slope: 0.0192; else 1.25 times the model's value)",
    )
    b.add_argument(
        "--gait",
        default=None,
        help="start every value from this gait: a guess name or a saved gait FILE.json "
        "(default: the period-one gait found at each chunk's first value)",
    )
    add_start_options(b, from_file=False)
    b.add_argument("--values", type=positive_int, default=400, help="number of values")
    b.add_argument("--transient", type=non_negative_int, default=500, help="strides dropped")
    b.add_argument("--keep", type=positive_int, default=200, help="strides kept per value")
    _dask_options(b)
    b.add_argument("--out", default="passivewalk-bifurcate", help="output folder")
    add_version(b)
    b.set_defaults(func=cmd_bifurcate)
    a = sub.add_parser("basin", help="basin of attraction of a gait")
    add_model_options(a)
    a.add_argument(
        "--gait", default=None, help="gait guess (see gait --list-guesses) or a saved FILE.json"
    )
    add_start_options(a)
    a.add_argument(
        "--x-range",
        "--theta",
        dest="x_range",
        type=finite_float,
        nargs=2,
        default=None,
        help="range of the first section coordinate (simplest: theta 0.17 0.23)",
    )
    a.add_argument(
        "--y-range",
        "--rate",
        dest="y_range",
        type=finite_float,
        nargs=2,
        default=None,
        help="range of the second section coordinate (simplest: theta_rate -0.22 -0.18)",
    )
    a.add_argument("--resolution", type=positive_int, default=200, help="grid points per axis")
    a.add_argument("--strides", type=positive_int, default=30, help="strides per cell at most")
    _dask_options(a)
    a.add_argument("--out", default="passivewalk-basin", help="output folder")
    add_version(a)
    a.set_defaults(func=cmd_basin)
