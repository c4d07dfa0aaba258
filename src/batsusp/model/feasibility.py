"""Static feasibility (section 7.1, 7.3.1, 7.4.1; docs/model.md §9) and dynamic checks (§7.2).

Every rejection carries the rule that made it; a rule whose inputs the catalogue lacks is
reported as "not checked", never silently passed or failed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.units import G_M_S2, IN2_M2, IN_M, LBF_N
from . import geometry
from .catalog import Isolator
from .geometry import LAYOUTS, layout_points


def weight_n(mass_kg: float) -> float:
    return mass_kg * G_M_S2


def load_ok(iso: Isolator, mass_kg: float, count: int) -> bool:
    """Load_min ≤ m·g/n ≤ Load_max (Eq 7-2); a missing Load_min is not checked."""
    per = weight_n(mass_kg) / count
    lo, hi = iso.values.get("load_min_n"), iso.values.get("load_max_n")
    return (hi is None or per <= hi) and (lo is None or per >= lo)


def _geometry_rule(assembly: str, iso: Isolator, bay_m: float | None, clearance_x_m: float) -> tuple[str, str]:
    """(status, text): status ``pass``, ``fail`` or ``not checked`` for Eq 7-1 (stacked) / Eq 7-3 (single)."""
    v = iso.values
    if assembly == "stacked":
        h, t = v.get("height_m"), v.get("max_tension_m")
        if bay_m is None or h is None or t is None:
            missing = [n for n, x in (("isolator_bay_in", bay_m), ("height", h), ("max_tension", t)) if x is None]
            return "not checked", f"Eq 7-1 not checked: no {', '.join(missing)}"
        ok = h + t < bay_m
        return ("pass" if ok else "fail",
                f"Eq 7-1: height + tension travel = {(h + t) / IN_M:.3f} in {'<' if ok else '≥'} bay {bay_m / IN_M:.3f} in")
    w, s = v.get("width_m"), v.get("max_shear_m")
    if w is None or s is None:
        return "not checked", "Eq 7-3 not checked: the catalogue gives no width"
    ok = w + 2 * s < clearance_x_m
    return ("pass" if ok else "fail",
            f"Eq 7-3: width + 2·shear travel = {(w + 2 * s) / IN_M:.3f} in {'<' if ok else '≥'} X clearance {clearance_x_m / IN_M:.3f} in")


@dataclass
class StaticDesign:
    part: str
    count: int
    points: list
    mg_over_load_max: float
    mg_over_load_min: float | None
    d_static_in: float
    d_static_m: float
    load_min_lbf: float | None
    load_max_lbf: float
    geometry: str  # pass | not checked
    sim_points: list = field(default_factory=list)  # the points a simulation uses (see geometry.SIMULATED_LAYOUTS)
    label: str = ""


@dataclass
class Rejection:
    part: str
    count: int | None
    rule: str


@dataclass
class StaticResult:
    feasible: list = field(default_factory=list)
    rejected: list = field(default_factory=list)


def static_designs(assembly: str, parts: list[Isolator], mass_kg: float, bay_m: float | None,
                   clearance_x_m: float) -> StaticResult:
    """Every statically feasible (part, count) with the thesis' layouts, and why the rest fell."""
    out = StaticResult()
    w = weight_n(mass_kg)
    for iso in parts:
        status, text = _geometry_rule(assembly, iso, bay_m, clearance_x_m)
        if status == "fail":
            out.rejected.append(Rejection(iso.part, None, text))
            continue
        lo, hi = iso.values.get("load_min_n"), iso.values["load_max_n"]
        for count, pts in LAYOUTS[assembly].items():
            per = w / count
            if per > hi:
                out.rejected.append(Rejection(iso.part, count, f"Eq 7-2: m·g/n = {per / LBF_N:.1f} lbf > Load_max {hi / LBF_N:.0f} lbf"))
                continue
            if lo is not None and per < lo:
                out.rejected.append(Rejection(iso.part, count, f"Eq 7-2: m·g/n = {per / LBF_N:.1f} lbf < Load_min {lo / LBF_N:.0f} lbf"))
                continue
            d = w / (count * iso.values["kv_comp_n_m"])  # Eq 5-27
            out.feasible.append(StaticDesign(
                part=iso.part, count=count, points=list(pts), mg_over_load_max=w / hi,
                mg_over_load_min=None if lo is None else w / lo, d_static_in=d / IN_M, d_static_m=d,
                load_min_lbf=None if lo is None else lo / LBF_N, load_max_lbf=hi / LBF_N,
                geometry="pass" if status == "pass" else "not checked",
                sim_points=layout_points(assembly, count)))
    _label_designs(assembly, out.feasible)
    return out


