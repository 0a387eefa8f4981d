"""``design_tmd``: multi-start IPOPT on the epigraph NLP, exchange loop, LAPACK verification.

Flow per objective: build the scenarios (drift samples x tolerance corners), solve from a few
starts spread over the box and ranked by a LAPACK screening of the box, keep the best by a
screening check (LAPACK on the scenarios and on a strided part of the dense grid refined around
its worst points: a lower bound of the dense worst case, see ``screen_design``), then alternate
"add the worst dense point, re-solve warm" until the dense worst case agrees with the sampled one
(``exchange_tolerance_per_s`` or relative) or the round cap. The loop stops only on a full check
(every dense point), so the final answer always has one; a screening can only prove a gap.

Screenings are skipped where they cannot change the selection: a start whose sampled worst case,
or its exact growth at the winner's worst screened points (both lower bounds), does not beat the
winner's screened worst case by more than ``SELECTION_RESOLUTION_PER_S`` cannot win; a start that
converged to an already checked design reuses that check.

``min_mass`` first needs the min-max optimum: if even that violates sigma <= -margin, no design
in the box meets the constraint; the min-max design is reported as the best found with
``feasible=False, verified=False``. Otherwise min_mass starts from it (a feasible start) as well.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.stats import qmc

from ..models import SymbolicModel
from ..progress import RunOptions, progress, status
from ..spec.design import DesignSpec
from . import baselines as bl
from .formulation import EpigraphProblem, FormulationOptions, NLPSolution
from .result import BaselineResult, DesignResult
from .scenarios import ScenarioSet, UncertainAxis, point_scenarios, scenario_product, tolerance_corners
from .curves import design_curves
from .space import DesignSpace
from .verify import Evaluator, Verification, check_points, dense_counts, screen_design, sensitivity, verify_design

FEASIBILITY_SLACK_PER_S = 1e-9
# Multi-start selection: a start replaces the winner only if its verified worst case is lower by
# more than this [1/s] (far below the 1e-3 1/s exchange tolerance); ties keep the earlier start.
SELECTION_RESOLUTION_PER_S = 1e-6
PROBE_POINTS = 32  # winner's worst dense points probed for a lower bound before a dense check
SCREEN_GRID_MAX = 243  # start screening: full grid up to 3^5 / 5^3 designs (one TMD: 125)
SCREEN_HALTON = 256  # else this many Halton designs
PROBE_POINTS_EXCHANGE = 64  # last check's worst points probed after an exchange re-solve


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

    def verify(self, x: np.ndarray, scen: ScenarioSet, scenario_growth: np.ndarray | None = None) -> Verification:
        """The full check: LAPACK on the scenarios and on every dense point."""
        return verify_design(self.ev, x, scen, self.axes, self.corners, self.counts, self.dense, scenario_growth)

    def screen(self, x: np.ndarray, scen: ScenarioSet, scenario_growth: np.ndarray | None = None) -> Verification:
        """The screening check (a lower bound of :meth:`verify`'s worst case, ``complete=False``)."""
        return screen_design(self.ev, x, scen, self.dense, self.counts, scenario_growth=scenario_growth)


def setup(host: SymbolicModel, spec: DesignSpec) -> Setup:
    """Build the design space, scenario set and the (single) NLP of a spec."""
    bounds = [(t.name, t.dof, t.bounds("mass_ratio"), t.bounds("tuning_ratio"), t.bounds("damping_ratio"))
              for t in spec.tmds]
    space = DesignSpace.build(host, bounds, spec.reference_frequency_hz)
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
                    seed: int = 0, cache: dict | None = None) -> np.ndarray:
    """``count`` starts spread over the box and ranked by a cheap LAPACK screening.

    Candidates: a ``per_axis`` uniform grid (cell centres) plus Halton points, or only
    ``SCREEN_HALTON`` Halton points where the grid would exceed ``SCREEN_GRID_MAX``; score: worst case
    over the drift samples at the nominal tolerance corner (min_mass: mass plus an exact penalty).
    Picked greedily, best first, at least ``min_distance`` apart in the unit box, so the starts
    stay spread (different basins) but none wastes IPOPT iterations in a hopeless corner.
    ``cache`` (one design call's dict) shares the LAPACK screening between the objectives.
    """
    space = s.space
    free = np.flatnonzero(space.free)
    if free.size == 0:
        return space.center()[None]
    lo, span = space.lower[free], space.upper[free] - space.lower[free]
    if per_axis**free.size <= SCREEN_GRID_MAX:
        g = (np.arange(per_axis) + 0.5) / per_axis
        U = np.stack(np.meshgrid(*[g] * free.size, indexing="ij"), axis=-1).reshape(-1, free.size)
        U = np.vstack([U, qmc.Halton(d=free.size, seed=seed).random(max(count, 8))])
    else:  # a full grid would explode with the TMD count (5^9 designs for 3 TMDs): Halton only
        U = qmc.Halton(d=free.size, seed=seed).random(max(count, SCREEN_HALTON))
    X = space.expand(lo + span * U)
    nominal = np.all(s.scenarios.tolerance_factors == 1.0, axis=1)
    sub = s.scenarios.subset(np.flatnonzero(nominal)) if nominal.any() else s.scenarios
    key = ("screening", count, per_axis, seed)
    if cache is not None and key in cache:
        worst = cache[key]
    else:
        worst = s.ev.worst(X, sub)
        if cache is not None:
            cache[key] = worst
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


