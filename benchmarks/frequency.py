"""Frequency-domain benchmarks: ``python benchmarks/frequency.py``.

Writes ``benchmarks/results_frequency.json`` and the "Frequency domain" section of
``benchmarks/README.md`` (between its markers; ``run.py`` keeps that section when it rebuilds
the page). Measured in one process, compile excluded (every function runs once first):

1. ``random_vibration.random_response`` and ``sine.sine_response`` on every design of
   ``configs/stacked.yaml`` (6144 designs, their stops kept for ``linear_valid``), 300 lines
   5–500 Hz: designs/s with and without building the LinearSystem from the Designs;
2. the same with every design's linear system made distinct (stiffness × (1 + i·1e-9)), so the
   one-solve-per-distinct-system shortcut cannot help: the solve's own throughput, 1 and 2 threads;
3. the sweep's frequency path end to end: :func:`batsusp.analysis.frequency.verdicts` (a GB 38031
   random input to every design's verdict) and the sweep rows of ``method: frequency``;
4. the baseline: ``simulate`` (the RK4 kernel) on one design of that space under a 60-s random
   record at 2 kHz, and the ratio per design;
5. the sweep rows end to end against the package as it was before issue 18 item 5 built them
   from columns (``--baseline REF``, default :data:`BASELINE_REF`; ``none`` skips it): REF's
   ``src/batsusp`` (``git archive``) is imported in this process as a second package,
   ``batsusp_baseline``, and both build every row of the space in the sweep's chunks, in
   turns, best of three each; the rows are compared value by value. The 1-minute load average
   is recorded before and after (the machine is shared).
"""

from __future__ import annotations

import argparse
import importlib
import importlib.util
import json
import math
import os
import subprocess
import sys
import tarfile
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import machine  # noqa: E402

from batsusp.analysis import (  # noqa: E402
    frequency,  # noqa: E402
    linear,
    random_vibration,
    sine,
)
from batsusp.analysis.simulation import simulate  # noqa: E402
from batsusp.inputs.records import load_input, random_from_psd  # noqa: E402
from batsusp.sweep import evaluate_designs, plan_sweep  # noqa: E402

LINES_HZ = np.geomspace(5.0, 500.0, 300)
#: a plain breakpoint PSD (g²/Hz) on all three axes; throughput does not depend on the levels
BP_HZ, BP_G2_HZ = [5.0, 20.0, 200.0, 500.0], [0.005, 0.02, 0.02, 0.002]
START, END = "<!-- frequency:start -->", "<!-- frequency:end -->"
#: the commit whose frequency rows are the baseline: main before issue 18 item 5's columns
BASELINE_REF = "2f3fa15"
CHUNK = 256  # the sweep's default chunk


def best_of(fn, repeats=3) -> float:
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return min(times)


def _baseline_package(ref: str, tmp: Path):
    """``src/batsusp`` of commit ``ref`` imported as the package ``batsusp_baseline``."""
    archive = tmp / "baseline.tar"
    subprocess.run(["git", "-C", str(ROOT), "archive", "-o", str(archive), ref, "src/batsusp"], check=True)
    with tarfile.open(archive) as tar:
        tar.extractall(tmp, filter="data")
    init = tmp / "src" / "batsusp" / "__init__.py"
    spec = importlib.util.spec_from_file_location("batsusp_baseline", init, submodule_search_locations=[str(init.parent)])
    module = importlib.util.module_from_spec(spec)
    sys.modules["batsusp_baseline"] = module
    spec.loader.exec_module(module)
    return module


def _chunked_rows(package: str):
    """A function building every row of the stacked space under the GB 38031 random z input with
    ``package``'s sweep, chunk by chunk as a sweep does (``Space.designs``, ``evaluate_designs``)."""
    sweep = importlib.import_module(f"{package}.sweep")
    records = importlib.import_module(f"{package}.inputs.records")
    plan = sweep.plan_sweep("stacked")
    std = records.load_input({"standard": "gb38031-2025-random", "axis": "z", "length_s": 2.0, "method": "frequency"},
                             mass_kg=plan.space.design(0).mass_kg)

    def run(n=len(plan.space)):
        rows = []
        for start in range(0, n, CHUNK):
            rows += sweep.evaluate_designs(plan.space.designs(start, min(start + CHUNK, n)), [std], step_check=False)
        return rows

    run(CHUNK)  # compile or load the numba caches
    return run


