"""Scaling of the robust designer: time against drift samples, number of TMDs and host size.

Run: ``python benchmarks/bench_scaling.py [--quick]``; writes ``benchmarks/results_scaling.json``.
Objective ``min_max_growth``, baselines off, the designer's full time (NLP build, multi-start,
exchange loop, dense verification, sensitivity). Axes:

* drift samples 11..161 on the shipped brake-moan design problem (tolerance corners included, so
  scenarios = 5 x samples);
* 1..3 TMDs on the brake-moan host (on y, x, y), with the shipped tolerance corners as scenarios
  (4^n + 1 corners per drift sample) and without them; each count in its own subprocess with a
  time limit, the 3-TMD case once (it takes minutes), the others repeated;
* host size: a chain of n = 2..20 unit masses (neighbour and ground springs, a ~290 Hz band),
  friction coupling K_f with ONE off-diagonal entry placed to make the two closest modes flutter,
  mu chosen so the nominal growth rate is 0.78 % of the flutter frequency (the brake-moan ratio
  12.8 / (2 pi 260)), 1 % mass-proportional damping, drift of ``stiffness_scale`` in [0.9, 1.1];
  TMD on the DOF with the largest unstable-mode amplitude, tuned to that mode. Each size runs in
  its own subprocess with a time limit; a size that times out or fails is recorded as such and
  the larger sizes are skipped.

Fitted log-log slopes (np.polyfit of log time on log size) over the cases that finished; one
mid-size case is profiled with cProfile (top functions by own time).
"""

from __future__ import annotations

import argparse
import cProfile
import io
import json
import pathlib
import pstats
import subprocess
import sys
import time

import numpy as np
from scipy.optimize import brentq

from _common import CALIBRATED, HERE, machine, spread, versions, write_json
from tmd_design.design import design_tmd
from tmd_design.models import friction_oscillator, matrix_model
from tmd_design.progress import RunOptions
from tmd_design.spec.design import DesignSpec
from tmd_design.stability import spectral_abscissa

QUIET = RunOptions(quiet=True)
GROWTH_FRACTION = 12.8 / (2 * np.pi * 260.0)


def brake_spec(**update) -> DesignSpec:
    from bench_design_baselines import shipped_spec

    s = shipped_spec()
    base = {"objective": "min_max_growth", "baselines": s.baselines.model_copy(update={"enabled": False})}
    return s.model_copy(update={**base, **update})


def chain(n: int, f0_hz: float = 260.0, zeta: float = 0.01):
    """(M, D, K_s, K_f, mu, info) of the unstable n-DOF chain (see module docstring)."""
    w0 = 2 * np.pi * f0_hz
    kc = 0.5 * w0**2
    Ks = np.diag(w0**2 * (1.0 + 0.3 * np.arange(n) / max(n - 1, 1)))
    for i in range(n - 1):
        Ks[i, i] += kc
        Ks[i + 1, i + 1] += kc
        Ks[i, i + 1] -= kc
        Ks[i + 1, i] -= kc
    M = np.eye(n)
    lam, Phi = np.linalg.eigh(Ks)
    a = int(np.argmin(np.diff(lam)))
    pa, pb = Phi[:, a], Phi[:, a + 1]
    # modal couplings of K_f = e_p e_q^T: (pa_p pb_q)(pb_p pa_q) < 0 is the flutter-prone sign
    C = np.outer(pa, pb) * np.outer(pb, pa)
    np.fill_diagonal(C, 0.0)
    p, q = (int(v) for v in np.unravel_index(np.argmin(C), C.shape))
    Kf = np.zeros((n, n))
    Kf[p, q] = w0**2
    wref = float(np.sqrt(0.5 * (lam[a] + lam[a + 1])))
    D = 2 * zeta * wref * M

    def growth(mu: float) -> float:
        A = np.block([[np.zeros((n, n)), np.eye(n)], [-(Ks + mu * Kf), -D]])
        return float(spectral_abscissa(A[None])[0])

    target = GROWTH_FRACTION * wref
    mus = np.linspace(0.0, 5.0, 1001)
    g = np.array([growth(m) for m in mus])
    k = int(np.flatnonzero(g > target)[0])
    mu = brentq(lambda m: growth(m) - target, mus[k - 1], mus[k])
    return M, D, Ks, Kf, mu, {"modes": [a, a + 1], "friction_entry": [p, q]}


