"""The design space of a config: its ``sweep:`` axes (dotted key paths → lists of values)."""

from __future__ import annotations

from .catalog import Isolator
from .config import DesignConfig
from .design import resolve_isolator


def _part_specs(cfg: DesignConfig) -> list:
    sweep = cfg.sweep or {}
    parts = sweep.get("isolator.part", [cfg.isolator.part])
    if not isinstance(parts, list) or not parts:
        from .errors import ConfigError

        raise ConfigError("sweep.isolator.part: needs a non-empty list of catalogue parts")
    return parts


def config_parts(cfg: DesignConfig) -> list[Isolator]:
    """The isolator parts a config names: its ``sweep: isolator.part`` list, else its one part."""
    return [resolve_isolator(p) for p in _part_specs(cfg)]


def static_result(cfg: DesignConfig):
    """Static feasibility (Eq 7-1/7-3, Eq 7-2) of every part and layout count the config names."""
    from .feasibility import static_designs
    from .units import IN_M

    return static_designs(cfg.assembly, config_parts(cfg), cfg.battery.mass_kg,
                          None if cfg.isolator_bay_in is None else cfg.isolator_bay_in * IN_M,
                          cfg.clearance_in.x * IN_M)


def static_space(cfg: DesignConfig) -> list:
    """``(label, StaticDesign, Design)`` for every statically feasible isolator design of the
    config's parts (Tables 7-1/7-3), each with the config's bump stops and damping."""
    import copy

    from .design import design_from_config

    spec_of = {resolve_isolator(p).part: p for p in _part_specs(cfg)}
    out = []
    for sd in static_result(cfg).feasible:
        c = copy.deepcopy(cfg)
        c.isolator.part = spec_of[sd.part]
        c.isolator.points = list(sd.sim_points)
        c.isolator.count = None
        c.name = f"{cfg.name}-{sd.label}"
        out.append((sd.label, sd, design_from_config(c)))
    return out
