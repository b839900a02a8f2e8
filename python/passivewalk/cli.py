"""Command line: ``passivewalk demo``, ``gait``, ``describe`` (a walker as a
walker file to edit), and the analyses ``continue``, ``bifurcate``,
``basin``.

Every subcommand takes ``--model NAME`` (a preset, see ``MODEL_NAMES``) or
``--model FILE.toml`` (a model file, see ``passivewalk.modelfile``), and
``--version``. Errors are one line naming the option, with exit status 2.
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
from pathlib import Path
from typing import Any

from . import cli_analysis
from .cli_options import MODEL_NAMES as MODEL_NAMES
from .cli_options import PLANAR_PRESETS as PLANAR_PRESETS
from .cli_options import CliError as CliError
from .cli_options import _DefaultsOnce as _DefaultsOnce
from .cli_options import _int_at_least as _int_at_least
from .cli_options import _Parser as _Parser
from .cli_options import _planar as _planar
from .cli_options import _saved_gait_state as _saved_gait_state
from .cli_options import _walker3d as _walker3d
from .cli_options import add_model_options as add_model_options
from .cli_options import add_start_options as add_start_options
from .cli_options import add_version as add_version
from .cli_options import check_guess as check_guess
from .cli_options import check_size as check_size
from .cli_options import default_gaits as default_gaits
from .cli_options import finite_float as finite_float
from .cli_options import guesses as guesses
from .cli_options import model_from_args as model_from_args
from .cli_options import non_negative_int as non_negative_int
from .cli_options import out_dir as out_dir
from .cli_options import positive_float as positive_float
from .cli_options import positive_int as positive_int
from .cli_options import start_of as start_of
from .cli_options import working_guesses as working_guesses
from .described import DescribedWalker
from .files import header, json_safe
from .gait import Gait, GaitNotFound, find_gait
from .models import Model, Simplest
from .params import parameter
from .planar import Walker2D
from .plotting import FIGURE_DPI, animate, describe_model, plot_angles, plot_strobe
from .plotting3d import plot_angles_3d, plot_strobe_3d
from .units import gait_units, model_units, quantity_unit
from .walker3d import Walker3D

# ----- models and their guesses ---------------------------------------------------


# ----- gait, demo -------------------------------------------------------------------


def _eig(e: complex) -> str:
    return f"{e.real:+.6f}{e.imag:+.6f}i" if abs(e.imag) > 1e-14 else f"{e.real:+.6f}"


def gait_table(rows: list[tuple[str, Gait]]) -> str:
    lines = [
        f"{'gait':<10}{'state just after heelstrike':<54}{'period':>12}  {'eigenvalues':<40}{'max|l|':>9}  stable",
    ]
    for name, g in rows:
        state = " ".join(f"{x:+.9f}" for x in g.state)
        ev = ", ".join(_eig(e) for e in g.eigenvalues)
        lines.append(
            f"{name:<10}{state:<54}{g.period:>12.8f}  {ev:<40}{g.max_abs_eigenvalue:>9.5f}  "
            f"{'yes' if g.stable else 'no'}"
        )
    return "\n".join(lines)


def cmd_gait(args: argparse.Namespace) -> int:
    model = model_from_args(args)
    if args.list_guesses:
        print(f"{model!r}: guesses {', '.join(working_guesses(model))}")
        print(f"state order: ({', '.join(model.state_names)})")
        return 0
    if args.gait or args.state or args.gait_file:
        starts = [start_of(model, args)]
    else:
        starts = [(n, n) for n in default_gaits(model)]
    rows = []
    for name, guess in starts:
        try:
            rows.append((name, find_gait(model, guess)))
        except GaitNotFound as exc:
            print(f"passivewalk: {name}: {exc}", file=sys.stderr)
            return 1
    if args.json:
        # self-describing, as Gait.save's JSON: format, versions, the model with
        # its units and state names, the fields' units, each gait's tolerances
        doc = header(model)
        doc["type"] = "gait table"
        doc["units"] = gait_units(model)
        doc["gaits"] = {n: dict(g.as_dict(), tolerances=g.tolerances) for n, g in rows}
        print(json.dumps(json_safe(doc), indent=2, allow_nan=False))
    else:
        print(repr(model))
        print(f"state order: ({', '.join(model.state_names)})")
        print(gait_table(rows))
    if args.save:
        out = out_dir(args.save)
        for name, g in rows:
            g.save(out / f"gait_{name}.json")
        print(f"saved {', '.join(f'gait_{n}.json' for n, _ in rows)} in {out}", file=sys.stderr)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    out = out_dir(args.out)
    model = model_from_args(args)
    names = default_gaits(model)
    rows = []
    for name in names:
        try:
            rows.append((name, find_gait(model, name)))
        except GaitNotFound as exc:
            print(f"passivewalk: {name}: {exc}", file=sys.stderr)
    if not rows:
        raise CliError(f"--model: no gait found for {model!r} from {', '.join(names)}")
    if isinstance(model, Simplest):
        print(
            f"The simplest walker at slope {model.slope} (Garcia et al. 1998): its two gait cycles"
        )
    else:
        print(f"{model!r}: its gait cycles")
    print(gait_table(rows))
    if isinstance(model, Walker3D) or getattr(model, "space", 2) == 3:
        return _demo_3d(model, rows, out)
    label = describe_model(model)
    for name, g in rows:
        traj = model.simulate(g.state, steps=1, dt=0.01 * _time_unit(model))
        fig, ax = plt.subplots(figsize=(7, 4))
        plot_angles(traj, ax=ax, title=f"{label}: {name} gait")
        fig.tight_layout()
        fig.savefig(out / f"angles_{name}.png", dpi=FIGURE_DPI)
        plt.close(fig)
        fig, ax = plt.subplots(figsize=(8, 3.5))
        plot_strobe(traj, ax=ax, frames=10, title=f"{label}: one step of the {name} gait")
        fig.tight_layout()
        fig.savefig(out / f"strobe_{name}.png", dpi=FIGURE_DPI)
        plt.close(fig)
    first, g0 = rows[0]
    walk = model.simulate(g0.state, steps=3, dt=0.02 * _time_unit(model))
    animate(
        walk,
        str(out / f"walk_{first}.gif"),
        fps=20,
        frames=40,
        title=f"{label}: {first} gait, 3 steps",
    )
    plt.close("all")
    print(f"plots written to {out.resolve()}/ (angles_*.png, strobe_*.png, walk_{first}.gif)")
    return 0


def _demo_3d(model: Any, rows: list[tuple[str, Gait]], out: Path) -> int:
    """The 3-D walker's pictures: a strobe on the slope, its angles over a
    few steps, and an animation."""
    import matplotlib.pyplot as plt

    label = describe_model(model)
    first, g0 = rows[0]
    walk = model.simulate(g0.state, steps=3, dt=0.05)
    ax = plot_strobe_3d(walk, frames=9, title=f"{label}: {first} gait, 3 steps")
    ax.figure.savefig(out / f"strobe3d_{first}.png", dpi=FIGURE_DPI)
    plt.close(ax.figure)
    fig, ax = plt.subplots(figsize=(7, 3.5))
    plot_angles_3d(walk, ax=ax, title=f"{label}: heading, bank and pitches")
    fig.tight_layout()
    fig.savefig(out / f"angles3d_{first}.png", dpi=FIGURE_DPI)
    plt.close(fig)
    animate(
        walk, str(out / f"walk3d_{first}.gif"), fps=10, frames=30, title=f"{label}: {first} gait"
    )
    plt.close("all")
    print(
        f"plots written to {out.resolve()}/ (strobe3d_{first}.png, angles3d_{first}.png, "
        f"walk3d_{first}.gif)"
    )
    return 0


def cmd_describe(args: argparse.Namespace) -> int:
    """Write the model's walker description as TOML: to ``--out`` or stdout."""
    model = model_from_args(args)
    describe = getattr(model, "describe", None)
    if isinstance(model, DescribedWalker):
        text = model.to_toml()
    elif callable(describe):
        text = describe().to_toml()
    else:
        raise ValueError(
            f"model: {type(model).__name__} is not a walker of bodies "
            "(describe takes the planar and 3-D presets, their model files and walker files)"
        )
    if args.out is None:
        sys.stdout.write(text)
    else:
        Path(args.out).write_text(text, encoding="utf-8")
        print(f"wrote {args.out} (load with passivewalk.load_model, or --model {args.out})")
    return 0


