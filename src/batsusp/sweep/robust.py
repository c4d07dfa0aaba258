"""Feasibility under tolerances in the sweep (issue 13, docs/model.md §16): every design is run
at up to ``uncertainty.samples`` draws of its uncertain catalogue values
(:mod:`batsusp.analysis.uncertainty`) in the same batched kernel as the nominal designs (designs ×
samples as one list of designs, so the vibration reuse and the step check apply to the samples
as they do to the designs), and each nominal row gains the robust columns (:data:`ROBUST_COLUMNS`).

Sampling is sequential (issue 18): per design and input, ``uncertainty.batch`` draws at a time
in the order drawn, until :func:`batsusp.analysis.uncertainty.decided` (all samples ran, the samples
left cannot change the verdict, or the Clopper–Pearson interval at ``uncertainty.confidence``
lies wholly on one side of ``p_required``). A design far from ``p_required`` stops after a few
samples; the rows say how many ran (``samples_used``) and the interval (``p_feasible_lo``,
``p_feasible_hi``).

A sample that has failed stops there (:func:`_screen`): under a shock, for a design whose
nominal run failed, the record runs in blocks and a sample whose verdict on the record so far
fails leaves the batch; every dynamic rule of a shock reads running extremes, so the verdict,
``p_feasible`` and ``feasible_robust`` are those of the whole record, while the stopped
sample's extremes (``worst_*``) are those up to its stop (``samples_cut`` counts them;
docs/model.md §16.2).

The draws of a design are seeded by the config's seed and its *isolator design* (the design
parameters without the stops, :func:`_isolator_key`): the stop variants of one isolator design
see the same draws (common random numbers), so their samples share vibration runs exactly as
the nominal variants do, the cost stays within ``samples`` × the nominal sweep, and the draws
and the stops depend on neither the chunk nor the worker.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json

import numpy as np

from ..analysis.extremes import exposure_of
from ..analysis.uncertainty import MODES, PARAMS, clopper_pearson, decided, draw_unit, largest, sample_design, tolerances_for
from ..model import kernel
from ..model.design import Design, compile_designs, stiffness_set_for
from ..model.geometry import GROUPS
from ..model.space import design_params, designs_params
from ..model.steps import plan_steps, stiffest_modes
from .batch import make_batch, srs_setup
from .rows import evaluate_designs, metric_row

#: the columns every row gains under ``uncertainty:``
ROBUST_COLUMNS = ("p_feasible", "p_feasible_lo", "p_feasible_hi", "p_feasible_all_inputs", "feasible_robust",
                  "robust_samples", "samples_used", "samples_cut",
                  *(f"worst_iso_{m}_frac" for m in MODES), *(f"worst_clearance_{g}_in" for g in GROUPS),
                  *(f"worst_bump_strain_{g}" for g in GROUPS), "fragile_to", "tolerances")


def _isolator_key(design: Design, params: dict | None = None) -> str:
    """The design's parameters without its stops, hashed: what its draws are seeded by
    (``params``: its :func:`batsusp.model.space.design_params` when the caller has them)."""
    p = {k: v for k, v in (params or design_params(design)).items() if not k.startswith("bump_")}
    return hashlib.sha256(json.dumps(p, sort_keys=True, default=str).encode()).hexdigest()[:16]


def sample_designs(design: Design, unc, stiffness_sets) -> tuple[list, np.ndarray, dict]:
    """The sample designs of one design, their draws (samples, len(PARAMS)) in [−1, 1) and the
    tolerances they were drawn with. Each sample's isolator is named ``<part>~<k>``, so that
    only samples of equal draws can share a vibration run."""
    tol = tolerances_for(design, unc.tolerance, stiffness_sets)
    z = draw_unit(unc.samples, unc.seed, _isolator_key(design))
    return [_sample(design, z, tol, k) for k in range(unc.samples)], z, tol


def _sample(design: Design, z: np.ndarray, tol: dict, k: int, parts: dict | None = None) -> Design:
    """Sample ``k`` of :func:`sample_designs` alone. With ``parts`` (a dict kept across calls),
    samples of designs that share a part share its perturbed copy where the copies are equal
    (the stop variants of an isolator design at one draw: one isolator, damping and travel),
    so the sweep's per-part work (:func:`batsusp.sweep.evaluate_designs`) is done once for them."""
    d = sample_design(design, z[k], tol)
    d.isolator = dataclasses.replace(d.isolator, part=f"{design.isolator.part}~{k}")
    if parts is None:
        return d
    d.isolator = parts.setdefault(("isolator", id(design.isolator), k, tuple(sorted(d.isolator.values.items()))),
                                  d.isolator)
    d.damping = parts.setdefault(("damping", id(design.damping), dataclasses.astuple(d.damping)), d.damping)
    if d.travel_scale is not None:
        d.travel_scale = parts.setdefault(("travel", tuple(sorted(d.travel_scale.items()))), d.travel_scale)
    if d.bumps is not design.bumps:
        d.bumps = {g: b if b is design.bumps[g] else parts.setdefault(("group", id(design.bumps[g]), b.material.c_psi), b)
                   for g, b in d.bumps.items()}
    return d


