"""Benchmark of the robust TMD designer against differential_evolution and brute-force grids.

Run: ``python benchmarks/bench_design.py [--repeats N] [--quick]``. On both calibrated hosts
(high-k_y edge: contract calibration; low-k_y edge: issue 10) and both objectives it times,
interleaved per repeat (so machine load hits all alike), medians over ``--repeats``:

* ``warm`` (the headline): ``design_tmd`` without baselines on a prebuilt
  :class:`~tmd_design.design.Designer` (NLP already built), time = ``DesignResult.total_time_s``:
  start screening, IPOPT multi-start (3 starts), exchange loop and every LAPACK check, the final
  one on the full dense grid (2001 drift points x 5 tolerance corners); for ``min_mass`` also the
  min-max optimisation it starts from. Excluded: the NLP build and the sensitivity report.
* ``cold``: a fresh ``design_tmd`` call. ``cold_time_s`` = NLP build + the warm part;
  ``cold_call_time_s`` = the whole call's wall time (also the sensitivity report; the measure
  used before this benchmark distinguished warm and cold).
* scipy differential_evolution on the same LAPACK worst-case objective and scenarios (stated
  settings, unchanged), time including the dense verification of its result; also the time its
  best score first came within 1e-3 1/s (min_max) or 1e-5 (min_mass score) of its final one;
* brute-force grids at 11, 21, 31 points per variable (quality reference, timed once).

Every winner is verified on the same dense grid; writes ``benchmarks/results_design.json``.

``shipped`` (the done-when measurement of issue 4): the design section of
``problems/brake_moan_260hz.yaml`` exactly as the report runs it, on its calibrated host (the
high-k_y-edge host, equal to the calibration to 1e-9, see tests/test_design.py): one cold
``design_tmd_all`` (NLP build, both objectives, every check) against the report's two
differential_evolution baselines (min_max_growth and min_mass, the file's DE settings, each with
its dense verification), interleaved per repeat.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import statistics
import time

import numpy as np

from tmd_design import api
from tmd_design.design import baselines as bl
from tmd_design.design import Designer, design_tmd, design_tmd_all
from tmd_design.design.solve import setup
from tmd_design.design.verify import verify_design
from tmd_design.models import friction_oscillator
from tmd_design.progress import RunOptions
from tmd_design.spec.design import DesignSpec
from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")
LOW_EDGE = shipped_host("seed_tmd_variant")

HOSTS = {"high_ky_edge": dict(HIGH_EDGE), "low_ky_edge": dict(LOW_EDGE)}
QUIET = RunOptions(quiet=True)
SHIPPED = pathlib.Path(__file__).resolve().parents[1] / "problems" / "brake_moan_260hz.yaml"


def shipped_problem(repeats: int) -> dict:
    """Cold designer run of the shipped design section vs the report's two DE baselines."""
    spec = api.load(SHIPPED).problem.design
    spec = spec.model_copy(update={"baselines": spec.baselines.model_copy(update={"enabled": False})})
    host = friction_oscillator(dict(HIGH_EDGE))
    b = spec.baselines
    s = setup(host, spec)  # scenarios and evaluator for the DE baselines (built once, not timed)
    cold, call, de_time, rs, des = [], [], [], None, {}
    for _ in range(repeats):
        t0 = time.perf_counter()
        rs = design_tmd_all(host, spec, QUIET)
        call.append(time.perf_counter() - t0)
        cold.append(rs[0].setup_time_s + sum(r.total_time_s for r in rs))
        t_de = 0.0
        for obj in spec.objectives:
            margin = spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if obj == "min_mass" else 0.0)
            des[obj] = bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, obj, margin, b.de_random_seed, b.de_popsize,
                             b.de_maxiter, b.de_tol, b.de_atol_per_s)
            t_de += des[obj].time_s
        de_time.append(t_de)
    med = statistics.median
    out = {
        "problem": str(SHIPPED.relative_to(SHIPPED.parents[1])), "objectives": list(spec.objectives),
        "designer_cold_time_s_median": med(cold), "designer_cold_time_s_all": cold,
        "designer_call_time_s_median": med(call), "designer_call_time_s_all": call,
        "de_total_time_s_median": med(de_time), "de_total_time_s_all": de_time,
        "ratio_cold_designer_over_de": med(cold) / med(de_time),
        "ratio_call_designer_over_de": med(call) / med(de_time),
        "designs": {r.objective: {**design_entry(r), "total_time_s": r.total_time_s} for r in rs},
        "de": {o: {"worst_case_growth_rate": d.worst_case_growth_rate, "time_s": d.time_s,
                   "mass_ratio": d.variables[0]["mass_ratio"]} for o, d in des.items()},
    }
    mm = out["designs"].get("min_max_growth")
    if mm:
        out["min_max_growth_minus_de_per_s"] = mm["worst_case_growth_rate"] - des["min_max_growth"].worst_case_growth_rate
    print(f"shipped {out['problem']}: designer cold {med(cold):.3f} s (call incl. sensitivity reports {med(call):.3f} s) "
          f"vs DE {med(de_time):.3f} s: ratio {out['ratio_cold_designer_over_de']:.3f} "
          f"(call {out['ratio_call_designer_over_de']:.3f})", flush=True)
    return out


