"""Renderer of the robust design: per objective the verified optimum, baselines, sensitivity,
drift curves, root locus and stability maps; the equal-mass comparison."""

from __future__ import annotations

import numpy as np

from ..figures import figure, pretty

KINDS = ("design", "design_objective")
REFERENCE_TMD_LABEL = "reference_tmd"


def baseline_summary(b) -> dict:
    return {"worst_case_growth_rate_per_s": float(b.worst_case_growth_rate), "worst_case_at": dict(b.worst_case_at),
            "time_s": float(b.time_s), "variables": list(b.variables), "settings": dict(b.settings)}


def optimality_summary(o) -> dict | None:
    """The optimality record; gaps carry the objective's unit (1/s, or total mass ratio)."""
    if o is None:
        return None
    sfx = "_per_s" if o.objective == "min_max_growth" else "_mass_ratio"
    sb = o.screened_best
    return {
        "search": o.search, "passed": bool(o.passed), "reason": o.reason, "screened_points": int(o.screened_points),
        "screened_best": None if sb is None else {
            "x": [float(v) for v in sb.x], "worst_case_growth_rate_per_s": float(sb.worst_case_growth_rate),
            "total_mass_ratio": float(sb.mass_ratio), "candidates_checked": int(sb.candidates_checked),
            "dense_checked": bool(sb.dense_checked)},
        f"gap_to_screened{sfx}": o.gap_to_screened,
        f"gap_to_baselines{sfx}": dict(o.gap_to_baselines),
        f"tolerance{sfx}": float(o.tolerance),
        "starts": int(o.starts), "starts_agreeing": int(o.starts_agreeing),
    }


def objective_summary(r) -> dict:
    return {
        "objective": r.objective,
        "margin_per_s": float(r.margin_per_s),
        "reference_frequency_hz": float(r.reference_frequency_hz),
        "variables": list(r.variables),
        "total_mass_ratio": r.total_mass_ratio,
        "worst_case_growth_rate_per_s": float(r.worst_case_growth_rate),
        "worst_case_at": dict(r.worst_case_at),
        "worst_case_tolerance_factors": [float(v) for v in r.worst_case_tolerance_factors],
        "scenario_worst_growth_rate_per_s": float(r.scenario_worst_growth_rate),
        "solver_status": r.solver_status,
        "iterations": int(r.iterations),
        "solver_time_s": float(r.solver_time_s),
        "total_time_s": float(r.total_time_s),
        "verification_time_s": float(r.verification_time_s),
        "sensitivity_time_s": float(r.sensitivity_time_s),
        "setup_time_s": float(r.setup_time_s),
        "verified": bool(r.verified),
        "feasible": bool(r.feasible),
        "knife_edge": bool(r.knife_edge),
        "knife_edge_threshold_per_s": float(r.knife_edge_threshold_per_s),
        "sensitivity": {k: dict(v) for k, v in r.sensitivity.items()},
        "exchange_rounds": int(r.exchange_rounds),
        "n_scenarios": int(r.n_scenarios),
        "n_dense": int(r.n_dense),
        "multistart": list(r.multistart),
        "baselines": {b.name: baseline_summary(b) for b in r.baselines},
        "optimality": optimality_summary(r.optimality),
        "notes": list(r.notes),
    }


def equal_mass_summary(study) -> dict | None:
    e, b = study.equal_mass, study.equal_mass_reference
    if e is None:
        return None
    return {"mass_ratio": e.variables[0]["mass_ratio"], "designed": objective_summary(e),
            "reference_tmd_worst_case_growth_rate_per_s": None if b is None else b.worst_case_growth_rate,
            "improvement_per_s": None if b is None else b.worst_case_growth_rate - e.worst_case_growth_rate}


def summary(study) -> dict:
    if study.kind == "design_objective":
        return objective_summary(study)
    out = dict(objective_summary(study.primary))
    out["objectives"] = {r.objective: objective_summary(r) for r in study.results}
    out["equal_mass_comparison"] = equal_mass_summary(study)
    return out


# ---- figures -------------------------------------------------------------------------------------
def _axis_label(axis: str) -> str:
    return "drift factor r (ky = r ky_nominal) [-]" if axis == "ky_drift" else pretty(axis)