@dataclass
class _Clock:
    """Time accumulated by one run, per part [s] (local to the run, never shared)."""

    ipopt: float = 0.0
    verification: float = 0.0

    def lapack(self, check, *args):
        """``check(*args)``, its time added to ``verification``."""
        t0 = time.perf_counter()
        out = check(*args)
        self.verification += time.perf_counter() - t0
        return out


class _Candidate:
    """One multi-start result; its screening check is computed on first use only.

    The sampled worst case (LAPACK on the optimisation scenarios) is a lower bound of the
    screened worst case, which lets the selection skip checks that cannot change the winner.
    """

    def __init__(self, s: "Setup", sol: NLPSolution, clock: _Clock) -> None:
        self.s, self.sol, self.clock = s, sol, clock
        self.scenario_growth = clock.lapack(s.ev.growth, sol.x, s.scenarios)[0]
        self.scenario_worst = float(self.scenario_growth.max())
        self._v: Verification | None = None

    @property
    def checked(self) -> bool:
        return self._v is not None

    @property
    def v(self) -> Verification:
        if self._v is None:
            self._v = self.clock.lapack(self.s.screen, self.sol.x, self.s.scenarios, self.scenario_growth)
        return self._v

    def full_check(self) -> Verification:
        """Replace the screening by the full dense check (computed once)."""
        if self._v is None or not self._v.complete:
            self._v = self.clock.lapack(self.s.verify, self.sol.x, self.s.scenarios, self.scenario_growth)
        return self._v

    def share(self, other: "_Candidate") -> None:
        """Reuse ``other``'s check (same design to 1e-6 of the box)."""
        if other._v is not None:
            self._v = other._v


def _beats_worst(a: _Candidate, b: _Candidate) -> bool:
    """Screened worst case of ``a`` below ``b``'s by more than ``SELECTION_RESOLUTION_PER_S``.

    Lower bounds of a's screened worst case decide first without a screening: its sampled worst
    and its growth at b's ``PROBE_POINTS`` worst screened points (an exact LAPACK value at each).
    Starts converging to (nearly) the same optimum are settled this way.
    """
    bar = b.v.worst_case_growth_rate - SELECTION_RESOLUTION_PER_S
    if a.scenario_worst >= bar:
        return False
    top = np.argsort(b.v.dense_growth)[-PROBE_POINTS:]
    probe = float(a.clock.lapack(a.s.ev.growth, a.sol.x, b.v.dense.subset(top)).max())
    if probe >= bar:
        return False
    return a.v.worst_case_growth_rate < bar


def _better(objective: str, a: _Candidate, b: _Candidate | None, space: DesignSpace, limit: float) -> bool:
    """Is ``a`` better than ``b``? Dense checks only where the lower bounds cannot decide."""
    if b is None:
        return True
    if objective == "min_max_growth":
        return _beats_worst(a, b)
    mass = space.kind_index("mass_ratio")
    fa, fb = a.scenario_worst <= limit, b.scenario_worst <= limit
    if fa != fb:
        return fa
    if fa:
        return float(a.sol.x[mass].sum()) < float(b.sol.x[mass].sum())
    return _beats_worst(a, b)


