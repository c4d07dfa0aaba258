"""Requirements (the config's ``requirements:`` block) and the method of a vibration input.

A failed requirement is a reason naming it with its margin; removing it gives back the verdict
it had before, exactly; margins against independent numbers (the stops' area by hand, the SRS
by :func:`batsusp.analysis.signals.srs`, the response RMS by :func:`batsusp.analysis.random_vibration.random_response`).
"""

import dataclasses
import doctest

import numpy as np
import pytest

from batsusp.analysis import frequency, random_vibration, signals as analysis, sine
from batsusp.analysis.simulation import simulate, summarize
from batsusp.core.errors import ConfigError
from batsusp.inputs.records import load_input
from batsusp.model import requirements
from batsusp.model.config import RequirementsConfig
from batsusp.model.requirements import Requirements

from conftest import make_design

PULSE = {"type": "half_sine", "axis": "z", "peak_g": 10, "duration_ms": 6, "length_s": 0.3, "name": "pulse"}
#: flat 5–200 Hz on z, 0.24 grms: Design E stays linear under it (its D_static is only 1.6 mm)
RANDOM = {"type": "random", "axis": "z", "freq_hz": [5, 200], "psd_g2_hz": [3e-4, 3e-4], "length_s": 20,
          "seed": 3, "name": "flat"}
VOLATILE = ("elapsed_s",)


def _reqs(**blocks):
    return Requirements.from_config(RequirementsConfig.model_validate(blocks))


def _summary(design, spec):
    return summarize(simulate(design, load_input(spec, mass_kg=design.mass_kg)))


def _without(summary, *keys):
    return {k: v for k, v in summary.items() if k not in (*VOLATILE, *keys)}


def test_a_failed_requirement_is_a_reason_with_its_margin_and_removing_it_restores_the_verdict():
    bare = make_design(drop=("bump_stops",))
    before = _summary(bare, PULSE)
    assert "meets_requirements" not in before
    peak = before["peak_accel_g"]["z"]
    strict = dataclasses.replace(bare, requirements=_reqs(max_accel_g={"z": 0.5 * peak}, max_silicone_area_in2=10))
    s = _summary(strict, PULSE)
    assert not s["feasible"] and not s["meets_requirements"]
    assert s["requirement_margins"]["margin_max_accel_z_g"] == pytest.approx(-0.5 * peak, rel=1e-12)
    assert s["requirement_margins"]["margin_max_silicone_area_in2"] == 10  # no stops: 0 in²
    (reason,) = [r for r in s["reasons"] if r.startswith("requirement")]
    assert "max_accel_g.z" in reason and f"{-0.5 * peak:.3g}" in reason
    assert s["reasons"][:-1] == before["reasons"]  # the requirement adds its reason, nothing else moves
    # removed again: the verdict it had, key for key
    assert _without(_summary(dataclasses.replace(strict, requirements=None), PULSE)) == _without(before)
    # held with room to spare: the same verdict plus the margins
    loose = dataclasses.replace(bare, requirements=_reqs(max_accel_g={"z": 2 * peak}))
    s = _summary(loose, PULSE)
    assert s["meets_requirements"] and _without(s, "meets_requirements", "requirement_margins") == _without(before)


def test_silicone_area_of_design_e_against_the_issue_limit():
    """Table 7-2 stops, 12 in² per point: x 3 points on front and back, y 2 points on right and left,
    top 4, bottom 4: 72 + 48 + 48 + 48 = 216 in² > 200 in²."""
    e = make_design()
    s = _summary(dataclasses.replace(e, requirements=_reqs(max_silicone_area_in2=200)), PULSE)
    assert s["requirement_margins"]["margin_max_silicone_area_in2"] == pytest.approx(200 - 216)
    assert any("max_silicone_area_in2" in r and "216 in²" in r for r in s["reasons"])


def test_srs_limit_is_judged_log_log_on_the_sweep_grid():
    bare = make_design(drop=("bump_stops",))
    d = dataclasses.replace(bare, requirements=_reqs(srs_limit_g={"freqs_hz": [5, 50, 200], "z": [2, 30, 30]}))
    res = simulate(d, load_input(PULSE))
    s = summarize(res)
    f = analysis.srs_freqs(1, 200, 12)
    srs_z = analysis.srs(res.accel_body_m_s2[:, 2] / 9.81, res.input.sample_rate_hz, f, q=10.0)
    inside = (f >= 5) & (f <= 200)
    limit = np.where(f[inside] <= 50, 2 * (f[inside] / 5) ** np.log10(15), 30.0)  # straight lines on log-log
    assert s["requirement_margins"]["margin_srs_z_g"] == pytest.approx((limit - srs_z[inside]).min(), rel=1e-9)
    assert np.isnan(requirements.srs_margin(f, srs_z, [1000, 2000], [1, 1])).all()  # no SRS line in the band


