"""The smooth epigraph formulation of the min-max spectral abscissa (CasADi SX, IPOPT).

The spectral abscissa is not Lipschitz where modes coalesce, so it never enters the NLP. Instead,
per scenario s, the monic nondimensional characteristic polynomial

    p_s(l) = det(M l^2 + (D / w) l + K / w^2) / det(M),   l = lambda / w  (w = omega_ref)

is matched coefficient by coefficient to a product of real quadratic factors
prod_k (l^2 + b_k l + c_k) whose b, c are lifted unknowns. Every root of a factor has real part
<= t iff the factor shifted by t is (closed) Hurwitz: b_k + 2 t >= 0 and t^2 + b_k t + c_k >= 0.
Both sides are polynomials of the unknowns, so IPOPT gets exact first and second derivatives.

Unknowns (default ``factor_variables="shifted"``): the two Hurwitz quantities themselves,
B_k = (b_k + 2 t) / (2 s_t) and C_k = t^2 + b_k t + c_k, the coefficients of factor k of the shifted
polynomial p_s(mu + t). The root conditions are then the bounds B_k >= 0, C_k >= 0, and only the
coefficient match remains a constraint: the same feasible set and optimum (a change of
variables, tested against the plain form), with half the constraint rows, so IPOPT's iterations
cost about a third less (measured, 105 scenarios).

Scaling (why the numbers are O(1)): t = s_t z with s_t = sigma_scale / w, z the epigraph variable
in units of ``sigma_scale`` [1/s]; b_k = 2 s_t beta_k, so -sigma_scale beta_k is the mean growth
rate of factor k's roots, and the first condition reads beta_k + z >= 0. Design variables are
mapped to the unit box.

Derivatives: every scenario's constraints couple the shared design unknowns only with their own
factor unknowns (a block-arrow NLP), so the Jacobian and Lagrangian Hessian are assembled from one
scenario's exact SX derivatives mapped over the slots (``derivatives="blockwise"``): the same
matrices CasADi would build by differentiating the whole NLP, ten times faster to build.
"""

from __future__ import annotations

import itertools
import time
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from ..core import tmd_parameter_names, tmd_si
from ..models import SymbolicModel
from .scenarios import DESIGN_VARIABLES, ScenarioSet
from .space import DesignSpace
from .verify import Evaluator

OBJECTIVES = ("min_max_growth", "min_mass")
SUCCESS = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


def char_poly_function(host: SymbolicModel, space: DesignSpace) -> ca.Function:
    """``casadi.Function`` (x_eff, theta) -> ascending coefficients a_0..a_{2n-1} of the monic
    nondimensional characteristic polynomial (x_eff: design ratios incl. tolerance factors,
    theta: host parameter vector)."""
    xe = ca.SX.sym("x", 3 * space.n_tmd)
    th = ca.SX.sym("theta", len(host.parameter_names))
    model = space.model(host)
    values: dict[str, ca.SX] = {n: th[i] for i, n in enumerate(host.parameter_names)}
    w = space.omega_ref_rad_per_s
    for i, t in enumerate(space.tmds):
        mkd = tmd_si(xe[3 * i], xe[3 * i + 1], xe[3 * i + 2], space.host_mass_kg[i], w)
        values.update(zip(tmd_parameter_names(t.name), mkd))
    M, D, K = model.substitute(values)
    lam = ca.SX.sym("l")
    desc = ca.poly_coeff(ca.det(lam**2 * M + lam * (D / w) + K / w**2), lam)
    n2 = 2 * model.n_dof
    if desc.numel() != n2 + 1:
        raise ValueError(f"characteristic polynomial has degree {desc.numel() - 1}, expected {n2}")
    asc = ca.vertcat(*[desc[n2 - j] / desc[0] for j in range(n2)])
    return ca.Function("charpoly", [xe, th], [asc], ["x_eff", "theta"], ["a"])


def _pmul(p: list, q: list) -> list:
    """Product of two ascending coefficient lists (entries SX or float)."""
    out = [0] * (len(p) + len(q) - 1)
    for i, pi in enumerate(p):
        for j, qj in enumerate(q):
            out[i + j] = out[i + j] + pi * qj
    return out


def _padd(p: list, q: list) -> list:
    n = max(len(p), len(q))
    return [(p[i] if i < len(p) else 0) + (q[i] if i < len(q) else 0) for i in range(n)]


