"""The sweep engine: agreement with simulate, enumeration, resume after a kill, invariance, Dask."""

import json
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml
from click.testing import CliRunner

from batsusp.analysis import signals as analysis
from batsusp.analysis.simulation import simulate, summarize
from batsusp.cli import main
from batsusp.sweep import evaluate_designs, plan_sweep, run_sweep

DATA = Path(__file__).resolve().parent / "data"
SMALL = DATA / "sweep_small.yaml"
KEY = ["design_id", "input"]


def table(out):
    df = pd.read_parquet(out).sort_values(KEY).reset_index(drop=True)
    return df


@pytest.fixture(scope="module")
def clean(tmp_path_factory):
    out = tmp_path_factory.mktemp("clean")
    run_sweep(SMALL, out, chunk_size=5)
    return table(out)


def test_enumeration_count_is_the_product_minus_pruning():
    plan = plan_sweep(SMALL)
    sp = plan.space
    # isolator axis: M6-120 × {6}, M6-130 × {6, 8} inside the load range
    assert [len(a.values) for a in sp.axes] == [3, 2, 2, 2, 2]
    assert sp.total == 3 * 2 * 2 * 2 * 2
    assert len(sp) == sp.total - sum(sp.pruned.values())
    assert sum(sp.pruned.values()) > 0  # some stacks do not fit the clearance


def test_table_has_one_row_per_design_and_input(clean):
    plan = plan_sweep(SMALL)
    assert len(clean) == len(plan.space) * 2
    assert not clean.duplicated(KEY).any()
    for col in ("isolator_part", "isolator_count", "isolator_points", "bump_x_material", "bump_x_sheets",
                "bump_x_engage_frac", "d_static_in", "peak_accel_z_g", "peak_input_z_g", "srs_max_z_g", "srs_z_g",
                "max_iso_shear_frac", "max_iso_comp_frac", "min_clearance_top_in", "max_bump_strain_x",
                "bump_contact_frac", "isolation_35hz_z_db", "collision", "bottom_out", "feasible",
                "silicone_area_in2", "uses_estimates"):
        assert col in clean.columns, col
    vib = clean[clean["input"] == "rv"]
    assert vib["isolation_35hz_z_db"].notna().all() and clean[clean["input"] == "pulse"]["isolation_35hz_z_db"].isna().all()


def test_srs_frequencies_in_metadata(tmp_path):
    import pyarrow.parquet as pq

    run_sweep(SMALL, tmp_path, chunk_size=50)
    meta = pq.read_schema(next(tmp_path.glob("part-*.parquet"))).metadata
    freqs = json.loads(meta[b"batsusp.srs_freqs_hz"])
    assert np.allclose(freqs, analysis.srs_freqs(1, 200, 12))
    manifest = json.loads((tmp_path / "_manifest.json").read_text())
    assert manifest["chunks"][0]["status"] == "done" and manifest["config_hash"]


def test_design_id_is_stable():
    plan = plan_sweep(SMALL)
    a = evaluate_designs([plan.space.design(0)], plan.inputs[:1])[0]["design_id"]
    b = evaluate_designs([plan_sweep(SMALL).space.design(0)], plan.inputs[:1])[0]["design_id"]
    assert a == b and len(a) == 16
    from batsusp.model.space import design_id

    # a fixed parameter set hashes to a fixed id on every machine
    assert design_id({"isolator_part": "M6-140-10", "isolator_count": 10, "damping_zeta_low": 0.05,
                      "isolator_points": [1, 2, 3]}) == "13ea78eec6a2447c"


