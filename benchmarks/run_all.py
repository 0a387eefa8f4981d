"""The benchmark suite in one command: runs every benchmark, writes RESULTS.md and RESULTS.json.

Run from the repository root::

    python benchmarks/run_all.py            # full run (about 20-30 min on 2 cores), writes benchmarks/
    python benchmarks/run_all.py --quick    # smoke run (a few minutes), writes to a temp folder
    python benchmarks/run_all.py --only design_baselines sweep   # a subset

Each benchmark runs as its own subprocess (a crash or a hang of one is recorded and the rest go
on) and writes its ``results_<name>.json``; this script collects them into ``RESULTS.json`` and
renders ``RESULTS.md``: machine, versions, BLAS, date, a table per benchmark (median and spread
over repeats) and a closing note with the headline ratios, computed from the data. Nothing here
asserts a time; benchmarks are never tests.
"""

from __future__ import annotations

import argparse
import datetime as dt
import json
import pathlib
import statistics
import subprocess
import sys
import tempfile
import time
from typing import Any

from _common import HERE, ROOT, machine, versions, write_json

# name -> (script, full args, quick args, timeout in s)
BENCHES: dict[str, tuple[str, list[str], list[str], float]] = {
    "design_baselines": ("bench_design_baselines.py", [], ["--quick"], 1800),
    "design": ("bench_design.py", ["--repeats", "3"], ["--repeats", "1", "--quick"], 1800),
    "sweep": ("bench_sweep.py", [], ["--quick"], 900),
    "integrators": ("bench_integrators.py", ["--repeats", "5"], ["--quick"], 900),
    "scaling": ("bench_scaling.py", [], ["--quick"], 2400),
    "end_to_end": ("bench_end_to_end.py", [], ["--quick"], 1800),
    "certificates": ("bench_certificates.py", ["--repeats", "5"], ["--repeats", "1", "--no-lmi"], 900),
    "monte_carlo": ("bench_monte_carlo.py", ["--repeats", "3"], ["--repeats", "1", "--samples", "20000"], 900),
    # a contender slower than 300 s is reported as a timeout (the target is the designer's ratio to it)
    "designer_scaling": ("bench_designer_scaling.py", ["--timeout", "300"], ["--quick"], 6 * 3600),
    "fuzz_inputs": ("fuzz_inputs.py", [], ["--per-problem", "20"], 900),
    "fe": ("bench_fe.py", ["--repeats", "2"], ["--repeats", "1"], 3600),
    "report_figures": ("bench_report_figures.py", [], ["--quick"], 3600),
    "large_host": ("bench_large_host.py", [], ["--quick"], 3600),
}


def run_bench(name: str, quick: bool, out_dir: pathlib.Path) -> dict[str, Any]:
    script, full, fast, timeout = BENCHES[name]
    out = out_dir / f"results_{name}.json"
    cmd = [sys.executable, str(HERE / script), *(fast if quick else full), "--out", str(out)]
    t0 = time.perf_counter()
    print(f"[run_all] {name}: {' '.join(cmd[1:])}", flush=True)
    try:
        p = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, timeout=timeout)
        status = "ok" if p.returncode == 0 else f"failed (exit {p.returncode})"
        log = p.stdout[-3000:] + ("\n" + p.stderr[-2000:] if p.returncode else "")
    except subprocess.TimeoutExpired as exc:
        status, log = f"timeout after {timeout:.0f} s", str(exc.stdout or "")[-3000:]
    wall = time.perf_counter() - t0
    data = json.loads(out.read_text()) if status == "ok" and out.exists() else None
    print(f"[run_all] {name}: {status} in {wall:.0f} s", flush=True)
    return {"status": status, "wall_s": wall, "command": " ".join(["python", *cmd[1:]]), "log_tail": log, "data": data}


# ---------------------------------------------------------------- rendering helpers
def f(x, fmt=".3g") -> str:
    if x is None:
        return "-"
    if isinstance(x, bool):
        return "yes" if x else "no"
    if isinstance(x, (int, float)):
        return format(x, fmt)
    return str(x)


def table(head: list[str], rows: list[list[Any]]) -> str:
    out = ["| " + " | ".join(head) + " |", "|" + "|".join("---" for _ in head) + "|"]
    out += ["| " + " | ".join(str(c) for c in r) + " |" for r in rows]
    return "\n".join(out)


def t_spread(st: dict | None) -> str:
    if not st:
        return "-"
    if st.get("repeats", 1) <= 1:
        return f"{st['median_s']:.3g} (n=1)"
    return f"{st['median_s']:.3g} [{st['min_s']:.3g}, {st['max_s']:.3g}] (n={st['repeats']})"


