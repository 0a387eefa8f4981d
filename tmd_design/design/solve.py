"""``design_tmd``: the robust TMD per objective, its verification, sensitivity and baselines.

``min_mass`` first needs the min-max optimum: if even that violates sigma <= -margin, no design
in the box meets the constraint; the min-max design is reported as the best found with
``feasible=False, verified=False``. Otherwise min_mass starts from it (a feasible start) as well.
"""

from __future__ import annotations

import time
from dataclasses import replace
from functools import partial

import numpy as np

from ..forking import Background, fork_map
from ..models import SymbolicModel
from ..progress import RunOptions, status
from ..spec.design import DesignSpec
from . import baselines as bl
from . import budget
from .curves import design_curves
from .formulation import NLPSolution
from .optimise import FEASIBILITY_SLACK_PER_S, Clock, converged, optimise, solver_ok
from .result import BaselineResult, DesignResult
from .scenarios import ScenarioSet
from .setup import Setup, setup
from .optimality import assess, best_screened, better_start, tolerance
from .starts import screen_box, screened_starts
from .verify import Verification, sensitivity

__all__ = ["Designer", "design_tmd", "design_tmd_all", "run_baselines", "run_objective", "setup"]


def _result(s: Setup, objective: str, sol: NLPSolution, v: Verification, scen: ScenarioSet, rounds: int,
            log: list, clock: Clock, t0: float, feasible: bool, verified: bool, notes: list[str],
            baselines: tuple[BaselineResult, ...], report: bool = True) -> DesignResult:
    spec = s.spec
    total = time.perf_counter() - t0  # the sensitivity report below is timed on its own
    t_sens = time.perf_counter()
    sens = {}
    if report:
        sens = sensitivity(s.ev, sol.x, s.axes, s.counts, spec.tolerances.relative(), v.worst_case_growth_rate,
                           dense_nominal=s.dense_nominal)
    t_sens = time.perf_counter() - t_sens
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
        solver_time_s=clock.ipopt, total_time_s=total, verification_time_s=clock.verification,
        sensitivity_time_s=t_sens, setup_time_s=0.0, verified=verified, feasible=feasible,
        knife_edge=knife, knife_edge_threshold_per_s=thr, sensitivity=sens, exchange_rounds=rounds,
        n_scenarios=len(scen), n_dense=v.n_dense, multistart=log, baselines=baselines, notes=tuple(notes),
        reference_frequency_hz=spec.reference_frequency_hz, space=s.space,
    )


def _recover(s: Setup, objective: str, found: tuple, candidates, options: RunOptions, clock: Clock) -> tuple:
    """If a candidate (screened point or baseline, with its verified worst case) beats the found
    design, optimise again from it and keep the better verified design (global search only)."""
    sol, v = found[0], found[1]
    if s.spec.search != "global":
        return found
    x0 = better_start(s, objective, sol.x, v.worst_case_growth_rate, candidates)
    if x0 is None:
        return found
    status(f"  a screened point or baseline beats the design: restarting from {np.round(x0, 4).tolist()}", options)
    again = optimise(s, objective, x0[None], options, clock)
    better = better_start(s, objective, sol.x, v.worst_case_growth_rate,
                          [(again[0].x, again[1].worst_case_growth_rate)]) is not None
    chosen = again if better else found
    return chosen[:4] + (found[4] + again[4],)


def _screened(s: Setup, objective: str, screening, clock: Clock, found: tuple):
    """The best screened point, dense-checked only where it could beat the found design."""
    limit = -s.spec.margin_per_s + FEASIBILITY_SLACK_PER_S
    worst = float(found[1].worst_case_growth_rate)
    tol = tolerance(s, objective, worst, float(np.sum(found[0].x[s.space.kind_index("mass_ratio")])))
    return best_screened(s, screening, objective, limit, clock.lapack, design_worst=worst, tol=tol)


