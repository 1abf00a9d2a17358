"""The package layout: no import cycle inside src/ctdem, one entry point per stage.

The import graph is read from the sources (every ``import`` and ``from ... import``, also those
inside functions, which hide a cycle until the function runs), so the test needs no import of
the heavy modules.  ``from a.b import c`` is an edge to ``a.b.c`` when that is a module, else
to ``a.b``; importing ``a.b.c`` also runs ``a/__init__`` and ``a/b/__init__``, but a package
is not made to depend on its own submodules by that.
"""

import ast
import importlib
import inspect
from pathlib import Path

import pytest

SRC = Path(__file__).resolve().parents[1] / "src"
PACKAGE = SRC / "ctdem"
STAGES = ("segment", "pack", "specimen", "dem", "analysis", "report")


def _module_name(path: Path) -> str:
    parts = path.relative_to(SRC).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _modules() -> dict[str, Path]:
    return {_module_name(p): p for p in PACKAGE.rglob("*.py")}


def _target(name: str, modules) -> str | None:
    """The ctdem module that importing ``name`` depends on, or None outside ctdem."""
    while name and name not in modules:
        name = name.rpartition(".")[0]
    return name or None


def import_graph() -> dict[str, set[str]]:
    """Edges module -> modules it imports, for every module of src/ctdem."""
    modules = _modules()
    graph = {}
    for name, path in modules.items():
        package = name if path.name == "__init__.py" else name.rpartition(".")[0]
        edges = set()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.Import):
                targets = [a.name for a in node.names]
            elif isinstance(node, ast.ImportFrom):
                base = node.module or ""
                if node.level:
                    up = package.split(".")[:len(package.split(".")) - node.level + 1]
                    base = ".".join(up + ([base] if base else []))
                targets = [f"{base}.{a.name}" if f"{base}.{a.name}" in modules else base
                           for a in node.names]
            else:
                continue
            for target in targets:
                hit = _target(target, modules)
                if hit and hit != name and not name.startswith(hit + "."):
                    edges.add(hit)
        graph[name] = edges
    return graph


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One import cycle as a list of modules (first == last), or None."""
    state = {}
    stack = []

    def visit(node):
        state[node] = "open"
        stack.append(node)
        for nxt in sorted(graph.get(node, ())):
            if state.get(nxt) == "open":
                return stack[stack.index(nxt):] + [nxt]
            if nxt not in state:
                found = visit(nxt)
                if found:
                    return found
        stack.pop()
        state[node] = "done"
        return None

    for node in sorted(graph):
        if node not in state:
            found = visit(node)
            if found:
                return found
    return None


def test_the_graph_sees_a_cycle():
    graph = {"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}
    assert find_cycle(graph) == ["a", "b", "c", "a"]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_the_graph_reads_imports_inside_functions():
    graph = import_graph()
    assert "ctdem.errors" in graph["ctdem.cli"]
    assert any(m.startswith("ctdem.formats") for m in graph["ctdem.pack"])


def test_no_import_cycle_inside_the_package():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import cycle: " + " -> ".join(cycle)


@pytest.mark.parametrize("stage", STAGES)
def test_every_stage_exports_one_run_taking_the_config(stage):
    module = importlib.import_module(f"ctdem.{stage}")
    assert callable(getattr(module, "run", None)), f"ctdem.{stage} has no run()"
    assert "config" in inspect.signature(module.run).parameters
