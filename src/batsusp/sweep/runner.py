"""Running a sweep: plan it, open (or resume) its dataset, hand the missing chunks to an executor."""

from __future__ import annotations

import json
from pathlib import Path

from ..core.errors import EmptyResultError
from ..inputs.shipped import resolve_config
from .executors import ChunkTask, DaskExecutor, make_executor
from .plan import DEFAULT_CHUNK, SweepPlan, empty_space_message, plan_sweep
from .store import MANIFEST, atomic_write_text, chunk_metadata, manifest, prepare_out


def warm_up(plan: SweepPlan) -> None:
    """Compile (or load from numba's cache) the kernels a local sweep of ``plan`` calls: one
    design of the plan over the first 8 samples of each input. The CLI calls it before starting
    its clock, so the time it prints excludes the compile (a cold cache takes ~30 s)."""
    from ..inputs.records import TrayInput
    from ..model.design import compile_design, stiffness_set_for
    from .batch import make_batch, run_batch

    if len(plan.space) == 0:
        return
    design = plan.space.design(0)
    for inp in plan.inputs:
        s = stiffness_set_for(design, inp.kind)
        batch = make_batch([design], [s], arrays=[compile_design(design, s)], substeps=[1])
        run_batch(batch, TrayInput(inp.name, inp.accel_m_s2[:8], inp.sample_rate_hz, inp.kind),
                  keep_history=inp.kind == "vibration")


def run_sweep(config_path, out_dir=None, *, chunk_size: int = DEFAULT_CHUNK, workers: int | None = None,
              executor="local", scheduler: str | None = None, overwrite: bool = False,
              progress=None) -> dict:
    """Run (or resume) the sweep of a config; every design under every input, to Parquet.

    Parameters
    ----------
    config_path : str or path
        A config file with a ``sweep:`` mapping, or a shipped config's name (``stacked``).
    out_dir : str or path, optional
        The dataset folder (default ``results/<config name>/``). Chunks already there from the
        same config are kept and only the missing ones computed.
    chunk_size : int
        Designs per chunk file.
    workers : int, optional
        Threads (local) or Dask worker processes (a new LocalCluster).
    executor : {"local", "dask"} or executor object
        Where chunks run (:mod:`batsusp.sweep.executors`); an object with ``map_chunks`` is used
        as it is (e.g. ``DaskExecutor(client)`` for a ready ``distributed.Client``).
    scheduler : str, optional
        A Dask scheduler address (``executor="dask"`` only).
    overwrite : bool
        Replace a dataset of another config in ``out_dir`` (else that is an error).
    progress : callable, optional
        ``progress(designs_done, designs_total)``, called as chunks finish.

    Returns
    -------
    dict
        The final manifest (``_manifest.json``).

    Raises
    ------
    batsusp.core.errors.EmptyResultError
        Static pruning removed every design.
    batsusp.core.errors.BatsuspError
        A bad config, an unreachable scheduler, or ``out_dir`` holding another config's sweep.

    See Also
    --------
    read_results, feasible_all_inputs, summary_table : reading what it wrote.

    Examples
    --------
    The shipped damping trade study: 4 designs under the severe shock and the vibration input.

    >>> import tempfile
    >>> from batsusp import feasible_all_inputs, read_results, run_sweep, summary_table
    >>> out = tempfile.mkdtemp()
    >>> manifest = run_sweep("trade_damping", out)
    >>> manifest["n_designs"], manifest["inputs"]
    (4, ['severe_shock', 'vibration'])
    >>> df = read_results(out)  # one row per design × input
    >>> len(df), int(feasible_all_inputs(df).sum())
    (8, 4)
    >>> print(summary_table(df).splitlines()[3])
    all inputs          4         4
    """
    config_path = resolve_config(config_path)  # Dask workers get this absolute path
    plan = plan_sweep(config_path, chunk_size)
    if len(plan.space) == 0:
        raise EmptyResultError(empty_space_message(plan))
    # connect before OUT is touched, so an unreachable scheduler leaves nothing behind
    ex = make_executor(executor, workers=workers, scheduler=scheduler)
    try:
        return run_planned(plan, config_path, out_dir, ex, overwrite, progress)
    finally:
        if ex is not executor:
            ex.close()


def run_sweep_dask(client, config_path, out_dir=None, **options) -> dict:
    """:func:`run_sweep` on a ready ``distributed.Client``: the Dask sibling.

    Parameters
    ----------
    client : distributed.Client
        Yours: the sweep submits its chunks to it and leaves it open. Its workers must see
        the config and ``out_dir`` at the same paths (one machine or a shared file system).
    config_path, out_dir, **options
        As :func:`run_sweep` (chunk_size, overwrite, progress).

    Returns
    -------
    dict
        The final manifest.

    Examples
    --------
    >>> import tempfile
    >>> from dask.distributed import Client, LocalCluster
    >>> from batsusp import run_sweep_dask
    >>> with LocalCluster(n_workers=1, processes=False, dashboard_address=":0") as cluster, Client(cluster) as client:
    ...     manifest = run_sweep_dask(client, "trade_damping", tempfile.mkdtemp())
    >>> manifest["n_designs"], {c["status"] for c in manifest["chunks"]}
    (4, {'done'})
    """
    return run_sweep(config_path, out_dir, executor=DaskExecutor(client), **options)


def run_planned(plan: SweepPlan, config_path, out_dir, executor, overwrite: bool = False, progress=None) -> dict:
    """Run the missing chunks of ``plan`` on ``executor``; the manifest is rewritten (atomically)
    after every chunk, so an interrupted run keeps every chunk that finished."""
    out = Path(out_dir or Path("results") / plan.cfg.name)
    done = prepare_out(plan, out, overwrite)
    todo = [i for i in range(plan.n_chunks) if i not in done]
    designs_done = sum(plan.chunk_range(i)[1] - plan.chunk_range(i)[0] for i in done)
    if progress:
        progress(designs_done, len(plan.space))

    def on_done(index, nrows):
        nonlocal designs_done
        done[index] = nrows
        a, b = plan.chunk_range(index)
        designs_done += b - a
        atomic_write_text(out / MANIFEST, json.dumps(manifest(plan, done), indent=1))
        if progress:
            progress(designs_done, len(plan.space))

    task = ChunkTask(config_path, plan.chunk_size, out, chunk_metadata(plan), plan=plan)
    executor.map_chunks(task, todo, on_done)
    return json.loads((out / MANIFEST).read_text())
