"""``engage: auto``: the engage fraction as a searched design variable of optimize-bumpstop and
tune-linear (docs/engage_auto.md). The search is checked against the brute force it replaces:
the flow chart run at every grid combination, the least-area pick, ties to the larger engage."""

import itertools
import json

import pytest
import yaml
from click.testing import CliRunner

from batsusp.analysis.simulation import simulate, summarize
from batsusp.cli import main
from batsusp.inputs.records import load_input
from batsusp.model import catalog
from batsusp.model.config import load_config
from batsusp.model.design import design_from_config
from batsusp.tools.optimize import (
    AUTO,
    ENGAGE_GRID,
    _area_in2,
    _in_flow_order,
    _joint_key,
    _option_key,
    engage_grid,
    flow_chart,
    resolve_engage,
    shocks_first,
    tune_linear,
    with_bumps,
)

from conftest import CONFIGS


@pytest.fixture(scope="module")
def single_f():
    cfg = load_config("single_F")
    return cfg, with_bumps(design_from_config(cfg), {}), shocks_first([load_input(s) for s in cfg.inputs])


def test_the_grid_is_0_05_steps_and_keeps_the_fractions_that_leave_room_for_one_sheet(single_f):
    """0.05 … 1.0; on the 0.75 in top of Design F (0.94 in tension travel) a 0.125 in sheet fits
    beside a gap of at most 0.625 in: 0.665 of the travel, so 0.65 is the last grid fraction."""
    _, bare, _ = single_f
    assert ENGAGE_GRID == tuple(round(0.05 * k, 2) for k in range(1, 21))
    solid = [catalog.silicone("HT-1250")]
    fit = engage_grid(bare, "top", solid)
    travel, clear, sheet = bare.travel_m()[3], bare.clearance_m["top"], 0.125 * 0.0254
    assert fit == [e for e in ENGAGE_GRID if e * travel + sheet <= clear]
    assert fit[-1] == 0.65
    assert engage_grid(bare, "top", [catalog.silicone("BF-1000")])[-1] == 0.25  # 0.5 in foam sheets


def test_tie_rule_orders_equal_areas_by_the_larger_engage_and_walks_the_whole_product(single_f):
    """The lazy joint order with searched engages is the sorted product of the options (so the
    first feasible is the least-area one), and at equal area the larger summed engage comes first."""
    _, bare, _ = single_f
    from batsusp.tools.optimize import _engage_options, materials_soft_to_hard

    mats = [catalog.silicone(n) for n in ("HT-1250", "HT-1260")]
    rank = {m.name: i for i, m in enumerate(materials_soft_to_hard())}
    opts = [_engage_options(bare, g, AUTO, mats, (6.0, 12.0), grid=(0.3, 0.4, 0.6)) for g in ("top", "bottom")]
    lazy = list(_in_flow_order(opts, rank, [True, True]))
    brute = sorted(itertools.product(*opts), key=lambda c: _joint_key(c, [True, True], rank))
    assert len(lazy) == len(brute) == len(opts[0]) * len(opts[1])
    assert [_joint_key(c, [True, True], rank) for c in lazy] == [_joint_key(c, [True, True], rank) for c in brute]
    same_area = [b for b in opts[0][1:] if _area_in2(b) == _area_in2(opts[0][1]) and b.material.name == "HT-1250"]
    assert [b.engage_frac for b in same_area] == [0.6, 0.4, 0.3]  # larger engage first
    assert _option_key(same_area[0], rank, True) < _option_key(same_area[1], rank, True)
    assert _option_key(same_area[0], rank) == _option_key(same_area[1], rank)[:1] + (0,) + _option_key(same_area[1], rank)[2:]


def _pick(res):
    """(total area, summed engage of the stops, the stops) of a flow chart's pick."""
    b = res.design.bumps
    return (sum(_area_in2(s) for s in b.values()), round(sum(s.engage_frac for s in b.values()), 9),
            {g: (s.engage_frac, s.material.name, s.sheets, round(s.area_m2 / 0.0254 ** 2, 6), tuple(s.points))
             for g, s in b.items()})


