"""Malformed-input campaign (issue 17's target): mutations of every shipped problem through ``--validate``.

Run: ``python benchmarks/fuzz_inputs.py [--per-problem 150] [--seed 0]``; writes
``benchmarks/results_fuzz_inputs.json``. Each shipped problem is copied with its data folder into
a scratch folder and mutated at a random key path (value replaced by a hostile value, key renamed,
key deleted, or the section replaced by a list); every mutant goes through the CLI in-process.
Counted: exit codes, tracebacks (any exception escaping ``main``), multi-line or file-less error
messages, the slowest case, peak RSS of this process, and files written outside the scratch folder.
"""

from __future__ import annotations

import argparse
import contextlib
import copy
import io
import random
import resource
import shutil
import tempfile
import time
import traceback
from pathlib import Path

import yaml

from _common import HERE, ROOT, machine, versions, write_json

HOSTILE = [None, True, False, 0, -1, 10**6, 10**30, 1e300, -1e300, float("nan"), float("inf"), "", "x", "1.0",
           "auto", "1e300", "10**400", "1/0", "9**9**9", "../../../etc/passwd", "/dev/zero", "<script>x</script>",
           [], [1, 2, 3], [[1, 2], [3]], {"a": 1}, "t" * 300, 0.0, -0.0, 1e-300]


def _paths(obj, prefix=()):
    yield prefix
    if isinstance(obj, dict):
        for k, v in obj.items():
            yield from _paths(v, prefix + (k,))
    elif isinstance(obj, list):
        for i, v in enumerate(obj):
            yield from _paths(v, prefix + (i,))


def mutate(data, rng: random.Random):
    data = copy.deepcopy(data)
    path = rng.choice([p for p in _paths(data) if p])
    parent = data
    for p in path[:-1]:
        parent = parent[p]
    key = path[-1]
    how = rng.choice(["set", "set", "set", "rename", "delete", "typo"])
    if how == "rename" and isinstance(parent, dict):
        parent[str(key) + rng.choice(["_", "s", "x"])] = parent.pop(key)
    elif how == "delete" and isinstance(parent, dict):
        parent.pop(key)
    elif how == "typo" and isinstance(parent, dict) and isinstance(parent[key], str) and parent[key]:
        v = parent[key]
        i = rng.randrange(len(v))
        parent[key] = v[:i] + v[i + 1:]
    else:
        parent[key] = rng.choice(HOSTILE)
    return data, f"{how} {'.'.join(map(str, path))}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--per-problem", type=int, default=150)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--out", default=str(HERE / "results_fuzz_inputs.json"))
    a = ap.parse_args()
    from tmd_design.cli import main as cli

    rng = random.Random(a.seed)
    problems = sorted((ROOT / "problems").glob("*.yaml"))
    scratch = Path(tempfile.mkdtemp(prefix="fuzz-"))
    watch = [ROOT / "problems", ROOT / "results"]
    before = {p: p.stat().st_mtime_ns for d in watch for p in d.rglob("*")}
    counts: dict[str, int] = {}
    tracebacks, unclean, slowest = [], [], (0.0, "")
    t_all = time.perf_counter()
    for prob in problems:
        base = yaml.safe_load(prob.read_text())
        shutil.copytree(ROOT / "problems" / "data", scratch / "data", dirs_exist_ok=True)
        for i in range(a.per_problem):
            data, what = mutate(base, rng)
            f = scratch / prob.name
            f.write_text(yaml.safe_dump(data, allow_unicode=True))
            err = io.StringIO()
            t0 = time.perf_counter()
            try:
                with contextlib.redirect_stderr(err):
                    code = cli([str(f), "--validate", "--quiet", "--out", str(scratch / "out")])
            except BaseException:  # noqa: BLE001 - the point is to count them
                code = "traceback"
                tracebacks.append({"problem": prob.name, "mutation": what, "error": traceback.format_exc()[-600:]})
            dt = time.perf_counter() - t0
            slowest = max(slowest, (dt, f"{prob.name}: {what}"))
            counts[str(code)] = counts.get(str(code), 0) + 1
            text = err.getvalue().strip()
            if "internal error" in text or (code == 2 and (not text or "Traceback" in text or str(f) not in text)):
                unclean.append({"problem": prob.name, "mutation": what, "stderr": text[:400]})
    after = {p: p.stat().st_mtime_ns for d in watch for p in d.rglob("*")}
    touched = sorted(str(p) for p in set(after) ^ set(before) | {p for p in after if before.get(p) != after[p]})
    shutil.rmtree(scratch, ignore_errors=True)
    data = {"machine": machine(), "versions": versions(), "inputs": sum(counts.values()), "exit_codes": counts,
            "tracebacks": tracebacks, "unclean_messages": unclean, "slowest_s": slowest[0], "slowest_case": slowest[1],
            "peak_rss_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024, "files_touched_outside": touched,
            "wall_s": time.perf_counter() - t_all}
    write_json(Path(a.out), data)
    print({k: v for k, v in data.items() if k not in ("machine", "versions", "tracebacks", "unclean_messages")})
    for t in tracebacks[:5]:
        print(t["problem"], t["mutation"], t["error"][-300:])
    for u in unclean[:5]:
        print("UNCLEAN", u)


if __name__ == "__main__":
    main()
