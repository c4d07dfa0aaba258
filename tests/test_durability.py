"""The mission's life damage (issue 21): the duty cycle adds, the sweep's damage columns are
simulate's FDS, stops that engage in typical shocks raise the 35 Hz damage, and the
max_damage_ratio requirement fails a design on every row and in simulate alike."""

from __future__ import annotations

import copy
import json

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from batsusp.analysis.durability import mission_freqs, response_fds
from batsusp.analysis.simulation import simulate
from batsusp.cli import main
from batsusp.core.errors import ConfigError
from batsusp.inputs.records import load_input
from batsusp.model.config import load_yaml, parse_config
from batsusp.model.design import design_from_config
from batsusp.model.mission import resolve_mission
from batsusp.sweep.damage import add_damage_columns
from batsusp.sweep.rows import evaluate_designs

TRADE = "trade_engage_damage"


def _raw(**changes):
    raw = copy.deepcopy(load_yaml(TRADE))
    raw.pop("sweep")
    raw["inputs"] = ["typical_shock", "severe_shock"]
    raw["mission"] = {"duty": [{"input": "typical_shock", "count": 100}, {"input": "severe_shock", "count": 1}]}
    raw.pop("requirements")
    raw.update(changes)
    return raw


def _with_stops(raw, sheets, engage):
    raw = copy.deepcopy(raw)
    for g in ("top", "bottom"):
        raw["bump_stops"][g].update(sheets=sheets, engage_frac=engage)
    return raw


def _rows(raws):
    """The sweep's rows (evaluate_designs + add_damage_columns, as compute_chunk) of designs
    that share one config but for their stops."""
    cfgs = [parse_config(r) for r in raws]
    designs = [design_from_config(c) for c in cfgs]
    inputs = [load_input(s) for s in cfgs[0].inputs]
    rows = evaluate_designs(designs, inputs)
    add_damage_columns(rows, designs, inputs, cfgs[0])
    n = len(designs)
    return {inp.name: rows[k * n:(k + 1) * n] for k, inp in enumerate(inputs)}, designs, inputs


def test_damage_adds_over_the_duty_cycle():
    """Two entries of one input equal one entry of their summed count; hours are passes of the
    record (H·3600 / its length); years multiply."""
    inputs = [load_input("typical_shock"), load_input("severe_shock")]
    two = parse_config(_raw(mission={"duty": [{"input": "typical_shock", "count": 30}, {"input": "typical_shock", "count": 70},
                                              {"input": "severe_shock", "count": 1}]}))
    one = parse_config(_raw(mission={"duty": [{"input": "typical_shock", "count": 100}, {"input": "severe_shock", "count": 1}]}))
    hours = parse_config(_raw(mission={"duty": [{"input": "typical_shock", "hours": 100 * 4.0 / 3600},
                                                {"input": "severe_shock", "count": 0.1}], "years": 10}))
    assert resolve_mission(two, inputs).records == resolve_mission(one, inputs).records
    assert resolve_mission(hours, inputs).records == pytest.approx({"typical_shock": 1000.0, "severe_shock": 1.0})
    r_two, _, _ = _rows([two.model_dump()])
    r_one, _, _ = _rows([one.model_dump()])
    for name in ("typical_shock", "severe_shock"):
        a, b = r_two[name][0], r_one[name][0]
        assert a["life_damage_35hz_z"] == pytest.approx(b["life_damage_35hz_z"], rel=1e-12)
        assert a["damage_35hz_z"] == pytest.approx(b["damage_35hz_z"], rel=1e-12)
    life = r_one["typical_shock"][0]["life_damage_35hz_z"]
    assert life == pytest.approx(r_one["typical_shock"][0]["damage_35hz_z"] + r_one["severe_shock"][0]["damage_35hz_z"], rel=1e-12)


