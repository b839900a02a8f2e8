"""The registry of parameters (``passivewalk.params``): every kind lists its
constructor's parameters with their defaults; the constructors check what
the registry says; the model files' comments, plot labels and titles, the
command line's listing and ``--set`` read it."""

from __future__ import annotations

import dataclasses
import inspect
import json

import pytest

import passivewalk as pw
from passivewalk import cli
from passivewalk.params import QUANTITIES, Parameter, gait_range, parameter
from passivewalk.plotstyle import describe_model, param_label
from passivewalk.units import quantity_unit

KINDS = [pw.Simplest, pw.RimlessWheel, pw.Walker2D, pw.Walker3D]
# the arguments that are objects or labels, not registry numbers
NOT_NUMBERS = {"self", "thigh", "shank", "leg", "reference_gait", "source"}


@pytest.mark.parametrize("cls", KINDS, ids=lambda c: c.__name__)
def test_the_registry_is_the_constructors_parameters_and_defaults(cls: type) -> None:
    sig = inspect.signature(cls.__init__)
    args = {n: p.default for n, p in sig.parameters.items() if n not in NOT_NUMBERS}
    entries = {p.name: p for p in cls.PARAMETERS}
    assert set(entries) == set(args)
    for name, default in args.items():
        expected = None if default is inspect.Parameter.empty else default
        assert entries[name].default == expected, name


@pytest.mark.parametrize("cls", [pw.Segment, pw.Leg3D], ids=lambda c: c.__name__)
def test_the_registry_lists_the_tables_fields(cls: type) -> None:
    owner = pw.Walker2D if cls is pw.Segment else pw.Walker3D
    table = next(iter(owner.PARAMETER_TABLES.values()))
    fields = [f.name for f in dataclasses.fields(cls)]
    assert [p.name for p in table] == fields


BAD = {"non-negative": -1.0, "positive": 0.0, "slope": 2.0, "switch": 1, "count": 0}


@pytest.mark.parametrize(
    "model",
    [pw.Simplest(), pw.RimlessWheel(), pw.Walker2D.mcgeer_kneed(), pw.Walker3D.mcgeer()],
    ids=lambda m: type(m).__name__,
)
def test_the_constructors_check_what_the_registry_says(model: pw.Model) -> None:
    checked = 0
    for entry in type(model).PARAMETERS:
        if entry.valid not in BAD:
            continue
        with pytest.raises(ValueError, match=f"^{entry.name}: "):
            model.replace(**{entry.name: BAD[entry.valid]})
        checked += 1
    assert checked >= 2
    # a segment's field too
    if isinstance(model, pw.Walker2D):
        with pytest.raises(ValueError, match="mass"):
            model.replace(**{"thigh.mass": -1.0})


def test_model_file_comments_are_the_registrys_unit_and_meaning() -> None:
    w = pw.Walker2D.garcia_physical()  # SI
    lines = {ln.split(" = ")[0]: ln for ln in w.to_toml().splitlines() if " = " in ln}
    assert lines["hip_stiffness"].endswith("# N m per rad, hip spring")
    assert lines["gravity"].endswith("# m/s^2")
    n = pw.Walker2D.mcgeer_kneed()  # nondimensional
    text = n.to_toml()
    assert "# M g l per rad, hip spring" in text
    assert "# l, radius of gyration about the centre of mass" in text
    assert "# hold both knees at the stop all step" in text


def test_labels_and_titles_read_the_registry() -> None:
    w = pw.Walker2D.garcia_physical()
    assert param_label(w, "hip_stiffness") == "hip_stiffness [N m / rad]"
    assert param_label(w, "thigh.com") == "thigh.com [m]"
    assert param_label(w, "lock_knees") == "lock_knees"
    d = pw.load_model("examples/walkers/compass.toml")
    assert param_label(d, "bodies.swing_leg.mass") == "bodies.swing_leg.mass [kg]"
    # titles: always-shown parameters, others only off their defaults
    assert describe_model(pw.Simplest()) == "simplest walker, slope 0.009"
    assert describe_model(pw.Simplest(swings=2)) == "simplest walker, slope 0.009, 2 swings"
    assert describe_model(pw.RimlessWheel(gyration=0.5)).endswith("hub gyration 0.5")
    assert describe_model(pw.Simplest(), "slope", [0.01, 0.02]).endswith("slope 0.01 to 0.02")
    assert describe_model(pw.Walker3D.mcgeer()) == (
        "3-D walker, slope 0.032, hip spacing 0.15, foot radius 0.3"
    )


def test_gait_ranges_are_registry_entries() -> None:
    assert gait_range(pw.Simplest(), "slope") == (0.0, 0.0195)
    assert gait_range(pw.Walker2D.mcgeer_kneed(), "hip_mass") is None


def test_a_parameter_names_a_known_quantity_and_check() -> None:
    with pytest.raises(ValueError, match="quantity"):
        Parameter("x", "speed")
    with pytest.raises(ValueError, match="valid"):
        Parameter("x", "length", valid="small")
    for cls in KINDS + [pw.DescribedWalker]:
        for entry in cls.PARAMETERS:
            assert entry.quantity in QUANTITIES
            assert quantity_unit(entry.quantity, None) or entry.quantity in ("count", "switch")
    assert parameter(pw.Walker2D, "thigh.nothing") is None


def test_the_command_line_lists_and_sets_parameters(capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["params", "--model", "garcia-physical", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["hip_stiffness"]["unit"] == "N m per rad"
    assert rows["shank.com_offset"]["value"] == -0.025
    assert rows["slope"]["valid"] == "(-pi/2, pi/2)"
    assert cli.main(["params", "--model", "compass", "--set", "hip_mass=4", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["hip_mass"]["value"] == 4.0
    assert cli.main(["params", "--model", "simplest", "--set", "swings=2"]) == 0
    out = capsys.readouterr().out
    assert "swings" in out and "heelstrike at the n-th crossing" in out
    for bad, message in (
        ("hip_mass=-1", "--set hip_mass: hip_mass: must be non-negative"),
        ("hip_mas=1", "--set hip_mas: param: unknown parameter"),
        ("lock_knees=maybe", "--set lock_knees: must be true or false"),
        ("hip_mass", "--set: expected NAME=VALUE"),
    ):
        assert cli.main(["params", "--model", "compass", "--set", bad]) == 2
        assert message in capsys.readouterr().err


def test_a_straight_walkers_leg_is_listed_and_set_as_its_file_names_it(capsys) -> None:
    assert cli.main(["params", "--model", "compass", "--set", "leg.mass=4", "--json"]) == 0
    rows = {r["name"]: r for r in json.loads(capsys.readouterr().out)}
    assert rows["leg.mass"]["value"] == 4.0 and "thigh.mass" not in rows
    assert "knee_stop" not in rows and "lock_knees" not in rows
    assert cli.main(["params", "--model", "simplest", "--set", "swings=2.5"]) == 2
    assert "--set swings: must be an integer" in capsys.readouterr().err
    # a label without its model: the units of the first kind listing it
    assert param_label(None, "slope") == "slope [rad]"
