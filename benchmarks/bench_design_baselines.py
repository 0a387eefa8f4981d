"""Robust design on the SHIPPED brake-moan problem: the IPOPT designer against what a user would do.

Run: ``python benchmarks/bench_design_baselines.py [--quick] [--repeats N]``; writes
``benchmarks/results_design_baselines.json``. Problem: ``problems/brake_moan_260hz.yaml`` (its
``design`` section verbatim: margin 1 1/s, drift r in [0.7, 1.3] with 21 Chebyshev samples,
tuning +-2 % and damping +-20 % tolerance corners as scenarios, 2001-point dense verification) on
the calibrated host (contract calibration). Methods, each timed end to end and each answer
verified by the same dense LAPACK check (:func:`tmd_design.design.verify.verify_design`):

* ``designer``: :func:`tmd_design.design.design_tmd` without baselines (NLP build, multi-start,
  exchange loop, dense verification and the sensitivity report are all inside the time);
* ``grid_R``: brute force over the design box, R points per variable (the seed's method);
* ``differential_evolution``: scipy, on the LAPACK worst case over the same scenarios;
* ``slsqp_centre``: scipy SLSQP on the raw worst-case objective (max over scenarios of the
  spectral abscissa, finite-difference gradients) from the box centre -- the hurried user;
  min_mass: minimise mass subject to that worst case <= -margin as ONE nonsmooth constraint;
* ``slsqp_best_of_3``: the same from the designer's three screened starts, best verified answer;
* ``pygranso``: PyGRANSO (BFGS-SQP for nonsmooth problems, torch autograd through
  ``torch.linalg.eigvals``) where it installs; otherwise the reason is recorded.
"""

from __future__ import annotations

import argparse
import pathlib
import time
import traceback
from typing import Any

import numpy as np
import yaml
from scipy.optimize import minimize

from _common import CALIBRATED, HERE, ROOT, machine, spread, versions, write_json
from tmd_design.design import baselines as bl
from tmd_design.design import design_tmd
from tmd_design.design.setup import setup
from tmd_design.design.starts import screened_starts
from tmd_design.design.verify import verify_design
from tmd_design.models import friction_oscillator
from tmd_design.progress import RunOptions
from tmd_design.spec.design import DesignSpec

QUIET = RunOptions(quiet=True)
PROBLEM = ROOT / "problems" / "brake_moan_260hz.yaml"


def shipped_spec() -> DesignSpec:
    return DesignSpec.model_validate(yaml.safe_load(PROBLEM.read_text())["design"])


def _verified(s, x, objective: str, t: float, extra: dict | None = None) -> dict[str, Any]:
    v = verify_design(s.ev, np.asarray(x, float), s.scenarios, s.axes, s.corners, s.counts, s.dense)
    mass = float(np.sum(np.asarray(x)[s.space.kind_index("mass_ratio")]))
    return {"worst_case_growth_rate": v.worst_case_growth_rate, "worst_case_at": v.worst_case_at,
            "x": [float(a) for a in x], "total_mass_ratio": mass,
            "feasible": bool(v.worst_case_growth_rate <= -s.spec.margin_per_s + 1e-9), "time_s": t, **(extra or {})}


def _margin(s, objective: str) -> float:
    return s.spec.margin_per_s + (s.spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)


def slsqp(s, objective: str, x0: np.ndarray) -> tuple[np.ndarray, dict]:
    """SLSQP on the raw worst case in the unit box; the user's obvious formulation."""
    sp = s.space
    lo, hi = sp.lower[sp.free], sp.upper[sp.free]
    to_x = lambda u: sp.expand(lo + (hi - lo) * np.asarray(u))  # noqa: E731
    worst = lambda u: float(s.ev.worst(to_x(u)[None], s.scenarios)[0])  # noqa: E731
    u0 = (x0[sp.free] - lo) / (hi - lo)
    m = sp.kind_index("mass_ratio")
    nfev = [0]

    def counted(fn):
        def g(u):
            nfev[0] += 1
            return fn(u)
        return g

    if objective == "min_max_growth":
        res = minimize(counted(lambda u: worst(u) / 10.0), u0, method="SLSQP", bounds=[(0, 1)] * len(u0),
                       options={"maxiter": 200, "ftol": 1e-9})
    else:
        margin = _margin(s, objective)
        res = minimize(lambda u: float(to_x(u)[m].sum() / sp.upper[m].sum()), u0, method="SLSQP",
                       bounds=[(0, 1)] * len(u0),
                       constraints=[{"type": "ineq", "fun": counted(lambda u: -(worst(u) + margin) / 10.0)}],
                       options={"maxiter": 200, "ftol": 1e-9})
    return to_x(np.clip(res.x, 0, 1)), {"message": str(res.message), "success": bool(res.success),
                                        "nit": int(res.nit), "worst_case_evaluations": nfev[0]}


