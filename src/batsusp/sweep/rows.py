"""Metric rows: one dict per design × input, the columns of the sweep's dataset.

:func:`evaluate_designs` is the work of one chunk: it compiles each design once per stiffness
set, plans its steps, runs shock inputs as one batch and vibration inputs through
:func:`batsusp.sweep.vibration.vibration_results`, turns the kernel's metrics into a row
(:func:`metric_row`, the same definitions as :func:`batsusp.analysis.simulation.summarize`) and re-runs
feasible rows that touched a stop at a finer step (:func:`check_steps`).

A chunk's designs share most of their parts (:meth:`batsusp.model.space.Space.designs`), so by
default the parameter columns and ids, the compiled arrays and the step plans are computed
once per shared part, the rows of an input from its kernel metrics read as columns
(:func:`_metric_rows`), and the frequency method's rows from its verdicts judged as arrays
(:func:`batsusp.analysis.frequency.verdict_columns`, :func:`_frequency_rows`); ``shared=False``
takes the per-design path (:func:`metric_row`, :func:`batsusp.analysis.frequency.verdicts` and
friends), which ``tests/test_rows_chunked.py`` and ``tests/test_frequency_rows.py`` hold equal
in every column.
"""

from __future__ import annotations

import dataclasses
import weakref

import numpy as np

from ..analysis import signals as analysis
from ..analysis.extremes import exposure_of, exposure_verdict, is_unresolved, longer_input, stop_laws, window_samples
from ..analysis.frequency import input_spectrum, linear_system, verdict_columns, verdicts
from ..core.units import IN_M
from ..inputs.records import DEFAULT_METHOD, TrayInput, has_spectrum
from ..inputs.standards import exposure_blocks
from ..model import geometry, kernel
from ..model.design import Design, compile_design, compile_designs, stiffness_set_for
from ..model.feasibility import verdict
from ..model.requirements import Response
from ..model.space import design_id, design_params, designs_params, silicone_area_in2
from ..model.steps import (
    STEP_CHECK_FACTOR,
    STRETCH_MIN_RECORD_S,
    check_stretches,
    fold_extremes,
    plan_steps,
    step_check_reason,
    stiffest_mode,
    stiffest_modes,
    stretch_check_reason,
)
from .batch import SRS_F_MAX_HZ, SRS_F_MIN_HZ, SRS_PER_OCTAVE, make_batch, run_batch, snapshot, stream_batch
from .vibration import vibration_results

_AX_KEYS = {kind: tuple(f"{kind}_{ax}_g" for ax in "xyz") for kind in ("peak_accel", "peak_input", "srs_max", "srs")}
_ISO_KEYS = tuple(f"max_iso_{m}_frac" for m in ("shear", "roll", "comp", "tension"))
_CLEAR_KEYS = tuple((g, f"min_clearance_{g}_in") for g in geometry.GROUPS)
_STRAIN_KEYS = tuple((g, f"max_bump_strain_{g}") for g in geometry.GROUPS)
_ISOLATION_KEYS = tuple(f"isolation_35hz_{ax}_db" for ax in "xyz")
_PEAK_FIELDS = ("peak_x_g", "peak_y_g", "peak_z_g")  # of kernel.METRICS
_ISO_FIELDS = tuple(f"iso_{mode}_m" for mode in kernel.ISO_MODES)
_CORNER_FIELDS = tuple(f"corner_{ax}_{end}_m" for ax in "xyz" for end in ("max", "min"))


def metric_row(design: Design, arrays, inp: TrayInput, met, srs_peak, pen_max, isolation_db=None,
               peak_input_g=None, step=None, stats=None, linear_valid=None, windows=None) -> dict:
    """The sweep metrics of one design under one input (the same definitions as :func:`batsusp.analysis.simulation.summarize`).

    ``met``: the design's :data:`batsusp.model.kernel.METRICS` record; ``srs_peak`` (3, nf) its SRS;
    ``pen_max`` its stop elements' largest penetrations. ``step``: the
    :class:`batsusp.model.steps.StepPlan` it ran with (its substeps and ω·h become columns; an
    explicit substeps too coarse for the design is a reason); ``stats``: a vibration record's
    RMS, expected peak and isolation at the requirements' frequencies
    (:func:`batsusp.sweep.vibration.vibration_results`); ``linear_valid``: the frequency
    method's answer when method ``auto`` sent this design to the time domain; ``windows``:
    the run's per-window metrics ``(win_met, win_pen_m)`` when the input's test is longer than
    its record (:func:`batsusp.analysis.extremes.exposure_of`). :func:`_metric_rows` of one run.
    """
    return _metric_rows([design], [arrays], inp, np.asarray(met)[None], np.asarray(srs_peak)[None], [pen_max],
                        [isolation_db], peak_input_g, [step], [stats], [linear_valid], [windows])[0]


def _kernel_columns(metrics: np.ndarray, srs: np.ndarray) -> dict:
    """The kernel's metrics of many runs as columns: the one place the chunked rows read the
    fields of :data:`batsusp.model.kernel.METRICS`.

    Parameters
    ----------
    metrics : (n,) array of kernel.METRICS
        :attr:`batsusp.model.kernel.Outputs.metrics` of a batch (or those records of several batches).
    srs : (n, 3, nf) array
        The maximax SRS per axis (g).

    Returns
    -------
    dict
        ``peak_g`` (n, 3), ``iso_extremes`` (n, 4), ``corner_extremes`` (n, 6), ``diverged_at``
        (n,) (the sample it diverged at; < 0: it did not), ``contact_samples`` (n,),
        ``stop_touched`` (n,) bool, ``srs_max_g`` (n, 3).
    """
    def stack(names):
        return np.column_stack([metrics[f].astype(float) for f in names])

    return {"peak_g": stack(_PEAK_FIELDS), "iso_extremes": stack(_ISO_FIELDS), "corner_extremes": stack(_CORNER_FIELDS),
            "diverged_at": metrics["diverged_at"], "contact_samples": metrics["contact_samples"],
            "stop_touched": metrics["stop_touched"].astype(bool), "srs_max_g": srs.max(axis=2)}


