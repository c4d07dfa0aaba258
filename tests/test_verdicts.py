"""Every verdict right, or refused (issue 9): one static verdict everywhere, no non-finite number
or diverged run called feasible, a step fine enough for the stiffest contact, "best" meaning
feasible under every input."""

from __future__ import annotations

import dataclasses
import json
import re

import numpy as np
import pandas as pd
import pytest
import yaml
from click.testing import CliRunner

from batsusp.analysis.simulation import simulate, summarize
from batsusp.cli import main
from batsusp.inputs.records import half_sine
from batsusp.model.config import load_config, parse_config
from batsusp.model.design import BumpGroup, design_from_config
from batsusp.model.feasibility import static_rules, verdict
from batsusp.model.steps import OMEGA_H_MAX, STEP_CHECK_FACTOR, plan_steps, step_difference, substeps_needed
from batsusp.sweep import evaluate_designs, feasible_all_inputs, run_sweep, summary_table
from batsusp.tools.report import top_designs

from conftest import CONFIGS

#: a short vertical shock that drives stacked Design E onto its top and bottom stops
PULSE = dict(axis="z", peak_g=60.0, duration_ms=11.0, length_s=0.25, sample_rate_hz=2000.0)


def stacked_e_with_linear_stops(k_n_m: float, substeps="auto"):
    base = design_from_config(load_config(CONFIGS / "stacked_E.yaml"))
    bumps = {g: BumpGroup(g, [1, 5, 26, 30], 0.5, stiffness_n_m=k_n_m) for g in ("top", "bottom")}
    return dataclasses.replace(base, bumps=bumps, substeps=substeps, name=f"E-linear-{k_n_m:.0e}")


# --------------------------------------------------------------------------- one static verdict

def test_simulate_reports_static_rules(tmp_path):
    """An area over Eq 5-34's per-point maximum, 40 sheets in a 3.25 in gap and engage_frac 1.5
    are static failures: simulate still runs, says so, and the verdict names each rule."""
    raw = yaml.safe_load((CONFIGS / "stacked_E.yaml").read_text())
    raw["bump_stops"] = {"x": {"material": "HT-1250", "sheets": 40, "area_in2": 400, "points": [5, 10, 15],
                               "engage_frac": 0.5},
                         "top": {"material": "linear", "stiffness_n_m": 1e6, "points": [1, 5, 26, 30], "engage_frac": 1.5}}
    raw["inputs"] = [{"type": "half_sine", **PULSE}]
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(raw))
    out = CliRunner().invoke(main, ["simulate", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "o")])
    assert out.exit_code == 0, out.output
    assert "Statically infeasible (simulated anyway)" in out.output and "NOT feasible" in out.output
    s = json.loads((tmp_path / "o" / "summary.json").read_text())
    assert not s["feasible"]
    text = " ".join(s["static_reasons"])
    assert "Eq 5-34" in text and "engage_frac 1.5 outside (0, 1]" in text and "stack 5.000 in" in text


def test_single_F_verdict_is_the_same_in_simulate_and_sweep(tmp_path):
    """Table 7-4's stacks do not fit the 0.75 in walls with the estimated M10-215 travel: the
    sweep prunes Design F by exactly the rules simulate reports it infeasible by."""
    design = design_from_config(load_config(CONFIGS / "single_F.yaml"))
    rules = static_rules(design)
    assert rules
    s = summarize(simulate(design, half_sine(**PULSE)))
    assert not s["feasible"] and s["static_reasons"] == [text for _, text in rules]
    raw = yaml.safe_load((CONFIGS / "single_F.yaml").read_text())
    raw["sweep"] = {"isolator.part": ["M10-215-08"]}
    raw["inputs"] = [{"type": "half_sine", **PULSE}]
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(raw))
    out = CliRunner().invoke(main, ["sweep", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "o")])
    assert out.exit_code == 1, out.output  # the space is empty after static pruning
    assert f"removed       1 by {rules[0][0]}" in out.output
    assert not (tmp_path / "o").exists()


def test_the_sweep_prunes_by_the_same_rules_as_static_rules():
    """Every design the stacked sweep keeps passes static_rules; the rows of a kept design carry
    no static reason."""
    from batsusp.sweep import plan_sweep

    plan = plan_sweep(CONFIGS / "stacked.yaml")
    for i in range(0, len(plan.space), 97):
        assert static_rules(plan.space.design(i)) == []


# --------------------------------------------------------------------------- numerical guards