def _optimise(s: Setup, objective: str, x_starts: np.ndarray, options: RunOptions, clock: _Clock,
              witness: bool = False):
    """Multi-start, then the exchange loop on the winner. Returns (solution, verification, scen,
    rounds, multistart log); IPOPT and LAPACK times go into ``clock``. ``witness``: the multi-start
    and the loop stop as soon as a fully verified worst case meets -margin (min_mass only needs a
    feasible start; infeasibility is still decided by a complete min-max run)."""
    spec = s.spec
    margin = spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)
    limit = -spec.margin_per_s + FEASIBILITY_SLACK_PER_S
    best: _Candidate | None = None
    cands: list[_Candidate] = []
    width = s.space.upper - s.space.lower + 1e-300
    for k, x0 in progress(enumerate(x_starts), f"multi-start {objective}", options, total=len(x_starts)):
        sol = s.problem.solve(s.scenarios, objective, x0, margin_per_s=margin)
        clock.ipopt += sol.time_s
        c = _Candidate(s, sol, clock)
        # Starts that converge to an already verified design reuse its verification.
        for other in cands:
            if np.max(np.abs(other.sol.x - sol.x) / width) < 1e-6:
                c.share(other)
                break
        cands.append(c)
        if _better(objective, c, best, s.space, limit):
            best = c
        status(f"  start {k + 1}/{len(x_starts)}: {sol.status}, sampled worst {c.scenario_worst:.4f} 1/s", options)
        if witness and c.scenario_worst <= limit and _solver_ok(sol) and c.full_check().worst_case_growth_rate <= limit:
            best = c  # a verified feasible design is all a witness needs: the other starts cannot matter
            status("  feasible witness verified on the full dense grid: remaining starts skipped", options)
            break
    v = best.v  # the winner is always screened (the exchange loop needs its worst dense point)
    log = [{"start": [float(a) for a in x0], "status": c.sol.status, "iterations": c.sol.iterations,
            "x": [float(a) for a in c.sol.x], "sampled_worst_per_s": c.scenario_worst,
            # None: screening skipped, since lower bounds of its worst case could not beat the winner
            "screened_worst_per_s": c.v.worst_case_growth_rate if c.checked else None}
           for x0, c in zip(x_starts, cands)]
    sol = best.sol
    scen, rounds = s.scenarios, 0
    while True:
        # Stopping needs an upper bound of the dense worst case: a screening only proves a gap.
        stop = (_converged(v, spec) or rounds >= spec.verification.max_exchange_rounds
                or (witness and v.worst_case_growth_rate <= limit))
        if stop and not v.complete:
            v = clock.lapack(s.verify, sol.x, scen)
            continue
        if stop:
            break
        i = v.dense_index
        add = point_scenarios(s.host, v.dense.axis_names, v.dense.uncertain[i], v.dense.tolerance_factors[i])
        scen = scen.concat(add)
        rounds += 1
        sol = s.problem.solve(scen, objective, sol.x, margin_per_s=margin, warm=sol)
        clock.ipopt += sol.time_s
        # The worst case usually moves to a neighbour of the last one: probe the last check's worst
        # points first; a gap there already justifies the next exchange, else (loop top) check in full.
        top = np.argsort(v.dense_growth)[-PROBE_POINTS_EXCHANGE:]
        v = clock.lapack(check_points, s.ev, sol.x, scen, v.dense.subset(top))
        status(f"  exchange {rounds}: added {add.where(0)}, {sol.status}, gap at the probed points {v.gap:.2e} 1/s", options)
    return sol, v, scen, rounds, log


