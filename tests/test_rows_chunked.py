"""The sweep's chunked path equals the per-design path, row by row and column by column.

A chunk (:func:`batsusp.sweep.plan.compute_chunk`) builds its designs from shared parts
(:meth:`batsusp.model.space.Space.designs`) and computes parameter columns, ids, compiled arrays and
step plans once per part they share (``evaluate_designs(..., shared=True)``). The reference is
every design built from its own config (:meth:`Space.design`) and evaluated one by one
(``shared=False``): the code path the sweep had before. Two small spaces unlike each other: an
inline isolator with linear stops (damping, stiffness, engage and whole-group axes, invalid and
pruned combinations, requirements) and the stacked catalogue space of ``tests/data``; each under
a shock and vibration inputs judged in the time domain and by ``auto``.
"""

import math

import numpy as np
import pytest
import yaml

from batsusp.model.design import compile_design, compile_designs
from batsusp.model.space import designs_params
from batsusp.model.steps import stiffest_mode, stiffest_modes
from batsusp.sweep import evaluate_designs, plan_sweep
from batsusp.sweep.plan import compute_chunk
from batsusp.sweep.store import rows_to_table

from conftest import TESTS

DATA = TESTS / "data"

SHOCK = {"type": "half_sine", "axis": "xyz", "peak_g": 12, "duration_ms": 6, "length_s": 0.25,
         "sample_rate_hz": 2000, "kind": "shock", "name": "pulse"}
RANDOM = {"type": "random", "freq_hz": [5, 300], "psd_g2_hz": [0.002, 0.002], "length_s": 1.0,
          "sample_rate_hz": 2000, "axis": "all", "seed": 4, "kind": "vibration"}
LINEAR = {"material": "linear", "stiffness_n_m": 2.0e5, "zeta": 0.1, "engage_frac": 0.5}

INLINE = {
    "name": "inline-small", "assembly": "stacked",
    "battery": {"mass_kg": 724, "size_m": [0.989, 0.456, 0.536]},
    "clearance_in": {"x": 3.25, "y": 0.75, "top": 0.75, "bottom": 0.75},
    "isolator": {"part": {"name": "bench-inline", "kv_comp_lbf_in": 2500, "ks_comp_lbf_in": 1575,
                          "ks_shear_lbf_in": 500, "kv_shear_lbf_in": 800, "max_comp_in": 0.55, "max_shear_in": 0.59,
                          "load_min_lbf": 125, "load_max_lbf": 215},
                 "points": [1, 2, 4, 5, 26, 27, 29, 30]},
    "bump_stops": {"x": {**LINEAR, "points": [5, 10, 15]}, "top": {**LINEAR, "points": [1, 5, 26, 30]},
                   "bottom": {**LINEAR, "points": [1, 5, 26, 30]}},
    "requirements": {"max_accel_g": {"x": 20, "y": 20, "z": 25}, "max_response_grms": {"x": 1.0, "y": 1.0, "z": 1.0},
                     "max_silicone_area_in2": 200},
    "inputs": [SHOCK, {**RANDOM, "name": "rv_time", "method": "time"}, {**RANDOM, "name": "rv_freq", "method": "frequency"},
               {**RANDOM, "name": "rv_auto", "psd_g2_hz": [1e-3, 1e-3]}],
    "sweep": {
        "damping.zeta_low": [0.03, 0.07],
        # a silicone x stop with a stiffness, or a linear one without, is an invalid combination
        "bump_stops.x.material": ["linear", "HT-1250"],
        "bump_stops.x.stiffness_n_m": [None, 1.0e5, 8.0e5],
        "bump_stops.x.area_in2": [None, 12],
        "bump_stops.top.stiffness_n_m": [1.0e5, 1.0e9],  # 1e9: stiff enough for the step plan and step check
        "bump_stops.bottom.engage_frac": [0.4, 1.5],  # 1.5: pruned by the engage rule
        # a whole group swept in from null (it comes last in the design's groups)
        "bump_stops.y": [None, {**LINEAR, "stiffness_n_m": 4.0e5, "points": [1, 26]}],
    },
}


def _stacked():
    raw = yaml.safe_load((DATA / "sweep_small.yaml").read_text())
    raw["inputs"] = [raw["inputs"][0], {**raw["inputs"][1], "name": "rv_time", "method": "time"},
                     {**raw["inputs"][1], "name": "rv_auto", "length_s": 1.0, "psd_g2_hz": [1e-3, 1e-3]}]
    raw["sweep"]["damping.constant_zeta"] = [None, 0.1]
    return raw


