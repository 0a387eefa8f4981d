"""Pipeline stage ``monte_carlo``: P(unstable) under scatter for the problem's Monte Carlo studies,
after the design so that every named TMD design is compared."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

from ..context import Context
from ..parameters import ParameterSpace
from ..spec.problem import Problem
from ..studies.stage import study_space
from .result import MonteCarloResult
from .run import run_monte_carlo


@dataclass(frozen=True)
class MonteCarloStudies:
    """The Monte Carlo studies of a problem, in YAML order."""

    kind: ClassVar[str] = "monte_carlo"
    results: tuple[MonteCarloResult, ...]


def applies(problem: Problem) -> bool:
    return any(s.kind == "monte_carlo" for s in problem.studies)


def run_one(spec, ctx: Context, index: int) -> MonteCarloResult:
    """One study on its model, plus every named TMD design when it lists no designs of its own
    (scattered TMD parameters apply to the designs that have that TMD)."""
    sspace = study_space(spec, ctx, index)
    named = [ctx.catalogue.get(n) for n in ctx.catalogue if ctx.catalogue.get(n).tmds]
    cases = None
    if not spec.designs and named:
        cases = {"as specified": {}} if sspace.tmds else {}
        for d in named:
            cases[d.name] = (ParameterSpace.attach(ctx.host, d.tmds), {})
    bare = ParameterSpace(ctx.host)
    return run_monte_carlo(sspace, spec, ctx.options, designs=cases, executor=ctx.executor,
                           host_space=bare if (sspace.tmds or cases) else None)


def run(spec: list, ctx: Context) -> MonteCarloStudies:
    return MonteCarloStudies(tuple(run_one(s, ctx, i) for i, s in enumerate(spec) if s.kind == "monte_carlo"))
