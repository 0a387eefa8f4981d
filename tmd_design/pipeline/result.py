"""What a run leaves behind: plain data for the report (no CasADi objects)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..spec.problem import Problem


@dataclass(frozen=True)
class ModelSummary:
    """The model a run worked on, as plain data (after any calibration)."""

    family: str
    variant: str
    description: str
    dof_names: tuple[str, ...]
    parameters: dict[str, float]
    M: np.ndarray = field(repr=False)
    D: np.ndarray = field(repr=False)
    K: np.ndarray = field(repr=False)

    @classmethod
    def of(cls, model) -> ModelSummary:
        M, D, K = model.evaluate()
        return cls(model.family, model.variant, model.description, tuple(model.dof_names),
                   {k: float(v) for k, v in model.nominal.items()}, M, D, K)


@dataclass(frozen=True)
class Section:
    """One stage's result under its stage's key and heading."""

    key: str
    heading: str
    result: Any


@dataclass(frozen=True)
class ProblemResult:
    """Everything a run computed, ready to be written."""

    name: str
    problem: Problem
    source: str
    model: ModelSummary
    sections: tuple[Section, ...] = ()
    status: str = "ok"
    messages: tuple[str, ...] = ()
    timings_s: dict = field(default_factory=dict)
    host: ModelSummary | None = None  # the host without TMDs (after calibration)
    designs: dict = field(default_factory=dict)  # design name -> tuple of TMD dicts (SI), every design of the run

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    def section(self, key: str) -> Any | None:
        """The result of stage ``key`` (None if it did not run)."""
        return next((s.result for s in self.sections if s.key == key), None)

    @property
    def studies(self) -> tuple[Any, ...]:
        """The sweep and map results (stage ``studies``), in YAML order."""
        s = self.section("studies")
        return () if s is None else s.results
