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
"""

from __future__ import annotations

import dataclasses
import json
import os
import re
import subprocess
import sys
import tempfile
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numba
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "src"))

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
    _write({k: v for k, v in json.loads(_JSON.read_text()).items() if k == "sweep"} | out)


_JSON = Path(__file__).parent / "step_control.json"
_REPO = Path(__file__).resolve().parents[1]


def _write(out: dict) -> None:
    _JSON.write_text(json.dumps(out, indent=1) + "\n")


def _sweep_seconds(src: Path, config: Path, out_dir: Path) -> float:
    """One ``batsusp sweep`` of ``config`` with the package at ``src`` in a fresh process: the
    time it prints (its kernels compiled or loaded before the clock)."""
    env = {**os.environ, "PYTHONPATH": str(src)}
    cmd = [sys.executable, "-c", "from batsusp.cli import main; main()", "sweep", str(config), "--out", str(out_dir),
           "--overwrite"]
    text = subprocess.run(cmd, env=env, cwd=_REPO, capture_output=True, text=True, check=True).stdout
    return float(re.search(r"rows to .* in ([0-9.]+) s", text).group(1))


def sweep_table(base: Path | None, rounds: int) -> dict:
    """``batsusp sweep configs/stacked.yaml`` with and without the step check, this code and
    ``base``'s, alternating: per code the seconds of each run, their load averages and the
    ratio of the check's runs to the others (the sum over rounds)."""
    codes = {"this": _REPO / "src"} | ({"base": Path(base) / "src"} if base else {})
    runs: dict = {name: {"on": [], "off": [], "load_1min": []} for name in codes}
    with tempfile.TemporaryDirectory() as tmp:
        off = Path(tmp) / "stacked_no_check.yaml"
        off.write_text((_REPO / "configs" / "stacked.yaml").read_text() + "\nstep_check: false\n")
        for r in range(rounds):
            for name, src in codes.items():
                for check, config in (("on", _REPO / "configs" / "stacked.yaml"), ("off", off)):
                    load = os.getloadavg()[0]
                    sec = _sweep_seconds(src, config, Path(tmp) / "out")
                    runs[name][check].append(sec)
                    runs[name]["load_1min"].append(load)
                    print(f"round {r + 1} {name:<5} step check {check:<3} {sec:7.1f} s  (load {load:.2f})", flush=True)
    for name, v in runs.items():
        v["ratio"] = sum(v["on"]) / sum(v["off"])
        print(f"{name:<5} with/without the step check: {v['ratio']:.2f}× "
              f"({' / '.join(f'{x:.1f}' for x in v['on'])} s against {' / '.join(f'{x:.1f}' for x in v['off'])} s)")
    cpu = next((line.split(":", 1)[1].strip() for line in Path("/proc/cpuinfo").read_text().splitlines()
                if line.startswith("model name")), os.uname().machine)
    return {"machine": cpu, "cpus": os.cpu_count(), "date": time.strftime("%Y-%m-%d"),
            "base": str(base) if base else None, "runs": runs}


if __name__ == "__main__":
    import argparse

    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sweep", action="store_true", help="time batsusp sweep with and without the check")
    parser.add_argument("--base", default=None, help="a checkout of the code to compare with (--sweep)")
    parser.add_argument("--rounds", type=int, default=2, help="alternating rounds (--sweep)")
    args = parser.parse_args()
    if args.sweep:
        _write({**json.loads(_JSON.read_text()), "sweep": sweep_table(args.base, args.rounds)})
    else:
        main()
