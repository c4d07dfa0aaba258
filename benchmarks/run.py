"""Sweep engine benchmarks: ``python benchmarks/run.py`` (writes benchmarks/README.md).

Measured in one process, so ratios compare like with like on a shared, noisy machine:

1. kernel throughput (ns per design-step, designs/s) on stacked Design E with its silicone
   stops under the severe shock, sweep metrics on (SRS 1/12 octave 1–200 Hz, 3 axes), for
   batches of 1, 64 and 4096 designs on 1 and 2 threads;
2. the baseline an engineer would otherwise write: ``scipy.integrate.solve_ivp`` over a
   vectorised numpy right-hand side of the same model, on a few designs, and the ratio;
3. ``batsusp sweep configs/stacked.yaml`` end to end: designs/s and the share of time in the kernel;
4. peak memory of planning (enumerating and pruning) 10k- and 100k-design spaces, each in a
   fresh process.

Compile time is excluded (every kernel is called once before it is timed).
"""

from __future__ import annotations

import json
import os
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from batsusp import __version__, sweep  # noqa: E402
from batsusp.core.paths import configs_dir  # noqa: E402
from batsusp.inputs.records import load_input  # noqa: E402
from batsusp.model import kernel  # noqa: E402
from batsusp.model.config import load_config  # noqa: E402
from batsusp.model.design import compile_design, design_from_config  # noqa: E402


def machine() -> str:
    cpu = "unknown CPU"
    try:
        cpu = next(l.split(":", 1)[1].strip() for l in open("/proc/cpuinfo") if l.startswith("model name"))
    except (OSError, StopIteration):
        pass
    return (f"{cpu}, {os.cpu_count()} cores, Python {platform.python_version()}, numpy {np.__version__}, "
            f"numba {numba.__version__}, batsusp {__version__}, {time.strftime('%Y-%m-%d')}")


# --------------------------------------------------------------------------- 1. kernel

def kernel_throughput(design, inp, batches=(1, 64, 4096), threads=(1, 2), repeats=5):
    rows = []
    for nd in batches:
        batch = sweep.make_batch([design] * nd, ["shock"] * nd)
        sweep.run_batch(batch, inp, 1)  # compile or load the cache
        for th in threads:
            numba.set_num_threads(th)
            best = min(_timed(lambda: sweep.run_batch(batch, inp, 1)) for _ in range(repeats if nd < 4096 else 3))
            rows.append({"designs": nd, "threads": th, "seconds": best,
                         "ns_per_design_step": best * 1e9 / (nd * inp.n), "designs_per_s": nd / best})
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return rows


def _timed(fn) -> float:
    t0 = time.perf_counter()
    fn()
    return time.perf_counter() - t0


# --------------------------------------------------------------------------- 2. baseline

