"""``--format table|csv|json`` on every command that prints a table: the JSON parses and holds
the text table's columns; the CSV has the same fields. Also the catalogue's filters, unit
symbols and case-insensitive lookup, srs --per-octave, the spectra's CSV files, and the
optimiser's defaults and messages."""

import csv
import io
import json

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from batsusp.analysis import signals as analysis
from batsusp.cli import main
from batsusp.core.tables import Column, Table, render
from batsusp.model import catalog

from conftest import CONFIGS


def _json(args):
    res = CliRunner().invoke(main, [*map(str, args), "--format", "json"])
    assert res.exit_code == 0, res.output
    return json.loads(res.stdout)


def _text(args):
    res = CliRunner().invoke(main, list(map(str, args)))
    assert res.exit_code == 0, res.output
    return res.stdout


def _header(text: str, first: str) -> list[str]:
    """The column names of the text table whose header line starts with ``first``."""
    line = next(x for x in text.splitlines() if x.split()[:1] == [first])
    return line.split()


SHORT = [{"type": "half_sine", "axis": "xyz", "peak_g": 40, "duration_ms": 6, "length_s": 0.2, "sample_rate_hz": 2000,
          "kind": "shock", "name": "severe"},
         {"type": "half_sine", "axis": "xyz", "peak_g": 10, "duration_ms": 6, "length_s": 0.2, "sample_rate_hz": 2000,
          "kind": "shock", "name": "typical"}]


def test_table_renderings_agree():
    t = Table("t", [{"a_in": 1.5, "b": "x", "pts": [1, 2]}, {"a_in": None, "b": "yy", "pts": []}],
              [Column("a_in", "a", "in", ".2f"), Column("b", align="<")])
    text = render(t)
    assert text.splitlines()[:2] == ["   a  b", "[in]"] and "—" in text
    rows = list(csv.DictReader(io.StringIO(render(t, "csv"))))
    assert rows[0] == {"a_in": "1.5", "b": "x", "pts": "1 2"}
    assert json.loads(render(t, "json"))[1] == {"a_in": None, "b": "yy", "pts": []}
    both = json.loads(render([t, Table("u", [{"c": np.float64(2.0)}])], "json"))
    assert set(both) == {"t", "u"} and both["u"] == [{"c": 2.0}]


def test_designs_json_and_csv():
    data = _json(["designs", CONFIGS / "stacked.yaml"])
    assert set(data) == {"feasible", "rejected"}
    assert {"design", "part", "load_min_lbf", "count", "d_static_in", "points"} <= set(data["feasible"][0])
    res = CliRunner().invoke(main, ["designs", str(CONFIGS / "stacked.yaml"), "--format", "csv"])
    rows = list(csv.DictReader(io.StringIO(res.stdout)))
    assert [r["design"] for r in rows] == [r["design"] for r in data["feasible"]]


def test_designs_names_design_F_by_its_thesis_letter():
    data = _json(["designs", CONFIGS / "single_F.yaml"])
    assert [(r["design"], r["part"], r["count"]) for r in data["feasible"]] == [("F", "M10-215-08", 4)]
    assert [r["design"] for r in _json(["designs", CONFIGS / "single.yaml"])["feasible"]] == list("ABCDEF")
    assert _json(["designs", CONFIGS / "stacked_E.yaml"])["feasible"][1]["design"] == "E"


def test_modes_json_holds_the_table_columns():
    rows = _json(["modes", CONFIGS / "single.yaml"])
    assert len(rows) == 6 and {"design", "part", "count"} <= set(rows[0])
    assert all(f"f{k}_hz" in rows[0] and f"direction{k}" in rows[0] for k in range(1, 7))
    text = _text(["modes", CONFIGS / "single.yaml"])
    assert _header(text, "design")[:3] == ["design", "isolator", "#"]
    assert f"{rows[0]['f1_hz']:.2f}" in text