def design_entry(r) -> dict:
    return {"worst_case_growth_rate": r.worst_case_growth_rate, "worst_case_at": r.worst_case_at,
            "variables": [{k: v[k] for k in ("mass_ratio", "tuning_ratio", "damping_ratio")} for v in r.variables],
            "total_mass_ratio": r.total_mass_ratio, "verified": r.verified, "feasible": r.feasible,
            "solver_status": r.solver_status, "iterations": r.iterations, "exchange_rounds": r.exchange_rounds}


def _repeats(host, spec, designer, objective: str, repeats: int):
    """Interleaved warm, cold and DE runs: (last warm result, last DE result, timing lists)."""
    s = designer.setup
    margin = spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)
    t = {k: [] for k in ("warm", "cold", "cold_call", "build", "sens", "ipopt", "lapack", "de", "reach", "same")}
    r = de = None
    for _ in range(repeats):
        r = design_tmd(host, spec, QUIET, designer=designer)
        t["warm"].append(r.total_time_s)
        t["ipopt"].append(r.solver_time_s)
        t["lapack"].append(r.verification_time_s)
        t["sens"].append(r.sensitivity_time_s)
        t0 = time.perf_counter()
        rc = design_tmd(host, spec, QUIET)
        t["cold_call"].append(time.perf_counter() - t0)
        t["cold"].append(rc.setup_time_s + rc.total_time_s)
        t["build"].append(rc.setup_time_s)
        t["same"].append(bool(rc.worst_case_growth_rate == r.worst_case_growth_rate and np.array_equal(rc.x, r.x)))
        de = bl.de(s.ev, s.scenarios, s.axes, s.corners, s.counts, objective, margin)
        t["de"].append(de.time_s)
        final = de.settings["history_best"][-1]
        tol = 1e-3 if objective == "min_max_growth" else 1e-5
        hit = [ti for ti, f in zip(de.settings["history_time_s"], de.settings["history_best"]) if abs(f - final) <= tol]
        t["reach"].append(hit[0] if hit else de.time_s)
    return r, de, t


def _grids(s, objective: str, margin: float, resolutions) -> dict:
    out = {}
    for res in resolutions:
        t0 = time.perf_counter()
        X, worst = bl.grid_evaluate(s.ev, s.scenarios, res)
        i = bl.grid_pick(s.ev, X, worst, objective, margin)
        v = verify_design(s.ev, X[i], s.scenarios, s.axes, s.corners, s.counts, s.dense)
        out[str(res)] = {
            "worst_case_growth_rate": v.worst_case_growth_rate, "worst_case_at": v.worst_case_at,
            "variables": [{"mass_ratio": float(X[i][0]), "tuning_ratio": float(X[i][1]), "damping_ratio": float(X[i][2])}],
            "time_s": time.perf_counter() - t0, "points": int(X.shape[0]),
        }
    return out


def _ratios(entry: dict, r, de, spec) -> dict:
    t_de = entry["differential_evolution"]["time_s_median"]
    t_reach = entry["differential_evolution"]["time_s_to_reach_final_best_median"]
    o = entry["optimiser"]
    best_grid = min(g["worst_case_growth_rate"] for g in entry["grid"].values())
    feasible_grid = [g["variables"][0]["mass_ratio"] for g in entry["grid"].values()
                     if g["worst_case_growth_rate"] <= -spec.margin_per_s]
    return {
        "headline": "warm_optimiser_time_over_de_time",
        "warm_optimiser_time_over_de_time": o["warm_time_s_median"] / t_de,
        "cold_optimiser_time_over_de_time": o["cold_time_s_median"] / t_de,
        "cold_call_time_over_de_time": o["cold_call_time_s_median"] / t_de,
        "warm_optimiser_time_over_de_time_to_reach": o["warm_time_s_median"] / t_reach,
        "cold_optimiser_time_over_de_time_to_reach": o["cold_time_s_median"] / t_reach,
        "optimiser_minus_de_worst_per_s": r.worst_case_growth_rate - de.worst_case_growth_rate,
        "optimiser_minus_best_grid_worst_per_s": r.worst_case_growth_rate - best_grid,
        "optimiser_mass_minus_lightest_verified_feasible_grid_mass": (
            r.total_mass_ratio - min(feasible_grid) if feasible_grid else None),
        "optimiser_mass_minus_de_mass": r.total_mass_ratio - sum(v["mass_ratio"] for v in entry["differential_evolution"]["variables"]),
    }


