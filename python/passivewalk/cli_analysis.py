"""Command-line analyses: ``passivewalk continue``, ``bifurcate`` and ``basin``.
Each writes a PNG plot and a machine-readable file (JSON or NPZ)."""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path
from typing import Any

import numpy as np

from .analysis import basin, bifurcation_diagram
from .continuation import Branch, continuation
from .gait import find_gait
from .models import Simplest


class ProgressBar:
    """A textual progress bar on stderr: ``[#####.....]  50%  12.3 s``."""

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


def _executor(args: argparse.Namespace) -> Any:
    if not args.dask:
        return None
    from dask.distributed import Client

    return Client(args.dask)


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


def cmd_continue(args: argparse.Namespace) -> int:
    from .plotting import plot_branch

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    model = Simplest(slope=args.slope)
    gait = find_gait(model, args.gait)
    print(
        f"continuing the {args.gait} gait from slope {args.slope} to {args.stop}", file=sys.stderr
    )
    branches = [continuation(model, gait, "slope", stop=args.stop, step=args.step)]
    if args.switch:
        for _ in range(args.switch):
            b = branches[-1]
            if not b.period_doublings:
                break
            print(
                f"switching to period {2 * b.strides} at slope {b.period_doublings[0].value:.8f}",
                file=sys.stderr,
            )
            branches.append(b.switch(b.period_doublings[0], stop=args.stop))
    for b in branches:
        for p in b.period_doublings:
            print(f"period {b.strides}: period doubling at slope {p.value:.10f}")
        for p in b.folds:
            print(f"period {b.strides}: fold at slope {p.value:.10f}")
    (out / "branch.json").write_text(
        json.dumps({"model": repr(model), "branches": [branch_dict(b) for b in branches]}, indent=1)
    )
    plt = _figure()
    fig, ax = plt.subplots(figsize=(7, 4))
    for b in branches:
        plot_branch(b, ax=ax)
    ax.set_title(f"simplest walker, {args.gait}-period gait family")
    fig.tight_layout()
    fig.savefig(out / "branch.png", dpi=110)
    plt.close(fig)
    print(f"wrote {out / 'branch.png'} and {out / 'branch.json'}")
    return 0


def cmd_bifurcate(args: argparse.Namespace) -> int:
    from .plotting import plot_bifurcation_diagram

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    model = Simplest(slope=args.lo)
    values = np.linspace(args.lo, args.hi, args.values)
    ex = _executor(args)
    t0 = time.perf_counter()
    d = bifurcation_diagram(
        model,
        "slope",
        values,
        transient=args.transient,
        keep=args.keep,
        executor=ex,
        progress=ProgressBar("bifurcation diagram"),
    )
    dt = time.perf_counter() - t0
    n = values.size * (args.transient + args.keep)
    print(
        f"{n} strides in {dt:.2f} s; the walker fell at {int(d.fell.sum())} of {values.size} slopes"
    )
    np.savez_compressed(
        out / "bifurcation.npz", values=d.values, points=d.points, fell_at=d.fell_at
    )
    plt = _figure()
    fig, ax = plt.subplots(figsize=(8, 4.5))
    plot_bifurcation_diagram(d, ax=ax, title="simplest walker: stance angle after heelstrike")
    fig.tight_layout()
    fig.savefig(out / "bifurcation.png", dpi=130)
    plt.close(fig)
    print(f"wrote {out / 'bifurcation.png'} and {out / 'bifurcation.npz'}")
    return 0


def cmd_basin(args: argparse.Namespace) -> int:
    from .plotting import plot_basin

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    model = Simplest(slope=args.slope)
    gait = find_gait(model, args.gait)
    ex = _executor(args)
    t0 = time.perf_counter()
    b = basin(
        model,
        gait,
        ("theta", "theta_dot"),
        (tuple(args.theta), tuple(args.rate)),
        args.resolution,
        args.strides,
        executor=ex,
        progress=ProgressBar("basin"),
    )
    print(f"{b!r} in {time.perf_counter() - t0:.2f} s")
    np.savez_compressed(out / "basin.npz", x=b.x, y=b.y, codes=b.codes, strides=b.strides)
    plt = _figure()
    fig, ax = plt.subplots(figsize=(6, 5))
    plot_basin(b, ax=ax, title=f"basin of the {args.gait}-period gait, slope {args.slope}")
    fig.tight_layout()
    fig.savefig(out / "basin.png", dpi=120)
    plt.close(fig)
    print(f"wrote {out / 'basin.png'} and {out / 'basin.npz'}")
    return 0


def add_commands(sub: Any) -> None:
    c = sub.add_parser("continue", help="continue a gait of the simplest walker in slope")
    c.add_argument("--slope", type=float, default=0.009)
    c.add_argument("--gait", choices=["long", "short"], default="long")
    c.add_argument("--stop", type=float, default=0.0165, help="slope to continue to")
    c.add_argument("--step", type=float, default=2e-3, help="initial arclength step")
    c.add_argument(
        "--switch", type=int, default=0, help="follow this many period doublings onto period 2^n"
    )
    c.add_argument("--out", default="passivewalk-continue")
    c.set_defaults(func=cmd_continue)
    b = sub.add_parser("bifurcate", help="brute-force bifurcation diagram in slope")
    b.add_argument("--from", dest="lo", type=float, default=0.014)
    b.add_argument("--to", dest="hi", type=float, default=0.0192)
    b.add_argument("--values", type=int, default=400)
    b.add_argument("--transient", type=int, default=500)
    b.add_argument("--keep", type=int, default=200)
    b.add_argument("--dask", default=None, help="dask scheduler address, e.g. tcp://host:8786")
    b.add_argument("--out", default="passivewalk-bifurcate")
    b.set_defaults(func=cmd_bifurcate)
    a = sub.add_parser("basin", help="basin of attraction of a gait of the simplest walker")
    a.add_argument("--slope", type=float, default=0.009)
    a.add_argument("--gait", choices=["long", "short"], default="long")
    a.add_argument("--theta", type=float, nargs=2, default=[0.17, 0.23])
    a.add_argument("--rate", type=float, nargs=2, default=[-0.22, -0.18])
    a.add_argument("--resolution", type=int, default=200)
    a.add_argument("--strides", type=int, default=30)
    a.add_argument("--dask", default=None, help="dask scheduler address, e.g. tcp://host:8786")
    a.add_argument("--out", default="passivewalk-basin")
    a.set_defaults(func=cmd_basin)