# ---------------------------------------------------------------- per benchmark sections
def sec_design_baselines(d: dict) -> tuple[str, list[str]]:
    lines, head = [], []
    s = d["settings"]
    lines.append(f"Problem `{d['problem']}` (design section verbatim; margin {s['margin_per_s']} 1/s), "
                 f"{s['scenarios']} optimisation scenarios, {s['dense_points']} dense verification points. Every answer "
                 "is verified by the same dense LAPACK check. Time: median [min, max] over repeats where repeated; grid "
                 "time includes the (shared) grid evaluation. Ratio = method time / designer time; "
                 "delta worst = method's verified worst case minus the designer's (positive: designer better).")
    lines.append(f"PyGRANSO: {'available' if d['pygranso']['available'] else 'NOT available'} ({d['pygranso']['note']}).")
    for obj, rows in d["objectives"].items():
        body = []
        for name, r in rows.items():
            if "error" in r:
                body.append([name, "error", "-", "-", "-", "-", "-", r["error"][:80]])
                continue
            note = r.get("solver_status") or r.get("message") or (f"{r['points']} designs" if "points" in r else "")
            if "termination_code" in r:
                note = f"termination {r['termination_code']}, {r['iters']} iterations"
            if "nfev" in r:
                note = f"nfev {r['nfev']} (vectorised population calls)"
            body.append([name, t_spread(r.get("timing")) if "timing" in r else f(r["time_s"]),
                         f(r.get("time_ratio_vs_designer", 1.0), ".2f"), f(r["worst_case_growth_rate"], ".4f"),
                         f(r.get("worst_minus_designer_per_s", 0.0), "+.4f"), f(r["total_mass_ratio"], ".4f"),
                         f(r["feasible"]), note])
        lines.append(f"**Objective `{obj}`**\n\n" + table(
            ["method", "time [s]", "ratio", "verified worst [1/s]", "delta worst [1/s]", "mass ratio",
             f"meets -{s['margin_per_s']} 1/s", "note"], body))
        # headlines
        for k, r in rows.items():
            if k == "designer" or "error" in r:
                continue
            ahead_t = r["time_ratio_vs_designer"] > 1.0
            if obj == "min_max_growth":
                ahead_q = r["worst_minus_designer_per_s"] > 1e-3
                q = f"worst case {r['worst_minus_designer_per_s']:+.4f} 1/s vs designer"
            else:
                ahead_q = (not r["feasible"]) or r["mass_minus_designer"] > 1e-4
                q = (f"mass {r['mass_minus_designer']:+.4f} vs designer, "
                     f"{'meets' if r['feasible'] else 'VIOLATES'} the margin after verification")
            head.append(f"`{obj}` vs {k}: time ratio {r['time_ratio_vs_designer']:.2f}, {q}"
                        + ("" if (ahead_t or ahead_q) else " -- designer NOT ahead")
                        + ("" if ahead_t else " (baseline faster)") + ("" if ahead_q else " (same or better answer)"))
    return "\n\n".join(lines), head


def sec_design(d: dict) -> tuple[str, list[str]]:
    body, head = [], []
    for host, objs in d["hosts"].items():
        for obj, e in objs.items():
            o, de, r = e["optimiser"], e["differential_evolution"], e.get("ratios", {})
            t_opt = o.get("warm_time_s_median", o.get("time_s_median"))
            t_cold = o.get("cold_time_s_median", t_opt)
            grids = ", ".join(f"{k}^3: {g['time_s']:.2f} s / {g['worst_case_growth_rate']:.3f}" for k, g in e["grid"].items())
            body.append([host, obj, f(t_opt), f(t_cold), f(r.get("warm_optimiser_time_over_de_time"), ".3f"),
                         f(r.get("cold_optimiser_time_over_de_time"), ".3f"), f(o["worst_case_growth_rate"], ".4f"),
                         f(o["total_mass_ratio"], ".4f"), f(de["time_s_median"]), f(de["worst_case_growth_rate"], ".4f"), grids])
    txt = ("From `bench_design.py` (margin 0, both calibrated hosts; owned by the designer's maintainers). "
           "warm = prepared designer reused, cold = a fresh call incl. the NLP build (both: optimiser and every "
           "LAPACK check, not the sensitivity report); DE = differential_evolution incl. its dense verification.\n\n"
           + table(["host", "objective", "designer warm [s]", "designer cold [s]", "warm / DE", "cold / DE", "worst [1/s]",
                    "mass", "DE [s]", "DE worst [1/s]", "grid time / worst"], body))
    sh = d.get("shipped")
    if sh:
        mm = sh["designs"].get("min_max_growth", {})
        txt += (f"\n\n**Shipped problem** `{sh['problem']}` (both objectives as the report runs them, cold): designer "
                f"{t_spread_list(sh['designer_cold_time_s_all'])} s (with the sensitivity reports "
                f"{sh['designer_call_time_s_median']:.3f} s) vs the report's two DE baselines "
                f"{t_spread_list(sh['de_total_time_s_all'])} s: ratio {sh['ratio_cold_designer_over_de']:.3f} "
                f"({sh['ratio_call_designer_over_de']:.3f} with the reports). min_max_growth: designer "
                f"{mm.get('worst_case_growth_rate', float('nan')):.4f} vs DE "
                f"{sh['de']['min_max_growth']['worst_case_growth_rate']:.4f} 1/s.")
        head.append(f"shipped problem design (both objectives, cold, with every check): "
                    f"{sh['ratio_cold_designer_over_de']:.3f} of differential_evolution's time "
                    f"({sh['designer_cold_time_s_median']:.3f} s vs {sh['de_total_time_s_median']:.2f} s)")
    return txt, head


def t_spread_list(xs: list[float]) -> str:
    import statistics

    return f"{statistics.median(xs):.3f} [{min(xs):.3f}, {max(xs):.3f}]"


