"""Bump stop design: linear tuning, the flow chart, the exhaustive search and its Pareto front."""

import numpy as np
import pandas as pd
import pytest
import yaml
from click.testing import CliRunner

from batsusp.analysis.simulation import simulate, summarize
from batsusp.cli import main
from batsusp.inputs.records import load_input
from batsusp.model.config import load_config
from batsusp.model.design import design_from_config
from batsusp.model.space import design_params
from batsusp.tools import optimize

from conftest import CONFIGS

MATS = "HT-1250,HT-1260"
AREAS = "12,18"


def test_tune_linear_single_F_tunes_each_direction_to_its_first_limit(tmp_path):
    """Under the shipped severe shock Design F's isolators stay inside their travel without stops
    (our estimated M10-215 travel is generous), so the tuning case is the severe shock × 1.3.
    M10-215's rated tension travel is longer than the 0.75 in top clearance, so the top stop is
    tuned to the wall, not to the travel: each tuned direction uses 99-100 % of whichever limit
    it reaches first, and the written config (which records the × 1.3) simulates feasibly."""
    out = CliRunner().invoke(main, ["tune-linear", str(CONFIGS / "single_F.yaml"), "--out", str(tmp_path),
                                    "--input-scale", "1.3", "--engage", "x=0.5,y=0.5,top=0.5,bottom=0.5"])
    assert out.exit_code == 0, out.output
    assert "simulations" in out.output and "no stop needed" in out.output
    tuned = load_config(tmp_path / "tuned.yaml")
    assert {"input": "severe_shock", "scale": 1.3} in tuned.inputs
    design = design_from_config(tuned)
    assert {g for g, b in design.bumps.items()} == {"top", "bottom"}
    assert all(b.is_linear for b in design.bumps.values())
    sv = load_input({"input": "severe_shock", "scale": 1.3})
    s = summarize(simulate(design, sv))
    assert s["feasible"] and not s["collision"], s["reasons"]
    travel = s["max_iso_frac"]
    for g in design.bumps:
        wall = 1 - s["min_clearance_in"][g] / tuned.clearance_in.model_dump()[g]
        use = max(travel[optimize.mode_of(design, g)], wall)
        assert 0.985 <= use < 1.0, (g, travel, wall)
    assert 1 - s["min_clearance_in"]["top"] / 0.75 > travel["tension"]  # the wall came first on top


def test_tune_linear_single_F_as_shipped_writes_a_config_without_collision(tmp_path):
    """With single_F's own engage fractions the severe shock needs top and bottom stops (the
    walls are the limit, not the isolator travel); the tuned config simulates with no collision."""
    out = CliRunner().invoke(main, ["tune-linear", str(CONFIGS / "single_F.yaml"), "--out", str(tmp_path)])
    assert out.exit_code == 0, out.output
    tuned = load_config(tmp_path / "tuned.yaml")
    design = design_from_config(tuned)
    assert {"top", "bottom"} <= set(design.bumps)
    assert tuned.inputs == ["severe_shock", "typical_shock", "vibration"]  # what `simulate tuned.yaml` runs
    for spec in tuned.inputs:
        s = summarize(simulate(design, load_input(spec)))
        assert not s["collision"] and s["feasible"], (spec, s["reasons"])


def test_tune_linear_refuses_an_engage_gap_past_the_clearance(tmp_path):
    """M10-215's rated tension travel is longer than the 0.75 in top clearance: engaging the top
    stop at 100 % of it cannot fit, and tune-linear says which engage would."""
    out = CliRunner().invoke(main, ["tune-linear", str(CONFIGS / "single_F.yaml"), "--out", str(tmp_path),
                                    "--engage", "top=1.0"])
    assert out.exit_code == 2, out.output
    assert "does not fit" in out.output and "--engage top=<" in out.output
    assert not (tmp_path / "tuned.yaml").exists()


@pytest.fixture(scope="module", params=["stacked_E.yaml", "single_F.yaml"])
def optimized(request, tmp_path_factory):
    out = tmp_path_factory.mktemp("opt")
    # at 50 % engage everywhere, the default before the flow chart read the config's: single_F's own
    # 75 % top/bottom engage leaves no room for one sheet with our M10-215 tension travel (test_formats)
    res = CliRunner().invoke(main, ["optimize-bumpstop", str(CONFIGS / request.param), "--out", str(out),
                                    "--materials", MATS, "--areas-in2", AREAS, "--exhaustive",
                                    "--engage", "x=0.5,y=0.5,top=0.5,bottom=0.5"])
    assert res.exit_code == 0, res.output
    return request.param, out, res.output