def _result(s: Setup, objective: str, sol: NLPSolution, v: Verification, scen: ScenarioSet, rounds: int,
            log: list, clock: _Clock, t0: float, feasible: bool, verified: bool, notes: list[str],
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


def _solver_ok(sol: NLPSolution) -> bool:
    # Restoration_Failed / max-iterations can still end on a feasible, verified point: check it.
    return sol.success or sol.primal_feasible


def run_objective(s: Setup, objective: str, options: RunOptions, minmax: DesignResult | None = None,
                  baselines: tuple[BaselineResult, ...] = (), report: bool = True, witness: bool = False,
                  cache: dict | None = None) -> DesignResult:
    """One objective on a prepared setup (``minmax``: an available min-max result to start from;
    without it, min_mass runs the min-max optimisation first and counts its time in its own).

    ``report=False`` skips the sensitivity report and ``witness=True`` lets the min-max exchange
    loop stop once the verified worst case meets -margin: both for that internal prerequisite run,
    which min_mass uses only as a feasibility witness and a start (it is never reported; a run
    that ends unconverged above -margin still decides infeasibility as before). ``cache``: a dict
    scoped to one design call (screening shared by the objectives), never across calls.
    """
    t0 = time.perf_counter()
    spec = s.spec
    clock = _Clock()
    cache = {} if cache is None else cache
    x_starts = screened_starts(s, spec.multistart, objective, cache=cache)
    notes: list[str] = []
    if objective == "min_max_growth":
        sol, v, scen, rounds, log = _optimise(s, objective, x_starts, options, clock, witness)
        verified = _converged(v, spec) and _solver_ok(sol)
        if not verified:
            notes.append(f"not verified: status {sol.status}, dense-sampled gap {v.gap:.3g} 1/s")
        return _result(s, objective, sol, v, scen, rounds, log, clock, t0, True, verified, notes, baselines, report)
    if minmax is None:
        minmax = run_objective(s, "min_max_growth", options, report=False, witness=True, cache=cache)
        clock.ipopt += minmax.solver_time_s
        clock.verification += minmax.verification_time_s
    limit = -spec.margin_per_s + FEASIBILITY_SLACK_PER_S
    if minmax.worst_case_growth_rate > limit:
        # No design in the box beats the min-max optimum: report the IPOPT verdict on min_mass too.
        sol = s.problem.solve(s.scenarios, objective, minmax.x,
                              margin_per_s=spec.margin_per_s + spec.solver.feasibility_backoff_per_s)
        clock.ipopt += sol.time_s
        notes.append(
            f"infeasible: the best worst case in the box is {minmax.worst_case_growth_rate:.4f} 1/s "
            f"(min-max optimum), above -margin = {-spec.margin_per_s:.4f} 1/s; IPOPT on min_mass: {sol.status}. "
            "Reported design: the min-max optimum (best found)."
        )
        v = clock.lapack(s.verify, minmax.x, s.scenarios)
        best = NLPSolution(minmax.x, sol.z, sol.growth_bound_per_s, sol.status, sol.success, sol.iterations,
                           sol.time_s, sol.constraint_violation, sol.objective, sol.n_scenarios, sol.w)
        return _result(s, objective, best, v, s.scenarios, 0, minmax.multistart, clock, t0, False, False,
                       notes, baselines, report)
    sol, v, scen, rounds, log = _optimise(s, objective, np.vstack([minmax.x[None], x_starts[:-1]]), options, clock)
    feasible = v.worst_case_growth_rate <= limit
    verified = feasible and _converged(v, spec) and _solver_ok(sol)
    if not feasible:
        notes.append(f"verified worst case {v.worst_case_growth_rate:.4f} 1/s violates -margin {-spec.margin_per_s} 1/s")
    return _result(s, objective, sol, v, scen, rounds, log, clock, t0, feasible, verified, notes, baselines, report)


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
        out.append(bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, objective, margin, b.de_random_seed, b.de_popsize,
                         b.de_maxiter, b.de_tol, b.de_atol_per_s))
    return tuple(out)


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
    for obj in order:
        status(f"design {obj}", options)
        r = run_objective(s, obj, options, minmax=results.get("min_max_growth"), cache=cache)
        extra = {"setup_time_s": t_setup}
        if with_baselines:
            extra["baselines"] = run_baselines(s, obj, r.total_mass_ratio, options)
        r = replace(r, **extra)
        results[obj] = replace(r, curves=design_curves(s, r)) if with_curves else r
    return tuple(results[o] for o in objectives)
