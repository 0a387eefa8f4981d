"""Shared helpers of the benchmark scripts: timing statistics, machine and version description.

Nothing here asserts a time: benchmarks measure and report, tests never time anything.
"""

from __future__ import annotations

import json
import os
import pathlib
import platform
import time
from collections.abc import Callable
from typing import Any

import numpy as np

from tmd_design.seed_study.hosts import shipped_host

HIGH_EDGE = shipped_host("brake_moan_260hz")

HERE = pathlib.Path(__file__).resolve().parent
ROOT = HERE.parent

# Calibrated brake-moan host (problems/brake_moan_260hz.yaml, calibrated when loaded: tmd_design.seed_study.hosts).
CALIBRATED = dict(HIGH_EDGE)


def spread(times: list[float]) -> dict[str, Any]:
    """Median, min, max and interquartile range of repeated timings [s]."""
    a = np.asarray(times, dtype=float)
    q1, q3 = (np.percentile(a, [25, 75]) if a.size > 1 else (a[0], a[0]))
    return {"median_s": float(np.median(a)), "min_s": float(a.min()), "max_s": float(a.max()),
            "iqr_s": [float(q1), float(q3)], "repeats": int(a.size), "all_s": [float(t) for t in a]}


def timed(fn: Callable[[], Any], repeats: int) -> tuple[Any, dict[str, Any]]:
    """(last result, :func:`spread` of ``repeats`` wall times)."""
    times, out = [], None
    for _ in range(max(1, repeats)):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, spread(times)


def cpu_model() -> str:
    try:
        for line in pathlib.Path("/proc/cpuinfo").read_text().splitlines():
            if line.lower().startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def memory_gib() -> float | None:
    try:
        for line in pathlib.Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal:"):
                return round(int(line.split()[1]) / 2**20, 1)
    except OSError:
        pass
    return None


def blas_info() -> dict[str, Any]:
    """BLAS/LAPACK numpy links against, threads, and OPENBLAS_CORETYPE (recorded, never changed)."""
    info: dict[str, Any] = {"OPENBLAS_CORETYPE": os.environ.get("OPENBLAS_CORETYPE"),
                            "OMP_NUM_THREADS": os.environ.get("OMP_NUM_THREADS"),
                            "OPENBLAS_NUM_THREADS": os.environ.get("OPENBLAS_NUM_THREADS")}
    try:
        cfg = np.show_config(mode="dicts")
        deps = cfg.get("Build Dependencies", {})
        info["numpy_blas"] = {k: {kk: deps[k].get(kk) for kk in ("name", "version", "openblas configuration")
                                  if kk in deps[k]} for k in ("blas", "lapack") if k in deps}
    except Exception as exc:  # older numpy: no dict mode
        info["numpy_blas"] = f"unavailable ({exc})"
    try:
        from threadpoolctl import threadpool_info

        info["threadpools"] = [{k: p.get(k) for k in ("internal_api", "version", "num_threads", "architecture")}
                               for p in threadpool_info()]
    except ImportError:
        info["threadpools"] = "threadpoolctl not installed"
    return info


def versions() -> dict[str, str | None]:
    import importlib.metadata as md

    out: dict[str, str | None] = {"python": platform.python_version()}
    for name in ("tmd_design", "casadi", "numpy", "scipy", "cvxpy", "pygranso", "torch"):
        try:
            out[name] = md.version(name)
        except md.PackageNotFoundError:
            out[name] = None
    return out


def speed_probe(repeats: int = 5) -> dict[str, float]:
    """This machine's speed now, on two fixed kernels (medians of ``repeats``): LAPACK eigenvalues
    of 40 seeded random 130 x 130 matrices on one BLAS thread (the designer's 64-DOF check) [ms per
    matrix], and a pure-Python loop of 10^6 additions [ms]. The VM's speed drifts by up to 2x within
    a day (shared, with steal time): a benchmark that records the probe at its start and end can be
    compared with another run by the probe's ratio, and shows whether the machine moved under it."""
    from threadpoolctl import threadpool_limits

    A = np.random.default_rng(0).standard_normal((40, 130, 130))
    lapack, loop = [], []
    with threadpool_limits(1, user_api="blas"):
        for _ in range(repeats):
            t0 = time.perf_counter()
            np.linalg.eigvals(A)
            lapack.append((time.perf_counter() - t0) / len(A) * 1e3)
            t0 = time.perf_counter()
            total = 0
            for i in range(10**6):
                total += i
            loop.append((time.perf_counter() - t0) * 1e3)
    return {"lapack_eigvals_130_ms": float(np.median(lapack)), "python_loop_1e6_ms": float(np.median(loop))}


def machine() -> dict[str, Any]:
    return {"platform": platform.platform(), "cpu": cpu_model(), "cores": os.cpu_count(), "memory_gib": memory_gib(),
            "load_average": [round(x, 2) for x in os.getloadavg()], "blas": blas_info(), "speed_probe": speed_probe()}


def write_json(path: pathlib.Path, data: dict) -> None:
    path.write_text(json.dumps(data, indent=1, default=_default))


def _default(o):
    if isinstance(o, np.generic):
        return o.item()
    if isinstance(o, np.ndarray):
        return o.tolist()
    return str(o)