def test_flow_chart_design_is_feasible_under_the_severe_shock(optimized):
    _, out, text = optimized
    assert "Attachment Locations" in text and "Pareto front" in text
    design = design_from_config(load_config(out / "optimized.yaml"))
    s = summarize(simulate(design, load_input("severe_shock")))
    assert s["feasible"], s["reasons"]


def test_flow_chart_respects_its_order(optimized):
    """No feasible design of the exhaustive search with the same material and fewer points in a
    direction uses less silicone than the flow chart's pick."""
    _, out, _ = optimized
    pick = design_from_config(load_config(out / "optimized.yaml"))
    pick_area = design_params(pick)
    from batsusp.model.space import silicone_area_in2

    area = silicone_area_in2(pick)
    table = pd.read_parquet(out / "exhaustive.parquet")
    feas = table[table["feasible_all"]]
    assert len(feas) > 0
    for g, b in pick.bumps.items():
        same = feas[(feas[f"bump_{g}_material"] == b.material.name)
                    & (feas[f"bump_{g}_points"].apply(len) < len(b.points))]
        assert (same["silicone_area_in2"] >= area - 1e-9).all(), (g, same["silicone_area_in2"].min(), area)
    assert pick_area["isolator_part"] == table["isolator_part"].iloc[0]


def test_pareto_front_is_exactly_the_non_dominated_set(optimized):
    _, out, _ = optimized
    table = pd.read_parquet(out / "exhaustive.parquet")
    feas = table[table["feasible_all"]].reset_index(drop=True)
    vals = feas[list(optimize.OBJECTIVES)].to_numpy()
    brute = np.array([not any(np.all(vals[j] <= vals[i]) and np.any(vals[j] < vals[i]) for j in range(len(vals)))
                      for i in range(len(vals))])
    assert (feas["pareto"].to_numpy() == brute).all()
    assert not table.loc[~table["feasible_all"], "pareto"].any()


def test_pareto_mask_on_random_points():
    rng = np.random.default_rng(5)
    vals = rng.integers(0, 6, size=(300, 3)).astype(float)  # many ties and duplicates
    mask = optimize.pareto_mask(vals)
    for i in range(len(vals)):
        dominated = any(np.all(vals[j] <= vals[i]) and np.any(vals[j] < vals[i]) for j in range(len(vals)))
        assert mask[i] == (not dominated)


def test_too_tight_clearances_fail_with_the_named_constraint(tmp_path):
    cfg = yaml.safe_load((CONFIGS / "stacked_E.yaml").read_text())
    cfg["clearance_in"] = {"x": 0.3, "y": 0.3, "top": 0.3, "bottom": 0.3}
    path = tmp_path / "tight.yaml"
    path.write_text(yaml.safe_dump(cfg))
    res = CliRunner().invoke(main, ["optimize-bumpstop", str(path), "--out", str(tmp_path / "o"), "--materials", MATS,
                                    "--areas-in2", "12"])
    assert res.exit_code != 0
    assert "no feasible bump stop design" in res.output
    assert "closest constraint" in res.output or "clearance" in res.output


def test_report_writes_markdown_and_figures_and_keeps_the_dataset_readable(tmp_path):
    from batsusp.sweep import run_sweep

    from test_sweep import SMALL

    run_sweep(SMALL, tmp_path, chunk_size=50)
    res = CliRunner().invoke(main, ["report", str(tmp_path), "--top", "3"])
    assert res.exit_code == 0, res.output
    rep = tmp_path / "_report"
    text = (rep / "report.md").read_text()
    assert "feasible" in text and "Top designs" in text and "srs_pulse.png" in text and "psd_rv.png" in text
    for png in ("srs_pulse.png", "psd_rv.png"):
        assert (rep / png).stat().st_size > 5000
    assert len(pd.read_parquet(tmp_path)) == len(pd.read_parquet(tmp_path / "part-00000.parquet"))
    res = CliRunner().invoke(main, ["report", str(tmp_path / "nowhere")])
    assert res.exit_code == 2 and "no sweep" in res.output


@pytest.mark.parametrize("name,count", [("trade_thickness.yaml", 3), ("trade_damping.yaml", 4), ("trade_clearance.yaml", 4)])
def test_trade_study_configs_plan(name, count):
    from batsusp.sweep import plan_sweep

    plan = plan_sweep(CONFIGS / name)
    assert len(plan.space) == count
