"""Calibrate a host model to one measured unstable mode: multi-start IPOPT, LAPACK verification,
deduplication into branches, and each branch's position in its k_y window of instability."""

from __future__ import annotations

import time

import casadi as ca
import numpy as np
from scipy.optimize import brentq, minimize_scalar
from scipy.stats import qmc

from ..models.base import SymbolicModel, state_matrix
from ..progress import RunOptions, progress
from ..spec.calibration import CalibrationSpec
from ..stability import neutral_tolerance, spectral_abscissa
from .formulation import (
    SUCCESS_STATUSES,
    CalibrationProblem,
    SolveOutcome,
    build_problem,
    frequency_matched_scale,
    solve_from,
    within_bounds,
)
from .result import (
    STATUS_OK,
    CalibrationResult,
    CalibrationSolution,
    MovedParameter,
    StabilityWindow,
    StartRecord,
)

# max |g| of the nondimensional equations (entries O(1)) accepted as a solution, whatever IPOPT
# says (Restoration_Failed and Maximum_Iterations_Exceeded can end on a feasible point).
FEASIBILITY_TOL = 1e-9
# Two solutions are the same branch when every variable agrees to this fraction of its box width.
DEDUPE_TOL = 1e-5
# Drift factor range scanned for the k_y window edges.
KY_SCAN = (1e-2, 1e2)
KY_SCAN_POINTS = 401


def calibrate(
    host: SymbolicModel,
    spec: CalibrationSpec,
    options: RunOptions | None = None,
    target_frequency_hz: float | None = None,
    target_growth_rate: float | None = None,
) -> CalibrationResult:
    """Calibrate ``host`` so that its dominant eigenvalue is the target.

    Parameters
    ----------
    host
        Symbolic model whose nominal values hold the shape (e.g. seed ratios 11:20:10).
    spec
        The ``calibration`` section.
    options
        Progress display.
    target_frequency_hz, target_growth_rate
        Already-resolved target (e.g. identified from a signal); override ``spec.target``.

    Returns
    -------
    CalibrationResult
        ``status == "ok"`` only if a solution was found whose LAPACK-dominant eigenvalue meets the
        target to ``spec.verify_rtol``; all branches found are listed side by side.
    """
    options = options or RunOptions()
    t0 = time.perf_counter()
    target_frequency_hz, target_growth_rate = _resolve_target(spec, target_frequency_hz, target_growth_rate)
    problem = build_problem(host, spec, target_frequency_hz, target_growth_rate)
    starts = start_points(problem, spec.multistart, spec.random_seed)
    outcomes = [solve_from(problem, z0) for z0 in progress(starts, "calibration starts", options)]
    candidates, labels = _accept(problem, outcomes)
    solutions = _solutions(problem, candidates, labels, spec.verify_rtol)
    records = tuple(
        StartRecord(
            start=problem.free_values(o.z_start),
            solver_status=o.solver_status,
            iterations=o.iterations,
            solve_time_s=o.solve_time_s,
            constraint_violation=o.constraint_violation,
            outcome=label,
        )
        for o, label in zip(outcomes, labels)
    )
    status, message, selected, best_growth = _decide(problem, spec, solutions, records)
    return CalibrationResult(
        status=status,
        message=message,
        target_frequency_hz=float(target_frequency_hz),
        target_growth_rate_per_s=float(target_growth_rate),
        structural_damping=spec.structural_damping.describe(),
        free_names=tuple(v.name for v in problem.variables),
        solutions=tuple(solutions),
        selected=selected,
        selection_rule=spec.select,
        starts=records,
        uniqueness=_uniqueness(solutions, records),
        total_time_s=time.perf_counter() - t0,
        best_reachable_growth_rate_per_s=best_growth,
    )


def _resolve_target(
    spec: CalibrationSpec, frequency_hz: float | None, growth_rate: float | None
) -> tuple[float, float]:
    """The target (frequency [Hz], growth rate [1/s]): the arguments if given, else the spec's numbers."""
    if (frequency_hz is None) != (growth_rate is None):
        raise ValueError("pass both target_frequency_hz and target_growth_rate, or neither")
    if frequency_hz is None:
        frequency_hz, growth_rate = spec.target.resolved()
    if not frequency_hz > 0:
        raise ValueError(f"target frequency must be > 0 Hz, got {frequency_hz}")
    return frequency_hz, growth_rate


