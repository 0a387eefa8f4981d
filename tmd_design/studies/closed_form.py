"""Closed-form stability boundaries of the 2-DOF friction oscillator (no TMD).

With M = m I the characteristic polynomial det(M l^2 + D l + K) / m^2 is the quartic

    l^4 + a1 l^3 + a2 l^2 + a3 l + a4,
    a1 = (dx + dy)/m, a2 = (K11 + K22)/m + dx dy/m^2, a3 = (dx K22 + dy K11)/m^2, a4 = det K/m^2.

* Undamped (a1 = a3 = 0): with s = l^2 it is biquadratic, s^2 + a2 s + a4 = 0, and flutter sets in
  where the discriminant a2^2 - 4 a4 = ((K11 - K22)^2 + 4 K12 K21)/m^2 changes sign (divergence
  where a4 = det K / m^2 changes sign).
* Damped: Routh-Hurwitz; with all a_i > 0 the quartic is stable iff
  H3 = a1 a2 a3 - a3^2 - a1^2 a4 > 0.

Friction enters only K12, hence only a4 (affine in mu): both boundaries are linear in mu, and
mu_crit has an explicit formula. Every stiffness enters K affinely, so the discriminant and H3 are
polynomials of degree <= 2 in kx, ky or kc (degree <= 3 in a damper), whose roots are computed
from exact coefficients.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping

import numpy as np
from scipy.optimize import brentq

from ..parameters import ParameterSpace

DAMPING = ("dx_N_s_per_m", "dy_N_s_per_m")


def quartic_coefficients(M: np.ndarray, D: np.ndarray, K: np.ndarray) -> np.ndarray:
    """[a1, a2, a3, a4] of the monic quartic for M = m I, D diagonal (stacks allowed)."""
    m = M[..., 0, 0]
    dx, dy = D[..., 0, 0], D[..., 1, 1]
    K11, K12, K21, K22 = K[..., 0, 0], K[..., 0, 1], K[..., 1, 0], K[..., 1, 1]
    a1 = (dx + dy) / m
    a2 = (K11 + K22) / m + dx * dy / m**2
    a3 = (dx * K22 + dy * K11) / m**2
    a4 = (K11 * K22 - K12 * K21) / m**2
    return np.stack([a1, a2, a3, a4], axis=-1)


def undamped_discriminant(c: np.ndarray) -> np.ndarray:
    return c[..., 1] ** 2 - 4 * c[..., 3]


def hurwitz_h3(c: np.ndarray) -> np.ndarray:
    a1, a2, a3, a4 = (c[..., i] for i in range(4))
    return a1 * a2 * a3 - a3**2 - a1**2 * a4


def critical_friction(m: float, K11: float, K22: float, K12_0: float, K21: float, N_stiffness: float,
                      dx: float = 0.0, dy: float = 0.0) -> float:
    """Explicit critical friction coefficient (K12 = K12_0 + mu N_stiffness).

    Undamped: discriminant = 0, mu = -((K11 - K22)^2 + 4 K12_0 K21) / (4 K21 N_stiffness).
    Damped: H3 = 0, with a4 = (K11 K22 - K12_0 K21 - mu N_stiffness K21) / m^2.
    Returns nan if friction cannot destabilise (wrong sign of K21 N_stiffness).
    """
    if dx == 0.0 and dy == 0.0:
        mu = -((K11 - K22) ** 2 + 4 * K12_0 * K21) / (4 * K21 * N_stiffness)
    else:
        a1 = (dx + dy) / m
        a2 = (K11 + K22) / m + dx * dy / m**2
        a3 = (dx * K22 + dy * K11) / m**2
        a4_needed = (a1 * a2 * a3 - a3**2) / a1**2
        mu = (K11 * K22 - K12_0 * K21 - a4_needed * m**2) / (K21 * N_stiffness)
    return float(mu) if mu >= 0 else float("nan")


def _boundary_function(space: ParameterSpace, parameter: str, overrides: Mapping[str, float]) -> tuple[Callable, str]:
    Pn = space.batch(None, overrides)[0]
    p_idx = {n: i for i, n in enumerate(space.model.parameter_names)}
    damped_nominal = any(Pn[p_idx[d]] != 0 for d in DAMPING)
    damped = damped_nominal or parameter in DAMPING

    def coeffs(x: np.ndarray) -> np.ndarray:
        P = space.batch({parameter: x}, overrides)
        Ms, Ds, Ks = space.model.matrices_batch(P)
        return quartic_coefficients(Ms, Ds, Ks)

    if damped:
        return (lambda x: hurwitz_h3(coeffs(x))), "Routh-Hurwitz H3 = a1 a2 a3 - a3^2 - a1^2 a4 = 0"
    return (lambda x: undamped_discriminant(coeffs(x))), "discriminant a2^2 - 4 a4 = 0 of the biquadratic"


def closed_form_boundaries(space: ParameterSpace, parameter: str, lo: float, hi: float,
                           overrides: Mapping[str, float]) -> dict | None:
    """Exact flutter boundaries in [lo, hi] for the 2-DOF friction oscillator, or None.

    The boundary function is a polynomial of degree <= 3 in the swept parameter; it is
    interpolated exactly at Chebyshev nodes (degree 6 fit, residual checked) and its real roots
    in the range are kept.
    """
    if space.model.family != "friction_2dof" or space.tmds:
        return None
    if parameter not in space.model.parameter_names or parameter in ("m_kg", "alpha_deg"):
        return None
    f, method = _boundary_function(space, parameter, overrides)
    nodes = np.polynomial.chebyshev.chebpts2(8) * (hi - lo) / 2 + (hi + lo) / 2
    cheb = np.polynomial.Chebyshev.fit(nodes, f(nodes), deg=6, domain=[lo, hi])
    check = np.linspace(lo, hi, 17)
    resid = np.max(np.abs(cheb(check) - f(check))) / max(1.0, np.max(np.abs(f(check))))
    if resid > 1e-9:
        return None
    cheb = cheb.trim(tol=1e-12 * max(1.0, np.max(np.abs(cheb.coef))))
    roots = cheb.roots()
    real = sorted(float(r.real) for r in roots if abs(r.imag) < 1e-9 * max(1.0, abs(r)) and lo <= r.real <= hi)
    # Polish each root on the exact function (Newton on the polynomial is exact-coefficient).
    polished = []
    for r in real:
        h = 1e-6 * max(1.0, abs(r))
        a, b = max(lo, r - h), min(hi, r + h)
        fa, fb = float(f(np.array([a]))[0]), float(f(np.array([b]))[0])
        polished.append(float(brentq(lambda x: float(f(np.array([x]))[0]), a, b, xtol=1e-15 * max(1, abs(r)))) if fa * fb < 0 else r)
    return {"method": method, "critical_values": polished}
