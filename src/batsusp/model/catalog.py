"""Catalogues of wire rope isolators and silicone bump stop materials (docs/model.md §11).

Every value carries its source: ``thesis``, ``vendor`` or ``estimate:<rule>``; the rules are
written in ``catalogs/*/README.md`` and implemented here, once. Values are SI inside
(``kv_comp_n_m``, ``max_shear_m``, ``load_min_n``); files keep their native units, named in
their column or key names.
"""

from __future__ import annotations

import csv
import dataclasses
import functools
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import yaml

from ..core.errors import BatsuspError
from ..core.paths import catalog_dir
from ..core.units import DAN_N, IN_M, LBF_IN_N_M, LBF_N, PSI_PA

#: isolator fields, SI, in display order
_ISO_FIELDS = (
    "load_min_n", "load_max_n",
    "kv_comp_n_m", "ks_comp_n_m", "kv_tension_n_m", "ks_tension_n_m",
    "kv_shear_n_m", "ks_shear_n_m", "kv_roll_n_m", "ks_roll_n_m",
    "max_comp_m", "max_tension_m", "max_shear_m", "max_roll_m",
    "height_m", "width_m",
)
#: the fields a simulation needs
_ISO_REQUIRED = (
    "load_min_n", "load_max_n", "kv_comp_n_m", "ks_comp_n_m", "kv_tension_n_m", "ks_tension_n_m",
    "kv_shear_n_m", "ks_shear_n_m", "kv_roll_n_m", "ks_roll_n_m",
    "max_comp_m", "max_tension_m", "max_shear_m", "max_roll_m",
)
_UNIT_TO_SI = {"lbf_in": LBF_IN_N_M, "n_m": 1.0, "n_mm": 1000.0, "lbf": LBF_N, "n": 1.0,
               "dan": DAN_N, "in": IN_M, "mm": 1e-3, "m": 1.0}
_SI_UNIT = {"n_m": "n_m", "n": "n", "m": "m"}


def _split_native_key(key: str) -> tuple[str, float, str]:
    """'kv_comp_lbf_in' -> ('kv_comp_n_m', factor to SI, 'lbf_in')."""
    for unit in sorted(_UNIT_TO_SI, key=len, reverse=True):
        if key.lower().endswith("_" + unit):
            base = key[: -len(unit) - 1]
            si = {"lbf_in": "n_m", "n_mm": "n_m", "n_m": "n_m", "lbf": "n", "n": "n", "dan": "n",
                  "in": "m", "mm": "m", "m": "m"}[unit]
            return f"{base}_{si}", _UNIT_TO_SI[unit], unit
    raise BatsuspError(f"catalogue key {key!r} carries no unit (…_lbf_in, …_n_mm, …_in, …_mm, …_lbf, …_n)")


@dataclass(frozen=True)
class Isolator:
    """One wire rope isolator part: SI values, each with its source tag."""

    part: str
    family: str
    values: dict = field(default_factory=dict)
    sources: dict = field(default_factory=dict)
    analogue: str | None = None
    note: str = ""
    tolerances: dict = field(default_factory=dict)  # explicit ± fractions per field (catalogue or overlay)

    def get(self, name: str) -> float | None:
        return self.values.get(name)

    @property
    def complete(self) -> bool:
        return all(self.values.get(f) is not None for f in _ISO_REQUIRED if f != "load_min_n")

    def missing(self) -> list[str]:
        return [f for f in _ISO_REQUIRED if f != "load_min_n" and self.values.get(f) is None]

    def uses_estimates(self, names) -> bool:
        return any(str(self.sources.get(n, "")).startswith("estimate") for n in names)

    def tolerance(self, name: str) -> float:
        """± fraction of field ``name``: its explicit tolerance, else its source tag's
        (:data:`SOURCE_TOLERANCE`)."""
        if name in self.tolerances:
            return float(self.tolerances[name])
        return source_tolerance(self.sources.get(name, ""))


@dataclass(frozen=True)
class Silicone:
    """A bump stop material: pressure p(ε%) = C1·ε% + C2·ε%² + C3·ε%³ in psi (Eq 4-7)."""

    name: str
    kind: str  # foam | solid | inline
    c_psi: tuple  # (C1, C2, C3), psi per %^k
    max_strain_frac: float
    zeta: float = 0.05  # section 4.4.2
    default_sheet_thickness_in: float | None = None
    max_sheet_thickness_in: float | None = None
    sources: dict = field(default_factory=dict, hash=False, compare=False)  # provenance, not physics
    tolerances: dict = field(default_factory=dict, hash=False, compare=False)  # explicit ± fractions

    def tolerance(self, name: str = "c_psi") -> float:
        """± fraction of ``c_psi`` (the pressure curve) or another field: explicit, else by source tag."""
        if name in self.tolerances:
            return float(self.tolerances[name])
        return source_tolerance(self.sources.get(name, ""))

    def pressure_pa(self, strain_frac):
        """Pressure (Pa) at a compressive strain (fraction), Eq 4-7."""
        e = np.asarray(strain_frac, dtype=float) * 100.0
        c1, c2, c3 = self.c_psi
        return (c1 * e + c2 * e**2 + c3 * e**3) * PSI_PA

    def uses_estimates(self) -> bool:
        return any(str(s).startswith("estimate") for s in self.sources.values())


