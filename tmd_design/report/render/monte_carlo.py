"""Renderer of Monte Carlo robustness studies: P(unstable) table, histograms, parameter influence.

``monte_carlo`` is the stage (its studies in YAML order, a list in summary.json);
``monte_carlo_study`` is one study.
"""

from __future__ import annotations

import numpy as np

from ...jsonsafe import json_float as _num
from ..figures import figure, pretty

KINDS = ("monte_carlo", "monte_carlo_study")

INTERVAL_METHODS = {"wilson": "Wilson score", "clopper_pearson": "Clopper-Pearson exact"}


def _influence(i) -> dict:
    return {
        "parameter": i.parameter,
        "spearman_rho": _num(i.spearman_rho),
        "p_unstable_bottom_quartile": _num(i.p_unstable_bottom_quartile),
        "p_unstable_top_quartile": _num(i.p_unstable_top_quartile),
        "quartile_difference": _num(i.quartile_difference),
    }


def design_summary(d) -> dict:
    """One design's outcome (a :class:`~tmd_design.montecarlo.result.DesignOutcome`)."""
    return {
        "name": d.name,
        "set": dict(d.overrides),
        "parameters": list(d.parameters),
        "samples": d.n_samples,
        "valid_samples": d.n_valid,
        "unstable_samples": d.n_unstable,
        "p_unstable": _num(d.p_unstable),
        "p_unstable_interval": [_num(v) for v in d.interval],
        "nominal_spectral_abscissa_per_s": _num(d.nominal_spectral_abscissa_per_s),
        "spectral_abscissa_per_s": dict(d.distribution_per_s),
        "influence": [_influence(i) for i in d.influence],
    }


def study_summary(r) -> dict:
    """One study (a :class:`~tmd_design.montecarlo.result.MonteCarloResult`)."""
    return {
        "name": r.name,
        "kind": "monte_carlo",
        "samples": r.n_samples,
        "random_seed": int(r.random_seed),
        "parameters": [dict(p) for p in r.parameters],
        "correlation": r.correlation.tolist(),
        "confidence": float(r.confidence),
        "interval_method": r.interval_method,
        "designs": [design_summary(d) for d in r.designs],
        "run": dict(r.run),
        "critical_values": [],
        "unstable_intervals": [],
    }


def summary(result) -> dict | list[dict]:
    """The stage: a list of its studies (YAML order); one study: its dict."""
    if result.kind == "monte_carlo":
        return [study_summary(r) for r in result.results]
    return study_summary(result)


def draw_histograms(r, ax=None):
    """Histogram of the spectral abscissa of each design, sigma = 0 marked; returns the figure."""
    if ax is None:
        _, ax = figure(size=(6.4, 3.8))
    valid = [d.valid_spectral_abscissa_per_s for d in r.designs]
    allv = np.concatenate(valid + [np.zeros(0)])
    lo, hi = (float(allv.min()), float(allv.max())) if allv.size else (0.0, 0.0)
    if lo == hi:
        lo, hi = lo - 1.0, hi + 1.0
    bins = np.linspace(lo, hi, r.histogram_bins + 1)
    for d, v in zip(r.designs, valid):
        ax.hist(v, bins=bins, histtype="step", lw=1.5, label=f"{d.name}: P(unstable) = {100 * d.p_unstable:.2f} %")
    ax.axvline(0.0, color="k", lw=0.9, ls="--", label="σ = 0")
    ax.set_xlabel("spectral abscissa max Re λ [1/s]")
    ax.set_ylabel("number of samples [-]")
    ax.set_title(f"Monte Carlo {r.name}: {r.n_samples} samples per design")
    ax.legend(loc="best")
    return ax.figure


