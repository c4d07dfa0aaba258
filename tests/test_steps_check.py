"""The step check's shortcuts held to the brute-force check they replace (docs/trust.md,
"Verdicts"; docs/performance.md, "The step check"): every checked row rerun alone, with all its
stops, over its whole record at STEP_CHECK_FACTOR × its substeps."""

import dataclasses

import numpy as np
import pytest

from batsusp import evaluate_designs, load_input
from batsusp.model.steps import STEP_CHECK_FACTOR, step_check_reason
from batsusp.sweep import plan_sweep, rows as sweep_rows, vibration as sweep_vibration
from batsusp.sweep.rows import record_view


@pytest.fixture(scope="module")
def stacked_designs():
    """Designs of configs/stacked.yaml whose finer runs share (3072–3079: the top and bottom
    stops vary and the typical shock touches only the X stops), designs the check refuses
    (515 and 595 under the typical shock, 3195 and 3255 under the severe one), and the
    stiff-stop designs of tests/test_verdicts.py (1e7 N/m checked and kept, 1e8 and 1e9 N/m
    refused under the severe shock)."""
    from test_verdicts import STIFF, stacked_e_with_linear_stops

    space = plan_sweep("stacked").space
    return ([space.design(i) for i in (*range(3072, 3080), 0, 515, 595, 3195, 3255)]
            + [stacked_e_with_linear_stops(k) for k in STIFF[1:4]])


def _brute_force(designs, rows, inp):
    """(step_check_diff, refused) of each checked row, each rerun alone at the finer step over
    its whole record (what check_steps did before its runs were shared)."""
    out = []
    for d, row in zip(designs, rows):
        if np.isnan(row["step_check_diff"]):
            out.append(None)
            continue
        [coarse] = evaluate_designs([d], [inp], step_check=False)
        [fine] = evaluate_designs([dataclasses.replace(d, substeps=STEP_CHECK_FACTOR * coarse["substeps"])], [inp],
                                  step_check=False)
        diff, why = step_check_reason(d, record_view(coarse), record_view(fine), coarse["substeps"], fine["feasible"],
                                      fine["reasons"])
        out.append((diff, why is not None))
    return out


@pytest.mark.parametrize("name,start", [("typical_shock", "touched"), ("severe_shock", "touched"),
                                        ("typical_shock", "none")])
def test_the_shared_step_check_equals_every_row_rerun_alone(stacked_designs, name, start, monkeypatch):
    """The finer runs shared across stop variants their probes prove untouched give every
    checked row the step_check_diff and verdict of its own whole-record rerun, bit for bit, with
    fewer kernel runs; and equal the check with nothing shared (reuse_vibration=False). Started
    with no stop group at all (``start`` none), the probes alone must find every group a run
    touches."""
    inp = load_input(name)
    if start == "none":
        monkeypatch.setattr(sweep_rows, "_touched_groups", lambda design, row: set())
    runs = []
    real = sweep_vibration.run_batch

    def counting(batch, seg, *args, resume=None, **kwargs):  # design-samples integrated
        runs.append(len(batch.arrays) * (seg.n - (0 if resume is None else int(resume[0][3]["samples_done"]))))
        return real(batch, seg, *args, resume=resume, **kwargs)

    monkeypatch.setattr(sweep_vibration, "run_batch", counting)
    shared = evaluate_designs(stacked_designs, [inp])
    n_shared, runs[:] = sum(runs), []
    alone = evaluate_designs(stacked_designs, [inp], reuse_vibration=False)
    n_alone = sum(runs)
    checked = [not np.isnan(r["step_check_diff"]) for r in shared]
    # alone, each checked row's record is integrated once (split at its first contact: one sample twice)
    assert sum(checked) >= 4 and sum(checked) * inp.n <= n_alone <= sum(checked) * (inp.n + 1)
    if start == "touched":  # started with its groups, a run is shared or alone: never run twice
        assert n_shared < n_alone if name == "typical_shock" else n_shared <= n_alone
    for a, b in zip(shared, alone):
        assert (a["feasible"], a["reasons"]) == (b["feasible"], b["reasons"])
        assert a["step_check_diff"] == b["step_check_diff"] or (np.isnan(a["step_check_diff"])
                                                                and np.isnan(b["step_check_diff"]))
    expected = _brute_force(stacked_designs, shared, inp)
    assert any(e is not None and e[1] for e in expected) and not all(e is None or e[1] for e in expected)
    for row, e in zip(shared, expected):
        if e is not None:
            assert row["step_check_diff"] == e[0]
            assert ("not converged in the step" in row["reasons"]) == e[1]


