"""Bump stop design (section 7.1, Fig 7-1): linear stop tuning, the flow chart, and the
exhaustive search with its Pareto front.

All simulations go through the sweep engine's batched kernel (:func:`batsusp.sweep.evaluate_designs`).
"""

from __future__ import annotations

import dataclasses
import itertools
from dataclasses import dataclass, field

import numpy as np

from ..core.errors import BatsuspError
from ..core.units import IN2_M2, IN_M
from ..inputs.records import TrayInput
from ..model import catalog, geometry
from ..model.design import GROUP_MODE_AXIS, BumpGroup, Design
from ..model.steps import OMEGA_H_MAX
from ..sweep import OBJECTIVES, evaluate_designs, pareto_mask, trade_table  # noqa: F401 (OBJECTIVES, pareto_mask: re-exported)

DIRECTIONS = ("x", "y", "top", "bottom")
#: symmetric attachment point sets, fewest first (the front/back faces have 15 points)
_POINT_SETS = {
    "x": [[3, 13], [5, 10, 15], [1, 5, 11, 15], [1, 3, 5, 11, 13, 15]],
    "y": [[1, 26], [1, 5, 26, 30], [1, 3, 5, 26, 28, 30], [1, 5, 6, 10, 21, 25, 26, 30]],
    "top": [[1, 5, 26, 30], [1, 3, 5, 26, 28, 30], [1, 5, 6, 10, 21, 25, 26, 30]],
    "bottom": [[1, 5, 26, 30], [1, 3, 5, 26, 28, 30], [1, 5, 6, 10, 21, 25, 26, 30]],
}
_AREAS_IN2 = (6.0, 12.0, 18.0)
_DEFAULT_LINEAR_POINTS = {"x": [1, 5, 11, 15], "y": [1, 5, 26, 30], "top": [1, 5, 26, 30], "bottom": [1, 5, 26, 30]}
#: the engage fractions (of the rated travel) ``auto`` searches: 0.05 steps in (0, 1]. For the
#: thesis' isolators (0.8-1.0 in travel) a step moves the engage gap by under 0.05 in, less than
#: half a 0.125 in sheet, so every sheet count that fits a clearance is reached at some grid
#: fraction (docs/engage_auto.md)
ENGAGE_GRID = tuple(round(0.05 * k, 2) for k in range(1, 21))
AUTO = "auto"


def mode_of(design: Design, direction: str) -> str:
    """The isolator mode a direction's stops protect (docs/model.md §4)."""
    return design.axis_mode(GROUP_MODE_AXIS[direction])


def with_bumps(design: Design, bumps: dict) -> Design:
    return dataclasses.replace(design, bumps={g: b for g, b in bumps.items() if b is not None})


# --------------------------------------------------------------------------- linear tuning

@dataclass
class TuneResult:
    stiffness_n_m: dict  # direction -> k (None: needs no stop)
    travel_frac: dict  # direction -> peak travel fraction of its mode with the tuned stops
    simulations: int
    design: Design
    notes: list = field(default_factory=list)
    use_frac: dict = field(default_factory=dict)  # direction -> its first limit's use (travel or wall), tuned
    row: dict = field(default_factory=dict)  # the tuned design's metric row (its verdict)
    #: direction -> the engage fractions searched (``engage: auto``: the grid fractions whose gap
    #: fits inside the clearance)
    searched: dict = field(default_factory=dict)
    #: the larger engages tuned first and not taken: (direction -> engage, why not)
    passed_over: list = field(default_factory=list)

    @property
    def feasible(self) -> bool:
        return bool(self.row.get("feasible"))


def _limit_use(row: dict, design: Design, direction: str) -> tuple[float, str]:
    """How much of its first limit a direction uses in a metric row, and which limit: the rated
    isolator travel of the mode it loads, or its wall clearance (1 − margin / clearance),
    whichever is nearer (1.0 = the limit is reached)."""
    mode = mode_of(design, direction)
    travel = row[f"max_iso_{mode}_frac"]
    wall = 1.0 - row[f"min_clearance_{direction}_in"] / (design.clearance_m[direction] / IN_M)
    if wall > travel:
        return wall, f"{direction} wall clearance"
    return travel, f"{mode} isolator travel"


def _judges_no_mission(design: Design, who: str) -> None:
    """These searches judge one input at a time, so a life damage over a mission cannot be
    judged here: a design's ``max_damage_ratio`` is refused, never passed unjudged."""
    req = design.requirements
    if req is not None and req.max_damage_ratio:
        raise BatsuspError(f"requirements.max_damage_ratio: {who} judges one input at a time and cannot judge the "
                           "mission's life damage; sweep the candidates with `batsusp sweep` (docs/durability.md) "
                           "or leave the requirement out")


