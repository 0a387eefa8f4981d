"""The shared vocabulary of every stage: one TMD type, designs and their catalogue, one drift type.

Plain data and plain numpy: nothing here builds CasADi graphs or runs a solver, so specifications,
analyses and the report can all use these types.
"""

from .design import REFERENCE_TMD_RATIOS, Design, DesignCatalogue
from .drift import DRIFT, Drift
from .tmd import RATIOS, TMD, tmd_parameter_names, tmd_ratios, tmd_si

__all__ = [
    "DRIFT",
    "RATIOS",
    "REFERENCE_TMD_RATIOS",
    "TMD",
    "Design",
    "DesignCatalogue",
    "Drift",
    "tmd_parameter_names",
    "tmd_ratios",
    "tmd_si",
]
