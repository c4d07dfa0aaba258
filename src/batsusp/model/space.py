"""The design space of a config: its ``sweep:`` axes (dotted key paths → lists of values).

A sweep config is a design config plus ``sweep:``; the space is the Cartesian product of the
axes, with ``isolator.count: auto`` standing for every count whose symmetric layout puts the
static load inside the part's rated range (docs/model.md §9). Static pruning by the one static
verdict, :func:`batsusp.model.feasibility.static_rules` (load range, isolator geometry, engage
fraction, area per point, bump stop stack plus engage gap inside the clearance), runs before
any simulation, and every removed design is attributed to the first rule it fails.
"""

from __future__ import annotations

import copy
import hashlib
import itertools
import json
import re
from dataclasses import dataclass, field

import numpy as np
from pydantic import ValidationError

from ..core.errors import BatsuspError, ConfigError
from ..core.units import IN2_M2, IN_M
from . import geometry
from .catalog import Isolator
from .config import DesignConfig, format_validation_error
from .design import Design, design_from_config, resolve_isolator
from .geometry import LAYOUTS, layout_points
from .requirements import silicone_area_in2  # noqa: F401 (part of this module's API: the sweep's column)

# --------------------------------------------------------------------------- parts and static tables

def _part_specs(cfg: DesignConfig) -> list:
    sweep = cfg.sweep or {}
    parts = sweep.get("isolator.part", [cfg.isolator.part])
    if not isinstance(parts, list) or not parts:
        raise ConfigError("sweep.isolator.part: needs a non-empty list of catalogue parts")
    return parts


def _config_parts(cfg: DesignConfig) -> list[Isolator]:
    """The isolator parts a config names: its ``sweep: isolator.part`` list, else its one part."""
    return [resolve_isolator(p) for p in _part_specs(cfg)]


def _static_result(cfg: DesignConfig):
    """Static feasibility (Eq 7-1/7-3, Eq 7-2) of every part and layout count the config names."""
    from .feasibility import static_designs

    return static_designs(cfg.assembly, _config_parts(cfg), cfg.battery.mass_kg,
                          None if cfg.isolator_bay_in is None else cfg.isolator_bay_in * IN_M,
                          cfg.clearance_in.x * IN_M)


def static_space(cfg: DesignConfig) -> list:
    """``(label, StaticDesign, Design)`` for every statically feasible isolator design of the
    config's parts (Tables 7-1/7-3), each with the config's bump stops and damping."""
    spec_of = {resolve_isolator(p).part: p for p in _part_specs(cfg)}
    out = []
    for sd in _static_result(cfg).feasible:
        c = copy.deepcopy(cfg)
        c.isolator.part = spec_of[sd.part]
        c.isolator.points = list(sd.sim_points)
        c.isolator.count = None
        c.name = f"{cfg.name}-{sd.label}"
        out.append((sd.label, sd, design_from_config(c)))
    return out


# --------------------------------------------------------------------------- sweep axes

_ISOLATOR_AXIS = "isolator.part×count"  # the composite (part, count, points) axis


@dataclass
class Axis:
    path: str
    values: list


def _set_path(data: dict, path: str, value):
    """Set a dotted key in ``data``, copying each mapping on the way (the base stays shared and untouched)."""
    keys = path.split(".")
    node = data
    for i, k in enumerate(keys[:-1]):
        if isinstance(node, dict) and node.get(k) is None and not (i == 1 and keys[0] == "bump_stops"):
            node[k] = {}  # a section with defaults (damping, bump_stops) may be absent from the base
        if not isinstance(node, dict) or k not in node or node[k] is None:
            where = ".".join(keys[: i + 1])
            raise ConfigError(f"sweep.{path}: the base config has no {where}; give it there first "
                              f"(or sweep {where} with whole mappings)")
        node[k] = dict(node[k])
        node = node[k]
    if value is None and len(keys) >= 2 and keys[0] == "bump_stops" and len(keys) == 2:
        node.pop(keys[-1], None)  # sweeping a whole group: null = no stop in that direction
    elif isinstance(value, (int, float, str, type(None))):
        node[keys[-1]] = value  # immutable: no copy needed
    else:
        node[keys[-1]] = copy.deepcopy(value)


