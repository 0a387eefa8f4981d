"""The designer against what a strong user would run, on chain hosts of 2 to 64 DOFs, 1 and 3 TMDs.

Run: ``python benchmarks/bench_designer_scaling.py [--quick] [--sizes ...] [--sizes-3 ...]``; writes
``benchmarks/results_designer_scaling.json``. Hosts: :func:`bench_scaling.chain` (n unit masses,
a ~290 Hz band, one friction entry making the two closest modes flutter at 0.78 % growth);
TMDs on the DOFs with the largest unstable-mode amplitude (one per DOF, round robin on the
2-DOF host), tuned to that mode; drift of ``stiffness_scale`` over [0.9, 1.1], 21 Chebyshev
samples, the default tolerance corners (tuning +-2 %, damping +-20 %) as scenarios,
``min_max_growth``. Contenders, each in its own subprocess with a time limit, repeats
interleaved (designer, SLSQP, ..., designer, SLSQP, ...), medians reported:

* ``designer``: :func:`tmd_design.design.design_tmd`, baselines off; its time includes the NLP
  build, box screening, multi-start, exchange loop, dense verification and sensitivity report;
* ``slsqp_centre``: scipy SLSQP on the raw sampled worst case (max over every optimisation
  scenario of the LAPACK spectral abscissa), finite-difference gradients, from the box centre;
* ``slsqp_best_of_3``: the same from three Halton-spread starts (centre first), best answer;
* ``pygranso``: PyGRANSO (BFGS-SQP for nonsmooth problems, torch autograd through eigvals) from
  the centre, where it is installed;
* ``differential_evolution``: scipy, vectorised over batched LAPACK, popsize 15, atol 1e-3 1/s.

The contenders' times cover their optimisation only (the scenario set is built for them outside
the clock); every answer is then checked by the designer's dense LAPACK verification, so the
"verified" column compares like with like. A ``crossover`` axis times the designer's two NLP
formulations (``factor``, ``band``) on small hosts, the measurement behind ``factor_max_dof``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import time
from typing import Any

import numpy as np

from _common import HERE, machine, speed_probe, versions, write_json

CONTENDERS = ("designer", "slsqp_centre", "slsqp_best_of_3", "pygranso", "differential_evolution")


def case_spec(n: int, n_tmd: int, formulation: str = "auto"):
    """(host, spec) of the n-DOF chain with n_tmd TMDs (module docstring)."""
    from bench_scaling import chain
    from tmd_design.models import matrix_model
    from tmd_design.spec.design import DesignSpec

    M, D, Ks, Kf, mu, _ = chain(n)
    host = matrix_model(M, D, Ks, Kf, mu)
    _, Dm, Km = host.evaluate()
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Km, -Dm]])
    lam, V = np.linalg.eig(A)
    i = int(np.argmax(lam.real))
    order = np.argsort(-np.abs(V[:n, i]))
    tmds = [{"name": f"tmd{k + 1}", "dof": host.dof_names[int(order[k % n])]} for k in range(n_tmd)]
    spec = DesignSpec(objective="min_max_growth", reference_frequency_hz=abs(lam[i].imag) / (2 * np.pi),
                      baselines={"enabled": False}, tmds=tmds, solver={"formulation": formulation},
                      uncertain=[{"parameter": "stiffness_scale", "range": [0.9, 1.1], "samples": 21}])
    return host, spec


def one(contender: str, n: int, n_tmd: int, formulation: str = "auto") -> dict[str, Any]:
    """One timed run of one contender; the answer verified on the designer's dense grid."""
    from bench_design_baselines import pygranso_available, slsqp
    from tmd_design.design import baselines as bl
    from tmd_design.design import design_tmd
    from tmd_design.design.setup import setup
    from tmd_design.design.starts import starts
    from tmd_design.progress import RunOptions

    host, spec = case_spec(n, n_tmd, formulation)
    extra: dict[str, Any] = {}
    if contender == "designer":
        t0 = time.perf_counter()
        r = design_tmd(host, spec, RunOptions(quiet=True))
        t = time.perf_counter() - t0
        o = r.optimality
        # its time includes its own dense verification
        return {"time_s": t, "time_to_verified_s": t, "verification_time_s": r.verification_time_s,
                "sensitivity_time_s": r.sensitivity_time_s,
                "worst_case_growth_rate": r.worst_case_growth_rate, "verified": r.verified,
                "x": [float(a) for a in r.x], "solver_status": r.solver_status, "iterations": r.iterations,
                "n_scenarios": r.n_scenarios, "n_dense": r.n_dense, "exchange_rounds": r.exchange_rounds,
                "formulation": type(setup(host, spec).problem).__name__,
                "optimality": None if o is None else {"screened_points": o.screened_points, "gap_to_screened": o.gap_to_screened,
                                                      "starts": o.starts, "starts_agreeing": o.starts_agreeing,
                                                      "passed": o.passed}}
    s = setup(host, spec)
    t0 = time.perf_counter()
    if contender == "slsqp_centre":
        x, extra = slsqp(s, "min_max_growth", s.space.center())
    elif contender == "slsqp_best_of_3":
        runs = [slsqp(s, "min_max_growth", x0) for x0 in starts(s.space, 3)]
        worst = [float(s.ev.worst(x[None], s.scenarios)[0]) for x, _ in runs]
        x, extra = runs[int(np.argmin(worst))]
        extra = {**extra, "sampled_worst_per_start": worst}
    elif contender == "pygranso":
        ok, why = pygranso_available()
        if not ok:
            return {"status": "unavailable", "message": why}
        x, extra = pygranso_solve_n(s, s.space.center(), maxit=200)
    elif contender == "differential_evolution":
        # a strong user's DE: vectorised, every trial evaluated in full (not the product's early rejection)
        b = bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, "min_max_growth", 0.0, 0, 15, 300, 1e-8, 1e-3,
                  early_rejection=False)
        t = b.time_s
        return {"time_s": t, "time_to_verified_s": t, "worst_case_growth_rate": b.worst_case_growth_rate,
                "x": [float(a) for a in b.x],
                "nfev": b.settings["nfev"], "nit": b.settings["nit"], "note": "time includes its dense verification"}
    else:
        raise ValueError(contender)
    t = time.perf_counter() - t0
    t1 = time.perf_counter()
    v = s.verify(np.asarray(x, float), s.scenarios)
    t_verify = time.perf_counter() - t1
    return {"time_s": t, "time_to_verified_s": t + t_verify, "verification_time_s": t_verify,
            "worst_case_growth_rate": v.worst_case_growth_rate, "x": [float(a) for a in x], **extra}


