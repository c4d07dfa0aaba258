"""A config's ``mission:`` block resolved against its inputs: how many times each input's record
is lived through over the battery's life (docs/durability.md).

A duty-cycle entry ``{input: NAME, count: N}`` is N passes of the input's record (a shock
record's events N times), ``{input: NAME, hours: H}`` is H hours of it (H·3600 / the record's
length passes: a stationary vibration's damage grows with its exposure). With ``years:`` the
entries are per year; without, totals over the life. Entries of one input add up.
"""

from __future__ import annotations

from dataclasses import dataclass

from ..core.errors import ConfigError

#: the cells' resonance (section 1.2): every mission reports its damage there, whatever ``at_hz`` adds
CELL_HZ = 35.0


@dataclass(frozen=True)
class Mission:
    """A resolved duty cycle: ``records`` input name → passes of its record over the life
    (inputs of the config not in the duty cycle are absent); ``q``, ``b`` the FDS's
    amplification and Basquin exponent; ``at_hz`` the frequencies the sweep reports: 35 Hz
    (:data:`CELL_HZ`), the mission's own and the ``max_damage_ratio`` requirement's."""

    records: dict
    q: float
    b: float
    at_hz: tuple
    years: float | None = None


def resolve_mission(cfg, inputs) -> Mission | None:
    """The :class:`Mission` of a config (``cfg.mission``, None gives None) over its loaded inputs.

    Parameters
    ----------
    cfg : batsusp.model.config.DesignConfig
    inputs : list of batsusp.inputs.records.TrayInput
        The config's inputs, loaded (their names and record lengths).

    Returns
    -------
    Mission or None

    Raises
    ------
    batsusp.core.errors.ConfigError
        ``mission.duty[i].input`` naming no input of the config (one line, the names allowed).

    Examples
    --------
    >>> from types import SimpleNamespace as NS
    >>> cfg = NS(mission=NS(years=10, q=10.0, b=6.0, at_hz=[35.0], duty=[
    ...     NS(input="typical_shock", count=500, hours=None), NS(input="vibration", hours=100, count=None)]),
    ...     requirements=None)
    >>> m = resolve_mission(cfg, [NS(name="typical_shock", duration_s=4.0), NS(name="vibration", duration_s=60.0)])
    >>> m.records
    {'typical_shock': 5000.0, 'vibration': 60000.0}
    """
    mc = getattr(cfg, "mission", None)
    if mc is None:
        return None
    by_name = {i.name: i for i in inputs}
    per = float(mc.years) if mc.years is not None else 1.0
    records: dict = {}
    for k, e in enumerate(mc.duty):
        inp = by_name.get(e.input)
        if inp is None:
            raise ConfigError(f"mission.duty[{k}].input: {e.input!r} is not an input of this config; "
                              f"allowed: {', '.join(by_name)}")
        n = float(e.count) if e.count is not None else float(e.hours) * 3600.0 / inp.duration_s
        records[e.input] = records.get(e.input, 0.0) + n * per
    at = [CELL_HZ, *(float(f) for f in mc.at_hz)]
    req = getattr(getattr(cfg, "requirements", None), "max_damage_ratio", None)
    if req is not None:
        at += [float(f) for f in req.at_hz]
    return Mission(records, float(mc.q), float(mc.b), tuple(sorted(set(at))), None if mc.years is None else float(mc.years))


def damage_key(freq_hz: float) -> str:
    """The column infix of a frequency: ``35hz``, ``12p5hz``."""
    return f"{freq_hz:g}".replace(".", "p") + "hz"
