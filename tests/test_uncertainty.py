"""Feasibility under tolerances (issue 13 §1): p_feasible at 50 % and 99 % of the travel,
tolerance 0 is the nominal verdict, draws are reproducible and independent of the chunking."""

import json

import numpy as np
import pandas as pd
import pytest
import yaml

from batsusp.analysis.simulation import simulate, summarize
from batsusp.analysis.uncertainty import PARAMS, default_tolerances, perturbed_design
from batsusp.core.units import G_M_S2
from batsusp.inputs.records import TrayInput
from batsusp.model.config import UncertaintyConfig
from batsusp.sweep import run_sweep
from batsusp.sweep.robust import ROBUST_COLUMNS, robust_summary, sample_designs

from conftest import TESTS, make_design

FS = 2000.0
#: only the isolator stiffness is uncertain (±10 % per mode)
STIFFNESS_10 = {"k_shear": 0.1, "k_roll": 0.1, "k_comp": 0.1, "k_tension": 0.1, "zeta": 0.0, "travel": 0.0,
                "silicone_pressure": 0.0}


def _z_pulse(peak_g, duration_s=0.3, length_s=0.5):
    """A slow upward (−Z, tray axes Z down) half-sine of 3 periods of the vertical mode: the
    isolators compress as it follows the pulse, with little rebound into tension."""
    t = np.arange(int(length_s * FS)) / FS
    u = np.zeros((t.size, 3))
    u[:, 2] = np.where(t < duration_s, -peak_g * G_M_S2 * np.sin(np.pi * t / duration_s), 0.0)
    return TrayInput("z-pulse", u, FS, "shock")


def _pulse_reaching(design, comp_frac):
    """The Z half-sine under which ``design`` uses ``comp_frac`` of its compression travel (bisection)."""
    lo, hi = 0.5, 60.0
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        frac = summarize(simulate(design, _z_pulse(mid)))["max_iso_frac"]["comp"]
        lo, hi = (mid, hi) if frac < comp_frac else (lo, mid)
    inp = _z_pulse(lo)
    assert abs(summarize(simulate(design, inp))["max_iso_frac"]["comp"] - comp_frac) < 1e-3
    return inp


@pytest.fixture(scope="module")
def bare():
    return make_design("stacked_E.yaml", drop=("bump_stops",))


def test_half_the_travel_is_feasible_under_every_draw(bare):
    inp = _pulse_reaching(bare, 0.50)
    out = robust_summary(bare, [inp], UncertaintyConfig(samples=32, seed=3, tolerance=STIFFNESS_10))["inputs"][0]
    assert out["feasible"] and out["p_feasible"] == 1.0 and out["feasible_robust"]
    assert 0.5 < out["worst_iso_comp_frac"] < 0.6  # ±10 % stiffness: ~±5 % deflection
    assert out["fragile_to"] is None


def test_99_percent_of_the_travel_fails_under_10_percent_stiffness(bare):
    inp = _pulse_reaching(bare, 0.99)
    out = robust_summary(bare, [inp], UncertaintyConfig(samples=32, seed=3, tolerance=STIFFNESS_10))["inputs"][0]
    assert out["feasible"]  # nominally
    assert out["p_feasible"] < 0.8 and not out["feasible_robust"]
    assert out["worst_iso_comp_frac"] > 1.0
    assert out["fragile_to"] == "k_comp"


def test_draws_are_a_latin_hypercube_within_the_tolerances(bare):
    unc = UncertaintyConfig(samples=16, seed=5)
    samples, z, tol = sample_designs(bare, unc, ("shock",))
    assert z.shape == (16, len(PARAMS)) and (np.abs(z) <= 1).all()
    # Latin hypercube: each column has exactly one point in each of the 16 strata
    for j in range(len(PARAMS)):
        assert sorted(np.floor((z[:, j] + 1) / 2 * 16).astype(int)) == list(range(16))
    iso0 = bare.isolator.values
    ratio = np.array([s.isolator.values["ks_comp_n_m"] / iso0["ks_comp_n_m"] for s in samples])
    assert np.allclose(ratio, 1 + tol["k_comp"] * z[:, PARAMS.index("k_comp")])
    assert tol["k_comp"] == 0.10 and tol["k_shear"] == 0.30  # thesis vs estimate (M6-140-10)
    assert tol["travel"] == {"shear": 0.3, "roll": 0.3, "comp": 0.1, "tension": 0.3}


