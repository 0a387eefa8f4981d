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
from tmd_design.core import TMD
from tmd_design.models import friction_oscillator, with_tmds
from tmd_design.report.render.certificates import summary_lmi
from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")
REF_LOW_EDGE = shipped_host("seed_tmd_variant")

W_REF = 2 * np.pi * 260.0
KY = "ky_N_per_m"
CALIBRATED = dict(HIGH_EDGE)
LOW_EDGE = dict(REF_LOW_EDGE)


def _tmd(host: dict, dof: str = "y", ratios: tuple[float, float, float] = (0.05, 1.0, 0.1)):
    tmd = TMD.from_ratios("t", dof, *ratios, 1.0, 260.0)  # host mass 1 kg, tuned against 260 Hz (W_REF)
    return with_tmds(friction_oscillator(host), [tmd])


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


def bench_case(name: str, model, w: float, iv: tuple[float, float], repeats: int, lmi: bool = True) -> dict:
    """One case: timings of the certificate's steps and of the 20001-point grid; the LMIs once.

    The row's keys are the benchmark's own (read by run_all.py), not summary.json's.
    """
    fam = drift_family(model, KY, {}, w)
    poly, t_poly = median_time(lambda: drift_polynomial(drift_family(model, KY, {}, w)), repeats)
    prep, t_prep = median_time(lambda: prepare_interval(fam, iv, poly), repeats)
    _, t_check = median_time(lambda: prep.check(0.0), repeats)
    dec, t_bis = median_time(lambda: decay_rate_bisection(prep), repeats)
    grid, t_grid = median_time(lambda: grid_decay_rate(fam, iv, 20001), repeats)
    row = {
        "case": name,
        "interval_factor": list(iv),
        "omega_ref_rad_per_s": w,
        "n_dof": model.n_dof,
        "certified": dec.certified,
        "reason": dec.reason,
        "certified_decay_rate_1_per_s": dec.decay_rate_per_s,
        "rejected_decay_rate_1_per_s": dec.rejected_per_s,
        "bisection_iterations": dec.iterations,
        "grid_decay_rate_1_per_s": grid.decay_rate_per_s,
        "grid_worst_r": grid.worst_r,
        "relative_difference": (
            None if dec.decay_rate_per_s is None
            else (grid.decay_rate_per_s - dec.decay_rate_per_s) / abs(grid.decay_rate_per_s)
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
    if lmi:
        t0 = time.perf_counter()
        s = summary_lmi(widest_certified_interval(model, KY, iv, {}, w, settings=LMISettings()))
        s.pop("solves")
        s["seconds"] = time.perf_counter() - t0
        row["lmi"] = s
    return row


def _line(row: dict) -> str:
    ms = row["median_seconds"]
    text = (
        f"{row['case']:26s} {str(tuple(row['interval_factor'])):12s} certified={row['certified']!s:5s} "
        f"beta={row['certified_decay_rate_1_per_s']} grid={row['grid_decay_rate_1_per_s']:.9g} "
        f"rel={row['relative_difference']} "
        f"check {1e3 * ms['single_check']:.2f} ms, bisection {1e3 * ms['decay_rate_bisection']:.1f} ms, "
        f"total {1e3 * ms['certificate_total']:.1f} ms, grid {1e3 * ms['grid_20001']:.1f} ms"
    )
    if "lmi" in row:
        text += f"; LMI widest w={row['lmi']['widest_half_width']} statuses {row['lmi']['status_counts']}"
    return text


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=7)
    ap.add_argument("--no-lmi", action="store_true")
    ap.add_argument("--out", default=str(pathlib.Path(__file__).with_name("results_certificates.json")))
    args = ap.parse_args()
    rows = []
    for name, model, w, iv in cases():
        rows.append(bench_case(name, model, w, iv, args.repeats, lmi=not args.no_lmi))
        print(_line(rows[-1]))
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