def sec_sweep(d: dict) -> tuple[str, list[str]]:
    body = [[r["case"], f(r["batched"]["evals_per_s"], ",.0f"), t_spread(r["batched"]), f(r["loop"]["evals_per_s"], ",.0f"),
             f(r["loop_prebuilt_matrices"]["evals_per_s"], ",.0f"), f(r["lapack_floor"]["evals_per_s"], ",.0f"),
             f(r["speedup_batched_vs_loop"], ".1f"), f(r["batched_fraction_of_lapack_floor"], ".2f")] for r in d["rows"]]
    m = d["map"]
    txt = (f"{d['rows'][0]['points']} points batched, {d['rows'][0]['loop_points']} in the loops. floor = stacked "
           "numpy eigvals on prebuilt matrices (one LAPACK geev per matrix, no Python per point): the physical limit.\n\n"
           + table(["case", "batched evals/s", "batched time [s]", "per-point loop evals/s", "loop, prebuilt A, evals/s",
                    "LAPACK floor evals/s", "batched / loop", "batched / floor"], body)
           + f"\n\n**Map** {m['grid'][0]} x {m['grid'][1]} (mass ratio x damping ratio) x {m['grid'][2]} drift samples = "
           f"{m['evaluations']:,} spectral abscissae end to end: batched {t_spread(m['batched'])} s "
           f"({m['batched']['evals_per_s']:,.0f} /s); per-point loop {m['loop_extrapolated_s']:.1f} s "
           f"(extrapolated from {m['loop_subset']['points']} points), speed-up {m['speedup_batched_vs_loop']:.1f}x. "
           f"Best map point: mass ratio {m['best_point']['mass_ratio']:.3f}, damping ratio {m['best_point']['damping_ratio']:.3f}, "
           f"worst growth {m['best_point']['worst_growth_rate']:.2f} 1/s; stable fraction {m['stable_fraction']:.3f}.")
    head = [f"spectral abscissa, {r['case']}: batched {r['batched']['evals_per_s']:,.0f}/s = "
            f"{r['speedup_batched_vs_loop']:.1f}x the per-point loop, {r['batched_fraction_of_lapack_floor']:.2f} of the LAPACK floor"
            for r in d["rows"]]
    head.append(f"100 x 100 x 41 map: {m['batched']['median_s']:.2f} s batched vs ~{m['loop_extrapolated_s']:.0f} s per-point "
                f"loop ({m['speedup_batched_vs_loop']:.1f}x)")
    return txt, head


def sec_integrators(d: dict) -> tuple[str, list[str]]:
    body = [[r["problem"], r["method"], f(1e3 * r["setup_s"], ".2f"),
             f"{1e3 * r['median_s']:.3g} [{1e3 * r.get('min_s', r['median_s']):.3g}, {1e3 * r.get('max_s', r['median_s']):.3g}]",
             f(r["rel_error"], ".2e"), r["reference"], r["note"]] for r in d["rows"]]
    head = []
    for prob in dict.fromkeys(r["problem"] for r in d["rows"]):
        rows = [r for r in d["rows"] if r["problem"] == prob]
        acc = [r for r in rows if r["rel_error"] < 1e-4] or rows
        best = min(acc, key=lambda r: r["median_s"])
        sc = [r for r in acc if r["method"].startswith("scipy")]
        ratio = f", {min(r['median_s'] for r in sc) / best['median_s']:.1f}x faster than the best scipy" if sc and not best["method"].startswith("scipy") else ""
        head.append(f"integrators, {prob}: fastest with rel. error < 1e-4 is {best['method']} "
                    f"({1e3 * best['median_s']:.2f} ms{ratio})")
    txt = (f"rtol {d['rtol']}, median [min, max] of {d['repeats']} repeats in ms; error = max abs deviation / max |reference|. "
           "`scipy ... (numpy rhs)`: the right-hand side a strong scipy user writes (numpy matrix-vector product; "
           "a time-varying system as A(t) = A0 + c(t) A1, exact because A is affine in the varying stiffness; exact "
           "Jacobian for LSODA); the other scipy rows call a CasADi Function. The headline compares with the best "
           "scipy row of either kind at the same accuracy bound.\n\n"
           + table(["problem", "method", "setup [ms]", "time [ms]", "rel. error", "reference", "note"], body))
    return txt, head


def verified_slope(rows: list[dict]) -> float | None:
    import numpy as np

    ok = [(r["size"], r["time_s"]) for r in rows if r.get("status") == "ok" and r.get("verified")]
    if len(ok) < 2:
        return None
    return float(np.polyfit(np.log([a for a, _ in ok]), np.log([b for _, b in ok]), 1)[0])


def sec_scaling(d: dict) -> tuple[str, list[str]]:
    parts, head = [], []
    labels = {"drift_samples": "drift samples", "tmds": "number of TMDs (tolerance corners as scenarios)",
              "tmds_no_tolerance_corners": "number of TMDs (no tolerance corners)", "host_dofs": "host DOFs (chain model)"}
    for key, label in labels.items():
        ax = d[key]
        body = []
        for r in ax["rows"]:
            if r.get("status") != "ok":
                body.append([r["size"], r["status"], "-", "-", "-", "-", r.get("message", "")[:120]])
                continue
            ms = ", ".join(f"{m['status'].replace('Solve_', '')}/{m['iterations']}" for m in r.get("multistart", []))
            body.append([r["size"], t_spread(r.get("timing")) if "timing" in r else f(r["time_s"]), f(r["solver_time_s"]),
                         r["n_scenarios"], f(r["worst_case_growth_rate"], ".3f"), f"{r['solver_status']}, verified {f(r['verified'])}",
                         f"starts (status/iter): {ms}; exchange rounds {r['exchange_rounds']}"])
        sv = verified_slope(ax["rows"])
        parts.append(f"**{label}** (fitted log-log slope {f(ax['slope'], '.2f')} over the finished cases, "
                     f"{f(sv, '.2f')} over the verified ones)\n\n"
                     + table(["size", "time [s]", "IPOPT [s]", "scenarios", "worst [1/s]", "status", "detail"], body))
        head.append(f"designer time vs {label}: log-log slope {f(ax['slope'], '.2f')} (finished cases), "
                    f"{f(sv, '.2f')} (verified cases)")
        bad = [r for r in ax["rows"] if r.get("status") != "ok" or not r.get("verified", True)]
        if bad:
            head.append(f"{label}: " + "; ".join(
                f"size {r['size']}: {r.get('status')}" + (f" ({r.get('solver_status')}, not verified)" if r.get("status") == "ok" else "")
                for r in bad))
    p = d["profile"]
    body = [[x["function"], f(x["own_s"], ".3f"), f(x["cumulative_s"], ".3f"), x["calls"]] for x in p["top_own_time"][:10]]
    body2 = [[x["function"], f(x["cumulative_s"], ".3f"), x["calls"]] for x in p["top_cumulative"][:10]]
    parts.append(f"**Profile** ({p['case']}; total {p['total_s']:.2f} s under cProfile, IPOPT {p['ipopt_s']:.2f} s)\n\n"
                 + table(["function (own time)", "own [s]", "cumulative [s]", "calls"], body)
                 + "\n\n" + table(["designer step", "cumulative [s]", "calls"], body2))
    return "\n\n".join(parts), head


