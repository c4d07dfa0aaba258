"""The sweep engine: every design of a space under every input, metrics to a Parquet dataset.

``run_sweep(config_path, out_dir)`` plans the sweep (:mod:`.plan`: enumerate and prune the
space, :mod:`batsusp.model.space`, and cut it into chunks) and hands the chunks to an executor
(:mod:`.executors`: local threads or Dask). Each chunk integrates all its designs with the
batched numba kernel (:mod:`.batch`, :func:`batsusp.model.kernel.sweep_batch`), metrics fused in, no
time history kept, and becomes rows (:mod:`.rows`; vibration inputs share runs exactly,
:mod:`.vibration`) written to one Parquet part file (:mod:`.store`: atomic writes and a
manifest, so an interrupted run resumes with only the missing chunks). :mod:`.summary` reads
the table: designs feasible under every input, the best per metric, the trade-off.

The modules, in the order data flows: plan → batch → vibration → rows → store → executors →
runner; summary reads what they wrote.
"""

from .batch import SRS_F_MAX_HZ, SRS_F_MIN_HZ, SRS_PER_OCTAVE, SRS_Q, Batch, make_batch, run_batch, srs_setup
from .executors import ChunkTask, DaskExecutor, LocalExecutor, make_executor
from .plan import (
    DEFAULT_CHUNK,
    KERNEL_SHARE,
    SweepPlan,
    compute_chunk,
    empty_space_message,
    estimate_seconds,
    plan_from_config,
    plan_sweep,
)
from .rows import check_steps, evaluate_designs, metric_row
from .runner import run_planned, run_sweep, run_sweep_dask
from .store import MANIFEST, chunk_metadata, manifest, prepare_out, read_manifest, read_results, rows_to_table, write_chunk
from .summary import BEST_METRICS, OBJECTIVES, feasible_all_inputs, pareto_mask, summary_table, summary_tables, trade_table
from .vibration import ISOLATION_HZ, VIB_BATCH, vibration_results

__all__ = [
    "Batch", "make_batch", "run_batch", "srs_setup", "SRS_F_MIN_HZ", "SRS_F_MAX_HZ", "SRS_PER_OCTAVE",
    "SRS_Q", "ChunkTask", "DaskExecutor", "LocalExecutor", "make_executor", "DEFAULT_CHUNK", "KERNEL_SHARE",
    "SweepPlan", "compute_chunk", "empty_space_message", "estimate_seconds", "plan_from_config", "plan_sweep",
    "check_steps", "evaluate_designs", "metric_row", "run_planned", "run_sweep", "run_sweep_dask", "MANIFEST",
    "chunk_metadata", "manifest", "prepare_out", "read_manifest", "read_results", "rows_to_table", "write_chunk", "BEST_METRICS",
    "OBJECTIVES", "feasible_all_inputs", "pareto_mask", "summary_table", "summary_tables", "trade_table", "ISOLATION_HZ", "VIB_BATCH",
    "vibration_results",
]
