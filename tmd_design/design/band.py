"""The band formulation of the min-max spectral abscissa: a small NLP whatever the host's size.

    min z   s.t.   Re lambda_k(x, s) <= sigma_scale z   for every band slot k of every scenario s

(``min_mass``: min mass(x) with z <= -margin / sigma_scale). The unknowns are the free design
variables (unit box) and z; the constraints are the band eigenvalues of :mod:`.eigen_band`
(the ``band_size`` eigenvalues with the largest real parts per scenario, refreshed at every
evaluation) with exact first derivatives. They are seeded by LAPACK and followed between seeds
through the host's receptance (:mod:`.receptance`: Newton on a n_tmd x n_tmd determinant, O(n) per
eigenvalue where a LAPACK eigendecomposition is O(n^3); 170x cheaper per evaluation on a 64-DOF
host); ``tracking=False`` takes every band from LAPACK (:mod:`.eigen_band`, left and right
eigenvectors). Every answer is checked with LAPACK eigenvalues of every scenario.
IPOPT solves it through a CasADi ``Callback`` with a Jacobian and a limited-memory (L-BFGS)
Hessian: the NLP has n_free + 1 unknowns and S x band_size constraints, independent of the host.

Non-smoothness, on purpose:

* crossing eigenvalues: every band eigenvalue carries its own constraint, so where two cross
  (a kink of the spectral abscissa) both are constraints with their own smooth gradient; the rows
  are ordered by real part, so at a crossing two rows exchange their functions, never a value;
* coalescing pairs: where two band eigenvalues merge (a nearly defective pair, whose members'
  derivatives blow up like 1 / separation) the feasible set of the epigraph has a cusp and IPOPT
  stalls (measured: 500 iterations, 6 % short of the optimum, on a TMD whose optimum is the
  exceptional point). A solve that did not succeed, or that ends with two active band eigenvalues
  closer than ``cluster_gap`` x omega_ref, is therefore polished by the lifted band formulation
  (:mod:`.lifted_band`: the band polynomial matched by lifted quadratic factors, regular at a
  coalescence) on its near-active scenarios, from its answer; the better of the two by LAPACK on
  every scenario is returned.
"""

from __future__ import annotations

import time
from dataclasses import replace

import casadi as ca
import numpy as np

from .eigen_band import band, band_eigenvalues, clusters
from .formulation import OBJECTIVES, SUCCESS, FormulationOptions, NLPSolution
from .lifted_band import LiftedBandProblem
from .receptance import BandTracker, PoleCache
from .scenarios import ScenarioSet
from .unitbox import UnitBox
from .verify import Evaluator

POLISH_SCENARIOS = 16  # most scenarios the lifted polish carries
# A band solve that has not converged by then is stalling at a coalescence (measured: the band
# NLP converges in 15-65 iterations elsewhere): the lifted polish takes over.
BAND_MAX_ITER = 150
# The start is feasible with z just above the worst band eigenvalue: a large first barrier (IPOPT's
# adaptive rule) pushes z up by the sum of every slot's barrier gradient before it comes down
# (measured, 3 TMDs: z from -0.19 to +0.84 over 75 iterations, 150 iterations unfinished); a
# small monotone one stays near it (the same solve converged in 85 iterations).
BAND_MU_INIT = 1e-3
ACTIVE_ROUNDS = 12  # scenario exchanges inside one solve before it carries every scenario
ACTIVE_MAX_FIRST = 64  # most scenarios in the first subset
# A round after the first starts from the last round's answer and multipliers (the added
# scenarios' at zero), with a small barrier: cold, each round took about as many iterations as the
# first (measured, 8-DOF chain with 3 TMDs: 48-128 per round, 320-689 per start); warm, 15-35
# after the first round, 153-339 per start, and the starts that stalled converged.
WARM_OPTIONS = {"warm_start_init_point": "yes", "warm_start_bound_push": 1e-9, "warm_start_mult_bound_push": 1e-9,
                "warm_start_slack_bound_push": 1e-9, "mu_init": 1e-6}
# The active set's intermediate checks track every scenario instead of a LAPACK pass from this
# state-matrix size on. Measured, three starts in one process: 64-DOF chain (130x130) 3.1-3.4 s
# against 4.3-4.4 s (3 passes of 105 scenarios became 2); 32 DOFs (66x66) 0.77-0.86 s against
# 0.92 s; below, LAPACK is cheaper than following a long step: 16 DOFs (34x34) 1.22-1.28 s against
# 1.06-1.09 s, and with 3 TMDs (20 DOFs, 46x46) the first follow from the start lost every scenario.
FOLLOW_MIN_STATE_SIZE = 60
ACTIVE_TOLERANCE_PER_S = 1e-6  # an inactive scenario this far above the bound joins the set
ACTIVE_WINDOW = 1.0  # first set: the scenarios within this many sigma_scale of the worst at x0
# (measured on the 64-DOF chain: 0.1 let 47-92 of 105 scenarios join over the rounds, slower)


