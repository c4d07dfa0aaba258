"""The sweep kernel against earlier commits of itself, in one process, and its profile by parts.

``python benchmarks/kernel.py [--baseline REV ...] [--designs N]`` writes ``results_kernel.json``
and the kernel section of ``benchmarks/README.md`` (through ``run.py``'s page).

1. **A/B**: ``src/batsusp/model/kernel.py`` as committed at each baseline revision (default: the
   kernel the speed issue measured, 32b5bac, and the last one before this change, 2f3fa15) is
   loaded as a module of its own next to today's, and each integrates the same batch (stacked
   Design E with its silicone stops, severe shock, sweep metrics on) in turn, round after round;
   the best of each is kept. Their metrics must be bit-identical. One thread is timed by process
   CPU time (what the machine's other load does not inflate), two threads by the wall clock.
2. **Profile by parts**: each part of one design's run timed alone in a compiled loop over the
   same trajectory — the SRS filter bank, the right-hand side (four per RK4 step), the
   per-sample metrics — and the rest (RK4 stage arithmetic, probes, state checks, the loop) as
   what the whole run takes beyond them; inside the right-hand side, the per-isolator loop and
   the stop faces by difference (the same calls without them).
3. **Designs in SIMD lanes**: the prototype in ``tests/kernel_lanes.py`` (right-hand side and
   RK4 step for 8 designs per call, with and without the stop faces) against the kernel's scalar path on the same
   work.
4. **Multiply-add fusion off**: copies of ``kernel.py`` and of the prototype with ``FAST = set()``
   (numba's ``fastmath={"contract"}`` removed), loaded beside today's: whether the lanes' states are
   then bit-identical to the scalar path's, what the change costs the kernel (1. on the two), and the
   lanes' speed-up left (3. on the copies).
"""

from __future__ import annotations

import argparse
import importlib.util
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from types import SimpleNamespace

import numba
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "benchmarks"))
sys.path.insert(0, str(ROOT / "tests"))  # kernel_parts: the loops that time the kernel's parts alone

import kernel_lanes  # noqa: E402
import kernel_parts  # noqa: E402
from kernel_parts import metrics_alone, rhs_alone, srs_alone  # noqa: E402

from batsusp import sweep  # noqa: E402
from batsusp.core.paths import configs_dir  # noqa: E402
from batsusp.inputs.records import load_input  # noqa: E402
from batsusp.model import kernel as K  # noqa: E402
from batsusp.model.config import load_config  # noqa: E402
from batsusp.model.design import design_from_config  # noqa: E402
from batsusp.sweep.batch import srs_setup  # noqa: E402

DEFAULT_BASELINES = ("32b5bac", "2f3fa15")
_PATHS = ("src/batsusp/model/kernel.py", "src/batsusp/kernel.py")  # after and before the folder move


def _kernel_at(rev: str, folder: Path):
    """The kernel module as committed at ``rev``, imported under a name of its own (it imports
    nothing from the package, so an old copy runs beside today's)."""
    for path in _PATHS:
        try:
            src = subprocess.check_output(["git", "-C", str(ROOT), "show", f"{rev}:{path}"], stderr=subprocess.DEVNULL)
            break
        except subprocess.CalledProcessError:
            continue
    else:
        raise SystemExit(f"Error: --baseline: no kernel at revision {rev!r}")
    return _module_from_source(f"kernel_{rev}", src, folder)


def _module_from_source(name: str, src: bytes, folder: Path):
    """Source ``src`` imported as module ``name`` from a file in ``folder`` (rewritten only when
    it changed, so numba's cache of it stays valid)."""
    file = folder / f"{name}.py"
    if not file.exists() or file.read_bytes() != src:
        file.write_bytes(src)
    spec = importlib.util.spec_from_file_location(name, file)
    mod = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = mod  # numba's cache finds its functions' module by name
    spec.loader.exec_module(mod)
    return mod