# --------------------------------------------------------------------------- isolators

#: vendor CSV columns -> our fields (native unit named by the column); one mapping per family
_VENDOR_MAPS = {
    "enidine_wr.csv": dict(
        family="Enidine WR/CR/HR (ENI877R4)", part="model",
        cols={"load_min": "vertical_static_load_min_n", "load_max": "vertical_static_load_max_n",
              "kv_comp": "vertical_stiffness_n_mm", "ks_comp": "vertical_shock_stiffness_n_mm",
              "kv_shear": "shear_stiffness_n_mm", "ks_shear": "shear_shock_stiffness_n_mm",
              "kv_roll": "roll_stiffness_n_mm", "ks_roll": "roll_shock_stiffness_n_mm",
              "max_comp": "max_dynamic_deflection_mm", "max_shear": "shear_max_deflection_mm",
              "max_roll": "roll_max_deflection_mm", "height": "height_mm", "width": "width_mm"}),
    "ekd_ovtw.csv": dict(
        family="EKD/OVICTOR OVTW (2023)", part="model",
        cols={"load_max": "vertical_static_load_max_n",
              "kv_comp": "vertical_stiffness_n_mm", "ks_comp": "vertical_shock_stiffness_n_mm",
              "kv_shear": "shear_stiffness_n_mm", "ks_shear": "shear_shock_stiffness_n_mm",
              "kv_roll": "shear_stiffness_n_mm", "ks_roll": "shear_shock_stiffness_n_mm",
              "max_comp": "max_dynamic_deflection_mm", "max_shear": "shear_max_deflection_mm",
              "max_roll": "shear_max_deflection_mm", "height": "height_mm", "width": "width_mm"}),
    "helical_cb.csv": dict(
        family="Aeroflex/VMC/Socitec CB helical", part="part",
        cols={"load_max": "max_static_f_comp_daN",
              "kv_comp": "vib_k_comp_lb_in", "ks_comp": "shock_k_comp_lb_in",
              "kv_shear": "vib_k_shear_lb_in", "ks_shear": "shock_k_shear_lb_in",
              "kv_roll": "vib_k_shear_lb_in", "ks_roll": "shock_k_shear_lb_in",
              "max_comp": "travel_comp_in", "max_shear": "travel_shear_in",
              "max_roll": "travel_shear_in", "height": "height_mm", "width": "width_mm"}),
}
_VENDOR_MAPS["ekd_ovtc.csv"] = dict(_VENDOR_MAPS["ekd_ovtw.csv"], family="EKD/OVICTOR OVTC compact (2023)")

_COL_UNIT = {"_n_mm": "n_mm", "_mm": "mm", "_n": "n", "_daN": "dan", "_lb_in": "lbf_in", "_in": "in"}


def _col_factor(col: str) -> float:
    for suffix in sorted(_COL_UNIT, key=len, reverse=True):
        if col.endswith(suffix):
            return _UNIT_TO_SI[_COL_UNIT[suffix]]
    raise BatsuspError(f"vendor column {col!r} has no unit suffix")


def _float_or_none(text):
    text = (text or "").strip()
    if not text:
        return None
    try:
        return float(text)
    except ValueError:
        return None


def _si_field(short: str) -> str:
    if short.startswith(("k",)):
        return short + "_n_m"
    if short.startswith("load"):
        return short + "_n"
    return short + "_m"


def _tension_equals_compression(values, sources):
    """Rule tension-equals-compression: the thesis' own simplification (A.2)."""
    for kind in ("kv", "ks"):
        if values.get(f"{kind}_tension_n_m") is None and values.get(f"{kind}_comp_n_m") is not None:
            values[f"{kind}_tension_n_m"] = values[f"{kind}_comp_n_m"]
            sources[f"{kind}_tension_n_m"] = "estimate:tension-equals-compression"
    if values.get("max_tension_m") is None and values.get("max_comp_m") is not None:
        values["max_tension_m"] = values["max_comp_m"]
        sources["max_tension_m"] = "estimate:tension-equals-compression"