def host_minor_polynomials(ev: Evaluator, scen: ScenarioSet) -> dict[frozenset, np.ndarray]:
    """Ascending coefficients (N, 2 n_keep + 1) of det(P_keep(l)) of the nondimensional host,
    P(l) = M l^2 + (D / w) l + K / w^2, for every set of deleted TMD host DOFs.

    Evaluated at roots of unity and transformed back (exact up to rounding: the nondimensional
    polynomials have O(1) coefficients and roots).
    """
    host, space = ev.host, ev.space
    w = space.omega_ref_rad_per_s
    Mh, Dh, Kh = host.matrices_batch(scen.host_parameters)
    Dh, Kh = Dh / w, Kh / w**2
    nh = host.n_dof
    dofs = sorted(set(ev._host_dof))
    out: dict[frozenset, np.ndarray] = {}
    L = 2 * nh + 1
    lk = np.exp(2j * np.pi * np.arange(L) / L)
    for r in range(len(dofs) + 1):
        for J in itertools.combinations(dofs, r):
            keep = [i for i in range(nh) if i not in J]
            if not keep:
                out[frozenset(J)] = np.ones((len(scen), 1))
                continue
            ix = np.ix_(keep, keep)
            P = (
                lk[None, :, None, None] ** 2 * Mh[:, None][(..., *ix)]
                + lk[None, :, None, None] * Dh[:, None][(..., *ix)]
                + Kh[:, None][(..., *ix)]
            )
            vals = np.linalg.det(P)
            coef = np.fft.fft(vals, axis=1).real / L  # c_j = mean_k det(l_k) l_k^-j
            out[frozenset(J)] = coef[:, : 2 * len(keep) + 1]
    return out


def scenario_char_poly(
    space: DesignSpace, host_dof: tuple[int, ...], minors: dict[frozenset, list], x_eff: ca.SX, det_m_host
) -> ca.SX:
    """Ascending monic coefficients a_0..a_{2n-1} of scenario ``s`` with TMD ratios ``x_eff``.

    With TMD i (mass m_i, connection q_i = k_i + d_i l) on host DOF j_i, eliminating the TMD
    coordinates gives det P = prod_i (m_i l^2 + q_i) det(P_h + sum_i s_i e_j e_j^T), s_i = m_i l^2
    q_i / (m_i l^2 + q_i); expanding the determinant multilinearly over the distinct DOFs,

        det P = sum_S Delta_{J(S)}(l) prod_{i in S} m_i l^2 q_i prod_{i not in S} (m_i l^2 + q_i),

    where S runs over TMD subsets on distinct DOFs and Delta_J is the host minor with the DOFs J
    deleted. Each scenario's NLP graph is then a few dozen nodes instead of a symbolic det.
    """
    w = space.omega_ref_rad_per_s
    mq = []
    for i in range(space.n_tmd):
        m, k, d = tmd_si(x_eff[3 * i], x_eff[3 * i + 1], x_eff[3 * i + 2], space.host_mass_kg[i], w)
        mq.append(([0, 0, m], [k / w**2, d / w]))
    total: list = [0]
    n = space.n_tmd
    for r in range(n + 1):
        for S in itertools.combinations(range(n), r):
            J = [host_dof[i] for i in S]
            if len(set(J)) != len(J):
                continue  # two rank-one updates on one DOF: their product term vanishes
            term = list(minors[frozenset(J)])
            for i in range(n):
                ml2, q = mq[i]
                term = _pmul(term, _pmul(ml2, q) if i in S else _padd(ml2, q))
            total = _padd(total, term)
    lead = det_m_host
    for i in range(n):
        lead = lead * mq[i][0][2]
    deg = len(total) - 1
    return ca.vertcat(*[total[j] / lead for j in range(deg)])


def _product_coefficients(b: list, c: list) -> list:
    """Ascending coefficients of prod_k (l^2 + b_k l + c_k) (leading 1 included)."""
    poly = [1]
    for bk, ck in zip(b, c):
        new = [0] * (len(poly) + 2)
        for j, pj in enumerate(poly):
            new[j] += ck * pj
            new[j + 1] += bk * pj
            new[j + 2] += pj
        poly = new
    return poly