#: the thesis' design letters: Table 7-1 (stacked) and Table 7-3 (single), by (part, count)
_THESIS_DESIGNS = {
    "stacked": {("M6-120-10", 6): "A", ("M6-130-10", 6): "B", ("M6-130-10", 8): "C", ("M6-140-10", 8): "D",
                ("M6-140-10", 10): "E", ("M6-140-10", 12): "F"},
    "single": {("M6-120-10", 4): "A", ("M6-130-10", 4): "B", ("M6-140-10", 6): "C", ("M6-150-10", 6): "D",
               ("M6-150-10", 8): "E", ("M10-215-08", 4): "F"},
}


def _label_designs(assembly: str, designs: list) -> None:
    """Name each static design (in place) by its letter in the thesis' table, so Design F is F
    whichever parts a config lists; a design the thesis does not have takes the next letter
    the table leaves free (G, H, …), in order."""
    thesis = _THESIS_DESIGNS[assembly]
    free = (chr(c) for c in range(ord("A"), ord("Z") + 1) if chr(c) not in thesis.values())
    for i, d in enumerate(designs):
        d.label = thesis.get((d.part, d.count)) or next(free, str(i + 1))


# --------------------------------------------------------------------------- one design's static rules

#: the rules of :func:`static_rules`, in the order they are tried (also the sweep's pruning labels)
RULE_LOAD = "static load range (Eq 7-2)"
RULE_GEOMETRY = "isolator geometry (Eq 7-1 / 7-3)"
_RULE_ENGAGE = "bump stop engage fraction outside (0, 1]"
_RULE_AREA = "bump stop area per point (Eq 5-34)"
_RULE_STACK = "bump stop stack + engage gap > clearance"


def static_rules(design) -> list[tuple[str, str]]:
    """Every static rule ``design`` breaks, as ``(rule, reason)`` pairs (empty: statically feasible).

    The rules (section 7.1; docs/model.md §9): the static load per isolator inside the part's
    rated range (Eq 7-2); the isolator geometry (Eq 7-1 stacked, Eq 7-3 single; a rule the
    catalogue lacks the numbers for is "not checked", never failed); and per bump stop group
    an engage fraction in (0, 1], an area per point within the face area over its point count
    (Eq 5-34), and the stack plus its engage gap inside its wall's clearance. ``simulate``, the
    sweep (which prunes by them), the optimiser and the report all judge by this one function.

    Parameters
    ----------
    design : batsusp.model.design.Design

    Returns
    -------
    list of (str, str)
        ``(rule, reason)``: the rule's name (the sweep counts pruned designs by it) and one line
        with the numbers, e.g. ``"bump stop y: stack 0.500 in + engage gap 0.295 in = 0.795 in >
        clearance 0.750 in"``.

    References
    ----------
    Thesis section 7.1; docs/model.md §9.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config, static_rules
    >>> static_rules(design_from_config(load_config("stacked")))
    []
    >>> [rule for rule, _ in static_rules(design_from_config(load_config("stacked_E")))]
    ['bump stop stack + engage gap > clearance', 'bump stop stack + engage gap > clearance']
    """
    out = context_rules(design)
    for g in design.bumps:
        out += group_rules(design, g)
    return out


def context_rules(design) -> list[tuple[str, str]]:
    """The rules of :func:`static_rules` that do not depend on the stops: the static load range
    (Eq 7-2) and the isolator geometry (Eq 7-1 / 7-3). They read the isolator part, the battery
    mass, the isolator count, the assembly, the isolator bay and the x clearance."""
    out = []
    if not load_ok(design.isolator, design.mass_kg, design.n_iso):
        per = weight_n(design.mass_kg) / design.n_iso
        lo, hi = design.isolator.values.get("load_min_n"), design.isolator.values.get("load_max_n")
        rng = f"{'' if lo is None else f'{lo / LBF_N:.0f}'}–{'' if hi is None else f'{hi / LBF_N:.0f}'} lbf"
        out.append((RULE_LOAD, f"static load {per / LBF_N:.1f} lbf per isolator outside the rated range {rng} (Eq 7-2)"))
    status, text = _geometry_rule(design.assembly, design.isolator, design.isolator_bay_m, design.clearance_m["x"])
    if status == "fail":
        out.append((RULE_GEOMETRY, text))
    return out


