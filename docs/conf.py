"""Sphinx configuration of the batsusp documentation site.

Build: ``sphinx-build -W --keep-going -b html docs docs/_build/html`` (``pip install -e '.[docs]'``).
"""

import importlib
import importlib.util
import re
import sys
from pathlib import Path

from sphinx import addnodes
from sphinx.transforms.post_transforms import SphinxPostTransform
from sphinx.util.nodes import make_refnode

import batsusp

project = "batsusp"
author = "batsusp developers"
release = version = batsusp.__version__

extensions = [
    "myst_nb",  # Markdown pages (MyST) and the example notebook, shown as saved: never executed here
    "sphinx.ext.autodoc",
    "sphinx.ext.autosummary",
    "sphinx.ext.mathjax",
    "numpydoc",
]

source_suffix = {".rst": "restructuredtext", ".md": "myst-nb", ".ipynb": "myst-nb"}
exclude_patterns = ["_build", "**.ipynb_checkpoints"]
root_doc = "index"

myst_enable_extensions = ["dollarmath", "amsmath", "colon_fence"]
myst_heading_anchors = 4  # GitHub's heading anchors, so [x](model.md#4-bump-stops) works here as on GitHub
nb_execution_mode = "off"

templates_path = ["_templates"]
autosummary_generate = True
autodoc_typehints = "none"
autodoc_member_order = "bysource"
numpydoc_show_class_members = False
numpydoc_class_members_toctree = False

html_theme = "pydata_sphinx_theme"
html_title = "batsusp"

# --- docstrings: ``|x|`` is the house notation for an absolute value ------------------------------
# reST would read ``|x|`` as a substitution; outside inline literals and roles, escape the bars.
_LITERAL = re.compile(r"(``.+?``|:[\w:]+:`[^`]*`|`[^`]*`_?)")


def _escape_bars(line: str) -> str:
    if re.match(r"\s*(\+[-=]|\|\s)", line):  # a grid table's row or border, or a line block: real reST
        return line
    parts = _LITERAL.split(line)
    return "".join(p if i % 2 else p.replace("|", r"\|") for i, p in enumerate(parts))


def _absolute_values(app, what, name, obj, options, lines):
    lines[:] = [_escape_bars(line) for line in lines]


# --- cross-references: a broken one fails the build ----------------------------------------------
# nitpicky: every :func:/:class:/... reference must resolve. The docstrings name their neighbours
# by short names (:func:`compile_design` from another module, :class:`Design`), so an unresolved
# name is looked up once more among the documented objects by its dotted tail; failing that, a name
# that really exists in the code but has no page of its own (a module's underscore helpers, a
# constant without a doc comment) or belongs to a library outside batsusp is shown as code, unlinked.
# Anything else (a renamed or deleted name, a typo) stays a warning, which -W turns into a failure.
nitpicky = True
#: the usual aliases of libraries outside batsusp (any other importable top-level name counts too)
_ALIASES = {"np", "pd", "plt", "mpl"}


def _outside(target: str) -> bool:
    """Whether ``target`` names something of a library other than batsusp (shown as code)."""
    root = target.split(".")[0]
    if root in _ALIASES:
        return True
    try:
        return root != "batsusp" and importlib.util.find_spec(root) is not None
    except (ImportError, ValueError):
        return False


def _exists(dotted: str) -> bool:
    """Whether ``dotted`` names a module or an attribute reachable from one (importing as needed)."""
    parts = dotted.split(".")
    for cut in range(len(parts), 0, -1):
        try:
            obj = importlib.import_module(".".join(parts[:cut]))
        except ImportError:
            continue
        try:
            for attr in parts[cut:]:
                obj = getattr(obj, attr)
        except AttributeError:
            return False
        return True
    return False


def _batsusp_modules() -> list[str]:
    return [name for name in sys.modules if name == "batsusp" or name.startswith("batsusp.")]


def _missing_reference(app, env, node, contnode):
    if node.get("refdomain") != "py":
        return None
    target = node["reftarget"].lstrip("~.")
    py = env.get_domain("py")
    tail = [name for name in py.objects if name == target or name.endswith("." + target)]
    if len(tail) == 1:
        return make_refnode(app.builder, node["refdoc"], py.objects[tail[0]].docname, py.objects[tail[0]].node_id,
                            contnode, tail[0])
    if _outside(target):
        return contnode
    module, cls = node.get("py:module") or "batsusp", node.get("py:class")
    candidates = [target, f"{module}.{target}", *([f"{module}.{cls}.{target}"] if cls else [])]
    candidates += [f"{m}.{target}" for m in _batsusp_modules()]
    if any(_exists(c) for c in candidates):
        return contnode
    return None


# --- links to the repository's own READMEs -----------------------------------------------------------
# The pages link files outside docs/ by their path in the repository (so the links work on a
# checkout and on a forge too). The READMEs the site shows as pages of its own resolve to those
# pages; any other link to a missing document stays a warning.
ROOT = Path(__file__).resolve().parents[1]
#: repository file -> the page that shows it (``{include}``-d there)
REPO_PAGES = {
    "catalogs/isolators/README.md": "sources",
    "catalogs/silicones/README.md": "sources",
    "inputs/README.md": "sources",
    "benchmarks/README.md": "benchmarks",
}


def _anchor(title: str) -> str:
    """GitHub's (and MyST's) heading anchor."""
    return re.sub(r"[^\w\- ]", "", title.strip().lower()).replace(" ", "-")


class _RepoPages(SphinxPostTransform):
    default_priority = 8  # before MyST's reference resolver (9)

    def run(self, **kwargs):
        for node in self.document.findall(addnodes.pending_xref):
            if node.get("reftype") != "myst" or node.get("refdomain") != "doc":
                continue
            target = Path(node["reftarget"] + ".md")
            if not target.is_absolute() or not target.is_relative_to(ROOT):
                continue
            page = REPO_PAGES.get(target.relative_to(ROOT).as_posix())
            if page is None:
                continue
            node["reftarget"] = page
            if not node.get("reftargetid"):
                title = re.search(r"^# (.+)$", target.read_text(encoding="utf-8"), re.M)
                node["reftargetid"] = _anchor(title.group(1).replace("*", "")) if title else None


def setup(app):
    app.connect("autodoc-process-docstring", _absolute_values)
    app.connect("missing-reference", _missing_reference)
    app.add_post_transform(_RepoPages)
