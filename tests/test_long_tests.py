"""Long tests judged over the whole test (docs/long_tests.md): the ACER extrapolation against
Rice's expected maximum of a linear oscillator, the kernel's per-window maxima against the
histories', the exposure verdict's rules, and the CWV case of issue 17."""

import dataclasses

import numpy as np
import pytest

from batsusp import design_from_config, evaluate_designs, load_config, load_input, simulate, summarize
from batsusp.analysis.extremes import (
    AUTO_RECORD_MAX_S,
    DURATION_BASES,
    MIN_WINDOWS,
    UNRESOLVED,
    WINDOW_S,
    exposure_maxima,
    exposure_of,
    exposure_verdict,
    is_unresolved,
    longer_input,
    window_maxima,
    window_samples,
)
from batsusp.analysis.random_vibration import peak_factor
from batsusp.analysis.simulation import simulate_judged
from batsusp.sweep.batch import make_batch, run_batch

_CWV_Z = {"standard": "mil-std-810h-514.8-cwv", "axis": "z"}


def _sdof_runs(seeds, duration_s=3000.0, fs=400.0, fn_hz=20.0, zeta=0.05):
    """Per seed: the largest |x|/σ over ``duration_s`` of a linear oscillator's response to
    band-limited white noise (2–150 Hz), and the per-window maxima of its first hundredth;
    and Rice/Davenport's expected maximum over ``duration_s`` (analysis.random_vibration.peak_factor)."""
    n = int(duration_s * fs)
    f = np.fft.rfftfreq(n, 1 / fs)
    w, wn = 2 * np.pi * f, 2 * np.pi * fn_hz
    mag = np.abs(1.0 / (wn**2 - w**2 + 2j * zeta * wn * w)) * ((f > 2) & (f < 150))
    m0, m2 = np.trapezoid(mag**2, f), np.trapezoid(f**2 * mag**2, f)
    rice = float(peak_factor(np.sqrt(m2 / m0), duration_s))
    win = window_samples(fs)
    out = []
    for seed in seeds:
        phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, f.size)
        x = np.abs(np.fft.irfft(mag * np.exp(1j * phase) * np.sqrt(fs * n / 2), n)) / np.sqrt(m0)
        out.append((float(x.max()), window_maxima(x[: n // 100, None], win)))
    return rice, out


@pytest.fixture(scope="module")
def sdof():
    rice, runs = _sdof_runs(range(40))
    est = [exposure_maxima(w, 3000.0) for _, w in runs]
    return rice, np.array([m for m, _ in runs]), np.array([e["expected"][0] for e in est]), \
        np.array([e["upper95"][0] for e in est])


def test_acer_from_a_hundredth_of_the_test_gives_rices_expected_maximum(sdof):
    rice, full, expected, _ = sdof
    # the mean of 40 extrapolations (each from 30 s, 600 cycles) within 5 % of the analytical
    # expected maximum over 3000 s, and of the mean of the 40 full-length maxima
    assert abs(expected.mean() / rice - 1) < 0.05
    assert abs(expected.mean() / full.mean() - 1) < 0.05
    assert abs(full.mean() / rice - 1) < 0.03  # the reference itself: Rice holds for this record


def test_the_95_percent_bound_covers_the_full_length_maximum_in_about_95_percent_of_seeds(sdof):
    _, full, expected, upper = sdof
    assert (upper > expected).all()
    assert 0.85 <= (full <= upper).mean() <= 1.0


def test_independent_windows_are_not_read_low():
    # windows that forget each other (a stiff design's response, shorter than a window): the
    # conditioning on the windows before must not remove genuine exceedances. The exact expected
    # maximum of N independent standard normals against the mean of 40 extrapolations from 2000
    # (measured: order 1 −0.1 %, 2 −1.9 %, 3 −3.8 %, 5 −10 %; one extrapolation scatters by 8 %)
    from scipy.stats import norm

    n = 1e5
    x = np.linspace(0.0, 10.0, 20001)
    exact = float(np.trapezoid(1.0 - norm.cdf(x) ** n, x))
    est = [exposure_maxima(np.random.default_rng(s).standard_normal((2000, 1)), n * WINDOW_S)["expected"][0]
           for s in range(40)]
    assert abs(np.mean(est) / exact - 1) < 0.05


def test_a_metric_the_record_leaves_still_is_its_record_value_and_a_short_record_has_no_bound():
    still = exposure_maxima(np.zeros((MIN_WINDOWS, 1)), 1e4)
    assert still["expected"][0] == still["upper95"][0] == 0.0
    short = exposure_maxima(np.random.default_rng(0).standard_normal((MIN_WINDOWS - 1, 1)), 1e4)
    assert np.isnan(short["expected"][0]) and short["upper95"][0] == np.inf


def _judge(limit):
    def judge(iso, corners, strain, peaks):
        ok = iso[2] < limit
        return {"feasible": bool(ok), "reasons": [] if ok else [f"comp {iso[2]:.2f} ≥ {limit}"], "iso": iso}
    return judge


def _windows(comp):
    n = comp.size
    return {"iso": np.column_stack([np.zeros(n), np.zeros(n), comp, -comp]), "corner": np.zeros((n, 6)),
            "peak": np.zeros((n, 3)), "strain": {"top": None}}


def test_a_bound_over_a_limit_the_expected_maximum_keeps_is_unresolved_not_feasible():
    comp = np.abs(np.random.default_rng(3).standard_normal(1200))
    out = exposure_verdict(_judge(1e9), _windows(comp), 3600.0, 0.05)
    lo, hi = out["expected"]["iso"][2], out["upper95"]["iso"][2]
    assert comp.max() < lo < hi
    between = exposure_verdict(_judge(0.5 * (lo + hi)), _windows(comp), 3600.0, 0.05)["verdict"]
    assert not between["feasible"] and between["reasons"][0].startswith(UNRESOLVED)
    below = exposure_verdict(_judge(0.99 * lo), _windows(comp), 3600.0, 0.05)["verdict"]
    assert not below["feasible"] and not below["reasons"][0].startswith(UNRESOLVED)
    assert exposure_verdict(_judge(1.01 * hi), _windows(comp), 3600.0, 0.05)["verdict"]["feasible"]


def test_a_sine_dwell_is_its_record_when_steady_and_unresolved_while_it_grows():
    steady = np.ones(800)
    growing = np.linspace(0.5, 1.0, 800)
    ok = exposure_verdict(_judge(1.5), _windows(steady), 3600.0, 0.05, periodic=True)
    assert ok["verdict"]["feasible"] and ok["expected"]["iso"][2] == 1.0
    grows = exposure_verdict(_judge(1.5), _windows(growing), 3600.0, 0.05, periodic=True)["verdict"]
    assert not grows["feasible"] and grows["reasons"][-1].startswith(UNRESOLVED)


@pytest.fixture(scope="module")
def standards_design():
    """configs/stacked_standards.yaml's design (10 × M6-140-10 and its stops), requirements
    removed so that only the physical limits judge (issue 17's table)."""
    return dataclasses.replace(design_from_config(load_config("stacked_standards")), requirements=None)


def test_the_kernels_window_maxima_are_the_histories_and_leave_the_run_unchanged(standards_design):
    inp = load_input({**_CWV_Z, "length_s": 3, "method": "time"}, mass_kg=724)
    win = window_samples(inp.sample_rate_hz)
    batch = make_batch([standards_design], ["vibration"])
    plain, windowed = run_batch(batch, inp), run_batch(batch, inp, window=win)
    assert plain.metrics.tobytes() == windowed.metrics.tobytes()
    assert np.array_equal(plain.pen_max_m, windowed.pen_max_m)
    res = simulate(standards_design, inp)
    iso = res.iso_defl_m
    comp = window_maxima(iso[:, :, 2].max(axis=1)[:, None], win)[:, 0]
    peak_z = window_maxima(np.abs(res.accel_body_m_s2[:, 2:3]) / 9.81, win)[:, 0]
    corner_min_z = -window_maxima(-res.corner_defl_m[:, :, 2].min(axis=1)[:, None], win)[:, 0]
    wm = windowed.win_met[0]
    assert wm.shape[0] == -(-inp.n // win) and (wm["stop_touched"].any())
    np.testing.assert_allclose(wm["iso_comp_m"], comp, rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(wm["peak_z_g"], peak_z, rtol=1e-9, atol=1e-9)
    np.testing.assert_allclose(wm["corner_z_min_m"], corner_min_z, rtol=1e-9, atol=1e-12)
    assert wm["contact_samples"].sum() == windowed.metrics[0]["contact_samples"]


def test_the_cwv_case_is_not_feasible_over_the_full_test(standards_design, monkeypatch):
    # issue 17: 10 × M6-140-10 under CWV z keeps 95 % of its travel over the default 60-s
    # record and bottoms out over the standard's 40 minutes (102 % in three full-length runs)
    from batsusp.sweep import rows as rows_module

    inp = load_input({**_CWV_Z, "method": "auto"}, mass_kg=724)
    [longer] = evaluate_designs([standards_design], [inp], step_check=False)  # unresolved records rerun longer
    assert longer["duration_basis"] == "extrapolated" and longer["record_s"] in (60.0, 240.0, 960.0)
    assert not longer["feasible"] and longer["max_iso_comp_frac_upper95"] >= 1.0
    monkeypatch.setattr(rows_module, "longer_input", lambda inp: None)  # the 60-s record's own row, as simulate's
    [row] = evaluate_designs([standards_design], [inp], step_check=False)
    assert row["method"] == "time" and row["duration_basis"] == "extrapolated"
    assert row["exposure_s"] == 2400.0 and row["record_s"] == 60.0
    assert row["max_iso_comp_frac_record"] < 1.0 <= row["max_iso_comp_frac_upper95"]
    assert not row["feasible"]
    s = summarize(simulate(standards_design, inp))
    assert s["duration_basis"] == "extrapolated" and not s["feasible"]
    for mode in ("comp", "tension"):
        assert s["max_iso_frac"][mode] == pytest.approx(row[f"max_iso_{mode}_frac"], rel=1e-6)
        assert s["max_iso_frac_upper95"][mode] == pytest.approx(row[f"max_iso_{mode}_frac_upper95"], rel=1e-6)


def test_every_row_says_what_its_verdict_rests_on(standards_design):
    shock = load_input({"standard": "un38.3-t4", "axis": "z"}, mass_kg=724)
    cwv = load_input({**_CWV_Z, "method": "frequency"}, mass_kg=724)
    rows = evaluate_designs([standards_design], [shock, cwv], step_check=False)
    assert [r["duration_basis"] for r in rows] == ["record", "frequency"] and set(DURATION_BASES) >= {"record", "frequency"}
    assert rows[0]["exposure_s"] == rows[0]["record_s"] == shock.duration_s
    assert rows[0]["max_iso_comp_frac_record"] == rows[0]["max_iso_comp_frac"] == rows[0]["max_iso_comp_frac_upper95"]
    assert rows[1]["exposure_s"] == 2400.0 and np.isnan(rows[1]["record_s"])
    assert exposure_of(load_input({"type": "random", "freq_hz": [5, 500], "psd_g2_hz": [0.01, 0.01]})).basis == "record"


def test_a_record_too_short_for_the_fit_is_rerun_longer_never_feasible(standards_design):
    inp = load_input({**_CWV_Z, "method": "time", "length_s": 10}, mass_kg=724)  # 200 windows < MIN_WINDOWS
    assert longer_input(inp).duration_s == 40.0
    [row] = evaluate_designs([standards_design], [inp], step_check=False)
    # unresolved on 10 s, so rerun on 40 s (800 windows) and on: this design bottoms out over 40 min
    assert row["record_s"] >= 40.0 and not row["feasible"] and UNRESOLVED not in row["reasons"]


def test_simulate_reruns_an_unresolved_record_longer_as_the_sweep_does(standards_design):
    # 10 s of CWV (200 windows) is too short for the fit: the sweep reruns the row on 40 s and
    # on; simulate applies the same rule (is_unresolved, longer_input) and lands on the same record
    inp = load_input({**_CWV_Z, "method": "time", "length_s": 10}, mass_kg=724)
    alone = summarize(simulate(standards_design, inp), step_check=False)
    assert is_unresolved(alone["duration_basis"], alone["reasons"]) and not alone["feasible"]
    [row] = evaluate_designs([standards_design], [inp], step_check=False)
    res, s = simulate_judged(standards_design, inp, step_check=False)
    assert res.input.duration_s == s["record_s"] == row["record_s"] >= 40.0
    assert not is_unresolved(s["duration_basis"], s["reasons"]) and s["feasible"] == row["feasible"]
    for mode in ("comp", "tension"):
        assert s["max_iso_frac"][mode] == pytest.approx(row[f"max_iso_{mode}_frac"], rel=1e-6)
        assert s["max_iso_frac_upper95"][mode] == pytest.approx(row[f"max_iso_{mode}_frac_upper95"], rel=1e-6)
    assert s["peak_accel_g"]["z"] == pytest.approx(row["peak_accel_z_g"], rel=1e-6)
    shock = load_input({"standard": "un38.3-t4", "axis": "z"}, mass_kg=724)
    assert simulate_judged(standards_design, shock, step_check=False)[0].input is shock  # nothing to lengthen


def test_the_simulate_command_writes_the_record_the_verdict_rests_on(tmp_path):
    # batsusp simulate on a 10-s CWV record (too short for the fit) reruns it longer, as the sweep
    import json

    import yaml
    from click.testing import CliRunner

    from batsusp.cli import main
    from batsusp.core.paths import configs_dir

    data = yaml.safe_load((configs_dir() / "stacked_standards.yaml").read_text())
    data.pop("sweep"), data.pop("requirements")
    data["inputs"] = [{**_CWV_Z, "method": "time", "length_s": 10}]
    cfg = tmp_path / "cwv10.yaml"
    cfg.write_text(yaml.safe_dump(data))
    out = CliRunner().invoke(main, ["simulate", str(cfg), "--out", str(tmp_path / "out"), "--decimate", "50"])
    assert out.exit_code == 0, out.output
    summary = json.loads((tmp_path / "out" / "summary.json").read_text())
    assert summary["duration_basis"] == "extrapolated" and summary["record_s"] >= 40.0
    assert summary["duration_s"] == summary["record_s"] and UNRESOLVED not in "; ".join(summary["reasons"])
    assert f"from the {summary['record_s']:g}-s record" in out.output


def _contact_windows(rng, n, law, mass_kg=724.0):
    """Per-window maxima of a stop contact: the strain max(0, (z − 1)/4) of a Gaussian z, and the
    acceleration its force law gives with an isolator force linear in the travel beside it (g),
    plus a little noise; the columns exposure_verdict reads (peak z, the top group's strain)."""
    s = np.maximum(0.0, 0.25 * (rng.standard_normal(n) - 1.0))
    force = s * (law[0] + s * (law[1] + s * law[2]))
    a = np.abs(5.0 + 20.0 * s + 4.0 * force / (mass_kg * 9.81) + 0.5 * rng.standard_normal(n))
    zeros = np.zeros((n, 6))
    return {"iso": zeros[:, :4], "corner": zeros, "peak": np.column_stack([np.zeros((n, 2)), a]), "strain": {"top": s}}


def test_a_contact_peak_is_read_through_the_stop_law_and_matches_the_brute_force_maximum():
    # the acceleration of a stop contact grows about as the cube of the penetration: fitted on its
    # own, its window maxima's tail reads the maximum over 10⁵ windows 0-20 % low (mean −10 %); read
    # through the force law at the extrapolated strain, the mean of 16 records (4·10⁴ windows each;
    # one record scatters by ±8 %) is within 3 % of the brute-force expected maximum (200 runs of
    # 10⁵ windows; measured −0.8 %), and every bound covers it
    law = (44607.6, 5709.7, 179780.7)  # HT-1260, 3 × 0.125 in (configs/stacked_standards.yaml), N per strain power
    rng = np.random.default_rng(0)
    truth = np.mean([_contact_windows(rng, 100_000, law)["peak"][:, 2].max() for _ in range(200)])
    n_exp = 100_000 * WINDOW_S
    own, through = [], []
    for seed in range(16):
        w = _contact_windows(np.random.default_rng(100 + seed), 40_000, law)
        own.append(exposure_verdict(_judge(1e9), w, n_exp, WINDOW_S)["peaks"]["expected"][2])
        out = exposure_verdict(_judge(1e9), w, n_exp, WINDOW_S, laws={"top": law})
        through.append(out["peaks"]["expected"][2])
        assert out["peaks"]["upper95"][2] >= truth
    assert np.mean(own) < 0.95 * truth  # the acceleration fitted on its own: the under-read
    assert np.mean(through) == pytest.approx(truth, rel=0.03)
    # a law the windows do not follow (the peak of an axis no contact drives) is not used
    w = _contact_windows(np.random.default_rng(7), 40_000, law)
    w["peak"][:, 2] = np.random.default_rng(8).permutation(w["peak"][:, 2])
    plain = exposure_verdict(_judge(1e9), w, n_exp, WINDOW_S)["peaks"]
    lawful = exposure_verdict(_judge(1e9), w, n_exp, WINDOW_S, laws={"top": law})["peaks"]
    assert lawful["expected"][2] == plain["expected"][2] and lawful["upper95"][2] == plain["upper95"][2]


def test_the_record_of_an_unresolved_row_grows_by_four_up_to_the_cap():
    cwv = load_input({**_CWV_Z, "seed": 3, "scale": 1.5}, mass_kg=724)
    ladder = [cwv]
    while (nxt := longer_input(ladder[-1])) is not None:
        ladder.append(nxt)
    assert [i.duration_s for i in ladder] == [60.0, 240.0, AUTO_RECORD_MAX_S]
    assert all(exposure_of(i).basis == "extrapolated" and exposure_of(i).exposure_s == 2400.0 for i in ladder)
    assert all(i.name == cwv.name and i.meta["options"]["seed"] == 3 and i.meta["scale"] == 1.5 for i in ladder)
    assert np.std(ladder[1].accel_m_s2[:, 2]) == pytest.approx(np.std(cwv.accel_m_s2[:, 2]), rel=0.02)  # the same level
    short = load_input({**_CWV_Z, "length_s": 50})
    short.meta["full_duration_per_axis_s"] = 600.0
    assert longer_input(short).duration_s == 200.0 and longer_input(longer_input(short)) is None  # half the test
    assert longer_input(load_input({"standard": "un38.3-t4", "axis": "z"}, mass_kg=724)) is None


def test_an_unresolved_row_is_rerun_on_the_longer_record(standards_design, monkeypatch):
    # 12 × M6-140-10 under CWV z: unresolved from 60 s (its bound crosses the rated travel), so
    # rerun on 240 s: the row is, column for column, the row of the 240-s record
    import yaml

    from batsusp.core.paths import configs_dir
    from batsusp.model.config import parse_config
    from batsusp.model.geometry import layout_points
    from batsusp.sweep import rows as rows_module

    data = yaml.safe_load((configs_dir() / "stacked_standards.yaml").read_text())
    data.pop("sweep"), data.pop("requirements")
    data["isolator"]["points"] = layout_points(data["assembly"], 12)
    design = design_from_config(parse_config(data))
    cwv = load_input({**_CWV_Z, "method": "time", "seed": 1}, mass_kg=724)
    [auto] = evaluate_designs([design], [cwv], step_check=False)
    monkeypatch.setattr(rows_module, "longer_input", lambda inp: None)  # the record alone, as before the ladder
    [record] = evaluate_designs([design], [cwv], step_check=False)
    [longer] = evaluate_designs([design], [longer_input(cwv)], step_check=False)
    assert record["record_s"] == 60.0 and UNRESOLVED in record["reasons"] and not record["feasible"]
    assert auto["record_s"] > 60.0 and auto["duration_basis"] == "extrapolated"
    if auto["record_s"] == 240.0:
        for key, value in longer.items():
            assert auto[key] == value or (isinstance(value, float) and np.isnan(value) and np.isnan(auto[key])), key


# --------------------------------------------------------------------------- exposure: full (streamed)

def _cwv_blocks(seconds, block, fs=5000.0):
    from batsusp.inputs.standards import profile
    from batsusp.inputs.tray import psd_noise_blocks

    p = profile("mil-std-810h-514.8-cwv").psd["z"]
    return p, list(psd_noise_blocks(p.freq_hz, p.psd_g2_hz, int(seconds * fs), fs, 0, block))


def test_the_streamed_record_keeps_the_profile_on_sixth_octave_bands_across_its_joints():
    from scipy import signal

    from batsusp.inputs.tray import psd_at

    fs = 5000.0
    p, blocks = _cwv_blocks(300.0, 2**15, fs)  # 45 joints
    x = np.concatenate(blocks)
    f, pxx = signal.welch(x, fs, nperseg=2**16)
    worst = 0.0
    for fc in 5.0 * 2 ** (np.arange(1, 40) / 6):
        lo, hi = fc * 2 ** (-1 / 12), fc * 2 ** (1 / 12)
        if hi > p.freq_hz[-1]:
            break
        ff = np.linspace(lo, hi, 200)
        ref = np.trapezoid(psd_at(ff, p.freq_hz, p.psd_g2_hz), ff) / (hi - lo)
        worst = max(worst, abs(10 * np.log10(pxx[(f >= lo) & (f < hi)].mean() / ref)))
    assert worst < 1.0
    assert x.std() == pytest.approx(p.grms_g, rel=0.02)


def test_the_streamed_records_increments_at_the_joints_are_distributed_as_elsewhere():
    from scipy import stats

    _, blocks = _cwv_blocks(120.0, 2**11)  # 293 joints
    x = np.concatenate(blocks)
    d = np.diff(x)
    joints = np.cumsum([b.size for b in blocks])[:-1] - 1  # d[j] = x[j + 1] − x[j] crosses the joint after j
    inside = np.setdiff1d(np.arange(d.size), joints)
    assert stats.ks_2samp(d[joints], d[inside]).pvalue > 0.01
    assert d[joints].std() == pytest.approx(d[inside].std(), rel=0.15)
    # the same record whatever the block length (one noise stream, one convolution)
    np.testing.assert_allclose(np.concatenate(_cwv_blocks(120.0, 2**16)[1]), x, rtol=0, atol=1e-12)


def test_the_same_samples_in_one_block_or_many_give_bit_identical_runs(standards_design):
    from batsusp.sweep.batch import stream_batch

    inp = load_input({**_CWV_Z, "length_s": 2, "method": "time"}, mass_kg=724)
    batch = make_batch([standards_design, dataclasses.replace(standards_design, substeps=2)], ["vibration"] * 2)
    whole = run_batch(batch, inp)
    cuts = [0, 1, 2, 777, 4000, 4001, inp.n]  # blocks of 1 sample, odd lengths, the last one long
    parts = stream_batch(batch, (inp.accel_m_s2[a:b] for a, b in zip(cuts, cuts[1:])), inp.sample_rate_hz)
    assert whole.metrics.tobytes() == parts.metrics.tobytes()
    for name in ("srs_peak_g", "pen_max_m", "state"):
        assert getattr(whole, name).tobytes() == getattr(parts, name).tobytes(), name
    assert whole.metrics["stop_touched"].all()


def test_exposure_full_runs_the_whole_test_and_is_refused_where_it_means_nothing(standards_design):
    from batsusp.core.errors import ConfigError

    inp = load_input({"standard": "gb38031-2025-random", "axis": "z", "exposure": "full", "length_s": 20}, mass_kg=724)
    inp.meta["full_duration_per_axis_s"] = 40.0  # a short "test" keeps this fast: the rule, not the hours
    assert exposure_of(inp).streamed and inp.meta["method"] == "time"
    [row] = evaluate_designs([standards_design], [inp], step_check=False)
    assert row["duration_basis"] == "full" and row["record_s"] == row["exposure_s"] == 40.0
    assert row["max_iso_comp_frac_record"] == row["max_iso_comp_frac"] == row["max_iso_comp_frac_upper95"]
    with pytest.raises(ConfigError, match=r"inputs\[\]\.exposure: full needs a named random standard"):
        load_input({"standard": "un38.3-t4", "axis": "z", "exposure": "full"}, mass_kg=724)
    with pytest.raises(ConfigError, match="cannot go with method: frequency"):
        load_input({**_CWV_Z, "exposure": "extrapolate", "method": "frequency"}, mass_kg=724)
    with pytest.raises(ConfigError, match="allowed: full, extrapolate, auto"):
        load_input({**_CWV_Z, "exposure": "whole"}, mass_kg=724)


# --------------------------------------------------------------------------- the step check on stretches

def test_the_stretch_check_refuses_on_the_shipped_shocks_exactly_what_the_whole_record_check_refuses(monkeypatch):
    """The stretches (docs/long_tests.md) applied to the shipped shock records, which are short
    enough to be checked whole: the stiff-stop designs of tests/test_verdicts.py at substeps auto
    and 1 (some converge, some do not) are refused by both checks alike."""
    from test_verdicts import STIFF, stacked_e_with_linear_stops

    from batsusp.sweep import rows as sweep_rows

    designs = [stacked_e_with_linear_stops(k, substeps=s) for k in STIFF[:-1] for s in ("auto", 1)]
    inputs = [load_input("severe_shock"), load_input("typical_shock")]
    whole = evaluate_designs(designs, inputs)
    monkeypatch.setattr(sweep_rows, "STRETCH_MIN_RECORD_S", 0.0)
    stretched = evaluate_designs(designs, inputs)
    refused = [("not converged in the step" in r["reasons"]) for r in whole]
    assert any(refused) and not all(refused)
    assert [("not converged in the step" in r["reasons"]) for r in stretched] == refused
    assert [r["feasible"] for r in stretched] == [r["feasible"] for r in whole]


def test_simulate_checks_a_long_record_on_the_stretches_the_sweep_reruns(standards_design):
    inp = load_input({**_CWV_Z, "length_s": 12, "method": "time", "seed": 4}, mass_kg=724)
    inp.meta["full_duration_per_axis_s"] = 12.0  # judged on the record, so that it can be feasible and checked
    light = dataclasses.replace(standards_design, bumps={g: dataclasses.replace(b, engage_frac=0.35)
                                                         for g, b in standards_design.bumps.items()})
    [row] = evaluate_designs([light], [inp])
    s = summarize(simulate(light, inp))
    assert row["stop_touched"] and row["feasible"] == s["feasible"]
    assert not np.isnan(row["step_check_diff"])
    assert s["step_check_diff"] == pytest.approx(row["step_check_diff"], rel=1e-6, abs=1e-9)


def test_simulate_streams_the_whole_test_to_parquet_row_groups_and_judges_it_as_the_sweep(standards_design, tmp_path,
                                                                                           monkeypatch):
    import pyarrow.parquet as pq

    from batsusp.analysis import simulation

    monkeypatch.setattr(simulation, "_STREAM_BLOCK", 2**14)
    inp = load_input({**_CWV_Z, "exposure": "full", "length_s": 2}, mass_kg=724)
    inp.meta["full_duration_per_axis_s"] = 20.0  # 100 000 samples at 5 kHz: seven blocks
    res = simulate(standards_design, inp, history_path=tmp_path / "timeseries.parquet", decimate=3)
    s = simulation.write_outputs(res, tmp_path, decimate=3, step_check=False)
    meta = pq.ParquetFile(tmp_path / "timeseries.parquet").metadata
    assert meta.num_row_groups == 7 and meta.num_rows == -(-100_000 // 3)
    t = pq.read_table(tmp_path / "timeseries.parquet", columns=["t_s"])["t_s"].to_numpy()
    np.testing.assert_allclose(np.diff(t), 3 / inp.sample_rate_hz, rtol=1e-9)
    assert s["duration_basis"] == "full" and s["record_s"] == 20.0 and res.full["n"] == 100_000
    [row] = evaluate_designs([standards_design], [inp], step_check=False)
    for mode in ("comp", "tension"):
        assert s["max_iso_frac"][mode] == pytest.approx(row[f"max_iso_{mode}_frac"], rel=1e-9)
    assert s["min_clearance_in"]["bottom"] == pytest.approx(row["min_clearance_bottom_in"], rel=1e-9)
    assert s["feasible"] == row["feasible"]