def _accept(
    problem: CalibrationProblem, outcomes: list[SolveOutcome]
) -> tuple[list[tuple[int, SolveOutcome]], list[str]]:
    """The starts that reached a solution, and each start's outcome label (solutions filled in later)."""
    candidates: list[tuple[int, SolveOutcome]] = []
    labels: list[str] = []
    for k, o in enumerate(outcomes):
        feasible = o.constraint_violation <= FEASIBILITY_TOL and within_bounds(problem, o.z)
        # With a regulariser a feasible point is not yet the minimum-deviation one: require IPOPT's success.
        accepted = feasible and (o.solver_status in SUCCESS_STATUSES or not problem.regularised)
        if accepted:
            candidates.append((k, o))
            labels.append("")  # the solution it joins, filled in by _solutions
        elif feasible:
            labels.append("not_converged")
        elif o.solver_status == "Infeasible_Problem_Detected":
            labels.append("infeasible")
        else:
            labels.append(f"failed ({o.solver_status})")
    return candidates, labels


def _solutions(
    problem: CalibrationProblem, candidates: list[tuple[int, SolveOutcome]], labels: list[str], rtol: float
) -> list[CalibrationSolution]:
    """The verified branches, ordered; ``labels`` of the accepted starts name their branch."""
    groups = _deduplicate(problem, candidates)
    solutions: list[CalibrationSolution] = []
    for members in groups:
        best = min(members, key=lambda ko: (ko[1].constraint_violation, ko[1].objective))
        solutions.append(_verify(problem, best[1], len(members), rtol))
    # Order: verified solutions first, then by the k_y factor's position (low to high), then deviation.
    order = sorted(range(len(solutions)), key=lambda i: (solutions[i].status != STATUS_OK, _shape_key(solutions[i])))
    rank = {old: new for new, old in enumerate(order)}
    for g, members in enumerate(groups):
        for k, _ in members:
            labels[k] = f"solution {rank[g]}"
    return [solutions[i] for i in order]


def start_points(problem: CalibrationProblem, n: int, random_seed: int = 0) -> list[np.ndarray]:
    """The nominal point, then a scrambled Halton spread over the variable box.

    A stiffness scale is not spread: at each start it is set so that the mean natural frequency is
    at the target (the frequency fixes the scale; the spread of the other variables finds branches).
    """
    vars_ = problem.variables
    z_nom = np.array([v.z_nominal for v in vars_])
    pts = [z_nom]
    if n > 1:
        lo = np.array([v.z_bounds[0] for v in vars_])
        hi = np.array([v.z_bounds[1] for v in vars_])
        u = qmc.Halton(d=len(vars_), scramble=True, seed=random_seed).random(n - 1)
        pts += [lo + (hi - lo) * row for row in u]
    out = []
    for z in pts:
        z = np.array(z, dtype=float)
        for i, v in enumerate(vars_):
            if v.kind == "stiffness_scale":
                z[i] = v.to_z(frequency_matched_scale(problem, z, i))
        out.append(z)
    return out


def _deduplicate(problem: CalibrationProblem, candidates: list[tuple[int, SolveOutcome]]) -> list[list]:
    widths = np.array([max(v.z_bounds[1] - v.z_bounds[0], 1e-300) for v in problem.variables])
    groups: list[list] = []
    for k, o in candidates:
        for g in groups:
            if np.max(np.abs(g[0][1].z - o.z) / widths) <= DEDUPE_TOL:
                g.append((k, o))
                break
        else:
            groups.append([(k, o)])
    return groups


def _shape_key(s: CalibrationSolution) -> tuple:
    ky = s.parameters.get("ky_N_per_m")
    kx = s.parameters.get("kx_N_per_m")
    ratio = ky / kx if ky is not None and kx else 0.0
    return (ratio, s.deviation)


