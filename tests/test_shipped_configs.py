"""Every shipped config (``batsusp configs list``) runs with the commands its header names and
those that apply to it (issue 19): designs and modes (static), simulate (for real, under the
shortest input of each kind the config has, picked by name with ``--input``: stacked_standards'
3 h vibration tests would take minutes), sweep (``--dry-run``: the space, the pruning and the
estimate; the sweeps themselves are tests/test_sweep's), optimize-bumpstop and tune-linear
where the header names them (for real, every input), and simulate once more with a ``method:
frequency`` input (issue 17: that path ended in a traceback). Each ends with exit 0 and no
traceback."""

import copy
import json
import re
import shlex

import pytest
import yaml
from click.testing import CliRunner

from batsusp.cli import main
from batsusp.inputs.shipped import shipped_configs

from conftest import CONFIGS, config_dict

#: the commands a header may name that this walk runs (report needs a finished sweep)
COMMANDS = ("sweep", "simulate", "optimize-bumpstop", "tune-linear", "designs", "modes")
_CONFIG_ARG = re.compile(r"^configs/(\w+)\.yaml$")


def header_commands(text: str, key: str) -> list[tuple[str, str, tuple]]:
    """(command, config key, other arguments) of every `batsusp …` in backticks in a config's
    leading comment (lines joined), a command with no config naming this one (``key``)."""
    lines = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("#").strip())
    out = []
    for m in re.finditer(r"`batsusp ([^`]*)`", " ".join(lines)):
        args = shlex.split(m.group(1))
        if args[0] not in COMMANDS:
            continue
        named = [a for a in args[1:] if _CONFIG_ARG.match(a)]
        rest = [a for a in args[1:] if not _CONFIG_ARG.match(a)]
        if "--out" in rest:  # the walk writes into its own folder
            i = rest.index("--out")
            del rest[i:i + 2]
        out.append((args[0], _CONFIG_ARG.match(named[0]).group(1) if named else key, tuple(rest)))
    return out


def _shortest_per_kind(key: str) -> list:
    """The config's shortest input of each kind (shock, vibration), in the config's order."""
    from batsusp.inputs.records import config_inputs
    from batsusp.model.config import load_config

    cfg = load_config(key)
    pick: dict = {}
    for inp in config_inputs(cfg.inputs, base_dir=CONFIGS, mass_kg=cfg.battery.mass_kg):
        if inp.kind not in pick or inp.n < pick[inp.kind].n:
            pick[inp.kind] = inp
    return list(pick.values())


def _cases():
    seen = []
    for c in shipped_configs():
        applies = [("designs", c.key, ()), ("modes", c.key, ()), ("simulate", c.key, ())]
        if c.sweep:
            applies.append(("sweep", c.key, ()))
        for case in applies + header_commands(c.path.read_text(encoding="utf-8"), c.key):
            if case not in seen:
                seen.append(case)
    return seen


CASES = _cases()


def test_the_walk_covers_every_config_configs_list_shows_and_each_header_command():
    res = CliRunner().invoke(main, ["configs", "list", "--format", "json"])
    names = {r["name"] for r in json.loads(res.stdout)}
    assert names == {c for _, c, _ in CASES}
    named = {(cmd, c) for cmd, c, _ in CASES}
    assert {("optimize-bumpstop", "single_F"), ("tune-linear", "single_F"), ("optimize-bumpstop", "stacked_E"),
            ("tune-linear", "trade_thickness"), ("sweep", "stacked_standards")} <= named


@pytest.mark.parametrize("command,config,args", CASES, ids=[f"{c}-{cmd}{'-' if a else ''}{'_'.join(a)}"
                                                            for cmd, c, a in CASES])
def test_shipped_config_runs_with_its_command(tmp_path, command, config, args):
    argv = [command, f"configs/{config}.yaml", *args]
    if command == "sweep":
        argv.append("--dry-run")
    if command in ("simulate", "optimize-bumpstop", "tune-linear"):
        argv += ["--out", str(tmp_path / "out")]
    if command == "simulate":
        argv += [a for inp in _shortest_per_kind(config) for a in ("--input", inp.name)]
    res = CliRunner().invoke(main, argv)
    where = f"batsusp {' '.join(argv)}\n{res.output}"
    assert "Traceback" not in res.output and (res.exception is None or isinstance(res.exception, SystemExit)), where
    assert res.exit_code == 0, where


@pytest.mark.parametrize("config", sorted(c.key for c in shipped_configs()))
def test_shipped_config_simulates_a_frequency_method_input(tmp_path, config):
    # issue 17: simulate of a method: frequency input ended in a traceback (its report formatted
    # the time step the frequency method does not have); the config's design under CWV z
    data = copy.deepcopy(config_dict(f"{config}.yaml"))
    data.pop("sweep", None)
    data["inputs"] = [*data["inputs"], {"standard": "mil-std-810h-514.8-cwv", "axis": "z", "method": "frequency",
                                        "length_s": 1, "name": "cwv-frequency"}]  # the others stay: a mission names them
    path = tmp_path / f"{config}.yaml"
    path.write_text(yaml.safe_dump(data))
    res = CliRunner().invoke(main, ["simulate", str(path), "--input", "cwv-frequency", "--out", str(tmp_path / "out")])
    assert "Traceback" not in res.output and res.exit_code == 0, res.output
    assert "the frequency method over the full test" in res.output
