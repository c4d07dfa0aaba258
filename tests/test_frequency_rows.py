"""The frequency method's rows built from columns equal the per-design rows, column by column.

A sweep chunk judges the frequency method's verdicts as arrays over its designs
(:func:`batsusp.analysis.frequency.verdict_columns`) and builds its rows from those columns
(``evaluate_designs(..., shared=True)``); the reference is the per-design path
(:func:`batsusp.analysis.frequency.verdicts`, one :func:`batsusp.model.feasibility.verdict` per
design, one row dict per design: ``shared=False``). A few hundred designs (stacked with
requirements, both stiffness sets; single; statically infeasible ones) under inputs that make
rows feasible, not linear, bottomed out, colliding, failing each requirement, and a sine sweep;
every value the same (bit for bit: the same operations), of the same type, in the same order.
"""

import copy
import dataclasses

import numpy as np
import pytest
import yaml
from test_rows_chunked import _same

from batsusp.analysis import frequency
from batsusp.inputs.records import load_input
from batsusp.sweep import evaluate_designs, plan_sweep

from conftest import config_dict, make_design

REQUIREMENTS = {"max_accel_g": {"z": 10}, "min_isolation_db": {"at_hz": 20, "z": 3},
                "max_response_grms": {"z": 0.3}, "max_silicone_area_in2": 230}


def _random(name, level, axis="z", method="frequency"):
    return {"type": "random", "freq_hz": [5, 200], "psd_g2_hz": [level, level], "length_s": 1.0, "axis": axis,
            "sample_rate_hz": 2000, "seed": 3, "kind": "vibration", "name": name, "method": method}


INPUTS = [_random("rv_low", 2e-6), _random("rv_mid", 2e-4, axis="xyz"), _random("rv_high", 5e-3),
          {"standard": "gb38031-2025-random", "axis": "z", "length_s": 1.0, "method": "frequency"},
          {"type": "swept_sine", "axis": "y", "amplitude_g": 0.4, "f_start_hz": 5, "f_end_hz": 100, "length_s": 1.0,
           "kind": "vibration", "name": "sweep", "method": "frequency"}]


def _space(tmp_path, name, **changes):
    raw = copy.deepcopy(config_dict(f"{name}.yaml"))
    raw.update(changes)
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(raw, sort_keys=False))
    plan = plan_sweep(path)
    return plan.space.designs(0, len(plan.space))


@pytest.fixture(scope="module")
def designs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("frequency_rows")
    stacked = _space(tmp, "stacked", requirements=REQUIREMENTS, sweep={
        "isolator.part": ["M6-120-10", "M6-140-10"], "isolator.count": "auto",
        "clearance_in.top": [0.75, 0.3], "bump_stops.x.material": ["HT-1250", "HT-1260"],
        "bump_stops.top.area_in2": [12, 20], "bump_stops.bottom.sheets": [2, 3], "damping.zeta_low": [0.02, 0.05]})
    single = _space(tmp, "single")[::7]
    # two stiffness sets in one list (one linear system per set), and statically infeasible designs
    shock = [dataclasses.replace(d, stiffness="shock") for d in stacked[::5]]
    static = [make_design("stacked_E.yaml"), make_design("single_F.yaml")]
    return stacked + single + shock + static


@pytest.fixture(scope="module")
def rows(designs):
    inputs = [load_input(spec, mass_kg=724) for spec in INPUTS]
    new = evaluate_designs(designs, inputs, step_check=False)
    ref = evaluate_designs(designs, inputs, step_check=False, shared=False)
    return new, ref


def test_rows_from_columns_equal_the_per_design_rows(rows):
    new, ref = rows
    assert len(new) == len(ref) > 1000
    for a, b in zip(new, ref):
        assert list(a) == list(b), (a["design_id"], a["input"])
        bad = [k for k in a if not _same(a[k], b[k])]
        assert not bad, (a["design_id"], a["input"], bad)


def test_the_rows_cover_every_reason_the_frequency_method_gives(rows, designs):
    new, _ = rows
    reasons = "; ".join(r["reasons"] for r in new)
    for text in ("isolator bottom-out in comp", "isolator bottom-out in tension", "collision with the top wall",
                 "collision with the bottom wall", "requirement min_isolation_db.z", "requirement max_response_grms.z",
                 "requirement max_silicone_area_in2", "in + engage gap", frequency.NOT_LINEAR_REASON):
        assert text in reasons, text
    assert any(r["feasible"] for r in new) and not all(r["feasible"] for r in new)
    assert any(r["linear_valid"] for r in new) and not all(r["linear_valid"] for r in new)
    assert any(r["feasible"] and "meets_requirements" in r for r in new)  # requirements met, margins ≥ 0
    assert {r["stiffness_set"] for r in new} == {"vibration", "shock"}
    assert {d.assembly for d in designs} == {"stacked", "single"}
    assert any(np.isnan(r["response_grms_z"]) for r in new)  # the sine sweep's rows


def test_method_auto_takes_the_linear_rows_from_columns(designs):
    """auto: the columns give the rows of the designs whose linear answer holds; the kernel the rest."""
    some = designs[:: len(designs) // 12][:12]
    inp = load_input(_random("rv_auto", 4e-4, method="auto"), mass_kg=724)
    new = evaluate_designs(some, [inp], step_check=False)
    ref = evaluate_designs(some, [inp], step_check=False, shared=False)
    assert {r["method"] for r in new} == {"time", "frequency"}
    for a, b in zip(new, ref):
        assert list(a) == list(b) and all(_same(a[k], b[k]) for k in a), a["design_id"]


def test_verdict_columns_equal_verdicts_with_non_finite_metrics(designs):
    """A non-finite response (a NaN line in the spectrum) is a reason in both, never feasible."""
    some = designs[:40] + designs[-2:]
    inp = load_input(_random("rv", 1e-4), mass_kg=724)
    spec = frequency.input_spectrum(inp)
    for level in (spec.level, np.where(np.arange(spec.freq_hz.size)[:, None] == 7, np.nan, spec.level)):
        s = dataclasses.replace(spec, level=level)
        cols = frequency.verdict_columns(some, inp, s)
        for i, r in enumerate(frequency.verdicts(some, inp, s)):
            v = r["verdict"]
            assert cols["reasons"][i] == v["reasons"]
            assert [cols[k][i] for k in ("feasible", "collision", "bottom_out", "linear_valid")] == \
                [v["feasible"], v["collision"], v["bottom_out"], r["linear_valid"]]
            for key in ("max_iso_frac", "min_clearance_in"):
                assert all(_same(float(cols[key][g][i]), v[key][g]) for g in v[key])
            assert all(_same(float(cols["max_bump_strain"][g][i]), np.nan if x is None else x)
                       for g, x in v["max_bump_strain"].items())
            assert cols["requirement_margins"][i] == v.get("requirement_margins") or all(
                _same(x, v["requirement_margins"][k]) for k, x in cols["requirement_margins"][i].items())
            for key in ("peak_accel_g", "response_grms_g", "isolation_db"):
                assert np.array_equal(cols[key][i], r[key], equal_nan=True)
    assert all(any(x.startswith("non-finite metric: max_iso_") for x in why) for why in cols["reasons"])
    assert not cols["feasible"].any()
