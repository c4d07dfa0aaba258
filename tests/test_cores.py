"""Every core busy on a small sweep (issue 18 §4): the vibration runs of a chunk with cores to
spare go as tasks on the process's one pool, one run per task on the serial kernel, each
family's next round as soon as its own runs are done (:func:`batsusp.sweep.vibration._schedule`),
and give the rows of the rounds on one thread.

``python tests/test_cores.py --sweeps N`` runs the stress loop of
:func:`test_many_small_concurrent_task_sweeps` N times in one process (the long run reported in
docs/performance.md)."""

import subprocess
import sys
import threading
import time

import numba
import numpy as np
import pandas as pd
import pytest

from batsusp.model import kernel
from batsusp.model.design import stiffness_set_for
from batsusp.sweep import evaluate_designs, make_batch, plan_sweep, run_batch, vibration as vib

from conftest import TESTS

SMALL = TESTS / "data" / "sweep_small.yaml"
needs_two = pytest.mark.skipif(numba.config.NUMBA_NUM_THREADS < 2, reason="needs numba with 2 threads")


def _small():
    plan = plan_sweep(SMALL)
    return [plan.space.design(i) for i in range(len(plan.space))], [i for i in plan.inputs if i.kind == "vibration"]


def _rows(designs, inputs, threads):
    before = numba.get_num_threads()
    numba.set_num_threads(threads)
    try:
        return pd.DataFrame(evaluate_designs(designs, inputs))
    finally:
        numba.set_num_threads(before)


def _assert_same_rows(one, two):
    cols = [c for c in one.columns if not isinstance(one[c].iloc[0], np.ndarray)]
    pd.testing.assert_frame_equal(one[cols], two[cols], check_exact=True)
    for c in set(one.columns) - set(cols):
        assert all(np.array_equal(a, b, equal_nan=True) for a, b in zip(one[c], two[c])), c


@pytest.fixture()
def spied(monkeypatch):
    """Every kernel batch the vibration runs make: (stop elements of each run, serial or not, thread)."""
    calls = []
    real = vib.run_batch

    def spy(batch, inp, **kw):
        calls.append((tuple(sorted(int(n) for n in batch.n_bump)), kw.get("serial", False), threading.current_thread()))
        return real(batch, inp, **kw)

    monkeypatch.setattr(vib, "run_batch", spy)
    return calls


def test_serial_kernel_equals_the_parallel_one_bit_for_bit():
    """``sweep_batch(serial=True)`` (the same function compiled without ``parallel``) against the
    parallel kernel on 2 threads: every output of a batch of the small space's designs (stops
    engaging, probes, history, windows) equal exactly."""
    designs, [inp] = _small()
    designs = designs[:6]
    batch = make_batch(designs, [stiffness_set_for(d, inp.kind) for d in designs],
                       probes=[np.array([(0.1, 0.0, -0.2, 2, -1.0)], dtype=kernel.PROBE)] * len(designs))
    before = numba.get_num_threads()
    numba.set_num_threads(min(2, numba.config.NUMBA_NUM_THREADS))
    try:
        par = run_batch(batch, inp, keep_history=True, window=500)
    finally:
        numba.set_num_threads(before)
    ser = run_batch(batch, inp, keep_history=True, window=500, serial=True)
    assert par.metrics["stop_touched"].any() and (par.pen_max_m > 0).any()  # the contact branches run
    assert _same_outputs(par, ser)


def _same_outputs(a, b) -> bool:
    """Whether two :class:`batsusp.model.kernel.Outputs` are equal in every field (NaN equal to NaN)."""
    def same(x, y):
        if x.dtype.names:
            return x.dtype == y.dtype and all(same(x[f], y[f]) for f in x.dtype.names)
        return x.dtype == y.dtype and np.array_equal(x, y, equal_nan=x.dtype.kind == "f")
    return all(same(x, y) for x, y in zip(a, b))


