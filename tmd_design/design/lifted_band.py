"""The band formulation with lifted quadratic factors: smooth through coalescing eigenvalues.

Per scenario s, the band's K eigenvalues (upper half plane, largest real parts; a real eigenvalue
r counts as the double root of (l - r)^2) are the roots of the real monic band polynomial

    P_s(l) = prod_k (l^2 + b_k l + c_k),    b_k = -2 Re l_k,  c_k = |l_k|^2   (l = lambda / w_ref),

whose 2K coefficients a_s(x) are symmetric functions of the band: smooth in the design even where
two band eigenvalues coalesce (there the eigenvalues themselves have infinite derivatives, their
symmetric functions do not). As in the factor form (:mod:`.formulation`), a_s is matched by a
product of lifted quadratic factors whose shifted coefficients (B_k, C_k) are unknowns with the
bounds B_k, C_k >= 0 (every band root has Re <= t), so the NLP is regular at a coalescence
where the epigraph on eigenvalues is not (its feasible set has a cusp there).

Unlike the factor form, a_s comes from LAPACK (the band only: K = n_TMD + 2 factors whatever the
host's size) with derivatives from the eigenvalue derivatives of :mod:`.eigen_band`, through a
CasADi ``Callback``; IPOPT uses a limited-memory Hessian. The factor unknowns may be in any order
(the product is symmetric), so a reordering of the band between evaluations changes nothing.
"""

from __future__ import annotations

import time

import casadi as ca
import numpy as np

from .eigen_band import band
from .formulation import OBJECTIVES, SUCCESS, FormulationOptions, NLPSolution, _product_coefficients, from_shifted, to_shifted
from .scenarios import ScenarioSet
from .unitbox import UnitBox
from .verify import Evaluator


def _poly(b: np.ndarray, c: np.ndarray) -> np.ndarray:
    """Ascending coefficients (..., 2K + 1) of prod_k (l^2 + b_k l + c_k) over the last axis."""
    out = np.ones(b.shape[:-1] + (1,))
    for k in range(b.shape[-1]):
        new = np.zeros(out.shape[:-1] + (out.shape[-1] + 2,))
        new[..., :-2] += c[..., k, None] * out
        new[..., 1:-1] += b[..., k, None] * out
        new[..., 2:] += out
        out = new
    return out


def band_coefficients(lam: np.ndarray, dlam: np.ndarray, w: float) -> tuple[np.ndarray, np.ndarray]:
    """(a, da): the 2K lower coefficients (S, 2K) of the band polynomial in l = lambda / w and their
    derivatives (S, 2K, n) from the band eigenvalues (S, K) [1/s] and derivatives (S, K, n)."""
    lh, dh = lam / w, dlam / w
    b, c = -2.0 * lh.real, np.abs(lh) ** 2
    db, dc = -2.0 * dh.real, 2.0 * (np.conj(lh)[..., None] * dh).real
    S, K = b.shape
    a = _poly(b, c)[:, : 2 * K]
    da = np.zeros((S, 2 * K, dh.shape[-1]))
    for k in range(K):
        rest = _poly(np.delete(b, k, axis=1), np.delete(c, k, axis=1))  # (S, 2K - 1)
        d_c = np.concatenate([rest, np.zeros((S, 1))], axis=1)[:, : 2 * K]
        d_b = np.concatenate([np.zeros((S, 1)), rest], axis=1)[:, : 2 * K]
        da += d_c[:, :, None] * dc[:, None, k, :] + d_b[:, :, None] * db[:, None, k, :]
    return a, da


class _Coefficients:
    """a_s(u) for all scenarios and its Jacobian, cached by u."""

    def __init__(self, problem: LiftedBandProblem, scen: ScenarioSet) -> None:
        self.p, self.scen = problem, scen
        self._key, self._val = None, None

    def at(self, u: np.ndarray):
        key = np.asarray(u, dtype=float).tobytes()
        if key != self._key:
            p = self.p
            bd = band(p.ev, p.from_unit(u), self.scen, p.band_size, cluster_gap=0.0)
            dl = bd.derivatives[:, :, p.free] * p.span
            a, da = band_coefficients(bd.eigenvalues, dl, p.space.omega_ref_rad_per_s)
            self._key, self._val = key, (a.ravel(), da.reshape(-1, p.free.size), bd)
        return self._val


class _A(ca.Callback):
    def __init__(self, coef: _Coefficients, n_u: int, n_a: int) -> None:
        ca.Callback.__init__(self)
        self.coef, self.n_u, self.n_a = coef, n_u, n_a
        self.construct("band_coefficients", {})

    def get_n_in(self) -> int:
        return 1

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.n_u, 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(self.n_a, 1)

    def eval(self, arg):
        return [ca.DM(self.coef.at(np.array(arg[0]).ravel())[0])]

    def has_jacobian(self) -> bool:
        return True

    def get_jacobian(self, name, inames, onames, opts):
        self._jac = _AJac(name, self.coef, self.n_u, self.n_a, opts)
        return self._jac


