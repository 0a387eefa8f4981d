"""The design report's curves and maps on chain hosts: budgeted counts against the full counts.

Run: ``python benchmarks/bench_report_figures.py [--sizes 8 16 32 64] [--full-max 32]``; writes
``benchmarks/results_report_figures.json``. Per chain host of
:func:`bench_designer_scaling.case_spec` (one TMD, 21 drift samples, tolerance corners): one
design (``design_tmd``, timed), then in the same process the report's drift curves, root locus and
two stability maps (:mod:`tmd_design.design.curves`) with the budgeted counts of
:mod:`tmd_design.design.budget`, and, up to ``--full-max`` DOFs, with the full counts every host
had before the budget (601 / 301 points, 41 x 41 maps) as the baseline. Both are exact LAPACK
values; the largest difference of the two maps where their grids share a design is recorded as a
check that the budget changes only the resolution.
"""

from __future__ import annotations

import argparse
import pathlib
import sys
import time
from typing import Any

import numpy as np

from _common import HERE, machine, speed_probe, versions, write_json

FULL = {"drift": 601, "locus": 301, "map": 41}


def _figures(s, r, counts: dict[str, int] | None) -> tuple[dict[str, float], Any]:
    from tmd_design.design import curves as C

    n = counts or {}
    t: dict[str, float] = {}
    t0 = time.perf_counter()
    C.drift_curves(s, r, n.get("drift"))
    t["drift_curves_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    C.root_locus(s, r, n.get("locus"))
    t["root_locus_s"] = time.perf_counter() - t0
    t0 = time.perf_counter()
    maps = [C.stability_map(s, r, tuning, "m", n.get("map")) for tuning in (float(r.x[1]), 1.0)]
    t["stability_maps_s"] = time.perf_counter() - t0
    t["total_s"] = sum(t.values())
    return t, maps


def one(size: int, full: bool) -> dict[str, Any]:
    from bench_designer_scaling import case_spec
    from tmd_design.design import budget, design_tmd
    from tmd_design.design.setup import setup
    from tmd_design.progress import RunOptions

    host, spec = case_spec(size, 1)
    t0 = time.perf_counter()
    r = design_tmd(host, spec, RunOptions(quiet=True))
    t_design = time.perf_counter() - t0
    s = setup(host, spec)
    dof = host.n_dof + 1
    counts = {"drift": budget.curve_points(FULL["drift"], dof), "locus": budget.curve_points(FULL["locus"], dof),
              "map": budget.map_points(dof, 21)}
    t_budget, maps = _figures(s, r, None)
    out: dict[str, Any] = {"size": size, "design_s": t_design, "verified": r.verified, "budgeted_counts": counts,
                           "budgeted": t_budget}
    if full:
        t_full, maps_full = _figures(s, r, FULL)
        out["full"] = t_full
        # the two grids share the corner designs (linspace ends): the same LAPACK values there
        diff = max(float(np.max(np.abs(a.worst_growth_rate_per_s[np.ix_([0, -1], [0, -1])]
                                       - b.worst_growth_rate_per_s[np.ix_([0, -1], [0, -1])])))
                   for a, b in zip(maps, maps_full))
        out["map_corner_difference_per_s"] = diff
    return out


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[8, 16, 32, 64])
    ap.add_argument("--full-max", type=int, default=64, help="largest host also timed with the full counts")
    ap.add_argument("--quick", action="store_true", help="sizes 8 and 16 only")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    sizes = [8, 16] if args.quick else args.sizes
    meta = machine()  # with the speed probe at the start
    rows = []
    for n in sizes:
        row = one(n, n <= args.full_max)
        rows.append(row)
        b, f = row["budgeted"], row.get("full")
        print(f"[report_figures] {n} DOFs: design {row['design_s']:.2f} s, figures {b['total_s']:.2f} s"
              + (f" (full counts {f['total_s']:.2f} s)" if f else ""), file=sys.stderr, flush=True)
    write_json(pathlib.Path(args.out) if args.out else HERE / "results_report_figures.json",
               {"machine": meta, "versions": versions(), "rows": rows,
                "speed_probe_end": speed_probe()})


if __name__ == "__main__":
    main()