def test_travel_draw_keeps_the_engage_gap():
    d = make_design("stacked_E.yaml")
    p = perturbed_design(d, travel_scale=0.8)
    for g in d.bumps:
        assert p.engage_m(g) == pytest.approx(d.engage_m(g), rel=1e-12)
    assert np.allclose(p.travel_m(), 0.8 * d.travel_m())
    assert d.travel_m()[2] == d.isolator.values["max_comp_m"]  # the original is untouched
    # the static rules keep the catalogue values: a longer tension travel does not break Eq 7-1
    from batsusp.model.feasibility import static_rules

    assert static_rules(perturbed_design(d, travel_scale=1.3)) == static_rules(d)
    assert static_rules(perturbed_design(d, travel_scale=0.7)) == static_rules(d)
    # a solid pad's curve is an estimate (neo-Hookean), a foam's is the thesis' Table 3-1
    assert default_tolerances(d)["silicone_pressure"] == {"HT-1250": 0.3, "BF-1000": 0.1}


# --------------------------------------------------------------------------- in the sweep

def _config(tmp_path, name, uncertainty):
    data = yaml.safe_load((TESTS / "data" / "sweep_small.yaml").read_text())
    data["sweep"] = {"isolator.part": ["M6-130-10"], "isolator.count": "auto", "bump_stops.x.sheets": [1, 3],
                     "bump_stops.bottom.engage_frac": [0.02, 0.5]}
    data["uncertainty"] = uncertainty
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(data))
    return path


def _rows(out):
    return pd.read_parquet(out).sort_values(["design_id", "input"]).reset_index(drop=True)


def test_tolerance_zero_is_the_nominal_verdict(tmp_path):
    zero = {k: 0.0 for k in STIFFNESS_10}
    run_sweep(_config(tmp_path, "zero", {"samples": 3, "tolerance": zero}), tmp_path / "o", chunk_size=4)
    df = _rows(tmp_path / "o")
    assert df["feasible"].any() and not df["feasible"].all()  # both verdicts are tested
    assert (df["p_feasible"] == df["feasible"].astype(float)).all()
    assert (df["feasible_robust"] == df["feasible"]).all()
    # the samples of a design the nominal run refused stop at their failure (shocks): their
    # extremes are the nominal run's up to there, the others' the nominal run's whole record
    cut = df["samples_cut"] > 0
    assert cut.any() and not df.loc[cut, "feasible"].any() and (df.loc[cut, "input_kind"] == "shock").all()
    assert (df.loc[cut, "samples_cut"] == df.loc[cut, "samples_used"]).all()
    whole, part = df[~cut], df[cut]
    for m in ("shear", "roll", "comp", "tension"):
        assert np.array_equal(whole[f"worst_iso_{m}_frac"], whole[f"max_iso_{m}_frac"])
        assert (part[f"worst_iso_{m}_frac"] <= part[f"max_iso_{m}_frac"]).all()
    for g in ("x", "y", "top", "bottom"):
        assert np.array_equal(whole[f"worst_clearance_{g}_in"], whole[f"min_clearance_{g}_in"])
        assert np.array_equal(whole[f"worst_bump_strain_{g}"], whole[f"max_bump_strain_{g}"], equal_nan=True)
        assert (part[f"worst_clearance_{g}_in"] >= part[f"min_clearance_{g}_in"]).all()
        assert not (part[f"worst_bump_strain_{g}"] > part[f"max_bump_strain_{g}"]).any()
    assert df["fragile_to"].isna().all()


@pytest.fixture(scope="module")
def robust_runs(tmp_path_factory):
    tmp = tmp_path_factory.mktemp("robust")
    unc = {"samples": 6, "seed": 11, "p_required": 0.8}
    run_sweep(_config(tmp, "a", unc), tmp / "a", chunk_size=2, workers=1)
    run_sweep(_config(tmp, "b", unc), tmp / "b", chunk_size=5, workers=2)
    run_sweep(_config(tmp, "c", {**unc, "seed": 12}), tmp / "c", chunk_size=5, workers=2)
    return _rows(tmp / "a"), _rows(tmp / "b"), _rows(tmp / "c")


