"""Every core busy on a small sweep (issue 18): ``python benchmarks/cores.py [--length-s S] [--designs N]``.

``benchmarks/configs/long3.yaml`` (three designs under one long MIL-STD-810H CWV record in the
time domain; ``--designs 2`` keeps the first two damping values, ``--length-s`` sets the record)
swept by :func:`batsusp.run_sweep` on 1 worker and on 2, alternating, best of ``--repeats``, in
one process, compile excluded (a short warm-up sweep first). One chunk: with fewer chunks than
workers the chunk's kernel takes the idle cores (:class:`batsusp.sweep.LocalExecutor`). Writes
``benchmarks/results_cores.json``.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))

from run import machine  # noqa: E402

from batsusp.sweep import run_sweep  # noqa: E402

CONFIG = ROOT / "benchmarks" / "configs" / "long3.yaml"


def _config(tmp: Path, length_s: float, designs: int) -> Path:
    data = yaml.safe_load(CONFIG.read_text())
    data["inputs"][0]["length_s"] = length_s
    data["sweep"]["damping.zeta_low"] = data["sweep"]["damping.zeta_low"][:designs]
    path = tmp / f"long-{length_s:g}-{designs}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("--length-s", type=float, default=300.0)
    ap.add_argument("--designs", type=int, nargs="+", default=[3, 2])
    ap.add_argument("--repeats", type=int, default=2)
    args = ap.parse_args(argv)
    res = {"machine": machine(), "config": str(CONFIG.relative_to(ROOT)), "length_s": args.length_s, "cases": []}
    with tempfile.TemporaryDirectory() as d:
        tmp = Path(d)
        run_sweep(_config(tmp, 2.0, 1), tmp / "warm", workers=1)  # compile or load the caches
        for n in args.designs:
            cfg = _config(tmp, args.length_s, n)
            times = {1: [], 2: []}
            for r in range(args.repeats):
                for w in (1, 2):
                    t0 = time.perf_counter()
                    run_sweep(cfg, tmp / f"out-{n}-{w}-{r}", workers=w)
                    times[w].append(time.perf_counter() - t0)
            case = {"designs": n, "seconds_1_worker": min(times[1]), "seconds_2_workers": min(times[2]),
                    "runs_s": times, "speedup": min(times[1]) / min(times[2]), "bound": n / -(-n // 2)}
            res["cases"].append(case)
            print(f"{n} designs, {args.length_s:g}-s record: 1 worker {case['seconds_1_worker']:.2f} s, "
                  f"2 workers {case['seconds_2_workers']:.2f} s: {case['speedup']:.2f}× (bound {case['bound']:.2f}×)")
    (ROOT / "benchmarks" / "results_cores.json").write_text(json.dumps(res, indent=1))
    return res


if __name__ == "__main__":
    main()
