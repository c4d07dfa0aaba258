"""Convergence study behind the step bound ``batsusp.model.steps.OMEGA_H_MAX``.

For every case (a design under a shock input) and every candidate bound b, the design runs
with the fewest substeps that keep ω_max·h ≤ b (ω_max from ``batsusp.model.steps.stiffest_mode``)
and again with 4× those substeps; the table gives the worst relative difference between the
two over the verdict's metrics:

- peak battery acceleration per axis, relative to the largest of the three;
- maximax SRS per axis and frequency, relative to the largest SRS value of the three axes;
- isolator travel per mode, as a fraction of rated travel (difference in fractions);
- wall clearance margin per direction, relative to that clearance;
- silicone strain per group, relative to a 60 % rated strain.

Cases: the shipped designs (stacked Design E and single Design F with their stops, a sample of
``configs/stacked.yaml`` and ``configs/single.yaml``), and stacked Design E with linear top and
bottom stops from 1e6 to 1e14 N/m (the stiff-stop sweep of issue 9), under the shipped severe
and typical shocks (2000 samples/s).

The rule for the bound (:func:`choose_bound`): the largest candidate b at which

1. RK4's own error over one period of a linear mode at ω·h = b is at most 1 %
   (:func:`rk4_period_error`, analytic: the amplification factor of RK4 on ẏ = iωy, an
   independent reference for the stiffest linearised mode the substeps are planned on), and
2. every shipped case whose finer run is feasible stays within 1 % of its 4× finer step.

The stiff-stop cases are printed but do not enter the rule: a pack rattling between stiff
stops does not converge at any bound (contacts make RK4 first order), which is why the sweep
and ``simulate`` run the step check on every feasible run with stop contact.

    python benchmarks/convergence.py [--quick]     # runs the cases, writes benchmarks/convergence.json
    python benchmarks/convergence.py --from-json   # the rule and the tables on the stored rows, no runs
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "src"))

from batsusp.inputs.records import load_input  # noqa: E402
from batsusp.model.config import load_config  # noqa: E402
from batsusp.model.design import BumpGroup, compile_design, design_from_config, stiffness_set_for  # noqa: E402
from batsusp.model.steps import OMEGA_H_MAX, step_difference, stiffest_mode, substeps_needed  # noqa: E402
from batsusp.sweep import evaluate_designs, plan_sweep  # noqa: E402

BOUNDS = (0.25, 0.5, 0.6, 0.75, 1.0, 1.5, 2.0)
STIFFNESSES = (1e6, 1e7, 1e8, 1e9, 1e10, 1e12, 1e14)


def cases(quick: bool):
    e = design_from_config(load_config("stacked_E"))
    f = design_from_config(load_config("single_F"))
    out = [("stacked E (Table 7-2 stops)", e), ("single F (Table 7-4 stops)", f)]
    for cfg in ("stacked.yaml", "single.yaml"):
        plan = plan_sweep(cfg)
        n = 3 if quick else 8
        for i in np.linspace(0, len(plan.space) - 1, n).astype(int):
            out.append((f"{cfg} #{i}", plan.space.design(int(i))))
    for k in STIFFNESSES[::2] if quick else STIFFNESSES:
        bumps = {g: BumpGroup(g, [1, 5, 26, 30], 0.5, stiffness_n_m=k) for g in ("top", "bottom")}
        out.append((f"stacked E, linear top/bottom {k:.0e} N/m", dataclasses.replace(e, bumps=bumps)))
    return out


def rk4_period_error(omega_h: float) -> float:
    """|R(iωh)^N − 1| over one period (N = 2π/(ωh) steps) of RK4 on ẏ = iωy: the relative error
    a linear mode integrated at ω·h carries after one period (amplitude and phase together)."""
    z = 1j * omega_h
    r = 1 + z + z ** 2 / 2 + z ** 3 / 6 + z ** 4 / 24
    return float(abs(r ** (2 * np.pi / omega_h) - 1))


def is_stiff_case(name: str) -> bool:
    return name.startswith("stacked E, linear")


def choose_bound(rows, tol: float = 0.01):
    """The largest candidate bound that meets both conditions of the module docstring (None if none)."""
    ok = []
    for b in BOUNDS:
        shipped = [r["max_rel_error"] for r in rows if r["bound"] == b and r["feasible_fine"]
                   and not is_stiff_case(r["case"])]
        if rk4_period_error(b) <= tol and max(shipped, default=0.0) <= tol:
            ok.append(b)
    return max(ok) if ok else None


def report(rows):
    print("RK4 error over one period of a linear mode: "
          + ", ".join(f"ω·h {b:g}: {rk4_period_error(b):.2%}" for b in BOUNDS))
    for b in BOUNDS:
        shipped = [r for r in rows if r["bound"] == b and r["feasible_fine"] and not is_stiff_case(r["case"])]
        worst = max(shipped, key=lambda r: r["max_rel_error"])
        stiff = [r["max_rel_error"] for r in rows if r["bound"] == b and is_stiff_case(r["case"])]
        print(f"ω·h ≤ {b:g}: shipped cases feasible at the finer step, worst {worst['max_rel_error']:.2%} "
              f"({worst['case']}, {worst['input']}); stiff-stop cases up to {max(stiff, default=0.0):.2%}")
    print(f"bound by the rule: {choose_bound(rows)} (batsusp.model.steps.OMEGA_H_MAX = {OMEGA_H_MAX})")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--quick", action="store_true", help="fewer cases (a smoke run)")
    ap.add_argument("--from-json", action="store_true", help="apply the rule to benchmarks/convergence.json, run nothing")
    args = ap.parse_args()
    if args.from_json:
        report(json.loads((Path(__file__).parent / "convergence.json").read_text())["rows"])
        return
    inputs = [load_input("severe_shock"), load_input("typical_shock")]
    rows = []
    t0 = time.perf_counter()
    for name, design in cases(args.quick):
        for inp in inputs:
            arrays = compile_design(design, stiffness_set_for(design, inp.kind))
            omega = stiffest_mode(design, arrays).omega_rad_s
            for bound in BOUNDS:
                n = substeps_needed(omega, inp.dt_s, bound)
                coarse, fine = (dataclasses.replace(design, substeps=s) for s in (n, 4 * n))
                a, b = evaluate_designs([coarse, fine], [inp], step_check=False)
                err, where = step_difference(a, b)
                rows.append({"case": name, "input": inp.name, "bound": bound, "substeps": n,
                             "omega_h": omega * inp.dt_s / n, "max_rel_error": err, "worst_metric": where,
                             "feasible_fine": bool(b["feasible"])})
            print(f"{name:<44}{inp.name:<15}" + " ".join(f"{r['max_rel_error']:8.2%}" for r in rows[-len(BOUNDS):]),
                  flush=True)
    worst = {b: max(r["max_rel_error"] for r in rows if r["bound"] == b) for b in BOUNDS}
    print(f"\n({time.perf_counter() - t0:.0f} s)")
    report(rows)
    (Path(__file__).parent / "convergence.json").write_text(json.dumps({"rows": rows, "worst": worst}, indent=1))


if __name__ == "__main__":
    main()
