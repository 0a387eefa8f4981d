"""Starting designs: spread over the box and ranked by a LAPACK screening of it."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from . import budget
from .setup import Setup
from .space import DesignSpace

SCREEN_GRID_MAX = 243  # start screening: full grid up to 3^5 / 5^3 designs (one TMD: 125)
SCREEN_HALTON = 256  # else this many Halton designs


def starts(space: DesignSpace, count: int, seed: int = 0) -> np.ndarray:
    """``count`` starting designs: the box centre, then scrambled Halton points (fixed seed)."""
    free = np.flatnonzero(space.free)
    out = [space.center()]
    if count > 1 and free.size:
        u = qmc.Halton(d=free.size, seed=seed).random(count - 1)
        for row in u:
            x = space.center()
            x[free] = space.lower[free] + (space.upper[free] - space.lower[free]) * row
            out.append(x)
    return np.array(out[:count])


@dataclass(frozen=True)
class BoxScreening:
    """A space-filling set over the design box and a LAPACK lower bound of each point's worst case.

    ``U`` (N, n_free) in the unit box, ``X`` the designs; ``lower_bound_per_s`` is the worst case
    over the drift samples at the nominal tolerance corner (every k-th sample on a large host,
    :mod:`.budget`): exact LAPACK values on a subset of the scenarios, so a lower bound of the
    point's worst case over every scenario.
    """

    U: np.ndarray
    X: np.ndarray
    lower_bound_per_s: np.ndarray


def screen_box(s: Setup, count: int, per_axis: int = 5, seed: int = 0, cache: dict | None = None) -> BoxScreening:
    """A ``per_axis`` uniform grid (cell centres) plus Halton points, or only ``SCREEN_HALTON``
    Halton points where the grid would exceed ``SCREEN_GRID_MAX``, screened by batched LAPACK.
    ``cache`` (one design call's dict) shares it between the objectives."""
    key = ("screening", count, per_axis, seed)
    if cache is not None and key in cache:
        return cache[key]
    space = s.space
    free = np.flatnonzero(space.free)
    lo, span = space.lower[free], space.upper[free] - space.lower[free]
    size = s.host.n_dof + space.n_tmd
    halton = qmc.Halton(d=free.size, seed=seed)
    if per_axis**free.size <= SCREEN_GRID_MAX:
        g = (np.arange(per_axis) + 0.5) / per_axis
        U = np.stack(np.meshgrid(*[g] * free.size, indexing="ij"), axis=-1).reshape(-1, free.size)
        U = np.vstack([U, halton.random(max(count, 8))])
        if budget.screening_points(len(U), size, free.size) < len(U):  # a large host: Halton only
            U = qmc.Halton(d=free.size, seed=seed).random(budget.screening_points(len(U), size, free.size))
    else:  # a full grid would explode with the TMD count (5^9 designs for 3 TMDs): Halton only
        U = halton.random(budget.screening_points(max(count, SCREEN_HALTON), size, free.size))
    X = space.expand(lo + span * U)
    nominal = np.flatnonzero(np.all(s.scenarios.tolerance_factors == 1.0, axis=1))
    if nominal.size == 0:
        nominal = np.arange(len(s.scenarios))
    k = budget.screening_drift_stride(size, nominal.size)
    sub = s.scenarios.subset(np.unique(np.r_[nominal[::k], nominal[-1]]))
    out = BoxScreening(U, X, s.ev.worst(X, sub))
    if cache is not None:
        cache[key] = out
    return out


def screened_starts(s: Setup, count: int, objective: str, per_axis: int = 5, min_distance: float = 0.3,
                    seed: int = 0, cache: dict | None = None) -> np.ndarray:
    """``count`` starts spread over the box and ranked by the box screening (:func:`screen_box`).

    Score: the screening's worst case (min_mass: mass plus an exact penalty). Picked greedily, best
    first, at least ``min_distance`` apart in the unit box, so the starts stay spread (different
    basins) but none wastes IPOPT iterations in a hopeless corner.
    """
    space = s.space
    if not space.free.any():
        return space.center()[None]
    sc = screen_box(s, count, per_axis, seed, cache)
    U, X, worst = sc.U, sc.X, sc.lower_bound_per_s
    if objective == "min_mass":
        m = space.kind_index("mass_ratio")
        score = X[:, m].sum(axis=1) / space.upper[m].sum() + np.maximum(worst + s.spec.margin_per_s, 0.0)
    else:
        score = worst
    picked: list[int] = []
    for i in np.argsort(score):
        if all(np.linalg.norm(U[i] - U[j]) >= min_distance for j in picked):
            picked.append(int(i))
        if len(picked) == count:
            break
    return X[picked]