class _AJac(ca.Callback):
    def __init__(self, name: str, coef: _Coefficients, n_u: int, n_a: int, opts) -> None:
        ca.Callback.__init__(self)
        self.coef, self.n_u, self.n_a = coef, n_u, n_a
        self.construct(name, opts)

    def get_n_in(self) -> int:
        return 2

    def get_n_out(self) -> int:
        return 1

    def get_sparsity_in(self, i):
        return ca.Sparsity.dense(self.n_u, 1) if i == 0 else ca.Sparsity.dense(self.n_a, 1)

    def get_sparsity_out(self, i):
        return ca.Sparsity.dense(self.n_a, self.n_u)

    def eval(self, arg):
        return [ca.DM(self.coef.at(np.array(arg[0]).ravel())[1])]


class LiftedBandProblem:
    """The lifted band NLP (same interface as :class:`~.formulation.EpigraphProblem`)."""

    def __init__(self, ev: Evaluator, options: FormulationOptions = FormulationOptions(),
                 band_size: int | None = None) -> None:
        self.ev, self.options, self.space = ev, options, ev.space
        self.band_size = min(ev.host.n_dof + ev.space.n_tmd, band_size or ev.space.n_tmd + 2)
        self.box = UnitBox(self.space)
        self.free, self.span = self.box.free, self.box.span
        self.to_unit, self.from_unit = self.box.to_unit, self.box.from_unit
        self.s_t = options.sigma_scale_per_s / self.space.omega_ref_rad_per_s

    def _scenario_rows(self) -> ca.Function:
        """Product coefficients of one scenario's K shifted factors (z, F) -> 2K lower coefficients."""
        K, s2 = self.band_size, self.s_t**2
        z, F = ca.SX.sym("z"), ca.SX.sym("F", 2 * K)
        beta, c = from_shifted(F[:K], F[K:], z, s2)
        prod = _product_coefficients([2.0 * self.s_t * beta[k] for k in range(K)], [c[k] for k in range(K)])
        return ca.Function("band_factors", [z, F], [ca.vertcat(*prod[: 2 * K])])

    def _guess(self, coef: _Coefficients, u0: np.ndarray) -> tuple[np.ndarray, float]:
        """Unshifted factor unknowns (S, 2K) from the LAPACK band at u0, and the worst growth [1/s]."""
        bd = coef.at(u0)[2]
        lh = bd.eigenvalues / self.space.omega_ref_rad_per_s
        beta, c = -lh.real / self.s_t, np.abs(lh) ** 2
        return np.concatenate([beta, c], axis=1), float(bd.spectral_abscissa.max())

    def solve(self, scen: ScenarioSet, objective: str, x0: np.ndarray, margin_per_s: float = 0.0,
              warm: NLPSolution | None = None) -> NLPSolution:
        if objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
        sig, K, S, nu = self.options.sigma_scale_per_s, self.band_size, len(scen), self.free.size
        coef = _Coefficients(self, scen)
        u0 = self.to_unit(self.space.clip(x0))
        F0, worst = self._guess(coef, u0)
        z_hi = -margin_per_s / sig if objective == "min_mass" else np.inf
        z0 = min(max(worst / sig + 1e-3, warm.z if warm is not None else -np.inf), z_hi)
        Bs, Cs = to_shifted(F0[:, :K], F0[:, K:], z0, self.s_t**2)
        W = ca.MX.sym("w", nu + 1 + S * 2 * K)
        U, Z, Fm = W[:nu], W[nu], ca.reshape(W[nu + 1:], 2 * K, S)
        a_cb = _A(coef, nu, S * 2 * K)
        g = ca.vec(self._scenario_rows().map(S)(ca.repmat(Z, 1, S), Fm)) - a_cb(U)
        o = self.options
        opts = {"print_time": False, "ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": o.max_iter, "tol": o.tol, "acceptable_tol": o.acceptable_tol,
            "constr_viol_tol": o.feasibility_tol, "hessian_approximation": "limited-memory",
            "mu_strategy": o.mu_strategy}}
        solver = ca.nlpsol("tmd_lifted_band", "ipopt", {"x": W, "f": self.box.objective(U, Z, objective, o.regularisation), "g": g}, opts)
        w0 = np.concatenate([u0, [z0], np.hstack([Bs, Cs]).ravel()])
        n_f = S * 2 * K
        t0 = time.perf_counter()
        sol = solver(x0=w0, lbx=np.concatenate([np.zeros(nu), [-np.inf], np.zeros(n_f)]),
                     ubx=np.concatenate([np.ones(nu), [z_hi], np.full(n_f, np.inf)]), lbg=0.0, ubg=0.0)
        elapsed = time.perf_counter() - t0
        st = solver.stats()
        wv = np.array(sol["x"]).ravel()
        viol = float(np.max(np.abs(np.array(sol["g"]).ravel()), initial=0.0))
        status = str(st.get("return_status", "unknown"))
        return NLPSolution(x=self.from_unit(wv[:nu]), z=float(wv[nu]), growth_bound_per_s=float(wv[nu]) * sig,
                           status=status, success=status in SUCCESS, iterations=int(st.get("iter_count", -1)),
                           time_s=elapsed, constraint_violation=viol, objective=float(sol["f"]),
                           n_scenarios=S, w=wv)