def _fragile_to(scales: np.ndarray, failed: np.ndarray, tol: dict) -> str | None:
    """The parameter whose scale correlates most (|Spearman ρ|) with failure; None when every
    sample passes or every sample fails (no correlation to speak of)."""
    from scipy.stats import spearmanr

    if failed.all() or not failed.any():
        return None
    best, best_rho = None, 0.0
    for j, name in enumerate(PARAMS):
        if largest(tol.get(name, 0.0)) <= 0 or np.ptp(scales[:, j]) == 0:
            continue
        rho = abs(float(spearmanr(scales[:, j], failed.astype(float)).statistic))
        if np.isfinite(rho) and rho > best_rho:
            best, best_rho = name, rho
    return best


def _worst(values, how):
    v = np.array([np.nan if x is None else x for x in values], dtype=float)
    if np.isnan(v).all():
        return np.nan
    return float(np.nanmax(v) if how == "max" else np.nanmin(v))


#: the screen's window (s): a screened sample's record runs in blocks of 1, 2, 4, … windows
#: and is looked at after each (1, 3, 7, 15, … windows in: :func:`_screen`)
SCREEN_WINDOW_S = 0.05


def screens(inp) -> bool:
    """Whether samples under ``inp`` can stop at their first failure (:func:`_screen`): a shock
    judged over its own record, whose every dynamic rule reads running extremes."""
    return inp.kind == "shock" and exposure_of(inp).basis == "record"


def _limits(designs: list[Design], arrays: list, width: int) -> tuple:
    """What :func:`_screen`'s look compares the running extremes with, per design: the rated
    travels (n, 4), the six walls' clearances as bounds on the corners' max x, min x, … (n, 6)
    and each stop element's penetration at its rated strain (n, width; inf for a linear stop
    and past the design's own elements)."""
    travel = np.array([d.travel_m() for d in designs], dtype=float).reshape(len(designs), 4)
    walls = np.array([[d.clearance_m[k] * sign for k, sign in (("x", 1), ("x", -1), ("y", 1), ("y", -1),
                                                                ("bottom", 1), ("top", -1))] for d in designs])
    pen = np.full((len(designs), width), np.inf)
    for i, (d, arr) in enumerate(zip(designs, arrays)):
        for g, b in d.bumps.items():
            if not b.is_linear:
                idx = arr.group_rows[g]
                pen[i, idx] = arr.bumps["thickness_m"][idx] * b.material.max_strain_frac
    return travel, walls.reshape(len(designs), 6), pen


_ISO = ("iso_x_m", "iso_y_m", "iso_comp_m", "iso_tension_m")
_CORNERS = ("corner_x_max_m", "corner_x_min_m", "corner_y_max_m", "corner_y_min_m", "corner_z_max_m",
            "corner_z_min_m")