def test_catalog_list_filters_and_json():
    iso = _json(["catalog", "list", "--kind", "isolator", "--family", "idc"])
    assert iso and all(r["family"] == "IDC M-series" for r in iso)
    assert {"part", "family", "load_max_lbf", "kv_comp_lbf_in", "max_comp_in", "estimates"} <= set(iso[0])
    assert len(iso) < len(catalog.isolators())
    sil = _json(["catalog", "list", "--kind", "silicone", "--family", "solid"])
    assert sil and {r["kind"] for r in sil} == {"solid"}
    both = _json(["catalog", "list"])
    assert set(both) == {"isolators", "silicones"} and len(both["isolators"]) == len(catalog.isolators())
    text = _text(["catalog", "list", "silicones"])
    assert _header(text, "material")[:3] == ["material", "kind", "p(40%)_psi"]
    res = CliRunner().invoke(main, ["catalog", "list", "--family", "nope"])
    assert res.exit_code == 2 and res.output.count("\n") == 1 and "--family" in res.output


def test_catalog_show_si_symbols_case_insensitive_and_did_you_mean():
    text = _text(["catalog", "show", "m6-140-10"])  # any case
    assert "M6-140-10" in text and " N/m" in text and " N " in text and "lbf/in" in text
    assert " n/m" not in text and " n " not in text
    rows = _json(["catalog", "show", "M6-140-10"])
    assert {"field", "si", "inch_pound", "source"} <= set(rows[0])
    assert _json(["catalog", "show", "ht-1250"])[0] == {"field": "kind", "value": "solid", "source": ""}
    res = CliRunner().invoke(main, ["catalog", "show", "M6-140-1"])
    assert res.exit_code == 2 and res.output.count("\n") == 1 and "did you mean M6-140-10" in res.output
    assert catalog.isolator("m6-140-10").part == "M6-140-10" and catalog.silicone("ht-1250").name == "HT-1250"


@pytest.mark.parametrize("per_octave", [3, 6])
def test_srs_prints_every_frequency_asked_and_writes_csv(tmp_path, root, per_octave):
    rec = root / "inputs" / "severe_shock.parquet"
    rows = _json(["srs", rec, "--per-octave", per_octave, "--out", tmp_path])
    f = analysis.srs_freqs(1, 200, per_octave)
    assert np.allclose([r["f_n_hz"] for r in rows], f) and {"input_x_g", "input_z_g"} <= set(rows[0])
    saved = np.loadtxt(tmp_path / "srs.csv", delimiter=",", skiprows=1)
    assert saved.shape == (len(f), 4) and np.allclose(saved[:, 3], [r["input_z_g"] for r in rows])
    text = _text(["srs", rec, "--per-octave", per_octave, "--out", tmp_path])
    assert _header(text, "f_n") == ["f_n", "in", "x", "in", "y", "in", "z"]
    assert sum(1 for line in text.splitlines() if line[:8].strip().replace(".", "").isdigit()) == len(f)