def pair_factors(lam_hat: np.ndarray, real_tol: float = 1e-9) -> tuple[np.ndarray, np.ndarray]:
    """(b, c) of real quadratic factors from one set of (nondimensional) eigenvalues.

    Conjugate pairs give (-2 Re, |l|^2); real eigenvalues, sorted, are paired two by two.
    """
    lam_hat = np.asarray(lam_hat)
    scale = max(1.0, float(np.abs(lam_hat).max()))
    upper = lam_hat[lam_hat.imag > real_tol * scale]
    real = np.sort(lam_hat[np.abs(lam_hat.imag) <= real_tol * scale].real)
    b = list(-2.0 * upper.real)
    c = list(np.abs(upper) ** 2)
    if real.size % 2:
        raise ValueError("odd number of real eigenvalues: not a real polynomial")
    for r1, r2 in zip(real[0::2], real[1::2]):
        b.append(-(r1 + r2))
        c.append(r1 * r2)
    order = np.argsort(c)
    return np.array(b)[order], np.array(c)[order]


def to_shifted(beta, c, z, s2: float):
    """(B, C) = (beta + z, c + s2 (z^2 + 2 beta z)): factor l^2 + b l + c of p(l) as the factor of
    p(mu + t), t = s_t z, b = 2 s_t beta, s2 = s_t^2 (numpy arrays or CasADi columns)."""
    return beta + z, c + s2 * (z**2 + 2.0 * beta * z)


def from_shifted(B, C, z, s2: float):
    """Inverse of :func:`to_shifted`: (beta, c) = (B - z, C - 2 s2 B z + s2 z^2)."""
    return B - z, C - 2.0 * s2 * B * z + s2 * z**2


def _sparse(Sym, rows: list, cols: list, values, nrow: int, ncol: int):
    """Sparse ``Sym`` matrix with ``values[k]`` at (rows[k], cols[k]) (no duplicates)."""
    sp, position = ca.Sparsity.triplet(nrow, ncol, rows, cols, True)
    return Sym(sp, values[np.argsort(position).tolist()])


def _blockwise_derivatives(Sym, g1: ca.SX, args: tuple, nlp: dict, n_slots: int, nd: int) -> dict:
    """IPOPT's ``jac_g``, ``hess_lag`` and ``grad_f`` for the block-arrow NLP, from one scenario.

    Slot j's constraints depend on the shared design block d = (u, z) (first ``nd`` unknowns) and on
    its own ``nfs`` factor unknowns only, so the NLP Jacobian is [dg_j/dd, blockdiag(dg_j/dF_j)] and
    the Lagrangian Hessian is sum_j H_dd^j bordered by H_dF^j and blockdiag(H_FF^j) (the objective
    is linear). Differentiating one scenario and mapping the result avoids differentiating the
    expanded NLP, which dominated the build time.
    """
    u, z, fac, data = args
    nfs = fac.numel()
    ws = ca.vertcat(u, z, fac)
    lam = ca.SX.sym("lam", g1.numel())
    Js = ca.jacobian(g1, ws)
    Hs = ca.hessian(ca.dot(lam, g1), ws)[0]
    Hdd, Hdf, Hff = ca.triu(Hs[:nd, :nd]), Hs[:nd, nd:], ca.triu(Hs[nd:, nd:])
    W, Pp = nlp["x"], nlp["p"]
    n_w, n_g, ng1 = W.numel(), nlp["g"].numel(), g1.numel()
    U, Z = W[: nd - 1], W[nd - 1]
    F = ca.reshape(W[nd:], nfs, n_slots)
    P = ca.reshape(Pp[Pp.numel() - data.numel() * n_slots :], data.numel(), n_slots)
    Lg = Sym.sym("lam_g", n_g)

    Jall = ca.Function("jac1", [u, z, fac, data], [Js]).map(n_slots)(U, Z, F, P)
    r, c = Js.sparsity().get_triplet()
    rows = [ng1 * j + a for j in range(n_slots) for a in r]
    cols = [b if b < nd else nd + nfs * j + (b - nd) for j in range(n_slots) for b in c]  # slot-local -> global
    J = _sparse(Sym, rows, cols, Jall.nz[:], n_g, n_w)
    hmap = ca.Function("hess1", [u, z, fac, data, lam], [Hdd, Hdf, Hff]).map("hess_map", "serial", n_slots, [0, 1], [0])
    Hdd_sum, Hdf_all, Hff_all = hmap(U, Z, F, P, ca.reshape(Lg, ng1, n_slots))
    rows, cols = (list(v) for v in Hdd.sparsity().get_triplet())
    r, c = Hdf.sparsity().get_triplet()
    rows += [a for j in range(n_slots) for a in r]
    cols += [nd + nfs * j + b for j in range(n_slots) for b in c]
    r, c = Hff.sparsity().get_triplet()
    rows += [nd + nfs * j + a for j in range(n_slots) for a in r]
    cols += [nd + nfs * j + b for j in range(n_slots) for b in c]
    H = _sparse(Sym, rows, cols, ca.vertcat(Hdd_sum.nz[:], Hdf_all.nz[:], Hff_all.nz[:]), n_w, n_w)
    lam_f = Sym.sym("lam_f")
    f, g = nlp["f"], nlp["g"]
    return {
        "jac_g": ca.Function("nlp_jac_g", [W, Pp], [g, J], ["x", "p"], ["g", "jac_g_x"]),
        "hess_lag": ca.Function("nlp_hess_l", [W, Pp, lam_f, Lg], [H], ["x", "p", "lam_f", "lam_g"], ["hess_gamma_x_x"]),
        "grad_f": ca.Function("nlp_grad_f", [W, Pp], [f, ca.gradient(f, W)], ["x", "p"], ["f", "grad_f_x"]),
    }


