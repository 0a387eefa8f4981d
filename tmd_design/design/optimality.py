"""Evidence of optimality, separate from verification.

``verified`` says the reported worst case is the dense-grid truth of the reported design; it says
nothing about whether a better design exists. The optimality record compares the design with
everything else the run saw, each verified the same way:

* the best point of the box screening (a space-filling set over the design box, screened by
  batched LAPACK, see :func:`~.starts.screen_box`), found by branch and bound on the screening's
  lower bounds and then checked on the scenarios and the dense grid;
* every baseline that ran (grid, differential evolution, the reference TMD, Den Hartog);
* the multi-start: how many starts ended at the reported design.

With ``search: global`` (default) a design that a screened point or a baseline beats by more
than the tolerance fails the run (the designer first restarts from the better point); with
``search: local`` the record is only reported.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from .setup import Setup
from .starts import BoxScreening

FEASIBLE_SLACK_PER_S = 1e-9
MASS_TOLERANCE = 1e-3  # relative: a design lighter by less than this is as light
AGREEMENT = 1e-3  # starts ending within this distance (unit box, max norm) of the winning start agree


@dataclass(frozen=True)
class ScreenedBest:
    """The best screened point for an objective, checked on the scenarios and the dense grid.

    ``dense_checked=False``: a lower bound of its dense worst case (the screening's own, or its
    worst case on the optimisation scenarios: exact LAPACK values on part of the scenarios) already
    shows it cannot beat the design by more than the tolerance, so the dense check was skipped and
    ``worst_case_growth_rate`` is that lower bound (the gap to it is then an upper bound of the
    true gap, and ``candidates_checked`` counts the scenario checks made: 0 where the screening's
    bound decided)."""

    x: np.ndarray
    worst_case_growth_rate: float
    mass_ratio: float
    candidates_checked: int
    dense_checked: bool = True


@dataclass(frozen=True)
class Optimality:
    """How the design compares with the screening, the baselines and the other starts.

    Gaps are the design's value minus the other's: worst case [1/s] for ``min_max_growth``, total
    mass ratio for ``min_mass``; positive means the other is better.
    """

    objective: str
    search: str
    screened_points: int
    screened_best: ScreenedBest | None
    gap_to_screened: float | None
    gap_to_baselines: dict[str, float] = field(default_factory=dict)
    starts: int = 0
    starts_agreeing: int = 0
    tolerance: float = 0.0
    passed: bool = True
    reason: str = ""


def _mass(s: Setup, x: np.ndarray) -> float:
    return float(np.sum(np.asarray(x)[s.space.kind_index("mass_ratio")]))


def best_screened(s: Setup, screening: BoxScreening, objective: str, limit: float, lapack,
                  max_checks: int = 8, design_worst: float | None = None, tol: float = 0.0) -> ScreenedBest | None:
    """Branch and bound over the screening: candidates in order of promise, each checked on the
    scenarios (exact) and, once no other can beat it, on the dense grid; None if none qualifies.

    ``min_max_growth``: lowest worst case, candidates in ascending lower bound until the bound
    exceeds the best found; the checks stop where the lower bounds (the screening's, then the
    scenarios') are not below ``design_worst - tol``: that point cannot beat the design (see
    :class:`ScreenedBest`).
    ``min_mass``: lightest point whose full check meets ``limit``, among the points whose lower
    bound does (a point failing its lower bound cannot be feasible).
    """
    X, lb = screening.X, screening.lower_bound_per_s
    if objective == "min_max_growth":
        order, best, best_x, n = np.argsort(lb), np.inf, None, 0
        if design_worst is not None and lb[order[0]] >= design_worst - tol:
            i = order[0]  # no screened point can beat the design: its bound is the record
            return ScreenedBest(X[i], float(lb[i]), _mass(s, X[i]), 0, dense_checked=False)
        for i in order[:max_checks]:
            if lb[i] >= best:
                break
            w = float(lapack(s.ev.worst, X[i], s.scenarios)[0])
            n += 1
            if w < best:
                best, best_x = w, X[i]
        if best_x is None:
            return None
        if design_worst is not None and best >= design_worst - tol:
            return ScreenedBest(best_x, best, _mass(s, best_x), n, dense_checked=False)
        v = lapack(s.verify, best_x, s.scenarios)
        return ScreenedBest(best_x, v.worst_case_growth_rate, _mass(s, best_x), n)
    mass = X[:, s.space.kind_index("mass_ratio")].sum(axis=1)
    ok = np.flatnonzero(lb <= limit)
    for n, i in enumerate(ok[np.argsort(mass[ok])][:max_checks], start=1):
        if float(lapack(s.ev.worst, X[i], s.scenarios)[0]) > limit:
            continue
        v = lapack(s.verify, X[i], s.scenarios)
        if v.worst_case_growth_rate <= limit:
            return ScreenedBest(X[i], v.worst_case_growth_rate, float(mass[i]), n)
    return None


def gap(objective: str, design_worst: float, design_mass: float, other_worst: float, other_mass: float,
        limit: float) -> float | None:
    """Design minus other (worst case or mass); None where the other is no contender (an
    infeasible point for ``min_mass``)."""
    if objective == "min_max_growth":
        return design_worst - other_worst
    if other_worst > limit:
        return None
    if design_worst > limit:  # an infeasible design is beaten by any feasible point
        return float("inf")
    return design_mass - other_mass


def tolerance(s: Setup, objective: str, worst: float, mass: float) -> float:
    v = s.spec.verification
    if objective == "min_max_growth":
        return max(v.exchange_tolerance_per_s, v.exchange_tolerance_relative * abs(worst))
    return MASS_TOLERANCE * max(mass, 1e-12)


def assess(s: Setup, objective: str, x: np.ndarray, worst: float, screening: BoxScreening | None,
           screened: ScreenedBest | None, baselines, multistart: list[dict]) -> Optimality:
    """The optimality record of design ``x`` with verified worst case ``worst``."""
    spec = s.spec
    limit = -spec.margin_per_s + FEASIBLE_SLACK_PER_S
    mass = _mass(s, x)
    tol = tolerance(s, objective, worst, mass)
    g_screen = None if screened is None else gap(objective, worst, mass, screened.worst_case_growth_rate,
                                                  screened.mass_ratio, limit)
    g_base = {}
    for b in baselines:
        m = 0.0 if b.x is None else _mass(s, b.x) if len(b.x) == len(x) else float(b.x[0])
        g = gap(objective, worst, mass, b.worst_case_growth_rate, m, limit)
        if g is not None:
            g_base[b.name] = g
    width = s.space.upper - s.space.lower + 1e-300
    # Starts agreeing: ended where the start that led to the design ended (the exchange loop moves
    # the winner on after the multi-start, so the final design itself is no reference).
    ends = [np.array(m["x"]) for m in multistart]
    ref = min(ends, key=lambda e: float(np.max(np.abs(e - x) / width))) if ends else x
    agree = sum(np.max(np.abs(e - ref) / width) <= AGREEMENT for e in ends)
    beaten = [f"the screened point {np.round(screened.x, 4).tolist()} by {g_screen:.4g}"] if (
        g_screen is not None and g_screen > tol) else []
    beaten += [f"baseline {k} by {v:.4g}" for k, v in g_base.items() if v > tol]
    unit = "1/s" if objective == "min_max_growth" else "(total mass ratio)"
    reason = ("beaten by " + "; ".join(beaten) + f" {unit}") if beaten else "no screened point or baseline is better"
    passed = not beaten or spec.search == "local"
    return Optimality(objective, spec.search, 0 if screening is None else len(screening.X), screened, g_screen,
                      g_base, len(multistart), int(agree), tol, passed, reason)


def better_start(s: Setup, objective: str, x: np.ndarray, worst: float, candidates) -> np.ndarray | None:
    """The candidate (screened point or baseline design, with its verified worst case) that beats
    design ``x`` by more than the tolerance, best first; None if none does."""
    limit = -s.spec.margin_per_s + FEASIBLE_SLACK_PER_S
    mass = _mass(s, x)
    tol = tolerance(s, objective, worst, mass)
    scored = []
    for cx, cw in candidates:
        if cx is None or len(cx) != len(x):
            continue
        g = gap(objective, worst, mass, cw, _mass(s, cx), limit)
        if g is not None and g > tol:
            scored.append((-g, tuple(cx)))
    return np.array(min(scored)[1]) if scored else None