def group_rules(design, g: str) -> list[tuple[str, str]]:
    """The rules of :func:`static_rules` for stop group ``g``: its engage fraction, its area per
    point (Eq 5-34) and its stack with the engage gap inside the wall. They read the group, the
    battery box, the group's wall clearance and the catalogue travel (isolator part and assembly)."""
    out = []
    b = design.bumps[g]
    if not 0.0 < b.engage_frac <= 1.0:
        out.append((_RULE_ENGAGE, f"bump stop {g}: engage_frac {b.engage_frac:g} outside (0, 1] "
                                 "(a fraction of the rated isolator travel)"))
    if not b.is_linear:
        face = geometry.GROUP_FACES[g][0]
        amax = geometry.max_area_per_point_m2(face, design.size_m)
        if b.area_m2 > amax * (1 + 1e-9):
            out.append((_RULE_AREA, f"bump stop {g}: {b.area_m2 / IN2_M2:g} in² per point exceeds the {face} face's "
                                   f"{amax / IN2_M2:.2f} in² over {geometry.face_point_count(face)} points (Eq 5-34)"))
    gap = design.engage_m(g)
    depth = gap + (0.0 if b.is_linear else b.stack_thickness_m)
    wall = design.clearance_m[g]
    if depth > wall * (1 + 1e-12):
        what = "engage gap" if b.is_linear else f"stack {b.stack_thickness_m / IN_M:.3f} in + engage gap"
        out.append((_RULE_STACK, f"bump stop {g}: {what} {gap / IN_M:.3f} in = {depth / IN_M:.3f} in > "
                                f"clearance {wall / IN_M:.3f} in"))
    return out


# --------------------------------------------------------------------------- dynamic

_WALL_GROUP = {"front": "x", "back": "x", "right": "y", "left": "y", "top": "top", "bottom": "bottom"}


def verdict(design, iso_extremes, corner_extremes, strain_by_group: dict, *, diverged_at_s: float | None = None,
            step=None, response=None) -> dict:
    """Travel fractions, clearance margins, strains and the feasibility verdict of one run.

    Shared by ``simulate`` (from histories), the sweep (from the kernel's running extremes) and
    the frequency method (:func:`batsusp.analysis.frequency.verdicts`, from expected peaks), so all give
    one verdict.

    Parameters
    ----------
    design : batsusp.model.design.Design
        Its ``requirements`` (:class:`batsusp.model.requirements.Requirements`, None: none) are
        judged on ``response`` (:func:`batsusp.model.requirements.evaluate`).
    iso_extremes : sequence of 4 floats
        max |δx|, max |δy|, max s, max −s over the isolators (m; s > 0 compression).
    corner_extremes : sequence of 6 floats
        max δx, min δx, max δy, min δy, max δz, min δz over the box corners (m).
    strain_by_group : dict
        Max silicone strain (fraction) per stop group; None for a linear stop.
    diverged_at_s : float, optional
        When the kernel found the state diverged (None: it did not).
    step : batsusp.model.steps.StepPlan, optional
        The run's step plan (a too coarse explicit step is a reason).
    response : batsusp.model.requirements.Response, optional
        What the run gives the requirements (peaks, SRS, isolation, RMS).

    The design is feasible only when no static rule (:func:`static_rules`) and no dynamic
    check fails, every metric is finite, the run did not diverge, and the step was fine enough
    for its stiffest element. A diverged run gets the divergence as its reason, not the
    bottom-out or collision its runaway numbers would suggest.

    Returns
    -------
    dict
        ``max_iso_frac`` per mode (of rated travel), ``min_clearance_in`` per wall,
        ``collision``, ``bottom_out``, ``diverged``, ``feasible`` and ``reasons`` (one line each,
        with the numbers). With requirements also ``meets_requirements`` and
        ``requirement_margins`` (margin column → value); each failed requirement is a reason.
        Without them (``design.requirements`` None) the verdict is the one it was before they
        existed.

    References
    ----------
    Thesis section 7.1; docs/model.md §9.

    Examples
    --------
    A run that never left rest passes; one whose compression reached 0.6 in of the M6-140-10's
    rated 0.55 in bottoms out:

    >>> from batsusp import design_from_config, load_config, verdict
    >>> d = design_from_config(load_config("stacked"))
    >>> at_rest = verdict(d, [0, 0, 0, 0], [0, 0, 0, 0, 0, 0], {})
    >>> at_rest["feasible"], at_rest["reasons"]
    (True, [])
    >>> hard = verdict(d, [0, 0, 0.6 * 0.0254, 0], [0, 0, 0, 0, 0, 0], {})
    >>> hard["feasible"], hard["bottom_out"], round(hard["max_iso_frac"]["comp"], 3)
    (False, True, 1.091)
    """
    travel = design.travel_m()
    ix, iy, icomp, itens = iso_extremes
    modes = {design.axis_mode(0): float(ix / travel[0]), design.axis_mode(1): float(iy / travel[1]),
             "comp": float(max(icomp, 0.0) / travel[2]), "tension": float(max(itens, 0.0) / travel[3])}
    cxmax, cxmin, cymax, cymin, czmax, czmin = corner_extremes
    cl = design.clearance_m
    by_wall = {w: float(m / IN_M) for w, m in (
        ("front", cl["x"] - cxmax), ("back", cl["x"] + cxmin), ("right", cl["y"] - cymax), ("left", cl["y"] + cymin),
        ("bottom", cl["bottom"] - czmax), ("top", cl["top"] + czmin))}
    by_group: dict = {}
    for w, g in _WALL_GROUP.items():
        by_group[g] = min(by_group.get(g, float("inf")), by_wall[w])
    limits = {g: b.material.max_strain_frac for g, b in design.bumps.items() if not b.is_linear}
    static = static_rules(design)
    out = {"max_iso_frac": modes, "min_clearance_in_by_wall": by_wall, "min_clearance_in": by_group,
           "max_bump_strain": dict(strain_by_group), "bump_strain_limit": limits,
           "static_load_ok": load_ok(design.isolator, design.mass_kg, design.n_iso),
           "static_reasons": [text for _, text in static],
           "diverged": diverged_at_s is not None,
           "substeps": None if step is None else step.substeps,
           "omega_h": None if step is None else step.omega_h}
    reasons = list(out["static_reasons"])
    if diverged_at_s is not None:
        reasons.append(f"numerical divergence at t = {diverged_at_s:.4g} s (the state went non-finite or past "
                       f"{design.diverge_m:.2f} m); the metrics cover the run before it")
        collision = bottom_out = False
    else:
        values = {**{f"max_iso_{k}_frac": v for k, v in modes.items()},
                  **{f"min_clearance_{k}_in": v for k, v in by_wall.items()},
                  **{f"max_bump_strain_{k}": v for k, v in strain_by_group.items() if v is not None}}
        bad = [k for k, v in values.items() if not np.isfinite(v)]
        if bad:
            reasons.append(non_finite_reason(bad))
        reasons += _dynamic_reasons(out)
        collision = any(m <= 0 for m in by_wall.values())
        bottom_out = any(f >= 1.0 for f in modes.values())
    if step is not None and step.warning:
        reasons.append(step.warning)
    req = getattr(design, "requirements", None)
    if req is not None:
        from .requirements import Response, evaluate, silicone_area_in2

        margins, failed = evaluate(req, response if response is not None else Response(kind="unknown"),
                                   silicone_area_in2(design))
        out.update(meets_requirements=not failed, requirement_margins=margins)
        reasons += failed
    out.update(collision=collision, bottom_out=bottom_out, feasible=not reasons, reasons=reasons)
    return out