def test_non_finite_metrics_are_never_feasible():
    design = design_from_config(load_config(CONFIGS / "stacked_E.yaml"))
    design = dataclasses.replace(design, bumps={})
    ok = verdict(design, (0.001, 0.001, 0.002, 0.0), (0.001, -0.001, 0.001, -0.001, 0.001, -0.001), {})
    assert ok["feasible"], ok["reasons"]
    bad = verdict(design, (np.nan, 0.001, 0.002, 0.0), (0.001, -0.001, 0.001, -0.001, np.inf, -0.001), {})
    assert not bad["feasible"]
    assert any("non-finite metric" in r and "max_iso_shear_frac" in r and "min_clearance_bottom_in" in r
               for r in bad["reasons"])


def test_a_record_with_nan_is_refused(tmp_path):
    (tmp_path / "rec.csv").write_text("t_s,x_g,y_g,z_g\n0,0,0,0\n0.001,0,nan,0\n0.002,0,0,0\n")
    raw = yaml.safe_load((CONFIGS / "stacked_E.yaml").read_text())
    raw["inputs"] = [{"path": "rec.csv", "kind": "shock"}]
    (tmp_path / "c.yaml").write_text(yaml.safe_dump(raw))
    out = CliRunner().invoke(main, ["simulate", str(tmp_path / "c.yaml"), "--out", str(tmp_path / "o")])
    assert out.exit_code == 2 and out.output.startswith("Error: inputs[0]") and "finite" in out.output, out.output
    assert "feasible" not in out.output


def test_a_record_with_nan_is_refused_by_the_sweep(tmp_path):
    """The sweep (a real run, not --dry-run) refuses a NaN record before any design runs: one
    line naming the input, exit 2, no dataset."""
    from conftest import TESTS

    raw = yaml.safe_load((TESTS / "data" / "bad" / "rec_nan.yaml").read_text())
    raw["inputs"][1]["path"] = str(TESTS / "data" / "bad" / "records" / "nan.csv")
    raw["sweep"] = {"bump_stops.x.sheets": [2, 4]}
    (tmp_path / "s.yaml").write_text(yaml.safe_dump(raw))
    out = CliRunner().invoke(main, ["sweep", str(tmp_path / "s.yaml"), "--out", str(tmp_path / "o")])
    lines = [line for line in out.output.splitlines() if line.strip()]
    assert out.exit_code == 2 and lines == [lines[0]], out.output
    assert lines[0].startswith("Error: inputs[1].path") and "nan.csv" in lines[0] and "finite" in lines[0]
    assert not (tmp_path / "o").exists()


def diverging_design():
    """A 1e14 N/m stop at one RK4 step per 0.5 ms sample: ω·h ≈ 370, far past RK4's stability."""
    return stacked_e_with_linear_stops(1e14, substeps=1)


def test_a_diverging_design_is_never_feasible_in_simulate():
    res = simulate(diverging_design(), half_sine(**PULSE))
    s = summarize(res)
    assert s["diverged"] and not s["feasible"]
    assert res.n_ok is not None and res.n_ok < res.input.n
    assert np.isnan(res.states[res.n_ok:]).all() and np.isfinite(res.states[:res.n_ok]).all()
    assert any(r.startswith("numerical divergence at t = ") for r in s["reasons"])
    assert any("step too coarse" in r and "use substeps ≥" in r for r in s["reasons"])
    assert not any("bottom-out" in r or "collision" in r for r in s["reasons"])  # no physics read into it


def test_a_diverging_design_is_never_feasible_in_the_sweep():
    row, = evaluate_designs([diverging_design()], [half_sine(**PULSE)])
    assert row["diverged"] and not row["feasible"]
    assert "numerical divergence at t = " in row["reasons"] and "bottom-out" not in row["reasons"]
    ref = summarize(simulate(diverging_design(), half_sine(**PULSE)))
    assert ref["reasons"][0] in row["reasons"]  # the same instant in both


# --------------------------------------------------------------------------- step control

def test_substeps_auto_keeps_omega_h_under_the_bound():
    inp = half_sine(**PULSE)
    for k in (1e6, 1e9, 1e12):
        d = stacked_e_with_linear_stops(k)
        from batsusp.model.design import compile_design

        plan = plan_steps(d, compile_design(d, "shock"), inp.dt_s)
        assert plan.omega_h <= OMEGA_H_MAX + 1e-12 and plan.warning is None
        assert plan.substeps == 1 or plan.omega_h * plan.substeps / (plan.substeps - 1) > OMEGA_H_MAX  # fewest
    assert substeps_needed(1000.0, 1e-3, 0.5) == 2 and substeps_needed(499.0, 1e-3, 0.5) == 1


