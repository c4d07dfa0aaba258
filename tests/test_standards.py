"""Named standard inputs against their source tables.

The expected numbers below are typed in from the source tables (as transcribed for issue 12 and
restated in docs/standards.md), never taken from batsusp, so each test fails if the data file
or the builder drifts from the documents.
"""

import json
import math

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.signal import hilbert, welch

from batsusp.cli import main
from batsusp.core.errors import ConfigError
from batsusp.inputs import standards as S
from batsusp.inputs.records import load_input

G = 9.81  # batsusp's g (units.G_M_S2)

BRIEF_NAMES = ["un38.3-t3", "un38.3-t4", "gb38031-2025-random", "gb38031-2025-sine", "gb38031-2025-shock",
               "iso6469-1-random", "r100-8a-sine", "r100-8c-shock", "ul2580-shock",
               "mil-std-810h-514.8-common-carrier", "mil-std-810h-514.8-cwv",
               "mil-std-810h-516.8-functional", "mil-std-810h-516.8-crash"]

# (name, options, tray axis, [(Hz, g²/Hz)], printed grms) — GB 38031-2025 Tables 2-3, MIL-STD-810H 514.8C
PSD_TABLES = [
    ("gb38031-2025-random", {"vehicle": "other"}, "z", [(5, .008), (10, .042), (15, .042), (40, .0005), (100, .0005), (200, .00001)], .73),
    ("gb38031-2025-random", {"vehicle": "other"}, "y", [(5, .005), (10, .025), (15, .025), (60, .0001), (100, .0001), (200, .00001)], .57),
    ("gb38031-2025-random", {"vehicle": "other"}, "x", [(5, .002), (10, .018), (15, .018), (200, .00001)], .52),
    ("gb38031-2025-random", {"vehicle": "m1n1"}, "z", [(5, .015), (15, .015), (65, .001), (100, .001), (200, .0001)], .64),
    ("gb38031-2025-random", {"vehicle": "m1n1"}, "y", [(5, .002), (10, .005), (20, .005), (200, .00015)], .45),
    ("gb38031-2025-random", {"vehicle": "m1n1"}, "x", [(5, .006), (30, .006), (200, .00003)], .50),
    ("mil-std-810h-514.8-common-carrier", {}, "z", [(5, .015), (40, .015), (500, .00015)], 1.08),
    ("mil-std-810h-514.8-common-carrier", {}, "y", [(5, .00013), (10, .00013), (20, .00065), (30, .00065), (78, .00002), (79, .00019), (120, .00019), (500, .00001)], .21),
    ("mil-std-810h-514.8-common-carrier", {}, "x", [(5, .0065), (20, .0065), (120, .0002), (121, .003), (200, .003), (240, .0015), (340, .00003), (500, .00015)], .76),
    ("mil-std-810h-514.8-common-carrier", {"curve": "envelope"}, "y", [(5, .015), (40, .015), (120, .002025), (121, .003), (200, .003), (240, .0015), (266, .000475), (500, .00015)], 1.17),
    ("mil-std-810h-514.8-cwv", {}, "z", [(5, .12765), (6, .12926), (7, .3), (8, .3), (9, .1), (12, .1), (14, .15), (16, .15), (19, .04), (90, .006), (125, .004), (190, .004), (211, .006), (440, .006), (500, .00204)], 2.24),
    ("mil-std-810h-514.8-cwv", {}, "y", [(5, .0407), (6, .04415), (7, .11), (8, .11), (9, .0425), (12, .0425), (14, .074), (16, .074), (19, .02), (100, .00074), (189, .0013), (350, .004), (425, .004), (482, .0021), (500, .00142)], 1.45),
    ("mil-std-810h-514.8-cwv", {}, "x", [(5, .01848), (6, .02373), (7, .05), (8, .05), (9, .02016), (12, .02016), (14, .05), (16, .05), (19, .0103), (23, .0103), (25, .00833), (66, .00114), (84, .00107), (90, .00167), (165, .00151), (221, .00333), (455, .00296), (500, .00204)], 1.32),
    ("mil-std-810h-514.8-cwv", {"curve": "envelope"}, "x", [(5, .12765), (6, .12926), (7, .3), (8, .3), (9, .1), (12, .1), (14, .15), (16, .15), (19, .04), (90, .006), (125, .004), (190, .004), (211, .006), (440, .006), (500, .00204)], 2.24),
]
# UL 2271 Table 33.1, (m/s²)²/Hz column and its printed RMS in m/s²
ISO6469 = {"z": ([(5, .0481), (10, .5774), (15, .3849), (200, .0004)], 2.64),
           "y": ([(5, .1925), (15, .2887), (50, .0289), (200, .0004)], 2.51),
           "x": ([(5, .0289), (20, .2887), (200, .0006)], 2.34)}
