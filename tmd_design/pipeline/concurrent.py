"""Stages that may run beside the later ones: in a forked worker, joined before the run ends.

A stage marked ``concurrent`` only reads the context and changes nothing in it (its ``advance``
keeps the context), so the later stages do not need its result: it is computed in a forked copy
of this process (the context, CasADi models included, are inherited, never pickled) while the
main process goes on; only its plain-data result travels back. The numbers are those of a serial
run (the same code on the same data); where the platform cannot fork, or with one core, it runs
in line.
"""

from __future__ import annotations

import time
from typing import Any

from ..forking import Background


class Pending:
    """A stage running in a forked worker (or, where none can be forked, already computed)."""

    def __init__(self, stage, ctx) -> None:
        self.stage = stage

        def timed():
            t0 = time.perf_counter()
            return stage.run(stage.spec(ctx.problem), ctx), time.perf_counter() - t0

        self._job = Background(timed)

    def result(self) -> tuple[Any, float]:
        """(result, seconds); an exception of the stage is raised here."""
        return self._job.result()
