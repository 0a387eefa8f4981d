"""Frozen results of the nondimensional study: plain data (numbers, strings, tuples, numpy arrays).

The report (:mod:`tmd_design.report.render.nondimensional`) reads them; they pickle.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from .pi_groups import PiGroups

# Columns of CollapseCase.two_groups / .canonical.
GROWTH_RATE_W0, GROWTH_RATE_W2, ONSET = 0, 1, 2


def spread(a) -> float:
    """max - min of the finite values (NaN if there are none)."""
    a = np.asarray(a, dtype=float)
    a = a[np.isfinite(a)]
    return float(a.max() - a.min()) if a.size else float("nan")


@dataclass(frozen=True)
class MarkedPoint:
    """A labelled point on a map (x, y in the map's coordinates)."""

    label: str
    x: float
    y: float


@dataclass(frozen=True)
class PiMap:
    """sigma / w0 over the (Pi1, Pi2) slice (rows: Pi2, columns: Pi1) and the boundaries."""

    family: str
    pi3: float
    K22: float
    KN: float
    Dx: float
    Dy: float
    pi1: np.ndarray
    pi2: np.ndarray
    growth_rate_damped: np.ndarray
    growth_rate_undamped: np.ndarray
    boundary_pi2: np.ndarray
    flutter_pi1_closed_form: np.ndarray
    divergence_pi1_closed_form: np.ndarray
    onset_pi1_undamped_numeric: np.ndarray
    onset_pi1_damped_numeric: np.ndarray
    onset_pi1_tmd_numeric: np.ndarray | None
    max_boundary_error: float
    boundary_rows_compared: int
    boundary_count_mismatches: int
    marks: tuple[MarkedPoint, ...]


@dataclass(frozen=True)
class DesignMap:
    """sigma / w0 over (m_R, zeta) (rows: zeta, columns: m_R) at fixed tuning."""

    tuning_ratio: float
    tuning_ratio_w2: float
    dof: str
    mass_ratio: np.ndarray
    damping_ratio: np.ndarray
    growth_rate: np.ndarray
    host_growth_rate: float
    best_mass_ratio: float
    best_damping_ratio: float
    best_growth_rate: float
    stable_fraction: float
    marks: tuple[MarkedPoint, ...]


@dataclass(frozen=True)
class CollapseCase:
    """Samples of one case; columns of the arrays: sigma/w0, sigma/w2, onset (Pi1 or kappa).

    ``two_groups``: the seed's groups held; ``canonical``: the complete set held.
    """

    label: str
    base_growth_rate: float
    base_growth_rate_w2: float
    base_onset_pi1: float
    base_onset_kappa: float
    two_groups: np.ndarray
    canonical: np.ndarray

    def verdict_changes(self, tol: float = 1e-6) -> int:
        """Samples with the seed's groups whose stable/unstable verdict differs from the problem's."""
        base = self.base_growth_rate > tol
        return int(np.sum((self.two_groups[:, GROWTH_RATE_W0] > tol) != base))

    def spread(self, held: str, column: int) -> float:
        """max - min over the samples of one column (``held``: "two_groups" or "canonical")."""
        return spread(getattr(self, held)[:, column])

    def extent(self, held: str, column: int) -> tuple[float, float]:
        """(min, max) over the samples of one column, NaN samples ignored."""
        a = getattr(self, held)[:, column]
        return float(np.nanmin(a)), float(np.nanmax(a))


@dataclass(frozen=True)
class CollapseCheck:
    """The collapse check: the sampled brakes' settings and one :class:`CollapseCase` per case."""

    n_samples: int
    random_seed: int
    coupling_ratio_range: tuple[float, float]
    alpha_deg_range: tuple[float, float]
    contact_ratio_range: tuple[float, float]
    families: tuple[str, ...]
    cases: tuple[CollapseCase, ...]

    @property
    def claim_holds(self) -> bool:
        """True if fixing (Pi1, Pi2) pins the growth rate to 1e-9 in every case."""
        return all(c.spread("two_groups", GROWTH_RATE_W0) < 1e-9 for c in self.cases)


@dataclass(frozen=True)
class NondimensionalResult:
    """Everything the nondimensional study produced for one problem."""

    kind: ClassVar[str] = "nondimensional"
    label: str
    omega0_rad_per_s: float
    groups: PiGroups
    round_trip_eigenvalue_error: float
    round_trip_parameter_error: float
    pi_map: PiMap
    design_map: DesignMap
    collapse: CollapseCheck
