"""``batsusp explore OUT``: a sweep's designs as one interactive, self-contained HTML page.

The page (``OUT/_explore/index.html`` by default) holds one point per design and links four
views over them: a trade-off scatter (axes from the metric and parameter columns, colour by
verdict, p_feasible or a requirement margin, the Pareto front of the two axes marked),
parallel coordinates over the swept parameters and key metrics (drag a box over one or more
axes to brush), filters (feasible under all inputs, under each input, feasible_robust, each
requirement's margin ≥ 0) and a sortable table of the selection; a selection in any view
selects in all. Clicking a point (or a table row) opens its design card: label, verdict per
input with reasons and margins, parameter values, and the two commands that reproduce it
(``batsusp export-design`` then ``batsusp simulate``).

It is written with Bokeh (the optional extra ``batsusp[explore]``): one shared
``ColumnDataSource`` of the designs, ``CustomJS`` callbacks (``explore.js`` beside this module)
and BokehJS inlined (``bokeh.resources.INLINE``), so the file opens from disk with no server
and no network. See docs/explore.md for the choice and the scale limits.
"""

from __future__ import annotations

import json
import shlex
from dataclasses import dataclass
from importlib import resources
from pathlib import Path

import numpy as np

from ..core.errors import BatsuspError
from ..core.tables import plain

#: the page's folder inside a sweep's dataset (the underscore keeps ``pandas.read_parquet(OUT)`` out of it)
EXPLORE_DIR = "_explore"

#: above this many designs the parallel coordinates draw a random sample of this many lines
#: (brushing, filters and counts still use every design)
MAX_LINES = 10000

#: numeric row columns that describe how a run was made, not how the design behaved
_BOOKKEEPING = {"substeps", "omega_h", "robust_samples", "step_check_diff", "d_static_in"}

_ROBUST = "feasible_robust"


def _bokeh():
    try:
        import bokeh  # noqa: F401
    except ImportError:
        raise BatsuspError("explore: needs Bokeh; install the extra: pip install 'batsusp[explore]'") from None


@dataclass(frozen=True)
class ExplorePage:
    """What :func:`write_explore_page` wrote.

    ``path`` the HTML file; ``n_designs`` the designs on it; ``n_columns`` the numeric columns
    per design it carries; ``size_bytes`` the file's size; ``lines`` the parallel-coordinate
    lines drawn (all designs up to :data:`MAX_LINES`, else a random sample of that many).
    """

    path: Path
    n_designs: int
    n_columns: int
    size_bytes: int
    lines: int


def _categorical(values) -> tuple[np.ndarray, list[str]]:
    """Codes (int32) and the vocabulary (display strings) of a column of strings, lists or None."""
    def show(v):
        if v is None or (isinstance(v, float) and np.isnan(v)):
            return "—"
        if isinstance(v, (list, tuple, np.ndarray)):
            return "[" + ", ".join(str(int(x)) if float(x).is_integer() else f"{float(x):g}" for x in v) + "]"
        return str(v)

    shown = [show(v) for v in values]
    vocab = list(dict.fromkeys(shown))
    index = {s: i for i, s in enumerate(vocab)}
    return np.array([index[s] for s in shown], dtype=np.int32), vocab


def _segments(texts: list[str]) -> dict:
    """Strings cut at ``"; "`` and dictionary-encoded: ``{"vocab": [...], "codes": int32, "offsets": int32}``.

    Labels and reasons repeat their pieces across designs (a stop group, "isolator bottom-out
    in roll: 165 % of rated travel"), so the page carries each piece once; string ``i`` is
    ``"; ".join(vocab[c] for c in codes[offsets[i]:offsets[i + 1]])``.
    """
    vocab: dict[str, int] = {}
    codes, offsets = [], [0]
    for t in texts:
        for piece in (t.split("; ") if t else []):
            codes.append(vocab.setdefault(piece, len(vocab)))
        offsets.append(len(codes))
    return {"vocab": list(vocab), "codes": np.array(codes, dtype=np.int32), "offsets": np.array(offsets, dtype=np.int32)}


def _decode(seg: dict, i: int) -> str:
    """String ``i`` of :func:`_segments` (the page's JavaScript does the same)."""
    return "; ".join(seg["vocab"][c] for c in seg["codes"][seg["offsets"][i]:seg["offsets"][i + 1]])


