"""Command line: ``passivewalk demo``, ``gait``, and the analyses ``continue``,
``bifurcate``, ``basin``.

Every subcommand takes ``--model NAME`` (a preset, see ``MODEL_NAMES``) or
``--model FILE.toml`` (a model file, see ``passivewalk.modelfile``), and
``--version``. Errors are one line naming the option, with exit status 2.
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

from ._core import __version__
from .gait import Gait, GaitNotFound, find_gait
from .models import Model, RimlessWheel, Simplest


def _planar(name: str) -> Callable[..., Model]:
    def make(**kw: Any) -> Model:
        from .planar import Walker2D

        return getattr(Walker2D, name)(**kw)  # type: ignore[no-any-return]

    return make


#: preset names the CLI knows (``--model NAME``); each takes ``slope=``
MODEL_NAMES: dict[str, Callable[..., Model]] = {
    "simplest": Simplest,
    "rimless": RimlessWheel,
    "compass": _planar("compass_goswami"),
    "point-foot": _planar("point_foot"),
    "mcgeer-kneed": _planar("mcgeer_kneed"),
    "mcgeer-straight": _planar("mcgeer_straight"),
    "hsu-chen": _planar("hsu_chen_kneed"),
    "garcia-physical": _planar("garcia_physical"),
    "mcgeer-3d": lambda **kw: _walker3d().mcgeer(**kw),
}


def _walker3d() -> Any:
    from .walker3d import Walker3D

    return Walker3D


#: kept for scripts that imported it
PLANAR_PRESETS = {
    "compass": "compass_goswami",
    "mcgeer-kneed": "mcgeer_kneed",
    "hsu-chen": "hsu_chen_kneed",
}


class CliError(ValueError):
    """A bad command-line value: printed as one line naming the option."""


class _DefaultsOnce(argparse.ArgumentDefaultsHelpFormatter):
    """Each option's default in its help, once: not when the help already
    says it (``default: ...``) or the default is None (nothing given)."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        if "default" in text or action.default is None:
            return text
        return super()._get_help_string(action)


class _Parser(argparse.ArgumentParser):
    """argparse with one-line errors (no usage dump) and defaults in the help."""

    def __init__(self, *a: Any, **kw: Any) -> None:
        kw.setdefault("formatter_class", _DefaultsOnce)
        super().__init__(*a, **kw)

    def error(self, message: str) -> NoReturn:
        self.exit(2, f"{self.prog}: error: {message} (see --help)\n")


def _int_at_least(text: str, low: int, what: str) -> int:
    try:
        n = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a {what} integer, got {text!r}") from None
    if n < low:
        raise argparse.ArgumentTypeError(f"must be a {what} integer, got {text!r}")
    return n


def positive_int(text: str) -> int:
    return _int_at_least(text, 1, "positive")


def non_negative_int(text: str) -> int:
    return _int_at_least(text, 0, "non-negative")


def positive_float(text: str) -> float:
    x = finite_float(text)
    if x <= 0:
        raise argparse.ArgumentTypeError(f"must be positive, got {text!r}")
    return x


def check_size(option: str, *dims: int) -> None:
    """A one-line error naming ``option`` when a result of ``dims`` entries
    would not fit in memory (checked before anything is computed)."""
    from ._validate import check_size as size

    try:
        size(option, *dims)
    except ValueError as exc:
        raise CliError(str(exc)) from None


def finite_float(text: str) -> float:
    try:
        x = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"must be a number, got {text!r}") from None
    if not math.isfinite(x):
        raise argparse.ArgumentTypeError(f"must be finite, got {text!r}")
    return x


# ----- models and their guesses ---------------------------------------------------


def model_from_args(args: argparse.Namespace) -> Model:
    """The walker ``--model`` names (a preset or a .toml file), at ``--slope``."""
    name = str(args.model)
    slope = getattr(args, "slope", None)
    try:
        if name.lower().endswith(".toml") or (name not in MODEL_NAMES and Path(name).is_file()):
            from .modelfile import load_model

            model = load_model(name)
            if slope is not None:
                model = model.replace(slope=slope)
            half = getattr(args, "half_angle", None)
            if half is not None:
                if not isinstance(model, RimlessWheel):
                    raise CliError(
                        f"--half-angle: applies to the rimless wheel only, not {model!r}"
                    )
                model = model.replace(half_angle=half)
            return model
        make = MODEL_NAMES.get(name)
        if make is None:
            raise CliError(
                f"--model: unknown model {name!r}; one of {', '.join(MODEL_NAMES)} or a FILE.toml"
            )
        kw: dict[str, Any] = {}
        if slope is not None:
            kw["slope"] = slope
        elif name == "simplest":
            kw["slope"] = 0.009
        half = getattr(args, "half_angle", None)
        if name == "rimless":
            kw["half_angle"] = math.pi / 8 if half is None else half
        elif half is not None:
            raise CliError(f"--half-angle: applies to the rimless wheel only, not to {name!r}")
        return make(**kw)
    except CliError:
        raise
    except (ValueError, TypeError) as exc:
        text = str(exc)
        for param, option in (("slope: ", "--slope: "), ("half_angle: ", "--half-angle: ")):
            if text.startswith(param) and getattr(args, param[:-2], None) is not None:
                raise CliError(option + text[len(param) :]) from None
        raise CliError(f"--model: {text}") from None