def probe_note(d: dict) -> str:
    """The machine-speed probe (``_common.speed_probe``) at a benchmark's start and end, as a sentence."""
    start, end = (d.get("machine") or {}).get("speed_probe"), d.get("speed_probe_end")
    if not start:
        return ""
    text = (f" Machine speed probe (LAPACK eigenvalues of a 130 x 130 matrix, one thread; a 10^6-step Python "
            f"loop): {start['lapack_eigvals_130_ms']:.2f} ms and {start['python_loop_1e6_ms']:.0f} ms at the start")
    if end:
        text += f", {end['lapack_eigvals_130_ms']:.2f} ms and {end['python_loop_1e6_ms']:.0f} ms at the end"
    return text + "; compare runs by these, not by the clock alone."


def sec_end_to_end(d: dict) -> tuple[str, list[str]]:
    body = [[r["problem"], t_spread(r["timing"]), f(r["peak_rss_mib"], ".0f"), ",".join(map(str, r["returncodes"]))]
            for r in d["rows"]]
    slow = max(d["rows"], key=lambda r: r["wall_s"])
    big = max(d["rows"], key=lambda r: r["peak_rss_mib"])
    head = [f"end to end: slowest shipped problem {slow['problem']} {slow['wall_s']:.1f} s; largest peak RSS "
            f"{big['peak_rss_mib']:.0f} MiB ({big['problem']})"]
    return ("`python -m tmd_design FILE --out TMP --quiet`, wall time [s] median [min, max] (problems under "
            f"{d.get('fast_s', 20):g} s repeated 3 times), peak RSS of the run. " + d.get("note", "") + probe_note(d)
            + "\n\n"
            + table(["problem", "wall [s]", "peak RSS [MiB]", "exit"], body)), head


def sec_certificates(d: dict) -> tuple[str, list[str]]:
    body = []
    for r in d["cases"]:
        ms = r["median_seconds"]
        body.append([r["case"], str(r["interval_factor"]), f(r["certified"]), f(r["certified_decay_rate_1_per_s"], ".6g"),
                     f(r["grid_decay_rate_1_per_s"], ".6g"), f(1e3 * ms["certificate_total"], ".2f"), f(1e3 * ms["grid_20001"], ".1f")])
    return (f"Frozen-time interval certificate vs a 20001-point LAPACK grid, median of {d['repeats']} (ms).\n\n"
            + table(["case", "interval r", "certified", "certified decay [1/s]", "grid decay [1/s]", "certificate [ms]",
                     "grid [ms]"], body)), []


def sec_monte_carlo(d: dict) -> tuple[str, list[str]]:
    body = [[r["executor"], f"{r['median_s']:.3g} [{r['spread_s'][0]:.3g}, {r['spread_s'][1]:.3g}]", f(r["evals_per_s"], ",.0f"),
             f(r["speedup_vs_serial"], ".2f"), f(r["startup_and_first_run_s"], ".2f"), f(r["identical_to_serial"]),
             f(r["contention_probe"]["cores_used"], ".2f")] for r in d["rows"]]
    return (f"{d['samples']:,} spectral abscissae per run (3-DOF host + TMD), median [min, max] of {d['repeats']}.\n\n"
            + table(["executor", "time [s]", "evals/s", "speed-up", "start-up [s]", "identical", "cores used"], body)), []


def _designer_parts(d: dict) -> list[list]:
    """Rows of the designer's time split (checks, sensitivity report, rest) against SLSQP's time."""
    rows = []
    for row in d["scaling"]:
        des, sq = row["contenders"].get("designer", {}), row["contenders"].get("slsqp_centre", {})
        runs = [r for r in des.get("runs", []) if r.get("status") == "ok" and "verification_time_s" in r]
        if not runs or sq.get("status") != "ok":
            continue
        checks = statistics.median(r["verification_time_s"] for r in runs)
        sens = statistics.median(r["sensitivity_time_s"] for r in runs)
        total = des["median_time_s"]
        rows.append([row["size"], row["n_tmd"], f"{total:.3g}", f"{checks:.3g}", f"{sens:.3g}",
                     f"{total - checks - sens:.3g}", f"{sq['median_time_s']:.3g}",
                     f"{(checks + sens) / sq['median_time_s']:.2f}"])
    return rows


