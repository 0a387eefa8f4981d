"""Monte Carlo robustness: probability of instability under scattered parameters."""

from .result import DesignOutcome, MonteCarloResult
from .run import NO_TMD, design_value, run_monte_carlo
from .sampling import Samples, correlation_matrix, draw, lognormal_log_parameters, to_marginal
from .statistics import Influence, clopper_pearson_interval, influence, proportion_interval, wilson_interval

__all__ = [
    "NO_TMD",
    "DesignOutcome",
    "Influence",
    "MonteCarloResult",
    "Samples",
    "clopper_pearson_interval",
    "correlation_matrix",
    "design_value",
    "draw",
    "influence",
    "lognormal_log_parameters",
    "proportion_interval",
    "run_monte_carlo",
    "to_marginal",
    "wilson_interval",
]
