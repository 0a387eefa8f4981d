"""Plain-data results of the FE stages: the CEA of the host, placement, and the designs on the full model."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np


@dataclass(frozen=True)
class ShapeData:
    """|x| of one complex mode at every DOF (right and left shapes), with node coordinates if known."""

    mode: int
    frequency_hz: float
    growth_rate_per_s: float
    dof_names: tuple[str, ...] = field(repr=False)
    right_abs: np.ndarray = field(repr=False)
    left_abs: np.ndarray = field(repr=False)
    right_phase_deg: np.ndarray = field(repr=False)
    coordinates: np.ndarray | None = field(default=None, repr=False)


@dataclass(frozen=True)
class CEAResult:
    """Complex eigenvalue analysis of the FE host (projected on its real modes) and its checks."""

    kind: ClassVar[str] = "cea"
    n_dof: int
    nnz: dict[str, int]
    files: dict[str, str]
    real_mode_frequencies_hz: np.ndarray = field(repr=False)
    cutoff_hz: float = 0.0
    cutoff_reached: bool = True
    reduced_dofs: tuple[str, ...] = ()
    modes: tuple[dict, ...] = ()  # the mode table (every pair)
    checks: tuple[dict, ...] = ()  # every unstable mode checked on the full model
    target: dict = field(default_factory=dict)
    shapes: tuple[ShapeData, ...] = ()
    participation: tuple[dict, ...] = ()  # the target mode at the candidate / largest DOFs
    attachment: tuple[dict, ...] = ()  # the attachment correction measured with a reference TMD
    placement: tuple[dict, ...] = ()
    timings_s: dict[str, float] = field(default_factory=dict)

    @property
    def unstable(self) -> tuple[dict, ...]:
        return tuple(m for m in self.modes if m["unstable"])

    def to_dataframe(self, unstable_only: bool = False):
        """The mode table as a pandas DataFrame (pandas optional)."""
        from ..tabular import to_dataframe

        return to_dataframe(self.unstable if unstable_only else self.modes)

    def plot(self, ax=None):
        """Growth rate against frequency of every mode (the CEA plot) on ``ax`` or a new figure."""
        from ..report.render.fe import draw_cea

        return draw_cea(self, ax)


@dataclass(frozen=True)
class FEDesignCheck:
    """One design on the FE host: reduced-model mode table and its least stable modes on the full model."""

    design: str
    tmds: tuple[dict, ...]
    modes: tuple[dict, ...]
    checks: tuple[dict, ...]
    spectral_abscissa_reduced_per_s: float
    spectral_abscissa_full_per_s: float | None
    scenario: dict[str, float]


@dataclass(frozen=True)
class FEVerification:
    """Every design of the catalogue on the full sparse model (nominal and worst drift scenario)."""

    kind: ClassVar[str] = "fe_verification"
    checks: tuple[FEDesignCheck, ...]
    tolerance_per_s: float
    messages: tuple[str, ...] = ()
    time_s: float = 0.0