def _read_vendor(path: Path) -> list[Isolator]:
    spec = _VENDOR_MAPS[path.name]
    out = []
    with open(path, newline="", encoding="utf-8") as fh:
        for row in csv.DictReader(fh):
            values, sources = {}, {}
            for short, col in spec["cols"].items():
                v = _float_or_none(row.get(col))
                name = _si_field(short)
                values[name] = None if v is None else v * _col_factor(col)
                if v is not None:
                    sources[name] = "vendor"
            _tension_equals_compression(values, sources)
            for f in _ISO_FIELDS:
                values.setdefault(f, None)
            out.append(Isolator(part=row[spec["part"]].strip(), family=spec["family"],
                                values=values, sources=sources, note=(row.get("remark") or "").strip()))
    return out


#: IDC cable series -> Enidine series of the nearest cable size (docs/model.md §11)
_IDC_ANALOGUE_SERIES = {"M6": ("WR6",), "M10": ("WR8", "WR12")}


def _enidine_rows() -> list[dict]:
    with open(catalog_dir() / "isolators" / "enidine_wr.csv", newline="", encoding="utf-8") as fh:
        return list(csv.DictReader(fh))


def _analogue(series: str, max_comp_m: float | None, height_m: float, rows: list[dict]) -> dict:
    """Rule enidine-analogue: the Enidine part of the nearest cable size with the nearest rated
    compression travel; where the IDC travel is unknown, the nearest height."""
    cands = [r for r in rows if r["series"] in _IDC_ANALOGUE_SERIES[series]]
    if max_comp_m is not None:
        key = lambda r: abs(float(r["max_dynamic_deflection_mm"]) * 1e-3 - max_comp_m)
    else:
        key = lambda r: abs(float(r["height_mm"]) * 1e-3 - height_m)
    return min(cands, key=key)


def _enid(row, col):
    return float(row[col])


def _read_idc(path: Path) -> list[Isolator]:
    doc = yaml.safe_load(path.read_text())
    rows = _enidine_rows()
    parts: dict[str, Isolator] = {}
    for part, raw in doc["parts"].items():
        values = {f: None for f in _ISO_FIELDS}
        sources = {}
        tolerances = {}
        for key, item in (raw or {}).items():
            value, source = (item["value"], item["source"]) if isinstance(item, dict) else (item, "thesis")
            si, factor, _ = _split_native_key(key)
            values[si] = float(value) * factor
            sources[si] = source
            if isinstance(item, dict) and item.get("tolerance") is not None:
                tolerances[si] = float(item["tolerance"])
        series, height_code, _loops = part.split("-")
        values["height_m"] = int(height_code) / 100 * IN_M
        sources["height_m"] = "estimate:height-from-part-name"
        iso = _fill_idc(part, series, values, sources, rows, parts)
        parts[part] = dataclasses.replace(iso, tolerances=tolerances) if tolerances else iso
    return list(parts.values())


def _fill_idc(part, series, values, sources, rows, done) -> Isolator:
    """Fill the unknown fields of one IDC part by the estimate rules of the catalogue README."""
    an = _analogue(series, values["max_comp_m"], values["height_m"], rows)
    tag = f"estimate:enidine-analogue({an['model']})"
    k_ratio = _enid(an, "shear_stiffness_n_mm") / _enid(an, "vertical_stiffness_n_mm")
    t_ratio = _enid(an, "shear_max_deflection_mm") / _enid(an, "max_dynamic_deflection_mm")
    sibling = done.get("M10-215-08") if series == "M10" else None

    def put(name, value, source):
        if values[name] is None:
            values[name] = value
            sources[name] = source

    if values["kv_comp_n_m"] is None and sibling is not None:
        # Rule scaled-sibling: a part the thesis gives no numbers for is its thesis sibling
        # scaled by the ratio of the two parts' Enidine analogues, column by column.
        base = next(r for r in rows if r["model"] == sibling.analogue)
        stag = f"estimate:scaled-sibling(M10-215-08 × {an['model']}/{base['model']})"
        cols = {"load_min_n": "vertical_static_load_max_n", "load_max_n": "vertical_static_load_max_n",
                "kv_comp_n_m": "vertical_stiffness_n_mm", "ks_comp_n_m": "vertical_shock_stiffness_n_mm",
                "kv_shear_n_m": "shear_stiffness_n_mm", "ks_shear_n_m": "shear_shock_stiffness_n_mm",
                "kv_roll_n_m": "roll_stiffness_n_mm", "ks_roll_n_m": "roll_shock_stiffness_n_mm",
                "max_comp_m": "max_dynamic_deflection_mm", "max_shear_m": "shear_max_deflection_mm",
                "max_roll_m": "roll_max_deflection_mm"}
        for name, col in cols.items():
            put(name, sibling.values[name] * _enid(an, col) / _enid(base, col), stag)
    if values["max_comp_m"] is None:
        put("max_comp_m", _enid(an, "max_dynamic_deflection_mm") * 1e-3, f"estimate:analogue-travel({an['model']})")
    if values["ks_comp_n_m"] is None and values["kv_comp_n_m"] is not None:
        ratio = _enid(an, "vertical_shock_stiffness_n_mm") / _enid(an, "vertical_stiffness_n_mm")
        put("ks_comp_n_m", values["kv_comp_n_m"] * ratio, f"estimate:analogue-ks-kv({an['model']})")
    for kind in ("kv", "ks"):
        for mode in ("shear", "roll"):
            put(f"{kind}_{mode}_n_m", values[f"{kind}_comp_n_m"] * k_ratio, tag)
    put("max_shear_m", values["max_comp_m"] * t_ratio, tag)
    put("max_roll_m", values["max_comp_m"] * t_ratio, tag)
    _tension_equals_compression(values, sources)
    return Isolator(part=part, family="IDC M-series", values=values, sources=sources, analogue=an["model"])


