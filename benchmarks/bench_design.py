"""Benchmark of the robust TMD designer against differential_evolution and brute-force grids.

Run: ``python benchmarks/bench_design.py [--repeats N] [--quick]``. On both calibrated hosts
(high-k_y edge: contract calibration; low-k_y edge: issue 10) and both objectives it times

* the optimiser *including* NLP construction, multi-start, exchange loop, dense LAPACK
  verification and the sensitivity report (``design_tmd`` without baselines), median of repeats;
* scipy differential_evolution on the same LAPACK worst-case objective (stated settings);
* brute-force grids at 11, 21, 31 points per variable (the grid evaluation is shared by both
  objectives, so its time is reported once per resolution);

verifies every winner on the same dense grid and writes ``benchmarks/results_design.json``.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import time

import numpy as np

from tmd_design.design import baselines as bl
from tmd_design.design import design_tmd
from tmd_design.design.solve import setup
from tmd_design.design.verify import verify_design
from tmd_design.models import friction_oscillator
from tmd_design.progress import RunOptions
from tmd_design.spec.design import DesignSpec

S = 130154.097
D_CAL = 2 * 0.01 * 2 * np.pi * 260
HOSTS = {
    "high_ky_edge": dict(m_kg=1.0, kx_N_per_m=11 * S, ky_N_per_m=20 * S, kc_N_per_m=10 * S, mu=0.366279657,
                         dx_N_s_per_m=D_CAL, dy_N_s_per_m=D_CAL),
    "low_ky_edge": dict(m_kg=1.0, kx_N_per_m=2367975.026, ky_N_per_m=2215240.636, kc_N_per_m=753252.8556,
                        mu=0.1587894052, dx_N_s_per_m=26.79150215, dy_N_s_per_m=26.79150215),
}
QUIET = RunOptions(quiet=True)


def design_entry(r) -> dict:
    return {"worst_case_growth_rate": r.worst_case_growth_rate, "worst_case_at": r.worst_case_at,
            "variables": [{k: v[k] for k in ("mass_ratio", "tuning_ratio", "damping_ratio")} for v in r.variables],
            "total_mass_ratio": r.total_mass_ratio, "verified": r.verified, "feasible": r.feasible,
            "solver_status": r.solver_status, "iterations": r.iterations, "exchange_rounds": r.exchange_rounds}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--de-repeats", type=int, default=2)
    ap.add_argument("--quick", action="store_true", help="grids 11/21 only")
    ap.add_argument("--out", default=str(pathlib.Path(__file__).with_name("results_design.json")))
    args = ap.parse_args()
    resolutions = (11, 21) if args.quick else (11, 21, 31)
    out: dict = {"settings": {}, "hosts": {}}
    for host_name, nominal in HOSTS.items():
        host = friction_oscillator(nominal)
        out["hosts"][host_name] = {}
        for objective in ("min_max_growth", "min_mass"):
            spec = DesignSpec(objective=objective, margin_per_s=0.0, baselines={"enabled": False})
            out["settings"] = json.loads(spec.model_dump_json())
            times, r = [], None
            for _ in range(args.repeats):
                t0 = time.perf_counter()
                r = design_tmd(host, spec, QUIET)
                times.append(time.perf_counter() - t0)
            s = setup(host, spec)
            margin = spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)
            de_times, de = [], None
            for _ in range(args.de_repeats):
                de = bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, objective, margin)
                de_times.append(de.time_s)
            final = de.settings["history_best"][-1]
            hit = [t for t, f in zip(de.settings["history_time_s"], de.settings["history_best"])
                   if abs(f - final) <= 1e-3 * (1.0 if objective == "min_max_growth" else 1e-2)]
            entry = {
                "optimiser": {**design_entry(r), "time_s_median": statistics.median(times), "time_s_all": times},
                "differential_evolution": {
                    "worst_case_growth_rate": de.worst_case_growth_rate, "worst_case_at": de.worst_case_at,
                    "variables": [{k: v[k] for k in ("mass_ratio", "tuning_ratio", "damping_ratio")} for v in de.variables],
                    "time_s_median": statistics.median(de_times), "time_s_all": de_times,
                    "time_s_to_reach_final_best": hit[0] if hit else None,
                    **{k: de.settings[k] for k in ("seed", "popsize", "maxiter", "tol", "atol", "nfev", "nit", "polish")},
                },
                "grid": {},
            }
            for res in resolutions:
                t0 = time.perf_counter()
                X, worst = bl.grid_evaluate(s.ev, s.scenarios, res)
                i = bl.grid_pick(s.ev, X, worst, objective, margin)
                v = verify_design(s.ev, X[i], s.scenarios, s.axes, s.corners, s.counts, s.dense)
                entry["grid"][str(res)] = {
                    "worst_case_growth_rate": v.worst_case_growth_rate, "worst_case_at": v.worst_case_at,
                    "variables": [{"mass_ratio": float(X[i][0]), "tuning_ratio": float(X[i][1]), "damping_ratio": float(X[i][2])}],
                    "time_s": time.perf_counter() - t0, "points": int(X.shape[0]),
                }
            t_opt, t_de = entry["optimiser"]["time_s_median"], entry["differential_evolution"]["time_s_median"]
            best_grid = min(g["worst_case_growth_rate"] for g in entry["grid"].values())
            feasible_grid = [g["variables"][0]["mass_ratio"] for g in entry["grid"].values()
                             if g["worst_case_growth_rate"] <= -spec.margin_per_s]
            entry["ratios"] = {
                "optimiser_time_over_de_time": t_opt / t_de,
                "optimiser_minus_de_worst_per_s": r.worst_case_growth_rate - de.worst_case_growth_rate,
                "optimiser_minus_best_grid_worst_per_s": r.worst_case_growth_rate - best_grid,
                "optimiser_mass_minus_lightest_verified_feasible_grid_mass": (
                    r.total_mass_ratio - min(feasible_grid) if feasible_grid else None),
                "optimiser_mass_minus_de_mass": r.total_mass_ratio - sum(v["mass_ratio"] for v in entry["differential_evolution"]["variables"]),
            }
            out["hosts"][host_name][objective] = entry
            print(f"{host_name:13s} {objective:15s} optimiser {t_opt:6.2f} s worst {r.worst_case_growth_rate:9.4f} "
                  f"mass {r.total_mass_ratio:.5f} ({r.solver_status}, verified {r.verified}) | DE {t_de:6.2f} s worst "
                  f"{de.worst_case_growth_rate:9.4f} mass {entry['differential_evolution']['variables'][0]['mass_ratio']:.5f}"
                  f" | ratio {t_opt / t_de:.3f}", flush=True)
            for res, g in entry["grid"].items():
                print(f"{'':29s} grid {res:>3s}^3 {g['time_s']:6.2f} s worst {g['worst_case_growth_rate']:9.4f} "
                      f"mass {g['variables'][0]['mass_ratio']:.4f}", flush=True)
    pathlib.Path(args.out).write_text(json.dumps(out, indent=1, default=float))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