def pygranso_solve_n(s, x0: np.ndarray, maxit: int) -> tuple[np.ndarray, dict]:
    """PyGRANSO on the sampled worst case for any number of TMDs (torch eigvals, exact subgradients)."""
    import torch
    from bench_design_baselines import torch_abscissa
    from pygranso.pygranso import pygranso
    from pygranso.pygransoStruct import pygransoStruct

    sp, scen = s.space, s.scenarios
    w = sp.omega_ref_rad_per_s
    free = np.flatnonzero(sp.free)
    lo, hi = sp.lower[free], sp.upper[free]
    Mh, Dh, Kh = (torch.tensor(H) for H in scen.host_stacks(s.host))
    fac = torch.tensor(scen.tolerance_factors)
    dofs = [s.host.dof_names.index(t.dof) for t in sp.tmds]
    ns = len(scen)
    base = torch.tensor(sp.center())
    lo_t, hi_t, free_t = torch.tensor(lo), torch.tensor(hi), torch.tensor(free)

    def growth(u):
        x = base.clone().index_put((free_t,), lo_t + (hi_t - lo_t) * u.reshape(-1))
        xe = x[None, :] * fac
        tmds = []
        for i, j in enumerate(dofs):
            m = xe[:, 3 * i] * sp.host_mass_kg[i]
            om = xe[:, 3 * i + 1] * w
            tmds.append((j, m, m * om**2, 2 * xe[:, 3 * i + 2] * m * om))
        return torch_abscissa(Mh, Dh, Kh, tmds, w, ns)

    def comb(X):
        u = X.u
        ci = pygransoStruct()
        ci.box = torch.cat([-u.reshape(-1), u.reshape(-1) - 1.0]).reshape(-1, 1)
        return growth(torch.clamp(u, 0.0, 1.0)).max() / 10.0, ci, None

    opts = pygransoStruct()
    opts.torch_device = torch.device("cpu")
    opts.x0 = torch.tensor((x0[free] - lo) / (hi - lo), dtype=torch.double).reshape(-1, 1)
    opts.print_level = 0
    opts.QPsolver = "osqp"
    opts.quadprog_info_msg = False
    opts.double_precision = True
    opts.maxit = maxit
    sol = pygranso(var_spec={"u": [free.size, 1]}, combined_fn=comb, user_opts=opts)
    best = sol.best if getattr(sol, "best", None) is not None else sol.final
    u = np.clip(best.x.detach().numpy().ravel(), 0, 1)
    x = sp.center()
    x[free] = lo + (hi - lo) * u
    return x, {"termination_code": int(sol.termination_code), "iters": int(sol.iters), "maxit": maxit}