def host_objective(host, objective: str, repeats: int, resolutions) -> tuple[dict, dict]:
    """The benchmark of one host and objective: designer (warm, cold) against DE and grids."""
    med = statistics.median
    spec = DesignSpec(objective=objective, margin_per_s=0.0, baselines={"enabled": False})
    designer = Designer(host, spec)
    r, de, t = _repeats(host, spec, designer, objective, repeats)
    margin = spec.margin_per_s + (spec.solver.feasibility_backoff_per_s if objective == "min_mass" else 0.0)
    entry = {
        "optimiser": {
            **design_entry(r),
            "warm_time_s_median": med(t["warm"]), "warm_time_s_all": t["warm"],
            "warm_ipopt_time_s_median": med(t["ipopt"]), "warm_lapack_verification_time_s_median": med(t["lapack"]),
            "sensitivity_report_time_s_median": med(t["sens"]),
            "cold_time_s_median": med(t["cold"]), "cold_time_s_all": t["cold"], "nlp_build_time_s_median": med(t["build"]),
            "cold_call_time_s_median": med(t["cold_call"]), "cold_call_time_s_all": t["cold_call"],
            "cold_result_equals_warm": all(t["same"]), "multistart": r.multistart,
        },
        "differential_evolution": {
            "worst_case_growth_rate": de.worst_case_growth_rate, "worst_case_at": de.worst_case_at,
            "variables": [{k: v[k] for k in ("mass_ratio", "tuning_ratio", "damping_ratio")} for v in de.variables],
            "time_s_median": med(t["de"]), "time_s_all": t["de"],
            "time_s_to_reach_final_best_median": med(t["reach"]),
            **{k: de.settings[k] for k in ("random_seed", "popsize", "maxiter", "tol", "atol", "nfev", "nit", "polish")},
        },
        "grid": _grids(designer.setup, objective, margin, resolutions),
    }
    entry["ratios"] = _ratios(entry, r, de, spec)
    return entry, json.loads(spec.model_dump_json())


def _print(host_name: str, objective: str, entry: dict) -> None:
    o, d, rt = entry["optimiser"], entry["differential_evolution"], entry["ratios"]
    print(f"{host_name:13s} {objective:15s} warm {o['warm_time_s_median']:.3f} s (IPOPT {o['warm_ipopt_time_s_median']:.3f}, "
          f"LAPACK {o['warm_lapack_verification_time_s_median']:.3f}) cold {o['cold_time_s_median']:.3f} s "
          f"call {o['cold_call_time_s_median']:.3f} s worst {o['worst_case_growth_rate']:9.4f} mass {o['total_mass_ratio']:.5f} "
          f"({o['solver_status']}, verified {o['verified']}) | DE {d['time_s_median']:.3f} s "
          f"(reach {d['time_s_to_reach_final_best_median']:.3f}) worst {d['worst_case_growth_rate']:9.4f} | warm/DE "
          f"{rt['warm_optimiser_time_over_de_time']:.3f} cold/DE {rt['cold_optimiser_time_over_de_time']:.3f} "
          f"call/DE {rt['cold_call_time_over_de_time']:.3f}", flush=True)
    for res, g in entry["grid"].items():
        print(f"{'':29s} grid {res:>3s}^3 {g['time_s']:6.2f} s worst {g['worst_case_growth_rate']:9.4f} "
              f"mass {g['variables'][0]['mass_ratio']:.4f}", flush=True)


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5, help="repeats of warm, cold and DE (interleaved)")
    ap.add_argument("--quick", action="store_true", help="grids 11/21 only")
    ap.add_argument("--out", default=str(pathlib.Path(__file__).with_name("results_design.json")))
    args = ap.parse_args()
    resolutions = (11, 21) if args.quick else (11, 21, 31)
    out: dict = {"timed": __doc__, "repeats": args.repeats, "settings": {}, "hosts": {}}
    out["shipped"] = shipped_problem(args.repeats)
    for host_name, nominal in HOSTS.items():
        host = friction_oscillator(nominal)
        out["hosts"][host_name] = {}
        for objective in ("min_max_growth", "min_mass"):
            entry, out["settings"] = host_objective(host, objective, args.repeats, resolutions)
            _print(host_name, objective, entry)
            out["hosts"][host_name][objective] = entry
    pathlib.Path(args.out).write_text(json.dumps(out, indent=1, default=float))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