def test_the_step_bound_is_the_one_the_convergence_study_gives():
    """OMEGA_H_MAX is what benchmarks/convergence.py's rule gives on its stored rows: the largest
    candidate bound with RK4's one-period error on a linear mode within 1 % (analytic) and every
    shipped case feasible at the finer step within 1 % of a 4× finer step."""
    import importlib.util

    from conftest import TESTS

    path = TESTS.parent / "benchmarks" / "convergence.py"
    spec = importlib.util.spec_from_file_location("convergence", path)
    study = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(study)
    rows = json.loads((path.parent / "convergence.json").read_text())["rows"]
    assert study.choose_bound(rows) == OMEGA_H_MAX
    assert study.rk4_period_error(OMEGA_H_MAX) <= 0.01 < study.rk4_period_error(0.75)


STIFF = (1e6, 1e7, 1e8, 1e9, 1e10, 1e12, 1e14)


@pytest.fixture(scope="module")
def stiff_rows():
    inp = half_sine(**PULSE)
    auto = evaluate_designs([stacked_e_with_linear_stops(k) for k in STIFF], [inp])
    one = evaluate_designs([stacked_e_with_linear_stops(k, substeps=1) for k in STIFF], [inp])
    return inp, auto, one


def test_stiff_stop_sweep_auto_rows_agree_with_a_finer_step(stiff_rows):
    """The stiff-stop sweep: with substeps: auto every feasible row agrees with a 4× finer step
    within 2 % (of each metric's limit scale); the stiffest stops do run with more substeps."""
    inp, auto, _ = stiff_rows
    assert any(r["feasible"] for r in auto)
    assert auto[-1]["substeps"] > 100  # 1e14 N/m
    for k, r in zip(STIFF, auto):
        assert r["omega_h"] <= OMEGA_H_MAX + 1e-12
        if r["feasible"]:
            fine, = evaluate_designs([stacked_e_with_linear_stops(k, substeps=4 * r["substeps"])], [inp],
                                     step_check=False)
            diff, where = step_difference(r, fine)
            assert diff <= 0.02, (k, where, diff)


def test_stiff_stop_sweep_at_one_substep_warns_on_the_stiff_rows(stiff_rows):
    inp, _, one = stiff_rows
    for k, r in zip(STIFF, one):
        stiff = r["omega_h"] > OMEGA_H_MAX
        assert ("step too coarse" in r["reasons"]) == stiff, (k, r["omega_h"], r["reasons"])
        if stiff:
            assert not r["feasible"] and f"{k:.3g} N/m linear stop" in r["reasons"]
    assert sum(r["omega_h"] > OMEGA_H_MAX for r in one) >= 3


def test_the_step_check_refuses_a_step_sensitive_feasible_run():
    """A design made to differ between its run and the check run (here: the check run of a
    diverging design) loses its feasible verdict with the step check's reason."""
    inp = half_sine(**PULSE)
    row, = evaluate_designs([stacked_e_with_linear_stops(1e8, substeps=1)], [inp], step_check=False)
    fake = dict(row, feasible=True, reasons="")
    from batsusp.sweep import check_steps

    check_steps([stacked_e_with_linear_stops(1e8, substeps=1)], [fake], inp, True)
    assert not np.isnan(fake["step_check_diff"])
    fine, = evaluate_designs([stacked_e_with_linear_stops(1e8, substeps=STEP_CHECK_FACTOR)], [inp], step_check=False)
    assert fake["step_check_diff"] == pytest.approx(step_difference(row, fine)[0])
    assert fake["feasible"] == (fake["step_check_diff"] <= 0.02)
    if not fake["feasible"]:
        assert "not converged in the step" in fake["reasons"]


