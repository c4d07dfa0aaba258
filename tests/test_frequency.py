"""Frequency-domain long tests against the time-domain kernel, simulated records and closed forms.

Stacked Design E without stops (``configs/stacked_E.yaml``), small inputs: the kernel stays in
its linear regime (below the damping breakpoint, in compression), which each test asserts of
its time-domain run before comparing.
"""

import dataclasses
import doctest

import numpy as np
import pytest

from batsusp.analysis import frequency, linear, random_vibration, signals as analysis, sine as sine_domain
from batsusp.analysis.simulation import simulate
from batsusp.core.units import G_M_S2
from batsusp.inputs.records import psd_noise, random_from_psd, sine
from batsusp.model.design import compile_design

from conftest import make_design

SR = 2000.0
BAND_HZ = [5.0, 200.0]
LEVEL_G2_HZ = 3e-5  # flat on each axis: 0.077 grms per axis
LINES_HZ = np.geomspace(*BAND_HZ, 400)  # ≥ 10 lines per half-power bandwidth of the modes in band


def _design(**overrides):
    return make_design(drop=("bump_stops",), **overrides)


def _input_psd(level=LEVEL_G2_HZ):
    return random_vibration.psd_lines(LINES_HZ, BAND_HZ, [level, level])


def _assert_linear_run(design, res):
    """The time-domain run never left the regime the linearisation describes."""
    travel, brk, ds = design.travel_m(), design.damping.breakpoint_frac, design.d_static_m
    iso = res.iso_defl_m
    assert np.abs(iso[:, :, 0]).max() < brk * travel[0]
    assert np.abs(iso[:, :, 1]).max() < brk * travel[1]
    assert iso[:, :, 2].min() > 0.0  # compression: s > 0
    assert iso[:, :, 2].max() < brk * travel[2]
    assert ds > 0


def test_random_grms_matches_a_ten_minute_rk4_record():
    """10 min at 2 kHz (1.2 M RK4 steps, ~3 s) on all three axes at once, uncorrelated."""
    design = _design()
    inp = random_from_psd(BAND_HZ, [LEVEL_G2_HZ] * 2, length_s=600.0, sample_rate_hz=SR, axis="xyz", seed=7)
    res = simulate(design, inp)
    _assert_linear_run(design, res)
    steady = inp.t_s > 20.0  # the slowest mode in play decays in ~2 s
    td = res.accel_body_m_s2[steady].std(axis=0) / G_M_S2
    fd = random_vibration.random_response(design, LINES_HZ, _input_psd(), duration_s=600.0)
    err = {ax: fd[f"response_grms_{ax}"][0] / td[i] - 1 for i, ax in enumerate("xyz")}
    print("response grms: frequency / time domain - 1:", {k: f"{100 * v:+.2f} %" for k, v in err.items()})
    assert all(abs(e) < 0.05 for e in err.values()), err
    assert fd["linear_valid"][0]


@pytest.mark.parametrize("axis, freq_hz", [("z", 12.0), ("x", 7.0), ("y", 30.0)])
def test_sine_amplitude_matches_time_domain_steady_state(axis, freq_hz):
    design = _design()
    a = "xyz".index(axis)
    amp_g = 0.01
    inp = sine(axis=axis, amplitude_g=amp_g, freq_hz=freq_hz, length_s=8.0, sample_rate_hz=SR, kind="vibration")
    res = simulate(design, inp)
    _assert_linear_run(design, res)
    tail = inp.t_s > 5.0
    t = inp.t_s[tail]
    basis = np.column_stack([np.sin(2 * np.pi * freq_hz * t), np.cos(2 * np.pi * freq_hz * t)])

    def amplitude(y):
        return np.hypot(*np.linalg.lstsq(basis, y, rcond=None)[0])

    peak = np.zeros((1, 3))
    peak[0, a] = amp_g
    fd = sine_domain.sine_response(design, [freq_hz], peak)
    td_accel = amplitude(res.accel_body_m_s2[tail, a]) / G_M_S2
    # largest isolator deflection amplitude along the input axis (z: |δz| = s − D_static)
    iso = res.iso_defl_m[tail][:, :, a] - (design.d_static_m if axis == "z" else 0.0)
    td_iso = max(amplitude(iso[:, i]) for i in range(iso.shape[1]))
    mode = {"x": "shear", "y": "roll", "z": "comp"}[axis]
    fd_iso = fd[f"iso_{mode}_amplitude_m"][0, 0] - (design.d_static_m if axis == "z" else 0.0)
    e_acc = fd["accel_amplitude_g"][0, 0, a] / td_accel - 1
    e_iso = fd_iso / td_iso - 1
    print(f"sine {axis} {freq_hz} Hz: accel {100 * e_acc:+.3f} %, isolator {100 * e_iso:+.3f} %")
    assert abs(e_acc) < 0.02 and abs(e_iso) < 0.02


