"""Batches: several designs' compiled arrays padded into one structure-of-arrays kernel call.

:func:`make_batch` pads; :func:`run_batch` integrates a batch under one input with every sweep
metric fused in (:func:`batsusp.model.kernel.sweep_batch`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numba
import numpy as np

from ..analysis import signals as analysis
from ..core.errors import BatsuspError
from ..inputs.records import TrayInput
from ..model import kernel
from ..model.design import Design, compile_design

#: the sweep's SRS: 1–200 Hz at 1/12 octave, Q = 10 (its frequencies are in every chunk's metadata)
SRS_F_MIN_HZ, SRS_F_MAX_HZ, SRS_PER_OCTAVE, SRS_Q = 1.0, 200.0, 12, 10.0


@dataclass
class Batch:
    """Several designs' kernel bundles padded into one :class:`batsusp.model.kernel.Designs`."""

    designs: kernel.Designs
    arrays: list  # DesignArrays per design

    @property
    def n_bump(self) -> np.ndarray:
        return self.designs.n_bump


def _padded(per_design: list, dtype, shape=()) -> tuple[np.ndarray, np.ndarray]:
    """``(padded, counts)``: arrays of rows stacked into (n, max(longest, 1), *shape), zeros past
    each design's own rows (at least one row, so every design's slice exists)."""
    counts = np.array([a.shape[0] for a in per_design], dtype=np.int64)
    out = np.zeros((len(per_design), max(int(counts.max(initial=0)), 1), *shape), dtype)
    for i, a in enumerate(per_design):
        out[i, :a.shape[0]] = a
    return out, counts


def make_batch(designs: list[Design], stiffness_sets: list[str], probes=None, arrays=None, substeps=None) -> Batch:
    """Pad the compiled bundles of ``designs`` into one batch; ``probes[d]``: design d's
    :data:`batsusp.model.kernel.PROBE` array (none by default).

    ``arrays``: the designs' :func:`compile_design` results when the caller has them already;
    ``substeps``: RK4 steps per sample per design (default 1; :func:`batsusp.model.steps.plan_steps`).
    """
    if arrays is None:
        arrays = [compile_design(d, s) for d, s in zip(designs, stiffness_sets)]
    n = len(designs)
    x0 = np.zeros((n, 12))
    for i, d in enumerate(designs):
        if d.initial_state is not None:
            x0[i] = d.initial_state
    iso_pos, n_iso = _padded([a.iso_pos_m for a in arrays], float, (3,))
    bumps, n_bump = _padded([a.bumps for a in arrays], kernel.BUMP)
    probe, n_probe = _padded(probes or [np.zeros(0, kernel.PROBE)] * n, kernel.PROBE)
    return Batch(kernel.Designs(
        substeps=np.ones(n, dtype=np.int64) if substeps is None else np.asarray(substeps, dtype=np.int64),
        x0=x0, body=np.array([a.body for a in arrays], dtype=kernel.BODY),
        isolators=np.array([a.isolators for a in arrays], dtype=kernel.ISOLATOR),
        iso_pos_m=iso_pos, n_iso=n_iso, bumps=bumps, n_bump=n_bump, probes=probe, n_probe=n_probe), arrays)


def srs_setup(sample_rate_hz: float):
    freqs = analysis.srs_freqs(SRS_F_MIN_HZ, SRS_F_MAX_HZ, SRS_PER_OCTAVE)
    if freqs.max() > sample_rate_hz / 10 * (1 + 1e-12):
        raise BatsuspError(f"sweep: the SRS reaches {freqs.max():g} Hz, above a tenth of the input's "
                           f"{sample_rate_hz:g} Hz sample rate; resample the input to ≥ {10 * freqs.max():g} Hz")
    return freqs, analysis.srs_filter_bank(freqs, sample_rate_hz, SRS_Q), int(np.ceil(sample_rate_hz / freqs.min()))