def run_objective(s: Setup, objective: str, options: RunOptions, minmax: DesignResult | None = None,
                  baselines: tuple[BaselineResult, ...] = (), report: bool = True, witness: bool = False,
                  cache: dict | None = None, extra_starts: np.ndarray | None = None) -> DesignResult:
    """One objective on a prepared setup (``minmax``: an available min-max result to start from;
    without it, min_mass runs the min-max optimisation first and counts its time in its own).

    ``report=False`` skips the sensitivity report, the optimality record and ``witness=True`` lets
    the min-max exchange loop stop once the verified worst case meets -margin: both for that
    internal prerequisite run, which min_mass uses only as a feasibility witness and a start (it is
    never reported; a run that ends unconverged above -margin still decides infeasibility as
    before). ``cache``: a dict scoped to one design call (screening shared by the objectives).
    ``extra_starts`` are tried first (e.g. a baseline that beat an earlier run).
    """
    t0 = time.perf_counter()
    spec = s.spec
    clock = Clock()
    cache = {} if cache is None else cache
    screening = screen_box(s, spec.multistart, cache=cache) if s.space.free.any() else None
    x_starts = screened_starts(s, spec.multistart, objective, cache=cache)
    if extra_starts is not None:
        x_starts = np.vstack([extra_starts, x_starts])[: max(spec.multistart, len(extra_starts))]
    notes: list[str] = []
    if objective == "min_max_growth":
        found = optimise(s, objective, x_starts, options, clock, witness)
        screened = _screened(s, objective, screening, clock, found) if report and screening is not None else None
        if screened is not None:
            found = _recover(s, objective, found, [(screened.x, screened.worst_case_growth_rate)], options, clock)
        sol, v, scen, rounds, log = found
        finite = bool(np.isfinite(v.worst_case_growth_rate) and np.all(np.isfinite(sol.x)))
        verified = finite and converged(v, spec) and solver_ok(sol)
        # The margin is the target of every objective: a min-max optimum above -margin (an unstable
        # design when the margin is 0) is a failed target, not a design.
        feasible = finite and v.worst_case_growth_rate <= -spec.margin_per_s + FEASIBILITY_SLACK_PER_S
        if not verified:
            notes.append(f"not verified: status {sol.status}, dense-sampled gap {v.gap:.3g} 1/s"
                         + ("" if finite else "; non-finite result"))
        if not feasible:
            notes.append(f"verified worst case {v.worst_case_growth_rate:.4g} 1/s misses the target -margin "
                         f"{-spec.margin_per_s:g} 1/s")
        r = _result(s, objective, sol, v, scen, rounds, log, clock, t0, feasible, verified, notes, baselines, report)
        return _with_optimality(s, r, screening, screened, baselines) if report else r
    if minmax is None:
        minmax = run_objective(s, "min_max_growth", options, report=False, witness=True, cache=cache)
        clock.ipopt += minmax.solver_time_s
        clock.verification += minmax.verification_time_s
    limit = -spec.margin_per_s + FEASIBILITY_SLACK_PER_S
    if minmax.worst_case_growth_rate > limit:
        return _infeasible(s, objective, minmax, clock, t0, notes, baselines, report)
    found = optimise(s, objective, np.vstack([minmax.x[None], x_starts[:-1]]), options, clock)
    screened = _screened(s, objective, screening, clock, found) if report and screening is not None else None
    if screened is not None:
        found = _recover(s, objective, found, [(screened.x, screened.worst_case_growth_rate)], options, clock)
    sol, v, scen, rounds, log = found
    finite = bool(np.isfinite(v.worst_case_growth_rate) and np.all(np.isfinite(sol.x)))
    feasible = finite and v.worst_case_growth_rate <= limit
    verified = feasible and converged(v, spec) and solver_ok(sol)
    if not feasible:
        notes.append(f"verified worst case {v.worst_case_growth_rate:.4f} 1/s violates -margin {-spec.margin_per_s} 1/s")
    r = _result(s, objective, sol, v, scen, rounds, log, clock, t0, feasible, verified, notes, baselines, report)
    return _with_optimality(s, r, screening, screened, baselines) if report else r


def _infeasible(s: Setup, objective: str, minmax: DesignResult, clock: Clock, t0: float, notes: list,
                baselines, report: bool) -> DesignResult:
    """No design in the box beats the min-max optimum: report the IPOPT verdict on min_mass too."""
    spec = s.spec
    sol = s.problem.solve(s.scenarios, objective, minmax.x,
                          margin_per_s=spec.margin_per_s + spec.solver.feasibility_backoff_per_s)
    clock.ipopt += sol.time_s
    notes.append(
        f"infeasible: the best worst case in the box is {minmax.worst_case_growth_rate:.4f} 1/s "
        f"(min-max optimum), above -margin = {-spec.margin_per_s:.4f} 1/s; IPOPT on min_mass: {sol.status}. "
        "Reported design: the min-max optimum (best found)."
    )
    v = clock.lapack(s.verify, minmax.x, s.scenarios)
    best = replace(sol, x=minmax.x)
    return _result(s, objective, best, v, s.scenarios, 0, minmax.multistart, clock, t0, False, False,
                   notes, baselines, report)


def _with_optimality(s: Setup, r: DesignResult, screening, screened, baselines) -> DesignResult:
    opt = assess(s, r.objective, r.x, r.worst_case_growth_rate, screening, screened, baselines, r.multistart)
    return replace(r, optimality=opt)


