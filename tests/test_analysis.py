"""Analyses against peers and closed forms: pyyeti's SRS, solve_ivp, Parseval, a known filter."""

import numpy as np
import pytest
from pyyeti import srs as pyyeti_srs
from scipy.integrate import solve_ivp
from scipy.signal import freqz, lfilter

from batsusp.analysis import signals as analysis
from batsusp.analysis.simulation import simulate
from batsusp.core.errors import BatsuspError
from batsusp.inputs.records import half_sine, load_input, sine

from conftest import make_design

SR = 2000.0
FREQS = analysis.srs_freqs(1.0, SR / 10, 12)


def _half_sine_g(sr=SR, length_s=0.5):
    return half_sine(axis="z", peak_g=50, duration_ms=11, length_s=length_s, sample_rate_hz=sr, start_s=0.01).accel_g[:, 2]


@pytest.mark.parametrize("signal", ["half_sine", "noise", "severe_shock"])
def test_srs_matches_pyyeti(signal):
    if signal == "half_sine":
        x = _half_sine_g()
    elif signal == "noise":
        x = np.random.default_rng(1).normal(size=(3000, 2))
    else:
        x = load_input("severe_shock").accel_g
    ours = analysis.srs(x, SR, FREQS, q=10.0)
    ref = pyyeti_srs.srs(x, SR, FREQS, 10.0, rolloff="none", time="total")
    assert np.abs(ours / ref - 1).max() < 1e-6


@pytest.mark.parametrize("record_s", [0.05, 0.5, 3.0])
def test_srs_residual_shortcut_equals_filtering_every_padded_zero(record_s):
    """The residual stops each filter once its free-decay envelope is below its peak; that must
    give exactly what running every filter through all ceil(sr/f_min) zeros gives (lfilter)."""
    x = _half_sine_g(length_s=record_s)
    n_pad = int(np.ceil(SR / FREQS.min()))
    coef = analysis.srs_filter_bank(FREQS, SR, 10.0)
    padded = np.concatenate([x, np.zeros(n_pad)])
    full = np.array([np.abs(lfilter(coef[:3, j], [1.0, coef[3, j], coef[4, j]], padded)).max()
                     for j in range(FREQS.size)])
    in_record = np.array([np.abs(lfilter(coef[:3, j], [1.0, coef[3, j], coef[4, j]], x)).max()
                          for j in range(FREQS.size)])
    ours = analysis.srs(x, SR, FREQS, q=10.0)
    assert np.abs(ours / full - 1).max() < 1e-12
    residual_wins = full > in_record * (1 + 1e-9)
    if record_s == 0.05:
        assert residual_wins.sum() > 10  # a short record: the low filters peak after it ends
    if record_s == 3.0:
        assert not residual_wins.any()  # rung down: the shortcut skips every filter


def _sdof_peak(t, accel_m_s2, fn, q):
    """Peak |absolute acceleration| of a base-excited SDOF, integrated by solve_ivp, incl. residual."""
    wn, zeta = 2 * np.pi * fn, 1 / (2 * q)
    dt = t[1] - t[0]

    def base(tt):
        return np.interp(tt, t, accel_m_s2, right=0.0)

    def f(tt, y):
        return [y[1], -2 * zeta * wn * y[1] - wn**2 * y[0] - base(tt)]

    t_end = t[-1] + 1.0 / fn
    sol = solve_ivp(f, (0, t_end), [0.0, 0.0], method="DOP853", rtol=1e-10, atol=1e-12, max_step=dt / 2,
                    t_eval=np.arange(0, t_end, dt / 4))
    z, zd = sol.y
    absacc = -(2 * zeta * wn * zd + wn**2 * z)
    return np.abs(absacc).max()


def test_srs_of_half_sine_matches_an_ode_solution():
    sr = 20000.0
    x = _half_sine_g(sr=sr, length_s=0.2)
    t = np.arange(x.size) / sr
    for fn in (5.0, 30.0, 120.0):
        ours = analysis.srs(x, sr, [fn])[0]
        ref = _sdof_peak(t, x, fn, 10.0)
        assert ours == pytest.approx(ref, rel=0.005)
    high = analysis.srs(x, sr, [1500.0, 2000.0])
    assert np.allclose(high, 50.0, rtol=0.02)  # a stiff oscillator follows the input


def test_srs_above_a_tenth_of_the_sample_rate_upsamples_or_refuses():
    x = _half_sine_g()
    with pytest.raises(BatsuspError, match="sample_rate/10"):
        analysis.srs(x, SR, [500.0], upsample=False)
    up = analysis.srs(x, SR, [800.0, 1000.0])
    assert np.allclose(up, 50.0, rtol=0.03)


@pytest.mark.parametrize("n, res", [(120000, 0.5), (3001, 0.5), (999, 7.0)])
def test_psd_equals_scipy_welch(n, res):
    from scipy.signal import welch

    x = np.random.default_rng(3).normal(size=(n, 3)) + np.linspace(0, 1, n)[:, None]
    f, p = analysis.psd(x, SR, res)
    nper = min(max(8, min(int(round(SR / res)), n)), n)
    f_ref, p_ref = welch(x, fs=SR, window="hann", nperseg=nper, noverlap=nper // 2, detrend="constant",
                         return_onesided=True, scaling="density", axis=0)
    assert np.array_equal(f, f_ref)
    assert np.abs(p / p_ref - 1).max() < 1e-12
    f1, p1 = analysis.psd(x[:, 1], SR, res)
    assert np.abs(p1 / p_ref[:, 1] - 1).max() < 1e-12


