"""Command line: ``passivewalk demo``, ``gait``, and the analyses ``continue``,
``bifurcate``, ``basin``."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from .gait import Gait, GaitNotFound, find_gait
from .models import Model, RimlessWheel, Simplest

PLANAR_PRESETS = {
    "compass": "compass_goswami",
    "mcgeer-kneed": "mcgeer_kneed",
    "hsu-chen": "hsu_chen_kneed",
}


def _model(args: argparse.Namespace) -> Model:
    if args.model in PLANAR_PRESETS:
        from .planar import Walker2D

        preset = getattr(Walker2D, PLANAR_PRESETS[args.model])
        return preset() if args.slope is None else preset(slope=args.slope)
    slope = 0.009 if args.slope is None else args.slope
    if args.model == "simplest":
        return Simplest(slope=slope)
    return RimlessWheel(slope=slope, half_angle=args.half_angle)


def _eig(e: complex) -> str:
    return f"{e.real:+.6f}{e.imag:+.6f}i" if abs(e.imag) > 1e-14 else f"{e.real:+.6f}"


def gait_table(rows: list[tuple[str, Gait]]) -> str:
    lines = [
        f"{'gait':<7}{'state just after heelstrike':<54}{'period':>12}  {'eigenvalues':<40}{'max|l|':>9}  stable",
    ]
    for name, g in rows:
        state = " ".join(f"{x:+.9f}" for x in g.state)
        ev = ", ".join(_eig(e) for e in g.eigenvalues)
        lines.append(
            f"{name:<7}{state:<54}{g.period:>12.8f}  {ev:<40}{g.max_abs_eigenvalue:>9.5f}  "
            f"{'yes' if g.stable else 'no'}"
        )
    return "\n".join(lines)


def cmd_gait(args: argparse.Namespace) -> int:
    model = _model(args)
    defaults = {"simplest": ["long", "short"], "rimless": ["rolling"]}
    names = [args.gait] if args.gait else defaults.get(args.model, ["reference"])
    rows = []
    for name in names:
        try:
            rows.append((name, find_gait(model, name)))
        except GaitNotFound as exc:
            print(f"{name}: {exc}", file=sys.stderr)
            return 1
    if args.json:
        print(
            json.dumps({"model": repr(model), "gaits": {n: g.as_dict() for n, g in rows}}, indent=2)
        )
    else:
        print(repr(model))
        print(gait_table(rows))
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from .plotting import plot_angles, plot_strobe

    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    model = Simplest(slope=0.009)
    rows = [(name, find_gait(model, name)) for name in ("long", "short")]
    print(f"The simplest walker at slope {model.slope} (Garcia et al. 1998): its two gait cycles")
    print(gait_table(rows))
    for name, g in rows:
        traj = model.simulate(g.state, steps=1, dt=0.01)
        fig, ax = plt.subplots(figsize=(7, 4))
        plot_angles(traj, ax=ax, title=f"simplest walker, {name}-period gait, slope {model.slope}")
        fig.tight_layout()
        fig.savefig(out / f"angles_{name}.png", dpi=110)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(8, 3.5))
        plot_strobe(traj, ax=ax, frames=10, title=f"one step of the {name}-period gait")
        fig.tight_layout()
        fig.savefig(out / f"strobe_{name}.png", dpi=110)
        plt.close(fig)
    from .plotting import animate

    walk = model.simulate(rows[0][1].state, steps=3, dt=0.02)
    animate(walk, str(out / "walk_long.gif"), fps=20, frames=40, title="long-period gait, 3 steps")
    plt.close("all")
    print(f"plots written to {out.resolve()}/ (angles_*.png, strobe_*.png, walk_long.gif)")
    return 0


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(prog="passivewalk", description="Passive-dynamic walking models.")
    sub = p.add_subparsers(dest="command", required=True)
    d = sub.add_parser("demo", help="both gait cycles of the simplest walker, with plots")
    d.add_argument("--out", default="passivewalk-demo", help="folder for the PNG plots")
    d.set_defaults(func=cmd_demo)
    g = sub.add_parser("gait", help="find gait cycles and print their stability")
    g.add_argument("--model", choices=["simplest", "rimless", *PLANAR_PRESETS], default="simplest")
    g.add_argument(
        "--slope",
        type=float,
        default=None,
        help="slope angle in radians (default: 0.009, or the planar preset's own)",
    )
    g.add_argument("--gait", choices=["long", "short", "rolling", "reference"], default=None)
    g.add_argument(
        "--half-angle", type=float, default=math.pi / 8, help="rimless wheel spoke half-angle"
    )
    g.add_argument("--json", action="store_true", help="machine-readable output")
    g.set_defaults(func=cmd_gait)
    from . import cli_analysis

    cli_analysis.add_commands(sub)
    args = p.parse_args(argv)
    try:
        return int(args.func(args))
    except ValueError as exc:
        print(f"passivewalk: error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