def _past_a_limit(out, limits) -> np.ndarray:
    """Per design of the batch ``out``, whether its running extremes already break a travel,
    clearance or strain limit (``limits``: :func:`_limits` of the same designs) or it diverged:
    the look that picks whom :func:`_screen` judges (the verdict itself decides)."""
    travel, walls, pen_limit = limits
    met = out.metrics
    iso = np.column_stack([met[f] for f in _ISO])
    corner = np.column_stack([met[f] for f in _CORNERS])
    return ((met["diverged_at"] >= 0) | (iso >= travel).any(axis=1) | (corner[:, ::2] >= walls[:, ::2]).any(axis=1)
            | (corner[:, 1::2] <= walls[:, 1::2]).any(axis=1) | (out.pen_max_m > pen_limit).any(axis=1))


def _screen(designs: list[Design], inp) -> dict:
    """Run ``designs`` under a shock ``inp`` (:func:`screens`) block by block and stop each at
    the first look at which it has failed; returns {index: its row} of those stopped.

    The kernel runs as :func:`batsusp.sweep.batch.stream_batch` does (its ``first``/``last``
    blocks, so a design that runs to the end has the metrics of one run, bit for bit), with
    windows of :data:`SCREEN_WINDOW_S`, so the metrics after each block are the running
    extremes of the record so far. After each block (blocks of 1, 2, 4, … windows), each design whose
    extremes already break a limit (:func:`_past_a_limit`) gets its row from those extremes
    (:func:`batsusp.sweep.metric_row`, the sweep's verdict); if that is not feasible, the design
    is stopped and leaves the batch. Sound because every dynamic rule of a shock's verdict
    compares a running maximum (travel, strain, peaks, SRS peaks before the free decay) or
    minimum (clearance) with a limit, and the divergence and static rules do not un-fail: a
    verdict that fails on a prefix of the record fails on the whole record, and the step check
    only ever refuses. A stopped row's metrics are those up to its stop (lower bounds of its
    whole run's); the designs not stopped are left to :func:`batsusp.sweep.evaluate_designs`."""
    if not designs:
        return {}
    sets = [stiffness_set_for(d, inp.kind) for d in designs]
    arrays, modes = [None] * len(designs), [None] * len(designs)
    for s in dict.fromkeys(sets):
        idx = [i for i, t in enumerate(sets) if t == s]
        these = [designs[i] for i in idx]
        comp = compile_designs(these, s)
        for i, a, m in zip(idx, comp, stiffest_modes(these, comp)):
            arrays[i], modes[i] = a, m
    steps = [plan_steps(d, a, inp.dt_s, mode=m) for d, a, m in zip(designs, arrays, modes)]
    batch = make_batch(designs, sets, arrays=arrays, substeps=[st.substeps for st in steps])
    d = batch.designs
    limits = _limits(designs, arrays, d.bumps.shape[1])
    _, coef, n_pad = srs_setup(inp.sample_rate_hz)
    out = kernel.Outputs.empty(len(designs), coef.shape[1], d.bumps.shape[1], d.probes.shape[1], 0)
    window = max(1, int(round(SCREEN_WINDOW_S * inp.sample_rate_hz)))
    live = np.arange(len(designs))
    stopped, start, size = {}, 0, window
    while live.size and start < inp.n:
        stop = min(inp.n, start + size)
        last = stop >= inp.n
        kernel.sweep_batch(inp.accel_m_s2[start:stop if last else stop + 1], inp.dt_s, coef, n_pad, d, out, window,
                           start == 0, last)
        if last:
            break
        keep = np.ones(live.size, dtype=bool)
        for k in np.flatnonzero(_past_a_limit(out, limits)):
            i = int(live[k])
            row = metric_row(designs[i], arrays[i], inp, out.metrics[k], out.srs_peak_g[k],
                             out.pen_max_m[k, : d.n_bump[k]], step=steps[i])
            if not row["feasible"]:
                row["cut_at_s"] = stop * inp.dt_s
                stopped[i], keep[k] = row, False
        if not keep.all():
            live = live[keep]
            limits = tuple(a[keep] for a in limits)
            d, out = kernel.Designs(*(a[keep] for a in d)), kernel.Outputs(*(a[keep] for a in out))
        start, size = stop, 2 * size
    return stopped