def _subprocess(args: list[str], timeout_s: float) -> dict[str, Any]:
    t0 = time.perf_counter()
    try:
        p = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True, timeout=timeout_s, cwd=HERE)
    except subprocess.TimeoutExpired:
        return {"status": "timeout", "message": f"not finished within {timeout_s:.0f} s",
                "time_s_lower_bound": time.perf_counter() - t0}
    if p.returncode != 0:
        return {"status": "failed", "message": p.stderr.strip()[-800:]}
    out = json.loads(p.stdout.strip().splitlines()[-1])
    return {"status": out.pop("status", "ok"), **out}


def _summary(runs: list[dict]) -> dict[str, Any]:
    ok = [r for r in runs if r["status"] == "ok"]
    if not ok:
        return {"status": runs[0]["status"], "message": runs[0].get("message", ""), "runs": runs}
    times = [r["time_s"] for r in ok]
    # to a verified answer: the contender's optimisation plus the same dense verification as the
    # designer's (each run says what that took, see ``one``)
    verified = [r["time_to_verified_s"] for r in ok]
    last = ok[-1]
    return {"status": "ok", "median_time_s": statistics.median(times), "times_s": times,
            "median_time_to_verified_s": statistics.median(verified),
            "worst_case_growth_rate": last["worst_case_growth_rate"], "runs": runs}


def scaling(cases, repeats_small: int, repeats_large: int, timeout_s: float,
            contenders: dict[str, int] | None = None, contenders_3: set[str] | None = None) -> list[dict]:
    """``contenders``: name -> largest host size it runs at (default: every contender, every size);
    ``contenders_3``: those that run with several TMDs (default: the same)."""
    rows = []
    limits = contenders or {c: 10**9 for c in CONTENDERS}
    several = set(limits) if contenders_3 is None else set(contenders_3)
    for n_tmd, sizes in cases:
        for n in sizes:
            reps = repeats_small if n <= 16 else repeats_large
            runs: dict[str, list[dict]] = {c: [] for c in CONTENDERS}
            skip: set[str] = {c for c in CONTENDERS if n > limits.get(c, -1) or (n_tmd > 1 and c not in several)}
            for rep in range(reps):
                for c in CONTENDERS:
                    if c in skip:
                        continue
                    r = _subprocess(["--one", c, str(n), str(n_tmd)], timeout_s)
                    runs[c].append(r)
                    if r["status"] != "ok":
                        skip.add(c)  # a timeout or failure is not repeated
                    print(f"n={n:3d} tmds={n_tmd} rep {rep + 1}/{reps} {c:24s} {r['status']:8s} "
                          f"{r.get('time_s', float('nan')):8.2f} s  worst {r.get('worst_case_growth_rate', float('nan')):+.5f}",
                          flush=True)
            out = {c: _summary(v) for c, v in runs.items() if v}
            out.update({c: {"status": "not run"} for c in CONTENDERS if c not in out})
            rows.append({"size": n, "n_tmd": n_tmd, "repeats": reps, "contenders": out})
    return rows