def _metric_rows(designs: list[Design], arrays: list, inp: TrayInput, metrics: np.ndarray, srs: np.ndarray,
                 pen_max: list, isolation_db: list, peak_input_g, steps: list, stats: list, linear_valid: list,
                 windows: list) -> list[dict]:
    """The rows of many runs under one input (:func:`metric_row` is one of them): the
    kernel's arrays are read as columns once (:func:`_kernel_columns`), the input's peaks once;
    the verdict is still one call per design (:func:`batsusp.model.feasibility.verdict`).

    ``metrics`` (n,) :data:`batsusp.model.kernel.METRICS` and ``srs`` (n, 3, nf) stack the runs; the lists hold one entry
    per run (``pen_max[i]`` its stop elements' penetrations; ``isolation_db[i]``,
    ``stats[i]`` None for a shock; ``linear_valid[i]`` None unless method ``auto`` sent it here;
    ``windows[i]`` the run's per-window metrics, None unless the input's test is longer than its
    record: then the metric columns are the expected maxima over the test and the verdict is
    :func:`batsusp.analysis.extremes.exposure_verdict`'s).
    """
    if not designs:
        return []
    cols = _kernel_columns(metrics, srs)
    peak, srs_max = cols["peak_g"].tolist(), cols["srs_max_g"].tolist()
    contact, touched, diverged = cols["contact_samples"], cols["stop_touched"].tolist(), cols["diverged_at"]
    peak_in = _peak_input(inp, peak_input_g)
    nan3 = (np.nan,) * 3
    exposure = exposure_of(inp)
    n_samples = int(round(exposure.record_s * inp.sample_rate_hz)) if exposure.streamed else inp.n
    rows = []
    for i, (design, arr, step, st) in enumerate(zip(designs, arrays, steps, stats)):
        thick = arr.bumps["thickness_m"]
        strain = {}
        for g, b in design.bumps.items():
            idx = arr.group_rows[g]
            strain[g] = None if b.is_linear else float((pen_max[i][idx] / thick[idx]).max())
        diverged_at_s = float(diverged[i]) * inp.dt_s if diverged[i] >= 0 else None

        def judge(iso, corners, strain_by_group, peaks, design=design, step=step, st=st, i=i):
            return verdict(design, iso, corners, strain_by_group, diverged_at_s=diverged_at_s, step=step,
                           response=_time_response(design, inp, peaks, srs[i], st))

        v = judge(cols["iso_extremes"][i], cols["corner_extremes"][i], strain, cols["peak_g"][i])
        basis, ext = exposure.basis, None
        if windows[i] is not None and diverged_at_s is None and basis == "extrapolated":
            win_met, win_pen = windows[i][:2]
            ext = exposure_verdict(judge, _window_columns(design, arr, win_met, win_pen), exposure.exposure_s,
                                   exposure.window_s, exposure.periodic, stop_laws(design, arr))
        elif basis == "extrapolated":  # a diverged run: nothing to extrapolate, its verdict is the divergence
            basis = "record"
        row = {"input": inp.name, "input_kind": inp.kind, "stiffness_set": arr.stiffness_set,
               "d_static_in": design.d_static_m / IN_M,
               "substeps": None if step is None else step.substeps, "omega_h": None if step is None else step.omega_h}
        row.update(zip(_AX_KEYS["peak_accel"], peak[i] if ext is None else ext["peaks"]["expected"].tolist()))
        row.update(zip(_AX_KEYS["peak_input"], peak_in))
        row.update(zip(_AX_KEYS["srs_max"], srs_max[i]))
        for c, key in enumerate(_AX_KEYS["srs"]):
            row[key] = srs[i, c]  # a list column (rows_to_table)
        for g, key in _STRAIN_KEYS:
            s = (strain if ext is None else ext["strain"]["expected"]).get(g)
            row[key] = np.nan if s is None else s
        row["bump_contact_frac"] = float(contact[i] / n_samples) if design.bumps else 0.0
        row["stop_touched"] = touched[i]  # at any RK4 stage, between samples too
        iso_db = nan3 if isolation_db[i] is None else np.asarray(isolation_db[i], dtype=float).tolist()
        row.update(zip(_ISOLATION_KEYS, iso_db))
        rows.append(_verdict_columns(row, design, arr.uses_estimates, v if ext is None else ext["verdict"], "time",
                                     linear_valid[i], nan3 if st is None else st["response_grms_g"],
                                     nan3 if st is None else st["expected_peak_accel_g"]))
        if ext is None:
            _exposure_columns(row, exposure.exposure_s, exposure.record_s, basis, v, v, cols["peak_g"][i],
                              cols["peak_g"][i], strain, strain)
        else:
            _exposure_columns(row, exposure.exposure_s, exposure.record_s, basis, ext["record"], ext["upper95"],
                              ext["peaks"]["record"], ext["peaks"]["upper95"], ext["strain"]["record"],
                              ext["strain"]["upper95"])
    return rows


def _window_columns(design: Design, arrays, win_met: np.ndarray, win_pen: np.ndarray) -> dict:
    """The per-window maxima of one kernel run as :func:`batsusp.analysis.extremes.exposure_verdict`
    reads them: isolator travels, corner extremes, peaks, and each silicone group's strain."""
    cols = _kernel_columns(win_met, np.zeros((win_met.shape[0], 3, 1)))
    thick = arrays.bumps["thickness_m"]
    strain = {g: None if b.is_linear else (win_pen[:, arrays.group_rows[g]] / thick[arrays.group_rows[g]]).max(axis=1)
              for g, b in design.bumps.items()}
    return {"iso": cols["iso_extremes"], "corner": cols["corner_extremes"], "peak": cols["peak_g"], "strain": strain}


#: the metric columns whose record maximum (``<column>_record``) and 95 % bound
#: (``<column>_upper95``) stand beside them (docs/long_tests.md)
EXPOSURE_METRICS = (_ISO_KEYS + tuple(k for _, k in _CLEAR_KEYS) + tuple(k for _, k in _STRAIN_KEYS)
                    + _AX_KEYS["peak_accel"])


