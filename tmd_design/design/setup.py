"""Everything a design derives from (host, spec) once: space, scenarios, dense grid, the NLP."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..models import SymbolicModel
from ..spec.design import DesignSpec
from . import budget
from .band import BandProblem
from .formulation import EpigraphProblem, FormulationOptions
from .scenarios import ScenarioSet, UncertainAxis, scenario_corners, scenario_product, tolerance_corners
from .space import DesignSpace
from .verify import Evaluator, Verification, dense_counts, screen_design, verify_design

SCREEN_STRIDE = 10  # dense points per coarse point of a screening, per axis


@dataclass(frozen=True)
class Setup:
    """Everything derived from (host, spec) once: space, axes, scenarios, evaluator, NLP."""

    host: SymbolicModel
    spec: DesignSpec
    space: DesignSpace
    axes: tuple[UncertainAxis, ...]
    corners: np.ndarray
    scenarios: ScenarioSet
    counts: tuple[int, ...]
    ev: Evaluator
    problem: EpigraphProblem | BandProblem
    dense: ScenarioSet
    dense_nominal: ScenarioSet

    def verify(self, x: np.ndarray, scen: ScenarioSet, scenario_growth: np.ndarray | None = None,
               screened: Verification | None = None) -> Verification:
        """The full check: LAPACK on the scenarios and on every dense point (those of a
        ``screened`` check of the same ``x`` reused)."""
        return verify_design(self.ev, x, scen, self.axes, self.corners, self.counts, self.dense, scenario_growth,
                             screened)

    @property
    def screen_halfwidth(self) -> list[float]:
        """Per uncertain axis, the spacing of :meth:`screen`'s coarse points."""
        return [SCREEN_STRIDE * (a.high - a.low) / max(c - 1, 1) for a, c in zip(self.axes, self.counts)]

    def screen(self, x: np.ndarray, scen: ScenarioSet, scenario_growth: np.ndarray | None = None) -> Verification:
        """The screening check (a lower bound of :meth:`verify`'s worst case, ``complete=False``)."""
        return screen_design(self.ev, x, scen, self.dense, self.counts, SCREEN_STRIDE, scenario_growth=scenario_growth)


def setup(host: SymbolicModel, spec: DesignSpec) -> Setup:
    """Build the design space, scenario set and the (single) NLP of a spec."""
    bounds = [(t.name, t.dof, t.bounds("mass_ratio"), t.bounds("tuning_ratio"), t.bounds("damping_ratio"))
              for t in spec.tmds]
    space = DesignSpace.build(host, bounds, spec.reference_frequency_hz)
    axes = tuple(UncertainAxis(u.parameter, u.range[0], u.range[1], u.samples, u.sampling) for u in spec.uncertain)
    tol = spec.tolerances.relative()
    nominal = np.ones((1, 3 * space.n_tmd))
    corners = tolerance_corners(tol, space.n_tmd) if spec.tolerances.as_scenarios else nominal
    scen = scenario_product(host, axes, scenario_corners(tol, space.n_tmd) if spec.tolerances.as_scenarios else nominal)
    size = host.n_dof + space.n_tmd
    counts = tuple(dense_counts(axes, budget.dense_points(spec.verification.dense_points, size),
                                budget.dense_points_2d(spec.verification.dense_points_2d, size)))
    ev = Evaluator(host, space)
    fo = FormulationOptions(
        sigma_scale_per_s=spec.solver.sigma_scale_per_s,
        regularisation=spec.solver.regularisation,
        max_iter=spec.solver.max_iter,
    )
    problem = formulation(ev, spec, len(scen) + spec.verification.max_exchange_rounds, fo)
    dense = scenario_product(host, axes, corners, counts=counts, sampling="uniform")
    dense_nominal = scenario_product(host, axes, np.ones((1, 3 * space.n_tmd)), counts=counts, sampling="uniform")
    return Setup(host, spec, space, axes, corners, scen, counts, ev, problem, dense, dense_nominal)


# Host + TMD DOFs from which the band eigenvalues are tracked through the receptance: below, a
# LAPACK band is cheap and tracking's fallbacks cost more than they save (measured, designer with
# one TMD: 0.83-1.69 s tracked against 0.55-1.62 s with LAPACK bands at 3-7 DOFs; one 8-DOF start
# 0.17 s tracked, 0.35 s with LAPACK).
TRACKING_MIN_DOF = 8


def formulation(ev: Evaluator, spec: DesignSpec, n_slots: int, fo: FormulationOptions):
    """The NLP of the spec's ``solver.formulation`` (``auto``: by the size of host + TMDs)."""
    kind = spec.solver.formulation
    size = ev.host.n_dof + ev.space.n_tmd
    if kind == "auto":
        kind = "factor" if size <= spec.solver.factor_max_dof else "band"
    if kind == "factor":
        return EpigraphProblem(ev, n_slots, fo)
    return BandProblem(ev, fo, spec.solver.band_size, tracking=size >= TRACKING_MIN_DOF)
