"""Files: a save is atomic (written beside, then renamed over the old file),
and loading checks everything: the format version, the required fields,
shapes and dtypes; anything malformed is one ValueError naming the file and
the field. Nothing is ever unpickled or evaluated."""

from __future__ import annotations

import json
import os
import pickle
import signal
import subprocess
import sys
import textwrap
import zipfile

import numpy as np
import pytest

import passivewalk as pw
from passivewalk import io


@pytest.fixture(scope="module")
def gait():
    return pw.find_gait(pw.Simplest(0.009), "long")


@pytest.fixture
def saved(gait, tmp_path):
    p = tmp_path / "gait.json"
    gait.save(p)
    return p, json.loads(p.read_text())


def _write(path, doc):
    path.write_text(json.dumps(doc))
    return path


# ----- atomic saves ---------------------------------------------------------------


def test_an_interrupted_save_leaves_the_old_file_and_no_litter(gait, tmp_path, monkeypatch):
    for name in ("g.npz", "g.json"):
        p = tmp_path / name
        gait.save(p)
        before = p.read_bytes()

        def half_then_interrupt(fh, *a, **kw):
            fh.write(b"PK\x03\x04 half a file")
            raise KeyboardInterrupt

        def half_text_then_interrupt(self, text, *a, **kw):
            with open(self, "w") as fh:
                fh.write(text[:10])
            raise KeyboardInterrupt

        def interrupt(*a, **kw):
            raise KeyboardInterrupt

        # interrupted while the file is being written, whichever way it is
        monkeypatch.setattr(np, "savez_compressed", half_then_interrupt)
        monkeypatch.setattr(type(p), "write_text", half_text_then_interrupt)
        monkeypatch.setattr(os, "fsync", interrupt)
        with pytest.raises(KeyboardInterrupt):
            gait.save(p)
        monkeypatch.undo()
        assert p.read_bytes() == before
        left = sorted(x.name for x in tmp_path.iterdir())
        assert left == sorted(n for n in ("g.npz", "g.json") if (tmp_path / n).exists())
        assert pw.load(p).state.tolist() == gait.state.tolist()


KILLED = textwrap.dedent(
    """
    import sys, time
    import numpy as np
    import passivewalk as pw

    path = sys.argv[1]
    real = np.savez_compressed

    def slow(fh, *a, **kw):
        fh.write(b"PK\\x03\\x04" + b"x" * 1000)
        fh.flush()
        print("writing", flush=True)
        time.sleep(60)

    np.savez_compressed = slow
    d = pw.poincare_section(pw.Simplest(0.009), pw.find_gait(pw.Simplest(0.009)).state, 50)
    d.save(path)
    """
)


def test_a_save_killed_while_it_overwrites_leaves_the_old_file(gait, tmp_path):
    p = tmp_path / "big.npz"
    pw.poincare_section(gait.model, gait.state, 20_000).save(p)
    before = p.read_bytes()
    proc = subprocess.Popen(
        [sys.executable, "-c", KILLED, str(p)], stdout=subprocess.PIPE, text=True
    )
    assert proc.stdout is not None
    assert proc.stdout.readline().strip() == "writing"
    proc.send_signal(signal.SIGKILL)
    proc.wait(timeout=30)
    assert p.read_bytes() == before
    assert pw.load(p).states.shape == (20_000, 4)


def test_a_save_keeps_the_permissions_of_a_new_file_ordinary(gait, tmp_path):
    p = tmp_path / "g.json"
    gait.save(p)
    assert p.stat().st_mode & 0o777 not in (0o600, 0)


# ----- loading --------------------------------------------------------------------


def test_the_format_version_is_checked(saved, tmp_path):
    p, doc = saved
    for version, words in ((2, "newer"), (0, "version 0"), ("1", "integer"), (None, "integer")):
        doc["format_version"] = version
        with pytest.raises(ValueError, match=rf"{p.name}.*format_version.*{words}"):
            pw.load(_write(p, doc))


def test_a_wrong_size_state_is_refused(saved):
    p, doc = saved
    st = doc["data"]["state"]
    st["shape"], st["data"] = [3], st["data"][:3]
    with pytest.raises(ValueError, match=rf"{p.name}.*state: must have 4 entries"):
        pw.load(_write(p, doc))


def test_an_array_whose_data_does_not_fit_its_shape_is_refused(saved):
    p, doc = saved
    doc["data"]["state"]["shape"] = [5]
    with pytest.raises(ValueError, match=rf"{p.name}.*state"):
        pw.load(_write(p, doc))