def numpy_rhs_factory(arrays, u, dt):
    """The model's right-hand side as an engineer writes it in numpy: vectorised over elements."""
    body = arrays.body  # (its divergence bound is the kernel's guard, not physics)
    m, jx, jy, jz = (float(body[f]) for f in ("mass_kg", "jx_kg_m2", "jy_kg_m2", "jz_kg_m2"))
    dstat, brk = float(body["d_static_m"]), float(body["breakpoint_frac"])
    ip = arrays.iso_pos_m
    props = np.array([arrays.iso_mode(mode) for mode in kernel.ISO_MODES])  # rows x, y, comp, tension: k, c_lo, c_hi, travel
    bp, b = arrays.bump_pos_m, arrays.bumps
    axis, sigma, engage = b["axis"], b["sigma"], b["engage_m"]
    a1, a2, a3, cb = b["a1_n_m"], b["a2_n_m2"], b["a3_n_m3"], b["c_n_s_m"]
    t_grid = np.arange(len(u)) * dt

    def rhs(t, x):
        ut = np.array([np.interp(t, t_grid, u[:, i]) for i in range(3)])
        phi, th, psi = x[3:6]
        p, q, r = x[9:12]
        de = np.array([p + q * phi * th + r * th, q - r * phi, q * phi + r])
        R = np.array([[1, phi * th - psi, th + phi * psi], [psi, phi * th * psi + 1, th * psi - phi], [-th, phi, 1]])
        dphi, dth, dpsi = de
        Rd = np.array([[0, phi * dth + th * dphi - dpsi, dth + phi * dpsi + psi * dphi],
                       [dpsi, phi * psi * dth + phi * th * dpsi + th * psi * dphi, th * dpsi + psi * dth - dphi],
                       [-dth, dphi, 0]])
        d = x[0:3] + ip @ (R - np.eye(3)).T
        v = x[6:9] + ip @ Rd.T
        f = np.empty_like(d)
        for a in (0, 1):
            c = np.where(np.abs(d[:, a]) < brk * props[a, 3], props[a, 1], props[a, 2])
            f[:, a] = -props[a, 0] * d[:, a] - c * v[:, a]
        s = d[:, 2] + dstat
        cc = np.where(s < brk * props[2, 3], props[2, 1], props[2, 2])
        ct = np.where(-s < brk * props[3, 3], props[3, 1], props[3, 2])
        f[:, 2] = np.where(s >= 0, -props[2, 0] * d[:, 2] - cc * v[:, 2],
                           -props[3, 0] * s + props[2, 0] * dstat - ct * v[:, 2])
        F = f.sum(axis=0)
        tau = np.cross(ip, f @ R).sum(axis=0)
        if len(bp):
            db = x[0:3] + bp @ (R - np.eye(3)).T
            vb = x[6:9] + bp @ Rd.T
            idx = np.arange(len(bp))
            e = sigma * db[idx, axis] - engage
            mag = e * (a1 + e * (a2 + e * a3)) + cb * sigma * vb[idx, axis]
            mag = np.where((e > 0) & (mag > 0), mag, 0.0)
            fb = np.zeros_like(db)
            fb[idx, axis] = -sigma * mag
            F = F + fb.sum(axis=0)
            tau = tau + np.cross(bp, fb @ R).sum(axis=0)
        xd = np.empty(12)
        xd[0:3] = x[6:9]
        xd[3:6] = de
        xd[6:9] = F / m - ut
        xd[9] = ((jy - jz) * q * r + tau[0]) / jx
        xd[10] = ((jz - jx) * p * r + tau[1]) / jy
        xd[11] = ((jx - jy) * p * q + tau[2]) / jz
        return xd

    return rhs


def baseline(design, inp, n_designs=2):
    from scipy.integrate import solve_ivp

    arrays = compile_design(design, "shock")
    rhs = numpy_rhs_factory(arrays, inp.accel_m_s2, inp.dt_s)
    times = []
    for _ in range(n_designs):
        t0 = time.perf_counter()
        sol = solve_ivp(rhs, (0, inp.t_s[-1]), np.zeros(12), method="RK45", t_eval=inp.t_s, rtol=1e-6,
                        atol=1e-9, max_step=inp.dt_s)
        times.append(time.perf_counter() - t0)
    # the baseline then needs the outputs the sweep computes; the SRS alone (3 axes, 93 freqs):
    from batsusp.analysis import signals as analysis

    acc = np.array([rhs(t, x)[6:9] + np.array([np.interp(t, inp.t_s, inp.accel_m_s2[:, i]) for i in range(3)])
                    for t, x in zip(sol.t, sol.y.T)])
    t0 = time.perf_counter()
    analysis.srs(acc / 9.81, inp.sample_rate_hz, analysis.srs_freqs(1, 200, 12))
    srs_s = time.perf_counter() - t0
    return {"seconds_per_design": float(np.mean(times)), "nfev": int(sol.nfev), "srs_seconds": srs_s}


# --------------------------------------------------------------------------- 3. end to end

