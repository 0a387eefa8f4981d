"""The reduced host the designer works on: real modes plus a static attachment mode per TMD DOF.

A TMD acts at one physical DOF j. Coupled through the mode shapes alone (x_j = phi_j^T eta), the
attachment point is as stiff and as heavy as the retained modes make it, and truncation shows
there first. The correction adds the static attachment mode psi = K_s^{-1} e_j (the residual
flexibility at j) and changes coordinates so that x_j itself is a coordinate:

    T = [Phi - psi_hat e_j^T Phi, psi_hat],   psi_hat = psi / psi_j,

so row j of T is (0, ..., 0, 1) and a TMD attaches to the reduced model exactly as to any matrix
host, at the DOF of the same name. :func:`attachment_error` measures what it buys: the eigenvalue
of the TMD-equipped reduced model, with and without the correction, against the full sparse
model with the same TMD.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as sla

from ..models import SymbolicModel, matrix_model
from .cea import RealModes, full_eigenvalue
from .model import FEModel


@dataclass(frozen=True)
class Reduction:
    """Basis T (n x (m + a)) and the reduced matrices; generalised coordinates, then the attachment DOFs."""

    basis: np.ndarray = field(repr=False)
    M: np.ndarray = field(repr=False)
    D: np.ndarray = field(repr=False)
    K_s: np.ndarray = field(repr=False)
    K_f: np.ndarray = field(repr=False)
    D_f: np.ndarray | None = field(repr=False)
    dof_names: tuple[str, ...]
    n_modes: int
    attachment_dofs: tuple[str, ...]
    n_friction_vectors: int = 0
    n_mode_vectors: int = 0


def _augment(B: np.ndarray, X: np.ndarray, M, keep: int | None = None) -> np.ndarray:
    """``B`` extended by the part of span(X) M-orthogonal to it (M-orthonormal, largest first; at
    most ``keep`` vectors; none the basis already spans)."""
    import scipy.linalg as la

    R = X - B @ (B.T @ (M @ X))
    G = R.T @ (M @ R)
    w, U = la.eigh(0.5 * (G + G.T))
    ref = float(np.real(np.sum(X * (M @ X)))) or 1.0
    order = [i for i in np.argsort(-w) if w[i] > 1e-12 * ref][: keep]
    if not order:
        return B
    return np.hstack([B, R @ (U[:, order] / np.sqrt(w[order]))])


def reduce(model: FEModel, modes: RealModes, attachment_dofs: Sequence[str] = (), correction: bool = True,
           friction_vectors: int = 0, mode_vectors: Sequence[np.ndarray] = ()) -> Reduction:
    """Project ``model`` on the modes (+ static attachment modes when ``correction``), in coordinates
    where every attachment DOF is itself a coordinate (the last ``len(attachment_dofs)``).

    ``friction_vectors``: the basis also takes the static responses K_s^-1 K_f Phi to the friction
    forces of the modes (modal truncation augmentation), the most energetic first: the friction
    coupling acts at the contact, where truncated modes are least accurate (on the shipped disc
    model 5 vectors bring the unstable eigenvalue from 1.6e-4 to 5e-6 relative of the full model).
    Static modes enter through their part M-orthogonal to the basis (dropped when already spanned,
    e.g. when every mode is kept), so the basis stays well conditioned; then x_j = row_j(B) z is
    made a coordinate by splitting span(B) into the null space of those rows and the combination
    with unit value at each attachment DOF.

    ``mode_vectors``: complex shapes of the full model (its unstable modes, from a sparse
    eigensolve); their real and imaginary parts join the basis, and a Galerkin projection on a basis
    that spans an eigenvector has that eigenvalue exactly (the truncation error of the unstable
    eigenvalue drops from 5e-6 to rounding on the shipped disc model).
    """
    import scipy.linalg as la

    Phi = modes.shapes
    idx = [model.index(d) for d in attachment_dofs]
    B = Phi
    lu = None
    if friction_vectors or (correction and idx):
        shift = 1e-9 * abs(model.K_s.diagonal()).max()  # tiny shift: a free-free model stays solvable
        lu = sla.splu((model.K_s + shift * model.M).tocsc())
    if friction_vectors and model.K_f.nnz:
        B = _augment(B, lu.solve(model.K_f @ Phi), model.M, friction_vectors)
    n_friction = B.shape[1] - Phi.shape[1]
    if len(mode_vectors):
        X = np.column_stack([np.column_stack([v.real, v.imag]) for v in mode_vectors])
        B = _augment(B, X, model.M)
    n_vectors = B.shape[1] - Phi.shape[1] - n_friction
    if correction and idx:
        E = sp.csc_matrix((np.ones(len(idx)), (idx, range(len(idx)))), shape=(model.n_dof, len(idx)))
        B = _augment(B, lu.solve(E.toarray()), model.M)
    if idx:
        rows = B[idx, :]
        C = rows.T @ np.linalg.inv(rows @ rows.T)
        T = np.hstack([B @ la.null_space(rows), B @ C])
    else:
        T = B
    n_gen = T.shape[1] - len(idx)
    names = tuple(f"mode{i + 1}" for i in range(n_gen)) + tuple(attachment_dofs)

    def proj(A):
        return None if A is None else T.T @ (A @ T)
    # the damping's low-rank (modal) term is friction-free, so it joins D, not D_f
    return Reduction(T, proj(model.M), model.projected_damping(T, 0.0), proj(model.K_s), proj(model.K_f),
                     proj(model.D_f), names,
                     Phi.shape[1], tuple(attachment_dofs) if correction else (), n_friction, n_vectors)


def reduced_host(model: FEModel, red: Reduction, reference_masses: dict[str, float]) -> SymbolicModel:
    """The reduced model as a matrix host (``mu`` and ``stiffness_scale`` symbolic)."""
    host = matrix_model(_sym(red.M), red.D, _sym(red.K_s), red.K_f, model.mu, red.dof_names, D_f=red.D_f)
    return host.with_reference_masses(reference_masses,
                                      f"FE model of {model.n_dof} DOFs reduced to {red.n_modes} real modes"
                                      + (f" + {red.n_friction_vectors} friction vectors" if red.n_friction_vectors else "")
                                      + (f" + {red.n_mode_vectors} vectors of the full model's unstable modes"
                                         if red.n_mode_vectors else "")
                                      + (f" + static attachment modes at {', '.join(red.attachment_dofs)}"
                                         if red.attachment_dofs else ""))


def _sym(A: np.ndarray) -> np.ndarray:
    return 0.5 * (A + A.T)  # projected symmetric matrices are symmetric up to rounding


def modal_mass(model: FEModel, shape: np.ndarray, dof: str) -> float:
    """Effective mass of a mode at ``dof``: x^H M x / |x_j|^2 [kg] (1 / phi_j^2 for a
    mass-normalised real mode), the reference of a TMD's mass ratio on an FE host."""
    j = model.index(dof)
    return float(np.real(np.vdot(shape, model.M @ shape)) / abs(shape[j]) ** 2)


