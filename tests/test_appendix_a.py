"""Appendix A: the single battery's X free response is the analytic SDOF solution (Table A-1)."""

import numpy as np

from batsusp.analysis.simulation import simulate
from batsusp.inputs.records import load_input
from batsusp.model.config import load_config
from batsusp.model.design import design_from_config

from conftest import CONFIGS


def sdof_free_response(t, m, k, c, x0, v0=0.0):
    """Eq A-5..A-7 (phase with tan⁻¹, docs/model.md §10 item 6)."""
    wn = np.sqrt(k / m)
    zeta = c / (2 * np.sqrt(k * m))
    wd = wn * np.sqrt(1 - zeta**2)
    amp = np.sqrt(((v0 + zeta * wn * x0) / wd) ** 2 + x0**2)
    phase = np.arctan2(v0 + zeta * wn * x0, wd * x0)
    return amp * np.exp(-zeta * wn * t) * np.cos(wd * t - phase), amp


def test_free_response_matches_sdof_and_never_rotates():
    cfg = load_config(CONFIGS / "appendix_a.yaml")
    design = design_from_config(cfg)
    inp = load_input(cfg.inputs[0])
    assert inp.duration_s == 3.0
    res = simulate(design, inp)
    x_exact, amp = sdof_free_response(inp.t_s, m=412.0, k=654272.0, c=1642.0, x0=0.018)
    assert np.abs(res.states[:, 0] - x_exact).max() < 1e-4 * amp
    assert np.abs(res.states[:, 3:6]).max() == 0.0
    assert np.abs(res.states[:, [1, 2, 7, 8]]).max() == 0.0


def test_table_a1_constants():
    """The kernel's per-isolator k and c are Table A-1's (k_s,shear = 163568 N/m, c = 410.5 N·s/m)."""
    from batsusp.model.design import compile_design

    design = design_from_config(load_config(CONFIGS / "appendix_a.yaml"))
    arrays = compile_design(design, "shock")
    k_x, c_lo, c_hi, _ = arrays.iso_mode("x")
    assert k_x == 163568.0
    assert abs(c_lo - 410.5) < 0.05 and c_hi == c_lo
    assert design.n_iso == 4
