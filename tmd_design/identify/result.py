"""Results of the identification: the mode of one signal, the stage result, and the error type."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np


class SignalError(ValueError):
    """A signal that cannot be read or identified; the message names the source."""


def _empty() -> np.ndarray:
    return np.zeros(0)


@dataclass(frozen=True)
class IdentifiedMode:
    """The dominant growing mode identified from one signal window.

    ``frequency_hz`` is the damped frequency Im(lambda) / (2 pi), ``growth_rate_per_s`` =
    Re(lambda) [1/s]; the ``*_std*`` fields are one standard error. ``all_modes`` holds every
    oscillatory mode of the fitted model as (frequency_hz, growth_rate_per_s, amplitude at the
    window start), sorted by frequency. ``window_s`` is (t_start_s, t_end_s) of the samples used.

    The arrays at the end are the data of the figure, computed once by the identification: the
    samples of the window, the fitted model, the dominant component, the envelope |analytic
    signal| of the dominant part (signal minus offset and the other fitted modes) and the Hann
    amplitude spectrum up to the plotted band. They take no part in equality or the summary.
    """

    kind: ClassVar[str] = "identified_mode"

    def plot(self, axes=None):
        """Signal, envelope, spectrum and poles (four axes) on the given axes or a new figure; returns the figure."""
        from ..report.render.identification import draw_identification

        return draw_identification(self, axes)


    frequency_hz: float
    growth_rate_per_s: float
    frequency_std_hz: float
    growth_rate_std_per_s: float
    damping_ratio_classical: float
    all_modes: tuple[tuple[float, float, float], ...]
    source: str
    channel: str | None
    window_s: tuple[float, float]
    growing: bool = True
    amplitude: float = 0.0
    offset: float = 0.0
    sample_rate_hz: float = 0.0
    analysis_rate_hz: float = 0.0
    model_order: int = 0
    residual_rms: float = 0.0
    snr_db: float = 0.0
    t_s: np.ndarray = field(default_factory=_empty, repr=False, compare=False)
    x: np.ndarray = field(default_factory=_empty, repr=False, compare=False)
    fitted: np.ndarray = field(default_factory=_empty, repr=False, compare=False)
    dominant_component: np.ndarray = field(default_factory=_empty, repr=False, compare=False)
    dominant_envelope: np.ndarray = field(default_factory=_empty, repr=False, compare=False)
    spectrum_hz: np.ndarray = field(default_factory=_empty, repr=False, compare=False)
    spectrum: np.ndarray = field(default_factory=_empty, repr=False, compare=False)

    @property
    def eigenvalue(self) -> complex:
        """lambda = growth_rate_per_s + i 2 pi frequency_hz [1/s], the target of a calibration."""
        return complex(self.growth_rate_per_s, 2.0 * math.pi * self.frequency_hz)

    @property
    def damping_ratio_squeal(self) -> float:
        """-2 Re(lambda) / Im(lambda), the complex-eigenvalue-analysis convention."""
        return -2.0 * self.growth_rate_per_s / (2.0 * math.pi * self.frequency_hz)


@dataclass(frozen=True)
class TargetComparison:
    """An identified mode against the calibration's explicit target, in standard errors.

    ``consistent``: both differences within 4 standard errors (a zero standard error makes any
    difference infinitely many).
    """

    source: str
    frequency_difference_hz: float
    growth_rate_difference_per_s: float
    frequency_difference_in_std: float
    growth_rate_difference_in_std: float
    consistent: bool


def compare_with_target(mode: IdentifiedMode, frequency_hz: float, growth_rate_per_s: float) -> TargetComparison:
    """How far ``mode`` is from the target (frequency_hz, growth_rate_per_s)."""
    df = mode.frequency_hz - frequency_hz
    dg = mode.growth_rate_per_s - growth_rate_per_s
    zf = abs(df) / mode.frequency_std_hz if mode.frequency_std_hz > 0 else float("inf")
    zg = abs(dg) / mode.growth_rate_std_per_s if mode.growth_rate_std_per_s > 0 else float("inf")
    return TargetComparison(mode.source, df, dg, zf, zg, bool(zf <= 4 and zg <= 4))


@dataclass(frozen=True)
class IdentificationResult:
    """The modes identified from the measured signals, compared with the calibration target if any.

    ``comparisons`` has one entry per mode when the calibration has an explicit target
    (``target_frequency_hz`` and ``target_growth_rate_per_s``), none otherwise.
    """

    kind: ClassVar[str] = "identification"

    modes: tuple[IdentifiedMode, ...]
    target_frequency_hz: float | None = None
    target_growth_rate_per_s: float | None = None
    comparisons: tuple[TargetComparison, ...] = ()


def identification_result(
    modes: tuple[IdentifiedMode, ...], target_frequency_hz: float | None = None,
    target_growth_rate_per_s: float | None = None,
) -> IdentificationResult:
    """The stage result, with each mode compared to the target when one is given."""
    comparisons = ()
    if target_frequency_hz is not None:
        comparisons = tuple(compare_with_target(m, target_frequency_hz, target_growth_rate_per_s) for m in modes)
    return IdentificationResult(tuple(modes), target_frequency_hz, target_growth_rate_per_s, comparisons)
