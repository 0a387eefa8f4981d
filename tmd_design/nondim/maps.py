"""Stability maps in nondimensional variables and the check of the seed's two-group claim.

* :func:`pi_map`: growth rate over the (Pi1, Pi2) plane for a slice through the problem (Kx and mu
  vary; Pi3, K22*, KN, the damping and TMD groups stay at the problem's values), with the exact
  undamped boundary in closed form and the numeric boundaries (bracket on the grid, then brentq on
  the spectral abscissa, see :mod:`tmd_design.studies.critical`).
* :func:`design_map`: growth rate over the TMD design plane (m_R, zeta) at a fixed tuning.
* :func:`collapse_check`: hold the seed's (Pi1, Pi2) (and its damping and TMD groups), vary the
  rest of the brake, and measure how much the growth rate and the boundary move; then hold the
  complete set (Pi2, kappa, D/sqrt(K22), m_R, gamma/sqrt(K22), zeta) instead.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..models import state_matrix
from ..progress import RunOptions, progress
from ..stability import abscissa_and_tolerance, first_extreme, neutral_tolerance_of
from ..studies.critical import critical_values
from .pi_groups import (
    pi_groups,
    realise_canonical_groups,
    realise_seed_groups,
    undamped_divergence_pi1,
    undamped_flutter_pi1,
)
from .result import CollapseCase, CollapseCheck, DesignMap, MarkedPoint, PiMap
from .scales import NondimensionalProblem


def _slice_state_matrices(problem: NondimensionalProblem, pi1, pi2, base: tuple | None = None) -> np.ndarray:
    """State matrices along the (Pi1, Pi2) slice: only K[0,0] (via Kx) and K[0,1] (via mu) move.

    ``base``: the problem's (Pi groups, M, D, K), when a caller evaluates many slice points."""
    pi1, pi2 = np.broadcast_arrays(np.asarray(pi1, float), np.asarray(pi2, float))
    g, M, D, K = (pi_groups(problem), *problem.matrices()) if base is None else base
    shape = pi1.shape
    Kb = np.broadcast_to(K, shape + K.shape).copy()
    Kb[..., 0, 0] = K[0, 0] - g.K11 + pi2**2 * g.K22
    Kb[..., 0, 1] = K[1, 0] + pi1  # K12 = K21 + mu KN = K21 + Pi1
    return state_matrix(np.broadcast_to(M, Kb.shape), np.broadcast_to(D, Kb.shape), Kb)


def slice_growth_rate(problem: NondimensionalProblem, pi1, pi2) -> np.ndarray:
    """Nondimensional spectral abscissa sigma / w0 at (Pi1, Pi2) of the problem's slice."""
    A = _slice_state_matrices(problem, pi1, pi2)
    return np.linalg.eigvals(A).real.max(axis=-1)


def _onsets_along_pi1(problem: NondimensionalProblem, pi2: float, grid: np.ndarray) -> list[float]:
    """All stability changes along Pi1 at fixed Pi2 (grid bracket + brentq)."""
    base = (pi_groups(problem), *problem.matrices())  # fixed along the slice: once, not per brentq step
    A = _slice_state_matrices(problem, grid, np.full_like(grid, pi2), base)
    sigma, tol = abscissa_and_tolerance(A)
    tol = float(np.max(tol))

    def f(x: float) -> float:
        return float(np.linalg.eigvals(_slice_state_matrices(problem, x, pi2, base)).real.max(axis=-1))

    crit, _ = critical_values(grid, sigma, f, tol)
    return crit


def _first(values: Sequence[float]) -> float:
    return float(values[0]) if len(values) else float("nan")


