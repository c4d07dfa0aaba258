"""One design under one input: full time histories, the summary, and the Collision report (C.6.1)."""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..core.units import G_M_S2, IN_M, LBF_N
from ..inputs.records import DEFAULT_METHOD, TrayInput
from ..model import geometry, kernel
from ..model.design import ISO_FACES, Design, DesignArrays, compile_design, stiffness_set_for
from ..model.feasibility import verdict, weight_n
from ..model.requirements import Response
from ..model.steps import (
    STEP_CHECK_FACTOR,
    STRETCH_MIN_RECORD_S,
    StepPlan,
    check_stretches,
    fold_extremes,
    plan_steps,
    step_check_reason,
    stretch_check_reason,
)
from .extremes import exposure_of, exposure_verdict, is_unresolved, longer_input, stop_laws, window_maxima, window_samples
from .frequency import input_spectrum, record_statistics, verdicts

#: the cells' resonance (section 1.2): the vibration metric is the isolation there
_ISOLATION_HZ = 35.0
#: the response SRS a requirement's limit is judged on: the sweep's grid (1–200 Hz, 1/12 octave, Q = 10)
_SRS_F_MIN_HZ, _SRS_F_MAX_HZ, _SRS_PER_OCTAVE, _SRS_Q = 1.0, 200.0, 12, 10.0



@dataclass
class SimResult:
    design: Design
    input: TrayInput
    arrays: DesignArrays
    states: np.ndarray  # (n, 12)
    accel_tray_m_s2: np.ndarray  # (n, 3) absolute battery acceleration, tray axes (F/m)
    accel_body_m_s2: np.ndarray  # (n, 3) body axes (Rᵀ·F/m)
    iso_defl_m: np.ndarray  # (n, n_iso, 3): x, y deflection and the isolator's own s (compression > 0)
    corner_defl_m: np.ndarray  # (n, 8, 3)
    bump_pen_m: np.ndarray  # (n, n_bump) penetration past engage, ≥ 0
    elapsed_s: float = 0.0
    step: StepPlan | None = None  # the RK4 substeps it ran with (batsusp.model.steps)
    n_ok: int | None = None  # samples before the state diverged (None: all of them)
    stop_touched: bool = False  # a stop touched at any state RK4 evaluated, between samples too
    full: dict | None = None  # exposure: full: the whole test's maxima, streamed (_stream_whole_test)

    @property
    def t_s(self) -> np.ndarray:
        return self.input.t_s

    def iso_labels(self) -> list[str]:
        faces = ISO_FACES[self.design.assembly]
        if len(faces) == 1:
            return [str(p) for p in self.design.iso_points]
        return [f"{f}_{p}" for f in faces for p in self.design.iso_points]