def test_psd_of_white_noise_integrates_to_its_variance():
    x = np.random.default_rng(2).normal(size=200_000)
    f, p = analysis.psd(x, SR, resolution_hz=0.5)
    assert f[1] - f[0] == pytest.approx(0.5)
    assert np.trapezoid(p, f) == pytest.approx(1.0, rel=0.02)


def test_psd_puts_a_35_hz_sine_in_the_35_hz_bin():
    s = sine(axis="x", amplitude_g=1.0, freq_hz=35.0, length_s=20, sample_rate_hz=SR).accel_g[:, 0]
    f, p = analysis.psd(s, SR)
    assert f[np.argmax(p)] == pytest.approx(35.0)
    assert np.trapezoid(p, f) == pytest.approx(0.5, rel=0.02)  # mean square of a unit sine


def test_isolation_through_a_known_filter_is_its_gain_squared():
    rng = np.random.default_rng(3)
    x = rng.normal(size=(400_000, 1))
    b, a = analysis.srs_coefficients([12.0], SR, q=5.0)
    y = lfilter(b[0], a[0], x, axis=0)
    _, h = freqz(b[0], a[0], worN=[35.0], fs=SR)
    iso = analysis.isolation_at(35.0, x, y, SR)
    assert iso.ratio[0] == pytest.approx(abs(h[0]) ** 2, rel=0.05)
    assert iso.db[0] == pytest.approx(10 * np.log10(iso.ratio[0]))


def test_fft_amplitude_reads_a_sine_amplitude():
    s = sine(axis="z", amplitude_g=2.5, freq_hz=10.0, length_s=2.0, sample_rate_hz=SR).accel_g[:, 2]
    f, a = analysis.fft_amplitude(s, SR)
    assert f[np.argmax(a)] == 10.0 and a.max() == pytest.approx(2.5, rel=1e-9)


# --------------------------------------------------------------------------- modes

def test_symmetric_design_has_decoupled_closed_form_frequencies():
    design = make_design("single_F.yaml")
    m = analysis.modes(design, "vibration")
    v, n, mass = design.isolator.values, design.n_iso, design.mass_kg
    expect = {"z": v["kv_comp_n_m"], "x": v["kv_roll_n_m"], "y": v["kv_shear_n_m"]}
    for axis, k in expect.items():
        i = m.direction.index(axis)
        assert m.freqs_hz[i] == pytest.approx(np.sqrt(n * k / mass) / (2 * np.pi), rel=1e-12)
        assert abs(m.shapes["xyz".index(axis), i]) == pytest.approx(1 / np.sqrt(mass), rel=1e-9)


def test_single_designs_a_to_f_share_frequencies_per_mode(root):
    """Fig 7-43: the six single-battery designs' compression, tension and shear frequencies lie
    within about 3 Hz of each other, because the static load range pins k/m."""
    from batsusp.model.config import load_config
    from batsusp.model.space import static_space

    space = static_space(load_config(root / "configs" / "single.yaml"))
    assert [label for label, _, _ in space] == list("ABCDEF")
    by_dir = {d: [] for d in ("x", "y", "z")}
    tension = []
    for _, _, design in space:
        m = analysis.modes(design, "vibration")
        for d in by_dir:
            by_dir[d].append(m.freqs_hz[m.direction.index(d)])
        tension.append(np.sqrt(design.n_iso * design.isolator.values["kv_tension_n_m"] / design.mass_kg) / (2 * np.pi))
    for d, f in by_dir.items():
        assert max(f) - min(f) <= 3.0, (d, f)
    assert max(tension) - min(tension) <= 3.0


def _steady_amplitude(t, y, f):
    a = np.column_stack([np.sin(2 * np.pi * f * t), np.cos(2 * np.pi * f * t)])
    coef = np.linalg.lstsq(a, y, rcond=None)[0]
    return np.hypot(*coef)


@pytest.mark.parametrize("axis", ["z", "x"])
def test_transmissibility_matches_time_domain_sine(axis):
    design = make_design("single_F.yaml", drop=("bump_stops",), damping={"constant_zeta": 0.1})
    freqs = [4.0, 12.0, 30.0]
    mag, _ = analysis.transmissibility(design, freqs, axis=axis, stiffness_set="vibration")
    for f, expect in zip(freqs, mag[:, "xyz".index(axis)]):
        inp = sine(axis=axis, amplitude_g=0.005, freq_hz=f, length_s=4.0, sample_rate_hz=4000.0, kind="vibration")
        res = simulate(design, inp)
        assert res.iso_defl_m[:, :, 2].min() > 0  # stays on the compression branch: linear
        tail = inp.t_s > 2.5
        out = _steady_amplitude(inp.t_s[tail], res.accel_body_m_s2[tail, "xyz".index(axis)], f)
        assert out / (0.005 * 9.81) == pytest.approx(expect, rel=0.02)