class _BandModel:
    """Constraint values and Jacobian in (u, z) for one scenario set, cached by u."""

    def __init__(self, problem: BandProblem, scen: ScenarioSet, spectra=None, tracker: BandTracker | None = None) -> None:
        self.p, self.scen = problem, scen
        self._key: bytes | None = None
        self._band = None
        self.evaluations = 0
        if tracker is None and problem.tracking:
            tracker = BandTracker(problem.ev, scen, problem.band_size, problem.cluster_gap, problem.poles.poles(scen),
                                  spectra)
        self.tracker = tracker

    def _at(self, u: np.ndarray):
        key = np.asarray(u, dtype=float).tobytes()
        if key != self._key:
            x = self.p.from_unit(u)
            self._band = (self.tracker.band(x) if self.tracker is not None
                          else band(self.p.ev, x, self.scen, self.p.band_size, self.p.cluster_gap))
            self._key = key
            self.evaluations += 1
        return self._band

    def rows(self, w: np.ndarray, jacobian: bool):
        """(g, dg/dw) with g <= 0 feasible; w = [u, z]: g = Re lambda / sigma_scale - z per slot."""
        p = self.p
        nu = p.free.size
        b = self._at(w[:nu])
        sig = p.options.sigma_scale_per_s
        lam = b.eigenvalues
        S, K = lam.shape
        g = lam.real / sig - float(w[nu])
        if not jacobian:
            return g.ravel(), None
        J = np.zeros((S, K, nu + 1))
        J[:, :, :nu] = (b.derivatives[:, :, p.free] * p.span).real / sig
        J[:, :, nu] = -1.0
        return g.ravel(), J.reshape(S * K, nu + 1)


class _Constraints(ca.Callback):
    """g(w) for IPOPT; its Jacobian is :class:`_Jacobian` (same cache)."""

    def __init__(self, model: _BandModel, n_w: int, n_g: int) -> None:
        ca.Callback.__init__(self)
        self.model, self.n_w, self.n_g = model, n_w, n_g
        self.construct("band_g", {})

    def get_n_in(self) -> int:
        return 1

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.n_w, 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(self.n_g, 1)

    def eval(self, arg):
        return [ca.DM(self.model.rows(np.array(arg[0]).ravel(), False)[0])]

    def has_jacobian(self) -> bool:
        return True

    def get_jacobian(self, name, inames, onames, opts):
        self._jac = _Jacobian(name, self.model, self.n_w, self.n_g, opts)
        return self._jac