def _edited(path: Path, old: str, new: str) -> bytes:
    """The text of ``path`` with its one occurrence of ``old`` replaced by ``new``."""
    src = path.read_text()
    if src.count(old) != 1:
        raise SystemExit(f"Error: {path.name}: expected one {old!r}, found {src.count(old)}")
    return src.replace(old, new).encode()


def _caller(mod, d, inp, coef, n_pad, n_freq):
    """A no-argument call of ``mod``'s batch kernel on designs ``d``, and the metrics it fills."""
    n = d.x0.shape[0]
    if "window" in mod._sweep_batch.py_func.__code__.co_varnames:
        out = mod.Outputs.empty(n, n_freq, d.bumps.shape[1], d.probes.shape[1], 0, 0)
        return (lambda: mod.sweep_batch(inp.accel_m_s2, inp.dt_s, coef, n_pad, d, out, 0)), out.metrics
    met = np.zeros(n, mod.METRICS)
    outs = (met, np.zeros((n, 3, n_freq)), np.zeros((n, d.bumps.shape[1])), np.zeros((n, d.probes.shape[1])),
            np.zeros((n, 0, 3)))
    return (lambda: mod._sweep_batch(inp.accel_m_s2, inp.dt_s, coef, n_pad, *d, *outs)), met


def _folder() -> Path:
    folder = Path(tempfile.gettempdir()) / "batsusp-kernel-baselines"
    folder.mkdir(exist_ok=True)
    return folder


def ab(baselines, n_designs: int, rounds: int = 5) -> dict:
    """Each baseline revision's kernel against today's (:func:`_ab`)."""
    return _ab([(rev, _kernel_at(rev, _folder())) for rev in baselines] + [("today", K)], n_designs, rounds)


def _ab(kernels, n_designs: int, rounds: int = 5) -> dict:
    """``kernels`` (name, module), the last the reference, each integrating the same batch in
    turn, round after round, best of ``rounds``; one thread by process CPU, two by the wall clock."""
    design = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    inp = load_input("severe_shock")
    d = sweep.make_batch([design] * n_designs, ["shock"] * n_designs).designs
    freqs, coef, n_pad = srs_setup(inp.sample_rate_hz)
    calls = [(name, *_caller(mod, d, inp, coef, n_pad, freqs.size)) for name, mod in kernels]
    for _, call, _ in calls:
        call()  # compile or load the cache
    ref = calls[-1][2]
    equal = {name: all(np.array_equal(met[f], ref[f]) for f in ref.dtype.names) for name, _, met in calls}
    floats = [f for f in ref.dtype.names if ref.dtype[f].kind == "f"]
    rel = {name: max(float(np.max(np.abs(met[f] - ref[f]) / np.maximum(np.abs(ref[f]), 1e-300))) for f in floats)
           for name, _, met in calls}
    rows = []
    for threads, clock in ((1, time.process_time), (2, time.perf_counter)):
        numba.set_num_threads(threads)
        best = {name: np.inf for name, _, _ in calls}
        for _ in range(rounds):
            for name, call, _ in calls:
                t0 = clock()
                call()
                best[name] = min(best[name], clock() - t0)
        for name, _, _ in calls:
            rows.append({"kernel": name, "threads": threads, "clock": "process CPU" if threads == 1 else "wall",
                         "seconds": best[name], "ns_per_design_step": best[name] * 1e9 / (n_designs * inp.n),
                         "speedup_vs_first": best[calls[0][0]] / best[name]})
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return {"designs": n_designs, "steps": inp.n, "substeps": sorted(set(d.substeps.tolist())),
            "metrics_equal_to_today": equal,
            "max_rel_metric_diff": rel, "rows": rows, "load_1min": os.getloadavg()[0]}


# --------------------------------------------------------------------------- profile by parts