@pytest.mark.parametrize("dtype", ["O", "object", "<U3", "V8", "datetime64[s]", "nonsense"])
def test_non_numeric_dtypes_are_refused(saved, dtype):
    p, doc = saved
    doc["data"]["state"]["dtype"] = dtype
    with pytest.raises(ValueError, match=rf"{p.name}.*state.*dtype"):
        pw.load(_write(p, doc))


def test_an_npz_entry_of_the_wrong_shape_or_dtype_is_refused(gait, tmp_path):
    p = tmp_path / "g.npz"
    gait.save(p)
    with np.load(p) as f:
        entries = {k: f[k] for k in f.files}
    for bad in (np.zeros(3), np.array(["a", "b", "c", "d"])):
        entries["state"] = bad
        np.savez(p, **entries)
        with pytest.raises(ValueError, match=rf"{p.name}.*state"):
            pw.load(p)


def test_an_object_array_is_never_unpickled(gait, tmp_path):
    p = tmp_path / "g.npz"
    gait.save(p)
    with np.load(p) as f:
        entries = {k: f[k] for k in f.files}
    entries["state"] = np.array([object()] * 4, dtype=object)
    np.savez(p, **entries)  # a pickle inside the .npy entry
    with pytest.raises(ValueError, match=p.name):
        pw.load(p)
    with pytest.raises(ValueError, match=p.name):
        pw.read_description(p) if hasattr(pw, "read_description") else io.read_description(p)


def test_missing_required_fields_are_named(saved):
    p, doc = saved
    del doc["data"]["period"]
    with pytest.raises(ValueError, match=rf"{p.name}.*period: missing"):
        pw.load(_write(p, doc))
    _, doc2 = p, json.loads(json.dumps(doc))
    del doc2["data"]
    with pytest.raises(ValueError, match=rf"{p.name}.*data"):
        pw.load(_write(p, doc2))


@pytest.mark.parametrize(
    "field, value",
    [("period", "soon"), ("period", [1, 2]), ("strides", "two"), ("state", 7), ("state", "x")],
)
def test_mistyped_fields_are_named(saved, field, value):
    p, doc = saved
    doc["data"][field] = value
    with pytest.raises(ValueError, match=rf"{p.name}.*{field}"):
        pw.load(_write(p, doc))


def test_a_bad_model_description_is_a_value_error(saved):
    p, doc = saved
    for model in ({"kind": ["Simplest"]}, {"kind": "Simplest"}, {"kind": "Simplest", "params": 3}):
        doc["data"]["model"] = {"__model__": model}
        with pytest.raises(ValueError, match=p.name):
            pw.load(_write(p, doc))


def test_truncated_empty_and_garbage_files_are_value_errors_naming_the_file(gait, tmp_path):
    p = tmp_path / "g.npz"
    gait.save(p)
    data = p.read_bytes()
    q = tmp_path / "g.json"
    gait.save(q)
    text = q.read_bytes()
    for path, content in (
        (p, b""),
        (p, data[: len(data) // 2]),
        (p, data[:30]),
        (p, b"not a zip file"),
        (q, b""),
        (q, text[: len(text) // 2]),
        (q, b"\xff\xfe\x00garbage"),
        (q, b"[" * 100_000),
        (q, b"[]"),
        (q, b'{"format": "passivewalk-result"}'),
    ):
        path.write_bytes(content)
        with pytest.raises(ValueError, match=path.name):
            pw.load(path)


def test_a_zip_without_meta_is_a_value_error(tmp_path):
    p = tmp_path / "x.npz"
    with zipfile.ZipFile(p, "w") as z:
        z.writestr("a.npy", b"junk")
    with pytest.raises(ValueError, match=r"x\.npz.*__meta__"):
        pw.load(p)


def test_load_never_calls_pickle(gait, tmp_path, monkeypatch):
    p = tmp_path / "g.npz"
    gait.save(p)

    def refuse(*a, **kw):
        raise AssertionError("unpickled")

    monkeypatch.setattr(pickle, "loads", refuse)
    monkeypatch.setattr(pickle, "load", refuse)
    assert pw.load(p).state.tolist() == gait.state.tolist()


def test_a_model_file_without_params_is_refused(tmp_path):
    p = tmp_path / "m.toml"
    p.write_text('kind = "Simplest"\n')
    with pytest.raises(ValueError, match=r"params"):
        pw.load_model(p)
    p.write_text('kind = "Simplest"\nparams = 3\n')
    with pytest.raises(ValueError, match=r"params"):
        pw.load_model(p)
    p.write_text('kind = ["Simplest"]\n[params]\n')
    with pytest.raises(ValueError, match=r"kind"):
        pw.load_model(p)