def explore_data(df, inputs: list[str] | None = None) -> dict:
    """The page's data: one row per design, from a sweep's rows (one per design × input).

    Parameters
    ----------
    df : pandas.DataFrame
        Sweep rows (:func:`batsusp.sweep.read_results`).
    inputs : list of str, optional
        The inputs in the sweep's order [default: their order in ``df``].

    Returns
    -------
    dict
        ``design_id`` (list), ``columns`` ({name: float32 array}: the numeric parameters that
        vary, the design-level metrics such as ``silicone_area_in2``, and per input
        ``"<input>: <metric>"``, with ``peak_accel_g`` the largest axis), ``categorical``
        ({name: (codes, vocab)} for the string and list parameters that vary), ``constant``
        ({parameter: shown value} for those that do not), ``ok`` ({input: bool array}),
        ``ok_all``, ``n_ok`` (inputs feasible per design), ``robust`` and ``robust_all`` (None
        without ``uncertainty:``), ``margins`` ({margin column: least over the inputs it has a
        value for}), ``labels`` and ``reasons`` ({input: list of str}), ``kinds`` ({input: kind}).

    Notes
    -----
    Designs come in the order of their first rows, stably sorted by the number of inputs they
    are feasible under (the feasible ones are drawn last, on top). A metric whose value is the same under every input for every design (silicone area,
    p_feasible_all_inputs) is one design-level column; columns with no finite value are left out.
    """
    import pandas as pd

    from ..model.labels import design_label, varying_columns
    from ..model.space import PARAMETER_COLUMNS
    from ..sweep.summary import feasible_all_inputs, peak_accel_g

    inputs = list(inputs or dict.fromkeys(df["input"]))
    # designs feasible under more inputs last: drawn on top of the others
    n_feasible = df.groupby("design_id", sort=False)["feasible"].sum()
    first = df.drop_duplicates("design_id").set_index("design_id")
    first = first.iloc[np.argsort(n_feasible.reindex(first.index).to_numpy(), kind="stable")]
    ids = list(first.index)
    n = len(ids)
    rows = df.set_index(["design_id", "input"])
    rows = rows[~rows.index.duplicated()]
    full = pd.MultiIndex.from_product([ids, inputs], names=["design_id", "input"])
    rows = rows.reindex(full)
    rows["peak_accel_g"] = peak_accel_g(rows)

    columns: dict[str, np.ndarray] = {}
    categorical: dict[str, tuple] = {}
    constant: dict[str, str] = {}
    for c in PARAMETER_COLUMNS:
        if c not in first:
            continue
        v = first[c]
        numeric = pd.api.types.is_numeric_dtype(v) and not pd.api.types.is_bool_dtype(v)
        if numeric:
            a = v.to_numpy(dtype=float)
            if np.all(np.isnan(a)):
                continue
            if np.nanmin(a) == np.nanmax(a) and not np.isnan(a).any():
                constant[c] = f"{a[0]:g}"
                continue
            columns[c] = a.astype(np.float32)
        else:
            codes, vocab = _categorical(v.tolist())
            if len(vocab) == 1:
                constant[c] = vocab[0]
            else:
                categorical[c] = (codes, vocab)

    metric_cols = [c for c in rows.columns if c not in PARAMETER_COLUMNS and c not in _BOOKKEEPING
                   and pd.api.types.is_numeric_dtype(rows[c]) and not pd.api.types.is_bool_dtype(rows[c])
                   and rows[c].dtype != object]
    per_input: dict[str, np.ndarray] = {}
    for c in metric_cols:
        a = rows[c].to_numpy(dtype=float).reshape(n, len(inputs))
        if np.all(np.isnan(a)):
            continue
        same = np.all((a == a[:, :1]) | (np.isnan(a) & np.isnan(a[:, :1])))
        if same:
            columns[c] = a[:, 0].astype(np.float32)
            continue
        for k, name in enumerate(inputs):
            if not np.all(np.isnan(a[:, k])):
                per_input[f"{name}: {c}"] = a[:, k].astype(np.float32)
    columns.update(per_input)

    feas = rows["feasible"].fillna(False).astype(bool).to_numpy().reshape(n, len(inputs))
    ok = {name: feas[:, k] for k, name in enumerate(inputs)}
    ok_all = feasible_all_inputs(df).reindex(ids).fillna(False).to_numpy(dtype=bool)
    robust = robust_all = None
    if _ROBUST in df.columns:
        rob = rows[_ROBUST].fillna(False).astype(bool).to_numpy().reshape(n, len(inputs))
        robust = {name: rob[:, k] for k, name in enumerate(inputs)}
        robust_all = feasible_all_inputs(df, _ROBUST).reindex(ids).fillna(False).to_numpy(dtype=bool)
    margins = {}
    for c in (c for c in metric_cols if c.startswith("margin_")):
        a = rows[c].to_numpy(dtype=float).reshape(n, len(inputs))
        with np.errstate(all="ignore"):
            least = np.where(np.isnan(a).all(axis=1), np.nan, np.nanmin(np.where(np.isnan(a), np.inf, a), axis=1))
        margins[c] = least
    vary = varying_columns(first.reset_index())
    labels = [design_label(r, vary) for r in first.reset_index().to_dict("records")]
    reasons = {name: rows["reasons"].to_numpy().reshape(n, len(inputs))[:, k].tolist() for k, name in enumerate(inputs)}
    kinds = {name: str(df.loc[df["input"] == name, "input_kind"].iloc[0]) for name in inputs}
    return {"design_id": ids, "inputs": inputs, "columns": columns, "categorical": categorical, "constant": constant,
            "ok": ok, "ok_all": ok_all, "n_ok": feas.sum(axis=1), "robust": robust, "robust_all": robust_all,
            "margins": margins, "labels": labels, "reasons": {k: [r if isinstance(r, str) else "" for r in v]
                                                            for k, v in reasons.items()}, "kinds": kinds}


