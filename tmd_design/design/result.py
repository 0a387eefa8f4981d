"""Frozen results of the robust design, as plain data: the optimum, its verification, the
baselines, and the curves and maps the report draws (computed once, in :mod:`.curves`)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any, ClassVar

import numpy as np

from ..core import TMD
from .optimality import Optimality
from .space import DesignSpace


@dataclass(frozen=True)
class BaselineResult:
    """A reference design under the same drift and the same dense verification."""

    name: str
    x: np.ndarray | None
    variables: list[dict[str, Any]]
    worst_case_growth_rate: float
    worst_case_at: dict[str, float]
    time_s: float
    settings: dict[str, Any] = field(default_factory=dict)
    space: DesignSpace | None = field(default=None, repr=False, compare=False)


@dataclass(frozen=True)
class DriftCurve:
    """Worst (over the tolerance corners) growth rate of one design against the first uncertain axis."""

    label: str
    r: np.ndarray = field(repr=False)
    growth_rate_per_s: np.ndarray = field(repr=False)
    dashed: bool = False


@dataclass(frozen=True)
class StabilityMap:
    """Worst case over the optimisation drift samples (nominal corner) on a (mass, damping) grid
    at one tuning ratio, one TMD; ``worst_growth_rate_per_s`` has shape (n_mass, n_damping);
    ``drift_samples``: how many samples each value is the worst of; ``full_points``: the points per
    axis of a small host's map (a larger host's map has fewer, :func:`.budget.map_points`)."""

    title: str
    tuning_ratio: float
    mass_ratio: np.ndarray = field(repr=False)
    damping_ratio: np.ndarray = field(repr=False)
    worst_growth_rate_per_s: np.ndarray = field(repr=False)
    drift_samples: int = 0
    full_points: int = 0


@dataclass(frozen=True)
class DesignCurves:
    """What the design report draws: drift curves, the optimum's root locus, stability maps.

    ``markers`` are (label, mass_ratio, tuning_ratio, damping_ratio) of the optimum (first) and
    of the baselines with a TMD, for the maps.
    """

    axis: str
    drift: tuple[DriftCurve, ...]
    root_locus_r: np.ndarray = field(repr=False)
    root_locus: np.ndarray = field(repr=False)  # (N, n_dof) eigenvalues, Im >= 0, sorted by Im
    maps: tuple[StabilityMap, ...] = ()
    markers: tuple[tuple[str, float, float, float], ...] = ()


@dataclass(frozen=True)
class DesignResult:
    """The verified optimum of one objective (see :func:`tmd_design.design.solve.design_tmd`).

    Timings [s]: ``total_time_s`` is the optimiser with its verification: start screening, the
    IPOPT multi-start, the exchange loop and every LAPACK check (sampled scenarios and the full
    dense grid), plus, for ``min_mass`` run on its own, the min-max optimisation it starts from.
    It excludes the NLP build (``setup_time_s``; 0 when a :class:`~tmd_design.design.solve.Designer`
    was reused) and the sensitivity report (``sensitivity_time_s``). ``solver_time_s`` (IPOPT) and
    ``verification_time_s`` (LAPACK checks) are parts of ``total_time_s``.
    """

    kind: ClassVar[str] = "design_objective"

    def plot(self, ax=None):
        """The worst-case growth rate against the drift for the design and every baseline on the given axis or a new figure; returns the figure."""
        from ..report.render.design import draw_drift_curves

        return draw_drift_curves(self, ax)

    objective: str
    x: np.ndarray
    variables: list[dict[str, Any]]
    worst_case_growth_rate: float
    worst_case_at: dict[str, float]
    worst_case_tolerance_factors: tuple[float, ...]
    scenario_worst_growth_rate: float
    margin_per_s: float
    solver_status: str
    iterations: int
    solver_time_s: float
    total_time_s: float
    verification_time_s: float
    sensitivity_time_s: float
    setup_time_s: float
    verified: bool
    feasible: bool
    knife_edge: bool
    knife_edge_threshold_per_s: float
    sensitivity: dict[str, dict[str, Any]]
    exchange_rounds: int
    n_scenarios: int
    n_dense: int
    multistart: list[dict[str, Any]]
    baselines: tuple[BaselineResult, ...]
    notes: tuple[str, ...]
    reference_frequency_hz: float
    space: DesignSpace = field(repr=False, compare=False)
    curves: DesignCurves | None = field(default=None, repr=False, compare=False)
    optimality: Optimality | None = None

    @property
    def tmds(self) -> tuple[TMD, ...]:
        """The designed TMDs (SI values and their ratio references)."""
        return self.space.tmds_at(self.x)

    @property
    def total_mass_ratio(self) -> float:
        return float(np.sum(self.x[self.space.kind_index("mass_ratio")]))

    def baseline(self, name: str) -> BaselineResult:
        for b in self.baselines:
            if b.name == name:
                return b
        raise KeyError(f"no baseline {name!r}; have {[b.name for b in self.baselines]}")


@dataclass(frozen=True)
class DesignStudy:
    """Every objective's verified design; the first listed is the primary one.

    ``equal_mass`` is the min-max design at the fixed mass ratio of ``equal_mass_comparison`` and
    ``equal_mass_reference`` the reference TMD's baseline under the same verification (or None).
    """

    kind: ClassVar[str] = "design"
    results: tuple[DesignResult, ...]
    equal_mass: DesignResult | None = None
    equal_mass_reference: BaselineResult | None = None

    @property
    def primary(self) -> DesignResult:
        return self.results[0]


@dataclass(frozen=True)
class BranchEntry:
    """The design on one calibration branch."""

    index: int
    label: str
    parameters: dict
    side: str | None
    design: DesignResult  # primary objective
    certified_decay_rate_per_s: float | None


@dataclass(frozen=True)
class BranchesStudy:
    """Designs on every calibration branch side by side; ``disagreements`` says where the
    recommendations differ from the selected branch's (see :func:`.branches.disagreements`)."""

    kind: ClassVar[str] = "branches"
    entries: tuple[BranchEntry, ...]
    selected: int
    disagreements: tuple[str, ...] = ()
