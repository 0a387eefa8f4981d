"""Pipeline stage ``monte_carlo``: P(unstable) under scatter for the problem's Monte Carlo studies,
after the design so that every named TMD design is compared."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar

from ..context import Context
from ..core import Design
from ..parameters import ParameterSpace
from ..spec.montecarlo import MonteCarloSpec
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


def _design_space(ctx: Context, design: Design, reference_frequency_hz: float | None) -> ParameterSpace:
    """The host with a named design's TMDs. With the study's TMDs' reference frequency given, the
    design's TMD ratios refer to it too, so that an absolute scatter of e.g. ``tmd1_tuning_ratio``
    means the same frequencies for every design."""
    tmds = design.tmds
    if reference_frequency_hz is not None:
        tmds = tuple(dataclasses.replace(t, reference_frequency_hz=reference_frequency_hz) for t in tmds)
    return ParameterSpace.attach(ctx.host, tmds)


def run_one(spec: MonteCarloSpec, ctx: Context, index: int) -> MonteCarloResult:
    """One study on its model, plus every named TMD design when it lists no designs of its own
    (scattered TMD parameters apply to the designs that have that TMD) and the bare host."""
    sspace = study_space(spec, ctx, index)
    named = [ctx.catalogue.get(n) for n in ctx.catalogue if ctx.catalogue.get(n).tmds]
    reference = sspace.tmds[0].reference_frequency_hz if sspace.tmds else None
    cases = None
    if not spec.designs and named:
        cases = {"as specified": {}} if sspace.tmds else {}
        for d in named:
            cases[d.name] = (_design_space(ctx, d, reference), {})
    bare = ParameterSpace(ctx.host)
    return run_monte_carlo(sspace, spec, ctx.options, designs=cases, executor=ctx.executor,
                           host_space=bare if (sspace.tmds or cases) else None)


def run(spec: list, ctx: Context) -> MonteCarloStudies:
    return MonteCarloStudies(tuple(run_one(s, ctx, i) for i, s in enumerate(spec) if s.kind == "monte_carlo"))
