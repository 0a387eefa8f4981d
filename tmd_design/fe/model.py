"""A sparse finite-element host: M q'' + (D + mu D_f) q' + (K_s + mu K_f) q = 0.

K_f is the friction stiffness per unit friction coefficient. From two exports of a CEA model it is
``K_f = (K(mu0) - K(0)) / mu0`` (the same for a mu-dependent damping matrix D_f); an FE code that
writes the friction contribution separately gives it directly.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from .io import MatrixFile, MatrixFileError

SYMMETRY_RTOL = 1e-8


@dataclass(frozen=True)
class FEModel:
    """The full sparse model (CSR matrices of one size, DOF names in matrix order)."""

    M: sp.csr_matrix = field(repr=False)
    D: sp.csr_matrix = field(repr=False)
    K_s: sp.csr_matrix = field(repr=False)
    K_f: sp.csr_matrix = field(repr=False)
    mu: float
    dof_names: tuple[str, ...]
    D_f: sp.csr_matrix | None = field(default=None, repr=False)
    coordinates: np.ndarray | None = field(default=None, repr=False)
    # modal damping as a low-rank term U diag(c) U^T of the damping (U = M Phi, c = 2 zeta omega)
    damping_low_rank: tuple[np.ndarray, np.ndarray] | None = field(default=None, repr=False)

    def damping_times(self, X: np.ndarray, mu: float | None = None) -> np.ndarray:
        """The whole damping (sparse part and low-rank term) times ``X``."""
        out = self.damping(mu) @ X
        if self.damping_low_rank is not None:
            U, c = self.damping_low_rank
            out = out + U @ (c[:, None] * (U.T @ X) if np.ndim(X) == 2 else c * (U.T @ X))
        return out

    def projected_damping(self, T: np.ndarray, mu: float | None = None) -> np.ndarray:
        """T^T D T of the whole damping."""
        return T.T @ self.damping_times(T, mu)

    @property
    def n_dof(self) -> int:
        return self.M.shape[0]

    def stiffness(self, mu: float | None = None, stiffness_scale: float = 1.0) -> sp.csr_matrix:
        return (stiffness_scale * self.K_s + (self.mu if mu is None else mu) * self.K_f).tocsr()

    def damping(self, mu: float | None = None) -> sp.csr_matrix:
        if self.D_f is None:
            return self.D
        return (self.D + (self.mu if mu is None else mu) * self.D_f).tocsr()

    def with_tmds(self, tmds, stiffness_scale: float = 1.0) -> tuple[sp.csc_matrix, sp.csc_matrix, sp.csc_matrix]:
        """M, D, K of the full model with TMDs ``(dof, m_kg, k_N_per_m, d_N_s_per_m)`` as extra DOFs
        (after the model's own), each a mass joined to its DOF by a spring and a damper."""
        n, a = self.n_dof, len(tmds)
        N = n + a

        def pad(A):
            return sp.bmat([[A, None], [None, sp.csc_matrix((a, a))]], format="csc")

        # (the modal-damping low-rank term, if any, is returned by padded_low_rank, not in D)
        M = pad(self.M) + sp.csc_matrix(([t[1] for t in tmds], (range(n, N), range(n, N))), shape=(N, N))
        D, K = pad(self.damping()), pad(self.stiffness(stiffness_scale=stiffness_scale))
        for i, (dof, _, k, d) in enumerate(tmds):
            v = sp.csc_matrix(([1.0, -1.0], ([self.index(dof), n + i], [0, 0])), shape=(N, 1))
            D = D + d * (v @ v.T)
            K = K + k * (v @ v.T)
        return M.tocsc(), D.tocsc(), K.tocsc()

    def padded_low_rank(self, extra: int) -> tuple[np.ndarray, np.ndarray] | None:
        """The damping's low-rank term on a model with ``extra`` DOFs appended (TMDs)."""
        if self.damping_low_rank is None:
            return None
        U, c = self.damping_low_rank
        return np.vstack([U, np.zeros((extra, U.shape[1]))]), c

    def index(self, dof: str) -> int:
        try:
            return self.dof_names.index(dof)
        except ValueError:
            import difflib

            close = difflib.get_close_matches(dof, self.dof_names, n=1, cutoff=0.6)
            hint = f"; did you mean '{close[0]}'?" if close else ""
            raise KeyError(f"unknown DOF '{dof}' of the {self.n_dof}-DOF FE model{hint}") from None


def aligned(files: dict[str, MatrixFile], names: tuple[str, ...] | None) -> tuple[dict[str, sp.csr_matrix], tuple[str, ...]]:
    """The matrices on one DOF order: the files' own names (the first file's order; a file with a
    subset of the DOFs is padded with zeros) or ``names`` / ``q1..qn`` for files without names."""
    labelled = {k: f for k, f in files.items() if f.dof_names is not None}
    if not labelled:
        n = next(iter(files.values())).matrix.shape[0]
        for k, f in files.items():
            if f.matrix.shape[0] != n:
                raise MatrixFileError(f"{f.path}: {f.matrix.shape[0]} DOFs, the other matrices have {n}")
        return {k: f.matrix for k, f in files.items()}, names or tuple(f"q{i + 1}" for i in range(n))
    order: list[str] = list(next(iter(labelled.values())).dof_names)
    for f in labelled.values():
        order += [d for d in f.dof_names if d not in set(order)]
    pos = {d: i for i, d in enumerate(order)}
    out = {}
    for k, f in files.items():
        if f.dof_names is None:
            if f.matrix.shape[0] != len(order):
                raise MatrixFileError(f"{f.path}: {f.matrix.shape[0]} DOFs without names; the labelled files have {len(order)}")
            out[k] = f.matrix
            continue
        idx = np.array([pos[d] for d in f.dof_names])
        coo = f.matrix.tocoo()
        out[k] = sp.csr_matrix((coo.data, (idx[coo.row], idx[coo.col])), shape=(len(order), len(order)))
    return out, tuple(order)


def check(model: FEModel, where: dict[str, str]) -> None:
    """Sizes, finiteness, M symmetric positive definite, K_s symmetric (MatrixFileError naming the file)."""
    n = model.n_dof
    mats = {"M": model.M, "D": model.D, "K_s": model.K_s, "K_f": model.K_f}
    if model.D_f is not None:
        mats["D_f"] = model.D_f
    for k, A in mats.items():
        if A.shape != (n, n):
            raise MatrixFileError(f"{where.get(k, k)}: shape {A.shape}, M is ({n}, {n})")
        if not np.all(np.isfinite(A.data)):
            raise MatrixFileError(f"{where.get(k, k)}: holds non-finite values")
    for k in ("M", "K_s"):
        A = mats[k]
        asym = sla.norm(A - A.T) if A.nnz else 0.0
        scale = sla.norm(A) if A.nnz else 1.0
        if asym > SYMMETRY_RTOL * scale:
            raise MatrixFileError(f"{where.get(k, k)}: {k} must be symmetric (relative asymmetry {asym / scale:.2e}); "
                                  "put the unsymmetric friction part in K_f")
    diag = model.M.diagonal()
    if np.any(diag <= 0):
        raise MatrixFileError(f"{where.get('M', 'M')}: the mass matrix has {int(np.sum(diag <= 0))} non-positive "
                              "diagonal entries (massless DOFs: condense them out before export)")
    try:  # the smallest eigenvalue, by shift-invert just below zero: positive means positive definite
        shift = -1e-6 * float(np.max(diag))
        lam = sla.eigsh(model.M, k=1, sigma=shift, which="LM", return_eigenvectors=False)
    except Exception as exc:  # noqa: BLE001 - a singular factorisation means not positive definite
        raise MatrixFileError(f"{where.get('M', 'M')}: the mass matrix is not positive definite ({type(exc).__name__})") from None
    if lam[0] <= 0:
        raise MatrixFileError(f"{where.get('M', 'M')}: the mass matrix is not positive definite "
                              f"(smallest eigenvalue {lam[0]:.3g})")
