"""The bad-input corpus (tests/data/bad/): every malformed config or record ends in exactly one
line ``Error: <key>: …`` naming the key, exit code 2, no traceback and nothing written.

Also: the CLI's own options (refused by click), an unreachable Dask scheduler (one line within
10 s) and a sweep whose whole space is pruned (exit 1, no manifest or output folder).
"""

import subprocess
import sys
import time
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

from batsusp.cli import main

DATA = Path(__file__).resolve().parent / "data"
BAD = DATA / "bad"
CASES = yaml.safe_load((BAD / "cases.yaml").read_text())


def _run(args):
    return CliRunner().invoke(main, [str(a) for a in args])


def _args(case, out):
    cfg = BAD / case["file"]
    if case["command"] == "simulate":
        return ["simulate", cfg, "--out", out]
    if case["command"] == "sweep":
        return ["sweep", cfg, "--dry-run", "--out", out]
    if case["command"] in ("srs", "psd"):
        return [case["command"], cfg, "--out", out]
    raise AssertionError(case["command"])


def test_the_corpus_is_large_and_every_case_has_its_file():
    assert len(CASES) >= 40
    assert len({c["file"] for c in CASES}) == len(CASES)
    for c in CASES:
        assert (BAD / c["file"]).exists(), c["file"]


def test_the_base_of_the_corpus_is_valid():
    """Each case breaks base.yaml in one place, so its error is the breakage's, not the base's."""
    from batsusp.inputs.records import load_input
    from batsusp.model.config import load_config
    from batsusp.model.design import design_from_config

    cfg = load_config(BAD / "base.yaml")
    design_from_config(cfg)
    for i, spec in enumerate(cfg.inputs):
        load_input(spec, BAD, key=f"inputs[{i}]")
    load_input({"path": "records/good.csv"}, BAD)  # the records' good twin


@pytest.mark.parametrize("case", CASES, ids=[c["file"].removesuffix(".yaml").replace("records/", f"{c['command']}-") for c in CASES])
def test_bad_input_is_one_line_naming_the_key(tmp_path, case):
    out = tmp_path / "out"
    res = _run(_args(case, out))
    text = res.output
    assert "Traceback" not in text, text
    assert res.exit_code == 2, (res.exit_code, text, res.exception)
    lines = [line for line in text.splitlines() if line.strip()]
    assert len(lines) == 1, text
    assert lines[0].startswith("Error: "), text
    assert case["key"] in lines[0], (case["key"], lines[0])
    for word in case.get("also", []):
        assert word in lines[0], (word, lines[0])
    assert not out.exists(), "a bad input must not leave an output folder behind"


def test_cli_options_out_of_range_are_refused_by_click(tmp_path):
    cfg = DATA / "sweep_small.yaml"
    for args, key in [(["--chunk-size", "0"], "--chunk-size"), (["--workers", "-1"], "--workers"),
                      (["--workers", "0"], "--workers"), (["--scheduler", "tcp://127.0.0.1:1"], "--scheduler")]:
        res = _run(["sweep", cfg, "--dry-run", "--out", tmp_path / "o", *args])
        assert res.exit_code == 2, (args, res.output)
        assert "Traceback" not in res.output
        err = [line for line in res.output.splitlines() if line.startswith("Error: ")]
        assert len(err) == 1 and key in err[0], (args, res.output)
        assert not (tmp_path / "o").exists()
    res = _run(["tune-linear", cfg, "--out", tmp_path / "t", "--input-scale", "0"])
    assert res.exit_code == 2 and "--input-scale" in res.output and not (tmp_path / "t").exists()


def test_unreachable_dask_scheduler_is_one_line_within_10_s(tmp_path):
    pytest.importorskip("dask.distributed")
    cfg = BAD / "base.yaml"
    sweep_cfg = tmp_path / "sweep.yaml"
    data = yaml.safe_load(cfg.read_text())
    data["sweep"] = {"bump_stops.x.sheets": [2, 4]}
    sweep_cfg.write_text(yaml.safe_dump(data))
    out = tmp_path / "out"
    t0 = time.perf_counter()
    proc = subprocess.run([sys.executable, "-m", "batsusp.cli", "sweep", str(sweep_cfg), "--out", str(out),
                           "--executor", "dask", "--scheduler", "tcp://127.0.0.1:1"],
                          capture_output=True, text=True, timeout=60)
    elapsed = time.perf_counter() - t0
    assert elapsed < 10, elapsed
    assert proc.returncode == 2, proc.stderr
    assert "Traceback" not in proc.stderr + proc.stdout
    err = [line for line in proc.stderr.splitlines() if line.strip()]
    assert err == [err[0]] and err[0].startswith("Error: --scheduler: cannot reach tcp://127.0.0.1:1 within 5 s"), proc.stderr
    assert not out.exists()


