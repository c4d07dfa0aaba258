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

from ..analysis.uncertainty import MODES, PARAMS, clopper_pearson, decided, draw_unit, largest, sample_design, tolerances_for
from ..model.design import Design, stiffness_set_for
from ..model.geometry import GROUPS
from ..model.space import design_params, designs_params
from .rows import evaluate_designs

#: the columns every row gains under ``uncertainty:``
ROBUST_COLUMNS = ("p_feasible", "p_feasible_lo", "p_feasible_hi", "p_feasible_all_inputs", "feasible_robust",
                  "robust_samples", "samples_used",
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


def _sequential_rows(designs: list, drawn: list, inp, unc, step_check: bool, reuse_vibration: bool) -> list[list[dict]]:
    """The sample rows of every design under one input, run in rounds of ``unc.batch`` samples
    per undecided design (the designs of a round as one list through the batched kernel) until
    :func:`batsusp.analysis.uncertainty.decided`; ``drawn[i]`` is design i's draws and tolerances. Samples
    run in the order drawn, so a design stopped after n has the first n rows of the full
    sampling; only the samples that run are built."""
    rows = [[] for _ in designs]
    parts: dict = {}  # perturbed parts the samples share (every design lives through this call)
    todo = list(range(len(designs)))
    while todo:
        run = [(i, k) for i in todo for k in range(len(rows[i]), min(len(rows[i]) + unc.batch, unc.samples))]
        samples = [_sample(designs[i], *drawn[i], k, parts) for i, k in run]
        for (i, _), r in zip(run, evaluate_designs(samples, [inp], reuse_vibration, step_check=step_check)):
            rows[i].append(r)
        todo = [i for i in todo if not decided(sum(bool(r["feasible"]) for r in rows[i]), len(rows[i]), unc.samples,
                                               unc.p_required, unc.confidence)]
    return rows


def robust_columns(designs: list[Design], inputs, unc, step_check: bool = True, reuse_vibration: bool = True) -> list[dict]:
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
    the first min(samples_used) samples, the ones every input ran.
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
    by_input = [_sequential_rows(designs, drawn, inp, unc, step_check, reuse_vibration) for inp in inputs]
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
                 "robust_samples": int(unc.samples), "samples_used": n}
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
    for row, c in zip(rows, robust_columns(designs, inputs, unc, step_check)):
        row.update(c)
    return rows


def robust_summary(design: Design, inputs, unc, step_check: bool = True) -> dict:
    """One design's nominal verdict and robust columns per input (``simulate`` with ``uncertainty:``)."""
    nominal = evaluate_designs([design], inputs, step_check=step_check)
    cols = robust_columns([design], inputs, unc, step_check)
    return {"samples": unc.samples, "seed": unc.seed, "p_required": unc.p_required, "confidence": unc.confidence,
            "inputs": [{"input": r["input"], "feasible": bool(r["feasible"]), **c} for r, c in zip(nominal, cols)]}