def test_same_seed_same_rows_whatever_the_workers_and_chunks(robust_runs):
    a, b, c = robust_runs
    assert set(ROBUST_COLUMNS) <= set(a.columns)
    cols = [c for c in a.columns if not isinstance(a[c].iloc[0], np.ndarray)]
    pd.testing.assert_frame_equal(a[cols], b[cols])
    assert not np.array_equal(a["worst_iso_comp_frac"], c["worst_iso_comp_frac"])  # another seed, other draws


def test_robust_columns_bound_the_nominal(robust_runs):
    a, _, _ = robust_runs
    assert ((a["p_feasible"] >= 0) & (a["p_feasible"] <= 1)).all()
    assert (a["feasible_robust"] == (a["p_feasible"] >= 0.8)).all()
    assert (a["p_feasible_all_inputs"] <= a.groupby("design_id")["p_feasible"].transform("min") + 1e-12).all()
    # the worst margins are the worst over the samples: the infeasible share matches them
    bad = a["worst_iso_comp_frac"] >= 1.0
    assert (a.loc[bad, "p_feasible"] < 1.0).all()
    tol = json.loads(a["tolerances"].iloc[0])
    assert tol["k_comp"] == 0.10 and tol["zeta"] == 0.30
    frag = a["fragile_to"].dropna()
    assert set(frag) <= set(PARAMS)


def test_optimize_robust_picks_a_robustly_feasible_design():
    """The flow chart's nominal pick under a short 25 g pulse is feasible in only 15 of 16
    tolerance samples; the robust pick (same silicone area) in all of them."""
    from batsusp.inputs.records import generate
    from batsusp.model.space import silicone_area_in2
    from batsusp.sweep.robust import robust_columns
    from batsusp.tools import optimize

    design = optimize.with_bumps(make_design("stacked_E.yaml"), {})
    pulse = generate({"type": "half_sine", "axis": "xyz", "peak_g": 25, "duration_ms": 6, "length_s": 0.3,
                      "sample_rate_hz": 2000, "kind": "shock", "name": "pulse"})
    mats = [m for m in optimize.materials_soft_to_hard() if m.name in ("HT-1250", "HT-1260")]
    engage = {g: 0.5 for g in optimize.DIRECTIONS}
    unc = UncertaintyConfig(samples=16, seed=1, tolerance={**{k: 0.1 for k in STIFFNESS_10}, "travel": 0.0})
    nominal = optimize.flow_chart(design, [pulse], engage, mats, (12.0, 18.0))
    robust = optimize.flow_chart(design, [pulse], engage, mats, (12.0, 18.0), robust=unc)
    p_nominal = robust_columns([nominal.design], [pulse], unc)[0]["p_feasible"]
    assert nominal.rows["pulse"]["feasible"] and p_nominal < unc.p_required
    row = robust.rows["pulse"]
    assert row["feasible"] and row["feasible_robust"] and row["p_feasible"] >= unc.p_required
    assert silicone_area_in2(robust.design) >= silicone_area_in2(nominal.design)


def test_simulate_with_uncertainty_prints_and_writes_the_robust_verdict(tmp_path):
    from click.testing import CliRunner

    from batsusp.cli import main

    from conftest import config_dict

    data = config_dict("stacked_E.yaml")
    data["inputs"] = [{"type": "half_sine", "axis": "z", "peak_g": 10, "duration_ms": 11, "length_s": 0.3,
                       "sample_rate_hz": 2000, "name": "pulse"}]
    data["uncertainty"] = {"samples": 4, "seed": 2}
    cfg = tmp_path / "e.yaml"
    cfg.write_text(yaml.safe_dump(data))
    res = CliRunner().invoke(main, ["simulate", str(cfg), "--out", str(tmp_path / "out")])
    assert res.exit_code == 0, res.output
    assert "Feasibility under tolerances (4 Latin hypercube samples, seed 2" in res.output
    assert "p_feasible" in res.output and "worst isolator travel" in res.output
    saved = json.loads((tmp_path / "out" / "robustness.json").read_text())
    assert saved["inputs"][0]["input"] == "pulse" and 0 <= saved["inputs"][0]["p_feasible"] <= 1