def tune_linear(design: Design, severe: TrayInput, engage_frac: dict | None = None, tol: float = 0.01,
                k_min: float = 1e3, k_max: float = 1e10, candidates: int = 8, passes: int = 6,
                grid=ENGAGE_GRID) -> TuneResult:
    """Linear stop stiffness per direction so that each direction uses its first limit — the
    rated isolator travel of the mode it loads, or its wall clearance, whichever it reaches
    first — to within ``tol`` below it (section 7.1, :func:`_limit_use`).

    Bracketing on log k with the batched kernel: each call evaluates ``candidates`` stiffnesses
    across the current bracket, which then shrinks to the sign change of (use − target), the
    target ``1 − tol/2``. The directions are tuned in turn and the passes repeat until all hold
    at once (the stops couple through rotation). A direction that stays inside its limit with
    no stop needs none and gets none. An engage gap that does not fit inside its wall's
    clearance raises :class:`BatsuspError` naming the largest engage fraction that fits; the
    result's ``row`` holds the tuned design's verdict (``feasible``), which the caller reports.

    Parameters
    ----------
    design : batsusp.model.design.Design
        The isolator design; its own stops are replaced.
    severe : TrayInput
        The shock the stops are tuned under.
    engage_frac : dict, optional
        Direction (x, y, top, bottom) -> engage distance as a fraction of the rated travel of
        the mode it loads, or ``"auto"`` to search it on ``grid`` (default: the design's own
        stop's, else 0.5). Linear stops have no silicone area, so every engage ties on the flow
        chart's criterion and its tie rule decides: the largest engage whose tuned design is
        feasible. The searched directions step down the grid together, each at the largest
        fraction not above the step whose gap fits inside its clearance, and the first
        feasible tuning is the result (``searched`` and ``passed_over`` say what was tried); a
        direction a tuning left without a stop no longer makes a step a new one.
    tol : float
        Each direction ends within ``tol`` (fraction) below its first limit.
    k_min, k_max : float
        The stiffness bracket (N/m).
    candidates : int
        Stiffnesses evaluated per bracketing round, as one kernel batch.
    passes : int
        Rounds over the directions (the stops couple through rotation).
    grid : sequence of float
        The engage fractions an ``"auto"`` direction searches (default :data:`ENGAGE_GRID`).

    Returns
    -------
    TuneResult
        ``stiffness_n_m`` per direction (None: needs no stop), ``use_frac`` (the first limit's
        use), ``design`` with the tuned linear stops, ``row`` (its metric row and verdict),
        ``notes``.

    Raises
    ------
    batsusp.core.errors.BatsuspError
        An engage gap that does not fit inside its wall's clearance.

    References
    ----------
    Thesis section 7.1 (linear stops sized to the rated travel); docs/model.md §5.

    Examples
    --------
    A 20 g, 11 ms vertical pulse: the top and bottom stops each take their mode to within
    1 % below its rated travel; X and Y need none.

    >>> from batsusp import design_from_config, load_config, load_input, tune_linear
    >>> design = design_from_config(load_config("stacked"))
    >>> pulse = load_input({"type": "half_sine", "axis": "z", "peak_g": 20, "duration_ms": 11, "length_s": 0.3})
    >>> t = tune_linear(design, pulse)
    >>> {g: None if k is None else f"{k:.3g}" for g, k in t.stiffness_n_m.items()}
    {'x': None, 'y': None, 'top': '1.13e+06', 'bottom': '1e+06'}
    >>> t.feasible, all(0.99 <= t.use_frac[g] <= 1.0 for g in ("top", "bottom"))
    (True, True)
    """
    _judges_no_mission(design, "tune-linear")
    engage = {g: (engage_frac or {}).get(g, design.bumps[g].engage_frac if g in design.bumps else 0.5)
              for g in DIRECTIONS}
    auto = [g for g in DIRECTIONS if engage[g] == AUTO]
    if not auto:
        return _tune_at(design, severe, engage, tol, k_min, k_max, candidates, passes)
    travel = design.travel_m()
    fits = {g: [e for e in grid if e * travel[GROUP_MODE_AXIS[g]] < design.clearance_m[g]] for g in auto}
    for g in auto:
        if not fits[g]:
            raise BatsuspError(f"tune-linear: {g}: no engage fraction of the grid ({grid[0]:g}-{grid[-1]:g}) leaves its "
                               f"gap inside the {design.clearance_m[g] / IN_M:.3f} in clearance")
    passed, seen, res, taken = [], [], None, None
    loose: set = set()  # searched directions a tuning left without a stop: their engage changes nothing
    for step in sorted(grid, reverse=True):
        trial = {**engage, **{g: max((e for e in fits[g] if e <= step), default=min(fits[g])) for g in auto}}
        at = {g: trial[g] for g in auto if g not in loose}
        if at in seen:
            continue
        seen.append(at)
        try:
            tuned = _tune_at(design, severe, trial, tol, k_min, k_max, candidates, passes)
        except BatsuspError as exc:
            passed.append((at, str(exc)))
            continue
        loose |= {g for g in auto if tuned.stiffness_n_m[g] is None}
        at = {g: e for g, e in at.items() if g not in loose}
        seen.append(at)
        res, taken = tuned, at
        if tuned.feasible:
            break
        passed.append((at, tuned.row["reasons"]))
    if res is None:
        raise BatsuspError(f"tune-linear: no engage fraction of the grid can be tuned; at the smallest: {passed[-1][1]}")
    res.searched, res.passed_over = fits, [p for p in passed if p[0] != taken]
    return res


