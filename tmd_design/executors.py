"""Where batches of work run: in this process, in local worker processes, or on a Dask cluster.

Every executor has ``map(fn, chunks) -> list`` returning ``[fn(c) for c in chunks]`` in order.
The caller cuts the work into chunks whose boundaries do not depend on the executor, and ``fn`` is
deterministic, so every executor returns bit-identical results. ``fn`` and the chunks must pickle:
ship plain data (a :class:`~tmd_design.recipe.ModelRecipe` and numpy arrays), never CasADi objects.

* :class:`SerialExecutor`: a plain loop.
* :class:`ProcessExecutor`: ``concurrent.futures.ProcessPoolExecutor`` with the ``spawn`` start
  method (no forked copies of CasADi or BLAS thread state); the pool lives as long as the executor
  so worker-side caches (:func:`~tmd_design.recipe.cached_space`) are reused across calls.
* :class:`DaskExecutor`: ``distributed.Client.map`` / ``gather`` on a scheduler address, a given
  ``LocalCluster``, or a LocalCluster it starts itself; scheduling is Dask's.

:func:`spectral_abscissa_batch` is the standard work: spectral abscissa and numerical-zero tolerance
of many SI parameter vectors of one model.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np

from .parameters import ParameterSpace
from .progress import RunOptions, progress
from .recipe import ModelRecipe, cached_space, recipe_from_space
from .stability import neutral_tolerance_of

ExecutorKind = Literal["serial", "processes", "dask"]
DEFAULT_CHUNK = 4096


def available_cores() -> int:
    """Cores this process may run on (the affinity mask where the OS has one)."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not on Linux
        return os.cpu_count() or 1


class Executor:
    """Runs ``fn`` over chunks, results in chunk order. Use as a context manager to release workers."""

    kind: str = "abstract"

    @property
    def n_workers(self) -> int:
        return 1

    def map(self, fn: Callable[[Any], Any], chunks: Sequence[Any], options: RunOptions | None = None,
            desc: str = "chunks") -> list:
        raise NotImplementedError

    def close(self) -> None:
        """Release workers; a no-op for executors that own none."""

    def describe(self) -> dict:
        return {"kind": self.kind, "workers": self.n_workers}

    def __enter__(self) -> "Executor":
        return self

    def __exit__(self, *exc) -> None:
        self.close()


class SerialExecutor(Executor):
    """Everything in the calling process."""

    kind = "serial"

    def map(self, fn, chunks, options=None, desc="chunks") -> list:
        return [fn(c) for c in progress(chunks, desc, options or RunOptions(quiet=True), total=len(chunks))]


class ProcessExecutor(Executor):
    """Local worker processes (default: one per core), started on first use with ``spawn``."""

    kind = "processes"

    def __init__(self, n_workers: int | None = None, start_method: str = "spawn") -> None:
        if n_workers is not None and n_workers < 1:
            raise ValueError(f"n_workers must be >= 1, got {n_workers}")
        self._n = n_workers or available_cores()
        self._start_method = start_method
        self._pool: ProcessPoolExecutor | None = None

    @property
    def n_workers(self) -> int:
        return self._n

    def _ensure_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            ctx = multiprocessing.get_context(self._start_method)
            self._pool = ProcessPoolExecutor(max_workers=self._n, mp_context=ctx)
        return self._pool

    def map(self, fn, chunks, options=None, desc="chunks") -> list:
        results = self._ensure_pool().map(fn, chunks)
        return list(progress(results, desc, options or RunOptions(quiet=True), total=len(chunks)))

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None


class DaskExecutor(Executor):
    """A Dask distributed cluster: ``address`` (``tcp://HOST:PORT``), an existing ``cluster``, or
    neither, in which case a ``LocalCluster`` of ``n_workers`` single-threaded processes is started
    (and closed with the executor)."""

    kind = "dask"

    def __init__(self, address: str | None = None, cluster: Any = None, n_workers: int | None = None) -> None:
        from distributed import Client, LocalCluster  # optional dependency: imported on use

        if address is not None and cluster is not None:
            raise ValueError("give a scheduler address or a cluster, not both")
        self._own_cluster = None
        if address is None and cluster is None:
            cluster = LocalCluster(n_workers=n_workers or available_cores(), processes=True,
                                   threads_per_worker=1, dashboard_address=None)
            self._own_cluster = cluster
        if address is not None:
            probe_scheduler(address)
        self.address = address if address is not None else cluster.scheduler_address
        self.client = Client(address if address is not None else cluster, timeout=SCHEDULER_TIMEOUT_S)

    @property
    def n_workers(self) -> int:
        return len(self.client.scheduler_info().get("workers", {}))

    def describe(self) -> dict:
        return {"kind": self.kind, "workers": self.n_workers, "scheduler": self.address}

    def map(self, fn, chunks, options=None, desc="chunks") -> list:
        # pure=False: every call computes afresh instead of reusing results kept under equal keys.
        futures = self.client.map(fn, list(chunks), pure=False)
        try:
            # Gathered in order; the progress bar advances as the leading chunks finish.
            return [f.result() for f in progress(futures, desc, options or RunOptions(quiet=True), total=len(futures))]
        finally:
            self.client.cancel(futures)

    def close(self) -> None:
        self.client.close()
        if self._own_cluster is not None:
            self._own_cluster.close()
            self._own_cluster = None