def pygranso_available() -> tuple[bool, str]:
    """PyGRANSO 1.2.0 needs two shims on numpy 2: ``numpy.core.numeric.Inf`` and an importable
    gurobipy (imported unconditionally even when OSQP is the QP solver)."""
    try:
        import numpy.core.numeric as ncn

        if not hasattr(ncn, "Inf"):
            ncn.Inf = np.inf  # removed in numpy 2; pygranso imports it by name
        import torch  # noqa: F401
        from pygranso.pygranso import pygranso  # noqa: F401
    except Exception as exc:  # any import failure means "not available", with the reason
        return False, f"{type(exc).__name__}: {exc}"
    return True, "pygranso + torch import (numpy.core.numeric.Inf shim applied)"


def torch_abscissa(Mh, Dh, Kh, tmds, w: float, ns: int):
    """(ns,) spectral abscissa [1/s] of host stacks with TMDs ``(dof index, m, k, d)`` (tensors of
    length ns) stamped by the project's own :func:`~tmd_design.models.tmd.stamp_tmd`; torch, so
    PyGRANSO gets exact subgradients through ``eigvals``."""
    import torch

    from tmd_design.core.tmd import stamp_tmd

    nh = Mh.shape[-1]
    n = nh + len(tmds)
    M = torch.zeros(ns, n, n, dtype=torch.double)
    D, K = torch.zeros_like(M), torch.zeros_like(M)
    M[:, :nh, :nh], D[:, :nh, :nh], K[:, :nh, :nh] = Mh, Dh, Kh
    for i, (j, m, k, d) in enumerate(tmds):
        stamp_tmd(M, D, K, j, nh + i, m, k, d)
    Minv = torch.linalg.inv(M)
    A = torch.zeros(ns, 2 * n, 2 * n, dtype=torch.double)
    A[:, :n, n:] = torch.eye(n, dtype=torch.double)
    A[:, n:, :n] = -Minv @ K / w**2
    A[:, n:, n:] = -Minv @ D / w
    return torch.linalg.eigvals(A).real.max(dim=-1).values * w


def pygranso_solve(s, objective: str, x0: np.ndarray, maxit: int) -> tuple[np.ndarray, dict]:
    """PyGRANSO on the nondimensional spectral abscissa (torch eigvals, exact subgradients)."""
    import torch
    from pygranso.pygranso import pygranso
    from pygranso.pygransoStruct import pygransoStruct

    sp, scen = s.space, s.scenarios
    w = sp.omega_ref_rad_per_s
    lo, hi = sp.lower[sp.free], sp.upper[sp.free]
    Mh, Dh, Kh = (torch.tensor(H) for H in scen.host_stacks(s.host))
    fac = torch.tensor(scen.tolerance_factors)
    j = s.host.dof_names.index(sp.tmds[0].dof)
    mh = sp.host_mass_kg[0]
    ns = len(scen)
    lo_t, hi_t = torch.tensor(lo), torch.tensor(hi)
    margin = _margin(s, objective)

    def growth(u):  # (ns,) spectral abscissa [1/s]
        xe = (lo_t + (hi_t - lo_t) * u.reshape(-1))[None, :] * fac
        m = xe[:, 0] * mh
        om = xe[:, 1] * w
        k, d = m * om**2, 2 * xe[:, 2] * m * om
        return torch_abscissa(Mh, Dh, Kh, [(j, m, k, d)], w, ns)

    def comb(X):
        u = X.u
        box = torch.cat([-u.reshape(-1), u.reshape(-1) - 1.0])
        g = growth(torch.clamp(u, 0.0, 1.0))
        ci = pygransoStruct()  # PyGRANSO takes named constraint blocks, each a column
        ci.box = box.reshape(-1, 1)
        if objective == "min_max_growth":
            return g.max() / 10.0, ci, None
        ci.growth = ((g + margin) / 10.0).reshape(-1, 1)
        return (lo_t[0] + (hi_t[0] - lo_t[0]) * u.reshape(-1)[0]) / hi_t[0], ci, None

    u0 = (x0[sp.free] - lo) / (hi - lo)
    opts = pygransoStruct()
    opts.torch_device = torch.device("cpu")
    opts.x0 = torch.tensor(u0, dtype=torch.double).reshape(-1, 1)
    opts.print_level = 0
    opts.QPsolver = "osqp"
    opts.quadprog_info_msg = False
    opts.double_precision = True
    opts.maxit = maxit
    sol = pygranso(var_spec={"u": [len(u0), 1]}, combined_fn=comb, user_opts=opts)
    best = sol.best if getattr(sol, "best", None) is not None else sol.final
    u = np.clip(best.x.detach().numpy().ravel(), 0, 1)
    return sp.expand(lo + (hi - lo) * u), {"termination_code": int(sol.termination_code), "iters": int(sol.iters),
                                           "maxit": maxit, "qp_solver": "osqp"}


