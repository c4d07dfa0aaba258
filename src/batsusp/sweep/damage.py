"""The mission's life damage in the sweep (a config with ``mission:``, docs/durability.md).

The sweep's kernel keeps no time history, and the FDS needs one. So after a chunk's rows are
made, each design is run again through the same batched kernel (:func:`batsusp.sweep.batch.run_batch`,
the same compiled arrays and RK4 substeps as its row) under each input of the duty cycle,
this time keeping the battery's acceleration, and the FDS at the mission's ``at_hz`` is taken
of it. A design whose row says no stop was touched (at any RK4 stage) moves exactly as its
design without stops, so those share one run per (stop-less design, stiffness set, substeps),
as the vibration runs do; the others run alone. The cost is one more kernel run per design and
mission input whose stops engage (benchmarks/README.md, "Mission damage").
"""

from __future__ import annotations

import dataclasses

from ..analysis.durability import mission_damage, mission_freqs, reference_fds, response_fds
from ..core.units import G_M_S2
from ..model.design import compile_design, stiffness_set_for
from ..model.mission import resolve_mission
from ..model.space import design_id, design_params
from ..model.steps import plan_steps
from .batch import make_batch, run_batch
from .vibration import VIB_BATCH


def check_mission(cfg, inputs) -> None:
    """Resolve the mission and its reference FDS once, so that a bad name fails the plan (one
    line naming the key) before any chunk runs."""
    mission = resolve_mission(cfg, inputs)
    if mission is not None:
        reference_fds(cfg, mission, mission_freqs(mission, whole=False))


def _record_damage(designs, rows, inp, mission, freqs) -> list:
    """Per design, the (nf, 3) FDS of one pass of ``inp`` (its rows ``rows``, in design order)."""
    jobs: dict = {}
    for i, (d, row) in enumerate(zip(designs, rows)):
        s = stiffness_set_for(d, inp.kind)
        arrays = compile_design(d, s)
        sub = plan_steps(d, arrays, inp.dt_s).substeps
        if d.bumps and not row["stop_touched"] and row["method"] == "time" and row["substeps"] == sub:
            free = dataclasses.replace(d, bumps={})
            key = ("free", design_id(design_params(free)), s, sub)
            jobs.setdefault(key, [free, s, sub, None, []])[4].append(i)
        else:
            jobs[("own", i)] = [d, s, sub, arrays, [i]]
    out = [None] * len(designs)
    todo = list(jobs.values())
    for start in range(0, len(todo), VIB_BATCH):
        part = todo[start:start + VIB_BATCH]
        batch = make_batch([j[0] for j in part], [j[1] for j in part],
                           arrays=[j[3] if j[3] is not None else compile_design(j[0], j[1]) for j in part],
                           substeps=[j[2] for j in part])
        r = run_batch(batch, inp, keep_history=True)
        for k, job in enumerate(part):
            d = response_fds(r.hist_g[k] * G_M_S2, inp.sample_rate_hz, mission, freqs)
            for i in job[4]:
                out[i] = d
    return out


def add_damage_columns(rows: list, designs: list, inputs: list, cfg) -> None:
    """The mission's columns on every row of a chunk (in place; rows in the order of
    :func:`batsusp.sweep.rows.evaluate_designs`: input by input, designs in order).

    Every row gains ``mission_records`` and ``damage_<f>hz_<axis>`` (its input's share of the
    life damage at each of the mission's ``at_hz``) and ``life_damage_<f>hz_<axis>`` (the
    design's total). Under ``max_damage_ratio`` every row of a design also gets the margin
    ``margin_max_damage_ratio_<axis>``; a design that fails it (or whose damage is not
    finite) fails on every row, with the reason, as ``simulate`` does.
    """
    mission = resolve_mission(cfg, inputs)
    freqs = mission_freqs(mission, whole=False)
    reference = reference_fds(cfg, mission, freqs)
    n = len(designs)
    per_input = {inp.name: _record_damage(designs, rows[k * n:(k + 1) * n], inp, mission, freqs)
                 for k, inp in enumerate(inputs) if inp.name in mission.records}
    for i, d in enumerate(designs):
        md = mission_damage(d, mission, {name: per[i] for name, per in per_input.items()}, freqs, reference)
        design_cols = md.columns()
        for k, inp in enumerate(inputs):
            row = rows[k * n + i]
            row.update(md.input_columns(inp.name))
            row.update(design_cols)
            if md.reasons:
                row["feasible"] = False
                row["meets_requirements"] = False
                row["reasons"] = "; ".join(filter(None, [row["reasons"], *md.reasons]))
