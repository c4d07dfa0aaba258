"""Executors: where a sweep's chunks are computed.

An executor has one method, ``map_chunks(task, todo, on_done)``: call ``task(index)`` for
every chunk index in ``todo`` (each call computes one chunk and writes its part file itself,
returning ``(index, rows)``) and call ``on_done(index, rows)`` on the caller's thread as each
finishes, in any order. Results never depend on the executor, its worker count or the
completion order: each chunk's rows are a function of the plan and the index alone.

- :class:`LocalExecutor`: threads on this machine, one chunk per thread;
- :class:`DaskExecutor`: Dask tasks on a cluster: a ready ``distributed.Client``, a scheduler
  address, or a new ``LocalCluster``.
"""

from __future__ import annotations

import socket
from pathlib import Path
from typing import Callable, Iterable, Protocol

from ..core.errors import BatsuspError

#: seconds to wait for a Dask scheduler given by --scheduler before giving up
_CONNECT_TIMEOUT_S = 5


def _probe_scheduler(address: str, timeout_s: float = _CONNECT_TIMEOUT_S) -> None:
    """Open and close one TCP connection to a ``tcp://host:port`` scheduler address.

    Raises ``OSError`` (refused, unknown host, or no answer within ``timeout_s`` s) at once
    where Dask's ``Client`` would retry a refused connection until its own timeout; an address
    of another scheme is left to Dask.
    """
    from urllib.parse import urlsplit

    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme not in ("tcp", "tls") or not parts.hostname or parts.port is None:
        return
    socket.create_connection((parts.hostname, parts.port), timeout=timeout_s).close()


class ChunkTask:
    """Compute and write one chunk: ``task(index) -> (index, rows)``.

    Picklable for Dask: a worker process gets the config's absolute path and re-plans the
    sweep from it once (enumeration is deterministic), so workers need the same files at the
    same paths (one machine, or a shared file system). In the planning process the plan
    already made is used."""

    def __init__(self, config_path, chunk_size: int, out_dir, meta: dict, plan=None):
        self.config_path = str(Path(config_path).resolve())
        self.chunk_size, self.out_dir, self.meta, self._plan = chunk_size, str(Path(out_dir).resolve()), meta, plan

    def __getstate__(self):
        return {**self.__dict__, "_plan": None}

    def __call__(self, index: int) -> tuple[int, int]:
        from .plan import compute_chunk, plan_sweep
        from .store import write_chunk

        if self._plan is None:
            self._plan = plan_sweep(self.config_path, self.chunk_size)
        rows = compute_chunk(self._plan, index)
        write_chunk(Path(self.out_dir), index, rows, self.meta)
        return index, len(rows)


class Executor(Protocol):
    def map_chunks(self, task: Callable[[int], tuple[int, int]], todo: Iterable[int],
                   on_done: Callable[[int, int], None]) -> None: ...