def record_view(row: dict) -> dict:
    """``row`` with each :data:`EXPOSURE_METRICS` column holding the record's own maximum: what
    the step check compares (the integrator's error shows in the record; the tail fit over it
    would add its own jumps)."""
    return {**row, **{k: row[f"{k}_record"] for k in EXPOSURE_METRICS if f"{k}_record" in row}}


def _exposure_columns(row, exposure_s, record_s, basis, v_record, v_upper, peaks_record, peaks_upper,
                      strain_record, strain_upper) -> None:
    """``exposure_s``, ``record_s``, ``duration_basis`` and, per :data:`EXPOSURE_METRICS`
    column, its record maximum and its 95 % bound (the same values when nothing is
    extrapolated; the bound of a minimum clearance is its lower bound)."""
    row.update(exposure_s=float(exposure_s), record_s=float(record_s), duration_basis=basis)
    for suffix, v, peaks, strain in (("record", v_record, peaks_record, strain_record),
                                     ("upper95", v_upper, peaks_upper, strain_upper)):
        for key, m in zip(_ISO_KEYS, ("shear", "roll", "comp", "tension")):
            row[f"{key}_{suffix}"] = np.nan if v is None else v["max_iso_frac"][m]
        for g, key in _CLEAR_KEYS:
            row[f"{key}_{suffix}"] = np.nan if v is None else v["min_clearance_in"][g]
        for g, key in _STRAIN_KEYS:
            s = None if strain is None else strain.get(g)
            row[f"{key}_{suffix}"] = np.nan if s is None else s
        for key, p in zip(_AX_KEYS["peak_accel"], (np.nan,) * 3 if peaks is None else peaks):
            row[f"{key}_{suffix}"] = float(p)


def _frequency_row(design: Design, stiffness_set: str, inp: TrayInput, result: dict, n_srs: int,
                   peak_input_g=None, exposure_s=None) -> dict:
    """A row of the frequency method (:func:`batsusp.analysis.frequency.verdicts`), with the columns of
    :func:`metric_row`: the peaks are the expected peaks over the full test (random) or the
    largest steady-state amplitudes (sine), the SRS lists NaN (no record), no stop touched."""
    v = result["verdict"]
    row = {"input": inp.name, "input_kind": inp.kind, "stiffness_set": stiffness_set,
           "d_static_in": design.d_static_m / IN_M, "substeps": None, "omega_h": None}
    row.update(zip(_AX_KEYS["peak_accel"], np.asarray(result["peak_accel_g"], dtype=float).tolist()))
    row.update(zip(_AX_KEYS["peak_input"], _peak_input(inp, peak_input_g)))
    row.update(zip(_AX_KEYS["srs_max"], (np.nan,) * 3))
    for key in _AX_KEYS["srs"]:
        row[key] = np.full(n_srs, np.nan)
    for g, key in _STRAIN_KEYS:
        s = v["max_bump_strain"].get(g)
        row[key] = np.nan if s is None else s
    row["bump_contact_frac"] = 0.0
    row["stop_touched"] = False
    row.update(zip(_ISOLATION_KEYS, np.asarray(result["isolation_db"], dtype=float).tolist()))
    row = _verdict_columns(row, design, design.uses_estimates(stiffness_set), v, "frequency", result["linear_valid"],
                           result["response_grms_g"], result["expected_peak_accel_g"])
    exposure_s = input_spectrum(inp).duration_s if exposure_s is None else exposure_s
    _exposure_columns(row, exposure_s, np.nan, "frequency", None, None, None, None, None, None)
    return row


def _frequency_rows(designs: list[Design], sets: list[str], inp: TrayInput, cols: dict, which, n_srs: int,
                    peak_input_g, exposure_s: float) -> dict:
    """The rows :func:`_frequency_row` gives designs ``which`` (indices), built from the verdicts as
    columns (:func:`batsusp.analysis.frequency.verdict_columns`): index → row, the same keys in
    the same order and the same values (``tests/test_frequency_rows.py``). Columns constant
    over the designs are made once; the SRS lists (NaN) are one read-only array shared by the rows."""
    which = list(which)
    if not which:
        return {}
    n = len(which)
    nan_srs = np.full(n_srs, np.nan)
    nan_srs.flags.writeable = False

    def pick(a):
        return np.asarray(a)[which].tolist()

    def per_axis(a):
        return list(np.asarray(a, dtype=float)[which].T.tolist())

    const = [None] * n
    peak_in = _peak_input(inp, peak_input_g)
    columns = {"input": [inp.name] * n, "input_kind": [inp.kind] * n, "stiffness_set": [sets[i] for i in which],
               "d_static_in": [designs[i].d_static_m / IN_M for i in which], "substeps": const, "omega_h": const}
    columns.update(zip(_AX_KEYS["peak_accel"], per_axis(cols["peak_accel_g"])))
    columns.update((k, [v] * n) for k, v in zip(_AX_KEYS["peak_input"], peak_in))
    columns.update((k, [np.nan] * n) for k in _AX_KEYS["srs_max"])
    columns.update((k, [nan_srs] * n) for k in _AX_KEYS["srs"])
    columns.update((key, pick(cols["max_bump_strain"][g])) for g, key in _STRAIN_KEYS)
    columns.update(bump_contact_frac=[0.0] * n, stop_touched=[False] * n)
    columns.update(zip(_ISOLATION_KEYS, per_axis(cols["isolation_db"])))
    columns.update((key, pick(cols["max_iso_frac"][m])) for key, m in zip(_ISO_KEYS, ("shear", "roll", "comp", "tension")))
    columns.update((key, pick(cols["min_clearance_in"][g])) for g, key in _CLEAR_KEYS)
    columns.update(collision=pick(cols["collision"]), bottom_out=pick(cols["bottom_out"]), diverged=[False] * n,
                   feasible=pick(cols["feasible"]), reasons=["; ".join(cols["reasons"][i]) for i in which],
                   silicone_area_in2=[silicone_area_in2(designs[i]) for i in which],
                   uses_estimates=_uses_estimates([designs[i] for i in which], [sets[i] for i in which]),
                   method=["frequency"] * n,
                   linear_valid=pick(cols["linear_valid"]))
    columns.update(zip(_GRMS_KEYS, per_axis(cols["response_grms_g"])))
    columns.update(zip(_EXPECTED_KEYS, per_axis(cols["expected_peak_accel_g"])))
    tail: dict = {}
    _exposure_columns(tail, exposure_s, np.nan, "frequency", None, None, None, None, None, None)
    keys = list(columns)
    rows = {}
    for i, values in zip(which, zip(*columns.values())):
        row = dict(zip(keys, values))
        if designs[i].requirements is not None:
            row["meets_requirements"] = cols["meets_requirements"][i]
            row.update(cols["requirement_margins"][i])
        row.update(tail)
        rows[i] = row
    return rows