def run_baselines(s: Setup, objective: str, optimum_mass_ratio: float, options: RunOptions,
                  cache: dict | None = None) -> tuple[BaselineResult, ...]:
    """All baselines of the spec, verified like the optimum. ``cache`` (one design call's dict)
    shares what does not depend on the objective (no TMD, the reference TMD, the grid's evaluation)."""
    spec, out = s.spec, []
    if not spec.baselines.enabled:
        return ()
    cache = {} if cache is None else cache
    tol = spec.tolerances.relative() if spec.tolerances.as_scenarios else {}

    def shared(key, make):
        if key not in cache:
            cache[key] = make()
        return cache[key]

    status("  baselines: no TMD, reference TMD, Den Hartog", options)
    out.append(shared("no_tmd", lambda: bl.no_tmd(s.host, s.scenarios, s.axes, s.counts)))
    out.append(shared("reference_tmd", lambda: bl.reference_tmd(s.host, s.space, s.axes, tol, s.counts)))
    out.append(bl.den_hartog(s.host, s.space, optimum_mass_ratio, s.axes, tol, s.counts))
    margin = baseline_margin(spec, objective)
    res = grid_points(s)
    status(f"  baseline: grid {res} per variable", options)
    evaluated = shared(("grid", res), lambda: bl.timed(bl.grid_lower_bounds, s.ev, s.scenarios, res))
    out.append(bl.grid(s.ev, s.scenarios, s.axes, s.corners, s.counts, res, objective, margin, evaluated))
    if runs_de(s):
        status("  baseline: differential_evolution", options)
        background = cache.get("differential_evolution")
        out.append(background.result_of(objective) if background is not None and objective in background.objectives
                   else de_baseline(s, objective))
    return tuple(out)


def _size(s: Setup) -> tuple[int, int]:
    """(DOFs of host and TMDs, free design variables)."""
    return s.host.n_dof + s.space.n_tmd, int(s.space.free.sum())


def grid_points(s: Setup) -> int:
    """Points per free variable of the grid baseline (``auto`` resolved, :mod:`.budget`)."""
    return budget.grid_resolution(s.spec.baselines.grid_resolution, *_size(s))


def runs_de(s: Setup) -> bool:
    """Whether the differential-evolution baseline runs (``auto`` resolved, :mod:`.budget`)."""
    return budget.de_enabled(s.spec.baselines.differential_evolution, *_size(s), len(s.scenarios))


def de_skipped_note(s: Setup) -> str | None:
    """Why differential_evolution did not run, where ``auto`` left it out; None otherwise."""
    b = s.spec.baselines
    if not b.enabled or b.differential_evolution != "auto" or runs_de(s):
        return None
    n_dof, n_free = _size(s)
    return (f"differential_evolution not run: baselines.differential_evolution is auto, and on {n_dof} DOFs "
            f"with {n_free} free variables and {len(s.scenarios)} scenarios its LAPACK work would be "
            f"{budget.de_work(n_dof, n_free, len(s.scenarios)) / budget.DE_AUTO_MAX_WORK:.1f} x the most auto runs (one "
            "TMD on 16 DOFs with 105 scenarios); set it to true to run it")


def baseline_margin(spec: DesignSpec, objective: str) -> float:
    """The margin a baseline of ``objective`` is held to (min_mass with the solver's back-off)."""
    return spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)


def de_baseline(s: Setup, objective: str) -> BaselineResult:
    """The differential-evolution contender of ``objective`` (fixed seed, verified like the optimum)."""
    b = s.spec.baselines
    return bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, objective, baseline_margin(s.spec, objective),
                 b.de_random_seed, b.de_popsize, b.de_maxiter, b.de_tol, b.de_atol_per_s)


class BackgroundDE:
    """Every objective's differential-evolution baseline, each computed in a forked worker while the
    designer runs: DE needs nothing the designer produces, and with a fixed seed its answer is the
    one computed in line (which happens where no worker can be forked)."""

    def __init__(self, s: Setup, objectives: tuple[str, ...]) -> None:
        self.objectives = tuple(objectives)
        self._jobs = {o: Background(partial(de_baseline, s, o)) for o in self.objectives}

    def result_of(self, objective: str) -> BaselineResult:
        return self._jobs[objective].result()

    def close(self) -> None:
        for job in self._jobs.values():
            job.close()