# the one table whose breakpoints reproduce the printed RMS only to its printed rounding, not to 1 %
ROUNDING_ONLY = {("mil-std-810h-514.8-common-carrier", "y", ())}
HOURS = {"gb38031-2025-random": 12, "iso6469-1-random": 12, "mil-std-810h-514.8-common-carrier": 1, "mil-std-810h-514.8-cwv": 40 / 60}


def numeric_rms(freq_hz, psd):
    """RMS of log-log breakpoints by brute-force numerical integration (independent of batsusp)."""
    f = np.geomspace(freq_hz[0], freq_hz[-1], 200_001)
    p = np.exp(np.interp(np.log(f), np.log(freq_hz), np.log(psd)))
    return math.sqrt(np.sum((p[1:] + p[:-1]) / 2 * np.diff(f)))


# --------------------------------------------------------------------------- data and listing

def test_every_brief_name_is_listed_with_kind_and_status():
    df = S.list_standards()
    assert list(df.columns) == ["name", "what", "kind", "status", "source"]
    assert sorted(df["name"]) == sorted(BRIEF_NAMES)
    assert set(df["kind"]) <= {"random", "sine_sweep", "sine_dwell", "shock"}
    mil = df[df["name"].str.startswith("mil-std-810h")]
    assert (mil["status"] == "secondary source").all()
    assert (df[~df["name"].str.startswith("mil-std-810h")]["status"] == "read in the standard").all()


def test_data_file_ships_only_read_or_secondary_values():
    data = S._data()
    assert {r["status"] for r in data["refs"].values()} <= {"R", "S"}
    for name, raw in data["profiles"].items():
        for ref in S._refs_of(raw):
            assert ref in data["refs"], (name, ref)
    # the file sits in the inputs folder, which the wheel carries (tests/test_install.py)
    from batsusp.core.paths import DATA_FOLDERS, inputs_dir
    assert (inputs_dir() / "standards.json").is_file() and "inputs" in DATA_FOLDERS


# --------------------------------------------------------------------------- random PSDs

@pytest.mark.parametrize("name, options, axis, table, printed", PSD_TABLES, ids=[f"{t[0]}-{t[2]}-{t[1]}" for t in PSD_TABLES])
def test_psd_breakpoints_and_grms_match_the_source_table(name, options, axis, table, printed):
    p = S.profile(name, **options).psd[axis]
    f, w = np.array(table).T
    np.testing.assert_array_equal(p.freq_hz, f)
    np.testing.assert_array_equal(p.psd_g2_hz, w)
    assert p.grms_printed_g == printed
    if (name, axis, tuple(options.items())) in ROUNDING_ONLY:
        # printed to two digits: 0.2051 rounds to 0.21 but is 2.3 % below it
        assert abs(numeric_rms(f, w) - printed) <= 0.005
    else:
        assert abs(numeric_rms(f, w) / printed - 1) < 0.01
    assert abs(p.grms_g / numeric_rms(f, w) - 1) < 1e-4  # the closed-form integral agrees
    assert p.duration_s == pytest.approx(HOURS[name] * 3600)


@pytest.mark.parametrize("axis", "zyx")
def test_iso6469_converted_from_the_m_s2_column(axis):
    table, printed_m_s2 = ISO6469[axis]
    p = S.profile("iso6469-1-random").psd[axis]
    f, w = np.array(table).T
    np.testing.assert_array_equal(p.freq_hz, f)
    np.testing.assert_allclose(p.psd_g2_hz * G**2, w, rtol=1e-12)
    assert abs(numeric_rms(f, w) / printed_m_s2 - 1) < 0.01
    assert abs(p.grms_g * G / printed_m_s2 - 1) < 0.01
    assert p.duration_s == 12 * 3600


