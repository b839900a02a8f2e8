"""Bad arguments are refused by name: tolerances outside a sane range,
bools, complex numbers and strings where a real number goes, unknown modes.
Models pickle with every field their constructor took."""

from __future__ import annotations

import pickle
from concurrent.futures import ProcessPoolExecutor

import numpy as np
import pytest

import passivewalk as pw


@pytest.fixture(scope="module")
def walker():
    return pw.Simplest(0.009)


@pytest.fixture(scope="module")
def gait(walker):
    return pw.find_gait(walker, "long")


# ----- pickling -----------------------------------------------------------------


def _presets():
    return [
        pw.Walker2D.compass_goswami(),
        pw.Walker2D.mcgeer_kneed(),
        pw.Walker3D.mcgeer(),
    ]


@pytest.mark.parametrize("model", _presets(), ids=lambda m: type(m).__name__)
def test_pickling_keeps_every_field(model):
    m2 = pickle.loads(pickle.dumps(model))
    assert m2.reference_gait == model.reference_gait and model.reference_gait is not None
    assert m2.source == model.source and model.source
    assert m2.params == model.params


def _reference_period(model):
    return pw.find_gait(model, "reference").period


def test_find_gait_reference_works_in_a_process_pool():
    model = pw.Walker2D.compass_goswami()
    here = _reference_period(model)
    with ProcessPoolExecutor(1) as ex:
        there = ex.submit(_reference_period, model).result(timeout=120)
    assert there == here


# ----- tolerances ---------------------------------------------------------------


@pytest.mark.parametrize("value", [1e300, 0.5, 1.01e-2, 1e-16, 1e-300, 0.0, -1e-10])
def test_tolerances_outside_the_sane_range_are_refused(walker, gait, value):
    x = gait.state
    for call, name in (
        (lambda: walker.stride(x, rtol=value), "rtol"),
        (lambda: walker.stride(x, atol=value), "atol"),
        (lambda: walker.strides(x[None, :], rtol=value), "rtol"),
        (lambda: walker.simulate(x, rtol=value), "rtol"),
        (lambda: walker._engine.stride(x, value, 1e-10), "rtol"),
        (lambda: walker._engine.stride(x, 1e-10, value), "atol"),
        (lambda: pw.find_gait(walker, "long", tol=value), "tol"),
        (lambda: pw.find_gait(walker, "long", rtol=value), "rtol"),
    ):
        with pytest.raises(ValueError, match=rf"^{name}: "):
            call()


def test_a_loose_rtol_no_longer_reports_a_stable_gait_as_fell(walker, gait):
    with pytest.raises(ValueError, match=r"^rtol: must be between"):
        walker.stride(gait.state, rtol=1e300)
    # at 1e-2 the stable gait scuffs: refused; the bounds themselves work
    with pytest.raises(ValueError, match=r"^rtol: must be between"):
        walker.stride(gait.state, rtol=1e-2)
    assert walker.stride(gait.state, rtol=1e-3, atol=1e-3).status == "ok"
    assert walker.stride(gait.state, rtol=1e-15, atol=1e-15).status == "ok"


# ----- types --------------------------------------------------------------------


@pytest.mark.parametrize(
    "bad", [True, False, np.bool_(True), 1 + 0j, np.complex128(1e-10), "1e-10"]
)
def test_tolerances_must_be_real_numbers(walker, gait, bad):
    with pytest.raises(ValueError, match=r"^rtol: "):
        walker.stride(gait.state, rtol=bad)
    with pytest.raises(ValueError, match=r"^rtol: "):
        pw.find_gait(walker, "long", rtol=bad)


@pytest.mark.parametrize("bad", [True, np.bool_(False), 0.01 + 0j, "0.01", b"0.01"])
def test_parameters_must_be_real_numbers(bad):
    with pytest.raises(ValueError, match=r"^slope: "):
        pw.Simplest(bad)
    with pytest.raises(ValueError, match=r"^impulse: "):
        pw.Simplest(0.009, impulse=bad)


@pytest.mark.parametrize("field", ["mass", "gyration", "length", "com", "com_offset"])
def test_segment_fields_must_be_numbers(field):
    kw = dict(mass=1.0, gyration=0.1, length=1.0, com=0.5, com_offset=0.0)
    for bad in ("1", True, 1j):
        with pytest.raises(ValueError, match=rf"^{field}: "):
            pw.Segment(**{**kw, field: bad})
    s = pw.Segment(**{**kw, field: 1})
    assert type(getattr(s, field)) is float


def test_leg3d_fields_must_be_numbers():
    with pytest.raises(ValueError, match=r"^mass: "):
        pw.Leg3D(mass="1")
    with pytest.raises(ValueError, match=r"^radii: "):
        pw.Leg3D(radii=("0.3", 0.3, 0.05))


@pytest.mark.parametrize("bad", ["no", "", 1, 0, None, 1.0])
def test_flags_must_be_bools(bad):
    base = pw.Walker2D.mcgeer_kneed()
    for flag in ("lock_knees", "release_swing_knee"):
        with pytest.raises(ValueError, match=rf"^{flag}: "):
            base.replace(**{flag: bad})


def test_complex_states_are_refused_not_truncated(walker, gait):
    z = gait.state + 1e-3j
    for call in (
        lambda: walker.stride(z),
        lambda: walker.strides(z[None, :]),
        lambda: walker.simulate(z),
        lambda: walker.project(z),
        lambda: walker.energy(z),
        lambda: pw.poincare_section(walker, z, 3),
        lambda: walker.stride(list(z)),
    ):
        with pytest.raises(ValueError, match=r"^(x|X|x0): .*(real|complex)"):
            call()


@pytest.mark.parametrize("bad", [[True, False, True, False], ["0.1", "0", "0", "0"]])
def test_bool_and_string_states_are_refused(walker, bad):
    with pytest.raises(ValueError, match=r"^x: "):
        walker.stride(bad)
    with pytest.raises(ValueError, match=r"^x: "):
        walker.stride(np.array(bad))


# ----- modes --------------------------------------------------------------------


@pytest.mark.parametrize("mode", [-1, 1, 3, 2**70, 1.0, True, "0", None])
def test_unknown_modes_are_refused(walker, gait, mode):
    x = walker.internal_state(gait.state)
    for call in (walker.energy, walker.kinetic_energy, walker.rhs):
        with pytest.raises(ValueError, match=r"^mode: "):
            call(x, mode)


def test_planar_modes(gait):
    w = pw.Walker2D.mcgeer_kneed()
    x = w.internal_state(w.guess("reference"))
    for mode in (0, 1, 2):
        assert np.isfinite(w.energy(x, mode))
    for mode in (3, -1, 10**30):
        with pytest.raises(ValueError, match=r"^mode: "):
            w.energy(x, mode)
        with pytest.raises(ValueError, match=r"^mode: "):
            w.monitors(x, mode)


def test_the_engine_refuses_an_unknown_mode_itself(walker, gait):
    x = walker.internal_state(gait.state)
    with pytest.raises(ValueError, match=r"^mode: "):
        walker._engine.energy(x, 5)


@pytest.mark.parametrize("bad", [True, "10", 1j, -1.0, 0.0, float("nan"), float("inf")])
def test_t_max_must_be_a_positive_number(walker, gait, bad):
    for call in (walker.stride, walker.simulate, lambda x, **kw: walker.strides(x[None, :], **kw)):
        with pytest.raises(ValueError, match=r"^t_max: "):
            call(gait.state, t_max=bad)
