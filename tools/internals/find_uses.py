"""Find batsusp module-level names that nothing outside their own module uses.

find_uses.py ROOT [--json OUT]

The first step of the naming convention (README, "Where the code lives"); candidates.py
turns its report into the names to rename, rename.py renames them.

For every module of src/batsusp: its module-level definitions (def, class, assignment; imports
are not definitions), and every use of each outside the module, by kind:
  src      another module of src/batsusp (import, attribute on a module alias, doctest)
  tests    tests/ or a conftest.py
  bench    benchmarks/
  docs     docs/ python, notebooks' code cells, python code blocks in .md files
  string   a string constant equal to the name, or containing `mod.name` (anywhere)
  prose    a mention in .md prose / notebook markdown (`name`, mod.name, name()) -- to review
"""

from __future__ import annotations

import ast
import doctest
import json
import re
import sys
from collections import defaultdict
from pathlib import Path

ROOT = Path(sys.argv[1]).resolve()
SRC = ROOT / "src" / "batsusp"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(SRC).with_suffix("").parts)
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join(parts)  # "" is the package itself


MODULES = {module_name(p): p for p in sorted(SRC.rglob("*.py"))}


def is_pkg(mod):
    return MODULES[mod].name == "__init__.py" if mod in MODULES else False


def resolve(cur: str | None, level: int, name: str | None) -> str | None:
    """The batsusp module an import names (relative to module `cur`), or None if not batsusp."""
    if level == 0:
        if name == "batsusp":
            return ""
        if name and name.startswith("batsusp."):
            return name[len("batsusp."):]
        return None
    if cur is None:
        return None
    base = cur.split(".") if cur else []
    if not is_pkg(cur):
        base = base[:-1]
    if level > 1:
        base = base[: len(base) - (level - 1)]
    return ".".join(base + ([name] if name else []))


def sub(mod, name):
    return f"{mod}.{name}" if mod else name


def definitions(tree: ast.Module) -> dict[str, int]:
    """Module-level names bound by def/class/assignment (into if/try/with, not into def/class)."""
    out = {}

    def targets(t, line):
        if isinstance(t, ast.Name):
            out.setdefault(t.id, line)
        elif isinstance(t, (ast.Tuple, ast.List)):
            for e in t.elts:
                targets(e, line)
        elif isinstance(t, ast.Starred):
            targets(t.value, line)

    def walk(stmts):
        for s in stmts:
            if isinstance(s, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                out.setdefault(s.name, s.lineno)
            elif isinstance(s, ast.Assign):
                for t in s.targets:
                    targets(t, s.lineno)
            elif isinstance(s, (ast.AnnAssign, ast.AugAssign)):
                targets(s.target, s.lineno)
            elif isinstance(s, (ast.If, ast.Try, ast.With, ast.For, ast.While)):
                for f in ("body", "orelse", "finalbody"):
                    walk(getattr(s, f, []))
                for h in getattr(s, "handlers", []):
                    walk(h.body)
                if isinstance(s, ast.For):
                    targets(s.target, s.lineno)
    walk(tree.body)
    return out


API = {}  # _API of batsusp/__init__
init_tree = ast.parse((SRC / "__init__.py").read_text())
for node in ast.walk(init_tree):
    if isinstance(node, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "_API" for t in node.targets):
        API = {k.value: v.value for k, v in zip(node.value.keys, node.value.values)}

DEFS = {}
for mod, path in MODULES.items():
    DEFS[mod] = definitions(ast.parse(path.read_text()))

uses = defaultdict(lambda: defaultdict(set))  # (mod, name) -> kind -> {where}


def add(mod, name, kind, where):
    if mod in DEFS and name in DEFS[mod]:
        uses[(mod, name)][kind].add(where)


def analyse_python(code: str, cur: str | None, kind: str, where: str, strings=True):
    """Record uses in python source `code` (module `cur` of batsusp, or None)."""
    try:
        tree = ast.parse(code)
    except SyntaxError:
        return False
    binds = {}  # local name -> batsusp module it stands for

    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom):
            target = resolve(cur, node.level, node.module)
            if target is None:
                continue
            for a in node.names:
                if a.name == "*":
                    for n in DEFS.get(target, {}):
                        add(target, n, kind, where + " (import *)")
                    continue
                if sub(target, a.name) in MODULES:
                    binds[a.asname or a.name] = sub(target, a.name)
                if (target == "" and a.name in API) or target == cur:
                    continue
                add(target, a.name, kind, where)
        elif isinstance(node, ast.Import):
            for a in node.names:
                target = resolve(cur, 0, a.name)
                if target is None:
                    continue
                if a.asname:
                    binds[a.asname] = target
                else:
                    binds["batsusp"] = ""

    for node in ast.walk(tree):
        if isinstance(node, ast.Attribute):
            chain = []
            v = node
            while isinstance(v, ast.Attribute):
                chain.append(v.attr)
                v = v.value
            if not isinstance(v, ast.Name) or v.id not in binds:
                continue
            mod = binds[v.id]
            chain.reverse()
            for attr in chain:
                if sub(mod, attr) in MODULES:
                    mod = sub(mod, attr)
                    continue
                if mod != cur:
                    add(mod, attr, kind, where)
                break
        elif strings and isinstance(node, ast.Constant) and isinstance(node.value, str):
            string_uses(node.value, cur, where)
    # doctests in this file's docstrings/strings
    for node in ast.walk(tree):
        if isinstance(node, ast.Constant) and isinstance(node.value, str) and ">>>" in node.value:
            try:
                examples = doctest.DocTestParser().get_examples(node.value)
            except ValueError:
                continue
            src = "".join(e.source for e in examples)
            # a doctest of module `cur` sees cur's globals: same-module names are not outside uses
            analyse_python(src, cur, kind if cur is None else "src", where + " (doctest)", strings=False)
    return True


