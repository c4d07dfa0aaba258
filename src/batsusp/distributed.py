"""The Dask executor: sweep chunks as Dask tasks on a cluster (a LocalCluster when no address).

Each task re-plans the sweep from the config file (enumeration is deterministic), computes its
chunk and writes the part file itself, so workers need the same files at the same paths (one
machine, or a shared file system). The client records finished chunks in the manifest.
"""

from __future__ import annotations

from pathlib import Path


def _chunk_task(config_path: str, chunk_size: int, index: int, out_dir: str, meta: dict) -> tuple[int, int]:
    from .sweep import compute_chunk, plan_sweep, write_chunk

    plan = plan_sweep(config_path, chunk_size)
    rows = compute_chunk(plan, index)
    write_chunk(Path(out_dir), index, rows, meta)
    return index, len(rows)


def run_dask(config_path, out: Path, plan, todo, meta, finish, workers=None, scheduler=None):
    try:
        from dask.distributed import Client, LocalCluster, as_completed
    except ImportError:  # pragma: no cover - depends on the environment
        from .errors import BatsuspError

        raise BatsuspError("--executor dask needs the dask extra: pip install 'batsusp[dask]'") from None
    cluster = None
    if scheduler:
        client = Client(scheduler)
    else:
        cluster = LocalCluster(n_workers=workers or 2, threads_per_worker=1, processes=True,
                               dashboard_address=None)
        client = Client(cluster)
    try:
        futures = [client.submit(_chunk_task, str(Path(config_path).resolve()), plan.chunk_size, i,
                                 str(out.resolve()), meta, pure=False) for i in todo]
        for fut in as_completed(futures):
            index, nrows = fut.result()
            finish(index, nrows)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
