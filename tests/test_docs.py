"""docs/model.md is the reference the code cites: every thesis equation and every model section
the code names must be there.

- every ``Eq X-Y`` cited in ``src/`` (and in the tests and READMEs), with lists and ranges such
  as ``Eq 5-13..5-20`` or ``Eq 7-1/7-3`` expanded, has a row in model.md's equation index;
- every ``docs/model.md §n`` (``§n.m``, ``§n–m``, ``§10 item k``) in ``src/`` and ``tests/``
  names a section (and item) model.md has;
- every Markdown link to model.md from a README, and every ``#anchor`` link inside model.md,
  lands on a heading that exists (GitHub's heading anchors);
- the README is a short page and the site's pages (``docs/``, built by Sphinx in ``.ci/run``) are
  the reference: every relative link in them lands on a file and a heading, and the API page
  names every public name.
"""

import re
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
MODEL = ROOT / "docs" / "model.md"

#: an equation citation: "Eq 5-26", "Eqs 4-12..4-15", "Eq 4-10, 4-16", "Eq 5-12, 5-21..23", "Eq 7-1 / 7-3"
EQ_CITE = re.compile(r"\bEqs?\.? ?([0-9A-D]+)-([0-9]+)((?:\s*(?:\.\.|–|,|/)\s*(?:[0-9A-D]+-)?[0-9]+\b)*)")
EQ_TAIL = re.compile(r"\s*(\.\.|–|,|/)\s*(?:([0-9A-D]+)-)?([0-9]+)")
SECTION_REF = re.compile(r"docs/model\.md §(\d+(?:\.\d+)?)(?:\s*[–-]\s*(\d+(?:\.\d+)?))?(?: item (\d+))?")
HEADING = re.compile(r"^(#{1,6}) (.+?)\s*$", re.M)
SECTION_NO = re.compile(r"^(\d+(?:\.\d+)?)\.? ")


def cited_equations(text: str) -> set[str]:
    out = set()
    for m in EQ_CITE.finditer(text):
        chap, num = m.group(1), int(m.group(2))
        out.add(f"{chap}-{num}")
        for sep, c, n in EQ_TAIL.findall(m.group(3)):
            c, n = c or chap, int(n)
            if sep in ("..", "–") and c == chap:
                out.update(f"{chap}-{k}" for k in range(num + 1, n + 1))
            out.add(f"{c}-{n}")
            chap, num = c, n
    return out


def model_text() -> str:
    return MODEL.read_text(encoding="utf-8")


def index_equations(text: str) -> set[str]:
    start = re.search(r"^## \d+\. Equation index\s*$", text, re.M)
    assert start, "docs/model.md has no '## n. Equation index' section"
    body = text[start.end():]
    end = re.search(r"^## ", body, re.M)
    body = body[: end.start()] if end else body
    return set(re.findall(r"^\| Eq ([0-9A-D]+-[0-9]+) \|", body, re.M))


def sections(text: str) -> set[str]:
    out = set()
    for hashes, title in HEADING.findall(text):
        m = SECTION_NO.match(title)
        if m and len(hashes) >= 2:
            out.add(m.group(1))
    return out


def section10_items(text: str) -> set[int]:
    start = re.search(r"^## 10\. .*$", text, re.M)
    body = text[start.end():]
    body = body[: re.search(r"^#{2,3} ", body, re.M).start()]
    return {int(n) for n in re.findall(r"^(\d+)\. ", body, re.M)}


def github_anchor(title: str) -> str:
    """GitHub's heading anchor: lower case, punctuation dropped, spaces to hyphens."""
    return re.sub(r"[^\w\- ]", "", title.strip().lower()).replace(" ", "-")


def anchors(text: str) -> set[str]:
    return {github_anchor(title) for _, title in HEADING.findall(text)}


def source_files(*globs):
    for g in globs:
        yield from sorted(p for p in ROOT.glob(g) if p.is_file() and "__pycache__" not in p.parts)


