"""The naming convention (issue 10): a module-level name without a leading underscore is used by
other modules or by the public; one with it is the module's own. So no code outside tests reaches
into another module's underscore names: neither ``from batsusp.x import _y`` (or its relative
form) nor ``x._y`` on an imported batsusp module, in the package, the benchmarks, the docs'
scripts and notebooks, or the Python blocks of the Markdown files. Tests may (they pin internals
on purpose).

``python tests/test_private_names.py`` prints the offenders.
"""

from __future__ import annotations

import ast
import json
import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
SRC = ROOT / "src" / "batsusp"
# every Python file that is not a test: the package, its scripts, the benchmarks, the docs' scripts
CHECKED = ("src", "benchmarks", "docs")


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def _package_of(path: Path) -> list[str] | None:
    """The dotted package a file of src/batsusp sits in (for relative imports), else None."""
    if not path.is_relative_to(SRC):
        return None
    return ["batsusp", *path.relative_to(SRC).parent.parts]


def _absolute(node: ast.ImportFrom, package: list[str] | None) -> str:
    if not node.level:
        return node.module or ""
    base = (package or [])[: len(package or []) - (node.level - 1)]
    return ".".join(base + ([node.module] if node.module else []))


def _is_module(dotted: str) -> bool:
    rel = SRC.joinpath(*dotted.split(".")[1:]) if dotted.startswith("batsusp") else None
    return rel is not None and (rel.with_suffix(".py").exists() or (rel / "__init__.py").exists())


def reaches(code: str, path: Path) -> list[str]:
    """Where ``code`` (the text of ``path``) uses another batsusp module's underscore names."""
    tree = ast.parse(code)
    package = _package_of(path)
    own = None
    if package is not None:
        own = ".".join(package if path.name == "__init__.py" else [*package, path.stem])
    modules = {}  # local name -> the batsusp module it is bound to
    out = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = _absolute(node, package)
            if not (target == "batsusp" or target.startswith("batsusp.")):
                continue
            for alias in node.names:
                full = f"{target}.{alias.name}"
                if _is_module(full):
                    modules[alias.asname or alias.name] = full
                elif _private(alias.name) and target != own:
                    out.append(f"{path.relative_to(ROOT)}:{node.lineno}: from {target} import {alias.name}")
        elif isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name == "batsusp" or alias.name.startswith("batsusp."):
                    if alias.asname:
                        modules[alias.asname] = alias.name
                    else:
                        modules["batsusp"] = "batsusp"
    for node in ast.walk(tree):
        if not isinstance(node, ast.Attribute):
            continue
        chain, value = [node.attr], node.value
        while isinstance(value, ast.Attribute):
            chain.append(value.attr)
            value = value.value
        if not (isinstance(value, ast.Name) and value.id in modules):
            continue
        mod = modules[value.id]
        for attr in reversed(chain):
            if _is_module(f"{mod}.{attr}"):
                mod = f"{mod}.{attr}"
                continue
            if _private(attr) and mod != own:
                out.append(f"{path.relative_to(ROOT)}:{node.lineno}: {ast.unparse(node)} ({mod}.{attr})")
            break
    return out


def _sources():
    """(path, Python text) of every checked file, notebooks' code cells and Markdown blocks too."""
    built = ROOT / "docs" / "_build"  # the site's build output (a copy of the notebook among it)
    for top in CHECKED:
        for path in sorted(p for p in (ROOT / top).rglob("*.py") if not p.is_relative_to(built)):
            yield path, path.read_text()
        for path in sorted(p for p in (ROOT / top).rglob("*.ipynb") if not p.is_relative_to(built)):
            for cell in json.loads(path.read_text())["cells"]:
                if cell["cell_type"] == "code":
                    yield path, "".join(line for line in cell["source"] if not line.lstrip().startswith(("%", "!")))
    for path in [ROOT / "README.md", *sorted((ROOT / "docs").rglob("*.md")), *sorted((ROOT / "benchmarks").rglob("*.md"))]:
        for block in re.findall(r"```python\n(.*?)```", path.read_text(), flags=re.S):
            try:
                ast.parse(block)
            except SyntaxError:  # a sketch with ``...`` in it: not this test's business
                continue
            yield path, block


def offenders() -> list[str]:
    out = []
    for path, code in _sources():
        out += reaches(code, path)
    return sorted(set(out))


def test_no_code_outside_tests_uses_another_modules_underscore_names():
    assert offenders() == [], "\n".join(["underscore names are their module's own; make the name public or "
                                         "add what you need to the module's interface:", *offenders()])


def test_the_walker_sees_imports_attributes_and_relative_forms():
    """The check would be worthless if it missed a form: each one below must be caught."""
    sweep = SRC / "sweep" / "store.py"
    cases = {
        "from batsusp.analysis.linear import _padded": 1,
        "from ..analysis.linear import _padded, linear_system": 1,  # relative, from inside sweep/
        "from . import summary\nsummary._x()": 1,  # batsusp.sweep.summary._x
        "import batsusp.analysis.linear as f\nf._distinct": 1,
        "import batsusp\nbatsusp.sweep.summary._x": 1,
        "from batsusp.analysis import linear\nlinear._y(linear.linear_system)": 1,
        "from .store import _own": 0,  # the module's own names
        "from batsusp.analysis.linear import __doc__, linear_system": 0,
        "self._x; np._y": 0,  # not batsusp modules
    }
    for code, n in cases.items():
        assert len(reaches(code, sweep)) == n, (code, reaches(code, sweep))


if __name__ == "__main__":
    print("\n".join(offenders()) or "none")