@dataclass(frozen=True)
class FormulationOptions:
    """Numerical settings of the NLP (none changes the problem being solved, except the tie-break).

    ``regularisation`` is the tie-break weight: in ``min_max_growth`` it adds
    regularisation * (unit-box mass ratio + unit-box damping ratio) to z (z in units of
    ``sigma_scale_per_s``), i.e. at most regularisation * sigma_scale [1/s] per variable over the
    whole box, preferring lighter and less damped TMDs where the worst case is flat. In
    ``min_mass`` it adds regularisation * z, preferring the more stable of equal-mass designs.
    """

    sigma_scale_per_s: float = 10.0
    regularisation: float = 1e-5
    max_iter: int = 500
    tol: float = 1e-9
    acceptable_tol: float = 1e-6
    feasibility_tol: float = 1e-7
    # "blockwise": the NLP's Jacobian and Lagrangian Hessian assembled from one scenario's exact
    # SX derivatives (the NLP is block-arrow structured); "casadi": CasADi differentiates the whole
    # NLP. graph "MX" calls the mapped SX functions, "SX" expands them. Measured (105 scenarios):
    # the same optimum to 1e-8 (tested; rounding can change IPOPT's last iterations, up to 7 of 50
    # seen), blockwise MX builds in 0.014 s, casadi SX in 0.15 s, and both solve equally fast
    # (casadi MX solves 1.7x slower).
    derivatives: str = "blockwise"
    graph: str = "MX"
    # "shifted": the factors of p_s(l + t) as unknowns, root conditions as bounds (see
    # EpigraphProblem); "plain": the factors of p_s(l) with the root conditions as constraints.
    factor_variables: str = "shifted"
    mu_strategy: str = "adaptive"
    mu_oracle: str = "quality-function"
    # IPOPT's defaults. Measured: 1e-3 / 1e-5 (the LAPACK start is near the boundary) cut the
    # iterations on the high-k_y host but doubled them on the low-k_y host; probing mu_oracle: mixed.
    bound_push: float = 1e-2
    bound_frac: float = 1e-2


@dataclass(frozen=True)
class NLPSolution:
    """One IPOPT run: design, epigraph value, status and timing."""

    x: np.ndarray
    z: float
    growth_bound_per_s: float
    status: str
    success: bool
    iterations: int
    time_s: float
    constraint_violation: float
    objective: float
    n_scenarios: int
    w: np.ndarray = field(repr=False)
    # LAPACK spectral abscissa [1/s] at x of every scenario the solve was given, where the solve
    # computed it anyway (the band solve's last check): callers reuse it instead of recomputing
    scenario_growth: np.ndarray | None = field(default=None, repr=False)
    # IPOPT's bound and constraint multipliers at the answer (lam_x, lam_g), where kept for a warm
    # start, and (band solves) the indices of the scenarios whose rows lam_g holds
    multipliers: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False)
    active: np.ndarray | None = field(default=None, repr=False)

    @property
    def primal_feasible(self) -> bool:
        """Constraints hold to 1e-6 (read this, not the status, after Restoration_Failed)."""
        return self.constraint_violation <= 1e-6


