"""The import graph keeps the layers of docs/architecture.md: no arrow up, no cycle, no route importing a route.

Imports are read from the source (ast), those inside functions too; only `if TYPE_CHECKING:` blocks are exempt.
"""

from __future__ import annotations

import ast
import importlib
import re
from functools import cache
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("groebner", "homotopy", "mechanics", "schemas", "service", "orbeq")

LAYER = {"groebner": 0, "homotopy": 1, "mechanics": 2, "schemas": 3, "service": 4, "orbeq": 5, "bench": 5}
"""A module may import a package of its own layer or below: bench -> service -> schemas -> mechanics -> engines.
homotopy builds on groebner's contract (groebner.solutions, groebner.certify); groebner imports no homotopy."""

ROUTES = "service.routes."

# No known violation is left (issue 31); an entry here would allow one while its fix is under way.
KNOWN_CYCLES: tuple[frozenset[str], ...] = ()
"""Cycles allowed for now: a strongly connected component must lie inside one of these."""
KNOWN_ROUTE_IMPORTS: frozenset[tuple[str, str]] = frozenset()
"""Route modules importing route modules, allowed for now."""


def _module_name(path: Path) -> str:
    """The dotted name of a source file under ROOT (a package is named by its __init__.py)."""
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


@cache
def modules() -> dict[str, Path]:
    """Every module of the packages, by dotted name."""
    return {
        _module_name(p): p
        for package in PACKAGES
        for p in sorted((ROOT / package).rglob("*.py"))
        if "__pycache__" not in p.parts
    }


def _is_type_checking(node: ast.If) -> bool:
    test = node.test
    return (isinstance(test, ast.Name) and test.id == "TYPE_CHECKING") or (
        isinstance(test, ast.Attribute) and test.attr == "TYPE_CHECKING"
    )


def _imported_names(tree: ast.AST, here: str, is_package: bool) -> set[str]:
    """Dotted names of everything imported anywhere in the tree (`from m import a`: m.a if a module, else m)."""
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node):
            for child in node.orelse:
                visit(child)
            return
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:  # relative: resolved against the importing module's package
                package = here.split(".") if is_package else here.split(".")[:-1]
                base = ".".join(package[: len(package) - node.level + 1] + ([base] if base else []))
            for alias in node.names:
                found.add(f"{base}.{alias.name}" if f"{base}.{alias.name}" in modules() else base)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(tree)
    return found


@cache
def graph() -> dict[str, frozenset[str]]:
    """Module -> the project modules it imports (the longest dotted prefix that is a module of ours)."""
    known = modules()
    edges = {}
    for name, path in known.items():
        imported = _imported_names(ast.parse(path.read_text()), name, path.name == "__init__.py")
        targets = set()
        for dotted in imported:
            parts = dotted.split(".")
            while parts and ".".join(parts) not in known:
                parts.pop()
            if parts and ".".join(parts) != name:
                targets.add(".".join(parts))
        edges[name] = frozenset(targets)
    return edges


def _package(module: str) -> str:
    return module.split(".")[0]


