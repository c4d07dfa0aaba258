"""Long tests: the extrapolated maximum from the default record against full-length runs.

``python benchmarks/long_tests.py [--exposure-s T] [--pairs i,j] [--memory]`` writes
``benchmarks/results_long_tests.json`` (merged with what is there) and prints one line per pair.
For each design × test pair (stops that engage): the sweep row of the default 60-s record
(seeds 0, 1, 2: ``duration_basis: extrapolated``, the expected maximum over the exposure and its
95 % bound) against the rows of the whole test run streamed (``exposure: full``, seeds 100,
101, 102: ``duration_basis: full``); per metric the error of each seed's extrapolation against
the full-length mean, and how many "feasible" verdicts of the default record a full-length run
contradicts. Requirements are removed, so that only the physical limits judge (issue 17's table).
``--exposure-s`` shortens every test to T seconds for both (the extrapolation is then checked
over T, not over the standard's hours). ``--memory`` measures the peak RSS of one streamed
whole test at several durations, each in a fresh process.
"""

from __future__ import annotations

import copy
import json
import sys
import time
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import machine  # noqa: E402

from batsusp import design_from_config, evaluate_designs, load_input  # noqa: E402
from batsusp.core.paths import configs_dir  # noqa: E402
from batsusp.model.config import parse_config  # noqa: E402
from batsusp.model.geometry import layout_points  # noqa: E402

METRICS = ("max_iso_comp_frac", "max_iso_tension_frac", "min_clearance_bottom_in", "min_clearance_top_in",
           "max_bump_strain_top", "max_bump_strain_bottom", "peak_accel_z_g")


def _design(config: str, count: int | None = None):
    data = yaml.safe_load((configs_dir() / config).read_text())
    data = copy.deepcopy(data)
    data.pop("sweep", None)
    data.pop("requirements", None)
    if count is not None:
        data["isolator"]["points"] = layout_points(data["assembly"], count)
    return design_from_config(parse_config(data))


def _input(spec: dict, exposure_s: float, seed: int, full: bool = False):
    inp = load_input({**spec, "seed": seed, **({"exposure": "full"} if full else {"method": "time"})}, mass_kg=724)
    inp.meta["full_duration_per_axis_s"] = exposure_s
    return inp


def pairs(exposure_s: float | None):
    cwv = {"standard": "mil-std-810h-514.8-cwv", "axis": "z"}
    gb = {"standard": "gb38031-2025-random", "axis": "z"}
    out = [("stacked_standards 10 × M6-140-10", _design("stacked_standards.yaml"), cwv, 2400.0),
           ("stacked_standards 8 × M6-140-10", _design("stacked_standards.yaml", 8), cwv, 2400.0),
           ("stacked_standards 12 × M6-140-10", _design("stacked_standards.yaml", 12), cwv, 2400.0),
           ("stacked_standards 8 × M6-140-10", _design("stacked_standards.yaml", 8), gb, 43200.0),
           ("stacked_standards 10 × M6-140-10", _design("stacked_standards.yaml"), gb, 43200.0),
           ("trade_damping (single)", _design("trade_damping.yaml"), cwv, 2400.0)]
    return [(a, b, c, exposure_s or d) for a, b, c, d in out]


def main(exposure_s: float | None = None, which=None) -> dict:
    seeds = (0, 1, 2)
    results = []
    for k, (label, design, spec, exposure_s) in enumerate(pairs(exposure_s)):
        if which is not None and k not in which:
            continue
        t0 = time.perf_counter()
        short = [evaluate_designs([design], [_input(spec, exposure_s, s)], step_check=False)[0] for s in seeds]
        t_short = time.perf_counter() - t0
        t0 = time.perf_counter()
        full = [evaluate_designs([design], [_input(spec, exposure_s, 100 + s, full=True)], step_check=False)[0]
                for s in seeds]
        t_full = time.perf_counter() - t0
        entry = {"pair": f"{label} / {spec['standard']} {spec['axis']}", "exposure_s": exposure_s,
                 "record_s": short[0]["record_s"], "short_s": t_short, "full_s": t_full, "metrics": {},
                 "feasible_default": [bool(r["feasible"]) for r in short],
                 "feasible_full": [bool(r["feasible"]) for r in full],
                 "bases": sorted({r["duration_basis"] for r in short + full})}
        for m in METRICS:
            ref = float(np.mean([r[m] for r in full]))
            if not np.isfinite(ref) or ref == 0:
                continue
            entry["metrics"][m] = {"full_mean": ref, "full": [float(r[m]) for r in full],
                                   "record": [float(r[f"{m}_record"]) for r in short],
                                   "expected": [float(r[m]) for r in short],
                                   "upper95": [float(r[f"{m}_upper95"]) for r in short],
                                   "error": [float(r[m]) / ref - 1 for r in short],
                                   "record_error": [float(r[f"{m}_record"]) / ref - 1 for r in short]}
        # the default record's "feasible" verdicts that some full-length run contradicts
        entry["contradicted"] = sum(entry["feasible_default"]) if not all(entry["feasible_full"]) else 0
        results.append(entry)
        print(_line(entry), flush=True)
    return _save({"pairs": results})


