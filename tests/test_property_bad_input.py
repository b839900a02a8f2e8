"""Property-based bad input (Hypothesis): whatever is passed where a number,
a count, a tolerance or a state goes, the public API answers with a
ValueError or TypeError naming the argument, and the command line with one
line naming the option and exit status 2; never an abort, a hang, an
overflow or a silently converted value. Bounded: a few dozen examples per
property, well under a minute in all."""

from __future__ import annotations

import copy
import math

import pytest

hypothesis = pytest.importorskip("hypothesis")
from hypothesis import HealthCheck, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

import passivewalk as pw  # noqa: E402
from passivewalk import cli  # noqa: E402

SETTINGS = settings(
    max_examples=40,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture],
    derandomize=True,
    database=None,
)

WALKER = pw.Simplest(0.009)
GAIT = pw.find_gait(WALKER, "long")

#: never a real number: what numpy or float() would convert silently
not_real = st.one_of(
    st.booleans(),
    st.complex_numbers(allow_nan=False, allow_infinity=False).filter(lambda z: z.imag != 0),
    st.complex_numbers(max_magnitude=1.0),
    st.text(max_size=6),
    st.just(b"1"),
    st.none(),
    st.lists(st.floats(), min_size=2, max_size=3),
    st.dictionaries(st.text(max_size=2), st.integers(), max_size=2),
)
not_finite = st.sampled_from([math.nan, math.inf, -math.inf])
#: a count that is not a count of a size that fits in memory
bad_count = st.one_of(
    st.integers(max_value=0),
    st.integers(min_value=10**13, max_value=2**200),
    st.floats(allow_nan=True),
    not_real,
)
#: a tolerance outside [1e-15, 1e-3]
bad_tolerance = st.one_of(
    st.floats(max_value=9.9e-16),
    st.floats(min_value=1.01e-3),
    not_finite,
    not_real,
)


def _names(exc, name):
    assert name in str(exc), f"{type(exc).__name__}({exc!s}) does not name {name}"


def _refused(call, name):
    try:
        result = call()
    except (ValueError, TypeError) as exc:
        _names(exc, name)
    else:
        raise AssertionError(f"{name}: accepted, gave {result!r}")


@SETTINGS
@given(
    bad=st.one_of(not_real, not_finite, st.floats(min_value=1.5708), st.floats(max_value=-1.5708))
)
def test_slope(bad):
    _refused(lambda: pw.Simplest(bad), "slope")
    _refused(lambda: pw.RimlessWheel(bad), "slope")


@SETTINGS
@given(bad=st.one_of(not_real, not_finite))
def test_real_parameters(bad):
    _refused(lambda: pw.Simplest(0.009, impulse=bad), "impulse")
    _refused(lambda: pw.RimlessWheel(0.1, half_angle=bad), "half_angle")
    _refused(lambda: pw.RimlessWheel(0.1, gyration=bad), "gyration")
    _refused(lambda: pw.Segment(mass=bad, gyration=0.1, length=1.0, com=0.5), "mass")


@SETTINGS
@given(
    bad=st.one_of(
        not_real,
        not_finite,
        st.floats(max_value=-1e-300),
        st.floats(min_value=1e155, allow_infinity=False),
    )
)
def test_gyration(bad):
    _refused(lambda: pw.RimlessWheel(0.1, gyration=bad), "gyration")


@SETTINGS
@given(bad=bad_tolerance, which=st.sampled_from(["rtol", "atol"]))
def test_tolerances(bad, which):
    _refused(lambda: WALKER.stride(GAIT.state, **{which: bad}), which)
    _refused(lambda: WALKER.strides(GAIT.state[None, :], **{which: bad}), which)
    _refused(lambda: WALKER.simulate(GAIT.state, **{which: bad}), which)
    _refused(lambda: pw.poincare_section(WALKER, GAIT.state, 2, **{which: bad}), which)


@SETTINGS
@given(
    bad=st.one_of(st.floats(max_value=9.9e-16), st.floats(min_value=1.01e-2), not_finite, not_real)
)
def test_newton_tolerance(bad):
    _refused(lambda: pw.find_gait(WALKER, "long", tol=bad), "tol")


@SETTINGS
@given(bad=bad_count)
def test_counts(bad):
    _refused(lambda: WALKER.simulate(GAIT.state, steps=bad), "steps")
    _refused(lambda: pw.poincare_section(WALKER, GAIT.state, bad), "n")
    _refused(
        lambda: pw.bifurcation_diagram(WALKER, "slope", [0.009], 1, bad, x0=GAIT.state), "keep"
    )
    if bad is not None:  # threads=None: the engine's own pool
        _refused(lambda: WALKER.strides(GAIT.state[None, :], threads=bad), "threads")


@SETTINGS
@given(
    bad=st.one_of(
        bad_count,
        st.tuples(st.integers(1, 3), st.integers(1, 3), st.integers(1, 3)),
        st.tuples(st.integers(min_value=10**7), st.integers(min_value=10**7)),
        st.tuples(st.floats(), st.integers(1, 3)),
    )
)
def test_basin_resolution(bad):
    _refused(
        lambda: pw.basin(WALKER, GAIT, ranges=((0.19, 0.2), (-0.2, -0.19)), resolution=bad),
        "resolution",
    )