RANDOM_RECORDS = [("gb38031-2025-random", {"vehicle": "other"}, "z"), ("gb38031-2025-random", {"vehicle": "m1n1"}, "y"),
                  ("iso6469-1-random", {}, "x"), ("mil-std-810h-514.8-common-carrier", {}, "y"),
                  ("mil-std-810h-514.8-cwv", {}, "x"), ("mil-std-810h-514.8-common-carrier", {"curve": "envelope"}, "z")]
WORST_DB = {}


@pytest.mark.parametrize("name, options, axis", RANDOM_RECORDS, ids=[f"{r[0]}-{r[2]}" for r in RANDOM_RECORDS])
def test_random_record_follows_its_psd(name, options, axis):
    length_s = 120.0
    inp = S.standard_input({"standard": name, "axis": axis, "length_s": length_s, "seed": 3, **options})
    assert inp.kind == "vibration" and inp.duration_s == pytest.approx(length_s)
    x = inp.accel_g[:, "xyz".index(axis)]
    assert np.all(inp.accel_g[:, ["xyz".index(a) for a in "xyz" if a != axis]] == 0)
    p = S.profile(name, **options).psd[axis]
    fs = inp.sample_rate_hz
    assert fs >= 10 * p.freq_hz[-1]
    f, pxx = welch(x, fs, window="hann", nperseg=int(fs / 0.125), noverlap=int(fs / 0.125) // 2)
    target = np.exp(np.interp(np.log(np.maximum(f, 1e-9)), np.log(p.freq_hz), np.log(p.psd_g2_hz)))
    worst = 0.0
    lo = p.freq_hz[0]
    while lo * 2 ** (1 / 6) <= p.freq_hz[-1] * (1 + 1e-9):
        hi = lo * 2 ** (1 / 6)
        band = (f >= lo) & (f < hi)
        db = 10 * np.log10(pxx[band].mean() / target[band].mean())
        worst = max(worst, abs(db))
        lo = hi
    WORST_DB[name, axis] = worst
    assert worst < 1.5, f"worst 1/6-octave band deviation {worst:.2f} dB"
    grms = float(np.sqrt(np.mean(x**2)))
    assert abs(grms / p.grms_printed_g - 1) < 0.03


# --------------------------------------------------------------------------- sine

@pytest.mark.parametrize("mass_kg, high_g, crossovers_hz", [(5, 8.0, (17.62, 49.84)), (12, 8.0, (17.62, 49.84)),
                                                              (100, 2.0, (17.62, 24.92)), (724, 2.0, (17.62, 24.92))])
def test_t3_schedule_and_crossovers(mass_kg, high_g, crossovers_hz):
    s = S.profile("un38.3-t3", mass_kg=mass_kg).sweep
    assert (s.f_start_hz, s.f_end_hz, s.cycle_s, s.cycles_per_axis, s.duration_per_axis_s) == (7, 200, 900, 12, 3 * 3600)
    assert s.octaves_per_min == pytest.approx(0.645, abs=0.001)
    sc = s.schedule
    np.testing.assert_allclose(sc.freq_lo_hz[1:], crossovers_hz, atol=0.02)  # printed 18 and ~25/~50 Hz
    assert sc.peak_g([7, 10, 17])[:].tolist() == [1.0, 1.0, 1.0]
    assert sc.peak_g([60, 200]).tolist() == [high_g, high_g]
    f = 21.0  # inside the 0.8 mm segment
    assert sc.peak_g(f)[0] == pytest.approx((2 * np.pi * f) ** 2 * 0.8e-3 / G, rel=1e-12)


def _envelope_and_freq(x, fs):
    z = hilbert(x)
    env = np.abs(z)
    freq = np.gradient(np.unwrap(np.angle(z))) * fs / (2 * np.pi)
    return env, freq


@pytest.mark.parametrize("mass_kg", [5, 724])
def test_t3_record_amplitude_follows_the_schedule(mass_kg):
    inp = S.standard_input({"standard": "un38.3-t3", "axis": "y", "sweep_minutes": 1.0}, mass_kg=mass_kg)
    fs = inp.sample_rate_hz
    assert fs >= 2000 and inp.duration_s == pytest.approx(60.0)
    env, freq = _envelope_and_freq(inp.accel_g[:, 1], fs)
    t = inp.t_s
    high = 8.0 if mass_kg <= 12 else 2.0
    keep = ((t > 1) & (t < 29)) | ((t > 31) & (t < 59))
    expected = np.clip((2 * np.pi * freq[keep]) ** 2 * 0.8e-3 / G, 1.0, high)  # T.3 levels at the measured frequency
    assert np.max(np.abs(env[keep] / expected - 1)) < 0.03
    # logarithmic: the geometric-mean frequency half-way up, 200 Hz at the turn
    i = np.searchsorted(t, 15.0)
    assert np.median(freq[i - 20:i + 20]) == pytest.approx(math.sqrt(7 * 200), rel=0.01)
    assert np.median(freq[np.abs(t - 30.0) < 0.01]) == pytest.approx(200, rel=0.01)


def test_t3_default_is_the_standards_15_minute_sweep():
    inp = S.standard_input({"standard": "un38.3-t3", "axis": "z"}, mass_kg=724)
    assert inp.duration_s == pytest.approx(15 * 60) and inp.meta["full_duration_per_axis_s"] == 3 * 3600


def test_r100_8a_schedule_and_record():
    s = S.profile("r100-8a-sine").sweep
    assert (s.f_start_hz, s.f_end_hz, s.cycle_s, s.cycles_per_axis, s.duration_per_axis_s) == (7, 50, 900, 12, 3 * 3600)
    np.testing.assert_allclose(s.schedule.peak_g([7, 12, 18]) * G, 10.0, rtol=1e-12)
    np.testing.assert_allclose(s.schedule.peak_g([30, 40, 50]) * G, 2.0, rtol=1e-12)
    mid = s.schedule.peak_g(np.linspace(18.5, 29.5, 12)) * G
    assert np.all(np.diff(mid) < 0) and np.all((mid < 10) & (mid > 2))  # "gradually reduced"
    inp = S.standard_input({"standard": "r100-8a-sine", "sweep_minutes": 1.0})
    assert inp.name.startswith("r100-8a-sine-z") and np.all(inp.accel_m_s2[:, :2] == 0)
    env, freq = _envelope_and_freq(inp.accel_m_s2[:, 2], inp.sample_rate_hz)
    t = inp.t_s
    for f_hz, level in ((10.0, 10.0), (15.0, 10.0), (35.0, 2.0), (45.0, 2.0)):
        sel = (np.abs(freq - f_hz) < 0.3) & (t > 1) & (t < 59)
        assert sel.any() and np.max(np.abs(env[sel] / level - 1)) < 0.03


@pytest.mark.parametrize("vehicle, freq_hz, peaks_g, hours", [("other", 20, {"z": 1.5, "y": 1.5, "x": 2.0}, 2),
                                                               ("m1n1", 24, {"z": 1.5, "y": 1.0, "x": 1.0}, 1)])
def test_gb38031_sine_dwell(vehicle, freq_hz, peaks_g, hours):
    d = S.profile("gb38031-2025-sine", vehicle=vehicle).dwell
    assert (d.freq_hz, d.peak_g, d.duration_per_axis_s) == (freq_hz, peaks_g, hours * 3600)
    for axis, peak in peaks_g.items():
        inp = S.standard_input({"standard": "gb38031-2025-sine", "axis": axis, "vehicle": vehicle})
        x = inp.accel_g[:, "xyz".index(axis)]
        assert inp.kind == "vibration" and np.max(np.abs(x)) == pytest.approx(peak, rel=1e-3)
        spec = np.abs(np.fft.rfft(x))
        assert np.fft.rfftfreq(x.size, 1 / inp.sample_rate_hz)[np.argmax(spec)] == pytest.approx(freq_hz)


# --------------------------------------------------------------------------- shocks

def _pulse_checks(inp, axis, peak_g, duration_ms, delta_v_m_s, sign=1.0):
    x = inp.accel_g[:, "xyz".index(axis)]
    assert inp.kind == "shock"
    peak = x.max() if sign > 0 else -x.min()
    assert peak == pytest.approx(peak_g, rel=0.01) and (x.min() if sign > 0 else x.max()) == 0
    assert np.count_nonzero(x) / inp.sample_rate_hz * 1e3 == pytest.approx(duration_ms, abs=1e3 / inp.sample_rate_hz)
    assert duration_ms * 1e-3 * inp.sample_rate_hz >= 20
    assert inp.duration_s >= duration_ms * 1e-3 + 0.5
    # the record as the kernel reads it (linear between samples): an ideal sawtooth drops at once,
    # a sampled one falls over one sample, which adds peak·dt/2 to its velocity change
    fall = peak_g * G / inp.sample_rate_hz / 2 if "sawtooth" in inp.description else 0.0
    assert abs(np.trapezoid(x) / inp.sample_rate_hz * G) == pytest.approx(delta_v_m_s + fall, rel=0.01)


@pytest.mark.parametrize("mass_kg, peak_g, duration_ms", [(5, math.sqrt(100850 / 5), 6), (12, math.sqrt(100850 / 12), 6),
                                                          (100, math.sqrt(30000 / 100), 11), (724, math.sqrt(30000 / 724), 11),
                                                          (3, 150, 6)])
def test_t4_mass_rule(mass_kg, peak_g, duration_ms):
    p = S.profile("un38.3-t4", mass_kg=mass_kg).pulse
    assert (p.shape, p.duration_ms) == ("half_sine", duration_ms)
    assert p.peak_g == pytest.approx(peak_g, rel=1e-12)
    inp = S.standard_input({"standard": "un38.3-t4", "axis": "x", "direction": "-"}, mass_kg=mass_kg)
    _pulse_checks(inp, "x", peak_g, duration_ms, 2 / np.pi * peak_g * G * duration_ms * 1e-3, sign=-1.0)


@pytest.mark.parametrize("mass_kg, printed_g", [(8, 112), (12, 92), (50, 24.5), (100, 17.3), (300, 10.0), (500, 7.75)])
def test_t4_examples_from_the_notes(mass_kg, printed_g):
    assert S.profile("un38.3-t4", mass_kg=mass_kg).pulse.peak_g == pytest.approx(printed_g, rel=0.005)


SHOCKS = [  # spec, mass, axis, peak g, ms, delta-V (m/s, NOTES' derived values where given)
    ({"standard": "gb38031-2025-shock"}, None, "z", 7, 6, 0.26),
    ({"standard": "ul2580-shock", "axis": "y"}, 724, "y", 25, 15, 2.34),
    ({"standard": "ul2580-shock", "axis": "z", "use": "off-road"}, 5, "z", 50, 11, 3.43),
    ({"standard": "ul2580-shock", "axis": "z", "use": "off-road"}, 50, "z", 25, 15, 2.34),
    ({"standard": "mil-std-810h-516.8-functional", "axis": "z"}, 724, "z", 40, 11, 2.16),
    ({"standard": "mil-std-810h-516.8-functional", "axis": "z", "materiel": "flight"}, 724, "z", 20, 11, 1.08),
    ({"standard": "mil-std-810h-516.8-functional", "axis": "z", "materiel": "truck"}, 724, "z", 20, 11, 1.08),
    ({"standard": "mil-std-810h-516.8-functional", "axis": "z", "pulse": "half-sine"}, 724, "z", math.pi / 4 * 40, 11, 2.16),
    ({"standard": "mil-std-810h-516.8-crash", "axis": "x"}, 724, "x", 75, 6, 0.5 * 75 * G * 0.006),
    ({"standard": "mil-std-810h-516.8-crash", "axis": "x", "materiel": "flight"}, 724, "x", 40, 11, 2.16),
]


@pytest.mark.parametrize("spec, mass_kg, axis, peak_g, duration_ms, dv", SHOCKS, ids=[f"{s[0]['standard']}-{i}" for i, s in enumerate(SHOCKS)])
def test_shock_pulses(spec, mass_kg, axis, peak_g, duration_ms, dv):
    inp = S.standard_input(spec, mass_kg=mass_kg)
    _pulse_checks(inp, axis, peak_g, duration_ms, dv)
    if spec["standard"].startswith("mil"):
        assert "secondary source" in inp.provenance and inp.meta["status"] == "secondary source"


def test_gb38031_shock_inside_its_corridor_and_both_signs():
    lower = np.array([[1.0, 0], [2.94, 5.95], [3.06, 5.95], [5.0, 0]])  # Table 5
    upper = np.array([[0, 2.68], [2.0, 8.05], [4.0, 8.05], [7.0, 0]])
    p = S.profile("gb38031-2025-shock").pulse
    np.testing.assert_array_equal(np.c_[p.corridor_lower_t_ms, p.corridor_lower_g], lower)
    np.testing.assert_array_equal(np.c_[p.corridor_upper_t_ms, p.corridor_upper_g], upper)
    t_ms = np.linspace(0, 7, 701)
    a = p.accel_g(t_ms * 1e-3)
    assert np.all(a >= np.interp(t_ms, *lower.T, left=0, right=0) - 1e-12)
    assert np.all(a <= np.interp(t_ms, *upper.T) + 1e-12)
    neg = S.standard_input({"standard": "gb38031-2025-shock", "direction": "-"})
    assert neg.accel_g[:, 2].min() == pytest.approx(-7.0, rel=1e-3) and neg.accel_g[:, 2].max() == 0


# AIS-038 IX-C Tables 1-2 corridors (B=C level, E, F=G level) and NOTES' derived delta-V range (m/s)
R100 = [("m1n1", "longitudinal", "x", 20, 10, 28, (9.3, 23.0)), ("m1n1", "transverse", "y", 8, 4.5, 15, None),
        ("m2n2", "longitudinal", "x", 10, 5, 17, (4.7, 13.7)), ("m2n2", "transverse", "y", 5, 2.5, 10, None)]


@pytest.mark.parametrize("category, direction, axis, low, e, high, dv_range", R100)
def test_r100_8c_trapezoid_lies_inside_the_corridor(category, direction, axis, low, e, high, dv_range):
    lower = np.array([[20, 0], [50, low], [65, low], [100, 0]], dtype=float)
    upper = np.array([[0, e], [50, high], [80, high], [120, 0]], dtype=float)
    inp = S.standard_input({"standard": "r100-8c-shock", "category": category, "direction": direction, "sign": "-"})
    assert inp.kind == "shock" and inp.name.endswith("neg")
    x = -inp.accel_g[:, "xyz".index(axis)]
    t_ms = inp.t_s * 1e3
    inside = t_ms <= 120
    assert np.all(x[inside] >= np.interp(t_ms[inside], *lower.T, left=0, right=0) - 1e-9)
    assert np.all(x[inside] <= np.interp(t_ms[inside], *upper.T) + 1e-9)
    assert np.all(x[~inside] == 0) and inp.duration_s >= 0.12 + 0.5
    assert x.max() == pytest.approx((low + high) / 2)
    if dv_range:
        dv = np.sum(x) / inp.sample_rate_hz * G
        assert dv_range[0] < dv < dv_range[1]


# --------------------------------------------------------------------------- options and errors

BAD = [({"standard": "un38.3-t4", "axis": "w"}, "axis", "'w'"),
       ({"standard": "gb38031-2025-random", "axis": "z", "vehicle": "bus"}, "vehicle", "'bus'"),
       ({"standard": "gb38031-2025-random", "axis": "z", "length_s": -1}, "length_s", "-1"),
       ({"standard": "gb38031-2025-random", "axis": "z", "seed": 1.5}, "seed", "1.5"),
       ({"standard": "gb38031-2025-random", "axis": "z", "colour": "red"}, "colour", "not an option"),
       ({"standard": "un38.3-t3", "axis": "z", "sweep_minutes": 0}, "sweep_minutes", "0"),
       ({"standard": "un38.3-t4", "axis": "z", "direction": "up"}, "direction", "'up'"),
       ({"standard": "un38.3-t4", "axis": "z", "length_s": 0.1}, "length_s", "0.1"),
       ({"standard": "un38.3-t4", "axis": "z", "sample_rate_hz": 500}, "sample_rate_hz", "500"),
       ({"standard": "gb38031-2025-shock", "axis": "x"}, "axis", "'x'"),
       ({"standard": "r100-8c-shock", "category": "m3n3"}, "category", "not shipped"),
       ({"standard": "r100-8c-shock", "direction": "transverse", "axis": "x"}, "axis", "'x'"),
       ({"standard": "mil-std-810h-516.8-crash", "axis": "z", "materiel": "truck"}, "materiel", "'truck'"),
       ({"standard": "ul2580-shock", "axis": "z", "use": "offroad"}, "use", "'offroad'"),
       ({"standard": "un38.3-t4"}, "axis", "missing"),
       ({"standard": "sae-j2380", "axis": "z"}, "standard", "not shipped"),
       ({"standard": "gb38031-2020-random", "axis": "z"}, "standard", "not shipped"),
       ({"standard": "no-such", "axis": "z"}, "standard", "'no-such'")]


@pytest.mark.parametrize("spec, key, echo", BAD, ids=[f"{b[1]}-{i}" for i, b in enumerate(BAD)])
def test_bad_option_names_the_key(spec, key, echo):
    with pytest.raises(ConfigError) as exc:
        S.standard_input(spec, mass_kg=724)
    msg = str(exc.value)
    assert msg.startswith(f"inputs[].{key}: ") and echo in msg and "\n" not in msg


def test_mass_rules_need_the_mass_and_cover_only_their_range():
    with pytest.raises(ConfigError, match=r"^inputs\[\]\.standard: .*battery\.mass_kg"):
        load_input({"standard": "un38.3-t4", "axis": "z"})
    with pytest.raises(ConfigError, match=r"^battery\.mass_kg: 724 kg is not shipped .*100 kg"):
        S.standard_input({"standard": "ul2580-shock", "axis": "z", "use": "off-road"}, mass_kg=724)
    with pytest.raises(ConfigError, match=r"^battery\.mass_kg: -3"):
        S.standard_input({"standard": "un38.3-t4", "axis": "z"}, mass_kg=-3)
    # a profile without a mass rule needs no mass
    assert load_input({"standard": "gb38031-2025-shock"}).kind == "shock"


def test_load_input_builds_a_standard_with_the_config_mass():
    inp = load_input({"standard": "un38.3-t4", "axis": "z"}, mass_kg=724)
    assert inp.kind == "shock" and inp.accel_g[:, 2].max() == pytest.approx(math.sqrt(30000 / 724), rel=1e-3)
    assert inp.meta["standard"] == "un38.3-t4" and inp.meta["mass_kg"] == 724
    assert "38.3.4.4" in inp.provenance and "read in the standard" in inp.provenance
    vib = load_input({"standard": "gb38031-2025-random", "axis": "z", "length_s": 5}, mass_kg=724)
    assert vib.kind == "vibration" and vib.meta["full_duration_per_axis_s"] == 12 * 3600


def test_unresolved_mass_rule_profile_lists_the_classes():
    p = S.profile("un38.3-t4")
    assert not p.resolved and [r["mass"] for r in p.mass_rule] == ["<= 12 kg", "> 12 kg"]


# --------------------------------------------------------------------------- CLI

def test_cli_list_formats():
    runner = CliRunner()
    out = runner.invoke(main, ["standards", "list", "--format", "json"])
    assert out.exit_code == 0, out.output
    rows = json.loads(out.output)
    assert sorted(r["name"] for r in rows) == sorted(BRIEF_NAMES)
    assert {r["status"] for r in rows if r["name"].startswith("mil")} == {"secondary source"}
    for fmt in ("table", "csv"):
        out = runner.invoke(main, ["standards", "list", "--format", fmt])
        assert out.exit_code == 0 and "un38.3-t4" in out.output


@pytest.mark.parametrize("args, words", [
    (["mil-std-810h-514.8-cwv"], ["secondary source", "Table 514.8C-VII", "2.24", "40 min"]),
    (["un38.3-t4", "--mass-kg", "724"], ["6.437", "38.3.4.4", "read in the standard"]),
    (["un38.3-t3"], ["<= 12 kg", "> 12 kg"]),
    (["gb38031-2025-random", "--option", "vehicle=m1n1"], ["Table 3", "0.64"]),
    (["r100-8c-shock", "--option", "category=m2n2"], ["corridor", "Table 2"]),
])
def test_cli_show_prints_levels_and_writes_the_figure(tmp_path, args, words):
    out = CliRunner().invoke(main, ["standards", "show", *args, "--out", str(tmp_path)])
    assert out.exit_code == 0, out.output
    for w in words:
        assert w in out.output
    png = tmp_path / f"{args[0]}.png"
    assert png.exists() and png.read_bytes()[:4] == b"\x89PNG"


def test_cli_show_bad_name_is_one_line_error(tmp_path):
    out = CliRunner().invoke(main, ["standards", "show", "sae-j2380", "--out", str(tmp_path)])
    assert out.exit_code == 2 and "not shipped" in out.output and out.output.count("\n") == 1
