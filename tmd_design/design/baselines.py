"""Reference designs, each verified exactly like the optimum (same scenarios, same dense grid).

* ``no_tmd``: the bare host.
* ``reference_tmd``: the seed study's recommendation, 5 % mass, 10 % damping, tuned to omega_ref.
* ``den_hartog``: classical tuning at the optimum's mass ratio mu_m: tuning 1 / (1 + mu_m),
  damping sqrt(3 mu_m / (8 (1 + mu_m)^3)) (Den Hartog, Mechanical Vibrations, 1956).
* ``grid``: brute force over the design box (the seed's method), ``resolution`` points per free
  variable, LAPACK worst case over the optimisation scenarios, best point then dense-verified;
  by branch and bound on exact lower bounds, so the pick is that of the full evaluation.
* ``differential_evolution``: scipy's global optimiser on the same LAPACK worst-case objective
  (population evaluated in one batch, ``vectorized=True``), fixed seed, no gradient polish;
  trials certain to lose are rejected on a few scenarios (:class:`RejectingWorst`), which
  changes its cost, not its run.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import replace

import numpy as np
from scipy.optimize import differential_evolution

from ..core import REFERENCE_TMD_RATIOS
from ..models import SymbolicModel
from .result import BaselineResult
from .scenarios import ScenarioSet, UncertainAxis, scenario_product, tolerance_corners
from .space import DESIGN_VARIABLES, DesignSpace
from .verify import Evaluator, host_growth, verify_design


def _from_verification(name, ev, x, scen, axes, corners, counts, t0, settings) -> BaselineResult:
    v = verify_design(ev, x, scen, axes, corners, counts)
    return BaselineResult(
        name=name,
        x=np.asarray(x, dtype=float),
        variables=ev.space.describe(x),
        worst_case_growth_rate=v.worst_case_growth_rate,
        worst_case_at=v.worst_case_at,
        time_s=time.perf_counter() - t0,
        settings=settings,
        space=ev.space,
    )


def no_tmd(host: SymbolicModel, scen: ScenarioSet, axes: Sequence[UncertainAxis], counts: Sequence[int]) -> BaselineResult:
    """The bare host over the scenarios' uncertain values and the dense grid."""
    t0 = time.perf_counter()
    dense = scenario_product(host, axes, np.ones((1, 0)), counts=counts, sampling="uniform")
    g = np.concatenate([host_growth(host, scen), host_growth(host, dense)])
    i = int(np.argmax(g))
    at = scen.where(i) if i < len(scen) else dense.where(i - len(scen))
    return BaselineResult("no_tmd", None, [], float(g[i]), at, time.perf_counter() - t0, {})


def single_tmd_space(space: DesignSpace, x: Sequence[float]) -> DesignSpace:
    """A one-TMD space on the first TMD's DOF fixed at ratios ``x`` (for seed / Den Hartog)."""
    t = space.tmds[0]
    xf = np.array([float(v) for v in x[:3]])
    return DesignSpace((t.with_ratios(**dict(zip(DESIGN_VARIABLES, xf))),), xf, xf.copy())


def fixed_tmd(
    name: str,
    host: SymbolicModel,
    space: DesignSpace,
    x: Sequence[float],
    axes: Sequence[UncertainAxis],
    tolerances: dict[str, float] | None,
    counts: Sequence[int],
    settings: dict | None = None,
) -> BaselineResult:
    """One TMD with fixed ratios x = (mass, tuning, damping), verified with the same axes."""
    t0 = time.perf_counter()
    sp = single_tmd_space(space, x)
    ev = Evaluator(host, sp)
    corners = tolerance_corners(tolerances or {}, 1)
    scen = scenario_product(host, axes, corners)
    return _from_verification(name, ev, np.asarray(x, float), scen, axes, corners, counts, t0, settings or {})


def reference_tmd(host, space, axes, tolerances, counts) -> BaselineResult:
    return fixed_tmd("reference_tmd", host, space, REFERENCE_TMD_RATIOS, axes, tolerances, counts,
                     dict(zip(("mass_ratio", "tuning_ratio", "damping_ratio"), REFERENCE_TMD_RATIOS)))


