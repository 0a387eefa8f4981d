"""Characteristic polynomial of a drift family as polynomials in r; shifts; Hurwitz determinants.

Coefficient convention (numpy's): ``a[..., k]`` multiplies ``lambda**(N - k)``, ``a[..., 0]`` is
the leading coefficient. In nondimensional mass-normalised coordinates (see :mod:`.drift`)

    p(l; r) = det(l^2 I + l Dh(r) + Kh(r)) = det(M l^2 + D l + K) / (det(M) omega_ref^(2n))

is monic of exact degree N = 2n in l, and each coefficient is a polynomial in r of degree <= n
when D and K are affine in r.
"""

from __future__ import annotations

from dataclasses import dataclass
from math import comb

import casadi as ca
import numpy as np
from numpy.polynomial import chebyshev as C

from .drift import DriftFamily

EPS = float(np.finfo(float).eps)


@dataclass(frozen=True)
class DriftPolynomial:
    """p(l; r) with coefficient a_k(r) = polyval(r_coefficients[k], r).

    Parameters
    ----------
    r_coefficients
        (N + 1, d + 1) array: row k holds the monomial coefficients (highest power of r first) of
        the coefficient of l^(N - k); row 0 is [0, ..., 0, 1] (monic).
    r_degrees
        Exact degree in r of each row (-1 for an identically zero coefficient).
    """

    r_coefficients: np.ndarray
    r_degrees: tuple[int, ...]

    @property
    def degree(self) -> int:
        """Degree N in lambda."""
        return self.r_coefficients.shape[0] - 1

    def coefficients(self, r: np.ndarray) -> np.ndarray:
        """(len(r), N + 1) lambda-coefficients at the drift factors ``r``."""
        r = np.atleast_1d(np.asarray(r, dtype=float))
        # Horner in r for all rows at once.
        out = np.zeros((r.size, self.degree + 1))
        for col in self.r_coefficients.T:
            out = out * r[:, None] + col[None, :]
        return out


def drift_polynomial(family: DriftFamily) -> DriftPolynomial:
    """Symbolic characteristic polynomial (CasADi det and poly_coeff), coefficients exact in r."""
    r, Dh, Kh = family.symbolic
    n = family.n_dof
    lam = ca.SX.sym("lam")
    det = ca.det(lam**2 * ca.SX.eye(n) + lam * Dh + Kh)
    lam_coeffs = ca.poly_coeff(det, lam)
    N = 2 * n
    if lam_coeffs.numel() != N + 1:
        raise RuntimeError(f"characteristic polynomial has degree {lam_coeffs.numel() - 1}, expected {N}")
    rows = [ca.poly_coeff(lam_coeffs[k], r) for k in range(N + 1)]
    values = ca.Function("pc", [], rows)()
    rows_np = [np.array(values[f"o{k}"], dtype=float).ravel() for k in range(N + 1)]
    width = max(len(x) for x in rows_np)
    R = np.zeros((N + 1, width))
    degrees = []
    for k, row in enumerate(rows_np):
        R[k, width - len(row):] = row
        nz = np.flatnonzero(row)
        degrees.append(len(row) - 1 - int(nz[0]) if nz.size else -1)
    lead = R[0, -1]
    if degrees[0] != 0 or abs(lead - 1.0) > 1e-12:
        raise RuntimeError(f"characteristic polynomial is not monic (leading coefficient {R[0]})")
    return DriftPolynomial(r_coefficients=R / lead, r_degrees=tuple(degrees))


def numeric_coefficients(Dh: np.ndarray, Kh: np.ndarray) -> np.ndarray:
    """Coefficients of det(l^2 I + l Dh + Kh) from its values on the unit circle (FFT).

    An independent check of :func:`drift_polynomial`; it avoids np.poly(eigenvalues), which loses
    accuracy near defective (coalescing) eigenvalues. Works on stacks (..., n, n).
    """
    n = Dh.shape[-1]
    N = 2 * n
    m = N + 1
    z = np.exp(2j * np.pi * np.arange(m) / m)
    Ls = z[:, None, None] ** 2 * np.eye(n) + z[:, None, None] * Dh[..., None, :, :] + Kh[..., None, :, :]
    vals = np.linalg.det(Ls)  # (..., m)
    ascending = np.fft.fft(vals, axis=-1) / m  # p(z_k) = sum_j c_j z_k^j -> c_j = mean p(z_k) z_k^-j
    return np.real(ascending[..., ::-1])


def shift_matrix(N: int, beta: float) -> np.ndarray:
    """T with coeffs(p(l - beta)) = coeffs(p) @ T (numpy order, degree N)."""
    T = np.zeros((N + 1, N + 1))
    for k in range(N + 1):
        for j in range(k, N + 1):
            T[k, j] = comb(N - k, N - j) * (-beta) ** (j - k)
    return T


def hurwitz_matrices(a: np.ndarray, order: int | None = None) -> np.ndarray:
    """Leading ``order`` x ``order`` block of the Hurwitz matrix, H[i, j] = a_{2j - i + 1}.

    ``a`` has shape (..., N + 1) in numpy order; ``order`` defaults to N.
    """
    a = np.asarray(a, dtype=float)
    N = a.shape[-1] - 1
    order = N if order is None else order
    idx, valid = _hurwitz_index(N, order)
    return np.where(valid, a[..., idx], 0.0)