def test_auto_equals_the_brute_force_scan_over_the_grid_with_ties_to_the_larger_engage(single_f):
    """top and bottom searched on (0.35, 0.4); the brute force runs the flow chart at all four
    combinations and takes the least area, ties to the larger summed engage. Design F's least
    area (one 24 in² top stop) is feasible at more than one engage here, so the tie rule decides."""
    _, bare, inputs = single_f
    mats = [catalog.silicone(n) for n in ("HT-1250", "HT-1260")]
    areas, grid = (6.0, 12.0), (0.35, 0.4)
    auto = flow_chart(bare, inputs, {"x": 0.5, "y": 0.5, "top": AUTO, "bottom": AUTO}, mats, areas, grid=grid)
    picks = []
    for et, eb in itertools.product(grid, grid):
        res = flow_chart(bare, inputs, {"x": 0.5, "y": 0.5, "top": et, "bottom": eb}, mats, areas)
        if res.design is not None:
            picks.append(_pick(res))
    least = min(p[0] for p in picks)
    ties = {p[1] for p in picks if p[0] == least}
    assert len(ties) > 1, picks  # a real tie: the rule is exercised
    best = [p for p in picks if p[0] == least and p[1] == max(ties)]
    assert _pick(auto) == best[0], (auto.design.bumps, picks)
    assert auto.searched == {"top": list(grid), "bottom": list(grid)}
    assert auto.larger_engage_failed == 0 or _pick(auto)[1] < max(grid)


def test_single_F_optimize_bumpstop_with_no_flags_is_feasible_and_says_its_engage(tmp_path):
    """The shipped config's own command: `engage_frac: auto` in single_F.yaml (before: 'no option
    left for bottom, top', exit 1). The table names the engage and why; the written config
    simulates feasibly under every input."""
    res = CliRunner().invoke(main, ["optimize-bumpstop", "configs/single_F.yaml", "--out", str(tmp_path),
                                    "--format", "json"])
    assert res.exit_code == 0, res.output
    rows = {r["direction"]: r for r in json.loads(res.stdout)["design"]}
    stops = [g for g, r in rows.items() if r["sheets"]]
    assert stops
    for g, r in rows.items():
        assert r["engage_choice"].startswith("auto"), r
        if g in stops:
            assert "largest at least area" in r["engage_choice"] and 0 < r["engage_frac"] <= 0.65
    cfg = load_config(tmp_path / "optimized.yaml")
    design = design_from_config(cfg)
    assert {g: b.engage_frac for g, b in design.bumps.items()} == {g: rows[g]["engage_frac"] for g in stops}
    for spec in cfg.inputs:
        s = summarize(simulate(design, load_input(spec)))
        assert s["feasible"], (spec, s["reasons"])


def test_single_F_tune_linear_auto_takes_the_largest_feasible_engage(single_f):
    """Linear stops have no area: every engage ties and the largest feasible one wins. Under the
    severe shock × 1.3 the 0.65 tuning fails the step check (the stiff stops rattle, as
    configs/trade_thickness.yaml says of 0.75); 0.6 is feasible and taken."""
    _, bare, _ = single_f
    shock = load_input({"input": "severe_shock", "scale": 1.3})
    res = tune_linear(bare, shock, {"x": 0.5, "y": 0.5, "top": AUTO, "bottom": AUTO}, grid=(0.6, 0.65))
    assert res.feasible, res.row["reasons"]
    assert {g: res.design.bumps[g].engage_frac for g in ("top", "bottom")} == {"top": 0.6, "bottom": 0.6}
    assert [at for at, _ in res.passed_over] == [{"top": 0.65, "bottom": 0.65}]
    assert "not converged in the step" in res.passed_over[0][1]
    assert res.searched == {"top": [0.6, 0.65], "bottom": [0.6, 0.65]}


def test_resolve_engage_precedence_and_the_config_key(tmp_path):
    d = design_from_config(load_config("single_F"))
    assert resolve_engage(d, load_config("single_F").engage_frac)[0] == {g: AUTO for g in ("x", "y", "top", "bottom")}
    engage, source = resolve_engage(d, {"top": 0.3}, {"top": AUTO, "x": 0.2})
    assert engage == {"x": 0.2, "y": 0.5, "top": AUTO, "bottom": 0.75}
    assert source == {"x": "--engage", "y": "default", "top": "--engage", "bottom": "the config's stop"}
    raw = yaml.safe_load((CONFIGS / "single_F.yaml").read_text())
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump({**raw, "engage_frac": {"top": "aut"}}))
    res = CliRunner().invoke(main, ["optimize-bumpstop", str(path), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2 and res.output.count("\n") == 1, res.output
    assert res.output.startswith("Error: engage_frac: top: 'aut'; allowed: auto, a fraction")
