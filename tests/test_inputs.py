"""Inputs: shipped synthetic records as docs/model.md §7 describes them, generators and loaders."""

from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import scipy.io

from batsusp.core.errors import BatsuspError
from batsusp.inputs import synthetic
from batsusp.inputs.records import half_sine, load_input, random_from_psd, read_record, sawtooth, swept_sine, write_parquet, zero


def test_shipped_files_are_what_the_committed_generators_make():
    for name, make in synthetic.MAKERS.items():
        shipped = load_input(name)
        fresh = make()
        assert shipped.kind == fresh.kind and shipped.sample_rate_hz == 2000.0
        assert shipped.provenance == "synthetic"
        assert np.allclose(shipped.accel_m_s2, fresh.accel_m_s2, rtol=0, atol=1e-12)


def test_vibration_matches_chapter_6():
    v = load_input("vibration")
    g = np.abs(v.accel_g)
    assert v.duration_s == 60.0 and v.kind == "vibration"
    assert (g < 0.5).mean() > 0.99 and g.max() < 5.0 and g.max() > 0.8
    s = synthetic.summary(v)
    assert 1.2 < s["x"]["dominant_hz"] < 1.8 and 1.2 < s["y"]["dominant_hz"] < 1.8
    f = np.fft.rfftfreq(v.n, v.dt_s)
    amp = np.abs(np.fft.rfft(v.accel_g[:, 2]))
    near = lambda f0: amp[(f > f0 - 0.4) & (f < f0 + 0.4)].mean()
    assert near(2.5) > 10 * near(10.0) and near(5.0) > 10 * near(10.0)
    band = (f > 30) & (f < 40)
    assert amp[band].mean() > 0  # a floor at 35 Hz


def test_shock_records_match_chapter_6():
    t = load_input("typical_shock")
    g, time = np.abs(t.accel_g), t.t_s
    assert t.duration_s == 4.0 and t.kind == "shock"
    first, second = g[time < 2].max(axis=0), g[time >= 2].max(axis=0)
    assert 5 < max(first[0], first[2]) < 15 and 25 < max(second[0], second[2]) <= 30
    s = load_input("severe_shock")
    g, time = np.abs(s.accel_g), s.t_s
    assert s.duration_s == 2.5
    assert g[time < 1.0, 2].max() > 50 and g[time >= 1.5, 2].max() > 50
    assert g[(time >= 1.0) & (time < 1.5)].max() == 0.0  # 0.5 s of zero after the first event


def test_pulses_have_their_peak_and_duration():
    p = half_sine(axis="z", peak_g=50, duration_ms=11, length_s=0.1, sample_rate_hz=20000)
    assert p.accel_g[:, 2].max() == pytest.approx(50, rel=1e-3)
    assert ((p.accel_g[:, 2] > 0).sum() / 20000) == pytest.approx(0.011, abs=1e-4)
    # Δv of a half-sine: 2/π · A · T
    assert p.accel_m_s2[:, 2].sum() / 20000 == pytest.approx(2 / np.pi * 50 * 9.81 * 0.011, rel=1e-3)
    s = sawtooth(axis="x", peak_g=20, duration_ms=10, length_s=0.05, sample_rate_hz=10000)
    assert s.accel_g[:, 0].max() == pytest.approx(20, rel=1e-3) and s.accel_g[:, 1:].max() == 0
    assert zero(1.0, 100).accel_m_s2.max() == 0
    sw = swept_sine(axis="y", f_start_hz=1, f_end_hz=10, length_s=5, sample_rate_hz=1000)
    assert np.abs(sw.accel_g[:, 1]).max() == pytest.approx(1.0, abs=1e-3)


def test_random_from_psd_has_the_psd_variance():
    flat = 0.01  # g²/Hz over 20–200 Hz → variance 1.8 g²
    r = random_from_psd([20, 200], [flat, flat], length_s=50, sample_rate_hz=2000, axis="z", seed=3)
    assert np.var(r.accel_g[:, 2]) == pytest.approx(flat * 180, rel=0.02)


@pytest.mark.parametrize("fmt", ["csv", "parquet", "mat"])
def test_loaders_apply_axis_map_signs_and_units(tmp_path, fmt):
    rng = np.random.default_rng(0)
    rec = rng.normal(size=(400, 3))  # recorded in m/s², accelerometer axes
    fs = 1000.0
    t = np.arange(400) / fs
    path = tmp_path / f"rec.{fmt}"
    if fmt == "csv":
        pd.DataFrame({"time_s": t, "ax": rec[:, 0], "ay": rec[:, 1], "az": rec[:, 2]}).to_csv(path, index=False)
        kw = dict(columns=["ax", "ay", "az"])
    elif fmt == "parquet":
        pd.DataFrame({"t_s": t, "ax": rec[:, 0], "ay": rec[:, 1], "az": rec[:, 2]}).to_parquet(path)
        kw = dict(columns=["ax", "ay", "az"])
    else:
        scipy.io.savemat(path, {"AccData": rec})
        kw = dict(sample_rate_hz=fs)
    inp = read_record(path, units="m/s2", signs=(-1, 1, -1), kind="shock", **kw)  # Eq 6-1
    assert inp.sample_rate_hz == pytest.approx(fs)
    assert np.allclose(inp.accel_m_s2, rec * [-1, 1, -1])


