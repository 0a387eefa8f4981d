"""Min-max robust TMD design: epigraph NLP (CasADi SX, IPOPT), LAPACK verification, baselines."""

from .result import BaselineResult, DesignResult
from .scenarios import ScenarioSet, UncertainAxis, sample_axis, scenario_product, tolerance_corners
from .solve import Designer, design_tmd, design_tmd_all, setup
from .space import DesignSpace, TMDBounds
from .verify import Evaluator, verify_design

__all__ = [
    "BaselineResult",
    "DesignResult",
    "DesignSpace",
    "Designer",
    "Evaluator",
    "ScenarioSet",
    "TMDBounds",
    "UncertainAxis",
    "design_tmd",
    "design_tmd_all",
    "sample_axis",
    "scenario_product",
    "setup",
    "tolerance_corners",
    "verify_design",
]