def run_batch(batch: Batch, inp: TrayInput, keep_history: bool = False, window: int = 0,
              resume: list | None = None, threads: int | None = None, snap_every: int = 0) -> kernel.Outputs:
    """Integrate a batch under one input with every metric fused (:func:`kernel.sweep_batch`);
    entry d of each output is design d's. ``window`` > 0 keeps the metrics per window of that
    many samples (``win_met``, ``win_pen_m``: :class:`batsusp.analysis.extremes.Exposure`);
    ``snap_every`` > 0 keeps the run's snapshot (:func:`snapshot`) every that many samples
    until a stop is touched, ≤ 0 at each window's start.

    ``resume``: per design a run's snapshot (:func:`snapshot` of an earlier run of it, all at
    one sample s): each design continues that run from sample s instead of starting at 0 (its
    outputs are those of the whole record; windows, probes and history cover samples s on,
    the first window the one open at s). ``window`` is then the earlier run's own, or 0.

    ``threads``: the numba threads the kernel calls are planned for (default
    ``numba.get_num_threads()``). A batch of a few runs that do not divide evenly over them (three
    long vibration runs on two cores) runs in blocks, interleaved so that every call keeps every
    thread busy (:func:`_interleaved`); a run continued block by block is the run in one call, bit
    for bit (:func:`batsusp.model.kernel.sweep_batch`), so the outputs do not depend on ``threads``.
    """
    freqs, coef, n_pad = srs_setup(inp.sample_rate_hz)
    d = batch.designs
    start = 0 if resume is None else int(resume[0][3]["samples_done"])
    filled = 0 if resume is None else max(int(snap[3]["window_filled"]) for snap in resume)
    if window > 0 and filled >= window:
        raise ValueError(f"run_batch: a snapshot {filled} samples into its window resumed with windows of {window}")
    u = inp.accel_m_s2[start:]
    n_win = -(-(filled + u.shape[0]) // window) if window > 0 else 0
    out = kernel.Outputs.empty(d.x0.shape[0], freqs.size, d.bumps.shape[1], d.probes.shape[1],
                               u.shape[0] if keep_history else 0, n_win)
    if resume is not None:  # a call over no sample initialises every output, then the snapshots load
        kernel.sweep_batch(u[:1], inp.dt_s, coef, n_pad, d, out, window, True, False)
        for k, (x, w, xb, carry, met, open_win) in enumerate(resume):
            if int(carry["samples_done"]) != start:
                raise ValueError("run_batch: resume snapshots start at different samples")
            out.state[k], out.srs_w[k], out.srs_q[k], out.carry[k], out.metrics[k] = x, w, xb, carry, met
            out.open_win[k] = open_win  # its penetrations stay 0: no stop was touched before a snapshot
    _integrate(u, inp.dt_s, coef, n_pad, d, out, window, resume is None, True, threads, snap_every)
    return out


def _integrate(u, dt, coef, n_pad, designs, out, window, first, last, threads, snap_every: int = 0) -> None:
    """:func:`batsusp.model.kernel.sweep_batch` over ``u`` (a block of the input, as it documents
    ``first`` and ``last``), in one call or, for a few runs that do not divide evenly over the
    ``threads`` (None: numba's), in the interleaved calls of :func:`_interleaved`."""
    n = designs.x0.shape[0]
    n_samples = u.shape[0] if last else u.shape[0] - 1
    calls = _interleaved(n, n_samples, numba.get_num_threads() if threads is None else threads)
    if calls is None:
        kernel.sweep_batch(u, dt, coef, n_pad, designs, out, window, first, last, snap_every=snap_every)
        return
    blocks = np.zeros(n, kernel.BLOCK)
    windows_before = out.carry["windows_closed"].copy()  # this block's windows start at row 0
    for call in calls:
        for r, lo, hi in call:
            ends = last and hi == n_samples
            blocks[r] = (lo, hi if ends else hi + 1, first and lo == 0, ends,
                         out.carry[r]["windows_closed"] - windows_before[r])
        kernel.sweep_batch(u, dt, coef, n_pad, designs, out, window, blocks=blocks, run=[r for r, _, _ in call],
                           snap_every=snap_every)


def _interleaved(n_runs: int, n_samples: int, threads: int) -> list | None:
    """The kernel calls that keep ``threads`` threads busy over ``n_runs`` runs of ``n_samples``
    samples each, or None when one call over them all does as well.

    One call gives each thread a run, so 3 runs on 2 threads take two runs' time where 1.5 would
    do. Each run is cut into ``threads / gcd(n_runs, threads)`` blocks instead, and each call
    advances by one block the ``threads`` runs with the most blocks left: 3 runs on 2 threads
    make three calls of two half runs, 1.5 runs' time. Returns per call a list of ``(run, lo,
    hi)``, samples ``lo`` to ``hi`` of that run; a run's blocks come in order. One call is kept
    when the runs divide evenly over the threads, are no more than them, or are many (four
    per thread or more: the last round's idle share is small, and fewer calls cost less).
    """
    if threads <= 1 or n_runs <= threads or n_runs % threads == 0 or n_runs >= 4 * threads:
        return None
    parts = threads // math.gcd(n_runs, threads)
    if n_samples < 2 * parts:
        return None
    cuts = [n_samples * p // parts for p in range(parts + 1)]
    done = [0] * n_runs
    calls = []
    while min(done) < parts:
        pick = sorted((r for r in range(n_runs) if done[r] < parts), key=lambda r: (done[r], r))[:threads]
        calls.append([(r, cuts[done[r]], cuts[done[r] + 1]) for r in pick])
        for r in pick:
            done[r] += 1
    return calls


def snapshot(out: kernel.Outputs, k: int) -> tuple:
    """Design k's snapshot in ``out`` (:class:`batsusp.model.kernel.Outputs`, ``snap_*``): the
    carry at the last snapshot (:func:`run_batch`'s ``snap_every``) before its run first
    touched a stop, what :func:`run_batch`'s ``resume`` continues from (copies: ``out`` may
    be dropped)."""
    return (out.snap_state[k].copy(), out.snap_srs_w[k].copy(), out.snap_srs_q[k].copy(), out.snap_carry[k].copy(),
            out.snap_met[k].copy(), out.snap_open_win[k].copy())


def stream_batch(batch: Batch, blocks, sample_rate_hz: float, threads: int | None = None) -> kernel.Outputs:
    """:func:`run_batch` over an input given as consecutive blocks ((n_i, 3) m/s² arrays, e.g.
    :func:`batsusp.inputs.standards.exposure_blocks`): the state, the metrics and the SRS are carried
    from block to block (:func:`batsusp.model.kernel.sweep_batch`'s ``first``/``last``), so memory is
    that of one block whatever the duration, and the outputs equal, bit for bit, those of
    :func:`run_batch` on the blocks joined (tests/test_long_tests.py). No history is kept.
    ``threads`` as :func:`run_batch`'s: a few runs interleave within each block."""
    freqs, coef, n_pad = srs_setup(sample_rate_hz)
    d = batch.designs
    out = kernel.Outputs.empty(d.x0.shape[0], freqs.size, d.bumps.shape[1], d.probes.shape[1], 0)
    dt = 1.0 / sample_rate_hz
    it = iter(blocks)
    prev, first = next(it), True
    for blk in it:  # each block but the last carries the next one's first sample (the step after its last)
        _integrate(np.vstack([prev, blk[:1]]), dt, coef, n_pad, d, out, 0, first, False, threads)
        prev, first = blk, False
    _integrate(np.ascontiguousarray(prev), dt, coef, n_pad, d, out, 0, first, True, threads)
    return out