def sec_designer_scaling(d: dict) -> tuple[str, list[str]]:
    cont = ["designer", "slsqp_centre", "slsqp_best_of_3", "pygranso", "differential_evolution"]
    body, heads = [], []
    for row in d["scaling"]:
        c = row["contenders"]
        best = min((v["worst_case_growth_rate"] for v in c.values() if v.get("status") == "ok"), default=None)
        cells = [row["size"], row["n_tmd"]]
        for k in cont:
            v = c.get(k, {})
            if v.get("status") != "ok":
                cells.append(v.get("status", "-"))
                continue
            gap = v["worst_case_growth_rate"] - best if best is not None else None
            cells.append(f"{v['median_time_s']:.3g} s, {v['worst_case_growth_rate']:+.4f}" + (f" (+{gap:.3g})" if gap and gap > 1e-3 else ""))
        des = c.get("designer", {})
        if des.get("status") == "ok":
            last = des["runs"][-1]
            cells.append(f"{last.get('formulation', '')}, {'verified' if last.get('verified') else 'NOT verified'}")
        else:
            cells.append("-")
        body.append(cells)
        if des.get("status") == "ok" and c.get("slsqp_centre", {}).get("status") == "ok":
            de = c.get("differential_evolution", {})
            sq = c["slsqp_centre"]
            if de.get("status") == "ok":
                vs_de = f"{des['median_time_s'] / de['median_time_s']:.3f}"
            elif de.get("status") == "not run":
                vs_de = "not measured (DE not run at this size in this run)"
            else:
                vs_de = f"< {des['median_time_s'] / d['setup']['timeout_s']:.3f} (DE {de.get('status')})"
            to_verified = (f"; to a verified answer (SLSQP plus the same dense verification) "
                           f"{des['median_time_s'] / sq['median_time_to_verified_s']:.2f}"
                           if "median_time_to_verified_s" in sq else "")
            heads.append(f"designer vs SLSQP (centre), {row['size']} DOFs, {row['n_tmd']} TMD(s): time ratio "
                         f"{des['median_time_s'] / sq['median_time_s']:.2f}{to_verified}, worst case "
                         f"{des['worst_case_growth_rate'] - sq['worst_case_growth_rate']:+.4f} 1/s; "
                         f"time ratio to differential_evolution {vs_de}")
    txt = ("Chain hosts, stiffness_scale drift [0.9, 1.1] x 21 Chebyshev samples, tolerance corners, one subprocess "
           "per run (time limit " + f"{d['setup']['timeout_s']:.0f} s), interleaved repeats, medians. Each cell: median "
           "time, the worst case on the designer's dense LAPACK grid (and its excess over the best contender). The "
           "designer's time includes its box screening, multi-start, exchange loop, dense verification and sensitivity "
           "report; the contenders' only their optimisation (the heads below also compare the time to a verified "
           "answer: SLSQP plus the same dense verification). \"not run\": that contender was left out of this run "
           "(`--contenders`)."
           + (f" Note: {d['setup']['rerun_3_tmd_rows']}." if d["setup"].get("rerun_3_tmd_rows") else "")
           + probe_note(d) + "\n\n" + table(["DOFs", "TMDs", *cont, "designer formulation"], body))
    parts = _designer_parts(d)
    if parts:
        txt += ("\n\nWhat the designer's time is made of (medians over its runs): its LAPACK checks (every start's "
                "scenarios, screenings, the dense verification with its refinement), the sensitivity report (each free "
                "variable moved by its tolerance, on the dense grid) and the rest (NLP build, box screening, IPOPT "
                "starts, exchange re-solves). The last column is the checks and the report alone as a share of "
                "SLSQP's whole solve (SLSQP's own answer is checked outside its clock): where it is near or above 0.5, "
                "the designer cannot take half of SLSQP's time while it keeps these checks and this report, however "
                "fast its starts.\n\n"
                + table(["DOFs", "TMDs", "designer [s]", "checks [s]", "sensitivity [s]", "rest [s]", "SLSQP (centre) [s]",
                         "(checks + sensitivity) / SLSQP"], parts))
    cx = d.get("crossover") or []
    if cx:
        txt += ("\n\nCrossover of the designer's two NLP formulations (one TMD; `factor_max_dof` is the largest "
                "host + TMD size that uses the quadratic-factor form):\n\n"
                + table(["host DOFs", "DOFs with TMD", "factor [s]", "band [s]"],
                        [[r["size"], r["dof_with_tmd"], f(r["factor"].get("median_time_s")), f(r["band"].get("median_time_s"))]
                         for r in cx]))
    return txt, heads


def sec_fuzz_inputs(d: dict) -> tuple[str, list[str]]:
    rows = [["inputs", d["inputs"]], ["exit codes", json.dumps(d["exit_codes"])], ["tracebacks", len(d["tracebacks"])],
            ["unclean messages", len(d["unclean_messages"])], ["slowest [s]", f(d["slowest_s"])],
            ["peak RSS [MB]", f(d["peak_rss_mb"], ".0f")], ["files touched outside", len(d["files_touched_outside"])]]
    return ("Mutations of every shipped problem through `--validate` (value replaced by a hostile value, key "
            "renamed, deleted or misspelt).\n\n" + table(["measure", "value"], rows),
            [f"fuzz: {d['inputs']} malformed inputs, {len(d['tracebacks'])} tracebacks, peak RSS {d['peak_rss_mb']:.0f} MB"])


def _fe_column(d: dict) -> tuple[list[str], dict] | None:
    ok = [r for r in d["runs"] if r.get("status") != "failed"]
    if not ok:
        return None
    r, t = ok[-1], d["median_timings_s"]
    c = r["checks"][0] if r["checks"] else {}
    a = r["attachment"][0] if r["attachment"] else {}
    fv = r["fe_verification"][0] if r["fe_verification"] else {}
    design_and_check = (t.get("design") or 0.0) + (t.get("fe_verification") or 0.0)
    col = [f"{r['n_dof']} / {r['real_modes']} / {r['reduced_dofs']}", f(t.get("build_model")), f(t.get("cea")),
           f(t.get("design")), f(t.get("fe_verification")), f(design_and_check), f(t.get("time_domain")),
           f(statistics.median(x["wall_s"] for x in ok)), f(max(x["peak_rss_mb"] for x in ok), ".0f"),
           f(c.get("relative_difference")), f(c.get("relative_difference_reduced_model")),
           f"{f(a.get('relative_error_corrected'))} / {f(a.get('relative_error_uncorrected'))}",
           f"{f(fv.get('spectral_abscissa_reduced_per_s'), '.6g')} / {f(fv.get('spectral_abscissa_full_per_s'), '.6g')}",
           f"{f(r['design_worst_per_s'], '.4g')}, {r['verified']}"]
    return col, {"n_dof": r["n_dof"], "design_and_check": design_and_check, "cea": (t.get("build_model") or 0.0)
                 + (t.get("cea") or 0.0), "rss": max(x["peak_rss_mb"] for x in ok),
                 "reduced": c.get("relative_difference_reduced_model")}


