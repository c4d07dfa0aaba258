"""Feasibility under tolerances in the sweep (issue 13, docs/model.md §16): every design is run
at ``uncertainty.samples`` draws of its uncertain catalogue values (:mod:`batsusp.analysis.uncertainty`)
in the same batched kernel as the nominal designs (designs × samples as one list of designs,
so the vibration reuse and the step check apply to the samples as they do to the designs), and
each nominal row gains the robust columns (:data:`ROBUST_COLUMNS`).

The draws of a design are seeded by the config's seed and its *isolator design* (the design
parameters without the stops, :func:`_isolator_key`): the stop variants of one isolator design
see the same draws (common random numbers), so their samples share vibration runs exactly as
the nominal variants do, the cost stays within ``samples`` × the nominal sweep, and the draws
depend on neither the chunk nor the worker.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json

import numpy as np

from ..analysis.uncertainty import MODES, PARAMS, draw_unit, largest, sample_design, tolerances_for
from ..model.design import Design, stiffness_set_for
from ..model.geometry import GROUPS
from ..model.space import design_params
from .rows import evaluate_designs

#: the columns every row gains under ``uncertainty:``
ROBUST_COLUMNS = ("p_feasible", "p_feasible_all_inputs", "feasible_robust", "robust_samples",
                  *(f"worst_iso_{m}_frac" for m in MODES), *(f"worst_clearance_{g}_in" for g in GROUPS),
                  *(f"worst_bump_strain_{g}" for g in GROUPS), "fragile_to", "tolerances")


def _isolator_key(design: Design) -> str:
    """The design's parameters without its stops, hashed: what its draws are seeded by."""
    p = {k: v for k, v in design_params(design).items() if not k.startswith("bump_")}
    return hashlib.sha256(json.dumps(p, sort_keys=True, default=str).encode()).hexdigest()[:16]


def sample_designs(design: Design, unc, stiffness_sets) -> tuple[list, np.ndarray, dict]:
    """The sample designs of one design, their draws (samples, len(PARAMS)) in [−1, 1) and the
    tolerances they were drawn with. Each sample's isolator is named ``<part>~<k>``, so that
    only samples of equal draws can share a vibration run."""
    tol = tolerances_for(design, unc.tolerance, stiffness_sets)
    z = draw_unit(unc.samples, unc.seed, _isolator_key(design))
    out = []
    for k, row in enumerate(z):
        d = sample_design(design, row, tol)
        d.isolator = dataclasses.replace(d.isolator, part=f"{design.isolator.part}~{k}")
        out.append(d)
    return out, z, tol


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


def robust_columns(designs: list[Design], inputs, unc, step_check: bool = True, reuse_vibration: bool = True) -> list[dict]:
    """The robust columns of every design under every input.

    Parameters
    ----------
    designs : list of Design
    inputs : list of TrayInput
    unc : batsusp.model.config.UncertaintyConfig
        Samples, seed, tolerance overrides, p_required.
    step_check, reuse_vibration : bool
        As :func:`batsusp.sweep.evaluate_designs`, which runs the samples.

    Returns
    -------
    list of dict
        One per design × input, in the order of :func:`batsusp.sweep.evaluate_designs`' rows
        (input-major): :data:`ROBUST_COLUMNS`.
    """
    if not designs or not inputs:
        return []
    sets = tuple(sorted({stiffness_set_for(d, inp.kind) for d in designs for inp in inputs}))
    all_samples, info = [], []
    for d in designs:
        samples, scales, tol = sample_designs(d, unc, sets)
        info.append((len(all_samples), scales, tol))
        all_samples += samples
    rows = evaluate_designs(all_samples, inputs, reuse_vibration, step_check=step_check)
    n_all = len(all_samples)
    by_input = [rows[i * n_all:(i + 1) * n_all] for i in range(len(inputs))]
    out = []
    for inp_rows in by_input:
        for start, scales, tol in info:
            sr = inp_rows[start:start + unc.samples]
            out.append((start, sr, scales, tol))
    feasible_all = {}
    for start, _, _, _ in out:
        feasible_all.setdefault(start, np.ones(unc.samples, dtype=bool))
    for start, sr, _, _ in out:
        feasible_all[start] &= np.array([r["feasible"] for r in sr], dtype=bool)
    cols = []
    for start, sr, scales, tol in out:
        ok = np.array([r["feasible"] for r in sr], dtype=bool)
        p = float(ok.mean())
        c = {"p_feasible": p, "p_feasible_all_inputs": float(feasible_all[start].mean()),
             "feasible_robust": bool(p >= unc.p_required), "robust_samples": int(unc.samples)}
        for m in MODES:
            c[f"worst_iso_{m}_frac"] = _worst([r[f"max_iso_{m}_frac"] for r in sr], "max")
        for g in GROUPS:
            c[f"worst_clearance_{g}_in"] = _worst([r[f"min_clearance_{g}_in"] for r in sr], "min")
            c[f"worst_bump_strain_{g}"] = _worst([r[f"max_bump_strain_{g}"] for r in sr], "max")
        c["fragile_to"] = _fragile_to(scales, ~ok, tol)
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
    return {"samples": unc.samples, "seed": unc.seed, "p_required": unc.p_required,
            "inputs": [{"input": r["input"], "feasible": bool(r["feasible"]), **c} for r, c in zip(nominal, cols)]}