def test_summary_ranks_by_robustness(robust_runs):
    from batsusp.sweep import summary_table
    from batsusp.sweep.summary import robust_ranking

    a, _, _ = robust_runs
    text = summary_table(a)
    assert "designs by robustness (up to 6 tolerance samples each, until decided" in text
    assert text.splitlines()[0].split() == ["input", "designs", "feasible", "robust"]
    ranked = [r["p_feasible_all_inputs"] for r in robust_ranking(a, n=50).rows]
    assert ranked == sorted(ranked, reverse=True)
    assert ranked[0] == a["p_feasible_all_inputs"].max()


# --------------------------------------------------------------------------- sequential sampling (issue 18)

def test_clopper_pearson_bounds_are_the_binomial_tails():
    """Each bound is where the binomial tail of the observed count is α/2 (the interval's
    definition, checked against scipy.stats.binom, not the beta quantiles it is computed by)."""
    from scipy.stats import binom

    from batsusp.analysis.uncertainty import clopper_pearson

    for s, n, conf in ((0, 2, 0.95), (3, 7, 0.95), (7, 7, 0.9), (12, 32, 0.99), (31, 32, 0.95)):
        lo, hi = clopper_pearson(s, n, conf)
        a = (1 - conf) / 2
        assert lo <= s / n <= hi
        assert (lo == 0.0) if s == 0 else binom.sf(s - 1, n, lo) == pytest.approx(a, rel=1e-9)
        assert (hi == 1.0) if s == n else binom.cdf(s, n, hi) == pytest.approx(a, rel=1e-9)
    assert clopper_pearson(3, 7, 1.0) == (0.0, 1.0)


@pytest.fixture(scope="module")
def near_the_line(bare):
    """One design under pulses that use 85 %..120 % of its compression travel: under ±10 %
    stiffness its p_feasible runs from 1 through p_required = 0.6 to 0 (~ (1 − 10·(f − 1)) / 2 for
    a pulse reaching f), so rows lie on both sides of p_required and next to it; and every
    sample's own verdict, by the same draws run in full."""
    from batsusp.sweep import evaluate_designs

    inputs = []
    for f in (0.85, 0.93, 0.96, 0.98, 1.0, 1.02, 1.06, 1.2):
        inp = _pulse_reaching(bare, f)
        inputs.append(TrayInput(f"reach-{f:g}", inp.accel_m_s2, inp.sample_rate_hz, "shock"))
    unc = dict(samples=32, seed=3, tolerance=STIFFNESS_10, p_required=0.6)
    samples, _, _ = sample_designs(bare, UncertaintyConfig(**unc), ("shock",))
    per_sample = evaluate_designs(samples, inputs)
    return inputs, unc, [per_sample[k * 32:(k + 1) * 32] for k in range(len(inputs))]


def test_sequential_sampling_decides_as_full_sampling_does(bare, near_the_line):
    """``feasible_robust`` of the sequential rule equals full sampling's on every row, both at
    the default 95 % interval and with confidence 1. What the rule guarantees: with confidence 1
    a design stops only when the samples left cannot change the verdict, so equality holds for
    every space; at 95 % an interval can stop a design whose remaining samples would have moved
    it across p_required (the chance at each look is within 5 %), so equality here is a
    property of this space and seed, and the test pins it. What it always holds: the draws are
    the same, in the same order, so a stopped row is the full row's first ``samples_used``
    samples (its p_feasible and worst margins are theirs) and the rule stopped at its first
    decided look."""
    from batsusp.analysis.uncertainty import decided
    from batsusp.sweep.robust import robust_columns

    inputs, unc, per_sample = near_the_line
    full = robust_columns([bare], inputs, UncertaintyConfig(**unc, batch=32))
    ok = [np.array([r["feasible"] for r in rows]) for rows in per_sample]
    p_full = np.array([c["p_feasible"] for c in full])
    assert [c["samples_used"] for c in full] == [32] * len(inputs)
    assert np.array_equal(p_full, [o.mean() for o in ok])
    assert (p_full >= 0.6).sum() >= 3 and (p_full < 0.6).sum() >= 3  # both sides of p_required
    assert (np.abs(p_full - 0.6) <= 0.1).sum() >= 2  # and next to it
    for confidence in (0.95, 1.0):
        seq = robust_columns([bare], inputs, UncertaintyConfig(**unc, confidence=confidence))
        assert [c["feasible_robust"] for c in seq] == [c["feasible_robust"] for c in full]
        used = np.array([c["samples_used"] for c in seq])
        assert used.sum() < 0.75 * 32 * len(inputs) and used.max() == 32  # it skips, and not everywhere
        for c, o, rows in zip(seq, ok, per_sample):
            n = c["samples_used"]
            assert n % 2 == 0 or n == 32  # rounds of unc.batch = 2
            assert c["p_feasible"] == o[:n].mean()
            assert c["p_feasible_lo"] <= c["p_feasible"] <= c["p_feasible_hi"]
            assert c["worst_iso_comp_frac"] == max(r["max_iso_comp_frac"] for r in rows[:n])
            assert decided(int(o[:n].sum()), n, 32, 0.6, confidence)
            assert not any(decided(int(o[:k].sum()), k, 32, 0.6, confidence) for k in range(2, n, 2))


