"""Independent verification with LAPACK: spectral abscissa at scenarios and on dense grids.

Nothing here uses the optimiser's polynomial factors: the TMD matrices are assembled numerically
(same topology as :func:`tmd_design.models.with_tmds`, checked in the tests) and every growth rate
is the largest real part of a LAPACK eigenvalue of the SI state matrix.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from ..models import SymbolicModel, state_matrix
from ..stability import eigenvalues
from .refine import refine_worst
from .scenarios import DESIGN_VARIABLES, ScenarioSet, UncertainAxis, scenario_product
from .space import DesignSpace

CHUNK_MATRICES = 20000  # at most this many matrices per LAPACK batch
CHUNK_BYTES = 128 * 2**20  # and about this much memory for a batch's M, D, K and state matrices


def chunk_matrices(n_dof: int) -> int:
    """Matrices per LAPACK batch for n_dof DOFs: 20000 up to 12 DOFs, fewer beyond (memory)."""
    per = 8 * (3 * n_dof**2 + 2 * (2 * n_dof) ** 2)  # M, D, K and A with its LAPACK copy
    return int(max(1, min(CHUNK_MATRICES, CHUNK_BYTES // per)))


def state_matrices(M: np.ndarray, D: np.ndarray, K: np.ndarray) -> np.ndarray:
    """State matrices of stacks of (M, D, K); a diagonal M (lumped masses, every TMD) is a row
    scaling instead of a solve."""
    n = M.shape[-1]
    diag = np.diagonal(M, axis1=-2, axis2=-1)
    if np.count_nonzero(M) != np.count_nonzero(diag):  # an off-diagonal mass entry
        return state_matrix(M, D, K)
    # written in place: on the 64-DOF host the temporaries took 0.3 ms a matrix, as long as
    # building every matrix of a dense check
    A = np.zeros(M.shape[:-2] + (2 * n, 2 * n))
    i = np.arange(n)
    A[..., i, n + i] = 1.0
    lower = A[..., n:, :]
    np.divide(K, diag[..., :, None], out=lower[..., :n])
    np.divide(D, diag[..., :, None], out=lower[..., n:])
    np.negative(lower, out=lower)
    return A


@dataclass(frozen=True)
class Evaluator:
    """Numeric M, D, K and growth rates of host + TMDs for batches of designs and scenarios."""

    host: SymbolicModel
    space: DesignSpace
    _host_dof: tuple[int, ...] = field(init=False, repr=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "_host_dof", tuple(self.host.dof_names.index(t.dof) for t in self.space.tmds))

    def matrices(self, X: np.ndarray, scen: ScenarioSet) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(M, D, K) of shape (n_design, n_scenario, n, n) in SI units."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        Mh, Dh, Kh = scen.host_stacks(self.host)
        nh, nt = self.host.n_dof, self.space.n_tmd
        n, nd, ns = nh + nt, X.shape[0], len(scen)
        Xe = X[:, None, :] * scen.tolerance_factors[None, :, :]
        out = []
        for H in (Mh, Dh, Kh):
            Z = np.zeros((nd, ns, n, n))
            Z[:, :, :nh, :nh] = H[None]
            out.append(Z)
        M, D, K = out
        w = self.space.omega_ref_rad_per_s
        for i, j in enumerate(self._host_dof):
            r = nh + i
            m = Xe[..., 3 * i] * self.space.host_mass_kg[i]
            om = Xe[..., 3 * i + 1] * w
            k = m * om**2
            d = 2.0 * Xe[..., 3 * i + 2] * m * om
            M[..., r, r] = m
            for Z, c in ((K, k), (D, d)):
                Z[..., j, j] += c
                Z[..., r, r] += c
                Z[..., j, r] -= c
                Z[..., r, j] -= c
        return M, D, K

    def eigenvalues(self, X: np.ndarray, scen: ScenarioSet) -> np.ndarray:
        """LAPACK eigenvalues, shape (n_design, n_scenario, 2 n) [1/s]."""
        return eigenvalues(state_matrices(*self.matrices(X, scen)))

    def spectra(self, x: np.ndarray, scen: ScenarioSet) -> np.ndarray:
        """LAPACK eigenvalues of one design in every scenario, shape (n_scenario, 2 n) [1/s]."""
        chunk = chunk_matrices(self.host.n_dof + self.space.n_tmd)
        return np.concatenate([self.eigenvalues(x, scen.subset(np.arange(b, min(b + chunk, len(scen)))))[0]
                               for b in range(0, len(scen), chunk)])

    def growth(self, X: np.ndarray, scen: ScenarioSet) -> np.ndarray:
        """Spectral abscissa [1/s] of every design (rows) in every scenario (columns)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        chunk = chunk_matrices(self.host.n_dof + self.space.n_tmd)
        per = max(1, chunk // max(1, len(scen)))
        rows = []
        for a in range(0, X.shape[0], per):
            if len(scen) <= chunk:
                rows.append(self.eigenvalues(X[a : a + per], scen).real.max(axis=-1))
            else:  # one design, many scenarios: chunk the scenarios
                cols = [
                    self.eigenvalues(X[a : a + 1], scen.subset(np.arange(b, min(b + chunk, len(scen)))))
                    .real.max(axis=-1)
                    for b in range(0, len(scen), chunk)
                ]
                rows.append(np.hstack(cols))
        return np.vstack(rows)

    def worst(self, X: np.ndarray, scen: ScenarioSet) -> np.ndarray:
        """Worst-case (max over scenarios) spectral abscissa of each design [1/s]."""
        return self.growth(X, scen).max(axis=1)


def host_growth(host: SymbolicModel, scen: ScenarioSet) -> np.ndarray:
    """Spectral abscissa of the bare host (no TMD) in each scenario (tolerances ignored)."""
    M, D, K = scen.host_stacks(host)
    return eigenvalues(state_matrix(M, D, K)).real.max(axis=-1)


def dense_counts(axes: Sequence[UncertainAxis], points_1d: int, points_2d: int) -> list[int]:
    """Per-axis dense counts: ``points_1d`` for one axis, ``points_2d`` per axis for more."""
    return [points_1d if len(axes) == 1 else points_2d] * len(axes)


@dataclass(frozen=True)
class Verification:
    """LAPACK verification of one design on the scenarios and on a dense grid."""

    worst_case_growth_rate: float
    worst_case_at: dict[str, float]
    worst_case_factors: tuple[float, ...]
    scenario_worst_growth_rate: float
    dense_worst_growth_rate: float
    n_dense: int
    dense_index: int
    dense: ScenarioSet = field(repr=False)
    dense_growth: np.ndarray = field(repr=False)
    complete: bool = True  # False: a screening check on part of the dense grid (a lower bound)
    n_refined: int = 0  # points added by the local refinement of the grid's worst (see .refine)
    # a screening's points as indices into the dense grid it screened (aligned with dense_growth)
    grid_index: np.ndarray | None = field(default=None, repr=False)

    @property
    def gap(self) -> float:
        """Dense worst minus sampled worst [1/s]; > 0 means the samples missed the worst case."""
        return self.dense_worst_growth_rate - self.scenario_worst_growth_rate


def verify_design(
    ev: Evaluator,
    x: np.ndarray,
    scen: ScenarioSet,
    axes: Sequence[UncertainAxis],
    corners: np.ndarray,
    counts: Sequence[int],
    dense: ScenarioSet | None = None,
    scenario_growth: np.ndarray | None = None,
    screened: Verification | None = None,
) -> Verification:
    """Worst case of design ``x`` over the scenarios and a uniform dense grid (x tolerance corners),
    with the grid's worst local maxima refined by a bounded search (:mod:`.refine`).

    ``dense`` may pass that grid precomputed (it must be the one ``axes, corners, counts`` give);
    ``scenario_growth`` the LAPACK growth rates of ``x`` on ``scen`` when already computed;
    ``screened`` a :func:`screen_design` of the same ``x`` on that grid, whose points are not
    computed again (the same LAPACK values).
    """
    g_s = _scenario_growth(ev, x, scen, scenario_growth)
    if dense is None:
        dense = scenario_product(ev.host, axes, corners, counts=counts, sampling="uniform")
    g_d = _dense_growth(ev, x, dense, screened)
    refined, g_r = refine_worst(ev, x, dense, g_d, counts, axes)
    if refined is None:
        return _verification(scen, g_s, dense, g_d, complete=True)
    # the grid's worst points refined locally (exact LAPACK values)
    return _verification(scen, g_s, dense.concat(refined), np.concatenate([g_d, g_r]), complete=True,
                         n_refined=len(refined))


def _dense_growth(ev: Evaluator, x: np.ndarray, dense: ScenarioSet, screened: Verification | None) -> np.ndarray:
    """LAPACK growth of ``x`` at every dense point; those ``screened`` holds are taken from it."""
    if screened is None or screened.grid_index is None:
        return ev.growth(x, dense)[0]
    g = np.empty(len(dense))
    known = np.zeros(len(dense), dtype=bool)
    known[screened.grid_index] = True
    g[screened.grid_index] = screened.dense_growth
    rest = np.flatnonzero(~known)
    if rest.size:
        g[rest] = ev.growth(x, dense.subset(rest))[0]
    return g


def screen_design(
    ev: Evaluator,
    x: np.ndarray,
    scen: ScenarioSet,
    dense: ScenarioSet,
    counts: Sequence[int],
    stride: int = 10,
    refine: int = 8,
    scenario_growth: np.ndarray | None = None,
) -> Verification:
    """A screening check: every ``stride``-th dense point per axis (ends included), then every
    dense point within ``stride`` of the ``refine`` worst of those (same tolerance corner).

    Each value is an exact LAPACK growth rate at a point of the dense grid, so the result's worst
    case is a lower bound of :func:`verify_design`'s and its worst point a dense point; it is
    marked ``complete=False``. Where the growth curve is resolved at ``stride`` spacing it finds
    the dense maximum, at about an eighth of the cost (1-D, 2001 points, stride 10).
    """
    g_s = _scenario_growth(ev, x, scen, scenario_growth)
    counts = tuple(int(c) for c in counts)
    n_points = int(np.prod(counts))
    n_corners = len(dense) // n_points
    if len(dense) != n_points * n_corners:
        raise ValueError(f"dense grid of {len(dense)} scenarios does not match counts {counts}")
    shape = counts + (n_corners,)
    picks = [np.unique(np.r_[np.arange(0, c, stride), c - 1]) for c in counts]
    index = np.arange(len(dense)).reshape(shape)
    coarse = index[np.ix_(*picks, np.arange(n_corners))].ravel()
    g_coarse = ev.growth(x, dense.subset(coarse))[0]
    near: list[np.ndarray] = []
    for t in coarse[np.argsort(g_coarse)[coarse.size - min(refine, coarse.size):]]:
        at = np.unravel_index(t, shape)
        box = [np.arange(max(0, i - stride + 1), min(c, i + stride)) for i, c in zip(at[:-1], counts)]
        near.append(index[np.ix_(*box, [at[-1]])].ravel())
    extra = np.setdiff1d(np.concatenate(near), coarse) if near else np.zeros(0, dtype=int)
    g_extra = ev.growth(x, dense.subset(extra))[0] if extra.size else np.zeros(0)
    idx = np.concatenate([coarse, extra])
    return _verification(scen, g_s, dense.subset(idx), np.concatenate([g_coarse, g_extra]), complete=False,
                         grid_index=idx)


def check_points(ev: Evaluator, x: np.ndarray, scen: ScenarioSet, points: ScenarioSet,
                 scenario_growth: np.ndarray | None = None) -> Verification:
    """LAPACK check of ``x`` on the scenarios and on some dense ``points`` (``complete=False``)."""
    g_s = _scenario_growth(ev, x, scen, scenario_growth)
    return _verification(scen, g_s, points, ev.growth(x, points)[0], complete=False)


def _scenario_growth(ev: Evaluator, x: np.ndarray, scen: ScenarioSet, given: np.ndarray | None) -> np.ndarray:
    return ev.growth(x, scen)[0] if given is None else np.asarray(given, dtype=float)


def _verification(scen: ScenarioSet, g_s: np.ndarray, dense: ScenarioSet, g_d: np.ndarray, complete: bool,
                  n_refined: int = 0, grid_index: np.ndarray | None = None) -> Verification:
    i_d, i_s = int(np.argmax(g_d)), int(np.argmax(g_s))
    if g_d[i_d] >= g_s[i_s]:
        at, fac, worst = dense.where(i_d), dense.tolerance_factors[i_d], float(g_d[i_d])
    else:
        at, fac, worst = scen.where(i_s), scen.tolerance_factors[i_s], float(g_s[i_s])
    return Verification(
        worst_case_growth_rate=worst,
        worst_case_at=at,
        worst_case_factors=tuple(float(f) for f in fac),
        scenario_worst_growth_rate=float(g_s[i_s]),
        dense_worst_growth_rate=float(g_d[i_d]),
        n_dense=len(dense) - n_refined,
        dense_index=i_d,
        dense=dense,
        dense_growth=g_d,
        complete=complete,
        n_refined=n_refined,
        grid_index=grid_index,
    )


def dense_worst(
    ev: Evaluator, X: np.ndarray, axes: Sequence[UncertainAxis], corners: np.ndarray, counts: Sequence[int],
    dense: ScenarioSet | None = None,
) -> np.ndarray:
    """Dense-grid worst case of each design row (no sampled scenarios) [1/s]."""
    if dense is None:
        dense = scenario_product(ev.host, axes, corners, counts=counts, sampling="uniform")
    return ev.worst(X, dense)


def sensitivity(
    ev: Evaluator,
    x: np.ndarray,
    axes: Sequence[UncertainAxis],
    counts: Sequence[int],
    tolerances: Mapping[str, float],
    reference_worst: float,
    default_relative_step: float = 0.01,
    dense_nominal: ScenarioSet | None = None,
) -> dict[str, dict[str, float | bool]]:
    """Worst case when each free variable alone moves by +-its relative tolerance.

    Each perturbed design is verified on the dense grid at the nominal tolerance corner.
    ``degradation_per_s`` is the larger perturbed worst case minus ``reference_worst`` (the
    verified worst case of the design); variables without a stated tolerance move by
    ``default_relative_step`` and say so (``from_tolerance`` False).
    """
    x = np.asarray(x, dtype=float)
    space = ev.space
    names = space.names
    rows, meta = [], []
    for i in np.flatnonzero(space.free):
        kind = DESIGN_VARIABLES[i % 3]
        tol = float(tolerances.get(kind, 0.0))
        step = tol if tol > 0 else default_relative_step
        for s in (-1.0, 1.0):
            xp = x.copy()
            xp[i] = x[i] * (1.0 + s * step)
            rows.append(xp)
        meta.append((names[i], step, tol > 0))
    if not rows:
        return {}
    nominal = np.ones((1, x.size))
    w = dense_worst(ev, np.array(rows), axes, nominal, counts, dense_nominal)
    out = {}
    for k, (name, step, from_tol) in enumerate(meta):
        lo, hi = float(w[2 * k]), float(w[2 * k + 1])
        i = names.index(name)
        out[name] = {
            "relative_step": step,
            "from_tolerance": from_tol,
            "worst_minus_per_s": lo,
            "worst_plus_per_s": hi,
            "degradation_per_s": max(lo, hi) - reference_worst,
            "slope_per_s_per_unit": (hi - lo) / (2.0 * step * x[i]) if x[i] != 0 else 0.0,
        }
    return out


def local_perturbations(space: DesignSpace, x: np.ndarray, relative_step: float) -> np.ndarray:
    """Designs with one free variable moved by +-step (relative to its box width), clipped."""
    rows = []
    width = space.upper - space.lower
    for i in np.flatnonzero(space.free):
        for s in (-1.0, 1.0):
            xp = np.array(x, dtype=float)
            xp[i] += s * relative_step * width[i]
            rows.append(space.clip(xp))
    return np.array(rows)