def sec_fe(d: dict) -> tuple[str, list[str]]:
    models = {k: d[k] for k in ("shipped", "refined_20k") if k in d} or {"shipped": d}
    cols = {k: _fe_column(v) for k, v in models.items()}
    cols = {k: v for k, v in cols.items() if v is not None}
    if not cols:
        return "No successful run.", []
    labels = ["DOFs / real modes / reduced coordinates", "build: read, check, real modes, host CEA [s]",
              "CEA stage: full-model checks, attachment, shapes [s]", "robust design on the reduced model [s]",
              "every design on the full model [s]", "design + full-model verification [s]",
              "time domain on the reduced model (2 runs x 2 designs, 50 ms) [s]", "whole run [s] (median)",
              "peak RSS [MB]", "unstable eigenvalue: projection on the real modes vs full (relative)",
              "unstable eigenvalue: designer's reduced model vs full", "attachment correction: error with / without",
              "design spectral abscissa reduced / full [1/s]", "design worst case [1/s], verified"]
    rows = [[lab] + [c[0][i] for c in cols.values()] for i, lab in enumerate(labels)]
    head = [f"FE {v[1]['n_dof']} DOFs: CEA {v[1]['cea']:.0f} s, design + full-model verification "
            f"{v[1]['design_and_check']:.0f} s, peak RSS {v[1]['rss']:.0f} MB, reduced-model unstable eigenvalue "
            f"{v[1]['reduced']:.1e} relative of the full one" for v in cols.values()]
    return ("`problems/fe_disc_brake.yaml` with placement designs off, each run in a fresh process: the shipped "
            "model and its 20,450-DOF refinement (25 elements through the disc width).\n\n"
            + table(["measure", *cols], rows), head)


def sec_large_host(d: dict) -> tuple[str, list[str]]:
    body, heads = [], []
    for r in d["rows"]:
        t = r.get("timings_s") or {}
        body.append([r["size"], f"{r['wall_s']:.1f}", r["exit_code"], f(t.get("design"), ".1f"), f(t.get("time_domain"), ".1f"),
                     f"{r['report_folder_mb']:.0f}", f"{r['peak_rss_mb']:.0f}", ", ".join(r["baselines"]) or "-",
                     f(r.get("worst_case_growth_rate_per_s"), "+.4f")])
        heads.append(f"default run on a {r['size']}-DOF matrix host: {r['wall_s']:.0f} s end to end, exit {r['exit_code']}, "
                     f"report folder {r['report_folder_mb']:.0f} MB")
    return ("`python -m tmd_design` on a problem file with only a `design` section (chain host of "
            "`bench_scaling.py` from CSV files, one TMD, stiffness_scale drift [0.9, 1.1] x 21 samples; every other "
            "setting default: tolerance corners, baselines, the automatic drift scenarios in the time domain, the "
            "report with figures and data), one fresh process each. Exit 1: no design meets the margin (the 64-DOF "
            "chain's best worst case is positive), reported as such." + probe_note(d) + "\n\n"
            + table(["DOFs", "wall [s]", "exit", "design stage [s]", "time domain [s]", "report folder [MB]",
                     "peak RSS [MB]", "baselines", "worst case [1/s]"], body)), heads


def sec_report_figures(d: dict) -> tuple[str, list[str]]:
    body, heads = [], []
    for r in d["rows"]:
        b, fu, c = r["budgeted"], r.get("full"), r["budgeted_counts"]
        body.append([r["size"], f"{r['design_s']:.3g}", f"{c['drift']} / {c['locus']} / {c['map']} x {c['map']}",
                     f"{b['total_s']:.3g}", f"{b['stability_maps_s']:.3g}",
                     f(fu and fu["total_s"], ".3g"), f(fu and fu["stability_maps_s"], ".3g"),
                     f(r.get("map_corner_difference_per_s"), ".1e")])
        if fu:
            heads.append(f"report figures, {r['size']} DOFs: {b['total_s']:.3g} s with the budgeted counts against "
                         f"{fu['total_s']:.3g} s with the full ones (the design itself {r['design_s']:.3g} s)")
    return ("Chain hosts of `bench_designer_scaling.py` (one TMD, 21 drift samples, tolerance corners), one run each: "
            "the design, then in the same process the report's drift curves, root locus and two stability maps "
            "with the budgeted counts (`tmd_design/design/budget.py`) and with the full counts every host had "
            "before (601 / 301 points, 41 x 41 maps). The last column: the largest difference of the two maps at "
            "the designs both grids hold (their corners), a check that only the resolution changed."
            + probe_note(d) + "\n\n"
            + table(["DOFs", "design [s]", "budgeted counts (drift / locus / map)", "figures, budgeted [s]",
                     "of which maps [s]", "figures, full counts [s]", "of which maps [s]",
                     "map difference at shared designs [1/s]"], body)), heads


SECTIONS = {
    "design_baselines": ("1. Robust design on the shipped brake-moan problem", sec_design_baselines),
    "design": ("1b. Designer vs DE and grids on both calibrated hosts (bench_design.py)", sec_design),
    "sweep": ("2. Spectral abscissa throughput", sec_sweep),
    "integrators": ("3. Integrators", sec_integrators),
    "scaling": ("4. Scaling of the designer", sec_scaling),
    "end_to_end": ("5. End to end", sec_end_to_end),
    "certificates": ("6. Stability certificates", sec_certificates),
    "monte_carlo": ("7. Monte Carlo executors", sec_monte_carlo),
    "designer_scaling": ("8. The designer against strong contenders on large hosts", sec_designer_scaling),
    "fuzz_inputs": ("9. Malformed inputs", sec_fuzz_inputs),
    "fe": ("10. Finite-element model (CEA, design, full-model verification)", sec_fe),
    "report_figures": ("11. The design report's figures on large hosts", sec_report_figures),
    "large_host": ("12. A whole default run on a large matrix host", sec_large_host),
}


