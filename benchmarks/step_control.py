"""What step control costs on ``configs/stacked.yaml`` (6144 designs × 3 inputs), in one process.

Four runs of every design of the space through ``sweep.evaluate_designs`` (the work of the
sweep's chunks, on 2 threads via the local executor's chunking), each timed after a warm-up:

- ``substeps: 1`` without the step check (the engine before issue 9);
- ``substeps: 1`` with it;
- ``substeps: auto`` (the default) without the step check;
- ``substeps: auto`` with it (the default).

``--sweep`` times what a user runs instead: ``batsusp sweep configs/stacked.yaml`` with the step
check and with ``step_check: false``, each in its own process (the time the CLI prints,
compile excluded), alternating, ``--rounds`` times; with ``--base DIR`` (a checkout of another
commit, e.g. ``git worktree add --detach /tmp/base main``) the same four-run round also runs
that code, so that the before and after come from one session. Each run records the load
average before it (a shared machine: read the ratios).

    python benchmarks/step_control.py      # prints the table, writes benchmarks/step_control.json
    python benchmarks/step_control.py --sweep --base /tmp/base --rounds 2   # adds "sweep" to it
    python benchmarks/step_control.py --chunks --rounds 2   # adds "chunks" to it
    python benchmarks/step_control.py --coarse --rounds 20   # adds "coarse" to it
    python benchmarks/step_control.py --parts --rounds 1   # adds "parts" to it

``--chunks`` measures the check's own cost in one process, in short alternating pieces (what a
loaded machine needs): four of the sweep's chunks (256 consecutive designs, chunks 0, 6, 12 and
18) under the three inputs on one thread, each without the check, with it, with it but a shock's
coarse run kept in 0.05-s windows for its snapshots (the check before the kernel's
``snap_every``, emulated in this code), with it but a shock's finer runs whole (not split at the
first contact: the check before that, emulated too) and with it but its finer runs whole and
not shared (every checked row rerun alone with all its stops: the check before issue 18), each
piece's wall and CPU seconds (the CPU the loaded machine's other jobs change less).

``--coarse`` times the coarse run alone: ``run_batch`` of chunk 0 under the typical shock on
one thread, without snapshots but at the record's start (the run without the check), with a
snapshot every 0.05 s (``snap_every``, the check's run now) and with 0.05-s windows (the
check's run before), alternating; the three runs' metrics and snapshots are compared.

``--parts`` says where the check's CPU goes: the same four chunks, one input at a time,
without and with the check, the check's finer kernel runs timed by kind (a shock's prefix,
its continuations, whole reruns, a long record's stretches) and the rest (its Python).
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import resource
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

from batsusp.analysis.extremes import window_samples  # noqa: E402
from batsusp.sweep import evaluate_designs, plan_sweep  # noqa: E402

CHUNK = 256


def run(designs, inputs, step_check):
    """The space in chunks on one thread per core, as the local executor runs them."""
    chunks = [designs[i:i + CHUNK] for i in range(0, len(designs), CHUNK)]

    def work(chunk):
        numba.set_num_threads(1)
        return evaluate_designs(chunk, inputs, step_check=step_check)

    with ThreadPoolExecutor(numba.config.NUMBA_NUM_THREADS) as pool:
        return [r for rows in pool.map(work, chunks) for r in rows]


def main():
    plan = plan_sweep("stacked")
    base = [plan.space.design(i) for i in range(len(plan.space))]
    evaluate_designs(base[:2], plan.inputs)  # compile or load the kernels
    out = {}
    for setting in (1, "auto"):
        designs = [dataclasses.replace(d, substeps=setting) for d in base]
        for check in (False, True):
            t0 = time.perf_counter()
            rows = run(designs, plan.inputs, check)
            dt = time.perf_counter() - t0
            feas = {}
            for r in rows:
                feas.setdefault(r["design_id"], []).append(r["feasible"])
            n_all = sum(all(v) for v in feas.values())
            checked = int(np.sum([r["step_check_diff"] == r["step_check_diff"] for r in rows]))
            refused = int(np.sum([r["step_check_diff"] > 0.02 for r in rows]))
            key = f"substeps {setting}, step check {'on' if check else 'off'}"
            out[key] = {"seconds": dt, "designs_per_s": len(base) / dt, "feasible_all_inputs": n_all,
                        "rows_checked": checked, "rows_refused_by_check": refused,
                        "max_substeps": int(max(r["substeps"] for r in rows))}
            print(f"{key:<34}{dt:7.1f} s {len(base) / dt:7.0f} designs/s  feasible under all inputs {n_all:5d}  "
                  f"checked {checked:5d}  refused {refused:4d}", flush=True)
    _write({k: v for k, v in json.loads(_JSON.read_text()).items() if k in ("sweep", "chunks", "coarse", "parts")} | out)


_JSON = Path(__file__).parent / "step_control.json"
_REPO = Path(__file__).resolve().parents[1]


def _write(out: dict) -> None:
    _JSON.write_text(json.dumps(out, indent=1) + "\n")


def _sweep_seconds(src: Path, config: Path, out_dir: Path) -> tuple[float, float]:
    """One ``batsusp sweep`` of ``config`` with the package at ``src`` in a fresh process: the
    time it prints (its kernels compiled or loaded before the clock) and the CPU seconds the
    process used (all of it, loading the kernels too: on a shared machine the work done, which
    the other jobs' load changes far less than the wall time)."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    cmd = [sys.executable, "-c", "from batsusp.cli import main; main()", "sweep", str(config), "--out", str(out_dir),
           "--overwrite"]
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    text = subprocess.run(cmd, env=env, cwd=_REPO, capture_output=True, text=True, check=True).stdout
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    cpu = after.ru_utime + after.ru_stime - before.ru_utime - before.ru_stime
    return float(re.search(r"rows to .* in ([0-9.]+) s", text).group(1)), cpu


