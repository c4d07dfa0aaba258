"""One design label: every parameter shows, the text is stable, and sweep rows label as Designs do."""

import math

import numpy as np
import pandas as pd
import pytest

from batsusp.model.labels import design_label, design_labels, legend, varying_columns
from batsusp.model.space import design_params

from conftest import make_design

LINEAR_TOP = {"top": {"material": "linear", "stiffness_n_m": 1.0e6, "zeta": 0.05, "points": [1, 5, 26, 30],
                      "engage_frac": 0.5}}
SILICONE = design_params(make_design())  # stacked Design E, Table 7-2 stops (all silicone)
LINEAR = design_params(make_design(bump_stops={g: dict(LINEAR_TOP["top"]) for g in ("x", "y", "top", "bottom")}
                                   | {"x": {**LINEAR_TOP["top"], "points": [5, 10, 15]},
                                      "y": {**LINEAR_TOP["top"], "points": [1, 26]}}))
LINEAR_FIELDS = ("stiffness_n_m", "zeta")


def _changed(v):
    """Another value of the same kind."""
    if isinstance(v, str):
        return {"HT-1250": "HT-1260", "stacked": "single", "auto": "shock"}.get(v, v + "-2")
    if v is None or (isinstance(v, float) and math.isnan(v)):
        return 0.1
    if isinstance(v, list):
        return v[:-1] + [v[-1] + 1] if v else [1]
    if isinstance(v, (int, np.integer)) and not isinstance(v, bool):
        return int(v) + 1
    return float(v) * 1.5 + 0.01


def _cases():
    for col in SILICONE:
        linear_only = col.startswith("bump_") and col.endswith(LINEAR_FIELDS[0])
        yield pytest.param(LINEAR if linear_only else SILICONE, col, id=col)
    for g in ("x", "y", "top", "bottom"):
        for f in LINEAR_FIELDS:
            yield pytest.param(LINEAR, f"bump_{g}_{f}", id=f"linear-bump_{g}_{f}")


@pytest.mark.parametrize("base,col", list(_cases()))
def test_designs_differing_in_any_parameter_get_different_labels(base, col):
    other = {**base, col: _changed(base[col])}
    a, b = design_labels([base, other])
    assert a != b, (col, a)
    if col in varying_columns([base, other]) and not col.startswith("damping_"):
        return  # a context column (clearance, battery, …) is named only when it varies in the set
    assert design_label(base) != design_label(other), col


def test_removing_a_stop_group_changes_the_label():
    other = {**SILICONE, "bump_y_material": None}
    assert "y:" in design_label(SILICONE) and "y:" not in design_label(other)


def test_silicone_label_text():
    assert design_label(make_design()) == (
        "M6-140-10×10; x: HT-1250 4×0.125 in, 12 in²/pt at 5,10,15, engage 50 %; "
        "y: BF-1000 1×0.5 in, 12 in²/pt at 1,26, engage 50 %; "
        "top: HT-1250 3×0.125 in, 12 in²/pt at 1,5,26,30, engage 50 %; "
        "bottom: HT-1250 4×0.125 in, 12 in²/pt at 1,5,26,30, engage 50 %")


def test_linear_label_names_the_stiffness_not_sheets():
    d = make_design(bump_stops=LINEAR_TOP, damping={"extra_zeta": 0.05})
    assert design_label(d) == "M6-140-10×10; top: linear 1 MN/m ζ 0.05 at 1,5,26,30, engage 50 %; +ζ 0.05"
    assert "×0" not in design_label(d)


def test_a_sweep_row_labels_as_its_design():
    """Parquet returns lists as arrays and missing groups as None/NaN: the label is the same."""
    d = make_design(bump_stops=LINEAR_TOP)
    row = pd.DataFrame([design_params(d)]).iloc[0]
    row["isolator_points"] = np.asarray(row["isolator_points"])
    assert design_label(row) == design_label(d) == design_label(design_params(d))


def test_nonstandard_isolator_points_and_varying_clearance_are_named():
    p = {**SILICONE, "isolator_points": [1, 2, 3, 4, 5, 26, 27, 28, 29, 31]}
    assert design_label(p).startswith("M6-140-10×10 at 1–5,26–29,31;")
    a, b = design_labels([SILICONE, {**SILICONE, "clearance_x_in": 4.5}])
    assert a.endswith("clearance x 3.25 in") and b.endswith("clearance x 4.5 in")


@pytest.mark.parametrize("base,col", list(_cases()))
def test_the_short_legend_tells_apart_what_the_full_labels_do(base, col):
    """The sweep summary names designs by short labels within 100 columns (what they share once,
    then per design what differs): two designs one parameter apart get different lines."""
    other = {**base, col: _changed(base[col])}
    rows = [{**base, "design_id": "a"}, {**other, "design_id": "b"}]
    lines = legend(rows, varying_columns([base, other]))
    a, b = (line.split(None, 1)[1] for line in lines if line.split()[0] in ("a", "b"))
    assert a != b, (col, lines)
    assert all(len(line) <= 100 for line in lines)


def test_sweep_summary_fits_100_columns_and_json_keeps_the_full_labels(tmp_path):
    """A real sweep (the small one with a milder pulse, so designs pass): every line of the printed
    summary within 100 columns, every best design named in the legend; json has the full label."""
    import yaml

    from batsusp.sweep import read_results, run_sweep, summary_table, summary_tables

    from test_sweep import SMALL

    cfg = yaml.safe_load(SMALL.read_text())
    cfg["inputs"][0]["peak_g"] = 10
    path = tmp_path / "small.yaml"
    path.write_text(yaml.safe_dump(cfg))
    run_sweep(path, tmp_path / "out", chunk_size=50)
    df = read_results(tmp_path / "out")
    text = summary_table(df)
    assert max(map(len, text.splitlines())) <= 100, text
    best = summary_tables(df)[-1].rows
    assert best and all(f"  {r['design_id']}  " in text for r in best)
    full = {r["design_id"]: r["label"] for r in best}
    assert all(full[d] == design_label(df[df.design_id == d].iloc[0], varying_columns(df.drop_duplicates("design_id")))
               for d in full)
    assert max(len(v) for v in full.values()) > 100  # the full labels would not have fitted
