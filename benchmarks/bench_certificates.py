"""Benchmark: frozen-time interval certificate vs a 20001-point LAPACK grid, plus the LMIs.

Standalone: ``python benchmarks/bench_certificates.py [--repeats 7]``; writes
benchmarks/results_certificates.json next to this file. Hosts: the damped seed 2-DOF model, the
calibrated brake-moan host and the low-k_y-edge variant, each with a TMD (mass ratio 0.05,
tuning ratio 1 at 260 Hz, damping ratio 0.1) on y, and a minimax TMD (0.1, 0.845, 0.0131) that
stabilises the calibrated host on the whole interval; drift of ky by r in [0.7, 1.3] and, where the
full interval is not stable, on a stable sub-interval.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import platform
import time

import numpy as np

from tmd_design.certificates import (
    LMISettings,
    decay_rate_bisection,
    drift_family,
    drift_polynomial,
    grid_decay_rate,
    prepare_interval,
    widest_certified_interval,
    widest_stable_half_width,
)
from tmd_design.models import TMDAttachment, friction_oscillator, tmd_si, with_tmds
from tmd_design.reference_hosts import HIGH_EDGE
from tmd_design.reference_hosts import LOW_EDGE as REF_LOW_EDGE

W_REF = 2 * np.pi * 260.0
KY = "ky_N_per_m"
CALIBRATED = dict(HIGH_EDGE)
LOW_EDGE = dict(REF_LOW_EDGE)


def _tmd(host: dict, dof: str = "y", ratios: tuple[float, float, float] = (0.05, 1.0, 0.1)):
    m, k, d = tmd_si(*ratios, 1.0, W_REF)
    return with_tmds(friction_oscillator(host), [TMDAttachment("t", dof, m, k, d)])


def cases():
    seed = friction_oscillator({"mu": 0.2, "dx_N_s_per_m": 0.1, "dy_N_s_per_m": 0.1})
    return [
        ("seed_damped_mu0.2_d0.1", seed, 5.0, (0.7, 1.3)),
        ("calibrated+tmd_y", _tmd(CALIBRATED), W_REF, (0.7, 1.3)),
        # A minimax TMD for the calibrated host (Nelder-Mead on a 121-point grid, mass ratio 0.1):
        # worst case interior (r ~ 0.843), a stand-in for an optimised design.
        ("calibrated+minimax_tmd_y", _tmd(CALIBRATED, "y", (0.1, 0.845, 0.0131)), W_REF, (0.7, 1.3)),
        ("low_edge+tmd_y", _tmd(LOW_EDGE), W_REF, (0.7, 1.3)),
        ("low_edge+tmd_y", _tmd(LOW_EDGE), W_REF, (0.7, 1.1)),
        ("low_edge+tmd_x", _tmd(LOW_EDGE, "x"), W_REF, (0.7, 1.1)),
    ]


def median_time(fn, repeats: int):
    times, out = [], None
    for _ in range(repeats):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, float(np.median(times))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--no-lmi", action="store_true")
    ap.add_argument("--out", default=str(pathlib.Path(__file__).with_name("results_certificates.json")))
    args = ap.parse_args()
    rows = []
    for name, model, w, iv in cases():
        fam = drift_family(model, KY, {}, w)
        poly, t_poly = median_time(lambda: drift_polynomial(drift_family(model, KY, {}, w)), args.repeats)
        prep, t_prep = median_time(lambda: prepare_interval(fam, iv, poly), args.repeats)
        _, t_check = median_time(lambda: prep.check(0.0), args.repeats)
        dec, t_bis = median_time(lambda: decay_rate_bisection(prep), args.repeats)
        grid, t_grid = median_time(lambda: grid_decay_rate(fam, iv, 20001), args.repeats)
        row = {
            "case": name,
            "interval_factor": list(iv),
            "omega_ref_rad_per_s": w,
            "n_dof": model.n_dof,
            "certified": dec.certified,
            "reason": dec.reason,
            "certified_decay_rate_1_per_s": dec.decay_rate_1_per_s,
            "rejected_decay_rate_1_per_s": dec.upper_bound_1_per_s,
            "bisection_iterations": dec.iterations,
            "grid_decay_rate_1_per_s": grid.decay_rate_1_per_s,
            "grid_worst_r": grid.worst_r,
            "relative_difference": (
                None if dec.decay_rate_1_per_s is None
                else (grid.decay_rate_1_per_s - dec.decay_rate_1_per_s) / abs(grid.decay_rate_1_per_s)
            ),
            "median_seconds": {
                "symbolic_polynomial": t_poly,
                "prepare_interval": t_prep,
                "single_check": t_check,
                "decay_rate_bisection": t_bis,
                "certificate_total": t_poly + t_prep + t_bis,
                "grid_20001": t_grid,
            },
            "frozen_widest_half_width": widest_stable_half_width(fam, polynomial=poly),
        }
        if not args.no_lmi:
            t0 = time.perf_counter()
            L = widest_certified_interval(model, KY, iv, {}, w, settings=LMISettings())
            s = L.to_summary()
            s.pop("solves")
            s["seconds"] = time.perf_counter() - t0
            row["lmi"] = s
        rows.append(row)
        ms = row["median_seconds"]
        print(
            f"{name:26s} {str(iv):12s} certified={dec.certified!s:5s} "
            f"beta={dec.decay_rate_1_per_s} grid={grid.decay_rate_1_per_s:.9g} rel={row['relative_difference']} "
            f"check {1e3 * ms['single_check']:.2f} ms, bisection {1e3 * ms['decay_rate_bisection']:.1f} ms, "
            f"total {1e3 * ms['certificate_total']:.1f} ms, grid {1e3 * ms['grid_20001']:.1f} ms"
            + ("" if args.no_lmi else f"; LMI widest w={row['lmi']['widest_half_width']} "
               f"statuses {row['lmi']['status_counts']}")
        )
    out = {
        "benchmark": "certificates",
        "repeats": args.repeats,
        "python": platform.python_version(),
        "machine": platform.machine(),
        "cases": rows,
    }
    path = pathlib.Path(args.out)
    path.write_text(json.dumps(out, indent=2))
    print(f"wrote {path}")


if __name__ == "__main__":
    main()