def sweep_table(base: Path | None, rounds: int) -> dict:
    """``batsusp sweep configs/stacked.yaml`` with and without the step check, this code and
    ``base``'s, alternating: per code the seconds of each run (wall and CPU), their load
    averages and the ratios of the check's runs to the others (sums over the rounds)."""
    codes = {"this": _REPO / "src"} | ({"base": Path(base) / "src"} if base else {})
    runs: dict = {name: {"on": [], "off": [], "cpu_on": [], "cpu_off": [], "load_1min": []} for name in codes}
    with tempfile.TemporaryDirectory() as tmp:
        off = Path(tmp) / "stacked_no_check.yaml"
        off.write_text((_REPO / "configs" / "stacked.yaml").read_text() + "\nstep_check: false\n")
        for r in range(rounds):
            for name, src in codes.items():
                for check, config in (("on", _REPO / "configs" / "stacked.yaml"), ("off", off)):
                    load = os.getloadavg()[0]
                    sec, cpu = _sweep_seconds(src, config, Path(tmp) / "out")
                    runs[name][check].append(sec)
                    runs[name][f"cpu_{check}"].append(cpu)
                    runs[name]["load_1min"].append(load)
                    print(f"round {r + 1} {name:<5} step check {check:<3} {sec:7.1f} s, CPU {cpu:7.1f} s  "
                          f"(load {load:.2f})", flush=True)
    for name, v in runs.items():
        v["ratio"], v["cpu_ratio"] = sum(v["on"]) / sum(v["off"]), sum(v["cpu_on"]) / sum(v["cpu_off"])
        print(f"{name:<5} with/without the step check: {v['ratio']:.2f}× wall "
              f"({' / '.join(f'{x:.1f}' for x in v['on'])} s against {' / '.join(f'{x:.1f}' for x in v['off'])} s), "
              f"{v['cpu_ratio']:.2f}× CPU ({' / '.join(f'{x:.1f}' for x in v['cpu_on'])} s against "
              f"{' / '.join(f'{x:.1f}' for x in v['cpu_off'])} s)")
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), os.uname().machine)
    return {"machine": cpu, "cpus": os.cpu_count(), "date": time.strftime("%Y-%m-%d"),
            "base": str(base) if base else None, "runs": runs}


