"""From a sweep row back to a design: a runnable config that reproduces the row exactly.

A sweep row holds its design's parameters as flat columns (:data:`batsusp.model.space.PARAMETER_COLUMNS`,
the config's own numbers in inches) and every metric beside them. :func:`design_config` rebuilds
the design's config from the parameter columns alone (metric columns, including any added
later, are never read) plus what the sweep's manifest keeps of its config (name, inputs,
isolator bay, initial state, step check), and checks the result: the config's design must hash
to the row's ``design_id`` (:func:`batsusp.model.space.design_id`), else :class:`BatsuspError`. The
dict holds plain Python types only, so ``yaml.safe_dump`` writes it::

    df = batsusp.read_results("results/stacked")
    cfg = batsusp.design_config(df, df.design_id.iloc[0])
    res = batsusp.simulate(batsusp.design_from_config(batsusp.parse_config(cfg)), ...)
"""

from __future__ import annotations

import copy
import itertools
import math
from pathlib import Path

from ..core.errors import BatsuspError
from ..core.tables import plain
from ..model import geometry
from ..sweep.store import ATTRS_KEY, read_manifest

__all__ = ["ATTRS_KEY", "design_config", "plain", "row_config", "write_design_config"]


def _missing(v) -> bool:
    return v is None or (isinstance(v, float) and math.isnan(v))


def _row(df, design_id: str) -> dict:
    hit = df[df["design_id"] == design_id]
    if hit.empty:
        from difflib import get_close_matches

        near = get_close_matches(str(design_id), df["design_id"].unique().tolist(), n=3, cutoff=0.5)
        raise BatsuspError(f"design_id: {design_id!r} is not in the dataset"
                           + (f"; did you mean {', '.join(near)}?" if near else f" ({df['design_id'].nunique()} designs)"))
    return hit.iloc[0].to_dict()


def _source(source):
    """(rows DataFrame, manifest) of a dataset folder or of a frame read from one."""
    import pandas as pd

    if isinstance(source, pd.DataFrame):
        out = source.attrs.get(ATTRS_KEY)
        if out is None:
            raise BatsuspError("design_config: this DataFrame does not say which sweep it came from; read it with "
                               "batsusp.read_results(OUT), or pass the OUT folder itself")
        return source, read_manifest(out)
    man = read_manifest(source)
    return pd.read_parquet(source, columns=None), man


def _inline_candidates(raw: dict, key: str) -> list:
    """Every inline mapping given under ``key`` (``part`` or ``material``) anywhere in the config
    or its sweep values: the specs a design's inline part or material may have come from."""
    found = []

    def walk(node, parent=None):
        if isinstance(node, dict):
            for k, v in node.items():
                if k == key and isinstance(v, dict):
                    found.append(v)
                if parent == "sweep" and k.endswith("." + key) and isinstance(v, list):
                    found.extend(x for x in v if isinstance(x, dict))
                walk(v, k)
        elif isinstance(node, list):
            for v in node:
                walk(v, parent)

    walk(raw)
    unique = []
    for f in found:
        if f not in unique:
            unique.append(f)
    return unique


def _part_options(raw: dict, part: str) -> list:
    from ..model.catalog import isolators

    if part in isolators():
        return [part]
    from ..model.design import resolve_isolator
    from ..model.space import part_name

    opts = []
    for spec in _inline_candidates(raw, "part"):
        try:
            if part_name(resolve_isolator(spec)) == part:
                opts.append(spec)
        except BatsuspError:
            continue
    return opts or [part]


def _material_options(raw: dict, name: str) -> list:
    from ..model.catalog import inline_silicone, silicones
    from ..model.space import material_name

    if name == "linear" or name in silicones():
        return [name]
    opts = []
    for spec in _inline_candidates(raw, "material"):
        try:
            if material_name(inline_silicone(spec)) == name:
                opts.append(spec)
        except (KeyError, TypeError, ValueError):
            continue
    return opts or [name]


def _group_config(row: dict, g: str, material) -> dict | None:
    p = lambda f: row.get(f"bump_{g}_{f}")  # noqa: E731
    if _missing(p("material")):
        return None
    out = {"material": material, "points": [int(x) for x in p("points")], "engage_frac": float(p("engage_frac"))}
    if p("material") == "linear":
        out.update(stiffness_n_m=float(p("stiffness_n_m")), zeta=float(p("zeta")))
    else:
        out.update(sheets=int(p("sheets")), sheet_thickness_in=float(p("sheet_thickness_in")),
                   area_in2=float(p("area_in2")), zeta=float(p("zeta")))
    return out


def _absolute_inputs(inputs: list, config_dir: str) -> list:
    """Inputs given as files relative to the sweep's config, made absolute (the export runs anywhere)."""
    base = Path(config_dir or ".")
    out = []
    for spec in inputs:
        if isinstance(spec, str) and (base / spec).is_file():
            spec = str((base / spec).resolve())
        elif isinstance(spec, dict) and isinstance(spec.get("path"), str) and (base / spec["path"]).is_file():
            spec = {**spec, "path": str((base / spec["path"]).resolve())}
        out.append(spec)
    return out