@pytest.mark.parametrize("windowed,snap_every", [(True, 0), (True, 7), (False, 7)])
def test_a_run_resumed_from_its_snapshot_at_the_same_step_is_the_whole_run(stacked_designs, windowed, snap_every):
    """The kernel's last snapshot before a stop is first touched, continued at the same
    substeps, gives the whole run's metrics, SRS and penetrations bit for bit, and with windows
    the whole run's windows from the one open at the snapshot on; the snapshot lies after the
    record's start on its cadence (window starts, or every ``snap_every`` windows' length + 3
    samples: mid-window), no stop is touched before it and one is before the next, and a run that
    never touches keeps its last. Snapshots do not change the run."""
    from batsusp.analysis.extremes import window_samples
    from batsusp.model.design import stiffness_set_for
    from batsusp.model.steps import plan_steps
    from batsusp.sweep.batch import make_batch, run_batch, snapshot

    inp = load_input("typical_shock")
    designs = stacked_designs[:9]
    sets = [stiffness_set_for(d, inp.kind) for d in designs]
    batch = make_batch(designs, sets)
    substeps = [plan_steps(d, a, inp.dt_s).substeps for d, a in zip(designs, batch.arrays)]
    batch = make_batch(designs, sets, arrays=batch.arrays, substeps=substeps)
    w = window_samples(inp.sample_rate_hz)
    window = w if windowed else 0
    every = snap_every * w + 3 if snap_every else w  # snapshots between window starts: 7 windows and 3 samples
    whole = run_batch(batch, inp, window=window, snap_every=every if snap_every else 0)
    plain = run_batch(batch, inp, window=window)
    assert whole.metrics.tobytes() == plain.metrics.tobytes() and np.array_equal(whole.win_met, plain.win_met)
    assert whole.metrics["stop_touched"].all()
    filled = []
    for k in range(len(designs)):
        snap = snapshot(whole, k)
        start = int(snap[3]["samples_done"])
        filled.append(int(snap[3]["window_filled"]))
        assert 0 < start < inp.n and start % every == 0 and filled[-1] == (start % window if window else start)
        one = make_batch([designs[k]], [sets[k]], arrays=[batch.arrays[k]], substeps=[substeps[k]])
        resumed = run_batch(one, inp, window=window, resume=[snap])
        assert resumed.metrics[0].tobytes() == whole.metrics[k].tobytes()
        assert np.array_equal(resumed.srs_peak_g[0], whole.srs_peak_g[k])
        assert np.array_equal(resumed.pen_max_m[0, : one.n_bump[0]], whole.pen_max_m[k, : batch.n_bump[k]])
        if window:
            nb, first = one.n_bump[0], start // window
            assert resumed.win_met.shape[1] == whole.win_met.shape[1] - first
            assert resumed.win_met[0].tobytes() == whole.win_met[k, first:].tobytes()
            assert np.array_equal(resumed.win_pen_m[0, :, :nb], whole.win_pen_m[k, first:, :nb])
            assert np.array_equal(resumed.win_state[0], whole.win_state[k, first:])
        before = run_batch(one, dataclasses.replace(inp, accel_m_s2=inp.accel_m_s2[:start]))
        after = run_batch(one, dataclasses.replace(inp, accel_m_s2=inp.accel_m_s2[:start + every + 1]))
        assert not before.metrics["stop_touched"][0] and after.metrics["stop_touched"][0]
    assert any(filled) == bool(snap_every)  # mid-window snapshots were resumed
    calm = run_batch(batch, dataclasses.replace(inp, accel_m_s2=0.01 * inp.accel_m_s2), window=window,
                     snap_every=every if snap_every else 0)
    assert not calm.metrics["stop_touched"].any()
    assert (calm.snap_carry["samples_done"] == (inp.n - 1) // every * every).all()
    one = make_batch(designs[:1], sets[:1], arrays=batch.arrays[:1], substeps=substeps[:1])
    late = run_batch(one, dataclasses.replace(inp, accel_m_s2=0.01 * inp.accel_m_s2), window=window,
                     resume=[snapshot(calm, 0)])  # its maxima lie before the snapshot: in its metrics or open window
    assert late.metrics[0].tobytes() == calm.metrics[0].tobytes()


@pytest.mark.parametrize("windowed", [True, False])
def test_snapshots_between_window_starts_are_the_same_in_interleaved_blocks(stacked_designs, windowed):
    """Three runs on two threads go in half-run blocks (:func:`batsusp.sweep.batch._interleaved`):
    the snapshots every ``snap_every`` samples, due across a block's boundary, and every other
    output are the one call's, bit for bit."""
    from batsusp.analysis.extremes import window_samples
    from batsusp.model.design import stiffness_set_for
    from batsusp.sweep.batch import make_batch, run_batch

    inp = load_input("typical_shock")
    designs = stacked_designs[:3]
    batch = make_batch(designs, [stiffness_set_for(d, inp.kind) for d in designs])
    w = window_samples(inp.sample_rate_hz)
    kwargs = {"window": w if windowed else 0, "snap_every": 7 * w + 3}
    one = run_batch(batch, inp, threads=1, **kwargs)
    many = run_batch(batch, inp, threads=2, **kwargs)
    for name in one._fields:
        assert getattr(one, name).tobytes() == getattr(many, name).tobytes(), name
    assert (one.snap_carry["samples_done"] > inp.n // 2).all()  # past the blocks' boundary: due there


def _space_sample(config, step):
    """Every ``step``-th design of ``config``'s space and its shock inputs."""
    plan = plan_sweep(config)
    return [plan.space.design(i) for i in range(0, len(plan.space), step)], [i for i in plan.inputs if i.kind == "shock"]


@pytest.mark.parametrize("config,step", [("stacked", 97), ("single", 53), ("stacked_standards", 5)])
def test_the_split_shock_check_is_the_whole_record_check(config, step, monkeypatch):
    """On the shipped shock inputs (a sample of each space: stacked.yaml, single.yaml, and
    stacked_standards.yaml under its three standard shocks), the check that reruns a shock's
    samples before its first contact once per isolator design and each design's rest from
    there gives every checked row the step_check_diff and verdict of its own whole-record
    rerun at the finer step, bit for bit (batched: shock runs share nothing), and it did split
    every checked row."""
    designs, inputs = _space_sample(config, step)
    split = []
    real = sweep_rows._split_runs
    monkeypatch.setattr(sweep_rows, "_split_runs", lambda finer, *a: split.append(len(finer)) or real(finer, *a))
    n_checked = 0
    for inp in inputs:
        rows = evaluate_designs(designs, [inp])
        idx = [i for i, r in enumerate(rows) if not np.isnan(r["step_check_diff"])]
        n_checked += len(idx)
        if not idx:
            continue
        coarse = evaluate_designs([designs[i] for i in idx], [inp], step_check=False)
        fine = evaluate_designs([dataclasses.replace(designs[i], substeps=STEP_CHECK_FACTOR * c["substeps"])
                                 for i, c in zip(idx, coarse)], [inp], step_check=False)
        for i, c, f in zip(idx, coarse, fine):
            diff, why = step_check_reason(designs[i], record_view(c), record_view(f), c["substeps"], f["feasible"],
                                          f["reasons"])
            assert rows[i]["step_check_diff"] == diff
            assert ("not converged in the step" in rows[i]["reasons"]) == (why is not None)
    assert n_checked and sum(split) == n_checked
