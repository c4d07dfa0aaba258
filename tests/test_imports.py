"""The package's import graph: no cycles, no upward imports (issues 10 and 19).

Every ``import`` of a batsusp module, at module level or inside a function, is an edge. The
pipeline's layers are the package's folders, lowest first; a module may import its own layer
and the layers below::

    core      units, errors, paths, tables: nothing of the physics
    inputs    tray records, generators, named standards, synthetic stand-ins, shipped files
    model     catalogue, config, geometry, design, feasibility, requirements, steps, kernel,
              the design space and its labels
    analysis  one design or one time history: signals, spectra, the frequency domain,
              tolerances, the simulation, figures
    sweep     the engine over many designs
    tools     what is made of sweeps: optimise, calibrate, export, report
    cli       the command line, and the public API in ``__init__``

A module's layer is its folder (``model/kernel.py`` is in ``model``); the two top-level modules
are the ``cli`` layer. ``python tests/test_imports.py`` prints the graph.
"""

from __future__ import annotations

import ast
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src" / "batsusp"

#: layer -> the top-level names of src/batsusp in it (a folder, or a module of the cli layer)
LAYERS = {
    "core": {"core"},
    "inputs": {"inputs"},
    "model": {"model"},
    "analysis": {"analysis"},
    "sweep": {"sweep"},
    "tools": {"tools"},
    "cli": {"cli", "__main__", "__init__"},
}
ORDER = list(LAYERS)


def module_name(path: Path) -> str:
    rel = path.relative_to(SRC).with_suffix("")
    parts = list(rel.parts)
    if parts[-1] == "__init__" and len(parts) > 1:
        parts = parts[:-1]
    return ".".join(parts)


def resolve(mod: str, is_pkg: bool, level: int, name: str | None) -> str:
    """The batsusp module a relative (``level`` dots) or absolute import names."""
    if level == 0:
        return name[len("batsusp."):] if name and name.startswith("batsusp.") else ("" if name == "batsusp" else None)
    base = mod.split(".") if mod != "__init__" else []
    if not is_pkg:
        base = base[:-1]
    base = base[: len(base) - (level - 1)] if level > 1 else base
    return ".".join(base + ([name] if name else []))


def import_graph() -> dict[str, set[str]]:
    """{module: modules of batsusp it imports}, module names relative to the package."""
    graph = {}
    for path in sorted(SRC.rglob("*.py")):
        mod = module_name(path)
        is_pkg = path.name == "__init__.py"
        edges = set()
        for node in ast.walk(ast.parse(path.read_text())):
            if isinstance(node, ast.ImportFrom):
                target = resolve(mod, is_pkg, node.level, node.module)
                if target is None:
                    continue
                for alias in node.names:  # `from . import kernel` imports the module kernel
                    sub = f"{target}.{alias.name}" if target else alias.name
                    known = (SRC / (sub.replace(".", "/") + ".py")).exists() or (SRC / sub.replace(".", "/")).is_dir()
                    edges.add(sub if known else target)
            elif isinstance(node, ast.Import):
                for alias in node.names:
                    target = resolve(mod, is_pkg, 0, alias.name)
                    if target is not None:
                        edges.add(target)
        graph[mod] = {e for e in edges if e and e != mod and e != "__init__"} - {""}
    return graph


def layer_of(mod: str) -> str:
    top = mod.split(".")[0]
    for layer, names in LAYERS.items():
        if top in names:
            return layer
    raise AssertionError(f"src/batsusp/{mod}: no layer; add it to LAYERS in {Path(__file__).name}")


def cycles(graph) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan)."""
    index, low, stack, on, out, counter = {}, {}, [], set(), [], [0]

    def visit(v):
        index[v] = low[v] = counter[0]
        counter[0] += 1
        stack.append(v)
        on.add(v)
        for w in graph.get(v, ()):
            if w not in graph:
                continue
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in graph:
        if v not in index:
            visit(v)
    return out


def printout(graph) -> str:
    lines = []
    for layer in ORDER:
        lines.append(f"[{layer}]")
        for mod in sorted(m for m in graph if layer_of(m) == layer):
            lines.append(f"  {mod:<22} -> {', '.join(sorted(graph[mod])) or '(nothing of batsusp)'}")
    return "\n".join(lines)


def test_every_module_has_a_layer():
    for mod in import_graph():
        layer_of(mod)


def test_the_import_graph_has_no_cycles():
    graph = import_graph()
    assert cycles(graph) == [], printout(graph)


def test_no_upward_imports():
    graph = import_graph()
    bad = [f"{m} ({layer_of(m)}) imports {t} ({layer_of(t)})" for m, targets in graph.items() for t in targets
           if ORDER.index(layer_of(t)) > ORDER.index(layer_of(m))]
    assert bad == [], "\n".join(bad)


def test_the_kernel_imports_nothing_of_batsusp():
    assert import_graph()["model.kernel"] == set()


def test_every_layer_is_a_folder():
    """The pipeline is visible in ``ls src/batsusp``: one folder per layer below the CLI, and no
    module left loose beside them."""
    folders = {p.name for p in SRC.iterdir() if p.is_dir() and (p / "__init__.py").exists()}
    loose = {p.stem for p in SRC.glob("*.py")}
    assert folders == set().union(*(LAYERS[layer] for layer in ORDER[:-1]))
    assert loose == LAYERS["cli"] - {"__main__"} | ({"__main__"} & loose)


def test_the_walker_sees_function_level_and_relative_imports():
    """The graph would be worthless if it missed imports: pin a few known edges."""
    graph = import_graph()
    assert "sweep.plan" in graph["sweep.runner"]  # `from .plan import ...` inside the package
    assert "model.kernel" in graph["sweep.batch"]  # `from ..model import kernel`
    assert "analysis.simulation" in graph["tools.report"]  # a function-level import
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]


if __name__ == "__main__":
    print(printout(import_graph()))
