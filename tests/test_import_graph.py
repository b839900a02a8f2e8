"""The package's import graph: one way only, and no import hidden in a function.

Every module of ``python/passivewalk`` is parsed (nothing is imported). An
edge A -> B is an import of module B of the package by module A, at module
level or inside a function or class. Imports under ``if TYPE_CHECKING:`` are
for annotations only (they never run) and are no edges. The checks:

- no import of the package's own modules inside a function or a class: an
  import that waits for a call is how an import circle is hidden;
- the graph of the package's modules has no circle;
- an import of a third-party module inside a function is only of an optional
  or heavy dependency named in ``LAZY_THIRD_PARTY`` (so that computing never
  loads matplotlib, and pandas and dask stay optional).
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = "passivewalk"
ROOT = Path(__file__).resolve().parents[1] / "python" / PACKAGE

#: third-party modules that may be imported inside a function, and why
LAZY_THIRD_PARTY = {
    "matplotlib": "plots only: computing never loads it",
    "pandas": "optional (Result.to_dataframe)",
    "dask": "optional (the CLI's --scheduler)",
    "scipy": "optional (a statistical helper of the stable-gait search)",
    "tqdm": "progress bars only when they are shown",
}


def _modules() -> dict[str, Path]:
    """Dotted name (without the package) -> file; '' is the package's face."""
    out = {}
    for f in sorted(ROOT.rglob("*.py")):
        parts = list(f.relative_to(ROOT).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = f
    for f in ROOT.rglob("*.pyi"):  # the compiled engine
        name = ".".join(f.relative_to(ROOT).with_suffix("").parts)
        out.setdefault(name, f)
    return out


MODULES = _modules()


def _is_type_checking(node: ast.If) -> bool:
    t = node.test
    return (isinstance(t, ast.Name) and t.id == "TYPE_CHECKING") or (
        isinstance(t, ast.Attribute) and t.attr == "TYPE_CHECKING"
    )


def _imports(tree: ast.AST) -> list[tuple[ast.Import | ast.ImportFrom, bool]]:
    """Every import that runs, with whether it is inside a function or class."""
    found: list[tuple[ast.Import | ast.ImportFrom, bool]] = []

    def walk(node: ast.AST, nested: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.If) and _is_type_checking(child):
                for sub in child.orelse:
                    walk(sub, nested)
                continue
            if isinstance(child, (ast.Import, ast.ImportFrom)):
                found.append((child, nested))
            walk(
                child,
                nested
                or isinstance(
                    child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef, ast.Lambda)
                ),
            )

    walk(tree, False)
    return found


def _targets(module: str, node: ast.Import | ast.ImportFrom) -> tuple[list[str], list[str]]:
    """(modules of the package, third-party top-level names) that ``node`` imports."""
    ours: list[str] = []
    theirs: list[str] = []
    if isinstance(node, ast.Import):
        for a in node.names:
            top, _, rest = a.name.partition(".")
            (ours.append(rest) if top == PACKAGE else theirs.append(top))  # type: ignore[func-returns-value]
        return ours, theirs
    if node.level == 0:
        top, _, rest = (node.module or "").partition(".")
        if top != PACKAGE:
            return ours, [top]
        base = rest
    else:
        is_pkg = MODULES.get(module) is not None and MODULES[module].name == "__init__.py"
        here = module.split(".") if module else []
        if not is_pkg:
            here = here[:-1]
        up = node.level - 1
        here = here[: len(here) - up] if up else here
        base = ".".join(here + ([node.module] if node.module else []))
    for a in node.names:
        sub = f"{base}.{a.name}" if base else a.name
        ours.append(sub if sub in MODULES else base)
    return ours, theirs


def _graph() -> tuple[dict[str, set[str]], list[str], list[str]]:
    edges: dict[str, set[str]] = {m: set() for m in MODULES}
    nested_ours: list[str] = []
    nested_theirs: list[str] = []
    for module, path in MODULES.items():
        if path.suffix != ".py":
            continue
        for node, nested in _imports(ast.parse(path.read_text(encoding="utf-8"))):
            ours, theirs = _targets(module, node)
            where = f"{path.relative_to(ROOT.parent)}:{node.lineno}"
            for target in ours:
                if target != module:
                    edges[module].add(target)
                if nested:
                    nested_ours.append(f"{where} imports {PACKAGE}.{target or '__init__'}")
            if nested:
                nested_theirs += [
                    f"{where} imports {t}" for t in theirs if t not in LAZY_THIRD_PARTY
                ]
    return edges, nested_ours, nested_theirs


