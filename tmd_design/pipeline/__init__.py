"""The one-way pipeline: problem -> model -> stages (identify, calibrate, studies, design, ...) ->
plain results; :mod:`tmd_design.report` writes them."""

from .result import ModelSummary, ProblemResult, Section
from .run import run
from .stages import STAGES, Stage

__all__ = ["STAGES", "ModelSummary", "ProblemResult", "Section", "Stage", "run"]