def _check_path(path: str):
    """The dotted path names a schema field (bump_stops.<group>.<field>, damping.zeta_low, …)."""
    keys = path.split(".")
    model = DesignConfig
    for i, k in enumerate(keys):
        fields = getattr(model, "model_fields", None)
        if fields is None:
            raise ConfigError(f"sweep.{path}: {'.'.join(keys[:i])} has no sub-keys")
        if model is DesignConfig and k == "sweep":
            raise ConfigError("sweep.sweep: a sweep cannot sweep itself")
        if k not in fields:
            raise ConfigError(f"sweep.{path}: unknown key {k!r}; allowed: {', '.join(fields)}")
        ann = fields[k].annotation
        if k == "bump_stops":
            if i + 1 >= len(keys):
                return  # whole bump stop designs: each value maps groups to stops (paired variants)
            group = keys[i + 1]
            if group not in geometry.GROUPS:
                raise ConfigError(f"sweep.{path}: group {group!r}; allowed: {', '.join(geometry.GROUPS)}")
            from .config import BumpStopConfig

            rest = keys[i + 2:]
            if rest and rest[0] not in BumpStopConfig.model_fields:
                raise ConfigError(f"sweep.{path}: unknown key {rest[0]!r}; allowed: {', '.join(BumpStopConfig.model_fields)}")
            if len(rest) > 1:
                raise ConfigError(f"sweep.{path}: too deep")
            return
        nxt = None
        for cand in (ann, *getattr(ann, "__args__", ())):
            if isinstance(cand, type) and hasattr(cand, "model_fields"):
                nxt = cand
        if i + 1 < len(keys) and nxt is None:
            raise ConfigError(f"sweep.{path}: {k} has no sub-keys")
        model = nxt


def _parse_axes(cfg: DesignConfig, base: dict) -> list[Axis]:
    """The sweep axes, each value checked against the schema and the catalogues.

    Combinations that a single value cannot be blamed for (e.g. a sheet thickness over one
    material's maximum) are pruned later, with their reason, not rejected here.
    """
    sweep = dict(cfg.sweep or {})
    axes = []
    count = sweep.pop("isolator.count", None)
    parts = sweep.pop("isolator.part", None)
    points = sweep.pop("isolator.points", None)
    if count is not None or parts is not None or points is not None:
        axes.append(Axis(_ISOLATOR_AXIS, _isolator_values(cfg, parts, count, points)))
    for path, values in sweep.items():
        _check_path(path)
        if not isinstance(values, list) or not values:
            raise ConfigError(f"sweep.{path}: needs a non-empty list of values (got {values!r})")
        for i, v in enumerate(values):
            trial = copy.deepcopy(base)
            trial.pop("sweep", None)
            _set_path(trial, path, v)
            try:
                DesignConfig.model_validate(trial)
            except ValidationError as exc:
                raise ConfigError(f"sweep.{path}[{i}]: " + format_validation_error(exc)) from None
            _check_catalogue_value(path, i, v)
        axes.append(Axis(path, values))
    return axes


def _check_catalogue_value(path, i, v):
    from . import catalog

    if path.endswith(".material") and isinstance(v, str) and v != "linear":
        try:
            catalog.silicone(v)
        except BatsuspError as exc:
            raise ConfigError(f"sweep.{path}[{i}]: {exc}") from None


