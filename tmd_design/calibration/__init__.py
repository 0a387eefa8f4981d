"""Calibration of a symbolic model to one measured unstable mode (CasADi + IPOPT, LAPACK-verified)."""

from .result import CalibrationResult, CalibrationSolution, MovedParameter, StabilityWindow, StartRecord
from .solve import calibrate, ky_window

__all__ = [
    "CalibrationResult",
    "CalibrationSolution",
    "MovedParameter",
    "StabilityWindow",
    "StartRecord",
    "calibrate",
    "ky_window",
]
