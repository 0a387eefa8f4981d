"""Identify the dominant growing mode (frequency, growth rate) of a measured signal.

Matrix pencil on a decimated window, refined by variable projection on the original samples, with
a residual-based standard error (see :mod:`tmd_design.identify.pencil` for the method). The
figures and the report text are drawn by :mod:`tmd_design.report.render.identification`.
"""

from .pencil import identify_file, identify_signal, identify_source
from .result import (
    IdentificationResult,
    IdentifiedMode,
    SignalError,
    TargetComparison,
    compare_with_target,
    identification_result,
)
from .signal_io import SignalSource, load_signal, uniform_sample_interval

__all__ = [
    "IdentificationResult",
    "IdentifiedMode",
    "SignalError",
    "SignalSource",
    "TargetComparison",
    "compare_with_target",
    "identification_result",
    "identify_file",
    "identify_signal",
    "identify_source",
    "load_signal",
    "uniform_sample_interval",
]
