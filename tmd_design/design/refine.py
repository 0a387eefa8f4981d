"""Local refinement of the dense grid's worst points: the verified worst case as exact as claimed.

A uniform grid finds the worst case only to its spacing: on a growth curve with a smooth maximum
between two grid points it reports the better of the two neighbours (measured on the seed-ratio
calibration at margin 0: -0.0019815 1/s on 2001 points against the true -0.0019520 1/s between
them). From each of the ``top`` worst grid points that is a local maximum of its tolerance corner,
every uncertain axis is searched in turn by a bounded scalar maximisation (Brent) over the two
neighbouring grid cells, the others held; two passes with several axes. Every value is an exact
LAPACK growth rate at a point of the uncertain box, so the refined worst case is still a value of
the design's true worst-case function, never an estimate.
"""

from __future__ import annotations

from collections.abc import Sequence
from functools import partial

import numpy as np
from scipy.optimize import minimize_scalar

from ..forking import fork_map
from .scenarios import ScenarioSet, UncertainAxis, point_scenarios

TOP = 4  # local maxima refined
# Searches are forked over the cores from this state-matrix size on: a search evaluates one matrix
# at a time, which numpy's LAPACK runs holding the GIL (threads gained nothing), and a fork costs
# about 70 ms (measured, 64-DOF chain with one TMD, 130x130: 94 evaluations took 0.85 s in one
# process; 34x34 takes 0.2 ms per evaluation, where a fork would cost more than the searches).
FORK_MIN_STATE_SIZE = 100
# of the axis range: the worst point's position is reported too, and near a smooth maximum it is
# the ill-determined part (1e-6 would move the reported positions by 1e-8, the growth rates not at all)
XATOL = 1e-9


def _local_maxima(g: np.ndarray) -> np.ndarray:
    """Flat indices of the grid points no lower than their axis neighbours (same corner)."""
    keep = np.ones(g.shape, dtype=bool)
    for a in range(g.ndim - 1):  # the last axis is the tolerance corner
        pad = [(0, 0)] * g.ndim
        pad[a] = (1, 1)
        p = np.pad(g, pad, constant_values=-np.inf)
        lo = np.take(p, range(0, g.shape[a]), axis=a)
        hi = np.take(p, range(2, g.shape[a] + 2), axis=a)
        keep &= (g >= lo) & (g >= hi)
    return np.flatnonzero(keep.ravel())


def refine_worst(ev, x: np.ndarray, dense: ScenarioSet, g_dense: np.ndarray, counts: Sequence[int],
                 axes: Sequence[UncertainAxis], top: int = TOP) -> tuple[ScenarioSet | None, np.ndarray]:
    """Refined points (a scenario set, or None) and their LAPACK growth rates [1/s]."""
    counts = tuple(int(c) for c in counts)
    if not axes or len(dense) == 0:
        return None, np.zeros(0)
    n_corners = len(dense) // int(np.prod(counts))
    g = np.asarray(g_dense).reshape(counts + (n_corners,))
    cand = _local_maxima(g)
    cand = cand[np.argsort(g.ravel()[cand])[::-1][:top]]
    spacing = [(a.high - a.low) / max(c - 1, 1) for a, c in zip(axes, counts)]
    return refine_points(ev, x, dense.subset(cand), g.ravel()[cand], axes, spacing)


def refine_points(ev, x: np.ndarray, points: ScenarioSet, g_points: np.ndarray, axes: Sequence[UncertainAxis],
                  halfwidth: Sequence[float]) -> tuple[ScenarioSet | None, np.ndarray]:
    """Each point moved to the worst growth rate within ``halfwidth`` of it per axis (same
    tolerance corner), by bounded searches along one axis at a time; returns the moved points
    (None if there are none) and their LAPACK growth rates [1/s], never below the points' own."""
    names = points.axis_names

    def search(i: int) -> tuple[np.ndarray, np.ndarray, float]:
        u, f = points.uncertain[i].copy(), points.tolerance_factors[i]

        def grow(v: np.ndarray) -> float:
            return float(ev.growth(x, point_scenarios(ev.host, names, v[None], f[None]))[0, 0])

        best = float(g_points[i])
        for _ in range(1 if len(axes) == 1 else 2):
            for k, a in enumerate(axes):
                lo, hi = max(a.low, u[k] - halfwidth[k]), min(a.high, u[k] + halfwidth[k])
                if hi <= lo:
                    continue

                def neg(r: float, k=k) -> float:
                    w = u.copy()
                    w[k] = r
                    return -grow(w)

                res = minimize_scalar(neg, bounds=(lo, hi), method="bounded",
                                      options={"xatol": XATOL * (a.high - a.low)})
                if -res.fun > best:
                    best, u[k] = -float(res.fun), float(res.x)
        return u, f, best

    size = 2 * (ev.host.n_dof + ev.space.n_tmd)
    if size >= FORK_MIN_STATE_SIZE:
        found = fork_map([partial(search, i) for i in range(len(points))])
    else:
        found = [search(i) for i in range(len(points))]
    values, factors, growth = [r[0] for r in found], [r[1] for r in found], [r[2] for r in found]
    if not values:
        return None, np.zeros(0)
    return point_scenarios(ev.host, names, np.array(values), np.array(factors)), np.array(growth)
