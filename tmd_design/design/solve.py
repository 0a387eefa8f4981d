"""``design_tmd``: multi-start IPOPT on the epigraph NLP, exchange loop, LAPACK verification.

Flow per objective: build the scenarios (drift samples x tolerance corners), solve from a few
starts spread over the box (box centre + a Halton sequence, fixed seed), keep the best by the
dense LAPACK check, then alternate "add the worst dense point, re-solve warm" until the dense worst
case agrees with the sampled one (``exchange_tolerance_per_s`` or relative) or the round cap.

``min_mass`` first needs the min-max optimum: if even that violates sigma <= -margin, no design
in the box meets the constraint; the min-max design is reported as the best found with
``feasible=False, verified=False``. Otherwise min_mass starts from it (a feasible start) as well.
"""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np
from scipy.stats import qmc

from ..models import SymbolicModel
from ..progress import RunOptions, progress, status
from ..spec.design import DesignSpec
from . import baselines as bl
from .formulation import EpigraphProblem, FormulationOptions, NLPSolution
from .result import BaselineResult, DesignResult
from .scenarios import ScenarioSet, UncertainAxis, point_scenarios, scenario_product, tolerance_corners
from .space import DesignSpace, TMDBounds
from .verify import Evaluator, Verification, dense_counts, sensitivity, verify_design

FEASIBILITY_SLACK_PER_S = 1e-9


@dataclass(frozen=True)
class Setup:
    """Everything derived from (host, spec) once: space, axes, scenarios, evaluator, NLP."""

    host: SymbolicModel
    spec: DesignSpec
    space: DesignSpace
    axes: tuple[UncertainAxis, ...]
    corners: np.ndarray
    scenarios: ScenarioSet
    counts: tuple[int, ...]
    ev: Evaluator
    problem: EpigraphProblem
    dense: ScenarioSet
    dense_nominal: ScenarioSet

    def verify(self, x: np.ndarray, scen: ScenarioSet) -> Verification:
        return verify_design(self.ev, x, scen, self.axes, self.corners, self.counts, self.dense)


def setup(host: SymbolicModel, spec: DesignSpec) -> Setup:
    """Build the design space, scenario set and the (single) NLP of a spec."""
    tmds = [
        TMDBounds(t.name, t.dof, t.bounds("mass_ratio"), t.bounds("tuning_ratio"), t.bounds("damping_ratio"))
        for t in spec.tmds
    ]
    space = DesignSpace.build(host, tmds, spec.reference_frequency_hz)
    axes = tuple(UncertainAxis(u.parameter, u.range[0], u.range[1], u.samples, u.sampling) for u in spec.uncertain)
    tol = spec.tolerances.relative()
    corners = tolerance_corners(tol, space.n_tmd) if spec.tolerances.as_scenarios else np.ones((1, 3 * space.n_tmd))
    scen = scenario_product(host, axes, corners)
    counts = tuple(dense_counts(axes, spec.verification.dense_points, spec.verification.dense_points_2d))
    ev = Evaluator(host, space)
    fo = FormulationOptions(
        sigma_scale_per_s=spec.solver.sigma_scale_per_s,
        regularisation=spec.solver.regularisation,
        max_iter=spec.solver.max_iter,
    )
    problem = EpigraphProblem(ev, len(scen) + spec.verification.max_exchange_rounds, fo)
    dense = scenario_product(host, axes, corners, counts=counts, sampling="uniform")
    dense_nominal = scenario_product(host, axes, np.ones((1, 3 * space.n_tmd)), counts=counts, sampling="uniform")
    return Setup(host, spec, space, axes, corners, scen, counts, ev, problem, dense, dense_nominal)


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