#: the spectra of the last inputs the frequency method read: (weak reference to the input,
#: spectrum) by id(input); an id reused by a later object fails the reference's check
_SPECTRA: dict = {}


def _spectrum(inp: TrayInput):
    """:func:`batsusp.analysis.frequency.input_spectrum` of ``inp``, once per input object: a
    sweep's chunks share its inputs, and a standard's spectrum costs milliseconds to resolve."""
    got = _SPECTRA.get(id(inp))
    if got is None or got[0]() is not inp:
        if len(_SPECTRA) >= 8:
            _SPECTRA.clear()
        got = _SPECTRA[id(inp)] = (weakref.ref(inp), input_spectrum(inp))
    return got[1]


def _uses_estimates(designs: list[Design], sets: list[str]) -> list[bool]:
    """``Design.uses_estimates`` of each design under its stiffness set, once per isolator and
    stop materials (what it reads)."""
    memo: dict = {}
    out = []
    for d, s in zip(designs, sets):
        key = (id(d.isolator), d.assembly, s, tuple(id(b.material) for b in d.bumps.values()))
        got = memo.get(key)
        if got is None:
            got = memo[key] = d.uses_estimates(s)
        out.append(got)
    return out


def _peak_input(inp, peak_input_g):
    return np.asarray(np.abs(inp.accel_g).max(axis=0) if peak_input_g is None else peak_input_g, dtype=float).tolist()


def _verdict_columns(row, design, uses_estimates, v, method, linear_valid, grms, expected_peak) -> dict:
    """The columns every row takes from its verdict, in one order for both methods: travel,
    clearance, the verdict, the method and its response statistics, and the requirements'
    ``meets_requirements`` and margins (only when the config has requirements)."""
    row.update(zip(_ISO_KEYS, (v["max_iso_frac"][m] for m in ("shear", "roll", "comp", "tension"))))
    for g, key in _CLEAR_KEYS:
        row[key] = v["min_clearance_in"][g]
    row.update(collision=v["collision"], bottom_out=v["bottom_out"], diverged=v["diverged"], feasible=v["feasible"],
               reasons="; ".join(v["reasons"]), silicone_area_in2=silicone_area_in2(design),
               uses_estimates=uses_estimates, method=method, linear_valid=linear_valid)
    row.update(zip(_GRMS_KEYS, np.asarray(grms, dtype=float).tolist()))
    row.update(zip(_EXPECTED_KEYS, np.asarray(expected_peak, dtype=float).tolist()))
    if design.requirements is not None:
        row["meets_requirements"] = v["meets_requirements"]
        row.update(v["requirement_margins"])
    return row


_GRMS_KEYS = tuple(f"response_grms_{ax}" for ax in "xyz")
_EXPECTED_KEYS = tuple(f"expected_peak_accel_{ax}_g" for ax in "xyz")
_SRS_FREQS_HZ = analysis.srs_freqs(SRS_F_MIN_HZ, SRS_F_MAX_HZ, SRS_PER_OCTAVE)


def _time_response(design: Design, inp: TrayInput, peak_accel_g, srs_peak, stats) -> Response:
    """What the requirements judge of a kernel run (as :func:`batsusp.analysis.simulation.summarize` does)."""
    random = inp.kind == "vibration" and getattr(input_spectrum(inp), "kind", "random") == "random"
    out = Response(inp.kind, random=random, peak_accel_g=np.asarray(peak_accel_g, dtype=float))
    if inp.kind == "shock":
        out.srs_freqs_hz, out.srs_g = _SRS_FREQS_HZ, srs_peak
    elif stats is not None:
        out.response_grms_g = stats["response_grms_g"]
        req = design.requirements
        if req is not None and req.needs_isolation:
            out.isolation_db = stats["isolation_db"][req.isolation_hz]
    return out


def _param_keys(params: dict) -> tuple[tuple, dict]:
    """(isolator/damping key, per-group keys) of a design's flat parameters, as hashable tuples
    (NaN written as None so that equal parameters give equal keys)."""
    iso, groups = [], {g: [] for g in geometry.GROUPS}
    for k, v in params.items():
        v = tuple(v) if isinstance(v, list) else (None if v != v else v)
        if k.startswith("bump_"):
            groups[k[5:k.index("_", 5)]].append((k, v))
        else:
            iso.append((k, v))
    return tuple(iso), {g: tuple(items) for g, items in groups.items()}


