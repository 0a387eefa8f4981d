"""The YAML ``monte_carlo`` study: scattered parameters, sample count and seed, executor.

Distribution parameters are in the units of the parameter (``ky_N_per_m`` in N/m, ratios and
``ky_drift`` dimensionless). ``relative: true`` makes the sample a factor on each design's own
value of the parameter (a manufacturing tolerance: ``tmd1_tuning_ratio`` normal with mean 1,
std 0.02 scatters every design's tuning by 2 %); otherwise the sample replaces the value.
"""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from .model import TMDSpec
from .base import Finite, Name, Overrides, ParameterName, Positive, Strict



class _Uncertain(Strict):
    parameter: ParameterName
    relative: bool = False


class UniformSpec(_Uncertain):
    """Uniform on [low, high]."""

    distribution: Literal["uniform"]
    low: Finite
    high: Finite

    @model_validator(mode="after")
    def _ordered(self) -> "UniformSpec":
        if not self.low < self.high:
            raise ValueError(f"uniform '{self.parameter}': expected low < high, found low = {self.low}, high = {self.high}")
        return self


class NormalSpec(_Uncertain):
    """Normal with the given mean and standard deviation."""

    distribution: Literal["normal"]
    mean: Finite
    std: Positive


class LognormalSpec(_Uncertain):
    """Lognormal with the given mean and standard deviation of the parameter itself (not of its
    logarithm); always positive."""

    distribution: Literal["lognormal"]
    mean: Positive
    std: Positive


UncertainParameter = Annotated[UniformSpec | NormalSpec | LognormalSpec, Field(discriminator="distribution")]


class ExecutorSpec(Strict):
    """Where the samples are evaluated. ``processes`` with no ``workers``: one per core. ``dask``
    with no ``scheduler``: a LocalCluster of ``workers`` processes started for the run."""

    kind: Literal["serial", "processes", "dask"] = "processes"
    workers: Annotated[int, Field(ge=1, le=4096)] | None = None
    scheduler: Annotated[str, Field(pattern=r"^(tcp|tls|inproc|ucx)://\S+$")] | None = None

    @model_validator(mode="after")
    def _scheduler_needs_dask(self) -> "ExecutorSpec":
        if self.scheduler is not None and self.kind != "dask":
            raise ValueError(f"scheduler is only used with kind: dask (found kind: {self.kind})")
        return self


# Every sample's parameters and growth rates are kept for the report (histograms, influence); at
# 2e6 samples that is about 0.2 GB per design on a 10-parameter study.
MAX_SAMPLES = 2_000_000


class MonteCarloSpec(Strict):
    """Probability of instability under parameter scatter, for one or more designs.

    ``designs`` maps a name to parameter overrides (e.g. TMD ratios through the virtual names
    ``tmd1_mass_ratio`` ...); with none, the model as specified is the only design. ``set`` applies
    to every design. ``correlation`` (optional) is the correlation matrix of the parameters in the
    order listed, imposed through a Gaussian copula.
    """

    kind: Literal["monte_carlo"]
    name: Name
    samples: Annotated[int, Field(ge=10, le=MAX_SAMPLES)] = 10000
    random_seed: Annotated[int, Field(ge=0)] = 0
    parameters: Annotated[list[UncertainParameter], Field(min_length=1)]
    correlation: list[list[Finite]] | None = None
    set: Overrides = {}
    designs: dict[str, Overrides] = {}
    tmds: list[TMDSpec] | None = None  # None: the model's TMDs; a list (maybe empty) replaces them
    confidence: Annotated[float, Field(gt=0.5, lt=1.0)] = 0.95
    interval: Literal["wilson", "clopper_pearson"] = "wilson"
    executor: ExecutorSpec | None = None
    chunk_size: Annotated[int, Field(ge=16, le=1_000_000)] = 4096
    histogram_bins: Annotated[int, Field(ge=5, le=1000)] = 60
    description: str = ""

    @model_validator(mode="after")
    def _consistent(self) -> "MonteCarloSpec":
        names = [p.parameter for p in self.parameters]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"parameters scattered more than once: {', '.join(dup)}")
        if self.correlation is not None:
            check_correlation(self.correlation, len(names))
        return self


def _cholesky_pivot(A: list[list[float]]) -> float:
    """Smallest Cholesky pivot of a symmetric matrix (<= 0: not positive definite); pure Python."""
    n = len(A)
    L = [[0.0] * n for _ in range(n)]
    smallest = float("inf")
    for j in range(n):
        d = A[j][j] - sum(L[j][k] ** 2 for k in range(j))
        smallest = min(smallest, d)
        if d <= 0:
            return d
        L[j][j] = d**0.5
        for i in range(j + 1, n):
            L[i][j] = (A[i][j] - sum(L[i][k] * L[j][k] for k in range(j))) / L[j][j]
    return smallest


def check_correlation(R, n: int, tol: float = 1e-10) -> None:
    """ValueError unless ``R`` is an n x n symmetric positive-definite matrix with unit diagonal.

    ``R`` is a nested sequence (or anything with ``tolist``); checked in pure Python, so the schema
    needs no numerical library.
    """
    rows = R.tolist() if hasattr(R, "tolist") else [list(r) for r in R]
    lengths = [len(r) for r in rows]
    if len(rows) != n or any(k != n for k in lengths):
        raise ValueError(f"correlation must be {n} x {n} (one row and column per parameter), found rows of lengths {lengths}")
    A = [[float(v) for v in r] for r in rows]
    diag = [A[i][i] for i in range(n)]
    if any(abs(d - 1.0) > tol for d in diag):
        raise ValueError(f"correlation must have a unit diagonal, found {diag}")
    i, j = max(((i, j) for i in range(n) for j in range(n)), key=lambda ij: abs(A[ij[0]][ij[1]] - A[ij[1]][ij[0]]))
    if abs(A[i][j] - A[j][i]) > tol:
        raise ValueError(f"correlation must be symmetric: entry [{i}][{j}] = {A[i][j]} but [{j}][{i}] = {A[j][i]}")
    if any(abs(v) > 1.0 for r in A for v in r):
        raise ValueError("correlation entries must lie in [-1, 1]")
    pivot = _cholesky_pivot(A)
    if pivot <= tol:
        raise ValueError(f"correlation must be positive definite; its smallest Cholesky pivot is {pivot:.3g}")