def screened_starts(s: "Setup", count: int, objective: str, per_axis: int = 5, min_distance: float = 0.3,
                    seed: int = 0) -> np.ndarray:
    """``count`` starts spread over the box and ranked by a cheap LAPACK screening.

    Candidates: a ``per_axis`` uniform grid (cell centres) plus Halton points; score: worst case
    over the drift samples at the nominal tolerance corner (min_mass: mass plus an exact penalty).
    Picked greedily, best first, at least ``min_distance`` apart in the unit box, so the starts
    stay spread (different basins) but none wastes IPOPT iterations in a hopeless corner.
    """
    space = s.space
    free = np.flatnonzero(space.free)
    if free.size == 0:
        return space.center()[None]
    lo, span = space.lower[free], space.upper[free] - space.lower[free]
    g = (np.arange(per_axis) + 0.5) / per_axis
    U = np.stack(np.meshgrid(*[g] * free.size, indexing="ij"), axis=-1).reshape(-1, free.size)
    U = np.vstack([U, qmc.Halton(d=free.size, seed=seed).random(max(count, 8))])
    X = space.expand(lo + span * U)
    nominal = np.all(s.scenarios.tolerance_factors == 1.0, axis=1)
    sub = s.scenarios.subset(np.flatnonzero(nominal)) if nominal.any() else s.scenarios
    worst = s.ev.worst(X, sub)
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


def _converged(v: Verification, spec: DesignSpec) -> bool:
    tol = max(spec.verification.exchange_tolerance_per_s, spec.verification.exchange_tolerance_relative * abs(v.scenario_worst_growth_rate))
    return v.gap <= tol


def _better(objective: str, a: tuple[NLPSolution, Verification], b: tuple[NLPSolution, Verification] | None,
            space: DesignSpace, limit: float) -> bool:
    if b is None:
        return True
    if objective == "min_max_growth":
        return a[1].worst_case_growth_rate < b[1].worst_case_growth_rate
    mass = space.kind_index("mass_ratio")
    fa, fb = a[1].scenario_worst_growth_rate <= limit, b[1].scenario_worst_growth_rate <= limit
    if fa != fb:
        return fa
    if fa:
        return float(a[0].x[mass].sum()) < float(b[0].x[mass].sum())
    return a[1].worst_case_growth_rate < b[1].worst_case_growth_rate


def _optimise(s: Setup, objective: str, x_starts: np.ndarray, options: RunOptions):
    """Multi-start, then the exchange loop on the winner. Returns (solution, verification, scen,
    rounds, multistart log, total IPOPT time)."""
    spec = s.spec
    margin = spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)
    limit = -spec.margin_per_s + FEASIBILITY_SLACK_PER_S
    best, log, t_ipopt, seen = None, [], 0.0, []
    width = s.space.upper - s.space.lower + 1e-300
    for k, x0 in progress(enumerate(x_starts), f"multi-start {objective}", options, total=len(x_starts)):
        sol = s.problem.solve(s.scenarios, objective, x0, margin_per_s=margin)
        t_ipopt += sol.time_s
        # Starts that converge to an already verified design reuse its verification.
        same = [vv for xx, vv in seen if np.max(np.abs(xx - sol.x) / width) < 1e-6]
        v = same[0] if same else s.verify(sol.x, s.scenarios)
        seen.append((sol.x, v))
        log.append({"start": [float(a) for a in x0], "status": sol.status, "iterations": sol.iterations,
                    "x": [float(a) for a in sol.x], "verified_worst_per_s": v.worst_case_growth_rate})
        status(f"  start {k + 1}/{len(x_starts)}: {sol.status}, worst {v.worst_case_growth_rate:.4f} 1/s", options)
        if _better(objective, (sol, v), best, s.space, limit):
            best = (sol, v)
    sol, v = best
    scen, rounds = s.scenarios, 0
    while not _converged(v, spec) and rounds < spec.verification.max_exchange_rounds:
        i = v.dense_index
        add = point_scenarios(s.host, v.dense.axis_names, v.dense.uncertain[i], v.dense.tolerance_factors[i])
        scen = scen.concat(add)
        rounds += 1
        sol = s.problem.solve(scen, objective, sol.x, margin_per_s=margin, warm=sol)
        t_ipopt += sol.time_s
        v = s.verify(sol.x, scen)
        status(f"  exchange {rounds}: added {add.where(0)}, {sol.status}, gap {v.gap:.2e} 1/s", options)
    return sol, v, scen, rounds, log, t_ipopt