def pi_map(
    problem: NondimensionalProblem,
    pi1_range: tuple[float, float],
    pi2_range: tuple[float, float],
    n_pi1: int,
    n_pi2: int,
    n_boundary: int,
    options: RunOptions,
    marks: Sequence[MarkedPoint] = (),
    label: str = "problem",
) -> PiMap:
    """Growth-rate map of the problem's (Pi1, Pi2) slice with closed-form and numeric boundaries.

    The colour field is the host as given (its damping, no TMD); boundaries are drawn for the
    undamped host (closed form and numeric), the damped host, and the host with its TMDs.
    """
    g = pi_groups(problem)
    host = problem.with_tmds(())
    undamped = host.with_host(Dx=0.0, Dy=0.0)
    pi1 = np.linspace(*pi1_range, n_pi1)
    pi2 = np.linspace(*pi2_range, n_pi2)
    P1, P2 = np.meshgrid(pi1, pi2)
    sigma_damped = slice_growth_rate(host, P1, P2)
    sigma_undamped = slice_growth_rate(undamped, P1, P2)
    pi2_b = np.linspace(*pi2_range, n_boundary)
    flutter = undamped_flutter_pi1(pi2_b, g.pi3, g.K22)
    divergence = undamped_divergence_pi1(pi2_b, g.pi3, g.K22)
    # Fine bracketing grid: crossings closer than a grid step would be missed.
    scan = np.linspace(*pi1_range, 4 * n_pi1 + 1)
    numeric_undamped, numeric_damped, numeric_tmd, errors = [], [], [], []
    mismatches = 0
    for j, p2 in enumerate(progress(pi2_b, "Pi1-Pi2 boundary", options)):
        crit = _onsets_along_pi1(undamped, p2, scan)
        exact = sorted(x for x in (flutter[j], divergence[j])
                       if np.isfinite(x) and pi1_range[0] < x < pi1_range[1])
        if len(crit) != len(exact):
            mismatches += 1
        elif crit:
            errors.append(float(np.max(np.abs(np.array(crit) - np.array(exact)))))
        numeric_undamped.append(_first(crit))
        numeric_damped.append(_first(_onsets_along_pi1(host, p2, scan)))
        if problem.tmds:
            numeric_tmd.append(_first(_onsets_along_pi1(problem, p2, scan)))
    point = MarkedPoint(label, g.pi1, g.pi2)
    return PiMap(
        family=problem.family,
        pi3=g.pi3,
        K22=g.K22,
        KN=g.KN,
        Dx=g.Dx,
        Dy=g.Dy,
        pi1=pi1,
        pi2=pi2,
        growth_rate_damped=sigma_damped,
        growth_rate_undamped=sigma_undamped,
        boundary_pi2=pi2_b,
        flutter_pi1_closed_form=flutter,
        divergence_pi1_closed_form=divergence,
        onset_pi1_undamped_numeric=np.array(numeric_undamped),
        onset_pi1_damped_numeric=np.array(numeric_damped),
        onset_pi1_tmd_numeric=np.array(numeric_tmd) if problem.tmds else None,
        max_boundary_error=float(max(errors)) if errors else float("nan"),
        boundary_rows_compared=len(errors),
        boundary_count_mismatches=mismatches,
        marks=(point,) + tuple(marks),
    )


def design_map(
    problem: NondimensionalProblem,
    mass_ratio_range: tuple[float, float],
    damping_ratio_range: tuple[float, float],
    n: int,
    options: RunOptions,
    tuning_ratio: float | None = None,
    dof: str = "y",
) -> DesignMap:
    """sigma / w0 of the host plus one TMD over (m_R, zeta) at fixed tuning gamma = w_t / w0.

    ``tuning_ratio`` None tunes to the host's most unstable mode (gamma = Im lambda* of it)."""
    host = problem.with_tmds(())
    if tuning_ratio is None:
        lam = host.eigenvalues()
        tuning_ratio = float(abs(lam[np.argmax(lam.real)].imag))
    mr = np.linspace(*mass_ratio_range, n)
    zeta = np.linspace(*damping_ratio_range, n)
    sigma = np.empty((n, n))
    tol = 0.0
    for i, z in enumerate(progress(zeta, "TMD design map", options)):
        A = np.stack([
            host.with_tmds([host.scales.tmd("tmd", dof, m, tuning_ratio, z)]).state_matrix() for m in mr
        ])
        ev = np.linalg.eigvals(A)
        sigma[i] = ev.real.max(axis=-1)
        tol = max(tol, float(neutral_tolerance_of(ev).max()))
    marks = [MarkedPoint(f"{t.name} (problem)", t.mass_ratio, t.damping_ratio)
             for t in problem.tmds if t.dof == dof]
    g = pi_groups(host)
    i, j = np.unravel_index(first_extreme(sigma, tol, "min"), sigma.shape)
    return DesignMap(
        tuning_ratio=float(tuning_ratio),
        tuning_ratio_w2=float(tuning_ratio / g.frequency_scale),
        dof=dof,
        mass_ratio=mr,
        damping_ratio=zeta,
        growth_rate=sigma,
        host_growth_rate=host.growth_rate(),
        best_mass_ratio=float(mr[j]),
        best_damping_ratio=float(zeta[i]),
        best_growth_rate=float(sigma[i, j]),
        stable_fraction=float(np.mean(sigma < 0)),
        marks=tuple(marks),
    )


