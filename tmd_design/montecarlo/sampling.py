"""Samples of the uncertain parameters: a Gaussian copula with the requested marginals.

All samples are drawn up front from ``numpy.random.default_rng(random_seed)``, so they do not
depend on where they are evaluated. Row i of a run with N samples equals row i of any run with
more samples and the same random seed (the generator fills the (N, n) array row by row).

Correlation: standard normals Z (N, n) are correlated as Z L^T with L the Cholesky factor of R,
then each column is mapped to its marginal (normal: mean + std z; lognormal: exp(m + s z); uniform:
low + (high - low) Phi(z)). R is therefore the correlation of the normal scores: exactly the
Pearson correlation for normal marginals; for uniform marginals the rank (Spearman) correlation is
(6 / pi) asin(R / 2).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
from scipy.special import ndtr

from ..spec.montecarlo import LognormalSpec, MonteCarloSpec, NormalSpec, UniformSpec, check_correlation

Distribution = UniformSpec | NormalSpec | LognormalSpec


@dataclass(frozen=True)
class Samples:
    """Values (N, n) of the scattered parameters, one column per parameter in spec order."""

    names: tuple[str, ...]
    values: np.ndarray = field(repr=False)
    relative: tuple[bool, ...]


def correlation_matrix(spec: MonteCarloSpec) -> np.ndarray:
    """The correlation matrix of a Monte Carlo spec's parameters (identity when none is given)."""
    n = len(spec.parameters)
    return np.eye(n) if spec.correlation is None else np.array(spec.correlation, dtype=float)


def lognormal_log_parameters(mean: float, std: float) -> tuple[float, float]:
    """(m, s) of log X for a lognormal X with the given mean and standard deviation."""
    s2 = float(np.log1p((std / mean) ** 2))
    return float(np.log(mean) - 0.5 * s2), float(np.sqrt(s2))


def to_marginal(z: np.ndarray, dist: Distribution) -> np.ndarray:
    """Map standard-normal scores to the distribution's values (in the parameter's units)."""
    if isinstance(dist, NormalSpec):
        return dist.mean + dist.std * z
    if isinstance(dist, LognormalSpec):
        m, s = lognormal_log_parameters(dist.mean, dist.std)
        return np.exp(m + s * z)
    if isinstance(dist, UniformSpec):
        return dist.low + (dist.high - dist.low) * ndtr(z)
    raise TypeError(f"unknown distribution {dist!r}")


def correlated_normals(n_samples: int, correlation: np.ndarray, random_seed: int) -> np.ndarray:
    """(N, n) standard normals with correlation matrix ``correlation`` (checked)."""
    R = np.asarray(correlation, dtype=float)
    check_correlation(R, R.shape[0])
    Z = np.random.default_rng(random_seed).standard_normal((n_samples, R.shape[0]))
    if np.array_equal(R, np.eye(R.shape[0])):
        return Z
    return Z @ np.linalg.cholesky(R).T


def draw(distributions: Sequence[Distribution], n_samples: int, random_seed: int,
         correlation: np.ndarray | None = None) -> Samples:
    """Draw ``n_samples`` rows of the parameters, correlated through a Gaussian copula."""
    n = len(distributions)
    R = np.eye(n) if correlation is None else np.asarray(correlation, dtype=float)
    Z = correlated_normals(n_samples, R, random_seed)
    values = np.column_stack([to_marginal(Z[:, j], d) for j, d in enumerate(distributions)])
    return Samples(tuple(d.parameter for d in distributions), values, tuple(d.relative for d in distributions))