def _hurwitz_index(N: int, order: int) -> tuple[np.ndarray, np.ndarray]:
    """Coefficient index 2 j - i + 1 of Hurwitz-matrix entry (i, j) (clipped) and where it exists."""
    i, j = np.meshgrid(np.arange(order), np.arange(order), indexing="ij")
    idx = 2 * j - i + 1
    return np.clip(idx, 0, N), (idx >= 0) & (idx <= N)


def hurwitz_minors(a: np.ndarray) -> np.ndarray:
    """All leading principal minors Delta_1..Delta_N of the Hurwitz matrix, shape (..., N).

    With a_0 > 0 the polynomial is Hurwitz (all roots in Re < 0) iff all are > 0.
    """
    a = np.asarray(a, dtype=float)
    N = a.shape[-1] - 1
    H = hurwitz_matrices(a, N)
    return np.stack([np.linalg.det(H[..., :k, :k]) for k in range(1, N + 1)], axis=-1)


def hurwitz_degree_bound(r_degrees: tuple[int, ...]) -> int:
    """Upper bound of the r-degree of Delta_{N-1} (valid for any shift of the polynomial).

    A shift mixes a_k with a_0..a_{k-1}, so entry degrees are bounded by running maxima; the
    determinant's degree is at most the smaller of the row-wise and column-wise sums of the
    largest entry degree.
    """
    d = np.maximum.accumulate(np.maximum(np.array(r_degrees), 0))
    N = len(r_degrees) - 1
    order = N - 1
    idx, valid = _hurwitz_index(N, order)
    deg = np.where(valid, d[idx], -1)
    rows = int(np.maximum(deg, 0).max(axis=1).sum())
    cols = int(np.maximum(deg, 0).max(axis=0).sum())
    return min(rows, cols)


@dataclass(frozen=True)
class RootCheck:
    """Outcome of isolating the real roots of one polynomial in r on an interval.

    ``root_free`` is True only if the polynomial keeps one strict sign, by more than the
    rounding bound ``tolerance``, at both ends and at every critical point inside.
    """

    root_free: bool
    roots: tuple[float, ...]
    min_signed_value: float
    tolerance: float
    fit_residual: float


def chebyshev_nodes(interval: tuple[float, float], count: int) -> np.ndarray:
    """Chebyshev points of the first kind on ``interval`` (ascending)."""
    r1, r2 = interval
    x = np.cos(np.pi * (np.arange(count)[::-1] + 0.5) / count)
    return 0.5 * (r1 + r2) + 0.5 * (r2 - r1) * x


def check_root_free(values: np.ndarray, degree: int, interval: tuple[float, float]) -> RootCheck:
    """Fit values at :func:`chebyshev_nodes` by a Chebyshev series of ``degree`` and isolate roots.

    The polynomial has a real root in the interval iff its sign at the left end differs from its
    sign at the right end or at some interior critical point (between two roots there is a local
    extremum of the opposite sign; a double root is a critical point with value 0). Critical
    points are the real roots of the derivative (colleague-matrix eigenvalues); extra candidate
    points only make the test stricter.
    """
    values = np.asarray(values, dtype=float)
    m = values.size
    x = chebyshev_nodes((-1.0, 1.0), m)
    c = C.chebfit(x, values, degree)
    resid = float(np.abs(C.chebval(x, c) - values).max())
    scale = float(np.abs(values).max())
    # The least-squares residual over more nodes than the degree needs measures the rounding
    # noise of the evaluations; it sets the margin a sign must clear to count.
    tol = 10.0 * resid + 64.0 * EPS * float(np.abs(c).sum())
    if not resid <= 1e-6 * scale:
        # Either the polynomial is zero to rounding (e.g. Delta_{N-1} of an undamped model) or the
        # degree bound is wrong: in both cases nothing is certified.
        return RootCheck(False, (), float("nan"), tol, resid)
    r1, r2 = interval
    to_r = lambda t: 0.5 * (r1 + r2) + 0.5 * (r2 - r1) * t  # noqa: E731
    big = float(np.abs(c).max())
    ct = c.copy()
    nz = np.flatnonzero(np.abs(ct) > 1e-14 * big) if big > 0 else np.array([], dtype=int)
    ct = ct[: nz[-1] + 1] if nz.size else ct[:1]
    pts = [-1.0, 1.0]
    roots: list[float] = []
    if ct.size > 2:
        dr = C.chebroots(C.chebder(ct))
        pts += [float(t.real) for t in dr if abs(t.imag) < 1e-2 and -1.0 < t.real < 1.0]
    if ct.size > 1:
        pr = C.chebroots(ct)
        near = [float(t.real) for t in pr if abs(t.imag) < 1e-6 and -1.0 - 1e-9 <= t.real <= 1.0 + 1e-9]
        roots = sorted(to_r(min(max(t, -1.0), 1.0)) for t in near)
        pts += [t for t in near if -1.0 < t < 1.0]
    vals = C.chebval(np.array(pts), c)
    sign = np.sign(vals[0]) if vals[0] != 0 else 1.0
    signed = sign * vals
    min_signed = float(signed.min())
    root_free = bool(min_signed > tol)
    return RootCheck(
        root_free=root_free,
        roots=tuple(roots),
        min_signed_value=min_signed,
        tolerance=float(tol),
        fit_residual=resid,
    )
