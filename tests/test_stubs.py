"""The type stubs of the extension module describe the module as built: the
same functions and classes, and the same methods on each class."""

from __future__ import annotations

import ast
import inspect
from pathlib import Path

import passivewalk._core as core

STUB = Path(__file__).resolve().parent.parent / "python" / "passivewalk" / "_core.pyi"


def _stub() -> tuple[set[str], dict[str, set[str]]]:
    tree = ast.parse(STUB.read_text())
    names: set[str] = set()
    classes: dict[str, set[str]] = {}
    for node in tree.body:
        if isinstance(node, ast.ClassDef):
            classes[node.name] = {
                n.name for n in node.body if isinstance(n, ast.FunctionDef | ast.AsyncFunctionDef)
            }
            names.add(node.name)
        elif isinstance(node, ast.FunctionDef):
            names.add(node.name)
        elif isinstance(node, ast.AnnAssign) and isinstance(node.target, ast.Name):
            names.add(node.target.id)
        elif isinstance(node, ast.Assign):
            names.update(t.id for t in node.targets if isinstance(t, ast.Name))
    return names, classes


def test_the_stub_lists_what_the_module_has():
    names, classes = _stub()
    built = {n for n in dir(core) if not n.startswith("_")} | {"__version__"}
    assert names - built == set(), f"in the stub but not in the module: {sorted(names - built)}"
    public = {n for n in built - {"__version__"} if not inspect.ismodule(getattr(core, n))}
    assert public - names == set(), f"in the module but not in the stub: {sorted(public - names)}"
    for cls, methods in classes.items():
        obj = getattr(core, cls)
        have = {n for n in dir(obj) if not n.startswith("_")}
        if issubclass(obj, BaseException):
            continue
        assert methods - have == set(), f"{cls}: stub methods missing: {sorted(methods - have)}"
        assert have - methods == set(), f"{cls}: methods without a stub: {sorted(have - methods)}"
