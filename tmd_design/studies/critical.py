"""Locate stability boundaries exactly: bracket on a grid, then root-find.

Two kinds of crossing need different functions (see NOTES on defective eigenvalues):
* transversal (damped side clearly negative): root-find the spectral abscissa itself to 1e-12;
* neutral (undamped side, growth rate numerically zero): root-find sigma - tol, where tol is the
  numerical-zero threshold; because sigma grows like sqrt(distance) past a coalescence, the
  located point is within (tol / c)^2, about 1e-13, of the true one.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.optimize import brentq

from ..stability import first_extreme


def unstable_flags(sigma: np.ndarray, tol: float) -> np.ndarray:
    return np.asarray(sigma) > tol


def refine_crossing(f: Callable[[float], float], x_stable: float, x_unstable: float, tol: float,
                    sigma_stable: float) -> float:
    """The parameter between a stable and an unstable grid point where stability is lost."""
    scale = max(abs(x_stable), abs(x_unstable), 1e-300)
    xtol = 1e-13 * scale
    if sigma_stable < -10.0 * tol:
        return float(brentq(f, x_stable, x_unstable, xtol=xtol, rtol=4 * np.finfo(float).eps))
    return float(brentq(lambda x: f(x) - tol, x_stable, x_unstable, xtol=xtol, rtol=4 * np.finfo(float).eps))


def critical_values(
    grid: np.ndarray, sigma: np.ndarray, f: Callable[[float], float], tol: float
) -> tuple[list[float], list[list[float]]]:
    """Critical parameter values and unstable intervals [lo, hi] of a swept spectral abscissa.

    ``f`` evaluates the spectral abscissa at one parameter value; ``tol`` is the growth rate
    below which sigma counts as zero. Interval ends at the range limits are not critical values.
    """
    grid = np.asarray(grid, dtype=float)
    unstable = unstable_flags(sigma, tol)
    crit: list[float] = []
    intervals: list[list[float]] = []
    start = float(grid[0]) if unstable[0] else None
    for i in range(len(grid) - 1):
        if unstable[i] == unstable[i + 1]:
            continue
        if unstable[i + 1]:
            x = refine_crossing(f, grid[i], grid[i + 1], tol, float(sigma[i]))
            crit.append(x)
            start = x
        else:
            x = refine_crossing(f, grid[i + 1], grid[i], tol, float(sigma[i + 1]))
            crit.append(x)
            intervals.append([start, x])
            start = None
    if start is not None:
        intervals.append([start, float(grid[-1])])
    return crit, intervals


def coalescence(grid: np.ndarray, frequency_gap: np.ndarray, gap_of: Callable[[float], float],
                gap_tol: float) -> dict:
    """Where the two closest frequencies come within ``gap_tol`` [rad/s] of each other and separate.

    A threshold, not an exact coalescence: with damping, or on hosts with many modes, two
    frequencies can stay close without ever meeting, so ``merge``/``split`` are where the smallest
    gap crosses ``gap_tol``, and the closest approach (always returned) says how close they came:
    the first grid point whose gap is within ``gap_tol`` of the smallest.
    """
    merged = np.asarray(frequency_gap) < gap_tol
    merge, split = [], []
    for i in range(len(grid) - 1):
        if merged[i] == merged[i + 1]:
            continue
        g = lambda x: gap_of(x) - gap_tol  # noqa: E731
        x = float(brentq(g, grid[i], grid[i + 1], xtol=1e-13 * max(abs(grid[i]), abs(grid[i + 1]), 1e-300)))
        (merge if merged[i + 1] else split).append(x)
    # the first point within gap_tol of the closest gap: over a flutter interval the gap is zero up
    # to rounding, and a plain argmin would report where the rounding happened to be smallest
    k = first_extreme(frequency_gap, gap_tol, "min")
    return {
        "merge": merge,
        "split": split,
        "merged_at_start": bool(merged[0]),
        "closest_approach_at": float(grid[k]),
        "closest_gap_rad_per_s": float(frequency_gap[k]),
        "gap_tolerance_rad_per_s": float(gap_tol),
    }
