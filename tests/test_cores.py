"""Every core busy on a small sweep (issue 18 §4): the vibration runs of a chunk with cores to
spare go as tasks, one per run, each family's next round as soon as its own runs are done
(:func:`batsusp.sweep.vibration._schedule`), and give the rows of the rounds on one thread."""

import numba
import numpy as np
import pandas as pd
import pytest

from batsusp.sweep import evaluate_designs, plan_sweep, vibration as vib

from conftest import TESTS

SMALL = TESTS / "data" / "sweep_small.yaml"


@pytest.fixture()
def spied(monkeypatch):
    """Every kernel batch the vibration runs make: (designs in it, active groups of each)."""
    calls = []
    real = vib.run_batch

    def spy(batch, inp, **kw):
        calls.append(tuple(sorted(int(n) for n in batch.n_bump)))
        return real(batch, inp, **kw)

    monkeypatch.setattr(vib, "run_batch", spy)
    return calls


def _rows(designs, inputs, threads):
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        return pd.DataFrame(evaluate_designs(designs, inputs))
    finally:
        numba.set_num_threads(before)


def test_runs_as_tasks_give_the_rows_of_rounds(spied):
    """The small space's vibration input (several isolator designs, stop variants engaging in
    later rounds) on one thread and on two: the same runs (one per kernel call on two threads,
    batched on one), equal rows in every column, ``vibration_reused`` included."""
    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs numba with 2 threads")
    plan = plan_sweep(SMALL)
    designs = [plan.space.design(i) for i in range(len(plan.space))]
    inputs = [i for i in plan.inputs if i.kind == "vibration"]
    one = _rows(designs, inputs, 1)
    rounds = list(spied)
    spied.clear()
    two = _rows(designs, inputs, 2)
    tasks = list(spied)
    assert len(rounds) >= 2 and max(len(c) for c in rounds) > 1  # batches of runs, in rounds
    assert all(len(c) == 1 for c in tasks)  # a task per run
    assert sorted(n for c in rounds for n in c) == sorted(n for c in tasks for n in c)  # the same runs
    assert one["vibration_reused"].any() and not one["vibration_reused"].all()
    cols = [c for c in one.columns if not isinstance(one[c].iloc[0], np.ndarray)]
    pd.testing.assert_frame_equal(one[cols], two[cols], check_exact=True)
    for c in set(one.columns) - set(cols):
        assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(one[c], two[c]))


def test_a_family_goes_on_without_waiting_for_the_others():
    """:func:`batsusp.sweep.vibration._schedule` on two threads: family A's second run starts
    while family B's first, twice as long, is still running (rounds over every family would
    wait for it), and each family's runs of a round are grouped together."""
    import threading
    import time

    if numba.config.NUMBA_NUM_THREADS < 2:
        pytest.skip("needs numba with 2 threads")
    log, lock = [], threading.Lock()
    length = {"a1": 0.1, "a2": 0.1, "b1": 0.3}

    def run(part):
        [members] = part
        name = members[0]
        with lock:
            log.append(("start", name))
        time.sleep(length[name])
        with lock:
            log.append(("end", name))
        return ["a2"] if name == "a1" else []

    before = numba.get_num_threads()
    numba.set_num_threads(2)
    try:
        vib._schedule([["a1"], ["b1"]], run, lambda members: [list(members)], {"a1": "A", "a2": "A", "b1": "B"})
    finally:
        numba.set_num_threads(before)
    assert log.index(("start", "a2")) < log.index(("end", "b1"))
    assert sorted(e for e in log if e[0] == "end") == [("end", "a1"), ("end", "a2"), ("end", "b1")]
