"""What each stage receives: the problem, the host as the stages before left it, the designs.

A :class:`Context` is immutable; a stage that changes it (the calibration replaces the host, the
design adds designs to the catalogue) returns a new one. Analyses read what they need from it and
never reach into another stage's internals.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

from .naming import safe_name
from typing import Any

import numpy as np

from .build import tmds_from_spec
from .core import Design, DesignCatalogue
from .models import SymbolicModel
from .parameters import ParameterSpace
from .progress import RunOptions
from .spec.problem import Problem, declared_designs, design_aliases
from .stability import modes

MODEL_TMDS = "model_tmds"


@dataclass(frozen=True)
class Context:
    """The state passed from stage to stage.

    Parameters
    ----------
    problem
        The validated problem.
    source
        The problem file (relative paths in the problem are relative to its folder).
    host
        The host model without TMDs (calibrated once the calibration stage ran).
    catalogue
        The designs produced so far, by name.
    results
        Results of the stages that ran, by stage key.
    options
        Quiet flag etc.
    executor
        Where maps and Monte Carlo studies evaluate (None: as the problem says).
    fe
        For an ``fe`` model: the full sparse model, its modes and reduction (the host is the reduced model).
    """

    problem: Problem
    source: str
    host: SymbolicModel
    catalogue: DesignCatalogue
    results: Mapping[str, Any] = field(default_factory=dict)
    options: RunOptions = RunOptions()
    executor: Any = None
    fe: Any = None  # the full FE model behind a reduced host (tmd_design.fe.host.FEHost), if any

    @classmethod
    def initial(cls, problem: Problem, source: str, host: SymbolicModel, options: RunOptions = RunOptions(),
                executor: Any = None, fe: Any = None) -> Context:
        catalogue = DesignCatalogue(declared_designs(problem), aliases=design_aliases(problem))
        ctx = cls(problem, source, host, catalogue, {}, options, executor, fe)
        return ctx.with_host(host)

    @property
    def name(self) -> str:
        return safe_name(self.problem.name or Path(self.source).stem)

    @property
    def base_dir(self) -> Path:
        return Path(self.source).parent

    @property
    def space(self) -> ParameterSpace:
        """The host with the model section's TMDs (the model as specified)."""
        d = self.catalogue.designs.get(MODEL_TMDS)
        return ParameterSpace.attach(self.host, d.tmds if d else ())

    def with_host(self, host: SymbolicModel) -> Context:
        """The context on a new host; the model section's TMDs are resolved on it again."""
        tmds = tmds_from_spec(host, list(self.problem.model.tmds))
        cat = self.catalogue.with_designs([Design(MODEL_TMDS, tmds)]) if tmds else self.catalogue
        return dataclasses.replace(self, host=host, catalogue=cat)

    def with_designs(self, designs: list[Design]) -> Context:
        return dataclasses.replace(self, catalogue=self.catalogue.with_designs(designs))

    def with_result(self, key: str, result: Any) -> Context:
        return dataclasses.replace(self, results={**self.results, key: result})

    def design_space(self, name: str) -> ParameterSpace:
        """The host with the TMDs of catalogue design ``name``."""
        return ParameterSpace.attach(self.host, self.catalogue.get(name).tmds)

    def reference_frequency_hz(self) -> float:
        """The design's reference frequency, else the calibration target's, else the dominant mode's."""
        p = self.problem
        if p.design is not None:
            return float(p.design.reference_frequency_hz)
        if p.calibration is not None and p.calibration.target.frequency_hz:
            return float(p.calibration.target.frequency_hz)
        md = modes(np.array(self.space.model.state_function(self.space.model.parameter_vector())))
        w = float(md.omega_rad_per_s[md.dominant]) or float(np.max(md.omega_rad_per_s))
        return w / (2 * math.pi)


@dataclass(frozen=True)
class Outcome:
    """What a stage's result means for the run: messages for the user, failure, and whether the
    later stages can still run (a failed calibration leaves no model to work on)."""

    messages: tuple[str, ...] = ()
    failed: bool = False
    stop: bool = False


OK = Outcome()