def _same(a, b) -> bool:
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return np.array_equal(a, b, equal_nan=True)
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b


def against_baseline(ref: str) -> dict:
    """Rows end to end (1 thread), this tree against commit ``ref``, in one process, in turns."""
    numba.set_num_threads(1)
    with tempfile.TemporaryDirectory() as tmp:
        _baseline_package(ref, Path(tmp))
        runs = {"baseline": _chunked_rows("batsusp_baseline"), "new": _chunked_rows("batsusp")}
        old, new = runs["baseline"](), runs["new"]()
        differing = sum(list(a) != list(b) or not all(_same(a[k], b[k]) for k in a) for a, b in zip(old, new))
        load = [os.getloadavg()[0]]
        best = {k: math.inf for k in runs}
        for _ in range(3):
            for k, run in runs.items():
                t0 = time.perf_counter()
                run()
                best[k] = min(best[k], time.perf_counter() - t0)
        load.append(os.getloadavg()[0])
    numba.set_num_threads(2)
    return {"ref": ref, "rows": len(new), "rows_differing": int(differing) + abs(len(old) - len(new)),
            "baseline_s": best["baseline"], "new_s": best["new"], "load_1min": load}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--baseline", default=BASELINE_REF,
                        help=f"git commit of the baseline rows (default {BASELINE_REF}; 'none': skip)")
    args = parser.parse_args()
    plan = plan_sweep("stacked")  # the shipped config, by name
    t0 = time.perf_counter()
    designs = [plan.space.design(i) for i in range(len(plan.space))]
    designs_s = time.perf_counter() - t0
    psd = random_vibration.psd_lines(LINES_HZ, BP_HZ, BP_G2_HZ)
    sine_g = np.full((LINES_HZ.size, 3), 0.5)
    duration = 12 * 3600.0
    random_vibration.random_response(designs[:4], LINES_HZ, psd, duration)  # compile / load the cache
    sine.sine_response(designs[:4], LINES_HZ, sine_g)
    res = {"machine": machine(), "designs": len(designs), "lines": int(LINES_HZ.size),
           "designs_from_config_s": designs_s}
    numba.set_num_threads(2)
    res["assemble_s"] = best_of(lambda: linear.linear_system(designs), 2)
    system = linear.linear_system(designs)
    first, _ = linear.distinct_systems(system)
    res["distinct_systems"] = int(first.size)
    res["random_s"] = best_of(lambda: random_vibration.random_response(system, LINES_HZ, psd, duration))
    res["sine_s"] = best_of(lambda: sine.sine_response(system, LINES_HZ, sine_g))
    res["random_from_designs_s"] = best_of(lambda: random_vibration.random_response(designs, LINES_HZ, psd, duration), 2)
    out = random_vibration.random_response(system, LINES_HZ, psd, duration)
    res["linear_valid_designs"] = int(out["linear_valid"].sum())
    # every system distinct: the solve itself
    distinct = linear.linear_system(designs)
    distinct.stiffness = distinct.stiffness * (1 + 1e-9 * np.arange(len(designs)))[:, None, None]
    res["all_distinct"] = {}
    for threads in (1, 2):
        numba.set_num_threads(threads)
        res["all_distinct"][threads] = {
            "random_s": best_of(lambda: random_vibration.random_response(distinct, LINES_HZ, psd, duration), 2),
            "sine_s": best_of(lambda: sine.sine_response(distinct, LINES_HZ, sine_g), 2)}
    numba.set_num_threads(2)
    # the sweep's frequency path: a named standard's input to every design's verdict (issue 12)
    std = load_input({"standard": "gb38031-2025-random", "axis": "z", "length_s": 2.0, "method": "frequency"},
                     mass_kg=designs[0].mass_kg)
    frequency.verdicts(designs[:8], std)
    res["verdicts_s"] = best_of(lambda: frequency.verdicts(designs, std), 2)
    sub = designs[:1024]
    evaluate_designs(sub[:8], [std], step_check=False)
    res["rows_designs"] = len(sub)
    res["rows_s"] = best_of(lambda: evaluate_designs(sub, [std], step_check=False), 2)
    # end to end as the sweep does it: each chunk of 256 built from its shared parts
    # (Space.designs) and evaluated, every design of the space, one thread (a sweep runs a chunk per core)
    numba.set_num_threads(1)

    def chunks():
        for start in range(0, len(plan.space), 256):
            evaluate_designs(plan.space.designs(start, min(start + 256, len(plan.space))), [std], step_check=False)

    res["rows_chunked_s"] = best_of(chunks, 2)
    res["rows_one_by_one_1t_s"] = best_of(lambda: evaluate_designs(sub, [std], step_check=False), 2)
    numba.set_num_threads(2)
    if args.baseline != "none":
        res["against_baseline"] = against_baseline(args.baseline)
    # baseline: the time-domain kernel on one design, 60-s record
    inp = random_from_psd(BP_HZ, BP_G2_HZ, length_s=60.0, sample_rate_hz=2000.0, axis="xyz", seed=1)
    simulate(designs[0], inp)
    runs = [simulate(designs[0], inp) for _ in range(3)]
    res["baseline"] = {"record_s": 60.0, "steps": inp.n, "kernel_s": min(r.elapsed_s for r in runs),
                       "simulate_s": best_of(lambda: simulate(designs[0], inp), 2)}
    (ROOT / "benchmarks" / "results_frequency.json").write_text(json.dumps(res, indent=1))
    write_section(res)
    print(section_text(res))


