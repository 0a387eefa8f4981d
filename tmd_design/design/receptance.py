"""The band eigenvalues tracked through the host's receptance: O(n) per evaluation, not O(n^3).

A TMD i (mass m, spring k, damper c to host DOF j_i) adds to the host's dynamic stiffness
P(l) = M l^2 + D l + K the term Z_i(l) e_j e_j^T with Z_i = m l^2 (c l + k) / (m l^2 + c l + k).
So the coupled eigenvalues that are not host poles are the roots of

    det X(l) = 0,   X(l) = diag(d(l)) + diag(N(l)) G(l),   d = m l^2 + c l + k,  N = m l^2 (c l + k),

with G(l) = P(l)^-1 at the TMD DOFs (n_tmd x n_tmd). The design never changes the host, so G
comes from one LAPACK eigendecomposition of the host's state matrix per host scenario,
A = V diag(lam) V^-1, as the pole sum G(l) = sum_k R_k / (l - lam_k) with residues
R_k = V[J, k] (V^-1[k, n:] M^-1)[J]. A design evaluation then costs a few Newton steps
l <- l - det X / tr(adj X X') per band eigenvalue (Jacobi's formula), O(n n_tmd^2) each, and the
eigenvalue derivatives follow from the implicit function theorem,
d l / dp = -tr(adj X dX/dp) / tr(adj X X') (the adjugate, since X is singular at an eigenvalue).

A host mode with a node at every TMD DOF (zero residue) is not a root of det X but an eigenvalue
of every design: such modes join the band as constants.

Tracking is continuation: a :class:`BandTracker` is seeded by LAPACK (the coupled state matrix)
at the solve's start and follows the band and as many eigenvalues again (every eigenvalue on a
small model, ``TRACK_ALL_MAX``) per scenario from evaluation to evaluation, by predictor-corrector
continuation. A scenario falls back to LAPACK (and is re-seeded) wherever Newton does not converge
or jumps branch, two tracked eigenvalues meet (a collision or a coalescence, where LAPACK's pair
is the reliable answer) or one becomes real (its real partner is not tracked); a host whose pole
sum misses a direct solve of P(l), or has a (nearly) defective eigenvalue, is left to LAPACK
entirely. An eigenvalue outside the tracked set that overtakes the band is not seen by
the tracker: the band solve's caller re-checks every answer with LAPACK (see
:meth:`.band.BandProblem.solve_active`), so a miss costs a re-solve, never a wrong answer.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np

from ..stability import batched, eigenvalues
from .eigen_band import Band, _upper_order, band, clusters, tmd_si_derivatives
from .scenarios import ScenarioSet
from .verify import Evaluator, state_matrices

# Tracked eigenvalues beyond the band, per scenario: at least this many, and at least the band's
# size (measured, 3 TMDs on 20 DOFs: with 2 extra, an eigenvalue from below entered the band's
# last slot within five design steps of 5 % of the box).
BUFFER = 2
# Up to this many eigenvalues (upper half plane) x n_tmd^2 (a Newton step costs about that per
# eigenvalue), every one is tracked, so none can enter the band unseen. Measured on the FE disc's
# 22-coordinate design model: lightly damped modes far apart in frequency share a real part to
# 1e-5 omega_ref and overtake each other; with 6 tracked, a solve needed 4 LAPACK re-solves.
TRACK_ALL_MAX = 32
NEWTON_MAX_ITER = 40
NEWTON_TOLERANCE = 1e-13  # relative step size that ends Newton
MEET_TOLERANCE = 1e-7  # two tracked eigenvalues closer than this x omega_ref: back to LAPACK
SUBSTEPS = (1, 4)  # continuation steps tried from the last design before falling back to LAPACK
CORRECTOR_FLOOR = 1e-6  # x omega_ref: Newton corrections below this never count as a branch jump
REAL_TOLERANCE = 1e-9  # |Im l| below this x omega_ref: a real eigenvalue, back to LAPACK
DECOUPLED_TOLERANCE = 1e-10  # relative residue of a host mode the TMDs cannot see (a node at their DOFs)
# Relative error of the pole sum against a direct solve beyond which a host is left to LAPACK (a
# host close to its own coalescence has nearly dependent eigenvectors, and the sum loses digits).
POLE_SUM_TOLERANCE = 1e-10
EIGENVALUE_CONDITION_LIMIT = 1e10
SEED_RTOL = 1e-12  # a caller's spectra seed a design this close to theirs (a unit-box round trip)


@dataclass(frozen=True)
class HostPoles:
    """Host eigenvalues ``poles`` (S, 2n) [1/s] and receptance residues (S, 2n, n_tmd, n_tmd) at the
    TMD DOFs; ``reliable`` (S,) is False where the pole sum misses a direct solve (nearly dependent host
    eigenvectors);
    ``decoupled`` (S, 2n) marks host modes with no amplitude at any TMD DOF (residue below
    ``DECOUPLED_TOLERANCE`` of the largest): eigenvalues of every design, not roots of det X."""

    poles: np.ndarray
    residues: np.ndarray
    reliable: np.ndarray

    @property
    def decoupled(self) -> np.ndarray:
        size = np.abs(self.residues).reshape(self.residues.shape[:2] + (-1,)).max(axis=2)
        return size <= DECOUPLED_TOLERANCE * size.max(axis=1, keepdims=True)

    def subset(self, rows: np.ndarray) -> "HostPoles":
        return HostPoles(self.poles[rows], self.residues[rows], self.reliable[rows])


def host_poles(ev: Evaluator, scen: ScenarioSet) -> HostPoles:
    """The host's pole-residue form of G(l) at the TMD DOFs, one LAPACK solve per distinct host."""
    M, D, K = scen.host_stacks(ev.host)
    n = M.shape[-1]
    key = np.ascontiguousarray(scen.host_parameters)
    _, first, inverse = np.unique(key, axis=0, return_index=True, return_inverse=True)
    inverse = np.asarray(inverse).ravel()
    lam, V = batched(np.linalg.eig, state_matrices(M[first], D[first], K[first]))
    W = batched(np.linalg.inv, V)
    J = np.array(ev._host_dof)
    left = np.linalg.solve(M[first].transpose(0, 2, 1), W[:, :, n:].transpose(0, 2, 1)).transpose(0, 2, 1)  # W2 M^-1
    R = V[:, J, :].transpose(0, 2, 1)[:, :, :, None] * left[:, :, J][:, :, None, :]
    # Trust the pole sum where it reproduces a direct solve of P(l) at two points near the band
    # (off the lightly damped poles). The eigenvector matrix's condition number is no measure: a
    # reduced FE host's frequency range alone makes it 7e7 while its pole sum is exact to 1e-13.
    w = ev.space.omega_ref_rad_per_s
    error = np.zeros(len(first))
    for l in (w * (0.05 + 0.93j), w * (0.05 + 1.13j)):
        direct = np.linalg.inv(M[first] * l**2 + D[first] * l + K[first])[:, J][:, :, J]
        pole_sum = np.einsum("sp,spab->sab", 1.0 / (l - lam), R)
        scale = np.abs(direct).max(axis=(1, 2))
        error = np.maximum(error, np.abs(pole_sum - direct).max(axis=(1, 2)) / scale)
    # and where no host eigenvalue is (nearly) defective: eigenvalue condition numbers
    # ||w_k|| ||v_k|| (w_k v_k = 1) of 1e17 for a Jordan block, below 1e7 on the FE host
    kappa = (np.linalg.norm(W, axis=2) * np.linalg.norm(V, axis=1)).max(axis=1)
    ok = (error <= POLE_SUM_TOLERANCE) & (kappa <= EIGENVALUE_CONDITION_LIMIT)
    return HostPoles(lam[inverse], R[inverse], ok[inverse])