def _isolator_values(cfg, parts, count, points) -> list:
    """(part spec, points) pairs of the composite isolator axis."""
    from .feasibility import load_ok

    if parts is None:
        parts = [cfg.isolator.part]
    if not isinstance(parts, list) or not parts:
        raise ConfigError("sweep.isolator.part: needs a non-empty list of catalogue parts")
    resolved = []
    for i, p in enumerate(parts):
        try:
            resolved.append((p, resolve_isolator(p)))
        except ConfigError as exc:
            raise ConfigError(f"sweep.isolator.part[{i}]: {exc}") from None
    layouts = LAYOUTS[cfg.assembly]
    if points is not None:
        if not isinstance(points, list) or not points or not all(isinstance(x, list) for x in points):
            raise ConfigError("sweep.isolator.points: needs a non-empty list of point lists")
        return [(p, list(pts)) for p, _ in resolved for pts in points]
    if count is None or count == "auto":
        counts = None
    elif isinstance(count, list) and count and all(isinstance(c, int) for c in count):
        bad = [c for c in count if c not in layouts]
        if bad:
            raise ConfigError(f"sweep.isolator.count: {bad} have no symmetric layout; allowed: "
                              + ", ".join(map(str, layouts)) + ", or auto")
        counts = count
    else:
        raise ConfigError(f"sweep.isolator.count: {count!r} not allowed; allowed: auto or a list of "
                          + ", ".join(map(str, layouts)))
    out = []
    for spec, iso in resolved:
        for c in counts or layouts:
            if counts is None and not load_ok(iso, cfg.battery.mass_kg, c):
                continue  # auto: only counts inside the static load range
            out.append((spec, layout_points(cfg.assembly, c)))
    if not out:
        raise ConfigError("sweep.isolator.count: auto found no count inside any part's static load range")
    return out


# --------------------------------------------------------------------------- enumeration

@dataclass
class Space:
    """The enumerated, pruned design space of a sweep config."""

    cfg: DesignConfig
    base: dict
    axes: list
    kept: np.ndarray  # (n_kept, n_axes) value indices
    total: int
    pruned: dict = field(default_factory=dict)  # rule -> designs removed

    def __len__(self):
        return int(self.kept.shape[0])

    def config_dict(self, i: int) -> dict:
        data = dict(self.base)
        data.pop("sweep", None)
        for axis, vi in zip(self.axes, self.kept[i]):
            _apply(data, axis, axis.values[int(vi)])
        return data

    def design(self, i: int) -> Design:
        return design_from_config(DesignConfig.model_validate(self.config_dict(i)))

    def designs(self, start: int, stop: int) -> list[Design]:
        """Designs ``start`` to ``stop - 1``, equal to ``[self.design(i) for i in range(start, stop)]``
        but built from the parts they share: a chunk of a 16k-design space builds a few dozen
        designs from their configs, not 256 (benchmarks/README.md, end to end).

        :func:`batsusp.model.design.design_from_config` builds a design's damping from the config's
        ``damping`` section alone and each stop group from its own ``bump_stops.<group>`` section
        (with the battery's size and the catalogues, which are in the other sections); so a
        design is the design of the first index with its other sections, with the damping of
        the first with its damping section and each group of the first with that group's
        section. The designs share those parts (as they share catalogue parts): treat them as
        read-only (``dataclasses.replace`` to change one). ``tests/test_rows_chunked.py``
        checks the equality on spaces that sweep every kind of section.
        """
        parts = self.__dict__.setdefault("_parts", {})
        if len(parts) > 65536:
            parts.clear()
        sections = _sections(self.axes)
        out = []
        for i in range(start, stop):
            combo = self.kept[i].tolist()
            keys = {s: tuple(combo[j] for j in idx) for s, idx in sections.items()}
            other = keys.pop("other")
            template = parts.get(("design", other))
            if template is None:
                template = parts[("design", other)] = self.design(i)
            pieces = {}
            for s, k in keys.items():
                piece = parts.get((s, other, k), parts)  # parts: a sentinel (a group may be None)
                if piece is parts:
                    built = self.design(i)
                    piece = built.damping if s == "damping" else built.bumps.get(s)
                    parts[(s, other, k)] = piece
                pieces[s] = piece
            if not pieces:
                out.append(copy.copy(template))  # every axis in the other sections: its own design
                continue
            groups = {g: pieces.get(g, template.bumps.get(g)) for g in geometry.GROUPS}
            present = tuple(g for g in geometry.GROUPS if groups[g] is not None)
            order = parts.get(("order", other, present))
            if order is None:  # the groups' order is the config's (a group swept in from null comes last)
                order = parts[("order", other, present)] = tuple(self.design(i).bumps)
            # a shallow copy keeps the template's memoised travel (it depends on the isolator alone)
            d = copy.copy(template)
            d.damping, d.bumps = pieces.get("damping", template.damping), {g: groups[g] for g in order}
            out.append(d)
        return out