def _verify(problem: CalibrationProblem, o: SolveOutcome, n_starts: int, rtol: float) -> CalibrationSolution:
    """Recompute every eigenvalue with LAPACK and check the target is met and dominant."""
    values = problem.parameter_values(o.z)
    M, D, K = problem.host.evaluate(values)
    A = state_matrix(M, D, K)
    lam = np.linalg.eigvals(A)
    target = complex(problem.target_growth_rate, problem.omega_t)
    matched = complex(lam[int(np.argmin(np.abs(lam - target)))])
    dominant = complex(max(lam, key=lambda e: (e.real, e.imag)))
    err_f = abs(matched.imag - target.imag) / target.imag
    # A zero growth-rate target has no relative scale: measure against |lambda| instead.
    err_g = abs(matched.real - target.real) / max(abs(target.real), 1e-12 * abs(target))
    is_dominant = matched.real >= dominant.real - neutral_tolerance(A)
    if err_f <= rtol and err_g <= rtol:
        status = STATUS_OK if is_dominant else "not_dominant"
    else:
        status = "target_missed"
    n = problem.host.n_dof
    v = o.x[len(problem.variables) : len(problem.variables) + n] + 1j * o.x[len(problem.variables) + n :]
    R = (M * target**2 + D * target + K) @ v
    scale = (np.linalg.norm(M, 2) * abs(target) ** 2 + np.linalg.norm(D, 2) * abs(target) + np.linalg.norm(K, 2))
    residual = float(np.linalg.norm(R) / (scale * np.linalg.norm(v)))
    moved = tuple(
        MovedParameter(var.name, float(var.nominal), float(var.to_value(float(z))))
        for var, z in zip(problem.variables, o.z)
    )
    return CalibrationSolution(
        status=status,
        free_values=problem.free_values(o.z),
        parameters=values,
        moved=moved,
        eigenvalues=lam,
        matched_eigenvalue=matched,
        dominant_eigenvalue_per_s=dominant,
        is_dominant=bool(is_dominant),
        relative_error_frequency=float(err_f),
        relative_error_growth_rate=float(err_g),
        eigen_residual=residual,
        constraint_violation=o.constraint_violation,
        deviation=problem.deviation(o.z),
        solver_status=o.solver_status,
        iterations=o.iterations,
        solve_time_s=o.solve_time_s,
        n_starts=n_starts,
        window=ky_window(problem.host, values),
        host_nominal=dict(problem.host.nominal),
    )


def ky_window(host: SymbolicModel, values: dict[str, float]) -> StabilityWindow | None:
    """The interval of the k_y drift factor r around r = 1 in which the model is unstable.

    Edges: a scan of the spectral abscissa over r (geometric grid on :data:`KY_SCAN`), bracketed
    sign changes refined by brentq. None when the model has no ``ky_N_per_m`` or is stable at r = 1.
    """
    if "ky_N_per_m" not in host.parameter_names:
        return None
    j = host.index("ky_N_per_m")
    p = host.parameter_vector(values)
    ky = p[j]

    def abscissa(r: np.ndarray) -> np.ndarray:
        P = np.tile(p, (len(r), 1))
        P[:, j] = r * ky
        return np.linalg.eigvals(host.state_matrices(P)).real.max(axis=-1)

    def sa(r: float) -> float:
        return float(abscissa(np.array([r]))[0])

    crossing = _frequency_crossing(host, p, j)
    r = np.unique(np.concatenate([np.geomspace(*KY_SCAN, KY_SCAN_POINTS), [1.0]]))
    g = abscissa(r)
    i1 = int(np.searchsorted(r, 1.0))
    if not g[i1] > 0:
        return StabilityWindow(None, None, crossing, None, None, KY_SCAN)
    lower = upper = None
    lo = i1
    while lo > 0 and g[lo - 1] > 0:
        lo -= 1
    if lo > 0:
        lower = brentq(sa, r[lo - 1], r[lo], xtol=1e-13, rtol=1e-13)
    hi = i1
    while hi < len(r) - 1 and g[hi + 1] > 0:
        hi += 1
    if hi < len(r) - 1:
        upper = brentq(sa, r[hi], r[hi + 1], xtol=1e-13, rtol=1e-13)
    k = lo + int(np.argmax(g[lo : hi + 1]))
    a, b = r[max(k - 1, 0)], r[min(k + 1, len(r) - 1)]
    res = minimize_scalar(lambda x: -sa(x), bounds=(a, b), method="bounded", options={"xatol": 1e-10})
    peak, peak_g = (float(res.x), float(-res.fun)) if -res.fun >= g[k] else (float(r[k]), float(g[k]))
    return StabilityWindow(
        lower_edge=None if lower is None else float(lower),
        upper_edge=None if upper is None else float(upper),
        crossing=crossing,
        peak=peak,
        peak_growth_rate_per_s=peak_g,
        scan_range=KY_SCAN,
        curve_r=r,
        curve_growth_rate_per_s=g,
    )


