"""One state-naming convention: a rate is named after its angle, ``<angle>_rate``.

And, for one release, the previous release's names (``theta_dot``,
``rate_stance``, ``pitch_rate_stance``, ...) still work wherever a user
gives a state entry by name, with a DeprecationWarning naming the new one;
files written by the previous release still load."""

import json
import warnings

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import names, plotting


def _models():
    return [
        pw.Simplest(0.009),
        pw.RimlessWheel(0.1),
        pw.Walker2D.compass_goswami(),
        pw.Walker2D.mcgeer_kneed(),
        pw.Walker2D.garcia_tuned(release_swing_knee=True),
        pw.Walker3D.mcgeer(),
    ]


MODELS = _models()
IDS = [getattr(m, "source", "") or repr(m) for m in MODELS]


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_every_rate_is_named_after_its_angle(model):
    for kind in ("state_names", "section_names", "internal_names"):
        entries = getattr(model, kind)
        assert len(set(entries)) == len(entries), kind
        for name in entries:
            what, unit = plotting.state_quantity(model, name)
            is_rate = unit.startswith("rad /")
            assert is_rate == name.endswith("_rate"), (kind, name, unit)
            # no other spelling of a rate is left
            assert not name.endswith("_dot") and not name.startswith("rate")
            assert "_rate_" not in name, (kind, name)
            if is_rate:
                # its angle is an entry of the internal state
                assert name[: -len("_rate")] in model.internal_names, (kind, name)
    assert set(model.section_names) <= set(model.state_names)


@pytest.mark.parametrize("model", MODELS, ids=IDS)
def test_the_new_names_reach_the_tables_and_the_labels(model):
    pd = pytest.importorskip("pandas")
    has_reference = getattr(model, "reference_gait", None) is not None
    x0 = model.guess("reference") if has_reference else model.guess()
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)  # the package uses no old name
        traj = model.simulate(x0, steps=1, dt=0.1)
        df = traj.to_dataframe()
        assert isinstance(df, pd.DataFrame)
        assert list(df.columns) == ["time", "mode", *model.internal_names]
        for name in model.internal_names:
            assert plotting.state_label(model, name).startswith(f"{name} [")
    assert not set(df.columns) & set(names.renamed(model))


def test_the_chosen_names():
    assert pw.Simplest().state_names == ("theta", "theta_rate", "phi", "phi_rate")
    assert pw.Simplest().section_names == ("theta", "theta_rate")
    assert pw.RimlessWheel().state_names == ("theta", "theta_rate")
    w = pw.Walker2D.garcia_tuned(release_swing_knee=True)
    assert w.state_names == (
        "q_stance",
        "q_swing",
        "q_stance_rate",
        "q_swing_rate",
        "q_swing_shank_rate",
    )
    assert pw.Walker2D.mcgeer_kneed().internal_names[3:] == (
        "q_stance_rate",
        "q_swing_rate",
        "q_swing_shank_rate",
    )
    assert pw.Walker3D.mcgeer().state_names[4:] == (
        "heading_rate",
        "bank_rate",
        "pitch_stance_rate",
        "pitch_swing_rate",
    )


def _old_names():
    for model, mid in zip(MODELS, IDS, strict=True):
        for old, new in names.renamed(model).items():
            if new in model.internal_names:
                yield pytest.param(model, old, new, id=f"{mid}-{old}")


@pytest.mark.parametrize("model,old,new", list(_old_names()))
def test_old_names_are_taken_with_a_warning_naming_the_new(model, old, new):
    with pytest.warns(DeprecationWarning, match=f"'{old}'.*use '{new}'") as rec:
        assert plotting.state_quantity(model, old) == plotting.state_quantity(model, new)
    assert rec[0].filename == __file__  # it points at the caller
    with pytest.warns(DeprecationWarning, match=f"use '{new}'"):
        assert plotting.state_label(model, old) == plotting.state_label(model, new)


def test_every_old_name_has_a_new_one_of_its_model():
    every = {type(m).__name__: set(m.internal_names) for m in MODELS}
    assert set(names.RENAMED) == set(every)
    for kind, table in names.RENAMED.items():
        assert set(table.values()) <= every[kind], kind
        assert not set(table) & every[kind], kind


def test_an_unknown_name_is_still_an_error():
    with pytest.raises(ValueError, match="name"):
        plotting.state_quantity(pw.Simplest(), "theta_speed")