def evaluate_designs(designs: list[Design], inputs: list[TrayInput], reuse_vibration: bool = True,
                     step_check: bool = True, shared: bool = True) -> list[dict]:
    """Rows (design × input) of metrics for a list of designs; the work of one chunk.

    Parameters
    ----------
    designs : list of batsusp.model.design.Design
    inputs : list of TrayInput
    reuse_vibration : bool
        Share vibration runs between designs that differ only in stops the run never touches
        (exact: :func:`batsusp.sweep.vibration.vibration_results`).
    step_check : bool
        Every row that comes out feasible with a stop in contact is run again at
        :data:`batsusp.model.steps.STEP_CHECK_FACTOR` × its substeps, and stays feasible only if its
        metrics move by at most :data:`batsusp.model.steps.STEP_CHECK_TOL` (:func:`check_steps`).
    shared : bool
        Compute parameter columns, ids, compiled arrays and step plans once per part the
        designs share (:func:`batsusp.model.space.designs_params`, :func:`batsusp.model.design.compile_designs`,
        :func:`batsusp.model.steps.stiffest_modes`: a sweep's chunk, built by
        :meth:`batsusp.model.space.Space.designs`, shares most of them). False computes each per
        design (the reference ``tests/test_rows_chunked.py`` holds the shared path equal to).

    Returns
    -------
    list of dict
        One row per input and design, in that order: the columns of a sweep's dataset
        (:func:`batsusp.sweep.read_results`).

    Examples
    --------
    >>> from batsusp import design_from_config, evaluate_designs, load_config, load_input
    >>> design = design_from_config(load_config("stacked"))
    >>> pulse = load_input({"type": "half_sine", "axis": "z", "peak_g": 10, "duration_ms": 11, "length_s": 0.3})
    >>> [row] = evaluate_designs([design], [pulse])
    >>> row["feasible"], round(row["peak_accel_z_g"], 2), round(row["max_iso_comp_frac"], 3)
    (True, 6.92, 0.686)
    """
    rows = []
    if shared:
        params, ids = designs_params(designs)
    else:
        params = [design_params(d) for d in designs]
        ids = [design_id(p) for p in params]
    # the vibration runs are shared by these keys: made for the designs a vibration input runs
    # in the time domain, once (shock inputs and the frequency method never read them)
    keys: dict = {}
    compiled: dict = {}  # (design, stiffness set) -> arrays: the shock inputs share theirs
    modes: dict = {}  # (design, stiffness set) -> its stiffest mode, for the step plan of each input
    linear_sys = None
    for inp in inputs:
        sets = [stiffness_set_for(d, inp.kind) for d in designs]
        peak_in = np.abs(inp.accel_g).max(axis=0)
        method = inp.meta.get("method", DEFAULT_METHOD) if has_spectrum(inp) else "time"
        linear = [None] * len(designs)
        freq_rows = {}
        if method != "time":
            one_set = len(set(sets)) == 1
            if linear_sys is None and one_set:  # one linearisation serves every vibration input
                linear_sys = linear_system(designs, sets[0])
            spec = _spectrum(inp)
            system = linear_sys if one_set else None
            if shared:  # the verdicts as arrays, the rows from columns
                cols = verdict_columns(designs, inp, spec, system=system)
                linear = cols["linear_valid"].tolist()
                freq_rows = _frequency_rows(designs, sets, inp, cols, (i for i in range(len(designs))
                                                                        if method == "frequency" or linear[i]),
                                            _SRS_FREQS_HZ.size, peak_in, spec.duration_s)
            else:
                for i, res in enumerate(verdicts(designs, inp, spec, system=system)):
                    linear[i] = res["linear_valid"]
                    if method == "frequency" or res["linear_valid"]:
                        freq_rows[i] = _frequency_row(designs[i], sets[i], inp, res, _SRS_FREQS_HZ.size, peak_in,
                                                      spec.duration_s)
        timed = [i for i in range(len(designs)) if i not in freq_rows]  # auto: the designs the linear answer fails
        _compile(designs, [(i, sets[i]) for i in timed if (i, sets[i]) not in compiled], compiled, modes, shared)
        arrays, steps = {}, {}
        for i in timed:  # only what the kernel runs is compiled and step-planned
            d, s = designs[i], sets[i]
            arrays[i] = compiled[(i, s)]
            steps[i] = plan_steps(d, compiled[(i, s)], inp.dt_s, mode=modes[(i, s)])
            if inp.kind == "vibration" and i not in keys:
                keys[i] = _param_keys(params[i])
        results = dict(zip(timed, _time_results([designs[i] for i in timed], [sets[i] for i in timed], inp,
                                                [steps[i] for i in timed], reuse_vibration,
                                                [keys[i] for i in timed] if inp.kind == "vibration" else None,
                                                [arrays[i] for i in timed], _window_of(inp, step_check),
                                                _snap_every_of(inp, step_check))))
        if exposure_of(inp).streamed and timed:  # exposure: full: the metrics of the whole test, streamed
            for i, (met, srs_peak, pen) in zip(timed, _stream_results(
                    [designs[i] for i in timed], [sets[i] for i in timed], [arrays[i] for i in timed],
                    [steps[i] for i in timed], inp)):
                r = results[i]
                results[i] = (r[0], met, srs_peak, pen, r[4], False, r[6], None)
        if shared and timed:
            res = [results[i] for i in timed]
            timed_rows = dict(zip(timed, _metric_rows(
                [designs[i] for i in timed], [r[0] for r in res], inp, np.array([r[1] for r in res], dtype=kernel.METRICS),
                np.array([r[2] for r in res]), [r[3] for r in res], [r[4] for r in res], peak_in,
                [steps[i] for i in timed], [r[6] for r in res], [linear[i] for i in timed], [r[7] for r in res])))
        these = []
        for i, (d, p, did) in enumerate(zip(designs, params, ids)):
            row = {"design_id": did, **p}
            if i in freq_rows:
                row.update(freq_rows[i])
                reused = False
            else:
                arr, sc, srs_peak, pen, iso_db, reused, stats, win = results[i]
                row.update(timed_rows[i] if shared else metric_row(d, arr, inp, sc, srs_peak, pen, iso_db, peak_in,
                                                                    step=steps[i], stats=stats, linear_valid=linear[i],
                                                                    windows=win))
            row["vibration_reused"] = reused
            row["step_check_diff"] = np.nan
            these.append(row)
        if step_check:
            check_steps(designs, these, inp, reuse_vibration, shared,
                        {i: (results[i][0], *results[i][7]) for i in timed if results[i][7] is not None},
                        {i: (results[i][0], modes[(i, sets[i])]) for i in timed})
        _lengthen_unresolved(designs, these, inp, reuse_vibration, step_check, shared)
        rows += these
    return rows


def _lengthen_unresolved(designs, rows, inp, reuse_vibration, step_check, shared) -> None:
    """Rerun, in place, the ``rows`` whose record leaves them unresolved over the full test
    (:data:`batsusp.analysis.extremes.UNRESOLVED`) on the next longer record
    (:func:`batsusp.analysis.extremes.longer_input`), which reruns its own unresolved rows in turn."""
    todo = [i for i, r in enumerate(rows) if is_unresolved(r["duration_basis"], r["reasons"])]
    longer = longer_input(inp) if todo else None
    if longer is not None:
        for i, row in zip(todo, evaluate_designs([designs[i] for i in todo], [longer], reuse_vibration, step_check,
                                                 shared)):
            rows[i] = row


