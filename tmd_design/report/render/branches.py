"""Renderer of the calibration branches: the design on each, and where they disagree."""

from __future__ import annotations

KINDS = ("branches",)
DESIGN_KEYS = ("objective", "variables", "worst_case_growth_rate_per_s", "worst_case_at", "verified", "feasible",
               "solver_status", "baselines")


def summary(study) -> dict:
    from .design import objective_summary

    return {
        "selected": study.selected,
        "branches": [
            {"index": e.index, "label": e.label, "side_of_crossing": e.side, "parameters": dict(e.parameters),
             "design": {k: v for k, v in objective_summary(e.design).items() if k in DESIGN_KEYS},
             "certified_decay_rate_per_s": e.certified_decay_rate_per_s}
            for e in study.entries
        ],
        "disagreements": list(study.disagreements),
    }


def _row(e, selected: int) -> str:
    p, v = e.parameters, e.design.variables[0]
    seed = next((b.worst_case_growth_rate for b in e.design.baselines if b.name == "reference_tmd"), float("nan"))
    mark = " (selected)" if e.index == selected else ""
    cert = "n/a" if e.certified_decay_rate_per_s is None else f"{e.certified_decay_rate_per_s:.4g}"
    nan = float("nan")
    return (f"| {e.label}{mark} | {e.side or '-'} | {p.get('kx_N_per_m', nan):.6g} / {p.get('ky_N_per_m', nan):.6g} / "
            f"{p.get('kc_N_per_m', nan):.6g} | {p.get('mu', nan):.6g} | {v['mass_ratio']:.4f} / {v['tuning_ratio']:.4f} / "
            f"{v['damping_ratio']:.4f} | {v['frequency_hz']:.2f} | {e.design.worst_case_growth_rate:+.4g} | {cert} | "
            f"{seed:+.4g} |")


def markdown(study, figures) -> str:
    lines = ["The calibration has more than one verified solution within its bounds. Each branch is an "
             "equally good fit to the measured mode, and the TMD recommendation can differ between them.", "",
             "| branch | side of crossing | kx / ky / kc [N/m] | mu | TMD mass / tuning / damping ratio | f_TMD [Hz] | "
             "verified worst case [1/s] | certified decay [1/s] | reference_tmd worst [1/s] |",
             "|---|---|---|---|---|---|---|---|---|"]
    lines += [_row(e, study.selected) for e in study.entries]
    lines.append("")
    if study.disagreements:
        lines += ["**Warning: the branches disagree.** Which branch the real brake is on decides the design; "
                  "measure a second quantity (e.g. the stable partner mode's frequency, or the growth-rate "
                  "trend under a known stiffness change) to tell them apart.", ""]
        lines += [f"- {w}" for w in study.disagreements]
    else:
        lines.append("The branches agree on the recommendation.")
    return "\n".join(lines) + "\n"
