"""Floquet analysis of periodically drifting parameters (CasADi integrators for the monodromy)."""

from .solver import FloquetMap, FloquetResult, FloquetSolver, FloquetStudies, floquet, floquet_map

__all__ = ["FloquetMap", "FloquetResult", "FloquetSolver", "FloquetStudies", "floquet", "floquet_map"]