def _window_of(inp, step_check: bool) -> int:
    """Samples per kept window of the kernel's runs of ``inp`` (0: none): the extrapolation's
    (:func:`batsusp.analysis.extremes.exposure_of`), or for the step check of a long record
    (:data:`batsusp.model.steps.STRETCH_MIN_RECORD_S`), whose stretches start on window ends."""
    window = exposure_of(inp).window
    if not window and step_check and inp.duration_s >= STRETCH_MIN_RECORD_S:
        window = window_samples(inp.sample_rate_hz)
    return window


def _snap_every_of(inp, step_check: bool) -> int:
    """Samples between the kernel's snapshots of a run of ``inp`` (0: none but at window
    starts): for the step check of a shock run without windows, whose finer rerun starts from
    the last snapshot before its first contact (:func:`check_steps`), every window's length
    (:func:`batsusp.analysis.extremes.window_samples`) without the windows' cost."""
    if step_check and inp.kind == "shock" and not _window_of(inp, step_check):
        return window_samples(inp.sample_rate_hz)
    return 0


def _compile(designs, todo, compiled, modes, shared):
    """Compile and find the stiffest mode of the (design index, stiffness set) pairs ``todo``
    into ``compiled`` and ``modes``: per stiffness set at once when ``shared``, else one by one."""
    if not shared:
        for i, s in todo:
            compiled[(i, s)] = compile_design(designs[i], s)
            modes[(i, s)] = stiffest_mode(designs[i], compiled[(i, s)])
        return
    for s in dict.fromkeys(s for _, s in todo):
        idx = [i for i, t in todo if t == s]
        these = [designs[i] for i in idx]
        arrays = compile_designs(these, s)
        for i, a, m in zip(idx, arrays, stiffest_modes(these, arrays)):
            compiled[(i, s)], modes[(i, s)] = a, m


def _time_results(designs, sets, inp, steps, reuse_vibration, keys, arrays, window: int = 0,
                  snap_every: int = 0) -> list:
    """Kernel runs of ``designs`` under ``inp``: vibration through :func:`vibration_results`,
    shocks as one batch; per design (arrays, metrics, srs, pen_max, isolation_35hz_db, shared, stats,
    windows), ``windows`` = (win_met, win_pen_m, win_state, snapshot) kept when ``window`` > 0
    (samples per window) or a shock's ``snap_every`` > 0 (no windows: samples between
    snapshots); the snapshot is :func:`batsusp.sweep.batch.snapshot`'s."""
    if not designs:
        return []
    if inp.kind == "vibration":
        return vibration_results(designs, sets, inp, [st.substeps for st in steps], reuse_vibration, keys, arrays,
                                 window)
    batch = make_batch(designs, sets, arrays=arrays, substeps=[st.substeps for st in steps])
    r = run_batch(batch, inp, window=window, snap_every=snap_every)
    return [(batch.arrays[i], r.metrics[i], r.srs_peak_g[i], r.pen_max_m[i, : batch.n_bump[i]], None, False, None,
             (r.win_met[i], r.win_pen_m[i, :, : batch.n_bump[i]], r.win_state[i], snapshot(r, i))
             if window > 0 or snap_every > 0 else None)
            for i in range(len(designs))]


#: designs per streamed batch (exposure: full); a batch holds no history, so its memory is the
#: input block's and the designs' outputs
_STREAM_BATCH = 64


def _stream_results(designs, sets, arrays, steps, inp) -> list:
    """The kernel's metrics of ``designs`` over the whole test of ``inp``, streamed block by
    block (:func:`batsusp.sweep.batch.stream_batch` of :func:`batsusp.inputs.standards.exposure_blocks`):
    per design (metrics, srs_peak, pen_max). Every design runs with all its stops (the record's
    vibration reuse proves nothing about the hours it did not see)."""
    out = []
    for start in range(0, len(designs), _STREAM_BATCH):
        part = slice(start, start + _STREAM_BATCH)
        batch = make_batch(designs[part], sets[part], arrays=arrays[part], substeps=[st.substeps for st in steps[part]])
        r = stream_batch(batch, exposure_blocks(inp), inp.sample_rate_hz)
        out += [(r.metrics[i], r.srs_peak_g[i], r.pen_max_m[i, : batch.n_bump[i]]) for i in range(len(batch.arrays))]
    return out


def check_steps(designs, rows, inp, reuse_vibration, shared: bool = True, windows: dict | None = None,
                compiled: dict | None = None):
    """The step check (in place): a feasible row whose run touched a stop (at any RK4 stage:
    a contact with a stiff stop can begin and end between two samples) is run again at
    STEP_CHECK_FACTOR × its substeps. Contacts make the right-hand side non-smooth (a stop's
    damper force starts at contact, the damping ratio switches at the breakpoint), so RK4 drops
    to first order there, and a battery rattling between stiff stops is sensitive to every step
    (benchmarks/README.md, "Step control"); no step chosen beforehand can promise such a run.
    ``step_check_diff`` records the largest change (:func:`batsusp.model.steps.step_difference`); above
    STEP_CHECK_TOL, or when the finer run is not feasible, the row is not feasible, with that as
    its reason.

    A record of :data:`batsusp.model.steps.STRETCH_MIN_RECORD_S` or more is checked on the
    stretches around its largest responses (:func:`_check_stretches`, ``windows``: per row
    index the run's ``(arrays, win_met, win_pen_m, win_state, snapshot)``), a shorter one whole;
    a shock's finer run is split at its run's last snapshot before it first touched a stop
    (:func:`batsusp.sweep.batch.snapshot`, one every 0.05 s: :func:`_snap_every_of`): the
    samples before, where its stops lie idle,
    are run once per isolator design (:func:`_split_runs`, exact). The check always runs
    on the record, also for ``exposure: full`` (docs/long_tests.md). With ``reuse_vibration``
    the finer runs are shared as the vibration runs are (:func:`_finer_runs`: exact), under
    every input. ``compiled``: per row index the arrays and stiffest mode its run was planned
    with (the finer design differs only in its substeps, so they are its own too); without
    it the finer designs are compiled again."""
    todo = [i for i, r in enumerate(rows) if r["feasible"] and r["stop_touched"]]
    if not todo:
        return
    if windows is not None and inp.duration_s >= STRETCH_MIN_RECORD_S and all(i in windows for i in todo):
        _check_stretches(designs, rows, inp, todo, windows, reuse_vibration)
        return
    finer = [dataclasses.replace(designs[i], substeps=STEP_CHECK_FACTOR * rows[i]["substeps"]) for i in todo]
    base, starts = rows, None
    if exposure_of(inp).streamed:  # the rows hold the whole test's maxima: check the record's, at both steps
        inp = dataclasses.replace(inp, meta={**inp.meta, "exposure": "extrapolate"})
        base = dict(zip(todo, evaluate_designs([designs[i] for i in todo], [inp], reuse_vibration, step_check=False,
                                               shared=shared)))
    elif (inp.kind == "shock" and windows is not None and not _window_of(inp, False)
          and all(i in windows for i in todo)):
        starts = [int(windows[i][4][3]["samples_done"]) for i in todo]
    checks = _finer_rows(finer, [rows[i] for i in todo], inp, reuse_vibration, shared, starts,
                         None if compiled is None else [compiled[i] for i in todo])
    for i, fine in zip(todo, checks):
        diff, why = step_check_reason(designs[i], record_view(base[i]), record_view(fine), rows[i]["substeps"],
                                      fine["feasible"] or not base[i]["feasible"], fine["reasons"])
        _step_verdict(rows[i], diff, why)