def test_isolation_and_rms_limits_under_random_vibration_by_method():
    bare = make_design(drop=("bump_stops",))
    d = dataclasses.replace(bare, requirements=_reqs(min_isolation_db={"at_hz": 35, "y": 3, "z": 200},
                                                     max_response_grms={"z": 0.01}))
    freq = _summary(d, {**RANDOM, "method": "frequency"})
    time = _summary(d, {**RANDOM, "method": "time"})
    auto = _summary(d, RANDOM)
    assert freq["method"] == "frequency" and time["method"] == "time"
    assert freq["linear_valid"] and auto["method"] == "frequency"
    spectrum = frequency.input_spectrum(load_input(RANDOM))
    direct = random_vibration.random_response(d, spectrum.freq_hz, spectrum.level, spectrum.duration_s)
    assert freq["response_grms"]["z"] == pytest.approx(direct["response_grms_z"][0], rel=1e-12)
    assert freq["expected_peak_accel_g"]["z"] == pytest.approx(direct["expected_peak_accel_z_g"][0], rel=1e-12)
    assert time["response_grms"]["z"] == pytest.approx(freq["response_grms"]["z"], rel=0.05)  # a 20-s record
    for s in (freq, time):
        m = s["requirement_margins"]
        assert np.isnan(m["margin_min_isolation_y_db"])  # y is not excited: not judged
        assert m["margin_max_response_grms_z_g"] == pytest.approx(0.01 - s["response_grms"]["z"])
        assert m["margin_min_isolation_z_db"] < 0 and not s["feasible"]
        assert sum(r.startswith("requirement") for r in s["reasons"]) == 2
    # the time method's isolation is the summary's own 35 Hz figure
    assert time["requirement_margins"]["margin_min_isolation_z_db"] == pytest.approx(-time["isolation_35hz_db"]["z"] - 200)


def test_frequency_method_refuses_a_shock_naming_the_key():
    with pytest.raises(ConfigError, match=r"inputs\[1\]\.method: .*time, auto"):
        load_input({**PULSE, "method": "frequency"}, key="inputs[1]")
    assert load_input({**PULSE, "method": "time"}).meta["method"] == "time"


def test_docstring_examples():
    assert doctest.testmod(requirements).failed == 0


def test_sweep_rows_carry_method_margins_and_the_same_verdict_as_simulate():
    from batsusp.sweep import evaluate_designs, rows_to_table

    bare = make_design(drop=("bump_stops",))
    d = dataclasses.replace(bare, requirements=_reqs(max_accel_g={"z": 1.0}, max_response_grms={"z": 0.5},
                                                     max_silicone_area_in2=100))
    inputs = [load_input({**RANDOM, "method": m, "name": f"flat-{m}"}) for m in ("frequency", "time", "auto")]
    inputs += [load_input({**RANDOM, "psd_g2_hz": [3e-3, 3e-3], "name": "loud"}), load_input(PULSE)]
    rows = {r["input"]: r for r in evaluate_designs([d], inputs)}
    freq, time, auto, loud, pulse = (rows[i.name] for i in inputs)
    assert (freq["method"], time["method"], auto["method"], loud["method"], pulse["method"]) == \
        ("frequency", "time", "frequency", "time", "time")
    assert freq["linear_valid"] and auto["linear_valid"] and loud["linear_valid"] is False
    assert time["linear_valid"] is None and pulse["linear_valid"] is None  # never asked
    assert time["response_grms_z"] == pytest.approx(freq["response_grms_z"], rel=0.05)
    for r in rows.values():
        assert r["margin_max_silicone_area_in2"] == 100 and "meets_requirements" in r
    assert pulse["margin_max_accel_z_g"] == pytest.approx(1.0 - pulse["peak_accel_z_g"])
    assert np.isnan(freq["margin_max_accel_z_g"])  # a shock limit: not judged under vibration
    assert freq["margin_max_response_grms_z_g"] == pytest.approx(0.5 - freq["response_grms_z"])
    assert loud["margin_max_response_grms_z_g"] < 0 and not loud["feasible"]
    assert "requirement max_response_grms.z" in loud["reasons"]
    # one verdict: the sweep's row and simulate's summary agree, method by method
    for inp in (inputs[0], inputs[3], inputs[4]):
        s = summarize(simulate(d, inp))
        assert s["method"] == rows[inp.name]["method"] and s["feasible"] == rows[inp.name]["feasible"]
        assert s["requirement_margins"]["margin_max_response_grms_z_g"] == pytest.approx(
            rows[inp.name]["margin_max_response_grms_z_g"], rel=1e-6, nan_ok=True)
    table = rows_to_table(list(rows.values()), {})  # frequency and time rows in one Parquet schema
    assert table.num_rows == 5 and "margin_max_accel_z_g" in table.column_names


