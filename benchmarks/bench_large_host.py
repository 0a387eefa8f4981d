"""A whole default run on a large matrix host, as a user would start it.

Run: ``python benchmarks/bench_large_host.py [--sizes 32 64]``; writes
``benchmarks/results_large_host.json``. Per chain host of :func:`bench_scaling.chain`: M, D, K_s
and K_f written as CSV files and a problem file with only a ``design`` section (one TMD at the
DOF where the unstable mode is largest, tuned to it; stiffness_scale drift [0.9, 1.1], 21
samples; every other setting default: tolerance corners, baselines, the automatic drift
scenarios in the time domain, the report with its figures and data). Each is run once with
``python -m tmd_design`` in a fresh process; recorded: wall time, exit code (1 where no design
meets the margin, which the 64-DOF chain cannot), peak RSS, the report folder's size, its
stage times (``summary.json``) and the baselines that ran.
"""

from __future__ import annotations

import argparse
import json
import pathlib
import resource
import subprocess
import sys
import tempfile
import time
from typing import Any

import numpy as np

from _common import HERE, machine, speed_probe, versions, write_json


def problem_files(n: int, folder: pathlib.Path) -> pathlib.Path:
    """The chain host's CSV files and its problem file in ``folder``."""
    from bench_scaling import chain
    from tmd_design.models import matrix_model

    M, D, Ks, Kf, mu, _ = chain(n)
    for name, X in {"M": M, "D": D, "Ks": Ks, "Kf": Kf}.items():
        np.savetxt(folder / f"{name}.csv", X, delimiter=",")
    host = matrix_model(M, D, Ks, Kf, mu)
    _, Dm, Km = host.evaluate()
    lam, V = np.linalg.eig(np.block([[np.zeros((n, n)), np.eye(n)], [-Km, -Dm]]))
    i = int(np.argmax(lam.real))
    dof = host.dof_names[int(np.argmax(np.abs(V[:n, i])))]
    path = folder / f"chain{n}.yaml"
    path.write_text(f"""name: chain{n}
model: {{family: matrix, M: M.csv, D: D.csv, K_s: Ks.csv, K_f: Kf.csv, mu: {float(mu)!r}}}
design:
  reference_frequency_hz: {float(abs(lam[i].imag) / (2 * np.pi))!r}
  tmds: [{{name: tmd1, dof: {dof}}}]
  uncertain: [{{parameter: stiffness_scale, range: [0.9, 1.1], samples: 21}}]
""")
    return path


def one(n: int) -> dict[str, Any]:
    with tempfile.TemporaryDirectory(prefix=f"tmd_large_{n}_") as tmp:
        folder = pathlib.Path(tmp)
        path = problem_files(n, folder)
        before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        t0 = time.perf_counter()
        p = subprocess.run([sys.executable, "-m", "tmd_design", str(path), "--out", str(folder / "out"), "--quiet"],
                           capture_output=True, text=True)
        wall = time.perf_counter() - t0
        rss = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        out = next((d for d in (folder / "out").iterdir() if d.is_dir()), None)
        size = sum(f.stat().st_size for f in out.rglob("*") if f.is_file()) if out else 0
        summary = json.loads((out / "summary.json").read_text()) if out and (out / "summary.json").exists() else {}
        design = summary.get("design") or {}
        return {"size": n, "wall_s": wall, "exit_code": p.returncode, "stdout": p.stdout.strip()[-400:],
                "stderr": p.stderr.strip()[-400:],
                "peak_rss_mb": max(rss, before) / 1024, "report_folder_mb": size / 2**20,
                "report_folder": out.name if out else None, "timings_s": summary.get("timings_s"),
                "baselines": sorted((design.get("baselines") or {}).keys()),
                "worst_case_growth_rate_per_s": design.get("worst_case_growth_rate_per_s")}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", type=int, nargs="+", default=[32, 64])
    ap.add_argument("--quick", action="store_true", help="the 16-DOF host only")
    ap.add_argument("--out", default=None)
    args = ap.parse_args()
    meta = machine()
    rows = []
    for n in ([16] if args.quick else args.sizes):
        rows.append(one(n))
        r = rows[-1]
        print(f"[large_host] {n} DOFs: {r['wall_s']:.1f} s, exit {r['exit_code']}, {r['report_folder_mb']:.0f} MB, "
              f"peak RSS {r['peak_rss_mb']:.0f} MB", file=sys.stderr, flush=True)
    write_json(pathlib.Path(args.out) if args.out else HERE / "results_large_host.json",
               {"machine": meta, "versions": versions(), "rows": rows, "speed_probe_end": speed_probe()})


if __name__ == "__main__":
    main()