def parameter_rows(model: Model) -> list[dict[str, Any]]:
    """The walker's parameters as the registry describes them: name, value,
    unit, valid values, default and meaning (``passivewalk params``)."""
    rows = []
    straight = isinstance(model, Walker2D) and not model.kneed
    for name, value in model.params.items():
        if straight and name in ("knee_stop", "lock_knees", "release_swing_knee"):
            continue  # a straight walker has no knees
        tables = type(model).PARAMETER_TABLES
        if name in tables and dataclasses.is_dataclass(value) and not isinstance(value, type):
            shown = "leg" if straight and name == "thigh" else name  # as model files name it
            items = [(f"{shown}.{f.name}", getattr(value, f.name, None)) for f in tables[name]]
            # a leg gives its inertia or its radii of gyration
            skip = ".radii" if getattr(value, "inertia", None) is not None else ".inertia"
            items = [(k, x) for k, x in items if x is not None and not k.endswith(skip)]
        elif value is None:
            continue  # a straight walker's shank
        else:
            items = [(name, value)]
        for path, x in items:
            entry = parameter(model, path)
            rows.append(
                {
                    "name": path,
                    "value": x,
                    "unit": "" if entry is None else quantity_unit(entry.quantity, model),
                    "valid": "" if entry is None else entry.valid_text,
                    "default": None if entry is None else entry.default,
                    "meaning": "" if entry is None else entry.meaning,
                }
            )
    return rows