def den_hartog_ratios(mass_ratio: float) -> tuple[float, float, float]:
    """(mass, tuning, damping) of Den Hartog's classical fixed-point tuning."""
    mu = float(mass_ratio)
    return mu, 1.0 / (1.0 + mu), float(np.sqrt(3.0 * mu / (8.0 * (1.0 + mu) ** 3)))


def den_hartog(host, space, mass_ratio, axes, tolerances, counts) -> BaselineResult:
    x = den_hartog_ratios(mass_ratio)
    return fixed_tmd("den_hartog", host, space, x, axes, tolerances, counts, {"mass_ratio": float(mass_ratio)})


def _score(ev: Evaluator, worst: np.ndarray, X: np.ndarray, objective: str, margin_per_s: float) -> np.ndarray:
    """Scalar to minimise: worst case, or (min_mass) mass with an exact-penalty on infeasibility."""
    if objective == "min_max_growth":
        return worst
    mass = X[:, ev.space.kind_index("mass_ratio")].sum(axis=1) / ev.space.upper[ev.space.kind_index("mass_ratio")].sum()
    return mass + np.maximum(worst + margin_per_s, 0.0)  # 1 per 1/s of violation: dominates any mass gain


def grid_evaluate(ev: Evaluator, scen: ScenarioSet, resolution: int) -> tuple[np.ndarray, np.ndarray]:
    """All grid designs (uniform, ``resolution`` per free variable) and their worst cases [1/s]."""
    sp = ev.space
    axes_x = [np.linspace(lo, hi, resolution) for lo, hi in zip(sp.lower[sp.free], sp.upper[sp.free])]
    mesh = np.stack(np.meshgrid(*axes_x, indexing="ij"), axis=-1).reshape(-1, len(axes_x))
    X = sp.expand(mesh)
    return X, ev.worst(X, scen)


def grid_pick(ev, X, worst, objective: str, margin_per_s: float) -> int:
    """Index of the best grid design for the objective (min_mass: lightest feasible, else least bad)."""
    return int(np.argmin(_score(ev, worst, X, objective, margin_per_s)))


class GridBounds:
    """Lower bounds of every grid design's worst case, tightened only where they are needed.

    The first bound is the worst case on a few scenarios (the nominal tolerance corner at the ends
    and the middle of the uncertain range, where a drift's worst case usually sits); a design
    that could still win is bounded again on every nominal-corner scenario before it is
    evaluated on all of them. Bounds only rise, so the objectives of one design call share one
    instance. Exact LAPACK values on subsets of the scenarios: each bound is a true lower bound.
    """

    def __init__(self, ev: Evaluator, scen: ScenarioSet, resolution: int) -> None:
        nominal = np.flatnonzero(np.all(scen.tolerance_factors == 1.0, axis=1))
        if nominal.size == 0:
            nominal = np.arange(len(scen))
        coarse = nominal[np.unique(np.linspace(0, nominal.size - 1, min(3, nominal.size)).round().astype(int))]
        self.ev = ev
        self.nominal = scen.subset(nominal)
        self.X, self.lower = grid_evaluate(ev, scen.subset(coarse), resolution)
        self.tight = np.zeros(len(self.X), dtype=bool)
        if coarse.size == len(scen):
            self.tight[:] = True
        self.tightened = 0  # designs bounded on every nominal-corner scenario

    def tighten(self, idx: np.ndarray) -> None:
        """Raise the bounds of the designs ``idx`` to their worst case on the nominal corner."""
        todo = idx[~self.tight[idx]]
        if todo.size:
            self.lower[todo] = np.maximum(self.lower[todo], self.ev.worst(self.X[todo], self.nominal))
            self.tight[todo] = True
            self.tightened += todo.size


def grid_lower_bounds(ev: Evaluator, scen: ScenarioSet, resolution: int) -> GridBounds:
    """All grid designs with lower bounds of their worst cases (:class:`GridBounds`)."""
    return GridBounds(ev, scen, resolution)