def test_psd_headed_columns_csv_beside_the_png_and_the_current_folder_for_a_shipped_name(tmp_path, monkeypatch):
    res = CliRunner().invoke(main, ["simulate", str(CONFIGS / "single_F.yaml"), "--input", "typical_shock", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    ts = tmp_path / "timeseries.parquet"
    rows = _json(["psd", ts])  # default: beside FILE
    assert {"f_hz", "input_z_g2_hz", "response_z_g2_hz"} <= set(rows[0])
    assert (tmp_path / "psd.png").exists() and (tmp_path / "psd.csv").exists()
    text = _text(["psd", ts])
    assert _header(text, "f")[:3] == ["f", "in", "x"] and "[g²/Hz]" in text and "isolation at 35 Hz" in text
    here = tmp_path / "here"
    here.mkdir()
    monkeypatch.chdir(here)
    _text(["psd", "severe_shock"])  # a shipped input's name: the current folder (srs shares spectra.default_folder)
    assert {p.name for p in here.iterdir()} == {"psd.png", "psd.csv"}


def _short_config(tmp_path, **change):
    cfg = yaml.safe_load((CONFIGS / "single_F.yaml").read_text())
    cfg["inputs"] = SHORT
    cfg["bump_stops"] = {"x": {**cfg["bump_stops"]["x"], "engage_frac": 0.4}}
    del cfg["engage_frac"]  # single_F searches its engage (test_engage_auto); these test the given ones
    cfg.update(change)
    path = tmp_path / "f.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_optimize_bumpstop_json_uses_the_configs_engage_and_inputs(tmp_path):
    path = _short_config(tmp_path)
    data = _json(["optimize-bumpstop", path, "--out", tmp_path / "o", "--materials", "HT-1250", "--areas-in2", "12"])
    assert set(data) == {"design"}
    rows = {r["direction"]: r for r in data["design"]}
    assert {"direction", "engage", "material", "thickness_in", "sheets", "points"} <= set(rows["x"])
    assert rows["x"]["engage"] == "40%"  # the config's x engage, not 0.5
    assert all(r["engage"] in ("-", "50%") for g, r in rows.items() if g != "x")
    res = CliRunner().invoke(main, ["optimize-bumpstop", str(path), "--out", str(tmp_path / "o"), "--materials", "HT-1250",
                                    "--areas-in2", "12"])
    assert "severe " in res.stdout and "typical " in res.stdout  # the config's inputs, by name


def test_optimize_bumpstop_says_which_limit_removed_the_options(tmp_path):
    path = _short_config(tmp_path, clearance_in={"x": 3.25, "y": 0.75, "top": 0.75, "bottom": 0.3})
    res = CliRunner().invoke(main, ["optimize-bumpstop", str(path), "--out", str(tmp_path / "o"), "--materials", "HT-1250",
                                    "--areas-in2", "12", "--engage", "bottom=0.5"])
    assert res.exit_code == 1, res.output
    assert res.output.count("\n") == 1
    assert "bottom: engage gap 0.470 in + one 0.125 in sheet of HT-1250 = 0.595 in > clearance 0.300 in" in res.output


@pytest.mark.parametrize("args,option", [(["--engage", "z=0.5"], "--engage"), (["--engage", "x=2"], "--engage"),
                                         (["--engage", "2"], "--engage"), (["--engage", "top=aut"], "--engage"),
                                         (["--engage", "half"], "--engage"),
                                         (["--materials", "HT-12"], "--materials"), (["--areas-in2", "6,x"], "--areas-in2")])
def test_option_types_name_the_option_and_echo_the_value(tmp_path, args, option):
    res = CliRunner().invoke(main, ["optimize-bumpstop", str(CONFIGS / "stacked_E.yaml"), "--out", str(tmp_path / "o"), *args])
    assert res.exit_code == 2 and "Traceback" not in res.output
    err = [line for line in res.output.splitlines() if line.startswith("Error: ")]
    assert len(err) == 1 and option in err[0] and repr(args[1]) in err[0], res.output
    assert not (tmp_path / "o").exists()


def test_report_and_sweep_summary_json(tmp_path):
    from batsusp.sweep import run_sweep, summary_table

    from test_sweep import SMALL

    run_sweep(SMALL, tmp_path, chunk_size=50)
    data = _json(["report", tmp_path, "--top", "2"])
    assert set(data) == {"inputs", "best"}
    assert [r["input"] for r in data["inputs"]] == ["pulse", "rv", "all inputs"]
    assert all({"input", "metric", "value", "design_id", "label"} <= set(r) for r in data["best"])
    import pandas as pd

    text = summary_table(pd.read_parquet(tmp_path))
    assert _header(text, "input") == ["input", "designs", "feasible"] and "best design per metric" in text
    for r in data["best"]:
        assert r["design_id"] in text


def test_single_F_as_shipped_says_its_engage_leaves_no_room_for_a_sheet(tmp_path):
    """single_F's 75 % top/bottom engage (Table 7-4) with our estimated M10-215 tension travel:
    the gap alone nearly fills the 0.75 in clearance; the flow chart now reads that engage and
    says so, with the numbers, instead of designing at 50 % unasked."""
    path = _short_config(tmp_path, bump_stops=yaml.safe_load((CONFIGS / "single_F.yaml").read_text())["bump_stops"])
    res = CliRunner().invoke(main, ["optimize-bumpstop", str(path), "--out", str(tmp_path / "o"), "--materials",
                                    "HT-1250,HT-1260", "--areas-in2", "12"])
    assert res.exit_code == 1 and res.output.count("\n") == 1, res.output
    assert "one 0.125 in sheet of HT-1250, HT-1260 = 0.831 in > clearance 0.750 in" in res.output


def test_configs_and_standards_lists_through_the_shared_helper():
    rows = _json(["configs", "list"])
    assert {"name", "assembly", "kind", "description"} <= set(rows[0])
    assert {r["name"] for r in rows} >= {"stacked", "stacked_E", "single_F"}
    res = CliRunner().invoke(main, ["configs", "list", "--format", "csv"])
    assert next(csv.reader(io.StringIO(res.stdout))) == ["name", "assembly", "kind", "description"]
    std = _json(["standards", "list"])
    assert {"name", "kind", "status", "what"} <= set(std[0])
