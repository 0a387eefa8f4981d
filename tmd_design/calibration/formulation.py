"""The calibration as a smooth IPOPT problem on the symbolic model.

Unknowns: the free parameters (as variables z, see :class:`FreeVariable`) and the complex
eigenvector v = v_r + i v_i of the target eigenvalue. The target eigenvalue is known, so in
nondimensional time tau = omega_t t (omega_t = 2 pi f_target) it reads lambda^ = a + i with
a = sigma_target / omega_t, and the equations are

    (M^ lambda^2 + D^ lambda^ + K^) v = 0       (split into real and imaginary parts, 2n)
    v_r.v_r + v_i.v_i = 1,   Im(c^H v) = 0      (scale and phase; c = the start's eigenvector)

with M^ = M / m_ref, D^ = D / (m_ref omega_t), K^ = K / (m_ref omega_t^2), so every entry is O(1)
whatever the SI magnitudes. With exactly two free parameters the system is square; with more, the
objective picks the minimum-deviation solution (log space for positive parameters).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, replace
from functools import cached_property

import casadi as ca
import numpy as np

from ..models.base import SymbolicModel, state_matrix
from ..spec.calibration import CalibrationSpec, StructuralDamping

SUCCESS_STATUSES = ("Solve_Succeeded", "Solved_To_Acceptable_Level")


@dataclass(frozen=True)
class FreeVariable:
    """One free parameter and its optimisation variable z.

    Positive bounds: z = ln(value) (scales from 1e3 to 1e7 become O(10) and the regulariser is a
    log deviation). Bounds touching or crossing zero (e.g. mu): z = value / scale with
    scale = max(|low|, |high|).
    """

    name: str
    kind: str  # "stiffness_scale" | "ky_ratio" | "parameter"
    lower: float
    upper: float
    nominal: float

    @property
    def log(self) -> bool:
        return self.lower > 0

    @property
    def scale(self) -> float:
        return max(abs(self.lower), abs(self.upper))

    def to_z(self, value):
        return np.log(value) if self.log else value / self.scale

    def to_value(self, z):
        if self.log:
            return ca.exp(z) if isinstance(z, (ca.SX, ca.MX)) else float(np.exp(z))
        return z * self.scale

    @property
    def z_bounds(self) -> tuple[float, float]:
        return float(self.to_z(self.lower)), float(self.to_z(self.upper))

    @property
    def z_nominal(self) -> float:
        return float(self.to_z(min(max(self.nominal, self.lower), self.upper)))


def stiffness_parameters(host: SymbolicModel) -> tuple[str, ...]:
    """The parameters ``stiffness_scale`` multiplies: the model's own scale, else every N/m one."""
    if "stiffness_scale" in host.parameter_names:
        return ("stiffness_scale",)
    names = tuple(n for n in host.parameter_names if n.endswith("_N_per_m"))
    if not names:
        raise ValueError(f"model {host.name!r} has no stiffness parameters to scale")
    return names


def damping_parameter(host: SymbolicModel, dof: str) -> str:
    name = f"d{dof}_N_s_per_m"
    if name not in host.parameter_names:
        raise ValueError(
            f"model {host.name!r} has no damping parameter {name!r} for DOF {dof!r}; "
            "use structural_damping: {as_modelled: true} for a model with fixed D"
        )
    return name