def _against_baselines(s: Setup, r: DesignResult, baselines: tuple[BaselineResult, ...], options: RunOptions,
                       cache: dict, minmax: DesignResult | None) -> DesignResult:
    """Attach the baselines; where one beats the design (global search), optimise again from it
    and keep the better; the optimality record then includes every baseline."""
    cands = [(b.x, b.worst_case_growth_rate) for b in baselines]
    if s.spec.search == "global" and better_start(s, r.objective, r.x, r.worst_case_growth_rate, cands) is not None:
        x0 = better_start(s, r.objective, r.x, r.worst_case_growth_rate, cands)
        status(f"  a baseline beats the {r.objective} design: restarting from {np.round(x0, 4).tolist()}", options)
        again = run_objective(s, r.objective, options, minmax=minmax, cache=cache, extra_starts=x0[None])
        if better_start(s, r.objective, r.x, r.worst_case_growth_rate,
                        [(again.x, again.worst_case_growth_rate)]) is not None:
            r = replace(again, total_time_s=r.total_time_s + again.total_time_s,
                        solver_time_s=r.solver_time_s + again.solver_time_s,
                        verification_time_s=r.verification_time_s + again.verification_time_s)
    screened = r.optimality.screened_best if r.optimality is not None else None
    screening = screen_box(s, s.spec.multistart, cache=cache) if s.space.free.any() else None
    opt = assess(s, r.objective, r.x, r.worst_case_growth_rate, screening, screened, baselines, r.multistart)
    note = de_skipped_note(s)
    return replace(r, baselines=baselines, optimality=opt, notes=r.notes + ((note,) if note else ()))


class Designer:
    """An explicit cache of one (host, spec): the built NLP, scenarios and dense grids.

    Building the IPOPT solver (``casadi.nlpsol``) and the dense grids is the fixed cost of a
    design (about 0.02 s on the shipped problem); the scenario data are NLP parameters, so one
    built problem serves every run, objective and multi-start of the same (host, spec). Pass a ``Designer`` to :func:`design_tmd` /
    :func:`design_tmd_all` to reuse it; results then report ``setup_time_s = 0`` and the build
    time stays in :attr:`build_time_s`. Not frozen: it owns the compiled ``casadi`` solver.
    """

    def __init__(self, host: SymbolicModel, spec: DesignSpec) -> None:
        t0 = time.perf_counter()
        self.setup = setup(host, spec)
        self.build_time_s = time.perf_counter() - t0

    def check(self, host: SymbolicModel, spec: DesignSpec) -> None:
        """Raise unless this cache was built for exactly this host object and an equal spec."""
        if host is not self.setup.host or spec != self.setup.spec:
            raise ValueError("Designer was built for another host or spec; build a new one")


def design_tmd(host: SymbolicModel, spec: DesignSpec, options: RunOptions = RunOptions(),
               objective: str | None = None, with_baselines: bool = True,
               designer: Designer | None = None) -> DesignResult:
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
    designer
        A :class:`Designer` built for (host, spec) to reuse its NLP; default: build one.
    """
    return design_tmd_all(host, spec, options, (objective or spec.objectives[0],), with_baselines, designer)[0]


def design_tmd_all(host: SymbolicModel, spec: DesignSpec, options: RunOptions = RunOptions(),
                   objectives: tuple[str, ...] | None = None, with_baselines: bool = True,
                   designer: Designer | None = None, with_curves: bool = False) -> tuple[DesignResult, ...]:
    """Every objective of the spec (one setup, one NLP; min_mass reuses the min-max optimum when
    min_max_growth is among the objectives, else runs it internally and counts its time).
    ``with_curves`` adds the report's drift curves, root locus and maps (:mod:`.curves`)."""
    objectives = tuple(objectives or spec.objectives)
    t_setup = 0.0
    if designer is None:
        designer = Designer(host, spec)
        t_setup = designer.build_time_s
    designer.check(host, spec)
    s = designer.setup
    results: dict[str, DesignResult] = {}
    cache: dict = {}  # this call only
    order = sorted(set(objectives), key=lambda o: o != "min_max_growth")  # min-max first: min_mass starts there
    b = spec.baselines
    if with_baselines and b.enabled and runs_de(s):
        cache["differential_evolution"] = BackgroundDE(s, tuple(order))
    try:
        for obj in order:
            status(f"design {obj}", options)
            r = run_objective(s, obj, options, minmax=results.get("min_max_growth"), cache=cache)
            if with_baselines:
                r = _against_baselines(s, r, run_baselines(s, obj, r.total_mass_ratio, options, cache), options,
                                       cache, results.get("min_max_growth"))
            results[obj] = replace(r, setup_time_s=t_setup)
    finally:
        if "differential_evolution" in cache:
            cache["differential_evolution"].close()
    if with_curves:  # LAPACK only, independent per objective: one forked worker each
        curves = fork_map([partial(design_curves, s, results[o]) for o in order])
        results = {o: replace(results[o], curves=c) for o, c in zip(order, curves)}
    return tuple(results[o] for o in objectives)