def chunk_table(rounds: int) -> dict:
    """The sweep's chunk work (:func:`batsusp.sweep.evaluate_designs`, one thread) on four chunks
    of stacked.yaml, alternating: no check, the check, the check with a shock's finer runs
    whole, and those also unshared; per mode the wall and CPU seconds of each piece."""
    from batsusp.sweep import rows as sweep_rows

    numba.set_num_threads(1)
    plan = plan_sweep("stacked")
    chunks = [plan.space.designs(*plan.chunk_range(c)) for c in (0, 6, 12, 18)]
    shared_runs, snapshot, batch_run = sweep_rows.vibration_results, sweep_rows.snapshot, sweep_rows.run_batch

    def alone(*args, **kwargs):  # the check's calls (they pass ``active``), every design alone with all its stops
        if "active" in kwargs:
            args = args[:4] + (False,) + args[5:]
        return shared_runs(*args, **kwargs)

    def whole(out, k):  # a shock's snapshot at sample 0: its finer runs are not split
        snap = snapshot(out, k)
        snap[3]["samples_done"] = 0
        return snap

    def windowed(batch, inp, snap_every=0, **kwargs):  # a shock's coarse run in 0.05-s windows, snapshots at their starts
        if snap_every > 0:
            kwargs["window"] = snap_every
        return batch_run(batch, inp, **kwargs)

    evaluate_designs(chunks[0][:2], plan.inputs)  # compile or load the kernels
    modes = {"off": (shared_runs, snapshot, batch_run), "on": (shared_runs, snapshot, batch_run),
             "on, windows": (shared_runs, snapshot, windowed), "on, whole": (shared_runs, whole, windowed),
             "on, whole unshared": (alone, whole, windowed)}
    seconds = {m: [] for m in modes}
    cpu = {m: [] for m in modes}
    loads = []
    for r in range(rounds):
        for c, designs in enumerate(chunks):
            for mode, (runs, snap, win) in modes.items():
                sweep_rows.vibration_results, sweep_rows.snapshot, sweep_rows.run_batch = runs, snap, win
                loads.append(os.getloadavg()[0])
                t0, c0 = time.perf_counter(), time.process_time()
                evaluate_designs(designs, plan.inputs, step_check=mode != "off")
                seconds[mode].append(time.perf_counter() - t0)
                cpu[mode].append(time.process_time() - c0)
                print(f"round {r + 1} chunk {c} check {mode:<19}{seconds[mode][-1]:7.1f} s, CPU {cpu[mode][-1]:6.1f} s "
                      f"(load {loads[-1]:.2f})", flush=True)
    sweep_rows.vibration_results, sweep_rows.snapshot, sweep_rows.run_batch = shared_runs, snapshot, batch_run
    total = {m: sum(v) for m, v in seconds.items()}
    total_cpu = {m: sum(v) for m, v in cpu.items()}
    out = {"seconds": seconds, "cpu_seconds": cpu, "load_1min": loads,
           "ratio": {m: total[m] / total["off"] for m in modes},
           "cpu_ratio": {m: total_cpu[m] / total_cpu["off"] for m in modes},
           "check_cpu_split_over_whole": (total_cpu["on"] - total_cpu["off"]) / (total_cpu["on, whole"] - total_cpu["off"])}
    print("with the check / without: " + ", ".join(f"{m} {out['ratio'][m]:.2f}× wall, {out['cpu_ratio'][m]:.2f}× CPU"
                                                  for m in modes if m != "off")
          + f"; the check's own CPU, split / whole: {out['check_cpu_split_over_whole']:.2f}")
    return out


