"""The one-way pipeline: problem -> model -> studies -> results (pure computation, no files)."""

from __future__ import annotations

import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol

from .build import build_space
from .parameters import ParameterSpace
from .progress import RunOptions, status
from .spec.loader import Located, ProblemError
from .spec.problem import Problem
from .studies.map2d import run_map
from .studies.sweep import run_sweep


class Section(Protocol):
    """What every result contributes to a report."""

    def to_summary(self) -> dict: ...

    def report_markdown(self, fig_dir: Path, rel: str) -> str: ...


@dataclass(frozen=True)
class ProblemResult:
    """Everything a run computed, ready to be written."""

    name: str
    problem: Problem
    source: str
    space: ParameterSpace = field(repr=False)
    studies: tuple[Any, ...] = ()
    status: str = "ok"
    messages: tuple[str, ...] = ()
    timings_s: dict = field(default_factory=dict)

    @property
    def ok(self) -> bool:
        return self.status == "ok"


def check_names(problem: Problem, space: ParameterSpace, located: Located) -> None:
    """Every parameter a study names must exist in the model (with a did-you-mean)."""
    errors = []
    for i, s in enumerate(problem.studies):
        pars = [(("studies", i, "parameter"), s.parameter)] if s.kind == "sweep" else [
            (("studies", i, ax, "parameter"), getattr(s, ax).parameter) for ax in ("x", "y")]
        sets = [(("studies", i, "set", k), k) for k in s.set]
        if s.kind == "sweep":
            sets += [(("studies", i, "overlays", j, "set", k), k) for j, ov in enumerate(s.overlays) for k in ov.set]
        for path, name in pars + sets:
            try:
                space.check(name)
            except KeyError as exc:
                errors.append(f"{located.where(path)}: {'.'.join(str(p) for p in path)}: {exc.args[0]}")
    if errors:
        raise ProblemError("\n".join(errors))


def run(problem: Problem, located: Located, options: RunOptions = RunOptions()) -> ProblemResult:
    """Build the model and run every study of ``problem``."""
    name = problem.name or Path(located.source).stem
    base_dir = Path(located.source).resolve().parent
    timings: dict[str, float] = {}
    t0 = time.perf_counter()
    space = build_space(problem.model, base_dir)
    check_names(problem, space, located)
    timings["build_model"] = time.perf_counter() - t0
    results = []
    for spec in problem.studies:
        status(f"[{name}] {spec.kind} {spec.name}", options)
        t = time.perf_counter()
        results.append(run_sweep(space, spec) if spec.kind == "sweep" else run_map(space, spec, options))
        timings[f"study:{spec.name}"] = time.perf_counter() - t
    return ProblemResult(name=name, problem=problem, source=located.source, space=space,
                         studies=tuple(results), timings_s=timings)