def end_to_end(config):
    """The sweep's wall time, and the same kernel calls replayed alone (both cores, one call at
    a time) afterwards: the share of kernel throughput the whole sweep keeps. (The sweep runs a
    chunk per core with single-threaded kernels so its Python work overlaps the integration, so
    the time inside its kernel calls is not the kernel's own speed.)"""
    calls = []
    real = kernel.sweep_batch

    big = {"hist_g", "win_met", "win_pen_m", "win_state"}  # re-made as zeros on replay

    def recording_kernel(u, dt, coef, n_pad, designs, out, *args, **kw):
        # the inputs and the Outputs as the call found them (a block continues the carry the
        # one before left: state, SRS, metrics), the histories and windows by shape only
        found = [(name, a.shape, a.dtype) if name in big else (name, a.copy())
                 for name, a in zip(kernel.Outputs._fields, out)]
        calls.append(((u, dt, coef, n_pad, designs), found, args,
                      {k: (v.copy() if isinstance(v, np.ndarray) else v) for k, v in kw.items()}))
        real(u, dt, coef, n_pad, designs, out, *args, **kw)

    kernel.sweep_batch = recording_kernel
    try:
        with tempfile.TemporaryDirectory() as out:
            t0, c0 = time.perf_counter(), time.process_time()
            manifest = sweep.run_sweep(config, out)
            total, cpu = time.perf_counter() - t0, time.process_time() - c0
    finally:
        kernel.sweep_batch = real
    t0, c0 = time.perf_counter(), time.process_time()
    for head, found, args, kw in calls:
        out = kernel.Outputs(*(np.zeros(f[1], f[2]) if len(f) == 3 else f[1].copy() for f in found))
        real(*head, out, *args, **kw)
    kernel_alone, kernel_cpu = time.perf_counter() - t0, time.process_time() - c0
    # CPU seconds of all threads, too: on a machine other work shares, the wall times measure
    # the neighbours as much as the sweep, the CPU ratio is the share the sweep's own work allows
    return {"designs": manifest["n_designs"], "seconds": total, "designs_per_s": manifest["n_designs"] / total,
            "kernel_alone_seconds": kernel_alone, "kernel_share": kernel_alone / total, "kernel_calls": len(calls),
            "cpu_seconds": cpu, "kernel_alone_cpu_seconds": kernel_cpu, "kernel_share_cpu": kernel_cpu / cpu}


def python_per_design(config, chunks=(1, 2, 3, 4)):
    """CPU seconds per design of the Python around the kernel (planning excluded): a few of the
    sweep's chunks computed and written in this thread, single-threaded kernel, minus the
    thread time inside its kernel calls. On two cores a sweep keeps about K / (K + P) of the
    kernel's throughput, K and P the kernel's and the Python's CPU per design."""
    from batsusp.sweep.plan import compute_chunk, plan_sweep
    from batsusp.sweep.store import chunk_metadata, write_chunk

    plan = plan_sweep(config)
    chunks = [c for c in chunks if c < plan.n_chunks]
    inside = [0.0]
    real = kernel.sweep_batch

    def timed_kernel(*args, **kw):
        t0 = time.thread_time()
        real(*args, **kw)
        inside[0] += time.thread_time() - t0

    numba.set_num_threads(1)
    kernel.sweep_batch = timed_kernel
    try:
        with tempfile.TemporaryDirectory() as out:
            write_chunk(Path(out), 0, compute_chunk(plan, 0), chunk_metadata(plan))  # warm: compile, first write
            inside[0] = 0.0
            t0 = time.thread_time()
            for c in chunks:
                write_chunk(Path(out), c, compute_chunk(plan, c), chunk_metadata(plan))
            total = time.thread_time() - t0
    finally:
        kernel.sweep_batch = real
        numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    n = sum(plan.chunk_range(c)[1] - plan.chunk_range(c)[0] for c in chunks)
    return {"designs": n, "python_ms_per_design": (total - inside[0]) / n * 1e3,
            "kernel_ms_per_design": inside[0] / n * 1e3}


# --------------------------------------------------------------------------- 4. memory

PLAN_SNIPPET = """
import resource, sys, time, yaml
from batsusp.sweep import plan_sweep
t0 = time.perf_counter()
plan = plan_sweep(sys.argv[1])
print(len(plan.space), plan.space.total, time.perf_counter() - t0, resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024)
"""