def test_parquet_roundtrip_keeps_metadata(tmp_path):
    inp = half_sine(peak_g=10, length_s=0.2)
    write_parquet(inp, tmp_path / "p.parquet")
    back = read_record(tmp_path / "p.parquet")
    assert back.kind == "shock" and back.sample_rate_hz == inp.sample_rate_hz
    assert np.allclose(back.accel_m_s2, inp.accel_m_s2)


def test_bad_inputs_are_clear(tmp_path):
    with pytest.raises(BatsuspError, match="does not exist"):
        read_record(tmp_path / "none.csv")
    (tmp_path / "x.txt").write_text("1")
    with pytest.raises(BatsuspError, match="allowed: .csv, .parquet, .mat"):
        read_record(tmp_path / "x.txt")
    with pytest.raises(BatsuspError, match="axis"):
        half_sine(axis="w")
    with pytest.raises(BatsuspError, match="shipped input"):
        load_input("no_such_input")


def test_scale_multiplies_names_and_records_the_factor(tmp_path):
    base = load_input("severe_shock")
    big = load_input({"input": "severe_shock", "scale": 1.3}, key="inputs[0]")
    assert big.name == "severe_shock×1.3" and big.meta["scale"] == 1.3 and base.meta["scale"] == 1.0
    assert np.array_equal(big.accel_m_s2, base.accel_m_s2 * 1.3) and big.kind == base.kind
    named = load_input({"input": "severe_shock", "scale": 2, "name": "stress"})
    assert named.name == "stress×2" and named.meta["scale"] == 2.0
    pulse = {"type": "half_sine", "peak_g": 10, "duration_ms": 6, "length_s": 0.05}
    half = load_input({**pulse, "scale": 0.5})
    assert half.name == "half_sine×0.5" and half.accel_g.max() == pytest.approx(5, rel=1e-3)
    write_parquet(load_input(pulse), tmp_path / "p.parquet")
    rec = load_input({"path": "p.parquet", "scale": 3}, base_dir=tmp_path)
    assert rec.name == "half_sine×3" and rec.accel_g.max() == pytest.approx(30, rel=1e-3)


def test_input_spec_with_scale_is_config_ready():
    from batsusp.core.errors import ConfigError
    from batsusp.inputs.records import input_spec_with_scale
    from batsusp.model.config import parse_config

    assert input_spec_with_scale("severe_shock", 1.0) == "severe_shock"
    spec = input_spec_with_scale("severe_shock", 1.3)
    assert spec == {"input": "severe_shock", "scale": 1.3}
    assert input_spec_with_scale({"type": "zero", "scale": 2.0}, 1.5) == {"type": "zero", "scale": 3.0}
    assert input_spec_with_scale({"type": "zero", "scale": 2.0}, 0.5) == {"type": "zero"}
    with pytest.raises(ConfigError, match="--input-scale: must be > 0"):
        input_spec_with_scale("severe_shock", -1, "--input-scale")
    cfg = parse_config({**__import__("conftest").config_dict("stacked_E.yaml"), "inputs": [spec]})
    assert load_input(cfg.inputs[0]).name == "severe_shock×1.3"


def test_sweep_manifest_records_each_inputs_scale():
    import yaml

    from batsusp.sweep import manifest, plan_from_config

    data = Path(__file__).parent / "data"
    raw = yaml.safe_load((data / "sweep_small.yaml").read_text())
    raw["inputs"][0]["scale"] = 1.5
    plan = plan_from_config(raw, data)
    man = manifest(plan, {})
    assert man["input_scales"] == {"pulse×1.5": 1.5, "rv": 1.0}
    assert set(man["input_hashes"]) == set(man["input_scales"])


def test_direct_generator_calls_are_checked_too():
    from batsusp.core.errors import ConfigError

    with pytest.raises(ConfigError, match=r"inputs\[\]\.duration_ms: must be > 0"):
        half_sine(duration_ms=-11)
    with pytest.raises(ConfigError, match=r"inputs\[\]\.f_end_hz"):
        swept_sine(f_start_hz=10, f_end_hz=10)
    with pytest.raises(BatsuspError, match="finite"):
        __import__("batsusp.inputs.records", fromlist=["TrayInput"]).TrayInput("x", np.full((4, 3), np.nan), 100.0)