def _tune_at(design: Design, severe: TrayInput, engage: dict, tol, k_min, k_max, candidates, passes) -> TuneResult:
    """:func:`tune_linear` at given engage fractions."""
    for g in DIRECTIONS:
        travel = design.travel_m()[GROUP_MODE_AXIS[g]]
        if engage[g] * travel >= design.clearance_m[g]:
            fit = design.clearance_m[g] / travel
            raise BatsuspError(f"tune-linear: {g}: an engage gap of {engage[g]:g} × the {travel / IN_M:.3f} in rated "
                               f"{mode_of(design, g)} travel = {engage[g] * travel / IN_M:.3f} in does not fit the "
                               f"{design.clearance_m[g] / IN_M:.3f} in clearance; use --engage {g}=<{fit:.2f}")
    points = {g: design.bumps[g].points if g in design.bumps else _DEFAULT_LINEAR_POINTS[g] for g in DIRECTIONS}
    ks: dict = {g: None for g in DIRECTIONS}
    sims = 0
    target = 1.0 - tol / 2

    def build(kmap):
        return with_bumps(design, {g: (None if k is None else BumpGroup(g, points[g], engage[g], stiffness_n_m=k))
                                   for g, k in kmap.items()})

    def evaluate(kmaps):
        nonlocal sims
        rows = evaluate_designs([build(km) for km in kmaps], [severe])
        sims += len(kmaps)
        return rows

    def uses(kmaps):
        return [{g: _limit_use(r, design, g) for g in DIRECTIONS} for r in evaluate(kmaps)]

    for _ in range(passes):
        base = {g: u[0] for g, u in uses([ks])[0].items()}
        if all((ks[g] is None and base[g] < 1.0) or (ks[g] is not None and abs(base[g] - target) <= tol / 2)
               for g in DIRECTIONS):
            break
        for g in DIRECTIONS:
            free = uses([{**ks, g: None}])[0][g][0]
            if free < 1.0:
                ks[g] = None  # inside its limits without a stop: no stop needed
                continue
            # with substeps: auto the step follows the stop (batsusp.model.steps); an explicit substeps
            # caps each element's ω = √(k/m_bump) at the accuracy bound ω·h ≤ OMEGA_H_MAX
            k_top = k_max
            if design.substeps != "auto":
                h = severe.dt_s / int(design.substeps)
                k_top = min(k_max, design.mass_kg / len(points[g]) * (OMEGA_H_MAX / h) ** 2)
            lo, hi = np.log(k_min), np.log(k_top)
            best = None
            for _ in range(12):
                grid = np.exp(np.linspace(lo, hi, candidates))
                used = [r[g] for r in uses([{**ks, g: float(k)} for k in grid])]
                f = np.array([u[0] for u in used])
                ok = np.nonzero(f < 1.0)[0]
                i = int(np.argmin(np.abs(f - target)))
                if f[i] >= 1.0 and ok.size:
                    i = int(ok[np.argmin(np.abs(f[ok] - target))])  # never settle past the limit
                best = (float(grid[i]), float(f[i]))
                if abs(f[i] - target) <= tol / 4:
                    break
                above = np.nonzero(f > target)[0]
                below = np.nonzero(f <= target)[0]
                if above.size == 0:  # even the softest candidate holds: bracket lies below
                    hi, lo = np.log(grid[0]), max(np.log(k_min), np.log(grid[0]) - 4.0)
                    continue
                if below.size == 0:  # even the stiffest lets it through
                    raise BatsuspError(f"tune-linear: even a {grid[-1]:.2e} N/m stop on {g} cannot keep its {used[-1][1]} "
                                       f"within its limit ({f[-1]:.2f} of it)")
                j = above.max()
                lo, hi = np.log(grid[j]), np.log(grid[min(j + 1, len(grid) - 1)])
            ks[g] = best[0]
    row = evaluate([ks])[0]
    use = {g: _limit_use(row, design, g) for g in DIRECTIONS}
    final = {g: row[f"max_iso_{mode_of(design, g)}_frac"] for g in DIRECTIONS}
    notes = [f"{g}: needs no stop (its {use[g][1]} peaks at {100 * use[g][0]:.0f} % without one)"
             for g in DIRECTIONS if ks[g] is None]
    return TuneResult(ks, final, sims, build(ks), notes, {g: u[0] for g, u in use.items()}, row)


# --------------------------------------------------------------------------- flow chart

def materials_soft_to_hard() -> list:
    """Catalogue silicones ordered by pressure at 40 % compression (softest first)."""
    return sorted(catalog.silicones().values(), key=lambda m: float(m.pressure_pa(0.40)))


def _fewest_sheets(design: Design, direction: str, material, engage_frac: float) -> tuple[int, float] | None:
    """(sheets, sheet thickness m) for a direction's stack.

    The fewest sheets whose rated compression absorbs the isolator travel left after engage,
    with stack + engage gap inside the wall's clearance; where the clearance is too tight for
    that, the most sheets that fit (the simulation then decides); None if not one sheet fits.
    """
    travel = design.travel_m()[GROUP_MODE_AXIS[direction]]
    engage = engage_frac * travel
    remaining = travel - engage
    t = material.default_sheet_thickness_in * IN_M
    fit = int(np.floor((design.clearance_m[direction] - engage) / t + 1e-9))
    if fit < 1:
        return None
    need = int(np.ceil(remaining / (t * material.max_strain_frac) - 1e-9))
    return max(1, min(need, fit)), t


def _direction_options(design: Design, direction: str, engage_frac: float, materials=None, areas_in2=_AREAS_IN2,
                       point_sets=None) -> list:
    """The flow chart's candidates for one direction, in its order: fewest points and least area
    first, within each area level every material from softest to hardest."""
    face = geometry.GROUP_FACES[direction][0]
    amax = geometry.max_area_per_point_m2(face, design.size_m) / IN2_M2
    levels = sorted(((len(p), a, p) for p in (point_sets or _POINT_SETS[direction]) for a in areas_in2 if a <= amax),
                    key=lambda t: (t[0] * t[1], t[0]))
    out = [None]  # first: no stop at all (Table 7-4 has none in Y)
    for _, area, pts in levels:
        for mat in materials or materials_soft_to_hard():
            fit = _fewest_sheets(design, direction, mat, engage_frac)
            if fit is None:
                continue  # _option_limits says why
            n, t = fit
            out.append(BumpGroup(direction, list(pts), engage_frac, material=mat, sheets=n, sheet_thickness_m=t,
                                 area_m2=area * IN2_M2, zeta=mat.zeta))
    return out


