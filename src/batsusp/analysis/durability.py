"""A design's life damage over its mission: the FDS of the battery's response under each input
of the duty cycle, times the passes of that input's record over the life, added up
(docs/durability.md). ``simulate`` and the sweep both call :func:`mission_damage`, so the sum
and the ``max_damage_ratio`` judgement are one rule.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..core.tables import render
from ..core.units import G_M_S2
from ..model.mission import Mission, damage_key
from ..model.requirements import evaluate_damage
from .fds import fds, standard_fds
from .signals import srs_freqs

_AXES = "xyz"
#: the whole spectrum simulate writes: 1-200 Hz at 6 per octave, plus the mission's ``at_hz``
_F_MIN_HZ, _F_MAX_HZ, _PER_OCTAVE = 1.0, 200.0, 6


def mission_freqs(mission: Mission, whole: bool = True) -> np.ndarray:
    """The FDS frequencies of a mission: the whole spectrum (1-200 Hz, 6 per octave) with the
    mission's ``at_hz`` in it, or (``whole=False``, the sweep's) ``at_hz`` alone."""
    at = np.asarray(mission.at_hz, dtype=float)
    if not whole:
        return at
    return np.unique(np.concatenate([srs_freqs(_F_MIN_HZ, _F_MAX_HZ, _PER_OCTAVE), at]))


def response_fds(accel_body_m_s2, sample_rate_hz: float, mission: Mission, freqs_hz) -> np.ndarray:
    """(nf, 3) FDS of one record's battery response (body axes, m/s² in) at the mission's Q and
    b, ring-down included (:func:`batsusp.analysis.fds.fds`); NaN where the response is not
    finite (a diverged run)."""
    g = np.asarray(accel_body_m_s2, dtype=float) / G_M_S2
    return fds(g, sample_rate_hz, freqs_hz, mission.q, mission.b)


def reference_fds(cfg, mission: Mission, freqs_hz) -> np.ndarray | None:
    """The FDS of the ``max_damage_ratio`` requirement's reference test at ``freqs_hz`` (None
    without that requirement); its ``mass_kg`` defaults to the battery's."""
    req = getattr(getattr(cfg, "requirements", None), "max_damage_ratio", None)
    if req is None:
        return None
    ref = req.reference
    return standard_fds(ref.standard, ref.axis, freqs_hz, mission.q, mission.b,
                        mass_kg=ref.mass_kg if ref.mass_kg is not None else cfg.battery.mass_kg,
                        key="requirements.max_damage_ratio.reference", **ref.options)


@dataclass
class MissionDamage:
    """The life damage of one design: ``life`` (nf, 3) per body axis at ``freqs_hz``,
    ``by_input`` input name → its (nf, 3) share, ``reference`` (nf,) the requirement's test FDS
    (or None), and the requirement's ``margins`` and failure ``reasons``."""

    freqs_hz: np.ndarray
    life: np.ndarray
    by_input: dict
    records: dict
    reference: np.ndarray | None = None
    margins: dict = field(default_factory=dict)
    reasons: list = field(default_factory=list)

    def _at(self, at_hz):
        keep = None if at_hz is None else {float(f) for f in at_hz}
        return [(j, f) for j, f in enumerate(self.freqs_hz) if keep is None or float(f) in keep]

    def columns(self, at_hz=None) -> dict:
        """The sweep's scalar columns of the design: ``life_damage_<f>hz_<axis>`` at each of
        ``at_hz`` (default: every frequency), and the requirement's margins."""
        out = {f"life_damage_{damage_key(f)}_{a}": float(self.life[j, c])
               for j, f in self._at(at_hz) for c, a in enumerate(_AXES)}
        return {**out, **self.margins}

    def input_columns(self, name: str, at_hz=None) -> dict:
        """One input's share as the columns ``damage_<f>hz_<axis>`` (0 for an input outside
        the duty cycle) and ``mission_records``, the passes of its record over the life."""
        share = self.by_input.get(name)
        return {"mission_records": float(self.records.get(name, 0.0)),
                **{f"damage_{damage_key(f)}_{a}": 0.0 if share is None else float(share[j, c])
                   for j, f in self._at(at_hz) for c, a in enumerate(_AXES)}}

    def frame(self):
        """Every frequency as a DataFrame: ``f_n_hz``, ``life_damage_{x,y,z}``, each input's
        ``<input>_damage_{x,y,z}`` and ``reference_damage`` (with the requirement)."""
        import pandas as pd

        cols = {"f_n_hz": self.freqs_hz, **{f"life_damage_{a}": self.life[:, c] for c, a in enumerate(_AXES)}}
        for name, share in self.by_input.items():
            cols.update({f"{name}_damage_{a}": share[:, c] for c, a in enumerate(_AXES)})
        if self.reference is not None:
            cols["reference_damage"] = self.reference
        return pd.DataFrame(cols)


def mission_damage(design, mission: Mission, fds_by_input: dict, freqs_hz, reference=None) -> MissionDamage:
    """Sum one design's per-record FDS over its mission and judge ``max_damage_ratio``.

    Parameters
    ----------
    design : batsusp.model.design.Design
        Its ``requirements`` give the limit (:func:`batsusp.model.requirements.evaluate_damage`).
    mission : Mission
    fds_by_input : dict
        Input name → (nf, 3) FDS of one pass of that input's record (:func:`response_fds`);
        every input of the mission must be there.
    freqs_hz : (nf,) array
    reference : (nf,) array, optional
        The reference test's FDS (:func:`reference_fds`).

    Returns
    -------
    MissionDamage
        D_life = Σ_inputs records · D_record (docs/durability.md (7)).
    """
    f = np.asarray(freqs_hz, dtype=float)
    by_input = {name: mission.records[name] * np.asarray(fds_by_input[name], dtype=float) for name in mission.records}
    life = sum(by_input.values(), np.zeros((f.size, 3)))
    out = MissionDamage(f, life, by_input, dict(mission.records), reference)
    req = getattr(design, "requirements", None)
    if req is not None and req.max_damage_ratio:
        out.margins, out.reasons = evaluate_damage(req, f, life, reference)
    return out