SPACES = {"inline": lambda: INLINE, "stacked": _stacked}


def _same(a, b) -> bool:
    """Equal values of one type; NaN equals NaN; arrays element by element."""
    if isinstance(a, np.ndarray) or isinstance(b, np.ndarray):
        return (isinstance(a, np.ndarray) and isinstance(b, np.ndarray) and a.dtype == b.dtype
                and a.shape == b.shape and np.array_equal(a, b, equal_nan=True))
    if type(a) is not type(b):
        return False
    if isinstance(a, float):
        return a == b or (math.isnan(a) and math.isnan(b))
    if isinstance(a, (list, tuple)):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    return a == b


@pytest.fixture(scope="module", params=sorted(SPACES))
def plan(request, tmp_path_factory):
    path = tmp_path_factory.mktemp(request.param) / "space.yaml"
    path.write_text(yaml.safe_dump(SPACES[request.param](), sort_keys=False))
    return plan_sweep(path, chunk_size=7)  # chunks that cut across every axis


def test_the_spaces_cover_what_the_shared_parts_could_get_wrong(plan):
    assert sum(plan.space.pruned.values()) > 0 and len(plan.space) > 2 * plan.chunk_size
    if plan.cfg.name == "inline-small":
        assert any(rule.startswith("invalid combination") for rule in plan.space.pruned)
        orders = {tuple(plan.space.design(i).bumps) for i in range(len(plan.space))}
        assert orders == {("x", "top", "bottom"), ("x", "top", "bottom", "y")}


def test_designs_from_shared_parts_equal_designs_from_their_configs(plan):
    n = len(plan.space)
    for start in range(0, n, plan.chunk_size):
        stop = min(n, start + plan.chunk_size)
        shared = plan.space.designs(start, stop)
        for i, d in zip(range(start, stop), shared):
            own = plan.space.design(i)
            assert d == own and list(d.bumps) == list(own.bumps), i


def test_shared_params_arrays_and_modes_equal_per_design(plan):
    designs = plan.space.designs(0, len(plan.space))
    params, ids = designs_params(designs)
    reference = [evaluate_designs([d], plan.inputs[:1], shared=False, step_check=False)[0] for d in designs[:3]]
    for p, did, row in zip(params, ids, reference):
        assert did == row["design_id"] and all(_same(v, row[k]) for k, v in p.items()) and list(p) == list(row)[1:len(p) + 1]
    for s in ("shock", "vibration"):
        arrays = compile_designs(designs, s)
        for d, a, m in zip(designs, arrays, stiffest_modes(designs, arrays)):
            ref = compile_design(d, s)
            for field in ("body", "isolators", "iso_pos_m", "bumps"):
                x, y = getattr(a, field), getattr(ref, field)
                assert x.dtype == y.dtype and np.array_equal(x, y), field
            assert a.bump_labels == ref.bump_labels and a.stiffness_set == ref.stiffness_set
            assert a.uses_estimates == ref.uses_estimates
            assert list(a.group_rows) == list(ref.group_rows)
            assert all(np.array_equal(a.group_rows[g], ref.group_rows[g]) for g in ref.group_rows)
            assert m == stiffest_mode(d, ref)


def test_chunk_rows_equal_the_per_design_rows_in_every_column(plan):
    new, ref = [], []
    for index in range(plan.n_chunks):
        start, stop = plan.chunk_range(index)
        new += compute_chunk(plan, index)
        own = [plan.space.design(i) for i in range(start, stop)]
        ref += evaluate_designs(own, plan.inputs, step_check=plan.cfg.step_check, shared=False)
    assert len(new) == len(ref) == len(plan.space) * len(plan.inputs)
    for a, b in zip(new, ref):
        assert list(a) == list(b)
        bad = [k for k in a if not _same(a[k], b[k])]
        assert not bad, (a["design_id"], a["input"], bad)
    t_new, t_ref = rows_to_table(new, {}), rows_to_table(ref, {})  # the chunk file's schema and values
    assert t_new.schema.equals(t_ref.schema)
    assert all(_same(t_new[c].to_pylist(), t_ref[c].to_pylist()) for c in t_ref.column_names)
    # what the rows exercise: the step check, vibration reuse, both methods, infeasible rows
    assert any(np.isfinite(r["step_check_diff"]) for r in new)
    assert any(r["vibration_reused"] for r in new)
    assert {r["method"] for r in new} == {"time", "frequency"}
    assert any(r["linear_valid"] is False and r["method"] == "time" for r in new)  # auto sent it to the kernel
    assert any(r["feasible"] for r in new) and not all(r["feasible"] for r in new)