@functools.lru_cache(maxsize=None)
def _isolators_cached(root: str) -> dict[str, Isolator]:
    folder = Path(root) / "isolators"
    out: dict[str, Isolator] = {}
    for iso in _read_idc(folder / "idc.yaml"):
        out[iso.part] = iso
    for name in ("enidine_wr.csv", "ekd_ovtw.csv", "ekd_ovtc.csv", "helical_cb.csv"):
        for iso in _read_vendor(folder / name):
            out.setdefault(iso.part, iso)
    return out


def isolators() -> dict[str, Isolator]:
    """Every isolator part of every catalogue, by part name."""
    return _isolators_cached(str(catalog_dir()))


def _lookup(name: str, names) -> str | None:
    """The catalogue name matching ``name`` regardless of case, or None."""
    if name in names:
        return name
    folded = {n.casefold(): n for n in names}
    return folded.get(str(name).casefold())


def _did_you_mean(name: str, names, n: int = 3) -> str:
    """``" (did you mean A, B?)"`` for the names nearest ``name`` (difflib, case-insensitive), or ``""``."""
    import difflib

    folded = {x.casefold(): x for x in names}
    near = difflib.get_close_matches(str(name).casefold(), list(folded), n=n, cutoff=0.6)
    return f" (did you mean {', '.join(folded[x] for x in near)}?)" if near else ""


def isolator(part: str) -> Isolator:
    """One isolator part by name (case-insensitive); a clear error naming near matches when it
    is not catalogued."""
    allp = isolators()
    name = _lookup(part, allp)
    if name is not None:
        iso = allp[name]
        if not iso.complete:
            raise BatsuspError(f"isolator {name!r} lacks {', '.join(iso.missing())} in its catalogue; "
                               "give them inline under isolator.part")
        return iso
    raise BatsuspError(f"isolator.part: {part!r} is in no catalogue{_did_you_mean(part, allp)}; "
                       "see `batsusp catalog list --kind isolator`")


def inline_isolator(mapping: dict, name: str = "inline") -> Isolator:
    """An isolator given inline in a config, keys with units (``kv_comp_lbf_in``, ``max_shear_in``)."""
    values = {f: None for f in _ISO_FIELDS}
    sources = {}
    for key, value in mapping.items():
        if key == "name":
            name = str(value)
            continue
        try:
            si, factor, _ = _split_native_key(key)
        except BatsuspError as exc:
            raise BatsuspError(f"isolator.part.{key}: {exc}") from None
        if si not in values:
            raise BatsuspError(f"isolator.part.{key}: unknown field; allowed: "
                               + ", ".join(f.rsplit('_', 2)[0] + "_<unit>" for f in _ISO_FIELDS[::2]))
        values[si] = float(value) * factor
        sources[si] = "user"
    _tension_equals_compression(values, sources)
    for kind in ("kv", "ks"):  # shear and roll stiffness are equal (section 4.3.1)
        for a, b in (("shear", "roll"), ("roll", "shear")):
            if values[f"{kind}_{a}_n_m"] is None and values[f"{kind}_{b}_n_m"] is not None:
                values[f"{kind}_{a}_n_m"] = values[f"{kind}_{b}_n_m"]
                sources[f"{kind}_{a}_n_m"] = sources[f"{kind}_{b}_n_m"]
    for a, b in (("shear", "roll"), ("roll", "shear")):
        if values[f"max_{a}_m"] is None and values[f"max_{b}_m"] is not None:
            values[f"max_{a}_m"] = values[f"max_{b}_m"]
            sources[f"max_{a}_m"] = sources[f"max_{b}_m"]
    iso = Isolator(part=name, family="inline", values=values, sources=sources)
    if not iso.complete:
        raise BatsuspError(f"isolator.part (inline): missing {', '.join(iso.missing())}")
    return iso