def engage_grid(design: Design, direction: str, materials=None, grid=ENGAGE_GRID) -> list[float]:
    """The fractions of ``grid`` at which at least one sheet of some material fits beside the
    engage gap (gap + one sheet ≤ the direction's clearance): what ``engage: auto`` searches
    for a silicone stop.

    Examples
    --------
    Design F's 0.94 in tension travel in a 0.75 in top clearance: with 0.125 in sheets the
    gap may take up to 0.665 of the travel, so 0.05 ... 0.65.

    >>> from batsusp import design_from_config, load_config
    >>> d = design_from_config(load_config("single_F"))
    >>> engage_grid(d, "top", [catalog.silicone("HT-1260")])
    [0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.35, 0.4, 0.45, 0.5, 0.55, 0.6, 0.65]
    """
    mats = materials or materials_soft_to_hard()
    return [e for e in grid if any(_fewest_sheets(design, direction, m, e) is not None for m in mats)]


def _engage_options(design: Design, direction: str, engage, materials=None, areas_in2=_AREAS_IN2, point_sets=None,
                    grid=ENGAGE_GRID) -> list:
    """:func:`_direction_options` at one engage fraction, or for ``engage == "auto"`` at every
    fraction of :func:`engage_grid`, in the flow chart's order with the searched engage
    (:func:`_option_key`: least area, then the larger engage, fewest points, softest)."""
    if engage != AUTO:
        return _direction_options(design, direction, engage, materials, areas_in2, point_sets)
    rank = {m.name: i for i, m in enumerate(materials or materials_soft_to_hard())}
    opts = [b for e in engage_grid(design, direction, materials, grid)
            for b in _direction_options(design, direction, e, materials, areas_in2, point_sets)[1:]]
    return [None] + sorted(opts, key=lambda b: _option_key(b, rank, True))


def _option_limits(design: Design, direction: str, engage_frac: float, materials=None, areas_in2=_AREAS_IN2) -> list[str]:
    """Why the flow chart has fewer options for a direction than materials × areas × point
    sets, each limit with its numbers: areas over the largest area one point carries (Eq 5-34),
    materials of which not one sheet fits between the engage gap and the wall's clearance.

    Examples
    --------
    >>> from batsusp.model.config import load_config
    >>> from batsusp.model.design import design_from_config
    >>> d = design_from_config(load_config("stacked_E"))
    >>> d.clearance_m["bottom"] = 0.45 * 0.0254
    >>> print(_option_limits(d, "bottom", 0.8, [catalog.silicone("HT-1250")], (12.0,))[0])
    bottom: engage gap 0.440 in + one 0.125 in sheet of HT-1250 = 0.565 in > clearance 0.450 in
    """
    face = geometry.GROUP_FACES[direction][0]
    amax = geometry.max_area_per_point_m2(face, design.size_m) / IN2_M2
    out = []
    big = [a for a in areas_in2 if a > amax]
    if big:
        out.append(f"{direction}: area {', '.join(f'{a:g}' for a in big)} in² per point > the {amax:.1f} in² "
                   f"one point of the {face} face carries (Eq 5-34)")
    gap = engage_frac * design.travel_m()[GROUP_MODE_AXIS[direction]]
    clear = design.clearance_m[direction]
    by_sheet: dict = {}  # sheet thickness -> materials of which not one sheet fits
    for mat in materials or materials_soft_to_hard():
        if _fewest_sheets(design, direction, mat, engage_frac) is None:
            by_sheet.setdefault(mat.default_sheet_thickness_in * IN_M, []).append(mat.name)
    for t, names in by_sheet.items():
        out.append(f"{direction}: engage gap {gap / IN_M:.3f} in + one {t / IN_M:.3f} in sheet of {', '.join(names)} = "
                   f"{(gap + t) / IN_M:.3f} in > clearance {clear / IN_M:.3f} in")
    return out


def _failing_directions(row: dict, design: Design) -> set:
    """Directions whose constraint a severe-shock row of ``design`` breaks: its mode bottoms out,
    its wall is hit, or its stop is over-compressed."""
    bad = set()
    for g in DIRECTIONS:
        if row[f"max_iso_{mode_of(design, g)}_frac"] >= 1.0 or row[f"min_clearance_{g}_in"] <= 0.0:
            bad.add(g)
        b = design.bumps.get(g)
        if b is not None and not b.is_linear and row[f"max_bump_strain_{g}"] > b.material.max_strain_frac:
            bad.add(g)
    return bad


def _closest_failure(row: dict) -> str:
    """The constraint a design misses by the least, in words (wall margins relative to the clearance)."""
    margins = []
    for mode in ("shear", "roll", "comp", "tension"):
        margins.append((row[f"max_iso_{mode}_frac"] - 1.0, f"isolator {mode} travel at {100 * row[f'max_iso_{mode}_frac']:.0f} % of rated"))
    for g in DIRECTIONS:
        c = row[f"min_clearance_{g}_in"]
        margins.append((-c / row[f"clearance_{g}_in"], f"{g} wall clearance {c:+.3f} in"))
    bad = [m for m in margins if m[0] >= 0]
    pick = min(bad) if bad else max(margins)
    return pick[1]


@dataclass
class FlowResult:
    design: Design | None
    rows: dict  # input name -> metric row of the chosen design
    evaluations: int
    trail: list  # (options index per direction, feasible) per round
    reason: str = ""
    #: direction -> the engage fractions searched (``engage: auto``; the grid fractions that leave
    #: room for one sheet)
    searched: dict = field(default_factory=dict)
    #: designs of the pick's total area with a larger summed searched engage, simulated before it
    #: and not feasible (the tie rule's evidence)
    larger_engage_failed: int = 0


def _area_in2(b) -> float:
    return 0.0 if b is None else b.area_m2 / IN2_M2 * len(b.points) * len(geometry.GROUP_FACES[b.group])


