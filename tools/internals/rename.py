"""Rename module-level names of one module to their underscore form, scope-aware.

rename.py FILE NAME [NAME ...]     (each NAME becomes _NAME)

Renamed: every ast.Name that resolves to the module-level binding (a function, lambda,
comprehension or class scope that binds the name itself is left alone), the def/class name
itself, `global` statements; in docstrings and comments the reST/markdown references
``NAME``, `NAME`, :func:`NAME` (and :class:/:data:/:obj:/:attr:/:meth:), `NAME()`; doctest lines
(>>> / ...) by their tokens. Continuation lines aligned under an open bracket move with it. Never: attribute access obj.NAME, keyword arguments NAME=,
other strings. Every edit is checked to land on the old text; then leftover whole-word
mentions of NAME are printed for review.
"""

from __future__ import annotations

import ast
import io
import re
import sys
import tokenize
from pathlib import Path


def bound_names(node) -> set[str]:
    """Names a function/lambda/class/comprehension scope binds itself (minus `global`)."""
    out, glob = set(), set()
    if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda)):
        a = node.args
        for arg in a.posonlyargs + a.args + a.kwonlyargs + [x for x in (a.vararg, a.kwarg) if x]:
            out.add(arg.arg)
        body = node.body if isinstance(node.body, list) else [node.body]
    elif isinstance(node, ast.ClassDef):
        body = node.body
    else:  # comprehension
        body = []
        for g in node.generators:
            for n in ast.walk(g.target):
                if isinstance(n, ast.Name):
                    out.add(n.id)
        return out

    def walk(n):
        for child in ast.iter_child_nodes(n):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
                out.add(child.name)
                for d in child.decorator_list:
                    walk_expr(d)
                continue
            if isinstance(child, (ast.Lambda, ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)):
                continue
            visit(child)

    def walk_expr(e):
        for n in ast.walk(e):
            if isinstance(n, ast.NamedExpr) and isinstance(n.target, ast.Name):
                out.add(n.target.id)

    def visit(n):
        if isinstance(n, ast.Name) and isinstance(n.ctx, (ast.Store, ast.Del)):
            out.add(n.id)
        elif isinstance(n, (ast.Import, ast.ImportFrom)):
            for a in n.names:
                out.add((a.asname or a.name).split(".")[0])
        elif isinstance(n, ast.ExceptHandler) and n.name:
            out.add(n.name)
        elif isinstance(n, ast.Global):
            glob.update(n.names)
        elif isinstance(n, ast.NamedExpr) and isinstance(n.target, ast.Name):
            out.add(n.target.id)
        walk(n)

    for stmt in body:
        if isinstance(stmt, (ast.FunctionDef, ast.AsyncFunctionDef, ast.ClassDef)):
            out.add(stmt.name)
            continue
        visit(stmt)
    return out - glob


class Collector:
    def __init__(self, names: set[str]):
        self.names = names
        self.name_nodes = []  # (lineno, col_offset_bytes, old)
        self.defs = []  # (lineno, old) def/class name at module scope
        self.globals = []  # lineno of `global` statements naming one of ours
        self.shadowed_in = []  # (lineno, name) where a scope binds the name locally

    def run(self, tree):
        for stmt in tree.body:
            self.stmt(stmt, frozenset(), module=True)

    def stmt(self, node, shadow, module=False):
        self.node(node, shadow, module)

    def node(self, node, shadow, module=False, class_shadow=None):
        if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
            for d in node.decorator_list:
                self.node(d, shadow)
            self.args_outer(node.args, shadow)
            if node.returns:
                self.node(node.returns, shadow)
            if module and node.name in self.names:
                self.defs.append((node.lineno, node.name))
            base = class_shadow if class_shadow is not None else shadow
            local = bound_names(node) & self.names
            for n in local:
                self.shadowed_in.append((node.lineno, n))
            inner = base | local
            for a in node.args.posonlyargs + node.args.args + node.args.kwonlyargs:
                if a.annotation:
                    self.node(a.annotation, shadow)
            for s in node.body:
                self.node(s, inner)
            return
        if isinstance(node, ast.Lambda):
            self.args_outer(node.args, shadow)
            local = bound_names(node) & self.names
            self.node(node.body, shadow | local)
            return
        if isinstance(node, ast.ClassDef):
            for d in node.decorator_list + node.bases + [k.value for k in node.keywords]:
                self.node(d, shadow)
            if module and node.name in self.names:
                self.defs.append((node.lineno, node.name))
            local = bound_names(node) & self.names
            for n in local:
                self.shadowed_in.append((node.lineno, n))
            for s in node.body:
                self.node(s, shadow | local, class_shadow=shadow)
            return
        if isinstance(node, (ast.ListComp, ast.SetComp, ast.DictComp, ast.GeneratorExp)):
            local = bound_names(node) & self.names
            self.node(node.generators[0].iter, shadow)
            inner = shadow | local
            for i, g in enumerate(node.generators):
                self.node(g.target, inner)
                if i:
                    self.node(g.iter, inner)
                for c in g.ifs:
                    self.node(c, inner)
            for f in ("elt", "key", "value"):
                if hasattr(node, f):
                    self.node(getattr(node, f), inner)
            return
        if isinstance(node, ast.Global):
            if set(node.names) & self.names:
                self.globals.append(node.lineno)
            return
        if isinstance(node, ast.Name):
            if node.id in self.names and node.id not in shadow:
                self.name_nodes.append((node.lineno, node.col_offset, node.id))
            return
        for child in ast.iter_child_nodes(node):
            self.node(child, shadow, class_shadow=class_shadow if isinstance(node, (ast.If, ast.Try, ast.With, ast.For, ast.While)) else None)

    def args_outer(self, a, shadow):
        for d in a.defaults + [d for d in a.kw_defaults if d is not None]:
            self.node(d, shadow)