@dataclass(frozen=True)
class AttachmentError:
    """TMD-equipped eigenvalue nearest the target: reduced (with and without correction) and full."""

    dof: str
    full: complex | None
    corrected: complex
    uncorrected: complex
    error_corrected: float | None
    error_uncorrected: float | None


def attachment_error(model: FEModel, modes: RealModes, dof: str, m_kg: float, k_N_per_m: float, d_N_s_per_m: float,
                     target: complex, friction_vectors: int = 0, mode_vectors: Sequence[np.ndarray] = ()
                     ) -> AttachmentError:
    """Measure the attachment correction on one TMD (relative eigenvalue error against the full model),
    on the basis ``reduce`` builds from the same modes and vectors."""
    j = model.index(dof)
    lam = {}
    for corr in (True, False):
        red = reduce(model, modes, [dof], corr, friction_vectors, mode_vectors)
        row = red.basis[j]  # coupling vector: x_j = row . eta
        K = red.K_s * 1.0 + model.mu * red.K_f
        D = red.D + (model.mu * red.D_f if red.D_f is not None else 0.0)
        lam[corr] = _nearest(_with_tmd_dense(red.M, D, K, row, m_kg, k_N_per_m, d_N_s_per_m), target)
    Mf, Df, Kf = model.with_tmds([(dof, m_kg, k_N_per_m, d_N_s_per_m)])
    full, _, _ = full_eigenvalue(Mf, Df, Kf, lam[True], model.padded_low_rank(1))
    def err(v):
        return None if full is None else float(abs(v - full) / abs(full))
    return AttachmentError(dof, full, lam[True], lam[False], err(lam[True]), err(lam[False]))


def _with_tmd_dense(M, D, K, row, m, k, d):
    n = M.shape[0]
    out = []
    for A, c in ((M, None), (D, d), (K, k)):
        B = np.zeros((n + 1, n + 1))
        B[:n, :n] = A
        if c is None:
            B[n, n] = m
        else:
            v = np.append(row, -1.0)
            B += c * np.outer(v, v)
        out.append(B)
    return out


def _nearest(mats, target: complex) -> complex:
    M, D, K = mats
    n = M.shape[0]
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-np.linalg.solve(M, K), -np.linalg.solve(M, D)]])
    lam = np.linalg.eigvals(A)
    return complex(lam[np.argmin(np.abs(lam - target))])