class MissionRun:
    """The mission of ``simulate``: collects the FDS of each run of the duty cycle's inputs
    (:meth:`add`, so that no history is kept), then sums and judges them (:meth:`finish`),
    writing ``damage.csv`` and ``damage.png`` (every frequency) and amending each run's
    ``summary.json``: its ``mission`` columns (those of a sweep row, at the mission's
    ``at_hz``) and, when the design
    breaks ``max_damage_ratio``, its ``feasible`` and ``reasons``, as the sweep does.

    Parameters
    ----------
    design : batsusp.model.design.Design
    cfg : batsusp.model.config.DesignConfig
        With a ``mission:`` block.
    inputs : list of TrayInput
        Every input of the config (the duty cycle's names and record lengths).
    """

    def __init__(self, design, cfg, inputs):
        from ..model.mission import resolve_mission

        self.design = design
        self.mission = resolve_mission(cfg, inputs)
        self.freqs_hz = mission_freqs(self.mission)
        self.reference = reference_fds(cfg, self.mission, self.freqs_hz)
        self.fds: dict = {}
        self.summaries: dict = {}  # input name -> (summary, path)

    def add(self, res, summary: dict, path) -> None:
        """One run of ``simulate`` (its :class:`batsusp.analysis.simulation.SimResult`), its summary and where it is."""
        name = res.input.name
        self.summaries[name] = (summary, path)
        if name in self.mission.records:
            self.fds[name] = response_fds(res.accel_body_m_s2, res.input.sample_rate_hz, self.mission, self.freqs_hz)

    def finish(self, out_dir) -> tuple[list[str], list]:
        """Sum, judge and write; returns (lines to print, files written)."""
        from pathlib import Path

        from .simulation import write_summary
        from .spectra import Spectrum, write_spectrum

        missing = [n for n in self.mission.records if n not in self.fds]
        req = self.design.requirements
        judged = req is not None and bool(req.max_damage_ratio)
        if missing:
            reasons = ([f"requirement max_damage_ratio: not computed (the duty cycle's {', '.join(missing)} not run)"]
                       if judged else [])
            lines = [f"Mission damage not computed: the duty cycle's {', '.join(missing)} not run (run every input)"]
            md, files = None, []
        else:
            md = mission_damage(self.design, self.mission, self.fds, self.freqs_hz, self.reference)
            reasons = md.reasons
            table = mission_table(md, self.mission, self.design)
            lines = [render(table)]
            spec = Spectrum(self.design.name, table, md.frame(), _figure(md, self.mission, self.design.name))
            files = write_spectrum(spec, Path(out_dir), "damage")
        for name, (summary, path) in self.summaries.items():
            if md is not None:
                summary["mission"] = {**md.input_columns(name, self.mission.at_hz), **md.columns(self.mission.at_hz)}
                summary.setdefault("requirement_margins", {}).update(md.margins)
            if reasons:
                summary["reasons"] = [*summary["reasons"], *reasons]
                summary["feasible"] = False
                summary["meets_requirements"] = False
            if md is not None or reasons:
                write_summary(summary, path)
        return lines, files


def mission_table(md: MissionDamage, mission: Mission, design):
    """The mission's damage at its ``at_hz`` as a :class:`batsusp.core.tables.Table`: the life
    damage per axis, each input's share of it on the largest axis, the reference and the margins."""
    from ..core.tables import Column, Table

    rows, at = [], [float(f) for f in mission.at_hz]
    for j, f in enumerate(md.freqs_hz):
        if float(f) not in at:
            continue
        row = {"f_n_hz": float(f), **{f"life_damage_{a}": float(md.life[j, c]) for c, a in enumerate(_AXES)}}
        row.update({f"{name}_share": float(share[j].max() / md.life[j].max()) if md.life[j].max() > 0 else 0.0
                    for name, share in md.by_input.items()})
        if md.reference is not None:
            row["reference_damage"] = float(md.reference[j])
        rows.append(row)
    cols = [Column("f_n_hz", "f_n", "Hz", ".1f"), *[Column(f"life_damage_{a}", f"life {a}", f"g^{mission.b:g}", ".3e") for a in _AXES],
            *[Column(f"{n}_share", n, "share", ".2f") for n in md.by_input]]
    if md.reference is not None:
        cols.append(Column("reference_damage", "reference", f"g^{mission.b:g}", ".3e"))
    years = f" over {mission.years:g} years" if mission.years else ""
    notes = [f"  {k}: {v:+.3g} ({'holds' if v >= 0 else 'FAILS'})" for k, v in md.margins.items()]
    return Table("mission", rows, cols, title=f"Mission damage of {design.name}{years} (FDS of the battery response, "
                 f"Q = {mission.q:g}, b = {mission.b:g}; share: each input's part on the largest axis):", notes=notes)


def _figure(md: MissionDamage, mission: Mission, name: str):
    from .plots import plot_fds

    curves = {"life": md.life, **{n: s for n, s in md.by_input.items()}}
    ref = None if md.reference is None else np.repeat(md.reference[:, None], 3, axis=1)
    return plot_fds(md.freqs_hz, ref, curves, f"Mission damage — {name}", mission.b, labels=("reference test", "life"))