def test_every_cited_equation_is_in_the_index():
    index = index_equations(model_text())
    missing = {}
    for path in source_files("src/**/*.py", "tests/*.py", "README.md", "docs/*.md", "catalogs/**/README.md", "inputs/README.md"):
        if path.name == "test_docs.py":
            continue
        for eq in cited_equations(path.read_text(encoding="utf-8")):
            if eq not in index:
                missing.setdefault(f"Eq {eq}", []).append(str(path.relative_to(ROOT)))
    assert not missing, f"equations cited but not in docs/model.md's equation index: {missing}"


def test_the_index_covers_the_plain_grep_of_src():
    """The brief's own check: grep -rhoE 'Eq [0-9A-D]+-[0-9]+' src README.md."""
    index = index_equations(model_text())
    found = set()
    for path in source_files("src/**/*.py", "README.md"):
        found |= set(re.findall(r"Eq ([0-9A-D]+-[0-9]+)", path.read_text(encoding="utf-8")))
    assert found and found <= index, sorted(found - index)


def test_section_references_name_existing_sections():
    text = model_text()
    have = sections(text)
    items = section10_items(text)
    assert {str(n) for n in range(1, 12)} <= have, "model.md must keep sections 1..11"
    bad = []
    n_refs = 0
    for path in source_files("src/**/*.py", "tests/*.py"):
        if path.name == "test_docs.py":
            continue
        for m in SECTION_REF.finditer(path.read_text(encoding="utf-8")):
            n_refs += 1
            first, last, item = m.groups()
            for sec in filter(None, (first, last)):
                if sec not in have:
                    bad.append(f"{path.relative_to(ROOT)}: §{sec}")
            if item is not None and (first != "10" or int(item) not in items):
                bad.append(f"{path.relative_to(ROOT)}: §{first} item {item}")
    assert n_refs > 0, "no docs/model.md § references found in src/ or tests/"
    assert not bad, f"references to sections docs/model.md does not have: {bad}"


def test_no_reference_to_the_unshipped_model_notes():
    hits = [str(p.relative_to(ROOT)) for p in source_files("src/**/*.py", "tests/*.py", "README.md", "docs/**/*.md",
                                                            "catalogs/**/README.md", "inputs/*")
            if p.name != "test_docs.py" and p.suffix in (".py", ".md") and "MODEL_NOTES" in p.read_text(encoding="utf-8")]
    assert not hits, f"MODEL_NOTES is not in the repository; cite docs/model.md instead: {hits}"


def test_markdown_links_to_the_model_land_on_headings():
    have = anchors(model_text())
    bad = []
    for path in source_files("README.md", "catalogs/**/README.md", "inputs/README.md", "docs/**/*.md"):
        text = path.read_text(encoding="utf-8")
        for target, anchor in re.findall(r"\]\(([^)#\s]*)(?:#([^)\s]+))?\)", text):
            if path == MODEL and not target:
                dest = MODEL
            elif target.endswith("model.md"):
                dest = (path.parent / target).resolve()
            else:
                continue
            if dest != MODEL:
                bad.append(f"{path.relative_to(ROOT)}: {target} is not docs/model.md")
            elif anchor and anchor not in have:
                bad.append(f"{path.relative_to(ROOT)}: #{anchor}")
    assert not bad, f"links to docs/model.md that miss: {bad}"


# --- the README and the site's pages --------------------------------------------------------------

README = ROOT / "README.md"
#: the site's Markdown pages (docs/_build and the generated API stubs are build output)
PAGES = sorted(p for p in (ROOT / "docs").rglob("*.md") if not {"_build", "generated"} & set(p.relative_to(ROOT / "docs").parts))
LINK = re.compile(r"!?\[[^\]]*\]\(([^)\s]+)\)")
FENCE = re.compile(r"^(```|~~~).*?^\1", re.M | re.S)


def relative_links(text: str) -> list[str]:
    """The Markdown links of ``text`` that point into the repository (no URL scheme), outside code."""
    text = re.sub(r"`[^`\n]*`", "", FENCE.sub("", text))
    return [t for t in LINK.findall(text) if not re.match(r"[a-z][a-z0-9+.-]*:", t)]


def test_the_readme_is_a_five_minute_read():
    """Issue 19: the README is a short page (what, for whom, two commands, a tour, where the rest
    lives); the reference is the site under docs/."""
    size = len(README.read_bytes())
    assert size <= 12 * 1024, f"README.md is {size} bytes; move reference text into a page under docs/"