def draw_drift_curves(r, ax=None):
    """Growth rate against the drift of the optimum and of every baseline (worst over tolerances)."""
    if ax is None:
        fig, ax = figure(size=(7, 4.2))
    c = r.curves
    for k, d in enumerate(c.drift):
        style = dict(color="k", lw=2.2) if k == 0 else dict(lw=1.1, ls="--" if d.dashed else "-")
        ax.plot(d.r, d.growth_rate_per_s, label=d.label, **style)
    ax.axhline(0.0, color="r", lw=0.8)
    ax.text(c.drift[0].r[0], 0.0, " σ = 0", color="r", va="bottom", fontsize=8)
    ax.set_xlabel(_axis_label(c.axis))
    ax.set_ylabel("worst-case growth rate σ [1/s]")
    ax.set_title("Worst case over tolerance corners against the drift")
    ax.legend(fontsize=7, ncol=2)
    return ax.figure


def draw_root_locus(r, axes=None):
    """Damped frequencies and growth rates of the optimum against the drift (two axes)."""
    if axes is None:
        fig, axes = figure(1, 2, size=(11, 4.2))
    c = r.curves
    lam = c.root_locus
    # Growth rates of the modes near the spectral abscissa set the scale: one heavily damped mode
    # (an FE host's) would squash the others onto sigma = 0. Modes below the band are not drawn.
    sa = lam.real.max(axis=1)
    band = max(float(sa.max() - sa.min()), abs(float(sa.max())), 1.0)
    floor = float(sa.min()) - 3.0 * band
    shown = [k for k in range(lam.shape[1]) if lam[:, k].real.max() >= floor]
    labelled = len(shown) <= 10
    for k in shown:
        f0 = lam[len(lam) // 2, k].imag / (2 * np.pi)
        lab = f"mode {k + 1} ({f0:.4g} Hz)" if labelled else None
        axes[0].plot(c.root_locus_r, lam[:, k].imag / (2 * np.pi), lw=1.2, label=lab)
        axes[1].plot(c.root_locus_r, lam[:, k].real, lw=1.2, label=lab)
    if len(shown) < lam.shape[1]:
        axes[1].set_ylim(bottom=floor)
        axes[1].set_title(f"growth rates ({lam.shape[1] - len(shown)} modes below {floor:.3g} 1/s not drawn)",
                          fontsize=9)
    else:
        axes[1].set_title("growth rates")
    if labelled:
        axes[1].legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), fontsize=7, title="frequency at mid-range")
    axes[1].axhline(0.0, color="r", lw=0.8)
    axes[1].text(c.root_locus_r[0], 0.0, " σ = 0", color="r", va="bottom", fontsize=8)
    for a in axes:
        a.set_xlabel(_axis_label(c.axis))
    axes[0].set_ylabel("damped frequency Im(λ)/(2π) [Hz]")
    axes[1].set_ylabel("growth rate Re(λ) [1/s]")
    axes[0].set_title(f"Root locus of {r.objective}: frequencies")
    return axes[0].figure


def _on_map(tuning: float, m) -> bool:
    return abs(tuning - m.tuning_ratio) <= 1e-9 * max(1.0, m.tuning_ratio) + 1e-12


def off_map_designs(r) -> str:
    """A sentence listing the marked designs whose tuning is on none of the maps."""
    off = [f"{label} (tuning ratio {t:.3f})" for label, _, t, _ in r.curves.markers
           if not any(_on_map(t, m) for m in r.curves.maps)]
    return ("Drawn only on a map at its own tuning ratio; on neither map: " + ", ".join(off) + ".") if off else ""


