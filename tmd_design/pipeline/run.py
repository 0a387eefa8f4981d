"""Run a problem: build the host, then every stage of :data:`~tmd_design.pipeline.stages.STAGES`
that applies, in order. Pure computation; writing is :mod:`tmd_design.report`."""

from __future__ import annotations

import time

from ..progress import RunOptions, status
from ..spec.loader import Located, ProblemError
from ..spec.problem import Problem
from .concurrent import Pending
from .result import ModelSummary, ProblemResult, Section
from .stages import STAGES
from .preflight import preflight


def run(problem: Problem, located: Located, options: RunOptions = RunOptions(), executor=None) -> ProblemResult:
    """Build the model and run every stage of ``problem`` in pipeline order.

    ``executor`` (see :mod:`tmd_design.executors`) overrides the executors named in the problem.
    """
    t0 = time.perf_counter()
    host, ctx = preflight(problem, located, options, executor)
    timings = {"build_model": time.perf_counter() - t0}
    done: dict[str, tuple] = {}  # stage key -> (stage, result)
    pending: list[Pending] = []
    stopped = False
    for stage in STAGES:
        if not stage.applies(problem):
            continue
        status(f"[{ctx.name}] {stage.heading}", options)
        if stage.concurrent:
            pending.append(Pending(stage, ctx))
            continue
        t = time.perf_counter()
        result = stage.run(stage.spec(problem), ctx)
        timings[stage.key] = time.perf_counter() - t
        if result is None:
            continue
        done[stage.key] = (stage, result)
        ctx = stage.advance(ctx.with_result(stage.key, result), result)
        if stage.outcome(result).stop:
            stopped = True
            break
    for p in pending:
        result, timings[p.stage.key] = p.result()
        if result is not None and not stopped:
            done[p.stage.key] = (p.stage, result)
    sections, messages, failed = [], [], False
    for stage in STAGES:  # pipeline order, whichever finished first
        if stage.key not in done:
            continue
        result = done[stage.key][1]
        sections.append(Section(stage.key, stage.heading, result))
        out = stage.outcome(result)
        messages += out.messages
        failed = failed or out.failed
    designs = {n: tuple({"name": t.name, "dof": t.dof, "m_kg": t.m_kg, "k_N_per_m": t.k_N_per_m,
                         "d_N_s_per_m": t.d_N_s_per_m} for t in ctx.catalogue.get(n).tmds) for n in ctx.catalogue}
    return ProblemResult(ctx.name, problem, located.source, ModelSummary.of(ctx.space.model), tuple(sections),
                         "failed" if failed else "ok", tuple(messages), timings, ModelSummary.of(ctx.host), designs)


__all__ = ["ProblemError", "run"]