def _trajectory(n_designs: int) -> SimpleNamespace:
    """The profile's case: ``n_designs`` × stacked Design E under the severe shock (``batch``,
    ``inp``, the SRS bank ``coef``, ``n_pad``, ``n_freq``), and one design's parts (``body``,
    ``iso``, ``iso_pos``, ``bumps``) with its trajectory by :func:`batsusp.model.kernel.integrate`
    (``states``, ``forces``, the body accelerations ``g`` in g) for the parts timed alone."""
    design = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    inp = load_input("severe_shock")
    batch = sweep.make_batch([design] * n_designs, ["shock"] * n_designs)
    d = batch.designs
    freqs, coef, n_pad = srs_setup(inp.sample_rate_hz)
    ni, nb = int(d.n_iso[0]), int(d.n_bump[0])
    body, iso = d.body[0], d.isolators[0]
    iso_pos, bumps = np.ascontiguousarray(d.iso_pos_m[0, :ni]), np.ascontiguousarray(d.bumps[0, :nb])
    states, forces = np.zeros((inp.n, 12)), np.zeros((inp.n, 3))
    K.integrate(d.x0[0], inp.accel_m_s2, inp.dt_s, int(d.substeps[0]), body, iso, iso_pos, bumps, states, forces)
    g = np.ascontiguousarray(forces / body["mass_kg"] / K.G_M_S2)
    return SimpleNamespace(batch=batch, inp=inp, coef=coef, n_pad=n_pad, n_freq=freqs.size, body=body, iso=iso,
                           iso_pos=iso_pos, bumps=bumps, states=states, forces=forces, g=g)

def profile(n_designs: int = 64, rounds: int = 5) -> dict:
    t = _trajectory(n_designs)
    batch, inp, d, coef = t.batch, t.inp, t.batch.designs, t.coef
    body, iso, iso_pos, bumps, states, forces, g = t.body, t.iso, t.iso_pos, t.bumps, t.states, t.forces, t.g
    rhs_per_sample = 4 * int(d.substeps[0])
    parts = {
        "whole run": lambda: sweep.run_batch(batch, inp),
        "SRS filter bank": lambda: srs_alone(g, coef, n_designs),
        f"right-hand sides ({rhs_per_sample} per sample)":
            lambda: rhs_alone(states, inp.accel_m_s2, body, iso, iso_pos, bumps, n_designs, rhs_per_sample),
        "per-sample metrics": lambda: metrics_alone(states, forces, body, iso, iso_pos, bumps, n_designs),
    }
    # inside the right-hand side: the same calls without the per-isolator loop, without the stop
    # faces, and without both (what is left: kinematics, the closed-form isolator sums, the bounds)
    rhs_without = {(loop, faces): (lambda loop=loop, faces=faces: rhs_alone(
        states, inp.accel_m_s2, body, iso, iso_pos, bumps, n_designs, rhs_per_sample, loop, faces))
        for loop, faces in ((False, True), (True, False), (False, False))}
    numba.set_num_threads(1)
    best = {}
    for name, fn in (*parts.items(), *rhs_without.items()):
        fn()
        best[name] = min(_cpu(fn) for _ in range(rounds)) * 1e9 / (n_designs * inp.n)
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    whole = best.pop("whole run")
    inside = {key: best.pop(key) for key in rhs_without}
    rhs_all = best[f"right-hand sides ({rhs_per_sample} per sample)"]
    best["the rest: RK4 stage arithmetic, input interpolation, probes, state checks, the loop"] = whole - sum(best.values())
    rhs_parts = {"kinematics, closed-form isolator sums, bounds (no loop, no faces)": inside[False, False],
                 "the per-isolator loop (all − without it)": rhs_all - inside[False, True],
                 "the stop faces (all − without them)": rhs_all - inside[True, False]}
    return {"whole_ns_per_design_step": whole, "parts_ns": best, "rhs_parts_ns": rhs_parts,
            "iso_loop_share_of_rhs_calls": _loop_share(states, d, iso_pos, bumps),
            "load_1min": os.getloadavg()[0]}