WORD = re.compile(r"[A-Za-z_][A-Za-z0-9_]*")


def string_uses(s: str, cur, where):
    if WORD.fullmatch(s):
        for mod, names in DEFS.items():
            if s in names and mod != cur:
                add(mod, s, "string", where + f" ({s!r})")
        return
    for m in re.finditer(r"(?:batsusp\.)?([A-Za-z_][A-Za-z0-9_.]*)\.([A-Za-z_][A-Za-z0-9_]*)", s):
        mod, name = m.group(1), m.group(2)
        mod = mod[len("batsusp."):] if mod.startswith("batsusp.") else mod
        for cand in (mod, mod.split(".")[-1]):
            for full in MODULES:
                if (full == cand or full.endswith("." + cand)) and full != cur:
                    add(full, name, "string", where + f" ({m.group(0)!r})")


def prose_uses(text: str, where: str):
    for mod, names in DEFS.items():
        for n in names:
            if n.startswith("_"):
                continue
            pat = rf"(`[^`\n]*\b{re.escape(n)}\b[^`\n]*`|\b{re.escape(mod.split('.')[-1] or 'batsusp')}\.{re.escape(n)}\b|\b{re.escape(n)}\()"
            if re.search(pat, text):
                uses[(mod, n)]["prose"].add(where)


def md_blocks(text: str):
    code, prose, inblock, buf = [], [], False, []
    for line in text.splitlines():
        if line.strip().startswith("```"):
            if inblock:
                code.append("\n".join(buf))
                buf = []
            inblock = not inblock
            continue
        (buf if inblock else prose).append(line)
    return code, "\n".join(prose)


for path in sorted(ROOT.rglob("*")):
    rel = path.relative_to(ROOT)
    if any(p.startswith(".") for p in rel.parts) or "__pycache__" in rel.parts or not path.is_file():
        continue
    top = rel.parts[0]
    where = str(rel)
    if path.suffix == ".py":
        if path.is_relative_to(SRC):
            analyse_python(path.read_text(), module_name(path), "src", where)
        else:
            kind = {"tests": "tests", "benchmarks": "bench", "docs": "docs"}.get(top, "tests" if path.name == "conftest.py" else "docs")
            analyse_python(path.read_text(), None, kind, where)
    elif path.suffix == ".md":
        code, prose = md_blocks(path.read_text())
        for c in code:
            if not analyse_python(c, None, "docs", where + " (code block)"):
                prose_uses(c, where + " (code block, not python)")
        prose_uses(prose, where)
    elif path.suffix == ".ipynb":
        nb = json.loads(path.read_text())
        for cell in nb["cells"]:
            text = "".join(cell["source"])
            if cell["cell_type"] == "code":
                analyse_python(text, None, "docs", where + " (cell)")
            else:
                prose_uses(text, where + " (markdown)")
    elif path.suffix in (".toml", ".cfg", ".yaml", ".yml") or path.name == "run":
        text = path.read_text(errors="replace")
        for m in re.finditer(r"batsusp\.([A-Za-z_][A-Za-z0-9_.]*)[.:]([A-Za-z_][A-Za-z0-9_]*)", text):
            if m.group(1) in MODULES:
                add(m.group(1), m.group(2), "string", where)

for name, mod in API.items():
    uses[(mod, name)]["api"].add("_API")

report = {}
for mod, names in DEFS.items():
    for n, line in names.items():
        if n.startswith("__") and n.endswith("__"):
            continue
        u = uses.get((mod, n), {})
        report[f"{mod}:{n}"] = {"line": line, **{k: sorted(v) for k, v in u.items()}}

out = sys.argv[3] if len(sys.argv) > 3 and sys.argv[2] == "--json" else None
if out:
    Path(out).write_text(json.dumps(report, indent=1))
for key, r in report.items():
    kinds = [k for k in r if k != "line"]
    name = key.split(":")[1]
    if name.startswith("_"):
        continue
    if not kinds:
        print(f"UNUSED  {key}")
    elif set(kinds) <= {"tests", "prose", "string", "docs", "bench"} and "src" not in kinds:
        print(f"ONLY {','.join(sorted(kinds)):<24} {key}  " + "; ".join(f"{k}: {', '.join(r[k][:3])}" for k in kinds))