def test_sweep_metrics_equal_simulate(clean):
    plan = plan_sweep(SMALL)
    for i in (0, len(plan.space) // 2, len(plan.space) - 1):
        design = plan.space.design(i)
        for inp in plan.inputs:
            row = evaluate_designs([design], [inp], reuse_vibration=False)[0]
            s = summarize(simulate(design, inp))
            res = simulate(design, inp)
            f = analysis.srs_freqs(1, 200, 12)
            srs = analysis.srs(res.accel_body_m_s2 / 9.81, inp.sample_rate_hz, f)
            for ax in "xyz":
                assert row[f"peak_accel_{ax}_g"] == pytest.approx(s["peak_accel_g"][ax], rel=1e-9)
                assert np.allclose(row[f"srs_{ax}_g"], srs[:, "xyz".index(ax)], rtol=1e-9, atol=0)
            for mode, frac in s["max_iso_frac"].items():
                assert row[f"max_iso_{mode}_frac"] == pytest.approx(frac, rel=1e-9, abs=1e-15)
            for g, margin in s["min_clearance_in"].items():
                assert row[f"min_clearance_{g}_in"] == pytest.approx(margin, rel=1e-9)
            for g, strain in s["max_bump_strain"].items():
                if strain is not None:
                    assert row[f"max_bump_strain_{g}"] == pytest.approx(strain, rel=1e-9, abs=1e-15)
            assert row["bump_contact_frac"] == pytest.approx(s["bump_contact_frac"], abs=1e-12)
            assert row["feasible"] == s["feasible"]
            # and the same row agrees with the clean sweep on disk
            disk = clean[(clean.design_id == row["design_id"]) & (clean.input == inp.name)].iloc[0]
            assert disk["peak_accel_z_g"] == row["peak_accel_z_g"]


def test_vibration_reuse_equals_full_simulation():
    plan = plan_sweep(SMALL)
    designs = [plan.space.design(i) for i in range(len(plan.space))]
    vib = [i for i in plan.inputs if i.kind == "vibration"]
    fast = pd.DataFrame(evaluate_designs(designs, vib, reuse_vibration=True))
    full = pd.DataFrame(evaluate_designs(designs, vib, reuse_vibration=False))
    assert fast["vibration_reused"].any() and not fast["vibration_reused"].all()  # both paths taken
    cols = [c for c in full.columns if c != "vibration_reused"]
    pd.testing.assert_frame_equal(fast[cols], full[cols], check_exact=True)


def _compare(a, b):
    # vibration_reused says how a row was computed, which rows of its chunk shared a run: a design
    # alone with its isolator design in a chunk runs with all its stops and shares nothing (docs/sweep.md)
    cols = [c for c in a.columns if c != "vibration_reused"]
    pd.testing.assert_frame_equal(a[cols], b[cols], check_exact=False, rtol=1e-12, atol=0)


def test_worker_count_and_chunk_size_do_not_change_results(tmp_path, clean):
    run_sweep(SMALL, tmp_path / "a", chunk_size=2, workers=1)
    run_sweep(SMALL, tmp_path / "b", chunk_size=7, workers=2)
    # one chunk on two workers: its kernel runs its designs on both cores (LocalExecutor)
    run_sweep(SMALL, tmp_path / "c", chunk_size=10_000, workers=2)
    _compare(table(tmp_path / "a"), clean)
    _compare(table(tmp_path / "b"), clean)
    _compare(table(tmp_path / "c"), clean)


def test_kill_and_resume_gives_the_clean_table(tmp_path):
    # the small space widened tenfold (360 one-design chunks), so the kill lands mid-run
    # however fast the chunks go
    cfg = yaml.safe_load(SMALL.read_text())
    cfg["sweep"]["damping.extra_zeta"] = [round(0.01 * i, 2) for i in range(10)]
    config = tmp_path / "wide.yaml"
    config.write_text(yaml.safe_dump(cfg))
    run_sweep(config, tmp_path / "clean", chunk_size=40)
    out = tmp_path / "killed"
    cmd = [sys.executable, "-m", "batsusp.cli", "sweep", str(config), "--out", str(out), "--chunk-size", "1"]
    proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    while time.time() < deadline and len(list(out.glob("part-*.parquet"))) < 2:
        time.sleep(0.005)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    plan = plan_sweep(config, chunk_size=1)
    done_before = len(list(out.glob("part-*.parquet")))
    assert 0 < done_before < plan.n_chunks, "the kill should land mid-run"
    (out / ".part-99999.parquet.123.tmp").write_bytes(b"half a file")  # a torn write, as after SIGKILL
    (out / "._manifest.json.123.tmp").write_text("{\"half\": ")  # the manifest caught mid-write
    res = CliRunner().invoke(main, ["sweep", str(config), "--out", str(out), "--chunk-size", "1"])
    assert res.exit_code == 0, res.output
    _compare(table(out), table(tmp_path / "clean"))
    assert not list(out.glob(".*.tmp"))


def test_changed_config_refuses_to_mix(tmp_path):
    out = tmp_path / "o"
    run_sweep(SMALL, out, chunk_size=50)
    cfg = yaml.safe_load(SMALL.read_text())
    cfg["damping"] = {"extra_zeta": 0.05}
    other = tmp_path / "other.yaml"
    other.write_text(yaml.safe_dump(cfg))
    res = CliRunner().invoke(main, ["sweep", str(other), "--out", str(out)])
    assert res.exit_code == 2 and "--overwrite" in res.output
    res = CliRunner().invoke(main, ["sweep", str(other), "--out", str(out), "--overwrite"])
    assert res.exit_code == 0, res.output
    assert (table(out)["damping_extra_zeta"] == 0.05).all()


def test_dask_local_cluster_gives_the_same_table(tmp_path, clean):
    pytest.importorskip("dask.distributed")
    run_sweep(SMALL, tmp_path / "d", chunk_size=4, executor="dask", workers=2)
    _compare(table(tmp_path / "d"), clean)


BAD = [
    ({"sweep": {"bump_stops.x.colour": ["red"]}}, ["sweep.bump_stops.x.colour", "unknown key"]),
    ({"sweep": {"damping.zeta_lo": [0.1]}}, ["sweep.damping.zeta_lo", "unknown key", "zeta_low"]),
    ({"sweep": {"bump_stops.x.sheets": []}}, ["sweep.bump_stops.x.sheets", "non-empty list"]),
    ({"sweep": {"bump_stops.x.sheets": 3}}, ["sweep.bump_stops.x.sheets", "non-empty list"]),
    ({"sweep": {"bump_stops.x.sheets": ["three"]}}, ["sweep.bump_stops.x.sheets[0]", "integer"]),
    ({"sweep": {"bump_stops.x.material": ["HT-9999"]}}, ["sweep.bump_stops.x.material[0]", "HT-9999"]),
    ({"sweep": {"isolator.part": ["M6-999-10"]}}, ["sweep.isolator.part[0]", "no catalogue"]),
    ({"sweep": {"isolator.count": "many"}}, ["sweep.isolator.count", "auto"]),
    ({"sweep": {"bump_stops.top.sheets": [1]}}, ["sweep.bump_stops.top.sheets", "no bump_stops.top"]),
]


@pytest.mark.parametrize("change,words", BAD, ids=[next(iter(c["sweep"])) + str(i) for i, (c, _) in enumerate(BAD)])
def test_bad_sweep_configs_give_one_line_errors(tmp_path, change, words):
    cfg = yaml.safe_load(SMALL.read_text())
    cfg.update(change)
    path = tmp_path / "bad.yaml"
    path.write_text(yaml.safe_dump(cfg))
    res = CliRunner().invoke(main, ["sweep", str(path), "--out", str(tmp_path / "o"), "--dry-run"])
    assert res.exit_code == 2, res.output
    lines = [l for l in res.output.splitlines() if l.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: ")
    for w in words:
        assert w in lines[0], (w, lines[0])


def test_dry_run_prints_count_and_estimate():
    res = CliRunner().invoke(main, ["sweep", str(SMALL), "--dry-run"])
    assert res.exit_code == 0, res.output
    assert "after static pruning" in res.output and "estimated run time" in res.output


def test_sweeping_a_whole_group_with_null_removes_it(tmp_path):
    cfg = yaml.safe_load(SMALL.read_text())
    cfg["sweep"] = {"bump_stops.y": [None, {"material": "linear", "stiffness_n_m": 1.0e6, "points": [1, 26],
                                            "engage_frac": 0.6}]}
    path = tmp_path / "g.yaml"
    path.write_text(yaml.safe_dump(cfg))
    plan = plan_sweep(path)
    assert len(plan.space) == 2
    ys = [plan.space.design(i).bumps.get("y") for i in range(2)]
    assert ys[0] is None and ys[1].stiffness_n_m == 1.0e6 and ys[1].engage_frac == 0.6


def test_dask_executor_on_a_ready_client_gives_the_same_table_and_leaves_the_client_open(tmp_path, clean):
    distributed = pytest.importorskip("dask.distributed")
    from batsusp.sweep import run_sweep_dask

    with distributed.LocalCluster(n_workers=1, threads_per_worker=1, processes=True, dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        run_sweep_dask(client, SMALL, tmp_path / "c", chunk_size=4)
        assert client.status == "running"  # the caller's client: not closed by the sweep
        assert client.submit(sum, [1, 2]).result() == 3
    _compare(table(tmp_path / "c"), clean)


def test_static_verdicts_shared_across_stop_stiffness_equal_one_per_design(monkeypatch):
    """build_space decides the static verdict once per combination of the axes static rules read
    (a stop's stiffness and damping ratio enter none, only whether they are given): the kept
    designs and the pruned counts equal those of building every design."""
    import re

    from batsusp.model import space
    from batsusp.model.config import parse_config

    raw = yaml.safe_load(SMALL.read_text())
    raw["bump_stops"]["x"] = {"material": "linear", "stiffness_n_m": 2e5, "zeta": 0.1, "points": [5, 10, 15],
                              "engage_frac": 0.5}
    raw["sweep"] = {"bump_stops.x.material": ["linear", "HT-1250"], "bump_stops.x.stiffness_n_m": [None, 1e5, 4e5],
                    "bump_stops.x.zeta": [None, 0.2], "bump_stops.x.area_in2": [None, 12],
                    "bump_stops.x.sheets": [None, 2], "bump_stops.x.engage_frac": [0.3, 1.0]}
    cfg = parse_config(raw)
    shared = space.build_space(cfg, raw)
    monkeypatch.setattr(space, "_STATIC_FREE", re.compile("(?!)"))  # matches nothing: every design built
    every = space.build_space(cfg, raw)
    assert shared.total == every.total == 96
    assert shared.pruned == every.pruned and np.array_equal(shared.kept, every.kept)
    assert 0 < len(shared) < shared.total  # both kept and pruned combinations occur
