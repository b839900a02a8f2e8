"""What every subcommand of the command line shares: the models it knows
(``MODEL_NAMES``), the options for a model and a start, the argument types,
and the one-line errors (``CliError``)."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from pathlib import Path
from typing import Any, NoReturn

from ._core import __version__
from ._validate import check_size as size
from .described import rimless_wheel_3d
from .files import load
from .gait import Gait, GaitNotFound, find_gait
from .modelfile import load_model
from .models import Model, RimlessWheel, Simplest
from .params import parameter
from .planar import Walker2D
from .walker3d import Walker3D


def _planar(name: str) -> Callable[..., Model]:
    def make(**kw: Any) -> Model:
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
    "rimless-3d": rimless_wheel_3d,
}


def _walker3d() -> Any:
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


def model_from_args(args: argparse.Namespace) -> Model:
    """The walker ``--model`` names (a preset or a .toml file), at ``--slope``,
    with the parameters ``--set NAME=VALUE`` changes."""
    model = _named_model(args)
    for text in getattr(args, "set", None) or ():
        model = set_parameter(model, text)
    return model


def set_parameter(model: Model, text: str) -> Model:
    """``model`` with one parameter changed by ``NAME=VALUE`` (``--set``):
    a switch takes true or false, a count an integer, others a number; the
    name is any of ``passivewalk params``'s (``thigh.mass``, a described
    walker's path)."""
    name, eq, raw = text.partition("=")
    name, raw = name.strip(), raw.strip()
    if not eq or not name or not raw:
        raise CliError(f"--set: expected NAME=VALUE, got {text!r}")
    entry = parameter(model, name)
    value: Any
    try:
        if entry is not None and entry.quantity == "switch":
            if raw.lower() not in ("true", "false"):
                raise ValueError(f"must be true or false, got {raw!r}")
            value = raw.lower() == "true"
        elif entry is not None and entry.quantity == "count":
            if not raw.lstrip("+-").isdigit():
                raise ValueError(f"must be an integer, got {raw!r}")
            value = int(raw)
        else:
            value = finite_float(raw)
    except (ValueError, argparse.ArgumentTypeError) as exc:
        raise CliError(f"--set {name}: {exc}") from None
    try:
        return model.replace(**{name: value})
    except (ValueError, TypeError) as exc:
        raise CliError(f"--set {name}: {exc}") from None


def _named_model(args: argparse.Namespace) -> Model:
    name = str(args.model)
    slope = getattr(args, "slope", None)
    try:
        if name.lower().endswith(".toml") or (name not in MODEL_NAMES and Path(name).is_file()):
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
    p.add_argument(
        "--set",
        action="append",
        default=None,
        metavar="NAME=VALUE",
        help="change a parameter (repeatable; passivewalk params lists them)",
    )


def add_version(p: argparse.ArgumentParser) -> None:
    p.add_argument("--version", action="version", version=f"passivewalk {__version__}")