def test_serial_kernel_never_starts_the_threading_layer():
    """In a fresh process, the serial kernel alone leaves numba's threading layer unlaunched
    (``numba.threading_layer()`` raises until a parallel kernel has run). A process before it
    runs the parallel kernel, so its machine code is in the on-disk cache: numba keys a cache
    index by the function's name and signature, not its options (numba issue 6845), and a
    serial dispatcher over the very same function would load that parallel code and launch the
    layer (this test fails so without :func:`batsusp.model.kernel._renamed`)."""
    code = """
import sys, numba, numpy as np
from batsusp.model.design import stiffness_set_for
from batsusp.sweep import make_batch, plan_sweep, run_batch
plan = plan_sweep(%r)
inp = [i for i in plan.inputs if i.kind == "vibration"][0]
designs = [plan.space.design(i) for i in range(2)]
r = run_batch(make_batch(designs, [stiffness_set_for(d, inp.kind) for d in designs]), inp, serial=sys.argv[1] == "serial")
assert np.isfinite(r.metrics["peak_z_g"]).all()
try:
    numba.threading_layer()
except ValueError:
    print("not launched")
else:
    print("launched", numba.threading_layer())
""" % str(SMALL)
    out = {}
    for how in ("parallel", "serial"):
        out[how] = subprocess.run([sys.executable, "-c", code, how], capture_output=True, text=True, timeout=600)
        assert out[how].returncode == 0, out[how].stderr
    assert out["parallel"].stdout.startswith("launched")
    assert out["serial"].stdout.strip() == "not launched"


@needs_two
def test_runs_as_tasks_give_the_rows_of_rounds(spied):
    """The small space's vibration input (several isolator designs, stop variants engaging in
    later rounds) on one thread and on two: the same runs (one per serial kernel call on the
    pool's threads on two, parallel batches on the caller's thread on one), equal rows in every
    column, ``vibration_reused`` included."""
    designs, inputs = _small()
    one = _rows(designs, inputs, 1)
    rounds = list(spied)
    spied.clear()
    two = _rows(designs, inputs, 2)
    tasks = list(spied)
    assert len(rounds) >= 2 and max(len(c[0]) for c in rounds) > 1  # batches of runs, in rounds
    assert not any(c[1] for c in rounds) and all(c[2] is threading.main_thread() for c in rounds)
    assert all(len(c[0]) == 1 and c[1] for c in tasks)  # a task per run, each on the serial kernel
    assert all(c[2].name.startswith("batsusp-task") for c in tasks)  # on the pool's threads
    assert sorted(n for c in rounds for n in c[0]) == sorted(n for c in tasks for n in c[0])  # the same runs
    assert one["vibration_reused"].any() and not one["vibration_reused"].all()
    _assert_same_rows(one, two)


@needs_two
def test_the_pool_is_one_and_its_threads_last(spied):
    """Two task sweeps in turn use the same pool and the same threads (none made per call)."""
    designs, inputs = _small()
    _rows(designs[:4], inputs, 2)
    first = {c[2] for c in spied}
    pool = vib._task_pool()
    spied.clear()
    _rows(designs[:4], inputs, 2)
    assert vib._task_pool() is pool
    assert {c[2] for c in spied} <= set(pool._threads) and first <= set(pool._threads)
    assert len(pool._threads) <= numba.config.NUMBA_NUM_THREADS


@needs_two
def test_a_family_goes_on_without_waiting_for_the_others():
    """:func:`batsusp.sweep.vibration._schedule` on two threads: family A's second run starts
    while family B's first, three times as long, is still running (rounds over every family
    would wait for it); the calls (the input's, then A's first run's statistics) are made on
    the caller's thread beside the runs, not after them; never more than two runs at once,
    every run a serial task on the pool, every call made once."""
    log, lock = [], threading.Lock()
    length = {"a1": 0.1, "a2": 0.3, "b1": 0.3}
    now = {"runs": 0, "most": 0}
    caller = threading.current_thread()

    def stats(name):
        def call():
            assert threading.current_thread() is caller
            log.append(("start", "stats " + name))
            time.sleep(0.05)
            log.append(("end", "stats " + name))
        return call

    def run(part, serial=False):
        [members] = part
        name = members[0]
        assert serial and threading.current_thread().name.startswith("batsusp-task")
        with lock:
            now["runs"] += 1
            now["most"] = max(now["most"], now["runs"])
            log.append(("start", name))
        time.sleep(length[name])
        with lock:
            log.append(("end", name))
            now["runs"] -= 1
        return (["a2"] if name == "a1" else []), ([stats(name)] if name == "a1" else [])

    before = numba.get_num_threads()
    numba.set_num_threads(2)
    try:
        vib._schedule([["a1"], ["b1"]], run, lambda members: [list(members)], {"a1": "A", "a2": "A", "b1": "B"},
                      [stats("input")])
    finally:
        numba.set_num_threads(before)
    assert log.index(("start", "a2")) < log.index(("end", "b1"))
    assert log.index(("end", "stats input")) < log.index(("end", "a1"))  # beside the first runs
    assert log.index(("end", "stats a1")) < log.index(("end", "b1"))  # beside the runs, not after them
    assert sorted(e for e in log if e[0] == "end") == [("end", n) for n in ("a1", "a2", "b1", "stats a1", "stats input")]
    assert now["most"] == 2


