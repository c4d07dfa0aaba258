"""Where the shipped data comes from: a checkout (editable install) reads the top-level
``catalogs/ configs/ inputs/`` in place; an installed wheel carries them as ``batsusp/data``
(setup.py's build hook) and never looks at a repository around it; BATSUSP_DATA replaces both;
shipped configs are listed, copied and named. ``.ci/run`` builds and installs the real wheel."""

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml
from click.testing import CliRunner

import batsusp
from batsusp.cli import main
from batsusp.core import paths
from batsusp.inputs.records import half_sine, write_parquet
from batsusp.inputs.shipped import resolve_config, shipped_configs, shipped_key
from batsusp.model.config import load_config

PACKAGE = Path(batsusp.__file__).resolve().parent
REPO = Path(__file__).resolve().parents[1]
SKIP = shutil.ignore_patterns("__pycache__", "*.pyc")


def _data_copy(target: Path, *skip: str) -> Path:
    """The repository's data folders copied to ``target`` (the layout of a wheel's batsusp/data)."""
    for name in paths.DATA_FOLDERS:
        shutil.copytree(REPO / name, target / name, ignore=shutil.ignore_patterns("__pycache__", "*.pyc", *skip))
    return target


def test_a_checkout_reads_the_top_level_data_in_place(monkeypatch):
    """One copy in git: the top-level folders, read in place by an editable install."""
    monkeypatch.delenv(paths.ENV_VAR, raising=False)
    assert not (PACKAGE / "data").exists()
    assert paths.data_root() == REPO
    for folder in (paths.catalog_dir(), paths.configs_dir(), paths.inputs_dir()):
        assert folder.is_dir() and folder.parent == REPO


def test_the_build_hook_and_the_sdist_carry_every_data_folder():
    """setup.py copies the folders paths reads, and MANIFEST.in puts them in the sdist it builds from."""
    hook = (REPO / "setup.py").read_text()
    manifest = (REPO / "MANIFEST.in").read_text().split()
    assert f"DATA_FOLDERS = {paths.DATA_FOLDERS!r}" in hook
    for name in paths.DATA_FOLDERS:
        assert manifest[manifest.index(name) - 1] == "graft"


def test_a_copied_package_reads_its_own_data(tmp_path):
    """The package copied alone into a folder with its data as a wheel lays it out in
    site-packages (nothing around it) finds its catalogues and configs; parents[2] of it would
    be ``tmp_path``."""
    site = tmp_path / "site"
    shutil.copytree(PACKAGE, site / "batsusp", ignore=SKIP)
    _data_copy(site / "batsusp" / "data")
    work = tmp_path / "empty"
    work.mkdir()
    env = {k: v for k, v in os.environ.items() if k != paths.ENV_VAR}
    env["PYTHONPATH"] = str(site)
    probe = ("import batsusp, batsusp.core.paths as p, batsusp.inputs.shipped as s; "
             "print(batsusp.__file__); print(p.data_root()); print(s.resolve_config('configs/stacked.yaml'))")
    out = subprocess.run([sys.executable, "-c", probe], cwd=work, env=env, capture_output=True, text=True, check=True)
    where, root, stacked = out.stdout.split("\n")[:3]
    assert Path(where).parent == site / "batsusp"
    assert Path(root) == site / "batsusp" / "data"
    assert Path(stacked) == site / "batsusp" / "data" / "configs" / "stacked.yaml"
    cli = [sys.executable, "-c", "from batsusp.cli import main; main()"]
    out = subprocess.run(cli + ["catalog", "list", "silicones"], cwd=work, env=env, capture_output=True, text=True)
    assert out.returncode == 0, out.stderr
    assert "HT-1250" in out.stdout


def test_batsusp_data_replaces_the_whole_root(tmp_path, monkeypatch):
    data = _data_copy(tmp_path / "data", "*.py")
    sheets = data / "catalogs" / "silicones" / "bisco_sheets.csv"
    row = next(line for line in sheets.read_text().splitlines() if line.startswith("HT-1250,"))
    sheets.write_text(sheets.read_text() + row.replace("HT-1250", "HT-9950") + "\n")
    (data / "configs" / "stacked.yaml").unlink()
    monkeypatch.setenv(paths.ENV_VAR, str(data))
    assert paths.catalog_dir() == data / "catalogs"
    out = CliRunner().invoke(main, ["catalog", "list", "silicones"])
    assert out.exit_code == 0 and "HT-9950" in out.output
    keys = [c.key for c in shipped_configs()]
    assert "stacked" not in keys and "stacked_E" in keys
    monkeypatch.chdir(tmp_path)
    out = CliRunner().invoke(main, ["designs", "configs/stacked.yaml"])
    assert out.exit_code == 2 and "does not exist" in out.output
    monkeypatch.delenv(paths.ENV_VAR)
    assert "HT-9950" not in CliRunner().invoke(main, ["catalog", "list", "silicones"]).output