def test_old_names_in_a_table(simplest, gaits):
    pd = pytest.importorskip("pandas")
    df = gaits["long"].to_dataframe()
    assert "theta_rate" in df.columns and "theta_dot" not in df.columns
    with pytest.warns(DeprecationWarning, match="column: 'theta_dot'.*use 'theta_rate'") as rec:
        col = df["theta_dot"]
    assert rec[0].filename == __file__
    assert np.array_equal(col.to_numpy(), df["theta_rate"].to_numpy())
    with pytest.warns(DeprecationWarning, match="use 'phi_rate'"):
        assert list(df[["theta", "phi_dot"]].columns) == ["theta", "phi_rate"]
    with pytest.warns(DeprecationWarning, match="use 'theta_rate'"):
        assert df.theta_dot.iloc[0] == df.theta_rate.iloc[0]
    # a new name is no warning, an unknown one still a KeyError
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        df["theta_rate"]
        sub = df[df.theta > 0].copy()
    assert isinstance(sub, pd.DataFrame)
    with pytest.raises(KeyError):
        df["theta_speed"]
    # the old names survive what keeps the frame (a copy, a pickle)
    import pickle

    again = pickle.loads(pickle.dumps(sub))
    with pytest.warns(DeprecationWarning):
        again["theta_dot"]


def test_old_names_as_basin_axes(simplest, gaits):
    box = ((0.19, 0.21), (-0.21, -0.19))
    with pytest.warns(DeprecationWarning, match="axes: 'theta_dot'.*use 'theta_rate'") as rec:
        b = pw.basin(simplest, gaits["long"], ("theta", "theta_dot"), box, (3, 3), 3)
    assert rec[0].filename == __file__
    assert b.axes == ("theta", "theta_rate")


def _to_old_names(obj, table):
    """A description as the previous release wrote it: the same, with the
    old names."""
    back = {new: old for old, new in table.items()}
    if isinstance(obj, dict):
        return {k: _to_old_names(v, table) for k, v in obj.items()}
    if isinstance(obj, list):
        return [_to_old_names(v, table) for v in obj]
    if isinstance(obj, str):
        return back.get(obj, obj)
    return obj


def test_a_file_of_the_previous_release_loads(simplest, gaits, tmp_path):
    box = ((0.19, 0.21), (-0.21, -0.19))
    b = pw.basin(simplest, gaits["long"], ("theta", "theta_rate"), box, (3, 3), 3)
    new = json.loads(b.save(tmp_path / "new.json").read_text())
    old = _to_old_names(new, names.RENAMED["Simplest"])
    # the old layout, by hand: the rates named theta_dot and phi_dot
    assert old["data"]["axes"] == ["theta", "theta_dot"]
    assert old["model"]["state_names"] == ["theta", "theta_dot", "phi", "phi_dot"]
    assert old["model"]["section_names"] == ["theta", "theta_dot"]
    path = tmp_path / "old.json"
    path.write_text(json.dumps(old))
    with pytest.warns(DeprecationWarning, match="axes: 'theta_dot'.*use 'theta_rate'"):
        loaded = pw.load(path)
    assert loaded.axes == ("theta", "theta_rate")
    assert np.array_equal(loaded.codes, b.codes) and loaded == b
    # and it draws with the new names
    pytest.importorskip("matplotlib")
    import matplotlib

    matplotlib.use("Agg")
    ax = plotting.plot_basin(loaded)
    assert ax.get_ylabel().startswith("theta_rate [")
    import matplotlib.pyplot as plt

    plt.close("all")


def test_an_old_gait_file_loads_without_a_word(long_gait_file):
    old, expected = long_gait_file
    with warnings.catch_warnings():
        warnings.simplefilter("error", DeprecationWarning)
        g = pw.load(old)
    assert np.array_equal(g.state, expected.state)
    assert g.model.state_names == ("theta", "theta_rate", "phi", "phi_rate")


@pytest.fixture
def long_gait_file(gaits, tmp_path):
    g = gaits["long"]
    doc = json.loads(g.save(tmp_path / "new.json").read_text())
    old = _to_old_names(doc, names.RENAMED["Simplest"])
    assert old["model"]["state_names"] == ["theta", "theta_dot", "phi", "phi_dot"]
    path = tmp_path / "old.json"
    path.write_text(json.dumps(old))
    return path, g


def test_an_npz_file_of_the_previous_release_loads(simplest, gaits, tmp_path):
    box = ((0.19, 0.21), (-0.21, -0.19))
    b = pw.basin(simplest, gaits["long"], (0, 1), box, (3, 3), 3)
    with np.load(b.save(tmp_path / "new.npz"), allow_pickle=False) as f:
        arrays = {k: f[k] for k in f.files if k != "__meta__"}
        meta = json.loads(str(f["__meta__"]))
    old = _to_old_names(meta, names.RENAMED["Simplest"])
    assert old["data"]["axes"] == ["theta", "theta_dot"]
    np.savez_compressed(tmp_path / "old.npz", __meta__=np.array(json.dumps(old)), **arrays)
    with pytest.warns(DeprecationWarning, match="axes: 'theta_dot'.*use 'theta_rate'"):
        loaded = pw.load(tmp_path / "old.npz")
    assert loaded.axes == ("theta", "theta_rate") and loaded == b
