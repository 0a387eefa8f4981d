"""Pipeline stage ``studies``: the eigenvalue sweeps and maps of the problem, in YAML order."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any, ClassVar

from ..build import attach
from ..context import Context
from ..parameters import ParameterSpace
from ..spec.loader import ProblemError
from ..spec.problem import Problem
from .map2d import run_map
from .sweep import run_sweep


@dataclass(frozen=True)
class StudiesResult:
    """The sweep and map results, in the order the problem lists them."""

    kind: ClassVar[str] = "studies"
    results: tuple[Any, ...]


def study_space(spec, ctx: Context, index: int) -> ParameterSpace:
    """The space a study runs on: the model's, or the host with the study's own TMDs."""
    tmds = getattr(spec, "tmds", None)
    if tmds is None:
        return ctx.space
    return attach(ctx.host, list(tmds), where=f"studies[{index}].tmds")


def eigenvalue_studies(problem: Problem) -> list[tuple[int, Any]]:
    return [(i, s) for i, s in enumerate(problem.studies) if s.kind in ("sweep", "map")]


def applies(problem: Problem) -> bool:
    return bool(eigenvalue_studies(problem))


def run(spec: list, ctx: Context) -> StudiesResult:
    out = []
    for i, s in enumerate(spec):
        if s.kind not in ("sweep", "map"):
            continue
        space = study_space(s, ctx, i)
        try:
            out.append(run_sweep(space, s) if s.kind == "sweep" else run_map(space, s, ctx.options, ctx.executor))
        except KeyError as exc:
            raise ProblemError(f"studies[{i}]: {exc.args[0]}") from None
    return StudiesResult(tuple(out))