@needs_two
def test_a_failing_run_fails_the_schedule_after_the_others_finish():
    """An error in one task reaches the caller, and only once no other task of it is running."""
    log = []

    def run(part, serial=False):
        [[name]] = part
        if name == "bad":
            raise RuntimeError("boom")
        time.sleep(0.2)
        log.append(name)
        return [], []

    before = numba.get_num_threads()
    numba.set_num_threads(2)
    try:
        with pytest.raises(RuntimeError, match="boom"):
            vib._schedule([["bad"], ["good"]], run, lambda m: [list(m)], {"bad": 0, "good": 1})
    finally:
        numba.set_num_threads(before)
    assert log == ["good"]


def _stress(sweeps: int, threads: int = 4) -> int:
    """``sweeps`` task sweeps of the small space's vibration input (a fifth of its record, 9
    designs, 15 runs each), ``threads`` at a time from threads of their own, each with numba's 2 threads
    (so each schedules its runs as tasks on the one pool), while this thread keeps calling the
    parallel kernel on 2 threads; every result checked against the one-thread one. Returns the
    task sweeps done."""
    import dataclasses

    designs, [inp] = _small()
    inp = dataclasses.replace(inp, accel_m_s2=np.ascontiguousarray(inp.accel_m_s2[: inp.n // 5]))
    designs = designs[::4]
    ref = _rows(designs, [inp], 1)
    batch = make_batch(designs, [stiffness_set_for(d, inp.kind) for d in designs])
    ref_out = run_batch(batch, inp, serial=True)
    done, errors, lock = [0], [], threading.Lock()

    def worker():
        while not errors:
            with lock:
                if done[0] >= sweeps:
                    return
                done[0] += 1
            try:
                _assert_same_rows(ref, _rows(designs, [inp], 2))
            except Exception as exc:  # noqa: BLE001 - raised below, on the caller's thread
                errors.append(exc)

    ts = [threading.Thread(target=worker) for _ in range(threads)]
    for t in ts:
        t.start()
    numba.set_num_threads(2)
    while any(t.is_alive() for t in ts):
        assert _same_outputs(ref_out, run_batch(batch, inp))
    for t in ts:
        t.join()
    if errors:
        raise errors[0]
    return done[0]


@needs_two
def test_many_small_concurrent_task_sweeps():
    """Stress, in a process of its own (an abort fails this test instead of the test run): 24
    small task sweeps, 4 at once, beside a sweep on the parallel kernel, each from a thread of
    its own; every one equal to the one-thread rows, and the process exits cleanly."""
    out = subprocess.run([sys.executable, __file__, "--sweeps", "24"], capture_output=True, text=True, timeout=600,
                         cwd=TESTS)
    assert out.returncode == 0, out.stderr[-2000:]
    assert "24 sweeps" in out.stdout


if __name__ == "__main__":
    import argparse

    ap = argparse.ArgumentParser()
    ap.add_argument("--sweeps", type=int, default=200)
    args = ap.parse_args()
    t0 = time.perf_counter()
    n = _stress(args.sweeps)
    print(f"{n} sweeps, no abort, rows equal, {time.perf_counter() - t0:.1f} s")