def _dynamic_reasons(summary: dict) -> list[str]:
    """The reasons a simulated design is dynamically infeasible (§7.2, docs/model.md §8)."""
    reasons = []
    for mode, frac in summary["max_iso_frac"].items():
        if frac >= 1.0:
            reasons.append(bottom_out_reason(mode, frac))
    for wall, margin in summary["min_clearance_in_by_wall"].items():
        if margin <= 0.0:
            reasons.append(collision_reason(wall, margin))
    for group, strain in summary["max_bump_strain"].items():
        limit = summary["bump_strain_limit"].get(group)
        if limit is not None and strain is not None and strain > limit:
            reasons.append(strain_reason(group, strain, limit))
    return reasons


# the texts of :func:`verdict`'s reasons (also :func:`batsusp.analysis.frequency.verdict_columns`'s)

def non_finite_reason(keys) -> str:
    """The reason naming the metric columns ``keys`` that are not finite."""
    return f"non-finite metric: {', '.join(keys)}"


def bottom_out_reason(mode: str, frac: float) -> str:
    """The reason of isolator mode ``mode`` at ``frac`` (≥ 1) of its rated travel."""
    return f"isolator bottom-out in {mode}: {100 * frac:.0f} % of rated travel"


def collision_reason(wall: str, margin_in: float) -> str:
    """The reason of a corner ``-margin_in`` (in) past ``wall``'s clearance."""
    return f"collision with the {wall} wall: {-margin_in:.3f} in past the clearance"


def strain_reason(group: str, strain: float, limit: float) -> str:
    """The reason of stop group ``group`` compressed to ``strain`` over its rated ``limit`` (fractions)."""
    return f"bump stop {group} compressed to {100 * strain:.0f} % > rated {100 * limit:.0f} %"
