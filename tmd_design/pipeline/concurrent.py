"""Stages that may run beside the later ones: in a forked worker, joined before the run ends.

A stage marked ``concurrent`` only reads the context and changes nothing in it (its ``advance``
keeps the context), so the later stages do not need its result: it is computed in a forked copy
of this process (the context, CasADi models included, are inherited, never pickled) while the
main process goes on; only its plain-data result travels back. The numbers are those of a serial
run (the same code on the same data); where the platform cannot fork, or with one core, it runs
in line.
"""

from __future__ import annotations

import multiprocessing as mp
import os
import time
from typing import Any

_TASK: tuple | None = None  # (stage, ctx), set just before a fork; read by the child


def _child(_: int):
    stage, ctx = _TASK
    t0 = time.perf_counter()
    try:
        return "ok", stage.run(stage.spec(ctx.problem), ctx), time.perf_counter() - t0
    except Exception as exc:  # noqa: BLE001 - raised again in the parent, as if run in line
        return "error", exc, time.perf_counter() - t0


def available() -> bool:
    return "fork" in mp.get_all_start_methods() and len(os.sched_getaffinity(0)) > 1


class Pending:
    """A stage running in a forked worker (or, where none can be forked, already computed)."""

    def __init__(self, stage, ctx) -> None:
        global _TASK
        self.stage = stage
        if not available():
            t0 = time.perf_counter()
            self._done = ("ok", stage.run(stage.spec(ctx.problem), ctx), time.perf_counter() - t0)
            self._pool = None
            return
        _TASK = (stage, ctx)
        self._pool = mp.get_context("fork").Pool(1)
        self._async = self._pool.apply_async(_child, (0,))
        _TASK = None

    def result(self) -> tuple[Any, float]:
        """(result, seconds); an exception of the stage is raised here."""
        if self._pool is not None:
            try:
                self._done = self._async.get()
            finally:
                self._pool.close()
                self._pool.join()
                self._pool = None
        kind, value, seconds = self._done
        if kind == "error":
            raise value
        return value, seconds
