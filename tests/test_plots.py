"""Every figure function runs headless and writes a non-empty PNG with the expected axes."""

import numpy as np
import pytest

from batsusp import analysis, plots
from batsusp.inputs import TrayInput, load_input
from batsusp.simulate import simulate

from conftest import make_design


@pytest.fixture(scope="module")
def shock_result():
    inp = load_input("severe_shock")
    short = TrayInput("severe_shock", inp.accel_m_s2[:1200], inp.sample_rate_hz, "shock")
    return simulate(make_design(), short)


EXPECTED_AXES = {"01_tray_accel": 3, "02_states": 4, "03_battery_accel": 3, "04_corners_x": 1, "05_corners_y": 1,
                 "06_corners_z": 1, "07_isolator": 3, "08_fft_x": 3, "09_fft_y": 3, "10_fft_z": 3, "11_srs": 3}


def test_simulation_figures(shock_result, tmp_path):
    figs = plots.simulation_figures(shock_result)
    assert {k: len(f.axes) for k, f in figs.items()} == EXPECTED_AXES
    for name, fig in figs.items():
        assert shock_result.design.name in fig.texts[0].get_text() if fig.texts else True
        path = plots.save(fig, tmp_path / f"{name}.png")
        assert path.stat().st_size > 5000


def test_vibration_run_gets_a_psd_with_the_35_hz_line(tmp_path):
    inp = load_input("vibration")
    short = TrayInput("vibration", inp.accel_m_s2[:8000], inp.sample_rate_hz, "vibration")
    res = simulate(make_design(), short)
    figs = plots.simulation_figures(res)
    assert "11_psd" in figs and "11_srs" not in figs
    ax = figs["11_psd"].axes[0]
    assert any(np.allclose(line.get_xdata(), 35.0) for line in ax.get_lines())
    assert plots.save(figs["11_psd"], tmp_path / "psd.png").stat().st_size > 5000


def test_modes_bar_chart(tmp_path):
    m = {"A": analysis.modes(make_design("single_F.yaml")), "B": analysis.modes(make_design())}
    fig = plots.plot_modes(m)
    assert len(fig.axes) == 1 and len(fig.axes[0].patches) == 12
    assert plots.save(fig, tmp_path / "m.png").stat().st_size > 5000