def _apply(data, axis, value):
    if axis.path == _ISOLATOR_AXIS:
        spec, points = value
        data["isolator"] = {"part": copy.deepcopy(spec), "points": list(points)}
    else:
        _set_path(data, axis.path, value)


def _sections(axes) -> dict:
    """Axis indices by the config section each axis sets: ``damping``, a stop group
    (``bump_stops.<group>`` and its fields), or ``other`` (everything else, the whole
    ``bump_stops`` mapping included)."""
    out: dict = {"other": []}
    for j, axis in enumerate(axes):
        keys = axis.path.split(".")
        if keys[0] == "damping":
            out.setdefault("damping", []).append(j)
        elif keys[0] == "bump_stops" and len(keys) >= 2:
            out.setdefault(keys[1], []).append(j)
        else:
            out["other"].append(j)
    return out


#: sweep axes no static rule reads (feasibility.static_rules): a stop's stiffness and damping ratio
_STATIC_FREE = re.compile(r"bump_stops\.(x|y|top|bottom)\.(stiffness_n_m|zeta)")


def build_space(cfg: DesignConfig, base: dict) -> Space:
    """Enumerate the Cartesian product of the axes and prune it by the static rules."""
    from .feasibility import RULE_GEOMETRY, RULE_LOAD, static_rules

    axes = _parse_axes(cfg, base)
    sizes = [len(a.values) for a in axes]
    total = int(np.prod(sizes)) if sizes else 1
    pruned: dict = {}
    kept = []
    # the isolator rules depend on the isolator axis alone: decide them once per value
    iso_verdict = {}
    # a stop's stiffness and damping ratio enter no static rule, and building a design checks
    # no more of them than whether they are given: combinations that differ only there share
    # one verdict (a 16k-design space of linear stiffnesses builds a few dozen designs, not 16k)
    free = [bool(_STATIC_FREE.fullmatch(a.path)) for a in axes]
    verdicts: dict = {}
    for combo in itertools.product(*[range(s) for s in sizes]) if sizes else [()]:
        skey = tuple((axis.values[vi] is None) if f else vi for axis, vi, f in zip(axes, combo, free))
        if skey in verdicts:
            rule = verdicts[skey]
            if rule is None:
                kept.append(combo)
            else:
                pruned[rule] = pruned.get(rule, 0) + 1
            continue
        data = dict(base)
        data.pop("sweep", None)
        for axis, vi in zip(axes, combo):
            _apply(data, axis, axis.values[vi])
        try:
            design = design_from_config(DesignConfig.model_validate(data))
        except (ConfigError, ValidationError) as exc:
            msg = str(exc) if isinstance(exc, ConfigError) else format_validation_error(exc)
            rule = f"invalid combination: {msg.split(':')[0]}"
        else:
            # the one static verdict (feasibility.static_rules); its isolator rules depend on
            # the isolator alone, so a design whose isolator failed skips the rest
            ikey = (design.isolator.part, tuple(design.iso_points))
            rule = iso_verdict.get(ikey)
            if rule is None:
                broken = static_rules(design)
                rule = broken[0][0] if broken else None
                if rule in (RULE_LOAD, RULE_GEOMETRY):
                    iso_verdict[ikey] = rule
        verdicts[skey] = rule
        if rule is None:
            kept.append(combo)
        else:
            pruned[rule] = pruned.get(rule, 0) + 1
    kept_arr = np.array(kept, dtype=np.int32).reshape(len(kept), len(axes))
    return Space(cfg, base, axes, kept_arr, total, pruned)


# --------------------------------------------------------------------------- flat parameters