def _frequency_crossing(host: SymbolicModel, p: np.ndarray, j: int) -> float | None:
    """r at which the uncoupled natural frequencies K11/M11 and K22/M22 (at mu = 0) coincide.

    Defined for 2-DOF models; the diagonal is affine in k_y, so two evaluations give the root.
    """
    if host.n_dof != 2:
        return None
    q = p.copy()
    if "mu" in host.parameter_names:
        q[host.index("mu")] = 0.0

    def f(r: float) -> float:
        x = q.copy()
        x[j] = r * p[j]
        M, _, K = (np.array(X) for X in host.matrices_function(x))
        return K[0, 0] / M[0, 0] - K[1, 1] / M[1, 1]

    f0, f1 = f(0.0), f(1.0)
    if f1 == f0:
        return None
    rc = -f0 / (f1 - f0)
    return float(rc) if rc > 0 else None


def _decide(
    problem: CalibrationProblem,
    spec: CalibrationSpec,
    solutions: list[CalibrationSolution],
    records: tuple[StartRecord, ...],
) -> tuple[str, str, int | None, float | None]:
    target = f"{problem.target_growth_rate:g} 1/s at {problem.target_frequency_hz:g} Hz"
    ok = [i for i, s in enumerate(solutions) if s.status == STATUS_OK]
    if ok:
        pool = ok
        if spec.select in ("below_crossing", "above_crossing"):
            pool = [i for i in ok if solutions[i].window and solutions[i].window.side_of_crossing == spec.select]
            if not pool:
                sides = [solutions[i].window.side_of_crossing if solutions[i].window else None for i in ok]
                return (
                    "no_branch",
                    f"the target {target} is met by {len(ok)} solution(s), on sides {sides}, none "
                    f"{spec.select.replace('_', ' ')} as requested by select",
                    None,
                    None,
                )
        sel = min(pool, key=lambda i: solutions[i].deviation)
        s = solutions[sel]
        msg = (
            f"calibrated: LAPACK dominant eigenvalue {s.growth_rate_per_s:.9g} + i 2 pi {s.frequency_hz:.9g} Hz "
            f"(relative errors {s.relative_error_growth_rate:.1e}, {s.relative_error_frequency:.1e}); "
            f"IPOPT {s.solver_status} in {s.iterations} iterations"
        )
        if len(ok) > 1:
            msg += f"; {len(ok)} solutions (branches) meet the target, solution {sel} selected ({spec.select})"
        return STATUS_OK, msg, sel, None
    if any(s.status == "not_dominant" for s in solutions):
        s = next(s for s in solutions if s.status == "not_dominant")
        return (
            "not_dominant",
            f"the target {target} is met only by a mode that is not the fastest growing: the dominant "
            f"eigenvalue is {s.dominant_eigenvalue_per_s.real:.6g} + {s.dominant_eigenvalue_per_s.imag:.6g}i; "
            "no calibrated model produced",
            None,
            None,
        )
    if solutions:
        return (
            "target_missed",
            f"IPOPT reported solutions, but LAPACK eigenvalues miss the target {target} by more than "
            f"{spec.verify_rtol:g} relative; no calibrated model produced",
            None,
            None,
        )
    counts: dict[str, int] = {}
    for r in records:
        counts[r.solver_status] = counts.get(r.solver_status, 0) + 1
    statuses = ", ".join(f"{k} x{v}" for k, v in sorted(counts.items()))
    best = best_reachable_growth_rate(problem, random_seed=spec.random_seed)
    out_of_reach = best is not None and best < problem.target_growth_rate
    if out_of_reach or any(r.outcome == "infeasible" for r in records):
        msg = f"the target {target} is not reachable within the bounds (no feasible point from {len(records)} starts; IPOPT: {statuses})"
        if best is not None:
            msg += f"; the largest growth rate found at {problem.target_frequency_hz:g} Hz is {best:.6g} 1/s"
        return "infeasible", msg + "; no calibrated model produced", None, best
    return (
        "failed",
        f"IPOPT found no solution from {len(records)} starts ({statuses}) and infeasibility is not "
        "established; raise max_iterations or multistart. No calibrated model produced",
        None,
        best,
    )