def run(quick: bool = False, repeats: int | None = None) -> dict[str, Any]:
    repeats = repeats or (1 if quick else 3)
    resolutions = (11, 21) if quick else (11, 21, 31)
    spec = shipped_spec().model_copy(update={"baselines": shipped_spec().baselines.model_copy(update={"enabled": False})})
    host = friction_oscillator(CALIBRATED)
    s = setup(host, spec)
    out: dict[str, Any] = {"benchmark": "design_baselines", "problem": str(PROBLEM.relative_to(ROOT)),
                           "settings": {"repeats": repeats, "grid_resolutions": list(resolutions),
                                        "scenarios": len(s.scenarios), "dense_points": len(s.dense),
                                        "margin_per_s": spec.margin_per_s},
                           "objectives": {}}
    ok, why = pygranso_available()
    out["pygranso"] = {"available": ok, "note": why}
    grids = {}
    for res in resolutions:  # grid evaluation is objective independent: time it once, share it
        t0 = time.perf_counter()
        X, worst = bl.grid_evaluate(s.ev, s.scenarios, res)
        grids[res] = (X, worst, time.perf_counter() - t0)
    for objective in spec.objectives:
        rows: dict[str, Any] = {}
        times, r = [], None
        for _ in range(repeats):
            t0 = time.perf_counter()
            r = design_tmd(host, spec, QUIET, objective=objective, with_baselines=False)
            times.append(time.perf_counter() - t0)
        st = spread(times)
        rows["designer"] = _verified(s, r.x, objective, st["median_s"], {
            "timing": st, "solver_status": r.solver_status, "verified_flag": r.verified,
            "exchange_rounds": r.exchange_rounds, "designer_reported_worst": r.worst_case_growth_rate})
        margin = _margin(s, objective)
        for res, (X, worst, t_eval) in grids.items():
            t0 = time.perf_counter()
            i = bl.grid_pick(s.ev, X, worst, objective, margin)
            rows[f"grid_{res}"] = _verified(s, X[i], objective, t_eval + time.perf_counter() - t0,
                                            {"points": int(X.shape[0]), "evaluations": int(X.shape[0]) * len(s.scenarios)})
        de_times, de = [], None
        for _ in range(1 if quick else 2):
            t0 = time.perf_counter()
            de = bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, objective, margin)
            de_times.append(time.perf_counter() - t0)
        rows["differential_evolution"] = _verified(s, de.x, objective, float(np.median(de_times)),
                                                   {"timing": spread(de_times), "nfev": de.settings["nfev"]})
        t0 = time.perf_counter()
        x, info = slsqp(s, objective, s.space.center())
        rows["slsqp_centre"] = _verified(s, x, objective, time.perf_counter() - t0, info)
        t0 = time.perf_counter()
        cands = [slsqp(s, objective, x0)[0] for x0 in screened_starts(s, spec.multistart, objective)]
        t_sl = time.perf_counter() - t0
        vs = [_verified(s, c, objective, t_sl) for c in cands]
        key = (lambda v: v["worst_case_growth_rate"]) if objective == "min_max_growth" else \
            (lambda v: (not v["feasible"], v["total_mass_ratio"] if v["feasible"] else v["worst_case_growth_rate"]))
        rows["slsqp_best_of_3"] = min(vs, key=key)
        if ok:
            try:
                t0 = time.perf_counter()
                x, info = pygranso_solve(s, objective, s.space.center(), maxit=100 if quick else 300)
                rows["pygranso"] = _verified(s, x, objective, time.perf_counter() - t0, info)
            except Exception as exc:
                rows["pygranso"] = {"error": f"{type(exc).__name__}: {exc}", "traceback": traceback.format_exc()[-800:]}
        d = rows["designer"]
        for name, row in rows.items():
            if name == "designer" or "error" in row:
                continue
            row["time_ratio_vs_designer"] = row["time_s"] / d["time_s"]
            row["worst_minus_designer_per_s"] = row["worst_case_growth_rate"] - d["worst_case_growth_rate"]
            row["mass_minus_designer"] = row["total_mass_ratio"] - d["total_mass_ratio"]
        out["objectives"][objective] = rows
        for name, row in rows.items():
            if "error" in row:
                print(f"{objective:15s} {name:24s} ERROR {row['error']}", flush=True)
                continue
            print(f"{objective:15s} {name:24s} {row['time_s']:8.2f} s  worst {row['worst_case_growth_rate']:9.4f} 1/s  "
                  f"mass {row['total_mass_ratio']:.4f} feasible {row['feasible']}", flush=True)
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=None)
    ap.add_argument("--out", default=str(HERE / "results_design_baselines.json"))
    args = ap.parse_args()
    out = run(args.quick, args.repeats)
    out["machine"], out["versions"] = machine(), versions()
    write_json(pathlib.Path(args.out), out)
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