def plan_memory(n_extra_values: int):
    """Peak RSS of planning the stacked space widened by one more sweep axis."""
    import yaml

    cfg = yaml.safe_load((configs_dir() / "stacked.yaml").read_text())
    cfg["sweep"]["damping.extra_zeta"] = [round(0.001 * i, 6) for i in range(n_extra_values)]
    cfg["sweep"].pop("isolator.count", None)
    cfg["sweep"]["isolator.count"] = "auto"
    with tempfile.NamedTemporaryFile("w", suffix=".yaml", delete=False) as fh:
        yaml.safe_dump(cfg, fh)
    out = subprocess.run([sys.executable, "-c", PLAN_SNIPPET, fh.name], capture_output=True, text=True, check=True)
    kept, total, secs, rss = out.stdout.split()
    return {"designs": int(total), "kept": int(kept), "seconds": float(secs), "peak_rss_mb": float(rss)}


# --------------------------------------------------------------------------- 5. compile time

COMPILE_SNIPPET = """
import time
from batsusp import sweep
from batsusp.model.config import load_config
from batsusp.model.design import design_from_config
from batsusp.inputs.records import load_input
from batsusp.analysis.simulation import simulate
d = design_from_config(load_config(sys.argv[1])); inp = load_input("severe_shock")
t0 = time.perf_counter(); simulate(d, inp); t1 = time.perf_counter()
sweep.run_batch(sweep.make_batch([d], ["shock"]), inp, 1); t2 = time.perf_counter()
print(t1 - t0, t2 - t1)
"""


def compile_seconds():
    """Cold (empty numba cache) and cached first-call times of simulate and of the sweep kernel."""
    out = {}
    with tempfile.TemporaryDirectory() as cache:
        env = {**os.environ, "NUMBA_CACHE_DIR": cache}
        for label in ("cold", "cached"):
            res = subprocess.run([sys.executable, "-c", "import sys\n" + COMPILE_SNIPPET,
                                  str(configs_dir() / "stacked_E.yaml")], capture_output=True, text=True,
                                 check=True, env=env)
            sim, swp = map(float, res.stdout.split())
            out[label] = {"simulate_s": sim, "sweep_kernel_s": swp}
    return out


def main():
    cfg = load_config(configs_dir() / "stacked_E.yaml")
    design = design_from_config(cfg)
    inp = load_input("severe_shock")
    res = {"machine": machine(), "steps": inp.n}
    print("kernel throughput …", flush=True)
    res["kernel"] = kernel_throughput(design, inp)
    print("solve_ivp baseline …", flush=True)
    res["baseline"] = baseline(design, inp)
    print("end to end …", flush=True)
    res["end_to_end"] = end_to_end(configs_dir() / "stacked.yaml")
    print("end to end, inline-isolator space …", flush=True)
    res["end_to_end_inline"] = end_to_end(ROOT / "benchmarks" / "configs" / "inline_linear.yaml")
    res["python_inline"] = python_per_design(ROOT / "benchmarks" / "configs" / "inline_linear.yaml")
    print("planning memory …", flush=True)
    res["memory"] = [plan_memory(2), plan_memory(17)]
    print("compile time …", flush=True)
    res["compile"] = compile_seconds()
    (ROOT / "benchmarks" / "results.json").write_text(json.dumps(res, indent=1))
    write_readme(res)
    print((ROOT / "benchmarks" / "README.md").read_text())


def _inline_section(res) -> list[str]:
    e = res.get("end_to_end_inline")
    if e is None:
        return []
    out = ["## End to end: a space unlike it (`benchmarks/configs/inline_linear.yaml`)", "",
            f"{e['designs']} designs (an inline isolator mapping, four linear stop groups swept in stiffness and "
            f"engage distance, damping) under one short shock (the severe shock, {res['steps']} samples) in "
            f"{e['seconds']:.1f} s: **{e['designs_per_s']:.0f} designs/s**; its {e['kernel_calls']} kernel calls "
            f"replayed alone take {e['kernel_alone_seconds']:.1f} s: the sweep keeps **{100 * e['kernel_share']:.0f} %** "
            "of the kernel's throughput."]
    p = res.get("python_inline")
    if p is not None:
        k, py = p["kernel_ms_per_design"], p["python_ms_per_design"]
        out[-1] += (f" Measured in one thread on {p['designs']} of its designs, the Python around the kernel "
                    f"(designs, ids, arrays, step plans, rows, Parquet) costs {py:.3f} ms of CPU per design against "
                    f"the kernel's {k:.2f} ms, so on two cores the sweep can keep about K / (K + P) = "
                    f"{100 * k / (k + py):.0f} % of the kernel. A chunk builds its designs from the parts they share "
                    "(`Space.designs`: its 16,384 designs come from 38 built from their configs) "
                    "and computes ids, arrays and step plans once per shared part (`designs_params`, "
                    "`compile_designs`, `stiffest_modes`: engage distances enter no mode, so a chunk plans 16 "
                    "distinct stiff element sets, not 256); `tests/test_rows_chunked.py` holds every column equal "
                    "to the per-design path.")
    return out + [""]


