"""One readable label per design, from a sweep row's parameter columns or a :class:`Design`.

The sweep summary, the report, the figures and the optimiser all name designs through
:func:`design_label` (one design) or :func:`design_labels` (a set: columns that vary across the
set, such as clearances, are named too). A label reads, for stacked Design E::

    M6-140-10×10; x: HT-1250 4×0.125 in, 12 in²/pt at 5,10,15, engage 50 %; y: ...

isolator part × count, then per stop group the material with sheets × sheet thickness, the
silicone area per attachment point, the points and the engage fraction; a linear stop by its
stiffness per element and damping ratio instead of material and sheets.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence  # noqa: F401

_GROUPS = ("x", "y", "top", "bottom")
_GROUP_FIELDS = ("material", "sheets", "sheet_thickness_in", "area_in2", "points", "engage_frac", "stiffness_n_m", "zeta")
#: the Damping defaults (thesis values): damping columns are named when they differ from these
_DAMPING_DEFAULTS = {"damping_zeta_low": 0.05, "damping_zeta_high": 0.15, "damping_breakpoint_frac": 0.5,
                     "damping_extra_zeta": 0.0, "damping_constant_zeta": None}
_CLEARANCE_COLUMNS = tuple(f"clearance_{k}_in" for k in _GROUPS)
#: columns named only when they vary across the set labelled (``vary``)
_CONTEXT_COLUMNS = _CLEARANCE_COLUMNS + ("assembly", "battery_mass_kg", "battery_size_m", "stiffness", "substeps_setting")


def _missing(v) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


def _num(v, fmt: str = "g") -> str:
    return format(float(v), fmt)


def _points(points) -> str:
    """Attachment points, runs of three or more written a–b: 1–5,26–30."""
    pts = [int(p) for p in points]
    out, i = [], 0
    while i < len(pts):
        j = i
        while j + 1 < len(pts) and pts[j + 1] == pts[j] + 1:
            j += 1
        out.append(f"{pts[i]}–{pts[j]}" if j - i >= 2 else ",".join(map(str, pts[i:j + 1])))
        i = j + 1
    return ",".join(out)


def _stiffness(k: float) -> str:
    k = float(k)
    return f"{k / 1e6:.4g} MN/m" if abs(k) >= 1e6 else f"{k / 1e3:.4g} kN/m"


def _material_zeta(name: str) -> float | None:
    from ..core.errors import BatsuspError
    from . import catalog

    try:
        return catalog.silicone(name).zeta
    except (BatsuspError, KeyError):
        return None


def _group_label(params: Mapping, g: str) -> str | None:
    """One stop group's part of the label, or None when the design has no stop there."""
    m = params.get(f"bump_{g}_material")
    if _missing(m) or m == "":
        return None
    p = lambda f: params.get(f"bump_{g}_{f}")  # noqa: E731
    zeta = p("zeta")
    if m == "linear":
        what = f"linear {_stiffness(p('stiffness_n_m'))}" + ("" if _missing(zeta) else f" ζ {_num(zeta)}")
    else:
        what = f"{m} {int(p('sheets'))}×{_num(p('sheet_thickness_in'))} in, {_num(p('area_in2'))} in²/pt"
        if not _missing(zeta) and _material_zeta(m) != float(zeta):
            what += f" ζ {_num(zeta)}"
    return f"{g}: {what} at {_points(p('points'))}, engage {100 * float(p('engage_frac')):.3g} %"


def _damping(params: Mapping, vary) -> list[str]:
    def shown(col):
        v, default = params.get(col), _DAMPING_DEFAULTS[col]
        differs = (not _missing(v)) if default is None else (_missing(v) or float(v) != default)
        return col in vary or differs

    out = []
    if shown("damping_zeta_low") or shown("damping_zeta_high"):
        out.append(f"ζ {_num(params['damping_zeta_low'])}/{_num(params['damping_zeta_high'])}")
    if shown("damping_breakpoint_frac"):
        out.append(f"ζ break {100 * float(params['damping_breakpoint_frac']):.3g} %")
    if shown("damping_extra_zeta"):
        out.append(f"+ζ {_num(params['damping_extra_zeta'])}")
    if shown("damping_constant_zeta"):
        c = params.get("damping_constant_zeta")
        out.append("ζ const " + ("none" if _missing(c) else _num(c)))
    return out