def crossover(sizes, repeats: int, timeout_s: float) -> list[dict]:
    rows = []
    for n in sizes:
        runs: dict[str, list[dict]] = {"factor": [], "band": []}
        for _ in range(repeats):
            for form in runs:
                runs[form].append(_subprocess(["--one", "designer", str(n), "1", form], timeout_s))
        rows.append({"size": n, "dof_with_tmd": n + 1, **{f: _summary(v) for f, v in runs.items()}})
        print(f"crossover n={n}: " + ", ".join(f"{f} {rows[-1][f].get('median_time_s', float('nan')):.2f} s" for f in runs),
              flush=True)
    return rows


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="sizes 2, 4, 8 with one TMD, one repeat")
    ap.add_argument("--sizes", type=int, nargs="*", default=[2, 4, 8, 16, 32, 64])
    ap.add_argument("--sizes-3", type=int, nargs="*", default=[8, 20], help="host sizes with 3 TMDs")
    ap.add_argument("--repeats", type=int, default=3, help="interleaved repeats up to 16 DOFs")
    ap.add_argument("--repeats-large", type=int, default=1, help="repeats above 16 DOFs")
    ap.add_argument("--timeout", type=float, default=900.0, help="per run [s]")
    ap.add_argument("--crossover", type=int, nargs="*", default=[2, 3, 4, 5, 6])
    ap.add_argument("--contenders", nargs="*", default=None, metavar="NAME[:MAX_DOF]",
                    help="contenders to run (default all), each up to an optional largest host size")
    ap.add_argument("--contenders-3", nargs="*", default=None, metavar="NAME",
                    help="contenders to run with 3 TMDs (default: those of --contenders)")
    ap.add_argument("--out", default=str(HERE / "results_designer_scaling.json"))
    ap.add_argument("--one", nargs="+", help=argparse.SUPPRESS)
    a = ap.parse_args()
    if a.one:
        c, n, k = a.one[0], int(a.one[1]), int(a.one[2])
        form = a.one[3] if len(a.one) > 3 else "auto"
        print(json.dumps({"status": "ok", **one(c, n, k, form)} if c in CONTENDERS else {"status": "failed"}, default=float))
        return
    if a.quick:
        a.sizes, a.sizes_3, a.repeats, a.crossover = [2, 4, 8], [], 1, [2, 4]
    limits = None
    if a.contenders is not None:
        limits = {}
        for item in a.contenders:
            name, _, cap = item.partition(":")
            if name not in CONTENDERS:
                ap.error(f"unknown contender {name!r}; one of {', '.join(CONTENDERS)}")
            limits[name] = int(cap) if cap else 10**9
    t0 = time.perf_counter()
    data = {"machine": machine(), "versions": versions(),
            "setup": {"drift": "stiffness_scale in [0.9, 1.1], 21 Chebyshev samples", "tolerance_corners": True,
                      "objective": "min_max_growth", "timeout_s": a.timeout, "repeats": a.repeats,
                      "repeats_large": a.repeats_large, "contenders": a.contenders, "contenders_3": a.contenders_3},
            "scaling": scaling([(1, a.sizes), (3, a.sizes_3)], a.repeats, a.repeats_large, a.timeout, limits,
                               None if a.contenders_3 is None else set(a.contenders_3)),
            "crossover": crossover(a.crossover, a.repeats, a.timeout)}
    data["wall_s"] = time.perf_counter() - t0
    data["speed_probe_end"] = speed_probe()
    write_json(__import__("pathlib").Path(a.out), data)


if __name__ == "__main__":
    main()
