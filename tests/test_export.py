"""From a sweep row back to a runnable config: the exported config, re-simulated with
``batsusp.simulate``, gives the row's metrics to 1e-9 relative (silicone, linear and stop-free
designs, stacked and single sweeps); parameter columns hold the config's own numbers."""

import doctest
from pathlib import Path

import numpy as np
import pytest
import yaml
from click.testing import CliRunner

from batsusp.analysis.simulation import simulate, summarize
from batsusp.cli import main
from batsusp.core.errors import BatsuspError
from batsusp.inputs.records import load_input
from batsusp.model import space
from batsusp.model.config import parse_config
from batsusp.model.design import design_from_config
from batsusp.sweep import read_results, run_sweep
from batsusp.tools import export

DATA = Path(__file__).resolve().parent / "data"


@pytest.fixture(scope="module", params=["export_stacked", "export_single"])
def dataset(request, tmp_path_factory):
    out = tmp_path_factory.mktemp(request.param)
    run_sweep(DATA / f"{request.param}.yaml", out)
    return out


def _kind(row) -> str:
    mats = {row[f"bump_{g}_material"] for g in ("x", "y", "top", "bottom")} - {None}
    mats = {m for m in mats if m == m}  # NaN: no stop
    return "stop-free" if not mats else ("linear" if mats == {"linear"} else "silicone")


def _assert_row_equals_summary(row, s):
    rel = dict(rel=1e-9, abs=1e-15)
    for ax in "xyz":
        assert row[f"peak_accel_{ax}_g"] == pytest.approx(s["peak_accel_g"][ax], **rel)
        assert row[f"peak_input_{ax}_g"] == pytest.approx(s["peak_input_g"][ax], **rel)
    for mode, frac in s["max_iso_frac"].items():
        assert row[f"max_iso_{mode}_frac"] == pytest.approx(frac, **rel)
    for g, margin in s["min_clearance_in"].items():
        assert row[f"min_clearance_{g}_in"] == pytest.approx(margin, **rel)
    for g, strain in s["max_bump_strain"].items():
        if strain is not None:
            assert row[f"max_bump_strain_{g}"] == pytest.approx(strain, **rel)
    if s["isolation_35hz_db"]:
        for ax, db in s["isolation_35hz_db"].items():
            assert row[f"isolation_35hz_{ax}_db"] == pytest.approx(db, **rel)
    assert row["bump_contact_frac"] == pytest.approx(s["bump_contact_frac"], abs=1e-12)
    assert row["d_static_in"] == pytest.approx(s["d_static_in"], rel=1e-12)


def test_exported_config_resimulates_to_the_row(dataset):
    df = read_results(dataset)
    kinds = {}
    for did, rows in df.groupby("design_id", sort=False):
        kinds.setdefault(_kind(rows.iloc[0]), did)
    assert set(kinds) == {"silicone", "linear", "stop-free"}
    for kind, did in kinds.items():
        cfg = export.design_config(df, did)  # the frame read_results gave, in one line
        text = yaml.safe_dump(cfg)  # plain types only: safe_dump accepts it
        cfg = yaml.safe_load(text)
        assert "sweep" not in cfg
        parsed = parse_config(cfg)
        design = design_from_config(parsed)
        assert space.design_id(space.design_params(design)) == did
        for i, spec in enumerate(parsed.inputs):
            inp = load_input(spec, key=f"inputs[{i}]", mass_kg=parsed.battery.mass_kg)
            row = df[(df.design_id == did) & (df.input == inp.name)].iloc[0]
            _assert_row_equals_summary(row, summarize(simulate(design, inp)))


def test_parameter_columns_hold_the_configs_numbers(dataset):
    df = read_results(dataset)
    raw = yaml.safe_load((DATA / f"{dataset.name.rstrip('0123456789')}.yaml").read_text())
    for k, v in raw["clearance_in"].items():
        swept = raw["sweep"].get(f"clearance_in.{k}", [v])
        assert set(df[f"clearance_{k}_in"]) == set(swept), k  # 0.75, not 0.7499999999999999
    sil = df[df["bump_x_material"].isin(["HT-1250"])]
    assert set(sil["bump_x_sheet_thickness_in"]) == {0.125} and set(sil["bump_x_area_in2"]) == {12.0}