def _option_key(b, rank, searched: bool = False) -> tuple:
    """Flow chart order of one direction's option: least silicone, then (where the engage is
    searched, ``engage: auto``) the larger engage, fewest points, softest material. The engage
    enters as whole percent (grid fractions are exact there), so summed keys compare exactly."""
    if b is None:
        return (0.0, 0, 0, 0)
    return (round(_area_in2(b), 9), -round(100 * b.engage_frac) if searched else 0, len(b.points),
            rank[b.material.name] + 1)


def _in_flow_order(option_lists: list, rank, searched=None) -> "itertools.Iterator":
    """Joint options (one per direction) in order of the summed keys of :func:`_option_key`
    (total area, then the summed engage of the searched directions, largest first, then total
    points, then summed softness rank), generated lazily best-first, so the product of the lists
    is never built. ``searched``: per list, whether its direction's engage is searched."""
    import heapq

    searched = searched or [False] * len(option_lists)
    lists = [sorted(opts, key=lambda b, a=a: _option_key(b, rank, a)) for opts, a in zip(option_lists, searched)]
    keys = [[_option_key(b, rank, a) for b in opts] for opts, a in zip(lists, searched)]

    def total(idx):
        return tuple(map(sum, zip(*(keys[d][i] for d, i in enumerate(idx)))))

    start = (0,) * len(lists)
    heap, seen = [(total(start), start)], {start}
    while heap:
        _, idx = heapq.heappop(heap)
        yield tuple(lists[d][i] for d, i in enumerate(idx))
        for d in range(len(lists)):
            if idx[d] + 1 < len(lists[d]):
                nxt = idx[:d] + (idx[d] + 1,) + idx[d + 1:]
                if nxt not in seen:
                    seen.add(nxt)
                    heapq.heappush(heap, (total(nxt), nxt))