def test_expected_peak_matches_mean_maximum_of_twenty_records():
    """Records of the linear 6×6 system: random-phase input spectra (as random_from_psd makes
    them) times the FRF, inverse FFT; 20 records of 60 s each, all three axes excited."""
    design = _design()
    length_s, n = 60.0, int(60.0 * SR)
    f = np.fft.rfftfreq(n, 1 / SR)
    band = (f >= BAND_HZ[0]) & (f <= BAND_HZ[1])
    h = linear.frf(design, f[band])
    h_acc = h["accel_g_per_g"][0]  # (nf, 3, 3)
    h_iso = h["iso_m_per_m_s2"][0][:, :, 2, :]  # (nf, p, 3): δz of each isolator
    rng = np.random.default_rng(11)
    acc_max, iso_max = [], []
    for _ in range(20):
        x = np.fft.rfft(np.column_stack([psd_noise(BAND_HZ, [LEVEL_G2_HZ] * 2, n, SR, rng) for _ in range(3)]), axis=0)
        xb = x[band]
        y_acc = np.zeros((f.size, 3), dtype=complex)
        y_acc[band] = np.einsum("foa,fa->fo", h_acc, xb)
        y_acc[~band] = x[~band]  # zero outside the band: the absolute acceleration passes it unchanged
        y_iso = np.zeros((f.size, h_iso.shape[1]), dtype=complex)
        y_iso[band] = np.einsum("fpa,fa->fp", h_iso, xb * G_M_S2)
        acc_max.append(np.abs(np.fft.irfft(y_acc, n, axis=0)).max(axis=0))
        iso_max.append(np.abs(np.fft.irfft(y_iso, n, axis=0)).max(axis=0))  # per isolator
    fd = random_vibration.random_response(design, LINES_HZ, _input_psd(), duration_s=length_s)
    errors = {}
    for i, ax in enumerate("xyz"):
        mean_max = np.mean([m[i] for m in acc_max])
        errors[f"accel_{ax}"] = fd[f"expected_peak_accel_{ax}_g"][0] / mean_max - 1
        sigma, nu0 = fd[f"response_grms_{ax}"][0], fd[f"accel_nu0_{ax}_hz"][0]
        leading = sigma * np.sqrt(2 * np.log(nu0 * length_s))
        print(f"accel {ax}: mean max {mean_max:.4f} g, Davenport {fd[f'expected_peak_accel_{ax}_g'][0]:.4f} g "
              f"({100 * errors[f'accel_{ax}']:+.1f} %), sigma*sqrt(2 ln nu0 T) {leading:.4f} g "
              f"({100 * (leading / mean_max - 1):+.1f} %)")
    # per isolator, the formula against that isolator's records (the same process)
    system = linear.linear_system(design)
    rows = random_vibration._rows(system.iso_pos_m)
    iso_peak = _iso_expected_peaks(system, rows, length_s)[:, 2]
    iso_mean_max = np.mean(iso_max, axis=0)
    per_iso = iso_peak / iso_mean_max - 1
    errors.update({f"iso_{i}_z": e for i, e in enumerate(per_iso)})
    print("isolator |dz| Davenport / mean max - 1:", np.round(100 * per_iso, 1), "%")
    # the reported figure is the largest expected peak over the isolators, not the expected
    # largest over them: it reads lower than the mean of the records' largest over isolators
    assert fd["iso_comp_expected_peak_m"][0] - design.d_static_m == pytest.approx(iso_peak.max(), rel=1e-12)
    print(f"largest over isolators: {iso_peak.max() * 1e3:.4f} mm vs mean record max over isolators "
          f"{np.mean(np.max(iso_max, axis=1)) * 1e3:.4f} mm "
          f"({100 * (iso_peak.max() / np.mean(np.max(iso_max, axis=1)) - 1):+.1f} %)")
    assert all(abs(e) < 0.10 for e in errors.values()), errors