@dataclass(frozen=True)
class CalibrationProblem:
    """The host, the free variables, the resolved target and the damping rule."""

    host: SymbolicModel
    variables: tuple[FreeVariable, ...]
    target_frequency_hz: float
    target_growth_rate: float
    damping: StructuralDamping
    max_iterations: int = 500

    @property
    def omega_t(self) -> float:
        return 2.0 * math.pi * self.target_frequency_hz

    @property
    def a_target(self) -> float:
        """Nondimensional growth rate sigma / omega_t."""
        return self.target_growth_rate / self.omega_t

    @cached_property
    def m_ref(self) -> float:
        M, _, _ = self.host.evaluate()
        return float(np.max(np.abs(np.diag(M))))

    @property
    def regularised(self) -> bool:
        return len(self.variables) > 2

    # -- parameters as functions of z -------------------------------------------------------
    def _values(self, z, symbolic: bool) -> dict:
        host = self.host
        vals: dict = {n: host.nominal[n] for n in host.parameter_names}
        for var, zi in zip(self.variables, z):
            if var.kind == "parameter":
                vals[var.name] = var.to_value(zi)
        for var, zi in zip(self.variables, z):
            if var.kind == "stiffness_scale":
                for n in stiffness_parameters(host):
                    vals[n] = vals[n] * var.to_value(zi)
            elif var.kind == "ky_ratio":
                vals["ky_N_per_m"] = vals["ky_N_per_m"] * var.to_value(zi)
        d = self.damping
        if d.modal_damping_ratio is not None:
            # d_i = 2 zeta M_ii omega_t: M may depend on free parameters (mass), so take it from the model.
            M, _, _ = host.substitute(vals) if symbolic else host.evaluate(vals)
            for i, dof in enumerate(host.dof_names):
                vals[damping_parameter(host, dof)] = 2.0 * d.modal_damping_ratio * M[i, i] * self.omega_t
        elif not d.as_modelled:
            vals[damping_parameter(host, "x")] = float(d.dx_N_s_per_m)
            vals[damping_parameter(host, "y")] = float(d.dy_N_s_per_m)
        return vals

    def parameter_values(self, z: np.ndarray) -> dict[str, float]:
        """Every host parameter (SI) at variables ``z``."""
        vals = self._values([float(x) for x in z], symbolic=False)
        return {k: float(v) for k, v in vals.items()}

    def free_values(self, z: np.ndarray) -> dict[str, float]:
        return {v.name: float(v.to_value(float(x))) for v, x in zip(self.variables, z)}

    def state_matrix(self, z: np.ndarray) -> np.ndarray:
        return state_matrix(*self.host.evaluate(self.parameter_values(z)))

    def deviation(self, z: np.ndarray) -> float:
        """The regulariser: sum of squared (log or scaled) deviations from the nominal values."""
        return float(sum((float(x) - v.z_nominal) ** 2 for v, x in zip(self.variables, z)))

    # -- the NLP ------------------------------------------------------------------------------
    def _equations(self, a_free: bool) -> dict:
        nf, n = len(self.variables), self.host.n_dof
        z = ca.SX.sym("z", nf)
        vr = ca.SX.sym("vr", n)
        vi = ca.SX.sym("vi", n)
        c = ca.SX.sym("c", 2 * n)  # phase reference (real, imaginary parts)
        M, D, K = self.host.substitute(self._values([z[i] for i in range(nf)], symbolic=True))
        w, m = self.omega_t, self.m_ref
        Mh, Dh, Kh = M / m, D / (m * w), K / (m * w**2)
        a = ca.SX.sym("a") if a_free else self.a_target
        P = Mh * (a**2 - 1.0) + Dh * a + Kh  # real part of M^ lambda^2 + D^ lambda + K^
        Q = Mh * (2.0 * a) + Dh  # imaginary part
        g = ca.vertcat(
            ca.mtimes(P, vr) - ca.mtimes(Q, vi),
            ca.mtimes(Q, vr) + ca.mtimes(P, vi),
            ca.dot(vr, vr) + ca.dot(vi, vi) - 1.0,
            ca.dot(c[:n], vi) - ca.dot(c[n:], vr),
        )
        if a_free:
            return {"x": ca.vertcat(z, vr, vi, a), "f": -a, "g": g, "p": c}
        if self.regularised:
            zn = ca.DM([v.z_nominal for v in self.variables])
            f = ca.sumsqr(z - zn)
        else:
            f = ca.SX(0.0)
        return {"x": ca.vertcat(z, vr, vi), "f": f, "g": g, "p": c}

    @cached_property
    def _nlp(self) -> dict:
        return self._equations(a_free=False)

    @cached_property
    def _nlp_max_growth(self) -> dict:
        """The same equations with the nondimensional growth rate a free and maximised."""
        return self._equations(a_free=True)

    @cached_property
    def constraint_function(self) -> ca.Function:
        nlp = self._nlp
        return ca.Function("g", [nlp["x"], nlp["p"]], [nlp["g"]])

    @cached_property
    def solver(self) -> ca.Function:
        opts = {
            "print_time": False,
            "ipopt.print_level": 0,
            "ipopt.sb": "yes",
            "ipopt.tol": 1e-12,
            "ipopt.acceptable_tol": 1e-9,
            "ipopt.max_iter": int(self.max_iterations),
        }
        return ca.nlpsol("calibration", "ipopt", self._nlp, opts)

    def bounds(self) -> tuple[np.ndarray, np.ndarray]:
        n = self.host.n_dof
        zl = [v.z_bounds[0] for v in self.variables]
        zu = [v.z_bounds[1] for v in self.variables]
        # |v| = 1, so the eigenvector components lie in [-1, 1]; a slack keeps the bound inactive.
        return np.array(zl + [-1.5] * 2 * n), np.array(zu + [1.5] * 2 * n)

    def start_eigenvector(self, z: np.ndarray, dominant: bool = False) -> tuple[np.ndarray, complex]:
        """Eigenvector (unit norm, first n state components) of the eigenvalue nearest the target
        (or, with ``dominant``, of the fastest-growing oscillating one)."""
        A = self.state_matrix(z)
        lam, V = np.linalg.eig(A)
        target = complex(self.target_growth_rate, self.omega_t)
        if dominant:
            k = int(np.argmax(np.where(lam.imag > 0, lam.real, -np.inf)))
        else:
            k = int(np.argmin(np.abs(lam - target)))
        v = V[: self.host.n_dof, k]
        nv = np.linalg.norm(v)
        if nv < 1e-300:
            v = np.ones(self.host.n_dof, dtype=complex)
            nv = np.linalg.norm(v)
        return v / nv, complex(lam[k])