# --------------------------------------------------------------------------- silicones

def fit_cubic_psi(strain_pct, pressure_psi) -> tuple[float, float, float]:
    """Least-squares fit of p = C1·ε + C2·ε² + C3·ε³ (ε in %, no constant term: p(0) = 0), Eq 4-7."""
    e = np.asarray(strain_pct, dtype=float)
    a = np.column_stack([e, e**2, e**3])
    coef, *_ = np.linalg.lstsq(a, np.asarray(pressure_psi, dtype=float), rcond=None)
    return tuple(float(c) for c in coef)


def gent_modulus_pa(shore_a: float) -> float:
    """Young's modulus from Shore A durometer by Gent's relation (MPa formula, returned in Pa)."""
    return 0.0981 * (56.0 + 7.62336 * shore_a) / (0.137505 * (254.0 - 2.54 * shore_a)) * 1e6


def neo_hookean_pressure_pa(strain_frac, modulus_pa: float):
    """Nominal compressive stress of an incompressible neo-Hookean solid, p = (E/3)(λ⁻² − λ), λ = 1 − ε."""
    lam = 1.0 - np.asarray(strain_frac, dtype=float)
    return modulus_pa / 3.0 * (lam**-2 - lam)


_SOLID_FIT_MAX_STRAIN = 0.40  # the fit range 0–40 % of docs/model.md §11
#: rated compression of the solid pads (no source gives one): the strain the thesis' own
#: Table 7-2/7-4 stacks reach when the isolators use their rated travel is 55–75 %; 60 % is taken
_SOLID_RATED_STRAIN = 0.60


