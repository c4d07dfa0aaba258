"""Sequential robust sampling (issue 18): ``python benchmarks/robust.py [--repeats N]``.

The 192-design stacked space of ``benchmarks/configs/robust192.yaml`` (M6-140-10 at every
count, top and bottom stop material, sheets and area; the severe shock) swept by
:func:`batsusp.run_sweep` on 2 worker threads, in one process, compile excluded (a warm-up
sweep of 2 samples first). Each repeat runs, one after the other:

1. nominal (no ``uncertainty:``);
2. ``uncertainty: {samples: 32}`` with every sample's record run whole (the rule before the
   screen: :func:`batsusp.sweep.robust.screens` switched off in this process);
3. ``uncertainty: {samples: 32}``: sequential, 2 samples a round, Clopper–Pearson at 95 %, the
   samples of a design whose nominal run failed stopped at their first failure (the default);
4. ``uncertainty: {samples: 32, confidence: 1}``: as 3, stopping a design only when the samples
   left cannot change the verdict.

Then once: ``{samples: 32, batch: 32}`` (every sample) with the screen off, the brute-force
reference, and with it on. Each time is the best of ``--repeats`` runs (a noisy shared VM),
the ratios against the nominal sweep of the same process; every run's ``feasible_robust`` and
``p_feasible`` are compared with the reference's. Prints the table; writes
``benchmarks/results_robust.json``.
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
import pandas as pd
import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import machine  # noqa: E402

from batsusp.sweep import read_results, robust, run_sweep  # noqa: E402

CONFIG = ROOT / "benchmarks" / "configs" / "robust192.yaml"
#: name -> (uncertainty, screen on)
REPEATED = {"nominal": (None, True), "sequential, records whole": ({"samples": 32}, False),
            "sequential": ({"samples": 32}, True),
            "sequential, confidence 1": ({"samples": 32, "confidence": 1.0}, True)}
ONCE = {"full, records whole": ({"samples": 32, "batch": 32}, False),
        "full": ({"samples": 32, "batch": 32}, True)}
_SCREENS = robust.screens


def _sweep(tmp: Path, name: str, unc, chunk_size: int, run: int = 0, screen: bool = True) -> tuple[float, pd.DataFrame]:
    robust.screens = _SCREENS if screen else (lambda inp: False)
    data = yaml.safe_load(CONFIG.read_text())
    if unc is not None:
        data["uncertainty"] = {"seed": 1, **unc}
    cfg = tmp / f"{name.replace(' ', '_').replace(',', '')}.yaml"
    cfg.write_text(yaml.safe_dump(data))
    out = tmp / f"{cfg.stem}-{run}"  # a new folder each run: an existing one would be resumed
    t0 = time.perf_counter()
    run_sweep(cfg, out, chunk_size=chunk_size, workers=2, overwrite=True)
    seconds = time.perf_counter() - t0
    return seconds, read_results(out).sort_values("design_id").reset_index(drop=True)


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--chunk-size", type=int, default=96)
    args = ap.parse_args(argv)
    load = [os.getloadavg()[0]]
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        _sweep(tmp, "warm", {"samples": 2}, args.chunk_size)  # compile or load the caches
        times = {name: [] for name in (*REPEATED, *ONCE)}
        frames = {}
        for run in range(args.repeats):
            for name, (unc, screen) in REPEATED.items():
                s, frames[name] = _sweep(tmp, name, unc, args.chunk_size, run, screen)
                times[name].append(s)
        for name, (unc, screen) in ONCE.items():
            s, frames[name] = _sweep(tmp, name, unc, args.chunk_size, 0, screen)
            times[name].append(s)
        robust.screens = _SCREENS
    load.append(os.getloadavg()[0])
    nominal = min(times["nominal"])
    ref = frames["full, records whole"]
    res = {}
    for name, ts in times.items():
        df = frames[name]
        r = res[name] = {"seconds": min(ts), "runs_s": ts, "over_nominal": min(ts) / nominal}
        if "samples_used" in df:
            r["samples_run"] = int(df["samples_used"].sum())
            r["samples_cut"] = int(df["samples_cut"].sum())
            r["mean_samples_used"] = float(df["samples_used"].mean())
            r["feasible_robust"] = int(df["feasible_robust"].sum())
            r["differs_from_full"] = int((df["feasible_robust"] != ref["feasible_robust"]).sum())
            same = df["samples_used"] == ref["samples_used"]
            r["p_feasible_differs_at_equal_samples"] = int((df["p_feasible"] != ref["p_feasible"])[same].sum())
            r["p_feasible_max"] = float(df["p_feasible"].max())
    res["nominal"]["feasible"] = int(frames["nominal"]["feasible"].sum())
    out = {"machine": machine(), "config": str(CONFIG.relative_to(ROOT)), "n_designs": int(len(ref)),
           "chunk_size": args.chunk_size, "workers": 2, "repeats": args.repeats,
           "load_average_1min": {"start": load[0], "end": load[1]}, "runs": res,
           "p_feasible_full": np.round(ref["p_feasible"].to_numpy(), 4).tolist()}
    (ROOT / "benchmarks" / "results_robust.json").write_text(json.dumps(out, indent=1))
    print(f"{out['machine']}; load average {load[0]:.2f} at the start, {load[1]:.2f} at the end")
    print(f"{'run':26s} {'seconds':>8s} {'× nominal':>10s} {'samples':>8s} {'cut':>5s} {'robust':>7s} {'≠ full':>7s}")
    for name, r in res.items():
        extra = (f" {r['samples_run']:8d} {r['samples_cut']:5d} {r['feasible_robust']:7d} {r['differs_from_full']:7d}"
                 if "samples_run" in r else "")
        print(f"{name:26s} {r['seconds']:8.2f} {r['over_nominal']:10.2f}{extra}")
    return out


if __name__ == "__main__":
    main()