def flow_chart(design: Design, inputs: list[TrayInput], engage_frac: dict, materials=None,
               areas_in2=_AREAS_IN2, max_rounds: int | None = None, batch: int = 128, robust=None,
               grid=ENGAGE_GRID) -> FlowResult:
    """The bump stop flow chart of Fig 7-1.

    1. Which directions need a stop: every direction starts with none; after each severe-shock
       simulation every direction whose constraint failed (its mode bottomed out, its wall was
       hit, its stop over-compressed) moves to its next option (fewest points, least area,
       softest material first). Directions that never fail get no stop (as Y in Table 7-4).
    2. The design: the joint options of the directions that need a stop, in the flow chart's
       order (least total silicone area, then fewest points, then softest materials; generated
       lazily by :func:`_in_flow_order`), are
       simulated in batches until the first one feasible under the severe shock and then under
       every other input; so no design of those options feasible under all inputs uses less
       silicone. With a ``requirements:`` block "feasible" includes them (the verdict's rule):
       step 1 ends once no direction's constraint fails, and step 2 searches its options for
       the first design that also meets the requirements.

    A direction whose engage is ``"auto"`` has its options at every fraction of ``grid`` that
    leaves room for one sheet (:func:`engage_grid`), ordered by area, then the larger engage
    (:func:`_option_key`); both steps then run over those options, so the pick is the least-area
    feasible design over the grid, and of the designs of that area the one with the largest
    summed engage (fewer contacts in typical shocks, thesis section 7.5.1), then the flow
    chart's own order. It equals the least-area pick of the flow chart run at every grid
    combination with ties to the larger engage (tests/test_engage_auto.py).

    Parameters
    ----------
    design : batsusp.model.design.Design
        The isolator design (its own stops are ignored).
    inputs : list of TrayInput
        The first shock is the severe one; the pick must be feasible under every input.
    engage_frac : dict
        Direction -> engage fraction of the rated travel, or ``"auto"`` to search it on ``grid``.
    materials : list of str, optional
        Silicones to choose from, soft to hard (default: every catalogue silicone).
    areas_in2 : sequence of float
        Areas per point (in²) to choose from.
    max_rounds : int, optional
        Rounds of step 1 before giving up (default: no limit; step 1 ends anyway once a failing
        direction has no option left, each round moving at least one direction on by one).
    batch : int
        Joint options simulated per kernel batch in step 2.
    robust : batsusp.model.config.UncertaintyConfig, optional
        Step 2 takes the first joint option that is ``feasible_robust`` (p_feasible ≥
        p_required over its tolerance samples, :mod:`batsusp.sweep.robust`) under every input,
        not just nominally feasible; the rows then carry the robust columns. Step 1 stays nominal.
    grid : sequence of float
        The engage fractions an ``"auto"`` direction searches (default :data:`ENGAGE_GRID`,
        0.05 steps in (0, 1]).

    Returns
    -------
    FlowResult
        ``design`` (None when no option is feasible, with ``reason``), ``rows`` (its metric row
        per input), ``evaluations`` (designs simulated), ``trail``.

    References
    ----------
    Thesis Fig 7-1 and Tables 7-2/7-4.

    Examples
    --------
    >>> from batsusp import design_from_config, flow_chart, load_config, load_input
    >>> from batsusp.tools.optimize import with_bumps
    >>> bare = with_bumps(design_from_config(load_config("stacked")), {})
    >>> pulse = load_input({"type": "half_sine", "axis": "z", "peak_g": 20, "duration_ms": 11, "length_s": 0.3})
    >>> pick = flow_chart(bare, [pulse], {"x": 0.5, "y": 0.5, "top": 0.5, "bottom": 0.5})
    >>> {g: (b.material.name, b.sheets, len(b.points)) for g, b in pick.design.bumps.items()}
    {'top': ('HT-1260', 3, 4), 'bottom': ('HT-1260', 3, 4)}
    """
    _judges_no_mission(design, "optimize-bumpstop")

    def robust_ok(d, rows, inps):
        """(robust under ``inps``, tolerance samples run): sampling stops once decided."""
        if robust is None or not inps:
            return True, 0
        from ..sweep.robust import add_robust_columns

        add_robust_columns(rows, [d], inps, robust)
        return all(r["feasible_robust"] for r in rows), sum(r["samples_used"] for r in rows)

    severe = inputs[0]
    options = {g: _engage_options(design, g, engage_frac[g], materials, areas_in2, grid=grid) for g in DIRECTIONS}
    searched = {g: engage_grid(design, g, materials, grid) for g in DIRECTIONS if engage_frac[g] == AUTO}
    idx = {g: 0 for g in DIRECTIONS}
    trail = []
    last = None
    found = None
    for _ in (range(max_rounds) if max_rounds is not None else itertools.count()):
        cand = with_bumps(design, {g: options[g][idx[g]] for g in DIRECTIONS})
        row = evaluate_designs([cand], [severe])[0]
        trail.append((dict(idx), row["feasible"]))
        last = row
        if row["feasible"]:
            found = cand
            break
        bad = _failing_directions(row, cand)
        if not bad and row.get("meets_requirements") is False:
            found = cand  # the stops hold the pack; the battery's requirements are step 2's to meet
            break
        if not bad:
            return FlowResult(None, {severe.name: row}, len(trail), trail, reason=row["reasons"], searched=searched)
        exhausted = [g for g in bad if idx[g] + 1 >= len(options[g])]
        if exhausted:
            why = [f"{g}: all {len(options[g]) - 1} options tried" if len(options[g]) > 1 else
                   "; ".join(_option_limits(design, g, grid[0] if engage_frac[g] == AUTO else engage_frac[g],
                                            materials, areas_in2)) or f"{g}: no option"
                   for g in sorted(exhausted)]
            return FlowResult(None, {severe.name: row}, len(trail), trail,
                              reason=f"no option left for {', '.join(sorted(exhausted))} ({'; '.join(why)}); "
                                     f"closest constraint: {_closest_failure(row)}", searched=searched)
        for g in bad:
            idx[g] += 1
    if found is None:
        return FlowResult(None, {severe.name: last}, len(trail), trail, reason="round limit reached", searched=searched)
    needed = [g for g in DIRECTIONS if g in found.bumps]
    rank = {m.name: i for i, m in enumerate(materials or materials_soft_to_hard())}
    auto = [engage_frac[g] == AUTO for g in needed]
    combos = _in_flow_order([options[g] for g in needed], rank, auto)
    n_eval = len(trail)
    pick = None
    first_failure, severe_ok = None, 0
    tried = []  # (total area, summed searched engage) of every joint option passed over
    while True:
        part = list(itertools.islice(combos, batch))
        if not part:
            break
        designs = [with_bumps(design, dict(zip(needed, c))) for c in part]
        rows = evaluate_designs(designs, [severe])
        n_eval += len(designs)
        first_failure = first_failure or next((r["reasons"] for r in rows if not r["feasible"]), None)
        severe_ok += sum(bool(r["feasible"]) for r in rows)
        for k, r in enumerate(rows):
            ok, used = robust_ok(designs[k], [r], [severe]) if r["feasible"] else (False, 0)
            n_eval += used
            if ok:
                # "best" means feasible under every input: a pick that fails another one is passed over
                others = evaluate_designs([designs[k]], inputs[1:])
                n_eval += len(others)
                ok, used = (robust_ok(designs[k], others, inputs[1:]) if all(o["feasible"] for o in others)
                            else (False, 0))
                n_eval += used
                if ok:
                    pick, out = designs[k], {severe.name: r, **{o["input"]: o for o in others}}
                    break
            tried.append(_joint_key(part[k], auto, rank)[:2])
        if pick is not None:
            break
    if pick is None:
        why = (("no joint option feasible under the severe shock is "
                + ("robustly feasible (p_feasible ≥ p_required) under every input" if robust is not None
                   else "feasible under every other input")) if severe_ok else
               f"no joint option of the stops for {', '.join(needed)} is feasible under {severe.name} "
               f"({n_eval - len(trail)} tried); the first in flow order fails: {first_failure}")
        return FlowResult(None, {severe.name: last}, n_eval, trail, reason=why, searched=searched)
    area, engage = _joint_key([pick.bumps.get(g) for g in needed], auto, rank)[:2]
    return FlowResult(pick, out, n_eval, trail, searched=searched,
                      larger_engage_failed=sum(1 for a, e in tried if a == area and e < engage))


def _joint_key(option, searched, rank) -> tuple:
    """The summed :func:`_option_key` of one joint option (one stop or None per direction)."""
    return tuple(map(sum, zip(*(_option_key(b, rank, a) for b, a in zip(option, searched)))))


# --------------------------------------------------------------------------- exhaustive + Pareto

def exhaustive(design: Design, inputs: list[TrayInput], engage_frac: dict, materials=None, areas_in2=_AREAS_IN2,
               point_sets=None, skip=(), chunk: int = 512):
    """Every combination of the per-direction options (no stop, or materials × point sets ×
    areas; the directions in ``skip`` get none), simulated under the severe and typical shocks.

    Returns a DataFrame, one row per design, with the objectives and ``pareto``: feasible under
    both shocks and on the front of severe peak, typical peak and silicone area."""
    _judges_no_mission(design, "optimize-bumpstop --exhaustive")
    import pandas as pd

    opts = {g: ([None] if g in skip else _direction_options(design, g, engage_frac[g], materials, areas_in2,
                                                            (point_sets or {}).get(g))) for g in DIRECTIONS}
    combos = list(itertools.product(*[range(len(opts[g])) for g in DIRECTIONS]))
    frames = []
    shocks = [i for i in inputs if i.kind == "shock"][:2]
    for start in range(0, len(combos), chunk):
        designs = [with_bumps(design, {g: opts[g][c[k]] for k, g in enumerate(DIRECTIONS)})
                   for c in combos[start:start + chunk]]
        rows = evaluate_designs(designs, shocks)
        frames.append(pd.DataFrame(rows))
    df = pd.concat(frames, ignore_index=True) if frames else pd.DataFrame()
    if df.empty:
        return df
    out = trade_table(df, shocks[0].name, shocks[-1].name)
    return out.reset_index()