def test_sweep_damage_is_simulates_fds():
    """The sweep's rerun (shared for untouched stops) gives simulate's FDS of the same design:
    one design whose stops engage in the typical shock, one whose stops do not."""
    raws = [_with_stops(_raw(), 3, 0.35), _with_stops(_raw(), 3, 0.5)]
    rows, designs, inputs = _rows(raws)
    assert [r["stop_touched"] for r in rows["typical_shock"]] == [True, False]
    cfg = parse_config(raws[0])
    mission = resolve_mission(cfg, inputs)
    freqs = mission_freqs(mission, whole=False)
    for d, row in zip(designs, rows["typical_shock"]):
        res = simulate(d, inputs[0])
        direct = 100 * response_fds(res.accel_body_m_s2, inputs[0].sample_rate_hz, mission, freqs)
        np.testing.assert_allclose([row[f"damage_35hz_{a}"] for a in "xyz"], direct[0], rtol=1e-6)


def test_stops_that_engage_in_typical_shocks_raise_the_35hz_damage():
    """The thesis' trend (section 7.5): on two stop thicknesses, the engage distance at which
    the stops never touch in the typical shock gives less 35 Hz damage than a shorter one."""
    base = _raw()
    for sheets, short, long in ((3, 0.4, 0.5), (4, 0.35, 0.5)):
        rows, _, _ = _rows([_with_stops(base, sheets, short), _with_stops(base, sheets, long)])
        typ = rows["typical_shock"]
        assert typ[0]["stop_touched"] and not typ[1]["stop_touched"]
        for a in "xz":
            assert typ[1][f"damage_35hz_{a}"] < typ[0][f"damage_35hz_{a}"], (sheets, a)


