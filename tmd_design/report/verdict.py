"""The verdict that opens a design report, built only from numbers that are in summary.json."""

from __future__ import annotations


def verdict(summary: dict) -> dict | None:
    """The headline of a run with a ``design`` section (None without one).

    Every number is copied from the summary's own sections, so the verdict and summary.json
    cannot disagree.
    """
    d = summary.get("design")
    if not d:
        return None
    cert = (summary.get("certificates") or {}).get(d["objective"])
    frozen = (cert or {}).get("frozen_time") or {}
    arb = (cert or {}).get("arbitrary_variation") or {}
    robust = bool(d["verified"] and d["feasible"] and d["worst_case_growth_rate_per_s"] < 0
                  and (not cert or frozen.get("certified", False)))
    out = {
        "robustly_stable": robust,
        "objective": d["objective"],
        "worst_case_growth_rate_per_s": d["worst_case_growth_rate_per_s"],
        "worst_case_at": d["worst_case_at"],
        "verified": d["verified"],
        "solver_status": d["solver_status"],
        # the seed study's words belong only to reports of the seed's own model family
        "seed_model": ((summary.get("input") or {}).get("model") or {}).get("family") == "friction_2dof",
        "tmds": [{k: v[k] for k in ("name", "dof", "mass_ratio", "tuning_ratio", "damping_ratio", "m_kg",
                                    "k_N_per_m", "d_N_s_per_m", "frequency_hz")} for v in d["variables"]],
        "certified_decay_rate_per_s": frozen.get("decay_rate_per_s") if frozen.get("certified") else None,
        "certified_interval_factor": frozen.get("interval_factor"),
        "arbitrary_variation_interval_factor": arb.get("widest_interval_factor"),
        "arbitrary_variation_decay_rate_per_s": arb.get("widest_decay_rate_per_s"),
        "baselines": {k: v["worst_case_growth_rate_per_s"] for k, v in d.get("baselines", {}).items()},
        "other_objectives": {k: {"worst_case_growth_rate_per_s": v["worst_case_growth_rate_per_s"], "feasible": v["feasible"],
                                 "total_mass_ratio": v["total_mass_ratio"]}
                             for k, v in d.get("objectives", {}).items() if k != d["objective"]},
    }
    bounds = {t["name"]: t for t in ((summary.get("input") or {}).get("design") or {}).get("tmds", [])}
    at_bound = []
    for v in d["variables"]:
        b = bounds.get(v["name"], {})
        for key in ("mass_ratio", "tuning_ratio", "damping_ratio"):
            rng = b.get(key)
            if isinstance(rng, (list, tuple)) and len(rng) == 2:
                lo, hi = rng
                if abs(v[key] - hi) <= 1e-6 * max(1.0, abs(hi)):
                    at_bound.append(f"{v['name']}.{key} at its upper bound {hi:g}")
                elif abs(v[key] - lo) <= 1e-6 * max(1.0, abs(lo)):
                    at_bound.append(f"{v['name']}.{key} at its lower bound {lo:g}")
    out["active_bounds"] = at_bound
    # Verification proves the reported value; how good the design is comes from the optimality record.
    out["optimality"] = d.get("optimality")
    td = summary.get("time_domain") or {}
    runs = td.get("runs") if isinstance(td, dict) else None
    if runs:
        out["time_domain_diverged"] = {sc: {name: r["diverged"] for name, r in designs.items()}
                                       for sc, designs in runs.items()}
    return out


def _f(x, spec=".4g") -> str:
    return "n/a" if x is None else format(x, spec)