def test_a_fast_t3_sweep_reaches_the_steady_state_the_frequency_method_gives():
    """UN 38.3 T.3 at 1.5 min per cycle (configs/stacked_standards.yaml) on Design E without stops,
    scaled into the linear regime: the record's peak is 97 % of the steady-state amplitude."""
    d = make_design(drop=("bump_stops",))
    inp = load_input({"standard": "un38.3-t3", "axis": "z", "sweep_minutes": 1.5, "scale": 0.01}, mass_kg=724)
    s = summarize(simulate(d, inp))
    assert s["method"] == "frequency"  # the verdict's peaks are the frequency method's; the record's are kept beside
    peak = s["peak_accel_g_record"]["z"]
    sp = frequency.input_spectrum(inp)
    steady = sine.sine_response(d, sp.freq_hz, sp.level)["max_accel_amplitude_z_g"][0]
    assert 0.95 < peak / steady < 1.0


def test_the_design_to_a_standard_table_and_figure():
    """The figure of docs/designing.md: Table 7-1's six designs under GB 38031 random z; each one's heave mode
    (the z-dominated mode of batsusp.analysis.signals.modes) lies in the 10–15 Hz plateau."""
    from batsusp.analysis.standards_plots import plot_standard_response, standard_response_table

    table, arrays = standard_response_table("stacked", "gb38031-2025-random", "z")
    assert list(table["design"]) == list("ABCDEF")
    assert table["mode_in_plateau"].all() and (table["mode_direction"] == "z").all()
    assert arrays["plateau_hz"] == (10.0, 15.0)
    e = table.set_index("design").loc["E"]
    direct = random_vibration.random_response(make_design(), arrays["freq_hz"], arrays["spectrum"].level, 12 * 3600.0)
    assert e["response_grms"] == pytest.approx(direct["response_grms_z"][0], rel=1e-9)
    assert e["isolator compression / rated travel"] == pytest.approx(direct["iso_comp_expected_peak_frac"][0], rel=1e-9)
    fig = plot_standard_response(table, arrays, max_response_grms=1.0)
    assert len(fig.axes) == 2
    import matplotlib.pyplot as plt

    plt.close(fig)


def test_flow_chart_honours_a_peak_acceleration_requirement():
    """optimize-bumpstop's flow chart: a limit above the free pick's peak keeps that pick; one just
    below it makes the search go on to a design that meets it (more silicone); one no option can
    meet ends with a reason naming the requirement."""
    import dataclasses

    from batsusp.inputs.records import load_input
    from batsusp.model.config import load_config
    from batsusp.model.design import design_from_config
    from batsusp.model.requirements import Requirements
    from batsusp.tools.optimize import flow_chart, with_bumps

    bare = with_bumps(design_from_config(load_config("stacked")), {})
    pulse = load_input({"type": "half_sine", "axis": "z", "peak_g": 20, "duration_ms": 11, "length_s": 0.3})
    engage = {"x": 0.5, "y": 0.5, "top": 0.5, "bottom": 0.5}
    free = flow_chart(bare, [pulse], engage)
    peak, area = free.rows[pulse.name]["peak_accel_z_g"], free.rows[pulse.name]["silicone_area_in2"]

    def limited(limit_g):
        return flow_chart(dataclasses.replace(bare, requirements=Requirements(max_accel_g={"z": limit_g})), [pulse], engage)

    loose = limited(peak + 0.5)
    assert loose.rows[pulse.name]["design_id"] == free.rows[pulse.name]["design_id"]
    tight = limited(peak - 0.05)
    row = tight.rows[pulse.name]
    assert tight.design is not None and row["meets_requirements"] and row["peak_accel_z_g"] <= peak - 0.05
    assert row["silicone_area_in2"] > area  # the least-area pick no longer qualifies
    none = limited(5.0)
    assert none.design is None and "max_accel" in none.reason, none.reason
