"""Vibration inputs with as few long runs as the physics allows, exactly.

Bump stops exert no force until engaged (docs/model.md §7), so each distinct isolator/damping
design is simulated once without stops, with probes at every stop element of its variants; a
variant whose stops the probes prove untouched (over every state the integrator evaluated)
reuses that run exactly, the others are simulated in full. An isolator design with one variant
only runs once, with its stops: there is nothing to share.
"""

from __future__ import annotations

import dataclasses
from collections import Counter
from concurrent.futures import ThreadPoolExecutor

import numba
import numpy as np

from ..analysis import signals as analysis
from ..analysis.frequency import input_spectrum, record_statistics
from ..inputs.records import TrayInput
from ..model import geometry, kernel
from .batch import make_batch, run_batch, snapshot

#: the cells' resonance, where the sweep reports the isolation (dB per axis)
ISOLATION_HZ = 35.0
#: designs per vibration batch (each keeps a (n, 3) history for the PSD)
VIB_BATCH = 16


def vibration_results(designs, sets, inp, substeps, reuse, keys, full, window: int = 0, active=None,
                      stats: bool = True, resume=None):
    """Vibration metrics with as few 60-s runs as the physics allows (exact).

    Bump stops exert no force until engaged, so a design's run equals a run with only the stop
    groups that engage, as long as probes prove the others never reach their engage distance
    over every state the integrator evaluates. Variants start with no active groups and share
    one run per (isolator design, active groups); a variant whose probes show another group
    engaging adds it and runs again with its new peers. Without ``reuse`` every design is
    simulated with all its stops. ``full[i]`` is design i's compiled arrays, ``substeps[i]`` its
    RK4 steps per sample (runs are shared only at equal substeps, so sharing stays exact).
    ``window`` > 0 keeps the metrics per window of that many samples. ``active[i]``: the stop
    groups design i's shared run starts with (default none; a group its run is known to touch
    saves a round; any set is exact, the probes add what it misses). ``stats`` False leaves
    ``isolation_35hz_db`` and ``stats`` None (the step check's reruns of a shock or a stretch).
    ``resume[i]``: a snapshot design i's run continues from (:func:`batsusp.sweep.batch.run_batch`;
    all at one sample, and designs whose runs share must have equal snapshots: a part of ``keys``).

    Returns per design ``(arrays, metrics, srs, pen_max, isolation_35hz_db, shared, stats,
    windows)``, ``stats`` the record's :func:`batsusp.analysis.frequency.record_statistics` (the
    expected peak over the input's full test) and ``isolation_db`` {Hz: (3,) dB} at the
    requirements' frequencies; ``windows`` None, or ``(win_met, win_pen_m, win_state, snapshot)`` (the
    design's kernel windows, its stop elements' penetrations in the order of its own arrays, and
    :func:`batsusp.sweep.batch.snapshot` of its run).
    """
    n = len(designs)
    results = [None] * n
    iso_hz = sorted({d.requirements.isolation_hz for d in designs
                     if d.requirements is not None and d.requirements.needs_isolation})
    spectrum = input_spectrum(inp)
    duration_s = inp.duration_s if spectrum is None else spectrum.duration_s
    sine = spectrum is not None and spectrum.kind == "sine"
    excited = np.abs(inp.accel_m_s2).max(axis=0) > 0
    if not reuse:
        active = [set(d.bumps) for d in designs]
    else:
        active = [set() if active is None else set(active[i]) & set(d.bumps) for i, d in enumerate(designs)]
        peers = Counter((keys[i][0], substeps[i]) for i in range(n))
        for i, d in enumerate(designs):  # a run no other design shares starts with all its stops: a
            if peers[keys[i][0], substeps[i]] == 1:  # run without them would run again once they engage
                active[i] = set(d.bumps)

    def runs_of(members) -> list:
        """The runs of ``members`` (all of one family, or all): one per (isolator design,
        substeps, active groups), the unit a run is shared by."""
        groups: dict = {}
        for i in members:
            key = (keys[i][0], substeps[i], tuple((g, keys[i][1][g]) for g in sorted(active[i])))
            groups.setdefault(key, []).append(i)
        return list(groups.values())

    def run(part) -> list:
        """Simulate the runs ``part`` as one batch, fill ``results`` of the members they
        settle; returns the members whose probes show another group engaging (to run again)."""
        still = []
        reps, probes, maps = [], [], []
        for members in part:
            d0 = designs[members[0]]
            reps.append(dataclasses.replace(d0, bumps={g: b for g, b in d0.bumps.items() if g in active[members[0]]}))
            index: dict = {}
            rows, member_map = [], []
            for m in members:
                arr = full[m]
                idle = [j for j, (face, _) in enumerate(arr.bump_labels) if _group_of(face) not in active[m]]
                idx = []
                for j in idle:
                    b = arr.bumps[j]
                    k = (b["x_m"], b["y_m"], b["z_m"], b["axis"], b["sigma"])  # a kernel.PROBE record
                    if k not in index:
                        index[k] = len(rows)
                        rows.append(k)
                    idx.append(index[k])
                member_map.append((np.array(idx, dtype=int), arr.bumps["engage_m"][idle],
                                   [_group_of(arr.bump_labels[j][0]) for j in idle]))
            probes.append(np.array(rows, dtype=kernel.PROBE))
            maps.append(member_map)
        batch = make_batch(reps, [sets[members[0]] for members in part], probes=probes,
                           substeps=[substeps[members[0]] for members in part])
        r = run_batch(batch, inp, keep_history=stats, window=window,
                      resume=None if resume is None else [resume[members[0]] for members in part])
        settled: dict = {}  # run k: the members it settles
        for k, members in enumerate(part):
            for m, (idx, eng, groups_of) in zip(members, maps[k]):
                reach = r.probe_max_m[k, idx] if idx.size else np.zeros(0)
                newly = {g for g, hit in zip(groups_of, reach > eng) if hit}
                if newly:
                    active[m] |= newly
                    still.append(m)
                else:
                    settled.setdefault(k, []).append(m)
        post = _run_statistics(r.hist_g, list(settled), inp, iso_hz, duration_s, sine, excited) if stats else {}
        for k, members in settled.items():
            iso_db, st = post.get(k, (None, None))
            labels = batch.arrays[k].bump_labels
            rep_pen = dict(zip(labels, r.pen_max_m[k, : batch.n_bump[k]]))
            rep_col = {label: j for j, label in enumerate(labels)}
            for m in members:
                pen = np.array([rep_pen.get(label, 0.0) for label in full[m].bump_labels])
                shared = len(part[k]) > 1 or active[m] != set(designs[m].bumps)
                win = None
                if window > 0:  # an element of a group the shared run left out never touched: 0
                    wp = np.zeros((r.win_met.shape[1], len(full[m].bump_labels)))
                    for j, label in enumerate(full[m].bump_labels):
                        if label in rep_col:
                            wp[:, j] = r.win_pen_m[k, :, rep_col[label]]
                    win = (r.win_met[k], wp, r.win_state[k], snapshot(r, k))
                results[m] = (full[m], r.metrics[k], r.srs_peak_g[k], pen, iso_db, shared, st, win)
        return still

    _schedule(runs_of(range(n)), run, runs_of)
    return results