class LocalExecutor:
    """Chunks on this machine, one chunk per worker thread.

    Parameters
    ----------
    workers : int, optional
        Threads (default: numba's thread count, i.e. the cores). Each runs whole chunks with a
        single-threaded kernel. The kernel releases the GIL, so one chunk's Python work
        (designs, arrays, metric rows, Parquet) runs while another integrates, instead of every
        core waiting on it (stacked sweep: ~10 % faster than one chunk at a time on two threads).

    Notes
    -----
    A sweep with fewer chunks than workers (a handful of designs, or one long test) would leave
    workers idle: each chunk then gets the idle workers' cores as threads of its own,
    ``workers // chunks`` each (numba's thread count in the chunk's thread). Its kernel calls
    run their designs in parallel, one design per thread, its vibration runs in rounds
    (:func:`batsusp.sweep.vibration._schedule`; one design's run, one trajectory, bounds a
    round of three designs at 1.5× on two cores: docs/performance.md, "Small sweeps on several
    cores").
    """

    def __init__(self, workers: int | None = None):
        self.workers = workers

    def map_chunks(self, task, todo, on_done):
        import itertools
        from concurrent.futures import FIRST_COMPLETED, ThreadPoolExecutor, wait

        import numba

        n_workers = max(1, min(self.workers or numba.config.NUMBA_NUM_THREADS, numba.config.NUMBA_NUM_THREADS))

        todo = list(todo)
        # a per-thread setting: the workers, not one kernel, share the cores, unless there are
        # fewer chunks than workers (then each kernel takes its share of the idle ones)
        kernel_threads = max(1, n_workers // max(1, min(len(todo), n_workers)))

        def work(i):
            numba.set_num_threads(kernel_threads)
            return task(i)

        queue = iter(todo)
        pool = ThreadPoolExecutor(n_workers, thread_name_prefix="batsusp-chunk")
        try:
            pending = {pool.submit(work, i) for i in itertools.islice(queue, n_workers)}
            while pending:
                finished, pending = wait(pending, return_when=FIRST_COMPLETED)
                for f in finished:
                    on_done(*f.result())
                    nxt = next(queue, None)
                    if nxt is not None:
                        pending.add(pool.submit(work, nxt))
        finally:
            pool.shutdown(wait=False, cancel_futures=True)

    def close(self):
        pass


class DaskExecutor:
    """Chunks as Dask tasks.

    Parameters
    ----------
    client : distributed.Client, optional
        A ready client (yours: it is not closed here).
    scheduler : str, optional
        Without ``client``: a scheduler address to connect to, within :data:`_CONNECT_TIMEOUT_S`.
        Without either, a ``LocalCluster`` of ``workers`` processes is started (and closed by
        :meth:`close`).
    workers : int, optional
        Worker processes of the LocalCluster (default 2).

    Raises
    ------
    BatsuspError
        Dask is not installed, or the scheduler cannot be reached.
    """

    def __init__(self, client=None, *, scheduler: str | None = None, workers: int | None = None):
        try:
            from dask.distributed import Client, LocalCluster
        except ImportError:  # pragma: no cover - depends on the environment
            raise BatsuspError("--executor dask needs the dask extra: pip install 'batsusp[dask]'") from None
        self.cluster, self._own_client = None, client is None
        if client is not None:
            self.client = client
        elif scheduler:
            try:
                _probe_scheduler(scheduler)  # a refused connection fails now, not after the timeout
                self.client = Client(scheduler, timeout=_CONNECT_TIMEOUT_S)
            except (OSError, TimeoutError, ValueError) as exc:
                why = "" if isinstance(exc, (OSError, TimeoutError)) else \
                    f" ({str(exc).splitlines()[0] if str(exc) else 'bad address'})"
                raise BatsuspError(f"--scheduler: cannot reach {scheduler} within {_CONNECT_TIMEOUT_S} s{why}; "
                                   "start a scheduler there, or leave --scheduler out for a LocalCluster") from None
            except Exception as exc:  # something answered there, but not as a Dask scheduler speaks
                raise BatsuspError(f"--scheduler: {scheduler} answered, but not as a Dask scheduler "
                                   f"({type(exc).__name__}); give the address of a running `dask scheduler`, "
                                   "or leave --scheduler out for a LocalCluster") from None
        else:
            self.cluster = LocalCluster(n_workers=workers or 2, threads_per_worker=1, processes=True,
                                        dashboard_address=None)
            self.client = Client(self.cluster)

    def map_chunks(self, task, todo, on_done):
        from dask.distributed import as_completed

        futures = [self.client.submit(task, i, pure=False) for i in todo]
        for fut in as_completed(futures):
            on_done(*fut.result())

    def close(self):
        if self._own_client:
            self.client.close()
        if self.cluster is not None:
            self.cluster.close()


def make_executor(executor="local", *, workers: int | None = None, scheduler: str | None = None):
    """An executor from the CLI's words: ``"local"`` or ``"dask"`` (``scheduler`` only with dask),
    or an executor object, returned as it is."""
    if not isinstance(executor, str):
        if scheduler:
            raise BatsuspError("--scheduler: give it to the executor object itself")
        return executor
    if executor not in ("local", "dask"):
        raise BatsuspError(f"--executor {executor!r}; allowed: local, dask")
    if scheduler and executor != "dask":
        raise BatsuspError("--scheduler: needs --executor dask")
    return LocalExecutor(workers) if executor == "local" else DaskExecutor(scheduler=scheduler, workers=workers)