def _kernel_section() -> list[str]:
    """The kernel's A/B against its earlier commits and its profile (``benchmarks/kernel.py``)."""
    path = ROOT / "benchmarks" / "results_kernel.json"
    if not path.exists():
        return []
    res = json.loads(path.read_text())
    ab, prof = res["ab"], res["profile"]
    first = ab["rows"][0]["kernel"]
    lines = ["## The kernel against its earlier commits (`python benchmarks/kernel.py`)", "",
             f"Machine: {res['machine']}; 1-min load {ab['load_1min']:.1f} at the end. {ab['designs']} × stacked "
             f"Design E, severe shock ({ab['steps']} samples, RK4 substeps {ab['substeps']}), sweep metrics on; "
             "each commit's `kernel.py` loaded beside today's in one process and run in turn, best of 5 rounds; "
             "metrics bit-identical to today's: "
             + ", ".join(f"{k} {'yes' if v else '**no**'}" + (
                 f" (within {ab['max_rel_metric_diff'][k]:.0e} relative)" if not v and "max_rel_metric_diff" in ab else "")
                 for k, v in ab["metrics_equal_to_today"].items()) + ".", "",
             f"| kernel | threads | clock | ns per design-step | speed-up against {first} |", "|---|---:|---|---:|---:|"]
    for r in ab["rows"]:
        lines.append(f"| {r['kernel']} | {r['threads']} | {r['clock']} | {r['ns_per_design_step']:.0f} "
                     f"| {r['speedup_vs_first']:.2f}× |")
    whole = prof["whole_ns_per_design_step"]
    lines += ["", f"**Profile by parts** (one thread, process CPU; load {prof['load_1min']:.1f}): each part timed "
              "alone in a compiled loop over the same trajectory; the rest is what the whole run takes beyond them.", "",
              "| part | ns per design-step | share |", "|---|---:|---:|"]
    for name, ns in prof["parts_ns"].items():
        lines.append(f"| {name} | {ns:.0f} | {100 * ns / whole:.0f} % |")
    lines += [f"| **whole run** | **{whole:.0f}** | 100 % |", ""]
    if "rhs_parts_ns" in prof:
        rhs = next(ns for name, ns in prof["parts_ns"].items() if name.startswith("right-hand sides"))
        lines += ["**Inside the right-hand side** (the same calls without the per-isolator loop, without the stop "
                  "faces, without both; the kernel has no trigonometry: its rotation and Euler rates are the "
                  "small-angle products of Eq 5-12 and 5-21..5-23). The per-isolator loop runs at "
                  f"{100 * prof['iso_loop_share_of_rhs_calls']:.0f} % of the trajectory's samples.", "",
                  "| part | ns per design-step | share of the right-hand sides |", "|---|---:|---:|"]
        for name, ns in prof["rhs_parts_ns"].items():
            lines.append(f"| {name} | {ns:.0f} | {100 * ns / rhs:.0f} % |")
        lines.append("")
    if "lanes" in res:
        la = res["lanes"]
        lines += [f"**Designs in SIMD lanes, prototype** (`tests/kernel_lanes.py`: the right-hand side and RK4 "
                  f"step of {la['lanes']} designs per call, branch-free, the stop faces checked in every lane and "
                  "run lane by lane where one may touch; against the kernel's own right-hand side and RK4 step on "
                  "the same designs, one after the other, one thread, process CPU, best of 15; "
                  f"load {la['load_1min']:.1f}). Every lane holds the same design here, so the lanes never "
                  "disagree on a regime: the best case. Without the stop faces (both paths) the battery "
                  "travels further and the isolator loop runs more often.", "",
                  "| stop faces | scalar, ns per design-step | lanes | speed-up | final states |",
                  "|---|---:|---:|---:|---|"]
        for r in la["rows"]:
            same = "bit-identical" if r["bit_identical"] else f"within {r['max_rel_state_diff']:.0e} relative"
            lines.append(f"| {'with' if r['stop_faces'] else 'without'} | {r['scalar_ns']:.0f} | {r['lanes_ns']:.0f} "
                         f"| {r['speedup']:.2f}× | {same} |")
        lines.append("")
    if "contract_off" in res:
        lines += _contract_off_section(res["contract_off"])
    return lines


