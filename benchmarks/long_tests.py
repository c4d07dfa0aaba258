"""Long tests: the extrapolated maximum from the default record against full-length runs.

``python benchmarks/long_tests.py [--exposure-s T] [--pairs i,j] [--full] [--memory]`` writes
``benchmarks/results_long_tests.json`` (merged with what is there) and prints one line per pair.
For each design × test pair (stops that engage): the sweep row of the default 60-s record
(seeds 0, 1, 2: ``duration_basis: extrapolated``, the expected maximum over the exposure and its
95 % bound) against the rows of the whole test run streamed (``exposure: full``, seeds 100,
101, ...: :data:`FULL_SEEDS` per test, ``duration_basis: full``; stored in the json's
``full_runs`` and reused, ``--full`` runs only the missing ones); per metric the error of each
seed's extrapolation against the full-length mean, that mean's standard error, and how many
"feasible" verdicts of the default record a full-length run contradicts. Requirements are removed, so that only the physical limits judge (issue 17's table).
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


#: full-length seeds per test (100, 101, ...): a 40-min CWV run of one design takes about 12 s of one
#: core, a 12-h GB 38031 axis about 80 s, so the shorter tests get the larger reference
FULL_SEEDS = {2400.0: 12, 43200.0: 6}
FULL_SEEDS_DEFAULT = 12


def _full_key(pair: str, exposure_s: float) -> str:
    return f"{pair} @ {exposure_s:g} s"


def _stored_runs() -> dict:
    """The full-length runs stored in results_long_tests.json: {pair @ exposure: {seed: {metric:
    value, "feasible": bool}}}, so that a rerun of the default records does not repeat 12-h runs;
    runs of an older json (three seeds per pair, 100-102, kept per metric) are read into it."""
    path = ROOT / "benchmarks" / "results_long_tests.json"
    data = json.loads(path.read_text()) if path.exists() else {}
    runs = {k: dict(v) for k, v in data.get("full_runs", {}).items()}
    for p in data.get("pairs", []):
        got = runs.setdefault(_full_key(p["pair"], p["exposure_s"]), {})
        for i, seed in enumerate(p.get("full_seeds", (100, 101, 102))):
            got.setdefault(str(seed), {"feasible": p["feasible_full"][i],
                                       **{m: v["full"][i] for m, v in p["metrics"].items()}})
    return runs


def _stored_full(pair: str, exposure_s: float) -> dict | None:
    """The stored full-length runs of ``pair``: {metric: [per seed]}, ``feasible`` and ``seeds``."""
    got = _stored_runs().get(_full_key(pair, exposure_s))
    if not got:
        return None
    seeds = sorted(got, key=int)
    return {"seeds": [int(s) for s in seeds], "feasible": [got[s]["feasible"] for s in seeds],
            **{m: [got[s][m] for s in seeds] for m in METRICS if all(m in got[s] for s in seeds)}}


def full_runs(exposure_s: float | None = None, which=None, n_seeds: int | None = None) -> dict:
    """Run (streamed, ``exposure: full``) the full-length seeds 100, 101, ... of each pair that the
    json does not hold yet (:data:`FULL_SEEDS` per test, or ``n_seeds``) and store them."""
    runs = _stored_runs()
    for k, (label, design, spec, exp_s) in enumerate(pairs(exposure_s)):
        if which is not None and k not in which:
            continue
        name = f"{label} / {spec['standard']} {spec['axis']}"
        got = runs.setdefault(_full_key(name, exp_s), {})
        for seed in range(100, 100 + (n_seeds or FULL_SEEDS.get(exp_s, FULL_SEEDS_DEFAULT))):
            if str(seed) in got:
                continue
            t0 = time.perf_counter()
            r = evaluate_designs([design], [_input(spec, exp_s, seed, full=True)], step_check=False)[0]
            got[str(seed)] = {"feasible": bool(r["feasible"]), "run_s": time.perf_counter() - t0,
                              **{m: float(r[m]) for m in METRICS}}
            print(f"{name} over {exp_s:g} s, seed {seed}: {got[str(seed)]['run_s']:.0f} s", flush=True)
            _save({"full_runs": {_full_key(name, exp_s): got}})  # this pair's alone: other runs may be writing theirs
    return runs


def main(exposure_s: float | None = None, which=None) -> dict:
    """The default-record rows (seeds 0, 1, 2) of each pair against its full-length runs (seeds
    100, 101, ...: :data:`FULL_SEEDS`; those stored in the json are reused, the missing ones run,
    :func:`full_runs`)."""
    seeds = (0, 1, 2)
    full_runs(exposure_s, which)
    results = []
    for k, (label, design, spec, exposure_s) in enumerate(pairs(exposure_s)):
        if which is not None and k not in which:
            continue
        name = f"{label} / {spec['standard']} {spec['axis']}"
        t0 = time.perf_counter()
        short = [evaluate_designs([design], [_input(spec, exposure_s, s)], step_check=False)[0] for s in seeds]
        t_short = time.perf_counter() - t0
        stored = _stored_full(name, exposure_s)
        runs = _stored_runs()[_full_key(name, exposure_s)]
        entry = {"pair": name, "exposure_s": exposure_s,
                 "record_s": [float(r["record_s"]) for r in short], "short_s": t_short,
                 "full_s": float(np.nanmean([r.get("run_s", np.nan) for r in runs.values()])),  # one run, s
                 "full_seeds": stored["seeds"], "metrics": {}, "feasible_default": [bool(r["feasible"]) for r in short],
                 "feasible_full": stored["feasible"],
                 "bases": sorted({r["duration_basis"] for r in short} | {"full"})}
        for m in METRICS:
            if m not in stored:
                continue
            full = np.asarray(stored[m], dtype=float)
            ref = float(np.mean(full))
            if not np.isfinite(ref) or ref == 0:
                continue
            se = float(np.std(full, ddof=1) / np.sqrt(full.size) / abs(ref))
            entry["metrics"][m] = {"full_mean": ref, "full": full.tolist(), "full_se": se,
                                   "full_within3": int((np.abs(full / ref - 1) <= 0.03).sum()),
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
        if key == "full_runs":  # the runs of other pairs stay
            value = {**out.get("full_runs", {}), **value}
        if key == "memory":  # a new duration joins the rows measured before
            done = {r["duration_s"] for r in value}
            value = sorted([r for r in out.get("memory", []) if r["duration_s"] not in done] + value,
                           key=lambda r: r["duration_s"])
        out[key] = value
    path.write_text(json.dumps(out, indent=2))
    return out


# --------------------------------------------------------------------------- the record-length study

#: the window columns of :func:`batsusp.analysis.extremes.exposure_verdict` each metric is read from
#: (iso 0-3, corner 4-9 with the minima negated, peaks 10-12, silicone strains 13-14: top, bottom)
_COLUMN = {"max_iso_comp_frac": 2, "max_iso_tension_frac": 3, "min_clearance_bottom_in": 8,
           "min_clearance_top_in": 9, "peak_accel_z_g": 12, "max_bump_strain_top": 13, "max_bump_strain_bottom": 14}
STUDY_LENGTHS_S = (60, 120, 300, 600, 1200, 3600)
STUDY_SEEDS = 16  # seeds 0-7 choose the estimator (tuning), 8-15 report it (held out), and the reverse


def _stream_windows(design, inp, length_s: float) -> np.ndarray:
    """The per-window maxima (n_win, m) of one design over ``length_s`` of ``inp``'s random
    standard, streamed (the generator of ``exposure: full``): the kernel's per-window outputs
    copied out block by block, so a record of an hour needs no history; the columns
    :func:`batsusp.analysis.extremes.exposure_verdict` fits."""
    from batsusp.analysis.extremes import window_samples
    from batsusp.inputs.standards import exposure_blocks
    from batsusp.model import kernel
    from batsusp.model.design import compile_design, stiffness_set_for
    from batsusp.model.steps import plan_steps, stiffest_mode
    from batsusp.sweep.batch import make_batch, srs_setup

    s = stiffness_set_for(design, inp.kind)
    arr = compile_design(design, s)
    batch = make_batch([design], [s], arrays=[arr],
                       substeps=[plan_steps(design, arr, inp.dt_s, mode=stiffest_mode(design, arr)).substeps])
    fs, window = inp.sample_rate_hz, window_samples(inp.sample_rate_hz)
    inp.meta["full_duration_per_axis_s"] = length_s
    _, coef, n_pad = srs_setup(fs)
    d, out, met, pen = batch.designs, None, [], []
    blocks = iter(exposure_blocks(inp))
    prev, first = next(blocks), True
    for blk in [*blocks, None]:
        u = np.ascontiguousarray(prev if blk is None else np.vstack([prev, blk[:1]]))
        fresh = kernel.Outputs.empty(1, coef.shape[1], d.bumps.shape[1], d.probes.shape[1], 0, -(-u.shape[0] // window) + 1)
        before = 0
        if out is not None:  # carry the state, keep the window arrays fresh
            fresh = out._replace(win_met=fresh.win_met, win_pen_m=fresh.win_pen_m, win_state=fresh.win_state)
            before = int(out.carry[0]["windows_closed"])
        kernel.sweep_batch(u, 1.0 / fs, coef, n_pad, d, fresh, window, first, blk is None)
        n = int(fresh.carry[0]["windows_closed"]) - before
        met.append(fresh.win_met[0, :n].copy())
        pen.append(fresh.win_pen_m[0, :n, : batch.n_bump[0]].copy())
        out, prev, first = fresh, blk, False
    met, pen = np.concatenate(met), np.concatenate(pen)
    fields = [f"iso_{m}_m" for m in kernel.ISO_MODES] + [f"corner_{ax}_{end}_m" for ax in "xyz" for end in ("max", "min")]
    cols = np.column_stack([met[f] for f in fields + ["peak_x_g", "peak_y_g", "peak_z_g"]])
    cols[:, 4:10] *= np.array([1, -1, 1, -1, 1, -1])  # larger is worse: the corners' minima negated
    thick = arr.bumps["thickness_m"]
    strain = [(pen[:, arr.group_rows[g]] / thick[arr.group_rows[g]]).max(axis=1)[:, None]
              for g, b in design.bumps.items() if not b.is_linear]
    return np.hstack([cols, *strain])


def _as_metric(design, metric: str, v: float) -> float:
    """A window column's value as the row's metric (a travel over the rated travel, a corner
    deflection as the wall's margin in inches)."""
    from batsusp.core.units import IN_M

    if metric in ("max_iso_comp_frac", "max_iso_tension_frac"):
        return v / design.travel_m()[2 if metric == "max_iso_comp_frac" else 3]
    if metric.startswith("min_clearance_"):
        return (design.clearance_m[metric.split("_")[2]] - v) / IN_M
    return v


def _law_peaks(w: np.ndarray, exposure_s: float, laws: dict) -> float:
    """The expected peak z acceleration over ``exposure_s`` from the window columns ``w``
    (:func:`_stream_windows`) read through the stops' force laws, as a sweep row reads it
    (:func:`batsusp.analysis.extremes.exposure_verdict` with ``laws``; only the peak and strain
    columns are passed, the rest held still)."""
    from batsusp.analysis.extremes import exposure_verdict

    n = w.shape[0]
    groups = list(laws)
    windows = {"iso": np.zeros((n, 4)), "corner": np.zeros((n, 6)), "peak": w[:, 10:13],
               "strain": {g: w[:, 13 + i] for i, g in enumerate(groups)}}
    out = exposure_verdict(lambda *a: {"feasible": True, "reasons": []}, windows, exposure_s, laws=laws)
    return float(out["peaks"]["expected"][2])


def study(cache: Path, ks=(2, None)) -> dict:
    """Scatter and bias of the extrapolation against the record length (docs/long_tests.md,
    "Record length"). Per pair, :data:`STUDY_SEEDS` streamed records (1200 s for a 40-min test,
    3600 s for a 12-h one; the windows cached as ``cache/w_<pair>_<seed>_<s>.npy``), each cut to
    the first L s for L in :data:`STUDY_LENGTHS_S` and extrapolated to the standard's exposure,
    against the full-length mean: the stored full runs (seeds 100-102) and, for a 40-min test,
    the 40-min maxima of the other half's seeds paired (two independent 20-min records). Each half
    is scored against a reference the other half makes, so no record is judged by itself.
    ``ks``: the ACER orders compared (None: the library's, ACER_K)."""
    from batsusp.analysis import extremes
    from batsusp.analysis.extremes import stop_laws
    from batsusp.model.design import compile_design, stiffness_set_for

    cache.mkdir(parents=True, exist_ok=True)
    out = {}
    for k, (label, design, spec, exposure_s) in enumerate(pairs(None)):
        name = f"{label} / {spec['standard']} {spec['axis']}"
        rec_s = 1200 if exposure_s <= 2400 else 3600
        stored = _stored_full(name, exposure_s)
        w = []
        for seed in range(STUDY_SEEDS):
            f = cache / f"w_{k}_{seed}_{rec_s}.npy"
            if not f.exists():
                np.save(f, _stream_windows(design, _input(spec, rec_s, seed, full=True), rec_s))
            w.append(np.load(f))
        halves = {"tune": range(0, STUDY_SEEDS // 2), "held_out": range(STUDY_SEEDS // 2, STUDY_SEEDS)}
        laws = stop_laws(design, compile_design(design, stiffness_set_for(design, "vibration")))
        entry = {}
        for m, c in _COLUMN.items():
            if m not in stored:
                continue
            entry[m] = {}
            for half, seeds in halves.items():
                other = [s for s in range(STUDY_SEEDS) if s not in seeds]
                ref = list(stored[m])
                if rec_s * 2 == exposure_s:
                    ref += [_as_metric(design, m, max(w[a][:, c].max(), w[b][:, c].max())) for a, b in zip(other[0::2], other[1::2])]
                ref = float(np.mean(ref))
                for order in ks:
                    key = f"{half}_k{order or extremes.ACER_K}"
                    entry[m][key] = {}
                    for L in STUDY_LENGTHS_S:
                        if L > rec_s:
                            continue
                        n = int(round(L / extremes.WINDOW_S))
                        est = [extremes.exposure_maxima(w[s][:n, c:c + 1], exposure_s, order=order or extremes.ACER_K)
                               for s in seeds]
                        est = [(e["expected"][0], e["upper95"][0]) for e in est]
                        err = np.array([_as_metric(design, m, e) / ref - 1 for e, _ in est])
                        cover = np.mean([_as_metric(design, m, b) >= ref if not m.startswith("min_") else
                                         _as_metric(design, m, b) <= ref for _, b in est])
                        entry[m][key][str(L)] = {"bias": float(err.mean()), "sd": float(err.std(ddof=1)),
                                                 "max_abs": float(np.abs(err).max()),
                                                 "within3": int((np.abs(err) <= 0.03).sum()), "n": int(err.size),
                                                 "bound_covers": float(cover), "reference": ref}
                if m == "peak_accel_z_g":  # read through the stops' force laws, as the rows read it now
                    entry[m][f"{half}_law"] = {}
                    for L in STUDY_LENGTHS_S:
                        if L > rec_s:
                            continue
                        n = int(round(L / extremes.WINDOW_S))
                        err = np.array([_law_peaks(w[s][:n], exposure_s, laws) / ref - 1 for s in seeds])
                        entry[m][f"{half}_law"][str(L)] = {"bias": float(err.mean()), "sd": float(err.std(ddof=1)),
                                                           "max_abs": float(np.abs(err).max()),
                                                           "within3": int((np.abs(err) <= 0.03).sum()),
                                                           "n": int(err.size), "reference": ref}
        out[name] = entry
        print(name, flush=True)
    return _save({"study": out})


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


def _against_target(e: float, se: float) -> str:
    """Whether an error ``e`` (a fraction of the full-length mean, whose standard error is ``se``)
    meets ±3 % whatever the reference's own 95 % uncertainty (1.96 ``se``) hides: ``in``, ``out``,
    or ``open`` where that uncertainty straddles the target."""
    if abs(e) + 1.96 * se <= 0.03:
        return "in"
    return "out" if abs(e) - 1.96 * se > 0.03 else "open"


def _error_cell(e: float, se: float) -> str:
    """An error, % of the full-length mean; ``?`` where the reference's uncertainty leaves it
    open whether it meets ±3 % (:func:`_against_target`)."""
    return f"{100 * e:+.1f} %" + ("?" if _against_target(e, se) == "open" else "")


def table() -> str:
    """The Markdown tables of docs/long_tests.md from benchmarks/results_long_tests.json: per pair
    and metric the error of each default-record seed against the full-length mean (± its standard
    error, over n full runs), then per metric how many cases meet ±3 %, then the verdicts."""
    data = json.loads((ROOT / "benchmarks" / "results_long_tests.json").read_text())
    f3 = lambda xs: " / ".join(f"{x:.3g}" for x in xs)  # noqa: E731
    lines = ["| pair | exposure | metric | full-length mean ± s.e. (n runs; within ±3 % of it) | record's own maximum "
             "(3 seeds) | extrapolated (3 seeds) | error of the extrapolation | 95 % bound |",
             "|---|---|---|---|---|---|---|---|"]
    for p in data.get("pairs", []):
        for m, v in p["metrics"].items():
            se = v.get("full_se", float("nan"))
            lines.append(f"| {p['pair']} | {p['exposure_s'] / 60:g} min | {_SHORT.get(m, m)} | {v['full_mean']:.3g} "
                         f"± {100 * se:.1f} % ({len(v['full'])}; {v.get('full_within3', '')}) | {f3(v['record'])} | "
                         f"{f3(v['expected'])} | {' / '.join(_error_cell(e, se) for e in v['error'])} | "
                         f"{f3(v['upper95'])} |")
    lines += ["", "| exposure | metric | within ±3 % | of them, by more than the reference's uncertainty | "
              "outside ±3 %, by more than it | open (the reference's uncertainty straddles ±3 %) | "
              "full runs within ±3 % of their own mean | reference's s.e. | ±3 % met |", "|---|---|---|---|---|---|---|---|---|"]
    for full_test in (True, False):
        ps = [p for p in data.get("pairs", []) if (p["exposure_s"] in FULL_SEEDS) == full_test]
        for m in METRICS:
            vs = [p["metrics"][m] for p in ps if m in p["metrics"]]
            if not vs:
                continue
            errs = [(e, v.get('full_se', np.nan)) for v in vs for e in v["error"]]
            verdicts = [_against_target(e, se) for e, se in errs]
            within = sum(abs(e) <= 0.03 for e, _ in errs)
            lines.append(f"| {'the standard' if full_test else '10 min'} | {_SHORT.get(m, m)} | "
                         f"{within} / {len(errs)} | {verdicts.count('in')} | {verdicts.count('out')} | "
                         f"{verdicts.count('open')} | "
                         f"{sum(v.get('full_within3', 0) for v in vs)} / {sum(len(v['full']) for v in vs)} | "
                         f"{100 * min(v.get('full_se', np.nan) for v in vs):.1f}–{100 * max(v.get('full_se', np.nan) for v in vs):.1f} % | "
                         f"{'yes' if within == len(errs) else 'no'} |")
    lines += ["", "| pair | exposure | record used, s (seeds 0, 1, 2) | feasible, default input (seeds 0, 1, 2) "
              "| feasible, full length (seeds 100, …) | contradicted |", "|---|---|---|---|---|---|"]
    for p in data.get("pairs", []):
        rec = p["record_s"] if isinstance(p["record_s"], list) else [p["record_s"]] * 3
        feas = p["feasible_full"]
        lines.append(f"| {p['pair']} | {p['exposure_s'] / 60:g} min | {' / '.join(f'{r:g}' for r in rec)} | "
                     f"{p['feasible_default']} | {sum(feas)} of {len(feas)} | {p['contradicted']} |")
    if data.get("memory"):
        lines += ["", "| streamed whole test (GB 38031 z, exposure: full) | peak RSS | before the run | run time |",
                  "|---|---|---|---|"]
        for r in data["memory"]:
            lines.append(f"| {r['duration_s'] / 60:g} min | {r['peak_rss_mib']:.0f} MiB | {r['rss_before_mib']:.0f} MiB | "
                         f"{r['run_s']:.0f} s |")
    return "\n".join(lines) + f"\n\nMachine: {data['machine']}.\n"


def study_table(order: int = 3, before: int = 2) -> str:
    """The record-length tables of docs/long_tests.md from the json's ``study`` (:func:`study`):
    per pair and metric the held-out seeds' error against the full-length mean, bias ± one
    standard deviation [largest |error|], at each record length; then per metric and length the
    held-out cases within ±3 %, ACER of order ``before`` against ``order``."""
    data = json.loads((ROOT / "benchmarks" / "results_long_tests.json").read_text())["study"]
    lengths = [str(L) for L in STUDY_LENGTHS_S]
    lines = ["| pair | metric | " + " | ".join(f"{L} s" for L in lengths) + " |", "|---|---|" + "---|" * len(lengths)]
    for pair, entry in data.items():
        for m, v in entry.items():
            for key, what in ((f"held_out_k{order}", _SHORT.get(m, m)), ("held_out_law", "peak z, stop law")):
                if key not in v:
                    continue
                cells = [f"{100 * x['bias']:+.1f} ± {100 * x['sd']:.1f} [{100 * x['max_abs']:.0f}]" if (x := v[key].get(L))
                         else "" for L in lengths]
                lines.append(f"| {pair} | {what} | " + " | ".join(cells) + " |")
    lines += ["", "| metric | ACER order | " + " | ".join(f"{L} s" for L in lengths) + " |", "|---|---|" + "---|" * len(lengths)]
    for m in _COLUMN:
        for key, what in ((f"held_out_k{before}", f"k = {before}"), (f"held_out_k{order}", f"k = {order}"),
                          ("held_out_law", f"k = {order}, stop law")):
            cells = []
            for L in lengths:
                xs = [e[m][key][L] for e in data.values() if m in e and key in e[m] and L in e[m][key]]
                cells.append(f"{sum(x['within3'] for x in xs)} / {sum(x['n'] for x in xs)}" if xs else "")
            if any(cells):
                lines.append(f"| {_SHORT.get(m, m)} | {what} | " + " | ".join(cells) + " |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    args = sys.argv[1:]
    if "--table" in args:
        print(table())
    elif "--study-table" in args:
        print(study_table())
    elif "--study" in args:
        study(Path(args[args.index("--study") + 1]) if len(args) > args.index("--study") + 1 else ROOT / "benchmarks" / ".study")
    elif "--full" in args:
        t = float(args[args.index("--exposure-s") + 1]) if "--exposure-s" in args else None
        which = {int(x) for x in args[args.index("--pairs") + 1].split(",")} if "--pairs" in args else None
        full_runs(t, which)
    elif "--memory" in args:
        memory(tuple(float(x) for x in args[args.index("--memory") + 1].split(",")) if len(args) > args.index("--memory") + 1
               else (60.0, 600.0, 3600.0))
    else:
        t = float(args[args.index("--exposure-s") + 1]) if "--exposure-s" in args else None
        which = {int(x) for x in args[args.index("--pairs") + 1].split(",")} if "--pairs" in args else None
        main(t, which)
