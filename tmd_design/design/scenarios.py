"""Scenarios of the robust design: uncertain host parameters x TMD manufacturing tolerances.

A scenario fixes every host parameter (one row of the host parameter vector) and one multiplier
per design variable (the tolerance corner; 1 = nominal). The drift factor ``ky_drift`` scales the
model family's drift target (:mod:`tmd_design.core.drift`: ky for the friction oscillator, the
structural stiffness of a matrix model); any other uncertain parameter is a host parameter name
with an absolute range. The factory is "rockit style": axes are declared once, and the same
declaration yields the sparse optimisation samples and the dense verification grid.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ..core import DRIFT, RATIOS, Drift
from ..models import SymbolicModel

SAMPLINGS = ("uniform", "chebyshev")
DESIGN_VARIABLES = RATIOS


def sample_axis(low: float, high: float, count: int, sampling: str = "uniform") -> np.ndarray:
    """Ascending samples on [low, high]; both ends always included.

    ``chebyshev`` uses the Chebyshev-Gauss-Lobatto points (extrema of T_{count-1}), which cluster
    at the ends of the range, where the worst case of a drift usually sits.
    """
    if sampling not in SAMPLINGS:
        raise ValueError(f"sampling must be one of {SAMPLINGS}, got {sampling!r}")
    if count < 1:
        raise ValueError(f"count must be >= 1, got {count}")
    if count == 1:
        return np.array([0.5 * (low + high)])
    if sampling == "uniform":
        u = np.linspace(0.0, 1.0, count)
    else:
        u = 0.5 * (1.0 - np.cos(np.pi * np.arange(count) / (count - 1)))
    return low + (high - low) * u


@dataclass(frozen=True)
class UncertainAxis:
    """One uncertain parameter: ``ky_drift`` (factor) or a host parameter name (absolute)."""

    parameter: str
    low: float
    high: float
    samples: int = 21
    sampling: str = "chebyshev"

    def drift(self, drift_target: str) -> Drift:
        """What this axis varies on a model whose ``ky_drift`` scales ``drift_target``."""
        return Drift.resolve(self.parameter, drift_target, "factor" if self.parameter == DRIFT else "absolute")

    def values(self, count: int | None = None, sampling: str | None = None) -> np.ndarray:
        return sample_axis(self.low, self.high, count or self.samples, sampling or self.sampling)


@dataclass(frozen=True)
class ScenarioSet:
    """N scenarios: uncertain values (N, n_u), host parameter rows (N, n_p), multipliers (N, n_x).

    ``host_matrices`` optionally carries the host's (M, D, K) stacks evaluated once per distinct
    host point, and ``host_index`` (N,) the row of each scenario in them: the tolerance corners
    share their host, so a dense grid holds one host matrix per grid point, not per corner.
    """

    axis_names: tuple[str, ...]
    uncertain: np.ndarray
    host_parameters: np.ndarray
    tolerance_factors: np.ndarray
    host_matrices: tuple[np.ndarray, np.ndarray, np.ndarray] | None = field(default=None, repr=False, compare=False)
    host_index: np.ndarray | None = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        if self.host_matrices is not None and self.host_index is None:
            object.__setattr__(self, "host_index", np.arange(len(self)))

    def with_host_matrices(self, host: SymbolicModel) -> "ScenarioSet":
        """The same set carrying the host's (M, D, K) stacks, evaluated once for reuse."""
        return replace(self, host_matrices=host.matrices_batch(self.host_parameters), host_index=np.arange(len(self)))

    def host_stacks(self, host: SymbolicModel) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """The host's (M, D, K) of every scenario, shape (N, n, n) each."""
        if self.host_matrices is None:
            return host.matrices_batch(self.host_parameters)
        return tuple(H[self.host_index] for H in self.host_matrices)

    def __len__(self) -> int:
        return int(self.host_parameters.shape[0])

    def subset(self, index: Sequence[int] | np.ndarray) -> "ScenarioSet":
        idx = np.atleast_1d(np.asarray(index, dtype=int))
        hi = None if self.host_matrices is None else self.host_index[idx]
        return ScenarioSet(self.axis_names, self.uncertain[idx], self.host_parameters[idx], self.tolerance_factors[idx],
                           self.host_matrices, hi)

    def concat(self, other: "ScenarioSet") -> "ScenarioSet":
        if other.axis_names != self.axis_names:
            raise ValueError("scenario sets over different axes")
        hm = hi = None
        if self.host_matrices is not None and other.host_matrices is not None:
            offset = self.host_matrices[0].shape[0]
            hm = tuple(np.concatenate([a, b]) for a, b in zip(self.host_matrices, other.host_matrices))
            hi = np.concatenate([self.host_index, other.host_index + offset])
        return ScenarioSet(
            self.axis_names,
            np.vstack([self.uncertain, other.uncertain]),
            np.vstack([self.host_parameters, other.host_parameters]),
            np.vstack([self.tolerance_factors, other.tolerance_factors]),
            hm,
            hi,
        )

    def where(self, i: int) -> dict[str, float]:
        """Uncertain parameter -> value of scenario ``i`` (JSON-ready)."""
        return {n: float(v) for n, v in zip(self.axis_names, self.uncertain[i])}


