"""Results of a calibration: every verified solution (branch), the selected one, the IPOPT records.

Plain data (numbers, strings, dicts, numpy arrays): the summary, the report text and the figure
are drawn by :mod:`tmd_design.report.render.calibration`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

STATUS_OK = "ok"


@dataclass(frozen=True)
class StabilityWindow:
    """Where a calibrated model sits in its k_y window of instability.

    The drift factor r multiplies k_y (k_y = r k_y,calibrated; r = 1 is the calibrated model).
    ``lower_edge``/``upper_edge``: r where the spectral abscissa crosses zero around r = 1 (None:
    still unstable at the end of the scanned range). ``crossing``: r where the uncoupled natural
    frequencies sqrt(K11/M11) and sqrt(K22/M22) at mu = 0 coincide. ``peak``: r of the largest
    growth rate inside the window. ``curve_r``, ``curve_growth_rate_per_s``: the scan (the
    spectral abscissa at each r), None when the model is stable at r = 1.
    """

    lower_edge: float | None
    upper_edge: float | None
    crossing: float | None
    peak: float | None
    peak_growth_rate_per_s: float | None
    scan_range: tuple[float, float]
    curve_r: np.ndarray | None = field(default=None, repr=False, compare=False)
    curve_growth_rate_per_s: np.ndarray | None = field(default=None, repr=False, compare=False)

    @property
    def side_of_crossing(self) -> str | None:
        if self.crossing is None:
            return None
        return "below_crossing" if 1.0 < self.crossing else "above_crossing"

    @property
    def side_of_peak(self) -> str | None:
        if self.peak is None:
            return None
        return "below_peak" if 1.0 < self.peak else "above_peak"

    @property
    def distance_to_lower_edge(self) -> float | None:
        """1 - r_low: the fractional k_y decrease that stabilises the model."""
        return None if self.lower_edge is None else 1.0 - self.lower_edge

    @property
    def distance_to_upper_edge(self) -> float | None:
        """r_high - 1: the fractional k_y increase that stabilises the model."""
        return None if self.upper_edge is None else self.upper_edge - 1.0

    @property
    def nearest_edge(self) -> str | None:
        lo, hi = self.distance_to_lower_edge, self.distance_to_upper_edge
        if lo is None and hi is None:
            return None
        if hi is None or (lo is not None and lo < hi):
            return "lower"
        return "upper"


@dataclass(frozen=True)
class MovedParameter:
    """A parameter's nominal (start / regulariser centre, or the host's value) and calibrated value."""

    name: str
    nominal: float
    value: float

    @property
    def ratio(self) -> float | None:
        return self.value / self.nominal if self.nominal != 0 else None

    @property
    def log10_change(self) -> float | None:
        r = self.ratio
        return math.log10(r) if r is not None and r > 0 else None

    @property
    def moved(self) -> bool:
        return not math.isclose(self.value, self.nominal, rel_tol=1e-6, abs_tol=1e-12)


@dataclass(frozen=True)
class CalibrationSolution:
    """One solution of the eigenvalue condition, verified with LAPACK.

    ``status``: ``ok`` (the LAPACK eigenvalue nearest the target meets it to ``verify_rtol`` and is
    the dominant one), ``not_dominant`` (met, but another mode grows faster) or ``target_missed``.
    ``eigenvalues`` [1/s]: every eigenvalue of the calibrated state matrix; ``matched_eigenvalue``
    the one nearest the target, ``dominant_eigenvalue_per_s`` the fastest growing.
    """

    status: str
    free_values: dict[str, float]
    parameters: dict[str, float]
    moved: tuple[MovedParameter, ...]
    eigenvalues: np.ndarray = field(repr=False, compare=False)
    matched_eigenvalue: complex
    dominant_eigenvalue_per_s: complex
    is_dominant: bool
    relative_error_frequency: float
    relative_error_growth_rate: float
    eigen_residual: float
    constraint_violation: float
    deviation: float
    solver_status: str
    iterations: int
    solve_time_s: float
    n_starts: int
    window: StabilityWindow | None
    host_nominal: dict[str, float] = field(default_factory=dict, repr=False)

    @property
    def parameter_changes(self) -> dict[str, MovedParameter]:
        """Every host parameter that differs from the host's nominal value (the shape given)."""
        out = {}
        for k, v in self.parameters.items():
            v0 = self.host_nominal.get(k)
            if v0 is None or math.isclose(v, v0, rel_tol=1e-12, abs_tol=0.0):
                continue
            out[k] = MovedParameter(k, float(v0), float(v))
        return out

    @property
    def frequency_hz(self) -> float:
        return float(self.matched_eigenvalue.imag / (2 * np.pi))

    @property
    def growth_rate_per_s(self) -> float:
        return float(self.matched_eigenvalue.real)


@dataclass(frozen=True)
class StartRecord:
    """What one start of the multi-start did."""

    start: dict[str, float]
    solver_status: str
    iterations: int
    solve_time_s: float
    constraint_violation: float
    outcome: str  # "solution <k>", "infeasible", "not_converged", "failed (<status>)"


@dataclass(frozen=True)
class CalibrationResult:
    """The calibration: status, all solutions found (verified), the selected one.

    ``status`` is ``ok`` only when the selected solution meets the target and is dominant;
    otherwise ``calibrated_nominal`` is None and ``message`` says why (``infeasible``: no start
    met the target within the bounds; ``not_dominant``: the target is matched only by a mode that
    is not the fastest growing; ``no_branch``: no solution on the requested side; ``target_missed``:
    IPOPT converged but LAPACK disagrees; ``failed``: no start converged and infeasibility is not
    established). ``best_reachable_growth_rate_per_s``: for a failed or infeasible calibration, the
    largest growth rate found at the target frequency within the bounds.
    """

    kind: ClassVar[str] = "calibration"

    status: str
    message: str
    target_frequency_hz: float
    target_growth_rate_per_s: float
    structural_damping: str
    free_names: tuple[str, ...]
    solutions: tuple[CalibrationSolution, ...]
    selected: int | None
    selection_rule: str
    starts: tuple[StartRecord, ...]
    uniqueness: str
    total_time_s: float
    best_reachable_growth_rate_per_s: float | None = None

    @property
    def ok(self) -> bool:
        return self.status == STATUS_OK

    @property
    def solution(self) -> CalibrationSolution | None:
        return None if self.selected is None else self.solutions[self.selected]

    @property
    def calibrated_nominal(self) -> dict[str, float] | None:
        """SI values of every host parameter of the calibrated model; None unless status is ok."""
        if not self.ok or self.solution is None:
            return None
        return dict(self.solution.parameters)

    @property
    def unique(self) -> bool:
        return sum(s.status == STATUS_OK for s in self.solutions) == 1