_GROUP_FIELDS = ("material", "sheets", "sheet_thickness_in", "area_in2", "points", "engage_frac", "stiffness_n_m", "zeta")
#: every parameter column of a sweep row (what :func:`design_params` returns, what design_id hashes);
#: the other columns are metrics, and :mod:`batsusp.tools.export` reads only these
PARAMETER_COLUMNS = (
    "assembly", "battery_mass_kg", "battery_size_m", "isolator_part", "isolator_count", "isolator_points",
    "damping_zeta_low", "damping_zeta_high", "damping_breakpoint_frac", "damping_extra_zeta",
    "damping_constant_zeta", "stiffness", "substeps_setting",
    *(f"clearance_{k}_in" for k in ("x", "y", "top", "bottom")),
    *(f"bump_{g}_{f}" for g in geometry.GROUPS for f in _GROUP_FIELDS),
)


def _config_number(si: float, unit: float) -> float:
    """The config's own number behind an SI value that :func:`batsusp.model.design.design_from_config`
    computed as ``number * unit`` (inches → metres): the shortest decimal that gives exactly
    ``si`` again, so 0.75 in stays 0.75, not the 0.7499999999999999 of ``si / unit``.

    Examples
    --------
    >>> 0.75 * 0.0254 / 0.0254
    0.7499999999999999
    >>> _config_number(0.75 * 0.0254, 0.0254)
    0.75
    """
    for digits in range(1, 18):
        v = float(f"{si / unit:.{digits}g}")
        if v * unit == si:
            return v
    return si / unit


def material_name(material) -> str:
    """A silicone's name in the parameter columns: the catalogue's name, or for an inline
    material (all named "inline") its coefficients, so designs that differ in them differ in
    ``design_id`` (and :mod:`batsusp.tools.export` finds the mapping they came from)."""
    if material.kind != "inline":
        return material.name
    c1, c2, c3 = material.c_psi
    return f"inline(c1_psi={c1:.12g}, c2_psi={c2:.12g}, c3_psi={c3:.12g}, max_strain_frac={material.max_strain_frac:.12g})"


def part_name(iso: Isolator) -> str:
    """An isolator's name in the parameter columns: its part name, or for an inline part given
    without ``name:`` its SI values (as :func:`material_name`). Two inline parts given the same
    ``name:`` are taken to be the same part."""
    if iso.family != "inline" or iso.part != "inline":
        return iso.part
    return "inline(" + ", ".join(f"{k}={v:.12g}" for k, v in sorted(iso.values.items()) if v is not None) + ")"


def design_params(design: Design) -> dict:
    """The design's parameters as flat columns with units in their names (what design_id hashes).

    Lengths and areas are the config's own numbers in inches (:func:`_config_number`), so a
    column compares equal to the value its config gave (``df.clearance_y_in == 0.75``)."""
    head, tail = _context_params(design)
    out = {**head, **_damping_params(design.damping), **tail}
    for g in geometry.GROUPS:
        out.update(_group_params(g, design.bumps.get(g)))
    return out


def _context_params(design: Design) -> tuple[dict, dict]:
    """The columns of everything but the damping and the stops: those before the damping
    columns and those after them."""
    head = {
        "assembly": design.assembly,
        "battery_mass_kg": design.mass_kg,
        "battery_size_m": [float(s) for s in design.size_m],
        "isolator_part": part_name(design.isolator),
        "isolator_count": design.n_iso,
        "isolator_points": [int(p) for p in design.iso_points],
    }
    tail = {"stiffness": design.stiffness,
            "substeps_setting": str(design.substeps)}  # "auto" or the config's integer; the row's ``substeps`` is what ran
    for k in ("x", "y", "top", "bottom"):
        tail[f"clearance_{k}_in"] = _config_number(design.clearance_m[k], IN_M)
    return head, tail


def _damping_params(d) -> dict:
    return {"damping_zeta_low": d.zeta_low, "damping_zeta_high": d.zeta_high,
            "damping_breakpoint_frac": d.breakpoint_frac, "damping_extra_zeta": d.extra_zeta,
            "damping_constant_zeta": np.nan if d.constant_zeta is None else d.constant_zeta}


