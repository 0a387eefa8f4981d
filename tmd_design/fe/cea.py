"""Complex eigenvalue analysis as a CEA run does it (Abaqus *COMPLEX FREQUENCY, Nastran SOL 107).

1. Real modes of (K_s, M) up to a cutoff frequency, by sparse shift-invert (``eigsh``, sigma just
   below zero so rigid-body modes do not make the factorisation singular); mass-normalised.
2. Projection of the full unsymmetric system on them: q = Phi eta, Phi^T M Phi = I.
3. Complex eigenvalues of the projected quadratic problem (dense, first-order form).
4. For every unstable mode, a check on the full model: the relative residual of
   (lambda^2 M + lambda D + K) x with x = Phi eta, and the eigenvalue of the full sparse pencil
   nearest to it (``eigs`` shift-invert on A z = lambda B z, A = [[0, I], [-K, -D]],
   B = diag(I, M)). Both numbers are reported, never assumed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla_dense
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from .model import FEModel


@dataclass(frozen=True)
class RealModes:
    """Mass-normalised real modes (columns of ``shapes``) and their frequencies [Hz]."""

    frequencies_hz: np.ndarray
    shapes: np.ndarray = field(repr=False)
    cutoff_hz: float
    cutoff_reached: bool


def real_modes(model: FEModel, max_frequency_hz: float, max_modes: int) -> RealModes:
    """Modes of (K_s, M) below ``max_frequency_hz`` (at most ``max_modes``)."""
    n = model.n_dof
    if n <= 400:  # small models: dense LAPACK is exact and faster than ARPACK
        k = int(min(max_modes, n))
        w2, V = sla_dense.eigh(model.K_s.toarray(), model.M.toarray())
        w2, V = w2[:k], V[:, :k]
    else:
        k = int(min(max_modes, n - 2))
        shift = -(2 * np.pi * 0.01 * max_frequency_hz) ** 2
        # a fixed start vector: ARPACK's random one makes the basis, and so the designer's path,
        # differ between runs at the 1e-9 level
        w2, V = sla.eigsh(model.K_s.tocsc(), k=k, M=model.M.tocsc(), sigma=shift, which="LM",
                          v0=np.ones(n) / np.sqrt(n))
        order = np.argsort(w2)
        w2, V = w2[order], V[:, order]
    f = np.sqrt(np.maximum(w2, 0.0)) / (2 * np.pi)
    keep = f <= max_frequency_hz
    reached = bool(np.any(~keep)) or k >= n - 2 or n <= 400 and k == n
    return RealModes(f[keep], V[:, keep], float(max_frequency_hz), reached)


@dataclass(frozen=True)
class ComplexMode:
    """One complex mode (Im lambda >= 0 of a conjugate pair)."""

    index: int
    eigenvalue: complex
    frequency_hz: float
    growth_rate_per_s: float
    damping_ratio: float  # -Re / |lambda| (modal convention)
    damping_ratio_abaqus: float  # -2 Re / |Im| (Abaqus / Nastran CEA "damping ratio")
    unstable: bool
    dominant_dofs: tuple[str, ...]
    shape: np.ndarray = field(repr=False)  # right shape on the full DOFs (complex)
    left_shape: np.ndarray = field(repr=False)  # left (adjoint) shape on the full DOFs


@dataclass(frozen=True)
class ModeCheck:
    """The projection of one mode checked on the full model."""

    index: int
    projected: complex
    full: complex | None
    relative_difference: float | None
    relative_residual: float
    message: str = ""


def complex_modes(model: FEModel, modes: RealModes, mu: float | None = None, n_dominant: int = 3) -> list[ComplexMode]:
    """Complex eigenvalues of the system projected on ``modes``, one per conjugate pair."""
    Phi = modes.shapes
    K = model.stiffness(mu)
    Kr, Dr = Phi.T @ (K @ Phi), model.projected_damping(Phi, mu)
    Mr = Phi.T @ (model.M @ Phi)
    m = Phi.shape[1]
    Minv = np.linalg.inv(Mr)
    A = np.block([[np.zeros((m, m)), np.eye(m)], [-Minv @ Kr, -Minv @ Dr]])
    lam, VL, VR = sla_dense.eig(A, left=True, right=True)
    out = []
    for i in np.argsort(-lam.real):
        if lam[i].imag < -1e-9 * max(1.0, abs(lam[i])):
            continue
        x = Phi @ VR[:m, i]
        y = Phi @ VL[m:, i].conj()  # adjoint displacement shape (velocity block of the left vector)
        x = x / x[np.argmax(np.abs(x))]
        y = y / (y[np.argmax(np.abs(y))] or 1.0)
        dom = tuple(model.dof_names[j] for j in np.argsort(-np.abs(x))[:n_dominant])
        l = complex(lam[i])
        wd = abs(l.imag)
        out.append(ComplexMode(len(out) + 1, l, wd / (2 * np.pi), l.real, -l.real / abs(l) if l else 0.0,
                               -2 * l.real / wd if wd > 0 else float("inf") * -np.sign(l.real), l.real > 0,
                               dom, x, y))
    return out


def check_mode(model: FEModel, mode: ComplexMode, mu: float | None = None) -> ModeCheck:
    """Residual of the projected mode on the full model and the full sparse eigenvalue near it."""
    lam, x = mode.eigenvalue, mode.shape
    K, D, M = model.stiffness(mu), model.damping(mu), model.M
    Dx = model.damping_times(x, mu)
    r = lam**2 * (M @ x) + lam * Dx + K @ x
    scale = abs(lam) ** 2 * np.linalg.norm(M @ x) + abs(lam) * np.linalg.norm(Dx) + np.linalg.norm(K @ x)
    residual = float(np.linalg.norm(r) / scale) if scale else float("nan")
    full, diff, msg = full_eigenvalue(M, D, K, lam, model.damping_low_rank)
    return ModeCheck(mode.index, lam, full, diff, residual, msg)


def full_eigenvalue(M, D, K, lam: complex, low_rank=None) -> tuple[complex | None, float | None, str]:
    """The full model's eigenvalue nearest ``lam`` and its relative distance from it (see
    :func:`full_eigenpair`; message instead when the solve fails)."""
    full, _, diff, msg = full_eigenpair(M, D, K, lam, low_rank=low_rank)
    return full, diff, msg


def full_eigenpair(M, D, K, lam: complex, vectors: bool = False, low_rank=None
                   ) -> tuple[complex | None, np.ndarray | None, float | None, str]:
    """The eigenvalue of the full pencil A z = lambda B z (A = [[0, I], [-K, -D]], B = diag(I, M))
    nearest ``lam``, by ARPACK shift-invert. (A - sigma B)^-1 is applied exactly through the n x n
    factorisation of Q = K + sigma D + sigma^2 M (for r = [r1; r2]: x = -Q^-1 (r2 + (D + sigma M) r1),
    v = r1 + sigma x): on a 16k-DOF model 0.7 s instead of 33 s for an LU of the 2n pencil. The
    symmetric-pattern ordering without pivoting suits these matrices; the caller's residual check
    would expose a bad factorisation. With ``vectors`` also the eigenvector's displacement part x.
    ``low_rank`` (U, c): a damping term U diag(c) U^T beside the sparse D (modal damping), applied by
    the Woodbury identity so nothing dense of size n x n is formed."""
    n = M.shape[0]
    sigma = complex(lam)
    try:
        Q = (K + sigma * D + sigma**2 * M).astype(complex).tocsc()
        lu = sla.splu(Q, permc_spec="MMD_AT_PLUS_A", diag_pivot_thresh=0.0, options=dict(SymmetricMode=True))
        DsM = (D + sigma * M).astype(complex).tocsr()
        U, c = low_rank if low_rank is not None else (np.zeros((n, 0)), np.zeros(0))
        if c.size:  # Q + sigma U C U^T: Woodbury with the small capacitance matrix
            QiU = np.column_stack([lu.solve(U[:, j].astype(complex)) for j in range(U.shape[1])])
            cap = np.linalg.inv(np.diag(1.0 / (sigma * c)) + U.T @ QiU)

        def solve(b):
            y = lu.solve(b)
            return y - QiU @ (cap @ (U.T @ y)) if c.size else y

        def lowrank_times(v):
            return U @ (c * (U.T @ v)) if c.size else 0.0

        def opinv(r):
            r = np.asarray(r).ravel()
            r1 = r[:n]
            x = -solve(r[n:] + DsM @ r1 + lowrank_times(r1))
            return np.concatenate([x, r1 + sigma * x])

        I = sp.identity(n, format="csr")
        A_sparse = sp.bmat([[None, I], [-K, -D]], format="csr").astype(complex)
        A = sla.LinearOperator((2 * n, 2 * n), dtype=complex, matvec=lambda v: A_sparse @ np.ravel(v) - np.concatenate(
            [np.zeros(n, complex), lowrank_times(np.ravel(v)[n:])])) if c.size else A_sparse
        B = sp.block_diag([I, M], format="csr").astype(complex)
        op = sla.LinearOperator((2 * n, 2 * n), matvec=opinv, dtype=complex)
        out = sla.eigs(A, k=1, M=B, sigma=sigma, OPinv=op, which="LM", return_eigenvectors=vectors, tol=1e-12,
                       v0=np.ones(2 * n, dtype=complex))
    except Exception as exc:  # noqa: BLE001 - a singular shift or ARPACK non-convergence is reported
        return None, None, None, f"full sparse eigensolve failed: {type(exc).__name__}"
    vals, vecs = out if vectors else (out, None)
    full = complex(vals[0])
    x = None if vecs is None else np.asarray(vecs[:n, 0])  # the displacement part of z = [x; lambda x]
    return full, x, float(abs(full - lam) / abs(full)), ""


def mode_table(modes: list[ComplexMode], unstable_only: bool = False) -> list[dict]:
    """Rows of the CEA table (summary.json, CSV)."""
    rows = []
    for m in modes:
        if unstable_only and not m.unstable:
            continue
        rows.append({"mode": m.index, "frequency_hz": m.frequency_hz, "growth_rate_per_s": m.growth_rate_per_s,
                     "damping_ratio": m.damping_ratio, "damping_ratio_abaqus": m.damping_ratio_abaqus,
                     "unstable": m.unstable, "dominant_dofs": list(m.dominant_dofs)})
    return rows


def participation(mode: ComplexMode, model: FEModel, dofs: list[str] | None = None) -> dict[str, float]:
    """|x_j y_j| normalised to 1 at its largest: how strongly a mass or spring at DOF j moves the
    eigenvalue (first-order sensitivity d lambda ~ y_j x_j), for ``dofs`` (default: all)."""
    xy = np.abs(mode.shape * mode.left_shape)
    top = float(np.max(xy)) or 1.0
    idx = range(model.n_dof) if dofs is None else [model.index(d) for d in dofs]
    return {model.dof_names[j]: float(xy[j] / top) for j in idx}
