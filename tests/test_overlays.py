"""Catalogue overlays (``catalogs:`` in a config) and tolerances by source tag (issue 13)."""

import shutil

import pytest
import yaml

from batsusp.core.errors import BatsuspError, ConfigError
from batsusp.core.units import LBF_IN_N_M
from batsusp.model import catalog
from batsusp.model.config import load_config
from batsusp.model.design import design_from_config

from conftest import config_dict


def _write(path, data):
    path.write_text(yaml.safe_dump(data))
    return path


def test_tolerance_by_source_tag():
    iso = catalog.isolator("M6-140-10")
    assert iso.sources["ks_comp_n_m"] == "thesis" and iso.tolerance("ks_comp_n_m") == 0.10
    assert iso.sources["ks_shear_n_m"].startswith("estimate") and iso.tolerance("ks_shear_n_m") == 0.30
    assert catalog.isolator("WR6-400-10").tolerance("kv_comp_n_m") == 0.15  # vendor
    assert catalog.source_tolerance("fitted:drop.csv") == 0.10
    assert catalog.source_tolerance("something else") == catalog.UNKNOWN_TOLERANCE


def test_catalogue_file_tolerance_overrides_the_tag(tmp_path, monkeypatch):
    """A value of idc.yaml given as {value, source, tolerance} keeps that tolerance."""
    from batsusp.core.paths import catalog_dir

    root = tmp_path / "data"
    shutil.copytree(catalog_dir(), root / "catalogs")
    idc = root / "catalogs" / "isolators" / "idc.yaml"
    text = idc.read_text().replace("ks_comp_lbf_in: 1575,", "ks_comp_lbf_in: {value: 1575, source: thesis, tolerance: 0.04},")
    idc.write_text(text)
    monkeypatch.setenv("BATSUSP_DATA", str(root))
    iso = catalog.isolator("M6-140-10")
    assert iso.tolerance("ks_comp_n_m") == 0.04
    assert iso.values["ks_comp_n_m"] == pytest.approx(1575 * LBF_IN_N_M)


def test_overlay_replaces_values_relative_to_the_config(tmp_path):
    (tmp_path / "cat").mkdir()
    _write(tmp_path / "cat" / "mine.yaml", {
        "isolators": {"M6-140-10": {"ks_shear_lbf_in": {"value": 900, "source": "vendor", "tolerance": 0.05},
                                    "kv_roll_n_m": {"tolerance": 0.2}}},
        "silicones": {"HT-1250": {"c1_psi": {"value": 2.0, "source": "user"}}}})
    data = config_dict("stacked_E.yaml")
    data["catalogs"] = ["cat/mine.yaml"]
    cfg = load_config(_write(tmp_path / "design.yaml", data))
    d = design_from_config(cfg)
    iso = d.isolator
    assert iso.values["ks_shear_n_m"] == pytest.approx(900 * LBF_IN_N_M)
    assert iso.sources["ks_shear_n_m"] == "vendor" and iso.tolerance("ks_shear_n_m") == 0.05
    assert iso.values["kv_roll_n_m"] == catalog.isolator("M6-140-10").values["kv_roll_n_m"]  # tolerance only
    assert iso.tolerance("kv_roll_n_m") == 0.2
    assert d.bumps["x"].material.c_psi[0] == 2.0 and d.bumps["x"].material.c_psi[1:] == catalog.silicone("HT-1250").c_psi[1:]
    # without the overlay the shipped values, untouched by the overlaid design
    data.pop("catalogs")
    plain = design_from_config(load_config(_write(tmp_path / "plain.yaml", data)))
    assert plain.isolator.values["ks_shear_n_m"] == catalog.isolator("M6-140-10").values["ks_shear_n_m"]
    assert plain.bumps["x"].material == catalog.silicone("HT-1250")


def test_overlay_may_add_a_complete_part(tmp_path):
    fields = {"load_min_lbf": 125, "load_max_lbf": 215, "kv_comp_lbf_in": 2400, "ks_comp_lbf_in": 1500,
              "kv_shear_lbf_in": 700, "ks_shear_lbf_in": 600, "kv_roll_lbf_in": 700, "ks_roll_lbf_in": 600,
              "max_comp_in": 0.55, "max_shear_in": 0.8, "max_roll_in": 0.8}
    ov = _write(tmp_path / "new.yaml", {"isolators": {"MY-PART": fields}})
    iso = catalog.overlaid_isolator("MY-PART", (str(ov),))
    assert iso.sources["kv_tension_n_m"] == "estimate:tension-equals-compression"
    assert iso.sources["ks_shear_n_m"] == "user"
    _write(ov, {"isolators": {"MY-PART": {"kv_comp_lbf_in": 2400}}})
    with pytest.raises(BatsuspError, match="lacks"):
        catalog.overlaid_isolator("MY-PART", (str(ov),))


@pytest.mark.parametrize("doc, match", [
    ({"isolators": {"M6-140-10": {"ks_shear": 1.0}}}, "carries no unit"),
    ({"isolators": {"M6-140-10": {"colour_mm": 1.0}}}, "unknown field"),
    ({"isolators": {"M6-140-10": {"ks_shear_n_m": {"value": 1.0, "sorce": "x"}}}}, "unknown key 'sorce'"),
    ({"isolators": {"M6-140-10": {"ks_shear_n_m": -5.0}}}, "not a number ≥ 0"),
    ({"silicones": {"HT-1250": {"shore": 50}}}, "allowed: c1_psi"),
    ({"parts": {}}, "isolators: and/or silicones:"),
])
def test_bad_overlay_is_one_line_naming_the_key(tmp_path, doc, match):
    data = config_dict("stacked_E.yaml")
    data["catalogs"] = [str(_write(tmp_path / "bad.yaml", doc))]
    with pytest.raises(ConfigError, match=match) as exc:
        design_from_config(load_config(_write(tmp_path / "design.yaml", data)))
    assert "\n" not in str(exc.value)


def test_missing_overlay_file(tmp_path):
    data = config_dict("stacked_E.yaml")
    data["catalogs"] = ["nowhere.yaml"]
    with pytest.raises(ConfigError, match="nowhere.yaml.*does not exist"):
        design_from_config(load_config(_write(tmp_path / "design.yaml", data)))
