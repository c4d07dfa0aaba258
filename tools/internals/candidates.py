"""The names to underscore, per module, from find_uses.py's report.

candidates.py ROOT REPORT.json OUT.json [--skip MOD,MOD] [--false-hits MOD:NAME,...] [--keep MOD:NAME,...]

A candidate has no use outside its module. Kept public although unused outside (printed as KEEP):
names in the module's ``__all__``, click commands (their function is the command), Protocols
(what other code implements), pydantic models of the config (the types of public fields), and
classes a public function returns (its callers hold them even where no one spells the name).
``--false-hits`` lists uses checked by hand to be something else of the same spelling (a string
that is an input name or a column, a prose mention of the CLI command).
"""
import argparse
import ast
import json
from pathlib import Path

ap = argparse.ArgumentParser()
ap.add_argument("root")
ap.add_argument("report")
ap.add_argument("out")
ap.add_argument("--skip", default="")
ap.add_argument("--false-hits", default="")
ap.add_argument("--keep", default="", help="MOD:NAME,... kept public by hand (say why in the commit)")
args = ap.parse_args()
ROOT = Path(args.root)
SRC = ROOT / "src/batsusp"
rep = json.load(open(args.report))
# the packages' __init__ and the script that made the shipped records are not modules with an interface
EXCLUDED = {"", "sweep", "data.inputs.make_inputs", *filter(None, args.skip.split(","))}
FALSE_HITS = set(filter(None, args.false_hits.split(",")))
def path_of(m):
    p = SRC / (m.replace(".", "/") + ".py")
    return p if p.exists() else SRC / m.replace(".", "/") / "__init__.py"
out = {}
for key, r in rep.items():
    m, n = key.split(":")
    if m in EXCLUDED or n.startswith("_"):
        continue
    used = [k for k in r if k != "line"]
    if used and key not in FALSE_HITS:
        continue
    out.setdefault(m, []).append(n)
keep = {}
for m, names in sorted(out.items()):
    tree = ast.parse(path_of(m).read_text())
    allnames = set()
    for s in tree.body:
        if isinstance(s, ast.Assign) and any(isinstance(t, ast.Name) and t.id == "__all__" for t in s.targets):
            allnames = {e.value for e in s.value.elts}
    pub_funcs = {k.split(":")[1] for k, r in rep.items() if k.startswith(m + ":") and (len(r) > 1 and k not in FALSE_HITS)}
    final = []
    for n in names:
        node = next((s for s in tree.body if isinstance(s, (ast.FunctionDef, ast.ClassDef)) and s.name == n), None)
        why = None
        if f"{m}:{n}" in args.keep.split(","):
            why = "kept by hand"
        elif n in allnames:
            why = "__all__"
        elif isinstance(node, ast.FunctionDef) and any("command" in ast.unparse(d) or "group" in ast.unparse(d) for d in node.decorator_list):
            why = "click command"
        elif isinstance(node, ast.ClassDef):
            bases = [ast.unparse(b) for b in node.bases]
            if "Protocol" in bases:
                why = "protocol (what an executor implements)"
            elif m == "config":
                why = "pydantic model: the type of a public Config field"
            else:
                ret = [f.name for f in tree.body if isinstance(f, ast.FunctionDef) and f.name in pub_funcs and
                       (n in (ast.unparse(f.returns) if f.returns else "") or
                        n in ((ast.get_docstring(f) or "").split("Returns\n-------")[1][:300] if "Returns\n-------" in (ast.get_docstring(f) or "") else ""))]
                if ret:
                    why = f"returned by {', '.join(ret)}"
        if why:
            keep.setdefault(m, []).append(f"{n} ({why})")
        else:
            final.append(n)
    out[m] = final
for m in sorted(out):
    print(f"RENAME {m}: {' '.join(out[m])}")
for m in sorted(keep):
    print(f"KEEP   {m}: {'; '.join(keep[m])}")
json.dump(out, open(args.out, "w"), indent=1)
