"""Monte Carlo throughput: serial against 2 local worker processes against a Dask LocalCluster.

Run: python benchmarks/bench_monte_carlo.py [--samples 100000] [--repeats 3]. Prints a table and
writes benchmarks/results_monte_carlo.json.

Model: the low-k_y-edge brake-moan host (growth 12.8 1/s at 260 Hz) with the seed's TMD (5 % mass,
tuned to 260 Hz, 10 % damping): 3 DOF, 6 x 6 state matrices. Scatter: k_y drift uniform on
[0.9, 1.1], mu normal (0.1588, 0.01) correlated 0.3 with the drift, the TMD's tuning and damping
scattered by 2 % and 20 % (relative). One run = ``--samples`` spectral-abscissa evaluations.

Workers are started (and warmed up with one run, which builds the model in each worker) before
timing: the table is steady-state throughput; the start-up time is reported separately. Every
run's P(unstable) and spectral abscissae must agree bit for bit between executors.

A contention probe then times each chunk inside its worker: "cores used" = chunk CPU seconds /
wall seconds of the pass, and "CPU/wall in workers" = chunk CPU / chunk wall seconds (1.0 when
each worker had a core to itself; lower when other processes on the machine took the cores).
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import time
from pathlib import Path

import numpy as np

from tmd_design.build import attach
from tmd_design.executors import (DaskExecutor, ProcessExecutor, SerialExecutor, SpectralTask, chunk_rows,
                                  spectral_abscissa_task)
from tmd_design.models import friction_oscillator
from tmd_design.montecarlo import run_monte_carlo
from tmd_design.progress import RunOptions
from tmd_design.recipe import recipe_from_space
from tmd_design.spec.model import TMDSpec
from tmd_design.spec.montecarlo import MonteCarloSpec
from tmd_design.seed_study.hosts import shipped_host

LOW_EDGE = shipped_host("seed_tmd_variant")

EDGE = dict(LOW_EDGE)


def setup(samples: int, chunk: int):
    tmd = TMDSpec(mass_ratio=0.05, tuning_ratio=1.0, damping_ratio=0.1, reference_frequency_hz=260.0)
    space = attach(friction_oscillator(EDGE), [tmd])
    spec = MonteCarloSpec.model_validate({
        "kind": "monte_carlo", "name": "bench", "samples": samples, "random_seed": 1, "chunk_size": chunk,
        "parameters": [
            {"parameter": "ky_drift", "distribution": "uniform", "low": 0.9, "high": 1.1},
            {"parameter": "mu", "distribution": "normal", "mean": 0.1588, "std": 0.01},
            {"parameter": "tmd1_tuning_ratio", "distribution": "normal", "mean": 1.0, "std": 0.02, "relative": True},
            {"parameter": "tmd1_damping_ratio", "distribution": "lognormal", "mean": 1.0, "std": 0.2, "relative": True},
        ],
        "correlation": [[1, 0.3, 0, 0], [0.3, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]],
    })
    return space, spec


def timed_task(task: SpectralTask) -> tuple[float, float]:
    """(wall, CPU) seconds of one chunk inside its worker: CPU / wall < 1 means the worker waited
    for a core (other load on the machine)."""
    w, c = time.perf_counter(), time.process_time()
    spectral_abscissa_task(task)
    return time.perf_counter() - w, time.process_time() - c


def contention(ex, tasks) -> dict:
    """One pass of the chunks with per-chunk timing: compute seconds and the cores they got."""
    w = time.perf_counter()
    out = ex.map(timed_task, tasks)
    wall = time.perf_counter() - w
    task_wall, task_cpu = sum(o[0] for o in out), sum(o[1] for o in out)
    return {"wall_s": wall, "task_cpu_s": task_cpu, "task_wall_s": task_wall,
            "cpu_share_of_workers": task_cpu / task_wall, "cores_used": task_cpu / wall}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--samples", type=int, default=100_000)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--chunk", type=int, default=4096)
    ap.add_argument("--out", default=str(Path(__file__).with_name("results_monte_carlo.json")))
    args = ap.parse_args()
    space, spec = setup(args.samples, args.chunk)
    quiet = RunOptions(quiet=True)
    load_before = os.getloadavg()
    makers = {
        "serial": SerialExecutor,
        f"processes ({args.workers})": lambda: ProcessExecutor(args.workers),
        f"dask LocalCluster ({args.workers})": lambda: DaskExecutor(n_workers=args.workers),
    }
    rows, reference = [], None
    recipe = recipe_from_space(space)
    P = space.batch({"ky_drift": np.linspace(0.9, 1.1, args.samples)})
    tasks = [SpectralTask(recipe, P[sl]) for sl in chunk_rows(args.samples, args.chunk)]
    for label, make in makers.items():
        t = time.perf_counter()
        ex = make()
        try:
            first = run_monte_carlo(space, spec, quiet, executor=ex)  # warm-up: starts workers, builds models
            startup = time.perf_counter() - t
            times = []
            for _ in range(args.repeats):
                t = time.perf_counter()
                r = run_monte_carlo(space, spec, quiet, executor=ex)
                times.append(time.perf_counter() - t)
            probe = contention(ex, tasks)
        finally:
            ex.close()
        d = r.designs[0]
        if reference is None:
            reference = d
        identical = bool(np.array_equal(d.spectral_abscissa_per_s, reference.spectral_abscissa_per_s)
                         and np.array_equal(first.designs[0].spectral_abscissa_per_s, reference.spectral_abscissa_per_s))
        med = statistics.median(times)
        rows.append({"executor": label, "workers": r.run["executor"]["workers"], "median_s": med,
                     "spread_s": [min(times), max(times)], "times_s": times, "startup_and_first_run_s": startup,
                     "evals_per_s": args.samples / med, "p_unstable": d.p_unstable,
                     "p_unstable_interval": list(d.interval), "identical_to_serial": identical,
                     "contention_probe": probe})
    for row in rows:
        row["speedup_vs_serial"] = rows[0]["median_s"] / row["median_s"]
    print(f"Monte Carlo, {args.samples} spectral-abscissa evaluations per run (3-DOF brake-moan host + TMD), "
          f"median of {args.repeats}; os.cpu_count() = {os.cpu_count()}, load average before {load_before[0]:.2f}")
    print(f"{'executor':26s} {'median [s]':>10s} {'evals/s':>10s} {'speed-up':>9s} {'start-up [s]':>12s} "
          f"{'P(unstable)':>12s} {'identical':>9s} {'cores used':>10s} {'CPU/wall in workers':>19s}")
    for row in rows:
        print(f"{row['executor']:26s} {row['median_s']:10.3f} {row['evals_per_s']:10.0f} {row['speedup_vs_serial']:9.2f} "
              f"{row['startup_and_first_run_s']:12.2f} {row['p_unstable']:12.6f} {str(row['identical_to_serial']):>9s} "
              f"{row['contention_probe']['cores_used']:10.2f} {row['contention_probe']['cpu_share_of_workers']:19.2f}")
    out = {"machine": platform.platform(), "cpu_count": os.cpu_count(), "load_average_before": list(load_before),
           "load_average_after": list(os.getloadavg()), "samples": args.samples, "repeats": args.repeats,
           "chunk_size": args.chunk, "rows": rows}
    Path(args.out).write_text(json.dumps(out, indent=2))
    if not all(row["identical_to_serial"] for row in rows):
        raise SystemExit("executors disagree")


if __name__ == "__main__":
    main()
