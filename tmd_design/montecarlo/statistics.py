"""Binomial confidence intervals and the influence of each scattered parameter."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import binomtest, norm, spearmanr

QUANTILES = (0.01, 0.05, 0.25, 0.5, 0.75, 0.95, 0.99)


def wilson_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Wilson score interval for a binomial proportion k / n (Wilson 1927)."""
    if n <= 0:
        return (float("nan"), float("nan"))
    z = float(norm.ppf(0.5 + 0.5 * confidence))
    p = k / n
    denom = 1.0 + z * z / n
    centre = (p + z * z / (2 * n)) / denom
    half = z * np.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / denom
    return (max(0.0, float(centre - half)), min(1.0, float(centre + half)))


def clopper_pearson_interval(k: int, n: int, confidence: float = 0.95) -> tuple[float, float]:
    """Exact (Clopper-Pearson) interval, from ``scipy.stats.binomtest(k, n).proportion_ci``."""
    if n <= 0:
        return (float("nan"), float("nan"))
    ci = binomtest(int(k), int(n)).proportion_ci(confidence_level=confidence, method="exact")
    return (float(ci.low), float(ci.high))


def proportion_interval(k: int, n: int, confidence: float, method: str) -> tuple[float, float]:
    if method == "wilson":
        return wilson_interval(k, n, confidence)
    if method == "clopper_pearson":
        return clopper_pearson_interval(k, n, confidence)
    raise ValueError(f"unknown interval method {method!r}; known: wilson, clopper_pearson")


@dataclass(frozen=True)
class Influence:
    """How one scattered parameter drives instability.

    ``spearman_rho``: rank correlation of the parameter with the spectral abscissa (numerically
    zero growth rates counted as 0; growth rates equal to within the numerical tolerance rank as
    ties). ``p_unstable_bottom_quartile`` / ``_top_quartile``: P(unstable)
    among the samples in the parameter's lowest / highest quarter.
    """

    parameter: str
    spearman_rho: float
    p_unstable_bottom_quartile: float
    p_unstable_top_quartile: float

    @property
    def quartile_difference(self) -> float:
        return self.p_unstable_top_quartile - self.p_unstable_bottom_quartile


def influence(X: np.ndarray, names: Sequence[str], sigma: np.ndarray, unstable: np.ndarray,
              resolution: float = 0.0) -> tuple[Influence, ...]:
    """Influence of each column of X, sorted by decreasing |Spearman rho| (undefined rho last).

    ``resolution`` [1/s]: growth rates are ranked on this grid, so that samples equal up to
    rounding tie. Stable samples often share one growth rate (modes that do not interact keep
    their own damping): half of the seed TMD variant's no-TMD samples sit at -13.3957510750 1/s
    to 1e-13, and ranking their rounding moved rho from 0.66 to 0.70 between two CPUs.
    """
    if resolution > 0:
        sigma = np.round(np.asarray(sigma) / resolution)
    out = []
    for j, name in enumerate(names):
        x = X[:, j]
        if np.ptp(x) == 0 or np.ptp(sigma) == 0:
            rho = float("nan")
        else:
            rho = float(spearmanr(x, sigma).statistic)
        q1, q3 = np.quantile(x, [0.25, 0.75])
        lo, hi = x <= q1, x >= q3
        out.append(Influence(name, rho, float(np.mean(unstable[lo])), float(np.mean(unstable[hi]))))
    return tuple(sorted(out, key=lambda i: -abs(i.spearman_rho) if np.isfinite(i.spearman_rho) else 1.0))


def distribution_summary(sigma: np.ndarray) -> dict:
    """Mean, extremes and quantiles of a spectral-abscissa sample [1/s]."""
    if sigma.size == 0:
        return {}
    qs = np.quantile(sigma, QUANTILES)
    out = {"mean": float(np.mean(sigma)), "std": float(np.std(sigma)),
           "min": float(sigma.min()), "max": float(sigma.max())}
    out.update({f"q{round(100 * q):02d}": float(v) for q, v in zip(QUANTILES, qs)})
    return out