def _loop_share(states, d, iso_pos, bumps) -> float:
    """The share of the trajectory's samples at which the per-isolator loop runs (the box around
    the isolators does not prove them all in the common regime; RK4's stages, which need no
    travel maxima, skip it exactly then)."""
    body, iso = d.body[0], d.isolators[0]
    sums, _ = K.design_aux(body, iso_pos, bumps)
    brk = body["breakpoint_frac"] * np.array([K.iso_mode(iso, m)[3] for m in K.ISO_MODES])
    runs = 0
    for x in states:
        lim_x, lim_y, s_lo, s_hi = K.isolator_bounds(x, K.rotation(x[3], x[4], x[5]), body, sums[0])
        m = K.BOUND_MARGIN_M
        runs += not ((lim_x + m < brk[0]) and (lim_y + m < brk[1]) and (s_lo - m >= 0.0) and (s_hi + m < brk[2]))
    return runs / states.shape[0]


# --------------------------------------------------------------------------- designs in SIMD lanes

def lanes(rounds: int = 15, mod=kernel_lanes, reference=None) -> dict:
    """The lane prototype (tests/kernel_lanes.py: the right-hand side and RK4 step for 8 designs
    per call) against the kernel's scalar right-hand side and RK4 step on the same 8 designs, one
    after the other, one thread, process CPU; without the stop faces and with them; their final
    states compared. ``mod`` is the prototype's module (an edited copy, :func:`contract_off`);
    ``reference``, when given, another whose scalar path is timed in the same rounds."""
    design = design_from_config(load_config(configs_dir() / "stacked_E.yaml"))
    inp = load_input("severe_shock")
    d = sweep.make_batch([design], ["shock"]).designs
    ni, nb = int(d.n_iso[0]), int(d.n_bump[0])
    body, iso = d.body[0], d.isolators[0]
    iso_pos, bumps = np.ascontiguousarray(d.iso_pos_m[0, :ni]), np.ascontiguousarray(d.bumps[0, :nb])
    n_l, sub = mod.L, int(d.substeps[0])
    rows = []
    numba.set_num_threads(1)
    for faces in (False, True):
        w0, *lane_args = mod.lane_arrays(body, iso, iso_pos, bumps, d.x0[0], faces)
        x_lanes, x_scalar = np.zeros((n_l, 12)), np.zeros((n_l, 12))
        calls = {"scalar": lambda: mod.run_scalar(d.x0[0], inp.accel_m_s2, inp.dt_s, sub, body, iso, iso_pos,
                                                           bumps, x_scalar, n_l, faces),
                 "lanes": lambda: mod.run_lanes(w0.copy(), *lane_args, inp.accel_m_s2, inp.dt_s, sub, x_lanes)}
        if reference is not None:
            calls["reference"] = lambda: reference.run_scalar(d.x0[0], inp.accel_m_s2, inp.dt_s, sub, body, iso,
                                                              iso_pos, bumps, np.zeros((n_l, 12)), n_l, faces)
        best = {name: np.inf for name in calls}
        for fn in calls.values():
            fn()
        for _ in range(rounds):
            for name, fn in calls.items():
                best[name] = min(best[name], _cpu(fn))
        ns = {name: t * 1e9 / (n_l * inp.n) for name, t in best.items()}
        rows.append({"stop_faces": faces, "scalar_ns": ns["scalar"], "lanes_ns": ns["lanes"],
                     "speedup": ns["scalar"] / ns["lanes"],
                     "max_rel_state_diff": float(np.max(np.abs(x_lanes - x_scalar) / np.abs(x_scalar))),
                     "bit_identical": bool(np.array_equal(x_lanes, x_scalar))})
        if reference is not None:
            rows[-1].update(reference_scalar_ns=ns["reference"], speedup_vs_reference=ns["reference"] / ns["lanes"])
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    return {"lanes": n_l, "fastmath": sorted(mod.FAST), "rows": rows, "load_1min": os.getloadavg()[0]}


# --------------------------------------------------------------------------- FMA contraction off