def draw_influence(r, axes=None):
    """Spearman rank correlation and quartile P(unstable) difference of each parameter, one bar per
    design, on two axes (rank correlation, quartile difference); returns the figure."""
    names = [p["parameter"] for p in r.parameters]
    if axes is None:
        fig, (ax_r, ax_q) = figure(1, 2, size=(11.5, 0.5 * len(names) + 2.2), sharey=True)
    else:
        ax_r, ax_q = axes
        fig = ax_r.figure
    y = np.arange(len(names))
    h = 0.8 / max(1, len(r.designs))
    for k, d in enumerate(r.designs):
        by = {i.parameter: i for i in d.influence}
        rho = [by[n].spearman_rho if n in by else np.nan for n in names]
        dq = [by[n].quartile_difference if n in by else np.nan for n in names]
        off = y - 0.4 + h * (k + 0.5)
        ax_r.barh(off, np.nan_to_num(rho), height=h, label=d.name)
        ax_q.barh(off, np.nan_to_num(dq), height=h, label=d.name)
    ax_r.set_yticks(y, [pretty(n) for n in names])
    ax_r.invert_yaxis()
    for ax in (ax_r, ax_q):
        ax.axvline(0.0, color="k", lw=0.8)
    ax_r.set_xlabel("Spearman ρ with spectral abscissa [-]")
    ax_q.set_xlabel("ΔP(unstable), top − bottom quartile [-]")
    ax_q.legend(loc="upper left", bbox_to_anchor=(1.02, 1.0))  # beside the bars, never over them
    fig.suptitle(f"Influence of the scattered parameters: {r.name}")
    return fig


def _scatter_table(r) -> list[str]:
    lines = ["| parameter | distribution | mode |", "|---|---|---|"]
    for p in r.parameters:
        dist = ", ".join(f"{k} = {v:g}" for k, v in p.items() if k not in ("parameter", "distribution", "relative"))
        lines.append(f"| {p['parameter']} | {p['distribution']} ({dist}) | "
                     f"{'factor on the design value' if p['relative'] else 'value'} |")
    if not np.array_equal(r.correlation, np.eye(len(r.parameters))):
        lines += ["", "Correlation of the normal scores (Gaussian copula): "
                  + "; ".join("[" + ", ".join(f"{v:g}" for v in row) + "]" for row in r.correlation) + "."]
    return lines


def _probability_table(r) -> list[str]:
    conf = f"{100 * r.confidence:g} %"
    lines = [f"| design | P(unstable) | {conf} interval ({INTERVAL_METHODS[r.interval_method]}) | unstable / valid | "
             "nominal σ [1/s] | σ median [1/s] | σ 1 % .. 99 % [1/s] |", "|---|---|---|---|---|---|---|"]
    nan = float("nan")
    for d in r.designs:
        s = d.distribution_per_s
        lines.append(
            f"| {d.name} | {100 * d.p_unstable:.3g} % | [{100 * d.interval[0]:.3g} %, {100 * d.interval[1]:.3g} %] | "
            f"{d.n_unstable} / {d.n_valid} | {d.nominal_spectral_abscissa_per_s:.4g} | {s.get('q50', nan):.4g} | "
            f"{s.get('q01', nan):.4g} .. {s.get('q99', nan):.4g} |"
        )
    return lines + ["", "Unstable means a spectral abscissa above the sample's numerical-zero tolerance "
                        "(10 sqrt(eps) times the spectral radius).", ""]


def _influence_tables(r) -> list[str]:
    lines = []
    for d in r.designs:
        lines += [f"Most influential parameters for **{d.name}** (Spearman ρ with σ; P(unstable) in the top "
                  "minus the bottom quartile of the parameter):", "",
                  "| parameter | Spearman ρ | ΔP(unstable) top − bottom quartile |", "|---|---|---|"]
        for i in d.influence:
            rho = "n/a" if not np.isfinite(i.spearman_rho) else f"{i.spearman_rho:+.3f}"
            lines.append(f"| {i.parameter} | {rho} | {100 * i.quartile_difference:+.3g} % |")
        lines.append("")
    return lines


def study_markdown(r, figures) -> str:
    """One study's subsection (``###``)."""
    hist = figures.add(f"{r.name}_mc_histogram", draw_histograms(r), f"Monte Carlo histogram {r.name}")
    infl = figures.add(f"{r.name}_mc_influence", draw_influence(r), f"Monte Carlo influence {r.name}")
    lines = [f"### Monte Carlo `{r.name}`: {r.n_samples} samples, random seed {r.random_seed}", ""]
    if r.description:
        lines += [r.description.strip(), ""]
    lines += _scatter_table(r) + [""] + _probability_table(r) + _influence_tables(r)
    ex = r.run.get("executor", {})
    if ex:
        lines += [f"Evaluated on the `{ex.get('kind')}` executor ({ex.get('workers')} worker(s)) in "
                  f"{r.run.get('time_s', float('nan')):.3g} s; results do not depend on the executor.", ""]
    return "\n".join(lines + [hist, "", infl, ""])


def markdown(result, figures) -> str:
    if result.kind == "monte_carlo":
        return "\n".join(study_markdown(r, figures) for r in result.results)
    return study_markdown(result, figures)
