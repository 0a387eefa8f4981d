"""The FE path on the shipped 16,450-DOF disc-and-pad model (issue 18's targets).

Run: ``python benchmarks/bench_fe.py [--repeats 1]``; writes ``benchmarks/results_fe.json``. Each
repeat runs ``problems/fe_disc_brake.yaml`` through the pipeline in a fresh subprocess, on the
shipped model and on a 20,450-DOF refinement of it (the generator with 25 instead of 20 elements
through the disc width, written to a temporary folder: the size the issue's targets name), with
placement designs off (``design_top: 0``, so the design's own time is seen), and reports the time
of every stage, peak RSS of that process, and the accuracy numbers the run itself measured: the
projected and the designer's reduced-model eigenvalue against the full sparse eigensolve, the
attachment correction, and the design's spectral abscissa on the reduced and the full model.
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
from pathlib import Path

from _common import HERE, ROOT, machine, versions, write_json

CHILD = r"""
import json, resource, sys, time, yaml
from pathlib import Path
import tmd_design as td
src = Path(sys.argv[1])
data = yaml.safe_load(src.read_text())
data["model"]["placement"]["design_top"] = 0
pf = td.from_dict(data, name="fe_disc_brake", base_dir=src.parent)
t0 = time.perf_counter()
r = pf.run()
wall = time.perf_counter() - t0
s = td.summary(r)
print(json.dumps({"wall_s": wall, "timings_s": s["timings_s"], "cea_timings_s": s["cea"]["timings_s"],
                  "n_dof": s["cea"]["n_dof"], "real_modes": s["cea"]["real_modes"]["count"],
                  "reduced_dofs": s["cea"]["reduced_dofs"], "checks": s["cea"]["checks"],
                  "attachment": s["cea"]["attachment_correction"], "design_worst_per_s": s["design"]["worst_case_growth_rate_per_s"],
                  "verified": s["design"]["verified"], "status": s["status"],
                  "fe_verification": [{k: d[k] for k in ("design", "scenario", "spectral_abscissa_reduced_per_s",
                                                           "spectral_abscissa_full_per_s")} for d in s["fe_verification"]["designs"]],
                  "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024}))
"""


def refined_problem(folder: Path, nr_disc: int = 25) -> Path:
    """The shipped problem on the generator's model with ``nr_disc`` elements through the disc width."""
    import importlib.util
    import shutil

    spec = importlib.util.spec_from_file_location("gen", ROOT / "problems" / "data" / "make_fe_disc_brake.py")
    gen = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(gen)
    gen.NR_DISC = nr_disc
    gen.write(gen.build_model(), folder / "data" / "fe_disc_brake")
    shutil.copy(ROOT / "problems" / "fe_disc_brake.yaml", folder / "fe_disc_brake.yaml")
    return folder / "fe_disc_brake.yaml"


def run_child(src: Path, tmp: str) -> dict:
    script = Path(tmp) / "child.py"
    script.write_text(CHILD)
    p = subprocess.run([sys.executable, str(script), str(src)], capture_output=True, text=True, timeout=3600)
    if p.returncode != 0:
        return {"status": "failed", "message": p.stderr[-1500:]}
    return json.loads(p.stdout.strip().splitlines()[-1])


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeats", type=int, default=1)
    ap.add_argument("--out", default=str(HERE / "results_fe.json"))
    a = ap.parse_args()
    out = {"machine": machine(), "versions": versions(), "repeats": a.repeats}
    for key in ("shipped", "refined_20k"):
        runs = []
        for _ in range(a.repeats):
            with tempfile.TemporaryDirectory() as tmp:
                src = ROOT / "problems" / "fe_disc_brake.yaml" if key == "shipped" else refined_problem(Path(tmp))
                runs.append(run_child(src, tmp))
            if runs[-1].get("status") != "failed":
                print(key, json.dumps({k: runs[-1][k] for k in ("n_dof", "wall_s", "timings_s", "peak_rss_mb")}),
                      flush=True)
        ok = [r for r in runs if r.get("status") != "failed"]
        out[key] = {"runs": runs,
                    "median_timings_s": {k: statistics.median(r["timings_s"][k] for r in ok)
                                         for k in (ok[0]["timings_s"] if ok else {})}}
    # the shipped model's runs stay where earlier readers of this file look for them
    out["runs"], out["median_timings_s"] = out["shipped"]["runs"], out["shipped"]["median_timings_s"]
    write_json(Path(a.out), out)


if __name__ == "__main__":
    main()