def _schedule(first: list, run, runs_of) -> None:
    """Run ``first`` (lists of members) and what they lead to: ``run(part)`` simulates a list
    of runs and returns the members to run again, ``runs_of(members)`` groups those into runs;
    in rounds, :data:`VIB_BATCH` runs a batch, each batch one kernel call over numba's threads.

    A round of fewer runs than would fill the threads evenly (three on two cores) still keeps
    every core busy: :func:`batsusp.sweep.batch.run_batch` interleaves their blocks. Running each
    run as a task on a thread of its own was tried twice and withdrawn twice (it aborted the
    process: docs/performance.md, "Small sweeps on several cores")."""
    todo = first
    while todo:
        still = []
        for start in range(0, len(todo), VIB_BATCH):
            still += run(todo[start:start + VIB_BATCH])
        todo = runs_of(still)


def _run_statistics(hist_g, runs: list, inp: TrayInput, iso_hz, duration_s, sine: bool, excited) -> dict:
    """Per run k of ``runs``, ``(isolation_35hz_db, stats)`` from its history ``hist_g[k]``
    (g): one response PSD for the 35-Hz isolation and every requirement's frequency
    (:func:`_record_stats`). The PSDs and RMS are numpy's work, which releases the GIL, so the
    runs' and the input's are made at once on as many threads as numba has (the cores the
    runs had): after a few long runs they would otherwise leave all but one core idle."""
    if not runs:
        return {}
    fs = inp.sample_rate_hz

    def response(k):
        return analysis.psd(hist_g[k], fs)[1], record_statistics(hist_g[k], fs, duration_s)

    threads = min(numba.get_num_threads(), len(runs) + 1)
    if threads <= 1:
        (f_in, p_in), done = _input_psd(inp), [response(k) for k in runs]
    else:
        with ThreadPoolExecutor(threads, thread_name_prefix="batsusp-stats") as pool:
            first = pool.submit(_input_psd, inp)
            done = list(pool.map(response, runs))
            f_in, p_in = first.result()
    out = {}
    for k, (p_out, rs) in zip(runs, done):
        with np.errstate(divide="ignore", invalid="ignore"):  # an axis the input leaves still: NaN
            iso_db = np.where(excited, analysis.isolation_from_psd(ISOLATION_HZ, f_in, p_in, p_out).db, np.nan)
        out[k] = iso_db, _record_stats(hist_g[k], inp, f_in, p_in, p_out, iso_hz, duration_s, sine, rs, excited)
    return out