def _iso_expected_peaks(system, rows, duration_s):
    """Expected peak of each isolator's δx, δy, δz (p, 3) of one design, from the moment matrices."""
    w0 = random_vibration.trapezoid_weights(LINES_HZ)
    s_in = _input_psd()
    psd, q0, q2 = np.empty((1, LINES_HZ.size, 3)), np.empty((1, 6, 6)), np.empty((1, 6, 6))
    random_vibration._random_moments(*linear.matrices(system), 2 * np.pi * LINES_HZ, s_in,
                              w0[:, None] * s_in * G_M_S2**2, psd, q0, q2)
    return random_vibration._expected_peaks(*random_vibration._point_moments(rows, q0, q2), duration_s)[2][0]


def test_linear_valid_is_false_where_the_time_domain_run_engages_a_stop():
    """Design E's silicone stops at two engage distances under one random input: at 5 % of
    travel (0.7 mm, inside the vibration's reach) the kernel engages them and linear_valid says
    no, for that reason alone; at the shipped 50 % neither happens."""
    import copy

    from conftest import config_dict

    stops = config_dict("stacked_E.yaml")["bump_stops"]
    near = copy.deepcopy(stops)
    for g in ("top", "bottom"):
        near[g]["engage_frac"] = 0.05
    designs = [make_design(bump_stops=near), make_design(bump_stops=stops)]
    level = 2 * LEVEL_G2_HZ
    inp = random_from_psd(BAND_HZ, [level] * 2, length_s=60.0, sample_rate_hz=SR, axis="xyz", seed=3)
    fd = random_vibration.random_response(designs, LINES_HZ, _input_psd(level), duration_s=60.0)
    engaged = []
    for d in designs:
        res = simulate(d, inp)
        engaged.append(bool((res.bump_pen_m > 0).any()))
    print("engaged in the time domain:", engaged, "linear_valid:", fd["linear_valid"],
          "bottom stop peak / engage:", fd["bump_bottom_expected_peak_over_engage"])
    assert engaged == [True, False]
    assert list(fd["linear_valid"]) == [False, True]
    assert fd["bump_bottom_expected_peak_over_engage"][0] > 1 > fd["bump_bottom_expected_peak_over_engage"][1]
    # the near design fails on its stops only: the isolator checks pass as for the other
    for key in ("iso_shear", "iso_roll", "iso_comp"):
        assert fd[f"{key}_expected_peak_over_breakpoint"][0] < 1
    assert fd["iso_z_expected_peak_over_d_static"][0] < 1


def test_frf_matches_sdof_closed_form_and_transmissibility():
    """Z is decoupled for the symmetric bottom layout (Σx = Σy = 0): an SDOF of n·k_comp, n·c_comp.
    X and Y couple with pitch and roll: analysis.transmissibility is the per-frequency solve."""
    design = _design()
    f = np.geomspace(1.0, 300.0, 200)
    h = linear.frf(design, f)
    arrays_k = design.isolator.values["kv_comp_n_m"] * design.n_iso
    m_iso = design.mass_kg / design.n_iso
    c = design.n_iso * 2 * design.damping.zeta_low * np.sqrt(m_iso * design.isolator.values["kv_comp_n_m"])
    w = 2 * np.pi * f
    sdof = (arrays_k + 1j * w * c) / (arrays_k - w**2 * design.mass_kg + 1j * w * c)
    rel = -1 / (arrays_k - w**2 * design.mass_kg + 1j * w * c) * design.mass_kg  # δz per m/s²
    assert np.abs(h["accel_g_per_g"][0, :, 2, 2] / sdof - 1).max() < 1e-10
    assert np.abs(h["accel_g_per_g"][0, :, :2, 2]).max() < 1e-12  # no x, y response to z
    assert np.abs(h["iso_m_per_m_s2"][0, :, :, 2, 2] / rel[:, None] - 1).max() < 1e-10
    assert np.abs(h["corner_m_per_m_s2"][0, :, :, 2, 2] / rel[:, None] - 1).max() < 1e-10
    for a, axis in enumerate("xyz"):
        mag, phase = analysis.transmissibility(design, f, axis=axis)
        ours = h["accel_g_per_g"][0, :, :, a]
        assert np.abs(np.abs(ours) - mag).max() < 1e-10
        big = mag > 1e-6
        assert np.abs(np.angle(ours)[big] - phase[big]).max() < 1e-8


