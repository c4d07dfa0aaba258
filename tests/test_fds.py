"""The fatigue damage spectrum (issue 21) against closed forms, pyyeti and its own spectral
methods; the mission's damage in simulate and the sweep; the max_damage_ratio requirement."""

from __future__ import annotations

import numpy as np
import pytest

from batsusp.analysis.fds import (
    fds,
    fds_psd,
    fds_sine,
    fds_sine_sweep,
    rainflow_damage,
    standard_fds,
    transmissibility_abs,
)
from batsusp.core.errors import BatsuspError


def test_sine_at_the_resonators_own_frequency_is_the_closed_form():
    """A sine of amplitude A at f_n for T: n = f·T cycles of A·|H(1)| = A·√(1 + Q²) (Lalanne's
    Q·A is the pseudo-acceleration form, 3 % lower in damage at b = 6), within 1 %."""
    sr, a, t = 4000.0, 0.7, 60.0
    for f, b in ((35.0, 6.0), (20.0, 4.0), (80.0, 8.0)):
        x = a * np.sin(2 * np.pi * f * np.arange(int(t * sr)) / sr)
        d = fds(x, sr, [f], q=10.0, b=b)[0]
        closed = f * t * (a * np.sqrt(1 + 10.0**2)) ** b
        assert d == pytest.approx(closed, rel=0.01), (f, b, d / closed)
        assert fds_sine(a, f, t, [f], b=b)[0] == pytest.approx(closed, rel=1e-12)


def test_rainflow_damage_counts_as_astm():
    """ASTM E1049-85's example history (§5.4.4, Fig 6): ranges 3 (½), 4 (1½), 6 (½), 8 (1) and
    9 (½) cycles; the damage takes half of each range, half cycles as ½. Plateaus change nothing."""
    y = [-2, 1, -3, 5, -1, 3, -4, 4, -2]
    by_hand = 0.5 * 1.5**3 + 1.5 * 2.0**3 + 0.5 * 3.0**3 + 1.0 * 4.0**3 + 0.5 * 4.5**3
    assert rainflow_damage(y, b=3) == pytest.approx(by_hand, rel=1e-12)
    assert rainflow_damage(np.repeat(y, 3), b=3) == pytest.approx(by_hand, rel=1e-12)


def _pyyeti_damage(x, sr, freqs, b):
    from pyyeti import fdepsd

    res = fdepsd.fdepsd(x, sr, freqs, 10.0, detrend=False, winends=None, hpfilter=None, nbins=1000,
                        parallel="no", rolloff=None)
    return (res.binamps.to_numpy() ** b * res.bincount.to_numpy()).sum(axis=1)


def test_rainflow_damage_matches_pyyeti_fdepsd():
    """pyyeti's fdepsd counts (binamps, bincount: the rainflow cycles of each resonator's
    absolute acceleration, binned at the bins' lower amplitudes) summed as Σ count·ampᵇ equal
    our damage within 2 % at every frequency (the record alone, no ring-down: fdepsd has none;
    64+ samples a cycle so neither resamples)."""
    rng = np.random.default_rng(7)
    sr = 4000.0
    x = 0.3 * rng.normal(size=int(30 * sr))
    freqs = np.array([5.0, 10.0, 20.0, 35.0, 60.0])
    ours = fds(x, sr, freqs, b=6.0, residual=False)
    theirs = _pyyeti_damage(x, sr, freqs, 6.0)
    np.testing.assert_allclose(ours, theirs, rtol=0.02)


def test_spectral_methods_on_the_records_psd_match_rainflow():
    """A Gaussian record (flat 5-200 Hz): the resonators' responses are narrow-band; Dirlik on
    the record's own PSD is within 10 % of the rainflow FDS, narrow-band above it (its bound)."""
    from scipy.signal import butter, sosfilt

    from batsusp.analysis.signals import psd

    rng = np.random.default_rng(11)
    sr, t = 1000.0, 600.0
    x = sosfilt(butter(6, [5, 200], "bandpass", fs=sr, output="sos"), rng.normal(size=int(t * sr)))
    f, p = psd(x, sr, 0.5)
    freqs = np.array([30.0, 35.0, 50.0, 70.0])
    td = fds(x, sr, freqs)
    dirlik = fds_psd(f, p, t, freqs)
    nb = fds_psd(f, p, t, freqs, method="narrowband")
    np.testing.assert_allclose(dirlik, td, rtol=0.10)
    assert np.all(nb >= dirlik)