def section_text(res) -> str:
    n = res["designs"]
    rate = lambda s: n / s  # noqa: E731
    b = res["baseline"]
    per_fd = res["random_s"] / n
    per_fd_distinct = res["all_distinct"][2]["random_s"] / n
    best_rows_s = min(res.get("rows_chunked_s", math.inf), res.get("against_baseline", {}).get("new_s", math.inf))
    lines = [
        START, "## Frequency domain: `batsusp.analysis.frequency` on `configs/stacked.yaml`", "",
        "`python benchmarks/frequency.py` rebuilds this section (and `results_frequency.json`).", "",
        f"Machine: {res['machine']}. {n} designs (all of the stacked space, stops kept for `linear_valid`), "
        f"{res['lines']} lines 5–500 Hz, a breakpoint PSD on three axes, duration 12 h; "
        f"{res['distinct_systems']} distinct linear systems among them (the stops add nothing below engage, "
        "so designs that differ only in stops share one solve).", "",
        "| | seconds | designs/s |", "|---|---:|---:|",
        f"| `random_response`, LinearSystem given (2 threads) | {res['random_s']:.3f} | **{rate(res['random_s']):,.0f}** |",
        f"| `random_response` from the Design list (incl. `linear_system`) | {res['random_from_designs_s']:.3f} | "
        f"{rate(res['random_from_designs_s']):,.0f} |",
        f"| `linear_system` alone (assembly from Designs) | {res['assemble_s']:.3f} | {rate(res['assemble_s']):,.0f} |",
        f"| `sine_response`, LinearSystem given (2 threads) | {res['sine_s']:.3f} | {rate(res['sine_s']):,.0f} |",
    ]
    if "verdicts_s" in res:
        lines += [
            f"| the sweep's frequency path: `frequency.verdicts` (GB 38031 random z, 12 h; from the Designs to "
            f"each verdict with requirements) | {res['verdicts_s']:.3f} | **{rate(res['verdicts_s']):,.0f}** |",
            f"| sweep rows of `method: frequency` (`sweep.evaluate_designs`, {res['rows_designs']} designs, "
            f"parameters and ids included, designs built one by one) | {res['rows_s']:.3f} | "
            f"{res['rows_designs'] / res['rows_s']:,.0f} |"]
    if "rows_chunked_s" in res:
        one = res["rows_designs"] / res["rows_one_by_one_1t_s"]
        chunked = n / res["rows_chunked_s"]
        lines += [
            f"| the same rows, 1 thread, designs built one by one | {res['rows_one_by_one_1t_s']:.3f} | {one:,.0f} |",
            f"| **sweep rows end to end**: every design of the space in the sweep's chunks of 256 "
            f"(`Space.designs`, `evaluate_designs`), 1 thread | {res['rows_chunked_s']:.3f} | **{chunked:,.0f}** "
            f"({chunked / one:.1f}× one by one) |"]
    if "against_baseline" in res:
        ab = res["against_baseline"]
        lines += [
            f"| the same rows before they were built from columns (commit `{ab['ref']}`, same process, in turns) | "
            f"{ab['baseline_s']:.3f} | {ab['rows'] / ab['baseline_s']:,.0f} |",
            f"| **the same rows now** (this tree, in turns with the line above) | {ab['new_s']:.3f} | "
            f"**{ab['rows'] / ab['new_s']:,.0f}** ({ab['baseline_s'] / ab['new_s']:.1f}×; "
            f"{ab['rows_differing']} of {ab['rows']} rows differ; 1-min load "
            f"{ab['load_1min'][0]:.1f} → {ab['load_1min'][1]:.1f} on {os.cpu_count()} cores) |"]
    for th, r in res["all_distinct"].items():
        lines.append(f"| every design a distinct system: `random_response`, {th} thread(s) | {r['random_s']:.3f} | "
                     f"{rate(r['random_s']):,.0f} |")
        lines.append(f"| every design a distinct system: `sine_response`, {th} thread(s) | {r['sine_s']:.3f} | "
                     f"{rate(r['sine_s']):,.0f} |")
    lines += [
        "", "Against the time-domain kernel, same process: `simulate` on one design of the space under a "
        f"{b['record_s']:.0f}-s random record at 2 kHz ({b['steps']} RK4 steps):", "",
        "| | seconds per design |", "|---|---:|",
        f"| RK4 kernel, 60-s record (integration only) | {b['kernel_s']:.3f} |",
        f"| `simulate`, 60-s record (with output histories) | {b['simulate_s']:.3f} |",
        f"| `random_response`, stacked space | {per_fd * 1e6:.1f} µs |",
        f"| `random_response`, every system distinct | {per_fd_distinct * 1e6:.1f} µs |",
        f"| **ratio** kernel 60 s / frequency domain | **{b['kernel_s'] / per_fd:,.0f}×** "
        f"(distinct systems: {b['kernel_s'] / per_fd_distinct:,.0f}×) |", "",
        f"A 12-h GB 38031 axis would take the kernel ~{b['kernel_s'] * 720:.0f} s per design (720 × the 60-s "
        "record); the frequency domain answers for any duration at the cost above (the duration enters only "
        "the peak factor). Target ≥ 5000 designs/s on 2 cores: "
        + ("met" if rate(res["random_s"]) >= 5000 else "**not met**") + " for the stacked space; "
        + ("met" if rate(res["all_distinct"][2]["random_s"]) >= 5000 else "**not met**")
        + " with every design a distinct system"
        + ("" if "rows_chunked_s" not in res else
           "; the sweep's rows end to end on one thread (a sweep runs a chunk per core): "
           + ("met" if n / best_rows_s >= 5000 else "**not met**")
           + f" ({n / best_rows_s:,.0f} designs/s, the best of the end-to-end runs above)") + ".", END]
    return "\n".join(lines)


def write_section(res):
    path = ROOT / "benchmarks" / "README.md"
    text = path.read_text()
    section = section_text(res)
    if START in text and END in text:
        text = text[:text.index(START)] + section + text[text.index(END) + len(END):]
    else:
        text = text.rstrip("\n") + "\n\n" + section + "\n"
    path.write_text(text)


if __name__ == "__main__":
    main()
