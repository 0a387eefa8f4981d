"""Sweep throughput: spectral-abscissa evaluations per second, batched against a per-point loop.

Run: python benchmarks/bench_sweep.py [--repeats 5]. Prints a table and writes
benchmarks/results_sweep.json. Three ways on the same points, in the same process:
* batched: one CasADi map call builds all state matrices, one stacked LAPACK call (numpy);
* per-point loop: one CasADi call and one LAPACK call per point (what a naive sweep does);
* LAPACK only: numpy eigvals on prebuilt matrices, the floor for any method.
"""

from __future__ import annotations

import argparse
import json
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from tmd_design.models import TMDAttachment, friction_oscillator, tmd_si, with_tmds
from tmd_design.stability import spectral_abscissa


def models():
    host = friction_oscillator({"mu": 0.5, "dx_N_s_per_m": 0.1, "dy_N_s_per_m": 0.1})
    m, k, d = tmd_si(0.05, 1.0, 0.1, 1.0, 4.5)
    return {"2-DOF (4x4)": host, "2-DOF + TMD (6x6)": with_tmds(host, [TMDAttachment("tmd1", "y", m, k, d)])}


def timed(fn, repeats):
    out = []
    for _ in range(repeats):
        t = time.perf_counter()
        fn()
        out.append(time.perf_counter() - t)
    return statistics.median(out), (min(out), max(out))


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--points", type=int, default=20000)
    ap.add_argument("--loop-points", type=int, default=2000)
    args = ap.parse_args()
    rows = []
    for label, model in models().items():
        P = model.parameter_batch({"mu": np.linspace(0.0, 0.6, args.points)})
        Pl = P[: args.loop_points]
        A = model.state_matrices(P)
        batched, b_rng = timed(lambda: spectral_abscissa(model.state_matrices(P)), args.repeats)
        lapack, l_rng = timed(lambda: spectral_abscissa(A), args.repeats)
        f = model.state_function
        loop, lo_rng = timed(lambda: [np.linalg.eigvals(np.array(f(p))).real.max() for p in Pl], args.repeats)
        rows.append({
            "model": label,
            "batched_evals_per_s": args.points / batched,
            "loop_evals_per_s": args.loop_points / loop,
            "lapack_only_evals_per_s": args.points / lapack,
            "speedup_batched_vs_loop": (args.points / batched) / (args.loop_points / loop),
            "batched_fraction_of_lapack_limit": lapack / batched,
            "spread_s": {"batched": b_rng, "loop": lo_rng, "lapack": l_rng},
        })
    print(f"{'model':22s} {'batched/s':>12s} {'loop/s':>10s} {'LAPACK/s':>12s} {'speed-up':>9s} {'of limit':>9s}")
    for r in rows:
        print(f"{r['model']:22s} {r['batched_evals_per_s']:12.0f} {r['loop_evals_per_s']:10.0f} "
              f"{r['lapack_only_evals_per_s']:12.0f} {r['speedup_batched_vs_loop']:9.1f} {r['batched_fraction_of_lapack_limit']:9.2f}")
    out = {"machine": platform.platform(), "processor": platform.processor(), "repeats": args.repeats, "rows": rows}
    Path(__file__).with_name("results_sweep.json").write_text(json.dumps(out, indent=2))


if __name__ == "__main__":
    main()