def row_config(row, raw: dict, config_dir: str = "") -> dict:
    """The config of one sweep row: its parameter columns over the sweep's config ``raw``.

    Parameters
    ----------
    row : Mapping
        A sweep row (a ``pandas.Series`` or dict); only its ``design_id`` and parameter columns
        (:data:`batsusp.model.space.PARAMETER_COLUMNS`) are read.
    raw : dict
        The sweep's config as written (the manifest's ``config``): name, inputs and the keys no
        column holds (isolator bay, initial state, step check) come from it.
    config_dir : str
        The sweep config's folder: input files it names relatively are made absolute.

    Returns
    -------
    dict
        A design config (no ``sweep:``), plain Python types.

    Raises
    ------
    BatsuspError
        When no config built from the columns hashes to the row's ``design_id``.
    """
    from ..model.config import parse_config
    from ..model.design import design_from_config
    from ..model.space import PARAMETER_COLUMNS, design_id, design_params

    row = {k: plain(row[k]) for k in ("design_id", *PARAMETER_COLUMNS) if k in row}
    missing = [k for k in PARAMETER_COLUMNS if k not in row]
    if missing:
        raise BatsuspError(f"design_config: the row lacks the parameter columns {', '.join(missing)}")
    base = {k: copy.deepcopy(v) for k, v in raw.items() if k != "sweep"}
    base["name"] = f"{raw.get('name', 'design')}-{row['design_id']}"
    base["assembly"] = row["assembly"]
    base["battery"] = {"mass_kg": float(row["battery_mass_kg"]), "size_m": [float(s) for s in row["battery_size_m"]]}
    base["clearance_in"] = {k: float(row[f"clearance_{k}_in"]) for k in ("x", "y", "top", "bottom")}
    base["damping"] = {"zeta_low": row["damping_zeta_low"], "zeta_high": row["damping_zeta_high"],
                       "breakpoint_frac": row["damping_breakpoint_frac"], "extra_zeta": row["damping_extra_zeta"],
                       **({} if _missing(row["damping_constant_zeta"]) else {"constant_zeta": row["damping_constant_zeta"]})}
    base["stiffness"] = row["stiffness"]
    base["substeps"] = "auto" if row["substeps_setting"] == "auto" else int(row["substeps_setting"])
    base["inputs"] = _absolute_inputs(raw.get("inputs", ["severe_shock"]), config_dir)
    groups = [g for g in geometry.GROUPS if not _missing(row[f"bump_{g}_material"])]
    choices = [_part_options(raw, row["isolator_part"])] + [_material_options(raw, row[f"bump_{g}_material"]) for g in groups]
    tried = 0
    for combo in itertools.product(*choices):
        cfg = copy.deepcopy(base)
        cfg["isolator"] = {"part": copy.deepcopy(combo[0]), "points": [int(p) for p in row["isolator_points"]]}
        cfg["bump_stops"] = {g: _group_config(row, g, copy.deepcopy(m)) for g, m in zip(groups, combo[1:])}
        tried += 1
        try:
            design = design_from_config(parse_config(cfg, source="export"))
        except BatsuspError:
            continue
        if design_id(design_params(design)) == row["design_id"]:
            return plain(cfg)
    raise BatsuspError(f"design_config: no config built from the parameter columns of {row['design_id']} hashes back "
                       f"to it ({tried} tried); was the dataset written by another batsusp version?")


def design_config(source, design_id: str) -> dict:
    """A runnable config that reproduces the sweep row ``design_id`` exactly.

    Parameters
    ----------
    source : str, Path or pandas.DataFrame
        A sweep's dataset folder (``batsusp sweep … --out OUT``), or the frame
        :func:`batsusp.sweep.read_results` read from one (it remembers its folder in
        ``DataFrame.attrs``, filtered copies too).
    design_id : str
        The row's ``design_id``.

    Returns
    -------
    dict
        A design config of plain Python types (``yaml.safe_dump`` writes it), named
        ``<sweep name>-<design_id>``, with the sweep's inputs.

    Raises
    ------
    BatsuspError
        An unknown ``design_id`` (with the nearest ids), a folder without a manifest, or a frame
        that does not know its folder.

    Examples
    --------
    >>> import tempfile, yaml
    >>> from batsusp.sweep import run_sweep
    >>> from batsusp.core.paths import configs_dir
    >>> out = tempfile.mkdtemp()
    >>> cfg = yaml.safe_load((configs_dir() / "single_F.yaml").read_text())
    >>> cfg["inputs"] = [{"type": "half_sine", "axis": "z", "peak_g": 10, "duration_ms": 6, "length_s": 0.05,
    ...                   "sample_rate_hz": 2000, "kind": "shock", "name": "pulse"}]
    >>> cfg["bump_stops"] = {"x": cfg["bump_stops"]["x"]}
    >>> cfg["sweep"] = {"clearance_in.top": [0.75, 1.0]}
    >>> path = f"{out}/sweep.yaml"
    >>> _ = open(path, "w").write(yaml.safe_dump(cfg))
    >>> _ = run_sweep(path, f"{out}/res")
    >>> from batsusp.sweep import read_results
    >>> df = read_results(f"{out}/res")
    >>> row = df[df.clearance_top_in == 1.0].iloc[0]
    >>> exported = design_config(df, row.design_id)
    >>> exported["clearance_in"]["top"], "sweep" in exported, exported["bump_stops"]["x"]["sheets"]
    (1.0, False, 6)
    """
    df, man = _source(source)
    return row_config(_row(df, design_id), man["config"], man.get("config_dir", ""))


def write_design_config(source, design_id: str, path) -> Path:
    """:func:`design_config` written as YAML to ``path`` (folders made); returns the path."""
    import yaml

    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(yaml.safe_dump(design_config(source, design_id), sort_keys=False))
    return path