SCHEDULER_TIMEOUT_S = 5.0


def probe_scheduler(address: str, timeout_s: float = 3.0) -> None:
    """Fail within ``timeout_s`` when nothing listens at ``tcp://HOST:PORT`` (Dask's own connect
    timeout is 30 s); the same message from the CLI flag and the YAML key."""
    import socket
    from urllib.parse import urlsplit

    parts = urlsplit(address if "://" in address else f"tcp://{address}")
    if parts.scheme not in ("tcp", "tls") or not parts.hostname or parts.port is None:
        raise ValueError(f"scheduler address {address!r}: expected tcp://HOST:PORT")
    try:
        socket.create_connection((parts.hostname, parts.port), timeout=timeout_s).close()
    except OSError as exc:
        raise OSError(f"no Dask scheduler answers at {address} within {timeout_s:g} s "
                      f"({exc.strerror or type(exc).__name__}); start one with 'dask scheduler' or "
                      "use executor processes") from None


def make_executor(kind: ExecutorKind = "processes", n_workers: int | None = None,
                  scheduler: str | None = None) -> Executor:
    """Executor by name: ``serial``, ``processes`` (``n_workers`` default: all cores) or ``dask``
    (on ``scheduler`` = ``tcp://HOST:PORT``, or a LocalCluster of ``n_workers`` started here)."""
    if scheduler is not None and kind != "dask":
        raise ValueError(f"a scheduler address needs executor kind 'dask', not {kind!r}")
    if kind == "serial":
        return SerialExecutor()
    if kind == "processes":
        return ProcessExecutor(n_workers)
    if kind == "dask":
        return DaskExecutor(address=scheduler, n_workers=n_workers)
    raise ValueError(f"unknown executor kind {kind!r}; known: serial, processes, dask")


@dataclass(frozen=True)
class SpectralTask:
    """One chunk of work: a model recipe and SI parameter vectors (N, n_p) in model order."""

    recipe: ModelRecipe
    P: np.ndarray


def spectral_abscissa_task(task: SpectralTask) -> np.ndarray:
    """(2, N): spectral abscissa [1/s] and numerical-zero tolerance of each parameter vector.

    The tolerance is :func:`tmd_design.stability.neutral_tolerance` (10 sqrt(eps) |lambda|max),
    computed from the same eigenvalues.
    """
    model = cached_space(task.recipe).model
    A = model.state_matrices(task.P)
    out = np.full((2, A.shape[0]), np.nan)
    # A sampled singular mass matrix gives a non-finite A, which LAPACK refuses: NaN marks it.
    ok = np.isfinite(A).all(axis=(1, 2))
    ev = np.linalg.eigvals(A[ok])
    out[0, ok] = ev.real.max(axis=-1)
    out[1, ok] = neutral_tolerance_of(ev)
    return out


def chunk_rows(n: int, chunk_size: int = DEFAULT_CHUNK) -> list[slice]:
    """Fixed chunk boundaries [0, c), [c, 2c), ...: the same for every executor."""
    if chunk_size < 1:
        raise ValueError(f"chunk_size must be >= 1, got {chunk_size}")
    return [slice(s, min(s + chunk_size, n)) for s in range(0, n, chunk_size)]


def spectral_abscissa_batch(
    space: ParameterSpace | ModelRecipe,
    P: np.ndarray,
    executor: Executor | None = None,
    chunk_size: int = DEFAULT_CHUNK,
    options: RunOptions | None = None,
    desc: str = "eigenvalues",
) -> tuple[np.ndarray, np.ndarray]:
    """Spectral abscissa and numerical-zero tolerance of each row of ``P`` (SI, model order).

    The model is rebuilt from its recipe in every process, the calling one included, so the
    serial path computes exactly what the workers compute.
    """
    recipe = space if isinstance(space, ModelRecipe) else recipe_from_space(space)
    P = np.atleast_2d(np.asarray(P, dtype=float))
    executor = executor or SerialExecutor()
    tasks = [SpectralTask(recipe, np.ascontiguousarray(P[s])) for s in chunk_rows(P.shape[0], chunk_size)]
    if not tasks:
        return np.empty(0), np.empty(0)
    out = np.concatenate(executor.map(spectral_abscissa_task, tasks, options, desc), axis=1)
    return out[0], out[1]