def _engage_choice(direction: str, bump, source: dict | None, searched: dict, taken: str) -> str:
    """Why a direction has its engage, for the tables' ``engage_choice``: searched on the grid
    (``taken``: by which rule) or where the fraction came from (:func:`resolve_engage`)."""
    if direction in searched:
        fit = searched[direction]
        if bump is None:
            return "auto: no stop needed"
        return f"auto {fit[0]:g}-{fit[-1]:g}: {taken}"
    if bump is None:
        return "-"
    return (source or {}).get(direction, "given")


def _table_rows(design: Design, source: dict | None = None, searched: dict | None = None) -> list[dict]:
    """The chosen design in the form of Tables 7-2/7-4, with why each engage (``engage_choice``)."""
    rows = []
    for g in DIRECTIONS:
        b = design.bumps.get(g)
        choice = _engage_choice(g, b, source, searched or {}, "largest at least area")
        if b is None:
            rows.append({"direction": g, "engage": "-", "engage_frac": None, "engage_choice": choice, "material": "-",
                         "thickness_in": "-", "sheets": 0, "points": "-"})
            continue
        rows.append({"direction": g, "engage": f"{b.engage_frac:.0%}", "engage_frac": float(b.engage_frac),
                     "engage_choice": choice,
                     "material": "linear" if b.is_linear else b.material.name,
                     "thickness_in": "-" if b.is_linear else f"{b.sheet_thickness_m / IN_M:.3g}",
                     "sheets": 0 if b.is_linear else b.sheets, "points": ", ".join(map(str, b.points)),
                     "area_in2": None if b.is_linear else round(b.area_m2 / IN2_M2, 3)})
    return rows


def design_to_config(design: Design, base: dict) -> dict:
    """A config for ``batsusp simulate``: the base config with the design's stops."""
    out = {k: v for k, v in base.items() if k != "sweep"}
    bumps = {}
    for g, b in design.bumps.items():
        if b.is_linear:
            bumps[g] = {"material": "linear", "stiffness_n_m": float(b.stiffness_n_m), "zeta": float(b.zeta),
                        "points": [int(p) for p in b.points], "engage_frac": float(b.engage_frac)}
        else:
            bumps[g] = {"material": b.material.name, "sheets": int(b.sheets),
                        "sheet_thickness_in": float(round(b.sheet_thickness_m / IN_M, 6)),
                        "area_in2": float(round(b.area_m2 / IN2_M2, 6)), "points": [int(p) for p in b.points],
                        "engage_frac": float(b.engage_frac)}
    out["bump_stops"] = bumps
    return out


def tuned_config(design: Design, base: dict, input_name, input_spec) -> dict:
    """:func:`design_to_config` for a tune-linear result, with the input it was tuned under
    (``input_spec``, its ``scale:`` included) in place of ``input_name`` among the base config's
    inputs, or first when the base does not list it: the written config reproduces the run."""
    inputs = [input_spec if s == input_name else s for s in base.get("inputs", [])]
    if input_spec not in inputs:
        inputs.insert(0, input_spec)
    return design_to_config(design, {**base, "inputs": inputs})


# --------------------------------------------------------------------------- the defaults both commands share

def resolve_engage(design: Design, config=None, option=None, default: float = 0.5) -> tuple[dict, dict]:
    """The engage fraction per direction tune-linear and optimize-bumpstop design with, and
    where each came from, in order of precedence: ``option`` (``--engage``), ``config`` (the
    config's top-level ``engage_frac:``), the design's own stop's, else ``default``.

    Parameters
    ----------
    design : batsusp.model.design.Design
        The design whose stops' engage fractions are the fallback.
    config : str, float or dict, optional
        ``"auto"``, a fraction, or direction -> ``"auto"`` or fraction (the config's key).
    option : dict, optional
        Direction -> ``"auto"`` or fraction (``--engage``; ``--engage auto`` gives every direction).
    default : float
        The fraction of a direction with none of the above.

    Returns
    -------
    engage : dict
        Direction -> fraction or ``"auto"``.
    source : dict
        Direction -> ``"--engage"``, ``"config engage_frac"``, ``"the config's stop"`` or
        ``"default"``.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config
    >>> d = design_from_config(load_config("single"))
    >>> engage, source = resolve_engage(d, {"top": "auto"}, {"x": 0.4})
    >>> engage
    {'x': 0.4, 'y': 0.5, 'top': 'auto', 'bottom': 0.75}
    >>> source["y"], source["bottom"]
    ('default', "the config's stop")
    """
    if config is not None and not isinstance(config, dict):
        config = {g: config for g in DIRECTIONS}
    engage, source = {}, {}
    for g in DIRECTIONS:
        for where, values in (("--engage", option), ("config engage_frac", config)):
            if values and g in values:
                engage[g], source[g] = values[g], where
                break
        else:
            engage[g], source[g] = ((design.bumps[g].engage_frac, "the config's stop") if g in design.bumps
                                    else (default, "default"))
    return engage, source


def shocks_first(inputs: list[TrayInput]) -> list[TrayInput]:
    """A config's inputs in the order the flow chart takes them: the shocks first (the first is
    the severe one it designs against), then the rest, each group in the config's order."""
    shocks = [i for i in inputs if i.kind == "shock"]
    if not shocks:
        raise BatsuspError("inputs: the bump stop design needs a shock input (e.g. severe_shock) among the config's "
                           f"inputs; it has {', '.join(i.name for i in inputs)}")
    return shocks + [i for i in inputs if i.kind != "shock"]


