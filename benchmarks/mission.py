"""Cost of a mission's life damage in the sweep: ``python benchmarks/mission.py [--designs N]``.

One chunk of ``configs/stacked.yaml`` (N contiguous designs from the middle of the space)
under its three inputs, with the duty cycle of ``configs/trade_engage_damage.yaml`` added, in
one process, compile excluded:

1. nominal: :func:`batsusp.sweep.evaluate_designs` (the chunk's rows, step check on);
2. mission: :func:`batsusp.sweep.damage.add_damage_columns` on top of 1 (each design rerun
   under the duty cycle's inputs with its history kept, untouched-stop designs sharing their
   stop-less run, and the FDS at 35 Hz of each run).

Writes ``benchmarks/results_mission.json``; on a shared machine the ratio (both measured in
this process, one after the other) is the number to read, the seconds beside it.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import machine  # noqa: E402

from batsusp.model.config import load_yaml  # noqa: E402
from batsusp.sweep import evaluate_designs, plan_from_config  # noqa: E402
from batsusp.sweep.damage import add_damage_columns  # noqa: E402


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--designs", type=int, default=64)
    args = ap.parse_args(argv)
    raw = {**load_yaml("configs/stacked.yaml"), "mission": load_yaml("configs/trade_engage_damage.yaml")["mission"]}
    plan = plan_from_config(raw, ROOT / "configs")
    mid = len(plan.space) // 2
    designs = plan.space.designs(mid, mid + args.designs)
    warm = evaluate_designs(designs[:2], plan.inputs)  # compile (or load) every kernel first
    add_damage_columns(warm, designs[:2], plan.inputs, plan.cfg)
    t0 = time.perf_counter()
    rows = evaluate_designs(designs, plan.inputs, step_check=plan.cfg.step_check)
    nominal = time.perf_counter() - t0
    n = len(designs)
    touched = {inp.name: int(sum(r["stop_touched"] for r in rows[k * n:(k + 1) * n])) for k, inp in enumerate(plan.inputs)}
    t0 = time.perf_counter()
    add_damage_columns(rows, designs, plan.inputs, plan.cfg)
    mission = time.perf_counter() - t0
    res = {"machine": machine(), "designs": n, "range": [mid, mid + n], "inputs": [i.name for i in plan.inputs],
           "stop_touched": touched, "nominal_s": nominal, "mission_s": mission, "ratio": mission / nominal}
    (ROOT / "benchmarks" / "results_mission.json").write_text(json.dumps(res, indent=1))
    print(f"| nominal ({n} designs × {len(plan.inputs)} inputs) | {nominal:.1f} s | 1 |")
    print(f"| mission damage, on top | {mission:.1f} s | **{mission / nominal:.2f}×** |")
    print(f"designs whose stops engaged, per input: {touched}")


if __name__ == "__main__":
    main()