def tmd_ratio(rows: list[dict]) -> str:
    t = {r["size"]: r["time_s"] for r in rows if r.get("status") == "ok"}
    return f"{t[2] / t[1]:.0f}x" if 1 in t and 2 in t else "(not measured)"


def closing_note(results: dict) -> str:
    """Interpretation that depends on the numbers: written only when the data say so."""
    out = []
    db = results.get("design_baselines", {}).get("data")
    if db:
        mm, ms = db["objectives"].get("min_max_growth", {}), db["objectives"].get("min_mass", {})
        faster = [k for k, r in mm.items() if k != "designer" and "error" not in r and r["time_ratio_vs_designer"] < 1
                  and abs(r["worst_minus_designer_per_s"]) < 0.01]
        if faster:
            out.append(
                f"- **Where the designer is not ahead:** on `min_max_growth` {', '.join(faster)} reached the same verified "
                "worst case (within 0.01 1/s) in less time. The shipped problem has three design variables and its min-max optimum "
                "sits on the mass upper bound with a simple active set, so a local method with finite differences on "
                "the nonsmooth max happened to converge from the box centre; the designer spends its time on what the hurried user skips: three starts, the exchange loop "
                "and the dense verification/sensitivity report inside its timing. Its advantage there is the guarantee, "
                "not speed.")
        infeas = [k for k, r in ms.items() if k != "designer" and "error" not in r and not r["feasible"]]
        if infeas:
            out.append(f"- On `min_mass` {', '.join(infeas)} returned designs that VIOLATE the -margin constraint once verified "
                       "densely: they optimise on the 21 drift samples only and stop on the constraint boundary, where the "
                       "dense grid finds a worse drift value; the designer's exchange loop closes that gap.")
        heavier = [k for k, r in ms.items() if k != "designer" and "error" not in r and r["feasible"]
                   and r["mass_minus_designer"] > 1e-4]
        if heavier:
            out.append(f"- Feasible but heavier than the designer on `min_mass`: {', '.join(heavier)}.")
        lighter = [k for k, r in ms.items() if k != "designer" and "error" not in r and r["feasible"]
                   and r["mass_minus_designer"] <= 1e-4 and r["time_ratio_vs_designer"] < 1]
        if lighter:
            out.append(f"- **Designer not ahead on `min_mass`:** {', '.join(lighter)} found a verified-feasible design as light "
                       "in less time.")
    ds = results.get("designer_scaling", {}).get("data")
    if ds:
        out.append("- **Host size, measured with the band formulation (section 8)** (this supersedes section 4's "
                   "host-size rows where section 4 is older): " + "; ".join(
                       f"{r['size']} DOFs x {r['n_tmd']} TMD: designer "
                       + (f"{r['contenders']['designer']['median_time_s']:.3g} s" if r['contenders'].get('designer', {}).get('status') == 'ok'
                          else r['contenders'].get('designer', {}).get('status', '-'))
                       + (f" vs SLSQP {r['contenders']['slsqp_centre']['median_time_s']:.3g} s"
                          if r['contenders'].get('slsqp_centre', {}).get('status') == 'ok' else "")
                       for r in ds["scaling"]) + ".")
    sc = results.get("scaling", {}).get("data")
    if sc and not ds:
        bad = [r for r in sc["host_dofs"]["rows"] if r.get("status") != "ok" or not r.get("verified", True)]
        if bad:
            out.append("- **Host size is the designer's weak axis:** " + "; ".join(
                f"n = {r['size']}: " + (f"finished but NOT verified ({r.get('solver_status')})" if r.get("status") == "ok"
                                        else r.get("status"))
                for r in bad)
                + ". There the time is IPOPT's (iteration cap reached from every start, or the time limit): the NLP "
                "matches the degree-2(n+1) characteristic polynomial with n+1 lifted quadratic factors per scenario, "
                "and its iteration count, not LAPACK, sets the slope (whether conditioning of the coefficient map or "
                "nonconvexity is the cause was not isolated). What would change it: a modal reduction of the host to the "
                "few modes near the reference frequency before the NLP (the polynomial degree then stays 2(k+1)), or a "
                "direct eigenvalue-sensitivity formulation for large hosts; a grid or DE does not depend on n beyond the "
                "O(n^3) eigenvalue cost.")
        tb = [r for k in ("tmds", "tmds_no_tolerance_corners") for r in sc[k]["rows"] if r.get("status") != "ok"]
        if tb:
            out.append("- **Number of TMDs is a weak axis too:** " + ", ".join(
                f"{r['size']} TMDs: {r['status']} ({r.get('message', '')})" for r in tb)
                + f"; 2 TMDs take {tmd_ratio(sc['tmds']['rows'])} the 1-TMD time (tolerance corners as scenarios). Each TMD adds a "
                "DOF (polynomial degree +2, one more quadratic factor per scenario) and three variables; IPOPT "
                "iterations grow with them. A grid would need R^9 designs for 3 TMDs, DE stays usable.")
        p = sc.get("profile")
        if p:
            build = next((x["cumulative_s"] for x in p["top_cumulative"] if "formulation.py" in x["function"]
                          and "__init__" in x["function"]), None)
            eig = next((x["own_s"] for x in p["top_own_time"] if "eigvals" in x["function"]), None)
            out.append(f"- Where the designer's time goes ({p['case']}, {p['total_s']:.2f} s under cProfile): NLP "
                       f"construction {f(build, '.2f')} s, IPOPT {p['ipopt_s']:.2f} s, LAPACK eigvals (screening, "
                       f"verification, sensitivity) {f(eig, '.2f')} s. Fewer scenarios per solve (exchange loop instead of "
                       "all tolerance corners) or reusing the built NLP across calls would change the constant; the "
                       "drift-sample slope (~1, rising at 161 samples with IPOPT iterations) is set by IPOPT.")
        out.append(f"- Scenario count drives the time: drift-sample slope {f(sc['drift_samples']['slope'], '.2f')}; the TMD "
                   f"axis (slope {f(sc['tmds']['slope'], '.2f')}) mixes more variables, a higher polynomial degree and (with "
                   "tolerance corners as scenarios) 4^n + 1 corners per drift sample.")
    return "\n".join(out)