def _result(s: Setup, objective: str, sol: NLPSolution, v: Verification, scen: ScenarioSet, rounds: int,
            log: list, t_ipopt: float, t0: float, feasible: bool, verified: bool, notes: list[str],
            baselines: tuple[BaselineResult, ...]) -> DesignResult:
    spec = s.spec
    sens = sensitivity(s.ev, sol.x, s.axes, s.counts, spec.tolerances.relative(), v.worst_case_growth_rate,
                       dense_nominal=s.dense_nominal)
    thr = spec.verification.knife_edge_threshold_per_s
    worst_deg = max((d["degradation_per_s"] for d in sens.values() if d["from_tolerance"]), default=0.0)
    knife = worst_deg > thr
    if knife:
        notes.append(
            f"knife edge: moving one variable within its tolerance raises the worst case by {worst_deg:.3f} 1/s "
            f"(> {thr} 1/s); include the tolerance corners as scenarios (tolerances.as_scenarios)"
        )
    return DesignResult(
        objective=objective, x=sol.x, variables=s.space.describe(sol.x),
        worst_case_growth_rate=v.worst_case_growth_rate, worst_case_at=v.worst_case_at,
        worst_case_tolerance_factors=v.worst_case_factors, scenario_worst_growth_rate=v.scenario_worst_growth_rate,
        margin_per_s=spec.margin_per_s, solver_status=sol.status, iterations=sol.iterations,
        solver_time_s=t_ipopt, total_time_s=time.perf_counter() - t0, verified=verified, feasible=feasible,
        knife_edge=knife, knife_edge_threshold_per_s=thr, sensitivity=sens, exchange_rounds=rounds,
        n_scenarios=len(scen), n_dense=v.n_dense, multistart=log, baselines=baselines, notes=tuple(notes),
        reference_frequency_hz=spec.reference_frequency_hz, host=s.host, space=s.space, axes=s.axes, corners=s.corners,
    )


def _solver_ok(sol: NLPSolution) -> bool:
    # Restoration_Failed / max-iterations can still end on a feasible, verified point: check it.
    return sol.success or sol.primal_feasible


def run_objective(s: Setup, objective: str, options: RunOptions, minmax: DesignResult | None = None,
                  baselines: tuple[BaselineResult, ...] = ()) -> DesignResult:
    """One objective on a prepared setup (``minmax``: an available min-max result to start from)."""
    t0 = time.perf_counter()
    spec = s.spec
    x_starts = screened_starts(s, spec.multistart, objective)
    notes: list[str] = []
    if objective == "min_max_growth":
        sol, v, scen, rounds, log, t_ip = _optimise(s, objective, x_starts, options)
        verified = _converged(v, spec) and _solver_ok(sol)
        if not verified:
            notes.append(f"not verified: status {sol.status}, dense-sampled gap {v.gap:.3g} 1/s")
        return _result(s, objective, sol, v, scen, rounds, log, t_ip, t0, True, verified, notes, baselines)
    if minmax is None:
        minmax = run_objective(s, "min_max_growth", options)
    limit = -spec.margin_per_s + FEASIBILITY_SLACK_PER_S
    if minmax.worst_case_growth_rate > limit:
        # No design in the box beats the min-max optimum: report the IPOPT verdict on min_mass too.
        sol = s.problem.solve(s.scenarios, objective, minmax.x,
                              margin_per_s=spec.margin_per_s + spec.solver.feasibility_backoff_per_s)
        notes.append(
            f"infeasible: the best worst case in the box is {minmax.worst_case_growth_rate:.4f} 1/s "
            f"(min-max optimum), above -margin = {-spec.margin_per_s:.4f} 1/s; IPOPT on min_mass: {sol.status}. "
            "Reported design: the min-max optimum (best found)."
        )
        v = s.verify(minmax.x, s.scenarios)
        best = NLPSolution(minmax.x, sol.z, sol.growth_bound_per_s, sol.status, sol.success, sol.iterations,
                           sol.time_s, sol.constraint_violation, sol.objective, sol.n_scenarios, sol.w)
        return _result(s, objective, best, v, s.scenarios, 0, minmax.multistart, sol.time_s, t0, False, False,
                       notes, baselines)
    sol, v, scen, rounds, log, t_ip = _optimise(s, objective, np.vstack([minmax.x[None], x_starts[:-1]]), options)
    feasible = v.worst_case_growth_rate <= limit
    verified = feasible and _converged(v, spec) and _solver_ok(sol)
    if not feasible:
        notes.append(f"verified worst case {v.worst_case_growth_rate:.4f} 1/s violates -margin {-spec.margin_per_s} 1/s")
    return _result(s, objective, sol, v, scen, rounds, log, t_ip, t0, feasible, verified, notes, baselines)