def _filters(data: dict) -> list[tuple[str, np.ndarray]]:
    """The page's filters: (label, pass per design), in the order the page lists them."""
    out = [("feasible under all inputs", data["ok_all"])]
    out += [(f"feasible under {name}", data["ok"][name]) for name in data["inputs"]]
    if data["robust_all"] is not None:
        out.append(("feasible_robust under all inputs", data["robust_all"]))
    out += [(f"{c} ≥ 0 (least over the inputs)", ~(least < 0)) for c, least in data["margins"].items()]
    return out


def _sense(name: str) -> int:
    """+1: lower is better (the Pareto front minimises); -1: higher is better (margins, p_feasible)."""
    base = name.split(": ")[-1]
    return -1 if base.startswith(("margin_", "p_feasible")) else 1


def _default_axes(data: dict) -> tuple[str, str]:
    """Silicone area against the severe (else first) shock's peak acceleration."""
    cols = data["columns"]
    shocks = [i for i in data["inputs"] if data["kinds"][i] == "shock"]
    sev = "severe_shock" if "severe_shock" in shocks else (shocks[0] if shocks else data["inputs"][0])
    names = list(cols)
    x = "silicone_area_in2" if "silicone_area_in2" in cols else names[0]
    y = f"{sev}: peak_accel_g" if f"{sev}: peak_accel_g" in cols else next(c for c in names if c != x)
    return x, y


def _pc_axes(data: dict) -> list[str]:
    """Parallel-coordinate axes: the parameters that vary, then the key metrics."""
    cols, cat = data["columns"], data["categorical"]
    from ..model.space import PARAMETER_COLUMNS

    params = [c for c in PARAMETER_COLUMNS if c in cols or c in cat]
    shocks = [i for i in data["inputs"] if data["kinds"][i] == "shock"]
    metrics = ["silicone_area_in2", *(f"{s}: peak_accel_g" for s in shocks[:3]), "p_feasible_all_inputs"]
    return params + [m for m in metrics if m in cols]