def _group_params(g: str, b) -> dict:
    """The columns of stop group ``g`` (``b`` None: no stop there)."""
    if b is None:
        return {f"bump_{g}_material": None, f"bump_{g}_sheets": 0, f"bump_{g}_sheet_thickness_in": np.nan,
                f"bump_{g}_area_in2": np.nan, f"bump_{g}_points": [], f"bump_{g}_engage_frac": np.nan,
                f"bump_{g}_stiffness_n_m": np.nan, f"bump_{g}_zeta": np.nan}
    return {f"bump_{g}_material": "linear" if b.is_linear else material_name(b.material),
            f"bump_{g}_sheets": 0 if b.is_linear else b.sheets,
            f"bump_{g}_sheet_thickness_in": np.nan if b.is_linear else _config_number(b.sheet_thickness_m, IN_M),
            f"bump_{g}_area_in2": np.nan if b.is_linear else _config_number(b.area_m2, IN2_M2),
            f"bump_{g}_points": [int(p) for p in b.points],
            f"bump_{g}_engage_frac": b.engage_frac,
            f"bump_{g}_stiffness_n_m": b.stiffness_n_m if b.is_linear else np.nan,
            f"bump_{g}_zeta": b.zeta}


def _canonical(params: dict) -> dict:
    """The values design_id hashes: floats as repr rounded to 12 digits, NaN as null."""
    def norm(v):
        if isinstance(v, float):
            return None if v != v else repr(round(v, 12))  # v != v: NaN
        if isinstance(v, (np.integer,)):
            return int(v)
        return v

    return {k: norm(v) if not isinstance(v, list) else [norm(x) for x in v] for k, v in params.items()}


def design_id(params: dict) -> str:
    """A stable id: the first 16 hex digits of SHA-256 over the parameters' canonical JSON."""
    text = json.dumps(_canonical(params), sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:16]


def _column_section(column: str) -> str:
    if column.startswith("damping_"):
        return "damping"
    if column.startswith("bump_"):
        return column[5:column.index("_", 5)]
    return "context"


#: PARAMETER_COLUMNS in design_id's (sorted) order, cut into runs of one section each: the
#: canonical JSON of a design is its sections' pieces of JSON in this order
_ID_RUNS = [(section, tuple(cols)) for section, cols in
            itertools.groupby(sorted(PARAMETER_COLUMNS), key=_column_section)]


def designs_params(designs: list[Design]) -> tuple[list[dict], list[str]]:
    """:func:`design_params` and :func:`design_id` of many designs, equal to calling them on
    each, with the work done once per part the designs share (their context, damping and each
    stop group: :meth:`Space.designs` builds a chunk from shared parts).

    A design's canonical JSON is the concatenation of its sections' runs of sorted columns
    (:data:`_ID_RUNS`), so each part's piece of JSON is encoded once and only the SHA-256 is
    per design.

    Parameters
    ----------
    designs : list of Design
        Any designs; parts are recognised by identity (the same isolator, clearance, damping
        or stop group object), so designs built one by one share little and cost as before.

    Returns
    -------
    (list of dict, list of str)
        The parameter columns and the id of every design, in order.
    """
    memo: dict = {}  # parts by key; every design (and so every id() in a key) lives through this call

    def get(key, make):
        got = memo.get(key)
        if got is None:
            cols = make()
            flat = cols if isinstance(cols, dict) else {**cols[0], **cols[1]}
            text = {r: json.dumps(_canonical({c: flat[c] for c in run}), sort_keys=True)[1:-1]
                    for r, (_, run) in enumerate(_ID_RUNS) if run[0] in flat}
            got = memo[key] = (cols, text)
        return got

    params, ids = [], []
    for d in designs:
        (head, tail), text = get(("context", id(d.isolator), id(d.clearance_m), d.assembly, d.mass_kg,
                                  tuple(d.size_m), tuple(d.iso_points), d.stiffness, str(d.substeps)),
                                 lambda: _context_params(d))  # noqa: B023 (called at once)
        damping, damping_text = get(("damping", id(d.damping)), lambda: _damping_params(d.damping))  # noqa: B023
        p = {**head, **damping, **tail}
        text = {**text, **damping_text}
        for g in geometry.GROUPS:
            b = d.bumps.get(g)
            cols, group_text = get((g, id(b)), lambda g=g, b=b: _group_params(g, b))
            p.update(cols)
            text.update(group_text)
        params.append(p)
        canonical = "{" + ", ".join(text[r] for r in range(len(_ID_RUNS))) + "}"
        ids.append(hashlib.sha256(canonical.encode()).hexdigest()[:16])
    return params, ids


