"""Frozen results of Floquet analyses: one periodic drift, a map over (amplitude, frequency), and
the ``floquet`` studies of a problem.

Plain data (numbers, strings, numpy arrays, :class:`tmd_design.core.Drift`): they pickle; the
report (:mod:`tmd_design.report.render.floquet`) draws and words them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..core import Drift


@dataclass(frozen=True)
class FloquetResult:
    """Floquet multipliers and exponent of one periodic drift, with the frozen-time predictions.

    The drifting parameter is ``drift`` (resolved: an SI parameter and factor/absolute), driven as
    r(t) = ``r0`` + ``amplitude`` sin(2 pi ``frequency_hz`` t).
    """

    kind: ClassVar[str] = "floquet_point"
    drift: Drift
    r0: float
    amplitude: float
    frequency_hz: float
    multipliers: np.ndarray
    exponent_per_s: float
    frozen_max_per_s: float
    frozen_mean_per_s: float
    frozen_unstable_fraction: float
    neutral_tolerance_per_s: float = 0.0
    # absolute accuracy of the multipliers (see FloquetSolver.solve): smaller ones are not resolved
    multiplier_resolution: float = 0.0

    @property
    def parameter(self) -> str:
        return self.drift.parameter

    @property
    def resolved_multipliers(self) -> np.ndarray:
        """The multipliers larger in magnitude than :attr:`multiplier_resolution`: the others are
        rounding of the dominant ones (the shipped brake-moan host without a TMD grows by e^35.5
        per period of r = 1 + 0.3 sin(2 pi t) and resolves nothing below 9e8)."""
        return self.multipliers[np.abs(self.multipliers) > self.multiplier_resolution]

    @property
    def period_s(self) -> float:
        return 1.0 / self.frequency_hz

    @property
    def stable(self) -> bool:
        """Multipliers inside the unit circle up to the integration tolerance (neutral counts as stable)."""
        return bool(self.exponent_per_s <= self.neutral_tolerance_per_s)


@dataclass(frozen=True)
class FloquetMap:
    """Floquet exponent and frozen-time predictions over an (amplitude, frequency) grid.

    Arrays have shape (n_frequency, n_amplitude); ``neutral_tolerance_per_s`` is the exponent below
    which a cell counts as neutral (the integration tolerance, per cell).
    """

    kind: ClassVar[str] = "floquet_map"

    def plot(self, ax=None):
        """The Floquet exponent map on the given axis or a new figure; returns the figure."""
        from ..report.render.floquet import draw_map

        return draw_map(self, ax)

    drift: Drift
    r0: float
    amplitudes: np.ndarray
    frequencies_hz: np.ndarray
    exponent_per_s: np.ndarray = field(repr=False)
    frozen_max_per_s: np.ndarray = field(repr=False)
    frozen_mean_per_s: np.ndarray = field(repr=False)
    label: str = ""
    neutral_tolerance_per_s: np.ndarray | None = field(default=None, repr=False)

    @property
    def parameter(self) -> str:
        return self.drift.parameter

    @property
    def unstable(self) -> np.ndarray:
        tol = 0.0 if self.neutral_tolerance_per_s is None else self.neutral_tolerance_per_s
        return self.exponent_per_s > tol

    @property
    def frozen_mean_misclassified(self) -> np.ndarray:
        """Cells where "frozen-time mean abscissa > 0" disagrees with the Floquet verdict."""
        return self.unstable != (self.frozen_mean_per_s > 0)

    @property
    def frozen_max_misclassified(self) -> np.ndarray:
        """Cells where "frozen-time max abscissa > 0" disagrees with the Floquet verdict."""
        return self.unstable != (self.frozen_max_per_s > 0)


@dataclass(frozen=True)
class FloquetStudies:
    """The ``floquet`` studies of a problem: per study a point result and/or a map."""

    kind: ClassVar[str] = "floquet"
    entries: tuple[tuple[str, str, FloquetResult | None, FloquetMap | None], ...]  # (name, design, point, map)

    def __post_init__(self) -> None:
        object.__setattr__(self, "entries", tuple(tuple(e) for e in self.entries))
