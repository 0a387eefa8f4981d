"""Identify the dominant growing mode (frequency, growth rate) of a measured signal.

Matrix pencil on a decimated window, refined by variable projection on the original samples, with
a residual-based standard error (see :mod:`tmd_design.identify.pencil` for the method).
"""

from .pencil import identify_file, identify_signal, identify_source
from .plots import plot_identification
from .result import IdentifiedMode, SignalError
from .signal_io import SignalSource, load_signal, uniform_sample_interval

__all__ = [
    "IdentifiedMode",
    "SignalError",
    "SignalSource",
    "identify_file",
    "identify_signal",
    "identify_source",
    "load_signal",
    "plot_identification",
    "uniform_sample_interval",
]
