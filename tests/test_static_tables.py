"""Tables 7-1 and 7-3: the statically feasible designs, from the load rule and the layouts."""

import json

import pytest
from click.testing import CliRunner

from batsusp.cli import main

from conftest import CONFIGS

# (isolator, count, points, mg/Load_max, mg/Load_min, D_static in), as printed
TABLE_7_1 = [
    ("M6-120-10", 6, [1, 3, 5, 26, 28, 30], 4.31, 7.60, 0.0634),
    ("M6-130-10", 6, [1, 3, 5, 26, 28, 30], 5.70, 9.98, 0.0832),
    ("M6-130-10", 8, [1, 2, 4, 5, 26, 27, 29, 30], 5.70, 9.98, 0.0624),
    ("M6-140-10", 8, [1, 2, 4, 5, 26, 27, 29, 30], 7.42, 12.78, 0.0798),
    ("M6-140-10", 10, [1, 2, 3, 4, 5, 26, 27, 28, 29, 30], 7.42, 12.78, 0.0639),
    ("M6-140-10", 12, [1, 2, 3, 4, 5, 6, 10, 21, 25, 26, 27, 28, 29, 30], 7.42, 12.78, 0.0532),
]
TABLE_7_3 = [
    ("M6-120-10", 4, [3, 13], 2.45, 4.32, 0.0541),
    ("M6-130-10", 4, [3, 13], 3.24, 5.68, 0.0710),
    ("M6-140-10", 6, [3, 8, 13], 4.22, 7.26, 0.0606),
    ("M6-150-10", 6, [3, 8, 13], 5.68, 9.56, 0.0797),
    ("M6-150-10", 8, [1, 5, 11, 15], 5.68, 9.56, 0.0598),
    ("M10-215-08", 4, [3, 13], 2.99, 5.37, 0.0673),
]


@pytest.mark.parametrize("config,table", [("stacked.yaml", TABLE_7_1), ("single.yaml", TABLE_7_3)])
def test_designs_reproduce_thesis_table(config, table):
    out = CliRunner().invoke(main, ["designs", str(CONFIGS / config), "--format", "json"])
    assert out.exit_code == 0, out.output
    rows = json.loads(out.output)["feasible"]
    assert [(r["part"], r["count"], r["points"]) for r in rows] == [t[:3] for t in table]
    for r, (_, _, _, mg_max, mg_min, d_in) in zip(rows, table):
        assert abs(r["mg_over_load_max"] - mg_max) <= 0.01 + 1e-9
        assert abs(r["mg_over_load_min"] - mg_min) <= 0.01 + 1e-9
        assert round(r["d_static_in"], 4) == d_in


def test_every_rejection_names_its_rule():
    out = CliRunner().invoke(main, ["designs", str(CONFIGS / "stacked.yaml"), "--format", "json"])
    rejected = json.loads(out.output)["rejected"]
    assert {(r["part"], r["count"]) for r in rejected} >= {("M6-120-10", 8), ("M6-130-10", 10), ("M6-140-10", 6)}
    assert all(r["rule"].startswith("Eq 7-2") for r in rejected)


def test_geometric_filter_drops_taller_parts_in_the_stack(tmp_path):
    """Eq 7-1 with the 2.0 in bay keeps M6-140 (1.40 + 0.55) and drops M6-150 (1.50 + 0.70)."""
    text = (CONFIGS / "stacked.yaml").read_text().replace(
        "isolator.part: [M6-120-10, M6-130-10, M6-140-10]", "isolator.part: [M6-140-10, M6-150-10, M6-160-10]")
    cfg = tmp_path / "c.yaml"
    cfg.write_text(text)
    out = CliRunner().invoke(main, ["designs", str(cfg), "--format", "json"])
    data = json.loads(out.output)
    assert {r["part"] for r in data["feasible"]} == {"M6-140-10"}
    dropped = {r["part"]: r["rule"] for r in data["rejected"] if r["count"] is None}
    assert set(dropped) == {"M6-150-10", "M6-160-10"}
    assert dropped["M6-150-10"].startswith("Eq 7-1")


def test_single_geometry_is_reported_not_checked():
    """IDC widths are unknown: Eq 7-3 is 'not checked', never silently passed."""
    out = CliRunner().invoke(main, ["designs", str(CONFIGS / "single.yaml"), "--format", "json"])
    assert {r["geometry"] for r in json.loads(out.output)["feasible"]} == {"not checked"}
    table = CliRunner().invoke(main, ["designs", str(CONFIGS / "single.yaml")])
    assert "geometry not checked" in table.output and "M10-215-08" in table.output