# --------------------------------------------------------------------------- the tables the CLI prints

def _point_ranges(points) -> str:
    """1,2,3,4,5,6,10,26 -> '1-5, 6, 10, 26' (the thesis' notation: runs within a column of 5)."""
    out, run = [], [points[0]] if points else []
    for p in points[1:]:
        if p == run[-1] + 1 and (p - 1) // 5 == (run[-1] - 1) // 5:
            run.append(p)
        else:
            out.append(run)
            run = [p]
    if run:
        out.append(run)
    return ", ".join(f"{r[0]}-{r[-1]}" if len(r) > 2 else ", ".join(map(str, r)) for r in out)


def static_tables(cfg: DesignConfig) -> list:
    """Tables 7-1 / 7-3 for a config's parts: the statically feasible isolator designs and the
    rejected ones with their rule (:class:`batsusp.core.tables.Table`, ``feasible`` and ``rejected``)."""
    from ..core.tables import Column, Table

    res = _static_result(cfg)
    rows = []
    for d in res.feasible:
        note = ("" if d.geometry == "pass" else "(geometry not checked)") + ("" if d.points == d.sim_points else " *")
        rows.append({"design": d.label, "part": d.part, "load_min_lbf": d.load_min_lbf, "load_max_lbf": d.load_max_lbf,
                     "mg_over_load_max": round(d.mg_over_load_max, 4),
                     "mg_over_load_min": None if d.mg_over_load_min is None else round(d.mg_over_load_min, 4),
                     "count": d.count, "d_static_in": round(d.d_static_in, 4), "d_static_m": d.d_static_m,
                     "points": d.points, "simulated_points": d.sim_points, "geometry": d.geometry, "note": note.strip()})
    title = {"stacked": "stacked battery configuration (cf. Table 7-1)", "single": "single battery configuration (cf. Table 7-3)"}
    notes = [f"  * as printed in the thesis: {len(r['points'])} points for {r['count']} isolators; "
             f"simulations use {_point_ranges(r['simulated_points'])}" for r in rows if r["points"] != r["simulated_points"]]
    feasible = Table("feasible", rows, [
        Column("design", "Design", align="<"), Column("part", "Isolator", align="<"),
        Column("load_min_lbf", "Load_min", "lbf", ".0f"), Column("load_max_lbf", "Load_max", "lbf", ".0f"),
        Column("mg_over_load_max", "mg/Lmax", fmt=".2f"), Column("mg_over_load_min", "mg/Lmin", fmt=".2f"),
        Column("count", "#"), Column("d_static_in", "D_static", "in", ".4f"), Column("d_static_m", "D_static", "m", ".6f"),
        Column("points", "Attachment points", fmt=_point_ranges, align="<"), Column("note", "", align="<")],
        title=f"Statically-feasible isolator designs for the {title[cfg.assembly]}, m = {cfg.battery.mass_kg:g} kg",
        notes=notes)
    rejected = Table("rejected", [{"part": r.part, "count": r.count, "rule": r.rule} for r in res.rejected],
                     [Column("part", "Isolator", align="<"), Column("count", "#"), Column("rule", "Rejected by", align="<")],
                     title="Rejected:" if res.rejected else "")
    return [feasible, rejected]