class PoleCache:
    """Host poles per distinct host parameter row, computed once per design (the exchange loop adds
    scenarios, the active set picks subsets: each host is decomposed once)."""

    def __init__(self, ev: Evaluator) -> None:
        self.ev = ev
        self._rows: dict[bytes, tuple[np.ndarray, np.ndarray, bool]] = {}

    def poles(self, scen: ScenarioSet) -> HostPoles:
        keys = [np.ascontiguousarray(r).tobytes() for r in scen.host_parameters]
        missing = sorted({i for i, key in enumerate(keys) if key not in self._rows}, key=keys.__getitem__)
        if missing:
            fresh = host_poles(self.ev, scen.subset(missing))
            for j, i in enumerate(missing):
                self._rows[keys[i]] = (fresh.poles[j], fresh.residues[j], bool(fresh.reliable[j]))
        rows = [self._rows[key] for key in keys]
        return HostPoles(np.stack([r[0] for r in rows]), np.stack([r[1] for r in rows]),
                         np.array([r[2] for r in rows]))


def _receptance(hp: HostPoles, lam: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """G and dG/dl at eigenvalue estimates ``lam`` (S, K): shapes (S, K, nt, nt)."""
    S, K = lam.shape
    nt = hp.residues.shape[-1]
    R = hp.residues.reshape(S, -1, nt * nt)
    # in place: this runs at every Newton step of every tracked eigenvalue, and the temporaries
    # cost more than the arithmetic (measured, 64 scenarios x 17 roots x 34 poles: 0.27 ms
    # against 0.56-0.66 ms)
    inv = np.subtract(lam[:, :, None], hp.poles[:, None, :])  # (S, K, 2n)
    np.reciprocal(inv, out=inv)
    G = np.matmul(inv, R).reshape(S, K, nt, nt)
    inv *= inv
    dG = np.matmul(inv, R).reshape(S, K, nt, nt)
    np.negative(dG, out=dG)
    return G, dG


def _adjugate(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(adj X, det X) of a stack of small square matrices: finite where X is singular, which it is
    at every eigenvalue (X^-1 is not). Closed forms up to 3 x 3, cofactor determinants beyond."""
    nt = X.shape[-1]
    if nt == 1:
        return np.ones_like(X), X[..., 0, 0]
    if nt == 2:
        a, b, c, d = X[..., 0, 0], X[..., 0, 1], X[..., 1, 0], X[..., 1, 1]
        adj = np.stack([np.stack([d, -b], -1), np.stack([-c, a], -1)], -2)
        return adj, a * d - b * c
    if nt == 3:
        x = [[X[..., i, j] for j in range(3)] for i in range(3)]
        cof = [[x[(i + 1) % 3][(j + 1) % 3] * x[(i + 2) % 3][(j + 2) % 3]
                - x[(i + 1) % 3][(j + 2) % 3] * x[(i + 2) % 3][(j + 1) % 3] for j in range(3)] for i in range(3)]
        adj = np.stack([np.stack([cof[j][i] for j in range(3)], -1) for i in range(3)], -2)
        return adj, x[0][0] * cof[0][0] + x[0][1] * cof[0][1] + x[0][2] * cof[0][2]
    adj = np.empty_like(X)
    rows = np.arange(nt)
    for a in range(nt):
        for b in range(nt):
            minor = X[..., rows != b, :][..., :, rows != a]
            adj[..., a, b] = (-1) ** (a + b) * np.linalg.det(minor)
    return adj, np.einsum("...ab,...ba->...", adj, X) / nt


def _pencil(hp: HostPoles, lam: np.ndarray, m, k, c):
    """G, adj X, det X and tr(adj X X') = d det X / dl at ``lam`` (S, K) for TMD values m, k, c
    (S, nt); the Newton step is -det X / tr(adj X X')."""
    G, dG = _receptance(hp, lam)
    l = lam[:, :, None]
    m, k, c = m[:, None, :], k[:, None, :], c[:, None, :]
    d = m * l**2 + c * l + k
    N = m * l**2 * (c * l + k)
    dd = 2.0 * m * l + c
    dN = m * l * (3.0 * c * l + 2.0 * k)
    eye = np.eye(m.shape[-1])
    X = d[..., :, None] * eye + N[..., :, None] * G
    Xp = dd[..., :, None] * eye + dN[..., :, None] * G + N[..., :, None] * dG
    adj, det = _adjugate(X)
    return G, adj, det, np.einsum("skab,skba->sk", adj, Xp)


def _newton_terms(hp: HostPoles, lam: np.ndarray, m, k, c) -> tuple[np.ndarray, np.ndarray]:
    """det X and d det X / dl = tr(adj X X') at ``lam`` (S, K), from X's entries: Newton needs no
    adjugate (its stacks cost as much as the receptance, measured with 3 TMDs)."""
    nt = hp.residues.shape[-1]
    if nt > 3:
        _, _, det, trace = _pencil(hp, lam, m, k, c)
        return det, trace
    G, dG = _receptance(hp, lam)
    l = lam[:, :, None]
    m, k, c = m[:, None, :], k[:, None, :], c[:, None, :]
    N = m * l**2 * (c * l + k)
    dN = m * l * (3.0 * c * l + 2.0 * k)
    X = N[..., :, None] * G
    Xp = dN[..., :, None] * G + N[..., :, None] * dG
    i = np.arange(nt)
    X[..., i, i] += m * l**2 + c * l + k
    Xp[..., i, i] += 2.0 * m * l + c
    if nt == 1:
        return X[..., 0, 0], Xp[..., 0, 0]
    x = [[X[..., a, b] for b in range(nt)] for a in range(nt)]
    xp = [[Xp[..., a, b] for b in range(nt)] for a in range(nt)]
    if nt == 2:
        det = x[0][0] * x[1][1] - x[0][1] * x[1][0]
        return det, xp[0][0] * x[1][1] + x[0][0] * xp[1][1] - xp[0][1] * x[1][0] - x[0][1] * xp[1][0]
    cof = [[x[(a + 1) % 3][(b + 1) % 3] * x[(a + 2) % 3][(b + 2) % 3]
            - x[(a + 1) % 3][(b + 2) % 3] * x[(a + 2) % 3][(b + 1) % 3] for b in range(3)] for a in range(3)]
    det = x[0][0] * cof[0][0] + x[0][1] * cof[0][1] + x[0][2] * cof[0][2]
    trace = sum(cof[a][b] * xp[a][b] for a in range(3) for b in range(3))
    return det, trace


class BandTracker:
    """The band of one scenario set followed by Newton on the receptance equation (module doc).

    ``band(x)`` returns the same :class:`~.eigen_band.Band` as :func:`~.eigen_band.band` (LAPACK),
    to Newton's accuracy, wherever the tracked set contains the band. Host modes with a node at
    every TMD DOF are eigenvalues of every design (derivative 0) and join the band directly.
    """

    def __init__(self, ev: Evaluator, scen: ScenarioSet, size: int, cluster_gap: float,
                 poles: HostPoles | None = None, spectra: tuple[np.ndarray, np.ndarray] | None = None) -> None:
        """``spectra`` (x, eigenvalues (S, 2 n)): LAPACK eigenvalues of design x in every scenario,
        already computed by the caller; they seed the first solve at (or within rounding of) x
        instead of a second LAPACK pass (Newton polishes every seed at the design it serves)."""
        self.ev, self.scen, self.size, self.cluster_gap = ev, scen, size, cluster_gap
        self.hp = poles if poles is not None else host_poles(ev, scen)
        self._spectra = spectra
        self.roots: np.ndarray | None = None
        self.lapack_scenarios = 0  # scenario evaluations that fell back to LAPACK (a diagnostic)
        # the decoupled upper half-plane host poles of each scenario, padded with -inf
        fixed = self.hp.decoupled & (self.hp.poles.imag >= 0)
        count = int(fixed.sum(axis=1).max(initial=0))
        n_upper = ev.host.n_dof + ev.space.n_tmd - count
        track_all = n_upper * ev.space.n_tmd**2 <= TRACK_ALL_MAX
        self.width = n_upper if track_all else min(size + max(BUFFER, size), n_upper)
        self.fixed = np.full((len(scen), count), -np.inf + 0j)
        for i in range(len(scen)):
            f = self.hp.poles[i, fixed[i]]
            self.fixed[i, : f.size] = f

    def subset(self, rows: np.ndarray) -> "BandTracker":
        """A tracker of scenarios ``rows`` only, holding this one's roots at its last design (a
        copy: the two follow their designs independently from here)."""
        rows = np.asarray(rows)
        out = copy.copy(self)
        out.scen, out.hp, out.fixed = self.scen.subset(rows), self.hp.subset(rows), self.fixed[rows]
        out._spectra = None if self._spectra is None else (self._spectra[0], self._spectra[1][rows])
        out.lapack_scenarios = 0
        if self.roots is not None:
            out.x, out.roots, out.derivatives = self.x.copy(), self.roots[rows], self.derivatives[rows]
        return out

    def _seed(self, x: np.ndarray, rows: np.ndarray) -> np.ndarray:
        """The ``width`` largest upper half-plane LAPACK eigenvalues of scenarios ``rows`` that are
        roots of det X (the decoupled host poles left out)."""
        given = self._spectra
        if given is not None and np.allclose(given[0], x, rtol=SEED_RTOL, atol=0.0):
            lam = given[1][rows]
        else:
            M, D, K = (Z[0] for Z in self.ev.matrices(x, self.scen.subset(rows)))
            lam = eigenvalues(state_matrices(M, D, K))
            self.lapack_scenarios += rows.size
        lam = np.take_along_axis(lam, _upper_order(lam, lam.shape[-1] // 2), axis=1)
        if self.fixed.shape[1]:
            w = self.ev.space.omega_ref_rad_per_s
            near = np.abs(lam[:, :, None] - self.fixed[rows][:, None, :]).min(axis=2) <= MEET_TOLERANCE * w
            # a decoupled pole is matched once; the rest keep their order
            lam = np.take_along_axis(lam, np.argsort(near, axis=1, kind="stable"), axis=1)
        return lam[:, : self.width]

    def _correct(self, hp: HostPoles, lam: np.ndarray, m, k, c) -> tuple[np.ndarray, np.ndarray]:
        """Newton on det X = 0 from ``lam`` (S, K); (roots, converged per scenario). A scenario
        whose roots have converged leaves the iteration (measured on the 16-DOF chain: 68 roots
        unconverged after the first step, 4 after the third, 0 after the fourth)."""
        lam = np.array(lam, dtype=complex)
        todo = np.arange(lam.shape[0])
        last = np.zeros_like(lam)
        for _ in range(NEWTON_MAX_ITER):
            sub = hp if todo.size == lam.shape[0] else hp.subset(todo)
            det, trace = _newton_terms(sub, lam[todo], m[todo], k[todo], c[todo])
            with np.errstate(divide="ignore", invalid="ignore"):
                step = -det / trace
            step = np.where(np.isfinite(step), step, 0.0)
            lam[todo] += step
            last[todo] = step
            todo = todo[~np.all(np.abs(step) <= NEWTON_TOLERANCE * np.abs(lam[todo]) + 1e-300, axis=1)]
            if todo.size == 0:
                break
        ok = np.ones(lam.shape[0], dtype=bool)
        ok[todo] = np.all(np.abs(last[todo]) <= 1e3 * NEWTON_TOLERANCE * np.abs(lam[todo]), axis=1)
        return lam, ok & np.all(np.isfinite(lam), axis=1)

    def _follow(self, x: np.ndarray, rows: np.ndarray, substeps: int) -> tuple[np.ndarray, np.ndarray]:
        """Predictor-corrector of scenarios ``rows`` from the last design to ``x`` in ``substeps``
        equal steps; (roots, accepted per row). A corrector larger than half its predictor step
        (plus a floor) may have jumped to another eigenvalue's branch: that row is not accepted."""
        w = self.ev.space.omega_ref_rad_per_s
        hp = self.hp.subset(rows)
        scen = self.scen.subset(rows)
        lam, dlam, ok = self.roots[rows], self.derivatives[rows], hp.reliable.copy()
        for j in range(1, substeps + 1):
            xj = self.x + (x - self.x) * (j / substeps)
            m, k, c, dm, dk, dc = tmd_si_derivatives(self.ev, xj, scen)
            predicted = dlam @ ((x - self.x) / substeps)
            start = lam + predicted
            lam, conv = self._correct(hp, start, m, k, c)
            ok &= conv & np.all(np.abs(lam - start) <= 0.5 * np.abs(predicted) + CORRECTOR_FLOOR * w, axis=1)
            if j < substeps:
                dlam = self._derivatives(hp, lam, m, k, c, dm, dk, dc)
                dlam = np.where(np.isfinite(dlam), dlam, 0.0)
        return lam, ok

    def band(self, x: np.ndarray) -> Band:
        """Band eigenvalues of design ``x`` in every scenario, with their design derivatives."""
        x = np.asarray(x, dtype=float)
        if not self.hp.reliable.any():  # nothing to track: LAPACK's band, without the overhead
            self.lapack_scenarios += len(self.scen)
            return band(self.ev, x, self.scen, self.size, self.cluster_gap)
        S = len(self.scen)
        w = self.ev.space.omega_ref_rad_per_s
        m, k, c, dm, dk, dc = tmd_si_derivatives(self.ev, x, self.scen)
        if self.roots is None:
            lam, ok = self._correct(self.hp, self._seed(x, np.arange(S)), m, k, c)
            ok &= self.hp.reliable
        else:  # a large design step is followed in smaller ones before LAPACK takes over
            lam, ok = self._follow(x, np.arange(S), SUBSTEPS[0])
            for substeps in SUBSTEPS[1:]:
                retry = np.flatnonzero(~ok & self.hp.reliable)
                if retry.size == 0:
                    break
                lam[retry], ok[retry] = self._follow(x, retry, substeps)
        lam = np.where(lam.imag < 0, lam.conj(), lam)
        sep = np.where(np.eye(self.width, dtype=bool), np.inf, np.abs(lam[:, :, None] - lam[:, None, :]))
        ok &= sep.min(axis=(1, 2)) > MEET_TOLERANCE * w
        ok &= np.all(np.abs(lam.imag) > REAL_TOLERANCE * w, axis=1)
        bad = np.flatnonzero(~ok & self.hp.reliable)  # unreliable hosts take LAPACK's band below
        if bad.size:  # LAPACK eigenvalues for those scenarios, polished: the tracker restarts there
            lam[bad] = self._correct(self.hp.subset(bad), self._seed(x, bad), m[bad], k[bad], c[bad])[0]
        lam = np.take_along_axis(lam, np.argsort(-lam.real, axis=1, kind="stable"), axis=1)
        dlam = self._derivatives(self.hp, lam, m, k, c, dm, dk, dc)
        self.x, self.roots, self.derivatives = x.copy(), lam, dlam
        # the band: tracked roots and decoupled host poles (derivative 0), largest real parts first
        allr = np.concatenate([lam, self.fixed], axis=1)
        alld = np.concatenate([dlam, np.zeros(self.fixed.shape + (dlam.shape[2],), dtype=complex)], axis=1)
        top = np.argsort(-allr.real, axis=1, kind="stable")[:, : self.size]
        lb = np.take_along_axis(allr, top, axis=1)
        db = np.take_along_axis(alld, top[:, :, None], axis=1)
        # LAPACK's band with its vectors where the pole sum is not trusted (ill-conditioned host
        # eigenvectors) or a derivative is infinite (an exactly double eigenvalue)
        redo = np.flatnonzero(~np.all(np.isfinite(db), axis=(1, 2)) | ~self.hp.reliable)
        if redo.size:
            exact = band(self.ev, x, self.scen.subset(redo), self.size, self.cluster_gap)
            lb[redo], db[redo] = exact.eigenvalues, exact.derivatives
            self.lapack_scenarios += redo.size
        return Band(lb, db, clusters(lb, self.cluster_gap * w))

    @staticmethod
    def _derivatives(hp: HostPoles, lam, m, k, c, dm, dk, dc) -> np.ndarray:
        """d lam / dx (S, K, n_x) by the implicit function theorem on det X(lam, x) = 0."""
        G, adj, _, trace = _pencil(hp, lam, m, k, c)
        xii = np.einsum("skaa->ska", adj)  # (S, K, nt)
        gxii = np.einsum("skab,skba->ska", G, adj)
        l = lam[:, :, None]
        mm, kk, cc = m[:, None, :], k[:, None, :], c[:, None, :]
        # tr(adj X dX/dp) for p = m_i, k_i, c_i: only row i of X depends on TMD i
        t_m = l**2 * xii + l**2 * (cc * l + kk) * gxii
        t_k = xii + mm * l**2 * gxii
        t_c = l * xii + mm * l**3 * gxii
        with np.errstate(divide="ignore", invalid="ignore"):
            inv_t = -1.0 / trace[:, :, None]
            return (np.einsum("skt,stx->skx", t_m * inv_t, dm) + np.einsum("skt,stx->skx", t_k * inv_t, dk)
                    + np.einsum("skt,stx->skx", t_c * inv_t, dc))
