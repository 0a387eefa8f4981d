"""Min-max robust TMD design: epigraph NLP (CasADi SX, IPOPT), LAPACK verification, baselines."""

from .result import BaselineResult, BranchesStudy, DesignCurves, DesignResult, DesignStudy
from .scenarios import ScenarioSet, UncertainAxis, sample_axis, scenario_product, tolerance_corners
from .solve import Designer, design_tmd, design_tmd_all, setup
from .space import DesignSpace
from .verify import Evaluator, verify_design

__all__ = [
    "BaselineResult",
    "BranchesStudy",
    "DesignCurves",
    "DesignResult",
    "DesignSpace",
    "DesignStudy",
    "Designer",
    "Evaluator",
    "ScenarioSet",
    "UncertainAxis",
    "design_tmd",
    "design_tmd_all",
    "sample_axis",
    "scenario_product",
    "setup",
    "tolerance_corners",
    "verify_design",
]