def test_export_reads_only_parameter_columns(dataset):
    df = read_results(dataset)
    did = df.design_id.iloc[0]
    before = export.design_config(df, did)
    df = df.assign(some_new_metric_g=1.0, another_in=np.nan)  # columns other code may add later
    df.attrs.update(read_results(dataset).attrs)
    assert export.design_config(df, did) == before


def test_export_design_command_writes_a_runnable_config(dataset, tmp_path):
    df = read_results(dataset)
    did = df.design_id.iloc[-1]
    res = CliRunner().invoke(main, ["export-design", str(dataset), did, "--out", str(tmp_path / "d.yaml")])
    assert res.exit_code == 0, res.output
    assert yaml.safe_load((tmp_path / "d.yaml").read_text()) == export.design_config(dataset, did)
    res = CliRunner().invoke(main, ["export-design", str(dataset), did])
    assert res.exit_code == 0 and yaml.safe_load(res.output) == export.design_config(dataset, did)
    res = CliRunner().invoke(main, ["export-design", str(dataset), did[:-1] + "z"])
    assert res.exit_code == 2 and res.output.count("\n") == 1 and f"did you mean {did}" in res.output
    res = CliRunner().invoke(main, ["export-design", str(tmp_path), did])
    assert res.exit_code == 2 and "_manifest.json" in res.output


def test_a_frame_without_its_folder_is_refused(dataset):
    import pandas as pd

    df = pd.read_parquet(dataset)
    with pytest.raises(BatsuspError, match="read_results"):
        export.design_config(df, df.design_id.iloc[0])


def test_doctests():
    for mod in (export, space):
        assert doctest.testmod(mod).failed == 0


def test_inline_isolator_and_inline_silicone_export_to_their_mappings(tmp_path):
    """Inline parts have names that no catalogue knows ("inline" for a silicone): the export
    takes the mapping the config gave, checked by the design_id it must hash back to."""
    raw = yaml.safe_load((DATA / "export_stacked.yaml").read_text())
    soft = {"c1_psi": 0.5, "c2_psi": 0.01, "c3_psi": 0.0, "max_strain_frac": 0.6}
    hard = {**soft, "c1_psi": 2.0}
    raw["isolator"]["part"] = {"name": "my-part", "kv_comp_lbf_in": 2500, "ks_comp_lbf_in": 1575, "ks_shear_lbf_in": 500,
                               "kv_shear_lbf_in": 800, "max_comp_in": 0.55, "max_shear_in": 0.59,
                               "load_min_lbf": 125, "load_max_lbf": 215}
    raw["isolator"]["points"] = [1, 2, 4, 5, 26, 27, 29, 30]
    raw["inputs"] = raw["inputs"][:1]
    raw["bump_stops"] = {"x": {"material": soft, "sheets": 2, "sheet_thickness_in": 0.125, "area_in2": 12,
                               "points": [5, 10, 15], "engage_frac": 0.5}}
    raw["sweep"] = {"bump_stops.x.material": [soft, hard]}
    (tmp_path / "inline.yaml").write_text(yaml.safe_dump(raw))
    run_sweep(tmp_path / "inline.yaml", tmp_path / "out")
    df = read_results(tmp_path / "out")
    assert df.design_id.nunique() == 2  # the coefficients tell the designs apart
    assert all(m.startswith("inline(c1_psi=") for m in df.bump_x_material)
    for did in df.design_id.unique():
        cfg = export.design_config(df, did)
        assert cfg["isolator"]["part"]["name"] == "my-part"
        assert cfg["bump_stops"]["x"]["material"] in (soft, hard)
        design = design_from_config(parse_config(cfg))
        assert space.design_id(space.design_params(design)) == did
        inp = load_input(cfg["inputs"][0], key="inputs[0]")
        row = df[df.design_id == did].iloc[0]
        _assert_row_equals_summary(row, summarize(simulate(design, inp)))