def chain_case(n: int) -> dict:
    M, D, Ks, Kf, mu, info = chain(n)
    host = matrix_model(M, D, Ks, Kf, mu)
    _, Dm, Km = host.evaluate()
    A = np.block([[np.zeros((n, n)), np.eye(n)], [-Km, -Dm]])
    lam, V = np.linalg.eig(A)
    i = int(np.argmax(lam.real))
    f_hz = abs(lam[i].imag) / (2 * np.pi)
    dof = int(np.argmax(np.abs(V[:n, i])))
    spec = DesignSpec(objective="min_max_growth", reference_frequency_hz=f_hz,
                      baselines={"enabled": False}, tmds=[{"name": "tmd1", "dof": host.dof_names[dof]}],
                      uncertain=[{"parameter": "stiffness_scale", "range": [0.9, 1.1], "samples": 21}])
    t0 = time.perf_counter()
    r = design_tmd(host, spec, QUIET)
    return {"size": n, **_row(r, time.perf_counter() - t0), "host_growth_rate": float(lam[i].real),
            "frequency_hz": f_hz, "tmd_dof": dof, "mu": mu, **info}


def _row(r, t: float) -> dict:
    return {"status": "ok", "time_s": t, "solver_time_s": r.solver_time_s, "worst_case_growth_rate": r.worst_case_growth_rate,
            "solver_status": r.solver_status, "verified": r.verified, "iterations": r.iterations,
            "exchange_rounds": r.exchange_rounds, "n_scenarios": r.n_scenarios,
            "multistart": [{"status": m["status"], "iterations": m["iterations"]} for m in r.multistart]}


def _repeat(fn, repeats: int) -> dict:
    times, r = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        r = fn()
        times.append(time.perf_counter() - t0)
    st = spread(times)
    return {**_row(r, st["median_s"]), "timing": st}


def slope(rows: list[dict]) -> float | None:
    ok = [(r["size"], r["time_s"]) for r in rows if r.get("status") == "ok"]
    if len(ok) < 2:
        return None
    x, y = np.log([a for a, _ in ok]), np.log([b for _, b in ok])
    return float(np.polyfit(x, y, 1)[0])


def drift_axis(samples, repeats) -> list[dict]:
    host = friction_oscillator(CALIBRATED)
    rows = []
    for n in samples:
        spec = brake_spec()
        spec = spec.model_copy(update={"uncertain": (spec.uncertain[0].model_copy(update={"samples": n}),)})
        rows.append({"size": n, **_repeat(lambda: design_tmd(host, spec, QUIET), repeats)})
        print(f"drift samples {n:4d}: {rows[-1]['time_s']:7.2f} s, scenarios {rows[-1]['n_scenarios']}, "
              f"{rows[-1]['solver_status']}", flush=True)
    return rows


def tmd_case(n: int, repeats: int, tolerances: bool) -> dict:
    host = friction_oscillator(CALIBRATED)
    dofs = ("y", "x", "y")
    base = brake_spec()
    tmds = tuple(base.tmds[0].model_copy(update={"name": f"tmd{i + 1}", "dof": dofs[i]}) for i in range(n))
    spec = base.model_copy(update={"tmds": tmds, "tolerances": base.tolerances.model_copy(update={"as_scenarios": tolerances})})
    return {"size": n, "dofs": list(dofs[:n]), **_repeat(lambda: design_tmd(host, spec, QUIET), repeats)}


def _in_subprocess(args: list[str], size: int, timeout_s: float) -> dict:
    """One case in a fresh interpreter with a time limit: a hang or crash becomes a row."""
    t0 = time.perf_counter()
    try:
        p = subprocess.run([sys.executable, __file__, *args], capture_output=True, text=True, timeout=timeout_s, cwd=HERE)
    except subprocess.TimeoutExpired:
        return {"size": size, "status": "timeout", "message": f"not finished within {timeout_s:.0f} s",
                "time_s_lower_bound": time.perf_counter() - t0}
    if p.returncode != 0:
        return {"size": size, "status": "failed", "message": p.stderr.strip()[-600:]}
    return json.loads(p.stdout.strip().splitlines()[-1])


