"""Planning a sweep: read and validate the config, enumerate and prune its space, load its
inputs, cut the designs into chunks; and estimate the run time before running it."""

from __future__ import annotations

import hashlib
import json
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..analysis import signals as analysis
from ..core.errors import BatsuspError, ConfigError
from ..inputs.records import TrayInput, load_input
from ..inputs.shipped import resolve_config
from ..model.config import DesignConfig, load_yaml, parse_config
from ..model.design import compile_design, stiffness_set_for
from ..model.space import Space, build_space
from ..model.steps import plan_steps
from .batch import SRS_F_MAX_HZ, SRS_F_MIN_HZ, SRS_PER_OCTAVE, make_batch, run_batch
from .rows import evaluate_designs
from .store import catalog_hashes, input_hashes, sha256_file

DEFAULT_CHUNK = 256


@dataclass
class SweepPlan:
    cfg: DesignConfig
    raw: dict
    space: Space
    inputs: list
    chunk_size: int
    config_hash: str
    srs_freqs_hz: list
    catalog_hashes: dict
    input_hashes: dict
    config_dir: str = ""

    @property
    def n_chunks(self) -> int:
        return (len(self.space) + self.chunk_size - 1) // self.chunk_size

    def chunk_range(self, index: int) -> tuple[int, int]:
        start = index * self.chunk_size
        return start, min(len(self.space), start + self.chunk_size)


def plan_sweep(config_path, chunk_size: int = DEFAULT_CHUNK) -> SweepPlan:
    """Read, validate, enumerate and prune a sweep config; load its inputs.

    Parameters
    ----------
    config_path : str or path
        A sweep config (or a shipped config's name).
    chunk_size : int
        Designs per chunk.

    Returns
    -------
    SweepPlan
        ``space`` (the pruned designs: ``len(plan.space)``, ``plan.space.pruned`` by rule),
        ``inputs``, ``n_chunks`` and the hashes the manifest records.

    Raises
    ------
    batsusp.core.errors.ConfigError
        One line naming the config key or sweep axis at fault.

    Examples
    --------
    >>> from batsusp import plan_sweep
    >>> plan = plan_sweep("stacked")
    >>> plan.space.total, len(plan.space), [i.name for i in plan.inputs]
    (6144, 6144, ['severe_shock', 'typical_shock', 'vibration'])
    """
    return plan_from_config(load_yaml(config_path), resolve_config(config_path).resolve().parent, chunk_size,
                            source=str(config_path))


def plan_from_config(raw: dict, base_dir: Path, chunk_size: int = DEFAULT_CHUNK, source: str = "config") -> SweepPlan:
    """:func:`plan_sweep` for a config already read (file inputs resolve against ``base_dir``)."""
    cfg = parse_config(raw, source=source)
    base_dir = Path(base_dir)
    if not cfg.sweep:
        raise ConfigError("sweep: the config has no sweep: mapping (key paths → lists of values)")
    if chunk_size < 1:
        raise BatsuspError("--chunk-size must be ≥ 1")
    space = build_space(cfg, raw)
    inputs = [load_input(s, base_dir=base_dir, key=f"inputs[{i}]", mass_kg=cfg.battery.mass_kg) for i, s in enumerate(cfg.inputs)]
    names = [i.name for i in inputs]
    if len(set(names)) != len(names):
        raise ConfigError(f"inputs: names repeat ({names}); give each input a distinct name")
    if cfg.mission is not None:  # a bad input name or reference test fails here, before any chunk
        from .damage import check_mission

        check_mission(cfg, inputs)
    freqs = [float(f) for f in analysis.srs_freqs(SRS_F_MIN_HZ, SRS_F_MAX_HZ, SRS_PER_OCTAVE)]
    ident = json.dumps({"config": cfg.model_dump(mode="json"), "chunk_size": chunk_size}, sort_keys=True)
    return SweepPlan(cfg, raw, space, inputs, chunk_size, hashlib.sha256(ident.encode()).hexdigest(), freqs,
                     {**catalog_hashes(), **{f"overlay:{p}": sha256_file(Path(p)) for p in cfg.catalogs}},
                     input_hashes(inputs), str(base_dir))


def compute_chunk(plan: SweepPlan, index: int) -> list[dict]:
    """The metric rows of chunk ``index`` of ``plan`` (its designs under every input)."""
    start, stop = plan.chunk_range(index)
    designs = plan.space.designs(start, stop)
    rows = evaluate_designs(designs, plan.inputs, step_check=plan.cfg.step_check)
    if plan.cfg.mission is not None:  # the duty cycle's life damage (issue 21, docs/durability.md)
        from .damage import add_damage_columns

        add_damage_columns(rows, designs, plan.inputs, plan.cfg)
    if plan.cfg.uncertainty is not None:  # feasibility under tolerances: the robust columns (issue 13)
        from .robust import add_robust_columns

        add_robust_columns(rows, designs, plan.inputs, plan.cfg.uncertainty, step_check=plan.cfg.step_check)
    return rows


def empty_space_message(plan: SweepPlan) -> str:
    """One line for a sweep whose static pruning removed every design."""
    counts = ", ".join(f"{n} by {rule}" for rule, n in sorted(plan.space.pruned.items(), key=lambda kv: -kv[1]))
    return (f"the sweep space is empty after static pruning: all {plan.space.total} designs removed ({counts}); "
            "relax the config or widen the sweep axes")


#: end to end, a sweep keeps ~90 % of its kernel's throughput (benchmarks/README.md: 87-94 %)
KERNEL_SHARE = 0.9


def estimate_seconds(plan: SweepPlan, sample_designs: int = 8) -> float:
    """Run-time estimate from timed runs of a few designs over the whole of each input.

    Shock inputs cost every design its full record; a vibration input costs about two runs
    per distinct isolator/damping design (the stops' variants share them: :func:`batsusp.sweep.vibration.vibration_results`).
    Whole records, because a run's cost per sample changes along it (the shortcuts of the kernel
    pay off once the response has rung down) and the residual SRS after it is a fixed cost; the
    Python around the kernel adds ``1 / KERNEL_SHARE``. Compile time is excluded. Under
    ``uncertainty:`` every design also runs its ``samples`` draws (:mod:`batsusp.sweep.robust`),
    so the estimate is (1 + samples) times the nominal one.
    """
    n = len(plan.space)
    if n == 0:
        return 0.0
    pick = np.linspace(0, n - 1, min(sample_designs, n)).astype(int)
    designs = [plan.space.design(int(i)) for i in pick]
    iso_variants = int(np.prod([len(a.values) for a in plan.space.axes if not a.path.startswith("bump_stops")] or [1]))
    total = 0.0
    for inp in plan.inputs:
        sets = [stiffness_set_for(d, inp.kind) for d in designs]
        arrays = [compile_design(d, s) for d, s in zip(designs, sets)]
        steps = [plan_steps(d, a, inp.dt_s).substeps for d, a in zip(designs, arrays)]
        batch = make_batch(designs, sets, arrays=arrays, substeps=steps)
        vib = inp.kind == "vibration"
        warm = TrayInput(inp.name, inp.accel_m_s2[:8], inp.sample_rate_hz, inp.kind)
        run_batch(batch, warm, keep_history=vib)  # compile or load the cache
        t0 = time.perf_counter()
        run_batch(batch, inp, keep_history=vib)
        per_run = (time.perf_counter() - t0) / len(designs)
        total += per_run * (min(n, 2 * iso_variants) if vib else n)
    extra = 1 + (plan.cfg.uncertainty.samples if plan.cfg.uncertainty is not None else 0)
    return float(total * extra / KERNEL_SHARE)
