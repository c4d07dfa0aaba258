"""Catalogues: thesis values as printed, estimates tagged by their rule, fits computed from data."""

import numpy as np
import pytest

from batsusp.core.units import IN_M, LBF_IN_N_M, LBF_N, PSI_PA
from batsusp.model import catalog

FIG_3_5 = {  # part: (load min, load max lbf, Kv, Ks lbf/in, travel in)
    "M6-120-10": (210, 370, 4200, 3200, 0.35), "M6-130-10": (160, 280, 3200, 2150, 0.45),
    "M6-140-10": (125, 215, 2500, 1575, 0.55), "M6-150-10": (95, 160, 1900, 1025, 0.70),
    "M6-160-10": (70, 120, 1400, 875, 0.80), "M6-170-10": (55, 100, 1100, 875, 0.90),
}


@pytest.mark.parametrize("part", FIG_3_5)
def test_idc_m6_values_are_the_thesis_table(part):
    iso = catalog.isolator(part)
    lo, hi, kv, ks, travel = FIG_3_5[part]
    v = iso.values
    assert v["load_min_n"] / LBF_N == pytest.approx(lo) and v["load_max_n"] / LBF_N == pytest.approx(hi)
    assert v["kv_comp_n_m"] / LBF_IN_N_M == pytest.approx(kv) and v["ks_comp_n_m"] / LBF_IN_N_M == pytest.approx(ks)
    assert v["max_comp_m"] / IN_M == pytest.approx(travel)
    for f in ("load_min_n", "load_max_n", "kv_comp_n_m", "ks_comp_n_m", "max_comp_m"):
        assert iso.sources[f] == "thesis"
    for f in ("kv_shear_n_m", "ks_roll_n_m", "max_shear_m", "kv_tension_n_m", "max_tension_m", "height_m"):
        assert iso.sources[f].startswith("estimate:")
    assert v["width_m"] is None  # not guessed


def test_estimate_rule_uses_nearest_travel_wr6_analogue():
    """M6-140 (0.55 in = 14.0 mm) ↔ WR6-400-10 (13.7 mm); ratios carried over (docs/model.md §11)."""
    iso = catalog.isolator("M6-140-10")
    assert iso.analogue == "WR6-400-10"
    wr = catalog.isolators()["WR6-400-10"].values
    ratio = wr["kv_shear_n_m"] / wr["kv_comp_n_m"]
    assert 0.28 <= ratio <= 0.39
    assert iso.values["kv_shear_n_m"] == pytest.approx(ratio * iso.values["kv_comp_n_m"])
    assert iso.values["max_shear_m"] == pytest.approx(iso.values["max_comp_m"] * wr["max_shear_m"] / wr["max_comp_m"])


def test_m10_215_thesis_values_and_derived_kv():
    iso = catalog.isolator("M10-215-08")
    v = iso.values
    assert v["ks_shear_n_m"] == 163568 and v["ks_roll_n_m"] == 163568
    assert iso.sources["ks_roll_n_m"] == "thesis"
    # D_static = 0.0673 in with 4 isolators under 412 kg (Table 7-3)
    d = 412 * 9.81 / (4 * v["kv_comp_n_m"]) / IN_M
    assert round(d, 4) == 0.0673
    assert iso.sources["kv_comp_n_m"].startswith("thesis")
    assert iso.sources["max_comp_m"].startswith("estimate:")


def test_m10_256_travel_exceeds_one_inch():
    """Section 7.5.3: maximum deflections exceed 1 in in compression, roll and shear."""
    v = catalog.isolator("M10-256-08").values
    assert min(v["max_comp_m"], v["max_roll_m"], v["max_shear_m"]) > IN_M


def test_vendor_catalogues_load_real_parts():
    allp = catalog.isolators()
    wr = allp["WR12-400-08"]
    assert wr.values["kv_comp_n_m"] == 242e3 and wr.sources["kv_comp_n_m"] == "vendor"
    assert wr.values["max_comp_m"] == pytest.approx(40.1e-3)
    assert allp["OVTW16-10-10"].values["load_max_n"] == 47
    cb = allp["CB1400-12"].values
    assert cb["ks_comp_n_m"] == pytest.approx(3145 * LBF_IN_N_M) and cb["load_max_n"] == pytest.approx(4960)
    assert sum(1 for p in allp if p.startswith("WR")) == 90
    assert not allp["CB1390-20"].complete  # nonlinear data only: not usable, and says so


def test_foam_fit_is_computed_from_table_3_1():
    mat = catalog.silicone("HT-820")
    table_pct = np.array([10, 25, 40, 55, 70])
    table_psi = np.array([6.2, 16.7, 30.2, 56.5, 150.5])
    # independent least squares through the origin
    a = np.vander(table_pct, 4, increasing=True)[:, 1:]
    c_ref = np.linalg.lstsq(a, table_psi, rcond=None)[0]
    assert np.allclose(mat.c_psi, c_ref, rtol=1e-10)
    fit = mat.pressure_pa(table_pct / 100) / PSI_PA
    assert np.abs(fit - table_psi).max() < 0.1 * table_psi.max()
    assert mat.sources["c_psi"].startswith("thesis")


def test_solid_pads_are_neo_hookean_estimates_ordered_by_durometer():
    p = [float(catalog.silicone(n).pressure_pa(0.3)) for n in ("HT-1240", "HT-1250", "HT-1260")]
    assert p[0] < p[1] < p[2]
    mat = catalog.silicone("HT-1250")
    assert mat.sources["c_psi"].startswith("estimate:") and mat.uses_estimates()
    eps = np.linspace(0.05, 0.4, 8)
    exact = catalog.neo_hookean_pressure_pa(eps, catalog.gent_modulus_pa(50))
    assert np.abs(mat.pressure_pa(eps) - exact).max() < 0.01 * exact.max()  # the cubic fits within 1 %
    # the pads are stiffer than every foam at 40 % (section 3.2.2)
    assert float(mat.pressure_pa(0.4)) > max(float(catalog.silicone(f).pressure_pa(0.4)) for f in ("BF-1000", "HT-840"))