def strongly_connected(edges: dict[str, frozenset[str]]) -> list[frozenset[str]]:
    """The strongly connected components with more than one module (Tarjan 1972, iteratively)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    out: list[frozenset[str]] = []
    for root in edges:
        if root in index:
            continue
        work = [(root, iter(sorted(edges[root])))]
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        while work:
            v, children = work[-1]
            w = next(children, None)
            if w is not None:
                if w not in index:
                    index[w] = low[w] = len(index)
                    stack.append(w)
                    on_stack.add(w)
                    work.append((w, iter(sorted(edges.get(w, ())))))
                elif w in on_stack:
                    low[v] = min(low[v], index[w])
                continue
            work.pop()
            if work:
                low[work[-1][0]] = min(low[work[-1][0]], low[v])
            if low[v] == index[v]:
                component = set()
                while True:
                    w = stack.pop()
                    on_stack.discard(w)
                    component.add(w)
                    if w == v:
                        break
                if len(component) > 1:
                    out.append(frozenset(component))
    return out


def test_the_graph_is_read():
    """The reader sees the engine's index and the models' use of it (a guard against an empty graph)."""
    g = graph()
    assert "groebner.stratified" in g["groebner.solver"]
    assert "groebner" in g["mechanics.two_body.equilibria"]


def test_no_arrow_runs_up_the_layers():
    up = sorted(
        (m, t) for m, targets in graph().items() for t in targets if LAYER[_package(t)] > LAYER[_package(m)]
    )
    assert not up, "imports against the layers:\n" + "\n".join(f"{m} -> {t}" for m, t in up)


CORE = "mechanics.core"
CORE_LAYER = {"numbers": 0, "geometry": 1, "derivation": 2, "verdicts": 3}
"""Inside mechanics.core, by subject: a subpackage may import its own or those below, verdicts ->
derivation -> geometry -> numbers (each subpackage's docstring says so)."""


def _subject(module: str) -> str | None:
    """The part of mechanics.core a module lies in (None outside the core and for mechanics.core itself)."""
    return module.split(".")[2] if module.startswith(CORE + ".") else None


def up_the_core(edges: dict[str, frozenset[str]]) -> list[tuple[str, str]]:
    """Imports inside mechanics.core from a subject to one above it."""

    def layer(module: str) -> int:
        return CORE_LAYER.get(_subject(module) or "", -1)

    return sorted((m, t) for m, targets in edges.items() for t in targets if 0 <= layer(m) < layer(t))


def test_every_core_module_has_a_subject():
    loose = sorted(m for m in modules() if _subject(m) is not None and _subject(m) not in CORE_LAYER)
    assert not loose, "modules of mechanics.core in none of its subpackages:\n" + "\n".join(loose)


def test_no_arrow_runs_up_the_core():
    up = up_the_core(graph())
    assert not up, "imports against the core's subjects:\n" + "\n".join(f"{m} -> {t}" for m, t in up)


def test_the_core_test_sees_an_arrow_up():
    edges = {
        "mechanics.core.numbers.a": frozenset({"mechanics.core.verdicts.b"}),
        "mechanics.core.verdicts.b": frozenset({"mechanics.core.numbers.a", "groebner"}),
    }
    assert up_the_core(edges) == [("mechanics.core.numbers.a", "mechanics.core.verdicts.b")]


@pytest.mark.parametrize("subject", CORE_LAYER)
def test_each_subject_says_what_it_may_import(subject):
    """One line, naming every subject below it."""
    doc = ast.get_docstring(ast.parse(modules()[f"{CORE}.{subject}"].read_text()))
    assert doc and "\n" not in doc and "may import" in doc, doc
    below = [s for s, layer in CORE_LAYER.items() if layer < CORE_LAYER[subject]]
    assert all(s in doc.split("may import")[1] for s in below), doc


def test_no_import_cycle():
    new = [c for c in strongly_connected(graph()) if not any(c <= k for k in KNOWN_CYCLES)]
    assert not new, "import cycles:\n" + "\n".join(" <-> ".join(sorted(c)) for c in new)


def test_no_route_imports_a_route():
    found = sorted(
        (m, t)
        for m, targets in graph().items()
        if m.startswith(ROUTES)
        for t in targets
        if t.startswith(ROUTES) and (m, t) not in KNOWN_ROUTE_IMPORTS
    )
    assert not found, "routes importing routes:\n" + "\n".join(f"{m} -> {t}" for m, t in found)


def test_the_cycle_test_sees_a_cycle():
    edges = {"a": frozenset({"b"}), "b": frozenset({"c"}), "c": frozenset({"a"}), "d": frozenset({"a"})}
    assert strongly_connected(edges) == [frozenset({"a", "b", "c"})]


DOC = ROOT / "docs" / "architecture.md"


def named_in_the_document() -> list[str]:
    """Every module docs/architecture.md names in backquotes: a dotted name or a path to a .py file."""
    names = set()
    for quoted in re.findall(r"`([^`\s]+)`", DOC.read_text()):
        dotted = quoted.removesuffix(".py").replace("/", ".") if quoted.endswith(".py") else quoted
        if _package(dotted) in PACKAGES and re.fullmatch(r"[A-Za-z_][\w.]*", dotted):
            names.add(dotted)
    return sorted(names)


@pytest.mark.parametrize("name", named_in_the_document())
def test_the_document_names_real_modules(name):
    """The page stays true: every module it names imports (a name inside a module counts as its module's)."""
    parts = name.split(".")
    while ".".join(parts) not in modules():
        parts.pop()
        assert parts, f"{name} is no module of the project"
    module = importlib.import_module(".".join(parts))
    for attribute in name.split(".")[len(parts) :]:
        module = getattr(module, attribute)


def test_the_document_names_modules():
    assert len(named_in_the_document()) >= 10