def test_simulate_applies_the_sweeps_step_check(stiff_rows):
    """simulate judges a step-sensitive run as the sweep does: the stiff stops that the sweep's
    step check refuses (1e10 and 1e12 N/m here) are not feasible in simulate either, with the same
    change at 4× the substeps; before, simulate called them feasible."""
    inp, auto, _ = stiff_rows
    refused = 0
    for k, row in zip(STIFF[:-1], auto):  # 1e14 N/m diverges at no substeps here; it only costs time
        s = summarize(simulate(stacked_e_with_linear_stops(k), inp))
        assert s["feasible"] == row["feasible"], (k, s["reasons"], row["reasons"])
        assert s["stop_touched"] == row["stop_touched"], k  # the same trigger for the check
        if not np.isnan(row["step_check_diff"]):  # the sweep checked it: simulate checked it alike
            assert s["step_check_diff"] == pytest.approx(row["step_check_diff"], rel=1e-6), k
        else:
            assert s["step_check_diff"] is None, k
        if "not converged in the step" in row["reasons"]:
            refused += 1
            assert any(r.startswith("not converged in the step") for r in s["reasons"]), k
    assert refused >= 1
    s = summarize(simulate(stacked_e_with_linear_stops(STIFF[-2]), inp), step_check=False)
    assert s["feasible"] and s["step_check_diff"] is None  # step_check: false: the run's own verdict


def test_the_step_check_refuses_a_run_over_a_limit_at_the_finer_step():
    """A run within the step check's tolerance but over a limit at 4× the substeps is not feasible
    (a finer step would contradict it), in the sweep and in simulate alike. The limit: a peak
    acceleration requirement between the run's peak (624 g with 1e9 N/m stops) and the finer
    run's (627 g), 1.7 % apart on the check's scale."""
    from batsusp.model.requirements import Requirements

    inp = half_sine(**PULSE)
    d = stacked_e_with_linear_stops(1e9)
    row, = evaluate_designs([d], [inp], step_check=False)
    n = row["substeps"]
    fine, = evaluate_designs([dataclasses.replace(d, substeps=STEP_CHECK_FACTOR * n)], [inp], step_check=False)
    assert row["feasible"] and fine["feasible"]
    assert row["peak_accel_z_g"] < fine["peak_accel_z_g"]  # the case: the finer step peaks higher
    limit = (row["peak_accel_z_g"] + fine["peak_accel_z_g"]) / 2
    d = dataclasses.replace(d, requirements=Requirements(max_accel_g={"z": limit}))
    checked, = evaluate_designs([d], [inp])
    assert checked["step_check_diff"] <= 0.02  # within the tolerance: only the finer verdict refuses it
    why = f"not converged in the step: feasible at {n} substeps, not at {STEP_CHECK_FACTOR * n}"
    assert not checked["feasible"] and why in checked["reasons"] and "max_accel_g.z" in checked["reasons"]
    s = summarize(simulate(d, inp))
    assert not s["feasible"] and any(r.startswith(why) for r in s["reasons"]), s["reasons"]
    assert summarize(simulate(d, inp), step_check=False)["feasible"]  # the run's own verdict passes


# --------------------------------------------------------------------------- "best" across inputs

@pytest.fixture(scope="module")
def small_sweep(tmp_path_factory):
    from conftest import TESTS

    tmp = tmp_path_factory.mktemp("sweep")
    raw = yaml.safe_load((TESTS / "data" / "sweep_small.yaml").read_text())
    raw["inputs"][0]["peak_g"] = 14  # gentle enough that 24 of the 36 designs pass the pulse
    (tmp / "small.yaml").write_text(yaml.safe_dump(raw))
    run_sweep(tmp / "small.yaml", tmp / "o")
    return tmp / "o", pd.read_parquet(tmp / "o")


def test_every_best_design_is_feasible_under_all_inputs(small_sweep):
    out, df = small_sweep
    ok = feasible_all_inputs(df)
    text = summary_table(df)
    listed = re.findall(r"\b[0-9a-f]{16}\b", text.split("best design per metric")[1])
    assert listed, text
    assert all(ok[i] for i in listed)
    # some design fails one input but passes another: the per-input bests had to skip it
    per_input = df.groupby("design_id")["feasible"].agg(["any", "all"])
    assert (per_input["any"] & ~per_input["all"]).any()
    assert all(ok[i] for i in top_designs(df, 5))


def test_report_lists_only_designs_feasible_under_all_inputs(small_sweep):
    out, df = small_sweep
    from batsusp.tools.report import write_report

    text = write_report(out).read_text()
    ok = feasible_all_inputs(df)
    ids = re.findall(r"`([0-9a-f]{16})`", text)
    assert ids and all(ok[i] for i in ids)


