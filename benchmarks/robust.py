"""Sequential robust sampling (issue 18): ``python benchmarks/robust.py [--repeats N]``.

The 192-design stacked space of ``benchmarks/configs/robust192.yaml`` (M6-140-10 at every
count, top and bottom stop material, sheets and area; the severe shock) swept by
:func:`batsusp.run_sweep` on 2 worker threads, in one process, one after the other, compile
excluded (a warm-up sweep of 2 samples first):

1. nominal (no ``uncertainty:``);
2. ``uncertainty: {samples: 32, batch: 32}``: every design runs all 32 samples (the old rule);
3. ``uncertainty: {samples: 32}``: sequential, 2 samples a round, Clopper–Pearson at 95 %;
4. ``uncertainty: {samples: 32, confidence: 1}``: sequential, stopping only when the samples
   left cannot change the verdict.

Each time is the best of ``--repeats`` runs (a noisy shared VM); the ratios are against the
nominal sweep of the same process. The rows of 3 and 4 are compared with 2's: same
``feasible_robust``, and the samples they skipped. Writes ``benchmarks/results_robust.json``.
"""

from __future__ import annotations

import argparse
import json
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

from batsusp.sweep import read_results, run_sweep  # noqa: E402

CONFIG = ROOT / "benchmarks" / "configs" / "robust192.yaml"
RUNS = {"nominal": None, "full": {"samples": 32, "batch": 32}, "sequential": {"samples": 32},
        "sequential, confidence 1": {"samples": 32, "confidence": 1.0}}


def _sweep(tmp: Path, name: str, unc, chunk_size: int, run: int = 0) -> tuple[float, pd.DataFrame]:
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
    ap.add_argument("--repeats", type=int, default=2)
    ap.add_argument("--chunk-size", type=int, default=96)
    args = ap.parse_args(argv)
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        _sweep(tmp, "warm", {"samples": 2}, args.chunk_size)  # compile or load the caches
        res = {}
        frames = {}
        for name, unc in RUNS.items():
            times = []
            for run in range(args.repeats if name != "full" else 1):
                s, df = _sweep(tmp, name, unc, args.chunk_size, run)
                times.append(s)
            frames[name] = df
            res[name] = {"seconds": min(times), "runs_s": times}
    nominal = res["nominal"]["seconds"]
    full = frames["full"]
    for name, r in res.items():
        r["over_nominal"] = r["seconds"] / nominal
        df = frames[name]
        if "samples_used" in df:
            r["samples_run"] = int(df["samples_used"].sum())
            r["mean_samples_used"] = float(df["samples_used"].mean())
            r["feasible_robust"] = int(df["feasible_robust"].sum())
            r["differs_from_full"] = int((df["feasible_robust"] != full["feasible_robust"]).sum())
            r["p_feasible_max"] = float(df["p_feasible"].max())
    res["nominal"]["feasible"] = int(frames["nominal"]["feasible"].sum())
    out = {"machine": machine(), "config": str(CONFIG.relative_to(ROOT)), "n_designs": int(len(full)),
           "chunk_size": args.chunk_size, "workers": 2, "repeats": args.repeats, "runs": res,
           "p_feasible_full": np.round(full["p_feasible"].to_numpy(), 4).tolist()}
    (ROOT / "benchmarks" / "results_robust.json").write_text(json.dumps(out, indent=1))
    for name, r in res.items():
        extra = (f", {r['samples_run']} samples ({r['mean_samples_used']:.1f} per design), "
                 f"{r['feasible_robust']} robust, {r['differs_from_full']} differ from full") if "samples_run" in r else ""
        print(f"{name:26s} {r['seconds']:7.2f} s  {r['over_nominal']:5.2f}× nominal{extra}")
    return out


if __name__ == "__main__":
    main()
