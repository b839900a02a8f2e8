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