def _circle(edges: dict[str, set[str]]) -> list[str] | None:
    """One circle of the graph, or None."""
    state: dict[str, int] = {}
    stack: list[str] = []

    def visit(m: str) -> list[str] | None:
        state[m] = 1
        stack.append(m)
        for n in sorted(edges.get(m, ())):
            if state.get(n) == 1:
                return stack[stack.index(n) :] + [n]
            if n not in state:
                found = visit(n)
                if found:
                    return found
        stack.pop()
        state[m] = 2
        return None

    for m in sorted(edges):
        if m not in state:
            found = visit(m)
            if found:
                return found
    return None


def test_the_graph_is_read() -> None:
    edges, _, _ = _graph()
    assert {"models", "gait", "files", "io"} <= set(MODULES)
    assert "models" in edges["gait"]
    assert "models" in edges[""]  # the package's face imports the models


def test_no_package_import_inside_a_function() -> None:
    _, nested, _ = _graph()
    assert not nested, "imports of the package inside a function or class:\n" + "\n".join(nested)


def test_no_import_circle() -> None:
    edges, _, _ = _graph()
    circle = _circle(edges)
    assert circle is None, "import circle: " + " -> ".join(c or "__init__" for c in circle or [])


def test_lazy_third_party_imports_are_listed() -> None:
    _, _, nested = _graph()
    assert not nested, "imports inside a function of modules not in LAZY_THIRD_PARTY:\n" + (
        "\n".join(nested)
    )


def test_the_circle_finder_finds_one() -> None:
    assert _circle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert _circle({"a": {"b"}, "b": set()}) is None


def test_every_hook_is_provided_once_the_package_is_imported() -> None:
    # what a low layer offers and a higher one does (see passivewalk._hooks)
    import passivewalk  # noqa: F401
    from passivewalk import _hooks

    assert set(_hooks._PROVIDED) == {
        "save",
        "to_dataframe",
        "html_summary",
        "to_toml",
    }
    hooked = sorted(
        node.args[0].value
        for path in ROOT.glob("*.py")
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8")))
        if isinstance(node, ast.Call)
        and isinstance(node.func, ast.Attribute)
        and node.func.attr == "call"
        and isinstance(node.func.value, ast.Name)
        and node.func.value.id == "_hooks"
        and node.args
        and isinstance(node.args[0], ast.Constant)
    )
    assert set(hooked) <= set(_hooks._PROVIDED), hooked


def _type_checking_names(tree: ast.Module) -> dict[str, int]:
    """Names bound by the imports under a module-level ``if TYPE_CHECKING:``."""
    out: dict[str, int] = {}
    for node in tree.body:
        if isinstance(node, ast.If) and _is_type_checking(node):
            for sub in ast.walk(node):
                if isinstance(sub, (ast.Import, ast.ImportFrom)):
                    for a in sub.names:
                        out[(a.asname or a.name).split(".")[0]] = sub.lineno
    return out


def _runtime_names(tree: ast.Module) -> set[str]:
    """Every name a module reads when it runs: all but annotations and the
    ``if TYPE_CHECKING:`` blocks."""
    seen: set[str] = set()

    def walk(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node):
            for sub in node.orelse:
                walk(sub)
            return
        if isinstance(node, ast.Name):
            seen.add(node.id)
        for name, child in ast.iter_fields(node):
            if name in ("annotation", "returns"):
                continue  # never evaluated under ``from __future__ import annotations``
            for c in child if isinstance(child, list) else [child]:
                if isinstance(c, ast.AST):
                    walk(c)

    walk(tree)
    return seen


def test_type_checking_imports_are_for_annotations_only() -> None:
    """A model referenced under ``if TYPE_CHECKING:`` (results, swings) is no
    edge of the graph only if the module never touches it when it runs: then
    the reference is an annotation, not a circle dodged."""
    problems = []
    for path in MODULES.values():
        if path.suffix != ".py":
            continue
        tree = ast.parse(path.read_text(encoding="utf-8"))
        hidden = _type_checking_names(tree)
        if not hidden:
            continue
        future = any(
            isinstance(n, ast.ImportFrom)
            and n.module == "__future__"
            and any(a.name == "annotations" for a in n.names)
            for n in tree.body
        )
        if not future:
            problems.append(f"{path.name}: TYPE_CHECKING imports without postponed annotations")
        for name in sorted(set(hidden) & _runtime_names(tree)):
            problems.append(f"{path.name}:{hidden[name]}: {name} is used when the module runs")
    assert not problems, "\n".join(problems)


def test_results_and_swings_see_the_models_only_for_annotations() -> None:
    edges, _, _ = _graph()
    assert "models" not in edges["results"] and "models" not in edges["swings"]
    assert {"results", "swings"} <= edges["models"]
    for module in ("results", "swings"):
        tree = ast.parse(MODULES[module].read_text(encoding="utf-8"))
        assert "Model" in _type_checking_names(tree), module
