"""Work forked beside this process: independent calls mapped over workers, or one call in the
background while this process goes on.

A forked child inherits everything (CasADi functions, models, caches), so nothing is pickled on
the way in; only the plain result travels back. Used only where the calls are independent and
deterministic, so the answers are those of running them in line. Where the platform cannot fork,
with one core, or inside a daemonic worker (which may not have children), everything runs in line.
"""

from __future__ import annotations

import itertools
import multiprocessing as mp
from collections.abc import Callable, Sequence
from typing import Any

_CALLS: dict[int, Callable[[], Any]] = {}  # registered just before a fork; the children read them
_KEYS = itertools.count()


def cores() -> int:
    """Cores this process may run on."""
    from .executors import available_cores

    return available_cores()


def can_fork() -> bool:
    return "fork" in mp.get_all_start_methods() and cores() > 1 and not mp.current_process().daemon


def _outcome(call: Callable[[], Any]) -> tuple[str, Any]:
    try:
        return "ok", call()
    except Exception as exc:  # noqa: BLE001 - raised again by the caller, as if run in line
        return "error", exc


def _run(key: int) -> tuple[str, Any]:
    return _outcome(_CALLS[key])


def _share_cores(threads: int) -> None:
    """Worker initialiser: this worker's share of the cores for its LAPACK and BLAS threads."""
    from .stability import set_threads

    set_threads(threads)


def _value(outcome: tuple[str, Any]) -> Any:
    kind, value = outcome
    if kind == "error":
        raise value
    return value


def fork_map(calls: Sequence[Callable[[], Any]], workers: int | None = None) -> list:
    """``[c() for c in calls]``, in forked workers (default one per core) where possible.

    ``workers`` above the core count shares the cores between the calls: three calls of equal
    length on two cores then end together after 1.5 of them instead of 2.
    """
    if len(calls) < 2 or not can_fork():
        return [c() for c in calls]
    keys = [next(_KEYS) for _ in calls]
    _CALLS.update(zip(keys, calls))
    try:
        workers = min(workers or cores(), len(calls))
        with mp.get_context("fork").Pool(workers, _share_cores, (max(1, cores() // workers),)) as pool:
            outcomes = pool.map(_run, keys, chunksize=1)
    finally:
        for k in keys:
            _CALLS.pop(k, None)
    return [_value(o) for o in outcomes]


class Background:
    """``call()`` computed in one forked worker from construction on; :meth:`result` waits for it
    (computed in line at construction where no worker can be forked)."""

    def __init__(self, call: Callable[[], Any]) -> None:
        self._pool = None
        if not can_fork():
            self._outcome = _outcome(call)
            return
        key = next(_KEYS)
        _CALLS[key] = call
        try:
            # the worker is forked here, with the call; it shares the cores with this process
            self._pool = mp.get_context("fork").Pool(1, _share_cores, (max(1, cores() // 2),))
            self._async = self._pool.apply_async(_run, (key,))
        finally:
            _CALLS.pop(key, None)

    def close(self) -> None:
        """Stop the worker if its result was not taken (an error upstream); a no-op otherwise."""
        if self._pool is not None:
            self._pool.terminate()
            self._pool.join()
            self._pool = None
            self._outcome = ("error", RuntimeError("background call closed before its result was taken"))

    def result(self) -> Any:
        if self._pool is not None:
            try:
                self._outcome = self._async.get()
            finally:
                self._pool.close()
                self._pool.join()
                self._pool = None
        return _value(self._outcome)