def _contract_off_section(co: dict) -> list[str]:
    """``benchmarks/kernel.py``'s contract-off experiment: the kernel and the lane prototype with
    LLVM's multiply-add fusion off, against today's."""
    ab, la = co["kernel"], co["lanes"]
    by = {(r["kernel"], r["threads"]): r for r in ab["rows"]}
    off, on = (r["kernel"] for r in ab["rows"][:2])
    lines = ["**Multiply-add fusion off** (`fastmath={\"contract\"}` removed, `FAST = set()`, in an edited copy of "
             "`kernel.py` and of the lane prototype, loaded beside today's in one process"
             + (f"; {co['machine']}" if "machine" in co else "") + "). Why: with fusion on, "
             "LLVM fuses multiplies into adds differently in the lane code and the scalar code, so their states "
             "differ in the last bits, and the sweep's guarantees compare runs made in batches of different "
             "compositions bit for bit.", "",
             "| question | answer |", "|---|---|"]
    for r in la["rows"]:
        same = "**bit-identical**" if r["bit_identical"] else f"not bit-identical: within {r['max_rel_state_diff']:.0e} relative"
        lines.append(f"| lane states against the scalar path, fusion off, stop faces {'on' if r['stop_faces'] else 'off'} "
                     f"| {same} |")
    for t in (1, 2):
        a, b = by[off, t], by[on, t]
        lines.append(f"| the kernel's cost of fusion off, {ab['designs']} × stacked E, severe shock, {t} thread{'s' * (t > 1)} "
                     f"({a['clock']}, best of 5, in turn) | {a['ns_per_design_step']:.0f} against {b['ns_per_design_step']:.0f} "
                     f"ns per design-step: **{100 * (a['seconds'] / b['seconds'] - 1):+.1f} %** |")
    lines.append(f"| its metrics against today's | largest relative difference {ab['max_rel_metric_diff'][off]:.0e} "
                 "(rounding) |")
    if "parts" in co:
        for part, ns in co["parts"]["ns_per_design_step"].items():
            lines.append(f"| {part}, fusion off against on (1 thread, process CPU, in turn; load "
                         f"{co['parts']['load_1min']:.1f}) | {ns[off]:.0f} against {ns[on]:.0f} ns per design-step: "
                         f"**{100 * (ns[off] / ns[on] - 1):+.0f} %** |")
    for r in la["rows"]:
        lines.append(f"| the lanes' speed-up with fusion off, stop faces {'on' if r['stop_faces'] else 'off'} "
                     f"| {r['scalar_ns']:.0f} against {r['lanes_ns']:.0f} ns per design-step: **{r['speedup']:.2f}×** |")
        if "reference_scalar_ns" in r:
            lines.append(f"| the same unfused lanes against today's fused scalar path, stop faces "
                         f"{'on' if r['stop_faces'] else 'off'} | {r['reference_scalar_ns']:.0f} against "
                         f"{r['lanes_ns']:.0f} ns per design-step: **{r['speedup_vs_reference']:.2f}×** |")
    if "parts" in co and "reference_scalar_ns" in la["rows"][-1]:
        whole = co["parts"]["ns_per_design_step"]["whole batch run"]
        r = la["rows"][-1]
        est = whole[off] - r["scalar_ns"] + r["lanes_ns"]
        lines.append(f"| a lane kernel with fusion off, estimated: the unfused batch run with its right-hand sides and RK4 "
                     f"({r['scalar_ns']:.0f} ns, the prototype's scalar path, stop faces on) replaced by the lanes' "
                     f"({r['lanes_ns']:.0f} ns); every lane the same design, the best case | {est:.0f} ns per design-step "
                     f"against today's {whole[on]:.0f}: **{whole[on] / est:.2f}×** |")
    lines += ["", f"1-min load {ab['load_1min']:.1f} after the kernel's rounds, {la['load_1min']:.1f} after the lanes'. "
              "The gate for folding the lanes into the kernel was fusion off costing it ≤ ~5 %; they were not "
              "folded in (docs/performance.md).", "",
              "Found on the way: numba gives a compiled function that states no `fastmath` the flags of the "
              "function whose compilation first needs it, and caches that compile. `design_aux` stated none, so "
              "when the lane benchmark's setup called it from Python before any sweep had run on an empty cache, "
              "every later sweep loaded a `design_aux` without fusion: metrics 1e-12 relative away from three "
              "fresh compiles (empty `NUMBA_CACHE_DIR`, `PYTHONHASHSEED` 1, 1 and 2), which agreed with each other "
              "and with the baselines' caches. Reproduced by calling `design_aux` first in a fresh process. "
              "`design_aux` and `srs_work` now state `fastmath=FAST` (tests/test_kernel_flags.py); a fresh process "
              "that calls `design_aux` first now gives the fresh compiles' bits. A fresh compile of the sweep "
              "kernel (its first `sweep_batch` call, 4 designs, load 0.2–2.0) took 68–71 s with fusion on (69 s "
              "after the change) and 75–77 s with it off.", ""]
    return lines