def _step_verdict(row: dict, diff: float, why: str | None) -> None:
    """Write the step check's outcome into ``row``: its ``step_check_diff``, and when ``why``
    is not None the row is not feasible, ``why`` among its reasons."""
    row["step_check_diff"] = diff
    if why is not None:
        row["feasible"] = False
        row["reasons"] = "; ".join(filter(None, [row["reasons"], why]))


def _finer_keys(finer) -> list:
    """Per design its (isolator/damping key, per-group keys) (:func:`_param_keys`), what
    :func:`_finer_runs` shares runs by."""
    return [_param_keys(p) for p in designs_params(finer)[0]]


def _finer_runs(finer, arrays, inp, reuse: bool, touched: list, window: int = 0, stats: bool = True,
                resume: list | None = None, keys: list | None = None) -> list:
    """The kernel runs of the step check's ``finer`` designs (compiled as ``arrays``, each
    starting from its ``initial_state``) under ``inp``, per design as :func:`_time_results`
    gives them, shared as :func:`batsusp.sweep.vibration.vibration_results` shares the vibration runs:
    designs that differ only in stop groups a run's probes prove untouched (at every RK4
    stage), with equal substeps and initial state, share one run, exactly. ``touched[i]``: the
    groups design i's own run touched (its shared run starts with them); ``stats``: a vibration
    run's record statistics too (a row's verdict reads them, a stretch's does not); ``resume[i]``:
    the snapshot design i continues from (:func:`batsusp.sweep.batch.run_batch`; all at one
    sample), shared only by designs with equal snapshots; ``keys``: :func:`_finer_keys` of
    ``finer`` when the caller has them. Without ``reuse`` every design runs alone with all its
    stops (the reference the shared runs are held to)."""
    run_keys = []
    for k, (d, (iso, groups)) in enumerate(zip(finer, _finer_keys(finer) if keys is None else keys)):
        if resume is not None:  # a record's fields one by one: its padding bytes are not its value
            x0 = b"".join(np.asarray(a[f] if a.dtype.names else a).tobytes()
                          for a in map(np.asarray, resume[k]) for f in (a.dtype.names or ("",)))
        else:
            x0 = None if d.initial_state is None else np.asarray(d.initial_state, dtype=float).tobytes()
        run_keys.append(((iso, x0), groups))
    return vibration_results(finer, [a.stiffness_set for a in arrays], inp, [d.substeps for d in finer], reuse, run_keys,
                             arrays, window, active=touched, stats=stats and inp.kind == "vibration", resume=resume)


def _touched_groups(design: Design, row: dict) -> set:
    """The stop groups a row's run may have touched: a silicone group with strain, every linear
    group (its row has no strain); a start for :func:`_finer_runs`, where a superset is exact too."""
    return {g for g, b in design.bumps.items() if b.is_linear or row[f"max_bump_strain_{g}"] > 0}


def _finer_rows(finer, coarse_rows, inp, reuse: bool, shared: bool, starts: list | None = None,
                compiled: list | None = None) -> list[dict]:
    """The rows of the step check's ``finer`` designs under ``inp``, equal to
    ``evaluate_designs(finer, [inp], step_check=False)``'s in every column the check reads
    (the runs shared by :func:`_finer_runs`; ``coarse_rows`` the rows being checked).

    ``starts[i]``: a sample before which design i's coarse run touched no stop (its last
    snapshot before its first contact): there its finer run is split (:func:`_split_runs`), exactly.
    ``compiled[i]``: (arrays, stiffest mode) of design i (default: compiled here)."""
    if compiled is None:
        sets = [stiffness_set_for(d, inp.kind) for d in finer]
        done, modes = {}, {}
        _compile(finer, list(enumerate(sets)), done, modes, shared)
        compiled = [(done[(i, s)], modes[(i, s)]) for i, s in enumerate(sets)]
    arrays = [a for a, _ in compiled]
    steps = [plan_steps(d, a, inp.dt_s, mode=m) for d, (a, m) in zip(finer, compiled)]
    touched = [_touched_groups(d, r) for d, r in zip(finer, coarse_rows)]
    keys = _finer_keys(finer)
    if starts is None:
        res = _finer_runs(finer, arrays, inp, reuse, touched, _window_of(inp, False), keys=keys)
    else:
        res = _split_runs(finer, arrays, inp, reuse, touched, starts, keys)
    return _metric_rows(finer, arrays, inp, np.array([r[1] for r in res], dtype=kernel.METRICS),
                        np.array([r[2] for r in res]), [r[3] for r in res], [r[4] for r in res], None, steps,
                        [r[6] for r in res], [r.get("linear_valid") for r in coarse_rows], [r[7] for r in res])


