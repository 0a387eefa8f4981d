"""Decay-rate certificates for arbitrarily fast variation of r: a common quadratic Lyapunov function.

With Ah(r) = A0 + r A1 affine (nondimensional, mass-normalised, see :mod:`.drift`), if P > 0 and
(A_v + beta I)^T P + P (A_v + beta I) < 0 at both vertices r_v of [r1, r2], the same inequality
holds for every convex combination, so V = z^T P z decays like exp(-2 beta tau) along any
trajectory of z' = Ah(r(tau)) z with r(tau) in the interval, however fast r varies. It is
sufficient only: an infeasible LMI proves nothing about instability.

Each solve uses cvxpy with Clarabel (SCS returned ``optimal_inaccurate`` on these LMIs). The
problem maximises the margin s in vertex expressions <= -s I over I <= P <= kappa I. A solve counts as
certified only if the returned P passes an independent numpy check (eigvalsh of P and of both
vertex expressions, strict with a rounding margin), whatever the status string says.
"""

from __future__ import annotations

import time
import warnings
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from ..core import Drift
from ..models.base import SymbolicModel
from ..progress import RunOptions, status
from .drift import DriftFamily
from .interval import drift_family
from .result import LMICertificate, LMISolve

SOLVER = "CLARABEL"
EPS = float(np.finfo(float).eps)


@dataclass(frozen=True)
class LMISettings:
    """Numerical settings of the vertex LMIs (nondimensional)."""

    max_condition: float = 1e4  # I <= P <= max_condition I; reported if reached
    rtol_decay: float = 1e-3  # bisection on beta (relative)
    width_tolerance: float = 1e-3  # bisection on the half width w
    max_half_width: float = 0.9


def _verify(P: np.ndarray, vertices: list[np.ndarray], beta: float) -> tuple[bool, float, float, tuple[float, ...]]:
    """Independent check of a returned P: (ok, min eig P, cond P, normalised vertex margins)."""
    P = 0.5 * (P + P.T)
    ev = np.linalg.eigvalsh(P)
    pmin, pmax = float(ev[0]), float(ev[-1])
    n = P.shape[0]
    margins = []
    ok = pmin > 0
    for A in vertices:
        Ab = A + beta * np.eye(n)
        L = Ab.T @ P + P @ Ab
        lmax = float(np.linalg.eigvalsh(0.5 * (L + L.T))[-1])
        # eigvalsh is backward stable: errors are a few eps ||L||.
        tol = 100 * n * EPS * 2 * np.linalg.norm(Ab, 2) * pmax
        ok = ok and lmax < -tol
        margins.append(lmax / pmax if pmax > 0 else float("nan"))
    return bool(ok), pmin, (pmax / pmin if pmin > 0 else float("inf")), tuple(margins)


def solve_vertex_lmi(
    family: DriftFamily, interval: tuple[float, float], beta: float, settings: LMISettings = LMISettings()
) -> LMISolve:
    """One feasibility solve at nondimensional decay rate ``beta`` on ``interval``."""
    import cvxpy as cp  # here, not at import: its 0.3 s import is paid only by runs that certify

    A0, A1 = family.affine_state_matrix(interval)
    vertices = [A0 + r * A1 for r in interval]
    n = A0.shape[0]
    I = np.eye(n)
    P = cp.Variable((n, n), symmetric=True)
    s = cp.Variable()
    # Maximising the margin s over a bounded set of P (I <= P <= kappa I) keeps the problem
    # strictly feasible and compact: Clarabel then returns 'optimal' with s* < 0 where a pure
    # feasibility problem near the boundary gave 'infeasible_inaccurate' or solver errors.
    cons = [P >> I, P << settings.max_condition * I]
    for A in vertices:
        Ab = A + beta * I
        cons.append(Ab.T @ P + P @ Ab << -s * I)
    prob = cp.Problem(cp.Maximize(s), cons)
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", UserWarning)  # the status string carries the information
            prob.solve(solver=cp.CLARABEL)
        stat = str(prob.status)
    except cp.error.SolverError:
        stat = "solver_error"
    dt = time.perf_counter() - t0
    w = family.reference_omega_rad_per_s
    if P.value is None:
        return LMISolve(tuple(map(float, interval)), float(beta * w), stat, False, None, None, (), dt)
    ok, pmin, cond, margins = _verify(np.asarray(P.value), vertices, beta)
    return LMISolve(tuple(map(float, interval)), float(beta * w), stat, ok, pmin, cond, margins, dt)


