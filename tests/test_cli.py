"""The simulate command end to end: real Parquet and JSON files, and the Collision report."""

import json

import numpy as np
import pandas as pd
from click.testing import CliRunner

from batsusp.cli import main

from conftest import CONFIGS


def test_simulate_writes_timeseries_summary_and_report(tmp_path):
    out = CliRunner().invoke(main, ["simulate", str(CONFIGS / "stacked_E.yaml"), "--input", "severe_shock", "--out", str(tmp_path)])
    assert out.exit_code == 0, out.output
    for words in ("Isolator Deflection Analysis", "Tray-Collision Analysis", "Isolator Static Load Analysis"):
        assert words in out.output
    df = pd.read_parquet(tmp_path / "timeseries.parquet")
    assert len(df) == 5000 and df["t_s"].iloc[-1] == 4999 / 2000
    for col in ("input_x_g", "accel_z_g", "dz_m", "psi_rad", "r_rad_s", "iso_30_z_m", "corner_8_y_m", "bump_front_5_strain", "bump_top_30_strain"):
        assert col in df.columns
    s = json.loads((tmp_path / "summary.json").read_text())
    assert set(s["max_iso_frac"]) == {"shear", "roll", "comp", "tension"}
    assert s["peak_input_g"]["z"] == np.abs(df["input_z_g"]).max()
    assert s["peak_accel_g"]["z"] == np.abs(df["accel_z_g"]).max()
    assert isinstance(s["feasible"], bool) and (s["feasible"] == (not s["reasons"]))
    # the isolator's own z deflection includes the static compression
    assert abs(df["iso_30_z_m"].iloc[0] - s["d_static_in"] * 0.0254) < 1e-12


def test_single_assembly_names_isolators_by_face(tmp_path):
    out = CliRunner().invoke(main, ["simulate", str(CONFIGS / "appendix_a.yaml"), "--out", str(tmp_path)])
    assert out.exit_code == 0, out.output
    df = pd.read_parquet(tmp_path / "timeseries.parquet")
    assert {"iso_front_3_x_m", "iso_back_13_z_m"} <= set(df.columns)


def test_catalog_list_and_show_print_sources():
    out = CliRunner().invoke(main, ["catalog", "show", "M6-140-10"])
    assert out.exit_code == 0 and "thesis" in out.output and "estimate:enidine-analogue(WR6-400-10)" in out.output
    out = CliRunner().invoke(main, ["catalog", "list", "silicones"])
    assert "HT-1250" in out.output and "BF-1000" in out.output


def test_srs_psd_and_modes_commands(tmp_path, root):
    out = CliRunner().invoke(main, ["simulate", str(CONFIGS / "single_F.yaml"), "--input", "typical_shock", "--out", str(tmp_path)])
    assert out.exit_code == 0, out.output
    ts = tmp_path / "timeseries.parquet"
    res = CliRunner().invoke(main, ["srs", str(ts), "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert "out z" in res.output and (tmp_path / "srs.png").stat().st_size > 5000
    res = CliRunner().invoke(main, ["psd", str(ts), "--out", str(tmp_path)])
    assert res.exit_code == 0 and "isolation at 35 Hz" in res.output and (tmp_path / "psd.png").exists()
    res = CliRunner().invoke(main, ["srs", str(root / "inputs" / "severe_shock.parquet"), "--out", str(tmp_path)])
    assert res.exit_code == 0 and "in z" in res.output and "out z" not in res.output
    res = CliRunner().invoke(main, ["modes", str(CONFIGS / "single.yaml"), "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert sum(line[:1] in "ABCDEF" and "M" in line for line in res.output.splitlines()) == 6
    assert (tmp_path / "modes.png").exists()


def test_simulate_decimate_stores_every_nth_sample_and_keeps_the_full_rate_summary(tmp_path):
    args = ["simulate", str(CONFIGS / "single_F.yaml"), "--input", "typical_shock"]
    assert CliRunner().invoke(main, [*args, "--out", str(tmp_path / "full")]).exit_code == 0
    out = CliRunner().invoke(main, [*args, "--out", str(tmp_path / "dec"), "--decimate", "7"])
    assert out.exit_code == 0, out.output
    full = pd.read_parquet(tmp_path / "full" / "timeseries.parquet")
    dec = pd.read_parquet(tmp_path / "dec" / "timeseries.parquet")
    pd.testing.assert_frame_equal(dec, full.iloc[::7].reset_index(drop=True), check_exact=True)
    a, b = (json.loads((tmp_path / d / "summary.json").read_text()) for d in ("full", "dec"))
    assert b.pop("stored_every") == 7 and a.pop("stored_every") == 1
    a.pop("elapsed_s"), b.pop("elapsed_s")
    assert a == b  # the summary comes from the full-rate run
    bad = CliRunner().invoke(main, [*args, "--out", str(tmp_path / "bad"), "--decimate", "0"])
    assert bad.exit_code == 2 and "--decimate" in bad.output and not (tmp_path / "bad").exists()


def test_simulate_input_takes_any_input_the_config_names(tmp_path):
    """stacked_standards' eight inputs are standards specs, not shipped names: each runs alone by
    the name its output folder gets (or its index); an unknown name is one line listing them."""
    from batsusp.inputs.records import config_inputs
    from batsusp.model.config import load_config

    cfg = load_config("stacked_standards")
    names = [i.name for i in config_inputs(cfg.inputs, base_dir=CONFIGS, mass_kg=cfg.battery.mass_kg)]
    assert len(names) == len(set(names)) == 8
    res = CliRunner().invoke(main, ["simulate", "configs/stacked_standards.yaml", "--input", "gb38031-2025-shock-z",
                                    "--input", "1", "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert (tmp_path / "gb38031-2025-shock-z" / "summary.json").is_file()
    assert (tmp_path / names[1] / "summary.json").is_file()
    res = CliRunner().invoke(main, ["simulate", "configs/stacked_standards.yaml", "--input", "gb38031-shock",
                                    "--out", str(tmp_path / "x")])
    assert res.exit_code == 2 and res.output.count("\n") == 1, res.output
    assert res.output.startswith("Error: --input: 'gb38031-shock' is no input of the config; allowed: ")
    assert all(n in res.output for n in names)
    assert not (tmp_path / "x").exists()