def test_a_trade_study_report_gives_every_design_its_verdict(tmp_path):
    """A trade study's report overlays every design, feasible or not (the trend is the point), so
    it marks each with its verdict: an infeasible one is never listed without "NOT feasible"
    and the reasons of the input it fails; the pick it names is feasible under every input."""
    from batsusp.tools.report import write_report

    run_sweep("trade_clearance", tmp_path / "o")
    df = pd.read_parquet(tmp_path / "o")
    ok = feasible_all_inputs(df)
    assert ok.any() and not ok.all()
    text = write_report(tmp_path / "o").read_text()
    assert "## Top designs" not in text
    listed = re.findall(r"^- (#\d+) `([0-9a-f]{16})` .*$", text, flags=re.M)
    assert {d for _, d in listed} == set(df["design_id"])
    for key, did in listed:
        line = next(line for line in text.splitlines() if f"`{did}`" in line)
        if ok[did]:
            assert line.endswith("feasible under every input"), line
        else:
            bad = df[(df["design_id"] == did) & ~df["feasible"]].iloc[0]
            assert f"NOT feasible under {bad['input']}: {bad['reasons']}" in line, line
    pick = re.search(r"best by severe-shock peak: (#\d+)", text).group(1)
    assert ok[dict(listed)[pick]]


def test_substeps_column_in_rows_and_summary(small_sweep):
    _, df = small_sweep
    assert (df["substeps"] >= 1).all() and (df["omega_h"] <= OMEGA_H_MAX + 1e-12).all()
    assert set(df["substeps_setting"]) == {"auto"}
    assert "diverged" in df and not df["diverged"].any()
    cfg = parse_config(yaml.safe_load((CONFIGS / "stacked_E.yaml").read_text()))
    s = summarize(simulate(design_from_config(cfg), half_sine(**PULSE)))
    assert s["substeps"] >= 1 and s["omega_h"] <= OMEGA_H_MAX


def test_a_cold_cache_is_announced_once(monkeypatch):
    """warm_up tells a cold numba cache (the CLI prints it to stderr) and compiles before any timing."""
    from batsusp.analysis import simulation as sim
    from batsusp.model import kernel

    said = []
    monkeypatch.setattr(kernel, "cache_is_warm", lambda fn: False)
    monkeypatch.setattr(sim, "_WARM", False)
    sim.warm_up(echo=said.append)
    sim.warm_up(echo=said.append)
    assert said == ["compiling the kernels (first run only, ~30 s)…"]
    assert kernel.cache_is_warm(kernel.integrate) in (True, False)


def test_commands_on_the_sweep_kernel_announce_a_cold_cache_on_stderr(monkeypatch, tmp_path):
    """sweep, tune-linear and optimize-bumpstop print the cold-cache notice on stderr alone (stdout
    stays the table a script parses), and the sweep compiles before its clock."""
    from batsusp.model import kernel

    from conftest import TESTS

    monkeypatch.setattr(kernel, "cache_is_warm", lambda fn: False)
    notice = "compiling the kernels (first run only, ~30 s)…"
    runs = {"sweep": ["sweep", str(TESTS / "data" / "sweep_small.yaml"), "--out", str(tmp_path / "s")],
            "tune-linear": ["tune-linear", str(CONFIGS / "single_F.yaml"), "--out", str(tmp_path / "t")],
            "optimize-bumpstop": ["optimize-bumpstop", str(CONFIGS / "single_F.yaml"), "--out", str(tmp_path / "o"),
                                  "--materials", "HT-1260", "--areas-in2", "18",
                                  "--engage", "x=0.5,y=0.5,top=0.5,bottom=0.5"]}
    for name, args in runs.items():
        res = CliRunner().invoke(main, args)
        assert res.exit_code == 0, (name, res.output)
        assert res.stderr.splitlines().count(notice) == 1 and notice not in res.stdout, (name, res.stderr)


def test_stiffest_mode_memo_gives_the_computation_it_replaces():
    """steps.stiffest_mode memoises each face's eigenproblem; cleared or warm, in any order, the
    designs get the same ω and the same reason."""
    from batsusp.model import steps
    from batsusp.model.design import compile_design
    from batsusp.sweep import plan_sweep

    from conftest import TESTS

    plan = plan_sweep(TESTS / "data" / "sweep_small.yaml")
    designs = [plan.space.design(i) for i in range(len(plan.space))]
    arrays = [compile_design(d, "shock") for d in designs]
    steps._LARGEST_W2.clear()
    cold = []
    for d, a in zip(designs, arrays):
        steps._LARGEST_W2.clear()
        cold.append(steps.stiffest_mode(d, a))
    warm = [steps.stiffest_mode(d, a) for d, a in reversed(list(zip(designs, arrays)))][::-1]
    assert cold == warm and len({m.omega_rad_s for m in cold}) > 1