def simulate(design: Design, inp: TrayInput, x0=None, progress=None, block_samples: int | None = None,
             history_path: Path | None = None, decimate: int = 1) -> SimResult:
    """Integrate ``design`` under ``inp`` with the RK4 kernel and derive every output history.

    ``progress(done, total)`` is called after each block of samples (for a progress bar).
    The substeps per sample come from :func:`batsusp.model.steps.plan_steps`. A state that diverges
    ends the integration (``n_ok``); the histories from there on are NaN. ``elapsed_s`` times
    the integration alone: the kernel is compiled (or loaded from the cache) before the clock.

    Parameters
    ----------
    design : batsusp.model.design.Design
    inp : TrayInput
        The tray input; its ``kind`` picks the isolators' stiffness set (docs/model.md §3).
    x0 : (12,) array, optional
        Initial state [D (m), angles (rad), Ḋ (m/s), body rates (rad/s)] (default: the
        design's ``initial_state``, else rest at static equilibrium).
    progress : callable, optional
        ``progress(samples_done, samples_total)``.
    block_samples : int, optional
        Samples per kernel call between progress calls (default n/50).
    history_path : path, optional
        With ``exposure: full`` (:func:`batsusp.analysis.extremes.exposure_of`), the whole test
        runs too, streamed block by block after the record, and its histories go to this
        Parquet file as one row group per block (every ``decimate``-th sample), never all in
        memory; ``full`` then holds its maxima, which the summary judges.

    Returns
    -------
    SimResult
        ``states`` (n, 12), ``accel_body_m_s2`` (n, 3), isolator deflections ``iso_defl_m``,
        corner deflections ``corner_defl_m``, stop penetrations ``bump_pen_m``, ``t_s``, the
        step plan and ``n_ok``; :func:`summarize` turns it into metrics and the verdict.

    References
    ----------
    The equations of motion: docs/model.md §1–§7; the integrator: §6 and §13.

    Examples
    --------
    >>> from batsusp import design_from_config, load_config, load_input, simulate, summarize
    >>> design = design_from_config(load_config("stacked"))
    >>> res = simulate(design, load_input({"type": "half_sine", "axis": "z", "peak_g": 10, "duration_ms": 11, "length_s": 0.3}))
    >>> res.states.shape
    (600, 12)
    >>> s = summarize(res)
    >>> s["feasible"], round(s["peak_accel_g"]["z"], 2), round(s["max_iso_frac"]["comp"], 3)
    (True, 6.92, 0.686)
    """
    arrays = compile_design(design, stiffness_set_for(design, inp.kind))
    step = plan_steps(design, arrays, inp.dt_s)
    n = inp.n
    u = inp.accel_m_s2
    x = np.zeros(12) if x0 is None else np.asarray(x0, dtype=float).copy()
    if x0 is None and design.initial_state is not None:
        x = design.initial_state.copy()
    states = np.full((n, 12), np.nan)
    forces = np.full((n, 3), np.nan)
    block = block_samples or max(2, n // 50)
    warm_up()
    t0 = time.perf_counter()
    start = 0
    n_ok = None
    touched = False
    while start < n - 1:
        stop = min(n, start + block + 1)
        x, filled, touched_here = kernel.integrate(x, u[start:stop], inp.dt_s, step.substeps, *arrays.kernel_args(),
                                                   states[start:stop], forces[start:stop])
        touched |= touched_here
        if filled < stop - start:
            n_ok = start + filled
            break
        start = stop - 1
        if progress is not None:
            progress(start + 1, n)
    elapsed = time.perf_counter() - t0
    res = _result(design, inp, arrays, states, forces, elapsed, step, n_ok, touched)
    if exposure_of(inp).streamed:
        res.full = _stream_whole_test(res, history_path, decimate, progress)
    return res


def simulate_judged(design: Design, inp: TrayInput, step_check: bool = True, **kwargs) -> tuple[SimResult, dict]:
    """Simulate ``design`` under ``inp`` and judge it, on a longer record where the sweep would.

    A run whose record leaves it unresolved over the full test
    (:func:`batsusp.analysis.extremes.is_unresolved`) is run again on the next longer record
    (:func:`batsusp.analysis.extremes.longer_input`: 60 → 240 → 960 s of the same standard and
    seed), as the sweep reruns its rows (docs/long_tests.md, "The record grows where the verdict
    needs it"), so that ``simulate`` and ``sweep`` give one design the same verdict.

    Parameters
    ----------
    design : batsusp.model.design.Design
    inp : TrayInput
    step_check : bool
        As :func:`summarize`'s.
    **kwargs
        :func:`simulate`'s (``progress``, ``history_path``, ``decimate``, ...).

    Returns
    -------
    (SimResult, dict)
        The run the verdict rests on (its ``input`` the record used) and its :func:`summarize`
        summary, whose ``record_s`` says the record's length.
    """
    while True:
        res = simulate(design, inp, **kwargs)
        summary = summarize(res, step_check)
        longer = longer_input(inp) if is_unresolved(summary["duration_basis"], summary["reasons"]) else None
        if longer is None:
            return res, summary
        inp = longer


def _result(design, inp, arrays, states, forces, elapsed, step, n_ok, touched) -> SimResult:
    """Every output history of an integration (states and suspension forces per sample)."""
    n = states.shape[0]
    accel = forces / design.mass_kg
    body = np.empty_like(accel)
    kernel.body_accel(states, accel, body)
    iso = np.empty((n, arrays.iso_pos_m.shape[0], 3))
    kernel.point_deflections(states, arrays.iso_pos_m, iso)
    iso[:, :, 2] += design.d_static_m  # the isolator's own deflection s (D.2 Step 7)
    corners = np.empty((n, 8, 3))
    kernel.point_deflections(states, geometry.corners(design.size_m), corners)
    bumps = arrays.bumps
    pen = np.zeros((n, bumps.shape[0]))
    if bumps.shape[0]:
        d = np.empty((n, bumps.shape[0], 3))
        kernel.point_deflections(states, arrays.bump_pos_m, d)
        along = np.take_along_axis(d, bumps["axis"][None, :, None], axis=2)[:, :, 0]
        pen = np.maximum(bumps["sigma"] * along - bumps["engage_m"], 0.0)  # docs/model.md §4
    return SimResult(design, inp, arrays, states, accel, body, iso, corners, pen, elapsed, step, n_ok, touched)


_WARM = False


def warm_up(echo=None) -> None:
    """Compile (or load from numba's cache) the simulate kernels once per process, so that no
    timing includes it. ``echo(text)`` is told when a cold cache makes that take a while."""
    global _WARM
    if _WARM:
        return
    if echo is not None and not kernel.cache_is_warm(kernel.integrate):
        echo("compiling the kernels (first run only, ~30 s)…")
    u = np.zeros((2, 3))
    body = np.ones(1, kernel.BODY)[0]  # a unit battery: only the types matter here
    iso = np.ones(1, kernel.ISOLATOR)[0]
    kernel.integrate(np.zeros(12), u, 1e-3, 1, body, iso, np.zeros((1, 3)), np.zeros(0, kernel.BUMP),
                     np.empty((2, 12)), np.empty((2, 3)))
    kernel.point_deflections(np.zeros((1, 12)), np.zeros((1, 3)), np.empty((1, 1, 3)))
    kernel.body_accel(np.zeros((1, 12)), np.zeros((1, 3)), np.empty((1, 3)))
    _WARM = True


def _bump_strain(res: SimResult) -> np.ndarray:
    """Silicone strain (fraction) per element; NaN for linear stops, which have no thickness."""
    thick = res.arrays.bumps["thickness_m"]
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(thick > 0, res.bump_pen_m / np.where(thick > 0, thick, 1.0), np.nan)


def timeseries_frame(res: SimResult, decimate: int = 1):
    """Every history as one pandas DataFrame with units in the column names.

    ``decimate``: keep every Nth sample (rows 0, N, 2N, …; ``t_s`` says when each was taken);
    only the stored histories thin out, the run and its summary stay at the full rate."""

    if int(decimate) < 1:
        from ..core.errors import BatsuspError

        raise BatsuspError(f"--decimate: {decimate}; allowed: an integer ≥ 1")
    frame = _timeseries_frame(res)
    return frame if int(decimate) == 1 else frame.iloc[:: int(decimate)].reset_index(drop=True)


def _timeseries_frame(res: SimResult):
    import pandas as pd

    cols = {"t_s": res.t_s}
    g_in = res.input.accel_g
    g_out = res.accel_body_m_s2 / G_M_S2
    for i, ax in enumerate("xyz"):
        cols[f"input_{ax}_g"] = g_in[:, i]
    for i, ax in enumerate("xyz"):
        cols[f"accel_{ax}_g"] = g_out[:, i]
    names = ["dx_m", "dy_m", "dz_m", "phi_rad", "theta_rad", "psi_rad",
             "vx_m_s", "vy_m_s", "vz_m_s", "p_rad_s", "q_rad_s", "r_rad_s"]
    for i, name in enumerate(names):
        cols[name] = res.states[:, i]
    for j, label in enumerate(res.iso_labels()):
        for i, ax in enumerate("xyz"):
            cols[f"iso_{label}_{ax}_m"] = res.iso_defl_m[:, j, i]
    for c in range(8):
        for i, ax in enumerate("xyz"):
            cols[f"corner_{c + 1}_{ax}_m"] = res.corner_defl_m[:, c, i]
    strain = _bump_strain(res)
    for j, (face, point) in enumerate(res.arrays.bump_labels):
        if res.arrays.bumps[j]["thickness_m"] > 0:
            cols[f"bump_{face}_{point}_strain"] = strain[:, j]
        else:
            cols[f"bump_{face}_{point}_pen_m"] = res.bump_pen_m[:, j]
    return pd.DataFrame(cols)


#: samples per block of a streamed whole test (exposure: full)
_STREAM_BLOCK = 2**17


def _stream_whole_test(res: SimResult, history_path, decimate: int, progress) -> dict:
    """Run ``res``'s design over the whole test of its input, streamed
    (:func:`batsusp.inputs.standards.exposure_blocks`), and fold the per-sample maxima the
    verdict reads (:func:`_per_sample`): memory is that of one block. Each block continues from
    the state the one before ended in (:func:`batsusp.model.kernel.integrate`); with
    ``history_path`` its histories are written as a Parquet row group (every ``decimate``-th
    sample of the whole test). Returns the folded ``iso`` (4,), ``corner`` (6,), ``peak`` (3,),
    ``strain`` {group: max or None}, ``contact`` samples, ``n`` samples, ``stop_touched`` and
    ``diverged_at_s`` (None: it did not)."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    from ..inputs.standards import exposure_blocks

    inp, design, arrays, step = res.input, res.design, res.arrays, res.step
    x = res.states[0].copy()
    fold, writer, prev, done, touched, diverged, contact = None, None, None, 0, False, None, 0
    total = int(round(float(inp.meta["full_duration_per_axis_s"]) * inp.sample_rate_hz))
    try:
        for blk in exposure_blocks(inp, _STREAM_BLOCK):
            u = blk if prev is None else np.vstack([prev, blk])
            skip = 0 if prev is None else 1  # row 0 repeats the sample the block before ended on
            states, forces = np.full((u.shape[0], 12), np.nan), np.full((u.shape[0], 3), np.nan)
            x, filled, hit = kernel.integrate(x, u, inp.dt_s, step.substeps, *arrays.kernel_args(), states, forces)
            touched |= hit
            stop = filled if filled < u.shape[0] else u.shape[0]
            part = _result(design, TrayInput(inp.name, u[skip:stop] if stop > skip else u[skip:skip + 1],
                                             inp.sample_rate_hz, inp.kind, meta=inp.meta),
                           arrays, states[skip:max(stop, skip + 1)], forces[skip:max(stop, skip + 1)], 0.0, step, None,
                           hit)
            per = _per_sample(part)
            here = _extremes_of(per, False)
            fold = here if fold is None else fold_extremes(fold, here)
            contact += int(per["contact"].sum())
            if history_path is not None:
                frame = _timeseries_frame(part)
                frame["t_s"] += done * inp.dt_s
                keep = (np.arange(done, done + len(frame)) % int(decimate)) == 0
                table = pa.Table.from_pandas(frame[keep], preserve_index=False)
                if writer is None:
                    writer = pq.ParquetWriter(str(history_path), table.schema)
                writer.write_table(table)
            done += stop - skip
            if filled < u.shape[0]:
                diverged = done * inp.dt_s
                break
            prev = blk[-1:]
            if progress is not None:
                progress(done, total)
    finally:
        if writer is not None:
            writer.close()
    iso, corner, strain, peak, _ = fold
    return {"iso": iso, "corner": corner, "strain": strain, "peak": peak, "contact": contact, "n": done,
            "stop_touched": touched, "diverged_at_s": diverged, "history": None if history_path is None else str(history_path)}


def _per_sample(res: SimResult) -> dict:
    """What the verdict reads of a run, per sample before any divergence: ``iso`` (n, 4) max
    |δx|, |δy|, s, −s over the isolators; ``corner`` (n, 6) max δx, min δx, … over the
    corners; ``peak`` (n, 3) |body acceleration| (g); ``strain`` {group: (n,) max strain, None
    for a linear stop}; ``contact`` (n,) whether any stop is in contact."""
    ok = slice(0, res.input.n if res.n_ok is None else max(res.n_ok, 1))
    iso, c, strain = res.iso_defl_m[ok], res.corner_defl_m[ok], _bump_strain(res)[ok]
    contact = np.zeros(iso.shape[0], dtype=bool)
    by_group = {}
    for g, b in res.design.bumps.items():
        idx = _group_elements(res, g)
        by_group[g] = None if b.is_linear else strain[:, idx].max(axis=1, initial=0.0)
        contact |= (res.bump_pen_m[ok][:, idx] > 0).any(axis=1)
    return {"iso": np.column_stack([np.abs(iso[:, :, 0]).max(axis=1), np.abs(iso[:, :, 1]).max(axis=1),
                                    iso[:, :, 2].max(axis=1), (-iso[:, :, 2]).max(axis=1)]),
            "corner": np.column_stack([f(c[:, :, a], axis=1) for a in range(3) for f in (np.max, np.min)]),
            "peak": np.abs(res.accel_body_m_s2[ok]) / G_M_S2, "strain": by_group, "contact": contact}


def summarize(res: SimResult, step_check: bool = True) -> dict:
    """Peaks, travel fractions, clearance margins, bump strains and the feasibility verdict.

    Parameters
    ----------
    res : SimResult
        A :func:`simulate` result.
    step_check : bool
        Apply the sweep's step check (:func:`_check_step`): a feasible time-domain run of a
        design with stops is run again at ``STEP_CHECK_FACTOR`` × its substeps, and stays
        feasible only if that run is feasible too and no metric moved by more than
        ``STEP_CHECK_TOL`` of its limit's scale (config key ``step_check``).

    Returns
    -------
    dict
        What ``summary.json`` holds: ``peak_accel_g`` and ``peak_input_g`` per axis,
        ``max_iso_frac`` per mode (of rated travel), ``min_clearance_in`` per wall,
        ``max_bump_strain`` per stop group, ``isolation_35hz_db`` (vibration inputs),
        ``feasible`` and its ``reasons`` (:func:`batsusp.model.feasibility.verdict`, the same rules as
        a sweep row), ``substeps`` and ``omega_h``, and ``step_check_diff`` (the step check's
        largest change, None when it did not run).

    Examples
    --------
    See :func:`simulate`.
    """
    d = res.design
    ok = slice(0, res.input.n if res.n_ok is None else max(res.n_ok, 1))  # the samples before any divergence
    per_sample = _per_sample(res)
    max_strain = {g: None if v is None else float(v.max(initial=0.0)) for g, v in per_sample["strain"].items()}
    contact = per_sample["contact"]
    diverged_at = None if res.n_ok is None else res.n_ok * res.input.dt_s
    g_in = res.input.accel_g
    g_out = res.accel_body_m_s2[ok] / G_M_S2
    spectrum = input_spectrum(res.input)
    stats = None
    if res.input.kind == "vibration" and res.n_ok is None and getattr(spectrum, "kind", "random") == "random":
        stats = record_statistics(g_out, res.input.sample_rate_hz,
                                  res.input.duration_s if spectrum is None else spectrum.duration_s)
    response = _time_response(res, g_in, g_out, spectrum, stats)

    def judge(iso_extremes, corner_extremes, strain_by_group, peaks):
        response.peak_accel_g = np.asarray(peaks, dtype=float)
        return verdict(d, iso_extremes, corner_extremes, strain_by_group, diverged_at_s=diverged_at, step=res.step,
                       response=response)

    peaks = np.abs(g_out).max(axis=0)
    v = v_record = v_upper = judge(per_sample["iso"].max(axis=0), _extremes(per_sample["corner"]), max_strain, peaks)
    peaks_record = peaks_upper = peaks
    strain_record = strain_upper = max_strain
    exposure = exposure_of(res.input)
    basis = exposure.basis if diverged_at is None else "record"
    method, fv = _method_verdict(res, spectrum)
    full = res.full
    if full is not None:  # exposure: full: the whole test's maxima, streamed
        if full["diverged_at_s"] is not None:
            diverged_at = full["diverged_at_s"]
        peaks, max_strain = full["peak"], full["strain"]
        v = v_record = v_upper = judge(full["iso"], full["corner"], max_strain, peaks)
        peaks_record = peaks_upper = peaks
        strain_record = strain_upper = max_strain
        basis = "full"
    elif method == "frequency":
        v, basis = fv["verdict"], "frequency"  # the record's own maxima stay in the _record keys
        v_upper = peaks_upper = strain_upper = None
        peaks = np.asarray(fv["peak_accel_g"], dtype=float)
    elif basis == "extrapolated":
        w = exposure.window
        windows = {"iso": window_maxima(per_sample["iso"], w), "peak": window_maxima(per_sample["peak"], w),
                   "corner": _window_extremes(per_sample["corner"], w),
                   "strain": {g: None if x is None else window_maxima(x[:, None], w)[:, 0]
                              for g, x in per_sample["strain"].items()}}
        ext = exposure_verdict(judge, windows, exposure.exposure_s, exposure.window_s, exposure.periodic,
                               stop_laws(d, res.arrays))
        v, v_record, v_upper = ext["verdict"], ext["record"], ext["upper95"]
        peaks, peaks_record, peaks_upper = ext["peaks"]["expected"], ext["peaks"]["record"], ext["peaks"]["upper95"]
        strain_record, strain_upper = ext["strain"]["record"], ext["strain"]["upper95"]
    isolation = None
    if res.input.kind == "vibration" and res.n_ok is None:
        from .signals import isolation_at

        with np.errstate(divide="ignore", invalid="ignore"):  # an axis the input leaves still: NaN
            iso35 = isolation_at(_ISOLATION_HZ, g_in, g_out, res.input.sample_rate_hz)
        excited = np.abs(g_in).max(axis=0) > 0
        isolation = {ax: float(iso35.db[i]) if excited[i] else float("nan") for i, ax in enumerate("xyz")}
    summary = {
        "design": d.name, "input": res.input.name, "input_kind": res.input.kind,
        "stiffness_set": res.arrays.stiffness_set, "duration_s": res.input.duration_s,
        "isolator_part": d.isolator.part, "isolator_count": d.n_iso, "isolator_points": list(d.iso_points),
        "d_static_in": d.d_static_m / IN_M,
        "peak_input_g": {ax: float(np.abs(g_in[:, i]).max()) for i, ax in enumerate("xyz")},
        "peak_accel_g": _axes(peaks),
        "isolation_35hz_db": isolation,
        "method": method,
        "linear_valid": None if fv is None else fv["linear_valid"],
        "response_grms": _axes(fv["response_grms_g"] if method == "frequency" and spectrum.kind == "random"
                                 else None if stats is None or method == "frequency" else stats["response_grms_g"]),
        "expected_peak_accel_g": _axes(fv["expected_peak_accel_g"] if method == "frequency"
                                       else None if stats is None else stats["expected_peak_accel_g"]),
        **v,
        "bump_contact_frac": (float(contact.mean()) if full is None else full["contact"] / max(full["n"], 1))
        if d.bumps else 0.0,
        "static_load_per_isolator_lbf": weight_n(d.mass_kg) / d.n_iso / LBF_N,
        "uses_estimates": d.uses_estimates(res.arrays.stiffness_set),
        "elapsed_s": res.elapsed_s,
        "step_check_diff": None,
        "stop_touched": bool(res.stop_touched if full is None else full["stop_touched"]),
        "exposure_s": exposure.exposure_s if method == "time" else spectrum.duration_s,
        "record_s": exposure.record_s if method == "time" else None,
        "duration_basis": basis,
    }
    for suffix, vv, pk, st in (("record", v_record, peaks_record, strain_record),
                               ("upper95", v_upper, peaks_upper, strain_upper)):
        summary[f"max_iso_frac_{suffix}"] = None if vv is None else vv["max_iso_frac"]
        summary[f"min_clearance_in_{suffix}"] = None if vv is None else vv["min_clearance_in"]
        summary[f"max_bump_strain_{suffix}"] = None if st is None else dict(st)
        summary[f"peak_accel_g_{suffix}"] = _axes(pk)
    if step_check and method == "time" and summary["feasible"] and res.stop_touched:
        _check_step(res, summary)
    return summary


def _group_elements(res: SimResult, group: str) -> list[int]:
    """The bump elements (columns of ``res.bump_pen_m``) of stop group ``group``."""
    return [i for i, (f, _) in enumerate(res.arrays.bump_labels) if f in geometry.GROUP_FACES[group]]


def _extremes(corner_per_sample) -> np.ndarray:
    """(max, min) per axis of the per-sample corner extremes (n, 6) (max δx, min δx, …)."""
    return np.where(np.arange(6) % 2 == 0, corner_per_sample.max(axis=0), corner_per_sample.min(axis=0))


def _window_extremes(corner_per_sample, window: int) -> np.ndarray:
    """:func:`_extremes` per window of ``window`` samples (the kernel's per-window corners)."""
    sign = np.where(np.arange(6) % 2 == 0, 1.0, -1.0)
    return window_maxima(corner_per_sample * sign, window) * sign


def _check_step(res: SimResult, summary: dict) -> None:
    """The sweep's step check (:func:`batsusp.sweep.check_steps`) for one feasible run, in place.

    ``res`` is run again at ``STEP_CHECK_FACTOR`` × its substeps; ``summary["step_check_diff"]``
    gets the largest change of a metric on its limit's scale
    (:func:`batsusp.model.steps.step_difference`, the sweep's measure). The run stays feasible only if
    the finer run is feasible too and that change is at most ``STEP_CHECK_TOL``: contacts make
    RK4 first order and a battery rattling between stiff stops is sensitive to every step
    (benchmarks/README.md, "Step control"). As in the sweep, only a run that touched a stop
    at some state RK4 evaluated (``res.stop_touched``) is checked: one that touches none
    converges like a smooth run.
    """
    import dataclasses

    n = STEP_CHECK_FACTOR * res.step.substeps
    if res.input.duration_s >= STRETCH_MIN_RECORD_S and res.n_ok is None:
        diff, why = _check_stretches(res, n)
        summary["step_check_diff"] = diff
        if why is not None:
            summary["reasons"] = [*summary["reasons"], why]
            summary["feasible"] = False
        return
    coarse_res, coarse, fine_ok = res, summary, None
    if res.full is not None:  # exposure: full: the check runs on the record (docs/long_tests.md)
        rec = dataclasses.replace(res.input, meta={**res.input.meta, "exposure": "extrapolate"})
        coarse_res = dataclasses.replace(res, input=rec, full=None)
        coarse = summarize(coarse_res, step_check=False)
    fine_res = simulate(dataclasses.replace(res.design, substeps=n), coarse_res.input, x0=res.states[0])
    fine = summarize(fine_res, step_check=False)
    fine_ok = fine["feasible"] or (res.full is not None and not coarse["feasible"])
    diff, why = step_check_reason(res.design, _step_row(coarse_res, coarse), _step_row(fine_res, fine), res.step.substeps,
                                  fine_ok, "; ".join(fine["reasons"]))
    summary["step_check_diff"] = diff
    if why is not None:
        summary["reasons"] = [*summary["reasons"], why]
        summary["feasible"] = False


def _check_stretches(res: SimResult, substeps: int) -> tuple[float, str | None]:
    """The sweep's step check of a long record (:func:`batsusp.sweep.rows._check_stretches`):
    the stretches around each metric's largest value (:func:`batsusp.model.steps.check_stretches`
    of the per-window maxima of the histories) rerun at ``substeps``, each from the run's own
    state at its start; ``(diff, reason)`` of :func:`batsusp.model.steps.stretch_check_reason`."""
    import dataclasses

    window = window_samples(res.input.sample_rate_hz)
    per = _per_sample(res)
    sign = np.array([1, -1, 1, -1, 1, -1])
    matrix = np.hstack([per["iso"], per["corner"] * sign, per["peak"]]
                       + [v[:, None] for v in per["strain"].values() if v is not None])
    mask = np.zeros(res.input.n, dtype=bool)
    fine = None
    for a, b in check_stretches(window_maxima(matrix, window), window / res.input.sample_rate_hz):
        start, stop = a * window, min(res.input.n, b * window)
        mask[start:stop] = True
        seg = TrayInput(res.input.name, res.input.accel_m_s2[start:stop], res.input.sample_rate_hz, res.input.kind)
        part = simulate(dataclasses.replace(res.design, substeps=substeps), seg, x0=res.states[start])
        here = _extremes_of(_per_sample(part), part.n_ok is not None)
        fine = here if fine is None else fold_extremes(fine, here)
    coarse = _extremes_of({k: v[mask] if k != "strain" else {g: None if x is None else x[mask] for g, x in v.items()}
                           for k, v in per.items()}, False)
    return stretch_check_reason(res.design, coarse, fine, res.step.substeps)


def _extremes_of(per: dict, diverged: bool) -> tuple:
    """(iso, corner, strain by group, peaks, diverged) of per-sample arrays (:func:`_per_sample`)."""
    return (per["iso"].max(axis=0), _extremes(per["corner"]),
            {g: None if v is None else float(v.max(initial=0.0)) for g, v in per["strain"].items()},
            per["peak"].max(axis=0), diverged)


def _step_row(res: SimResult, summary: dict) -> dict:
    """A run's metrics under the sweep row names :func:`batsusp.model.steps.step_difference` reads."""
    from .signals import srs, srs_freqs

    d = res.design
    summary = {**summary, **{k: summary[f"{k}_record"] for k in ("max_iso_frac", "min_clearance_in", "max_bump_strain",
                                                                  "peak_accel_g") if summary.get(f"{k}_record")}}
    row = {"diverged": summary["diverged"]}
    if res.n_ok is None:
        spectrum = srs(res.accel_body_m_s2 / G_M_S2, res.input.sample_rate_hz,
                       srs_freqs(_SRS_F_MIN_HZ, _SRS_F_MAX_HZ, _SRS_PER_OCTAVE), q=_SRS_Q)
        for i, x in enumerate("xyz"):
            row[f"peak_accel_{x}_g"] = summary["peak_accel_g"][x]
            row[f"srs_{x}_g"] = spectrum[:, i]
    for m in ("shear", "roll", "comp", "tension"):
        row[f"max_iso_{m}_frac"] = summary["max_iso_frac"][m]
    for g in geometry.GROUPS:
        row[f"min_clearance_{g}_in"] = summary["min_clearance_in"][g]
        row[f"clearance_{g}_in"] = d.clearance_m[g] / IN_M
        strain = summary["max_bump_strain"].get(g)
        row[f"max_bump_strain_{g}"] = float("nan") if strain is None else strain
    return row


def _axes(values):
    return None if values is None else {ax: float(values[i]) for i, ax in enumerate("xyz")}


def _time_response(res: SimResult, g_in, g_out, spectrum, stats) -> Response:
    """What the requirements judge of a time-domain run (:class:`batsusp.model.requirements.Response`):
    peaks, the response's SRS (shock, only when a limit asks for it), isolation at the
    requirement's frequency on the excited axes (vibration) and the RMS (random vibration)."""
    req = res.design.requirements
    kind = res.input.kind
    out = Response(kind, random=kind == "vibration" and (spectrum is None or spectrum.kind == "random"),
                   peak_accel_g=np.abs(g_out).max(axis=0))
    if req is None or res.n_ok is not None:
        return out
    fs = res.input.sample_rate_hz
    if kind == "shock" and req.needs_srs:
        from .signals import srs, srs_freqs

        out.srs_freqs_hz = srs_freqs(_SRS_F_MIN_HZ, _SRS_F_MAX_HZ, _SRS_PER_OCTAVE)
        out.srs_g = srs(g_out, fs, out.srs_freqs_hz, q=_SRS_Q).T
    if kind == "vibration" and req.needs_isolation:
        from .signals import isolation_at

        with np.errstate(divide="ignore", invalid="ignore"):  # unexcited axes: NaN below
            db = isolation_at(req.isolation_hz, g_in, g_out, fs).db
        out.isolation_db = np.where(np.abs(g_in).max(axis=0) > 0, db, np.nan)
    if stats is not None:
        out.response_grms_g = stats["response_grms_g"]
    return out


def _method_verdict(res: SimResult, spectrum):
    """(method that gives the verdict, the frequency method's result or None).

    ``time`` for shocks, records without a spectrum and ``method: time``; ``frequency`` for
    ``method: frequency``, and for ``auto`` where the design's linear answer holds."""
    asked = res.input.meta.get("method", DEFAULT_METHOD)
    if spectrum is None or asked == "time":
        return "time", None
    fv = verdicts([res.design], res.input, spectrum, isolation_hz=_ISOLATION_HZ)[0]
    if asked == "frequency" or fv["linear_valid"]:
        return "frequency", fv
    return "time", fv


_MODE_AXIS = {"shear": None, "roll": None, "comp": "Z Direction (Compression)", "tension": "Z Direction (Tension)"}


def collision_report(summary: dict, assembly: str) -> str:
    """The text of the thesis' Collision tool (C.6.1), with the numbers behind each verdict."""
    axis_of = {"stacked": {"shear": "X", "roll": "Y"}, "single": {"roll": "X", "shear": "Y"}}[assembly]
    how = ("the frequency method over the full test, no time step" if summary["substeps"] is None else
           f"{summary['substeps']} RK4 substeps per sample, ω·h = {summary['omega_h']:.2g}")
    lines = [f"Design {summary['design']} under {summary['input']} ({summary['stiffness_set']} stiffness, {how})"]
    if summary.get("duration_basis") == "full" and summary["record_s"] > summary["duration_s"]:
        lines.append(f"Judged over the whole test ({summary['exposure_s'] / 60:g} min), run streamed block by block")
    if summary.get("duration_basis") == "extrapolated":
        lines.append(f"Judged over the full test ({summary['exposure_s'] / 60:g} min): each maximum extrapolated "
                     f"from the {summary['record_s']:g}-s record (ACER), the verdict on its 95 % bound")
    if summary["static_reasons"]:
        lines.append("Statically infeasible (simulated anyway): " + "; ".join(summary["static_reasons"]))
    if summary["diverged"]:
        lines.append("The integration diverged: the numbers below cover the run before it.")
    lines.append("Isolator Deflection Analysis...")
    bottomed = False
    for mode, frac in summary["max_iso_frac"].items():
        where = _MODE_AXIS[mode] or f"{axis_of[mode]} Direction ({mode.capitalize()})"
        if frac >= 1.0:
            bottomed = True
            lines.append(f"  Isolator Bottom Out in {where}: {100 * frac:.0f} % of rated travel")
        else:
            lines.append(f"  {where}: {100 * frac:.0f} % of rated travel")
    if not bottomed:
        lines.append("  No isolator bottoms out")
    lines.append("Tray-Collision Analysis...")
    hit = False
    for wall, margin in summary["min_clearance_in_by_wall"].items():
        if margin <= 0:
            hit = True
            lines.append(f"  Collision Detected with {wall.capitalize()} of Tray ({-margin:.3f} in past the clearance)")
    if not hit:
        worst = min(summary["min_clearance_in_by_wall"].items(), key=lambda kv: kv[1])
        lines.append(f"  No collision (closest: {worst[0]} wall, {worst[1]:.3f} in to spare)")
    if summary["max_bump_strain"]:
        lines.append("Bump Stop Compression Analysis...")
        for g, s in summary["max_bump_strain"].items():
            limit = summary["bump_strain_limit"].get(g)
            if limit is None:
                lines.append(f"  {g}: linear stop (no rated compression)")
            else:
                verdict = "exceeds" if s > limit else "within"
                lines.append(f"  {g}: {100 * s:.0f} % strain, {verdict} the rated {100 * limit:.0f} %")
    if summary.get("isolation_35hz_db"):
        db = summary["isolation_35hz_db"]
        lines.append("Vibration Isolation at 35 Hz (response / input PSD, 1/3-octave band)...")
        lines.append("  " + ", ".join(f"{ax.upper()} {v:+.1f} dB" if v == v else f"{ax.upper()} — (not driven)"
                                      for ax, v in db.items())
                     + "  (negative: attenuated)")
    if summary.get("expected_peak_accel_g"):
        how = {"frequency": "frequency method, expected peak over the full test",
               "time": "time method (the record), expected peak extrapolated to the full test"}[summary["method"]]
        grms = summary.get("response_grms") or {}
        lines.append(f"Vibration Response ({how})...")
        lines.append("  " + ", ".join(f"{ax.upper()} " + (f"{grms[ax]:.3g} grms, " if ax in grms else "")
                                      + f"peak {v:.3g} g" for ax, v in summary["expected_peak_accel_g"].items()
                                      if v > 1e-6)  # the axes the input moves
                     + ("" if summary["linear_valid"] is None else
                        f"  (linear model {'holds' if summary['linear_valid'] else 'does not hold'})"))
    if summary.get("requirement_margins"):
        judged = {k: v for k, v in summary["requirement_margins"].items() if v == v}
        lines.append("Requirements..." + ("" if judged else " none applies to this input"))
        for k, v in judged.items():
            lines.append(f"  {k}: {v:+.3g} ({'holds' if v >= 0 else 'FAILS'})")
    lines.append("Isolator Static Load Analysis...")
    per = summary["static_load_per_isolator_lbf"]
    if summary["static_load_ok"]:
        lines.append(f"  Rated static load of isolators is not exceeded ({per:.1f} lbf per isolator)")
    else:
        lines.append(f"  Static load {per:.1f} lbf per isolator is outside the rated range")
    lines.append("Feasible" if summary["feasible"] else "NOT feasible: " + "; ".join(summary["reasons"]))
    if summary["uses_estimates"]:
        lines.append("Note: this design leans on estimated catalogue values (see `batsusp catalog show`).")
    return "\n".join(lines)


def write_outputs(res: SimResult, out_dir: Path, suffix: str = "", decimate: int = 1, step_check: bool = True,
                  summary: dict | None = None) -> dict:
    """Write ``timeseries{suffix}.parquet`` and ``summary{suffix}.json``; return the summary.

    ``decimate``: store every Nth sample of the histories (:func:`timeseries_frame`); the
    summary is always that of the full-rate run (``summary["stored_every"]`` records N).
    ``step_check``: see :func:`summarize`. ``summary``: ``res``'s, when already made
    (:func:`simulate_judged`), else it is made here."""
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    if res.full is None or res.full["history"] is None:  # a streamed whole test wrote its own, block by block
        df = timeseries_frame(res, decimate)
        tmp = out_dir / f".timeseries{suffix}.parquet.tmp"
        df.to_parquet(tmp, index=False)
        tmp.replace(out_dir / f"timeseries{suffix}.parquet")
    summary = {**(summarize(res, step_check) if summary is None else summary), "stored_every": int(decimate)}
    write_summary(summary, out_dir / f"summary{suffix}.json")
    return summary


def write_summary(summary: dict, path) -> Path:
    """``summary`` as JSON at ``path`` (NaN as null, numpy scalars as numbers)."""
    path = Path(path)
    path.write_text(json.dumps(_nan_to_null(summary), indent=2, default=_json_default))
    return path


def _nan_to_null(x):
    """NaN (a quantity not defined for this input: an axis it leaves still, a requirement that does
    not apply) as JSON null, which every reader takes, instead of the non-standard ``NaN``."""
    if isinstance(x, dict):
        return {k: _nan_to_null(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [_nan_to_null(v) for v in x]
    if isinstance(x, (float, np.floating)) and np.isnan(x):
        return None
    return x


def _json_default(o):
    if isinstance(o, (np.floating, np.integer)):
        return o.item()
    if isinstance(o, np.bool_):
        return bool(o)
    raise TypeError(type(o))


def robustness_report(robust: dict) -> str:
    """The lines ``simulate`` prints under ``uncertainty:`` (from :func:`batsusp.sweep.robust.robust_summary`)."""
    lines = [f"Feasibility under tolerances ({robust['samples']} Latin hypercube samples, seed {robust['seed']}, "
             f"p_required {robust['p_required']:g})"]
    for r in robust["inputs"]:
        verdict = "robust" if r["feasible_robust"] else "NOT robust"
        lines.append(f"  {r['input']}: nominal {'feasible' if r['feasible'] else 'infeasible'}, "
                     f"p_feasible {r['p_feasible']:.2f} ({verdict}; {r['samples_used']} samples, "
                     f"{100 * robust['confidence']:g} % interval {r['p_feasible_lo']:.2f}–{r['p_feasible_hi']:.2f})"
                     + (f", fragile to {r['fragile_to']}" if r["fragile_to"] else ""))
        worst = ", ".join(f"{m} {100 * r[f'worst_iso_{m}_frac']:.0f} %" for m in ("shear", "roll", "comp", "tension"))
        lines.append(f"    worst isolator travel: {worst}")
        walls = ", ".join(f"{g} {r[f'worst_clearance_{g}_in']:.3f} in" for g in ("x", "y", "top", "bottom"))
        lines.append(f"    worst clearance: {walls}")
        strains = [f"{g} {100 * r[f'worst_bump_strain_{g}']:.0f} %" for g in ("x", "y", "top", "bottom")
                   if np.isfinite(r[f"worst_bump_strain_{g}"])]
        if strains:
            lines.append(f"    worst silicone strain: {', '.join(strains)}")
    lines.append(f"  tolerances (± fraction): {robust['inputs'][0]['tolerances']}" if robust["inputs"] else "")
    return "\n".join(lines)
