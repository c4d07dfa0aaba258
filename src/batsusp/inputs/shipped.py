"""The shipped configs: list them, resolve a config argument to one, copy one out to edit.

The configs live in package data (``configs/`` at the repository root, ``batsusp/data/configs`` in a wheel, or ``$BATSUSP_DATA/configs``; see
:mod:`batsusp.core.paths`). A config argument that names an existing file is that file. One that
does not exist, is relative, and is a shipped config's name in one of the forms ``NAME``,
``NAME.yaml`` or ``configs/NAME.yaml`` is that shipped config, so ``batsusp sweep
configs/stacked.yaml`` works from the repository root, from any other folder, and from a wheel.
A file of yours of the same name always wins.
"""

from __future__ import annotations

import shutil
from dataclasses import dataclass
from pathlib import Path, PurePath

import yaml

from ..core.errors import BatsuspError
from ..core.paths import configs_dir

_SUFFIX = ".yaml"
_DESCRIPTION_CHARS = 90


@dataclass(frozen=True)
class ShippedConfig:
    key: str            # file stem: what `batsusp configs copy` and a config argument take
    path: Path
    name: str           # the config's own `name:`
    assembly: str
    sweep: bool         # has a `sweep:` space (for `batsusp sweep`) or is one design
    description: str    # first sentence of the leading comment, shortened to one line


def shipped_key(path) -> str | None:
    """The shipped config a non-existent relative ``path`` names (``NAME``, ``NAME.yaml``,
    ``configs/NAME.yaml``), else None."""
    p = PurePath(path)
    if p.is_absolute() or not p.parts:
        return None
    if not (len(p.parts) == 1 or (len(p.parts) == 2 and p.parts[0] == "configs")):
        return None
    if p.suffix not in ("", _SUFFIX):
        return None
    key = p.name[: -len(_SUFFIX)] if p.suffix == _SUFFIX else p.name
    return key if (configs_dir() / f"{key}{_SUFFIX}").is_file() else None


def resolve_config(path) -> Path:
    """``path`` itself when it exists, else the shipped config it names, else ``path`` (so the
    caller's "does not exist" error names what the user typed)."""
    p = Path(path)
    if p.exists():
        return p
    key = shipped_key(p)
    return configs_dir() / f"{key}{_SUFFIX}" if key else p


def _description(text: str) -> str:
    lines = []
    for line in text.splitlines():
        if not line.startswith("#"):
            break
        lines.append(line.lstrip("#").strip())
    para = " ".join(lines).strip()
    for i, ch in enumerate(para):
        if ch == "." and (i + 1 == len(para) or para[i + 1] == " "):
            para = para[: i + 1]
            break
    if len(para) > _DESCRIPTION_CHARS:
        para = para[: _DESCRIPTION_CHARS - 1].rsplit(" ", 1)[0].rstrip(",;:(") + "…"
    return para


def shipped_configs() -> list[ShippedConfig]:
    """Every shipped config, by file name."""
    folder = configs_dir()
    if not folder.is_dir():
        raise BatsuspError(f"no shipped configs: {folder} is not a folder (is BATSUSP_DATA right?)")
    out = []
    for path in sorted(folder.glob(f"*{_SUFFIX}")):
        text = path.read_text(encoding="utf-8")
        raw = yaml.safe_load(text) or {}
        out.append(ShippedConfig(path.stem, path, str(raw.get("name", path.stem)), str(raw.get("assembly", "?")),
                                 bool(raw.get("sweep")), _description(text)))
    return out


def _shipped_config(name: str) -> ShippedConfig:
    key = shipped_key(name)
    for c in shipped_configs():
        if c.key == key:
            return c
    raise BatsuspError(f"{name!r} is no shipped config; allowed: "
                       + ", ".join(c.key for c in shipped_configs()) + " (see `batsusp configs list`)")


def _file_inputs(raw: dict) -> list[str]:
    """The relative file paths among a config's inputs (strings with a suffix, ``{path: …}``)."""
    from .records import SHIPPED

    specs = list(raw.get("inputs") or [])
    swept = (raw.get("sweep") or {}).get("inputs")
    if isinstance(swept, list):
        specs += [s for value in swept if isinstance(value, list) for s in value]
    out = []
    for spec in specs:
        path = spec.get("path") if isinstance(spec, dict) else spec
        if isinstance(path, str) and path not in SHIPPED and PurePath(path).suffix and not PurePath(path).is_absolute():
            out.append(path)
    return sorted(set(out))


def copy_config(name: str, dest: str | Path, force: bool = False) -> list[Path]:
    """Copy the shipped config ``name`` to ``dest`` (a file, or a folder to put ``NAME.yaml`` in),
    byte for byte with its comments, and the input files it names by relative path beside it
    at the same relative paths, so it runs from there. Refuses to overwrite unless ``force``.
    Returns the files written, the config first."""
    cfg = _shipped_config(name)
    folder = Path(dest).is_dir() or str(dest).endswith(("/", "\\"))  # Path() drops a trailing slash
    dest = Path(dest)
    target = dest / cfg.path.name if folder else dest
    raw = yaml.safe_load(cfg.path.read_text(encoding="utf-8")) or {}
    pairs = [(cfg.path, target)]
    for rel in _file_inputs(raw):
        if ".." in PurePath(rel).parts:
            raise BatsuspError(f"{cfg.key}: input file {rel!r} lies outside the configs folder; copy it by hand")
        src = cfg.path.parent / rel
        if src.is_file():
            pairs.append((src, target.parent / rel))
    if not force:
        for _, out in pairs:
            if out.exists():
                raise BatsuspError(f"{out} exists; pass --force to overwrite it")
    for src, out in pairs:
        out.parent.mkdir(parents=True, exist_ok=True)
        shutil.copyfile(src, out)
    return [out for _, out in pairs]


def configs_table():
    """The shipped configs as the table ``batsusp configs list`` prints (:class:`batsusp.core.tables.Table`):
    the name to pass, assembly, design or sweep, description."""
    from ..core.tables import Column, Table

    rows = [{"name": c.key, "assembly": c.assembly, "kind": "sweep" if c.sweep else "design", "description": c.description}
            for c in shipped_configs()]
    return Table("configs", rows, [Column(k, align="<") for k in ("name", "assembly", "kind", "description")])
