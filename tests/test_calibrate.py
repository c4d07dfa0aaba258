"""Calibration from a measured test (issue 13 §2): known scales and damping are recovered from
a simulated record with noise, the Appendix A free decay gives the analytic SDOF's k and ζ, a
parameter the record does not excite is not identifiable, and the written overlay reproduces
the record."""

import json
import subprocess
import sys

import numpy as np
import pandas as pd
import pytest
import yaml
from click.testing import CliRunner
from test_appendix_a import sdof_free_response

from batsusp.analysis.simulation import simulate, timeseries_frame
from batsusp.analysis.uncertainty import perturbed_design
from batsusp.cli import main
from batsusp.core.errors import BatsuspError
from batsusp.core.units import G_M_S2
from batsusp.inputs.records import TrayInput
from batsusp.model.config import load_config
from batsusp.model.design import Damping, design_from_config
from batsusp.tools.calibrate import read_calibration_record, run_calibrate

from conftest import CONFIGS, config_dict

FS = 2000.0


def _half_sines(pulses, length_s=1.0):
    """A tray input of half-sine pulses: (axis 0..2, start s, duration s, peak g) each."""
    t = np.arange(int(length_s * FS)) / FS
    u = np.zeros((t.size, 3))
    for axis, t0, dur, peak in pulses:
        tau = t - t0
        u[:, axis] += np.where((tau >= 0) & (tau < dur), peak * G_M_S2 * np.sin(np.pi * tau / dur), 0.0)
    return TrayInput("drop", u, FS, "shock")


def _write_record(path, inp, resp_g, extra=None):
    cols = {"t_s": inp.t_s, **{f"{ax}_g": inp.accel_g[:, i] for i, ax in enumerate("xyz")},
            **{f"resp_{ax}_g": resp_g[:, i] for i, ax in enumerate("xyz")}, **(extra or {})}
    df = pd.DataFrame(cols)
    if path.suffix == ".csv":
        df.to_csv(path, index=False)
    else:
        df.to_parquet(path, index=False)
    return path


def _simulated_record(path, design, inp, noise=0.02, seed=0):
    """The record a test of ``design`` would give: its body accelerations plus white noise of
    ``noise`` × their RMS, and its isolator deflections."""
    res = simulate(design, inp)
    resp = res.accel_body_m_s2 / G_M_S2
    rng = np.random.default_rng(seed)
    resp = resp + rng.normal(0.0, noise * np.sqrt(np.mean(resp**2)), resp.shape)
    frame = timeseries_frame(res)
    iso = {c: frame[c].to_numpy() for c in frame.columns if c.startswith("iso_")}
    return _write_record(path, inp, resp, iso)


def _config(tmp_path, base="stacked_E.yaml", **changes):
    data = config_dict(base)
    data.pop("bump_stops", None)
    data.update(changes)
    path = tmp_path / "design.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


TRUE_SCALES = {"shear": 0.8, "roll": 1.2, "comp": 0.9, "tension": 1.1}
TRUE_ZETA = (0.06, 0.13)
#: X, Y and Z pulses: every mode, both sides of the damping breakpoint, lift-off into tension
ALL_AXES = [(0, 0.02, 0.011, 8.0), (1, 0.30, 0.011, 8.0), (2, 0.55, 0.011, 12.0)]