class EpigraphProblem:
    """The NLP for up to ``n_slots`` scenarios, both objectives, built once (IPOPT, exact Hessian).

    Scenario data (host minor polynomials, det M, tolerance multipliers) and the objective weights
    are NLP parameters, so multi-start, the exchange loop (which adds scenarios into spare slots;
    unused slots repeat scenario 0, a harmless duplicate) and both objectives reuse one solver.
    The per-scenario constraints are one small SX function (exact derivatives, built once), mapped
    over the slots in an MX graph. Not frozen: it owns the compiled ``casadi`` solver.
    """

    def __init__(self, ev: Evaluator, n_slots: int, options: FormulationOptions = FormulationOptions()) -> None:
        self.ev, self.options, self.n_slots = ev, options, int(n_slots)
        space = self.space = ev.space
        self.n_fac = ev.host.n_dof + space.n_tmd
        nf, nh = self.n_fac, ev.host.n_dof
        self.s_t = options.sigma_scale_per_s / space.omega_ref_rad_per_s
        self.free = free = np.flatnonzero(space.free)
        dofs = sorted(set(ev._host_dof))
        self.minor_keys = [frozenset(J) for r in range(len(dofs) + 1) for J in itertools.combinations(dofs, r)]
        self.minor_len = [2 * (nh - len(J)) + 1 for J in self.minor_keys]
        n_data = sum(self.minor_len) + 1 + 3 * space.n_tmd
        self.n_data = n_data

        u, z = ca.SX.sym("u", free.size), ca.SX.sym("z")
        fac, data = ca.SX.sym("fac", 2 * nf), ca.SX.sym("data", n_data)
        self.shifted = options.factor_variables == "shifted"
        g1 = self._scenario_constraints(u, z, fac, data)
        G = ca.Function("scenario", [u, z, fac, data], [g1])

        # The whole NLP: unknowns w = [u, z, vec(F)], parameters [weights, vec(P)]; in SX (the
        # mapped scenario function expanded) or MX (a graph calling the mapped SX function).
        Sym = ca.MX if options.graph == "MX" else ca.SX
        nu, nd, nfs = free.size, free.size + 1, 2 * nf
        W = Sym.sym("w", nd + nfs * self.n_slots)
        F = ca.reshape(W[nd:], nfs, self.n_slots)
        Pp = Sym.sym("p", 2 + n_data * self.n_slots)
        P = ca.reshape(Pp[2:], n_data, self.n_slots)
        g = ca.vec(G.map(self.n_slots)(W[:nu], W[nu], F, P))
        nlp = {"x": W, "f": self._objective(Sym, W, Pp), "g": g, "p": Pp}
        derivative_opts = {}
        if options.derivatives == "blockwise":
            derivative_opts = _blockwise_derivatives(Sym, g1, (u, z, fac, data), nlp, self.n_slots, nd)
        self.solver = ca.nlpsol("tmd_minmax", "ipopt", nlp, {**self._ipopt_options(), **derivative_opts})
        eq = np.zeros(g1.numel(), dtype=bool)
        eq[: 2 * nf] = True  # the coefficient match; the plain form's root conditions are >= 0
        eq = np.tile(eq, self.n_slots)
        self.lbg = np.zeros(g.numel())
        self.ubg = np.where(eq, 0.0, np.inf)
        self.n_w = free.size + 1 + 2 * nf * self.n_slots
        self.factor_lower = 0.0 if self.shifted else -np.inf

    def _scenario_constraints(self, u: ca.SX, z: ca.SX, fac: ca.SX, data: ca.SX) -> ca.SX:
        """One scenario's constraints: coefficient match (and, plain form, the root conditions)."""
        space, nf = self.space, self.n_fac
        lo, hi = space.lower, space.upper
        x = [ca.SX(float(lo[i])) for i in range(lo.size)]
        for k, i in enumerate(self.free):
            x[i] = lo[i] + (hi[i] - lo[i]) * u[k]
        minors, pos = {}, 0
        for key, n in zip(self.minor_keys, self.minor_len):
            minors[key] = [data[pos + j] for j in range(n)]
            pos += n
        det_mh = data[pos]
        tol_f = data[pos + 1 : pos + 1 + 3 * space.n_tmd]
        a = scenario_char_poly(space, self.ev._host_dof, minors, ca.vertcat(*x) * tol_f, det_mh)
        s2 = self.s_t**2
        if self.shifted:
            # Unknowns B_k = (b_k + 2 t) / (2 s_t) and C_k = t^2 + b_k t + c_k, the coefficients of
            # factor k of p_s(mu + t): its roots have real part <= t iff B_k >= 0 and C_k >= 0, so
            # the two root conditions become bounds and only the coefficient match stays a constraint.
            beta, c = from_shifted(fac[:nf], fac[nf:], z, s2)
        else:
            beta, c = fac[:nf], fac[nf:]
        prod = _product_coefficients([2.0 * self.s_t * beta[k] for k in range(nf)], [c[k] for k in range(nf)])
        g1 = ca.vertcat(*prod[: 2 * nf]) - a
        if not self.shifted:
            g1 = ca.vertcat(g1, *to_shifted(beta, c, z, s2))  # the root conditions, >= 0
        return g1

    def _objective(self, Sym, W, Pp):
        """weights[0] * (z + tie-break) + weights[1] * (unit mass + regularisation * z)."""
        space, free, reg = self.space, self.free, self.options.regularisation
        lo, hi = space.lower, space.upper
        U, Z = W[: free.size], W[free.size]
        x_free = ca.DM(lo[free]) + ca.DM(hi[free] - lo[free]) * U
        xu = [Sym(float(lo[i])) for i in range(lo.size)]
        for k, i in enumerate(free):
            xu[i] = x_free[k]
        xu = ca.vertcat(*xu)
        tie = [U[k] for k, i in enumerate(free) if DESIGN_VARIABLES[i % 3] in ("mass_ratio", "damping_ratio")]
        mass = space.kind_index("mass_ratio").tolist()
        f_minmax = Z + reg * (ca.sum1(ca.vertcat(*tie)) if tie else 0)
        f_mass = ca.sum1(xu[mass]) / float(np.sum(hi[mass])) + reg * Z
        return Pp[0] * f_minmax + Pp[1] * f_mass

    def _ipopt_options(self) -> dict:
        o = self.options
        return {"print_time": False, "ipopt": {
            "print_level": 0, "sb": "yes", "max_iter": o.max_iter, "tol": o.tol, "acceptable_tol": o.acceptable_tol,
            "constr_viol_tol": o.feasibility_tol, "mu_strategy": o.mu_strategy, "mu_oracle": o.mu_oracle,
            "bound_push": o.bound_push, "bound_frac": o.bound_frac}}

    # ----------------------------------------------------------------------------------------
    def padded(self, scen: ScenarioSet) -> ScenarioSet:
        """The scenario set filled up to ``n_slots`` with copies of its first scenario."""
        if len(scen) > self.n_slots:
            raise ValueError(f"{len(scen)} scenarios exceed the {self.n_slots} slots")
        idx = np.concatenate([np.arange(len(scen)), np.zeros(self.n_slots - len(scen), dtype=int)])
        return scen.subset(idx)

    def data(self, scen: ScenarioSet) -> np.ndarray:
        """(n_data, n_slots) parameter block of a (padded) scenario set."""
        minors = host_minor_polynomials(self.ev, scen)
        det_mh = np.linalg.det(self.ev.host.matrices_batch(scen.host_parameters)[0])
        cols = [minors[k] for k in self.minor_keys] + [det_mh[:, None], scen.tolerance_factors]
        return np.hstack(cols).T

    def to_unit(self, x: np.ndarray) -> np.ndarray:
        lo, hi = self.space.lower[self.free], self.space.upper[self.free]
        return (np.asarray(x, dtype=float)[self.free] - lo) / (hi - lo)

    def from_unit(self, u: np.ndarray) -> np.ndarray:
        x = self.space.lower.copy()
        lo, hi = self.space.lower[self.free], self.space.upper[self.free]
        x[self.free] = lo + (hi - lo) * np.clip(u, 0.0, 1.0)
        return x

    def factor_guess(self, x0: np.ndarray, scen: ScenarioSet) -> tuple[np.ndarray, float]:
        """Factor unknowns (2 n_fac, N) from LAPACK eigenvalues at ``x0``, and the worst growth [1/s]."""
        lam = self.ev.eigenvalues(x0, scen)[0] / self.space.omega_ref_rad_per_s
        F = np.empty((2 * self.n_fac, len(scen)))
        scale = np.maximum(1.0, np.abs(lam).max(axis=1))
        upper = lam.imag > 1e-9 * scale[:, None]
        if np.all(upper.sum(axis=1) == self.n_fac):
            # every scenario all complex pairs (the usual case): pair_factors, batched
            up = lam[upper].reshape(len(scen), self.n_fac)
            b, c = -2.0 * up.real, np.abs(up) ** 2
            order = np.argsort(c, axis=1, kind="stable")
            F[: self.n_fac] = (np.take_along_axis(b, order, axis=1) / (2.0 * self.s_t)).T
            F[self.n_fac :] = np.take_along_axis(c, order, axis=1).T
        else:
            for s in range(len(scen)):
                b, c = pair_factors(lam[s])
                F[:, s] = np.concatenate([b / (2.0 * self.s_t), c])
        return F, float(lam.real.max()) * self.space.omega_ref_rad_per_s

    def _shift(self, F: np.ndarray, z: float) -> np.ndarray:
        """(beta, c) factor unknowns -> the NLP's (B, C) at epigraph value z (identity if plain)."""
        nf = self.n_fac
        return np.vstack(to_shifted(F[:nf], F[nf:], z, self.s_t**2)) if self.shifted else F

    def _unshift(self, F: np.ndarray, z: float) -> np.ndarray:
        """Inverse of :meth:`_shift`."""
        nf = self.n_fac
        return np.vstack(from_shifted(F[:nf], F[nf:], z, self.s_t**2)) if self.shifted else F

    def solve(
        self,
        scen: ScenarioSet,
        objective: str,
        x0: np.ndarray,
        margin_per_s: float = 0.0,
        warm: "NLPSolution | None" = None,
    ) -> "NLPSolution":
        """One IPOPT solve on ``scen`` from design ``x0``; ``warm`` reuses a previous solution's
        unknowns for its scenarios (the first ones of ``scen``)."""
        if objective not in OBJECTIVES:
            raise ValueError(f"objective must be one of {OBJECTIVES}, got {objective!r}")
        sig = self.options.sigma_scale_per_s
        x0 = self.space.clip(x0)
        full = self.padded(scen)
        F, worst = self.factor_guess(x0, full)  # (beta, c) from LAPACK
        z0 = worst / sig + 1e-3
        z_hi = -margin_per_s / sig if objective == "min_mass" else np.inf
        if warm is not None:
            F_prev = self._unshift(warm.w[self.free.size + 1 :].reshape(self.n_slots, 2 * self.n_fac).T, warm.z)
            F[:, : warm.n_scenarios] = F_prev[:, : warm.n_scenarios]
            z0 = max(z0, warm.z)
        z0 = min(z0, z_hi)
        w0 = np.concatenate([self.to_unit(x0), [z0], self._shift(F, z0).T.ravel()])
        lbx = np.concatenate([np.zeros(self.free.size), [-np.inf], np.full(w0.size - self.free.size - 1, self.factor_lower)])
        ubx = np.concatenate([np.ones(self.free.size), [z_hi], np.full(w0.size - self.free.size - 1, np.inf)])
        weights = [1.0, 0.0] if objective == "min_max_growth" else [0.0, 1.0]
        p = np.concatenate([weights, self.data(full).T.ravel()])
        t0 = time.perf_counter()
        sol = self.solver(x0=w0, p=p, lbx=lbx, ubx=ubx, lbg=self.lbg, ubg=self.ubg)
        elapsed = time.perf_counter() - t0
        st = self.solver.stats()
        wv = np.array(sol["x"]).ravel()
        gv = np.array(sol["g"]).ravel()
        viol = float(max(np.max(self.lbg - gv, initial=0.0), np.max(gv - self.ubg, initial=0.0)))
        viol = max(viol, float(np.max(wv[self.free.size] - z_hi, initial=0.0)))
        status = str(st.get("return_status", "unknown"))
        z = float(wv[self.free.size])
        return NLPSolution(
            x=self.from_unit(wv[: self.free.size]),
            z=z,
            growth_bound_per_s=z * sig,
            status=status,
            success=status in SUCCESS,
            iterations=int(st.get("iter_count", -1)),
            time_s=elapsed,
            constraint_violation=viol,
            objective=float(sol["f"]),
            n_scenarios=len(scen),
            w=wv,
        )