def verdict_markdown(v: dict) -> str:
    word = "**robustly stable**" if v["robustly_stable"] else "**NOT robustly stable**"
    at = ", ".join(f"{k} = {val:.4g}" for k, val in v["worst_case_at"].items())
    lines = ["## Verdict", ""]
    lines.append(
        f"The `{v['objective']}` design is {word} over the drift range: "
        + (f"worst-case growth rate {v['worst_case_growth_rate_per_s']:.4g} 1/s, verified (the dense LAPACK check "
           f"over drift and TMD tolerance scenarios confirms it; worst at {at}; IPOPT `{v['solver_status']}`)."
           if v["verified"] else
           f"the optimiser's worst-case growth rate {v['worst_case_growth_rate_per_s']:.4g} 1/s is NOT verified "
           f"(IPOPT `{v['solver_status']}` or the dense LAPACK check disagrees; worst at {at}).")
    )
    o = v.get("optimality")
    if o:
        sfx = "_per_s" if v["objective"] == "min_max_growth" else "_mass_ratio"
        unit = "1/s" if sfx == "_per_s" else "total mass ratio"
        gap = o.get(f"gap_to_screened{sfx}")
        base = o.get(f"gap_to_baselines{sfx}") or {}
        lines.append("")
        lines.append(
            f"How good (optimality, separate from verification): gap to the best of {o['screened_points']} screened "
            f"points {_f(gap, '+.4g')} {unit}"
            + (", to the baselines " + ", ".join(f"{k} {val:+.4g}" for k, val in base.items()) if base else "")
            + f" (negative: this design is better); {o['starts_agreeing']} of {o['starts']} starts agree; check "
            + ("**passed**." if o["passed"] else f"**FAILED**: {o['reason']}."))
    if v["certified_decay_rate_per_s"] is not None:
        a, b = v["certified_interval_factor"]
        lines.append("")
        lines.append(
            f"Certificate (nominal TMD, frozen time): spectral abscissa <= -{v['certified_decay_rate_per_s']:.6g} 1/s "
            f"for every drift factor r in [{a:g}, {b:g}], not only at samples."
        )
    if v.get("arbitrary_variation_interval_factor"):
        a, b = v["arbitrary_variation_interval_factor"]
        lines.append("")
        lines.append(
            f"Arbitrarily fast drift is certified (common Lyapunov function) only within r in [{a:.4f}, {b:.4f}] "
            f"(decay rate {_f(v['arbitrary_variation_decay_rate_per_s'])} 1/s); periodic drift is checked by "
            "Floquet multipliers and the time-domain scenarios below."
        )
    lines += ["", "| TMD | DOF | mass ratio | m [kg] | k [N/m] | d [N s/m] | frequency [Hz] | tuning ratio | damping ratio |",
              "|---|---|---|---|---|---|---|---|---|"]
    for t in v["tmds"]:
        lines.append(f"| {t['name']} | {t['dof']} | {t['mass_ratio']:.4f} | {t['m_kg']:.5g} | {t['k_N_per_m']:.5g} | "
                     f"{t['d_N_s_per_m']:.5g} | {t['frequency_hz']:.2f} | {t['tuning_ratio']:.4f} | {t['damping_ratio']:.4f} |")
    if v.get("active_bounds"):
        lines += ["", "Active bounds: " + "; ".join(v["active_bounds"]) + " (the optimum would move past them: "
                  "widen the box if the hardware allows)."]
    if v["baselines"]:
        lines += ["", "Worst-case growth rate of the baselines under the same drift and verification [1/s]: "
                  + "; ".join(f"{k} {val:+.4g}" for k, val in v["baselines"].items()) + "."]
        seed, bare = v["baselines"].get("reference_tmd"), v["baselines"].get("no_tmd")
        if seed is not None:
            if seed < 0:
                verdict_seed = "keeps every drift scenario stable"
            elif bare is not None and seed >= bare:
                verdict_seed = "does not stabilise this model and is no better than no TMD"
            else:
                verdict_seed = "does not stabilise this model over the drift range"
            lines.append("")
            origin = "the seed study's recommendation; " if v.get("seed_model") else ""
            lines.append(f"The reference TMD `reference_tmd` ({origin}5 % mass ratio, tuning ratio 1, 10 % damping) "
                         f"{verdict_seed}: "
                         f"worst case {seed:+.4g} 1/s against {_f(bare, '+.4g')} 1/s without a TMD.")
    for k, o in v["other_objectives"].items():
        lines.append("")
        lines.append(f"`{k}`: total mass ratio {o['total_mass_ratio']:.4f}, verified worst case "
                     f"{o['worst_case_growth_rate_per_s']:.4g} 1/s, {'feasible' if o['feasible'] else 'INFEASIBLE'}.")
    if v.get("time_domain_diverged"):
        rows = []
        for sc, ds in v["time_domain_diverged"].items():
            rows.append(f"{sc}: " + ", ".join(f"{n} {'diverged' if dv else 'bounded'}" for n, dv in ds.items()))
        lines += ["", "Time domain (drift scenarios): " + "; ".join(rows) + "."]
    return "\n".join(lines) + "\n"