def parts_table(rounds: int) -> dict:
    """Where the check's time goes: the four chunks of :func:`chunk_table`, one input at a
    time, one thread, without the check and with it, alternating; of the check's CPU seconds,
    the finer kernel runs by kind (``vibration_results`` calls of the check: a shock's prefix
    before the split, the continuations from its snapshots, finer runs whole, a long record's
    stretches), what the coarse run costs more with the check (its snapshots or windows), and
    the rest, the check's Python (rows, verdicts, sharing keys). Sums over the chunks and rounds."""
    from batsusp.sweep import rows as sweep_rows

    numba.set_num_threads(1)
    plan = plan_sweep("stacked")
    chunks = [plan.space.designs(*plan.chunk_range(c)) for c in (0, 6, 12, 18)]
    real, real_batch = sweep_rows.vibration_results, sweep_rows.run_batch
    spent: dict = {}
    record = {}

    def timed(designs, sets, inp, *args, active=None, resume=None, **kwargs):
        kind = ("coarse" if active is None  # the rows' own run (a vibration input), not the check's
                else "continuations" if resume is not None else "whole" if inp.n == record["n"]
                else "prefix" if inp.kind == "shock" else "stretches")
        c0 = time.process_time()
        out = real(designs, sets, inp, *args, active=active, resume=resume, **kwargs)
        spent[kind] = spent.get(kind, 0.0) + time.process_time() - c0
        return out

    def timed_batch(*args, **kwargs):  # a shock's coarse run
        c0 = time.process_time()
        out = real_batch(*args, **kwargs)
        spent["coarse"] = spent.get("coarse", 0.0) + time.process_time() - c0
        return out

    evaluate_designs(chunks[0][:2], plan.inputs)  # compile or load the kernels
    table = {}
    sweep_rows.vibration_results, sweep_rows.run_batch = timed, timed_batch
    try:
        for r in range(rounds):
            for inp in plan.inputs:
                t = table.setdefault(inp.name, {"off": 0.0, "on": 0.0, "rows_checked": 0, "refused": 0})
                record["n"] = inp.n
                for designs in chunks:
                    for check in (False, True):
                        spent.clear()
                        c0 = time.process_time()
                        rows = evaluate_designs(designs, [inp], step_check=check)
                        t["on" if check else "off"] += time.process_time() - c0
                        for k, v in spent.items():
                            key = f"{k} {'on' if check else 'off'}" if k == "coarse" else k
                            t[key] = t.get(key, 0.0) + v
                        if check:
                            if r == 0:
                                t["rows_checked"] += sum(x["step_check_diff"] == x["step_check_diff"] for x in rows)
                                t["refused"] += sum(x["step_check_diff"] > 0.02 for x in rows)
                print(f"round {r + 1} {inp.name:<14} " + ", ".join(f"{k} {v:.2f}" for k, v in t.items()), flush=True)
    finally:
        sweep_rows.vibration_results, sweep_rows.run_batch = real, real_batch
    for t in table.values():
        t["rows_checked"], t["refused"] = int(t["rows_checked"]), int(t["refused"])
        t["check"] = t["on"] - t["off"]
        t["coarse, check's part"] = t["coarse on"] - t["coarse off"]
        t["rest"] = t["check"] - t["coarse, check's part"] - sum(t.get(k, 0.0) for k in
                                                                 ("prefix", "continuations", "whole", "stretches"))
    return {"rounds": rounds, "cpu_seconds": table, "load_1min": os.getloadavg()[0]}