def _save(new: dict) -> dict:
    path = ROOT / "benchmarks" / "results_long_tests.json"
    out = json.loads(path.read_text()) if path.exists() else {}
    out["machine"] = machine()
    for key, value in new.items():
        if key == "pairs":
            done = {(p["pair"], p["exposure_s"]) for p in value}
            value = [p for p in out.get("pairs", []) if (p["pair"], p["exposure_s"]) not in done] + value
        if key == "memory":  # a new duration joins the rows measured before
            done = {r["duration_s"] for r in value}
            value = sorted([r for r in out.get("memory", []) if r["duration_s"] not in done] + value,
                           key=lambda r: r["duration_s"])
        out[key] = value
    path.write_text(json.dumps(out, indent=2))
    return out


_MEMORY_CHILD = """
import resource, sys, time
sys.path.insert(0, {bench!r})
from long_tests import _design, _input
from batsusp import evaluate_designs
inp = _input({{"standard": "gb38031-2025-random", "axis": "z"}}, {seconds}, 0, full=True)
design = _design("stacked_standards.yaml")
evaluate_designs([design], [_input({{"standard": "gb38031-2025-random", "axis": "z"}}, 1.0, 0, full=True)], step_check=False)
base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
t0 = time.perf_counter()
evaluate_designs([design], [inp], step_check=False)
print(base, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss, time.perf_counter() - t0)
"""


def memory(durations=(60.0, 600.0, 3600.0)) -> dict:
    """Peak RSS (MiB) of one streamed whole test of GB 38031 z (exposure: full) per duration,
    each in a fresh process after a 1-s warm-up run (compile and imports excluded from the
    growth): flat in duration when nothing grows with the record."""
    import subprocess

    rows = []
    for seconds in durations:
        code = _MEMORY_CHILD.format(bench=str(ROOT / "benchmarks"), seconds=seconds)
        out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True).stdout.split()
        base, peak, t = int(out[-3]) / 1024, int(out[-2]) / 1024, float(out[-1])
        rows.append({"duration_s": seconds, "rss_before_mib": base, "peak_rss_mib": peak, "run_s": t})
        print(f"streamed GB 38031 z over {seconds:g} s: peak RSS {peak:.0f} MiB (before the run {base:.0f} MiB), "
              f"{t:.0f} s", flush=True)
    return _save({"memory": rows})


def _line(e) -> str:
    errs = ", ".join(f"{m}: {100 * np.mean(v['error']):+.1f} % (record {100 * np.mean(v['record_error']):+.1f} %)"
                     for m, v in e["metrics"].items())
    return (f"{e['pair']} over {e['exposure_s']:g} s: {errs}; feasible default {e['feasible_default']}, "
            f"full {e['feasible_full']}; {e['short_s']:.0f} s + {e['full_s']:.0f} s")


_SHORT = {"max_iso_comp_frac": "comp", "max_iso_tension_frac": "tension", "min_clearance_bottom_in": "clear. bottom",
          "min_clearance_top_in": "clear. top", "max_bump_strain_top": "strain top",
          "max_bump_strain_bottom": "strain bottom", "peak_accel_z_g": "peak z"}


def table() -> str:
    """The Markdown table of docs/long_tests.md from benchmarks/results_long_tests.json."""
    data = json.loads((ROOT / "benchmarks" / "results_long_tests.json").read_text())
    lines = ["| pair | exposure | metric | full-length mean | default record (3 seeds) | extrapolated (3 seeds) | "
             "error of the extrapolation | 95 % bound |", "|---|---|---|---|---|---|---|---|"]
    for p in data.get("pairs", []):
        for m, v in p["metrics"].items():
            f3 = lambda xs: " / ".join(f"{x:.3g}" for x in xs)  # noqa: E731
            lines.append(f"| {p['pair']} | {p['exposure_s'] / 60:g} min | {_SHORT.get(m, m)} | {v['full_mean']:.3g} | "
                         f"{f3(v['record'])} | {f3(v['expected'])} | "
                         f"{' / '.join(f'{100 * e:+.1f} %' for e in v['error'])} | {f3(v['upper95'])} |")
    lines += ["", "| pair | exposure | feasible, default record (seeds 0, 1, 2) | feasible, full length (seeds 100, 101, 102) "
              "| contradicted |", "|---|---|---|---|---|"]
    for p in data.get("pairs", []):
        lines.append(f"| {p['pair']} | {p['exposure_s'] / 60:g} min | {p['feasible_default']} | {p['feasible_full']} | "
                     f"{p['contradicted']} |")
    if data.get("memory"):
        lines += ["", "| streamed whole test (GB 38031 z, exposure: full) | peak RSS | before the run | run time |",
                  "|---|---|---|---|"]
        for r in data["memory"]:
            lines.append(f"| {r['duration_s'] / 60:g} min | {r['peak_rss_mib']:.0f} MiB | {r['rss_before_mib']:.0f} MiB | "
                         f"{r['run_s']:.0f} s |")
    return "\n".join(lines) + f"\n\nMachine: {data['machine']}.\n"


if __name__ == "__main__":
    args = sys.argv[1:]
    if "--table" in args:
        print(table())
    elif "--memory" in args:
        memory(tuple(float(x) for x in args[args.index("--memory") + 1].split(",")) if len(args) > args.index("--memory") + 1
               else (60.0, 600.0, 3600.0))
    else:
        t = float(args[args.index("--exposure-s") + 1]) if "--exposure-s" in args else None
        which = {int(x) for x in args[args.index("--pairs") + 1].split(",")} if "--pairs" in args else None
        main(t, which)