def test_a_scheduler_address_that_answers_garbage_is_one_line(tmp_path):
    """Something listens at the address but does not speak Dask's protocol (a real socket that
    answers bytes of 0xff): still one line and exit 2, not Dask's traceback."""
    pytest.importorskip("dask.distributed")
    import socket
    import threading

    srv = socket.socket()
    srv.bind(("127.0.0.1", 0))
    srv.listen(4)

    def serve():
        while True:
            try:
                conn, _ = srv.accept()
                conn.sendall(b"\xff" * 64)
                time.sleep(0.2)
                conn.close()
            except OSError:
                return

    threading.Thread(target=serve, daemon=True).start()
    data = yaml.safe_load((BAD / "base.yaml").read_text())
    data["sweep"] = {"bump_stops.x.sheets": [2, 4]}
    (tmp_path / "sweep.yaml").write_text(yaml.safe_dump(data))
    address = f"tcp://127.0.0.1:{srv.getsockname()[1]}"
    t0 = time.perf_counter()
    try:
        res = _run(["sweep", tmp_path / "sweep.yaml", "--out", tmp_path / "out", "--executor", "dask",
                    "--scheduler", address])
    finally:
        srv.close()
    assert time.perf_counter() - t0 < 10
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
    err = [line for line in res.output.splitlines() if line.startswith("Error: ")]
    assert len(err) == 1 and err[0].startswith("Error: --scheduler: ") and address in err[0], res.output
    assert not (tmp_path / "out").exists()


def test_fully_pruned_sweep_exits_1_and_writes_nothing(tmp_path):
    out = tmp_path / "out"
    for extra in ([], ["--dry-run"]):
        res = _run(["sweep", DATA / "pruned_sweep.yaml", "--out", out, *extra])
        assert res.exit_code == 1, res.output
        assert "Traceback" not in res.output
        lines = [line for line in res.output.splitlines() if line.strip()]
        assert "removed       2 by bump stop stack + engage gap > clearance" in res.output
        err = [line for line in lines if line.startswith("Error: ")]
        assert len(err) == 1 and err[0].startswith("Error: the sweep space is empty after static pruning"), res.output
        assert lines[-1] == err[0]
        assert not out.exists()


def test_library_run_sweep_refuses_an_empty_space_before_writing(tmp_path):
    from batsusp.core.errors import EmptyResultError
    from batsusp.sweep import run_sweep

    with pytest.raises(EmptyResultError, match="empty after static pruning"):
        run_sweep(DATA / "pruned_sweep.yaml", tmp_path / "out")
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("args, key", [
    (["srs", "missing.parquet"], "FILE"),  # a .parquet that is not there: was pyarrow's traceback
    (["fds", "missing.parquet"], "FILE"),
    (["psd", "missing.parquet"], "FILE"),
    (["psd", "severe_shock", "--resolution", "0"], "--resolution"),  # was a ZeroDivisionError traceback
    (["psd", "severe_shock", "--resolution", "-1"], "--resolution"),  # was a spectrum of nonsense, exit 0
    (["fds", "severe_shock", "--f-max", "1e6"], "--f-max"),  # was resampled to 10 × f_max until out of memory
    (["srs", "severe_shock", "--f-max", "1001"], "--f-max"),  # above the shipped record's 1000 Hz Nyquist
])
def test_spectrum_commands_refuse_a_missing_file_and_bad_options_in_one_line(tmp_path, args, key):
    out = tmp_path / "out"
    res = _run([*args, "--out", out])
    assert "Traceback" not in res.output, res.output
    assert res.exit_code == 2, (res.exit_code, res.output, res.exception)
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"Error: {key}: "), res.output
    assert not out.exists()


@pytest.mark.parametrize("args, key", [
    (["nonexistent"], "NAME"),  # these said inputs[].standard, inputs[].bogus, battery.mass_kg: a config's keys
    (["sae-j2380"], "NAME"),
    (["r100-8c-shock", "--option", "bogus=1"], "--option bogus"),
    (["r100-8c-shock", "--option", "category=zz"], "--option category"),
    (["un38.3-t3", "--mass-kg", "-5"], "--mass-kg"),
])
def test_standards_show_names_its_own_arguments_in_its_errors(tmp_path, args, key):
    res = _run(["standards", "show", *args, "--out", tmp_path / "o"])
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith(f"Error: {key}: "), res.output
    assert not (tmp_path / "o").exists()


@pytest.mark.parametrize("command", [["report"], ["explore"], ["export-design"]])
def test_a_folder_with_no_sweep_is_named_as_out(tmp_path, command):
    """report, explore and export-design said '<folder> holds no sweep …' with no key."""
    args = [*command, tmp_path / "nothing"] + (["0123456789abcdef"] if command == ["export-design"] else [])
    res = _run(args)
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: OUT: ") and "holds no sweep" in lines[0], res.output


def test_calibrate_names_a_missing_record_as_record(tmp_path):
    """It said 'Error: inputs[]: input file … does not exist', a config's key."""
    res = _run(["calibrate", DATA / "sweep_small.yaml", tmp_path / "nosuch.csv", "--out", tmp_path / "o"])
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: RECORD: ") and "does not exist" in lines[0], res.output
    assert not (tmp_path / "o").exists()


def test_catalog_list_refuses_a_kind_that_contradicts_what():
    """'catalog list silicones --kind isolator' listed the isolators, exit 0."""
    res = _run(["catalog", "list", "silicones", "--kind", "isolator"])
    assert res.exit_code == 2 and "Traceback" not in res.output, res.output
    lines = [line for line in res.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("Error: --kind: "), res.output
    assert _run(["catalog", "list", "silicones", "--kind", "silicone"]).exit_code == 0
