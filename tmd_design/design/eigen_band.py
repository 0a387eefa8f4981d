"""The eigenvalues that can become active, and their exact derivatives with respect to the design.

For one scenario, LAPACK gives the eigenvalues lambda and right eigenvectors V of the state matrix
A = [[0, I], [-M^-1 K, -M^-1 D]]; the left eigenvectors are the rows of W = V^-1 (so that
W V = I). The *band* is the ``band`` eigenvalues of the upper half plane with the largest real
parts (a conjugate pair counts once, a real eigenvalue once): the only ones a small design change
can make the spectral abscissa.

First-order perturbation of a simple eigenvalue of the quadratic pencil (M l^2 + D l + K) q = 0,
with q the displacement half of the right vector and z = w2 M^-1 (w2 the velocity half of the left
row):

    d lambda = -z (lambda^2 dM + lambda dD + dK) q.

A TMD i (mass at DOF r, spring k and damper d to host DOF j) changes only M[r, r] and the 2 x 2
coupling block of (j, r), so

    d lambda = -[lambda^2 z_r q_r dm + (dk + lambda dd) (z_j - z_r)(q_j - q_r)],

O(1) per eigenvalue and design variable once the vectors are known: the cost is one LAPACK
eigendecomposition per scenario, whatever the number of design variables.

Near a coalescence (two eigenvalues closer than ``cluster_gap``) the individual derivatives blow
up (the pair is nearly defective, w v -> 0 before normalisation) while their symmetric functions
stay smooth: the pair is then described by its mean m = (l_a + l_b) / 2 and q = ((l_a - l_b) / 2)^2,
whose derivatives dm = (dl_a + dl_b) / 2 and dq = (l_a - l_b)(dl_a - dl_b) / 2 are finite (the
blow-up cancels), see :func:`pair_invariants`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..stability import batched
from .scenarios import ScenarioSet
from .verify import Evaluator, state_matrices

# Two band eigenvalues closer than this fraction of the reference frequency form a cluster.
CLUSTER_GAP = 2e-3


@dataclass(frozen=True)
class Band:
    """The band of every scenario: eigenvalues (S, K) [1/s] and their design derivatives
    (S, K, n_x) [1/s per unit of x]; ``partner`` (S, K) is the slot of the other member of a
    cluster (-1 for a simple eigenvalue; the cluster's first member has the lower slot)."""

    eigenvalues: np.ndarray
    derivatives: np.ndarray
    partner: np.ndarray

    @property
    def spectral_abscissa(self) -> np.ndarray:
        """max Re lambda per scenario [1/s] (the first slot)."""
        return self.eigenvalues[:, 0].real


def _upper_order(lam: np.ndarray, n_dof: int) -> np.ndarray:
    """Per scenario, indices of the upper half-plane eigenvalues (one per pair, each real one),
    sorted by real part, largest first; shape (S, n_dof)."""
    scale = np.abs(lam).max(axis=1, keepdims=True)
    real = np.abs(lam.imag) <= 1e-9 * scale
    # A real eigenvalue appears once; of a conjugate pair keep the member with Im > 0. Real
    # eigenvalues come in even numbers for a real A: rank them with a tiny imaginary tie-break so
    # each one is kept (the key puts unwanted lower members last).
    key = np.where(lam.imag > 0, lam.real, np.where(real, lam.real, -np.inf))
    order = np.argsort(-key, axis=1, kind="stable")
    return order[:, :n_dof]


def band_eigenvalues(lam: np.ndarray, n_dof: int, size: int) -> np.ndarray:
    """The ``size`` band eigenvalues (:func:`_upper_order`) of every row of eigenvalues ``lam``."""
    idx = _upper_order(lam, n_dof)[:, :size]
    return np.take_along_axis(lam, idx, axis=1)


def tmd_si_derivatives(ev: Evaluator, x: np.ndarray, scen: ScenarioSet) -> tuple[np.ndarray, ...]:
    """(m, k, d) per scenario and TMD, shape (S, n_tmd), and their derivatives with respect to the
    design vector x, shape (S, n_tmd, n_x) each (tolerance factors included)."""
    sp = ev.space
    f = scen.tolerance_factors
    S, nt, nx = len(scen), sp.n_tmd, 3 * sp.n_tmd
    xe = x[None, :] * f
    w = sp.omega_ref_rad_per_s
    mh = np.array(sp.host_mass_kg)[None, :]
    mu, gam, zeta = xe[:, 0::3], xe[:, 1::3], xe[:, 2::3]
    fm, fg, fz = f[:, 0::3], f[:, 1::3], f[:, 2::3]
    m = mu * mh
    wt = gam * w
    k = m * wt**2
    d = 2.0 * zeta * m * wt
    dm, dk, dd = (np.zeros((S, nt, nx)) for _ in range(3))
    i = np.arange(nt)
    dm[:, i, 3 * i] = fm * mh
    dk[:, i, 3 * i] = fm * mh * wt**2
    dd[:, i, 3 * i] = 2.0 * zeta * fm * mh * wt
    dk[:, i, 3 * i + 1] = 2.0 * m * wt * fg * w
    dd[:, i, 3 * i + 1] = 2.0 * zeta * m * fg * w
    dd[:, i, 3 * i + 2] = 2.0 * fz * m * wt
    return m, k, d, dm, dk, dd


def band(ev: Evaluator, x: np.ndarray, scen: ScenarioSet, size: int, cluster_gap: float = CLUSTER_GAP) -> Band:
    """The ``size`` band eigenvalues of design ``x`` in every scenario, with derivatives."""
    x = np.asarray(x, dtype=float)
    M, D, K = (Z[0] for Z in ev.matrices(x, scen))
    n = M.shape[-1]
    lam, V = batched(np.linalg.eig, state_matrices(M, D, K))
    W = batched(np.linalg.inv, V)
    S = len(scen)
    idx = _upper_order(lam, n)[:, :size]
    lb = np.take_along_axis(lam, idx, axis=1)  # (S, K), as band_eigenvalues
    q = np.take_along_axis(V[:, :n, :], idx[:, None, :], axis=2)  # (S, n, K) displacement halves
    w2 = np.take_along_axis(W[:, :, n:], idx[:, :, None], axis=1).transpose(0, 2, 1)  # (S, n, K) left rows
    z = np.linalg.solve(M.transpose(0, 2, 1), w2)  # z^T = M^-T w2^T, column per eigenvalue
    _, _, _, dm, dk, dd = tmd_si_derivatives(ev, x, scen)
    nh = ev.host.n_dof
    j = np.array(ev._host_dof)
    r = nh + np.arange(ev.space.n_tmd)
    zr, qr = z[:, r, :], q[:, r, :]  # (S, n_tmd, K)
    coupling = -(z[:, j, :] - zr) * (q[:, j, :] - qr)
    a = -(lb[:, None, :] ** 2) * zr * qr  # coefficient of dm
    dlam = (np.einsum("stk,stx->skx", a, dm) + np.einsum("stk,stx->skx", coupling, dk)
            + np.einsum("stk,stx->skx", coupling * lb[:, None, :], dd))
    partner = clusters(lb, cluster_gap * ev.space.omega_ref_rad_per_s)
    return Band(lb, dlam, partner)


def clusters(lb: np.ndarray, gap: float) -> np.ndarray:
    """Partner slot per band slot: disjoint pairs closer than ``gap`` (greedy, closest first)."""
    S, K = lb.shape
    partner = np.full((S, K), -1, dtype=int)
    if K < 2:
        return partner
    d = np.abs(lb[:, :, None] - lb[:, None, :])
    iu = np.triu_indices(K, 1)
    for s in np.flatnonzero((d[:, iu[0], iu[1]] < gap).any(axis=1)):
        pairs = sorted((d[s, a, b], a, b) for a, b in zip(*iu) if d[s, a, b] < gap)
        for _, a, b in pairs:
            if partner[s, a] < 0 and partner[s, b] < 0:
                partner[s, a], partner[s, b] = b, a
    return partner


def pair_invariants(la, lb, dla, dlb):
    """(m, q, dm, dq) of a pair: mean m = (la + lb) / 2 and q = ((la - lb) / 2)^2 with their
    derivatives; smooth where the pair coalesces (the individual derivatives' blow-up cancels)."""
    m = 0.5 * (la + lb)
    h = 0.5 * (la - lb)
    dm = 0.5 * (dla + dlb)
    dh = 0.5 * (dla - dlb)
    return m, h * h, dm, 2.0 * h * dh