def write_explore_page(out_dir, path=None, seed: int = 0) -> ExplorePage:
    """Write the interactive page of a sweep's dataset.

    Parameters
    ----------
    out_dir : str or path
        A sweep's dataset folder (:func:`batsusp.sweep.run_sweep`).
    path : str or path, optional
        The HTML file [default: ``out_dir/_explore/index.html``]; folders are made.
    seed : int
        The random sample of parallel-coordinate lines above :data:`MAX_LINES` designs.

    Returns
    -------
    ExplorePage
        The file and what it holds.

    Raises
    ------
    batsusp.core.errors.BatsuspError
        ``out_dir`` holds no sweep or one with no designs, or Bokeh is not installed (the
        extra ``batsusp[explore]``).

    Notes
    -----
    The page's data is :func:`explore_data`; its views, filters, the Pareto front's definition
    (the two plotted columns, among the designs feasible under all inputs that pass the filters;
    lower is better except for margins and p_feasible) and the scale limits are in
    docs/explore.md.

    Examples
    --------
    >>> import tempfile
    >>> from batsusp import run_sweep
    >>> out = tempfile.mkdtemp()
    >>> _ = run_sweep("trade_damping", out)
    >>> page = write_explore_page(out)
    >>> page.path.name, page.n_designs
    ('index.html', 4)
    """
    _bokeh()
    from ..sweep import read_manifest, read_results

    out = Path(out_dir)
    manifest = read_manifest(out, "explore")
    df = read_results(out)
    data = explore_data(df, [i for i in manifest["inputs"] if i in set(df["input"])])
    target = Path(path) if path is not None else out / EXPLORE_DIR / "index.html"
    name = manifest["config"].get("name", out.name)
    html, lines = _page(data, name, out.resolve(), seed)
    target.parent.mkdir(parents=True, exist_ok=True)
    target.write_text(html, encoding="utf-8")
    return ExplorePage(target, len(data["design_id"]), len(data["columns"]), target.stat().st_size, lines)


