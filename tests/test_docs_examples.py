"""Every ```python block of README.md and docs/**/*.md runs as printed.

Each block runs on its own, in a fresh namespace, so it must define its own
inputs. A block whose info string is ``python cluster`` talks to a dask
scheduler: here it runs against a local cluster (two worker processes), with
the block's scheduler address replaced by the local one. A block whose info
string is ``python no-run`` is shown but not run (none should need it).
"""

from __future__ import annotations

import re
from pathlib import Path

import matplotlib
import pytest

matplotlib.use("Agg")

ROOT = Path(__file__).resolve().parents[1]
FENCE = re.compile(r"^```python([^\n]*)\n(.*?)^```", re.S | re.M)
#: the scheduler address the cluster examples use
EXAMPLE_SCHEDULER = "tcp://scheduler:8786"


def _pages() -> list[Path]:
    pages = [ROOT / "README.md"]
    docs = ROOT / "docs"
    if docs.is_dir():
        pages += sorted(p for p in docs.rglob("*.md") if "gallery" not in p.parts)
    return pages


def _blocks() -> list[tuple[str, str, str]]:
    out = []
    for page in _pages():
        text = page.read_text(encoding="utf-8")
        for m in FENCE.finditer(text):
            info = m.group(1).strip()
            line = text[: m.start()].count("\n") + 1  # the fence's line
            # pad so that a traceback's line numbers are the page's own
            out.append((f"{page.relative_to(ROOT)}:{line}", info, "\n" * line + m.group(2)))
    return out


BLOCKS = _blocks()


def test_there_are_examples():
    # the README has its Use and Gait analyses examples at least
    assert sum(1 for name, _, _ in BLOCKS if name.startswith("README.md")) >= 4


@pytest.fixture(scope="module")
def local_scheduler():
    distributed = pytest.importorskip("dask.distributed")
    cluster = distributed.LocalCluster(
        n_workers=2, processes=True, threads_per_worker=1, dashboard_address=None
    )
    try:
        yield cluster.scheduler_address
    finally:
        cluster.close()


@pytest.mark.parametrize(("where", "info", "code"), BLOCKS, ids=[b[0] for b in BLOCKS])
def test_example_runs(where, info, code, tmp_path, monkeypatch, request):
    import matplotlib.pyplot as plt

    if "no-run" in info.split():
        pytest.skip("shown, not run")
    if "cluster" in info.split():
        assert EXAMPLE_SCHEDULER in code, f"{where}: a cluster block names {EXAMPLE_SCHEDULER}"
        address = request.getfixturevalue("local_scheduler")
        code = code.replace(EXAMPLE_SCHEDULER, address)
    monkeypatch.chdir(tmp_path)  # files an example writes land here
    try:
        exec(compile(code, where.split(":")[0], "exec"), {"__name__": "__docs_example__"})
    finally:
        plt.close("all")


def test_the_api_reference_covers_every_public_name() -> None:
    import passivewalk as pw

    api = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    documented = set(re.findall(r"^::: passivewalk\.([\w.]+)", api, re.M))
    missing = [n for n in pw.__all__ if n not in documented]
    assert not missing, f"docs/api.md lacks {missing}"
    for module in ("plotting", "plotting3d", "design", "homotopy.gait_state"):
        assert module in documented, module


def _api_objects() -> list[tuple[str, object]]:
    """Every public callable docs/api.md renders: each ``::: passivewalk.X``
    (a module: its ``__all__``, else the functions and classes defined in it),
    and the public methods each class defines (not inherited, not properties)."""
    import importlib
    import inspect

    api = (ROOT / "docs" / "api.md").read_text(encoding="utf-8")
    out: list[tuple[str, object]] = []
    for path in re.findall(r"^::: (passivewalk[\w.]*)", api, re.M):
        parts = path.split(".")
        obj: object = None
        for i in range(len(parts), 0, -1):
            try:
                obj = importlib.import_module(".".join(parts[:i]))
            except ImportError:
                continue
            for p in parts[i:]:
                obj = getattr(obj, p)
            break
        if inspect.ismodule(obj):
            names = getattr(obj, "__all__", None) or [
                k
                for k, val in vars(obj).items()
                if (inspect.isfunction(val) or inspect.isclass(val))
                and val.__module__ == obj.__name__
            ]
            members = [(f"{path}.{k}", getattr(obj, k)) for k in names if not k.startswith("_")]
        else:
            members = [(path, obj)]
        for name, member in members:
            if not callable(member):
                continue  # a constant
            out.append((name, member))
            if inspect.isclass(member):
                for k, val in vars(member).items():
                    if k.startswith("_"):
                        continue
                    if isinstance(val, (staticmethod, classmethod)):
                        val = val.__func__
                    if inspect.isfunction(val):
                        out.append((f"{name}.{k}", val))
    return out


def _arguments(obj: object) -> list[str]:
    import inspect

    try:
        sig = inspect.signature(obj)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        return []
    names = list(sig.parameters)
    if names and names[0] in ("self", "cls"):
        names = names[1:]
    return names


def test_every_public_callable_in_the_api_reference_has_numpydoc_sections() -> None:
    """A summary line first; ``Parameters`` when it takes arguments; ``Returns``
    for a function or method that returns something; for a class, its
    arguments (``Parameters``) or its fields (``Attributes``). The engine's
    classes (passivewalk._core) carry the Rust docstrings and are left out."""
    import dataclasses
    import inspect

    problems = []
    for name, obj in _api_objects():
        if getattr(obj, "__module__", "").startswith("passivewalk._core"):
            continue
        doc = inspect.getdoc(obj) or ""
        lines = doc.splitlines()
        if not lines or not lines[0].strip() or (len(lines) > 1 and lines[1].strip()):
            problems.append(f"{name}: no one-line summary first")
        sections = set(re.findall(r"^(\w[\w ]*)\n-{3,}$", doc, re.M))
        args = _arguments(obj)
        if inspect.isclass(obj):
            fields = dataclasses.is_dataclass(obj) or args
            if fields and not sections & {"Parameters", "Attributes"}:
                problems.append(f"{name}: no Parameters or Attributes section")
            continue
        if args and "Parameters" not in sections:
            problems.append(f"{name}: no Parameters section")
        ret = inspect.signature(obj).return_annotation  # type: ignore[arg-type]
        if ret not in (None, "None") and "Returns" not in sections:
            problems.append(f"{name}: no Returns section")
    assert not problems, "\n".join(problems)