def tolerance_corners(relative: Mapping[str, float], n_tmd: int, include_nominal: bool = True) -> np.ndarray:
    """Multipliers (n_c, 3 n_tmd) for every corner of the relative tolerance box.

    ``relative`` maps a design variable name to its relative tolerance (0.02 = +-2 %); variables
    with zero tolerance do not multiply the corner count. The nominal design (all ones) is the
    first row when ``include_nominal``.
    """
    for key in relative:
        if key not in DESIGN_VARIABLES:
            raise KeyError(f"tolerance for unknown design variable {key!r}; known: {DESIGN_VARIABLES}")
    cols = [
        (i * 3 + DESIGN_VARIABLES.index(name), float(tol))
        for i in range(n_tmd)
        for name, tol in relative.items()
        if tol > 0
    ]
    rows = [np.ones(3 * n_tmd)] if include_nominal or not cols else []
    for signs in itertools.product((-1.0, 1.0), repeat=len(cols)):
        f = np.ones(3 * n_tmd)
        for (j, tol), s in zip(cols, signs):
            f[j] = 1.0 + s * tol
        rows.append(f)
    return np.array(rows)


def scenario_corners(relative: Mapping[str, float], n_tmd: int) -> np.ndarray:
    """The tolerance corners the optimisation carries: every corner for one TMD; for several, each
    TMD's own corners with the others nominal, plus the corners where every TMD deviates alike
    (TMDs made in one batch drift together). 4 n + 5 rows instead of 4^n + 1 for two tolerances
    per TMD; the dense verification still covers every corner, and the exchange loop adds any
    corner it finds worse."""
    if n_tmd <= 1:
        return tolerance_corners(relative, n_tmd)
    own = tolerance_corners(relative, 1, include_nominal=False)
    rows = [np.ones(3 * n_tmd)]
    for i in range(n_tmd):
        for c in own:
            f = np.ones(3 * n_tmd)
            f[3 * i : 3 * i + 3] = c
            rows.append(f)
    rows.extend(np.tile(c, n_tmd) for c in own)
    return _dedupe(np.array(rows))


def _dedupe(rows: np.ndarray) -> np.ndarray:
    keep: list[int] = []
    for i, r in enumerate(rows):
        if not any(np.array_equal(r, rows[j]) for j in keep):
            keep.append(i)
    return rows[keep]


def host_rows(host: SymbolicModel, axis_names: Sequence[str], values: np.ndarray) -> np.ndarray:
    """Host parameter rows for uncertain values (N, n_u); ``ky_drift`` scales the drift target."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    columns: dict[str, np.ndarray] = {}
    for j, name in enumerate(axis_names):
        d = UncertainAxis(name, 0.0, 1.0).drift(host.drift_target)
        host.index(d.parameter)
        columns[d.parameter] = d.value(values[:, j], host.nominal[d.parameter])
    if not columns:
        return np.tile(host.parameter_vector(), (values.shape[0], 1))
    return host.parameter_batch(columns)


def scenario_product(
    host: SymbolicModel,
    axes: Sequence[UncertainAxis],
    corners: np.ndarray,
    counts: Sequence[int] | None = None,
    sampling: str | None = None,
) -> ScenarioSet:
    """Tensor product of the axes' samples with the tolerance corners.

    ``counts``/``sampling`` override each axis' own (dense verification uses uniform grids).
    """
    names = tuple(a.parameter for a in axes)
    if len(set(names)) != len(names):
        raise ValueError(f"uncertain parameters repeated: {names}")
    grids = [a.values(c, sampling) for a, c in zip(axes, counts or [None] * len(axes))]
    pts = np.array(list(itertools.product(*grids))) if grids else np.zeros((1, 0))
    corners = np.atleast_2d(corners)
    n_p, n_c = pts.shape[0], corners.shape[0]
    unc = np.repeat(pts, n_c, axis=0)
    fac = np.tile(corners, (n_p, 1))
    rows = host_rows(host, names, pts)
    # host matrices once per uncertain point (the corners only change the TMDs)
    return ScenarioSet(names, unc, np.repeat(rows, n_c, axis=0), fac, host.matrices_batch(rows),
                       np.repeat(np.arange(n_p), n_c))


def point_scenarios(host: SymbolicModel, axis_names: Sequence[str], values: np.ndarray, factors: np.ndarray) -> ScenarioSet:
    """Scenarios at given uncertain values and multipliers (row-aligned)."""
    values = np.atleast_2d(np.asarray(values, dtype=float)).reshape(-1, len(axis_names))
    scen = ScenarioSet(tuple(axis_names), values, host_rows(host, axis_names, values), np.atleast_2d(factors))
    return scen.with_host_matrices(host)