class _Jacobian(ca.Callback):
    def __init__(self, name: str, model: _BandModel, n_w: int, n_g: int, opts) -> None:
        ca.Callback.__init__(self)
        self.model, self.n_w, self.n_g = model, n_w, n_g
        self.construct(name, opts)

    def get_n_in(self) -> int:
        return 2  # w and the nominal output

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.n_w, 1) if i == 0 else ca.Sparsity.dense(self.n_g, 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(self.n_g, self.n_w)

    def eval(self, arg):
        return [ca.DM(self.model.rows(np.array(arg[0]).ravel(), True)[1])]


class BandProblem:
    """The band NLP (same interface as :class:`~.formulation.EpigraphProblem`)."""

    def __init__(self, ev: Evaluator, options: FormulationOptions = FormulationOptions(),
                 band_size: int | None = None, cluster_gap: float = 2e-3, tracking: bool = True) -> None:
        self.ev, self.options, self.space = ev, options, ev.space
        # tracking: band eigenvalues followed through the host's receptance (:mod:`.receptance`)
        # between LAPACK seeds, instead of one LAPACK eigendecomposition per scenario and evaluation
        self.tracking = tracking
        self.poles = PoleCache(ev)
        n_upper = ev.host.n_dof + ev.space.n_tmd
        self.band_size = min(n_upper, band_size or ev.space.n_tmd + 2)
        self.cluster_gap = cluster_gap
        self.box = UnitBox(self.space)
        self.free, self.span = self.box.free, self.box.span
        self.to_unit, self.from_unit = self.box.to_unit, self.box.from_unit

    def prepare(self, scen: ScenarioSet) -> None:
        """Decompose the hosts of ``scen`` now (tracking only): solves forked afterwards inherit
        them instead of each decomposing the same hosts again."""
        if self.tracking:
            self.poles.poles(scen)

    def _solver(self, model: _BandModel, objective: str, n_g: int, warm_start: bool = False):
        nu = self.free.size
        W = ca.MX.sym("w", nu + 1)
        g = _Constraints(model, nu + 1, n_g)
        o = self.options
        opts = {"print_time": False, "ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": min(o.max_iter, BAND_MAX_ITER), "tol": o.tol,
            "acceptable_tol": o.acceptable_tol, "constr_viol_tol": o.feasibility_tol,
            "hessian_approximation": "limited-memory", "mu_strategy": "monotone", "mu_init": BAND_MU_INIT}}
        if warm_start:
            opts["ipopt"].update(WARM_OPTIONS)
        return ca.nlpsol("tmd_band", "ipopt", {"x": W, "f": self.box.objective(W[:nu], W[nu], objective, o.regularisation), "g": g(W)}, opts), g

    def solve(self, scen: ScenarioSet, objective: str, x0: np.ndarray, margin_per_s: float = 0.0,
              warm: NLPSolution | None = None) -> NLPSolution:
        """The band solve on the active scenarios (see :meth:`solve_active`), polished by the
        lifted band where it stalled or ends at a coalescence."""
        first, lam = self._solve_active(scen, objective, x0, margin_per_s, warm)
        g = lam.real.max(axis=1)
        first = replace(first, scenario_growth=g)
        active = self._near_active(g)
        if first.success and not self._coalescing(lam[active]):
            return first
        # After a stalled band solve the polish gets the band's iteration cap, not IPOPT's full one:
        # every long polish measured after a stall ended no better than the stall (500 iterations
        # and 44 s on the 20-DOF chain with 3 TMDs, 284 and 13 s on the 20k FE disc), while those
        # that help converge in a few (6 on the shipped FE disc).
        opts = self.options if first.success else replace(self.options,
                                                          max_iter=min(self.options.max_iter, BAND_MAX_ITER))
        lifted = LiftedBandProblem(self.ev, opts, self.band_size)
        polished = lifted.solve(scen.subset(active), objective, first.x, margin_per_s, warm=first)
        return self._better(scen, objective, margin_per_s, first, polished)

    def solve_active(self, scen: ScenarioSet, objective: str, x0: np.ndarray, margin_per_s: float = 0.0,
                     warm: NLPSolution | None = None) -> NLPSolution:
        """Band solves on a growing subset of the scenarios until none outside it exceeds the bound.

        Each band evaluation costs one eigendecomposition per scenario it carries, and a min-max
        optimum over n free variables binds generically at most n + 1 of them. The subset starts
        with the ``2 (n + 1)`` worst scenarios at ``x0`` (and every one within ``ACTIVE_WINDOW``
        sigma_scale of the worst, up to ``ACTIVE_MAX_FIRST``); after each solve LAPACK eigenvalues
        (no vectors) of every scenario add the ``2 (n + 1)`` worst of those above the solve's
        bound, and the solve continues warm from its answer. With tracked bands (``tracking``) the
        same LAPACK check also catches an active scenario whose spectral abscissa the tracker did
        not follow: that solve is repeated, re-seeded at its answer. On a large host
        (``FOLLOW_MIN_STATE_SIZE``) a tracker of every scenario checks first: the scenarios it
        finds above the bound join without a LAPACK pass (tracked roots are eigenvalues), and
        LAPACK runs only on a round the tracker finds complete, to accept it or to catch what the
        tracker missed; so every answer returned has passed LAPACK on every scenario. The answer satisfies the
        epigraph on every scenario (to ``ACTIVE_TOLERANCE_PER_S``); after ``ACTIVE_ROUNDS`` rounds
        the last solve carries them all. Every round after the first starts IPOPT from the last
        round's answer and multipliers (``WARM_OPTIONS``); so does the first, with the scenarios
        ``warm`` carried, when ``warm`` is a band answer on the first scenarios of ``scen`` (the
        exchange loop appends scenarios and re-solves).
        """
        return self._solve_active(scen, objective, x0, margin_per_s, warm)[0]

    def _solve_active(self, scen, objective, x0, margin_per_s, warm) -> tuple[NLPSolution, np.ndarray]:
        """:meth:`solve_active`, and the LAPACK eigenvalues of every scenario at its answer."""
        x0 = self.space.clip(x0)
        lam = self.ev.spectra(x0, scen)  # the active set's pick, and the tracker's first seeds
        g = lam.real.max(axis=1)
        step = 2 * (self.free.size + 1)
        order = np.argsort(-g, kind="stable")
        near = order[g[order] >= g[order[0]] - ACTIVE_WINDOW * self.options.sigma_scale_per_s]
        active = np.sort(order[: max(step, min(near.size, ACTIVE_MAX_FIRST))])
        iterations, elapsed = 0, 0.0
        last = None  # (active set, solution) of the last round, for the next one's warm start
        if _carries(warm, len(scen), self.band_size):
            # a re-solve on a superset of warm's scenarios (the exchange loop appends): its active
            # scenarios join, with their multipliers
            active, last = np.union1d(active, warm.active), (warm.active, warm)
        follow = self._follower(scen, x0, lam)
        seeded = None  # the next round's scenarios, tracked to its start
        for round_ in range(ACTIVE_ROUNDS + 1):
            if round_ == ACTIVE_ROUNDS:
                active = np.arange(len(scen))
                seeded = None if seeded is None else follow.subset(active)
            carried = None if last is None else carry_multipliers(*last, active, self.band_size)
            sol = self.solve_band(scen.subset(active), objective, x0, margin_per_s, warm,
                                  None if seeded is not None else (x0, lam[active]), multipliers=carried,
                                  tracker=seeded)
            iterations, elapsed = iterations + sol.iterations, elapsed + sol.time_s
            bound = sol.growth_bound_per_s + ACTIVE_TOLERANCE_PER_S
            if follow is not None and round_ < ACTIVE_ROUNDS:
                # Tracked roots are eigenvalues, so a tracked scenario above the bound is above it:
                # it joins without a LAPACK pass. Only a round the tracker finds complete pays for
                # LAPACK on every scenario, which accepts it or finds what the tracker missed.
                lost = follow.lapack_scenarios
                g_tracked = follow.band(sol.x).spectral_abscissa
                above = np.setdiff1d(np.flatnonzero(g_tracked > bound), active)
                if follow.lapack_scenarios - lost > len(scen) // 2:
                    follow = None  # steps too long to follow: LAPACK passes are cheaper from here
                elif above.size:
                    above = above[np.argsort(-g_tracked[above], kind="stable")[:step]]
                    last = (active, sol)
                    active, x0, warm = np.union1d(active, above), sol.x, sol
                    seeded = follow.subset(active)
                    continue
            lam = self.ev.spectra(sol.x, scen)
            g = lam.real.max(axis=1)
            above = np.flatnonzero(g > bound)
            if not self.tracking:  # LAPACK bands: an active scenario is never missed
                above = np.setdiff1d(above, active)
            if above.size == 0 or round_ == ACTIVE_ROUNDS:
                break
            # An active scenario above the bound is an eigenvalue the tracker did not follow: the
            # next solve re-seeds it by LAPACK at this answer, and so does the follower.
            above = above[np.argsort(-g[above], kind="stable")[:step]]
            last = (active, sol)
            active, x0, warm = np.union1d(active, above), sol.x, sol
            if follow is not None:
                follow = self._follower(scen, x0, lam)
        return replace(sol, iterations=iterations, time_s=elapsed, n_scenarios=len(scen), active=active), lam

    def _follower(self, scen: ScenarioSet, x: np.ndarray, lam: np.ndarray) -> BandTracker | None:
        """A tracker of every scenario seeded by their LAPACK eigenvalues ``lam`` at ``x``, for the
        active set's intermediate checks (None without tracking, or where a host's pole sum is not
        trusted: there the tracker would take LAPACK's band with eigenvectors, dearer than the check)."""
        if not self.tracking or 2 * (self.ev.host.n_dof + self.space.n_tmd) < FOLLOW_MIN_STATE_SIZE:
            return None
        poles = self.poles.poles(scen)
        if not poles.reliable.all():
            return None
        follow = BandTracker(self.ev, scen, self.band_size, self.cluster_gap, poles, (x, lam))
        follow.band(x)
        return follow

    def _near_active(self, g: np.ndarray, count: int = POLISH_SCENARIOS) -> np.ndarray:
        """The scenarios whose spectral abscissa ``g`` is within ``sigma_scale`` of the worst."""
        order = np.argsort(-g)[:count]
        return np.sort(order[g[order] >= g[order[0]] - self.options.sigma_scale_per_s])

    def _coalescing(self, lam: np.ndarray) -> bool:
        """Whether one of the two top band slots of LAPACK eigenvalues ``lam`` (scenarios x all)
        has a cluster partner (:func:`.eigen_band.clusters`)."""
        lb = band_eigenvalues(lam, self.ev.host.n_dof + self.space.n_tmd, self.band_size)
        return bool(np.any(clusters(lb, self.cluster_gap * self.space.omega_ref_rad_per_s)[:, :2] >= 0))

    def _better(self, scen, objective, margin_per_s, a: NLPSolution, b: NLPSolution) -> NLPSolution:
        """Of two solutions, the better by LAPACK on every scenario (min_mass: feasible, then lighter);
        iterations and time add up, since both were spent."""
        ga, gb = a.scenario_growth, self.ev.growth(b.x, scen)[0]
        wa, wb = float(ga.max()), float(gb.max())
        b = replace(b, scenario_growth=gb)
        if objective == "min_max_growth":
            pick = b if wb < wa - 1e-9 else a
        else:
            ok = [w <= -margin_per_s + 1e-9 for w in (wa, wb)]
            mass = self.space.kind_index("mass_ratio")
            pick = b if (ok[1] and (not ok[0] or b.x[mass].sum() < a.x[mass].sum() - 1e-12)) else a
        return replace(pick, iterations=a.iterations + b.iterations, time_s=a.time_s + b.time_s,
                       n_scenarios=len(scen))

    def solve_band(self, scen: ScenarioSet, objective: str, x0: np.ndarray, margin_per_s: float = 0.0,
                   warm: NLPSolution | None = None, spectra=None, multipliers=None,
                   tracker: BandTracker | None = None) -> NLPSolution:
        """One IPOPT solve of the band NLP on ``scen`` from design ``x0`` (``warm``: its epigraph
        value; ``spectra``: (x0, LAPACK eigenvalues on ``scen``), when already computed;
        ``multipliers``: (lam_x, lam_g) to warm-start IPOPT from, see :func:`carry_multipliers`;
        ``tracker``: a tracker of ``scen`` holding its band at x0, instead of seeds)."""
        if objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
        sig = self.options.sigma_scale_per_s
        x0 = self.space.clip(x0)
        model = _BandModel(self, scen, spectra, tracker)
        u0 = self.to_unit(x0)
        z0 = float(model._at(u0).spectral_abscissa.max()) / sig + 1e-3
        if warm is not None:
            z0 = max(z0, warm.z)
        z_hi = -margin_per_s / sig if objective == "min_mass" else np.inf
        z0 = min(z0, z_hi)
        n_g = len(scen) * self.band_size
        solver, _keep = self._solver(model, objective, n_g, multipliers is not None)
        t0 = time.perf_counter()
        extra = {} if multipliers is None else {"lam_x0": multipliers[0], "lam_g0": multipliers[1]}
        sol = solver(x0=np.concatenate([u0, [z0]]), lbx=np.concatenate([np.zeros(u0.size), [-np.inf]]),
                     ubx=np.concatenate([np.ones(u0.size), [z_hi]]), lbg=-np.inf, ubg=0.0, **extra)
        elapsed = time.perf_counter() - t0
        st = solver.stats()
        wv = np.array(sol["x"]).ravel()
        gv = model.rows(wv, False)[0]
        status = str(st.get("return_status", "unknown"))
        viol = float(max(np.max(gv, initial=0.0), wv[-1] - z_hi if np.isfinite(z_hi) else 0.0, 0.0))
        return NLPSolution(x=self.from_unit(wv[:-1]), z=float(wv[-1]), growth_bound_per_s=float(wv[-1]) * sig,
                           status=status, success=status in SUCCESS, iterations=int(st.get("iter_count", -1)),
                           time_s=elapsed, constraint_violation=viol, objective=float(sol["f"]),
                           n_scenarios=len(scen), w=wv,
                           multipliers=(np.array(sol["lam_x"]).ravel(), np.array(sol["lam_g"]).ravel()))


def carry_multipliers(active: np.ndarray, sol: NLPSolution, grown: np.ndarray,
                      band_size: int) -> tuple[np.ndarray, np.ndarray] | None:
    """``sol``'s IPOPT multipliers (on the sorted scenario subset ``active``) laid out for the
    sorted superset ``grown``: each scenario's band rows keep theirs, the added ones start at
    zero. None if ``sol`` kept none."""
    if sol.multipliers is None:
        return None
    lam_x, lam_g = sol.multipliers
    out = np.zeros((grown.size, band_size))
    out[np.searchsorted(grown, active)] = lam_g.reshape(active.size, band_size)
    return lam_x, out.ravel()


def _carries(warm: NLPSolution | None, n_scenarios: int, band_size: int) -> bool:
    """Whether ``warm`` holds band multipliers for scenarios of a set of ``n_scenarios``."""
    return (warm is not None and warm.active is not None and warm.multipliers is not None
            and warm.active.size > 0 and int(warm.active.max()) < n_scenarios
            and warm.multipliers[1].size == warm.active.size * band_size)