def tmd_axis(counts, repeats, tolerances: bool, timeout_s: float) -> list[dict]:
    rows = []
    for n in counts:
        rep = repeats if n < 3 else 1  # the 3-TMD case runs for minutes: once
        rows.append(_in_subprocess(["--tmd-case", str(n), str(rep), str(int(tolerances))], n, timeout_s))
        r = rows[-1]
        print(f"TMDs {n} (tolerance corners {tolerances}): {r['status']} {r.get('time_s', float('nan')):7.2f} s, "
              f"scenarios {r.get('n_scenarios')}, {r.get('solver_status', r.get('message'))}", flush=True)
    return rows


def host_axis(sizes, timeout_s: float) -> list[dict]:
    rows, stop = [], None
    for n in sizes:
        if stop is not None:
            rows.append({"size": n, "status": "skipped", "message": f"size {stop} did not finish"})
            continue
        rows.append(_in_subprocess(["--chain-case", str(n)], n, timeout_s))
        r = rows[-1]
        if r["status"] != "ok":
            stop = n
        print(f"chain n={n:3d}: {r['status']} {r.get('time_s', float('nan')):7.2f} s "
              f"{r.get('solver_status', r.get('message', ''))}", flush=True)
    return rows


def profile(samples: int, top: int = 14) -> dict:
    host = friction_oscillator(CALIBRATED)
    spec = brake_spec()
    spec = spec.model_copy(update={"uncertain": (spec.uncertain[0].model_copy(update={"samples": samples}),)})
    pr = cProfile.Profile()
    t0 = time.perf_counter()
    pr.enable()
    r = design_tmd(host, spec, QUIET)
    pr.disable()
    total = time.perf_counter() - t0
    st = pstats.Stats(pr, stream=io.StringIO())
    rows = []
    for (file, line, fn), (cc, nc, tt, ct, _) in st.stats.items():
        rows.append({"function": f"{pathlib.Path(file).name}:{line}({fn})", "own_s": tt, "cumulative_s": ct, "calls": nc})
    by_own = sorted(rows, key=lambda d: -d["own_s"])[:top]
    interesting = ("solve", "verify_design", "sensitivity", "screened_starts", "setup", "__init__", "growth",
                   "host_minor_polynomials", "eigvals")
    by_cum = sorted([d for d in rows if any(k in d["function"] for k in interesting)], key=lambda d: -d["cumulative_s"])[:top]
    return {"case": f"brake-moan, {samples} drift samples, 1 TMD", "total_s": total, "ipopt_s": r.solver_time_s,
            "top_own_time": by_own, "top_cumulative": by_cum}


def run(quick: bool = False) -> dict:
    rep = 1 if quick else 3
    drift = drift_axis((11, 41, 161) if quick else (11, 21, 41, 81, 161), rep)
    tmds = tmd_axis((1, 2) if quick else (1, 2, 3), 1 if quick else 2, True, 120.0 if quick else 300.0)
    tmds_nt = tmd_axis((1, 2) if quick else (1, 2, 3), 1, False, 120.0 if quick else 300.0)
    sizes = (2, 3, 5) if quick else (2, 3, 4, 5, 6, 8, 10, 14, 20)
    host = host_axis(sizes, 60.0 if quick else 150.0)
    prof = profile(41 if quick else 81)
    return {"benchmark": "scaling", "drift_samples": {"rows": drift, "slope": slope(drift)},
            "tmds": {"rows": tmds, "slope": slope(tmds)}, "tmds_no_tolerance_corners": {"rows": tmds_nt, "slope": slope(tmds_nt)},
            "host_dofs": {"rows": host, "slope": slope(host)}, "profile": prof}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--chain-case", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--tmd-case", nargs=3, type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--out", default=str(HERE / "results_scaling.json"))
    args = ap.parse_args()
    if args.chain_case is not None:
        print(json.dumps(chain_case(args.chain_case), default=float))
        return
    if args.tmd_case is not None:
        n, rep, tol = args.tmd_case
        print(json.dumps(tmd_case(n, rep, bool(tol)), default=float))
        return
    out = run(args.quick)
    for k in ("drift_samples", "tmds", "tmds_no_tolerance_corners", "host_dofs"):
        print(f"log-log slope {k}: {out[k]['slope']}")
    out["machine"], out["versions"] = machine(), versions()
    write_json(pathlib.Path(args.out), out)


if __name__ == "__main__":
    main()