def build_problem(
    host: SymbolicModel, spec: CalibrationSpec, target_frequency_hz: float, target_growth_rate: float
) -> CalibrationProblem:
    """Resolve the spec's free entries against ``host`` (names checked, default nominals set)."""
    variables: list[FreeVariable] = []
    for f in spec.free:
        lo, hi = f.bounds
        if f.parameterisation == "ky_ratio" and "ky_N_per_m" not in host.parameter_names:
            raise ValueError(f"ky_ratio needs a parameter ky_N_per_m; model {host.name!r} has none")
        if f.parameterisation == "stiffness_scale":
            stiffness_parameters(host)
        if f.parameter is not None:
            host.index(f.parameter)
        nominal = f.nominal
        if nominal is None:
            nominal = 1.0 if f.parameterisation else float(host.nominal[f.parameter])
        variables.append(FreeVariable(f.name, f.parameterisation or "parameter", lo, hi, nominal))
    if len({v.kind for v in variables if v.kind != "parameter"}) != sum(v.kind != "parameter" for v in variables):
        raise ValueError("each parameterisation may appear once")
    problem = CalibrationProblem(
        host=host,
        variables=tuple(variables),
        target_frequency_hz=float(target_frequency_hz),
        target_growth_rate=float(target_growth_rate),
        damping=spec.structural_damping,
        max_iterations=spec.max_iterations,
    )
    # The default centre of the stiffness scale: mean natural frequency at the target.
    for i, (f, v) in enumerate(zip(spec.free, variables)):
        if f.parameterisation == "stiffness_scale" and f.nominal is None:
            z = np.array([u.z_nominal for u in variables])
            z[i] = 0.0  # ln(1): the host's own stiffnesses
            variables[i] = replace(v, nominal=frequency_matched_scale(problem, z, i))
            problem = replace(problem, variables=tuple(variables))
    return problem


def frequency_matched_scale(problem: CalibrationProblem, z: np.ndarray, index: int) -> float:
    """The value of stiffness variable ``index`` that puts the geometric-mean undamped natural
    frequency (of M^-1 K, friction included) at the target, the other variables as in ``z``.

    Eigenvalues of M^-1 K scale linearly with the stiffness factor, so one evaluation suffices.
    """
    var = problem.variables[index]
    vals = problem.parameter_values(z)
    M, _, K = problem.host.evaluate(vals)
    ev = np.abs(np.linalg.eigvals(np.linalg.solve(M, K)))
    ev = ev[ev > 0]
    if ev.size == 0:
        return var.nominal
    current = var.to_value(float(z[index]))
    s = current * problem.omega_t**2 / float(np.exp(np.mean(np.log(ev))))
    return float(min(max(s, var.lower), var.upper))


def constraint_violation(problem: CalibrationProblem, x: np.ndarray, c: np.ndarray) -> float:
    """max |g| of the nondimensional equations at ``x`` (the primal infeasibility)."""
    return float(np.max(np.abs(np.array(problem.constraint_function(x, c)))))


@dataclass(frozen=True)
class SolveOutcome:
    """One IPOPT run from one start."""

    z_start: np.ndarray
    z: np.ndarray
    x: np.ndarray
    solver_status: str
    iterations: int
    solve_time_s: float
    constraint_violation: float
    objective: float


def solve_from(problem: CalibrationProblem, z0: np.ndarray) -> SolveOutcome:
    """Run IPOPT from variables ``z0`` with the eigenvector of the eigenvalue nearest the target."""
    n, nf = problem.host.n_dof, len(problem.variables)
    v0, _ = problem.start_eigenvector(z0)
    c = np.concatenate([v0.real, v0.imag])
    x0 = np.concatenate([z0, v0.real, v0.imag])
    lbx, ubx = problem.bounds()
    m = 2 * n + 2
    solver = problem.solver
    t0 = time.perf_counter()
    try:
        sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=np.zeros(m), ubg=np.zeros(m), p=c)
        x = np.array(sol["x"]).ravel()
        objective = float(sol["f"])
    except RuntimeError:  # evaluation errors (NaN) end the run; treat as a failed start
        x, objective = x0, float("nan")
    t = time.perf_counter() - t0  # the stats hold no total time when print_time is off
    stats = solver.stats()
    return SolveOutcome(
        z_start=np.asarray(z0, dtype=float),
        z=x[:nf].copy(),
        x=x,
        solver_status=str(stats.get("return_status", "unknown")),
        iterations=int(stats.get("iter_count", -1)),
        solve_time_s=float(t),
        constraint_violation=constraint_violation(problem, x, c),
        objective=objective,
    )


def within_bounds(problem: CalibrationProblem, z: np.ndarray, rtol: float = 1e-9) -> bool:
    for v, x in zip(problem.variables, z):
        lo, hi = v.z_bounds
        slack = rtol * max(1.0, abs(lo), abs(hi))
        if not lo - slack <= x <= hi + slack:
            return False
    return True