def test_damage_ratio_requirement_fails_every_row_and_simulate(tmp_path):
    req = {"max_damage_ratio": {"reference": {"standard": "un38.3-t3", "axis": "z"}, "at_hz": [35], "z": 1e-12}}
    raw = _with_stops(_raw(requirements=req), 3, 0.5)
    rows, _, _ = _rows([raw])
    for r in (rows["typical_shock"][0], rows["severe_shock"][0]):
        assert not r["feasible"] and not r["meets_requirements"]
        assert "requirement max_damage_ratio.z" in r["reasons"]
        assert r["margin_max_damage_ratio_z"] < 0
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(raw))
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["simulate", str(path), "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "max_damage_ratio" in res.output
    for name in ("typical_shock", "severe_shock"):
        s = json.loads((out / name / "summary.json").read_text())
        assert s["feasible"] is False and any("max_damage_ratio.z" in r for r in s["reasons"])
        assert s["requirement_margins"]["margin_max_damage_ratio_z"] == pytest.approx(rows[name][0]["margin_max_damage_ratio_z"], rel=1e-6)
    frame = __import__("pandas").read_csv(out / "damage.csv")
    assert {"f_n_hz", "life_damage_z", "typical_shock_damage_z", "reference_damage"} <= set(frame.columns)
    assert (out / "damage.png").exists()


@pytest.mark.parametrize("mission, requirements, message", [
    ({"duty": [{"input": "nope", "count": 1}]}, None, "mission.duty[0].input: 'nope' is not an input of this config"),
    ({"duty": [{"input": "typical_shock", "count": 1, "hours": 2}]}, None, "mission.duty[0]"),
    (None, {"max_damage_ratio": {"reference": {"standard": "un38.3-t3"}, "z": 1}}, "requirements.max_damage_ratio: needs a mission"),
    ({"duty": [{"input": "typical_shock", "count": 1}]},
     {"max_damage_ratio": {"reference": {"standard": "un38.3-t4"}, "z": 1}}, "requirements.max_damage_ratio.reference.standard"),
    ({"duty": [{"input": "typical_shock", "count": 1}], "uncertainty": {"samples": 4}},
     {"max_damage_ratio": {"reference": {"standard": "un38.3-t3"}, "z": 1}}, "requirements.max_damage_ratio: not judged under uncertainty"),
])
def test_bad_missions_are_one_line_errors(tmp_path, mission, requirements, message):
    mission = None if mission is None else dict(mission)
    unc = None if mission is None else mission.pop("uncertainty", None)  # a top-level key, carried in the case's mission
    raw = _raw(mission=mission, requirements=requirements)
    if unc is not None:
        raw["uncertainty"] = unc
    if mission is None:
        raw.pop("mission")
    if requirements is None:
        raw.pop("requirements")
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(raw))
    res = CliRunner().invoke(main, ["simulate", str(path), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2, res.output
    assert message in res.output and len(res.output.strip().splitlines()) == 1
    with pytest.raises(ConfigError):
        from batsusp.sweep import plan_from_config

        plan_from_config({**raw, "sweep": {"bump_stops.top.sheets": [3]}}, tmp_path)


def test_report_shows_severe_peak_beside_life_damage(tmp_path):
    """A sweep with a mission: its rows carry the damage columns, and ``batsusp report`` puts
    the severe peak beside the 35 Hz life damage with its Pareto front."""
    import pandas as pd

    from batsusp.sweep import run_sweep
    from batsusp.sweep.summary import damage_trade

    raw = _raw()
    raw["sweep"] = {"bump_stops.top.engage_frac": [0.4, 0.5], "bump_stops.bottom.engage_frac": [0.5]}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(raw))
    out = tmp_path / "res"
    run_sweep(path, out)
    df = pd.read_parquet(out)
    assert {"life_damage_35hz_z", "damage_35hz_z", "mission_records"} <= set(df.columns)
    t = damage_trade(df, "severe_shock")
    assert len(t) == 2 and np.allclose(t[["severe_shock_share", "typical_shock_share"]].sum(axis=1), 1.0)
    res = CliRunner().invoke(main, ["report", str(out)])
    assert res.exit_code == 0, res.output
    assert "severe peak against the mission's life damage at 35 Hz" in res.output  # the summary's damage table
    text = (out / "_report" / "report.md").read_text()
    assert "## Durability: severe peak against 35 Hz life damage" in text
    assert (out / "_report" / "damage.png").stat().st_size > 5000


def test_simulate_of_part_of_the_duty_cycle_cannot_pass_the_damage_requirement(tmp_path):
    """``simulate --input`` naming only some of the duty cycle's inputs computes no mission; a
    max_damage_ratio then fails as not computed, never passes unjudged."""
    req = {"max_damage_ratio": {"reference": {"standard": "un38.3-t3", "axis": "z"}, "z": 1.0}}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(_with_stops(_raw(requirements=req), 3, 0.5)))
    out = tmp_path / "out"
    res = CliRunner().invoke(main, ["simulate", str(path), "--input", "typical_shock", "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "Mission damage not computed: the duty cycle's severe_shock not run" in res.output
    s = json.loads((out / "summary.json").read_text())
    assert s["feasible"] is False and "requirement max_damage_ratio: not computed" in "; ".join(s["reasons"])
    assert not (out / "damage.csv").exists()


@pytest.mark.parametrize("command", [["optimize-bumpstop"], ["tune-linear"]])
def test_one_input_searches_refuse_the_damage_requirement(tmp_path, command):
    """tune-linear and optimize-bumpstop judge one input at a time: a max_damage_ratio they
    cannot judge is one line, exit 2, not a pick that never met it."""
    req = {"max_damage_ratio": {"reference": {"standard": "un38.3-t3", "axis": "z"}, "z": 1.0}}
    path = tmp_path / "c.yaml"
    path.write_text(yaml.safe_dump(_raw(requirements=req)))
    res = CliRunner().invoke(main, [*command, str(path), "--out", str(tmp_path / "o")])
    assert res.exit_code == 2, res.output
    assert "requirements.max_damage_ratio:" in res.output and len(res.output.strip().splitlines()) == 1