def draw_stability_map(r, m, ax=None, lim: float | None = None):
    """One (mass ratio, damping ratio) map at a tuning ratio; the optimum and baselines marked."""
    if ax is None:
        fig, ax = figure(size=(5.8, 4.3))
    W = m.worst_growth_rate_per_s
    lim = lim or float(np.max(np.abs(W))) or 1.0
    pc = ax.pcolormesh(m.damping_ratio, m.mass_ratio, W, cmap="RdBu_r", vmin=-lim, vmax=lim, shading="auto")
    if np.min(W) < 0 < np.max(W):
        cs = ax.contour(m.damping_ratio, m.mass_ratio, W, levels=[0.0], colors="k", linewidths=1.2)
        ax.clabel(cs, fmt={0.0: "σ = 0"}, fontsize=7)
    for k, (label, mass, tuning, damping) in enumerate(r.curves.markers):
        # A design is a point of this map only at this map's tuning; at any other tuning the map
        # says nothing about it, so it is not drawn (the report lists it: off_map_designs).
        if not _on_map(tuning, m):
            continue
        if k == 0:
            ax.plot(damping, mass, "k*", ms=12, label=r.objective)
        else:
            ax.plot(damping, mass, "o", mfc="none", ms=8, label=label)
    title = m.title if m.title.startswith("tuning ratio") else f"{m.title}: tuning ratio {m.tuning_ratio:.4f}"
    if np.min(W) > 0:
        title += f"\nno stable design at this tuning (best {np.min(W):+.3g} 1/s)"
    ax.set_title(title, fontsize=10)
    ax.set_xlabel("TMD damping ratio [-]")
    ax.set_ylabel("mass ratio [-]")
    ax.figure.colorbar(pc, ax=ax, label="worst-case growth rate [1/s]")
    return ax.figure


def draw_stability_maps(r):
    fig, axs = figure(1, len(r.curves.maps), size=(11, 4.3), sharey=True)
    # one colour scale for the panels side by side
    lim = max(float(np.max(np.abs(m.worst_growth_rate_per_s))) for m in r.curves.maps) or 1.0
    for ax, m in zip(np.atleast_1d(axs), r.curves.maps):
        draw_stability_map(r, m, ax, lim)
        if ax.get_legend_handles_labels()[0]:
            ax.legend(fontsize=7, loc="upper right")
    return fig


# ---- Markdown ------------------------------------------------------------------------------------
def _fmt_at(at: dict[str, float]) -> str:
    return ", ".join(f"{k} = {v:.4g}" for k, v in at.items())


def _headline(r) -> str:
    status = "verified" if r.verified else "NOT verified"
    return (f"Worst-case growth rate {r.worst_case_growth_rate:.4f} 1/s at {_fmt_at(r.worst_case_at)} ({status}, "
            f"feasible: {r.feasible}, knife edge: {r.knife_edge}); IPOPT `{r.solver_status}` after {r.iterations} "
            f"iterations, {r.exchange_rounds} exchange round(s), {r.n_scenarios} scenarios, dense check on "
            f"{r.n_dense} points; optimiser with verification {r.total_time_s:.2f} s (of which IPOPT "
            f"{r.solver_time_s:.2f} s, LAPACK checks {r.verification_time_s:.2f} s; NLP build {r.setup_time_s:.2f} s "
            f"and sensitivity report {r.sensitivity_time_s:.2f} s not included).")


def _tables(r) -> list[str]:
    lines = ["| TMD | mass ratio | tuning ratio | damping ratio | m [kg] | k [N/m] | d [N s/m] | f [Hz] |",
             "|---|---|---|---|---|---|---|---|"]
    for v in r.variables:
        lines.append(f"| {v['name']} | {v['mass_ratio']:.4f} | {v['tuning_ratio']:.4f} | {v['damping_ratio']:.4f} | "
                     f"{v['m_kg']:.4g} | {v['k_N_per_m']:.4g} | {v['d_N_s_per_m']:.4g} | {v['frequency_hz']:.2f} |")
    lines += ["", "| design | worst-case growth rate [1/s] | at | time [s] |", "|---|---|---|---|",
              f"| optimum (IPOPT + verification) | {r.worst_case_growth_rate:.4f} | {_fmt_at(r.worst_case_at)} | "
              f"{r.total_time_s:.2f} |"]
    lines += [f"| {b.name} | {b.worst_case_growth_rate:.4f} | {_fmt_at(b.worst_case_at)} | {b.time_s:.2f} |"
              for b in r.baselines]
    if r.sensitivity:
        lines += ["", "| variable | step | worst at -step [1/s] | worst at +step [1/s] | degradation [1/s] |",
                  "|---|---|---|---|---|"]
        for k, s in r.sensitivity.items():
            lines.append(f"| {k} | {100 * s['relative_step']:.1f} %{'' if s['from_tolerance'] else ' (no tolerance)'} | "
                         f"{s['worst_minus_per_s']:.4f} | {s['worst_plus_per_s']:.4f} | {s['degradation_per_s']:.4f} |")
    return lines


