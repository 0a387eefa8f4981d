"""Multi-start IPOPT and the exchange loop, with LAPACK checks deciding every selection and stop.

Per objective: solve from a few starts, keep the best by a screening check (LAPACK on the
scenarios and on a strided part of the dense grid refined around its worst points: a lower bound
of the dense worst case, see ``screen_design``), then alternate "add the worst dense point,
re-solve warm" until the dense worst case agrees with the sampled one (``exchange_tolerance_per_s``
or relative) or the round cap. The loop stops only on a full check (every dense point), so the
final answer always has one; a screening can only prove a gap. After a re-solve the checks go
from cheap to complete, each only when the one before found no gap: the last check's worst
points, a screening, the full check (measured, 8-DOF chain with 3 TMDs and 50,115 dense points:
every round's gap was found before the full check, 17.8 -> 6.7 s of checks). Points added from a
probe or a screening are first moved to the worst within a screening stride (:mod:`.refine`), as
the full check's refinement moves its worst grid points.

Screenings are skipped where they cannot change the selection: a start whose sampled worst case,
or its exact growth at the winner's worst screened points (both lower bounds), does not beat the
winner's screened worst case by more than ``SELECTION_RESOLUTION_PER_S`` cannot win; a start that
converged to an already checked design reuses that check.
"""

from __future__ import annotations

import time
from dataclasses import dataclass
from functools import partial

import numpy as np

from ..forking import can_fork, cores, fork_map
from ..progress import RunOptions, progress, status
from ..spec.design import DesignSpec
from .formulation import NLPSolution
from .refine import refine_points
from .scenarios import ScenarioSet, point_scenarios
from .setup import Setup
from .space import DesignSpace
from .verify import Verification, check_points

FEASIBILITY_SLACK_PER_S = 1e-9
# Multi-start selection: a start replaces the winner only if its verified worst case is lower by
# more than this [1/s] (far below the 1e-3 1/s exchange tolerance); ties keep the earlier start.
SELECTION_RESOLUTION_PER_S = 1e-6
PROBE_POINTS = 32  # winner's worst dense points probed for a lower bound before a dense check
PROBE_POINTS_EXCHANGE = 64  # last check's worst points probed after an exchange re-solve


# Hosts this small solve a start in well under a second: forking would cost more than it saves
# (and the seed study's 2-DOF runs stay in one process).
PARALLEL_MIN_DOF = 6


def solve_starts(s: Setup, objective: str, x_starts: np.ndarray, margin: float) -> list[NLPSolution] | None:
    """Every start's IPOPT solve in forked workers (None: solve them in line).

    One worker per start, up to twice the cores: the starts take similar times, so sharing the
    cores ends them all sooner than running them in rounds. The solves are independent and
    deterministic, so the answers are those of a serial run; the selection and every LAPACK check
    stay in this process, in start order.
    """
    if len(x_starts) < 2 or s.host.n_dof < PARALLEL_MIN_DOF or not can_fork():
        return None
    prepare = getattr(s.problem, "prepare", None)  # the band NLP's host poles, shared by the forks
    if prepare is not None:
        prepare(s.scenarios)
    calls = [partial(s.problem.solve, s.scenarios, objective, x0, margin_per_s=margin) for x0 in x_starts]
    return fork_map(calls, workers=min(len(calls), 2 * cores()))


def exchange_points(v: Verification, n_tmd: int) -> np.ndarray:
    """Dense points one exchange round adds: the worst one; with several TMDs (whose tolerance
    corners the optimisation carries only in part, see ``scenario_corners``) also the worst point
    of every other corner above the sampled worst case, at most 3 n_tmd + 1 in all."""
    if n_tmd <= 1:
        return np.array([v.dense_index])
    g, fac = v.dense_growth, v.dense.tolerance_factors
    picked: list[int] = []
    seen: list[np.ndarray] = []
    for i in np.argsort(-g, kind="stable"):
        if g[i] <= v.scenario_worst_growth_rate or len(picked) > 3 * n_tmd:
            break
        if not any(np.array_equal(fac[i], f) for f in seen):
            picked.append(int(i))
            seen.append(fac[i])
    return np.array(picked or [v.dense_index])


