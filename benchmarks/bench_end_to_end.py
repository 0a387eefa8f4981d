"""End to end: wall time and peak memory of ``python -m tmd_design`` on each shipped problem.

Run: ``python benchmarks/bench_end_to_end.py [--quick]``; writes ``benchmarks/results_end_to_end.json``.
Each run is ``python -m tmd_design FILE --out TMPDIR --quiet`` inside a fresh wrapper process, so
``getrusage(RUSAGE_CHILDREN).ru_maxrss`` of the wrapper is the peak resident memory of that one
run (interpreter, imports and all). Runs shorter than ``--fast-s`` are repeated (median of 3);
slower ones run once (``--quick``: every problem once).
"""

from __future__ import annotations

import argparse
import json
import pathlib
import subprocess
import sys
import tempfile

from _common import HERE, ROOT, machine, speed_probe, spread, versions, write_json

WRAPPER = r"""
import json, resource, subprocess, sys, time
t0 = time.perf_counter()
p = subprocess.run([sys.executable, "-m", "tmd_design", sys.argv[1], "--out", sys.argv[2], "--quiet"],
                   capture_output=True, text=True)
wall = time.perf_counter() - t0
rss_kib = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
print(json.dumps({"wall_s": wall, "peak_rss_mib": rss_kib / 1024.0, "returncode": p.returncode,
                  "stderr_tail": p.stderr[-400:]}))
"""


def one(problem: pathlib.Path) -> dict:
    with tempfile.TemporaryDirectory() as d:
        p = subprocess.run([sys.executable, "-c", WRAPPER, str(problem), d], capture_output=True, text=True, cwd=ROOT)
        return json.loads(p.stdout.strip().splitlines()[-1])


def run(quick: bool = False, fast_s: float = 20.0) -> dict:
    rows = []
    for problem in sorted((ROOT / "problems").glob("*.yaml")):
        first = one(problem)
        runs = [first]
        if not quick and first["wall_s"] < fast_s:
            runs += [one(problem), one(problem)]
        st = spread([r["wall_s"] for r in runs])
        rows.append({"problem": problem.name, "timing": st, "wall_s": st["median_s"],
                     "peak_rss_mib": max(r["peak_rss_mib"] for r in runs),
                     "returncodes": [r["returncode"] for r in runs],
                     "stderr_tail": runs[-1]["stderr_tail"] if any(r["returncode"] for r in runs) else ""})
        print(f"{problem.name:28s} {st['median_s']:8.2f} s (n={st['repeats']})  peak RSS "
              f"{rows[-1]['peak_rss_mib']:7.1f} MiB  exit {rows[-1]['returncodes']}", flush=True)
    return {"benchmark": "end_to_end", "rows": rows, "fast_s": fast_s,
            "note": "exit 1 means the run reported a failed check (e.g. a design target not met), not a crash"}


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--fast-s", type=float, default=20.0)
    ap.add_argument("--out", default=str(HERE / "results_end_to_end.json"))
    args = ap.parse_args()
    start = machine()
    out = run(args.quick, args.fast_s)
    out["machine"], out["versions"], out["speed_probe_end"] = start, versions(), speed_probe()
    write_json(pathlib.Path(args.out), out)


if __name__ == "__main__":
    main()
