"""Frozen-time interval certificate: spectral abscissa <= -beta for every r in [r1, r2].

Argument. The characteristic polynomial is monic of fixed degree N = 2n in lambda with
coefficients polynomial in r, so its roots move continuously with r. If the shifted polynomial
q(l; r) = p(l - beta; r) is Hurwitz at one r and some root had Re >= 0 elsewhere in the interval,
a root would lie on the imaginary axis at some r*: either l = 0, so the constant coefficient
q(0; r*) = 0, or a pair +-i w, so Delta_{N-1}(r*) = 0 (Orlando: Delta_{N-1} is, up to sign, the
product of all pair sums l_i + l_j). Conversely both are non-zero wherever q is Hurwitz, so the
test is exact up to rounding, and bisection on beta converges to -max_r spectral abscissa.

Root isolation fits each polynomial in r by a Chebyshev series of known degree at Chebyshev
nodes (least squares over twice the needed nodes, the residual measuring rounding noise) and
checks signs at both ends and at all critical points (colleague-matrix roots of the derivative).
Soundness is up to floating-point rounding (estimated, not enclosed by interval arithmetic).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np
from scipy.optimize import minimize_scalar

from ..core import Drift
from ..models.base import SymbolicModel
from .drift import DriftFamily, default_reference_omega
from .polynomial import (
    DriftPolynomial,
    RootCheck,
    check_root_free,
    chebyshev_nodes,
    drift_polynomial,
    hurwitz_degree_bound,
    hurwitz_matrices,
    hurwitz_minors,
    shift_matrix,
)
from .result import DecayRateCertificate, GridDecayRate, IntervalCertificate, RootSummary


def drift_family(
    model: SymbolicModel,
    parameter: str | Drift,
    values: Mapping[str, float] | None = None,
    reference_omega_rad_per_s: float | None = None,
) -> DriftFamily:
    """The drift family ``parameter = r * base``.

    ``parameter`` is a factor :class:`~tmd_design.core.Drift` or a name resolved by
    :meth:`Drift.resolve` (``ky_drift``: the model's drift target); the reference frequency
    defaults to the largest natural frequency.
    """
    values = dict(values or {})
    drift = parameter if isinstance(parameter, Drift) else Drift.resolve(parameter, model.drift_target)
    w = reference_omega_rad_per_s
    w = default_reference_omega(model, values) if w is None else float(w)
    return DriftFamily(model=model, drift=drift, values=values, reference_omega_rad_per_s=w)


def _check_interval(interval: tuple[float, float]) -> tuple[float, float]:
    r1, r2 = map(float, interval)
    if not (np.isfinite(r1) and np.isfinite(r2) and r1 < r2):
        raise ValueError(f"interval must be finite with r1 < r2, got {interval}")
    return r1, r2


@dataclass(frozen=True)
class PreparedInterval:
    """Everything about one (family, interval) that does not depend on beta; ``check`` is cheap."""

    family: DriftFamily = field(repr=False)
    interval: tuple[float, float]
    polynomial: DriftPolynomial = field(repr=False)
    hurwitz_degree: int
    constant_degree: int
    hurwitz_coefficients: np.ndarray = field(repr=False)  # lambda-coefficients at Hurwitz nodes
    constant_coefficients: np.ndarray = field(repr=False)  # ... at constant-coefficient nodes
    point_coefficients: np.ndarray = field(repr=False)  # ... at point_r
    point_r: float
    point_abscissa: float  # nondimensional, LAPACK
    point_tolerance: float

    def check(self, beta: float) -> IntervalCertificate:
        """Certificate for the nondimensional decay rate ``beta``."""
        N = self.polynomial.degree
        T = shift_matrix(N, beta)
        w = self.family.reference_omega_rad_per_s
        qp = self.point_coefficients @ T
        lapack_ok = self.point_abscissa + beta < -self.point_tolerance
        routh_ok = bool(np.all(hurwitz_minors(qp) > 0))
        qc = self.constant_coefficients @ T
        const = check_root_free(qc[:, N], self.constant_degree, self.interval)
        qh = self.hurwitz_coefficients @ T
        H = np.linalg.det(hurwitz_matrices(qh, N - 1))
        hur = check_root_free(H, self.hurwitz_degree, self.interval)
        if not lapack_ok:
            reason = (
                f"spectral abscissa {self.point_abscissa * w:.6g} 1/s at r = {self.point_r:g} "
                f"is not below {-beta * w if beta else 0.0:.6g} 1/s"
            )
        elif not routh_ok:
            reason = f"Hurwitz minors at r = {self.point_r:g} not all positive (disagrees with LAPACK)"
        elif not const.root_free:
            reason = "constant coefficient of the shifted polynomial vanishes in the interval"
        elif not hur.root_free:
            reason = "Hurwitz determinant Delta_(N-1) of the shifted polynomial vanishes in the interval"
        else:
            reason = "certified"
        return IntervalCertificate(
            parameter=self.family.parameter,
            interval=self.interval,
            reference_omega_rad_per_s=w,
            decay_rate_per_s=float(beta * w),
            certified=reason == "certified",
            reason=reason,
            point_r=self.point_r,
            point_spectral_abscissa_per_s=float(self.point_abscissa * w),
            constant_coefficient=_summary(const, self.constant_degree),
            hurwitz_determinant=_summary(hur, self.hurwitz_degree),
        )


def _summary(c: RootCheck, degree: int) -> RootSummary:
    return RootSummary(c.root_free, c.roots, c.min_signed_value, c.tolerance, degree)


def prepare_interval(
    family: DriftFamily, interval: tuple[float, float], polynomial: DriftPolynomial | None = None
) -> PreparedInterval:
    """Precompute nodes and coefficients for repeated checks on one interval."""
    r1, r2 = _check_interval(interval)
    poly = drift_polynomial(family) if polynomial is None else polynomial
    dh = hurwitz_degree_bound(poly.r_degrees)
    dc = max(max(poly.r_degrees), 0)
    # Twice the nodes a fit of that degree needs: the surplus measures rounding noise.
    rh = chebyshev_nodes((r1, r2), 2 * dh + 2)
    rc = chebyshev_nodes((r1, r2), 2 * dc + 2)
    A = family.state_matrices(np.array([r1]))
    ev = np.linalg.eigvals(A[0])
    return PreparedInterval(
        family=family,
        interval=(r1, r2),
        polynomial=poly,
        hurwitz_degree=dh,
        constant_degree=dc,
        hurwitz_coefficients=poly.coefficients(rh),
        constant_coefficients=poly.coefficients(rc),
        point_coefficients=poly.coefficients(np.array([r1]))[0],
        point_r=r1,
        point_abscissa=float(ev.real.max()),
        # LAPACK's error at a non-defective eigenvalue is a few eps |lambda|.
        point_tolerance=float(1e3 * np.finfo(float).eps * max(1.0, np.abs(ev).max())),
    )


def certify_interval(
    model: SymbolicModel,
    parameter: str | Drift,
    interval: tuple[float, float],
    values: Mapping[str, float] | None = None,
    reference_omega_rad_per_s: float | None = None,
    decay_rate_per_s: float = 0.0,
) -> IntervalCertificate:
    """Certify spectral abscissa <= -decay_rate for all ``parameter = r * base``, r in ``interval``.

    Parameters
    ----------
    model
        Symbolic model with M independent of, and D, K affine in, ``parameter``.
    parameter
        Drifting parameter (name or factor :class:`~tmd_design.core.Drift`); ``interval`` is in
        factors of its base value (``values`` or nominal).
    values
        Values overriding the model's nominal parameters.
    reference_omega_rad_per_s
        Reference frequency of the nondimensional time.
    decay_rate_per_s
        The decay rate beta to certify (0: plain stability).
    """
    fam = drift_family(model, parameter, values, reference_omega_rad_per_s)
    return prepare_interval(fam, interval).check(decay_rate_per_s / fam.reference_omega_rad_per_s)


def decay_rate_bisection(prepared: PreparedInterval, rtol: float = 1e-7) -> DecayRateCertificate:
    """Largest certified beta by bisection between 0 and -spectral abscissa at one point."""
    w = prepared.family.reference_omega_rad_per_s
    first = prepared.check(0.0)
    base = dict(
        parameter=prepared.family.parameter,
        interval=prepared.interval,
        reference_omega_rad_per_s=w,
        rtol=float(rtol),
    )
    if not first.certified:
        return DecayRateCertificate(
            certified=False, decay_rate_per_s=None, upper_bound_per_s=None, iterations=1,
            reason=f"not stable on the whole interval: {first.reason}", certificate=first, **base,
        )
    r_worst, a_worst = worst_point(prepared.family, prepared.interval)
    lo, hi = 0.0, -a_worst  # no beta above a point's own decay rate can pass
    best, it = first, 1
    while hi - lo > rtol * hi and it < 200:
        mid = 0.5 * (lo + hi)
        cert = prepared.check(mid)
        it += 1
        if cert.certified:
            lo, best = mid, cert
        else:
            hi = mid
    upper = -a_worst * w
    if lo * w > upper * (1 + 1e-12) + 1e-300:
        return DecayRateCertificate(
            certified=False, decay_rate_per_s=None, upper_bound_per_s=upper, iterations=it,
            reason=(f"certificate {lo * w:.10g} 1/s contradicts the LAPACK decay rate {upper:.10g} 1/s at "
                    f"r = {r_worst:.8g} (rounding): not certified"), certificate=best,
            upper_bound_at_r=r_worst, rejected_per_s=float(hi * w), **base)
    return DecayRateCertificate(
        certified=True, decay_rate_per_s=float(lo * w), upper_bound_per_s=float(upper),
        iterations=it, reason="certified", certificate=best, upper_bound_at_r=r_worst,
        rejected_per_s=float(hi * w), **base,
    )


def worst_point(family: DriftFamily, interval: tuple[float, float], n: int = 201, top: int = 4) -> tuple[float, float]:
    """(r, nondimensional spectral abscissa) of the worst point found on the interval: a uniform
    grid, then a bounded scalar maximisation around each of its ``top`` worst local maxima. A LAPACK
    value at a point, so minus it is a proven upper bound of the decay rate."""
    r1, r2 = _check_interval(interval)
    r = np.linspace(r1, r2, n)
    a = family.spectral_abscissa(r)
    peaks = [i for i in range(n) if (i == 0 or a[i] >= a[i - 1]) and (i == n - 1 or a[i] >= a[i + 1])]
    best_r, best_a = float(r[int(np.argmax(a))]), float(a.max())
    h = (r2 - r1) / (n - 1)
    for i in sorted(peaks, key=lambda j: -a[j])[:top]:
        lo, hi = max(r1, r[i] - h), min(r2, r[i] + h)
        res = minimize_scalar(lambda x: -float(family.spectral_abscissa(np.array([x]))[0]), bounds=(lo, hi),
                              method="bounded", options={"xatol": 1e-12 * (r2 - r1)})
        if -res.fun > best_a:
            best_r, best_a = float(res.x), float(-res.fun)
    return best_r, best_a


def certified_decay_rate(
    model: SymbolicModel,
    parameter: str | Drift,
    interval: tuple[float, float],
    values: Mapping[str, float] | None = None,
    reference_omega_rad_per_s: float | None = None,
    rtol: float = 1e-7,
    grid_points: int | None = None,
) -> DecayRateCertificate:
    """Certified frozen-time decay rate over the interval, optionally with a LAPACK grid reference.

    Returns ``certified=False`` (decay rate None) when the spectral abscissa is >= 0 somewhere,
    including the neutral (undamped) case.
    """
    fam = drift_family(model, parameter, values, reference_omega_rad_per_s)
    cert = decay_rate_bisection(prepare_interval(fam, interval), rtol)
    if grid_points:
        cert = replace(cert, grid=grid_decay_rate(fam, interval, grid_points))
    return cert


def grid_decay_rate(family: DriftFamily, interval: tuple[float, float], n_points: int = 20001) -> GridDecayRate:
    """-max of the LAPACK spectral abscissa over ``n_points`` equally spaced r (1/s)."""
    r1, r2 = _check_interval(interval)
    r = np.linspace(r1, r2, int(n_points))
    alpha = family.spectral_abscissa(r) * family.reference_omega_rad_per_s
    k = int(np.argmax(alpha))
    return GridDecayRate(
        n_points=int(n_points), decay_rate_per_s=float(-alpha[k]), worst_r=float(r[k]),
        r=r, spectral_abscissa_per_s=alpha,
    )


def widest_stable_half_width(
    family: DriftFamily,
    max_half_width: float = 0.9,
    tolerance: float = 1e-4,
    polynomial: DriftPolynomial | None = None,
) -> float | None:
    """Largest w with frozen-time stability certified on [1 - w, 1 + w] (bisection); None if r = 1 is unstable."""
    poly = drift_polynomial(family) if polynomial is None else polynomial
    if family.spectral_abscissa(np.array([1.0]))[0] >= 0:
        return None
    ok = lambda w: prepare_interval(family, (1.0 - w, 1.0 + w), poly).check(0.0).certified  # noqa: E731
    if ok(max_half_width):
        return float(max_half_width)
    lo, hi = 0.0, float(max_half_width)
    while hi - lo > tolerance:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if ok(mid) else (lo, mid)
    return lo