def grid_pick_exact(ev: Evaluator, bounds: GridBounds, scen: ScenarioSet, objective: str,
                    margin_per_s: float, chunk: int = 64) -> tuple[int, int]:
    """(index, designs evaluated in full): the grid design :func:`grid_pick` would choose from the
    full evaluation, by branch and bound on the lower bounds (the score is monotone in the worst
    case), so only the designs whose bound could still win are evaluated on every scenario; ties
    go to the lowest index, as with ``argmin``."""
    X = bounds.X
    bound = _score(ev, bounds.lower, X, objective, margin_per_s)
    order = np.lexsort((np.arange(len(X)), bound))
    best, best_i, done = np.inf, -1, 0
    for a in range(0, len(order), chunk):
        idx = order[a: a + chunk]
        idx = idx[bound[idx] <= best]
        if idx.size == 0:
            break
        bounds.tighten(idx)
        bound[idx] = _score(ev, bounds.lower[idx], X[idx], objective, margin_per_s)
        idx = idx[bound[idx] <= best]
        if idx.size == 0:
            continue  # a later chunk can still hold smaller first bounds
        score = _score(ev, ev.worst(X[idx], scen), X[idx], objective, margin_per_s)
        done += idx.size
        for i, sc in zip(idx, score):
            if sc < best or (sc == best and i < best_i):
                best, best_i = float(sc), int(i)
    return best_i, done


class RejectingWorst:
    """DE's vectorised objective, with trials rejected as soon as they are certain to lose.

    With deferred updating, scipy's DE compares trial i with population member i and keeps the
    trial only if its score is not above the member's. The worst case over a subset of the
    scenarios is a lower bound of the worst case over all (the score is monotone in it), so a
    trial whose bound already exceeds its member's score is rejected whatever the other scenarios
    give: it is returned that bound, and only the trials that could win are evaluated on every
    scenario. The run (every generation's population, the answer, the iterations) is the one of a
    full evaluation; the subset is the few scenarios that were most often the worst so far.

    The members' scores are read from the callback's ``intermediate_result.population_energies``
    (scipy >= 1.12); without them, or with ``enabled`` False, every trial is evaluated in full.
    """

    HOT = 4  # scenarios in the subset

    def __init__(self, ev: Evaluator, scen: ScenarioSet, objective: str, margin_per_s: float,
                 enabled: bool = True) -> None:
        self.ev, self.scen, self.objective, self.margin = ev, scen, objective, margin_per_s
        self.enabled = enabled
        self.targets: np.ndarray | None = None  # the population's scores, set by the DE callback
        self.worst_counts = np.zeros(len(scen), dtype=int)  # how often each scenario was the worst
        self.evaluations = 0  # (design, scenario) eigenvalue solves
        self.evaluations_full = 0  # what a full evaluation of every trial would have taken

    def __call__(self, U: np.ndarray) -> np.ndarray:
        X = self.ev.space.expand(np.atleast_2d(U.T))
        n, ns = X.shape[0], len(self.scen)
        self.evaluations_full += n * ns
        targets = None if self.targets is None else np.asarray(self.targets, dtype=float)
        if not self.enabled or targets is None or targets.shape != (n,) or ns <= self.HOT:
            return self._score(X, self._full(X, np.arange(ns)))
        hot = np.argsort(-self.worst_counts, kind="stable")[: self.HOT]
        rest = np.setdiff1d(np.arange(ns), hot)
        g_hot = self.ev.growth(X, self.scen.subset(hot)).max(axis=1)
        self.evaluations += n * hot.size
        score = self._score(X, g_hot)
        live = score <= targets
        if live.any():
            worst = np.maximum(g_hot[live], self._full(X[live], rest, g_hot[live]))
            score[live] = self._score(X[live], worst)
        return score

    def _full(self, X: np.ndarray, idx: np.ndarray, floor: np.ndarray | None = None) -> np.ndarray:
        """Worst case over the scenarios ``idx``, counting which scenario was the worst."""
        G = self.ev.growth(X, self.scen.subset(idx))
        self.evaluations += G.size
        top = G.max(axis=1)
        new = top > (floor if floor is not None else -np.inf)
        np.add.at(self.worst_counts, idx[np.argmax(G, axis=1)[new]], 1)
        return top

    def _score(self, X: np.ndarray, worst: np.ndarray) -> np.ndarray:
        return _score(self.ev, worst, X, self.objective, self.margin)


