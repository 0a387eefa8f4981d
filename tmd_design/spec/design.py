"""The YAML ``design`` section: robust (min-max) TMD design over drift and tolerances."""

from __future__ import annotations

from typing import Literal

from pydantic import Field, field_validator, model_validator

from .base import NonNegative, Positive, Range, Strict

Objective = Literal["min_max_growth", "min_mass"]


class TMDBoundsSpec(Strict):
    """One TMD to design: a number fixes a ratio, a [low, high] range frees it within bounds."""

    name: str = "tmd1"
    dof: str = "y"
    mass_ratio: Positive | Range = (0.01, 0.15)
    tuning_ratio: Positive | Range = (0.5, 2.0)
    damping_ratio: NonNegative | Range = (0.01, 0.30)

    def bounds(self, field_name: str) -> tuple[float, float]:
        v = getattr(self, field_name)
        return (float(v), float(v)) if isinstance(v, (int, float)) else (float(v[0]), float(v[1]))

    @model_validator(mode="after")
    def _positive_bounds(self) -> "TMDBoundsSpec":
        for f in ("mass_ratio", "tuning_ratio"):
            if self.bounds(f)[0] <= 0:
                raise ValueError(f"{f} must be > 0")
        if self.bounds("damping_ratio")[0] < 0:
            raise ValueError("damping_ratio must be >= 0")
        return self


class UncertainSpec(Strict):
    """An uncertain parameter: ``ky_drift`` (the drift factor r on the model's drift target, see
    :mod:`tmd_design.core.drift`) or a model parameter name with an absolute range."""

    parameter: str = "ky_drift"
    range: Range
    samples: int = Field(21, ge=1, le=401)
    sampling: Literal["uniform", "chebyshev"] = "chebyshev"


class TolerancesSpec(Strict):
    """Relative manufacturing tolerances (0.02 = +-2 %). ``as_scenarios`` adds every corner of the
    tolerance box to the optimisation scenarios; the sensitivity report always uses them."""

    mass_ratio: NonNegative = 0.0
    tuning_ratio: NonNegative = 0.02
    damping_ratio: NonNegative = 0.20
    as_scenarios: bool = True

    def relative(self) -> dict[str, float]:
        return {"mass_ratio": self.mass_ratio, "tuning_ratio": self.tuning_ratio, "damping_ratio": self.damping_ratio}


MAX_DENSE_POINTS = 100_001
MAX_DENSE_POINTS_2D = 1001


class VerificationSpec(Strict):
    """Dense LAPACK verification and the exchange loop.

    ``dense_points`` (one uncertain axis) and ``dense_points_2d`` (per axis, two or more): a count
    or ``auto``: 2001 / 201 up to 8 DOFs of host and TMDs, fewer beyond, down to 101 / 31 (the
    cost of one check grows like the cube of the size; see :mod:`tmd_design.design.budget`).
    """

    dense_points: int | Literal["auto"] = "auto"
    dense_points_2d: int | Literal["auto"] = Field("auto", description="per axis when there are 2+ uncertain axes")

    @field_validator("dense_points", "dense_points_2d")
    @classmethod
    def _at_least_11(cls, v: int | str, info) -> int | str:
        if v != "auto" and v < 11:
            raise ValueError(f"at least 11 points (or auto), got {v}")
        cap = MAX_DENSE_POINTS if info.field_name == "dense_points" else MAX_DENSE_POINTS_2D
        if v != "auto" and v > cap:
            raise ValueError(f"at most {cap} points (or auto), got {v}: each point is an eigenvalue problem per "
                             "scenario, and the grid of a 2-axis drift is the square of this")
        return v
    exchange_tolerance_per_s: Positive = 1e-3
    exchange_tolerance_relative: Positive = 1e-4
    max_exchange_rounds: int = Field(8, ge=0, le=50)
    knife_edge_threshold_per_s: Positive = 1.0


MAX_GRID_DESIGNS = 1_000_000


class BaselinesSpec(Strict):
    """Reference designs verified the same way.

    ``grid_resolution``: points per free variable, or ``auto``: 21 for one TMD up to 8 DOFs of host
    and TMDs, fewer for more TMDs or a larger host (:func:`tmd_design.design.budget.grid_resolution`).
    ``differential_evolution``: true, false or ``auto`` (run where its cost stays within that of
    one TMD on a 16-DOF host; :func:`tmd_design.design.budget.de_enabled`; the report says when
    it did not run).
    """

    enabled: bool = True
    grid_resolution: int | Literal["auto"] = "auto"
    differential_evolution: bool | Literal["auto"] = "auto"
    de_random_seed: int = 0
    de_popsize: int = Field(15, ge=4)
    de_maxiter: int = Field(300, ge=1)
    de_tol: NonNegative = 1e-8
    # the designer's own exchange tolerance: a tighter one doubles its generations for no better answer
    de_atol_per_s: NonNegative = 1e-3

    @field_validator("grid_resolution")
    @classmethod
    def _grid_points(cls, v: int | str) -> int | str:
        if v != "auto" and not 2 <= v <= 201:
            raise ValueError(f"expected 2 to 201 points per variable (or auto); found {v}")
        return v


