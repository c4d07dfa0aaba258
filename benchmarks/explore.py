"""The explore page at scale: ``python benchmarks/explore.py [OUT] [--tile K]``.

Writes the page of a sweep's dataset (default ``results/stacked``, from ``batsusp sweep
configs/stacked.yaml``), opens it in headless Chromium (Selenium, the system chromedriver) and
measures: the time to write it, its size, the time from opening the file to the page's script
being ready, and the time from a change (the filter "feasible under all inputs" switched on, then
off again; the x axis changed) to the next painted frame, as the median of ``--repeats`` changes measured in
the page (``performance.now()`` before the change, after two animation frames).

``--tile K`` first writes a dataset K times the size (the sweep's rows repeated with new
design_ids and the metrics scaled by a random factor per copy, so the copies do not sit on
top of each other) to probe a 100k-design page: ``--tile 17`` on the stacked sweep gives
104,448 designs. ``--screenshot PNG`` saves the first page after the walk-through of
docs/explore.md (filter to the designs feasible under all inputs, brush the lowest silicone
areas, click the brushed design with the lowest peak): ``docs/figures/explore.png``. Writes
``benchmarks/results_explore.json`` (one entry per dataset size).
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests"))

from run import machine  # noqa: E402

from batsusp.sweep import MANIFEST  # noqa: E402
from batsusp.tools.explore import write_explore_page  # noqa: E402

from browser import checkbox, chromium, click_at, drag, model, open_page, screen_xy, wait  # noqa: E402

_CHANGE = """
const done = arguments[arguments.length - 1];
const model = Bokeh.documents[0].get_model_by_name(arguments[0]);
const t0 = performance.now();
model[arguments[1]] = arguments[2];
requestAnimationFrame(() => requestAnimationFrame(() => done(performance.now() - t0)));
"""


def _tiled(out: Path, k: int, dest: Path) -> Path:
    """The dataset ``out`` repeated ``k`` times with new design_ids, metrics jittered per copy."""
    df = pd.read_parquet(out)
    rng = np.random.default_rng(1)
    metrics = [c for c in df.columns if c.startswith(("peak_accel_", "srs_max_", "max_iso_", "response_grms_"))
               and df[c].dtype.kind == "f"]
    parts = []
    for j in range(k):
        p = df.copy()
        p["design_id"] = p["design_id"] + f"-{j:02d}"
        if j:
            p[metrics] = p[metrics] * rng.uniform(0.9, 1.1)
        parts.append(p)
    big = pd.concat(parts, ignore_index=True)
    dest.mkdir(parents=True, exist_ok=True)
    big.to_parquet(dest / "part-00000.parquet")
    man = json.loads((out / MANIFEST).read_text())
    man["n_designs"] = int(big["design_id"].nunique())
    (dest / MANIFEST).write_text(json.dumps(man))
    return dest


def _walk_through(drv, png: Path):
    """The docs' walk-through, by mouse: filter, brush the lowest silicone areas, click a design."""
    checkbox(drv, "feasible under all inputs").click()
    axes = model(drv, "pc_axes", "Array.from(m.data.name)")
    k = axes.index("silicone_area_in2")
    area = model(drv, "designs", "Array.from(m.data.silicone_area_in2)")
    ok = model(drv, "designs", "Array.from(m.data._verdict)")
    lo, hi = min(area), max(area)
    least = min(a for a, v in zip(area, ok) if v == 2)  # the smallest area feasible under all inputs
    top = (least - lo) / (hi - lo) + 0.05
    drag(drv, screen_xy(drv, "parallel", k - 0.3, top), screen_xy(drv, "parallel", k + 0.3, -0.04))
    rows = wait(lambda: model(drv, "table", "m.data.row.length > 0 && Array.from(m.data.row)"))
    x = model(drv, "designs", "Array.from(m.data._x)")
    y = model(drv, "designs", "Array.from(m.data._y)")
    best = min(rows, key=lambda i: y[i])
    click_at(drv, screen_xy(drv, "scatter", x[best], y[best]))
    wait(lambda: model(drv, "card", "m.text.includes('bx-card-id')"))
    time.sleep(0.5)
    png.parent.mkdir(parents=True, exist_ok=True)
    drv.save_screenshot(str(png))


def measure(out: Path, repeats: int, screenshot: Path | None = None) -> dict:
    t0 = time.perf_counter()
    page = write_explore_page(out, Path(tempfile.mkdtemp()) / "index.html")
    write_s = time.perf_counter() - t0
    drv = chromium(1400, 1250)
    try:
        open_s = open_page(drv, page.path, timeout_s=600)
        times = {"filter on": [], "filter off": [], "x axis": []}
        opts = model(drv, "x_axis", "m.options")
        for r in range(repeats):
            times["filter on"].append(drv.execute_async_script(_CHANGE, "filters", "active", [0]))
            times["filter off"].append(drv.execute_async_script(_CHANGE, "filters", "active", []))
            times["x axis"].append(drv.execute_async_script(_CHANGE, "x_axis", "value", opts[(r + 1) % len(opts)]))
        drv.execute_async_script(_CHANGE, "x_axis", "value", opts[0])
        if screenshot is not None:
            open_page(drv, page.path, timeout_s=600)
            _walk_through(drv, screenshot)
    finally:
        drv.quit()
    return {"load_avg_1min": os.getloadavg()[0], "designs": page.n_designs, "columns": page.n_columns, "lines": page.lines, "size_mb": page.size_bytes / 1e6,
            "write_s": write_s, "open_s": open_s,
            **{f"{k} [ms]": statistics.median(v) for k, v in times.items()},
            **{f"{k} min [ms]": min(v) for k, v in times.items()}}


def main(argv=None):
    ap = argparse.ArgumentParser()
    ap.add_argument("out", nargs="?", default=str(ROOT / "results" / "stacked"))
    ap.add_argument("--tile", type=int, default=0, help="Also measure a dataset this many times the size.")
    ap.add_argument("--repeats", type=int, default=6)
    ap.add_argument("--screenshot", type=Path, default=None, help="Save the walk-through's page here (PNG).")
    args = ap.parse_args(argv)
    out = Path(args.out)
    rows = [measure(out, args.repeats, args.screenshot)]
    if args.tile > 1:
        with tempfile.TemporaryDirectory() as tmp:
            rows.append(measure(_tiled(out, args.tile, Path(tmp) / "tiled"), args.repeats))
    keys = list(rows[0])
    print("| " + " | ".join(keys) + " |")
    print("|" + "---:|" * len(keys))
    for r in rows:
        print("| " + " | ".join(f"{v:.3g}" if isinstance(v, float) else str(v) for v in r.values()) + " |")
    path = ROOT / "benchmarks" / "results_explore.json"
    path.write_text(json.dumps({"machine": machine(), "rows": rows}, indent=1))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