def _uniqueness(solutions: list[CalibrationSolution], records: tuple[StartRecord, ...]) -> str:
    n = len(records)
    hit = sum(r.outcome.startswith("solution") for r in records)
    ok = [s for s in solutions if s.status == STATUS_OK]
    if n == 1:
        return "Uniqueness not examined: one start (set multistart > 1)."
    if len(ok) == 1 and len(solutions) == 1:
        return (
            f"Unique within the bounds as far as multi-start shows: {hit} of {n} starts (nominal point "
            f"plus a Halton spread over the bounds) converged, all to the same point."
        )
    if len(solutions) > 1:
        return (
            f"{len(solutions)} distinct solutions found from {n} starts ({hit} converged); "
            f"{len(ok)} meet the target as the dominant eigenvalue. They are listed side by side."
        )
    if solutions:  # one point, and it fails the LAPACK check (not dominant, or target missed)
        return (
            f"One point from {n} starts ({hit} converged), status {solutions[0].status}: it does not meet the "
            "target as the dominant eigenvalue."
        )
    return f"No solution from {n} starts."


def best_reachable_growth_rate(
    problem: CalibrationProblem, n_samples: int = 64, n_best: int = 6, random_seed: int = 0
) -> float | None:
    """Largest growth rate of a mode at the target frequency within the bounds (local, multi-start).

    Same equations as the calibration with a = sigma / omega_t free and maximised; used only to
    tell the user how far an infeasible target is from reach. The growth rate is flat where the
    model is stable (equal modal damping gives every stable mode the same sigma), so the starts are
    the ``n_best`` most unstable of ``n_samples`` spread points, each from its dominant mode.
    """
    samples = start_points(problem, n_samples, random_seed)
    abscissa = [spectral_abscissa(problem.state_matrix(z)) for z in samples]
    starts = [samples[i] for i in np.argsort(abscissa)[::-1][:n_best]]
    opts = {"print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes", "ipopt.max_iter": 500}
    solver = ca.nlpsol("max_growth", "ipopt", problem._nlp_max_growth, opts)
    lbx, ubx = problem.bounds()
    lbx, ubx = np.append(lbx, -1.0), np.append(ubx, 1.0)
    best = None
    for z0 in starts:
        v0, lam0 = problem.start_eigenvector(z0, dominant=True)
        c = np.concatenate([v0.real, v0.imag])
        x0 = np.concatenate([z0, v0.real, v0.imag, [lam0.real / problem.omega_t]])
        try:
            sol = solver(x0=x0, lbx=lbx, ubx=ubx, lbg=0.0, ubg=0.0, p=c)
        except RuntimeError:
            continue
        x = np.array(sol["x"]).ravel()
        g = np.array(sol["g"]).ravel()
        if np.max(np.abs(g)) <= FEASIBILITY_TOL:
            growth = float(x[-1] * problem.omega_t)
            best = growth if best is None else max(best, growth)
    return best


__all__ = ["best_reachable_growth_rate", "calibrate", "ky_window", "start_points"]