def _sample_rows(samples: list[Design], inp, screen: list[bool], step_check: bool, reuse_vibration: bool) -> list[dict]:
    """The rows of ``samples`` under ``inp``: those with ``screen`` true run through
    :func:`_screen` where the input allows it (:func:`screens`), and the ones it does not stop,
    with all the others, through :func:`batsusp.sweep.evaluate_designs`."""
    picked = [j for j, s in enumerate(screen) if s] if screens(inp) else []
    cut = {picked[j]: r for j, r in _screen([samples[j] for j in picked], inp).items()}
    rest = [j for j in range(len(samples)) if j not in cut]
    rows = dict(zip(rest, evaluate_designs([samples[j] for j in rest], [inp], reuse_vibration, step_check=step_check)))
    return [cut[j] if j in cut else rows[j] for j in range(len(samples))]


def _sequential_rows(designs: list, drawn: list, inp, unc, step_check: bool, reuse_vibration: bool,
                     screen: list[bool] | None = None) -> list[list[dict]]:
    """The sample rows of every design under one input, run in rounds of ``unc.batch`` samples
    per undecided design (the designs of a round as one list through the batched kernel) until
    :func:`batsusp.analysis.uncertainty.decided`; ``drawn[i]`` is design i's draws and tolerances. Samples
    run in the order drawn, so a design stopped after n has the first n rows of the full
    sampling; only the samples that run are built. The samples of a design with ``screen[i]``
    stop at their first failure (:func:`_sample_rows`); a stopped row has ``cut_at_s``."""
    rows = [[] for _ in designs]
    parts: dict = {}  # perturbed parts the samples share (every design lives through this call)
    todo = list(range(len(designs)))
    screen = screen or [False] * len(designs)
    while todo:
        run = [(i, k) for i in todo for k in range(len(rows[i]), min(len(rows[i]) + unc.batch, unc.samples))]
        samples = [_sample(designs[i], *drawn[i], k, parts) for i, k in run]
        for (i, _), r in zip(run, _sample_rows(samples, inp, [screen[i] for i, _ in run], step_check, reuse_vibration)):
            rows[i].append(r)
        todo = [i for i in todo if not decided(sum(bool(r["feasible"]) for r in rows[i]), len(rows[i]), unc.samples,
                                               unc.p_required, unc.confidence)]
    return rows