def test_samples_cut_at_their_failure_decide_as_whole_records_do(bare, near_the_line):
    """The screen (``nominal`` False: every sample of the design stops at the look after it
    fails) against every sample run over its whole record (``near_the_line``'s brute force):
    ``feasible_robust``, ``p_feasible`` and ``samples_used`` are those of the whole records,
    at 95 % and with confidence 1, and every sample the screen cut had failed; a cut sample's
    extremes stop at its cut, so ``worst_*`` may only be smaller (and equal where none was cut)."""
    from batsusp.sweep.robust import robust_columns

    inputs, unc, per_sample = near_the_line
    ok = [np.array([r["feasible"] for r in rows]) for rows in per_sample]
    stop_all = [False] * len(inputs)
    full = robust_columns([bare], inputs, UncertaintyConfig(**unc, batch=32), nominal=stop_all)
    assert [c["p_feasible"] for c in full] == [o.mean() for o in ok]
    assert sum(c["samples_cut"] for c in full) > 0.25 * 32 * len(inputs)
    for confidence in (0.95, 1.0):
        cfg = UncertaintyConfig(**unc, confidence=confidence)
        whole = robust_columns([bare], inputs, cfg)
        cut = robust_columns([bare], inputs, cfg, nominal=stop_all)
        assert [c["feasible_robust"] for c in cut] == [c["feasible_robust"] for c in full]
        assert sum(c["samples_cut"] for c in cut) > 0 and sum(c["samples_cut"] for c in whole) == 0
        for c, w, o, rows in zip(cut, whole, ok, per_sample):
            n = c["samples_used"]
            assert n == w["samples_used"] and c["p_feasible"] == w["p_feasible"] == o[:n].mean()
            assert c["samples_cut"] <= n - o[:n].sum()  # only failed samples are cut
            assert w["worst_iso_comp_frac"] == max(r["max_iso_comp_frac"] for r in rows[:n])
            assert c["worst_iso_comp_frac"] <= w["worst_iso_comp_frac"]
            if c["samples_cut"] == 0:
                assert c["worst_iso_comp_frac"] == w["worst_iso_comp_frac"]


def test_screen_stops_only_samples_that_fail_over_the_whole_record(bare, near_the_line):
    """:func:`batsusp.sweep.robust._screen` of each input's 32 samples: each sample it stops is
    infeasible over its whole record (``evaluate_designs``), stopped at a look before the
    record's end, with extremes no larger than the whole record's; under the pulse that fails
    every sample (120 % of the travel, at its peak, well before the last look) it stops all."""
    from batsusp.sweep.robust import _screen

    inputs, unc, per_sample = near_the_line
    samples, _, _ = sample_designs(bare, UncertaintyConfig(**unc), ("shock",))
    stopped_total = 0
    for inp, rows in zip(inputs, per_sample):
        stopped = _screen(samples, inp)
        stopped_total += len(stopped)
        for j, r in stopped.items():
            assert not rows[j]["feasible"] and not r["feasible"]
            assert 0 < r["cut_at_s"] < inp.duration_s
            assert r["max_iso_comp_frac"] <= rows[j]["max_iso_comp_frac"]
            assert r["peak_accel_z_g"] <= rows[j]["peak_accel_z_g"]
        if not any(r["feasible"] for r in rows):
            assert len(stopped) == 32
    assert stopped_total > 0.25 * 32 * len(inputs)