def _page(data: dict, name: str, out: Path, seed: int) -> tuple[str, int]:
    """The HTML of the page and the number of parallel-coordinate lines it draws."""
    from bokeh.document import Document
    from bokeh.embed import file_html
    from bokeh.layouts import column, row
    from bokeh.models import (
        BoxSelectTool,
        Button,
        CDSView,
        CheckboxGroup,
        ColumnDataSource,
        CustomJS,
        DataTable,
        Div,
        IndexFilter,
        LassoSelectTool,
        NumberFormatter,
        Select,
        TableColumn,
        TapTool,
    )
    from bokeh.plotting import figure
    from bokeh.resources import INLINE

    ids = data["design_id"]
    n = len(ids)
    cols = data["columns"]
    filters = _filters(data)
    src_data = {"design_id": ids, "_x": np.zeros(n), "_y": np.zeros(n), "_color": ["#888888"] * n,
                "_verdict": np.where(data["ok_all"], 2, np.where(data["n_ok"] > 0, 1, 0)).astype(np.int8)}
    src_data.update(cols)
    src_data.update({c: codes for c, (codes, _) in data["categorical"].items()})
    src_data.update({f"_f{k}": flag.astype(np.int8) for k, (_, flag) in enumerate(filters)})
    src_data.update({f"_ok{k}": data["ok"][i].astype(np.int8) for k, i in enumerate(data["inputs"])})
    src = ColumnDataSource(src_data, name="designs")
    rng = np.random.default_rng(seed)
    sample = np.arange(n) if n <= MAX_LINES else np.sort(rng.choice(n, MAX_LINES, replace=False))

    x0, y0 = _default_axes(data)
    numeric = list(cols)
    colour_opts = ["verdict"] + [c for c in numeric if c.split(": ")[-1].startswith(("p_feasible", "margin_"))]

    scatter = figure(width=640, height=470, tools="pan,wheel_zoom,box_zoom,reset",
                     name="scatter", x_axis_label=x0, y_axis_label=y0, toolbar_location="above")
    # the designs the filters leave out, faint, for context (the complement of the points' view)
    rest = CDSView(filter=IndexFilter([]))
    scatter.scatter("_x", "_y", source=src, view=rest, fill_color="#d4d4d4", line_color=None, size=4, level="underlay")
    fview = CDSView(filter=IndexFilter(list(range(n))))
    main = scatter.scatter("_x", "_y", source=src, view=fview, size=6, fill_color="_color", line_color=None,
                           fill_alpha=0.85, nonselection_fill_alpha=0.12, selection_line_color="black",
                           selection_fill_alpha=1.0, name="points")
    pareto = ColumnDataSource({"x": [], "y": [], "row": [], "design_id": []}, name="pareto")
    step = scatter.step("x", "y", source=pareto, mode="after", color="black", line_width=1.5, legend_label="Pareto front")
    scatter.scatter("x", "y", source=pareto, marker="circle", size=11, fill_color=None, line_color="black",
                    line_width=1.5)
    pick = ColumnDataSource({"x": [], "y": []}, name="pick")
    scatter.scatter("x", "y", source=pick, marker="star", size=20, fill_color="gold", line_color="black")
    scatter.legend.location = "top_right"
    scatter.legend.background_fill_alpha = 0.6
    tap = TapTool(renderers=[main], behavior="inspect")
    scatter.add_tools(BoxSelectTool(renderers=[main]), LassoSelectTool(renderers=[main]), tap)

    axes = _pc_axes(data)
    # each layer of lines is one NaN-separated line (one canvas path: a renderer of one polyline
    # per design repaints 10-50 times slower)
    pc = figure(width=1120, height=330, tools="reset", x_range=(-0.6, len(axes) - 0.4), y_range=(-0.08, 1.3),
                name="parallel", toolbar_location="above")
    pc.xaxis.visible = pc.yaxis.visible = False
    pc.grid.visible = False
    pc_bg = ColumnDataSource({"x": [], "y": []}, name="pc_background")
    pc_fg = ColumnDataSource({"x": [], "y": []}, name="pc_foreground")
    pc.line("x", "y", source=pc_bg, color="#cccccc", line_width=1)
    pc.line("x", "y", source=pc_fg, color="#1f77b4", line_width=1.2)
    ax_src = ColumnDataSource({"x": list(range(len(axes))), "name": axes, "title": [a.removeprefix("bump_") for a in axes]},
                              name="pc_axes")
    pc.segment(x0="x", y0=0, x1="x", y1=1, source=ax_src, color="black", line_width=1)
    pc.text(x="x", y=1.03, text="title", source=ax_src, angle=0.35, text_font_size="9px", text_baseline="bottom")
    ticks = ColumnDataSource({"x": [], "y": [], "text": []}, name="pc_ticks")
    pc.text(x="x", y="y", text="text", source=ticks, text_font_size="8px", x_offset=3, text_baseline="middle",
            text_color="#444444")
    brush = ColumnDataSource({"left": [], "right": [], "bottom": [], "top": []}, name="brushes")
    pc.quad(left="left", right="right", bottom="bottom", top="top", source=brush, fill_color="orange",
            fill_alpha=0.25, line_color="darkorange")
    dummy = pc.scatter(x=[], y=[], size=0)
    pc.add_tools(BoxSelectTool(renderers=[dummy], dimensions="both"))

    tsrc = ColumnDataSource({"row": [], "design_id": [], "verdict": [], "x": [], "y": [], "label": []}, name="table")
    fmt = NumberFormatter(format="0.[000]")
    table = DataTable(source=tsrc, width=1120, height=260, sortable=True, autosize_mode="none", reorderable=False, index_position=None, name="selection",
                      columns=[TableColumn(field="design_id", title="design_id", width=150),
                               TableColumn(field="verdict", title="verdict (inputs feasible)", width=170),
                               TableColumn(field="x", title=x0, formatter=fmt),
                               TableColumn(field="y", title=y0, formatter=fmt),
                               TableColumn(field="label", title="label", width=560)])

    checks = CheckboxGroup(labels=[f for f, _ in filters], active=[], name="filters")
    xsel = Select(title="x axis", value=x0, options=numeric, width=300, name="x_axis")
    ysel = Select(title="y axis", value=y0, options=numeric, width=300, name="y_axis")
    csel = Select(title="colour by", value="verdict", options=colour_opts, width=300, name="colour")
    # fixed sizes: a Div that changes its text then repaints alone, not the whole page's layout
    counts = Div(text="", width=300, height=80, name="counts")
    legend = Div(text="", width=300, height=90, name="legend")
    clear = Button(label="Clear selection and brushes", width=300, name="clear")
    card = Div(text="<i>Click a point (or a table row) for its design card.</i>", width=440, height=560, name="card",
               stylesheets=[_CARD_CSS], styles={"overflow-y": "auto"})
    copy = Button(label="Copy the two commands", width=200, button_type="primary", name="copy", disabled=True)
    notes = []
    if len(sample) < n:
        notes.append(f"The parallel coordinates draw a random sample of {len(sample)} of the {n} designs' lines; "
                     "brushing, filters and counts use all designs.")
    head = Div(text=f"<h2 style='margin:4px 0'>Sweep: {_esc(name)}</h2><div>{n} designs × {len(data['inputs'])} inputs "
                    f"({', '.join(map(_esc, data['inputs']))}) from <code>{_esc(str(out))}</code>. Drag a box in the "
                    "scatter (box or lasso tool) or over parallel-coordinate axes to select; the table lists the "
                    "selection.</div>" + "".join(f"<div><i>{_esc(t)}</i></div>" for t in notes), width=1120)

    meta = {
        "n": n, "inputs": data["inputs"], "sense": {c: _sense(c) for c in numeric},
        "axes": axes, "categorical": {c: vocab for c, (_, vocab) in data["categorical"].items()},
        "constant": data["constant"], "labels": _segments(data["labels"]),
        "reasons": {i: _segments(r) for i, r in data["reasons"].items()},
        "margin_cols": {i: [c for c in numeric if c.startswith(f"{i}: margin_") or c == f"{i}: p_feasible"]
                        for i in data["inputs"]},
        "param_cols": [c for c in axes if c in data["categorical"] or (c in cols and ": " not in c
                                                                        and c not in ("silicone_area_in2", "p_feasible_all_inputs"))],
        "commands": ["batsusp export-design " + shlex.quote(str(out)) + " {id} --out design.yaml",
                     "batsusp simulate design.yaml"],
    }
    arrays: list[np.ndarray] = []

    def packed(seg):  # the segments' int arrays travel as binary buffers, the vocabulary as JSON
        arrays.extend([seg["codes"], seg["offsets"]])
        return {"vocab": seg["vocab"], "codes": len(arrays) - 2, "offsets": len(arrays) - 1}

    arrays.append(sample.astype(np.int32))  # the designs whose lines are drawn
    meta["lines"] = len(arrays) - 1
    meta["labels"] = packed(meta["labels"])
    meta["reasons"] = {i: packed(s) for i, s in meta["reasons"].items()}
    models = dict(src=src, fview=fview.filter, rest=rest.filter, pareto=pareto, pick=pick, pc_bg=pc_bg,
                  pc_fg=pc_fg, ticks=ticks, brush=brush, tsrc=tsrc, table=table, checks=checks,
                  xsel=xsel, ysel=ysel, csel=csel, counts=counts, legend=legend, card=card, copy=copy,
                  xaxis=scatter.xaxis[0], yaxis=scatter.yaxis[0], step=step.glyph)
    from bokeh import events

    js = resources.files(__package__).joinpath("explore.js").read_text(encoding="utf-8")
    init = CustomJS(args={**models, "meta": json.dumps(plain(meta)), "arrays": arrays},
                    code=js + "\nbx_init({" + ", ".join(models) + "}, JSON.parse(meta), arrays);")
    # every other callback reaches the state bx_init left on window
    handler = lambda what: CustomJS(code=f"window.__bx.on({json.dumps(what)}, cb_obj, cb_data);")  # noqa: E731
    checks.js_on_change("active", handler("filter"))
    for s in (xsel, ysel, csel):
        s.js_on_change("value", handler("axes"))
    src.selected.js_on_change("indices", handler("selection"))
    tap.callback = handler("tap")
    pc.js_on_event(events.SelectionGeometry, handler("brush"))
    tsrc.selected.js_on_change("indices", handler("table"))
    clear.js_on_event(events.ButtonClick, handler("clear"))
    copy.js_on_event(events.ButtonClick, handler("copy"))

    doc = Document()
    doc.add_root(column(head, row(column(checks, xsel, ysel, csel, legend, counts, clear), scatter,
                                  column(card, copy)), pc, table))
    doc.js_on_event(events.DocumentReady, init)
    return file_html(doc, resources=INLINE, title=f"batsusp explore: {name}"), len(sample)


_CARD_CSS = """
.bx-card { font: 12px/1.35 sans-serif; }
.bx-title { font-size: 15px; font-weight: bold; margin-bottom: 4px; }
.bx-label { color: #333; margin-bottom: 6px; }
.bx-h { font-weight: bold; margin: 8px 0 2px; }
.bx-tab { border-collapse: collapse; }
.bx-tab td { border-top: 1px solid #e4e4e4; padding: 2px 6px 2px 0; vertical-align: top; }
.bx-ok { color: #1a7f1a; white-space: nowrap; }
.bx-bad { color: #c01c1c; white-space: nowrap; }
pre { background: #f4f4f4; padding: 6px; white-space: pre-wrap; word-break: break-all; }
"""


def _esc(text: str) -> str:
    import html

    return html.escape(text)
