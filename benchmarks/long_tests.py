"""Long tests: the extrapolated maximum from the default record against full-length runs.

``python benchmarks/long_tests.py [--quick]`` writes ``benchmarks/results_long_tests.json`` and
prints the table of ``docs/long_tests.md``. For each design × test pair (stops that engage):
the sweep row of the default 60-s record (seeds 0, 1, 2: ``duration_basis: extrapolated``, the
expected maximum over the exposure and its 95 % bound) against the record maxima of full-length
records (seeds 100, 101, 102, ``duration_basis: full``); per metric the error of each seed's
extrapolation against the full-length mean, and how many "feasible" verdicts of the default
record a full-length run contradicts. Requirements are removed, so that only the physical
limits judge (issue 17's table). GB 38031 is judged over 1 h here (its 12 h need the streamed
run): the input's exposure is set to 3600 s for both.
"""

from __future__ import annotations

import copy
import dataclasses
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
from batsusp.model.config import parse_config  # noqa: E402
from batsusp.model.geometry import layout_points  # noqa: E402
from batsusp.core.paths import configs_dir  # noqa: E402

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


def _input(spec: dict, exposure_s: float, seed: int, length_s: float | None = None):
    spec = {**spec, "seed": seed, "method": "time", **({} if length_s is None else {"length_s": length_s})}
    inp = load_input(spec, mass_kg=724)
    inp.meta["full_duration_per_axis_s"] = exposure_s
    return inp


def pairs(quick: bool):
    cwv = {"standard": "mil-std-810h-514.8-cwv", "axis": "z"}
    gb = {"standard": "gb38031-2025-random", "axis": "z"}
    out = [("stacked_standards 10 × M6-140-10", _design("stacked_standards.yaml"), cwv, 2400.0),
           ("stacked_standards 8 × M6-140-10", _design("stacked_standards.yaml", 8), cwv, 2400.0),
           ("stacked_standards 12 × M6-140-10", _design("stacked_standards.yaml", 12), cwv, 2400.0),
           ("stacked_standards 8 × M6-140-10", _design("stacked_standards.yaml", 8), gb, 3600.0),
           ("stacked_standards 10 × M6-140-10", _design("stacked_standards.yaml"), gb, 3600.0),
           ("trade_damping (single)", _design("trade_damping.yaml"), cwv, 2400.0)]
    return out[:2] if quick else out


def main(quick: bool = False) -> dict:
    seeds = (0, 1, 2)
    results = []
    for label, design, spec, exposure_s in pairs(quick):
        t0 = time.perf_counter()
        short = [evaluate_designs([design], [_input(spec, exposure_s, s)], step_check=False)[0] for s in seeds]
        t_short = time.perf_counter() - t0
        t0 = time.perf_counter()
        full = [evaluate_designs([design], [_input(spec, exposure_s, 100 + s, exposure_s)], step_check=False)[0]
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
        entry["contradicted"] = sum(f for f in entry["feasible_default"]) * sum(not f for f in entry["feasible_full"])
        results.append(entry)
        print(_line(entry), flush=True)
    out = {"machine": machine(), "pairs": results}
    (ROOT / "benchmarks" / "results_long_tests.json").write_text(json.dumps(out, indent=2))
    return out


def _line(e) -> str:
    errs = ", ".join(f"{m}: {100 * np.mean(v['error']):+.1f} % (record {100 * np.mean(v['record_error']):+.1f} %)"
                     for m, v in e["metrics"].items())
    return (f"{e['pair']} over {e['exposure_s']:g} s: {errs}; feasible default {e['feasible_default']}, "
            f"full {e['feasible_full']}; {e['short_s']:.0f} s + {e['full_s']:.0f} s")


if __name__ == "__main__":
    main(quick="--quick" in sys.argv)