def render(results: dict, meta: dict) -> str:
    md = [f"# Benchmark results{' (QUICK smoke run: fewer repeats and sizes)' if meta['quick'] else ''}", "",
          f"Generated {meta['date']} by `{meta['command']}` in {meta['wall_s'] / 60:.1f} min. Regenerate with "
          "`python benchmarks/run_all.py` (add `--quick` for a smoke run). Benchmarks are measurements, never test "
          "assertions.", ""]
    m, v = meta["machine"], meta["versions"]
    md += ["## Machine and versions", "",
           table(["item", "value"], [["platform", m["platform"]], ["CPU", m["cpu"]], ["cores", m["cores"]],
                                     ["memory [GiB]", m["memory_gib"]], ["load average at start", m["load_average"]],
                                     ["BLAS", json.dumps(m["blas"].get("numpy_blas"))],
                                     ["BLAS threads", json.dumps(m["blas"].get("threadpools"))],
                                     ["OPENBLAS_CORETYPE", m["blas"].get("OPENBLAS_CORETYPE")],
                                     ["speed probe at start [ms]", json.dumps(m.get("speed_probe"))]]
                 + [[k, val] for k, val in v.items()]), ""]
    heads, sections = [], []
    for name, (title, fn) in SECTIONS.items():
        if name not in results:
            continue
        r = results[name]
        sections.append(f"## {title}\n\n`{r['command']}` -- {r['status']}, {r['wall_s']:.0f} s\n")
        if r["data"] is None:
            sections.append("No results: " + r["status"] + "\n\n```\n" + r["log_tail"][-1500:] + "\n```\n")
            heads.append(f"{name}: {r['status']}")
            continue
        try:
            txt, h = fn(r["data"])
        except Exception as exc:  # a changed JSON layout must not lose the other sections
            txt, h = f"Could not render ({type(exc).__name__}: {exc}); see RESULTS.json.", []
        sections.append(txt + "\n")
        heads += h
    md += ["## Headline", ""] + [f"- {h}" for h in heads] + [""]
    md += sections
    note = closing_note(results)
    md += ["## Closing note", "", note or "- No case where the designer is behind a baseline was found in this run.", ""]
    return "\n".join(md)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--quick", action="store_true", help="smoke run: fewer repeats/sizes (a few minutes)")
    ap.add_argument("--only", nargs="*", choices=list(BENCHES), help="run only these benchmarks")
    ap.add_argument("--out-dir", type=pathlib.Path, default=None,
                    help="where results_*.json, RESULTS.md and RESULTS.json go (default: benchmarks/, or a temp "
                         "folder with --quick so a smoke run never overwrites the full results)")
    ap.add_argument("--render-only", action="store_true",
                    help="re-render RESULTS.md from an existing RESULTS.json in --out-dir (no benchmark runs)")
    args = ap.parse_args()
    if args.render_only:
        d = args.out_dir or HERE
        saved = json.loads((d / "RESULTS.json").read_text())
        (d / "RESULTS.md").write_text(render(saved["results"], saved["meta"]))
        print(f"[run_all] re-rendered {d / 'RESULTS.md'}")
        return
    out_dir = args.out_dir or (pathlib.Path(tempfile.mkdtemp(prefix="tmd_bench_quick_")) if args.quick else HERE)
    out_dir.mkdir(parents=True, exist_ok=True)
    meta = {"date": dt.datetime.now().astimezone().isoformat(timespec="seconds"), "quick": args.quick,
            "command": "python benchmarks/run_all.py" + (" --quick" if args.quick else "")
            + (f" --only {' '.join(args.only)}" if args.only else ""),
            "machine": machine(), "versions": versions()}
    t0 = time.perf_counter()
    results = {name: run_bench(name, args.quick, out_dir) for name in (args.only or BENCHES)}
    meta["wall_s"] = time.perf_counter() - t0
    previous = out_dir / "RESULTS.json"
    if args.only and previous.exists():  # a subset refreshes its sections and keeps the others
        saved = json.loads(previous.read_text())
        if saved["meta"].get("quick") == args.quick:
            merged = {**saved["results"], **results}
            results = {name: merged[name] for name in BENCHES if name in merged}
            meta["wall_s"] = sum(r["wall_s"] for r in results.values())
            meta["command"] = saved["meta"]["command"] + f"; then {meta['command']}"
    write_json(out_dir / "RESULTS.json", {"meta": meta, "results": results})
    (out_dir / "RESULTS.md").write_text(render(results, meta))
    print(f"[run_all] wrote {out_dir / 'RESULTS.md'} and RESULTS.json in {meta['wall_s'] / 60:.1f} min")
    if any(r["status"] != "ok" for r in results.values()):
        print("[run_all] some benchmarks did not finish: " + ", ".join(n for n, r in results.items() if r["status"] != "ok"))


if __name__ == "__main__":
    main()