def _as_params(params):
    """A Design's parameter columns (:func:`batsusp.model.space.design_params`); rows pass through."""
    from .design import Design

    if isinstance(params, Design):
        from .space import design_params

        return design_params(params)
    return params


def _standard_points(params: Mapping) -> bool:
    from .geometry import LAYOUTS, layout_points

    asm, n = params.get("assembly"), params.get("isolator_count")
    if asm not in LAYOUTS or _missing(n) or int(n) not in LAYOUTS[asm]:
        return False
    return [int(p) for p in params["isolator_points"]] == layout_points(asm, int(n))


def design_label(params, vary: Iterable[str] = ()) -> str:
    """A design's label: ``M6-140-10×10; top: HT-1250 3×0.125 in, 12 in²/pt at 1,5,26,30, engage 50 %; …``.

    Parameters
    ----------
    params : Mapping or Design
        A sweep row (or :func:`batsusp.model.space.design_params`) with the parameter columns
        ``isolator_part``, ``isolator_count``, ``isolator_points``, ``damping_*``,
        ``clearance_*_in`` and ``bump_<g>_material|sheets|sheet_thickness_in|area_in2|points|
        engage_frac|stiffness_n_m|zeta``; or a :class:`batsusp.model.design.Design`.
    vary : iterable of str
        Columns that vary over the set of designs being labelled (:func:`varying_columns`):
        clearances and the other context columns are named only then; damping columns are
        named when they vary or differ from the thesis defaults.

    Returns
    -------
    str
        Isolator part × count (and its points when they are not the count's standard layout);
        per stop group the material, sheets × sheet thickness, area per point, points and
        engage fraction (a linear stop: stiffness per element and ζ); then damping, clearance
        and any other varying column.
    """
    params = _as_params(params)
    vary = set(vary)
    head = f"{params['isolator_part']}×{int(params['isolator_count'])}"
    if "isolator_points" in params and not _standard_points(params):
        head += f" at {_points(params['isolator_points'])}"
    parts = [head] + [s for g in _GROUPS if (s := _group_label(params, g)) is not None] + _damping(params, vary)
    clear = [c for c in _CLEARANCE_COLUMNS if c in vary]
    if clear:
        parts.append("clearance " + ", ".join(f"{c.split('_')[1]} {_num(params[c])}" for c in clear) + " in")
    for c in _CONTEXT_COLUMNS:
        if c in vary and c not in _CLEARANCE_COLUMNS:
            parts.append(f"{c} {params[c]}")
    return "; ".join(parts)


def short_label(params, vary: Iterable[str] = (), width: int = 80) -> str:
    """A design's label in at most ``width`` characters, for terminal tables: the content of
    :func:`design_label` written compactly (per stop group ``top e50% HT-1260 3×0.125in
    18in²@1,3,5,26,28,30``: engage, material, sheets × thickness, area per point @ points), cut with ``…`` where
    it is still longer. The full label stays in the report and ``batsusp export-design``.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config
    >>> print(short_label(design_from_config(load_config("stacked_standards")), width=120))
    M6-140-10×10; top e50% HT-1260 3×0.125in 18in²@1,3,5,26,28,30; bottom e50% HT-1260 3×0.125in 18in²@1,5,26,30
    >>> len(short_label(design_from_config(load_config("stacked")), width=60))
    60
    """
    return _cut("; ".join(short_label_parts(params, vary)), width)


def _cut(text: str, width: int) -> str:
    return text if len(text) <= width else text[: width - 1].rstrip("; ") + "…"


