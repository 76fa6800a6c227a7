# SPDX-License-Identifier: GPL-2.0-or-later
"""No import circles in py/vgcm, lazy imports (inside functions) included: the modules form a layered graph."""

import ast
from pathlib import Path

PKG = Path(__file__).resolve().parents[1] / "py" / "vgcm"


def module_name(path):
    parts = list(path.relative_to(PKG.parent).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def import_graph():
    """module -> the vgcm modules it imports anywhere in its text (the package's own __init__ left out)."""
    mods = {module_name(p): p for p in PKG.rglob("*.py")}
    graph = {}
    for m, p in mods.items():
        pkg = m if p.name == "__init__.py" else m.rsplit(".", 1)[0]
        deps = set()
        for n in ast.walk(ast.parse(p.read_text())):
            if isinstance(n, ast.ImportFrom):
                base = pkg.split(".")[: len(pkg.split(".")) - (n.level - 1)] if n.level else []
                target = ".".join(base + ([n.module] if n.module else [])) if n.level else (n.module or "")
                named = [f"{target}.{a.name}" for a in n.names if f"{target}.{a.name}" in mods]
                deps.update(named or ([target] if target in mods else []))
            elif isinstance(n, ast.Import):
                deps.update(a.name for a in n.names if a.name in mods)
        graph[m] = deps - {m, "vgcm"}
    return graph


def cycle(graph):
    """One import cycle as a list of modules, or None."""
    state = {}

    def visit(m, path):
        state[m] = "open"
        for d in sorted(graph.get(m, ())):
            if state.get(d) == "open":
                return path[path.index(d) :] + [d]
            if d not in state:
                found = visit(d, path + [d])
                if found:
                    return found
        state[m] = "done"
        return None

    for m in sorted(graph):
        if m not in state:
            found = visit(m, [m])
            if found:
                return found
    return None


def test_the_reader_finds_lazy_imports_and_cycles():
    g = import_graph()
    assert "vgcm.loading" in g["vgcm.protocols"] and "vgcm.controls" in g["vgcm.protocols"]
    assert "vgcm.jobs" in g["vgcm.executors"]  # `from . import jobs as _jobs`
    assert cycle({"a": {"b"}, "b": {"c"}, "c": {"a"}}) == ["a", "b", "c", "a"]
    assert cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_circles():
    assert cycle(import_graph()) is None, " -> ".join(cycle(import_graph()))
