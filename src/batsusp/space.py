"""The design space of a config: its ``sweep:`` axes (dotted key paths → lists of values)."""

from __future__ import annotations

from .catalog import Isolator
from .config import DesignConfig
from .design import resolve_isolator


def config_parts(cfg: DesignConfig) -> list[Isolator]:
    """The isolator parts a config names: its ``sweep: isolator.part`` list, else its one part."""
    sweep = cfg.sweep or {}
    parts = sweep.get("isolator.part", [cfg.isolator.part])
    if not isinstance(parts, list) or not parts:
        from .errors import ConfigError

        raise ConfigError("sweep.isolator.part: needs a non-empty list of catalogue parts")
    return [resolve_isolator(p) for p in parts]
