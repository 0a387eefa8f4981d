"""Floquet analysis of periodically drifting parameters (CasADi integrators for the monodromy)."""

from .result import FloquetMap, FloquetResult, FloquetStudies
from .solver import FloquetSolver, floquet, floquet_map

__all__ = ["FloquetMap", "FloquetResult", "FloquetSolver", "FloquetStudies", "floquet", "floquet_map"]
