"""Every core busy on a small sweep (issue 18): ``python benchmarks/cores.py [--length-s S] [--designs N] [--log]``.

``benchmarks/configs/long3.yaml`` (three designs under one long MIL-STD-810H CWV record in the
time domain; ``--designs 2`` keeps the first two damping values, ``--length-s`` sets the record)
swept by :func:`batsusp.run_sweep` on 1 worker and on 2, alternating, best of ``--repeats``, in
one process, compile excluded (a short warm-up sweep first). One chunk: with fewer chunks than
workers the chunk takes the idle cores (:class:`batsusp.sweep.LocalExecutor`); each design,
alone with its isolators, runs once with its stops (:func:`batsusp.sweep.vibration.vibration_results`),
the three runs in interleaved blocks that keep both threads busy (:func:`batsusp.sweep.batch.run_batch`),
then their PSDs and RMS on both threads at once.
The rows of 1 and 2 workers are compared (equal in every column), and the process CPU time of
each sweep is kept beside its wall time (on a shared machine the CPU a job gets can be the same
whatever its thread count: then only the CPU column says whether the second worker added
work). Then the ceiling: the kernel alone on two designs in one batch on 1 and 2 threads
(perfectly parallel work: what the machine gives a second core at the time). ``--log`` also
logs one sweep on each worker count: every vibration kernel call and every PSD with its
thread, start, end and thread CPU time. Prints the table with the load average (1 min) before
and after each case; writes ``benchmarks/results_cores.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import machine  # noqa: E402

from batsusp.sweep import read_results, run_sweep  # noqa: E402

CONFIG = ROOT / "benchmarks" / "configs" / "long3.yaml"


def _config(tmp: Path, length_s: float, designs: int) -> Path:
    data = yaml.safe_load(CONFIG.read_text())
    data["inputs"][0]["length_s"] = length_s
    data["sweep"]["damping.zeta_low"] = data["sweep"]["damping.zeta_low"][:designs]
    path = tmp / f"long-{length_s:g}-{designs}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _ceiling(tmp: Path, repeats: int) -> dict:
    """What the machine gives a second core now: the kernel alone on two of the designs in one
    batch (20 s of the record, each design one thread), on 1 thread and on 2, alternating, best
    of ``repeats``: perfectly parallel work, so its ratio is the most any sweep can scale by."""
    import numba

    from batsusp.model.design import stiffness_set_for
    from batsusp.sweep import make_batch, plan_sweep, run_batch

    plan = plan_sweep(_config(tmp, 20.0, 2))
    inp, designs = plan.inputs[0], plan.space.designs(0, 2)
    batch = make_batch(designs, [stiffness_set_for(d, inp.kind) for d in designs])
    times = {1: [], 2: []}
    before = numba.get_num_threads()
    try:
        for _ in range(repeats):
            for w in (1, 2):
                numba.set_num_threads(w)
                t0 = time.perf_counter()
                run_batch(batch, inp)
                times[w].append(time.perf_counter() - t0)
    finally:
        numba.set_num_threads(before)
    return {"seconds_1_thread": min(times[1]), "seconds_2_threads": min(times[2]), "runs_s": times,
            "speedup": min(times[1]) / min(times[2])}


def _log(cfg: Path, tmp: Path) -> dict:
    """One sweep of ``cfg`` on 1 worker and on 2 with every vibration kernel call and every PSD
    logged: (thread, start and end s from the sweep's start, CPU s of the thread meanwhile)."""
    import threading

    from batsusp.sweep import vibration

    events = []
    t0 = [0.0]

    def logged(what, func):
        def call(*args, **kw):
            start, cpu = time.perf_counter(), time.thread_time()
            out = func(*args, **kw)
            events.append({"what": what, "thread": threading.current_thread().name, "start_s": start - t0[0],
                           "end_s": time.perf_counter() - t0[0], "cpu_s": time.thread_time() - cpu})
            return out
        return call

    real = vibration.run_batch, vibration.analysis.psd
    vibration.run_batch, vibration.analysis.psd = logged("kernel", real[0]), logged("psd", real[1])
    out = {}
    try:
        for w in (1, 2):
            events.clear()
            t0[0], c0 = time.perf_counter(), time.process_time()
            run_sweep(cfg, tmp / f"log-{w}", workers=w)
            out[w] = {"wall_s": time.perf_counter() - t0[0], "cpu_s": time.process_time() - c0,
                      "events": sorted(events, key=lambda e: e["start_s"])}
    finally:
        vibration.run_batch, vibration.analysis.psd = real
    return out


def _same(x, y) -> bool:
    if isinstance(x, np.ndarray) or isinstance(y, np.ndarray):
        x, y = np.asarray(x), np.asarray(y)
        return np.array_equal(x, y, equal_nan=x.dtype.kind == "f" and y.dtype.kind == "f")
    return x == y or (x != x and y != y) or (x is None and y is None)


def _same_rows(a: Path, b: Path) -> bool:
    """Whether two datasets hold equal rows in every column (NaN equal to NaN)."""
    ra, rb = (read_results(p).sort_values(["design_id", "input"]).reset_index(drop=True) for p in (a, b))
    return list(ra.columns) == list(rb.columns) and all(_same(x, y) for c in ra.columns for x, y in zip(ra[c], rb[c]))


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--length-s", type=float, default=300.0)
    ap.add_argument("--designs", type=int, nargs="+", default=[3, 2])
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--log", action="store_true", help="also log one sweep's kernel calls and PSDs per thread")
    args = ap.parse_args(argv)
    res = {"machine": machine(), "config": str(CONFIG.relative_to(ROOT)), "length_s": args.length_s, "cases": []}
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        run_sweep(_config(tmp, 2.0, 1), tmp / "warm", workers=1)  # compile or load the caches
        run_sweep(_config(tmp, 2.0, 2), tmp / "warm2", workers=2)
        for n in args.designs:
            cfg = _config(tmp, args.length_s, n)
            times, cpu = {1: [], 2: []}, {1: [], 2: []}
            load = [os.getloadavg()[0]]
            for r in range(args.repeats):
                for w in (1, 2):
                    t0, c0 = time.perf_counter(), time.process_time()
                    run_sweep(cfg, tmp / f"out-{n}-{w}-{r}", workers=w)
                    times[w].append(time.perf_counter() - t0)
                    cpu[w].append(time.process_time() - c0)
            load.append(os.getloadavg()[0])
            case = {"designs": n, "seconds_1_worker": min(times[1]), "seconds_2_workers": min(times[2]),
                    "runs_s": times, "cpu_s": cpu, "speedup": min(times[1]) / min(times[2]),
                    "load_average_1min": {"start": load[0], "end": load[1]},
                    "rows_equal": _same_rows(tmp / f"out-{n}-1-0", tmp / f"out-{n}-2-0")}
            res["cases"].append(case)
        res["ceiling"] = _ceiling(tmp, args.repeats)
        if args.log:
            res["log"] = _log(_config(tmp, args.length_s, args.designs[0]), tmp)
    (ROOT / "benchmarks" / "results_cores.json").write_text(json.dumps(res, indent=1))
    print(f"{res['machine']}; a {args.length_s:g}-s record, best of {args.repeats}")
    print(f"{'designs':>7s} {'1 worker (s)':>13s} {'2 workers (s)':>14s} {'speedup':>8s} {'CPU 1 / 2 (s)':>14s} "
          f"{'load':>11s} {'rows equal':>10s}")
    for c in res["cases"]:
        ld = c["load_average_1min"]
        print(f"{c['designs']:7d} {c['seconds_1_worker']:13.2f} {c['seconds_2_workers']:14.2f} {c['speedup']:7.2f}× "
              f"{min(c['cpu_s'][1]):6.2f} / {min(c['cpu_s'][2]):<6.2f} {ld['start']:5.2f}–{ld['end']:<5.2f} "
              f"{str(c['rows_equal']):>10s}")
    c = res["ceiling"]
    print(f"ceiling: the kernel alone, 2 designs in one batch, 1 thread {c['seconds_1_thread']:.2f} s, "
          f"2 threads {c['seconds_2_threads']:.2f} s: {c['speedup']:.2f}× (what this machine gives a second core now)")
    for w, lg in res.get("log", {}).items():
        print(f"log, {res['cases'][0]['designs']} designs on {w} worker(s): {lg['wall_s']:.2f} s, {lg['cpu_s']:.2f} s CPU")
        for e in lg["events"]:
            print(f"  {e['thread']:>16s} {e['what']:6s} {e['start_s']:7.2f}–{e['end_s']:<7.2f} s  CPU {e['cpu_s']:5.2f} s")
    return res


if __name__ == "__main__":
    main()