def coarse_table(rounds: int) -> dict:
    """The coarse shock run alone (:func:`batsusp.sweep.batch.run_batch`, one thread): chunk 0
    of stacked.yaml under the typical shock without snapshots past the start, with one every
    0.05 s, and in 0.05-s windows, alternating; per mode the wall and CPU seconds of each run,
    and whether the modes' metrics and (for the two last) snapshots are equal."""
    from batsusp.model.design import compile_designs, stiffness_set_for
    from batsusp.model.steps import plan_steps, stiffest_modes
    from batsusp.sweep.batch import make_batch, run_batch, snapshot

    numba.set_num_threads(1)
    plan = plan_sweep("stacked")
    inp = next(i for i in plan.inputs if i.name == "typical_shock")
    designs = plan.space.designs(*plan.chunk_range(0))
    sets = [stiffness_set_for(d, inp.kind) for d in designs]
    assert len(set(sets)) == 1  # one stiffness set per input in this space
    arrays = compile_designs(designs, sets[0])
    substeps = [plan_steps(d, a, inp.dt_s, mode=m).substeps
                for d, a, m in zip(designs, arrays, stiffest_modes(designs, arrays))]
    batch = make_batch(designs, sets, arrays=arrays, substeps=substeps)
    w = window_samples(inp.sample_rate_hz)
    modes = {"no snapshots": {}, "snap_every 0.05 s": {"snap_every": w}, "windows 0.05 s": {"window": w}}
    run_batch(batch, inp, **modes["windows 0.05 s"])  # compile or load the kernel
    seconds = {m: [] for m in modes}
    cpu = {m: [] for m in modes}
    loads, outs = [], {}
    for r in range(rounds):
        for mode, kwargs in modes.items():
            loads.append(os.getloadavg()[0])
            t0, c0 = time.perf_counter(), time.process_time()
            outs[mode] = run_batch(batch, inp, **kwargs)
            seconds[mode].append(time.perf_counter() - t0)
            cpu[mode].append(time.process_time() - c0)
            print(f"round {r + 1} {mode:<18}{seconds[mode][-1]:7.2f} s, CPU {cpu[mode][-1]:6.2f} s "
                  f"(load {loads[-1]:.2f})", flush=True)
    equal_metrics = all(o.metrics.tobytes() == outs["no snapshots"].metrics.tobytes() for o in outs.values())
    a, b = outs["snap_every 0.05 s"], outs["windows 0.05 s"]
    equal_snapshots = all(  # where the split starts and the state there (what the finer prefix replaces)
        x.tobytes() == y.tobytes() for k in range(len(designs))
        for x, y in zip(snapshot(a, k)[:3] + (snapshot(a, k)[3]["samples_done"],),
                        snapshot(b, k)[:3] + (snapshot(b, k)[3]["samples_done"],)))
    total_cpu = {m: sum(v) for m, v in cpu.items()}
    median = {m: float(np.median(v)) for m, v in cpu.items()}
    out = {"designs": len(designs), "samples": inp.n, "seconds": seconds, "cpu_seconds": cpu, "load_1min": loads,
           "cpu_ratio": {m: total_cpu[m] / total_cpu["no snapshots"] for m in modes},
           "ratio": {m: sum(seconds[m]) / sum(seconds["no snapshots"]) for m in modes},
           "cpu_median": median, "cpu_min": {m: min(v) for m, v in cpu.items()},
           "cpu_median_ratio": {m: median[m] / median["no snapshots"] for m in modes},
           "metrics_equal": equal_metrics, "snapshots_equal": equal_snapshots}
    print("against no snapshots: " + ", ".join(f"{m} {out['ratio'][m]:.3f}× wall, {out['cpu_ratio'][m]:.3f}× CPU "
                                               f"({out['cpu_median_ratio'][m]:.3f}× median CPU)"
                                               for m in modes if m != "no snapshots")
          + f"; metrics equal {equal_metrics}, snapshots equal {equal_snapshots}")
    return out


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweep", action="store_true", help="time batsusp sweep with and without the check")
    parser.add_argument("--chunks", action="store_true", help="time the check's cost on four chunks, in one process")
    parser.add_argument("--parts", action="store_true", help="where the check's CPU goes, per input, on four chunks")
    parser.add_argument("--coarse", action="store_true", help="time the coarse shock run's snapshots against windows")
    parser.add_argument("--base", default=None, help="a checkout of the code to compare with (--sweep)")
    parser.add_argument("--rounds", type=int, default=2, help="alternating rounds (--sweep)")
    args = parser.parse_args()
    if args.sweep:
        _write({**json.loads(_JSON.read_text()), "sweep": sweep_table(args.base, args.rounds)})
    elif args.chunks:
        _write({**json.loads(_JSON.read_text()), "chunks": chunk_table(args.rounds)})
    elif args.parts:
        _write({**json.loads(_JSON.read_text()), "parts": parts_table(args.rounds)})
    elif args.coarse:
        _write({**json.loads(_JSON.read_text()), "coarse": coarse_table(args.rounds)})
    else:
        main()