def timed(fn, *args):
    """(fn(*args), seconds): a baseline's shared part and what it cost."""
    t0 = time.perf_counter()
    return fn(*args), time.perf_counter() - t0


def grid(
    ev: Evaluator,
    scen: ScenarioSet,
    axes: Sequence[UncertainAxis],
    corners: np.ndarray,
    counts: Sequence[int],
    resolution: int,
    objective: str = "min_max_growth",
    margin_per_s: float = 0.0,
    evaluated: tuple | None = None,
) -> BaselineResult:
    """Brute-force grid over the free variables (``resolution`` points each, uniform).

    Every grid design is bounded from below (:class:`GridBounds`), and only those whose bound
    could still win are evaluated on every scenario (:func:`grid_pick_exact`): the same pick as a
    full evaluation. ``evaluated`` ((bounds, seconds) from :func:`grid_lower_bounds`) lets the
    objectives share the bounds (their first evaluation's time counts in each baseline's time, as
    if run alone).
    """
    t0 = time.perf_counter()
    bounds, t_eval = evaluated if evaluated is not None else timed(grid_lower_bounds, ev, scen, resolution)
    best, n_full = grid_pick_exact(ev, bounds, scen, objective, margin_per_s)
    name = "grid" if resolution is None else f"grid_{resolution}"
    r = _from_verification(name, ev, bounds.X[best], scen, axes, corners, counts, t0, {
        "resolution": int(resolution), "points": int(bounds.X.shape[0]), "scenarios": len(scen),
        "evaluated_on_every_scenario": int(n_full), "bounded_on_nominal_corner": int(bounds.tightened)})
    return replace(r, time_s=r.time_s + (t_eval if evaluated is not None else 0.0))


def de(
    ev: Evaluator,
    scen: ScenarioSet,
    axes: Sequence[UncertainAxis],
    corners: np.ndarray,
    counts: Sequence[int],
    objective: str = "min_max_growth",
    margin_per_s: float = 0.0,
    seed: int = 0,
    popsize: int = 15,
    maxiter: int = 300,
    tol: float = 1e-8,
    atol_per_s: float = 1e-5,
    early_rejection: bool = True,
) -> BaselineResult:
    """scipy differential_evolution (best1bin, deferred updating, vectorized, no polish).

    ``early_rejection`` evaluates the objective with :class:`RejectingWorst`: the same run, the
    same answer, at a fraction of the eigenvalue solves.
    """
    t0 = time.perf_counter()
    sp = ev.space
    bounds = list(zip(sp.lower[sp.free], sp.upper[sp.free]))

    fun = RejectingWorst(ev, scen, objective, margin_per_s, enabled=early_rejection)
    history: list[tuple[float, float]] = []  # (elapsed s, best score) per generation

    def callback(intermediate_result) -> None:
        history.append((time.perf_counter() - t0, float(intermediate_result.fun)))
        fun.targets = getattr(intermediate_result, "population_energies", None)

    res = differential_evolution(
        fun, bounds, seed=seed, popsize=popsize, maxiter=maxiter, tol=tol, atol=atol_per_s,
        polish=False, vectorized=True, updating="deferred", callback=callback,
    )
    x = sp.expand(res.x)
    settings = {"random_seed": seed, "popsize": popsize, "maxiter": maxiter, "tol": tol, "atol": atol_per_s,
                "strategy": "best1bin", "polish": False, "nfev": int(res.nfev), "nit": int(res.nit),
                "message": str(res.message), "scenarios": len(scen), "early_rejection": early_rejection,
                "scenario_evaluations": fun.evaluations, "scenario_evaluations_full": fun.evaluations_full,
                "history_time_s": [h[0] for h in history], "history_best": [h[1] for h in history]}
    return _from_verification("differential_evolution", ev, x, scen, axes, corners, counts, t0, settings)
