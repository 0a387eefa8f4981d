"""Spectral-abscissa throughput: batched against a per-point loop against the LAPACK floor,
and the full (mass ratio x damping ratio) map with drift samples end to end.

Run: ``python benchmarks/bench_sweep.py [--repeats 5] [--quick]``; writes
``benchmarks/results_sweep.json``. Three ways on the same points, same process:

* batched: one CasADi map call builds all state matrices, one stacked numpy eigvals call;
* per-point loop: one CasADi call and one eigvals call per point (what a naive sweep does);
* LAPACK floor: stacked eigvals on prebuilt matrices -- numpy calls LAPACK geev once per
  matrix in C, so this is the limit of any method that needs one LAPACK call per matrix.

Cases: the seed 2-DOF model (4 x 4) and the calibrated brake-moan host + TMD (6 x 6).
Map: calibrated host + TMD (tuned to 260 Hz), mass ratio 0.01..0.15 x damping ratio 0.01..0.3 at
100 x 100, 41 drift samples r in [0.7, 1.3] each (410,000 spectral abscissae) through
``ParameterSpace.state_matrices`` with the virtual parameters ``tmd1_mass_ratio``,
``tmd1_damping_ratio`` and ``ky_drift``, reduced to the worst case over drift per map point.
The per-point loop is timed on a subset and extrapolated (stated in the output).
"""

from __future__ import annotations

import argparse

import numpy as np

from _common import CALIBRATED, HERE, machine, timed, versions, write_json
from tmd_design.build import attach
from tmd_design.models import friction_oscillator
from tmd_design.spec.model import TMDSpec
from tmd_design.stability import spectral_abscissa


def tmd_space():
    tmd = TMDSpec(mass_ratio=0.05, tuning_ratio=1.0, damping_ratio=0.1, reference_frequency_hz=260.0)
    return attach(friction_oscillator(CALIBRATED), [tmd])


def cases():
    seed = friction_oscillator({"mu": 0.5, "dx_N_s_per_m": 0.1, "dy_N_s_per_m": 0.1})
    space = tmd_space()
    return {
        "seed 2-DOF (4x4)": (seed, lambda N: seed.parameter_batch({"mu": np.linspace(0.0, 0.6, N)})),
        "brake-moan host + TMD (6x6)": (space.model, lambda N: space.batch({"ky_drift": np.linspace(0.7, 1.3, N)})),
    }


def throughput(points: int, loop_points: int, repeats: int) -> list[dict]:
    rows = []
    for label, (model, make) in cases().items():
        P = make(points)
        Pl = P[:loop_points]
        A = model.state_matrices(P)
        f = model.state_function
        _, b = timed(lambda: spectral_abscissa(model.state_matrices(P)), repeats)
        _, lap = timed(lambda: spectral_abscissa(A), repeats)
        _, lo = timed(lambda: [np.linalg.eigvals(np.array(f(p))).real.max() for p in Pl], repeats)
        _, lo_pre = timed(lambda: [np.linalg.eigvals(a).real.max() for a in A[:loop_points]], repeats)
        rows.append({
            "case": label, "points": points, "loop_points": loop_points,
            "batched": {**b, "evals_per_s": points / b["median_s"]},
            "loop": {**lo, "evals_per_s": loop_points / lo["median_s"]},
            "loop_prebuilt_matrices": {**lo_pre, "evals_per_s": loop_points / lo_pre["median_s"]},
            "lapack_floor": {**lap, "evals_per_s": points / lap["median_s"]},
            "speedup_batched_vs_loop": (points / b["median_s"]) / (loop_points / lo["median_s"]),
            "batched_fraction_of_lapack_floor": lap["median_s"] / b["median_s"],
        })
    return rows