def _max_beta(
    family: DriftFamily, interval: tuple[float, float], settings: LMISettings, solves: list[LMISolve]
) -> float | None:
    """Largest certified nondimensional beta >= 0 on the interval by bisection (None if beta = 0 fails)."""
    first = solve_vertex_lmi(family, interval, 0.0, settings)
    solves.append(first)
    if not first.certified:
        return None
    # The frozen vertices bound beta from above: the LMI at a vertex implies its own decay rate.
    hi = float(-family.spectral_abscissa(np.array(interval)).max())
    lo = 0.0
    while hi - lo > settings.rtol_decay * hi:
        mid = 0.5 * (lo + hi)
        s = solve_vertex_lmi(family, interval, mid, settings)
        solves.append(s)
        lo, hi = (mid, hi) if s.certified else (lo, mid)
    return lo


def lyapunov_certificate(
    model: SymbolicModel,
    parameter: str | Drift,
    interval: tuple[float, float],
    values: Mapping[str, float] | None = None,
    reference_omega_rad_per_s: float | None = None,
    decay_rate_per_s: float = 0.0,
    settings: LMISettings = LMISettings(),
) -> LMISolve:
    """Common-Lyapunov certificate of ``decay_rate`` on ``interval`` for any time variation of r.

    Raises ValueError unless the state matrix is affine in the drift parameter.
    """
    fam = drift_family(model, parameter, values, reference_omega_rad_per_s)
    beta = decay_rate_per_s / fam.reference_omega_rad_per_s
    return solve_vertex_lmi(fam, tuple(map(float, interval)), beta, settings)


def widest_certified_interval(
    model: SymbolicModel,
    parameter: str | Drift,
    interval: tuple[float, float],
    values: Mapping[str, float] | None = None,
    reference_omega_rad_per_s: float | None = None,
    min_decay_rate_per_s: float = 0.0,
    settings: LMISettings = LMISettings(),
    options: RunOptions = RunOptions(quiet=True),
) -> LMICertificate:
    """LMI decay rate on ``interval`` and the widest [1 - w, 1 + w] certified for arbitrary variation.

    Parameters
    ----------
    interval
        Drift interval (factors) on which the certified decay rate is reported.
    min_decay_rate_per_s
        Decay rate the widest interval must be certified with (0: stability).
    settings
        Margins and bisection tolerances; ``settings.max_half_width`` caps w (must be < 1).
    """
    if not 0 < settings.max_half_width < 1:
        raise ValueError(f"max_half_width must lie in (0, 1), got {settings.max_half_width}")
    fam = drift_family(model, parameter, values, reference_omega_rad_per_s)
    w_ref = fam.reference_omega_rad_per_s
    fam.affine_state_matrix(interval)  # refuse clearly before any solve
    solves: list[LMISolve] = []
    status(f"LMI decay rate on {tuple(interval)} ({SOLVER})", options)
    beta_iv = _max_beta(fam, tuple(map(float, interval)), settings, solves)
    b_min = min_decay_rate_per_s / w_ref

    def ok(w: float) -> bool:
        s = solve_vertex_lmi(fam, (1.0 - w, 1.0 + w), b_min, settings)
        solves.append(s)
        return s.certified

    status("LMI widest interval around nominal", options)
    tol = settings.width_tolerance
    widest: float | None
    if ok(settings.max_half_width):
        widest = settings.max_half_width
    elif not ok(tol):
        widest = None
    else:
        lo, hi = tol, settings.max_half_width
        while hi - lo > tol:
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if ok(mid) else (lo, mid)
        widest = lo
    beta_w = None if widest is None else _max_beta(fam, (1.0 - widest, 1.0 + widest), settings, solves)
    return LMICertificate(
        parameter=fam.parameter,
        solver=SOLVER,
        reference_omega_rad_per_s=w_ref,
        interval=tuple(map(float, interval)),
        interval_certified=beta_iv is not None,
        interval_decay_rate_per_s=None if beta_iv is None else float(beta_iv * w_ref),
        min_decay_rate_per_s=float(min_decay_rate_per_s),
        widest_half_width=widest,
        widest_interval=None if widest is None else (1.0 - widest, 1.0 + widest),
        widest_decay_rate_per_s=None if beta_w is None else float(beta_w * w_ref),
        max_half_width=settings.max_half_width,
        width_tolerance=tol,
        solves=tuple(solves),
    )
