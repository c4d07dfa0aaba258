"""Cost of feasibility under tolerances: ``python benchmarks/uncertainty.py [--designs N] [--samples S]``.

One chunk of ``configs/stacked.yaml`` (N contiguous designs from the middle of the space, the
sweep's unit of work) under its three inputs, in one process, compile excluded:

1. nominal: :func:`batsusp.sweep.evaluate_designs` (the chunk's rows, step check on);
2. robust: :func:`batsusp.sweep.robust.robust_columns` with ``uncertainty: {samples: S}``
   (the designs × samples through the same batched kernel, sequentially: each design stops
   once its verdict is decided, docs/model.md §16.2; ``benchmarks/robust.py`` compares that
   with full sampling), on top of 1.

The issue's bound: the robust part costs at most S × the nominal. Writes
``benchmarks/results_uncertainty.json``; the machine may be shared, so the ratio (both
measured in this process, one after the other) is the number to read, the seconds beside it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numba

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import machine  # noqa: E402

from batsusp.model.config import UncertaintyConfig  # noqa: E402
from batsusp.sweep import evaluate_designs, plan_sweep  # noqa: E402
from batsusp.sweep.robust import robust_columns  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--designs", type=int, default=64)
    ap.add_argument("--samples", type=int, default=32)
    args = ap.parse_args(argv)
    plan = plan_sweep("configs/stacked.yaml")
    start = len(plan.space) // 2
    designs = [plan.space.design(i) for i in range(start, start + args.designs)]
    unc = UncertaintyConfig(samples=args.samples, seed=1)
    warm = [i.__class__(i.name, i.accel_m_s2[:400], i.sample_rate_hz, i.kind) for i in plan.inputs]
    robust_columns(designs[:2], warm, UncertaintyConfig(samples=2))  # compile or load the caches
    t0 = time.perf_counter()
    rows = evaluate_designs(designs, plan.inputs, step_check=plan.cfg.step_check)
    nominal_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    cols = robust_columns(designs, plan.inputs, unc, step_check=plan.cfg.step_check)
    robust_s = time.perf_counter() - t0
    n_in = len(plan.inputs)
    feas = [all(rows[k * len(designs) + d]["feasible"] for k in range(n_in)) for d in range(len(designs))]
    robust = [all(cols[k * len(designs) + d]["feasible_robust"] for k in range(n_in)) for d in range(len(designs))]
    res = {"machine": machine(), "threads": numba.config.NUMBA_NUM_THREADS, "config": "configs/stacked.yaml",
           "designs": f"{start}..{start + args.designs - 1}", "n_designs": args.designs, "inputs": [i.name for i in plan.inputs],
           "samples": args.samples, "nominal_s": nominal_s, "robust_s": robust_s,
           "robust_over_nominal": robust_s / nominal_s, "bound": args.samples,
           "feasible_all_inputs": int(sum(feas)), "feasible_robust_all_inputs": int(sum(robust))}
    (ROOT / "benchmarks" / "results_uncertainty.json").write_text(json.dumps(res, indent=1))
    print(f"{args.designs} designs × {n_in} inputs: nominal {nominal_s:.1f} s; {args.samples} samples each "
          f"{robust_s:.1f} s = {robust_s / nominal_s:.1f}× nominal (bound {args.samples}×); "
          f"feasible under all inputs {sum(feas)}, robust {sum(robust)}")
    return res


if __name__ == "__main__":
    main()