def _record_stats(hist_g, inp: TrayInput, f_hz, p_in, p_out, iso_hz, duration_s, sine: bool, rs=None,
                  excited=None) -> dict:
    """RMS and expected peak of one response record (NaN for a sine, which has no Gaussian
    peaks to extrapolate), and its isolation at each of ``iso_hz`` (NaN on the axes the input
    does not excite) from the input's and the record's PSDs ``p_in``, ``p_out`` on ``f_hz``;
    ``rs``: the record's :func:`batsusp.analysis.frequency.record_statistics` when made already,
    ``excited``: the input's axes that move when known."""
    out = record_statistics(hist_g, inp.sample_rate_hz, duration_s) if rs is None else dict(rs)
    if sine:
        out = {k: np.full(3, np.nan) for k in out}
    if excited is None:
        excited = np.abs(inp.accel_m_s2).max(axis=0) > 0
    out["isolation_db"] = {}
    for f in iso_hz:
        with np.errstate(divide="ignore", invalid="ignore"):
            db = analysis.isolation_from_psd(f, f_hz, p_in, p_out).db
        out["isolation_db"][f] = np.where(excited, db, np.nan)
    return out


_INPUT_PSDS: dict = {}


def _input_psd(inp: TrayInput):
    """The input's PSD (every chunk of a sweep divides by the same one), memoised on its array."""
    key = id(inp.accel_m_s2)
    hit = _INPUT_PSDS.get(key)
    if hit is None or hit[0] is not inp.accel_m_s2:
        if len(_INPUT_PSDS) > 8:
            _INPUT_PSDS.clear()
        hit = _INPUT_PSDS[key] = (inp.accel_m_s2, analysis.psd(inp.accel_g, inp.sample_rate_hz))
    return hit[1]


_FACE_GROUP = {f: g for g, faces in geometry.GROUP_FACES.items() for f in faces}


def _group_of(face: str) -> str:
    return _FACE_GROUP[face]