def short_label_parts(params, vary: Iterable[str] = ()) -> list[str]:
    """The parts of :func:`short_label` (isolator, one per stop group, damping and context),
    so a table of several designs can name what they share once."""
    params = _as_params(params)
    full = design_label(params, vary)
    groups = []
    for g in _GROUPS:
        m = params.get(f"bump_{g}_material")
        if _missing(m) or m == "":
            continue
        p = lambda f: params.get(f"bump_{g}_{f}")  # noqa: E731
        at, zeta = f"@{_points(p('points'))}", p("zeta")
        if m == "linear":
            what = (f"linear {_stiffness(p('stiffness_n_m')).replace(' ', '')}{at}"
                    + ("" if _missing(zeta) else f" ζ{_num(zeta)}"))
        else:
            what = f"{m} {int(p('sheets'))}×{_num(p('sheet_thickness_in'))}in {_num(p('area_in2'))}in²{at}"
            if not _missing(zeta) and _material_zeta(m) != float(zeta):
                what += f" ζ{_num(zeta)}"
        groups.append(f"{g} e{100 * float(p('engage_frac')):.3g}% {what}")
    head = full.split("; ")[0]
    tail = [part for part in full.split("; ")[1:] if part.split(":")[0] not in _GROUPS]  # damping, context
    return [head, *groups, *tail]


def legend(rows, vary: Iterable[str] = (), width: int = 100) -> list[str]:
    """Lines naming each design of ``rows`` (mappings with ``design_id`` and the parameter
    columns) once, in order, every line within ``width``: first the parts of
    :func:`short_label_parts` all of them share, then per design id the parts that differ.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config
    >>> from batsusp.model.space import design_params
    >>> rows = [{**design_params(design_from_config(load_config(c))), "design_id": c}
    ...         for c in ("single_F", "trade_thickness", "trade_damping")]
    >>> for line in legend(rows):
    ...     print(line)
      all:             M10-215-08×4
      single_F         x e50% HT-1250 6×0.125in 12in²@1,5,11,15; top e75% HT-1250 2×0.125in 12in²@1,5,2…
      trade_thickness  top e50% linear 100kN/m@1,5,26,30 ζ0.05; bottom e50% linear 1MN/m@1,5,26,30 ζ0.05
      trade_damping    top e50% HT-1260 2×0.125in 18in²@1,5,26,30
    """
    seen, designs = set(), []
    for r in rows:
        if r["design_id"] not in seen:
            seen.add(r["design_id"])
            designs.append((str(r["design_id"]), short_label_parts(r, vary)))
    if not designs:
        return []
    common = [p for p in designs[0][1] if all(p in parts for _, parts in designs)]
    pad = max(len("all:"), *(len(d) for d, _ in designs))
    out = [f"  {'all:':<{pad}}  {_cut('; '.join(common), width - pad - 4)}"] if common and len(designs) > 1 else []
    for d, parts in designs:
        rest = [p for p in parts if p not in common] if len(designs) > 1 else parts
        out.append(f"  {d:<{pad}}  {_cut('; '.join(rest), width - pad - 4) if rest else '(as all)'}")
    return out


def _key(v):
    if _missing(v):
        return None
    if isinstance(v, str):
        return v
    if hasattr(v, "__len__"):
        return tuple(_key(x) for x in v)
    return float(v)


def varying_columns(rows: Sequence[Mapping] | object) -> set[str]:
    """Context and damping columns whose values differ across ``rows`` (a DataFrame or mappings)."""
    if hasattr(rows, "to_dict") and hasattr(rows, "columns"):
        rows = rows.to_dict("records")
    rows = list(rows)
    cols = _CONTEXT_COLUMNS + tuple(_DAMPING_DEFAULTS)
    return {c for c in cols if len({_key(r.get(c)) for r in rows}) > 1}


def design_labels(rows) -> list[str]:
    """Labels of a set of designs (DataFrame rows, mappings or Designs), naming what varies among them."""
    if hasattr(rows, "to_dict") and hasattr(rows, "columns"):
        rows = rows.to_dict("records")
    rows = [_as_params(r) for r in rows]
    vary = varying_columns(rows)
    return [design_label(r, vary) for r in rows]