class SolverSpec(Strict):
    """IPOPT settings and the documented tie-break (see tmd_design.design.formulation).

    ``formulation``: ``factor`` (the characteristic polynomial as a product of lifted quadratic
    factors, exact Hessian; its size grows with the host), ``band`` (LAPACK eigenvalues of the band
    below each scenario's spectral abscissa with exact first derivatives, L-BFGS; its size does not
    grow with the host) or ``auto`` (``factor`` up to ``factor_max_dof`` DOFs of host and TMDs,
    ``band`` beyond: the measured crossover, see benchmarks/RESULTS.md). ``band_size``: eigenvalues
    per scenario carried as constraints (default: number of TMDs + 2).
    """

    regularisation: NonNegative = 1e-5
    sigma_scale_per_s: Positive = 10.0
    max_iter: int = Field(500, ge=1)
    feasibility_backoff_per_s: NonNegative = 2e-3
    formulation: Literal["auto", "factor", "band"] = "auto"
    factor_max_dof: int = Field(3, ge=1, le=12)
    band_size: int | None = Field(None, ge=1, le=64)


class DesignSpec(Strict):
    """The ``design`` section."""

    objective: Objective | tuple[Objective, ...] = "min_max_growth"
    margin_per_s: NonNegative = 0.0
    reference_frequency_hz: Positive = 260.0
    tmds: tuple[TMDBoundsSpec, ...] = (TMDBoundsSpec(),)
    uncertain: tuple[UncertainSpec, ...] = (UncertainSpec(range=(0.7, 1.3)),)
    tolerances: TolerancesSpec = TolerancesSpec()
    verification: VerificationSpec = VerificationSpec()
    multistart: int = Field(3, ge=1, le=64)
    baselines: BaselinesSpec = BaselinesSpec()
    solver: SolverSpec = SolverSpec()
    # Also solve min_max_growth with every TMD's mass ratio fixed at this value (tuning and damping
    # free), to compare with the reference TMD at equal mass.
    equal_mass_comparison: Positive | None = None
    # global: a design that a screened point of the box or a baseline beats is a failure (after a
    # restart from the better point); local: the optimality record is only reported.
    search: Literal["global", "local"] = "global"

    @property
    def objectives(self) -> tuple[str, ...]:
        return (self.objective,) if isinstance(self.objective, str) else tuple(self.objective)

    @field_validator("objective")
    @classmethod
    def _some_objective(cls, v):
        if not isinstance(v, str) and (not v or len(set(v)) != len(v)):
            raise ValueError(f"expected one objective or a list of distinct ones "
                             f"(min_max_growth, min_mass); found {list(v)}")
        return v

    @field_validator("tmds")
    @classmethod
    def _unique_tmds(cls, v: tuple[TMDBoundsSpec, ...]) -> tuple[TMDBoundsSpec, ...]:
        if not v:
            raise ValueError("at least one TMD")
        names = [t.name for t in v]
        if len(set(names)) != len(names):
            raise ValueError(f"TMD names must be unique: {names}")
        return v

    @field_validator("baselines")
    @classmethod
    def _grid_size(cls, v: BaselinesSpec, info) -> BaselinesSpec:
        res, tmds = v.grid_resolution, info.data.get("tmds", ())
        n_free = sum(t.bounds(f)[0] < t.bounds(f)[1] for t in tmds for f in ("mass_ratio", "tuning_ratio", "damping_ratio"))
        if v.enabled and res != "auto" and n_free and res**n_free > MAX_GRID_DESIGNS:
            best = int(MAX_GRID_DESIGNS ** (1.0 / n_free) + 1e-9)
            raise ValueError(f"grid_resolution {res} over {n_free} free design variables is {res**n_free:,} grid "
                             f"designs (at most {MAX_GRID_DESIGNS:,}); use auto or at most {best}")
        return v

    @field_validator("uncertain")
    @classmethod
    def _unique_params(cls, v: tuple[UncertainSpec, ...]) -> tuple[UncertainSpec, ...]:
        names = [u.parameter for u in v]
        if len(set(names)) != len(names):
            raise ValueError(f"uncertain parameters repeated: {names}")
        return v