def mass_damping_map(n_mass: int, n_damp: int, n_drift: int, repeats: int, loop_points: int) -> dict:
    """Worst growth over drift on a (mass ratio x damping ratio) grid, end to end."""
    space = tmd_space()
    mr = np.linspace(0.01, 0.15, n_mass)
    zr = np.linspace(0.01, 0.30, n_damp)
    r = np.linspace(0.7, 1.3, n_drift)
    MR, ZR = (a.ravel() for a in np.meshgrid(mr, zr, indexing="ij"))

    def batched() -> np.ndarray:
        worst = np.full(MR.size, -np.inf)
        for rk in r:  # one drift value per batch: bounds memory at n_mass * n_damp matrices
            A = space.state_matrices({"tmd1_mass_ratio": MR, "tmd1_damping_ratio": ZR, "ky_drift": np.full(MR.size, rk)})
            worst = np.maximum(worst, spectral_abscissa(A))
        return worst.reshape(n_mass, n_damp)

    worst, b = timed(batched, repeats)
    # per-point loop on a subset: parameter vector, CasADi call, eigvals per point
    f = space.model.state_function
    idx = np.random.default_rng(0).choice(MR.size * n_drift, size=loop_points, replace=False)

    def loop() -> list[float]:
        out = []
        for k in idx:
            i, j = divmod(int(k), n_drift)
            p = space.batch({"tmd1_mass_ratio": MR[i], "tmd1_damping_ratio": ZR[i], "ky_drift": r[j]})[0]
            out.append(np.linalg.eigvals(np.array(f(p))).real.max())
        return out

    _, lo = timed(loop, max(1, repeats // 2))
    total = MR.size * n_drift
    per_point = lo["median_s"] / loop_points
    i, j = np.unravel_index(int(np.argmin(worst)), worst.shape)
    return {
        "grid": [n_mass, n_damp, n_drift], "evaluations": total, "batched": {**b, "evals_per_s": total / b["median_s"]},
        "loop_subset": {**lo, "points": loop_points},
        "loop_extrapolated_s": per_point * total,
        "speedup_batched_vs_loop": per_point * total / b["median_s"],
        "best_point": {"mass_ratio": float(mr[i]), "damping_ratio": float(zr[j]), "worst_growth_rate": float(worst[i, j])},
        "stable_fraction": float(np.mean(worst < 0)),
        "note": f"per-point loop timed on {loop_points} random points of the map and extrapolated linearly",
    }


def run(quick: bool = False, repeats: int | None = None) -> dict:
    repeats = repeats or (3 if quick else 5)
    rows = throughput(5000 if quick else 20000, 1000 if quick else 2000, repeats)
    mp = mass_damping_map(100, 100, 41, 1 if quick else 3, 1000 if quick else 4000)
    return {"benchmark": "sweep", "repeats": repeats, "rows": rows, "map": mp}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--repeats", type=int, default=None)
    ap.add_argument("--out", default=str(HERE / "results_sweep.json"))
    args = ap.parse_args()
    out = run(args.quick, args.repeats)
    print(f"{'case':30s} {'batched/s':>12s} {'loop/s':>10s} {'floor/s':>12s} {'speed-up':>9s} {'of floor':>9s}")
    for r in out["rows"]:
        print(f"{r['case']:30s} {r['batched']['evals_per_s']:12.0f} {r['loop']['evals_per_s']:10.0f} "
              f"{r['lapack_floor']['evals_per_s']:12.0f} {r['speedup_batched_vs_loop']:9.1f} "
              f"{r['batched_fraction_of_lapack_floor']:9.2f}")
    m = out["map"]
    print(f"map {m['grid']}: {m['evaluations']} evaluations in {m['batched']['median_s']:.2f} s batched; "
          f"loop extrapolated {m['loop_extrapolated_s']:.1f} s (x{m['speedup_batched_vs_loop']:.1f})")
    out["machine"], out["versions"] = machine(), versions()
    write_json(__import__("pathlib").Path(args.out), out)


if __name__ == "__main__":
    main()
