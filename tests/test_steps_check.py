"""The step check's shortcuts held to the brute-force check they replace (docs/trust.md,
"Verdicts"; docs/performance.md, "The step check"): every checked row rerun alone, with all its
stops, over its whole record at STEP_CHECK_FACTOR × its substeps."""

import dataclasses

import numpy as np
import pytest

from batsusp import evaluate_designs, load_input
from batsusp.model.steps import STEP_CHECK_FACTOR, step_check_reason
from batsusp.sweep import plan_sweep, rows as sweep_rows, vibration as sweep_vibration
from batsusp.sweep.rows import record_view


@pytest.fixture(scope="module")
def stacked_designs():
    """Designs of configs/stacked.yaml whose finer runs share (3072–3079: the top and bottom
    stops vary and the typical shock touches only the X stops), designs the check refuses
    (515 and 595 under the typical shock, 3195 and 3255 under the severe one), and the
    stiff-stop designs of tests/test_verdicts.py (1e7 N/m checked and kept, 1e8 and 1e9 N/m
    refused under the severe shock)."""
    from test_verdicts import STIFF, stacked_e_with_linear_stops

    space = plan_sweep("stacked").space
    return ([space.design(i) for i in (*range(3072, 3080), 0, 515, 595, 3195, 3255)]
            + [stacked_e_with_linear_stops(k) for k in STIFF[1:4]])


def _brute_force(designs, rows, inp):
    """(step_check_diff, refused) of each checked row, each rerun alone at the finer step over
    its whole record (what check_steps did before its runs were shared)."""
    out = []
    for d, row in zip(designs, rows):
        if np.isnan(row["step_check_diff"]):
            out.append(None)
            continue
        [coarse] = evaluate_designs([d], [inp], step_check=False)
        [fine] = evaluate_designs([dataclasses.replace(d, substeps=STEP_CHECK_FACTOR * coarse["substeps"])], [inp],
                                  step_check=False)
        diff, why = step_check_reason(d, record_view(coarse), record_view(fine), coarse["substeps"], fine["feasible"],
                                      fine["reasons"])
        out.append((diff, why is not None))
    return out


@pytest.mark.parametrize("name,start", [("typical_shock", "touched"), ("severe_shock", "touched"),
                                        ("typical_shock", "none")])
def test_the_shared_step_check_equals_every_row_rerun_alone(stacked_designs, name, start, monkeypatch):
    """The finer runs shared across stop variants their probes prove untouched give every
    checked row the step_check_diff and verdict of its own whole-record rerun, bit for bit, with
    fewer kernel runs; and equal the check with nothing shared (reuse_vibration=False). Started
    with no stop group at all (``start`` none), the probes alone must find every group a run
    touches."""
    inp = load_input(name)
    if start == "none":
        monkeypatch.setattr(sweep_rows, "_touched_groups", lambda design, row: set())
    runs = []
    real = sweep_vibration.run_batch

    def counting(batch, *args, **kwargs):
        runs.append(len(batch.arrays))
        return real(batch, *args, **kwargs)

    monkeypatch.setattr(sweep_vibration, "run_batch", counting)
    shared = evaluate_designs(stacked_designs, [inp])
    n_shared, runs[:] = sum(runs), []
    alone = evaluate_designs(stacked_designs, [inp], reuse_vibration=False)
    n_alone = sum(runs)
    checked = [not np.isnan(r["step_check_diff"]) for r in shared]
    assert sum(checked) >= 4 and n_alone == sum(checked)
    if start == "touched":  # started with its groups, a run is shared or alone: never run twice
        assert n_shared < n_alone if name == "typical_shock" else n_shared <= n_alone
    for a, b in zip(shared, alone):
        assert (a["feasible"], a["reasons"]) == (b["feasible"], b["reasons"])
        assert a["step_check_diff"] == b["step_check_diff"] or (np.isnan(a["step_check_diff"])
                                                                and np.isnan(b["step_check_diff"]))
    expected = _brute_force(stacked_designs, shared, inp)
    assert any(e is not None and e[1] for e in expected) and not all(e is None or e[1] for e in expected)
    for row, e in zip(shared, expected):
        if e is not None:
            assert row["step_check_diff"] == e[0]
            assert ("not converged in the step" in row["reasons"]) == e[1]