def contract_off(n_designs: int, rounds: int = 5) -> dict:
    """The kernel and the lane prototype with numba's ``fastmath={"contract"}`` removed
    (``FAST = set()``: LLVM may no longer fuse a multiply and an add into one FMA), loaded as
    modules of their own beside today's: is the lane path then bit-identical to the scalar one,
    what does the change cost the kernel (today's sweep batch against the edited copy, in turn),
    and what is left of the lanes' speed-up."""
    folder = _folder()
    k_off = _module_from_source("kernel_contract_off", _edited(
        ROOT / "src" / "batsusp" / "model" / "kernel.py", 'FAST = {"contract"}', "FAST = set()"), folder)
    lanes_off = _module_from_source("kernel_lanes_contract_off", _edited(
        ROOT / "tests" / "kernel_lanes.py", "from batsusp.model import kernel as K", "import kernel_contract_off as K"),
        folder)
    parts_off = _module_from_source("kernel_parts_contract_off", _edited(
        ROOT / "tests" / "kernel_parts.py", "from batsusp.model import kernel as K", "import kernel_contract_off as K"),
        folder)
    return {"kernel": _ab([("contract off", k_off), ("today (contract on)", K)], n_designs, rounds),
            "parts": _parts_ab({"contract off": (k_off, parts_off), "today (contract on)": (K, kernel_parts)}),
            "lanes": lanes(mod=lanes_off, reference=kernel_lanes)}


def _parts_ab(kernels: dict, n_designs: int = 64, rounds: int = 5) -> dict:
    """The parts of :func:`profile` (the whole batch run, the SRS bank, the right-hand sides, the
    per-sample metrics, each alone) for each of ``kernels`` (name: (kernel module, its
    ``kernel_parts`` module)), in turn, round after round; one thread, process CPU, best of
    ``rounds``; ns per design-step by part, then by kernel."""
    t = _trajectory(n_designs)
    inp, d, coef, n_pad, n_freq = t.inp, t.batch.designs, t.coef, t.n_pad, t.n_freq
    body, iso, iso_pos, bumps, states, forces, g = t.body, t.iso, t.iso_pos, t.bumps, t.states, t.forces, t.g
    per_sample = 4 * int(d.substeps[0])
    calls = {}
    for name, (kmod, parts) in kernels.items():
        calls["whole batch run", name] = _caller(kmod, d, inp, coef, n_pad, n_freq)[0]
        calls["SRS filter bank", name] = lambda p=parts: p.srs_alone(g, coef, n_designs)
        calls[f"right-hand sides ({per_sample} per sample)", name] = lambda p=parts: p.rhs_alone(
            states, inp.accel_m_s2, body, iso, iso_pos, bumps, n_designs, per_sample)
        calls["per-sample metrics", name] = lambda p=parts: p.metrics_alone(
            states, forces, body, iso, iso_pos, bumps, n_designs)
    numba.set_num_threads(1)
    for fn in calls.values():
        fn()
    best = dict.fromkeys(calls, np.inf)
    for _ in range(rounds):
        for key, fn in calls.items():
            best[key] = min(best[key], _cpu(fn))
    numba.set_num_threads(numba.config.NUMBA_NUM_THREADS)
    out = {}
    for (part, name), t in best.items():
        out.setdefault(part, {})[name] = t * 1e9 / (n_designs * inp.n)
    return {"ns_per_design_step": out, "load_1min": os.getloadavg()[0]}


def _cpu(fn) -> float:
    t0 = time.process_time()
    fn()
    return time.process_time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--baseline", action="append", help="a git revision (repeatable); default 32b5bac and 2f3fa15")
    ap.add_argument("--designs", type=int, default=256)
    a = ap.parse_args()
    from run import machine, write_readme  # noqa: PLC0415 (run.py's page carries this section)
    res = {"machine": machine(), "ab": ab(a.baseline or DEFAULT_BASELINES, a.designs), "profile": profile(),
           "lanes": lanes(), "contract_off": contract_off(a.designs)}
    (ROOT / "benchmarks" / "results_kernel.json").write_text(json.dumps(res, indent=1))
    write_readme(json.loads((ROOT / "benchmarks" / "results.json").read_text()))
    print(json.dumps(res, indent=1))


if __name__ == "__main__":
    main()
