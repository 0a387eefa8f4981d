"""The band formulation of the min-max spectral abscissa: a small NLP whatever the host's size.

    min z   s.t.   Re lambda_k(x, s) <= sigma_scale z   for every band slot k of every scenario s

(``min_mass``: min mass(x) with z <= -margin / sigma_scale). The unknowns are the free design
variables (unit box) and z; the constraints are the band eigenvalues of :mod:`.eigen_band`
(the ``band_size`` eigenvalues with the largest real parts per scenario, refreshed at every
evaluation), evaluated by LAPACK with exact first derivatives from left and right eigenvectors.
IPOPT solves it through a CasADi ``Callback`` with a Jacobian and a limited-memory (L-BFGS)
Hessian: the NLP has n_free + 1 unknowns and S x band_size constraints, independent of the host.

Non-smoothness, on purpose:

* crossing eigenvalues: every band eigenvalue carries its own constraint, so where two cross
  (a kink of the spectral abscissa) both are constraints with their own smooth gradient; the rows
  are ordered by real part, so at a crossing two rows exchange their functions, never a value;
* coalescing pairs (a nearly defective pair, where the derivatives of the members blow up like
  1 / separation): two band eigenvalues closer than ``cluster_gap`` x omega_ref are one cluster,
  described by its mean m and q = ((l_a - l_b) / 2)^2, both smooth through the coalescence. Both
  members have Re <= t iff h = t - Re m >= 0 and 4 h^2 (h^2 - Re q) - (Im q)^2 >= 0 (the Hurwitz
  condition of the shifted pair), two smooth constraints in place of the two members' rows.
"""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from .eigen_band import band, pair_invariants
from .formulation import OBJECTIVES, SUCCESS, FormulationOptions, NLPSolution
from .scenarios import DESIGN_VARIABLES, ScenarioSet
from .verify import Evaluator