def guesses(model: Model) -> list[str]:
    """The named gait guesses ``model.guess`` (and ``find_gait``) understand."""
    if isinstance(model, RimlessWheel):
        return ["rolling"]
    names = ["long", "short"]
    if getattr(model, "reference_gait", None) is not None:
        names.insert(0, "reference")
    return names


def working_guesses(model: Model) -> list[str]:
    """The guesses from which ``find_gait`` finds a gait of ``model`` (what
    ``--list-guesses`` offers)."""
    out = []
    for name in guesses(model):
        try:
            find_gait(model, name)
        except GaitNotFound:
            continue
        out.append(name)
    return out


def default_gaits(model: Model) -> list[str]:
    """What ``passivewalk gait`` finds when no ``--gait`` is given."""
    g = guesses(model)
    if isinstance(model, Simplest):
        return ["long", "short"]
    return g[:1]


def check_guess(model: Model, name: str | None) -> str:
    if name is None:
        return default_gaits(model)[0]
    g = guesses(model)
    if name not in g:
        raise CliError(
            f"--gait: {model!r} has the guesses {', '.join(g)} (or give a saved gait "
            f"FILE.json, or --state); got {name!r}"
        )
    return name


def add_start_options(p: argparse.ArgumentParser, from_file: bool = True) -> None:
    """``--state`` (numbers) and ``--from FILE`` (a saved gait): where the
    gait search starts instead of a named guess."""
    p.add_argument(
        "--state",
        type=finite_float,
        nargs="+",
        default=None,
        metavar="X",
        help="start the gait search from this state: the full section state or its "
        "independent coordinates (order: gait --list-guesses prints it)",
    )
    if from_file:
        p.add_argument(
            "--from",
            dest="gait_file",
            default=None,
            metavar="FILE",
            help="start from a saved gait (gait --save, Gait.save)",
        )


def _saved_gait_state(model: Model, path: str, option: str) -> Any:
    from .io import load

    try:
        g = load(path)
    except (OSError, ValueError) as exc:
        raise CliError(f"{option}: cannot read a saved gait from {path!r} ({exc})") from None
    state = getattr(g, "state", None)
    if not isinstance(g, Gait) or state is None:
        raise CliError(f"{option}: {path!r} holds a {type(g).__name__}, not a saved gait")
    if len(state) != model.dim:
        raise CliError(
            f"{option}: the gait in {path!r} has {len(state)} state entries; "
            f"{model!r} takes {model.dim}"
        )
    return state


def start_of(model: Model, args: argparse.Namespace) -> tuple[str, Any]:
    """(label, guess for find_gait) from ``--state``, ``--from``, ``--gait``
    (a name or a saved gait file), or the model's default."""
    state = getattr(args, "state", None)
    gait_file = getattr(args, "gait_file", None)
    name = getattr(args, "gait", None)
    given = [o for o, x in (("--state", state), ("--from", gait_file), ("--gait", name)) if x]
    if len(given) > 1:
        raise CliError(f"{given[1]}: give only one of {', '.join(given)}")
    if state:
        if len(state) not in (model.dim, model.section_dim):
            raise CliError(
                f"--state: {model!r} takes {model.dim} numbers ({', '.join(model.state_names)}) "
                f"or {model.section_dim} ({', '.join(model.section_names)}); got {len(state)}"
            )
        return "state", list(state)
    if gait_file:
        return "saved", _saved_gait_state(model, gait_file, "--from")
    if name and (name.endswith((".json", ".npz")) or Path(name).is_file()):
        return "saved", _saved_gait_state(model, name, "--gait")
    label = check_guess(model, name)
    return label, label


def out_dir(path: str, option: str = "--out") -> Path:
    """An output folder that exists and is writable, or a one-line error."""
    p = Path(path)
    try:
        p.mkdir(parents=True, exist_ok=True)
        probe = p / ".passivewalk-write-test"
        probe.write_text("")
        probe.unlink()
    except OSError as exc:
        raise CliError(f"{option}: cannot write to {path!r} ({exc.strerror or exc})") from None
    return p


def add_model_options(p: argparse.ArgumentParser, slope_help: str | None = None) -> None:
    p.add_argument(
        "--model",
        default="simplest",
        metavar="NAME|FILE.toml",
        help=f"the walker: one of {', '.join(MODEL_NAMES)}, or a model file",
    )
    p.add_argument(
        "--slope",
        type=finite_float,
        default=None,
        help=slope_help
        or "slope angle in radians (default: 0.009 for simplest, the preset's own otherwise)",
    )
    p.add_argument(
        "--half-angle",
        type=finite_float,
        default=None,
        help="rimless wheel only: spoke half-angle in radians (default: pi/8)",
    )


def add_version(p: argparse.ArgumentParser) -> None:
    p.add_argument("--version", action="version", version=f"passivewalk {__version__}")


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
        from .io import gait_units, header, json_safe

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

    from .plotting import FIGURE_DPI, animate, describe_model, plot_angles, plot_strobe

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
    from .walker3d import Walker3D

    if isinstance(model, Walker3D):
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

    from .plotting import FIGURE_DPI, animate, describe_model
    from .plotting3d import plot_angles_3d, plot_strobe_3d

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
    from . import cli_analysis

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
