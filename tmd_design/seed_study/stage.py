"""Pipeline stage ``claims``: the seed study's claims, checked on the problem's model (the base) and
on the hosts of the problems the ``claims`` section names."""

from __future__ import annotations

from ..context import Context
from ..spec.claims import ClaimsSpec
from ..spec.problem import Problem
from .result import ClaimsResult
from .run import run_claims


def applies(problem: Problem) -> bool:
    return problem.claims is not None and problem.claims.enabled


def run(spec: ClaimsSpec, ctx: Context) -> ClaimsResult:
    return run_claims(spec, ctx.host, ctx.base_dir, ctx.options, ctx.source)