def optimality_markdown(r) -> list[str]:
    o = r.optimality
    if o is None:
        return []
    unit = "1/s" if o.objective == "min_max_growth" else "total mass ratio"
    what = "worst case" if o.objective == "min_max_growth" else "mass"
    sb = o.screened_best
    rows = [f"Optimality (separate from verification, which proves only the reported value): {o.screened_points} "
            f"points of the design box screened by LAPACK; {o.starts_agreeing} of {o.starts} starts ended at this "
            f"design. Gaps are this design's {what} minus the other's [{unit}]; positive means the other is "
            f"better (tolerance {o.tolerance:.3g}).", "", "| compared with | gap |", "|---|---|"]
    if sb is not None:
        how = ("verified" if sb.dense_checked else "its worst case on the optimisation scenarios, a lower bound: "
               "it cannot beat this design, so it was not checked on the dense grid")
        rows.append(f"| best screened point {[round(float(v), 4) for v in sb.x]} ({how}) | {o.gap_to_screened:+.4g} |")
    rows += [f"| baseline `{k}` | {v:+.4g} |" for k, v in o.gap_to_baselines.items()]
    verdict = ("**passed**: no screened point or baseline is better" if o.passed and "beaten" not in o.reason
               else f"**{'reported only (local search)' if o.passed else 'FAILED'}**: {o.reason}")
    return rows + ["", f"Optimality check {verdict}."]


def objective_markdown(r, figures) -> str:
    lines = [f"### Robust TMD design: `{r.objective}`", "", _headline(r), "", *_tables(r), "", *optimality_markdown(r)]
    lines += [x for n in r.notes for x in ("", f"- {n}")]
    c = r.curves
    if c is not None and c.drift:
        lines += ["", figures.add(f"design_{r.objective}_drift", draw_drift_curves(r),
                                  "Worst-case growth rate against the drift factor")]
        lines += ["", figures.add(f"design_{r.objective}_root_locus", draw_root_locus(r),
                                  "Root locus of the optimum against the drift factor")]
    if c is not None and c.maps:
        m = c.maps[0]
        lines += ["", figures.add(f"design_{r.objective}_map", draw_stability_maps(r),
                                  "Worst-case stability map over (mass ratio, damping ratio)")]
        grid = (f"Each map: {m.mass_ratio.size} x {m.damping_ratio.size} designs, each the worst of "
                f"{m.drift_samples} drift samples (nominal tolerance corner, LAPACK)")
        if m.mass_ratio.size < m.full_points:
            grid += (f"; fewer than the {m.full_points} x {m.full_points} of a small host, since a map's "
                     "LAPACK work is budgeted by the host's size (`tmd_design/design/budget.py`)")
        lines += ["", grid + "."]
        off = off_map_designs(r)
        if off:
            lines += ["", off]
    return "\n".join(lines) + "\n"


def equal_mass_markdown(study) -> str:
    s = equal_mass_summary(study)
    e, b = study.equal_mass, study.equal_mass_reference
    v = e.variables[0]
    seed = "-" if b is None else f"{b.variables[0]['tuning_ratio']:.4f} | {b.variables[0]['damping_ratio']:.4f} | -"
    seed_worst = "n/a" if b is None else f"{b.worst_case_growth_rate:+.4g}"
    text = [f"### At equal mass: the design against reference_tmd ({100 * s['mass_ratio']:.3g} % mass)", "",
            "| design | tuning ratio | damping ratio | f [Hz] | verified worst case [1/s] |", "|---|---|---|---|---|",
            f"| {REFERENCE_TMD_LABEL} | {seed} | {seed_worst} |",
            f"| {e.objective} at equal mass (tuning, damping free) | {v['tuning_ratio']:.4f} | {v['damping_ratio']:.4f} | "
            f"{v['frequency_hz']:.2f} | {e.worst_case_growth_rate:+.4g} |", ""]
    if b is not None:
        text.append(f"At the same mass the designed TMD lowers the worst-case growth rate by "
                    f"{s['improvement_per_s']:.4g} 1/s over the drift range (same scenarios and dense verification).")
    return "\n".join(text) + "\n"


def markdown(study, figures) -> str:
    if study.kind == "design_objective":
        return objective_markdown(study, figures)
    parts = [objective_markdown(r, figures) for r in study.results]
    if study.equal_mass is not None:
        parts.append(equal_mass_markdown(study))
    return "\n\n".join(parts)