def write_readme(res):
    k2 = min((r for r in res["kernel"] if r["threads"] == 2), key=lambda r: r["ns_per_design_step"])
    per_design_kernel = k2["seconds"] / k2["designs"]
    ratio = res["baseline"]["seconds_per_design"] / per_design_kernel
    e = res["end_to_end"]
    lines = [
        "# Benchmarks", "",
        "`python benchmarks/run.py` rebuilds this page (and `results.json`). Compile time excluded.", "",
        f"Machine: {res['machine']}.", "",
        f"## Kernel throughput: stacked Design E, silicone stops, severe shock ({res['steps']} steps), sweep metrics on", "",
        "| designs | threads | ns per design-step | designs/s | wall [s] |", "|---:|---:|---:|---:|---:|",
    ]
    for r in res["kernel"]:
        lines.append(f"| {r['designs']} | {r['threads']} | {r['ns_per_design_step']:.0f} | {r['designs_per_s']:.1f} "
                     f"| {r['seconds']:.3f} |")
    b = res["baseline"]
    lines += ["", *_kernel_section(), "## Against the baseline an engineer would write", "",
              "`scipy.integrate.solve_ivp` (RK45, rtol 1e-6, max_step = the 0.5 ms sample interval so it sees "
              "the input) over a vectorised numpy right-hand side of the same model, same design and input, "
              "same process:", "",
              "| | seconds per design |", "|---|---:|",
              f"| solve_ivp + numpy ({b['nfev']} RHS calls) | {b['seconds_per_design']:.2f} |",
              f"| batsusp kernel, best 2-thread batch ({k2['designs']} designs) | {per_design_kernel * 1e3:.3f} ms |",
              f"| **ratio** | **{ratio:,.0f}×** |", "",
              f"(The baseline's time excludes its SRS, which alone takes another {b['srs_seconds']:.3f} s per design.)", "",
              "## End to end: `batsusp sweep configs/stacked.yaml`", "",
              f"{e['designs']} designs × 3 inputs (severe, typical shock, 60-s vibration) in {e['seconds']:.1f} s: "
              f"**{e['designs_per_s']:.0f} designs/s**. The same {e['kernel_calls']} kernel calls replayed alone "
              f"(both cores, one call at a time) take {e['kernel_alone_seconds']:.1f} s: the sweep keeps "
              f"**{100 * e['kernel_share']:.0f} %** of the kernel's throughput. (It runs one chunk per core with a "
              "single-threaded kernel, which releases the GIL, so a chunk's Python work overlaps another's "
              "integration; time spent inside its kernel calls is therefore not the kernel's own speed.)", "",
              *_inline_section(res),
              "## Peak memory of planning a sweep (enumeration + static pruning, fresh process)", "",
              "| designs in the space | after pruning | seconds | peak RSS [MB] |", "|---:|---:|---:|---:|"]
    for m in res["memory"]:
        lines.append(f"| {m['designs']} | {m['kept']} | {m['seconds']:.1f} | {m['peak_rss_mb']:.0f} |")
    if "compile" in res:
        c = res["compile"]
        lines += ["", "## Compile time (first call in a fresh process)", "",
                  "| numba cache | `simulate` | sweep kernel |", "|---|---:|---:|",
                  f"| empty | {c['cold']['simulate_s']:.1f} s | {c['cold']['sweep_kernel_s']:.1f} s |",
                  f"| warm (`cache=True`) | {c['cached']['simulate_s']:.2f} s | {c['cached']['sweep_kernel_s']:.2f} s |"]
    mem = res["memory"]
    flat = mem[-1]["peak_rss_mb"] <= 1.1 * mem[0]["peak_rss_mb"] and mem[-1]["peak_rss_mb"] < 2048
    ok = lambda c: "met" if c else "**not met**"  # noqa: E731
    lines += ["", "## Against the targets of the sweep issue", "",
              "| target | measured | |", "|---|---:|---|",
              f"| ≤ 250 ns per design-step on 2 cores | {k2['ns_per_design_step']:.0f} ns "
              f"| {ok(k2['ns_per_design_step'] <= 250)} |",
              f"| ≥ 3000× faster per design than solve_ivp | {ratio:,.0f}× | {ok(ratio >= 3000)} |",
              f"| end to end ≥ 90 % of kernel throughput, stacked | {100 * e['kernel_share']:.0f} % | {ok(e['kernel_share'] >= 0.9)} |",
              *([f"| end to end ≥ 90 % of kernel throughput, 16k inline-isolator space | "
                 f"{100 * res['end_to_end_inline']['kernel_share']:.0f} % | {ok(res['end_to_end_inline']['kernel_share'] >= 0.9)} |"]
                if "end_to_end_inline" in res else []),
              f"| planning memory flat in designs, < 2 GB | {mem[0]['peak_rss_mb']:.0f} → {mem[-1]['peak_rss_mb']:.0f} MB "
              f"| {ok(flat)} |",
              "", "How the kernel gets there (`src/batsusp/model/kernel.py`): one design per thread, its working set "
              "(state, RK4 stages, the SRS filter bank) ~12 KB, in L1. The isolators are summed in closed form "
              "in their common regime (low damping, compression) from per-design point sums and second "
              "moments, and the per-isolator loop, which adds each isolator's departure from that regime, is "
              "skipped when the box around the isolator points proves there is none; stop faces are skipped "
              "the same way when their box cannot reach the engage distance. The SRS filters take four "
              "samples per pass with their state in registers, vectorised across the 276 filters (92 per "
              "axis; AVX-512 here), and the residual after the record runs a filter on only while its free-decay envelope "
              "can still beat its peak. Each shortcut gives the plain computation's result (the skips "
              "exactly, the closed-form sums to rounding), and a test holds each against it. "
              "Vectorising across designs instead (designs in SIMD lanes, the issue's first "
              "suggestion) was tried before with a branch per lane and ran 2× slower; the branch-free "
              "prototype above (`tests/kernel_lanes.py`) is not yet the kernel.", ""]
    path = ROOT / "benchmarks" / "README.md"
    old = path.read_text() if path.exists() else ""
    # this script owns the page up to the frequency section; from there on the sections belong
    # to benchmarks/frequency.py, step_control.py and uncertainty.py, kept as they were last written
    start = "<!-- frequency:start -->"
    rest = old[old.index(start):] if start in old else ""
    path.write_text("\n".join(lines) + rest)


if __name__ == "__main__":
    main()