ROLE = r"(?::(?:func|class|data|obj|attr|meth|const|exc):`~?(?:\.)?)"


def doc_patterns(old, new):
    """(regex, replacement) for references in docstrings and comments."""
    o = re.escape(old)
    return [
        (re.compile(rf"({ROLE}){o}(`)"), rf"\g<1>{new}\g<2>"),
        # ``name`` alone may be a key or column of the same spelling: only for constants and classes
        (re.compile(rf"(``){o}(\(\)``)" if old[:1].islower() else rf"(``){o}(``|\(\)``|\[)"), rf"\g<1>{new}\g<2>"),
        (re.compile(rf"(?<![`\w.])(`){o}(\(\)`)" if old[:1].islower() else rf"(?<![`\w.])(`){o}(`|\(\)`)"), rf"\g<1>{new}\g<2>"),
    ]


def main(path: Path, names: list[str]):
    text = path.read_text()
    tree = ast.parse(text)
    names_set = set(names)
    taken = {n.id for n in ast.walk(tree) if isinstance(n, ast.Name)} | {n.name for n in ast.walk(tree) if isinstance(n, (ast.FunctionDef, ast.ClassDef))} | {n.arg for n in ast.walk(tree) if isinstance(n, ast.arg)} | {n.attr for n in ast.walk(tree) if isinstance(n, ast.Attribute)}
    clash = sorted(n for n in names if "_" + n in taken)
    assert not clash, f"{path}: _name already in use: {clash}"
    col = Collector(names_set)
    col.run(tree)
    lines = text.splitlines(keepends=True)
    edits = []  # (line_idx, char_col, old, new)

    def bytecol_to_char(li, bc):
        return len(lines[li].encode()[:bc].decode())

    for ln, bc, old in col.name_nodes:
        edits.append((ln - 1, bytecol_to_char(ln - 1, bc), old, "_" + old))
    toks = list(tokenize.generate_tokens(io.StringIO(text).readline))
    for ln, old in col.defs:
        for i, t in enumerate(toks):
            if t.start[0] >= ln and t.type == tokenize.NAME and t.string in ("def", "class"):
                nxt = toks[i + 1]
                assert nxt.string == old, (ln, nxt)
                edits.append((nxt.start[0] - 1, nxt.start[1], old, "_" + old))
                break
    for ln in col.globals:
        for t in toks:
            if t.start[0] == ln and t.type == tokenize.NAME and t.string in names_set:
                edits.append((ln - 1, t.start[1], t.string, "_" + t.string))
    # docstrings/strings and comments: references and doctest lines
    doc_edits = []
    for t in toks:
        if t.type == tokenize.COMMENT or (t.type == tokenize.STRING):
            doc_edits.append(t)
    docstarts = {(n.lineno, bytecol_to_char(n.lineno - 1, n.col_offset)) for n in ast.walk(tree)
                 if isinstance(n, ast.Expr) and isinstance(n.value, ast.Constant) and isinstance(n.value.value, str)}
    new_lines = list(lines)
    for li, cc, old, new in sorted(set(edits), key=lambda e: (e[0], -e[1])):
        line = new_lines[li]
        assert line[cc:cc + len(old)] == old, (path, li + 1, cc, old, line)
        new_lines[li] = line[:cc] + new + line[cc + len(old):]
    text2 = "".join(new_lines)
    # second pass on the renamed text: strings and comments (positions recomputed)
    toks2 = list(tokenize.generate_tokens(io.StringIO(text2).readline))
    lines2 = text2.splitlines(keepends=True)
    spans = []
    for t in toks2:
        if t.type in (tokenize.COMMENT, tokenize.STRING):
            spans.append((t.start, t.end, t.string))
    # rebuild text with modified strings/comments
    out, pos_line, pos_col = [], 1, 0

    def take(upto):
        nonlocal pos_line, pos_col
        (l2, c2) = upto
        if l2 == pos_line:
            out.append(lines2[pos_line - 1][pos_col:c2])
        else:
            out.append(lines2[pos_line - 1][pos_col:])
            out.extend(lines2[pos_line:l2 - 1])
            out.append(lines2[l2 - 1][:c2])
        pos_line, pos_col = l2, c2

    changed = 0
    for start, end, s in spans:
        take(start)
        s2 = s
        is_doc = s.startswith("#") or start in docstarts
        if is_doc and any(re.search(rf"\b{re.escape(n)}\b", s) for n in names):
            s2 = rewrite_string(s, names)
        changed += s2 != s
        out.append(s2)
        pos_line, pos_col = end
    out.append(lines2[pos_line - 1][pos_col:])
    out.extend(lines2[pos_line:])
    text3 = "".join(out)
    ast.parse(text3)
    text3 = realign(text, text3)
    ast.parse(text3)
    path.write_text(text3)
    # leftovers
    for i, line in enumerate(text3.splitlines(), 1):
        for n in names:
            for m in re.finditer(rf"(?<![\w.]){re.escape(n)}\b", line):
                print(f"  REVIEW {path}:{i}: {n}: {line.strip()[:150]}")
    print(f"{path}: {len(edits)} code edits, {changed} strings/comments touched, shadowed: {sorted(set(col.shadowed_in))}")