def _cell(x: Any) -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "true" if x else "false"
    if isinstance(x, float):
        return f"{x:.6g}"
    if isinstance(x, (tuple, list)):
        return "(" + ", ".join(_cell(i) for i in x) + ")"
    return str(x)


def cmd_params(args: argparse.Namespace) -> int:
    """Print the walker's parameters: value, unit, valid values, default and
    meaning (what ``--set NAME=VALUE`` and continuation's ``--param`` take)."""
    model = model_from_args(args)
    rows = parameter_rows(model)
    if args.json:
        print(json.dumps(rows, default=_cell, indent=1))
        return 0
    print(f"{model.title_name()} ({type(model).__name__}, {model_units(model)['system']})")
    heads = ("name", "value", "unit", "valid", "default", "meaning")
    table = [[_cell(r[h]) if h in ("value", "default") else r[h] for h in heads] for r in rows]
    widths = [max(len(h), *(len(t[i]) for t in table)) for i, h in enumerate(heads)]
    for line in [list(heads)] + table:
        print("  ".join(c.ljust(w) for c, w in zip(line, widths, strict=True)).rstrip())
    return 0


def _time_unit(model: Model) -> float:
    unit = getattr(model, "_time_unit", None)
    return float(unit()) if callable(unit) else 1.0


# ----- main ---------------------------------------------------------------------


def build_parser() -> argparse.ArgumentParser:
    p = _Parser(
        prog="passivewalk",
        description="Passive-dynamic walking models: gait cycles, stability, analyses.",
    )
    add_version(p)
    sub = p.add_subparsers(dest="command", required=True, parser_class=_Parser)
    d = sub.add_parser("demo", help="the gait cycles of a walker, with plots and an animation")
    add_model_options(d)
    d.add_argument("--out", default="passivewalk-demo", help="folder for the plots")
    add_version(d)
    d.set_defaults(func=cmd_demo)
    g = sub.add_parser("gait", help="find gait cycles and print their stability")
    add_model_options(g)
    g.add_argument(
        "--gait",
        default=None,
        help="a guess name (see --list-guesses) or a saved gait FILE.json (default: long and "
        "short for simplest, the preset's reference gait, rolling for rimless, else the long "
        "gait from the parameters alone)",
    )
    g.add_argument(
        "--list-guesses", action="store_true", help="print the model's gait guesses that work"
    )
    add_start_options(g)
    g.add_argument("--json", action="store_true", help="machine-readable output")
    g.add_argument("--save", default=None, metavar="DIR", help="also save each gait as JSON here")
    add_version(g)
    g.set_defaults(func=cmd_gait)
    w = sub.add_parser(
        "describe",
        help="write a planar or 3-D walker as a description (a TOML walker file to edit)",
    )
    add_model_options(w)
    w.add_argument("--out", default=None, metavar="FILE.toml", help="the file (default: stdout)")
    add_version(w)
    w.set_defaults(func=cmd_describe)
    pa = sub.add_parser(
        "params",
        help="list the walker's parameters: value, unit, valid values, default, meaning",
    )
    add_model_options(pa)
    pa.add_argument("--json", action="store_true", help="machine-readable output")
    add_version(pa)
    pa.set_defaults(func=cmd_params)
    cli_analysis.add_commands(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    p = build_parser()
    args = p.parse_args(argv)
    try:
        return int(args.func(args))
    except (ValueError, GaitNotFound, RuntimeError, OSError) as exc:
        print(f"passivewalk: error: {exc}", file=sys.stderr)
        return 2
    except KeyboardInterrupt:
        print("passivewalk: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:  # never a traceback on the command line
        print(f"passivewalk: error: {type(exc).__name__}: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