def solver_ok(sol: NLPSolution) -> bool:
    """Only IPOPT's own success statuses count: a point where IPOPT stopped for another reason
    (iteration limit, restoration failure, invalid number) is reported, never ``verified``."""
    return bool(sol.success)


def converged(v: Verification, spec: DesignSpec) -> bool:
    tol = max(spec.verification.exchange_tolerance_per_s, spec.verification.exchange_tolerance_relative * abs(v.scenario_worst_growth_rate))
    return v.gap <= tol


def _growth_on(s: Setup, sol: NLPSolution, scen: ScenarioSet, clock: "Clock") -> np.ndarray:
    """LAPACK growth of ``sol`` on ``scen``: the solve's own where it checked that set, else computed."""
    g = sol.scenario_growth
    return g if g is not None and len(g) == len(scen) else clock.lapack(s.ev.growth, sol.x, scen)[0]


@dataclass
class Clock:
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

    def __init__(self, s: Setup, sol: NLPSolution, clock: Clock) -> None:
        self.s, self.sol, self.clock = s, sol, clock
        self.scenario_growth = _growth_on(s, sol, s.scenarios, clock)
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
            self._v = self.clock.lapack(self.s.verify, self.sol.x, self.s.scenarios, self.scenario_growth, self._v)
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


def optimise(s: Setup, objective: str, x_starts: np.ndarray, options: RunOptions, clock: Clock,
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
    # a witness stops at the first feasible start, so its starts run one after the other
    solved = None if witness else solve_starts(s, objective, x_starts, margin)
    for k, x0 in progress(enumerate(x_starts), f"multi-start {objective}", options, total=len(x_starts)):
        sol = solved[k] if solved else s.problem.solve(s.scenarios, objective, x0, margin_per_s=margin)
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
        if witness and c.scenario_worst <= limit and solver_ok(sol) and c.full_check().worst_case_growth_rate <= limit:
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
    g_scen = best.scenario_growth  # LAPACK growth of sol on scen, for every check of sol
    screened = True  # the winner's check is a screening at least
    while True:
        # Stopping needs an upper bound of the dense worst case: a screening only proves a gap.
        capped = rounds >= spec.verification.max_exchange_rounds or (witness and v.worst_case_growth_rate <= limit)
        stop = capped or converged(v, spec)
        if stop and not v.complete:
            # Probes that show no gap are followed by a screening (about an eighth of the dense
            # grid) before the full check: the gap an exchange round needs is usually found there.
            # The full check after a screening of the same design reuses the screened points.
            if screened or capped:
                v = clock.lapack(s.verify, sol.x, scen, g_scen, v)
            else:
                v = clock.lapack(s.screen, sol.x, scen, g_scen)
            screened = True
            continue
        if stop:
            break
        i = exchange_points(v, s.space.n_tmd)
        add = point_scenarios(s.host, v.dense.axis_names, v.dense.uncertain[i], v.dense.tolerance_factors[i])
        if not v.complete:
            # a screening's worst points lie on its coarse grid: each moves to the worst within a
            # screening stride first, as the full check's refinement does (exact LAPACK values)
            add = refine_points(s.ev, sol.x, add, v.dense_growth[i], s.axes, s.screen_halfwidth)[0]
        scen = scen.concat(add)
        rounds += 1
        sol = s.problem.solve(scen, objective, sol.x, margin_per_s=margin, warm=sol)
        clock.ipopt += sol.time_s
        g_scen = _growth_on(s, sol, scen, clock)
        # The worst case usually moves to a neighbour of the last one: probe the last check's worst
        # points first; a gap there already justifies the next exchange, else (loop top) check in full.
        top = np.argsort(v.dense_growth)[-PROBE_POINTS_EXCHANGE:]
        v = clock.lapack(check_points, s.ev, sol.x, scen, v.dense.subset(top), g_scen)
        screened = False
        status(f"  exchange {rounds}: added {len(add)} point(s), worst {add.where(0)}, {sol.status}, "
               f"gap at the probed points {v.gap:.2e} 1/s", options)
    return sol, v, scen, rounds, log
