"""MkDocs hook: the gallery.

At build time every ``docs/gallery/*.py`` script runs (matplotlib, Agg); its
figures are saved as PNGs and a page ``gallery/<script>.md`` is generated
with the script's docstring as text, its code, what it printed and its
figures. ``gallery/index.md`` lists the pages. A script that fails fails the
build. Nothing is written into docs/: the pages and figures exist only in
the built site.
"""

from __future__ import annotations

import ast
import contextlib
import io
import runpy
import time
from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from mkdocs.structure.files import File, Files  # noqa: E402

GALLERY = "gallery"
DPI = 100


def _split(source: str, name: str) -> tuple[str, str, str]:
    """(title, text, code without the docstring) of a script."""
    tree = ast.parse(source)
    doc = ast.get_docstring(tree) or name
    title, _, text = doc.partition("\n")
    code = source
    first = tree.body[0] if tree.body else None
    if isinstance(first, ast.Expr) and isinstance(getattr(first, "value", None), ast.Constant):
        code = "\n".join(source.splitlines()[first.end_lineno :]).strip("\n")
    return title.strip(), text.strip(), code


def _run(script: Path) -> tuple[str, list[bytes], float]:
    plt.close("all")
    out = io.StringIO()
    t0 = time.perf_counter()
    with contextlib.redirect_stdout(out):
        runpy.run_path(str(script), run_name="__gallery__")
    seconds = time.perf_counter() - t0
    images = []
    for num in plt.get_fignums():
        fig = plt.figure(num)
        buf = io.BytesIO()
        fig.savefig(buf, format="png", dpi=DPI, bbox_inches="tight")
        images.append(buf.getvalue())
    plt.close("all")
    return out.getvalue(), images, seconds


def on_files(files: Files, config: Any) -> Files:
    docs = Path(config["docs_dir"])
    scripts = sorted((docs / GALLERY).glob("*.py"))
    rows = []
    for script in scripts:
        title, text, code = _split(script.read_text(encoding="utf-8"), script.stem)
        printed, images, seconds = _run(script)
        parts = [f"# {title}", "", text, "", "```python", code, "```", ""]
        if printed.strip():
            parts += ["Output:", "", "```text", printed.rstrip(), "```", ""]
        for i, png in enumerate(images, 1):
            uri = f"{GALLERY}/{script.stem}_{i}.png"
            files.append(File.generated(config, uri, content=png))
            parts += [f"![{title}, figure {i}]({script.stem}_{i}.png)", ""]
        parts += [
            f"*Ran in {seconds:.1f} s at build time; the script is "
            f"[{script.name}]({script.name}).*",
            "",
        ]
        files.append(
            File.generated(config, f"{GALLERY}/{script.stem}.md", content="\n".join(parts))
        )
        rows.append((script.stem, title, text.split("\n\n")[0].replace("\n", " ")))
    index = [
        "# Gallery",
        "",
        "Each page runs its script when the documentation is built and shows its",
        "code, its output and its figures: the thesis's figures regenerated from",
        "the API.",
        "",
    ]
    for stem, title, summary in rows:
        index += [f"- [{title}]({stem}.md): {summary}", ""]
    files.append(File.generated(config, f"{GALLERY}/index.md", content="\n".join(index)))
    return files