def test_batched_and_distinct_systems_agree_with_single_designs():
    """A batch mixing designs (repeats share one solve) gives each design its own answer."""
    a, b = _design(), make_design("stacked_E.yaml")
    c = _design(isolator={"part": "M6-120-10", "points": [1, 3, 5, 26, 28, 30]})
    psd = _input_psd()
    batch = random_vibration.random_response([a, b, c, a], LINES_HZ, psd, duration_s=600.0)
    sine_batch = sine_domain.sine_response([c, a, b], LINES_HZ[::20], np.full((LINES_HZ[::20].size, 3), 0.01))
    for i, d in enumerate([a, b, c, a]):
        one = random_vibration.random_response(d, LINES_HZ, psd, duration_s=600.0)
        for key in ("response_grms_z", "expected_peak_accel_x_g", "iso_comp_expected_peak_m", "expected_min_clearance_y_in"):
            assert batch[key][i] == pytest.approx(one[key][0], rel=1e-12)
    for i, d in enumerate([c, a, b]):
        one = sine_domain.sine_response(d, LINES_HZ[::20], np.full((LINES_HZ[::20].size, 3), 0.01))
        for key in ("max_accel_amplitude_y_g", "iso_roll_max_amplitude_m", "min_clearance_bottom_in"):
            assert sine_batch[key][i] == pytest.approx(one[key][0], rel=1e-12)
    assert batch["response_grms_z"][2] != pytest.approx(batch["response_grms_z"][0], rel=1e-3)
    assert np.isnan(batch["bump_x_expected_peak_over_engage"][0]) and batch["bump_x_expected_peak_over_engage"][1] > 0


def test_linear_system_shares_parts_by_value_and_equals_each_design_alone():
    """linear_system compiles the parts its designs have equal by value once (designs built one by
    one share no objects): every field equals the design's own one-design system, across
    isolator parts and counts, stop materials, sheets, engage fractions and damping."""
    from batsusp.sweep import plan_sweep

    from conftest import TESTS

    plan = plan_sweep(TESTS / "data" / "sweep_small.yaml")
    designs = [plan.space.design(i) for i in range(len(plan.space))]
    designs[1] = dataclasses.replace(designs[1], damping=dataclasses.replace(designs[1].damping, zeta_low=0.07))
    designs += [_design(), make_design("stacked_E.yaml"), make_design("single.yaml")]  # no stops; other groups and counts
    batch = linear.linear_system(designs)
    assert len(np.unique(batch.stiffness.reshape(len(designs), -1), axis=0)) > 1
    assert len(np.unique(batch.damping.reshape(len(designs), -1), axis=0)) > 2
    for i, d in enumerate(designs):
        one = linear.linear_system([d])
        for f in linear._ARRAY_FIELDS:
            mine, ref = getattr(batch, f)[i], getattr(one, f)[0]
            if mine.ndim:  # padded to the batch's longest: the design's own rows first
                mine = mine[:ref.shape[0]]
            assert np.array_equal(mine, ref), (i, f)
        # and the design's own compiled arrays (what the kernel integrates), padding included
        arr, k, p = compile_design(d, "vibration"), len(compile_design(d, "vibration").bumps), len(d.iso_positions_m())
        assert np.array_equal(batch.bump_pos_m[i, :k], arr.bump_pos_m) and not batch.bump_pos_m[i, k:].any()
        assert np.array_equal(batch.bump_axis[i, :k], arr.bumps["axis"]) and not batch.bump_axis[i, k:].any()
        assert np.array_equal(batch.bump_engage_m[i, :k], arr.bumps["engage_m"])
        assert np.isinf(batch.bump_engage_m[i, k:]).all() and (batch.bump_group[i, k:] == -1).all()
        groups = [linear.GROUPS.index(g) for g, rows in arr.group_rows.items() for _ in rows]
        assert batch.bump_group[i, :k].tolist() == groups
        assert np.array_equal(batch.iso_pos_m[i, :p], arr.iso_pos_m) and batch.iso_mask[i].sum() == p
        assert batch.d_static_m[i] == arr.body["d_static_m"] and batch.breakpoint_frac[i] == arr.body["breakpoint_frac"]
        assert batch.travel_m[i].tolist() == [arr.isolators[f"travel_{m}_m"] for m in ("x", "y", "comp", "tension")]


def test_docstring_examples():
    result = doctest.testmod(frequency)
    assert result.failed == 0 and result.attempted >= 4