@functools.lru_cache(maxsize=None)
def _silicones_cached(root: str) -> dict[str, Silicone]:
    folder = Path(root) / "silicones"
    table: dict[str, list] = {}
    with open(folder / "bisco_foams.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            table.setdefault(row["material"], []).append((float(row["strain_pct"]), float(row["pressure_psi"])))
    out = {}
    with open(folder / "bisco_sheets.csv", newline="") as fh:
        for row in csv.DictReader(fh):
            name = row["material"]
            sources = {"default_sheet_thickness_in": row["default_sheet_thickness_source"],
                       "max_sheet_thickness_in": row["max_sheet_thickness_source"]}
            if row["kind"] == "foam":
                pts = np.array(table[name])
                coef = fit_cubic_psi(pts[:, 0], pts[:, 1])
                sources["c_psi"] = "thesis:Table 3-1, cubic fit by batsusp.model.catalog.fit_cubic_psi"
                max_strain = pts[:, 0].max() / 100.0
                sources["max_strain_frac"] = "estimate:largest-tabulated-compression"
            else:
                shore = float(row["durometer_shore_a"])
                eps = np.linspace(0.0, _SOLID_FIT_MAX_STRAIN, 41)
                p_psi = neo_hookean_pressure_pa(eps, gent_modulus_pa(shore)) / PSI_PA
                coef = fit_cubic_psi(eps * 100.0, p_psi)
                sources["c_psi"] = f"estimate:neo-hookean-gent(Shore A {shore:g} from the part name)"
                max_strain = _SOLID_RATED_STRAIN
                sources["max_strain_frac"] = "estimate:solid-rated-compression"
            sources["zeta"] = "thesis"
            out[name] = Silicone(name=name, kind=row["kind"], c_psi=coef, max_strain_frac=max_strain,
                                 default_sheet_thickness_in=float(row["default_sheet_thickness_in"]),
                                 max_sheet_thickness_in=float(row["max_sheet_thickness_in"]),
                                 sources=sources)
    return out


def silicones() -> dict[str, Silicone]:
    """Every silicone material, by name."""
    return _silicones_cached(str(catalog_dir()))


def silicone(name: str) -> Silicone:
    """One silicone by name (case-insensitive); the error lists the allowed names."""
    allm = silicones()
    found = _lookup(name, allm)
    if found is None:
        raise BatsuspError(f"material {name!r} is in no catalogue{_did_you_mean(name, allm)}; allowed: linear, "
                           + ", ".join(allm) + ", or an inline {c1_psi, c2_psi, c3_psi, max_strain_frac}")
    return allm[found]


def inline_silicone(mapping: dict, name: str = "inline") -> Silicone:
    return Silicone(name=name, kind="inline",
                    c_psi=(float(mapping["c1_psi"]), float(mapping["c2_psi"]), float(mapping["c3_psi"])),
                    max_strain_frac=float(mapping["max_strain_frac"]),
                    zeta=float(mapping.get("zeta", 0.05)),
                    sources={"c_psi": "user", "max_strain_frac": "user"})


# --------------------------------------------------------------------------- display

_DISPLAY = {"n_m": ("lbf_in", 1 / LBF_IN_N_M), "n": ("lbf", 1 / LBF_N), "m": ("in", 1 / IN_M)}
#: the unit symbols of the display (SI: N, N/m, m; inch-pound: lbf, lbf/in, in)
_UNIT_SYMBOLS = {"n_m": "N/m", "n": "N", "m": "m", "lbf_in": "lbf/in", "lbf": "lbf", "in": "in"}


def _describe_isolator(iso: Isolator) -> list[tuple[str, str, str, str]]:
    """Rows (field, SI value, inch-pound value, source) for display."""
    rows = []
    for f in _ISO_FIELDS:
        v = iso.values.get(f)
        unit = f.rsplit("_", 1)[1] if not f.endswith("_n_m") else "n_m"
        base = f[: -len(unit) - 1]
        ip_unit, ip_factor = _DISPLAY[unit]
        si_txt = "—" if v is None else f"{v:.6g} {_UNIT_SYMBOLS[unit]}"
        ip_txt = "—" if v is None else f"{v * ip_factor:.4g} {_UNIT_SYMBOLS[ip_unit]}"
        rows.append((base, si_txt, ip_txt, iso.sources.get(f, "not published" if v is None else "")))
    return rows


def _describe_silicone(mat: Silicone) -> list[tuple[str, str, str]]:
    c1, c2, c3 = mat.c_psi
    p40 = float(mat.pressure_pa(0.40)) / PSI_PA
    return [
        ("kind", mat.kind, ""),
        ("c1_psi", f"{c1:.6g}", mat.sources.get("c_psi", "")),
        ("c2_psi", f"{c2:.6g}", mat.sources.get("c_psi", "")),
        ("c3_psi", f"{c3:.6g}", mat.sources.get("c_psi", "")),
        ("pressure_at_40pct_psi", f"{p40:.4g}", mat.sources.get("c_psi", "")),
        ("max_strain_frac", f"{mat.max_strain_frac:.3g}", mat.sources.get("max_strain_frac", "")),
        ("zeta", f"{mat.zeta:.3g}", mat.sources.get("zeta", "thesis")),
        ("default_sheet_thickness_in", f"{mat.default_sheet_thickness_in}", mat.sources.get("default_sheet_thickness_in", "")),
        ("max_sheet_thickness_in", f"{mat.max_sheet_thickness_in}", mat.sources.get("max_sheet_thickness_in", "")),
    ]



# --------------------------------------------------------------------------- tolerances and overlays

#: default ± fraction of a catalogue value by the first word of its source tag (issue 13,
#: docs/model.md §16.1, docs/trust.md): a value read from the thesis ±10 %, a vendor catalogue ±15 % (part
#: to part and with amplitude), an estimate rule ±30 %, a user value ±15 %, a fitted value ±10 %
#: unless its overlay states the fit's own interval. Any value may override it (``tolerance:``).
SOURCE_TOLERANCE = {"thesis": 0.10, "vendor": 0.15, "estimate": 0.30, "user": 0.15, "fitted": 0.10}
#: the tolerance of a value whose source tag is none of the above
UNKNOWN_TOLERANCE = 0.30


def source_tolerance(source: str) -> float:
    """± fraction for a source tag (``thesis…``, ``vendor``, ``estimate:<rule>``, ``user``, ``fitted:<file>``)."""
    head = str(source).split(":", 1)[0].strip().lower()
    return SOURCE_TOLERANCE.get(head, UNKNOWN_TOLERANCE)


#: the keys of a silicone entry in an overlay
_OVERLAY_SILICONE_KEYS = ("c1_psi", "c2_psi", "c3_psi", "max_strain_frac", "zeta")


@dataclass(frozen=True)
class _Overlay:
    """One catalogue overlay file (``catalogs: [path, ...]`` in a config): per part or material,
    field -> (value or None, source, tolerance or None); SI field names for isolators."""

    path: str
    isolators: dict
    silicones: dict


def _overlay_item(where: str, item, default_source: str, signed: bool = False):
    if isinstance(item, dict):
        extra = set(item) - {"value", "source", "tolerance"}
        if extra:
            raise BatsuspError(f"{where}: unknown key {sorted(extra)[0]!r}; allowed: value, source, tolerance")
        value, source, tol = item.get("value"), item.get("source", default_source), item.get("tolerance")
    else:
        value, source, tol = item, default_source, None
    for name, v, lo in (("value", value, -np.inf if signed else 0.0), ("tolerance", tol, 0.0)):
        if v is not None and (isinstance(v, bool) or not isinstance(v, (int, float)) or not np.isfinite(v) or v < lo):
            raise BatsuspError(f"{where}: {name} {v!r} is not a {'finite number' if lo < 0 else 'number ≥ 0'}")
    return (None if value is None else float(value)), str(source), (None if tol is None else float(tol))


@functools.lru_cache(maxsize=64)
def _overlay_cached(path: str, mtime_ns: int) -> _Overlay:
    where = Path(path).name
    try:
        doc = yaml.safe_load(Path(path).read_text())
    except yaml.YAMLError:
        raise BatsuspError(f"catalogs: {where} is not valid YAML") from None
    if not isinstance(doc, dict) or set(doc) - {"isolators", "silicones", "note"}:
        raise BatsuspError(f"catalogs: {where} must be a mapping with isolators: and/or silicones: (and note:)")
    isos, sils = {}, {}
    for part, entries in (doc.get("isolators") or {}).items():
        out = {}
        for key, item in (entries or {}).items():
            k = f"catalogs: {where}: isolators.{part}.{key}"
            try:
                si, factor, _ = _split_native_key(key)
            except BatsuspError as exc:
                raise BatsuspError(f"{k}: {exc}") from None
            if si not in _ISO_FIELDS:
                raise BatsuspError(f"{k}: unknown field; allowed: " + ", ".join(f.rsplit('_', 2)[0] + "_<unit>" for f in _ISO_FIELDS[::2]))
            value, source, tol = _overlay_item(k, item, "user")
            out[si] = (None if value is None else value * factor, source, tol)
        isos[str(part)] = out
    for name, entries in (doc.get("silicones") or {}).items():
        out = {}
        for key, item in (entries or {}).items():
            k = f"catalogs: {where}: silicones.{name}.{key}"
            if key not in _OVERLAY_SILICONE_KEYS:
                raise BatsuspError(f"{k}: unknown key; allowed: {', '.join(_OVERLAY_SILICONE_KEYS)}")
            out[key] = _overlay_item(k, item, "user", signed=key.startswith("c"))
        sils[str(name)] = out
    return _Overlay(path, isos, sils)


def _load_overlay(path) -> _Overlay:
    """Read a catalogue overlay file (cached while the file is unchanged)."""
    p = Path(path)
    if not p.is_file():
        raise BatsuspError(f"catalogs: overlay file {str(p)!r} does not exist")
    return _overlay_cached(str(p.resolve()), p.stat().st_mtime_ns)


def overlaid_isolator(part: str, overlays=()) -> Isolator:
    """Part ``part`` with every overlay's values on top, later overlays last; a part no shipped
    catalogue holds must be complete in the overlays. Without overlays: :func:`isolator`."""
    entries = {}
    for ov in (_load_overlay(p) for p in overlays):
        entries.update(ov.isolators.get(part, {}))
    if not entries:
        return isolator(part)
    base = isolators().get(part)
    values = dict(base.values) if base else {f: None for f in _ISO_FIELDS}
    sources = dict(base.sources) if base else {}
    tolerances = dict(base.tolerances) if base else {}
    for name, (value, source, tol) in entries.items():
        if value is not None:
            values[name] = value
            sources[name] = source
            tolerances.pop(name, None)
        if tol is not None:
            tolerances[name] = tol
    if base is None:
        _tension_equals_compression(values, sources)
    iso = Isolator(part=part, family=base.family if base else "overlay", values=values, sources=sources,
                   analogue=base.analogue if base else None, note=base.note if base else "", tolerances=tolerances)
    if not iso.complete:
        raise BatsuspError(f"isolator.part: {part!r} lacks {', '.join(iso.missing())} in its catalogue and overlays")
    return iso


def overlaid_silicone(name: str, overlays=()) -> Silicone:
    """Material ``name`` with the overlays' values on top (c1..c3_psi, max_strain_frac, zeta);
    the sources of c1..c3 are the curve's, ``c_psi``."""
    entries = {}
    for ov in (_load_overlay(p) for p in overlays):
        entries.update(ov.silicones.get(name, {}))
    if not entries:
        return silicone(name)
    mat = silicone(name)
    c = list(mat.c_psi)
    sources, tolerances = dict(mat.sources), dict(mat.tolerances)
    fields = {"max_strain_frac": mat.max_strain_frac, "zeta": mat.zeta}
    for key, (value, source, tol) in entries.items():
        tag = "c_psi" if key.startswith("c") else key
        if value is not None:
            if key.startswith("c"):
                c[int(key[1]) - 1] = value
            else:
                fields[key] = value
            sources[tag] = source
            tolerances.pop(tag, None)
        if tol is not None:
            tolerances[tag] = tol
    return dataclasses.replace(mat, c_psi=tuple(c), sources=sources, tolerances=tolerances, **fields)


# --------------------------------------------------------------------------- the tables the CLI prints

_KINDS = ("isolator", "silicone")


def list_tables(kind: str | None = None, family: str | None = None) -> list:
    """The catalogued parts as tables (:class:`batsusp.core.tables.Table`): ``isolators`` and
    ``silicones``, filtered by ``kind`` (isolator | silicone) and by ``family`` (a case-insensitive
    substring of the isolator family, or of the silicone kind: foam | solid); the ``estimates``
    column counts values that are estimates."""
    from ..core.tables import Column, Table

    if kind is not None and kind not in _KINDS:
        raise BatsuspError(f"--kind: {kind!r}; allowed: {', '.join(_KINDS)}")
    fam = None if family is None else family.casefold()
    out = []
    if kind in (None, "isolator"):
        rows = []
        for iso in isolators().values():
            if fam is not None and fam not in iso.family.casefold():
                continue
            v = iso.values
            rows.append({"part": iso.part, "family": iso.family,
                         "load_max_lbf": None if v["load_max_n"] is None else v["load_max_n"] / LBF_N,
                         "kv_comp_lbf_in": None if v["kv_comp_n_m"] is None else v["kv_comp_n_m"] / LBF_IN_N_M,
                         "max_comp_in": None if v["max_comp_m"] is None else v["max_comp_m"] / IN_M,
                         "estimates": sum(str(s).startswith("estimate") for s in iso.sources.values()),
                         "missing": ", ".join(iso.missing())})
        out.append(Table("isolators", rows, [
            Column("part", align="<"), Column("family", align="<"), Column("load_max_lbf", fmt=".0f"),
            Column("kv_comp_lbf_in", fmt=".0f"), Column("max_comp_in", fmt=".2f"), Column("estimates"),
            Column("missing", "incomplete: missing", align="<")]))
    if kind in (None, "silicone"):
        rows = []
        for m in silicones().values():
            if fam is not None and fam not in m.kind.casefold():
                continue
            rows.append({"material": m.name, "kind": m.kind, "p_40pct_psi": float(m.pressure_pa(0.4)) / PSI_PA,
                         "max_strain_frac": m.max_strain_frac, "sheet_in": m.default_sheet_thickness_in,
                         "estimates": sum(str(s).startswith("estimate") for s in m.sources.values())})
        out.append(Table("silicones", rows, [
            Column("material", align="<"), Column("kind", align="<"), Column("p_40pct_psi", "p(40%)_psi", fmt=".2f"),
            Column("max_strain_frac", "max_strain", fmt=".2f"), Column("sheet_in", fmt=".3f"), Column("estimates")]))
    if not any(t.rows for t in out):
        allowed = sorted({i.family for i in isolators().values()} | {m.kind for m in silicones().values()})
        raise BatsuspError(f"--family: {family!r} matches no {kind or 'part'}; allowed (any part of): {', '.join(allowed)}")
    return out


def _find_part(name: str) -> Isolator | Silicone:
    """An isolator or silicone by name, case-insensitive; unknown names get a "did you mean"."""
    iso = _lookup(name, isolators())
    if iso is not None:
        return isolators()[iso]
    mat = _lookup(name, silicones())
    if mat is not None:
        return silicones()[mat]
    names = list(isolators()) + list(silicones())
    raise BatsuspError(f"PART: {name!r} is in no catalogue{_did_you_mean(name, names)}; see `batsusp catalog list`")


def show_table(name: str):
    """Every value of one part or material, in SI and inch-pound units, with its source (a
    :class:`batsusp.core.tables.Table` named ``values``)."""
    from ..core.tables import Column, Table

    part = _find_part(name)
    if isinstance(part, Isolator):
        rows = [{"field": f, "si": si, "inch_pound": ip, "source": src} for f, si, ip, src in _describe_isolator(part)]
        title = f"{part.part}  ({part.family})" + (f"  analogue for estimates: {part.analogue}" if part.analogue else "")
        return Table("values", rows, [Column("field", align="<"), Column("si", "SI"), Column("inch_pound", "inch-pound"),
                                      Column("source", align="<")],
                     title=title, notes=[f"note: {part.note}"] if part.note else [])
    rows = [{"field": f, "value": v, "source": src} for f, v, src in _describe_silicone(part)]
    title = f"{part.name}  (BISCO silicone {part.kind}); p(ε%) = C1·ε + C2·ε² + C3·ε³ psi (Eq 4-7)"
    return Table("values", rows, [Column("field", align="<"), Column("value"), Column("source", align="<")], title=title)