def robust_columns(designs: list[Design], inputs, unc, step_check: bool = True, reuse_vibration: bool = True,
                   nominal: list | None = None) -> list[dict]:
    """The robust columns of every design under every input, sampled sequentially.

    Parameters
    ----------
    designs : list of Design
    inputs : list of TrayInput
    unc : batsusp.model.config.UncertaintyConfig
        Samples (the most per design), seed, tolerance overrides, p_required, and the
        sequential rule's batch and confidence.
    step_check, reuse_vibration : bool
        As :func:`batsusp.sweep.evaluate_designs`, which runs the samples.
    nominal : list of bool, optional
        The nominal verdict (``feasible``) of every design × input, input-major as the rows.
        The samples of a design whose nominal run failed a shock stop at their first failure
        (:func:`_screen`); without it, every sample runs its whole record.

    Returns
    -------
    list of dict
        One per design × input, in the order of :func:`batsusp.sweep.evaluate_designs`' rows
        (input-major): :data:`ROBUST_COLUMNS`.

    Notes
    -----
    Each design × input runs its draws ``unc.batch`` at a time, in the order drawn, and stops
    once :func:`batsusp.analysis.uncertainty.decided` (docs/model.md §16.2): ``samples_used`` of them
    ran, ``p_feasible`` is their feasible share, ``p_feasible_lo``/``p_feasible_hi`` the
    Clopper–Pearson interval at ``unc.confidence`` on it, ``feasible_robust`` is
    ``p_feasible ≥ p_required``; the ``worst_*`` extremes and ``fragile_to`` are over the
    samples that ran. ``p_feasible_all_inputs`` is the share feasible under every input among
    the first min(samples_used) samples, the ones every input ran. ``samples_cut`` of the
    samples stopped at their first failure (``nominal`` False, a shock): their verdicts are
    those of the whole record, their extremes those up to the stop, so the design's
    ``worst_*`` are then lower bounds (beyond the limit that failed).
    """
    if not designs or not inputs:
        return []
    sets = tuple(sorted({stiffness_set_for(d, inp.kind) for d in designs for inp in inputs}))
    draws: dict = {}  # isolator key -> draws: the stop variants of an isolator design share them
    drawn = []
    for d, p in zip(designs, designs_params(designs)[0]):
        key = _isolator_key(d, p)
        if key not in draws:
            draws[key] = draw_unit(unc.samples, unc.seed, key)
        drawn.append((draws[key], tolerances_for(d, unc.tolerance, sets)))
    nd = len(designs)
    by_input = [_sequential_rows(designs, drawn, inp, unc, step_check, reuse_vibration,
                                 None if nominal is None else [not f for f in nominal[j * nd:(j + 1) * nd]])
                for j, inp in enumerate(inputs)]
    ok = [[np.array([r["feasible"] for r in rows[i]], dtype=bool) for i in range(len(designs))] for rows in by_input]
    common = [min(o[i].size for o in ok) for i in range(len(designs))]
    all_ok = [np.logical_and.reduce([o[i][:common[i]] for o in ok]) for i in range(len(designs))]
    cols = []
    for rows, oks in zip(by_input, ok):
        for i, (sr, (scales, tol)) in enumerate(zip(rows, drawn)):
            n, s = len(sr), int(oks[i].sum())
            lo, hi = clopper_pearson(s, n, unc.confidence)
            p = s / n
            c = {"p_feasible": p, "p_feasible_lo": lo, "p_feasible_hi": hi,
                 "p_feasible_all_inputs": float(all_ok[i].mean()), "feasible_robust": bool(p >= unc.p_required),
                 "robust_samples": int(unc.samples), "samples_used": n,
                 "samples_cut": sum("cut_at_s" in r for r in sr)}
            for m in MODES:
                c[f"worst_iso_{m}_frac"] = _worst([r[f"max_iso_{m}_frac"] for r in sr], "max")
            for g in GROUPS:
                c[f"worst_clearance_{g}_in"] = _worst([r[f"min_clearance_{g}_in"] for r in sr], "min")
                c[f"worst_bump_strain_{g}"] = _worst([r[f"max_bump_strain_{g}"] for r in sr], "max")
            c["fragile_to"] = _fragile_to(scales[:n], ~oks[i], tol)
            c["tolerances"] = json.dumps(tol, sort_keys=True)
            cols.append(c)
    return cols


def add_robust_columns(rows: list[dict], designs: list[Design], inputs, unc, step_check: bool = True) -> list[dict]:
    """``rows`` (from :func:`evaluate_designs` of ``designs`` under ``inputs``) with the robust
    columns added in place; returns them."""
    for row, c in zip(rows, robust_columns(designs, inputs, unc, step_check, nominal=[bool(r["feasible"]) for r in rows])):
        row.update(c)
    return rows


def robust_summary(design: Design, inputs, unc, step_check: bool = True) -> dict:
    """One design's nominal verdict and robust columns per input (``simulate`` with ``uncertainty:``)."""
    nominal = evaluate_designs([design], inputs, step_check=step_check)
    cols = robust_columns([design], inputs, unc, step_check, nominal=[bool(r["feasible"]) for r in nominal])
    return {"samples": unc.samples, "seed": unc.seed, "p_required": unc.p_required, "confidence": unc.confidence,
            "inputs": [{"input": r["input"], "feasible": bool(r["feasible"]), **c} for r, c in zip(nominal, cols)]}