def test_configs_list_names_every_shipped_config():
    out = CliRunner().invoke(main, ["configs", "list"])
    assert out.exit_code == 0, out.output
    lines = out.output.splitlines()
    assert lines[0].split() == ["name", "assembly", "kind", "description"]
    rows = {line.split()[0]: line.split()[1:3] for line in lines[1:]}
    assert rows["stacked_E"] == ["stacked", "design"]
    assert rows["single"] == ["single", "sweep"]
    assert set(rows) == {p.stem for p in paths.configs_dir().glob("*.yaml")}
    e = next(c for c in shipped_configs() if c.key == "stacked_E")
    assert e.name == "stacked-E" and e.description.startswith("Stacked battery, Design E")
    assert all("\n" not in c.description and len(c.description) <= 90 for c in shipped_configs())


def test_a_shipped_config_is_named_from_anywhere(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    shipped = paths.configs_dir() / "stacked.yaml"
    for arg in ("configs/stacked.yaml", "stacked.yaml", "stacked"):
        assert resolve_config(arg) == shipped
        assert load_config(arg).name == "stacked"
    for arg in ("other/stacked.yaml", "stacked.yml", str(tmp_path / "stacked.yaml"), "configs/nope.yaml"):
        assert shipped_key(arg) is None and resolve_config(arg) == Path(arg)
    out = CliRunner().invoke(main, ["designs", "configs/single.yaml", "--format", "json"])
    assert out.exit_code == 0 and len(json.loads(out.output)["feasible"]) == 6
    # a file of the user's always wins over the shipped one of the same name
    mine = yaml.safe_load(shipped.read_text())
    mine["name"] = "mine"
    (tmp_path / "configs").mkdir()
    (tmp_path / "configs" / "stacked.yaml").write_text(yaml.safe_dump(mine))
    assert load_config("configs/stacked.yaml").name == "mine"
    assert load_config("stacked").name == "stacked"


def test_configs_copy_writes_the_file_and_refuses_to_overwrite(tmp_path):
    runner = CliRunner()
    out = runner.invoke(main, ["configs", "copy", "stacked_E", str(tmp_path)])
    assert out.exit_code == 0, out.output
    target = tmp_path / "stacked_E.yaml"
    assert target.read_bytes() == (paths.configs_dir() / "stacked_E.yaml").read_bytes()  # comments and all
    target.write_text("edited")
    out = runner.invoke(main, ["configs", "copy", "stacked_E", str(target)])
    assert out.exit_code == 2 and "--force" in out.output and target.read_text() == "edited"
    out = runner.invoke(main, ["configs", "copy", "configs/stacked_E.yaml", str(target), "--force"])
    assert out.exit_code == 0 and target.read_text().startswith("# Stacked battery")
    out = runner.invoke(main, ["configs", "copy", "single_F", str(tmp_path / "new" / "mine.yaml")])
    assert out.exit_code == 0 and load_config(tmp_path / "new" / "mine.yaml").name == "single-F"
    out = runner.invoke(main, ["configs", "copy", "nope", str(tmp_path)])
    assert out.exit_code == 2 and "stacked_E" in out.output


def test_a_copied_config_with_a_file_input_simulates_from_its_new_place(tmp_path, monkeypatch):
    """A shipped config naming a record by relative path takes the record along, so it runs
    from DEST (here with a 0.1 s record, to be quick)."""
    data = _data_copy(tmp_path / "data", "*.py", "*.parquet")
    (data / "records").mkdir()
    write_parquet(half_sine(axis="z", peak_g=20.0, length_s=0.1), data / "records" / "short.parquet")
    cfg = yaml.safe_load((data / "configs" / "stacked_E.yaml").read_text())
    cfg.update(name="short", inputs=["../records/short.parquet"])
    (data / "configs" / "outside.yaml").write_text(yaml.safe_dump(cfg))
    shutil.copy(data / "records" / "short.parquet", data / "configs" / "short.parquet")
    cfg["inputs"] = [{"path": "short.parquet", "kind": "shock"}]
    (data / "configs" / "short.yaml").write_text(yaml.safe_dump(cfg))
    monkeypatch.setenv(paths.ENV_VAR, str(data))
    dest = tmp_path / "dest"
    out = CliRunner().invoke(main, ["configs", "copy", "short", str(dest) + "/"])
    assert out.exit_code == 0, out.output
    assert (dest / "short.yaml").exists() and (dest / "short.parquet").exists()
    out = CliRunner().invoke(main, ["configs", "copy", "outside", str(dest)])
    assert out.exit_code == 2 and "outside the configs folder" in out.output
    monkeypatch.delenv(paths.ENV_VAR)
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    out = CliRunner().invoke(main, ["simulate", str(dest / "short.yaml"), "--out", "out"])
    assert out.exit_code == 0, out.output
    summary = json.loads((elsewhere / "out" / "summary.json").read_text())
    assert summary["peak_input_g"]["z"] == pytest.approx(20.0, rel=1e-6)