class _BandModel:
    """Constraint values and Jacobian in (u, z) for one scenario set, cached by u."""

    def __init__(self, problem: BandProblem, scen: ScenarioSet) -> None:
        self.p, self.scen = problem, scen
        self._key: bytes | None = None
        self._band = None
        self.evaluations = 0

    def _at(self, u: np.ndarray):
        key = np.asarray(u, dtype=float).tobytes()
        if key != self._key:
            self._band = band(self.p.ev, self.p.from_unit(u), self.scen, self.p.band_size, self.p.cluster_gap)
            self._key = key
            self.evaluations += 1
        return self._band

    def rows(self, w: np.ndarray, jacobian: bool):
        """(g, dg/dw) with g <= 0 feasible; w = [u, z]."""
        p = self.p
        nu = p.free.size
        u, z = w[:nu], float(w[nu])
        b = self._at(u)
        sig = p.options.sigma_scale_per_s
        span = p.span
        lam, dlam = b.eigenvalues, b.derivatives[:, :, p.free] * span  # per unit of u
        S, K = lam.shape
        g = lam.real / sig - z
        J = np.zeros((S, K, nu + 1))
        J[:, :, :nu] = dlam.real / sig
        J[:, :, nu] = -1.0
        for s, a in zip(*np.nonzero(b.partner > np.arange(K)[None, :])):
            self._cluster(g, J, s, a, b.partner[s, a], lam, dlam, z, sig, nu)
        return g.ravel(), (J.reshape(S * K, nu + 1) if jacobian else None)

    @staticmethod
    def _cluster(g, J, s, a, c, lam, dlam, z, sig, nu) -> None:
        """Rows a, c of scenario s: the pair's Hurwitz conditions (see the module docstring)."""
        m, q, dm, dq = pair_invariants(lam[s, a], lam[s, c], dlam[s, a], dlam[s, c])
        eta, xi, dxi = z - m.real / sig, q / sig**2, dq / sig**2
        deta = -dm.real / sig
        F = 4 * eta**2 * (eta**2 - xi.real) - xi.imag**2
        dF_deta = 16 * eta**3 - 8 * eta * xi.real
        g[s, a], g[s, c] = -eta, -F
        J[s, a, :nu], J[s, a, nu] = -deta, -1.0
        J[s, c, :nu] = -(dF_deta * deta - 4 * eta**2 * dxi.real - 2 * xi.imag * dxi.imag)
        J[s, c, nu] = -dF_deta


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
                 band_size: int | None = None, cluster_gap: float = 2e-3) -> None:
        self.ev, self.options, self.space = ev, options, ev.space
        n_upper = ev.host.n_dof + ev.space.n_tmd
        self.band_size = min(n_upper, band_size or ev.space.n_tmd + 2)
        self.cluster_gap = cluster_gap
        self.free = np.flatnonzero(self.space.free)
        self.lo, self.span = self.space.lower[self.free], (self.space.upper - self.space.lower)[self.free]

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        return (np.asarray(x, dtype=float)[self.free] - self.lo) / self.span

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        x = self.space.lower.copy()
        x[self.free] = self.lo + self.span * np.clip(u, 0.0, 1.0)
        return x

    def _objective(self, W: ca.MX, objective: str) -> ca.MX:
        """Same objectives and tie-break as the factor form (see FormulationOptions)."""
        nu, reg = self.free.size, self.options.regularisation
        U, Z = W[:nu], W[nu]
        kinds = [DESIGN_VARIABLES[i % 3] for i in self.free]
        if objective == "min_max_growth":
            tie = [U[k] for k, kind in enumerate(kinds) if kind in ("mass_ratio", "damping_ratio")]
            return Z + reg * (ca.sum1(ca.vertcat(*tie)) if tie else 0)
        xs = [ca.MX(float(v)) for v in self.space.lower]
        for k, i in enumerate(self.free):
            xs[i] = self.lo[k] + self.span[k] * U[k]
        mass_idx = self.space.kind_index("mass_ratio")
        mass = sum(xs[i] for i in mass_idx)
        return mass / float(np.sum(self.space.upper[mass_idx])) + reg * Z

    def _solver(self, model: _BandModel, objective: str, n_g: int):
        nu = self.free.size
        W = ca.MX.sym("w", nu + 1)
        g = _Constraints(model, nu + 1, n_g)
        o = self.options
        opts = {"print_time": False, "ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": o.max_iter, "tol": o.tol, "acceptable_tol": o.acceptable_tol,
            "constr_viol_tol": o.feasibility_tol, "hessian_approximation": "limited-memory",
            "mu_strategy": o.mu_strategy}}
        return ca.nlpsol("tmd_band", "ipopt", {"x": W, "f": self._objective(W, objective), "g": g(W)}, opts), g

    def solve(self, scen: ScenarioSet, objective: str, x0: np.ndarray, margin_per_s: float = 0.0,
              warm: NLPSolution | None = None) -> NLPSolution:
        """One IPOPT solve on ``scen`` from design ``x0`` (``warm``: start from its epigraph value)."""
        if objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
        sig = self.options.sigma_scale_per_s
        x0 = self.space.clip(x0)
        model = _BandModel(self, scen)
        u0 = self.to_unit(x0)
        z0 = float(model._at(u0).spectral_abscissa.max()) / sig + 1e-3
        if warm is not None:
            z0 = max(z0, warm.z)
        z_hi = -margin_per_s / sig if objective == "min_mass" else np.inf
        z0 = min(z0, z_hi)
        n_g = len(scen) * self.band_size
        solver, _keep = self._solver(model, objective, n_g)
        t0 = time.perf_counter()
        sol = solver(x0=np.concatenate([u0, [z0]]), lbx=np.concatenate([np.zeros(u0.size), [-np.inf]]),
                     ubx=np.concatenate([np.ones(u0.size), [z_hi]]), lbg=-np.inf, ubg=0.0)
        elapsed = time.perf_counter() - t0
        st = solver.stats()
        wv = np.array(sol["x"]).ravel()
        gv = model.rows(wv, False)[0]
        status = str(st.get("return_status", "unknown"))
        viol = float(max(np.max(gv, initial=0.0), wv[-1] - z_hi if np.isfinite(z_hi) else 0.0, 0.0))
        return NLPSolution(x=self.from_unit(wv[:-1]), z=float(wv[-1]), growth_bound_per_s=float(wv[-1]) * sig,
                           status=status, success=status in SUCCESS, iterations=int(st.get("iter_count", -1)),
                           time_s=elapsed, constraint_violation=viol, objective=float(sol["f"]),
                           n_scenarios=len(scen), w=wv)