def _split_runs(finer, arrays, inp, reuse: bool, touched: list, starts: list, keys: list) -> list:
    """:func:`_finer_runs` of a shock (no windows kept) in two parts, equal to the whole runs bit
    for bit: the samples before ``starts[i]``, where the stops of most designs lie idle (their
    coarse runs touched none), run once per isolator design and substeps (the probes of
    :func:`_finer_runs` prove each design's stops untouched there at the finer step too), then
    each design continues from that run's snapshot at ``starts[i]``
    (:func:`batsusp.sweep.batch.run_batch`'s ``resume``), shared as :func:`_finer_runs` shares.
    A design whose finer run touches a stop before its start runs whole. ``keys``:
    :func:`_finer_keys` of ``finer``."""
    res = [None] * len(finer)
    by_start: dict = {}
    for k, s in enumerate(starts):
        by_start.setdefault(int(s), []).append(k)
    whole = by_start.pop(0, [])
    for s, ks in by_start.items():
        prefix = TrayInput(inp.name, inp.accel_m_s2[: s + 1], inp.sample_rate_hz, inp.kind)
        runs = _finer_runs([finer[k] for k in ks], [arrays[k] for k in ks], prefix, reuse, [set()] * len(ks),
                           window=s, stats=False, keys=[keys[k] for k in ks])
        snaps = {k: r[7][3] for k, r in zip(ks, runs)}  # the snapshot at s: no stop touched before it
        idle = [k for k in ks if int(snaps[k][3]["samples_done"]) == s]
        whole += [k for k in ks if int(snaps[k][3]["samples_done"]) != s]
        for k, r in zip(idle, _finer_runs([finer[k] for k in idle], [arrays[k] for k in idle], inp, reuse,
                                          [touched[k] for k in idle], resume=[snaps[k] for k in idle],
                                          keys=[keys[k] for k in idle])):
            res[k] = r
    if whole:
        for k, r in zip(whole, _finer_runs([finer[k] for k in whole], [arrays[k] for k in whole], inp, reuse,
                                           [touched[k] for k in whole], keys=[keys[k] for k in whole])):
            res[k] = r
    return res


def _stretch_extremes(cols: dict, mask) -> tuple:
    """(iso, corner, strain by group, peaks) over the windows ``mask`` of per-window columns
    ``cols`` (:func:`_window_columns`): what :func:`batsusp.model.steps.stretch_check_reason` compares."""
    corner = cols["corner"][mask]
    corners = np.where(np.arange(6) % 2 == 0, corner.max(axis=0), corner.min(axis=0))
    strain = {g: None if v is None else float(v[mask].max(initial=0.0)) for g, v in cols["strain"].items()}
    return cols["iso"][mask].max(axis=0), corners, strain, cols["peak"][mask].max(axis=0)


def _check_stretches(designs, rows, inp, todo, windows, reuse: bool = True) -> None:
    """The step check of a long record (:func:`check_steps`), in place: per row, the stretches
    around each metric's largest value (:func:`batsusp.model.steps.check_stretches` of the run's
    per-window maxima) rerun at STEP_CHECK_FACTOR × its substeps, each from the run's own state
    at the stretch's start (the kernel's ``win_state``); the run's extremes over the same
    windows are its per-window maxima, so nothing else reruns. Rows whose stretches are the
    same (the input's largest events drive most designs alike) share one kernel call, and rows
    whose runs were one shared vibration run share one rerun (:func:`_finer_runs`)."""
    n, window = inp.n, window_samples(inp.sample_rate_hz)
    coarse, groups = {}, {}
    # each row's sharing keys once (its parameters: a stretch's start state is not among them)
    keys = dict(zip(todo, _finer_keys([dataclasses.replace(designs[i], substeps=STEP_CHECK_FACTOR * rows[i]["substeps"])
                                       for i in todo])))
    for i in todo:
        arr, win_met, win_pen = windows[i][:3]
        cols = _window_columns(designs[i], arr, win_met, win_pen)
        matrix = np.hstack([cols["iso"], cols["corner"] * np.array([1, -1, 1, -1, 1, -1]), cols["peak"]]
                           + [v[:, None] for v in cols["strain"].values() if v is not None])
        mask = np.zeros(win_met.shape[0], dtype=bool)
        for a, b in check_stretches(matrix, window / inp.sample_rate_hz):
            mask[a:b] = True
            groups.setdefault((a, b), []).append(i)
        coarse[i] = (*_stretch_extremes(cols, mask), False)
    fine: dict = {}
    for (a, b), members in groups.items():
        start, stop = a * window, min(n, b * window)
        seg = TrayInput(inp.name, inp.accel_m_s2[start:stop], inp.sample_rate_hz, inp.kind)
        finer = [dataclasses.replace(designs[i], substeps=STEP_CHECK_FACTOR * rows[i]["substeps"],
                                     initial_state=designs[i].initial_state if a == 0 else windows[i][3][a - 1].copy())
                 for i in members]
        arrays = [windows[i][0] for i in members]
        runs = _finer_runs(finer, arrays, seg, reuse, [_touched_groups(designs[i], rows[i]) for i in members],
                           stats=False, keys=[keys[i] for i in members])
        cols = _kernel_columns(np.array([r[1] for r in runs], dtype=kernel.METRICS), np.array([r[2] for r in runs]))
        for k, i in enumerate(members):
            thick, rows_of, pen = arrays[k].bumps["thickness_m"], arrays[k].group_rows, runs[k][3]
            strain = {g: None if grp.is_linear else float((pen[rows_of[g]] / thick[rows_of[g]]).max())
                      for g, grp in designs[i].bumps.items()}
            here = (cols["iso_extremes"][k], cols["corner_extremes"][k], strain, cols["peak_g"][k],
                    bool(cols["diverged_at"][k] >= 0))
            fine[i] = here if i not in fine else fold_extremes(fine[i], here)
    for i in todo:
        _step_verdict(rows[i], *stretch_check_reason(designs[i], coarse[i], fine[i], rows[i]["substeps"]))