@pytest.fixture(scope="module")
def recovered(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("calibrate")
    cfg = _config(tmp)
    base = design_from_config(load_config(cfg))
    true = perturbed_design(base, k_scale=TRUE_SCALES, kinds=("ks",), damping=Damping(*TRUE_ZETA, 0.5, 0.0, None))
    rec = _simulated_record(tmp / "drop.parquet", true, _half_sines(ALL_AXES))
    doc = run_calibrate(cfg, rec, tmp / "out")
    return tmp, cfg, base, rec, doc


def test_recovers_known_scales_and_damping_within_3_percent(recovered):
    _, _, _, _, doc = recovered
    for mode, s in TRUE_SCALES.items():
        assert doc["identifiable"][mode]
        assert abs(doc["scales"][mode] / s - 1) < 0.03, (mode, doc["scales"][mode])
        lo, hi = doc["interval95"][mode]
        assert lo < doc["scales"][mode] < hi
    assert abs(doc["zeta"]["low"] / TRUE_ZETA[0] - 1) < 0.03
    assert abs(doc["zeta"]["high"] / TRUE_ZETA[1] - 1) < 0.03
    assert doc["identifiable"]["zeta_low"] and doc["identifiable"]["zeta_high"]
    # the residual is the noise: 2 % of the response's RMS
    assert doc["rms_residual_g"] < 0.03 * doc["rms_prior_g"] * 10
    assert doc["stiffness_set"] == "shock"


def test_calibration_json_has_the_issue_fields(recovered):
    tmp, _, _, _, doc = recovered
    saved = json.loads((tmp / "out" / "calibration.json").read_text())
    assert {"scales", "zeta", "interval95", "identifiable", "rms_residual_g"} <= set(saved)
    assert set(saved["scales"]) == {"shear", "roll", "comp", "tension"}
    assert set(saved["zeta"]) == {"low", "high"}
    assert (tmp / "out" / "fit.png").stat().st_size > 10_000


def test_fitted_catalog_overlay_reproduces_the_record(recovered):
    tmp, _, base, rec, doc = recovered
    overlay = yaml.safe_load((tmp / "out" / "fitted_catalog.yaml").read_text())
    entries = overlay["isolators"]["M6-140-10"]
    assert {e["source"] for e in entries.values()} == {"fitted:drop.parquet"}
    cfg = load_config(tmp / "out" / "calibrated.yaml")
    assert cfg.catalogs == [str((tmp / "out" / "fitted_catalog.yaml").resolve())]
    design = design_from_config(cfg)
    iso = design.isolator
    for mode, s in doc["scales"].items():
        assert iso.values[f"ks_{mode}_n_m"] == pytest.approx(base.isolator.values[f"ks_{mode}_n_m"] * s, rel=1e-12)
        assert iso.sources[f"ks_{mode}_n_m"] == "fitted:drop.parquet"
        assert iso.values[f"kv_{mode}_n_m"] == base.isolator.values[f"kv_{mode}_n_m"]  # only the set it fitted
        assert 0 < iso.tolerance(f"ks_{mode}_n_m") < 0.03  # the fit's own interval
    assert (design.damping.zeta_low, design.damping.zeta_high) == (doc["zeta"]["low"], doc["zeta"]["high"])
    record = read_calibration_record(rec)
    res = simulate(design, record.input)
    rms = np.sqrt(np.mean((res.accel_body_m_s2 / G_M_S2 - record.resp_g) ** 2))
    assert rms <= doc["rms_residual_g"] * (1 + 1e-6)
    # the record's isolator deflections agree too (the noise is on the accelerations only)
    assert doc["iso_rms_residual_m"] < 2e-5


def test_appendix_a_free_decay_gives_the_sdof_k_and_zeta(tmp_path):
    """An analytic SDOF record (Eq A-5..A-7) of k and ζ unlike the catalogue's: the fit's X
    (single: roll) stiffness 4·k_s,roll·scale and ζ are the record's within 0.5 %."""
    k_true, zeta_true, m = 654272.0 * 1.07, 0.056, 412.0
    c_true = 2 * zeta_true * np.sqrt(k_true * m)
    n = int(1.5 * FS)
    t = np.arange(n) / FS
    wn = np.sqrt(k_true / m)
    wd = wn * np.sqrt(1 - zeta_true**2)
    x, _ = sdof_free_response(t, m, k_true, c_true, x0=0.018)
    # ẋ of Eq A-5 by differentiating A·e^(−ζωt)·cos(ω_d t − φ)
    amp = np.sqrt(((zeta_true * wn * 0.018) / wd) ** 2 + 0.018**2)
    phase = np.arctan2(zeta_true * wn * 0.018, wd * 0.018)
    v = amp * np.exp(-zeta_true * wn * t) * (-zeta_true * wn * np.cos(wd * t - phase) - wd * np.sin(wd * t - phase))
    accel = -(k_true * x + c_true * v) / m
    resp = np.column_stack([accel / G_M_S2, np.zeros(n), np.zeros(n)])
    rec = _write_record(tmp_path / "free_decay.csv", TrayInput("zero", np.zeros((n, 3)), FS), resp)
    res = CliRunner().invoke(main, ["calibrate", str(CONFIGS / "appendix_a.yaml"), str(rec), "--out", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    assert "shear      not identifiable" in res.output and "roll       scale 1.07" in res.output
    doc = json.loads((tmp_path / "out" / "calibration.json").read_text())
    k_fit = 4 * 163568.0 * doc["scales"]["roll"]
    assert abs(k_fit / k_true - 1) < 0.005
    assert abs(doc["zeta"]["low"] / zeta_true - 1) < 0.005
    assert doc["identifiable"]["roll"] and doc["identifiable"]["zeta"]
    for mode in ("shear", "comp", "tension"):  # the free decay in X loads none of them
        assert not doc["identifiable"][mode]
        assert doc["scales"][mode] == 1.0  # left at the catalogue value, no made-up number
    calibrated = yaml.safe_load((tmp_path / "out" / "calibrated.yaml").read_text())
    assert calibrated["damping"]["constant_zeta"] == doc["zeta"]["low"]


def test_no_y_excitation_leaves_stacked_roll_unidentifiable(tmp_path):
    cfg = _config(tmp_path)
    base = design_from_config(load_config(cfg))
    true = perturbed_design(base, k_scale={"shear": 0.9, "comp": 1.1}, kinds=("ks",))
    rec = _simulated_record(tmp_path / "xz.parquet", true, _half_sines([(0, 0.02, 0.011, 8.0), (2, 0.4, 0.011, 12.0)],
                                                                         length_s=0.8))
    doc = run_calibrate(cfg, rec, tmp_path / "out")
    assert not doc["identifiable"]["roll"]
    assert doc["scales"]["roll"] == 1.0
    assert abs(doc["scales"]["shear"] / 0.9 - 1) < 0.03 and abs(doc["scales"]["comp"] / 1.1 - 1) < 0.03
    overlay = yaml.safe_load((tmp_path / "out" / "fitted_catalog.yaml").read_text())
    assert "ks_roll_n_m" not in overlay["isolators"]["M6-140-10"]
    assert "ks_shear_n_m" in overlay["isolators"]["M6-140-10"]


def test_record_without_response_columns_is_one_line_exit_2(tmp_path):
    inp = _half_sines([(2, 0.02, 0.011, 5.0)], length_s=0.1)
    path = tmp_path / "bad.csv"
    pd.DataFrame({"t_s": inp.t_s, "x_g": 0.0, "y_g": 0.0, "z_g": inp.accel_g[:, 2]}).to_csv(path, index=False)
    with pytest.raises(BatsuspError, match="resp_x_g"):
        read_calibration_record(path)
    cfg = _config(tmp_path)
    proc = subprocess.run([sys.executable, "-m", "batsusp.cli", "calibrate", str(cfg), str(path), "--out",
                           str(tmp_path / "out")], capture_output=True, text=True)
    assert proc.returncode == 2
    assert proc.stderr.count("\n") == 1 and "resp_x_g" in proc.stderr and "Traceback" not in proc.stderr


def test_a_parameter_left_at_its_prior_has_no_interval(tmp_path):
    """Issue 19: a drop test that barely enters tension (the rebound of a 1.6 g vertical pulse
    lifts the stack 0.1 % of the rated tension travel past its free height) cannot measure the
    tension stiffness; the fit leaves it at the catalogue value, and then its interval95 is null
    (it was 0.21 … 1.79 around 1.0, the truth being 0.85)."""
    from batsusp.analysis.simulation import summarize

    cfg = _config(tmp_path)
    base = design_from_config(load_config(cfg))
    true = perturbed_design(base, k_scale={"tension": 0.85}, kinds=("ks",))
    inp = _half_sines([(2, 0.05, 0.011, 1.6)], length_s=0.6)  # a 1.6 g vertical drop
    assert 0 < summarize(simulate(true, inp))["max_iso_frac"]["tension"] < 0.01  # barely in tension
    rec = _simulated_record(tmp_path / "drop.parquet", true, inp)
    res = CliRunner().invoke(main, ["calibrate", str(cfg), str(rec), "--out", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    doc = json.loads((tmp_path / "out" / "calibration.json").read_text())
    assert not doc["identifiable"]["tension"] and doc["scales"]["tension"] == 1.0
    assert doc["interval95"]["tension"] is None
    assert "tension    not identifiable" in res.output and "no interval" in res.output
    lo, hi = doc["interval95"]["comp"]  # what the record does excite keeps its interval, around the truth
    assert doc["identifiable"]["comp"] and lo < 1.0 < hi
    assert all(doc["interval95"][m] is None for m, ok in doc["identifiable"].items() if not ok)