def test_slow_sweep_closed_form_matches_rainflow():
    sr, t = 4000.0, 120.0
    f1, f2 = 7.0, 200.0
    time = np.arange(int(t * sr)) / sr
    k = np.log(f2 / f1) / t
    x = 1.5 * np.sin(2 * np.pi * f1 * (np.exp(k * time) - 1) / k)
    freqs = np.array([10.0, 20.0, 35.0, 50.0, 100.0])
    np.testing.assert_allclose(fds(x, sr, freqs), fds_sine_sweep([f1, f2], [1.5, 1.5], t, freqs), rtol=0.03)


def test_un38_3_t3_reference_is_its_sweep():
    """T.3's FDS is 3 h of 7-200 Hz log sweeping at its mass class's levels: at 35 Hz (the
    2 g segment of a large battery) nearly all from the band around 35 Hz."""
    d = standard_fds("un38.3-t3", "z", [35.0], mass_kg=724)[0]
    flat = fds_sine_sweep([7.0, 200.0], [2.0, 2.0], 3 * 3600.0, [35.0])[0]
    assert d == pytest.approx(flat, rel=0.02)


def test_transmissibility_is_the_absolute_acceleration_frf():
    h = transmissibility_abs([0.0, 35.0, 3500.0], 35.0)
    assert h[0] == pytest.approx(1.0) and h[1] == pytest.approx(np.sqrt(101)) and h[2] < 0.01


def test_bad_arguments_are_one_line_errors():
    with pytest.raises(BatsuspError, match="q = 0.4"):
        fds(np.zeros(10), 100.0, [1.0], q=0.4)
    with pytest.raises(BatsuspError, match="b = 0"):
        fds(np.zeros(10), 100.0, [1.0], b=0)
    with pytest.raises(BatsuspError, match="> 0 Hz"):
        fds(np.zeros(10), 100.0, [0.0])
    with pytest.raises(BatsuspError, match="100 Hz is above sample_rate/64 = 31.25 Hz"):
        fds(np.zeros(100), 2000.0, [10.0, 100.0], upsample=False)


def test_fds_command_prints_and_writes_the_spectrum(tmp_path):
    """``batsusp fds FILE``: a frequency column and a damage column per axis in fds.csv (the
    library's fds of the record), fds.png beside it; a bad b is one line."""
    import pandas as pd
    from click.testing import CliRunner

    from batsusp.cli import main
    from batsusp.inputs.records import load_input

    res = CliRunner().invoke(main, ["fds", "typical_shock", "--per-octave", "1", "--f-max", "64", "--b", "4",
                                    "--out", str(tmp_path)])
    assert res.exit_code == 0, res.output
    assert "FDS (rainflow, absolute acceleration, Q = 10, b = 4" in res.output
    frame = pd.read_csv(tmp_path / "fds.csv")
    assert list(frame.columns) == ["f_n_hz", "input_x_damage", "input_y_damage", "input_z_damage"]
    inp = load_input("typical_shock")
    np.testing.assert_allclose(frame[["input_x_damage", "input_y_damage", "input_z_damage"]].to_numpy(),
                               fds(inp.accel_g, inp.sample_rate_hz, frame["f_n_hz"], b=4.0), rtol=1e-9)
    assert (tmp_path / "fds.png").stat().st_size > 0
    bad = CliRunner().invoke(main, ["fds", "typical_shock", "--b", "0"])
    assert bad.exit_code == 2 and "--b" in bad.output


def test_a_non_finite_record_has_no_damage():
    x = np.sin(np.arange(2000) / 5.0)[:, None].repeat(2, axis=1)
    x[1500:, 1] = np.nan
    d = fds(x, 1000.0, [5.0, 10.0])
    assert np.isfinite(d[:, 0]).all() and np.isnan(d[:, 1]).all()