def run_baselines(s: Setup, objective: str, optimum_mass_ratio: float, options: RunOptions) -> tuple[BaselineResult, ...]:
    """All baselines of the spec, verified like the optimum."""
    spec, out = s.spec, []
    if not spec.baselines.enabled:
        return ()
    tol = spec.tolerances.relative() if spec.tolerances.as_scenarios else {}
    status("  baselines: no TMD, seed TMD, Den Hartog", options)
    out.append(bl.no_tmd(s.host, s.scenarios, s.axes, s.counts))
    out.append(bl.seed_tmd(s.host, s.space, s.axes, tol, s.counts))
    out.append(bl.den_hartog(s.host, s.space, optimum_mass_ratio, s.axes, tol, s.counts))
    margin = spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)
    status(f"  baseline: grid {spec.baselines.grid_resolution} per variable", options)
    out.append(bl.grid(s.ev, s.scenarios, s.axes, s.corners, s.counts, spec.baselines.grid_resolution, objective, margin))
    if spec.baselines.differential_evolution:
        status("  baseline: differential_evolution", options)
        b = spec.baselines
        out.append(bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, objective, margin, b.de_seed, b.de_popsize,
                         b.de_maxiter, b.de_tol, b.de_atol_per_s))
    return tuple(out)


def design_tmd(host: SymbolicModel, spec: DesignSpec, options: RunOptions = RunOptions(),
               objective: str | None = None, with_baselines: bool = True) -> DesignResult:
    """Robust TMD design for one objective (default: the spec's first) with verification.

    Parameters
    ----------
    host
        The host model (e.g. the calibrated brake-moan friction oscillator).
    spec
        The ``design`` section.
    options
        Quiet flag etc.
    objective
        ``"min_max_growth"`` or ``"min_mass"``; default ``spec.objectives[0]``.
    with_baselines
        Also compute the spec's baselines (same scenarios, same verification).
    """
    return design_tmd_all(host, spec, options, (objective or spec.objectives[0],), with_baselines)[0]


def design_tmd_all(host: SymbolicModel, spec: DesignSpec, options: RunOptions = RunOptions(),
                   objectives: tuple[str, ...] | None = None, with_baselines: bool = True) -> tuple[DesignResult, ...]:
    """Every objective of the spec (one setup, one NLP; min_mass reuses the min-max optimum)."""
    objectives = tuple(objectives or spec.objectives)
    s = setup(host, spec)
    results: dict[str, DesignResult] = {}
    minmax = None
    for obj in objectives:
        status(f"design {obj}", options)
        if obj == "min_mass" and minmax is None:
            minmax = run_objective(s, "min_max_growth", options)
        r = run_objective(s, obj, options, minmax=minmax)
        if obj == "min_max_growth":
            minmax = r
        if with_baselines:
            base = run_baselines(s, obj, r.total_mass_ratio, options)
            r = DesignResult(**{**{f: getattr(r, f) for f in r.__dataclass_fields__}, "baselines": base})
        results[obj] = r
    return tuple(results[o] for o in objectives)