def rewrite_string(s: str, names):
    out_lines = []
    for line in s.split("\n"):
        stripped = line.lstrip()
        m = re.match(r"(\s*(?:#\s*)?(?:>>>|\.\.\.) )(.*)$", line)
        if m and (stripped.startswith(">>>") or stripped.startswith("...")):
            line = m.group(1) + rewrite_code(m.group(2), names)
        else:
            for n in names:
                for pat, rep in doc_patterns(n, "_" + n):
                    line = pat.sub(rep, line)
        out_lines.append(line)
    return "\n".join(out_lines)


def rewrite_code(code: str, names):
    """Tokens NAME (not after '.', not a keyword argument) of one doctest line."""
    toks = []
    try:
        for t in tokenize.generate_tokens(io.StringIO(code).readline):
            toks.append(t)
    except (tokenize.TokenError, IndentationError):
        pass
    edits = []
    for i, t in enumerate(toks):
        if t.type == tokenize.NAME and t.string in names and t.start[0] == 1:
            prev = toks[i - 1].string if i else ""
            nxt = toks[i + 1].string if i + 1 < len(toks) else ""
            if prev == "." or (nxt == "=" and prev in ("(", ",")):
                continue
            edits.append(t.start[1])
    for c in sorted(edits, reverse=True):
        code = code[:c] + "_" + code[c:]
    return code


def realign(old: str, new: str) -> str:
    """Continuation lines aligned under an open bracket in ``old`` stay under it in ``new``
    (the same tokens, some names longer)."""
    to = list(tokenize.generate_tokens(io.StringIO(old).readline))
    tn = list(tokenize.generate_tokens(io.StringIO(new).readline))
    assert len(to) == len(tn) and all(a.type == b.type for a, b in zip(to, tn))
    lines = new.splitlines(keepends=True)
    shift = {}  # line -> spaces added at its start
    stack = []  # (old col, new col) of open brackets
    prev_line = 0
    changed = 0
    for a, b in zip(to, tn):
        first = a.start[0] != prev_line and a.type not in (tokenize.NL, tokenize.NEWLINE, tokenize.DEDENT, tokenize.INDENT)
        if first and stack and a.type != tokenize.COMMENT or (first and stack and a.type == tokenize.COMMENT):
            oc, nc = stack[-1]
            if a.start[1] == oc + 1:
                delta = nc + 1 - (b.start[1])
                if delta:
                    li = b.start[0] - 1
                    text = lines[li]
                    if delta > 0:
                        lines[li] = " " * delta + text
                    elif text[: -delta].strip() == "":
                        lines[li] = text[-delta:]
                    else:
                        delta = 0
                    shift[b.start[0]] = delta
                    changed += bool(delta)
        if a.type not in (tokenize.NL, tokenize.NEWLINE, tokenize.DEDENT, tokenize.INDENT):
            prev_line = a.end[0]
        if a.type == tokenize.OP and a.string in "([{":
            stack.append((a.start[1], b.start[1] + shift.get(b.start[0], 0)))
        elif a.type == tokenize.OP and a.string in ")]}":
            stack.pop()
    return "".join(lines)


if __name__ == "__main__":
    main(Path(sys.argv[1]), sys.argv[2:])