def _onset_pi1(problem: NondimensionalProblem, pi1_max: float, n_scan: int = 81) -> float:
    """First Pi1 (along the problem's own slice, Pi2 fixed) where stability is lost."""
    pi2 = pi_groups(problem).pi2
    return _first(_onsets_along_pi1(problem, pi2, np.linspace(0.0, pi1_max, n_scan)))


def _sample_rest(rng: np.random.Generator, pi2: float, families: Sequence[str], i: int,
                 ks_range, alpha_range, kn_range) -> tuple[str, float, float, float | None]:
    """Random (family, Ks, alpha, KN) with a non-negative Kx at the target Pi2."""
    family = families[i % len(families)]
    while True:
        ks = float(np.exp(rng.uniform(*np.log(ks_range))))
        alpha = float(rng.uniform(*alpha_range))
        kn = float(np.exp(rng.uniform(*np.log(kn_range)))) if family == "contact" else None
        a = np.radians(alpha)
        k22 = 1.0 + ks * np.sin(a) ** 2 + (kn or 0.0)
        if pi2**2 * k22 - ks * np.cos(a) ** 2 >= 0.0:
            return family, ks, alpha, kn


def _case(label: str, base: NondimensionalProblem, rest, options: RunOptions) -> CollapseCase:
    g = pi_groups(base)
    seed_rows, canon_rows = [], []
    for family, ks, alpha, kn in progress(rest, f"collapse ({label})", options):
        two = realise_seed_groups(family, g.pi1, g.pi2, ks, alpha, kn, g.Dx, g.Dy, g.tmds_seed, base.scales)
        full = realise_canonical_groups(family, g.pi2, g.coupling_product, ks, alpha, kn,
                                        g.delta_x, g.delta_y, g.tmds_canonical, base.scales)
        for prob, rows, boundary in ((two, seed_rows, "pi1"), (full, canon_rows, "kappa")):
            gp = pi_groups(prob)
            sigma = prob.growth_rate()
            # Scan far enough past the undamped flutter Pi1 to see any (damped) onset.
            limit = 3.0 * max(float(undamped_flutter_pi1(gp.pi2, gp.pi3, gp.K22)), gp.pi1, 1e-3)
            pc = _onset_pi1(prob, limit)
            b = pc if boundary == "pi1" else gp.pi3 * (gp.pi3 - pc / gp.K22)
            rows.append((sigma, sigma / gp.frequency_scale, b))
    base_sigma = base.growth_rate()
    base_pc = _onset_pi1(base, 3.0 * max(float(undamped_flutter_pi1(g.pi2, g.pi3, g.K22)), g.pi1, 1e-3))
    return CollapseCase(
        label=label,
        base_growth_rate=base_sigma,
        base_growth_rate_w2=base_sigma / g.frequency_scale,
        base_onset_pi1=base_pc,
        base_onset_kappa=g.pi3 * (g.pi3 - base_pc / g.K22),
        two_groups=np.array(seed_rows),
        canonical=np.array(canon_rows),
    )


def collapse_check(
    problem: NondimensionalProblem,
    n_samples: int,
    random_seed: int,
    options: RunOptions,
    coupling_ratio_range: tuple[float, float] = (0.05, 2.0),
    alpha_deg_range: tuple[float, float] = (10.0, 80.0),
    contact_ratio_range: tuple[float, float] = (0.1, 3.0),
    families: Sequence[str] = ("springs", "contact"),
) -> CollapseCheck:
    """Test the seed's claim that (Pi1, Pi2) determine stability.

    For ``n_samples`` random brakes (family, Ks, alpha, KN) two problems are built: one with the
    problem's seed groups (Pi1, Pi2, D_x, D_y, m_R, gamma, zeta) and one with its complete set
    (Pi2, kappa, D/sqrt(K22), m_R, gamma/sqrt(K22), zeta). Both the undamped host and the problem as
    given (damping and TMDs) are checked; spreads of growth rate and onset are reported.
    """
    g = pi_groups(problem)
    rng = np.random.default_rng(random_seed)
    rest = [_sample_rest(rng, g.pi2, families, i, coupling_ratio_range, alpha_deg_range, contact_ratio_range)
            for i in range(n_samples)]
    undamped = problem.with_tmds(()).with_host(Dx=0.0, Dy=0.0)
    cases = (_case("undamped host", undamped, rest, options), _case("as given", problem, rest, options))
    return CollapseCheck(
        n_samples=n_samples,
        random_seed=random_seed,
        coupling_ratio_range=tuple(coupling_ratio_range),
        alpha_deg_range=tuple(alpha_deg_range),
        contact_ratio_range=tuple(contact_ratio_range),
        families=tuple(families),
        cases=cases,
    )