# --------------------------------------------------------------------------- the tables the CLI prints

def flow_table(res: FlowResult, name: str, source: dict | None = None):
    """The flow chart's design as Tables 7-2/7-4, why each engage (``source``: where each fixed
    one came from, :func:`resolve_engage`; the searched ones say so), and its verdict per input
    in the notes."""
    from ..core.tables import Column, Table

    rows = _table_rows(res.design, source, res.searched)
    notes = []
    if res.searched:
        area = sum(_area_in2(b) for b in res.design.bumps.values())
        notes.append(f"  engage auto ({', '.join(res.searched)}): over the grid fractions that leave room for one sheet, "
                     f"the least-area feasible design ({area:.0f} in²), of that area the largest summed engage"
                     + (f" ({res.larger_engage_failed} of that area with a larger engage simulated first, none feasible)"
                        if res.larger_engage_failed else ""))
    for inp, row in res.rows.items():
        peak = max(row[f"peak_accel_{a}_g"] for a in "xyz")
        notes.append(f"  {inp:<14} feasible: {'yes' if row['feasible'] else 'no'}   peak {peak:.2f} g"
                     + (f"   p_feasible {row['p_feasible']:.2f}" if "p_feasible" in row else "")
                     + ("" if row["feasible"] else f"   ({row['reasons']})"))
    return Table("design", rows, [
        Column("direction", "Direction", align="<"), Column("engage", "Engage"),
        Column("engage_choice", "Engage choice", align="<"), Column("material", "Material", align="<"),
        Column("thickness_in", "Thickness [in]"), Column("sheets", "# Sheets"), Column("area_in2", "Area/pt [in²]"),
        Column("points", "Attachment Locations", align="<")],
        title=f"Bump stop design for {name} by the flow chart of Fig 7-1 ({res.evaluations} simulations)", notes=notes)


def exhaustive_tables(front, pick_id: str, top: int = 12) -> list:
    """The exhaustive search's summary: its Pareto front (least silicone first, ``top`` rows)
    with the counts, the minimum-area feasible design and whether the flow chart's pick
    (``pick_id``) is on the front, as a table (``front``) with those lines as its notes."""
    from ..core.tables import Column, Table
    from ..model.labels import design_label

    feas = front[front["feasible_all"]]
    needed = [g for g in DIRECTIONS if front[f"bump_{g}_material"].notna().any()]
    head = (f"exhaustive: {len(front)} designs over {', '.join(needed)}, {len(feas)} feasible, "
            f"{int(front['pareto'].sum())} on the Pareto front of " + ", ".join(OBJECTIVES))
    rows = [{"design_id": r["design_id"], "silicone_area_in2": float(r["silicone_area_in2"]),
             "severe_peak_g": float(r["severe_peak_g"]), "typical_peak_g": float(r["typical_peak_g"]),
             "label": design_label(r)}
            for _, r in feas[feas["pareto"]].sort_values("silicone_area_in2").head(top).iterrows()]
    notes = []
    if len(feas):
        best = feas.loc[feas["silicone_area_in2"].idxmin()]
        notes.append(f"  minimum-area feasible: {best['silicone_area_in2']:.0f} in², severe {best['severe_peak_g']:.1f} g, "
                     f"typical {best['typical_peak_g']:.2f} g  ({best['design_id']})")
    on = bool(front.loc[front["design_id"] == pick_id, "pareto"].any())
    notes.append(f"  the flow chart's pick is {'on' if on else 'not on'} the front")
    return [Table("front", rows, [
        Column("silicone_area_in2", "area", "in²", ".0f"), Column("severe_peak_g", "severe", "g", ".1f"),
        Column("typical_peak_g", "typical", "g", ".2f"), Column("label", "design (Pareto front)", align="<")],
        title=head, notes=notes)]


def tune_table(res: TuneResult, design: Design, input_name: str, source: dict | None = None):
    """tune-linear's result per direction: mode, engage and why (``source``: where each fixed
    one came from, :func:`resolve_engage`), stiffness (None: no stop needed), the share of rated
    travel and of the first limit used."""
    from ..core.tables import Column, Table

    rows = []
    for g in DIRECTIONS:
        b = res.design.bumps.get(g)
        rows.append({"direction": g, "mode": mode_of(design, g), "engage_frac": b.engage_frac if b else None,
                     "engage_choice": _engage_choice(g, b, source, res.searched, "largest feasible"),
                     "stiffness_n_m": res.stiffness_n_m[g], "travel_used_frac": res.travel_frac[g],
                     "limit_used_frac": res.use_frac[g]})
    passed = [f"  engage {', '.join(f'{g}={e:g}' for g, e in at.items())} passed over: {why}" for at, why in res.passed_over]
    pct = lambda v: f"{100 * v:.1f}%"  # noqa: E731
    return Table("tuned", rows, [
        Column("direction", align="<"), Column("mode", align="<"), Column("engage_frac", "engage", fmt=lambda v: f"{v:.0%}"),
        Column("engage_choice", "engage choice", align="<"),
        Column("stiffness_n_m", "stiffness", "N/m", fmt=".4g"), Column("travel_used_frac", "travel used", fmt=pct),
        Column("limit_used_frac", "limit used", fmt=pct)],
        title=f"Linear bump stops tuned for {design.name} under {input_name} ({res.simulations} simulations, batched)",
        notes=[f"  {g}: no stop needed" for g in DIRECTIONS if res.stiffness_n_m[g] is None] + passed)