@SETTINGS
@given(
    bad=st.one_of(
        not_real,
        st.lists(st.floats(), min_size=0, max_size=3),
        st.lists(st.floats(), min_size=5, max_size=6),
        st.lists(not_finite, min_size=4, max_size=4),
        st.lists(st.complex_numbers(min_magnitude=1e-3), min_size=4, max_size=4),
    )
)
def test_states(bad):
    _refused(lambda: WALKER.stride(bad), "x")
    _refused(lambda: WALKER.simulate(bad), "x")
    _refused(lambda: pw.poincare_section(WALKER, bad, 2), "x0")


@SETTINGS
@given(bad=st.one_of(not_real, st.integers(max_value=-1), st.integers(min_value=1), st.floats()))
def test_modes(bad):
    x = WALKER.internal_state(GAIT.state)
    _refused(lambda: WALKER.energy(x, bad), "mode")
    _refused(lambda: WALKER.rhs(x, bad), "mode")


def _cli_refuses(argv, option, capsys):
    try:
        status = cli.main(argv)
    except SystemExit as exc:  # argparse's own errors
        status = exc.code
    err = capsys.readouterr().err.strip()
    assert status == 2, (argv, status, err)
    assert "\n" not in err and option in err, (argv, err)


cli_bad_count = st.one_of(
    st.integers(max_value=0).map(str),
    st.integers(min_value=10**9, max_value=10**40).map(str),
    st.sampled_from(["1e12", "nan", "inf", "", "x", "1.5", "0x10"]),
)


@SETTINGS
@given(
    option=st.sampled_from(
        [
            ("bifurcate", "--keep"),
            ("bifurcate", "--values"),
            ("basin", "--resolution"),
            ("basin", "--strides"),
        ]
    ),
    value=cli_bad_count,
)
def test_cli_counts(option, value, capsys, tmp_path):
    command, flag = option
    _cli_refuses([command, flag, value, "--out", str(tmp_path)], flag, capsys)


cli_not_finite = st.sampled_from(["nan", "inf", "-inf", "x", "", "1,5"])


@SETTINGS
@given(
    value=st.one_of(
        cli_not_finite,
        st.floats(min_value=1.5708, max_value=1e300).map(repr),
        st.floats(min_value=-1e300, max_value=-1.5708).map(repr),
    )
)
def test_cli_slope(value, capsys, tmp_path):
    _cli_refuses(["basin", "--slope", value, "--out", str(tmp_path)], "--slope", capsys)


@SETTINGS
@given(value=st.one_of(cli_not_finite, st.floats(max_value=0.0, allow_nan=False).map(repr)))
def test_cli_dask_timeout(value, capsys, tmp_path):
    argv = ["basin", "--dask-timeout", value, "--out", str(tmp_path)]
    _cli_refuses(argv, "--dask-timeout", capsys)


# ----- walker descriptions -------------------------------------------------------

#: a planar (kneed) and a 3-D description to change
DESCRIPTIONS = {
    "kneed": pw.Walker2D.mcgeer_kneed().describe().description,
    "3d": pw.Walker3D.mcgeer().describe().description,
}


def _leaf_paths(node, prefix=()):
    """Every (path, value) of a description's tree, lists by index."""
    if isinstance(node, dict):
        for k, val in node.items():
            yield from _leaf_paths(val, (*prefix, k))
    elif isinstance(node, list):
        for i, val in enumerate(node):
            yield from _leaf_paths(val, (*prefix, i))
    yield prefix, node


PATHS = [(k, p) for k, d in DESCRIPTIONS.items() for p, _ in _leaf_paths(d) if p]

#: anything a file or a program might put in a field
any_value = st.one_of(
    st.floats(),
    st.integers(min_value=-(2**70), max_value=2**70),
    st.booleans(),
    st.text(max_size=8),
    st.none(),
    st.lists(st.floats(allow_nan=False), max_size=4),
    st.dictionaries(st.text(max_size=4), st.integers(), max_size=2),
)


@SETTINGS
@given(where=st.sampled_from(PATHS), value=any_value, drop=st.booleans())
def test_a_changed_description_is_a_walker_or_a_value_error(where, value, drop):
    """One field of a valid description changed to anything, or removed:
    either a walker that strides (a result with a status) or a ValueError
    naming where; never a panic, an EngineError or a silent NaN."""
    base, path = where
    d = copy.deepcopy(DESCRIPTIONS[base])
    node = d
    for key in path[:-1]:
        node = node[key]
    if drop and isinstance(node, dict):
        del node[path[-1]]
    else:
        node[path[-1]] = value
    try:
        walker = pw.DescribedWalker(d)
    except ValueError as exc:
        text = str(exc)
        assert text and ":" in text  # "where: what"
        return
    try:
        x = walker.guess("reference" if walker.reference_gait else "long")
    except ValueError as exc:
        assert str(exc).startswith(("gait:", "slope:"))  # no such state, said so
        return
    step = walker.stride(x)
    assert step.status in ("ok", "fell")