def test_every_relative_link_in_the_readme_and_the_pages_lands():
    """A link to a file names one that exists, and a #anchor into a Markdown page names one of its
    headings (GitHub's anchors, which the site's MyST anchors equal)."""
    bad = []
    n = 0
    for path in [README, *PAGES]:
        for link in relative_links(path.read_text(encoding="utf-8")):
            n += 1
            target, _, anchor = link.partition("#")
            dest = (path.parent / target).resolve() if target else path
            if not dest.exists():
                bad.append(f"{path.relative_to(ROOT)}: {link} (no such file)")
            elif anchor and dest.suffix == ".md" and anchor not in anchors(dest.read_text(encoding="utf-8")):
                bad.append(f"{path.relative_to(ROOT)}: {link} (no such heading)")
    assert n > 50, "the link walker found almost no links"
    assert not bad, "links that miss:\n" + "\n".join(bad)


def test_the_link_walker_sees_links_and_skips_code_and_urls():
    text = "[a](x.md) ![f](fig.png) [u](https://e.org/x) `[c](code.md)`\n```\n[d](block.md)\n```\n[e](y.md#h)"
    assert relative_links(text) == ["x.md", "fig.png", "y.md#h"]


def test_the_api_page_lists_every_public_name():
    """docs/api/index.md's tables of the public API (``import batsusp``) name every export by the
    module that defines it (autosummary items, relative to ``batsusp``), so the site documents each."""
    import batsusp

    text = (ROOT / "docs" / "api" / "index.md").read_text(encoding="utf-8")
    items = {"batsusp." + item for item in re.findall(r"^   ~?([\w.]+)$", text, re.M)}
    missing = [name for name in batsusp.__all__ if name != "__version__"
               and f"{getattr(batsusp, name).__module__}.{name}" not in items]
    assert not missing, f"exports missing from docs/api/index.md: {missing}"


def test_every_command_has_a_row_in_the_commands_page():
    """docs/commands.md is the command reference: each ``batsusp`` command (and each subcommand
    of a group) appears in its table as ``batsusp NAME``."""
    from batsusp.cli import main

    rows = "\n".join(line for line in (ROOT / "docs" / "commands.md").read_text(encoding="utf-8").splitlines()
                     if line.startswith("| `batsusp "))
    names = [f"{name} {sub}" if sub else name for name, cmd in main.commands.items()
             for sub in (sorted(getattr(cmd, "commands", {})) or [None])]
    missing = [name for name in names if not re.search(rf"`batsusp {re.escape(name)}[ `]", rows)]
    assert len(names) >= 14 and not missing, f"commands without a row in docs/commands.md: {missing}"


def test_the_config_reference_is_a_valid_config():
    """docs/config.md's YAML block names every key with an example value: it must parse as a
    config (its ``catalogs:`` overlay file aside), so the reference cannot drift from the schema."""
    import yaml

    from batsusp.model.config import parse_config

    text = (ROOT / "docs" / "config.md").read_text(encoding="utf-8")
    raw = yaml.safe_load(re.search(r"```yaml\n(.*?)```", text, re.S).group(1))
    assert raw.pop("catalogs") == ["my_catalog.yaml"]
    cfg = parse_config(raw)
    assert cfg.name == raw["name"] and set(raw) >= {"isolator", "bump_stops", "inputs", "requirements", "sweep"}


def test_the_python_blocks_of_the_docs_pages_run(tmp_path, monkeypatch):
    """Every ```python block of docs/*.md that needs no sweep's dataset runs as written (docs/standards.md's said
    ``from batsusp import standards``, which the move into folders had turned into an ImportError)."""
    monkeypatch.chdir(tmp_path)
    blocks = [(page.name, m.group(1)) for page in sorted((ROOT / "docs").glob("*.md"))
              for m in re.finditer(r"```python\n(.*?)```", page.read_text(), re.S)]
    blocks = [(name, code) for name, code in blocks if "results/" not in code]  # those read a sweep's dataset
    assert blocks
    for name, code in blocks:
        exec(compile(code, f"{name} (python block)", "exec"), {})
